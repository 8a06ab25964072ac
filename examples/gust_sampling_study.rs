//! Gust-sampling study (Sect. 3.3, Fig. 7): landing scatter and statistics for the paper's five
//! sampling schemes at h = 0.05 s.
//!
//! `cargo run --release --example gust_sampling_study -- [--direction D] [--flights N] [--seed S] [--out DIR]`

mod support;

use std::path::PathBuf;
use support::{range_of, Args, Chart};
use windborne::aero::AnalyticPlate;
use windborne::scenario::{kordi_scenario_deg, wind_tunnel_targets_deg};
use windborne::studies::gust_sampling_study;

fn main() -> std::process::ExitCode {
    support::exit_on_error(run())
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse("gust_sampling_study [--direction D=0] [--flights N=2000] [--seed S=2010] [--out DIR]");
    let dir: f64 = args.get("direction", 0.0);
    let flights: u64 = args.get("flights", 2000);
    let seed: u64 = args.get("seed", 2010);
    let out = PathBuf::from(args.raw("out").unwrap_or("target/windborne/gust_sampling_study"));
    std::fs::create_dir_all(&out)?;
    let results = gust_sampling_study(&kordi_scenario_deg(dir)?, &AnalyticPlate::default(), flights, seed)?;
    let t = wind_tunnel_targets_deg(dir);
    println!("θ_w = {dir}°, {flights} flights, h = 0.05 s");
    println!("  scheme     X_avg   Z_avg   X_σ    Z_σ");
    if let Some(t) = t {
        println!(
            "  tunnel    {:>6.1}  {:>6.1} {:>6.1} {:>6.1}",
            t.x_mean.unwrap_or(f64::NAN),
            t.z_mean.unwrap_or(f64::NAN),
            t.x_std.unwrap_or(f64::NAN),
            t.z_std.unwrap_or(f64::NAN)
        );
    }
    let all = results.iter().flat_map(|r| r.landings.iter().copied());
    let (xr, zr) = (
        range_of(all.clone().map(|p| p.0), 0.05),
        range_of(all.map(|p| p.1), 0.05),
    );
    for r in &results {
        let s = r.stats;
        println!(
            "  {:<9} {:>6.1}  {:>6.1} {:>6.1} {:>6.1}",
            r.scheme.label(),
            s.landing_x.mean,
            s.landing_z.mean,
            s.landing_x.std_dev,
            s.landing_z.std_dev
        );
        let mut ch = Chart::new(
            &format!("Landing, θ_w = {dir}°, sampling {}", r.scheme.label()),
            "x (m)",
            "z (m)",
            xr,
            zr,
        );
        ch.scatter(&r.landings, "#1f77b4", 1.5);
        std::fs::write(
            out.join(format!("landing_{}.svg", r.scheme.label().replace([' ', '.'], "_"))),
            ch.finish(),
        )?;
    }
    println!("plots written to {}", out.display());
    Ok(())
}
