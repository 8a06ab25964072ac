//! Elementary functions written out in IEEE-754 arithmetic for the flight loop.
//!
//! [`atan2_first_quadrant`] replaces the platform `atan` for the angle of attack ε and the
//! tilt γ, and [`exp2`] the platform `exp` in the analytic C_N (both of its exponentials).
//! They are inlined into the derivative (no call, no
//! register spills around it) and made of additions, multiplications, one division (atan),
//! exact bit operations and one table look-up (exp) only, so their results are the same on
//! every platform that follows IEEE-754 double precision with round-to-nearest (no fused
//! multiply-add is used).
//!
//! The atan polynomial comes from a Chebyshev fit computed once in 60-digit arithmetic
//! (mpmath), the exp table from 200-bit arithmetic; the tests compare every function with
//! libm, not with itself.

use crate::lanes::{Lane, Pack};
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
    atan_reduced(num / den, base)
}

/// 1.5 · 2^52: adding it rounds a number of magnitude below 2^51 to an integer, held in the
/// low mantissa bits of the sum.
pub(crate) const EXP_SHIFT: f64 = 6_755_399_441_055_744.0;
/// 128/ln 2, rounded.
pub(crate) const EXP_N_OVER_LN2: f64 = f64::from_bits(0x4067_1547_652B_82FE);
/// ln2/128 in two parts: the high part has 36 significant bits, so m · LN2_N_HI is exact
/// for |m| < 2^17 (every m of |x| ≤ 708), and LN2_N_HI + LN2_N_LO = ln2/128 to 2^-100.
pub(crate) const LN2_N_HI: f64 = f64::from_bits(0x3F76_2E42_FEFA_0000);
pub(crate) const LN2_N_LO: f64 = f64::from_bits(0x3D0C_F79A_BC9E_3B3A);
/// 1/3!, 1/4!, 1/5!: with 1/2 the Taylor coefficients of e^r − 1 − r. On |r| ≤ ln2/256 the
/// first omitted term, r⁶/6!, is below 6e-19.
pub(crate) const EXP_TAYLOR: [f64; 3] = [1.0 / 6.0, 1.0 / 24.0, 1.0 / 120.0];

/// Arguments up to this size take the fast path (2^k stays a normal number).
pub(crate) const EXP_FAST: f64 = 708.0;

/// (e^x₀, e^x₁). For |x| ≤ 708 (every argument the analytic plate produces, −17 ≤ x ≤ 0):
/// x = m ln2/128 + r with m = round(128 x/ln2) (Cody–Waite, ln2/128 in two parts, so
/// |r| ≤ ln2/256), m = 128 k + j, and e^x = 2^k h_j (1 + t_j) e^r from [`EXP_TABLE`], with
/// e^r − 1 by its Taylor polynomial of degree 5: e^x = s + s q, s = 2^k h_j assembled from
/// the bits of h_j, q = t_j + r + r²/2 + … + r⁵/5!. The short polynomial (six terms instead
/// of the eleven that |r| ≤ ln2/2 needs) shortens the flight loop's chain of dependent
/// operations; the single rounding of s + s q keeps the error near ½ ulp. Only IEEE-754
/// operations and exact bit operations, so the results are the same bits on every IEEE-754
/// platform. Within 1 ulp of `f64::exp` (tested). If either argument is outside ±708 or
/// NaN, both come from the platform's `f64::exp`.
#[inline(always)]
pub(crate) fn exp2(x0: f64, x1: f64) -> (f64, f64) {
    if !(x0.abs() <= EXP_FAST && x1.abs() <= EXP_FAST) {
        return (x0.exp(), x1.exp());
    }
    (exp_fast(x0), exp_fast(x1))
}

/// atan(u) + `base` for |u| ≤ tan(π/8): (`base` + u) + u z Q(z), z = u², Q by Estrin's
/// scheme (the tail of [`atan2_first_quadrant`], shared by all lane types). `base` + u is
/// ready while Q is still being evaluated, which takes an addition off the chain.
#[inline(always)]
pub(crate) fn atan_reduced<T: Lane>(u: T, base: T) -> T {
    let c = |i: usize| T::splat(ATAN_Q[i]);
    let z = u * u;
    let z2 = z * z;
    let z4 = z2 * z2;
    let z8 = z4 * z4;
    let p0 = c(0) + c(1) * z;
    let p1 = c(2) + c(3) * z;
    let p2 = c(4) + c(5) * z;
    let p3 = c(6) + c(7) * z;
    let p4 = c(8) + c(9) * z;
    let q0 = p0 + p1 * z2;
    let q1 = p2 + p3 * z2;
    let q2 = p4 + c(10) * z2;
    let poly = (q0 + q1 * z4) + q2 * z8;
    (base + u) + (u * z) * poly
}

/// [`atan2_first_quadrant`] with the sectors as selects: each lane divides the numerator and
/// denominator its branch would have chosen.
#[inline(always)]
pub(crate) fn atan2_by_select<T: Lane>(a: T, b: T) -> T {
    let t = T::splat(TAN_PI_8);
    let low = a.le(b * t); // θ ≤ π/8
    let high = b.le(a * t); // θ ≥ 3π/8
    let num = T::select(low, a, T::select(high, -b, a - b));
    let den = T::select(low, b, T::select(high, a, a + b));
    let base = T::select(
        low,
        T::splat(0.0),
        T::select(high, T::splat(2.0 * FRAC_PI_4), T::splat(FRAC_PI_4)),
    );
    atan_reduced(num / den, base)
}

/// [`crate::aero::sgn`] as selects.
#[inline(always)]
pub(crate) fn sgn_by_select<T: Lane>(x: T) -> T {
    let zero = T::splat(0.0);
    T::select(x.gt(zero), T::splat(1.0), T::select(zero.gt(x), T::splat(-1.0), zero))
}

/// e^x for |x| ≤ 708, lane by lane, the fast path of [`exp2`] (see there): m = round(128 x/ln2),
/// r = x − m ln2/128, e^x = s + s q with (s, t_j) from [`Lane::exp_scale`] and
/// q = t_j + (r + r²/2 + r³/3! + r⁴/4! + r⁵/5!). Within 1 ulp.
#[inline(always)]
pub(crate) fn exp_fast<T: Lane>(x: T) -> T {
    let c = T::splat;
    let t = x * c(EXP_N_OVER_LN2) + c(EXP_SHIFT);
    let m = t - c(EXP_SHIFT);
    // x − m·LN2_N_HI is exact (Sterbenz; m·LN2_N_HI is exact for |m| < 2^17)
    let r = (x - m * c(LN2_N_HI)) - m * c(LN2_N_LO);
    let (s, tail) = T::exp_scale(t);
    let r2 = r * r;
    let r4 = r2 * r2;
    let [c3, c4, c5] = EXP_TAYLOR;
    // grouped for a short chain: r², r⁴ and the two pairs side by side
    let q = (tail + r) + (r2 * (c(0.5) + r * c(c3)) + r4 * (c(c4) + r * c(c5)));
    s + s * q
}

/// (e^x₀, e^x₁) for `N` flights, flight j taking [`exp2`]'s fast path iff both of its
/// arguments do there (and both from libm otherwise, as [`exp2`] does).
#[inline(always)]
pub(crate) fn exp_pair_by_flight<T: Pack<N>, const N: usize>(x0: T, x1: T) -> (T, T) {
    let limit = T::splat(EXP_FAST);
    if T::all(T::and(x0.abs().le(limit), x1.abs().le(limit))) {
        (exp_fast(x0), exp_fast(x1))
    } else {
        let (a, b) = (x0.unpack(), x1.unpack());
        let e: [(f64, f64); N] = std::array::from_fn(|j| exp2(a[j], b[j]));
        (T::pack(e.map(|e| e.0)), T::pack(e.map(|e| e.1)))
    }
}

/// ∛a, within 1 ulp of libm's cube root (tested on 200 000 values over 1e-300…1e300), for finite
/// normal a > 0; any other a goes to the platform `cbrt`.
///
/// Kahan's exponent-thirds first guess (the high word divided by 3 plus fdlibm's bias
/// 715 094 163, about 5 correct bits), two Halley steps t ← t (t³ + 2a)/(2t³ + a) (cubic
/// convergence: 15, 45 bits) and a Newton step t + (a/t² − t)/3. Used by the building wake, where the portable
/// `cbrt` of the Rust runtime took a fifth of a flight's time.
#[inline]
pub(crate) fn cbrt(a: f64) -> f64 {
    if !(f64::MIN_POSITIVE..f64::INFINITY).contains(&a) {
        return a.cbrt();
    }
    let hx = (a.to_bits() >> 32) as u32;
    let mut t = f64::from_bits(u64::from(hx / 3 + 715_094_163) << 32);
    for _ in 0..2 {
        let t3 = t * t * t;
        t *= (t3 + a + a) / (t3 + t3 + a);
    }
    // one Newton step from about 45 correct bits rounds the result
    t + (a / (t * t) - t) * (1.0 / 3.0)
}

#[cfg(test)]
mod tests {
    use crate::lanes::EXP_TABLE;
    #[test]
    fn cbrt_is_within_one_ulp_of_libm() {
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(0x5eed);
        let ulps = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
        let mut worst = 0;
        for _ in 0..200_000 {
            let a = 10f64.powf(rng.random_range(-300.0..300.0));
            worst = worst.max(ulps(cbrt(a), a.cbrt()));
        }
        for a in [
            1.0,
            8.0,
            27.0,
            0.001,
            1e-300,
            f64::MIN_POSITIVE,
            7.8,
            0.3767,
            1.0 + 1e-15,
        ] {
            worst = worst.max(ulps(cbrt(a), a.cbrt()));
        }
        eprintln!("cbrt: worst {worst} ulp from libm");
        assert!(worst <= 1, "{worst} ulp");
        assert_eq!(cbrt(27.0), 3.0);
        assert_eq!(cbrt(0.0), 0.0);
        assert!(cbrt(f64::NAN).is_nan());
        assert_eq!(cbrt(-8.0), -2.0);
        assert_eq!(cbrt(f64::INFINITY), f64::INFINITY);
    }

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

    /// Dekker's exact product without fused multiply-add: a b = p + e exactly.
    fn two_prod(a: f64, b: f64) -> (f64, f64) {
        let split = |x: f64| {
            let c = 134_217_729.0 * x; // 2^27 + 1
            let hi = c - (c - x);
            (hi, x - hi)
        };
        let p = a * b;
        let ((ah, al), (bh, bl)) = (split(a), split(b));
        (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
    }

    /// Row j as a double-double h_j + h_j t_j.
    fn row(j: usize) -> (f64, f64) {
        let [h, t] = EXP_TABLE[j];
        (h, h * t)
    }

    #[test]
    fn exp_table_rows_are_the_powers_of_two_to_double_double_precision() {
        for (j, &[h, t]) in EXP_TABLE.iter().enumerate() {
            // h_j is 2^(j/128) rounded (libm's exp2 is within 1 ulp), t_j is below ½ ulp
            assert!(ulps(h, (j as f64 / 128.0).exp2()) <= 1, "row {j}");
            assert!(t.abs() <= f64::EPSILON / 2.0, "row {j}: tail {t}");
            // 2^(j/128) · 2^(1/128) = 2^((j+1)/128), and 2^(127/128) · 2^(1/128) = 2, in
            // double-double arithmetic: every row is pinned by its neighbours and by 2
            let (a, b) = (row(j), row(1));
            let (p, e) = two_prod(a.0, b.0);
            let lo = e + (a.0 * b.1 + a.1 * b.0);
            let want = if j == 127 { (2.0, 0.0) } else { row(j + 1) };
            let diff = (p - want.0) + (lo - want.1);
            assert!(diff.abs() <= 1e-30 * want.0, "rows {j} and {}: {diff:e}", j + 1);
        }
        assert_eq!(EXP_TABLE[0], [1.0, 0.0]);
    }

    #[test]
    fn exp_constants_split_ln2_over_128() {
        // LN2_N_HI has at most 36 significant bits (m · LN2_N_HI exact for |m| < 2^17)
        assert_eq!(LN2_N_HI.to_bits() & ((1 << 17) - 1), 0);
        assert!(LN2_N_LO.abs() <= LN2_N_HI * 2f64.powi(-36));
        // the sum rounds to ln2/128 (a power-of-two scaling of std's LN_2)
        assert_eq!((LN2_N_HI + LN2_N_LO) * 128.0, std::f64::consts::LN_2);
        assert!((EXP_N_OVER_LN2 * std::f64::consts::LN_2 / 128.0 - 1.0).abs() <= f64::EPSILON);
        assert_eq!(EXP_TAYLOR, [1.0 / 6.0, 1.0 / 24.0, 1.0 / 120.0]);
    }

    #[test]
    fn exp_scale_is_the_table_row_times_two_to_the_k() {
        // t = m + 1.5·2^52 holds m = 128 k + j in its low bits; s must be h_j 2^k exactly
        let edges = [-130_816i64, -130_000, -4097, -129, -128, -127, -1];
        for m in edges.into_iter().chain(edges.map(|m| -m - 1)) {
            let t = m as f64 + EXP_SHIFT;
            let (k, j) = (m.div_euclid(128), m.rem_euclid(128) as usize);
            let (s, tail) = crate::lanes::exp_scale_lane(t);
            assert_eq!(s, EXP_TABLE[j][0] * 2f64.powi(k as i32), "m = {m}");
            assert_eq!(tail, EXP_TABLE[j][1], "m = {m}");
        }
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
            assert_eq!(ex.to_bits(), exp_fast(x).to_bits());
            assert_eq!(ey.to_bits(), exp_fast(y).to_bits());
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
