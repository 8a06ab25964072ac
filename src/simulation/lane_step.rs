//! One RK4 step of `N` flights side by side in lanes (the Monte Carlo engine's lane loop):
//! each result bit for bit the flight's [`Simulation::advance`] alone.

use super::stage::{stage_wind, MeanWindOf};
use super::{Halt, Simulation};
use crate::aero::{CoefficientModel, FlightLane};
use crate::dynamics::{ExternalLoad, FlightModel};
use crate::gust::{GustModel, StageClock};
use crate::lanes::Pack;
use crate::rng::FlightRng;
use crate::state::RigidState;
use crate::stepper::{rk4_step_lanes, rk4_step_lanes_loaded};
use crate::wind::{MeanWind, SurfacePressureLoad, WindFieldSpec};

impl<G: GustModel, C: CoefficientModel> Simulation<G, C> {
    /// One step of each of `N` flights of the same configuration (same plate, model, step
    /// and targets; the Monte Carlo engine's clones of one prototype), their RK4 stages
    /// evaluated side by side in the lanes of `T`. Each result is, bit for bit, what
    /// [`advance`](Self::advance) gives for that flight alone; if any flight cannot step
    /// (ended, time limit), it returns its error and the others step alone.
    ///
    /// `M` says how the mean wind is evaluated ([`UniformMean`] for the uniform field only):
    /// the Monte Carlo engine chooses it once per run, so that its lane loop holds one copy
    /// of the step.
    #[inline(always)]
    pub(crate) fn advance_lanes<T: Pack<N> + FlightLane, const N: usize, M: MeanWindOf>(
        mut sims: [&mut Self; N],
    ) -> [std::result::Result<bool, Halt>; N] {
        let mut t = [0.0; N];
        for j in 0..N {
            match sims[j].step_start() {
                Ok(tj) => t[j] = tj,
                // a flight that cannot step: the others step alone
                Err(_) => return std::array::from_fn(|k| sims[k].advance_in::<M>()),
            }
        }
        let h = sims[0].integration.time_step;
        let clocks: [(u64, MeanWind); N] = std::array::from_fn(|j| (sims[j].step_index, sims[j].wind));
        let next = if M::LOADED {
            Self::loaded_lanes::<T, N, M>(&mut sims, t, h, clocks)
        } else {
            Self::plain_lanes::<T, N, M>(&mut sims, t, h, clocks)
        };
        std::array::from_fn(|j| sims[j].step_end(t[j], next[j]))
    }

    /// Disjoint borrows of each simulation's parts that a lane step reads (the model and the
    /// state shared) and writes (its gust model and RNG).
    #[inline(always)]
    fn lane_parts<'a, const N: usize>(sims: &'a mut [&mut Self; N]) -> [LaneParts<'a, G, C>; N] {
        sims.each_mut().map(|s| {
            let s: &'a mut Self = s;
            LaneParts {
                model: &s.model,
                state: &s.state,
                gust: &mut s.gust,
                rng: &mut s.rng,
                field: &s.field,
                pressure: s.pressure.as_deref(),
            }
        })
    }

    /// The RK4 step of [`advance_lanes`](Self::advance_lanes) for flights without a load:
    /// each lane's wind asked at its stage position.
    #[inline(always)]
    fn plain_lanes<T: Pack<N> + FlightLane, const N: usize, M: MeanWindOf>(
        sims: &mut [&mut Self; N],
        t: [f64; N],
        h: f64,
        clocks: [(u64, MeanWind); N],
    ) -> [RigidState; N] {
        let mut lanes = Self::lane_parts(sims);
        let model = lanes[0].model;
        let states: [&RigidState; N] = std::array::from_fn(|j| lanes[j].state);
        rk4_step_lanes::<T, N, C, M>(
            model,
            states,
            t,
            h,
            #[inline(always)]
            |j, stage, time, elapsed, position| {
                let l = &mut lanes[j];
                let clock = StageClock {
                    step: clocks[j].0,
                    stage,
                    time,
                    elapsed,
                };
                stage_wind::<M, G>(l.gust, l.rng, clocks[j].1, l.field, clock, position)
            },
        )
    }

    /// The RK4 step of [`advance_lanes`](Self::advance_lanes) for flights with the
    /// surface-pressure load: each lane's wind and load asked on its own stage state (the
    /// load needs the attitude). One lane of it is [`advance_loaded`](Self::advance_loaded).
    #[inline(always)]
    pub(super) fn loaded_lanes<T: Pack<N> + FlightLane, const N: usize, M: MeanWindOf>(
        sims: &mut [&mut Self; N],
        t: [f64; N],
        h: f64,
        clocks: [(u64, MeanWind); N],
    ) -> [RigidState; N] {
        let mut lanes = Self::lane_parts(sims);
        let model = lanes[0].model;
        let plate = model.plate();
        let density = model.environment().air_density;
        let states: [&RigidState; N] = std::array::from_fn(|j| lanes[j].state);
        rk4_step_lanes_loaded::<T, N, C>(
            model,
            states,
            t,
            h,
            #[inline(always)]
            |j, stage, time, elapsed, s| {
                let l = &mut lanes[j];
                let wind = clocks[j].1;
                let clock = StageClock {
                    step: clocks[j].0,
                    stage,
                    time,
                    elapsed,
                };
                let w = stage_wind::<M, G>(l.gust, l.rng, wind, l.field, clock, s.position);
                let q = 0.5 * density * wind.mean_speed() * wind.mean_speed();
                let load = l.pressure.map_or(ExternalLoad::default(), |p| {
                    p.load(plate, s.position, s.orientation.normalize(), q)
                });
                (w, load)
            },
        )
    }
}

/// One simulation's parts in a lane step ([`Simulation::lane_parts`]).
struct LaneParts<'a, G, C> {
    model: &'a FlightModel<C>,
    state: &'a RigidState,
    gust: &'a mut G,
    rng: &'a mut FlightRng,
    field: &'a WindFieldSpec,
    pressure: Option<&'a SurfacePressureLoad>,
}
