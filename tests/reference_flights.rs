//! Whole flights against the independent reference values of docs/MODEL.md §9.

mod common;
use common::*;
use glam::DVec3;

fn rel(a: DVec3, b: DVec3) -> f64 {
    (a - b).length() / b.length()
}

#[test]
fn five_reference_flights_at_h_0_001() {
    for r in &REFERENCES {
        let imp = reference_flight(r.direction_deg, r.v_h, 0.001).run_to_impact().unwrap();
        let e_t = (imp.time() - r.time).abs() / r.time;
        let land = DVec3::new(r.landing[0], 0.0, r.landing[1]);
        let e_x = rel(DVec3::new(imp.position().x, 0.0, imp.position().z), land);
        let e_v = rel(imp.velocity(), DVec3::from_array(r.velocity));
        let e_ratio = (imp.speed / r.v_h - r.v_ratio).abs() / r.v_ratio;
        let c = imp
            .crossings
            .iter()
            .find(|c| c.plane_x == 20.0)
            .expect("crosses x = 20 m");
        let e_pt = (c.time - r.plane20[0]).abs() / r.plane20[0];
        let e_pp = rel(c.position, DVec3::new(20.0, r.plane20[1], r.plane20[2]));
        for (what, e) in [
            ("time", e_t),
            ("landing", e_x),
            ("velocity", e_v),
            ("|v|/V_H", e_ratio),
            ("plane t", e_pt),
            ("plane pos", e_pp),
        ] {
            assert!(e < 1e-5, "{}°: {what} relative error {e:.2e}", r.direction_deg);
        }
        assert!(imp.position().y.abs() < 1e-12, "impact lies on the ground");
        assert!(imp.orientation().w >= 0.0);
    }
}

#[test]
fn five_reference_flights_at_h_0_05_about_one_percent() {
    for r in &REFERENCES {
        let imp = reference_flight(r.direction_deg, r.v_h, 0.05).run_to_impact().unwrap();
        let e_t = (imp.time() - r.time).abs() / r.time;
        let e_x = rel(
            DVec3::new(imp.position().x, 0.0, imp.position().z),
            DVec3::new(r.landing[0], 0.0, r.landing[1]),
        );
        let e_v = rel(imp.velocity(), DVec3::from_array(r.velocity));
        assert!(
            e_t < 0.01 && e_x < 0.01 && e_v < 0.01,
            "{}°: {e_t:.2e} {e_x:.2e} {e_v:.2e}",
            r.direction_deg
        );
        assert!((imp.position().z - r.landing[1]).abs() / r.landing[1] < 0.03);
    }
}

fn state_at(h: f64, t: f64) -> windborne::state::RigidState {
    let mut sim = reference_flight(0.0, 56.0, h);
    let n = (t / h).round() as usize;
    for _ in 0..n {
        sim.step().unwrap();
    }
    assert!((sim.time() - t).abs() < 1e-12);
    *sim.state()
}

fn order_ratios(t: f64, hs: [f64; 3], fine_h: f64) -> (f64, f64, [f64; 3]) {
    let fine = state_at(fine_h, t);
    let err = |h: f64| {
        let s = state_at(h, t);
        (s.position - fine.position).length() + (s.velocity - fine.velocity).length() * 0.1
    };
    let e = hs.map(err);
    (e[0] / e[1], e[1] / e[2], e)
}

#[test]
fn rk4_is_fourth_order_on_the_smooth_start_of_the_zero_degree_flight() {
    // Until t ≈ 0.1 s the right-hand side is smooth; there halving h must cut the error
    // 16-fold (measured: 17.3 and 16.8).
    let (r1, r2, e) = order_ratios(0.08, [0.01, 0.005, 0.0025], 0.000_125);
    assert!(
        (14.0..19.0).contains(&r1) && (14.0..19.0).contains(&r2),
        "ratios {r1:.2}, {r2:.2} errors {e:?}"
    );
}

#[test]
fn rk4_is_about_fourth_order_over_the_whole_zero_degree_flight() {
    // The 0° panel turns face-on (ε = 90°, u_Y changes sign) at t ≈ 0.10, 0.39, 0.84, 1.59 s,
    // where C_N(ε(|u_Y|)) has a kink; across those the ratio wanders about 16 (measured at
    // t = 1.2 s: 22.1 and 23.4), still far from second order (4) or fifth (32).
    let (r1, r2, e) = order_ratios(1.2, [0.02, 0.01, 0.005], 0.000_312_5);
    assert!(
        (12.0..28.0).contains(&r1) && (12.0..28.0).contains(&r2),
        "ratios {r1:.2}, {r2:.2} errors {e:?}"
    );
}

#[test]
fn crossing_is_not_later_than_impact() {
    // With a plane beyond the landing point nothing is recorded; with one before it, it is.
    let mut sim = windborne::simulation::Simulation::builder()
        .initial_state(windborne::scenario::start_state(0.0))
        .wind_speed(56.0)
        .record_planes(&[78.0, 78.5])
        .time_step(0.001)
        .build()
        .unwrap();
    let imp = sim.run_to_impact().unwrap();
    assert_eq!(imp.crossings.len(), 1);
    assert!(imp.crossings[0].time <= imp.time());
}
