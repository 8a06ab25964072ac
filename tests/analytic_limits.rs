//! Whole flights against closed forms: free fall, face-on drag, torque-free rotation.

use approx::assert_relative_eq;
use glam::{DQuat, DVec3};
use windborne::prelude::*;

#[test]
fn free_fall_matches_closed_form_with_impact_inside_the_step() {
    let (y0, v0) = (10.0, DVec3::new(3.0, 2.0, -1.0));
    let g = 9.81;
    let t_star = (v0.y + (v0.y * v0.y + 2.0 * g * y0).sqrt()) / g;
    for h in [0.05, 0.3, 0.7] {
        let start = RigidState {
            velocity: v0,
            ..RigidState::at_rest(DVec3::new(1.0, y0, 2.0), DQuat::from_rotation_x(0.4))
        };
        let mut sim = Simulation::builder()
            .initial_state(start)
            .environment(Environment::vacuum())
            .wind_speed(30.0)
            .time_step(h)
            .build()
            .unwrap();
        let imp = sim.run_to_impact().unwrap();
        assert!(
            (imp.time() - t_star).abs() < 1e-12,
            "h = {h}: {} vs {t_star}",
            imp.time()
        );
        assert!((imp.position().x - (1.0 + v0.x * t_star)).abs() < 1e-11);
        assert!((imp.position().z - (2.0 + v0.z * t_star)).abs() < 1e-11);
        assert!((imp.velocity().y - (v0.y - g * t_star)).abs() < 1e-10);
        // a step boundary is not where it landed
        assert!((imp.time() / h).fract() > 1e-6);
        // the risk outputs by value: the closed-form impact velocity, m = 21.9456 kg
        let v_star = DVec3::new(v0.x, v0.y - g * t_star, v0.z);
        let m = 600.0 * 0.0127 * 1.2 * 2.4;
        assert_relative_eq!(imp.speed, v_star.length(), max_relative = 1e-11);
        assert_relative_eq!(imp.momentum, m * v_star.length(), max_relative = 1e-11);
        assert_relative_eq!(
            imp.kinetic_energy.translational,
            0.5 * m * v_star.length_squared(),
            max_relative = 1e-11
        );
        // no torque in vacuum: the plate never turns
        assert_eq!(imp.kinetic_energy.rotational, 0.0);
        assert_relative_eq!(
            imp.kinetic_energy.total(),
            0.5 * m * v_star.length_squared(),
            max_relative = 1e-11
        );
    }
}

#[test]
fn monte_carlo_outcomes_carry_the_closed_form_momentum_and_energy() {
    // vacuum drop from rest at 10 m: every flight lands at √(2 g y₀) whatever V_H
    let sc = windborne::scenario::Scenario {
        initial_state: RigidState::at_rest(DVec3::new(0.0, 10.0, 0.0), DQuat::from_rotation_x(0.3)),
        environment: Environment::vacuum(),
        ..Default::default()
    };
    let run = windborne::montecarlo::MonteCarlo::builder(sc)
        .flights(5)
        .build()
        .unwrap()
        .run()
        .unwrap();
    let (m, v) = (600.0 * 0.0127 * 1.2 * 2.4, (2.0f64 * 9.81 * 10.0).sqrt());
    for o in &run.outcomes {
        assert_relative_eq!(o.momentum, m * v, max_relative = 1e-11);
        assert_relative_eq!(o.kinetic_energy.translational, 0.5 * m * v * v, max_relative = 1e-11);
        assert_eq!(o.kinetic_energy.rotational, 0.0);
        assert_relative_eq!(o.v_mag, v / 40.0, max_relative = 1e-11);
    }
}

#[test]
fn face_on_drag_only_flight_matches_closed_form() {
    // Plate normal along x, wind U along x, g = 0: the plate stays face-on, no moments.
    // w = U − v obeys ẇ = −k w², k = ρ C_N90 A / (2m): w = U/(1 + kUt), x = Ut − ln(1 + kUt)/k.
    let plate = Plate::roof_sheathing();
    let (rho, u) = (1.225, 40.0);
    let k = rho * 1.17 * plate.area() / (2.0 * plate.mass());
    let mut sim = Simulation::builder()
        .initial_state(RigidState::at_rest(DVec3::new(0.0, 10.0, 0.0), DQuat::IDENTITY))
        .environment(Environment {
            air_density: rho,
            gravity: 0.0,
        })
        .wind_speed(u)
        .time_step(0.0025)
        .build()
        .unwrap();
    for _ in 0..1200 {
        sim.step().unwrap();
    }
    let t = sim.time();
    let x = u * t - (1.0 + k * u * t).ln() / k;
    let v = u - u / (1.0 + k * u * t);
    assert_relative_eq!(sim.state().position.x, x, max_relative = 1e-10);
    assert_relative_eq!(sim.state().velocity.x, v, max_relative = 1e-10);
    assert_eq!(sim.state().angular_velocity, DVec3::ZERO);
    assert!(sim.state().position.y == 10.0 && sim.state().velocity.y == 0.0);
}

#[test]
fn torque_free_tumbling_conserves_angular_momentum_and_energy() {
    // Spin close to the intermediate axis Y_p: the plate flips (Dzhanibekov), a hard case.
    let plate = Plate::roof_sheathing();
    let inertia = plate.inertia();
    let start = RigidState {
        angular_velocity: DVec3::new(0.05, 4.0, 0.1),
        ..RigidState::at_rest(
            DVec3::new(0.0, 10.0, 0.0),
            DQuat::from_euler(glam::EulerRot::YZX, 0.3, 0.2, 0.1),
        )
    };
    let momentum = |s: &RigidState| s.orientation.normalize() * (inertia * s.angular_velocity);
    let energy = |s: &RigidState| 0.5 * s.angular_velocity.dot(inertia * s.angular_velocity);
    let (l0, e0) = (momentum(&start), energy(&start));
    let mut sim = Simulation::builder()
        .initial_state(start)
        .environment(Environment {
            air_density: 0.0,
            gravity: 0.0,
        })
        .time_step(0.002)
        .build()
        .unwrap();
    let mut flipped = false;
    for _ in 0..5000 {
        sim.step().unwrap();
        let s = sim.state();
        assert!((momentum(s) - l0).length() / l0.length() < 1e-8);
        assert!((energy(s) - e0).abs() / e0 < 1e-8);
        flipped |= s.angular_velocity.y < 0.0;
    }
    assert!(flipped, "the intermediate-axis spin should flip within 10 s");
}

/// The evidence behind `simulation::max_time_step`, with the stepper itself (the builder
/// refuses these steps): the 0° Kordi flight at 56 m/s (τ_a = 0.111 s), flown by RK4 until
/// it drops below y = 0, against h = 0.0005 s. Within 1 % at 0.45 τ_a (the paper's
/// h = 0.05 s), wrong by far more than any modelling choice at 1.8 τ_a (RK4's linear
/// stability bound for quadratic drag is 1.39 τ_a).
#[test]
fn rk4_beyond_the_step_limit_goes_wrong() {
    use windborne::aero::AnalyticPlate;
    use windborne::dynamics::FlightModel;
    use windborne::stepper::rk4_step;
    let model = FlightModel::new(
        Plate::roof_sheathing(),
        Environment::default(),
        AeroOptions::default(),
        AnalyticPlate::default(),
    );
    let wind = DVec3::new(56.0, 0.0, 0.0);
    let land = |h: f64| -> Option<f64> {
        let mut s = windborne::scenario::start_state(0.0);
        for n in 0..100_000 {
            let next = rk4_step(&model, &s, n as f64 * h, h, |_, _, _, _| wind);
            if !next.position.is_finite() {
                return None;
            }
            if next.position.y <= 0.0 {
                // linear interpolation between the two states is enough for this evidence
                let f = s.position.y / (s.position.y - next.position.y);
                return Some(s.position.x + f * (next.position.x - s.position.x));
            }
            s = next;
        }
        None
    };
    let tau = 21.9456 / (1.225 * 2.88 * 56.0);
    let x_ref = land(0.0005).unwrap();
    let err = |h: f64| land(h).map(|x| (x - x_ref) / x_ref);
    let fine = err(0.45 * tau).unwrap();
    assert!(fine.abs() < 0.01, "{fine}");
    // (None: diverged, which is as bad)
    if let Some(e) = err(1.8 * tau) {
        assert!(e.abs() > 0.2, "{e}");
    }
}
