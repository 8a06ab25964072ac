//! The wind at an RK4 stage, with the kind of mean field as a type (one monomorphised step
//! per kind).

use crate::gust::{FlowPoint, GustModel, StageClock};
use crate::rng::FlightRng;
use crate::stepper::StagePositions;
use crate::wind::{MeanWind, WindField, WindFieldSpec};
use glam::DVec3;

/// How a step evaluates the normalised mean wind: a type, so that each kind of field gets its
/// own monomorphised step (the uniform field never needs the stage position).
pub(crate) trait MeanWindOf: StagePositions {
    /// True for flights with an [`ExternalLoad`] model ([`SurfacePressureLoad`]): stepped by
    /// `rk4_step_lanes_loaded` (in one lane alone), the load asked on each stage's state.
    const LOADED: bool = false;
    /// u(x, t) of `field`.
    fn mean(field: &WindFieldSpec, position: DVec3, time: f64) -> DVec3;
    /// u(x, t) and the field's turbulence at `position` (for a gust model that reads it):
    /// by default the two asked apart.
    #[inline(always)]
    fn mean_and_turbulence(
        field: &WindFieldSpec,
        position: DVec3,
        time: f64,
    ) -> (DVec3, Option<crate::wind::LocalTurbulence>) {
        (Self::mean(field, position, time), field.turbulence(position))
    }
}

/// The uniform field: u = (1, 0, 0) whatever the position (only for [`WindFieldSpec::Uniform`]).
pub(crate) struct UniformMean;

impl StagePositions for UniformMean {
    const NEEDED: bool = false;
}

impl MeanWindOf for UniformMean {
    #[inline(always)]
    fn mean(_field: &WindFieldSpec, _position: DVec3, _time: f64) -> DVec3 {
        DVec3::X
    }
}

/// Any field, asked at the stage position.
pub(crate) struct FieldMean;

impl StagePositions for FieldMean {
    const NEEDED: bool = true;
}

impl MeanWindOf for FieldMean {
    #[inline(always)]
    fn mean(field: &WindFieldSpec, position: DVec3, time: f64) -> DVec3 {
        field.velocity(position, time)
    }
    #[inline(always)]
    fn mean_and_turbulence(
        field: &WindFieldSpec,
        position: DVec3,
        time: f64,
    ) -> (DVec3, Option<crate::wind::LocalTurbulence>) {
        field.velocity_and_turbulence(position, time)
    }
}

/// Any field, with the surface-pressure load (stepped alone and in lanes, the load asked on
/// each stage's state).
pub(crate) struct LoadedMean;

impl StagePositions for LoadedMean {
    const NEEDED: bool = true;
}

impl MeanWindOf for LoadedMean {
    const LOADED: bool = true;
    #[inline(always)]
    fn mean(field: &WindFieldSpec, position: DVec3, time: f64) -> DVec3 {
        FieldMean::mean(field, position, time)
    }
}

/// Evaluates `$body` with the type `$M` set to the [`MeanWindOf`] of a flight: [`LoadedMean`]
/// when it has a surface-pressure load (`$loaded`), else [`UniformMean`] for the uniform
/// `$field`, else [`FieldMean`]. The one place the choice is made, for the single-flight loops
/// and the Monte Carlo engine (which chooses once per run).
macro_rules! with_mean_kind {
    ($loaded:expr, $field:expr, $M:ident => $body:expr) => {
        if $loaded {
            type $M = $crate::simulation::LoadedMean;
            $body
        } else if $field.is_uniform() {
            type $M = $crate::simulation::UniformMean;
            $body
        } else {
            type $M = $crate::simulation::FieldMean;
            $body
        }
    };
}
pub(crate) use with_mean_kind;

/// The wind at one RK4 stage: the gust model's δ on the mean field of `M`, scaled by
/// `wind`. A field with a place to give tells the gust model where the stage is
/// ([`GustModel::gust_in`]); the uniform field calls the plain [`GustModel::gust`], as the
/// paper's step always did. One place for the single-flight and the lane step.
#[inline(always)]
pub(super) fn stage_wind<M: MeanWindOf, G: GustModel>(
    gust: &mut G,
    rng: &mut FlightRng,
    wind: MeanWind,
    field: &WindFieldSpec,
    clock: StageClock,
    position: DVec3,
) -> DVec3 {
    if M::NEEDED && gust.wants_turbulence(clock) {
        return stage_wind_with_turbulence::<M, G>(gust, rng, wind, field, clock, position);
    }
    let g = if M::NEEDED {
        gust.gust_in(clock, FlowPoint::new(position, field, wind.mean_speed()), rng)
    } else {
        gust.gust(clock, rng)
    };
    wind.at(M::mean(field, position, clock.time), g)
}

/// [`stage_wind`] for a gust model that reads the field's turbulence: the mean wind and the
/// turbulence together, with one cell search of a grid for both. Kept out of line, so that
/// the other gust models' stage stays as small as it was.
#[inline(never)]
fn stage_wind_with_turbulence<M: MeanWindOf, G: GustModel>(
    gust: &mut G,
    rng: &mut FlightRng,
    wind: MeanWind,
    field: &WindFieldSpec,
    clock: StageClock,
    position: DVec3,
) -> DVec3 {
    let (mean, turbulence) = M::mean_and_turbulence(field, position, clock.time);
    let at = FlowPoint {
        known_turbulence: Some(turbulence),
        ..FlowPoint::new(position, field, wind.mean_speed())
    };
    let g = gust.gust_in(clock, at, rng);
    wind.at(mean, g)
}
