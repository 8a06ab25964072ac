//! Monte Carlo throughput and memory check: a summarised run of the 0° Kordi scenario
//! (per-stage uniform gusts, h = 0.05 s), outcomes not stored.
//!
//! `cargo run --release --example throughput -- [--flights N=200000] [--threads T] [--lanes 1|2|4] [--field F]`
//! (run under `/usr/bin/time -v` to read the peak resident memory).
//!
//! `--field`: `paper` (default: the paper's uniform wind, no building), `uniform-building` (the
//! same with the source building solid), `profile` (open-country profile, building solid),
//! `prime-wake` (profile with the PRIME wake, building solid), `grid-wake` (the same wake
//! tabulated on a grid like the CFD export's, as a gridded field), or `grid:FILE` (a gridded
//! field file with the source building solid).

mod support;

use clap::Parser;
use support::cfd_axes::cfd_like_axes;
use windborne::montecarlo::{Lanes, MonteCarlo};
use windborne::scenario::{kordi_paper_scenario_deg, kordi_placed_grid, kordi_scenario_with_deg, KordiField, Scenario};
use windborne::wind::{GriddedField, WindFieldSpec};

fn scenario(name: &str) -> Result<Scenario, Box<dyn std::error::Error>> {
    Ok(match name {
        "paper" => kordi_paper_scenario_deg(0.0)?,
        "uniform-building" => kordi_scenario_with_deg(0.0, KordiField::Uniform, true)?,
        "profile" => kordi_scenario_with_deg(0.0, KordiField::Profile, true)?,
        "prime-wake" => kordi_scenario_with_deg(0.0, KordiField::PrimeWake, true)?,
        "grid-wake" => {
            let mut sc = kordi_scenario_with_deg(0.0, KordiField::PrimeWake, true)?;
            let WindFieldSpec::Wake(w) = &sc.wind_field else {
                unreachable!()
            };
            let (x, y, z) = cfd_like_axes();
            sc.wind_field = kordi_placed_grid(GriddedField::sample(w, x, y, z, 0.0)?)?.into();
            sc
        }
        other => {
            let file = other
                .strip_prefix("grid:")
                .ok_or(format!("unknown --field `{other}`"))?;
            let mut sc = kordi_scenario_with_deg(0.0, KordiField::Uniform, true)?;
            sc.wind_field = kordi_placed_grid(GriddedField::load(file)?)?.into();
            sc
        }
    })
}

fn main() -> std::process::ExitCode {
    support::exit_on_error(run())
}

/// Monte Carlo throughput of the 0° Kordi scenario (per-stage uniform gusts, h = 0.05 s),
/// summarised without storing outcomes (run under `/usr/bin/time -v` for the peak memory).
#[derive(Parser, Debug)]
#[command(name = "throughput")]
struct Cli {
    /// Flights, at least 1
    #[arg(long, default_value_t = 200_000, value_parser = clap::value_parser!(u64).range(1..))]
    flights: u64,
    /// Worker threads [default: all cores]
    #[arg(long)]
    threads: Option<usize>,
    /// Flights per SIMD register: 1, 2 or 4 [default: 4 with AVX2, else 2]
    #[arg(long, value_parser = ["1", "2", "4"])]
    lanes: Option<String>,
    /// Master seed
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Mean wind field: paper (uniform, no building), uniform-building, profile, prime-wake,
    /// grid-wake (the wake tabulated on a CFD-like grid) or grid:FILE (the source building solid)
    #[arg(long, default_value = "paper")]
    field: String,
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let cli = Cli::parse();
    let (n, seed) = (cli.flights, cli.seed);
    let sc = scenario(&cli.field)?;
    let mut b = MonteCarlo::builder(sc).flights(n).seed(seed);
    if let Some(t) = cli.threads {
        b = b.threads(t);
    }
    if let Some(l) = cli.lanes.map(|l| l.parse::<usize>()).transpose()? {
        b = b.lanes(match l {
            1 => Lanes::One,
            2 => Lanes::Two,
            4 => Lanes::Four,
            _ => return Err(format!("--lanes must be 1, 2 or 4, not {l}").into()),
        });
    }
    let mc = b.build()?;
    let t = std::time::Instant::now();
    let s = mc.run_summary()?.totals();
    let dt = t.elapsed().as_secs_f64();
    println!(
        "{n} flights in {dt:.2} s = {:.0} flights/s; landed {} ({} on a building), failed {}; mean x {:.3} m",
        n as f64 / dt,
        s.tally.landed,
        s.tally.building_contacts,
        s.tally.failed(),
        s.landing_x.mean
    );
    Ok(())
}
