//! The main job: the paper's probabilistic trajectory model for the Kordi et al. (2010) roof
//! panel at the five wind directions, compared side by side with the wind-tunnel data.
//!
//! ```text
//! cargo run --release --example roof_panel -- --help
//! ```

mod support;

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use std::fmt::Write as _;
use std::path::PathBuf;
use support::scenario_args::ScenarioArgs;
use support::{bin_counts, range_of, Chart};
use windborne::montecarlo::MonteCarlo;
use windborne::scenario::{wind_tunnel_targets_deg, PAPER_SIMULATED};
use windborne::stats::{fit_lognormal, kolmogorov_p_value, ks_lognormal, ks_statistic};

/// Monte Carlo flights of the Kordi et al. (2010) roof panel at the five wind directions,
/// compared with the wind tunnel (Tables 5 and 6, distribution fits, plots).
#[derive(Parser, Debug)]
#[command(name = "roof_panel", allow_negative_numbers = true)]
struct Cli {
    /// Flights per direction, at least 10 (the distribution fits need them) [default: the
    /// Table 4 counts 2000/750/1750/1500/2000]
    #[arg(long, value_parser = support::at_least::<10>)]
    flights: Option<u64>,
    /// Master seed
    #[arg(long, default_value_t = 2010)]
    seed: u64,
    /// RK4 time step, s
    #[arg(long, default_value_t = 0.05)]
    dt: f64,
    /// Wind directions θ_w, degrees, comma-separated
    #[arg(long, value_delimiter = ',', default_value = "0,15,30,45,60", value_parser = support::direction_deg)]
    direction: Vec<f64>,
    /// Output folder [default: <cargo target dir>/windborne/roof_panel]
    #[arg(long)]
    out: Option<PathBuf>,
    /// Worker threads [default: all cores]
    #[arg(long)]
    threads: Option<usize>,
    /// Parametric-bootstrap replicates for the KS p-value
    #[arg(long, default_value_t = 500)]
    bootstrap: usize,
    /// The scenario
    #[command(flatten)]
    scenario: ScenarioArgs,
}

fn main() -> std::process::ExitCode {
    support::exit_on_error(run())
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let cli = Cli::parse();
    let (seed, dt, directions, flights, threads) = (cli.seed, cli.dt, cli.direction, cli.flights, cli.threads);
    let replicates = cli.bootstrap;
    let out = cli.out.unwrap_or_else(|| support::default_out("roof_panel"));
    support::create_dir(&out)?;

    let started = std::time::Instant::now();
    let mut t5 = String::new();
    let mut t6 = String::new();
    let mut fits = String::new();
    let mut total_flights = 0;
    for &dir in &directions {
        let scenario = cli.scenario.scenario(dir, "preset")?;
        let n = flights.unwrap_or(scenario.flights);
        let bar = ProgressBar::new(n).with_message(format!("θ_w = {dir:>4}°"));
        bar.set_style(ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} flights")?.progress_chars("=> "));
        let b2 = bar.clone();
        let mut scenario = scenario;
        scenario.integration.time_step = dt;
        let mut builder = MonteCarlo::builder(scenario)
            .flights(n)
            .seed(seed)
            .progress(move |d, _| b2.set_position(d));
        if let Some(t) = threads {
            builder = builder.threads(t);
        }
        let run = builder.build()?.run()?;
        bar.finish();
        total_flights += n;
        let s = run.summary.totals();

        // Table 5: landing statistics
        let tunnel = wind_tunnel_targets_deg(dir);
        let paper = PAPER_SIMULATED.iter().find(|p| p.direction_deg == dir);
        let f = |v: Option<f64>| v.map_or("   –".to_string(), |v| format!("{v:>4.0}"));
        let err = tunnel.and_then(|t| t.x_mean).map_or("    –".into(), |x| {
            format!("{:>+5.0}%", 100.0 * (s.landing_x.mean - x) / x)
        });
        let perr = match (tunnel.and_then(|t| t.x_mean), paper.and_then(|p| p.x_mean)) {
            (Some(t), Some(p)) => format!("{:>+5.0}%", 100.0 * (p - t) / t),
            _ => "    –".into(),
        };
        let _ = writeln!(
            t5,
            "{dir:>5}° {:>6} {:>8.3} | {} {} {} {} | {:>5.1} {:>5.1} {:>5.1} {:>5.1} | {err:>7} | {perr:>7} | {:>3}",
            s.tally.ground_landings(),
            s.tally.contact_fraction(),
            f(tunnel.and_then(|t| t.x_mean)),
            f(tunnel.and_then(|t| t.z_mean)),
            f(tunnel.and_then(|t| t.x_std)),
            f(tunnel.and_then(|t| t.z_std)),
            s.landing_x.mean,
            s.landing_z.mean,
            s.landing_x.std_dev,
            s.landing_z.std_dev,
            s.tally.failed()
        );
        // Table 6: normalised impact speed
        let g = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.2}"));
        let _ = writeln!(
            t6,
            "{dir:>5}° | {:>5} {:>5} | {:>5} {:>5} | {:>5.3} {:>5.3} | {:>5.3} {:>5.3}",
            g(tunnel.and_then(|t| t.v_mag_mean)),
            g(tunnel.and_then(|t| t.v_mag_std)),
            g(paper.and_then(|p| p.v_mag_mean)),
            g(paper.and_then(|p| p.v_mag_std)),
            s.v_mag.mean,
            s.v_mag.std_dev,
            s.v_x.mean,
            s.v_x.std_dev
        );
        // lognormal fit of V̄_mag with KS (classical and parametric bootstrap)
        let v: Vec<f64> = run
            .outcomes
            .iter()
            .filter(|o| o.surface.is_ground())
            .map(|o| o.v_mag)
            .collect();
        let fit = if v.len() < 10 {
            // every panel (or all but a few) ended on the building: nothing to fit
            let _ = writeln!(fits, "{dir:>5}° | {} flights on the ground: no fit", v.len());
            None
        } else {
            let fit = fit_lognormal(&v)?;
            let ks = ks_lognormal(&v, replicates, seed)?;
            let _ = writeln!(
                fits,
                "{dir:>5}° | μ = {:>7.4}  σ = {:.4} | D = {:.4} | p = {:.3} | p_boot = {:.3}",
                fit.mu,
                fit.sigma,
                ks.statistic,
                ks.p_value,
                ks.bootstrap_p_value.unwrap_or(f64::NAN)
            );
            debug_assert!((kolmogorov_p_value(ks_statistic(&v, |x| fit.cdf(x)), v.len()) - ks.p_value).abs() < 1e-12);
            Some(fit)
        };

        // per-flight CSV
        let mut csv = String::from("index,wind_speed,flight_time,x,y,z,vx,vy,vz,v_mag,v_x,momentum,energy_translational,energy_rotational,y20,z20,y30,z30\n");
        for o in &run.outcomes {
            let plane = |x: f64| {
                o.crossings
                    .iter()
                    .find(|c| c.plane_x == x)
                    .map_or((f64::NAN, f64::NAN), |c| (c.position.y, c.position.z))
            };
            let (p20, p30) = (plane(20.0), plane(30.0));
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                o.index,
                o.wind_speed,
                o.flight_time,
                o.landing.x,
                o.landing.y,
                o.landing.z,
                o.impact_velocity.x,
                o.impact_velocity.y,
                o.impact_velocity.z,
                o.v_mag,
                o.v_x,
                o.momentum,
                o.kinetic_energy.translational,
                o.kinetic_energy.rotational,
                p20.0,
                p20.1,
                p30.0,
                p30.1
            );
        }
        for f in &run.failures {
            let _ = writeln!(
                csv,
                "# failed flight {}: {:?} (V_H = {})",
                f.index, f.kind, f.wind_speed
            );
        }
        support::write(out.join(format!("flights_{dir}.csv")), csv)?;

        // landing scatter (Fig. 12) with the wind-tunnel mean ± σ box
        let pts: Vec<(f64, f64)> = run
            .outcomes
            .iter()
            .filter(|o| o.surface.is_ground())
            .map(|o| (o.landing.x, o.landing.z))
            .collect();
        let xr = range_of(pts.iter().map(|p| p.0).chain([0.0]), 0.05);
        let zr = range_of(pts.iter().map(|p| p.1).chain([0.0]), 0.1);
        let mut ch = Chart::new(
            &format!("Landing positions, θ_w = {dir}° ({} flights)", pts.len()),
            "x (m)",
            "z (m)",
            xr,
            zr,
        );
        ch.scatter(&pts, "#1f77b4", 1.6);
        if let Some(t) = tunnel {
            if let (Some(xm), Some(zm), Some(xs), Some(zs)) = (t.x_mean, t.z_mean, t.x_std, t.z_std) {
                ch.rect((xm - xs, zm - zs), (xm + xs, zm + zs), "#d62728");
                ch.scatter(&[(xm, zm)], "#d62728", 5.0);
                ch.legend(1, "#d62728", "wind tunnel mean ± σ");
            }
        }
        ch.rect(
            (
                s.landing_x.mean - s.landing_x.std_dev,
                s.landing_z.mean - s.landing_z.std_dev,
            ),
            (
                s.landing_x.mean + s.landing_x.std_dev,
                s.landing_z.mean + s.landing_z.std_dev,
            ),
            "#1f77b4",
        );
        ch.legend(0, "#1f77b4", "model flights, mean ± σ");
        support::write(out.join(format!("landing_{dir}.svg")), ch.finish())?;

        // V̄_mag histogram with the fitted lognormal (Fig. 18)
        if let Some(fit) = fit {
            let (lo, hi) = range_of(v.iter().copied(), 0.1);
            let counts = bin_counts(&v, lo, hi, 30);
            let peak = counts.iter().copied().max().unwrap_or(1) as f64 / (v.len() as f64 * (hi - lo) / 30.0);
            let curve: Vec<(f64, f64)> = (0..=200)
                .map(|k| lo + (hi - lo) * k as f64 / 200.0)
                .map(|x| (x, fit.pdf(x)))
                .collect();
            let top = curve.iter().map(|p| p.1).fold(peak, f64::max) * 1.1;
            let mut ch = Chart::new(
                &format!("V̄_mag at impact, θ_w = {dir}°"),
                "V̄_mag = |v|/V_H",
                "probability density",
                (lo, hi),
                (0.0, top),
            );
            ch.histogram(lo, hi, &counts, "#1f77b4");
            ch.line(&curve, "#d62728", 2.0);
            ch.legend(0, "#1f77b4", "model");
            ch.legend(1, "#d62728", &format!("lognormal μ={:.3} σ={:.3}", fit.mu, fit.sigma));
            support::write(out.join(format!("v_mag_{dir}.svg")), ch.finish())?;
        }
    }
    let elapsed = started.elapsed().as_secs_f64();

    println!(
        "\nTable 5 — landing position (m), wind tunnel (Kordi et al. 2010) vs this model (seed {seed}, h = {dt} s)"
    );
    println!("  θ_w  ground contacts |       tunnel        |          model          | ε_Xavg  | paper's | failed");
    println!("                       | Xavg Zavg   Xσ   Zσ |  Xavg  Zavg    Xσ    Zσ |  (ours) |  ε_Xavg |");
    println!("  (ground: flights landed on the ground, which the statistics cover; contacts: fraction ended on the source building)");
    print!("{t5}");
    println!("\nTable 6 — normalised impact speed V̄_mag = |v|/V_H (and V̄_x of this model)");
    println!("   θ_w |    tunnel   |    paper    |    model    |  model v_x  ");
    println!("       |   avg     σ |   avg     σ |   avg     σ |   avg     σ ");
    print!("{t6}");
    println!("\nLognormal fit of V̄_mag (MLE on logs), one-sample KS: classical p (optimistic: fitted to the same data) and parametric-bootstrap p ({replicates} refits)");
    print!("{fits}");
    println!(
        "\n{total_flights} flights in {elapsed:.2} s ({:.0} flights/s including fits and output)",
        total_flights as f64 / elapsed
    );
    println!("per-flight CSV and SVG plots written to {}", out.display());
    Ok(())
}
