//! The rotational ΔC_N behaves as a Magnus force: over one revolution of a plate spinning in a
//! steady stream, its mean extra force points along ω_g × U_r.

use glam::{DQuat, DVec3};
use windborne::aero::{body_loads, AnalyticPlate};
use windborne::prelude::*;

/// Mean over one revolution of the global force from ΔC_N alone (with − without).
fn mean_extra_force(axis: DVec3, spin: f64, u_r: DVec3) -> DVec3 {
    let plate = Plate::roof_sheathing();
    let env = Environment::default();
    let on = AeroOptions::default();
    let off = AeroOptions {
        rotational_normal_force: false,
        ..on
    };
    let n = 3600;
    let mut sum = DVec3::ZERO;
    for k in 0..n {
        let q = DQuat::from_axis_angle(axis, 2.0 * std::f64::consts::PI * k as f64 / n as f64);
        let u_body = q.conjugate() * u_r;
        let omega_body = q.conjugate() * (axis * spin);
        let f =
            |o: &AeroOptions| body_loads(&plate, &env, o, &AnalyticPlate::default(), u_body, omega_body).normal_force;
        sum += q * DVec3::new(f(&on) - f(&off), 0.0, 0.0);
    }
    sum / n as f64
}

#[test]
fn mean_delta_cn_force_points_along_omega_cross_u() {
    let u_r = DVec3::new(-25.0, 0.0, 0.0); // plate at rest in a 25 m/s wind along +x
    for axis in [DVec3::Z, DVec3::Y] {
        for spin in [6.0, -6.0] {
            let f = mean_extra_force(axis, spin, u_r);
            let expect = (axis * spin).cross(u_r).normalize();
            let cos = f.normalize().dot(expect);
            assert!(cos > 0.99, "axis {axis:?} spin {spin}: mean force {f:?}, cos = {cos}");
            assert!(f.length() > 1.0, "non-trivial Magnus force: {f:?}");
        }
    }
}
