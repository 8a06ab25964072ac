//! Targets of the caller's own through the public `Terminal` and `Recorder` traits: a fence
//! that ends flights and a gate that records them, in single flights, in Monte Carlo on 1
//! and 2 threads, and in the risk outputs (stored and streamed).
//!
//! The independent check: a fence or a gate at x = X is located on the step's Hermite
//! segment exactly as a recording plane at X is (the same root finding), so where a flight
//! without them crosses the plane, the fence stops it and the gate records it, bit for bit.

use windborne::aero::AnalyticPlate;
use windborne::glam::DVec3;
use windborne::impact::Surface;
use windborne::montecarlo::{MonteCarlo, MonteCarloRun};
use windborne::risk::{RiskLevels, Target, TargetHits};
use windborne::scenario::{kordi_paper_scenario_deg, Scenario};
use windborne::segment::HermiteSegment;
use windborne::targets::{CustomTarget, Recorder, Terminal};
use windborne::Error;

const X: f64 = 20.0;

/// A fence: the vertical rectangle x = `x`, 0 ≤ y ≤ `height`, across the whole width.
#[derive(Debug)]
struct Fence {
    x: f64,
    height: f64,
}

impl Terminal for Fence {
    fn first_contact(&self, seg: &HermiteSegment) -> Option<f64> {
        if !(seg.p0.x < self.x && self.x <= seg.p1.x) {
            return None;
        }
        let tau = seg.axis(0).first_crossing(self.x, -1.0)?;
        (seg.position(tau).y <= self.height).then_some(tau)
    }
    fn normal_at(&self, _: DVec3) -> DVec3 {
        -DVec3::X
    }
    fn surface_point(&self, p: DVec3) -> (f64, f64) {
        (p.z, p.y)
    }
    fn contains(&self, p: DVec3) -> bool {
        (p.x - self.x).abs() < 0.05 && p.y <= self.height
    }
}

/// A gate: the plane x = `x`, recording every downwind pass.
#[derive(Debug)]
struct Gate {
    x: f64,
}

impl Recorder for Gate {
    fn passes(&self, seg: &HermiteSegment, pass: &mut dyn FnMut(f64)) {
        if seg.p0.x < self.x && self.x <= seg.p1.x {
            if let Some(tau) = seg.axis(0).first_crossing(self.x, -1.0) {
                pass(tau);
            }
        }
    }
    fn normal_at(&self, _: DVec3) -> DVec3 {
        -DVec3::X
    }
}

fn with_targets(targets: Vec<CustomTarget>) -> Scenario {
    let mut sc = kordi_paper_scenario_deg(0.0).unwrap();
    sc.targets.planes = vec![X];
    sc.targets.custom = targets;
    sc
}

fn run(sc: &Scenario, threads: usize) -> MonteCarloRun {
    MonteCarlo::builder(sc.clone())
        .flights(400)
        .seed(7)
        .threads(threads)
        .chunk_size(32)
        .build()
        .unwrap()
        .run()
        .unwrap()
}

fn bits(run: &MonteCarloRun) -> Vec<u64> {
    run.outcomes
        .iter()
        .flat_map(|o| {
            let mut v = vec![
                o.index,
                o.flight_time.to_bits(),
                o.landing.x.to_bits(),
                o.landing.y.to_bits(),
            ];
            v.extend(
                o.target_passes
                    .iter()
                    .flat_map(|p| [p.time.to_bits(), p.position.y.to_bits()]),
            );
            v
        })
        .collect()
}

#[test]
fn a_fence_stops_a_flight_where_it_would_cross_the_plane() {
    let free = with_targets(Vec::new());
    let fenced = with_targets(vec![CustomTarget::terminal(Fence { x: X, height: 50.0 })]);
    let free_impact = free
        .flight(AnalyticPlate::default(), 7, 3)
        .unwrap()
        .run_to_impact()
        .unwrap();
    let crossing = free_impact.crossings[0];
    let impact = fenced
        .flight(AnalyticPlate::default(), 7, 3)
        .unwrap()
        .run_to_impact()
        .unwrap();
    assert_eq!(impact.surface(), Surface::Target { index: 0 });
    assert_eq!(impact.time().to_bits(), crossing.time.to_bits());
    assert_eq!(impact.position(), crossing.position);
    assert_eq!(impact.velocity(), crossing.velocity);
    // the fence's own coordinates and the incidence on its upwind face, by hand
    let p = crossing.position;
    assert_eq!(impact.contact.surface_point, (p.z, p.y));
    let v = crossing.velocity;
    let by_hand = (v.x / v.length()).acos();
    assert!((impact.contact.incidence_angle - by_hand).abs() < 1e-12);
    assert!(free_impact.position().x > X + 10.0, "the free flight goes on");
}

#[test]
fn a_fence_in_monte_carlo_is_thread_independent_and_stops_exactly_the_low_crossings() {
    let free = run(&with_targets(Vec::new()), 1);
    // a fence as high as the median crossing of x = X: about half the panels hit it
    let height = {
        let mut y: Vec<f64> = free
            .outcomes
            .iter()
            .filter_map(|o| Some(o.crossings.first()?.position.y))
            .collect();
        y.sort_by(f64::total_cmp);
        y[y.len() / 2]
    };
    let sc = with_targets(vec![CustomTarget::terminal(Fence { x: X, height })]);
    let one = run(&sc, 1);
    let two = run(&sc, 2);
    assert_eq!(bits(&one), bits(&two));
    // the flights the fence stops are those that cross x = X at or below its top
    let low: Vec<u64> = free
        .outcomes
        .iter()
        .filter(|o| o.crossings.first().is_some_and(|c| c.position.y <= height))
        .map(|o| o.index)
        .collect();
    let stopped: Vec<u64> = one
        .outcomes
        .iter()
        .filter(|o| o.surface == Surface::Target { index: 0 })
        .map(|o| o.index)
        .collect();
    assert!(
        !low.is_empty() && low.len() < free.outcomes.len(),
        "{} of {}",
        low.len(),
        free.outcomes.len()
    );
    assert_eq!(stopped, low);
    // the others fly on as before
    for (a, b) in free.outcomes.iter().zip(&one.outcomes) {
        if !low.contains(&a.index) {
            assert_eq!(a.landing, b.landing);
        }
    }
    // stored and streamed risk outputs agree on the fence
    let hits = TargetHits::custom(&sc, &one, 0).unwrap();
    assert_eq!(hits.hit.hits, low.len() as u64);
    let levels = RiskLevels {
        momentum: vec![0.0, 100.0, 300.0],
        energy: vec![0.0, 1000.0],
    };
    let engine = MonteCarlo::builder(sc.clone())
        .flights(400)
        .seed(7)
        .chunk_size(32)
        .build()
        .unwrap();
    let (_, counts) = engine.run_risk(0..400, &levels).unwrap();
    let fence = counts.of(Target::Custom(0)).unwrap();
    assert_eq!(fence.hits, hits.hit.hits);
    assert_eq!(
        counts.momentum_exceedance(Target::Custom(0)).unwrap(),
        hits.momentum_exceedance(&levels.momentum)
    );
    assert!(matches!(
        TargetHits::custom(&sc, &one, 1),
        Err(Error::InvalidParameter {
            name: "custom_target",
            ..
        })
    ));
}

#[test]
fn a_gate_records_the_plane_crossings_bit_for_bit_on_any_thread_count() {
    let sc = with_targets(vec![CustomTarget::recorder(Gate { x: X })]);
    let one = run(&sc, 1);
    assert_eq!(bits(&one), bits(&run(&sc, 2)));
    let mut passed = 0;
    for o in &one.outcomes {
        match o.crossings.first() {
            Some(c) => {
                passed += 1;
                let p = &o.target_passes[0];
                assert_eq!(
                    (p.target, p.time, p.position, p.velocity),
                    (0, c.time, c.position, c.velocity)
                );
                assert!(p.inbound);
            }
            None => assert!(o.target_passes.is_empty()),
        }
    }
    assert!(passed > 300, "{passed}");
    let hits = TargetHits::custom(&sc, &one, 0).unwrap();
    assert_eq!(hits.hit.hits, passed);
    let levels = RiskLevels {
        momentum: vec![50.0],
        energy: vec![500.0],
    };
    let engine = MonteCarlo::builder(sc).flights(400).seed(7).build().unwrap();
    let (_, counts) = engine.run_risk(0..400, &levels).unwrap();
    assert_eq!(counts.hit(Target::Custom(0)).unwrap(), hits.hit);
    assert_eq!(
        counts.energy_exceedance(Target::Custom(0)).unwrap(),
        hits.energy_exceedance(&levels.energy)
    );
}

#[test]
fn a_run_with_a_custom_target_does_not_merge_with_one_without() {
    let plain = MonteCarlo::builder(with_targets(Vec::new()))
        .flights(20)
        .build()
        .unwrap();
    let gated = MonteCarlo::builder(with_targets(vec![CustomTarget::recorder(Gate { x: X })]))
        .flights(20)
        .build()
        .unwrap();
    let a = plain.run_range(0..10).unwrap();
    let b = gated.run_range(10..20).unwrap();
    assert!(matches!(
        a.merge(b),
        Err(Error::InvalidSetting {
            name: "summary.key.configuration",
            ..
        })
    ));
    // another gate position is another configuration too
    let moved = MonteCarlo::builder(with_targets(vec![CustomTarget::recorder(Gate { x: X + 1.0 })]))
        .flights(20)
        .build()
        .unwrap();
    assert_ne!(gated.key(), moved.key());
}

#[test]
fn a_start_inside_a_custom_terminal_is_refused() {
    let mut sc = with_targets(vec![CustomTarget::terminal(Fence {
        x: kordi_paper_scenario_deg(0.0).unwrap().initial_state.position.x,
        height: 50.0,
    })]);
    sc.targets.planes.clear();
    match sc.simulation(AnalyticPlate::default()) {
        Err(Error::InvalidParameter { name, value, .. }) => {
            assert_eq!((name, value), ("initial_state.position", 0.0));
        }
        other => panic!("{other:?}"),
    }
}

#[cfg(feature = "serde")]
#[test]
fn custom_targets_are_code_not_data() {
    let sc = with_targets(vec![CustomTarget::terminal(Fence { x: X, height: 2.0 })]);
    let err = serde_json::to_string(&sc).unwrap_err().to_string();
    assert!(
        err.contains("scenario.targets.custom") && err.contains("Fence"),
        "{err}"
    );
    // a scenario without them writes none and reads back equal
    let plain = with_targets(Vec::new());
    let text = serde_json::to_string(&plain).unwrap();
    assert!(!text.contains("custom"));
    let back: Scenario = serde_json::from_str(&text).unwrap();
    assert_eq!(back, plain);
    // a list in the data is refused, an empty one is not
    let mut value: serde_json::Value = serde_json::from_str(&text).unwrap();
    value["targets"]["custom"] = serde_json::json!([{ "x": 1 }]);
    let err = serde_json::from_value::<Scenario>(value.clone())
        .unwrap_err()
        .to_string();
    assert!(err.contains("code, not data"), "{err}");
    value["targets"]["custom"] = serde_json::json!([]);
    assert_eq!(serde_json::from_value::<Scenario>(value).unwrap(), plain);
}
