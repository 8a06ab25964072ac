//! A table sampled from the analytic model on a 1° grid flies like the analytic model.

mod common;
use common::*;
use windborne::aero::{AnalyticPlate, CoefficientTable};
use windborne::prelude::*;
use windborne::scenario::start_state;

#[test]
fn one_degree_table_reproduces_analytic_flights() {
    let plate = Plate::roof_sheathing();
    let axis = CoefficientTable::uniform_axis(1.0);
    let table = CoefficientTable::sample(&AnalyticPlate::default(), &plate, &axis, &axis).unwrap();
    for r in &REFERENCES {
        let analytic = reference_flight(r.direction_deg, r.v_h, 0.01).run_to_impact().unwrap();
        let tabled = Simulation::builder()
            .initial_state(start_state(r.direction_deg.to_radians()))
            .wind_speed(r.v_h)
            .time_step(0.01)
            .coefficients(&table)
            .build()
            .unwrap()
            .run_to_impact()
            .unwrap();
        let dx = (tabled.position() - analytic.position()).length();
        let dv = (tabled.velocity() - analytic.velocity()).length() / analytic.speed;
        let dt = (tabled.time() - analytic.time()).abs();
        // Measured: landing points within 1.3 mm, times within 0.05 ms, velocities within 2e-5.
        assert!(
            dx < 0.005 && dt < 2e-4 && dv < 1e-4,
            "{}°: dx = {dx:.4} m, dt = {dt:.5} s, dv = {dv:.2e}",
            r.direction_deg
        );
        eprintln!("{}°: dx = {dx:.4} m, dt = {dt:.5} s, dv = {dv:.2e}", r.direction_deg);
    }
}

#[test]
fn csv_file_round_trip_flies_identically() {
    let plate = Plate::roof_sheathing();
    let axis = CoefficientTable::uniform_axis(2.0);
    let table = CoefficientTable::sample(&AnalyticPlate::default(), &plate, &axis, &axis).unwrap();
    let path = std::env::temp_dir().join(format!("windborne_table_{}.csv", std::process::id()));
    std::fs::write(&path, table.to_csv()).unwrap();
    let loaded = CoefficientTable::from_csv_path(&path).unwrap();
    std::fs::remove_file(&path).ok();
    let fly = |t: &CoefficientTable| {
        Simulation::builder()
            .initial_state(start_state(0.5))
            .wind_speed(41.0)
            .coefficients(t.clone())
            .build()
            .unwrap()
            .run_to_impact()
            .unwrap()
    };
    assert_eq!(fly(&table), fly(&loaded));
}
