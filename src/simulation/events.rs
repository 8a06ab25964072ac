//! The events of a step behind two crate-private traits (docs/MODEL.md §5): [`Terminal`]
//! targets end a flight at their first contact (the ground, solid buildings), [`Recorder`]s
//! record passes without ending it (recording planes, facades). `Simulation::step_end` finds
//! the earliest terminal contact on the step's Hermite segment, then lets every recorder
//! record up to it.

use crate::events::{first_root, HermiteSegment};
use crate::impact::{PlaneCrossing, Surface};
use crate::targets::{Building, Facade, FacadePass};
use glam::DVec3;

/// Something that ends a flight where the centroid's path first touches it (the ground, a
/// solid building). Crate-private: a new kind of target implements this and is listed in
/// `Simulation::step_end`.
pub(crate) trait Terminal {
    /// The first τ ∈ [0, 1] at which `seg` touches the surface, if it does in this step.
    fn first_contact(&self, seg: &HermiteSegment) -> Option<f64>;
    /// What a contact at `position` hit: the surface (`index`: the target's position in its
    /// list), the unit normal pointing out of the surface, and the surface coordinates.
    fn surface_at(&self, index: usize, position: DVec3) -> (Surface, DVec3, (f64, f64));
}

/// Something that records the centroid's passes without ending the flight (recording
/// planes, facades). Crate-private, like [`Terminal`].
pub(crate) trait Recorder {
    /// Records the events on `seg`, the step from time `t` (s), at τ ≤ `limit` (the contact's
    /// τ when the flight ends in this step, else ∞).
    fn record(&mut self, seg: &HermiteSegment, t: f64, limit: f64);
    /// Forgets every record (a new flight).
    fn reset(&mut self);
}

/// The first contact with any of `targets` on `seg` that is earlier than `hit`'s, recorded in
/// `hit` as (τ, which(index)).
#[inline]
pub(crate) fn earliest<E: Terminal, K: Copy>(
    targets: &[E],
    seg: &HermiteSegment,
    which: impl Fn(usize) -> K,
    hit: &mut Option<(f64, K)>,
) {
    for (i, e) in targets.iter().enumerate() {
        if let Some(t) = e.first_contact(seg) {
            if hit.is_none_or(|(th, _)| t < th) {
                *hit = Some((t, which(i)));
            }
        }
    }
}

/// Facade passes per facade stored without reallocation (more are kept, but allocate).
const PASS_CAPACITY: usize = 16;

/// The ground plane y = `height`, m.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Ground {
    pub(crate) height: f64,
}

impl Terminal for Ground {
    #[inline]
    fn first_contact(&self, seg: &HermiteSegment) -> Option<f64> {
        let ground = self.height;
        if seg.p1.y <= ground && seg.p0.y > ground {
            seg.axis(1).first_crossing(ground, 1.0)
        } else {
            None
        }
    }
    fn surface_at(&self, _: usize, position: DVec3) -> (Surface, DVec3, (f64, f64)) {
        (Surface::Ground, DVec3::Y, (position.x, position.z))
    }
}

impl Terminal for Building {
    #[inline]
    fn first_contact(&self, seg: &HermiteSegment) -> Option<f64> {
        Building::first_contact(self, seg)
    }
    fn surface_at(&self, index: usize, position: DVec3) -> (Surface, DVec3, (f64, f64)) {
        let (face, n) = self.face_at(position);
        (
            Surface::Building { index, face },
            n,
            self.face_coordinates(face, position),
        )
    }
}

/// Vertical recording planes x = X_k and the first crossing of each.
#[derive(Debug, Clone)]
pub(crate) struct Planes {
    pub(crate) x: Vec<f64>,
    pub(crate) first: Vec<Option<PlaneCrossing>>,
}

impl Planes {
    pub(crate) fn new(x: Vec<f64>) -> Self {
        let first = vec![None; x.len()];
        Self { x, first }
    }
}

impl Recorder for Planes {
    #[inline]
    fn record(&mut self, seg: &HermiteSegment, t: f64, limit: f64) {
        for (k, &x_k) in self.x.iter().enumerate() {
            if self.first[k].is_some() || !(seg.p0.x < x_k && x_k <= seg.p1.x) {
                continue;
            }
            // x_k − x(τ) = −(x(τ) − x_k) exactly
            let Some(tau) = seg.axis(0).first_crossing(x_k, -1.0) else {
                continue;
            };
            if tau > limit {
                continue;
            }
            self.first[k] = Some(PlaneCrossing {
                plane: k,
                plane_x: x_k,
                time: t + tau * seg.h,
                position: seg.position(tau),
                velocity: seg.velocity(tau),
            });
        }
    }
    fn reset(&mut self) {
        self.first.iter_mut().for_each(|c| *c = None);
    }
}

/// Facades and every pass through them, in time order.
#[derive(Debug, Clone)]
pub(crate) struct FacadeLog {
    pub(crate) facades: Vec<Facade>,
    pub(crate) passes: Vec<FacadePass>,
}

impl FacadeLog {
    pub(crate) fn new(facades: Vec<Facade>) -> Self {
        let passes = Vec::with_capacity(PASS_CAPACITY * facades.len());
        Self { facades, passes }
    }
}

impl Recorder for FacadeLog {
    #[inline]
    fn record(&mut self, seg: &HermiteSegment, t: f64, limit: f64) {
        for (k, f) in self.facades.iter().enumerate() {
            let (d0, d1) = (f.distance(seg.p0), f.distance(seg.p1));
            let side = if d0 > 0.0 && d1 <= 0.0 {
                1.0
            } else if d0 < 0.0 && d1 >= 0.0 {
                -1.0
            } else {
                continue;
            };
            let Some(tau) = first_root(|tau| side * f.distance(seg.position(tau))) else {
                continue;
            };
            // a facade on a wall records the pass at the contact itself
            if tau > limit + 1e-12 {
                continue;
            }
            let p = seg.position(tau);
            if f.covers(p) {
                self.passes.push(f.pass(k, t + tau * seg.h, p, seg.velocity(tau)));
            }
        }
    }
    fn reset(&mut self) {
        self.passes.clear();
    }
}
