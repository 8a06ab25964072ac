//! Aerodynamics of a flat plate: flow angles, coefficient models, and loads
//! (docs/MODEL.md §3–4).
//!
//! * [`flow`]: relative velocity in body axes → ε, γ, span, AR, chord.
//! * [`coefficients`]: the [`CoefficientModel`] trait and the default [`AnalyticPlate`].
//! * [`table`]: a gridded [`CoefficientTable`] with bilinear interpolation and CSV I/O.
//! * [`loads`]: normal force with ΔC_N, centre-of-pressure and damping moments.

pub mod coefficients;
pub mod flow;
mod lane;
pub mod loads;
pub mod table;

pub use coefficients::{AeroCoefficients, AnalyticPlate, CoefficientModel};
pub use flow::FlowAngles;
pub(crate) use lane::FlightLane;
pub use loads::{body_loads, BodyLoads};
pub use table::CoefficientTable;

/// Sign function with sgn(0) = 0 (docs/MODEL.md §4), unlike `f64::signum`.
#[inline]
pub fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}
