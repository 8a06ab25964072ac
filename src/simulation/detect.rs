//! The events of a step (docs/MODEL.md §5): terminal targets end a flight at their first
//! contact (the ground, solid buildings, custom [`Terminal`]s), recorders record passes
//! without ending it (recording planes, facades, custom [`Recorder`]s).
//! `Simulation::step_end` finds the earliest terminal contact on the step's Hermite segment,
//! then lets every recorder record up to it.

use super::halt::Halt;
use super::Simulation;
use crate::aero::CoefficientModel;
use crate::gust::GustModel;
use crate::impact::PlaneCrossing;
use crate::impact::{Contact, Surface};
use crate::segment::{first_root, HermiteSegment};
use crate::state::RigidState;
use crate::targets::{pass_incidence, Facade, FacadePass, Recorder, Response, TargetPass, Terminal, Touch};
use glam::DVec3;
use std::sync::Arc;

/// Which terminal target a contact is with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Hit {
    /// The ground.
    Ground,
    /// Building `index` of the scenario's buildings.
    Building(usize),
    /// Custom target `index` of the scenario's custom targets.
    Target(usize),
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

/// The scenario's custom terminal targets, with the index of each among the custom targets.
#[derive(Debug, Clone, Default)]
pub(crate) struct CustomTerminals {
    pub(crate) targets: Vec<Arc<dyn Terminal>>,
    pub(crate) index: Vec<usize>,
}

impl CustomTerminals {
    /// The custom target `index`.
    pub(crate) fn get(&self, index: usize) -> &dyn Terminal {
        let k = self.index.iter().position(|&i| i == index).expect("a listed target");
        self.targets[k].as_ref()
    }
}

/// The scenario's custom recorders (each with its index among the custom targets) and their
/// passes in this flight, in time order.
#[derive(Debug, Clone, Default)]
pub(crate) struct CustomRecorders {
    pub(crate) recorders: Vec<(usize, Arc<dyn Recorder>)>,
    pub(crate) passes: Vec<TargetPass>,
}

impl CustomRecorders {
    pub(crate) fn new(recorders: Vec<(usize, Arc<dyn Recorder>)>) -> Self {
        let passes = Vec::with_capacity(PASS_CAPACITY * recorders.len());
        Self { recorders, passes }
    }

    /// Records the passes on `seg`, the step from time `t` (s), at τ ≤ `limit`.
    #[inline]
    pub(crate) fn record(&mut self, seg: &HermiteSegment, t: f64, limit: f64) {
        let Self { recorders, passes } = self;
        for (k, r) in recorders.iter() {
            r.passes(seg, &mut |tau| {
                // a recorder on a terminal's surface records the pass at the contact itself
                if !(0.0..=limit + 1e-12).contains(&tau) {
                    return;
                }
                let (position, velocity) = (seg.position(tau), seg.velocity(tau));
                let (vn, speed) = (velocity.dot(r.normal_at(position)), velocity.length());
                passes.push(TargetPass {
                    target: *k,
                    time: t + tau * seg.h,
                    position,
                    velocity,
                    surface_point: r.surface_point(position),
                    inbound: vn < 0.0,
                    incidence_angle: pass_incidence(vn, speed),
                });
            });
        }
    }

    pub(crate) fn reset(&mut self) {
        self.passes.clear();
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
    fn normal_at(&self, _: DVec3) -> DVec3 {
        DVec3::Y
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

impl Planes {
    /// Records the first crossings on `seg`, the step from time `t` (s), at τ ≤ `limit` (the
    /// contact's τ when the flight ends in this step, else ∞).
    #[inline]
    pub(crate) fn record(&mut self, seg: &HermiteSegment, t: f64, limit: f64) {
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
    pub(crate) fn reset(&mut self) {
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

impl FacadeLog {
    /// Records every pass on `seg`, the step from time `t` (s), at τ ≤ `limit`.
    #[inline]
    pub(crate) fn record(&mut self, seg: &HermiteSegment, t: f64, limit: f64) {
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
    pub(crate) fn reset(&mut self) {
        self.passes.clear();
    }
}

/// The end of a step: its events located, the flight ended or resolved off a roof.
impl<G: GustModel, C: CoefficientModel> Simulation<G, C> {
    /// The contact at τ = `tau` of `seg`, the step to the free RK4 result `next`, as a
    /// terminal's response sees it.
    fn touch(&self, seg: &HermiteSegment, tau: f64, next: &RigidState) -> Touch {
        Touch {
            position: seg.position(tau),
            velocity: seg.velocity(tau),
            end_position: next.position,
            end_velocity: next.velocity,
            time_step: self.integration.time_step,
            gravity: self.model.environment().gravity,
        }
    }

    /// The state a flight goes on from after a touch answered by `response`: the free step
    /// `next` with the response's position and velocity, unless that position is `inside`
    /// the target (then, as for [`Response::End`], `None`: the touch ends the flight).
    fn going_on(response: Response, next: &RigidState, inside: impl Fn(DVec3) -> bool) -> Option<RigidState> {
        match response {
            Response::Continue { position, velocity } if !inside(position) => Some(RigidState {
                position,
                velocity,
                ..*next
            }),
            _ => None,
        }
    }

    /// The state the flight goes on from after touching building `index` at τ = `tau` of
    /// `seg`, when the roof contact model resolves the touch; `None` when the touch ends the
    /// flight (no model, a wall, the panel at rest, or a corrected position still inside the
    /// solid).
    #[inline(never)]
    fn roof_resolution(&self, index: usize, seg: &HermiteSegment, tau: f64, next: &RigidState) -> Option<RigidState> {
        let model = self.roof_contact?;
        let building = &self.buildings[index];
        let (face, _) = building.face_at(seg.position(tau));
        if !face.is_roof() {
            return None;
        }
        let (normal, plane) = building.face_plane(face);
        let response = model.respond(normal, plane, &self.touch(seg, tau, next));
        Self::going_on(response, next, |p| building.contains(p))
    }

    /// The state the flight goes on from after touching custom terminal `index` at τ = `tau`
    /// of `seg`, when the target's [`Terminal::respond`] continues it; `None` when the touch
    /// ends the flight (the default response, or a continued position inside the target).
    #[inline(never)]
    fn custom_response(&self, index: usize, seg: &HermiteSegment, tau: f64, next: &RigidState) -> Option<RigidState> {
        let target = self.terminals.get(index);
        let response = target.respond(&self.touch(seg, tau, next));
        Self::going_on(response, next, |p| target.contains(p))
    }

    /// Takes the step from `t` to the RK4 result `next`: locates events inside it and
    /// returns true when the flight ended there.
    #[inline]
    pub(super) fn step_end(&mut self, t: f64, next: RigidState) -> std::result::Result<bool, Halt> {
        if !next.is_finite() {
            return Err(Halt::NonFinite { time: t });
        }
        let seg = HermiteSegment::between(&self.state, &next, self.integration.time_step);
        // the terminal events: the earliest contact ends the flight (ground first, so that a
        // building contact at the same τ does not replace it; then the buildings, then the
        // custom targets)
        let mut hit: Option<(f64, Hit)> = None;
        earliest(std::slice::from_ref(&self.ground), &seg, |_| Hit::Ground, &mut hit);
        earliest(&self.buildings, &seg, Hit::Building, &mut hit);
        let custom = &self.terminals.index;
        earliest(&self.terminals.targets, &seg, |k| Hit::Target(custom[k]), &mut hit);
        // the recorders, up to the contact
        let limit = hit.map_or(f64::INFINITY, |(t, _)| t);
        self.planes.record(&seg, t, limit);
        self.facades.record(&seg, t, limit);
        self.recorders.record(&seg, t, limit);
        // a touch that does not end the flight: a roof under the roof contact model, or a
        // custom terminal that continues it (both out of line: the common step has no touch)
        let goes_on = match hit {
            Some((tau, Hit::Building(index))) if self.roof_contact.is_some() => self
                .roof_resolution(index, &seg, tau, &next)
                .map(|s| (s, &mut self.roof_touches)),
            Some((tau, Hit::Target(index))) => self
                .custom_response(index, &seg, tau, &next)
                .map(|s| (s, &mut self.target_touches)),
            _ => None,
        };
        if let Some((state, touches)) = goes_on {
            *touches += 1;
            self.state = state;
            self.step_index += 1;
            return Ok(false);
        }
        if let Some((tau, target)) = hit {
            let position = seg.position(tau);
            let velocity = seg.velocity(tau);
            let (surface, normal, surface_point) = match target {
                Hit::Ground => (Surface::Ground, DVec3::Y, (position.x, position.z)),
                Hit::Building(index) => {
                    let b = &self.buildings[index];
                    let (face, n) = b.face_at(position);
                    (Surface::Building { index, face }, n, b.face_coordinates(face, position))
                }
                Hit::Target(index) => {
                    let e = self.terminals.get(index);
                    (
                        Surface::Target { index },
                        e.normal_at(position),
                        e.surface_point(position),
                    )
                }
            };
            self.contact = Some(Contact {
                surface,
                time: t + tau * self.integration.time_step,
                position,
                velocity,
                orientation: Contact::lerp_orientation(self.state.orientation, next.orientation, tau),
                angular_velocity: self.state.angular_velocity.lerp(next.angular_velocity, tau),
                normal,
                incidence_angle: Contact::incidence(velocity, normal),
                surface_point,
            });
            return Ok(true);
        }
        self.state = next;
        self.step_index += 1;
        Ok(false)
    }
}
