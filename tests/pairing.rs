//! The Monte Carlo engine flies flights two or four at a time, their derivatives side by side
//! in the lanes of an SSE2 or AVX register. A flight's result must not depend on that: every
//! outcome must be, bit for bit, the flight flown alone with `Simulation` from the same draws,
//! for every lane width and thread count.

use glam::DVec3;
use windborne::aero::{AnalyticPlate, CoefficientModel, CoefficientTable};
use windborne::gust::{GustSpec, OuGust};
use windborne::montecarlo::{FailureKind, Lanes, MonteCarlo, MonteCarloRun};
use windborne::prelude::*;
use windborne::rng::flight_rng;
use windborne::scenario::{kordi_paper_scenario_deg, Scenario};
use windborne::targets::{Building, BuildingSpec, Facade, FacadeSpec};
use windborne::wind::MeanWind;
use windborne::wind_speed::WindSpeedSampler;

/// Flight `index` of `sc` flown alone, exactly as the engine's contract describes it: V_H
/// first from `flight_rng(seed, index)`, then the gusts from the same generator.
fn alone<C: CoefficientModel>(sc: &Scenario, coefficients: C, seed: u64, index: u64) -> (f64, Result<Impact>) {
    let mut rng = flight_rng(seed, index);
    let v_h = sc.wind.speed.sample_speed(&mut rng);
    let mut sim = sc.simulation(coefficients).unwrap();
    let wind = MeanWind {
        wind_speed: v_h,
        flight_wind_ratio: sc.flight_wind_ratio().unwrap(),
    };
    sim.restart(sc.initial_state, wind, rng).unwrap();
    (v_h, sim.run_to_impact())
}

fn bits(v: DVec3) -> [u64; 3] {
    v.to_array().map(f64::to_bits)
}

/// Compares every flight of `run` with the flight flown alone; returns (landed, failed).
fn check<C: CoefficientModel + Clone>(
    sc: &Scenario,
    coefficients: C,
    seed: u64,
    run: &MonteCarloRun,
) -> (usize, usize) {
    let (mut landed, mut failed) = (0, 0);
    let mut outcomes = run.outcomes.iter();
    let mut failures = run.failures.iter();
    for i in 0..(run.outcomes.len() + run.failures.len()) as u64 {
        let (v_h, flown) = alone(sc, coefficients.clone(), seed, i);
        match flown {
            Ok(imp) => {
                let o = outcomes.next().expect("a landed flight");
                assert_eq!(o.index, i);
                assert_eq!(o.wind_speed.to_bits(), v_h.to_bits());
                assert_eq!(o.flight_time.to_bits(), imp.time().to_bits(), "flight {i}");
                assert_eq!(bits(o.landing), bits(imp.position()), "flight {i}");
                assert_eq!(bits(o.impact_velocity), bits(imp.velocity()), "flight {i}");
                assert_eq!(bits(o.angular_velocity), bits(imp.angular_velocity()), "flight {i}");
                assert_eq!(o.surface, imp.surface(), "flight {i}");
                assert_eq!(o.crossings, imp.crossings, "flight {i}");
                assert_eq!(o.facade_passes, imp.facade_passes, "flight {i}");
                landed += 1;
            }
            Err(e) => {
                let f = failures.next().expect("a failed flight");
                assert_eq!(f.index, i);
                let kind = match e {
                    windborne::Error::TimeLimit { .. } => FailureKind::TimeLimit,
                    _ => FailureKind::NonFinite,
                };
                assert_eq!(f.kind, kind, "flight {i}: {e}");
                failed += 1;
            }
        }
    }
    assert!(outcomes.next().is_none() && failures.next().is_none());
    (landed, failed)
}

/// The lane widths this CPU can run.
fn widths() -> Vec<Lanes> {
    let mut w = vec![Lanes::One, Lanes::Two, Lanes::Auto];
    if Lanes::four_available() {
        w.push(Lanes::Four);
    } else {
        eprintln!("this CPU has no AVX2: four lanes not tested here");
    }
    if Lanes::eight_available() {
        w.push(Lanes::Eight);
    } else {
        eprintln!("this CPU has no AVX-512F: eight lanes not tested here");
    }
    w
}

fn run<C: CoefficientModel + Clone>(
    sc: &Scenario,
    coefficients: C,
    flights: u64,
    seed: u64,
    threads: usize,
    lanes: Lanes,
) -> MonteCarloRun {
    MonteCarlo::builder(sc.clone())
        .flights(flights)
        .seed(seed)
        .threads(threads)
        .lanes(lanes)
        .coefficients(coefficients)
        .build()
        .unwrap()
        .run()
        .unwrap()
}

#[test]
fn paired_flights_are_the_flights_flown_alone() {
    // an odd count, so that the last flight of the range flies alone, and two thread counts
    // (the parallel engine pairs different neighbours than the one-thread one at task ends)
    for direction in [0.0, 30.0, 90.0] {
        let sc = kordi_paper_scenario_deg(direction).unwrap();
        for lanes in widths() {
            for threads in [1, 2] {
                let r = run(&sc, AnalyticPlate::default(), 157, 7, threads, lanes);
                let (landed, _) = check(&sc, AnalyticPlate::default(), 7, &r);
                assert!(landed > 150, "{direction}°, {lanes:?}: {landed}");
            }
        }
    }
}

#[test]
fn paired_flights_with_failures_targets_tables_and_ou_gusts() {
    // A time limit that about half the flights hit (a lane ends while the other flies on),
    // a building and a window facade (events located per lane), Ornstein–Uhlenbeck gusts
    // (per-lane state), and a coefficient table (the default, scalar `coefficients_pair`).
    let mut sc = kordi_paper_scenario_deg(0.0).unwrap();
    sc.integration.time_limit = 1.6;
    sc.targets.buildings = vec![Building::new(BuildingSpec {
        centre: DVec3::new(45.0, 0.0, 0.0),
        width: 10.0,
        length: 30.0,
        heading: 0.0,
        eave_height: 4.0,
        ridge_height: 6.0,
        hip_run: 0.0,
    })
    .unwrap()];
    sc.targets.facades = vec![Facade::new(FacadeSpec {
        bottom_centre: DVec3::new(25.0, 0.0, 0.0),
        width: 40.0,
        height: 12.0,
        heading: 0.0,
    })
    .unwrap()];
    sc.gust = GustSpec::OrnsteinUhlenbeck(OuGust::new(DVec3::new(0.1, 0.15, 0.15), DVec3::splat(0.3)).unwrap());
    let axis = CoefficientTable::uniform_axis(2.0);
    let table = CoefficientTable::sample(&AnalyticPlate::default(), &sc.plate, &axis, &axis).unwrap();
    for lanes in widths() {
        let r = run(&sc, AnalyticPlate::default(), 201, 3, 2, lanes);
        let (landed, failed) = check(&sc, AnalyticPlate::default(), 3, &r);
        let hits = r.outcomes.iter().filter(|o| o.surface != Surface::Ground).count();
        let passes: usize = r.outcomes.iter().map(|o| o.facade_passes.len()).sum();
        assert!(
            landed > 20 && failed > 20 && hits > 5 && passes > 5,
            "{lanes:?}: {landed} {failed} {hits} {passes}"
        );
        let r = run(&sc, &table, 101, 4, 1, lanes);
        check(&sc, &table, 4, &r);
    }
}

#[test]
fn four_lanes_without_avx2_is_a_typed_error() {
    let b = MonteCarlo::builder(kordi_paper_scenario_deg(0.0).unwrap()).lanes(Lanes::Four);
    match (Lanes::four_available(), b.build()) {
        (true, r) => assert!(r.is_ok()),
        (false, Err(windborne::Error::InvalidParameter { name, value, .. })) => {
            assert_eq!((name, value), ("lanes", 4.0))
        }
        (false, r) => panic!("{r:?}"),
    }
}

#[test]
fn eight_lanes_without_avx512_is_a_typed_error() {
    let b = MonteCarlo::builder(kordi_paper_scenario_deg(0.0).unwrap()).lanes(Lanes::Eight);
    match (Lanes::eight_available(), b.build()) {
        (true, r) => assert!(r.is_ok()),
        (false, Err(windborne::Error::InvalidParameter { name, value, .. })) => {
            assert_eq!((name, value), ("lanes", 8.0))
        }
        (false, r) => panic!("{r:?}"),
    }
}

#[test]
fn paired_flights_in_every_wind_field() {
    // every field a flight can fly in, with the source building solid (panels end on their
    // own roof in some lanes while the others fly on)
    use std::sync::Arc;
    use windborne::scenario::{kordi_scenario_with_deg, KordiField};
    use windborne::wind::{GriddedField, WindField, WindFieldSpec};
    #[derive(Debug)]
    struct Gusty;
    impl WindField for Gusty {
        fn velocity(&self, p: DVec3, t: f64) -> DVec3 {
            DVec3::new(0.8 + 0.1 * (0.3 * p.x + t).sin(), 0.05 * (0.2 * p.z).cos(), 0.1)
        }
    }
    let axis = |lo: f64, hi: f64, n: usize| {
        (0..n)
            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
            .collect::<Vec<_>>()
    };
    let (x, y, z) = (axis(-10.0, 90.0, 30), axis(0.0, 25.0, 12), axis(-15.0, 30.0, 15));
    let mut v = Vec::new();
    for &xi in &x {
        for &yj in &y {
            for &zk in &z {
                v.push(Gusty.velocity(DVec3::new(xi, yj, zk), 0.0).to_array());
            }
        }
    }
    let n = v.len();
    let k: Vec<f64> = (0..n).map(|i| 0.01 + 0.02 * ((i % 7) as f64 / 7.0)).collect();
    let e: Vec<f64> = (0..n).map(|i| 0.005 + 0.01 * ((i % 5) as f64 / 5.0)).collect();
    let turbulent = GriddedField::new(x.clone(), y.clone(), z.clone(), v.clone(), Some(k), Some(e)).unwrap();
    let grid = GriddedField::new(x, y, z, v, None, None).unwrap();
    let custom: Arc<dyn WindField> = Arc::new(Gusty);
    let mut fields: Vec<WindFieldSpec> = KordiField::ALL.iter().map(|f| f.field(30.0).unwrap()).collect();
    fields.push(grid.into());
    fields.push(custom.into());
    for field in fields {
        let mut sc = kordi_scenario_with_deg(30.0, KordiField::Uniform, true).unwrap();
        sc.wind.field = field;
        for lanes in widths() {
            let r = run(&sc, AnalyticPlate::default(), 93, 11, 2, lanes);
            let (landed, _) = check(&sc, AnalyticPlate::default(), 11, &r);
            assert!(landed > 80, "{:?} {lanes:?}: {landed}", sc.wind.field);
        }
    }
    // gusts from the local turbulence of a field with k and ε: per-lane state and positions
    let mut sc = kordi_scenario_with_deg(30.0, KordiField::Uniform, true).unwrap();
    sc.wind.field = turbulent.into();
    sc.gust = GustSpec::LocalTurbulence(windborne::gust::LocalTurbulenceGust::isotropic());
    for lanes in widths() {
        let r = run(&sc, AnalyticPlate::default(), 93, 12, 2, lanes);
        let (landed, _) = check(&sc, AnalyticPlate::default(), 12, &r);
        assert!(landed > 80, "local turbulence {lanes:?}: {landed}");
    }
    // the approach flow's turbulence with the local excess: per-lane sums of OU terms and the
    // local model's state, uniform and gridded paths
    let approach = windborne::gust::ApproachFlowGust::neutral_surface_layer(6.76, 0.03)
        .unwrap()
        .with_local_excess(windborne::gust::LocalTurbulenceGust::neutral_surface_layer());
    sc.gust = GustSpec::ApproachFlow(approach);
    for field in [sc.wind.field.clone(), windborne::wind::WindFieldSpec::Uniform] {
        sc.wind.field = field;
        for lanes in widths() {
            let r = run(&sc, AnalyticPlate::default(), 93, 13, 2, lanes);
            let (landed, _) = check(&sc, AnalyticPlate::default(), 13, &r);
            assert!(landed > 80, "approach flow {lanes:?}: {landed}");
        }
    }
}

#[test]
fn paired_flights_with_a_release_load() {
    // the surface-pressure load is asked lane by lane on each stage's attitude; the flights
    // in lanes must still be the flights flown alone (the buildings' flow with EN 1991-1-4's
    // roof pressures, panels released from both slopes, some ending on their roof)
    use windborne::scenario::kordi_building_flow_scenario_deg;
    for direction in [0.0, 45.0] {
        let sc = kordi_building_flow_scenario_deg(direction).unwrap();
        assert!(sc.wind.surface_pressure.is_some());
        for lanes in widths() {
            for threads in [1, 2] {
                let r = run(&sc, AnalyticPlate::default(), 45, 17, threads, lanes);
                let (landed, _) = check(&sc, AnalyticPlate::default(), 17, &r);
                assert!(landed > 40, "{direction}°, {lanes:?}: {landed}");
            }
        }
    }
    // a time limit that some flights reach: a lane that cannot step makes the others step
    // alone (`advance_lanes`), and the failures are the flights' own
    let mut sc = kordi_building_flow_scenario_deg(0.0).unwrap();
    sc.integration.time_limit = 2.5;
    for lanes in widths() {
        let r = run(&sc, AnalyticPlate::default(), 45, 18, 2, lanes);
        let (landed, failed) = check(&sc, AnalyticPlate::default(), 18, &r);
        assert!(landed > 5 && failed > 5, "{lanes:?}: {landed} landed, {failed} failed");
    }
}
