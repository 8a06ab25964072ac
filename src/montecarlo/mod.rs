//! The Monte Carlo engine: many flights of one scenario, parallel and bit-reproducible.
//!
//! ## Reproducibility
//! Flight `i` draws only from [`flight_rng`]`(seed, i)`: first V_H (one `next_u64` for
//! Gumbel), then the gust model's draws in stage order. Its outcome therefore depends on
//! (scenario, seed, i) alone, never on the thread count or schedule. Summaries are reduced in
//! exact sums ([`Summary`]), so summaries are bit-identical for any thread count, any split
//! into shards and any order of merges too.
//!
//! ## Lanes
//! Each thread flies several flights at a time, their right-hand sides evaluated side by side
//! in the lanes of one SIMD register: eight per AVX-512 register where the CPU has AVX-512F,
//! four per AVX register where it has AVX2 (detected at run time), two per SSE2 register
//! otherwise ([`Lanes`]); a lane whose flight ends takes
//! the next index. Every lane performs exactly the operations of the flight flown alone, so
//! the lane width and which flights share a register (it depends on the thread count and the
//! flight lengths) never change a result (tested for every width against `Simulation`); a
//! [`CoefficientModel`] that overrides [`CoefficientModel::coefficients_pair`] or
//! [`CoefficientModel::as_analytic`] must keep that.

mod builder;
mod entry;
mod fold;
mod key;
mod outcome;
mod run;
mod summary;

use builder::LaneWidth;
pub use builder::{Lanes, MonteCarloBuilder};
pub use entry::EndedFlight;
use fold::Fold;
pub use key::RunKey;
pub use run::MonteCarloRun;

use outcome::Unflown;
pub use outcome::{FailureKind, FlightFailure, FlightOutcome};
pub(crate) use summary::check_keys;
pub(crate) use summary::join_ranges;
pub(crate) use summary::merge_all;
use summary::SummaryRecord;
pub use summary::{QuantityMoments, QuantityStats, Summary, SummaryStats, Tally};

use crate::aero::{AnalyticPlate, CoefficientModel, FlightLane};
use crate::error::{Error, Result};
use crate::gust::{GustSpec, ParallelGust};
use crate::impact::Contact;
#[cfg(target_arch = "x86_64")]
use crate::lanes::{Avx2, Avx512, F4, F8};
use crate::lanes::{Pack, F2};
use crate::rng::flight_rng;
use crate::scenario::Scenario;
use crate::simulation::{with_mean_kind, Halt, MeanWindOf, Simulation};
use crate::wind::MeanWind;
use crate::wind_speed::{WindSpeedSampler, WindSpeedSpec};
use std::ops::Range;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};

/// Flights between two progress calls, and per task on one thread.
const BATCH: u64 = 8192;

/// Flights per task on several threads (flown in lanes on one thread; the last flights of a
/// task fly alone).
const TASK: u64 = 128;

/// Tasks a thread may run ahead of the in-order fold (bounds the records held: about
/// `WINDOW` · `TASK` flights' worth, one `BATCH`).
const WINDOW: u64 = BATCH / TASK;

/// How a flight ended: (V_H, contact), or the failure with the sampled V_H.
pub(crate) type Flown = std::result::Result<(f64, Contact), (FailureKind, f64)>;

/// What the lane loop hands each ended flight to: (its simulation, its index, its result).
type Emit<'e, G, C> = dyn FnMut(&Simulation<G, &C>, u64, Flown) + 'e;

/// Progress callback: (flights done, flights total) of the current call.
pub type ProgressFn = Arc<dyn Fn(u64, u64) + Send + Sync>;

/// A configured Monte Carlo run. Build with [`MonteCarlo::builder`].
///
/// # Examples
/// The 0° Kordi panel, 2048 flights, summarised without storing them; the same seed gives
/// the same bits whatever the thread count, and shards cut anywhere merge, in any order, to
/// the whole run bit for bit:
/// ```
/// use windborne::montecarlo::MonteCarlo;
/// use windborne::scenario::kordi_scenario_deg;
///
/// let mc = MonteCarlo::builder(kordi_scenario_deg(0.0)?).flights(2048).seed(7).build()?;
/// let all = mc.run_summary()?.totals();
/// let mut halves = mc.run_range(1000..2048)?;
/// halves.merge(&mc.run_range(0..1000)?)?;
/// assert_eq!(halves.totals(), all);
/// println!("X_avg = {:.1} m over {} ground landings", all.landing_x.mean, all.tally.ground_landings());
/// # Ok::<(), windborne::Error>(())
/// ```
pub struct MonteCarlo<C = AnalyticPlate, W = WindSpeedSpec, G = GustSpec> {
    scenario: Scenario<G>,
    flights: u64,
    seed: u64,
    coefficients: C,
    wind_speed: W,
    threads: Option<usize>,
    lanes: Lanes,
    /// `lanes` resolved for this CPU at build time (four with the AVX2 proof).
    width: LaneWidth,
    progress: Option<ProgressFn>,
    /// r = U_ref / V_H of the scenario's speed definition, derived at build time.
    flight_wind_ratio: f64,
    /// Set from outside to stop a run between tasks (`MonteCarloBuilder::interrupt`).
    interrupt: Option<Arc<AtomicBool>>,
    /// The run's key (seed and configuration digest), set at build time.
    key: RunKey,
    /// Empty moments about the values of flight 0, the shifts of every summary of the run
    /// (set at build time).
    origin: QuantityMoments,
    /// Start states in turn (flight i from `starts[i % len]`), or the scenario's one.
    starts: Option<Arc<[crate::state::RigidState]>>,
}

impl<C, W, G> std::fmt::Debug for MonteCarlo<C, W, G> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MonteCarlo")
            .field("scenario", &self.scenario.name)
            .field("flights", &self.flights)
            .field("seed", &self.seed)
            .field("threads", &self.threads)
            .field("lanes", &self.lanes)
            .finish_non_exhaustive()
    }
}

impl<C, W, G> MonteCarlo<C, W, G> {
    /// The same configuration with the coefficient model and V_H sampler replaced by `f`.
    fn map_parts<C2, W2>(self, f: impl FnOnce(C, W) -> (C2, W2)) -> MonteCarlo<C2, W2, G> {
        let (coefficients, wind_speed) = f(self.coefficients, self.wind_speed);
        MonteCarlo {
            scenario: self.scenario,
            flights: self.flights,
            seed: self.seed,
            coefficients,
            wind_speed,
            threads: self.threads,
            lanes: self.lanes,
            width: self.width,
            progress: self.progress,
            flight_wind_ratio: self.flight_wind_ratio,
            interrupt: self.interrupt,
            key: self.key,
            origin: self.origin,
            starts: self.starts,
        }
    }
}

/// Something that can be added to a summary.
trait Summarised {
    fn push_to(&self, s: &mut Summary);
}

/// The record of one flight: its [`SummaryRecord`] (computed once) or its failure, with what else
/// the caller keeps of it (`()` for summaries, the [`FlightOutcome`] for full runs).
#[derive(Debug, Clone)]
pub(crate) struct Record<X> {
    pub(crate) result: std::result::Result<SummaryRecord, FailureKind>,
    pub(crate) extra: X,
}

impl<X> Summarised for Record<X> {
    #[inline]
    fn push_to(&self, c: &mut Summary) {
        match &self.result {
            Ok(landing) => c.push_landed(landing),
            Err(k) => c.push_failed(*k),
        }
    }
}

impl<C: CoefficientModel, W: WindSpeedSampler, G: ParallelGust> MonteCarlo<C, W, G> {
    /// The scenario flown. Its [`wind.speed`](crate::scenario::WindSetup::speed) is the V_H distribution
    /// flown unless [`wind_speed_sampler`](MonteCarloBuilder::wind_speed_sampler) replaced it;
    /// [`wind_speed`](Self::wind_speed) is always the one flown.
    pub fn scenario(&self) -> &Scenario<G> {
        &self.scenario
    }
    /// The V_H sampler flown (the scenario's distribution unless the builder replaced it).
    pub fn wind_speed(&self) -> &W {
        &self.wind_speed
    }
    /// The run's key: its seed and the digest of its configuration ([`RunKey`]), carried by
    /// every summary and risk count it gives.
    pub fn key(&self) -> RunKey {
        self.key
    }
    /// Number of flights.
    pub fn flights(&self) -> u64 {
        self.flights
    }
    /// Master seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    fn simulation(&self) -> Result<Simulation<G, &C>> {
        self.scenario.prototype(&self.coefficients)
    }

    /// Flies flight 0 on `sim` (the run's prototype) and returns empty moments about its
    /// values: the shifts of the run's summaries ([`Summary`]). A quantity flight 0 does not
    /// have (it failed) gets 0, and V_H its sample when finite.
    fn origin(&self, sim: &mut Simulation<G, &C>) -> Result<QuantityMoments> {
        let record = match self.begin(sim, 0) {
            Ok(v_h) => match sim.run_halting() {
                Ok(c) => SummaryRecord::new(v_h, &c),
                Err(_) => SummaryRecord::unflown(v_h),
            },
            Err(Unflown::Failed(_, v_h)) => SummaryRecord::unflown(v_h),
            Err(Unflown::Fatal(e)) => return Err(*e),
        };
        Ok(QuantityMoments::about(&record))
    }

    /// The number of start states the flights cycle through (0 without
    /// [`MonteCarloBuilder::starts`]: the scenario's one start).
    pub(crate) fn start_count(&self) -> usize {
        self.starts.as_ref().map_or(0, |s| s.len())
    }

    /// Draws V_H for flight `index` and starts the flight on `sim`; returns the sampled V_H,
    /// or why the flight does not fly ([`Unflown`]).
    #[inline]
    fn begin(&self, sim: &mut Simulation<G, &C>, index: u64) -> std::result::Result<f64, Unflown> {
        let mut rng = flight_rng(self.seed, index);
        let v_h = self.wind_speed.sample_speed(&mut rng);
        if !(v_h.is_finite() && v_h > 0.0) {
            return Err(Unflown::Failed(FailureKind::InvalidWindSpeed, v_h));
        }
        let wind = MeanWind {
            wind_speed: v_h,
            flight_wind_ratio: self.flight_wind_ratio,
        };
        let start = match &self.starts {
            Some(s) => s[(index % s.len() as u64) as usize],
            None => self.scenario.initial_state,
        };
        match sim.restart(start, wind, rng) {
            Ok(()) => Ok(v_h),
            Err(e) => Err(Unflown::of(e, v_h)),
        }
    }

    /// Flies the flights of `range` `N` at a time on `sims`, their derivatives evaluated
    /// side by side in the lanes of `L` ([`Simulation::advance_lanes`]); a lane whose flight
    /// ends takes the next index, and the last flights of the range, once there are fewer
    /// than `N`, fly alone. Each flight's result is the one it has flown alone (bit for bit),
    /// so the lane width never changes results. Each ended flight is handed, as it ends, to
    /// `emit(sim, index, result)` (in the order the flights end, not in index order). An
    /// error that is not a flight's failure ([`FailureKind::of`]) is returned as it is, and
    /// ends the run. Not generic over what a run keeps of a flight: every entry point shares
    /// one copy of the step loop per lane width and kind of field (a dynamic call per flight).
    #[inline(always)]
    fn fly_range<L: Pack<N> + FlightLane, const N: usize, M: MeanWindOf>(
        &self,
        sims: &mut [Simulation<G, &C>; N],
        range: Range<u64>,
        emit: &mut Emit<'_, G, C>,
    ) -> Result<()> {
        let mut next = range.start;
        // (index, V_H) of the flight in each lane
        let mut lanes: [Option<(u64, f64)>; N] = [None; N];
        loop {
            for (lane, sim) in lanes.iter_mut().zip(sims.iter_mut()) {
                while lane.is_none() && next < range.end {
                    let i = next;
                    next += 1;
                    match self.begin(sim, i) {
                        Ok(v_h) => *lane = Some((i, v_h)),
                        Err(Unflown::Failed(kind, v_h)) => emit(sim, i, Err((kind, v_h))),
                        Err(Unflown::Fatal(e)) => return Err(*e),
                    }
                }
            }
            let results: [Option<std::result::Result<bool, Halt>>; N] = if N > 1 && lanes.iter().all(Option::is_some) {
                Simulation::advance_lanes::<L, N, M>(sims.each_mut()).map(Some)
            } else if let Some(j) = lanes.iter().position(Option::is_some) {
                // one lane, or fewer flights left than lanes: one at a time
                std::array::from_fn(|k| (k == j).then(|| sims[j].run_halting().map(|_| true)))
            } else {
                break;
            };
            for (j, result) in results.into_iter().enumerate() {
                let flown = match result {
                    None | Some(Ok(false)) => continue,
                    Some(Ok(true)) => Ok(*sims[j].contact().expect("the flight has ended")),
                    Some(Err(e)) => Err(e),
                };
                let (i, v_h) = lanes[j].take().expect("an active lane");
                let flown = match flown {
                    Ok(c) => Ok((v_h, c)),
                    Err(h) => {
                        // the public error and its sorter: one mapping from errors to kinds
                        let e = Error::from(h);
                        Err((FailureKind::of(&e).ok_or(e)?, v_h))
                    }
                };
                emit(&sims[j], i, flown);
            }
        }
        Ok(())
    }

    /// [`fly_range`](Self::fly_range) without a target feature, out of line (one copy per lane
    /// width and kind of field).
    #[inline(never)]
    fn fly_plain<L: Pack<N> + FlightLane, const N: usize, M: MeanWindOf>(
        &self,
        sims: &mut [Simulation<G, &C>; N],
        range: Range<u64>,
        emit: &mut Emit<'_, G, C>,
    ) -> Result<()> {
        self.fly_range::<L, N, M>(sims, range, emit)
    }

    /// Flies `range` with `fly`, turning each ended flight into a `T` with `make`, and appends
    /// them to `out` in index order.
    fn fly_in_order<T>(
        range: Range<u64>,
        out: &mut Vec<T>,
        make: &impl Fn(&Simulation<G, &C>, u64, Flown) -> T,
        fly: impl FnOnce(&mut Emit<'_, G, C>) -> Result<()>,
    ) -> Result<()> {
        let start = range.start;
        let mut slots: Vec<Option<T>> = (start..range.end).map(|_| None).collect();
        fly(&mut |sim, i, flown| slots[(i - start) as usize] = Some(make(sim, i, flown)))?;
        out.extend(
            slots
                .into_iter()
                .map(|s| s.expect("every flight of the range has flown")),
        );
        Ok(())
    }

    /// Flies every flight of `range` (in parallel where enabled), turning each into a `T`
    /// with `make`; folds them into `summary` in index order, hands them, in index order and
    /// in pieces, to `consume`, and reports progress.
    fn drive<T: Send + Summarised>(
        &self,
        range: Range<u64>,
        summary: &mut Summary,
        make: impl Fn(&Simulation<G, &C>, u64, Flown) -> T + Sync,
        consume: impl FnMut(&mut Vec<T>) + Send,
    ) -> Result<()> {
        // the kind of field is chosen once per run: each lane loop holds one copy of the step
        let sc = &self.scenario;
        with_mean_kind!(sc.wind.surface_pressure.is_some(), sc.wind.field, M => self.drive_in::<T, M>(range, summary, make, consume))
    }

    /// [`drive`](Self::drive) with the mean wind evaluated by `M`.
    fn drive_in<T: Send + Summarised, M: MeanWindOf>(
        &self,
        range: Range<u64>,
        summary: &mut Summary,
        make: impl Fn(&Simulation<G, &C>, u64, Flown) -> T + Sync,
        consume: impl FnMut(&mut Vec<T>) + Send,
    ) -> Result<()> {
        self.check_range(&range)?;
        let proto = self.simulation()?;
        let fold = Mutex::new(Fold::new(self, range.clone(), summary, consume));
        // a task of `$n` lanes: `$fly` flies the range into `emit`, in index order into `o`
        macro_rules! task {
            ($n:literal, |$sims:ident, $r:ident, $emit:ident| $fly:expr) => {
                &|$sims: &mut [_; $n], $r: Range<u64>, o: &mut Vec<T>| {
                    Self::fly_in_order($r.clone(), o, &make, |$emit| $fly)
                }
            };
        }
        self.in_pool(|| match self.width {
            LaneWidth::One => self.stream(
                &proto,
                range,
                &fold,
                task!(1, |sims, r, emit| self.fly_plain::<f64, 1, M>(sims, r, emit)),
            ),
            #[cfg(target_arch = "x86_64")]
            LaneWidth::Four(avx2) => self.stream(
                &proto,
                range,
                &fold,
                task!(4, |sims, r, emit| self.fly_range_avx2::<M>(avx2, sims, r, emit)),
            ),
            #[cfg(target_arch = "x86_64")]
            LaneWidth::Eight(avx512) => self.stream(
                &proto,
                range,
                &fold,
                task!(8, |sims, r, emit| self.fly_range_avx512::<M>(avx512, sims, r, emit)),
            ),
            LaneWidth::Two => self.stream(
                &proto,
                range,
                &fold,
                task!(2, |sims, r, emit| self.fly_plain::<F2, 2, M>(sims, r, emit)),
            ),
        })?;
        fold.into_inner().unwrap_or_else(|e| e.into_inner()).finish()
    }

    /// [`fly_range`](Self::fly_range) with four AVX2 lanes; the proof `_avx2` makes it safe.
    #[cfg(target_arch = "x86_64")]
    #[inline]
    fn fly_range_avx2<M: MeanWindOf>(
        &self,
        _avx2: Avx2,
        sims: &mut [Simulation<G, &C>; 4],
        range: Range<u64>,
        emit: &mut Emit<'_, G, C>,
    ) -> Result<()> {
        /// The same, compiled with AVX2.
        #[target_feature(enable = "avx2")]
        fn compiled<C: CoefficientModel, W: WindSpeedSampler, G: ParallelGust, M: MeanWindOf>(
            mc: &MonteCarlo<C, W, G>,
            sims: &mut [Simulation<G, &C>; 4],
            range: Range<u64>,
            emit: &mut Emit<'_, G, C>,
        ) -> Result<()> {
            mc.fly_range::<F4, 4, M>(sims, range, emit)
        }
        // SAFETY: an `Avx2` proof exists only on a CPU with AVX2 (`Avx2::detect`).
        unsafe { compiled::<C, W, G, M>(self, sims, range, emit) }
    }

    /// [`fly_range`](Self::fly_range) with eight AVX-512 lanes; the proof `_avx512` makes it
    /// safe.
    #[cfg(target_arch = "x86_64")]
    #[inline]
    fn fly_range_avx512<M: MeanWindOf>(
        &self,
        _avx512: Avx512,
        sims: &mut [Simulation<G, &C>; 8],
        range: Range<u64>,
        emit: &mut Emit<'_, G, C>,
    ) -> Result<()> {
        /// The same, compiled with AVX-512F.
        #[target_feature(enable = "avx512f")]
        fn compiled<C: CoefficientModel, W: WindSpeedSampler, G: ParallelGust, M: MeanWindOf>(
            mc: &MonteCarlo<C, W, G>,
            sims: &mut [Simulation<G, &C>; 8],
            range: Range<u64>,
            emit: &mut Emit<'_, G, C>,
        ) -> Result<()> {
            mc.fly_range::<F8, 8, M>(sims, range, emit)
        }
        // SAFETY: an `Avx512` proof exists only on a CPU with AVX-512F (`Avx512::detect`).
        unsafe { compiled::<C, W, G, M>(self, sims, range, emit) }
    }

    /// Threads that fly: the pool's (inside [`in_pool`](Self::in_pool)), or 1.
    fn workers(&self) -> usize {
        #[cfg(feature = "parallel")]
        if self.threads != Some(1) {
            return rayon::current_num_threads();
        }
        1
    }

    /// Runs `f` on the run's thread pool: the global pool, or (with `threads(n)`, n > 1) a pool
    /// of n threads, made on first use and kept for the life of the process (one per thread
    /// count), so that a run does not pay for starting threads.
    fn in_pool<T: Send>(&self, f: impl FnOnce() -> T + Send) -> Result<T> {
        #[cfg(feature = "parallel")]
        if let Some(n) = self.threads.filter(|&n| n > 1) {
            return Ok(pool(n)?.install(f));
        }
        Ok(f())
    }

    fn check_range(&self, range: &Range<u64>) -> Result<()> {
        if range.start >= range.end {
            return Err(Error::InvalidParameter {
                name: "range.end",
                value: range.end as f64,
                reason: "the range of flight indices must be non-empty",
            });
        }
        Ok(())
    }
}

/// The cached pool of `n` threads ([`MonteCarlo::in_pool`]).
#[cfg(feature = "parallel")]
fn pool(n: usize) -> Result<Arc<rayon::ThreadPool>> {
    use std::collections::HashMap;
    use std::sync::OnceLock;
    static POOLS: OnceLock<Mutex<HashMap<usize, Arc<rayon::ThreadPool>>>> = OnceLock::new();
    let mut pools = POOLS
        .get_or_init(|| Mutex::new(HashMap::new()))
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    if let Some(p) = pools.get(&n) {
        return Ok(p.clone());
    }
    let p = Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|_| Error::InvalidParameter {
                name: "threads",
                value: n as f64,
                reason: "could not start a thread pool of this size",
            })?,
    );
    pools.insert(n, p.clone());
    Ok(p)
}
