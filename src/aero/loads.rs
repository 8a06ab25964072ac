//! Normal force, rotational ΔC_N, centre-of-pressure and damping moments (docs/MODEL.md §4).

#[cfg(test)]
use super::coefficients::lift_slope;
use super::coefficients::{lift_slope_lanes, CoefficientModel};
#[cfg(test)]
use super::flow::FlowAngles;
#[cfg(test)]
use super::sgn;
use crate::aero::AeroOptions;
use crate::environment::Environment;
use crate::lanes::{lane_pick, V3};
use crate::plate::Plate;
use glam::DVec3;
use std::f64::consts::FRAC_PI_2;

/// Aerodynamic loads on the plate in body axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyLoads {
    /// Normal force F_X along the body normal X_p, N (F_Y = F_Z = 0).
    pub normal_force: f64,
    /// Total moment M_p = M_E + M_D about the centroid, body axes, N m.
    pub moment: DVec3,
    /// Static normal-force coefficient C_N used.
    pub c_n: f64,
    /// Rotational correction ΔC_N used (0 when switched off).
    pub delta_c_n: f64,
}

/// Rate of the angle of attack due to the body's rotation, ε̇ (rad/s).
///
/// With U̇_p = −ω × U_p, ṡ = (u_Y u̇_Y + u_Z u̇_Z)/s and ε̇ = (s sgn(u_X) u̇_X − |u_X| ṡ)/V²;
/// zero when s = 0 or V = 0.
#[inline]
#[cfg(test)]
pub(crate) fn epsilon_rate(u_body: DVec3, omega: DVec3) -> f64 {
    let s = (u_body.y * u_body.y + u_body.z * u_body.z).sqrt();
    let v2 = u_body.length_squared();
    if s == 0.0 || v2 == 0.0 {
        return 0.0;
    }
    let du = -omega.cross(u_body);
    let s_dot = (u_body.y * du.y + u_body.z * du.z) / s;
    (s * sgn(u_body.x) * du.x - u_body.x.abs() * s_dot) / v2
}

/// Rotational correction of Eq. 10:
/// ΔC_N = sgn(ε̇ cos ε) · 2π/(1 + 2/AR) · min(|ε̇ c cos ε / (2V)|, 0.4).
#[inline]
#[cfg(test)]
pub(crate) fn delta_normal_coefficient(flow: &FlowAngles, epsilon_rate: f64) -> f64 {
    if flow.speed == 0.0 {
        return 0.0;
    }
    let cos_eps = flow.in_plane_speed / flow.speed;
    let x = epsilon_rate * cos_eps;
    sgn(x) * lift_slope(flow.aspect_ratio) * (x * flow.chord / (2.0 * flow.speed)).abs().min(0.4)
}

/// Centre of pressure in body axes: r_cp = h c (0, u_Y, u_Z)/s (zero when s = 0), m.
#[inline]
#[cfg(test)]
pub(crate) fn centre_of_pressure(flow: &FlowAngles, h: f64) -> DVec3 {
    if flow.in_plane_speed == 0.0 {
        return DVec3::ZERO;
    }
    let d = h * flow.chord / flow.in_plane_speed;
    DVec3::new(0.0, flow.u_body.y * d, flow.u_body.z * d)
}

/// Damping moment of Eq. 13 about each body axis:
/// M_D,i = C_DM,i · ½ ρ_a (V + |ω| ℓ_i/2) · A · ℓ_i² · ω_i, N m.
#[inline(always)]
#[cfg(test)]
pub(crate) fn damping_moment(plate: &Plate, air_density: f64, speed: f64, omega: DVec3, c_dm: DVec3) -> DVec3 {
    let l = plate.damping_lengths();
    let w = omega.length();
    let q = 0.5 * air_density * plate.area();
    c_dm * q * l * l * (DVec3::splat(speed) + l * (0.5 * w)) * omega
}

/// All aerodynamic loads for a body-axis relative velocity `u_body` (plate minus air) and
/// body angular velocity `omega`.
///
/// This is the flight loop's fused form of the flow angles ([`FlowAngles`](super::FlowAngles)),
/// ε̇, ΔC_N, the centre of pressure and the damping moment (docs/MODEL.md §3–4; their
/// per-equation forms are kept in the crate's tests as the reference): the same equations, rearranged so that one evaluation needs fewer divisions and square roots
/// (with N = l_Z|u_Y| + l_Y|u_Z| = b s: AR = N²/(A s²), c/s = A/N, and
/// |ε̇ c cos ε/(2V)| = |P| A s/(2 N V⁴) with P = ε̇ s V² a polynomial in U_p and ω). It agrees
/// with the composition of those functions to rounding (tested to 1e-12 relative).
#[inline(always)]
pub fn body_loads<C: CoefficientModel + ?Sized>(
    plate: &Plate,
    env: &Environment,
    options: &AeroOptions,
    coefficients: &C,
    u_body: DVec3,
    omega: DVec3,
) -> BodyLoads {
    body_loads_scaled(plate, env, options, coefficients, u_body.into(), 1.0, omega.into())
        .0
        .into()
}

/// [`BodyLoads`] of lanes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LaneLoads<T> {
    pub(crate) normal_force: T,
    pub(crate) moment: V3<T>,
    pub(crate) c_n: T,
    pub(crate) delta_c_n: T,
}

impl From<LaneLoads<f64>> for BodyLoads {
    #[inline(always)]
    fn from(l: LaneLoads<f64>) -> Self {
        BodyLoads {
            normal_force: l.normal_force,
            moment: l.moment.into(),
            c_n: l.c_n,
            delta_c_n: l.delta_c_n,
        }
    }
}

/// [`body_loads`] for U_p = `u_scaled` / `norm2` (`norm2` > 0); also returns 1/`norm2`. The
/// angles ε, γ and AR do not depend on the length of U_p, so they are taken from `u_scaled`
/// directly; the flight loop passes the body-axis vector before its division by |q|²
/// (`norm2`), which shortens the dependency chain of an evaluation. With `norm2` = 1 this is
/// `body_loads` exactly.
///
/// Written over [`Lane`]: one flight (`f64`) or two side by side, with every branch a lane
/// select that picks what the branch computes.
#[inline(always)]
pub(crate) fn body_loads_scaled<T: super::FlightLane, C: CoefficientModel + ?Sized>(
    plate: &Plate,
    env: &Environment,
    options: &AeroOptions,
    coefficients: &C,
    u_scaled: V3<T>,
    norm2: T,
    omega: V3<T>,
) -> (LaneLoads<T>, T) {
    let zero = T::splat(0.0);
    let area = T::splat(plate.area());
    let (l_y, l_z) = (T::splat(plate.l_y()), T::splat(plate.l_z()));
    // Angles and aspect ratio from the direction of U_p.
    let (ax, ay, az) = (u_scaled.x.abs(), u_scaled.y.abs(), u_scaled.z.abs());
    let s2_dir = u_scaled.y * u_scaled.y + u_scaled.z * u_scaled.z;
    // s = 0: ε = π/2, γ = 0, so b = l_Z (N/s → l_Z); N and s² are replaced so AR stays b²/A.
    let s_dir = s2_dir.sqrt();
    let off_normal = s2_dir.gt(zero);
    let (epsilon, n_dir, s2_ar) = lane_pick!(
        T,
        off_normal,
        (T::atan2_first_quadrant(ax, s_dir), l_z * ay + l_y * az, s2_dir),
        (T::splat(FRAC_PI_2), l_z, T::splat(1.0))
    );
    let gamma = if coefficients.uses_tilt() {
        lane_pick!(T, off_normal, T::atan2_first_quadrant(az, ay), zero)
    } else {
        T::splat(f64::NAN)
    };
    let aspect_ratio = n_dir * n_dir / (area * s2_ar);
    // 1/|q|² needs q only, so it is ready long before AR: q̇ (through q̂) does not wait for U_p
    let scale = T::splat(1.0) / norm2;
    let (c_n, h) = T::coefficients(coefficients, epsilon, gamma, aspect_ratio);
    // Magnitudes from U_p itself.
    let u_body = u_scaled * scale;
    let (ux, uy, uz) = (u_body.x, u_body.y, u_body.z);
    let scale2 = scale * scale;
    let s2 = s2_dir * scale2;
    let v2 = (u_scaled.x * u_scaled.x + s2_dir) * scale2;
    let n = (l_z * ay + l_y * az) * scale;
    let in_plane = T::and(s2.gt(zero), n.gt(zero));
    // U̇_p = −ω × U_p; P = s² sgn(u_X) u̇_X − |u_X| (u_Y u̇_Y + u_Z u̇_Z) = ε̇ s V².
    let du = u_body.cross(omega);
    let p = s2 * ux.sgn() * du.x - ux.abs() * (uy * du.y + uz * du.z);
    // |ε̇ c cos ε/(2V)| = |P| A s/(2 N V⁴) and c/s = A/N
    let arg = p.abs() * area * (s_dir * scale) / (T::splat(2.0) * n * v2 * v2);
    let chord_over_s = area / n;
    let delta = if options.rotational_normal_force {
        lane_pick!(
            T,
            in_plane,
            p.sgn() * lift_slope_lanes(aspect_ratio) * arg.min(T::splat(0.4)),
            zero
        )
    } else {
        zero
    };
    let f_x = (c_n + delta) * (-ux.sgn() * (T::splat(0.5 * env.air_density) * v2 * area));
    let mut moment = V3::new(zero, zero, zero);
    if options.centre_of_pressure_moment {
        // r_cp = h c (0, u_Y, u_Z)/s = h (A/N) (0, u_Y, u_Z)
        let d = h * chord_over_s * f_x;
        moment = lane_pick!(T, in_plane, moment + V3::new(zero, uz * d, -uy * d), moment);
    }
    if options.damping_moment {
        // M_D = C_DM ½ρA ℓ² (V + |ω| ℓ/2) ω, the constant factors grouped
        let l = plate.damping_lengths();
        let factor = options.damping_coefficients * (0.5 * env.air_density * plate.area()) * l * l;
        let lever = V3::splat(l) * (T::splat(0.5) * omega.length());
        let speed = v2.sqrt();
        moment = moment
            + V3::splat(factor)
                .mul_elem(V3::new(speed, speed, speed) + lever)
                .mul_elem(omega);
    }
    (
        LaneLoads {
            normal_force: f_x,
            moment,
            c_n,
            delta_c_n: delta,
        },
        scale,
    )
}

/// The composition of the per-equation functions, kept as the reference for [`body_loads`].
#[cfg(test)]
pub(crate) fn body_loads_reference<C: CoefficientModel + ?Sized>(
    plate: &Plate,
    env: &Environment,
    options: &AeroOptions,
    coefficients: &C,
    u_body: DVec3,
    omega: DVec3,
) -> BodyLoads {
    let flow = FlowAngles::compute(u_body, plate, true);
    let coef = coefficients.coefficients(flow.epsilon, flow.gamma, flow.aspect_ratio);
    let delta = if options.rotational_normal_force {
        delta_normal_coefficient(&flow, epsilon_rate(u_body, omega))
    } else {
        0.0
    };
    let q = 0.5 * env.air_density * flow.speed * flow.speed * plate.area();
    let f_x = -sgn(u_body.x) * (coef.normal + delta) * q;
    let mut moment = DVec3::ZERO;
    if options.centre_of_pressure_moment {
        let r = centre_of_pressure(&flow, coef.centre_of_pressure);
        moment += DVec3::new(0.0, r.z * f_x, -r.y * f_x);
    }
    if options.damping_moment {
        moment += damping_moment(plate, env.air_density, flow.speed, omega, options.damping_coefficients);
    }
    BodyLoads {
        normal_force: f_x,
        moment,
        c_n: coef.normal,
        delta_c_n: delta,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::AnalyticPlate;
    use approx::assert_relative_eq;
    use glam::DQuat;

    fn plate() -> Plate {
        Plate::new(0.01, 1.0, 2.0, 3.0).unwrap()
    }

    #[test]
    fn epsilon_rate_matches_finite_difference_of_atan2() {
        // ε(t) = atan2(|u_X(t)|, s(t)) with U_p(t) = exp(−[ω×] t) U_p(0), differentiate numerically.
        let omega = DVec3::new(0.7, -1.3, 2.1);
        for u in [
            DVec3::new(3.0, 4.0, -2.0),
            DVec3::new(-3.0, 4.0, 2.0),
            DVec3::new(3.0, -4.0, -2.0),
            DVec3::new(-3.0, -4.0, 2.0),
        ] {
            let eps = |t: f64| {
                // body sees the air rotate the opposite way: U_p(t) = q(−ωt) U_p(0)
                let r = DQuat::from_scaled_axis(-omega * t);
                let v = r * u;
                v.x.abs().atan2((v.y * v.y + v.z * v.z).sqrt())
            };
            let d = 1e-6;
            let fd = (eps(d) - eps(-d)) / (2.0 * d);
            assert_relative_eq!(epsilon_rate(u, omega), fd, max_relative = 1e-7);
        }
        assert_eq!(epsilon_rate(DVec3::new(2.0, 0.0, 0.0), omega), 0.0);
        assert_eq!(epsilon_rate(DVec3::ZERO, omega), 0.0);
    }

    #[test]
    fn delta_cn_hand_worked_and_capped() {
        // u = (3, 4, 0): V = 5, s = 4, cos ε = 0.8, γ = 0 → b = l_Z = 2, AR = 2, c = 1.
        let u = DVec3::new(3.0, 4.0, 0.0);
        let flow = FlowAngles::new(u, &plate());
        // ε̇ = 1 rad/s: |ε̇ c cos ε/(2V)| = 0.08; C_Lα = π → ΔC_N = 0.08 π
        assert_relative_eq!(
            delta_normal_coefficient(&flow, 1.0),
            0.08 * std::f64::consts::PI,
            max_relative = 1e-14
        );
        assert_relative_eq!(
            delta_normal_coefficient(&flow, -1.0),
            -0.08 * std::f64::consts::PI,
            max_relative = 1e-14
        );
        // large rate: capped at 0.4 π
        assert_relative_eq!(
            delta_normal_coefficient(&flow, 100.0),
            0.4 * std::f64::consts::PI,
            max_relative = 1e-14
        );
        assert_eq!(delta_normal_coefficient(&flow, 0.0), 0.0);
    }

    #[test]
    fn centre_of_pressure_points_to_leading_edge_in_all_quadrants() {
        for (uy, uz) in [(4.0, 3.0), (-4.0, 3.0), (4.0, -3.0), (-4.0, -3.0)] {
            for ux in [1.0, -1.0] {
                let u = DVec3::new(ux, uy, uz);
                let flow = FlowAngles::new(u, &plate());
                let r = centre_of_pressure(&flow, 0.2);
                // along (0, u_Y, u_Z)/s at distance h c
                assert_relative_eq!(r.length(), 0.2 * flow.chord, max_relative = 1e-14);
                assert_relative_eq!(r.y / r.length(), uy / 5.0, max_relative = 1e-14);
                assert_relative_eq!(r.z / r.length(), uz / 5.0, max_relative = 1e-14);
                assert_eq!(r.x, 0.0);
            }
        }
    }

    #[test]
    fn normal_force_opposes_normal_velocity() {
        let p = plate();
        let env = Environment::default();
        let opt = AeroOptions::default();
        let m = AnalyticPlate::default();
        for ux in [2.0, -2.0] {
            let l = body_loads(&p, &env, &opt, &m, DVec3::new(ux, 1.0, 0.5), DVec3::ZERO);
            assert!(l.normal_force * ux < 0.0);
            // hand value: ½ ρ V² A C_N
            let f = FlowAngles::new(DVec3::new(ux, 1.0, 0.5), &p);
            let cn = m.coefficients(f.epsilon, f.gamma, f.aspect_ratio).normal;
            assert_relative_eq!(
                l.normal_force.abs(),
                0.5 * 1.225 * 5.25 * 2.0 * cn,
                max_relative = 1e-14
            );
        }
        // edge-on flow: no normal force, sgn(0) = 0
        let l = body_loads(&p, &env, &opt, &m, DVec3::new(0.0, 3.0, 0.0), DVec3::ZERO);
        assert_eq!(l.normal_force, 0.0);
    }

    #[test]
    fn normal_force_by_hand_in_all_eight_sign_cases() {
        // |u| = (3, 4, 4√3): ε = atan(3/8), γ = 60°, b = 1 + √3/2, AR = b²/2, q = ½ ρ 73 · 2;
        // C_N by the tanh formula written out here, ω = 0 so ΔC_N = 0 and no damping.
        let p = plate();
        let env = Environment::default();
        let eps = (3.0f64 / 8.0).atan();
        let b = 1.0 + 3f64.sqrt() / 2.0;
        let ar = b * b / 2.0;
        let k = 2.0 * std::f64::consts::PI / (1.0 + 2.0 / ar) / 1.17;
        let cn = 1.17 * (k * eps).tanh() / (k * std::f64::consts::FRAC_PI_2).tanh();
        let q = 0.5 * 1.225 * 73.0 * 2.0;
        let h = 0.25 * (1.0 - 2.0 * eps / std::f64::consts::PI);
        for sx in [1.0, -1.0] {
            for sy in [1.0, -1.0] {
                for sz in [1.0, -1.0] {
                    let u = DVec3::new(3.0 * sx, 4.0 * sy, 4.0 * 3f64.sqrt() * sz);
                    let l = body_loads(
                        &p,
                        &env,
                        &AeroOptions::default(),
                        &AnalyticPlate::default(),
                        u,
                        DVec3::ZERO,
                    );
                    assert_relative_eq!(l.normal_force, -sx * cn * q, max_relative = 1e-12);
                    // M_E = (0, r_Z F_X, −r_Y F_X), r = h c (u_Y, u_Z)/s, c = 2/b, s = 8
                    let (ry, rz) = (
                        h * (2.0 / b) * 4.0 * sy / 8.0,
                        h * (2.0 / b) * 4.0 * 3f64.sqrt() * sz / 8.0,
                    );
                    assert_relative_eq!(l.moment.y, rz * l.normal_force, max_relative = 1e-12);
                    assert_relative_eq!(l.moment.z, -ry * l.normal_force, max_relative = 1e-12);
                    assert_eq!(l.moment.x, 0.0);
                }
            }
        }
    }

    #[test]
    fn cp_moment_is_r_cross_f() {
        let p = plate();
        let env = Environment::default();
        let opt = AeroOptions {
            damping_moment: false,
            rotational_normal_force: false,
            ..Default::default()
        };
        let m = AnalyticPlate::default();
        for u in [
            DVec3::new(1.0, 2.0, -3.0),
            DVec3::new(-1.0, -2.0, 3.0),
            DVec3::new(-2.0, 1.0, 1.0),
        ] {
            let l = body_loads(&p, &env, &opt, &m, u, DVec3::ZERO);
            let f = FlowAngles::new(u, &p);
            let r = centre_of_pressure(
                &f,
                m.coefficients(f.epsilon, f.gamma, f.aspect_ratio).centre_of_pressure,
            );
            let expect = r.cross(DVec3::new(l.normal_force, 0.0, 0.0));
            assert!((l.moment - expect).length() < 1e-12 * expect.length().max(1.0));
        }
    }

    #[test]
    fn fused_loads_match_the_per_equation_functions() {
        // body_loads rearranges the equations (fewer divisions); the composition of
        // FlowAngles, epsilon_rate, delta_normal_coefficient, centre_of_pressure and
        // damping_moment is the reference. Random flows and spins, all switch settings, both
        // coefficient models, and the scaled entry point used by the flight loop.
        use crate::aero::CoefficientTable;
        use rand::{RngExt, SeedableRng};
        let p = Plate::roof_sheathing();
        let env = Environment::default();
        let analytic = AnalyticPlate::default();
        let axis = CoefficientTable::uniform_axis(5.0);
        let table = CoefficientTable::sample(&analytic, &p, &axis, &axis).unwrap();
        let models: [&dyn CoefficientModel; 2] = [&analytic, &table];
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(3);
        let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-12 * scale.max(1e-300);
        for case in 0..20_000 {
            let mut u = DVec3::new(
                rng.random_range(-40.0..40.0),
                rng.random_range(-40.0..40.0),
                rng.random_range(-40.0..40.0),
            );
            match case % 10 {
                0 => u.y = 0.0,
                1 => u.z = 0.0,
                2 => u.x = 0.0,
                3 => (u.y, u.z) = (0.0, 0.0),
                _ => {}
            }
            let w = DVec3::new(
                rng.random_range(-30.0..30.0),
                rng.random_range(-30.0..30.0),
                rng.random_range(-30.0..30.0),
            );
            let opt = AeroOptions {
                rotational_normal_force: case % 3 != 0,
                centre_of_pressure_moment: case % 5 != 0,
                damping_moment: case % 7 != 0,
                ..Default::default()
            };
            let m = models[case % 2];
            let want = body_loads_reference(&p, &env, &opt, m, u, w);
            let got = body_loads(&p, &env, &opt, m, u, w);
            let f_scale = want.normal_force.abs().max(1e-9);
            assert!(
                close(got.normal_force, want.normal_force, f_scale),
                "{case}: {got:?} vs {want:?}"
            );
            assert!(
                close(got.c_n, want.c_n, 1.0) && close(got.delta_c_n, want.delta_c_n, 1.0),
                "{case}"
            );
            let m_scale = want.moment.length().max(1e-9);
            assert!(
                (got.moment - want.moment).length() <= 1e-12 * m_scale,
                "{case}: {got:?} vs {want:?}"
            );
            // the flight loop's entry: U_p given as |q|² U_p with |q|² ≠ 1
            let n2 = rng.random_range(0.5..2.0);
            let (scaled, inv_n2) = body_loads_scaled(&p, &env, &opt, m, (u * n2).into(), n2, w.into());
            assert_eq!(inv_n2, 1.0 / n2);
            assert!(close(scaled.normal_force, want.normal_force, f_scale), "{case}");
            assert!(
                (DVec3::from(scaled.moment) - want.moment).length() <= 1e-12 * m_scale,
                "{case}"
            );
        }
    }

    #[test]
    fn damping_hand_worked() {
        // plate l_Y = 1, l_Z = 2: ℓ = (√5, 2, 1), A = 2; ρ = 1.225; V = 3; ω = (0, 0, 2) → |ω| = 2.
        let m = damping_moment(
            &plate(),
            1.225,
            3.0,
            DVec3::new(0.0, 0.0, 2.0),
            DVec3::new(-0.01, -0.185, -0.2),
        );
        // M_Z = −0.2 · ½ · 1.225 · (3 + 2·1/2) · 2 · 1 · 2 = −1.96
        assert_relative_eq!(m.z, -1.96, max_relative = 1e-14);
        assert_eq!((m.x, m.y), (0.0, 0.0));
        // opposes rotation about every axis
        let w = DVec3::new(1.0, -2.0, 0.5);
        let m = damping_moment(&plate(), 1.225, 3.0, w, DVec3::new(-0.01, -0.185, -0.2));
        assert!(m.x * w.x < 0.0 && m.y * w.y < 0.0 && m.z * w.z < 0.0);
        // M_X = −0.01 · ½ · 1.225 (3 + |ω| √5/2) · 2 · 5 · 1
        let wn = w.length();
        assert_relative_eq!(
            m.x,
            -0.01 * 0.5 * 1.225 * (3.0 + wn * 5f64.sqrt() / 2.0) * 2.0 * 5.0,
            max_relative = 1e-14
        );
    }
}
