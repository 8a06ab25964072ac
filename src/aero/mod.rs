//! Aerodynamics of a flat plate: flow angles, coefficient models, and loads
//! (docs/MODEL.md §3–4).
//!
//! * [`FlowAngles`]: relative velocity in body axes → ε, γ, span, AR, chord.
//! * [`CoefficientModel`], the trait of a coefficient model, and the default [`AnalyticPlate`].
//! * [`CoefficientTable`]: a gridded model with bilinear interpolation and CSV I/O.
//! * [`body_loads`]: normal force with ΔC_N, centre-of-pressure and damping moments (the
//!   flight model's own; public for tests of the loads against hand-worked numbers).
//!
//! * [`AeroOptions`]: the switches of the model's parts (ΔC_N, CP moment, damping).
//!
//! Each item has one path, here; the files behind them are private.

mod coefficients;
mod flow;
mod lane;
mod loads;
mod options;
mod table;

pub use coefficients::{lift_slope, AeroCoefficients, AnalyticPlate, CoefficientModel};
pub use flow::FlowAngles;
pub(crate) use lane::FlightLane;
pub use loads::{body_loads, BodyLoads};
pub(crate) use loads::{body_loads_scaled, LaneLoads};
pub use options::AeroOptions;
pub use table::{CoefficientTable, CSV_HEADER, MAX_C_N};

/// Sign function with sgn(0) = 0 (docs/MODEL.md §4), unlike `f64::signum`.
#[inline]
pub(crate) fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}
