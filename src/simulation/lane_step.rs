//! One RK4 step of `N` flights side by side in lanes (the Monte Carlo engine's lane loop):
//! each result bit for bit the flight's [`Simulation::advance`] alone.

use super::stage::{stage_wind, MeanWindOf};
use super::{Halt, Simulation};
use crate::aero::{CoefficientModel, FlightLane};
use crate::dynamics::ExternalLoad;
use crate::gust::{GustModel, StageClock};
use crate::lanes::Pack;
use crate::state::RigidState;
use crate::stepper::{rk4_step_lanes, rk4_step_lanes_loaded};
use crate::wind::{MeanWind, WindFieldSpec};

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
        // each kind of mean wind instantiates only its own lane step (`MeanWindOf::lane_step`)
        let next = M::lane_step::<T, N, G, C>(&mut sims, t, h, clocks);
        std::array::from_fn(|j| sims[j].step_end(t[j], next[j]))
    }

    /// The RK4 step of [`advance_lanes`](Self::advance_lanes) for flights without a load:
    /// each lane's wind asked at its stage position.
    #[inline(always)]
    pub(super) fn plain_lanes<T: Pack<N> + FlightLane, const N: usize, M: MeanWindOf>(
        sims: &mut [&mut Self; N],
        t: [f64; N],
        h: f64,
        clocks: [(u64, MeanWind); N],
    ) -> [RigidState; N] {
        // disjoint borrows of each simulation: model and state (shared), gust and RNG
        let mut lanes = sims.each_mut().map(|s| {
            let s: &mut Self = s;
            (&s.model, &s.state, &mut s.gust, &mut s.rng, &s.field)
        });
        let model = lanes[0].0;
        let states: [&RigidState; N] = std::array::from_fn(|j| lanes[j].1);
        rk4_step_lanes::<T, N, C, M>(
            model,
            states,
            t,
            h,
            #[inline(always)]
            |j, stage, time, elapsed, position| {
                let (_, _, gust, rng, field) = &mut lanes[j];
                let field: &WindFieldSpec = field;
                let clock = StageClock {
                    step: clocks[j].0,
                    stage,
                    time,
                    elapsed,
                };
                stage_wind::<M, G>(gust, rng, clocks[j].1, field, clock, position)
            },
        )
    }

    /// The RK4 step of [`advance_lanes`](Self::advance_lanes) for flights with the
    /// surface-pressure load: each lane's wind and load asked on its own stage state (the
    /// load needs the attitude), as [`advance_loaded`](Self::advance_loaded) does for one.
    #[inline(always)]
    pub(super) fn loaded_lanes<T: Pack<N> + FlightLane, const N: usize, M: MeanWindOf>(
        sims: &mut [&mut Self; N],
        t: [f64; N],
        h: f64,
        clocks: [(u64, MeanWind); N],
    ) -> [RigidState; N] {
        // disjoint borrows of each simulation, as in `advance_lanes`, with its load
        let mut lanes = sims.each_mut().map(|s| {
            let s: &mut Self = s;
            (
                &s.model,
                &s.state,
                &mut s.gust,
                &mut s.rng,
                &s.field,
                s.pressure.as_deref(),
            )
        });
        let model = lanes[0].0;
        let plate = model.plate();
        let density = model.environment().air_density;
        let states: [&RigidState; N] = std::array::from_fn(|j| lanes[j].1);
        rk4_step_lanes_loaded::<T, N, C>(
            model,
            states,
            t,
            h,
            #[inline(always)]
            |j, stage, time, elapsed, s| {
                let (_, _, gust, rng, field, pressure) = &mut lanes[j];
                let field: &WindFieldSpec = field;
                let wind = clocks[j].1;
                let clock = StageClock {
                    step: clocks[j].0,
                    stage,
                    time,
                    elapsed,
                };
                let w = stage_wind::<M, G>(gust, rng, wind, field, clock, s.position);
                let q = 0.5 * density * wind.mean_speed() * wind.mean_speed();
                let load = pressure.map_or(ExternalLoad::default(), |p| {
                    p.load(plate, s.position, s.orientation.normalize(), q)
                });
                (w, load)
            },
        )
    }
}
