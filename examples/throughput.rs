//! Monte Carlo throughput and memory check: a summarised run of the 0° Kordi scenario
//! (per-stage uniform gusts, h = 0.05 s), outcomes not stored.
//!
//! `cargo run --release --example throughput -- [--flights N=200000] [--threads T]`
//! (run under `/usr/bin/time -v` to read the peak resident memory).

mod support;

use support::Args;
use windborne::montecarlo::MonteCarlo;
use windborne::scenario::kordi_scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse("throughput [--flights N=200000] [--threads T] [--seed S=1]");
    let n: u64 = args.get("flights", 200_000);
    let seed: u64 = args.get("seed", 1);
    let mut b = MonteCarlo::builder(kordi_scenario(0.0)?).flights(n).seed(seed);
    if let Some(t) = args.opt::<usize>("threads") {
        b = b.threads(t);
    }
    let mc = b.build()?;
    let t = std::time::Instant::now();
    let s = mc.run_summary()?.totals();
    let dt = t.elapsed().as_secs_f64();
    println!(
        "{n} flights in {dt:.2} s = {:.0} flights/s; landed {}, failed {}; mean x {:.3} m",
        n as f64 / dt,
        s.tally.landed,
        s.tally.failed(),
        s.landing_x.mean
    );
    Ok(())
}
