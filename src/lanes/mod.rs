//! Lane arithmetic: the flight loop's right-hand side written once, for one flight (`f64`)
//! or two flights side by side ([`F2`], the two lanes of an SSE2 register).
//!
//! Every [`Lane`] operation is, lane by lane, the IEEE-754 operation the scalar code performs
//! (no fused multiply-add, no reassociation), and every branch of the scalar code becomes a
//! lane select that picks exactly the value the branch would have computed. A flight flown
//! in a lane of [`F2`] therefore gives the same bits as the same flight flown alone; the
//! Monte Carlo engine relies on it (tested bit for bit).
//!
//! The point of two lanes is the divider: a derivative needs nine divisions and square
//! roots, and on x86-64 a two-lane `divpd`/`sqrtpd` costs what a scalar one costs.

use crate::elementary::{atan2_first_quadrant, div2, exp2, ATAN_Q, EXP_FAST, TAN_PI_8};
use std::f64::consts::FRAC_PI_4;
use std::ops::{Add, Div, Mul, Neg, Sub};

mod vector;
pub(crate) use vector::{LaneState, Q4, V3};

/// A number type the right-hand side can be written in: `f64` (one flight) or [`F2`] (two).
pub(crate) trait Lane:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    /// Per-lane truth value of a comparison.
    type Mask: Copy;
    /// Every lane `v`.
    fn splat(v: f64) -> Self;
    /// |x| (sign bit cleared).
    fn abs(self) -> Self;
    /// √x (IEEE).
    fn sqrt(self) -> Self;
    /// `f64::min(self, other)` for an `other` that is not NaN.
    fn min(self, other: Self) -> Self;
    /// self > other.
    fn gt(self, other: Self) -> Self::Mask;
    /// Both masks.
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// `if mask { a } else { b }`, lane by lane.
    fn select(mask: Self::Mask, a: Self, b: Self) -> Self;
    /// `if mask { a() } else { b() }` for a value made of lanes: `f64` evaluates only the
    /// chosen closure (a branch), [`F2`] evaluates both and selects lane by lane.
    fn pick<R: Pick<Self>>(mask: Self::Mask, a: impl FnOnce() -> R, b: impl FnOnce() -> R) -> R;
    /// [`crate::aero::sgn`]: 1, −1 or 0 (NaN → 0).
    fn sgn(self) -> Self;
    /// [`atan2_first_quadrant`] lane by lane.
    fn atan2_first_quadrant(a: Self, b: Self) -> Self;
    /// (a₀/b₀, a₁/b₁) ([`div2`] for `f64`).
    fn div_pair(a0: Self, b0: Self, a1: Self, b1: Self) -> (Self, Self);
    /// (e^x₀, e^x₁) as [`exp2`] computes them for each flight.
    fn exp_pair(x0: Self, x1: Self) -> (Self, Self);
    /// C_N and h of `model` at (ε, γ, AR), lane by lane.
    fn coefficients<C: crate::aero::CoefficientModel + ?Sized>(
        model: &C,
        epsilon: Self,
        gamma: Self,
        aspect_ratio: Self,
    ) -> (Self, Self);
}

impl Lane for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        f64::min(self, other)
    }
    #[inline(always)]
    fn gt(self, other: Self) -> bool {
        self > other
    }
    #[inline(always)]
    fn and(a: bool, b: bool) -> bool {
        a && b
    }
    #[inline(always)]
    fn select(mask: bool, a: Self, b: Self) -> Self {
        if mask {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn pick<R: Pick<Self>>(mask: bool, a: impl FnOnce() -> R, b: impl FnOnce() -> R) -> R {
        if mask {
            a()
        } else {
            b()
        }
    }
    #[inline(always)]
    fn sgn(self) -> Self {
        crate::aero::sgn(self)
    }
    #[inline(always)]
    fn atan2_first_quadrant(a: Self, b: Self) -> Self {
        atan2_first_quadrant(a, b)
    }
    #[inline(always)]
    fn div_pair(a0: Self, b0: Self, a1: Self, b1: Self) -> (Self, Self) {
        div2(a0, b0, a1, b1)
    }
    #[inline(always)]
    fn exp_pair(x0: Self, x1: Self) -> (Self, Self) {
        exp2(x0, x1)
    }
    #[inline(always)]
    fn coefficients<C: crate::aero::CoefficientModel + ?Sized>(
        model: &C,
        epsilon: Self,
        gamma: Self,
        aspect_ratio: Self,
    ) -> (Self, Self) {
        let c = model.coefficients(epsilon, gamma, aspect_ratio);
        (c.normal, c.centre_of_pressure)
    }
}

/// A value made of lanes that [`Lane::pick`] can choose between.
pub(crate) trait Pick<T: Lane> {
    /// Lane-wise `if mask { a } else { b }`.
    fn choose(mask: T::Mask, a: Self, b: Self) -> Self;
}

impl<T: Lane> Pick<T> for T {
    #[inline(always)]
    fn choose(mask: T::Mask, a: Self, b: Self) -> Self {
        T::select(mask, a, b)
    }
}

impl<T: Lane> Pick<T> for (T, T, T) {
    #[inline(always)]
    fn choose(mask: T::Mask, a: Self, b: Self) -> Self {
        (
            T::select(mask, a.0, b.0),
            T::select(mask, a.1, b.1),
            T::select(mask, a.2, b.2),
        )
    }
}

impl<T: Lane> Pick<T> for V3<T> {
    #[inline(always)]
    fn choose(mask: T::Mask, a: Self, b: Self) -> Self {
        V3::select(mask, a, b)
    }
}

/// atan(u) + `base` for |u| ≤ tan(π/8): u + u z Q(z), z = u², Q by Estrin's scheme (the
/// tail of [`atan2_first_quadrant`], shared by both lane types).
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
    base + (u + (u * z) * poly)
}

/// Two f64 lanes. On x86-64 one SSE2 register; elsewhere two scalars with the same
/// per-lane arithmetic.
#[derive(Clone, Copy, Debug)]
pub(crate) struct F2(imp::V);

/// A mask of two lanes (all bits set = true).
#[derive(Clone, Copy, Debug)]
pub(crate) struct M2(imp::V);

impl F2 {
    /// (lane 0, lane 1).
    #[inline(always)]
    pub(crate) fn new(a: f64, b: f64) -> Self {
        F2(imp::new(a, b))
    }
    /// [lane 0, lane 1].
    #[inline(always)]
    pub(crate) fn to_array(self) -> [f64; 2] {
        imp::to_array(self.0)
    }
}

/// The arithmetic operators of [`F2`], lane by lane.
macro_rules! f2_operators {
    ($($trait:ident $method:ident),*) => {$(
        impl $trait for F2 {
            type Output = F2;
            #[inline(always)]
            fn $method(self, o: F2) -> F2 {
                F2(imp::$method(self.0, o.0))
            }
        }
    )*};
}
f2_operators!(Add add, Sub sub, Mul mul, Div div);

impl Neg for F2 {
    type Output = F2;
    #[inline(always)]
    fn neg(self) -> F2 {
        F2(imp::xor(self.0, imp::splat(-0.0)))
    }
}

impl Lane for F2 {
    type Mask = M2;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        F2(imp::splat(v))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        F2(imp::andnot(imp::splat(-0.0), self.0))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F2(imp::sqrt(self.0))
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        // minpd returns its second operand when either is NaN, as f64::min does for a
        // non-NaN `other`
        F2(imp::min(self.0, other.0))
    }
    #[inline(always)]
    fn gt(self, other: Self) -> M2 {
        M2(imp::gt(self.0, other.0))
    }
    #[inline(always)]
    fn and(a: M2, b: M2) -> M2 {
        M2(imp::and(a.0, b.0))
    }
    #[inline(always)]
    fn select(mask: M2, a: Self, b: Self) -> Self {
        F2(imp::or(imp::and(mask.0, a.0), imp::andnot(mask.0, b.0)))
    }
    #[inline(always)]
    fn pick<R: Pick<Self>>(mask: M2, a: impl FnOnce() -> R, b: impl FnOnce() -> R) -> R {
        R::choose(mask, a(), b())
    }
    #[inline(always)]
    fn sgn(self) -> Self {
        let zero = F2::splat(0.0);
        F2::select(
            self.gt(zero),
            F2::splat(1.0),
            F2::select(zero.gt(self), F2::splat(-1.0), zero),
        )
    }
    /// The scalar function's sectors as selects: each lane divides the numerator and
    /// denominator its branch would have chosen.
    #[inline(always)]
    fn atan2_first_quadrant(a: Self, b: Self) -> Self {
        let t = F2::splat(TAN_PI_8);
        let low = M2(imp::le(a.0, (b * t).0)); // θ ≤ π/8
        let high = M2(imp::le(b.0, (a * t).0)); // θ ≥ 3π/8
        let num = F2::select(low, a, F2::select(high, -b, a - b));
        let den = F2::select(low, b, F2::select(high, a, a + b));
        let base = F2::select(
            low,
            F2::splat(0.0),
            F2::select(high, F2::splat(2.0 * FRAC_PI_4), F2::splat(FRAC_PI_4)),
        );
        atan_reduced(num / den, base)
    }
    #[inline(always)]
    fn div_pair(a0: Self, b0: Self, a1: Self, b1: Self) -> (Self, Self) {
        (a0 / b0, a1 / b1)
    }
    /// Flight j takes the fast path iff both of its arguments do in [`exp2`].
    #[inline(always)]
    fn exp_pair(x0: Self, x1: Self) -> (Self, Self) {
        let limit = F2::splat(EXP_FAST);
        let fast = imp::all(imp::and(imp::le(x0.abs().0, limit.0), imp::le(x1.abs().0, limit.0)));
        if fast {
            (F2(imp::exp_fast(x0.0)), F2(imp::exp_fast(x1.0)))
        } else {
            let ([a0, a1], [b0, b1]) = (x0.to_array(), x1.to_array());
            let (e0, f0) = exp2(a0, b0);
            let (e1, f1) = exp2(a1, b1);
            (F2::new(e0, e1), F2::new(f0, f1))
        }
    }
    #[inline(always)]
    fn coefficients<C: crate::aero::CoefficientModel + ?Sized>(
        model: &C,
        epsilon: Self,
        gamma: Self,
        aspect_ratio: Self,
    ) -> (Self, Self) {
        let [c0, c1] = model.coefficients_pair(epsilon.to_array(), gamma.to_array(), aspect_ratio.to_array());
        (
            F2::new(c0.normal, c1.normal),
            F2::new(c0.centre_of_pressure, c1.centre_of_pressure),
        )
    }
}

#[cfg(target_arch = "x86_64")]
mod imp {
    //! SSE2 (part of the x86-64 baseline): every intrinsic below is always available and
    //! only computes on values in registers, so each `unsafe` block is sound.
    use std::arch::x86_64::*;
    pub(super) type V = __m128d;

    macro_rules! sse2 {
        ($($name:ident($($a:ident),*) => $f:ident;)*) => {$(
            #[inline(always)]
            pub(super) fn $name($($a: V),*) -> V {
                // SAFETY: SSE2 is part of the x86-64 baseline (see the module docs).
                unsafe { $f($($a),*) }
            }
        )*};
    }
    sse2! {
        add(a, b) => _mm_add_pd;
        sub(a, b) => _mm_sub_pd;
        mul(a, b) => _mm_mul_pd;
        div(a, b) => _mm_div_pd;
        sqrt(a) => _mm_sqrt_pd;
        min(a, b) => _mm_min_pd;
        gt(a, b) => _mm_cmpgt_pd;
        le(a, b) => _mm_cmple_pd;
        and(a, b) => _mm_and_pd;
        andnot(a, b) => _mm_andnot_pd;
        or(a, b) => _mm_or_pd;
        xor(a, b) => _mm_xor_pd;
    }
    #[inline(always)]
    pub(super) fn new(a: f64, b: f64) -> V {
        // SAFETY: SSE2 baseline.
        unsafe { _mm_set_pd(b, a) }
    }
    #[inline(always)]
    pub(super) fn splat(v: f64) -> V {
        // SAFETY: SSE2 baseline.
        unsafe { _mm_set1_pd(v) }
    }
    #[inline(always)]
    pub(super) fn to_array(v: V) -> [f64; 2] {
        // SAFETY: SSE2 baseline.
        unsafe { [_mm_cvtsd_f64(v), _mm_cvtsd_f64(_mm_unpackhi_pd(v, v))] }
    }
    #[inline(always)]
    pub(super) fn all(m: V) -> bool {
        // SAFETY: SSE2 baseline.
        unsafe { _mm_movemask_pd(m) == 3 }
    }
    #[inline(always)]
    pub(super) fn exp_fast(x: V) -> V {
        crate::elementary::exp_fast_m128(x)
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod imp {
    //! Two scalars, the same per-lane operations.
    pub(super) type V = [f64; 2];
    const T: u64 = u64::MAX;

    macro_rules! lanewise {
        ($($name:ident($($a:ident),*) => $e:expr;)*) => {$(
            #[inline(always)]
            pub(super) fn $name($($a: V),*) -> V {
                [0, 1].map(|i| { $(let $a = $a[i];)* $e })
            }
        )*};
    }
    fn bits(f: impl Fn(u64, u64) -> u64, a: f64, b: f64) -> f64 {
        f64::from_bits(f(a.to_bits(), b.to_bits()))
    }
    fn flag(c: bool) -> f64 {
        f64::from_bits(if c { T } else { 0 })
    }
    lanewise! {
        add(a, b) => a + b;
        sub(a, b) => a - b;
        mul(a, b) => a * b;
        div(a, b) => a / b;
        sqrt(a) => a.sqrt();
        min(a, b) => if a < b { a } else { b };
        gt(a, b) => flag(a > b);
        le(a, b) => flag(a <= b);
        and(a, b) => bits(|x, y| x & y, a, b);
        andnot(a, b) => bits(|x, y| !x & y, a, b);
        or(a, b) => bits(|x, y| x | y, a, b);
        xor(a, b) => bits(|x, y| x ^ y, a, b);
    }
    pub(super) fn new(a: f64, b: f64) -> V {
        [a, b]
    }
    pub(super) fn splat(v: f64) -> V {
        [v, v]
    }
    pub(super) fn to_array(v: V) -> [f64; 2] {
        v
    }
    pub(super) fn all(m: V) -> bool {
        m.iter().all(|x| x.to_bits() == T)
    }
    pub(super) fn exp_fast(x: V) -> V {
        x.map(crate::elementary::exp_lane)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    const SPECIAL: [f64; 12] = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.4,
        1e-300,
        -3.5e12,
        f64::MIN_POSITIVE,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        -f64::NAN,
    ];

    /// Random finite values over many magnitudes, then the special ones.
    fn values() -> Vec<f64> {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(41);
        let mut v: Vec<f64> = (0..4000)
            .map(|_| (rng.random::<f64>() - 0.5) * 10f64.powi(rng.random_range(-12..12)))
            .collect();
        v.extend(SPECIAL);
        v
    }

    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    /// Every two-lane operation gives, in each lane, what the f64 operation gives, and the
    /// other lane does not leak into it.
    #[test]
    fn each_lane_is_the_scalar_operation() {
        let v = values();
        let mut rng = rand_pcg::Pcg64::seed_from_u64(42);
        for (k, &a) in v.iter().enumerate() {
            let b = v[rng.random_range(0..v.len())];
            let other = v[(k * 7 + 3) % v.len()];
            for lane in 0..2 {
                let pack = |x: f64| {
                    if lane == 0 {
                        F2::new(x, other)
                    } else {
                        F2::new(other, x)
                    }
                };
                let get = |x: F2| x.to_array()[lane];
                let (pa, pb) = (pack(a), pack(b));
                let ok = |got: F2, want: f64, what: &str| {
                    assert!(
                        same(get(got), want),
                        "{what}({a}, {b}) lane {lane}: {} vs {want}",
                        get(got)
                    )
                };
                ok(pa + pb, a + b, "add");
                ok(pa - pb, a - b, "sub");
                ok(pa * pb, a * b, "mul");
                ok(pa / pb, a / b, "div");
                ok(-pa, -a, "neg");
                ok(pa.abs(), a.abs(), "abs");
                ok(pa.sqrt(), a.sqrt(), "sqrt");
                ok(pa.sgn(), crate::aero::sgn(a), "sgn");
                if !b.is_nan() {
                    ok(pa.min(pb), a.min(b), "min");
                }
                ok(F2::select(pa.gt(pb), pa, pb), if a > b { a } else { b }, "select(gt)");
                let (m, n) = (F2::and(pa.gt(pb), pb.gt(pa)), a > b && b > a);
                ok(F2::select(m, pa, pb), if n { a } else { b }, "and");
                if a >= 0.0 && b >= 0.0 {
                    ok(F2::atan2_first_quadrant(pa, pb), atan2_first_quadrant(a, b), "atan2");
                }
            }
        }
    }

    /// Each flight takes exp2's fast path or its fallback on its own arguments.
    #[test]
    fn exponential_pairs_fall_back_per_flight() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(43);
        let mut x: Vec<f64> = (0..2000).map(|_| rng.random_range(-20.0..0.0)).collect();
        x.extend([-708.0, 708.0, -708.5, -800.0, 710.0, f64::NAN, 0.0, -0.0]);
        for k in 0..x.len() {
            let (a0, b0) = (x[k], x[(k + 1) % x.len()]);
            let (a1, b1) = (x[(k * 13 + 5) % x.len()], x[(k * 3 + 2) % x.len()]);
            let (e, f) = F2::exp_pair(F2::new(a0, a1), F2::new(b0, b1));
            let (want0, want1) = (exp2(a0, b0), exp2(a1, b1));
            let (e, f) = (e.to_array(), f.to_array());
            assert!(same(e[0], want0.0) && same(f[0], want0.1), "flight 0: {a0} {b0}");
            assert!(same(e[1], want1.0) && same(f[1], want1.1), "flight 1: {a1} {b1}");
        }
    }
}
