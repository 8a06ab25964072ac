//! Elementary functions written out in IEEE-754 arithmetic for the flight loop.
//!
//! [`atan2_first_quadrant`] replaces the platform `atan` for the angle of attack ε and the
//! tilt γ: it is inlined into the derivative (no call, no register spills), shorter in
//! latency than the libm routine, and made of additions, multiplications and one division
//! only, so its results are the same on every platform that follows IEEE-754 double
//! precision with round-to-nearest (no fused multiply-add is used). [`div2`] does two
//! independent divisions in one two-lane instruction: the divider is the resource the
//! flight loop competes for most.

use std::f64::consts::FRAC_PI_4;

/// tan(π/8) = √2 − 1, the sector boundary of the argument reduction.
const TAN_PI_8: f64 = std::f64::consts::SQRT_2 - 1.0;

/// Q(z) ≈ (atan(√z)/√z − 1)/z on 0 ≤ z ≤ tan²(π/8), coefficients of z⁰…z¹⁰, from a
/// Chebyshev fit in 60-digit arithmetic (mpmath `chebyfit`, 11 terms); the fit's error in
/// u z Q(u²) is below 5e-18 |u|.
const ATAN_Q: [f64; 11] = [
    -0.3333333333333333,
    0.1999999999999552,
    -0.14285714284666542,
    0.11111111015256361,
    -0.09090904578123873,
    0.07692183190825433,
    -0.06664511447372731,
    0.058581489127221394,
    -0.0508544973752125,
    0.03923165828348216,
    -0.019176887104237525,
];

/// atan2(a, b) for a ≥ 0, b ≥ 0, not both zero: the angle in [0, π/2] whose tangent is a/b.
///
/// The quadrant is split at π/8 and 3π/8; inside each sector the angle is θ₀ + atan(u) with
/// u = a/b, (a − b)/(a + b) or −b/a (|u| ≤ tan(π/8)), and atan(u) = u + u z Q(z), z = u²,
/// with Q evaluated by Estrin's scheme. Maximum error about 1.5 ulp (tested against
/// `f64::atan2` on a dense grid and at random points). NaN in, NaN out.
#[inline(always)]
pub(crate) fn atan2_first_quadrant(a: f64, b: f64) -> f64 {
    let low = a <= b * TAN_PI_8; // θ ≤ π/8
    let high = b <= a * TAN_PI_8; // θ ≥ 3π/8
    let (num, den, base) = if low {
        (a, b, 0.0)
    } else if high {
        (-b, a, 2.0 * FRAC_PI_4)
    } else {
        (a - b, a + b, FRAC_PI_4)
    };
    let u = num / den;
    let z = u * u;
    let z2 = z * z;
    let z4 = z2 * z2;
    let z8 = z4 * z4;
    let c = &ATAN_Q;
    let p0 = c[0] + c[1] * z;
    let p1 = c[2] + c[3] * z;
    let p2 = c[4] + c[5] * z;
    let p3 = c[6] + c[7] * z;
    let p4 = c[8] + c[9] * z;
    let q0 = p0 + p1 * z2;
    let q1 = p2 + p3 * z2;
    let q2 = p4 + c[10] * z2;
    let poly = (q0 + q1 * z4) + q2 * z8;
    base + (u + (u * z) * poly)
}

/// (a₀/b₀, a₁/b₁). On x86-64 one two-lane SSE2 division (`divpd`), elsewhere two scalar
/// divisions. Each lane is an IEEE-754 division, so the results are those of the scalar
/// divisions bit for bit on every platform; on x86-64 the divider, the resource the flight
/// loop competes for most, is used once instead of twice.
#[inline(always)]
pub(crate) fn div2(a0: f64, b0: f64, a1: f64, b1: f64) -> (f64, f64) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_cvtsd_f64, _mm_div_pd, _mm_set_pd, _mm_unpackhi_pd};
        // SAFETY: SSE2 is part of the x86-64 baseline, so these intrinsics are always
        // available; they only move and divide values in registers.
        unsafe {
            let q = _mm_div_pd(_mm_set_pd(a1, a0), _mm_set_pd(b1, b0));
            (_mm_cvtsd_f64(q), _mm_cvtsd_f64(_mm_unpackhi_pd(q, q)))
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        (a0 / b0, a1 / b1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use std::f64::consts::FRAC_PI_2;

    /// Distance in units in the last place between two finite non-negative doubles.
    fn ulps(a: f64, b: f64) -> u64 {
        a.to_bits().abs_diff(b.to_bits())
    }

    #[test]
    fn hand_values_and_limits() {
        assert_eq!(atan2_first_quadrant(0.0, 1.0), 0.0);
        assert_eq!(atan2_first_quadrant(1.0, 0.0), FRAC_PI_2);
        assert_eq!(atan2_first_quadrant(5.0, 0.0), FRAC_PI_2);
        assert!(ulps(atan2_first_quadrant(1.0, 1.0), FRAC_PI_4) <= 1);
        // atan(1/√3) = π/6, atan(√3) = π/3, atan(tan(π/8)) = π/8
        let r3 = 3f64.sqrt();
        assert!((atan2_first_quadrant(1.0, r3) - std::f64::consts::FRAC_PI_6).abs() < 2e-16);
        assert!((atan2_first_quadrant(r3, 1.0) - std::f64::consts::FRAC_PI_3).abs() < 4e-16);
        assert!((atan2_first_quadrant(TAN_PI_8, 1.0) - std::f64::consts::FRAC_PI_8).abs() < 2e-16);
        // small angles: atan(x) = x − x³/3 to rounding
        for x in [1e-300, 1e-20, 1e-8, 1e-4] {
            let want = x - x * x * x / 3.0;
            assert!(ulps(atan2_first_quadrant(x, 1.0), want) <= 1, "{x}");
        }
        assert!(atan2_first_quadrant(f64::NAN, 1.0).is_nan());
        assert!(atan2_first_quadrant(1.0, f64::NAN).is_nan());
    }

    #[test]
    fn div2_is_two_scalar_divisions_bit_for_bit() {
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(9);
        let special = [
            0.0,
            -0.0,
            1.0,
            -3.5,
            f64::MIN_POSITIVE,
            1e-310,
            1e300,
            f64::INFINITY,
            f64::NAN,
        ];
        let mut pairs: Vec<(f64, f64)> = special
            .iter()
            .flat_map(|&a| special.iter().map(move |&b| (a, b)))
            .collect();
        for _ in 0..10_000 {
            let a = (rng.random::<f64>() - 0.5) * 10f64.powi(rng.random_range(-300..300));
            let b = (rng.random::<f64>() - 0.5) * 10f64.powi(rng.random_range(-300..300));
            pairs.push((a, b));
        }
        for w in pairs.windows(2) {
            let ((a0, b0), (a1, b1)) = (w[0], w[1]);
            let (q0, q1) = div2(a0, b0, a1, b1);
            assert_eq!(q0.to_bits(), (a0 / b0).to_bits(), "{a0} / {b0}");
            assert_eq!(q1.to_bits(), (a1 / b1).to_bits(), "{a1} / {b1}");
        }
    }

    #[test]
    fn within_two_ulp_of_libm_everywhere() {
        // Dense sweep of the angle through all three sectors and their boundaries, plus random
        // magnitudes over many binades; libm's atan2 is itself within 1 ulp.
        let mut worst = 0;
        for i in 0..=200_000 {
            let t = i as f64 / 200_000.0 * FRAC_PI_2;
            let (a, b) = (t.sin(), t.cos());
            let (a, b) = (a.max(0.0), b.max(0.0));
            worst = worst.max(ulps(atan2_first_quadrant(a, b), a.atan2(b)));
        }
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(7);
        for _ in 0..200_000 {
            let a = rng.random::<f64>() * 10f64.powi(rng.random_range(-6..6));
            let b = rng.random::<f64>() * 10f64.powi(rng.random_range(-6..6));
            worst = worst.max(ulps(atan2_first_quadrant(a, b), a.atan2(b)));
        }
        assert!(worst <= 2, "worst {worst} ulp");
    }
}
