//! Classical RK4 (PHYSICS.md §2) and event location inside a step (§5).

use crate::aero::CoefficientModel;
use crate::dynamics::FlightModel;
use crate::state::RigidState;
use glam::DVec3;

/// One RK4 step of size `h` from `state` at time `t`, with the wind at each stage supplied by
/// `wind(stage, stage_time, elapsed)` (stage 0..4; see [`StageClock`](crate::gust::StageClock)
/// for `elapsed`). The stages are k1 = f(t, s), k2 = f(t+h/2, s + h/2 k1),
/// k3 = f(t+h/2, s + h/2 k2), k4 = f(t+h, s + h k3), and s' = s + h/6 (k1 + 2k2 + 2k3 + k4);
/// the end quaternion is renormalised (post-correction).
#[inline]
pub fn rk4_step<C: CoefficientModel>(
    model: &FlightModel<C>,
    state: &RigidState,
    t: f64,
    h: f64,
    mut wind: impl FnMut(u8, f64, f64) -> DVec3,
) -> RigidState {
    let half = 0.5 * h;
    let k1 = model.derivative(state, wind(0, t, 0.0));
    let k2 = model.derivative(&state.add_scaled(half, &k1), wind(1, t + half, half));
    let k3 = model.derivative(&state.add_scaled(half, &k2), wind(2, t + half, 0.0));
    let k4 = model.derivative(&state.add_scaled(h, &k3), wind(3, t + h, half));
    let sixth = h / 6.0;
    let mut next = RigidState {
        position: state.position + (k1.position + 2.0 * k2.position + 2.0 * k3.position + k4.position) * sixth,
        velocity: state.velocity + (k1.velocity + 2.0 * k2.velocity + 2.0 * k3.velocity + k4.velocity) * sixth,
        orientation: state.orientation
            + (k1.orientation + k2.orientation * 2.0 + k3.orientation * 2.0 + k4.orientation) * sixth,
        angular_velocity: state.angular_velocity
            + (k1.angular_velocity + 2.0 * k2.angular_velocity + 2.0 * k3.angular_velocity + k4.angular_velocity)
                * sixth,
    };
    next.orientation = next.orientation.normalize();
    next
}

/// Cubic Hermite interpolant of the centroid path over one step of length `h`:
/// p(τ) = H00 x + H10 h v + H01 x' + H11 h v', τ ∈ [0, 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HermiteSegment {
    /// Start position, m.
    pub p0: DVec3,
    /// Start velocity, m/s.
    pub v0: DVec3,
    /// End position, m.
    pub p1: DVec3,
    /// End velocity, m/s.
    pub v1: DVec3,
    /// Step length, s.
    pub h: f64,
}

impl HermiteSegment {
    /// Segment between two states `h` seconds apart.
    pub fn between(a: &RigidState, b: &RigidState, h: f64) -> Self {
        Self {
            p0: a.position,
            v0: a.velocity,
            p1: b.position,
            v1: b.velocity,
            h,
        }
    }

    /// Hermite basis (H00, H10, H01, H11) at τ.
    #[inline]
    fn basis(tau: f64) -> [f64; 4] {
        let t2 = tau * tau;
        let t3 = t2 * tau;
        [
            2.0 * t3 - 3.0 * t2 + 1.0,
            t3 - 2.0 * t2 + tau,
            -2.0 * t3 + 3.0 * t2,
            t3 - t2,
        ]
    }

    /// Position p(τ), m.
    #[inline]
    pub fn position(&self, tau: f64) -> DVec3 {
        let [h00, h10, h01, h11] = Self::basis(tau);
        self.p0 * h00 + self.v0 * (self.h * h10) + self.p1 * h01 + self.v1 * (self.h * h11)
    }

    /// One component (0 = x, 1 = y, 2 = z) of p(τ), m: the same arithmetic as
    /// [`position`](Self::position), bit for bit, at a third of the cost (root finding).
    #[inline]
    pub fn component(&self, tau: f64, axis: usize) -> f64 {
        let [h00, h10, h01, h11] = Self::basis(tau);
        self.p0[axis] * h00 + self.v0[axis] * (self.h * h10) + self.p1[axis] * h01 + self.v1[axis] * (self.h * h11)
    }

    /// Velocity p'(τ)/h, m/s.
    #[inline]
    pub fn velocity(&self, tau: f64) -> DVec3 {
        let t2 = tau * tau;
        let d00 = 6.0 * t2 - 6.0 * tau;
        let d10 = 3.0 * t2 - 4.0 * tau + 1.0;
        let d01 = -6.0 * t2 + 6.0 * tau;
        let d11 = 3.0 * t2 - 2.0 * tau;
        (self.p0 * d00 + self.p1 * d01) / self.h + self.v0 * d10 + self.v1 * d11
    }
}

/// First root in (0, 1] of a function with `f(0) > 0` and `f(1) <= 0`: the first of
/// τ = k/8 (k = 1…8) with f(τ) ≤ 0 brackets it, then bisection to |Δτ| < 1e-15.
/// Returns the midpoint of the final bracket, or `None` if no k/8 has f ≤ 0.
#[inline]
pub fn first_root(f: impl Fn(f64) -> f64) -> Option<f64> {
    let k = (1..=8).find(|&k| f(k as f64 / 8.0) <= 0.0)?;
    Some(bisect_root((k - 1) as f64 / 8.0, k as f64 / 8.0, f))
}

/// Bisection of a bracket with `f(lo) > 0 >= f(hi)` to |Δτ| < 1e-15; returns the midpoint of
/// the final bracket.
#[inline]
pub fn bisect_root(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    while hi - lo >= 1e-15 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid) <= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn component_equals_position_bit_for_bit() {
        let seg = HermiteSegment {
            p0: DVec3::new(0.3, 7.1, -2.2),
            v0: DVec3::new(41.0, -3.3, 0.7),
            p1: DVec3::new(2.4, 6.9, -2.1),
            v1: DVec3::new(42.5, -4.1, 0.9),
            h: 0.05,
        };
        for k in 0..=1000 {
            let tau = k as f64 / 1000.0 + 1e-4 * (k as f64).sin();
            let p = seg.position(tau);
            for axis in 0..3 {
                assert_eq!(seg.component(tau, axis).to_bits(), p[axis].to_bits());
            }
        }
    }

    #[test]
    fn hermite_reproduces_a_cubic_and_its_derivative() {
        // p(t) = a + b t + c t² + d t³ over [t0, t0+h]: Hermite is exact for cubics.
        let (a, b, c, d) = (
            DVec3::new(1.0, 2.0, 3.0),
            DVec3::new(-1.0, 0.5, 2.0),
            DVec3::new(0.3, -4.9, 0.1),
            DVec3::new(0.05, 0.2, -0.3),
        );
        let p = |t: f64| a + b * t + c * t * t + d * t * t * t;
        let v = |t: f64| b + c * (2.0 * t) + d * (3.0 * t * t);
        let (t0, h) = (0.7, 0.25);
        let seg = HermiteSegment {
            p0: p(t0),
            v0: v(t0),
            p1: p(t0 + h),
            v1: v(t0 + h),
            h,
        };
        for tau in [0.0, 0.1, 0.5, 0.77, 1.0] {
            assert!((seg.position(tau) - p(t0 + tau * h)).length() < 1e-13);
            assert!((seg.velocity(tau) - v(t0 + tau * h)).length() < 1e-12);
        }
    }

    #[test]
    fn first_root_finds_the_first_of_several() {
        // roots at 0.2, 0.5, 0.9 of (0.2−τ)(0.5−τ)(0.9−τ)·(−1): positive at 0, negative after 0.2
        let f = |t: f64| (0.2 - t) * (0.5 - t) * (0.9 - t);
        let r = first_root(f).unwrap();
        assert_relative_eq!(r, 0.2, epsilon = 1e-15);
        assert!(first_root(|t| 1.0 + t).is_none());
        let r = first_root(|t| 1.0 - t).unwrap();
        assert!((r - 1.0).abs() < 1e-15);
    }
}
