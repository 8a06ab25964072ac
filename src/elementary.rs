//! Elementary functions written out in IEEE-754 arithmetic for the flight loop.
//!
//! [`atan2_first_quadrant`] replaces the platform `atan` for the angle of attack ε and the
//! tilt γ, and [`exp2`] the platform `exp` in the analytic C_N (both exponentials at once, in
//! the two lanes of an SSE2 register). They are inlined into the derivative (no call, no
//! register spills around it) and made of additions, multiplications, one division (atan)
//! and exact bit operations (exp) only, so their results are the same on every platform that
//! follows IEEE-754 double precision with round-to-nearest (no fused multiply-add is used).
//! [`div2`] does two independent divisions in one two-lane instruction: the divider is the
//! resource the flight loop competes for most.
//!
//! The polynomial coefficients come from Chebyshev fits computed once in 60-digit
//! arithmetic (mpmath); the tests compare every function with libm, not with itself.

use crate::lanes::F2;
use std::f64::consts::FRAC_PI_4;

/// tan(π/8) = √2 − 1, the sector boundary of the argument reduction.
pub(crate) const TAN_PI_8: f64 = std::f64::consts::SQRT_2 - 1.0;

/// Q(z) ≈ (atan(√z)/√z − 1)/z on 0 ≤ z ≤ tan²(π/8), coefficients of z⁰…z¹⁰, from a
/// Chebyshev fit in 60-digit arithmetic (mpmath `chebyfit`, 11 terms); the fit's error in
/// u z Q(u²) is below 5e-18 |u|.
pub(crate) const ATAN_Q: [f64; 11] = [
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
/// with Q evaluated by Estrin's scheme. Within 2 ulp of `f64::atan2` (tested on a dense
/// grid and at random points). NaN in, NaN out. The sector is chosen by a branch: a
/// branch-free form (sector flags as 0/1 factors) was measured slower in the flight loop.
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
    crate::lanes::atan_reduced(num / den, base)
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

/// S(r) ≈ (e^r − 1 − r)/r² on |r| ≤ ln2/2, coefficients of r⁰…r⁹, from a Chebyshev fit in
/// 60-digit arithmetic (mpmath `chebyfit`, 10 terms); the fit's error in r² S(r) is below
/// 2e-17 e^r. They are close to the Taylor coefficients 1/2!, 1/3!, …, 1/11!.
pub(crate) const EXP_S: [f64; 10] = [
    0.5000000000000001,
    0.16666666666666669,
    0.041666666666624164,
    0.008333333333330065,
    0.001388888891719689,
    0.00019841269863040675,
    2.480152132210459e-05,
    2.7557268480106926e-06,
    2.762007600563138e-07,
    2.5100375929185925e-08,
];

/// 1.5 · 2^52: adding it rounds x/ln2 to an integer held in the low mantissa bits.
pub(crate) const EXP_SHIFT: f64 = 6_755_399_441_055_744.0;
/// ln 2 in two parts; n · LN2_HI is exact for |n| < 2^21.
pub(crate) const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000);
pub(crate) const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76);
/// Arguments up to this size take the fast path (2^n stays a normal number).
pub(crate) const EXP_FAST: f64 = 708.0;

/// (e^x₀, e^x₁). For |x| ≤ 708 (every argument the analytic plate produces, −17 ≤ x ≤ 0):
/// x = n ln2 + r with n = round(x/ln2) (Cody–Waite, ln2 in two parts), e^r = 1 + r + r² S(r)
/// by Estrin's scheme, times 2^n assembled from its bits; on x86-64 both lanes in one pass
/// of two-lane SSE2 arithmetic (no call, no register spills, half the instructions of two
/// library calls), elsewhere the same operations lane by lane, so the results are the same
/// bits on every IEEE-754 platform. Maximum error about 1 ulp (tested against `f64::exp`).
/// If either argument is outside ±708 or NaN, both come from the platform's `f64::exp`.
#[inline(always)]
pub(crate) fn exp2(x0: f64, x1: f64) -> (f64, f64) {
    if !(x0.abs() <= EXP_FAST && x1.abs() <= EXP_FAST) {
        return (x0.exp(), x1.exp());
    }
    let e = crate::lanes::exp_fast(F2::new(x0, x1)).to_array();
    (e[0], e[1])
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
    fn exp2_hand_values_and_fallback() {
        assert_eq!(exp2(0.0, -0.0), (1.0, 1.0));
        let (e, two) = exp2(1.0, std::f64::consts::LN_2);
        assert!(ulps(e, std::f64::consts::E) <= 1 && ulps(two, 2.0) <= 1);
        for k in [-1, 1, 2, 10] {
            let x = k as f64 * std::f64::consts::LN_2;
            assert!((exp2(x, 0.0).0 / 2f64.powi(k) - 1.0).abs() < 3e-16, "{k}");
        }
        for x in [-708.0, -707.7, 707.7, 708.0] {
            assert!(ulps(exp2(0.0, x).1, f64::exp(x)) <= 1, "{x}");
        }
        // outside ±708, NaN and infinities: the platform exp, for both lanes
        assert_eq!(exp2(-800.0, 0.0), (0.0, 1.0));
        assert_eq!(exp2(1.0, 710.0), (1f64.exp(), f64::INFINITY));
        assert!(exp2(f64::NAN, 0.0).0.is_nan());
        assert_eq!(exp2(f64::NEG_INFINITY, 0.0).0, 0.0);
    }

    #[test]
    fn exp2_within_one_ulp_of_libm_and_lanes_independent() {
        let mut worst = 0;
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(8);
        // dense on the analytic plate's range [−17, 0], then the whole fast range
        for i in 0..=200_000 {
            let x = -17.0 * i as f64 / 200_000.0;
            let y: f64 = rng.random_range(-708.0..708.0);
            let (ex, ey) = exp2(x, y);
            worst = worst.max(ulps(ex, x.exp())).max(ulps(ey, y.exp()));
            // each lane is exactly the scalar computation, whatever the other lane holds
            assert_eq!(ex.to_bits(), crate::lanes::exp_fast(x).to_bits());
            assert_eq!(ey.to_bits(), crate::lanes::exp_fast(y).to_bits());
            assert_eq!(exp2(y, x), (ey, ex));
        }
        for _ in 0..100_000 {
            let x: f64 = rng.random_range(-1e-3..1e-3);
            worst = worst.max(ulps(exp2(x, x).0, x.exp()));
        }
        assert!(worst <= 1, "worst {worst} ulp");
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
