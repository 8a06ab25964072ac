//! Targets: solid buildings that end a flight on contact, and facades (finite vertical
//! rectangles) that record every pass of the centroid without ending it.
//!
//! Contact and passes are of the plate's **centroid** (a point): a panel whose edge brushes a
//! wall while its centroid stays clear does not hit. Both are located inside the step on the
//! cubic Hermite interpolant, like the ground impact (docs/MODEL.md §5).
//!
//! A [`RoofContact`] (a model extension, off by default) lets a panel that comes down on a
//! roof bounce or slide off it; walls and the ground still end the flight.
//!
//! Targets of the caller's own implement [`Terminal`] (ends a flight on contact) or
//! [`Recorder`] (records passes) and go into a scenario's `targets.custom` as
//! [`CustomTarget`]s: the simulation, the Monte Carlo engine and the risk outputs take them
//! as they take the buildings and facades.

mod building;
mod contact;
mod custom;
mod facade;

pub(crate) use building::check_outside;
pub use building::{Building, BuildingSpec, Face};
pub use contact::RoofContact;
#[cfg(feature = "serde")]
pub(crate) use custom::serde_form;
pub use custom::{CustomTarget, Recorder, Response, TargetPass, Terminal, Touch};
pub(crate) use facade::pass_incidence;
pub use facade::{Facade, FacadePass, FacadeSpec};
