//! Flow angles and plate planform seen by the relative wind (docs/MODEL.md §3).

use crate::elementary::atan2_first_quadrant;
use crate::plate::Plate;
use glam::DVec3;
use std::f64::consts::FRAC_PI_2;

/// The relative flow over the plate in body axes, with the derived angles and lengths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowAngles {
    /// Plate velocity relative to the air in body axes, U_p = (u_X, u_Y, u_Z), m/s.
    pub u_body: DVec3,
    /// V = |U_p|, m/s.
    pub speed: f64,
    /// In-plane speed s = √(u_Y² + u_Z²), m/s.
    pub in_plane_speed: f64,
    /// Angle of attack ε = atan2(|u_X|, s) ∈ [0, π/2], rad (π/2 when s = 0), computed by the
    /// crate's own branch-free first-quadrant atan2 (within 2 ulp of libm, the same bits on
    /// every IEEE-754 platform).
    pub epsilon: f64,
    /// Tilt angle γ = atan2(|u_Z|, |u_Y|) ∈ [0, π/2], rad (0 when s = 0), computed like ε.
    pub gamma: f64,
    /// |cos γ| = |u_Y|/s (1 when s = 0).
    pub cos_gamma: f64,
    /// |sin γ| = |u_Z|/s (0 when s = 0).
    pub sin_gamma: f64,
    /// Span across the flow b = l_Z|cos γ| + l_Y|sin γ|, m.
    pub span: f64,
    /// Aspect ratio AR = b²/A (Eq. 11).
    pub aspect_ratio: f64,
    /// Mean chord along the flow c = A/b, m.
    pub chord: f64,
}

impl FlowAngles {
    /// Flow angles for a body-axis relative velocity `u_body` over `plate`.
    #[inline]
    pub fn new(u_body: DVec3, plate: &Plate) -> Self {
        Self::compute(u_body, plate, true)
    }

    /// As [`new`](Self::new); with `tilt = false` the tilt angle γ (one atan2) is not
    /// computed and is `f64::NAN` (|cos γ|, |sin γ|, span, AR and chord are still exact).
    #[inline]
    pub fn compute(u_body: DVec3, plate: &Plate, tilt: bool) -> Self {
        let ux = u_body.x.abs();
        let (uy, uz) = (u_body.y.abs(), u_body.z.abs());
        let s = (u_body.y * u_body.y + u_body.z * u_body.z).sqrt();
        let speed = (u_body.x * u_body.x + s * s).sqrt();
        let (epsilon, gamma, cos_gamma, sin_gamma) = if s > 0.0 {
            (
                atan2_first_quadrant(ux, s),
                if tilt { atan2_first_quadrant(uz, uy) } else { f64::NAN },
                uy / s,
                uz / s,
            )
        } else {
            (FRAC_PI_2, if tilt { 0.0 } else { f64::NAN }, 1.0, 0.0)
        };
        let area = plate.area();
        let span = plate.l_z() * cos_gamma + plate.l_y() * sin_gamma;
        Self {
            u_body,
            speed,
            in_plane_speed: s,
            epsilon,
            gamma,
            cos_gamma,
            sin_gamma,
            span,
            aspect_ratio: span * span / area,
            chord: area / span,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn plate() -> Plate {
        Plate::new(0.01, 1.0, 2.0, 1.0).unwrap()
    }

    #[test]
    fn hand_worked_angles_in_all_quadrants() {
        // |u| = (3, 4, 4√3): s = 8, ε = atan(3/8), γ = atan(√3) = 60°.
        for sx in [1.0, -1.0] {
            for sy in [1.0, -1.0] {
                for sz in [1.0, -1.0] {
                    let f = FlowAngles::new(DVec3::new(3.0 * sx, 4.0 * sy, 4.0 * 3f64.sqrt() * sz), &plate());
                    assert_relative_eq!(f.in_plane_speed, 8.0, max_relative = 1e-15);
                    assert_relative_eq!(f.speed, 73f64.sqrt(), max_relative = 1e-15);
                    assert_relative_eq!(f.epsilon, (3.0f64 / 8.0).atan(), max_relative = 1e-15);
                    assert_relative_eq!(f.gamma, 60f64.to_radians(), max_relative = 1e-14);
                    assert_relative_eq!(f.cos_gamma, 0.5, max_relative = 1e-14);
                    assert_relative_eq!(f.sin_gamma, 3f64.sqrt() / 2.0, max_relative = 1e-14);
                    // b = 2·½ + 1·√3/2, AR = b²/2, c = 2/b
                    let b = 1.0 + 3f64.sqrt() / 2.0;
                    assert_relative_eq!(f.span, b, max_relative = 1e-14);
                    assert_relative_eq!(f.aspect_ratio, b * b / 2.0, max_relative = 1e-14);
                    assert_relative_eq!(f.chord, 2.0 / b, max_relative = 1e-14);
                }
            }
        }
    }

    #[test]
    fn limits() {
        // Face-on flow: s = 0 → ε = π/2, γ = 0, span = l_Z, AR = l_Z/l_Y.
        let f = FlowAngles::new(DVec3::new(-5.0, 0.0, 0.0), &plate());
        assert_eq!(f.epsilon, FRAC_PI_2);
        assert_eq!(f.gamma, 0.0);
        assert_relative_eq!(f.aspect_ratio, 2.0);
        // Edge-on along Y_p: ε = 0, γ = 0; along Z_p: γ = π/2, span = l_Y, AR = 0.5.
        let f = FlowAngles::new(DVec3::new(0.0, -2.0, 0.0), &plate());
        assert_eq!((f.epsilon, f.gamma), (0.0, 0.0));
        let f = FlowAngles::new(DVec3::new(0.0, 0.0, 2.0), &plate());
        assert_relative_eq!(f.gamma, FRAC_PI_2);
        assert_relative_eq!(f.span, 1.0, max_relative = 1e-15);
        assert_relative_eq!(f.aspect_ratio, 0.5, max_relative = 1e-15);
    }
}
