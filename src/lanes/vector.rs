//! 3-vectors, quaternions and rigid-body states over a [`Lane`] type, with the operations
//! of glam's `DVec3`/`DQuat` that the flight loop uses, in glam's order of operations (so
//! that `V3<f64>` gives the bits `DVec3` gives).

use super::{Lane, Pack};
use crate::state::RigidState;
use glam::{DQuat, DVec3};
use std::ops::{Add, Mul, Sub};

/// A 3-vector of lanes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct V3<T> {
    pub(crate) x: T,
    pub(crate) y: T,
    pub(crate) z: T,
}

/// A quaternion of lanes (glam's component names; w is the scalar part).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Q4<T> {
    pub(crate) x: T,
    pub(crate) y: T,
    pub(crate) z: T,
    pub(crate) w: T,
}

/// A [`RigidState`] (or its time derivative) of lanes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LaneState<T> {
    pub(crate) position: V3<T>,
    pub(crate) velocity: V3<T>,
    pub(crate) orientation: Q4<T>,
    pub(crate) angular_velocity: V3<T>,
}

impl<T: Lane> V3<T> {
    #[inline(always)]
    pub(crate) fn new(x: T, y: T, z: T) -> Self {
        Self { x, y, z }
    }
    /// Every lane of each component from a `DVec3`.
    #[inline(always)]
    pub(crate) fn splat(v: DVec3) -> Self {
        Self::new(T::splat(v.x), T::splat(v.y), T::splat(v.z))
    }
    /// Component-wise product.
    #[inline(always)]
    pub(crate) fn mul_elem(self, o: Self) -> Self {
        Self::new(self.x * o.x, self.y * o.y, self.z * o.z)
    }
    /// glam `dot`: (x x' + y y') + z z'.
    #[inline(always)]
    pub(crate) fn dot(self, o: Self) -> T {
        (self.x * o.x) + (self.y * o.y) + (self.z * o.z)
    }
    /// glam `length`.
    #[inline(always)]
    pub(crate) fn length(self) -> T {
        self.dot(self).sqrt()
    }
    /// glam `cross`.
    #[inline(always)]
    pub(crate) fn cross(self, o: Self) -> Self {
        Self::new(
            self.y * o.z - o.y * self.z,
            self.z * o.x - o.z * self.x,
            self.x * o.y - o.x * self.y,
        )
    }
    /// Lane-wise `if mask { a } else { b }`.
    #[inline(always)]
    pub(crate) fn select(mask: T::Mask, a: Self, b: Self) -> Self {
        Self::new(
            T::select(mask, a.x, b.x),
            T::select(mask, a.y, b.y),
            T::select(mask, a.z, b.z),
        )
    }
}

impl<T: Lane> Add for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}
impl<T: Lane> Sub for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}
impl<T: Lane> Mul<T> for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: T) -> Self {
        Self::new(self.x * s, self.y * s, self.z * s)
    }
}

impl<T: Lane> Q4<T> {
    /// glam `length_squared`: ((x² + y²) + z²) + w².
    #[inline(always)]
    pub(crate) fn length_squared(self) -> T {
        (self.x * self.x) + (self.y * self.y) + (self.z * self.z) + (self.w * self.w)
    }
    /// glam `normalize`: q · (1/|q|).
    #[inline(always)]
    pub(crate) fn normalize(self) -> Self {
        self * (T::splat(1.0) / self.length_squared().sqrt())
    }
    /// glam's Hamilton product `self * o`.
    #[inline(always)]
    pub(crate) fn mul_quat(self, o: Self) -> Self {
        let (x0, y0, z0, w0) = (self.x, self.y, self.z, self.w);
        let (x1, y1, z1, w1) = (o.x, o.y, o.z, o.w);
        Self {
            x: w0 * x1 + x0 * w1 + y0 * z1 - z0 * y1,
            y: w0 * y1 - x0 * z1 + y0 * w1 + z0 * x1,
            z: w0 * z1 + x0 * y1 - y0 * x1 + z0 * w1,
            w: w0 * w1 - x0 * x1 - y0 * y1 - z0 * z1,
        }
    }
}

impl<T: Lane> Add for Q4<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
            w: self.w + o.w,
        }
    }
}
impl<T: Lane> Mul<T> for Q4<T> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: T) -> Self {
        Self {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
            w: self.w * s,
        }
    }
}

impl<T: Lane> LaneState<T> {
    /// `self + h · k`, component by component.
    #[inline(always)]
    pub(crate) fn add_scaled(&self, h: T, k: &Self) -> Self {
        Self {
            position: self.position + k.position * h,
            velocity: self.velocity + k.velocity * h,
            orientation: self.orientation + k.orientation * h,
            angular_velocity: self.angular_velocity + k.angular_velocity * h,
        }
    }
}

impl From<DVec3> for V3<f64> {
    #[inline(always)]
    fn from(v: DVec3) -> Self {
        Self::new(v.x, v.y, v.z)
    }
}
impl From<V3<f64>> for DVec3 {
    #[inline(always)]
    fn from(v: V3<f64>) -> Self {
        DVec3::new(v.x, v.y, v.z)
    }
}
impl From<DQuat> for Q4<f64> {
    #[inline(always)]
    fn from(q: DQuat) -> Self {
        Self {
            x: q.x,
            y: q.y,
            z: q.z,
            w: q.w,
        }
    }
}
impl From<Q4<f64>> for DQuat {
    #[inline(always)]
    fn from(q: Q4<f64>) -> Self {
        DQuat::from_xyzw(q.x, q.y, q.z, q.w)
    }
}
impl From<&RigidState> for LaneState<f64> {
    #[inline(always)]
    fn from(s: &RigidState) -> Self {
        Self {
            position: s.position.into(),
            velocity: s.velocity.into(),
            orientation: s.orientation.into(),
            angular_velocity: s.angular_velocity.into(),
        }
    }
}
impl From<LaneState<f64>> for RigidState {
    #[inline(always)]
    fn from(s: LaneState<f64>) -> Self {
        Self {
            position: s.position.into(),
            velocity: s.velocity.into(),
            orientation: s.orientation.into(),
            angular_velocity: s.angular_velocity.into(),
        }
    }
}

impl<T: Lane> V3<T> {
    /// Lane j from `v[j]`.
    #[inline(always)]
    pub(crate) fn pack<const N: usize>(v: [DVec3; N]) -> Self
    where
        T: Pack<N>,
    {
        Self::new(
            T::pack(v.map(|d| d.x)),
            T::pack(v.map(|d| d.y)),
            T::pack(v.map(|d| d.z)),
        )
    }
    /// The lanes as `DVec3`s.
    #[inline(always)]
    pub(crate) fn unpack<const N: usize>(self) -> [DVec3; N]
    where
        T: Pack<N>,
    {
        let (x, y, z) = (self.x.unpack(), self.y.unpack(), self.z.unpack());
        std::array::from_fn(|j| DVec3::new(x[j], y[j], z[j]))
    }
}

impl<T: Lane> Q4<T> {
    #[inline(always)]
    fn pack<const N: usize>(q: [DQuat; N]) -> Self
    where
        T: Pack<N>,
    {
        Self {
            x: T::pack(q.map(|q| q.x)),
            y: T::pack(q.map(|q| q.y)),
            z: T::pack(q.map(|q| q.z)),
            w: T::pack(q.map(|q| q.w)),
        }
    }
    #[inline(always)]
    fn unpack<const N: usize>(self) -> [DQuat; N]
    where
        T: Pack<N>,
    {
        let (x, y, z, w) = (self.x.unpack(), self.y.unpack(), self.z.unpack(), self.w.unpack());
        std::array::from_fn(|j| DQuat::from_xyzw(x[j], y[j], z[j], w[j]))
    }
}

impl<T: Lane> LaneState<T> {
    /// Flight j in lane j.
    #[inline(always)]
    pub(crate) fn pack<const N: usize>(s: [&RigidState; N]) -> Self
    where
        T: Pack<N>,
    {
        Self {
            position: V3::pack(s.map(|s| s.position)),
            velocity: V3::pack(s.map(|s| s.velocity)),
            orientation: Q4::pack(s.map(|s| s.orientation)),
            angular_velocity: V3::pack(s.map(|s| s.angular_velocity)),
        }
    }
    /// The flights' states.
    #[inline(always)]
    pub(crate) fn unpack<const N: usize>(self) -> [RigidState; N]
    where
        T: Pack<N>,
    {
        let (p, v, q, w) = (
            self.position.unpack(),
            self.velocity.unpack(),
            self.orientation.unpack(),
            self.angular_velocity.unpack(),
        );
        std::array::from_fn(|j| RigidState {
            position: p[j],
            velocity: v[j],
            orientation: q[j],
            angular_velocity: w[j],
        })
    }
}
