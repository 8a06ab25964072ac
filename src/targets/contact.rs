//! The roof contact model ([`RoofContact`]), a model extension beyond the paper.

use crate::error::{finite, non_negative, Error, Result};
use glam::DVec3;

/// An optional contact model for panels that come down on a roof: they bounce or slide off it
/// instead of ending there (a model extension beyond the paper).
///
/// Without it a contact of the centroid with any building face ends the flight (the
/// terminal contact, still the default). With a [`RoofContact`], a contact with a *roof*
/// face is resolved by a velocity-level impulse and the flight goes on; walls and the
/// ground still end it. The resolution is a first-order contact step in the manner of
/// Moreau's time stepping (J. J. Moreau, *Unilateral contact and dry friction in finite
/// freedom dynamics*, 1988; D. E. Stewart, *Rigid-body dynamics with friction and impact*,
/// SIAM Review 42, 2000): the RK4 step is taken as if the roof were not there, then its end
/// state is corrected.
///
/// For a step whose Hermite path first touches the roof plane (outward unit normal **n**) at
/// τ* with velocity **v_c**, and whose free RK4 end state has position **p₁** and velocity
/// **v₁**:
///
/// 1. approach speed u_n = −**v_c**·**n**; the normal velocity after the contact is e u_n (a
///    bounce) when u_n exceeds the resting speed g h (the speed gravity gives in one step),
///    else 0 (a resting, sliding contact);
/// 2. normal impulse (per unit mass) J = max(0, v_n′ − **v₁**·**n**), **v** = **v₁** + J **n**;
/// 3. Coulomb friction: the tangential velocity **v_t** loses min(|**v_t**|, μ J) along its
///    own direction;
/// 4. the position is **p₁** moved back onto the roof plane along **n** when it went below
///    it, plus 10⁻⁹ m (so that the next step starts outside);
/// 5. orientation and angular velocity are the free step's (a centroid contact has no
///    moment arm).
///
/// When the friction has taken the whole tangential velocity and no bounce is left
/// (**v** = 0), the panel sticks: it has come to rest on the roof and the flight ends there
/// (a terminal contact with the roof face).
///
/// Accuracy: the contact is first order in h (the part of the step after τ* is the free
/// step's, projected), unlike the rest of the flight. Its parameters are not measured for
/// plywood on asphalt shingles (none were found; see [`RoofContact::KORDI`]).
///
/// The parameters: restitution and Coulomb friction.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct RoofContact {
    /// Coefficient of restitution e of the normal velocity, in [0, 1].
    pub restitution: f64,
    /// Coulomb friction coefficient μ (≥ 0), the same for sticking and sliding.
    pub friction: f64,
}

/// What a roof contact did to the end of a step.
#[derive(Debug, Clone, Copy, PartialEq)]
enum RoofResolution {
    /// The flight goes on from this position and velocity.
    Continue {
        /// Position on or just above the roof plane, m.
        position: DVec3,
        /// Velocity after the impulse and friction, m/s.
        velocity: DVec3,
    },
    /// The panel sticks: it has come to rest on the roof.
    Rest,
}

impl RoofContact {
    /// The values the Kordi presets use: e = 0 and μ = 0.5, **assumed**, not measured. No
    /// measurement of plywood sheathing on asphalt shingles was found in the searchable
    /// literature. e = 0 is the inelastic limit: a flat 12.7 mm sheet landing on shingles
    /// turns its normal motion into flexure and rotation, which a centroid contact cannot
    /// carry. μ = 0.5 is the static coefficient of wood on wood in general tables (which give
    /// 0.3 kinetic). VALIDATION.md reports the sensitivity to both.
    pub const KORDI: RoofContact = RoofContact {
        restitution: 0.0,
        friction: 0.5,
    };

    /// A contact model with restitution e ∈ [0, 1] and friction μ ≥ 0.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `roof_contact.restitution` or
    /// `roof_contact.friction`.
    pub fn new(restitution: f64, friction: f64) -> Result<Self> {
        let c = Self { restitution, friction };
        c.validate()?;
        Ok(c)
    }

    /// Checks e ∈ [0, 1] and μ ≥ 0 (both finite).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `roof_contact.restitution` or
    /// `roof_contact.friction`.
    pub fn validate(&self) -> Result<()> {
        let e = finite("roof_contact.restitution", self.restitution)?;
        if !(0.0..=1.0).contains(&e) {
            return Err(Error::InvalidParameter {
                name: "roof_contact.restitution",
                value: e,
                reason: "must be in [0, 1]",
            });
        }
        non_negative("roof_contact.friction", self.friction)?;
        Ok(())
    }

    /// This contact model applied to a custom [`Terminal`](super::Terminal)'s contact
    /// `touch` on a flat face of outward unit normal `normal` and offset `plane` (points p
    /// of the face have normal·p = plane): the roofs' bounce and slide of docs/MODEL.md §5,
    /// with g h as the resting speed; a panel that comes to rest ends the flight
    /// ([`Response::End`](super::Response::End)).
    pub fn respond(&self, normal: DVec3, plane: f64, touch: &super::Touch) -> super::Response {
        match self.resolve(
            normal,
            plane,
            touch.velocity,
            (touch.end_position, touch.end_velocity),
            touch.gravity * touch.time_step,
        ) {
            RoofResolution::Continue { position, velocity } => super::Response::Continue { position, velocity },
            RoofResolution::Rest => super::Response::End,
        }
    }

    /// Resolves a roof contact (steps 1–5 of the [type's documentation](RoofContact)): `normal` the
    /// roof's outward unit normal, `plane` its offset (points p of the plane have
    /// normal·p = plane), `contact_velocity` the Hermite velocity at the first touch, `end`
    /// the free step's end position and velocity, `resting_speed` g h.
    fn resolve(
        &self,
        normal: DVec3,
        plane: f64,
        contact_velocity: DVec3,
        end: (DVec3, DVec3),
        resting_speed: f64,
    ) -> RoofResolution {
        let (p1, v1) = end;
        let approach = -contact_velocity.dot(normal);
        let v_n_after = if approach > resting_speed {
            self.restitution * approach
        } else {
            0.0
        };
        // the normal velocity is raised to v_n_after by the impulse J, never lowered
        let v1_n = v1.dot(normal);
        let (v_n, impulse) = if v1_n < v_n_after {
            (v_n_after, v_n_after - v1_n)
        } else {
            (v1_n, 0.0)
        };
        let tangential = v1 - v1_n * normal;
        let speed_t = tangential.length();
        let slip = (self.friction * impulse).min(speed_t);
        let tangential = if speed_t > 0.0 {
            tangential * ((speed_t - slip) / speed_t)
        } else {
            tangential
        };
        if v_n == 0.0 && tangential == DVec3::ZERO {
            return RoofResolution::Rest;
        }
        let velocity = tangential + v_n * normal;
        let depth = normal.dot(p1) - plane;
        let position = if depth < 0.0 { p1 - depth * normal } else { p1 } + 1e-9 * normal;
        RoofResolution::Continue { position, velocity }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[track_caller]
    fn assert_close(a: DVec3, b: DVec3, tolerance: f64) {
        assert!((a - b).length() <= tolerance, "{a} vs {b}");
    }

    const UP: DVec3 = DVec3::Y;

    fn cont(r: RoofResolution) -> (DVec3, DVec3) {
        match r {
            RoofResolution::Continue { position, velocity } => (position, velocity),
            RoofResolution::Rest => panic!("rests"),
        }
    }

    #[test]
    fn a_frictionless_bounce_reverses_the_normal_velocity_by_e() {
        // a horizontal roof at y = 5: hit at (3, −4, 0) m/s, the free step ends 0.1 m below
        let c = RoofContact::new(0.5, 0.0).unwrap();
        let (p, v) = cont(c.resolve(
            UP,
            5.0,
            DVec3::new(3.0, -4.0, 0.0),
            (DVec3::new(1.0, 4.9, 2.0), DVec3::new(3.0, -4.5, 0.0)),
            0.49,
        ));
        // v_n' = e · 4 = 2 m/s up, tangential unchanged without friction
        assert_close(v, DVec3::new(3.0, 2.0, 0.0), 1e-15);
        // the position is put back on the plane
        assert_close(p, DVec3::new(1.0, 5.0 + 1e-9, 2.0), 1e-12);
    }

    #[test]
    fn coulomb_friction_takes_mu_times_the_normal_impulse() {
        // inelastic, μ = 0.5: normal impulse J = 4.5 m/s (the free end velocity's normal part),
        // the tangential 3 m/s loses min(3, 0.5 · 4.5 = 2.25)
        let c = RoofContact::new(0.0, 0.5).unwrap();
        let (_, v) = cont(c.resolve(
            UP,
            5.0,
            DVec3::new(3.0, -4.0, 0.0),
            (DVec3::new(1.0, 4.9, 2.0), DVec3::new(3.0, -4.5, 0.0)),
            0.49,
        ));
        assert_close(v, DVec3::new(0.75, 0.0, 0.0), 1e-15);
        // on an inclined roof the same holds in the roof's own axes: turn the whole case
        let q = glam::DQuat::from_rotation_z(0.3);
        let (_, vr) = cont(c.resolve(
            q * UP,
            (q * DVec3::new(0.0, 5.0, 0.0)).dot(q * UP),
            q * DVec3::new(3.0, -4.0, 0.0),
            (q * DVec3::new(1.0, 4.9, 2.0), q * DVec3::new(3.0, -4.5, 0.0)),
            0.49,
        ));
        assert_close(vr, q * DVec3::new(0.75, 0.0, 0.0), 1e-14);
    }

    #[test]
    fn a_slow_contact_rests_and_a_held_panel_sticks() {
        // an approach below the resting speed does not bounce, whatever e
        let c = RoofContact::new(0.9, 0.5).unwrap();
        let (_, v) = cont(c.resolve(
            UP,
            5.0,
            DVec3::new(2.0, -0.3, 0.0),
            (DVec3::new(0.0, 4.99, 0.0), DVec3::new(2.0, -0.4, 0.0)),
            0.49,
        ));
        assert_close(v, DVec3::new(1.8, 0.0, 0.0), 1e-15);
        // friction larger than the slip: the panel comes to rest
        let r = c.resolve(
            UP,
            5.0,
            DVec3::new(0.1, -0.3, 0.0),
            (DVec3::new(0.0, 4.99, 0.0), DVec3::new(0.1, -0.4, 0.0)),
            0.49,
        );
        assert_eq!(r, RoofResolution::Rest);
    }

    #[test]
    fn a_step_that_already_leaves_the_roof_keeps_its_velocity() {
        // the free step ends moving away faster than the bounce: no impulse, no friction
        let c = RoofContact::new(0.2, 0.8).unwrap();
        let (p, v) = cont(c.resolve(
            UP,
            5.0,
            DVec3::new(1.0, -1.0, 0.0),
            (DVec3::new(0.0, 5.3, 0.0), DVec3::new(1.0, 2.0, 0.0)),
            0.49,
        ));
        assert_eq!(v, DVec3::new(1.0, 2.0, 0.0));
        assert!((p.y - 5.3).abs() < 1e-8, "{p}");
    }

    #[test]
    fn bad_parameters_are_named() {
        let name = |e: f64, mu: f64| match RoofContact::new(e, mu) {
            Err(Error::InvalidParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        assert_eq!(name(1.5, 0.5), "roof_contact.restitution");
        assert_eq!(name(f64::NAN, 0.5), "roof_contact.restitution");
        assert_eq!(name(0.5, -0.1), "roof_contact.friction");
        assert_eq!(name(0.5, f64::INFINITY), "roof_contact.friction");
        assert!(RoofContact::KORDI.validate().is_ok());
    }
}
