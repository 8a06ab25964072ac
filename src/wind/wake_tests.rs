//! Tests of the PRIME wake (`wake.rs`).
use super::*;
use crate::error::Error;
use approx::assert_relative_eq;

/// A cube of side `h` m centred at (x, z) on the ground.
fn cube(h: f64, x: f64, z: f64) -> WakeGeometry {
    WakeGeometry {
        centre: DVec3::new(x, 0.0, z),
        along_wind: h,
        across_wind: h,
        height: h,
    }
}

/// The wake of a cube of side `h` m at the origin, on an open-country profile referenced at h.
fn cube_wake(h: f64) -> BuildingWake {
    BuildingWake::new(BoundaryLayer::open_country(h).unwrap(), cube(h, 0.0, 0.0)).unwrap()
}

fn kordi(direction_deg: f64) -> BuildingWake {
    BuildingWake::of_building(
        BoundaryLayer::open_country(6.76).unwrap(),
        &Building::kordi(direction_deg.to_radians()).unwrap(),
    )
    .unwrap()
}

#[test]
fn prime_downwash_of_a_cube_by_hand() {
    // a 10 m cube: R = H, L_R = 1.8 H/1.24, span L − R/2 + L_R = 1.9516 H, and the
    // slope at the cavity's end s_LR = −2 (0.22 R)/span = −0.2255 at z = H
    let h = 10.0;
    let w = cube_wake(h);
    let l_r = 1.8 * h / 1.24;
    assert_relative_eq!(w.cavity_length(), l_r, max_relative = 1e-12);
    let span = h - 0.5 * h + l_r;
    let s_lr = -2.0 * 0.22 * h / span;
    assert_relative_eq!(s_lr, -0.2255, max_relative = 1e-3);
    // x' from the upwind face at −H/2
    let at = |x_from_face: f64, z: f64, y: f64| w.streamline_slope(DVec3::new(x_from_face - 0.5 * h, z, y));
    let end = h + l_r;
    assert_relative_eq!(at(end, h, 0.0), s_lr, max_relative = 1e-12);
    // above H as R/(z − H + R), below as (z/H)^0.3; h_w = 1.2 R (x'/R + (H/1.2 R)³)^(1/3)
    // = 1.7366 H at the cavity's end, so 1.3 H is below the top's fade
    let hw = 1.2 * h * ((end / h) + (1.0f64 / 1.2).powi(3)).cbrt();
    assert_relative_eq!(hw / h, 1.7366, max_relative = 1e-4);
    assert_relative_eq!(at(end, 1.3 * h, 0.0), s_lr / 1.3, max_relative = 1e-12);
    // above the wake nothing, and continuous into it
    assert_eq!(at(end, hw + 0.01, 0.0), 0.0);
    assert!(at(end, hw - 0.01, 0.0).abs() < 1e-4);
    assert_relative_eq!(at(end, 0.5 * h, 0.0), s_lr * 0.5f64.powf(0.3), max_relative = 1e-12);
    // the near-wake parabola: s(x') = 0.22 R (R − 2x')/span² (the leeward face: −0.22 R²/span²)
    assert_relative_eq!(
        at(h + 1e-9, h, 0.0),
        0.22 * h * (h - 2.0 * h) / (span * span),
        max_relative = 1e-6
    );
    // the far wake, 10 H on: s_LR R/(10 H + R) = s_LR/11
    assert_relative_eq!(at(end + 10.0 * h, h, 0.0), s_lr / 11.0, max_relative = 1e-12);
    // continuous at the cavity's end
    assert_relative_eq!(at(end - 1e-7, h, 0.0), at(end + 1e-7, h, 0.0), max_relative = 1e-6);
    // across the wind: whole to W/2, half at W/2 + R/6, none beyond W/2 + R/3
    assert_relative_eq!(at(end, h, 0.5 * h), s_lr, max_relative = 1e-12);
    assert_relative_eq!(at(end, h, 0.5 * h + h / 6.0), 0.5 * s_lr, max_relative = 1e-12);
    assert_eq!(at(end, h, -(0.5 * h + h / 3.0 + 0.01)), 0.0);
    // none upwind of or over the building
    assert_eq!(at(-5.0, h, 0.0), 0.0);
    assert_eq!(at(0.5 * h, h + 1.0, 0.0), 0.0);
    assert_eq!(at(h, h, 0.0), 0.0);
}

#[test]
fn scales_by_hand_at_zero_degrees() {
    // H = (6 + 7.5233)/2 = 6.7617, W = 10.38, L = 9.14: R = H^(2/3) W^(1/3) = 7.8001;
    // L_R = 1.8 W/((L/H)^0.3 (1 + 0.24 W/H)) = 18.684/(1.0946 · 1.3684) = 12.473
    let w = kordi(0.0);
    let h: f64 = 6.0 + 9.14 / 12.0;
    let r = h.powf(2.0 / 3.0) * 10.38f64.powf(1.0 / 3.0);
    assert_relative_eq!(w.scale_length(), r, max_relative = 1e-14);
    assert_relative_eq!(r, 7.800_1, max_relative = 1e-4);
    let lr = 1.8 * 10.38 / ((9.14 / h).powf(0.3) * (1.0 + 0.24 * 10.38 / h));
    assert_relative_eq!(w.cavity_length(), lr, max_relative = 1e-14);
    assert_relative_eq!(lr, 12.473, max_relative = 1e-4);
    // reattaches on the roof: L_C = 7.02 < L = 9.14, so the downwind cavity starts at H
    assert_relative_eq!(w.cavity_top(9.14 + 1e-9), h, max_relative = 1e-6);
    // the roof zone peaks at 0.22 R above the roof, 0.5 R from the leading edge
    assert_relative_eq!(w.cavity_top(0.5 * r), h + 0.22 * r, max_relative = 1e-14);
}

#[test]
fn hand_worked_speed_factor_in_the_far_wake() {
    // centre line, x' = L + 3R: Δu = 0.7 · 4^(−2/3); z_c = 0 (beyond the cavity,
    // L + L_R < L + 3R), so u_c = 1 − 2 h_w Δu/h_w = 1 − 2Δu, rising linearly to 1 at h_w
    let w = kordi(0.0);
    let r = w.scale_length();
    let h: f64 = 6.0 + 9.14 / 12.0;
    let x = -4.57 + 9.14 + 3.0 * r;
    let du = 0.7 * 4f64.powf(-2.0 / 3.0);
    let hw = 1.2 * r * (3.0 + 9.14 / r + (h / (1.2 * r)).powi(3)).cbrt();
    for z in [0.5, 0.5 * hw, 0.9 * hw] {
        let got = w.speed_factor(DVec3::new(x, z, 0.0));
        assert_relative_eq!(got, 1.0 - 2.0 * du + 2.0 * du * z / hw, max_relative = 1e-12);
    }
    assert_eq!(w.speed_factor(DVec3::new(x, hw + 1e-9, 0.0)), 1.0);
}

#[test]
fn far_from_the_building_the_field_is_the_profile() {
    let w = kordi(30.0);
    let p = BoundaryLayer::open_country(6.76).unwrap();
    for pos in [
        DVec3::new(-30.0, 5.0, 0.0),
        DVec3::new(10.0, 40.0, 0.0),
        DVec3::new(20.0, 5.0, 60.0),
    ] {
        // the profile exactly, up to the precomputed reciprocals (a few ulp)
        let (a, b) = (w.velocity(pos, 0.0), p.velocity(pos, 0.0));
        assert!(
            (a - b).length() <= 1e-15 * b.length() && a.y == 0.0 && a.z == 0.0,
            "{pos}: {a} {b}"
        );
    }
    // the deficit decays as x^(−2/3): 1 % of the profile far downstream
    let far = w.velocity(DVec3::new(5000.0, 5.0, 0.0), 0.0).x / p.speed_ratio(5.0);
    assert!((1.0 - far) < 0.02 && far < 1.0, "{far}");
}

#[test]
fn continuous_across_zone_boundaries_sampled_densely() {
    // walk lines through every kink at steps of 1 mm: the factor never jumps by more
    // than its largest slope allows (2e-2 per mm; the zone jumps PRIME would have are 0.1–0.7)
    for dir in [0.0, 30.0, 60.0] {
        let w = kordi(dir);
        let lines: [(DVec3, DVec3); 4] = [
            (DVec3::new(-10.0, 7.5, 0.0), DVec3::X),
            (DVec3::new(-10.0, 2.0, 3.0), DVec3::X),
            (DVec3::new(2.0, 0.01, 0.0), DVec3::Y),
            (DVec3::new(12.0, 4.0, -20.0), DVec3::Z),
        ];
        for (start, dir_v) in lines {
            let mut last = w.speed_factor(start);
            for k in 1..60_000 {
                let f = w.speed_factor(start + dir_v * (k as f64 * 1e-3));
                assert!((f - last).abs() < 2e-2, "jump {last} -> {f} at {k} on {start}");
                last = f;
            }
        }
    }
}

#[test]
fn mirror_symmetry_in_z() {
    let (a, b) = (kordi(30.0), kordi(-30.0));
    for k in 0..500 {
        let p = DVec3::new(-10.0 + 0.17 * k as f64, 0.3 + 0.031 * k as f64, -12.0 + 0.05 * k as f64);
        let m = DVec3::new(p.x, p.y, -p.z);
        let (u, v) = (a.velocity(p, 0.0), b.velocity(m, 0.0));
        assert_relative_eq!(u.x, v.x, max_relative = 1e-12);
        assert_eq!(u.z, -v.z);
    }
}

#[test]
fn zero_size_building_is_an_error() {
    let p = BoundaryLayer::open_country(6.76).unwrap();
    let g = WakeGeometry {
        centre: DVec3::ZERO,
        along_wind: 0.0,
        across_wind: 10.0,
        height: 6.0,
    };
    assert!(matches!(
        BuildingWake::new(p, g),
        Err(Error::InvalidParameter {
            name: "wake.along_wind",
            ..
        })
    ));
    let g = WakeGeometry {
        centre: DVec3::new(f64::NAN, 0.0, 0.0),
        along_wind: 9.0,
        across_wind: 10.0,
        height: 6.0,
    };
    assert!(matches!(
        BuildingWake::new(p, g),
        Err(Error::InvalidParameter {
            name: "wake.centre",
            ..
        })
    ));
}

#[test]
fn the_reversed_cavity_of_a_cube_is_the_measured_reversal_by_hand() {
    // a 10 m cube: L_R = 1.8 H/1.24 = 1.4516 H; on the centre line at z = 0.1 H the cavity
    // reaches d_n = L_R √(1 − 0.01); F(t) = 6.75 t (1 − t)², t = d/d_n — against Snyder &
    // Lawson's (1994) −0.13/−0.21/−0.25/−0.12 U(H) at d = 0.1/0.25/0.5/1.0 H, at a peak of 0.25
    let h = 10.0;
    let w = cube_wake(h);
    let dn = 1.8 * h / 1.24 * 0.99f64.sqrt();
    let measured = [(0.1, -0.13), (0.25, -0.21), (0.5, -0.25), (1.0, -0.12)];
    for (d, m) in measured {
        let t: f64 = d * h / dn;
        let f = 6.75 * t * (1.0 - t).powi(2);
        let shape = w.cavity_reversal(DVec3::new(0.5 * h + d * h, 0.1 * h, 0.0));
        assert_relative_eq!(shape, f, max_relative = 1e-12);
        // within 0.03 U(H) of the measurement at a peak of 0.25
        assert!((-0.25 * shape - m).abs() < 0.03, "d = {d} H: {} vs {m}", -0.25 * shape);
    }
    // the peak at t = 1/3 is 1; the lateral factor √(1 − |y|/(W/2)) and the shorter cavity
    // off the centre line: at y = W/4, d_n = L_R √(1 − 1/4)(√(1 − 0.01))
    let peak = w.cavity_reversal(DVec3::new(0.5 * h + dn / 3.0, 0.1 * h, 0.0));
    assert_relative_eq!(peak, 1.0, max_relative = 1e-12);
    let dn_side = 1.8 * h / 1.24 * (0.75f64 * 0.99).sqrt();
    let side = w.cavity_reversal(DVec3::new(0.5 * h + dn_side / 3.0, 0.1 * h, 0.25 * h));
    assert_relative_eq!(side, 0.5f64.sqrt(), max_relative = 1e-12);
    // nothing upwind of the lee face, above H, beyond the half-width or past d_n
    for p in [
        DVec3::new(0.4 * h, 0.1 * h, 0.0),
        DVec3::new(0.6 * h, 1.01 * h, 0.0),
        DVec3::new(0.6 * h, 0.1 * h, 0.51 * h),
        DVec3::new(0.5 * h + 1.01 * dn, 0.1 * h, 0.0),
    ] {
        assert_eq!(w.cavity_reversal(p), 0.0, "{p}");
    }
    // continuous through the cavity's end (0 on its surface), the replacement weight too
    let (b, near) = w.cavity(DVec3::new(0.5 * h + 0.999 * dn, 0.1 * h, 0.0));
    assert!(near > 0.0 && near < 1e-5, "{near}");
    assert_relative_eq!(b, 1.0 - 0.999f64 * 0.999, max_relative = 1e-9);
    // ramped in over 0.1 R = 1 m behind the leeward face
    let (b_near, _) = w.cavity(DVec3::new(0.5 * h + 0.25, 0.1 * h, 0.0));
    let t: f64 = 0.25 / dn;
    assert_relative_eq!(b_near, 0.25 * (1.0 - t * t), max_relative = 1e-9);
    assert_relative_eq!(
        w.cavity(DVec3::new(0.5 * h + 0.2 * dn, 0.1 * h, 0.0)).0,
        1.0 - 0.04,
        max_relative = 1e-12
    );
}

#[test]
fn a_street_canyon_by_hand() {
    // a 10 m cube and a second one 8 m behind its lee face (inside L_R = 14.5 m), across the
    // wind covering it: a canyon of spacing 8 m; moved 6 m aside (covering 40 %), or 20 m
    // behind (beyond L_R), none
    let h = 10.0;
    let cube = |x: f64, z: f64| cube(h, x, z);
    let w = cube_wake(h);
    assert_eq!(w.canyon_spacing(&cube(18.0, 0.0)), Some(8.0));
    assert_eq!(w.canyon_spacing(&cube(18.0, 6.0)), None);
    assert_eq!(w.canyon_spacing(&cube(30.0, 0.0)), None);
    assert_eq!(w.canyon_spacing(&cube(-18.0, 0.0)), None);
    // the parabola 4 t (1 − t) along the gap, × (1 − (z/H)²) × √(1 − |y|/(W/2)); the weight
    // (1 − (z/H)²)(1 − (y/(W/2))²) min(1, 8 t (1 − t))
    let s = 8.0;
    for (d, z, y) in [(4.0, 1.0, 0.0), (2.0, 5.0, 2.5), (0.5, 2.0, -1.0), (7.9, 9.0, 4.0)] {
        let t: f64 = d / s;
        let (rz, ry): (f64, f64) = (z / h, f64::abs(y) / (0.5 * h));
        let shape = 4.0 * t * (1.0 - t) * (1.0 - rz * rz) * (1.0 - ry).sqrt();
        let b = (1.0 - rz * rz) * (1.0 - ry * ry) * (8.0 * t * (1.0 - t)).min(1.0);
        let (wb, ws) = w.canyon(DVec3::new(0.5 * h + d, z, y), s);
        assert_relative_eq!(ws, shape, max_relative = 1e-12);
        assert_relative_eq!(wb, b, max_relative = 1e-12);
    }
    // nothing in or beyond the next building, above H or aside
    for p in [
        DVec3::new(0.5 * h + 8.0, 1.0, 0.0),
        DVec3::new(0.5 * h + 4.0, 10.0, 0.0),
        DVec3::new(0.5 * h + 4.0, 1.0, 5.0),
        DVec3::new(0.4 * h, 1.0, 0.0),
    ] {
        assert_eq!(w.canyon(p, s), (0.0, 0.0), "{p}");
    }
}

#[test]
fn speed_factor_and_slope_together_are_the_two_apart_bit_for_bit() {
    // upwind, over the roof, in the cavity (z ≤ z_c), in the far wake, beside it (the taper),
    // above the wake's height and at a NaN position; each region must be sampled
    let same = |w: &BuildingWake, p: DVec3| {
        let (f, s) = w.speed_factor_and_slope(p);
        assert_eq!(f.to_bits(), w.speed_factor(p).to_bits(), "{p}");
        assert_eq!(s.to_bits(), w.streamline_slope(p).to_bits(), "{p}");
    };
    for w in [kordi(0.0), kordi(30.0), cube_wake(10.0)] {
        let (mut cavity, mut far, mut beside, mut above) = (0, 0, 0, 0);
        let (l, r) = (w.geometry.along_wind, w.scales.r);
        for i in 0..40 {
            for j in 0..30 {
                for k in 0..9 {
                    let p = DVec3::new(
                        -12.0 + 2.0 * f64::from(i),
                        0.8 * f64::from(j),
                        -8.0 + 2.0 * f64::from(k),
                    );
                    same(&w, p);
                    let x = p.x - w.scales.upwind_x;
                    if x <= 0.0 {
                        continue;
                    }
                    let (z, y) = (p.y - w.geometry.centre.y, (p.z - w.geometry.centre.z).abs());
                    let zc = w.cavity_top(x);
                    let hw = w.wake_height(x, zc);
                    if z >= hw {
                        above += 1;
                    } else if y > 0.5 * w.geometry.across_wind && y < 0.5 * w.geometry.across_wind + r / 3.0 {
                        beside += 1;
                    } else if x > l && z <= zc {
                        cavity += 1;
                    } else if x > l + w.scales.cavity_length {
                        far += 1;
                    }
                }
            }
        }
        assert!(
            cavity > 5 && far > 50 && beside > 20 && above > 50,
            "{cavity} {far} {beside} {above}"
        );
        same(&w, DVec3::new(f64::NAN, 3.0, 0.0));
        same(&w, DVec3::new(5.0, f64::NAN, 0.0));
    }
}
