//! Gust-sampling study (Sect. 3.3, Fig. 7).

use crate::aero::CoefficientModel;
use crate::error::{Error, Result};
use crate::gust::{GustSpec, PaperScheme, UniformGust};
use crate::montecarlo::{MonteCarlo, SummaryStats};
use crate::scenario::Scenario;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// Landing statistics and points for one sampling scheme.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SamplingResult {
    /// The scheme.
    pub scheme: PaperScheme,
    /// Summary statistics of the run.
    pub stats: SummaryStats,
    /// Landing points (x, z), m, in flight order.
    pub landings: Vec<(f64, f64)>,
}

/// Monte Carlo runs of `scenario` (whose gust must be [`GustSpec::Uniform`]; its factors are
/// kept) under each of the paper's five sampling schemes, same seed and time step.
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `scenario.gust` when the
/// gust model is not uniform; any error of the Monte Carlo runs.
pub fn gust_sampling_study<C: CoefficientModel + Clone>(
    scenario: &Scenario,
    coefficients: &C,
    flights: u64,
    seed: u64,
) -> Result<Vec<SamplingResult>> {
    gust_sampling_study_interruptible(scenario, coefficients, flights, seed, &Arc::new(AtomicBool::new(false)))
}

/// [`gust_sampling_study`] that stops when `interrupt` is set: every run watches the flag
/// ([`MonteCarloBuilder::interrupt`](crate::montecarlo::MonteCarloBuilder::interrupt)). A flag
/// that is never set gives [`gust_sampling_study`]'s result, bit for bit.
///
/// # Errors
/// Those of [`gust_sampling_study`]; [`Error::Interrupted`] once the flag is set.
pub fn gust_sampling_study_interruptible<C: CoefficientModel + Clone>(
    scenario: &Scenario,
    coefficients: &C,
    flights: u64,
    seed: u64,
    interrupt: &Arc<AtomicBool>,
) -> Result<Vec<SamplingResult>> {
    let GustSpec::Uniform(base) = &scenario.gust else {
        return Err(Error::InvalidSetting {
            name: "scenario.gust",
            value: format!("{:?}", scenario.gust),
            reason: "the gust-sampling study needs uniform gusts",
        });
    };
    PaperScheme::ALL
        .iter()
        .map(|&scheme| {
            let gust = UniformGust::new(base.vertical_max, base.lateral_max, scheme.pattern())?;
            let scenario = Scenario {
                gust: GustSpec::Uniform(gust),
                ..scenario.clone()
            };
            let run = MonteCarlo::builder(scenario)
                .coefficients(coefficients.clone())
                .flights(flights)
                .seed(seed)
                .interrupt(interrupt.clone())
                .build()?
                .run()?;
            Ok(SamplingResult {
                scheme,
                stats: run.summary.totals(),
                landings: run.outcomes.iter().map(|o| (o.landing.x, o.landing.z)).collect(),
            })
        })
        .collect()
}
