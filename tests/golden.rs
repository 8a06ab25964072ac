//! Golden test: a digest of the first outcomes for a fixed seed, pinned on x86_64 Linux.
//!
//! If this fails, results for a seed have changed: that is a breaking change and must be
//! recorded in CHANGELOG.md (and the digest updated) — see "Reproducibility" in README.md.
//! Floating-point results are reproducible on one platform and toolchain; other targets may
//! differ in the last bits of libm functions (atan2, tanh, exp, ln), so the pin is platform
//! specific.

use windborne::montecarlo::{FlightOutcome, MonteCarlo};
use windborne::scenario::kordi_paper_scenario_deg;

fn fnv1a(words: impl Iterator<Item = u64>) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for w in words {
        for b in w.to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01B3);
        }
    }
    h
}

/// FNV-1a of the bits of `fields` of the first 64 outcomes of the paper's scenario at
/// `direction`, seed 2010.
fn digest<const N: usize>(direction: f64, fields: impl Fn(&FlightOutcome) -> [f64; N]) -> u64 {
    let run = MonteCarlo::builder(kordi_paper_scenario_deg(direction).unwrap())
        .flights(64)
        .seed(2010)
        .build()
        .unwrap()
        .run()
        .unwrap();
    fnv1a(run.outcomes.iter().flat_map(|o| fields(o).map(f64::to_bits)))
}

fn trajectory(o: &FlightOutcome) -> [f64; 7] {
    [
        o.wind_speed,
        o.flight_time,
        o.landing.x,
        o.landing.z,
        o.impact_velocity.x,
        o.impact_velocity.y,
        o.impact_velocity.z,
    ]
}

fn risk(o: &FlightOutcome) -> [f64; 4] {
    [
        o.momentum,
        o.kinetic_energy.translational,
        o.kinetic_energy.rotational,
        o.v_mag,
    ]
}

#[test]
#[cfg(all(target_arch = "x86_64", target_os = "linux"))]
fn first_outcomes_digest_is_pinned() {
    let got = [digest(0.0, trajectory), digest(30.0, trajectory)];
    eprintln!("digests: {:#018x} {:#018x}", got[0], got[1]);
    assert_eq!(
        got,
        [0xa3c9_3f96_c9c7_1dd2, 0x80dd_2505_2ee3_7510],
        "results for seed 2010 changed: a breaking change (see CHANGELOG.md)"
    );
}

/// The risk outputs (momentum, translational and rotational energy, V̄_mag) of the same
/// flights, pinned apart so that the first digest stays comparable with earlier versions.
#[test]
#[cfg(all(target_arch = "x86_64", target_os = "linux"))]
fn risk_outputs_digest_is_pinned() {
    let got = [digest(0.0, risk), digest(30.0, risk)];
    eprintln!("risk digests: {:#018x} {:#018x}", got[0], got[1]);
    assert_eq!(
        got,
        [0xe138_0833_e297_8900, 0xc6dd_534f_cc7f_5a53],
        "risk outputs for seed 2010 changed: a breaking change (see CHANGELOG.md)"
    );
}

/// One deterministic flight (no RNG; on the path only the crate's own atan2 and exponential,
/// IEEE arithmetic and square roots — and one libm call, the plate diagonal's `f64::hypot`,
/// which libms need not round alike), started from a state given by its bits, pinned on
/// every platform. A platform where this fails shows a libm dependence (most likely that
/// `hypot`) that the crate's reproducibility claim must then name.
#[test]
fn deterministic_flight_bits_are_the_same_on_every_platform() {
    use windborne::prelude::*;
    // the 0° Kordi start, R_y(0)(0.60, 7.56, 3.70) and q_z(71.6°) as `start_state(0)` gives
    // it here (its sin and cos come from libm, so the test takes their bits instead)
    let start = RigidState::at_rest(
        glam::DVec3::new(0.6, 7.56, 3.7),
        glam::DQuat::from_xyzw(
            0.0,
            0.0,
            f64::from_bits(0x3FE2_B7F9_2873_A83E),
            f64::from_bits(0x3FE9_F43C_1C30_E58E),
        ),
    );
    let mut sim = Simulation::builder()
        .initial_state(start)
        .wind_speed(56.0)
        .time_step(0.05)
        .build()
        .unwrap();
    let imp = sim.run_to_impact().unwrap();
    let p = imp.position();
    let v = imp.velocity();
    let bits = fnv1a(
        [
            imp.time(),
            p.x,
            p.y,
            p.z,
            v.x,
            v.y,
            v.z,
            imp.momentum,
            imp.kinetic_energy.translational,
            imp.kinetic_energy.rotational,
        ]
        .map(f64::to_bits)
        .into_iter(),
    );
    eprintln!("flight: t = {}, x = {}, digest {bits:#018x}", imp.time(), p.x);
    // the flight is the §9 reference flight to RK4's accuracy at h = 0.05 s
    assert!((p.x - 78.1702).abs() < 0.02 * 78.17, "{}", p.x);
    assert_eq!(bits, 0x98d7_99c7_829c_30fe, "the deterministic flight's bits changed");
}
