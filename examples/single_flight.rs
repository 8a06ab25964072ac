//! One deterministic roof-panel flight (Kordi et al. 2010 start, no gusts): prints the impact
//! and writes the trajectory as CSV.
//!
//! ```text
//! cargo run --release --example single_flight -- [direction_deg] [wind_speed] [time_step] [out.csv]
//! ```

use std::fmt::Write as _;
use windborne::prelude::*;
use windborne::scenario::{interpolated_row_deg, start_state};

fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!(
            "usage: single_flight [direction_deg=0] [wind_speed=Table-1 mean] [time_step=0.05] [out=single_flight.csv]"
        );
        return Ok(());
    }
    let direction: f64 = args.first().map(|s| s.parse()).transpose()?.unwrap_or(0.0);
    let v_h: f64 = match args.get(1) {
        Some(s) => s.parse()?,
        None => interpolated_row_deg(direction)?.speed_mean,
    };
    let h: f64 = args.get(2).map(|s| s.parse()).transpose()?.unwrap_or(0.05);
    let out = args.get(3).cloned().unwrap_or_else(|| "single_flight.csv".into());

    let mut sim = Simulation::builder()
        .plate(Plate::roof_sheathing())
        .initial_state(start_state(direction.to_radians()))
        .wind_speed(v_h)
        .time_step(h)
        .record_planes(&[20.0, 30.0])
        .build()?;
    let mut csv = String::from("t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz\n");
    let impact = sim.run_observed(|t, s| {
        let q = s.canonicalized().orientation;
        let _ = writeln!(
            csv,
            "{t},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            s.position.x,
            s.position.y,
            s.position.z,
            s.velocity.x,
            s.velocity.y,
            s.velocity.z,
            q.w,
            q.x,
            q.y,
            q.z,
            s.angular_velocity.x,
            s.angular_velocity.y,
            s.angular_velocity.z
        );
    })?;
    std::fs::write(&out, csv)?;

    let p = impact.position();
    let v = impact.velocity();
    println!("roof panel, θ_w = {direction}°, V_H = {v_h} m/s, h = {h} s");
    println!("  flight time      {:.5} s", impact.time());
    println!("  landing (x, z)   ({:.4}, {:.4}) m", p.x, p.z);
    println!(
        "  impact velocity  ({:.4}, {:.4}, {:.4}) m/s, |v| = {:.3} m/s, |v|/V_H = {:.5}",
        v.x,
        v.y,
        v.z,
        impact.speed,
        impact.speed / v_h
    );
    println!("  momentum         {:.2} kg m/s", impact.momentum);
    println!(
        "  kinetic energy   {:.1} J (translational {:.1} J, rotational {:.1} J)",
        impact.kinetic_energy.total(),
        impact.kinetic_energy.translational,
        impact.kinetic_energy.rotational
    );
    for c in &impact.crossings {
        println!(
            "  plane x = {:>4} m at t = {:.5} s, y = {:.4} m, z = {:.4} m, |v| = {:.3} m/s",
            c.plane_x,
            c.time,
            c.position.y,
            c.position.z,
            c.velocity.length()
        );
    }
    println!("trajectory written to {out}");
    Ok(())
}
