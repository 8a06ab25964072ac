//! The state derivative of docs/MODEL.md §2: Newton–Euler with quaternion kinematics.

use crate::aero::AeroOptions;
use crate::aero::{body_loads_scaled, LaneLoads};
use crate::aero::{BodyLoads, CoefficientModel, FlightLane};
use crate::environment::Environment;
use crate::lanes::{Lane, LaneState, Q4, V3};
use crate::plate::Plate;
use crate::state::RigidState;
use glam::{DQuat, DVec3};

/// Time derivative of a [`RigidState`] (same layout: ẋ, v̇, q̇ as a 4-vector, ω̇).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateDerivative {
    /// ẋ = v, m/s.
    pub position: DVec3,
    /// v̇, m/s².
    pub velocity: DVec3,
    /// q̇ = ½ q̂ ⊗ (0, ω), 1/s (not a rotation).
    pub orientation: DQuat,
    /// ω̇ (body axes), rad/s².
    pub angular_velocity: DVec3,
}

impl RigidState {
    /// `self + h · k`, component-wise over the 13 numbers (the quaternion is not
    /// renormalised: RK4 stage quaternions are not unit).
    #[inline]
    pub fn add_scaled(&self, h: f64, k: &StateDerivative) -> RigidState {
        RigidState {
            position: self.position + k.position * h,
            velocity: self.velocity + k.velocity * h,
            orientation: self.orientation + k.orientation * h,
            angular_velocity: self.angular_velocity + k.angular_velocity * h,
        }
    }
}

/// A load on the plate besides its aerodynamic normal force and gravity (a model extension,
/// e.g. [`SurfacePressureLoad`](crate::wind::SurfacePressureLoad)).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ExternalLoad {
    /// Force at the centroid, global axes, N.
    pub force: DVec3,
    /// Moment about the centroid, body axes, N m.
    pub moment: DVec3,
}

/// Everything constant during a flight that the right-hand side needs: plate, air,
/// gravity, model switches and coefficients (inertia precomputed).
#[derive(Debug, Clone)]
pub struct FlightModel<C> {
    plate: Plate,
    environment: Environment,
    aero: AeroOptions,
    coefficients: C,
    inertia: DVec3,
    inverse_inertia: DVec3,
    inverse_mass: f64,
}

/// The global→body rotation by q̂ = q/|q| from the unnormalised q, without the division by
/// |q|²: returns (|q|² q̂⁻¹ d q̂, |q|², |q|² X_p in global axes). The matrix |q|² R(q̂) needs
/// products of q only.
#[inline(always)]
fn to_body_frame<T: Lane>(q: Q4<T>, d: V3<T>) -> (V3<T>, T, V3<T>) {
    let (w, x, y, z) = (q.w, q.x, q.y, q.z);
    let (ww, xx, yy, zz) = (w * w, x * x, y * y, z * z);
    let (xy, xz, yz, wx, wy, wz) = (x * y, x * z, y * z, w * x, w * y, w * z);
    let two = T::splat(2.0);
    // |q|² R(q̂), column by column
    let c0 = V3::new(ww + xx - yy - zz, two * (xy + wz), two * (xz - wy));
    let c1 = V3::new(two * (xy - wz), ww - xx + yy - zz, two * (yz + wx));
    let c2 = V3::new(two * (xz + wy), two * (yz - wx), ww - xx - yy + zz);
    (V3::new(c0.dot(d), c1.dot(d), c2.dot(d)), q.length_squared(), c0)
}

impl<C: CoefficientModel> FlightModel<C> {
    /// Bundles the flight's constant inputs.
    pub fn new(plate: Plate, environment: Environment, aero: AeroOptions, coefficients: C) -> Self {
        let inertia = plate.inertia();
        Self {
            inertia,
            inverse_inertia: DVec3::ONE / inertia,
            inverse_mass: 1.0 / plate.mass(),
            plate,
            environment,
            aero,
            coefficients,
        }
    }

    /// The plate.
    pub fn plate(&self) -> &Plate {
        &self.plate
    }
    /// Air and gravity.
    pub fn environment(&self) -> &Environment {
        &self.environment
    }
    /// Model switches.
    pub fn aero_options(&self) -> &AeroOptions {
        &self.aero
    }
    /// The coefficient model.
    pub fn coefficients(&self) -> &C {
        &self.coefficients
    }

    /// Aerodynamic loads (body axes) at `state` in the global wind `wind` (m/s).
    #[inline]
    pub fn loads(&self, state: &RigidState, wind: DVec3) -> BodyLoads {
        self.loads_and_frame(&LaneState::from(state), wind.into()).0.into()
    }

    /// The loads at `state`, with 1/|q|² and |q|² X_p (global) from the same rotation.
    #[inline(always)]
    fn loads_and_frame<T: FlightLane>(&self, state: &LaneState<T>, wind: V3<T>) -> (LaneLoads<T>, T, V3<T>) {
        let (u_scaled, n2, normal_scaled) = to_body_frame(state.orientation, state.velocity - wind);
        let (loads, inv_n2) = body_loads_scaled(
            &self.plate,
            &self.environment,
            &self.aero,
            &self.coefficients,
            u_scaled,
            n2,
            state.angular_velocity,
        );
        (loads, inv_n2, normal_scaled)
    }

    /// Right-hand side f(s) in the global wind `wind` (m/s):
    /// ẋ = v; m v̇ = q̂ F_p q̂⁻¹ − m g y; q̇ = ½ q̂ ⊗ (0, ω); I ω̇ = M_p − ω × (I ω),
    /// with q̂ = q/|q| used everywhere.
    #[inline(always)]
    pub fn derivative(&self, state: &RigidState, wind: DVec3) -> StateDerivative {
        let d = self.derivative_lanes(&LaneState::from(state), wind.into());
        StateDerivative {
            position: d.position.into(),
            velocity: d.velocity.into(),
            orientation: d.orientation.into(),
            angular_velocity: d.angular_velocity.into(),
        }
    }

    /// A derivative `d` (of one flight or of flights in lanes) with an external load added:
    /// v̇ gains F/m (`force`, global axes, N) and ω̇ gains I⁻¹ M (`moment`, body axes, N m),
    /// lane by lane.
    #[inline(always)]
    pub(crate) fn add_load<T: Lane>(&self, d: LaneState<T>, force: V3<T>, moment: V3<T>) -> LaneState<T> {
        let force = force * T::splat(self.inverse_mass);
        let moment = moment.mul_elem(V3::splat(self.inverse_inertia));
        LaneState {
            velocity: d.velocity + force,
            angular_velocity: d.angular_velocity + moment,
            ..d
        }
    }

    /// [`derivative`](Self::derivative) over lanes (one flight or two side by side).
    #[inline(always)]
    pub(crate) fn derivative_lanes<T: FlightLane>(&self, state: &LaneState<T>, wind: V3<T>) -> LaneState<T> {
        let w = state.angular_velocity;
        let zero = T::splat(0.0);
        let (loads, inv_n2, normal_scaled) = self.loads_and_frame(state, wind);
        let normal = normal_scaled * inv_n2;
        // q̂ F_p q̂⁻¹ = F_X X_p(global); 1/m and 1/I are precomputed.
        let accel = normal * T::splat(self.inverse_mass) * loads.normal_force
            - V3::new(zero, T::splat(self.environment.gravity), zero);
        let q = state.orientation * inv_n2.sqrt();
        let q_dot = q.mul_quat(Q4 {
            x: w.x,
            y: w.y,
            z: w.z,
            w: zero,
        }) * T::splat(0.5);
        let iw = V3::splat(self.inertia).mul_elem(w);
        let w_dot = (loads.moment - w.cross(iw)).mul_elem(V3::splat(self.inverse_inertia));
        LaneState {
            position: state.velocity,
            velocity: accel,
            orientation: q_dot,
            angular_velocity: w_dot,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::AnalyticPlate;
    use approx::assert_relative_eq;

    fn model(env: Environment) -> FlightModel<AnalyticPlate> {
        FlightModel::new(
            Plate::roof_sheathing(),
            env,
            AeroOptions::default(),
            AnalyticPlate::default(),
        )
    }

    #[test]
    fn vacuum_is_ballistic_and_euler_torque_free() {
        let m = model(Environment::vacuum());
        let s = RigidState {
            position: DVec3::new(1.0, 2.0, 3.0),
            velocity: DVec3::new(4.0, -1.0, 0.5),
            orientation: DQuat::from_rotation_y(0.3) * 2.0, // not unit: must be normalised inside
            angular_velocity: DVec3::new(1.0, 2.0, 3.0),
        };
        let d = m.derivative(&s, DVec3::new(30.0, 0.0, 0.0));
        assert_eq!(d.position, s.velocity);
        assert_relative_eq!(d.velocity.y, -9.81);
        assert_eq!(d.velocity.x, 0.0);
        // Euler's equations by hand: I_X ω̇_X = (I_Y − I_Z) ω_Y ω_Z, etc.
        let i = Plate::roof_sheathing().inertia();
        let w = s.angular_velocity;
        let expect = DVec3::new(
            (i.y - i.z) * w.y * w.z / i.x,
            (i.z - i.x) * w.z * w.x / i.y,
            (i.x - i.y) * w.x * w.y / i.z,
        );
        assert!((d.angular_velocity - expect).length() < 1e-12);
        // q̇ = ½ W'(q)ᵀ ω (paper's Eq. 7–8 matrix form) with q̂ = q/|q|
        let q = DQuat::from_rotation_y(0.3);
        let (q0, q1, q2, q3) = (q.w, q.x, q.y, q.z);
        let qd = [
            0.5 * (-q1 * w.x - q2 * w.y - q3 * w.z),
            0.5 * (q0 * w.x - q3 * w.y + q2 * w.z),
            0.5 * (q3 * w.x + q0 * w.y - q1 * w.z),
            0.5 * (-q2 * w.x + q1 * w.y + q0 * w.z),
        ];
        let got = [d.orientation.w, d.orientation.x, d.orientation.y, d.orientation.z];
        for k in 0..4 {
            assert_relative_eq!(got[k], qd[k], epsilon = 1e-15);
        }
    }

    #[test]
    fn face_on_drag_by_hand() {
        // Plate normal along +x (identity), at rest, wind 20 m/s along +x: U_p = (−20, 0, 0),
        // ε = 90°, C_N = 1.17, F_X = +1.17 · ½ · 1.225 · 400 · 2.88 → pushes downwind.
        let m = model(Environment {
            air_density: 1.225,
            gravity: 0.0,
        });
        let s = RigidState::at_rest(DVec3::new(0.0, 10.0, 0.0), DQuat::IDENTITY);
        let d = m.derivative(&s, DVec3::new(20.0, 0.0, 0.0));
        let f = 1.17 * 0.5 * 1.225 * 400.0 * 2.88;
        assert_relative_eq!(d.velocity.x, f / 21.9456, max_relative = 1e-13);
        assert!(d.velocity.y.abs() < 1e-14 && d.velocity.z.abs() < 1e-14);
        assert_eq!(d.angular_velocity, DVec3::ZERO);
    }
}
