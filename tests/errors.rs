//! Bad input gets a typed error naming the parameter and value, never a panic.

use glam::{DQuat, DVec3};
use windborne::aero::{AeroCoefficients, CoefficientModel};
use windborne::prelude::*;

fn start() -> RigidState {
    RigidState::at_rest(DVec3::new(0.0, 5.0, 0.0), DQuat::IDENTITY)
}

fn param_name(r: Result<Simulation>) -> &'static str {
    match r {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn builder_rejects_bad_numbers() {
    assert_eq!(
        param_name(Simulation::builder().initial_state(start()).time_step(0.0).build()),
        "time_step"
    );
    assert_eq!(
        param_name(Simulation::builder().initial_state(start()).time_step(-0.01).build()),
        "time_step"
    );
    assert_eq!(
        param_name(Simulation::builder().initial_state(start()).time_step(f64::NAN).build()),
        "time_step"
    );
    assert_eq!(
        param_name(
            Simulation::builder()
                .initial_state(start())
                .wind_speed(f64::NAN)
                .build()
        ),
        "mean_wind.wind_speed"
    );
    assert_eq!(
        param_name(Simulation::builder().initial_state(start()).wind_speed(-3.0).build()),
        "mean_wind.wind_speed"
    );
    // 360 meant as degrees per second: 18 rad per 0.05 s step is refused, 10 rad/s is taken
    let spinning = |w: f64| RigidState {
        angular_velocity: DVec3::new(0.0, 0.0, w),
        ..start()
    };
    assert_eq!(
        param_name(Simulation::builder().initial_state(spinning(360.0)).build()),
        "initial_state.angular_velocity"
    );
    assert!(Simulation::builder().initial_state(spinning(10.0)).build().is_ok());
    assert!(Simulation::builder()
        .initial_state(spinning(360.0))
        .time_step(0.001)
        .build()
        .is_ok());
    #[allow(deprecated)] // the deprecated alias still works and names its parameter
    let alias = Simulation::builder()
        .initial_state(start())
        .flight_wind_ratio(f64::INFINITY)
        .build();
    assert_eq!(param_name(alias), "wind.flight_wind_ratio");
    // a gust speed below its roughness length, a mean period shorter than the gust
    let gust = |height: f64, mean_period: f64| {
        windborne::wind_speed::SpeedDefinition::Gust(windborne::wind_speed::GustSpeed {
            duration: 3.0,
            height,
            roughness: 0.03,
            mean_period,
            model: windborne::wind_speed::GustFactorModel::Cook,
        })
    };
    for (definition, name) in [
        (gust(0.01, 3600.0), "gust_speed.height"),
        (gust(10.0, 2.0), "gust_speed.mean_period"),
    ] {
        assert_eq!(
            param_name(
                Simulation::builder()
                    .initial_state(start())
                    .speed_definition(definition)
                    .build()
            ),
            name
        );
    }
    assert_eq!(
        param_name(Simulation::builder().initial_state(start()).time_limit(0.0).build()),
        "time_limit"
    );
    assert_eq!(
        param_name(
            Simulation::builder()
                .initial_state(start())
                .ground_height(f64::NAN)
                .build()
        ),
        "ground_height"
    );
    assert_eq!(
        param_name(
            Simulation::builder()
                .initial_state(start())
                .record_planes(&[20.0, f64::NAN])
                .build()
        ),
        "record_planes"
    );
    assert_eq!(
        param_name(
            Simulation::builder()
                .initial_state(start())
                .environment(Environment {
                    air_density: -1.0,
                    gravity: 9.81
                })
                .build()
        ),
        "environment.air_density"
    );
    let nan_pos = RigidState {
        position: DVec3::new(f64::NAN, 5.0, 0.0),
        ..start()
    };
    assert_eq!(
        param_name(Simulation::builder().initial_state(nan_pos).build()),
        "initial_state.position"
    );
    let zero_q = RigidState {
        orientation: DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0),
        ..start()
    };
    assert_eq!(
        param_name(Simulation::builder().initial_state(zero_q).build()),
        "initial_state.orientation"
    );
    match Simulation::builder().initial_state(start()).time_step(-1.0).build() {
        Err(e) => assert!(e.to_string().contains("time_step") && e.to_string().contains("-1")),
        Ok(_) => unreachable!(),
    }
}

#[test]
fn start_at_or_below_ground_and_missing_state() {
    let at = RigidState {
        position: DVec3::new(0.0, 0.0, 0.0),
        ..start()
    };
    assert!(matches!(
        Simulation::builder().initial_state(at).build(),
        Err(Error::StartBelowGround { y: 0.0, ground: 0.0 })
    ));
    assert!(matches!(
        Simulation::builder().initial_state(start()).ground_height(6.0).build(),
        Err(Error::StartBelowGround { .. })
    ));
    assert!(matches!(
        Simulation::builder().build(),
        Err(Error::Missing { name: "initial_state" })
    ));
}

#[test]
fn plate_sizes_and_mass() {
    assert!(matches!(
        Plate::new(0.01, 1.0, 2.0, -1.0),
        Err(Error::InvalidParameter { name: "plate.mass", .. })
    ));
    assert!(matches!(
        Plate::new(0.0, 1.0, 2.0, 1.0),
        Err(Error::InvalidParameter { name: "plate.l_x", .. })
    ));
    assert!(matches!(
        Plate::from_density(0.01, 1.0, 2.0, -600.0),
        Err(Error::InvalidParameter {
            name: "plate.density",
            ..
        })
    ));
}

#[test]
fn time_limit_is_an_error_not_a_panic() {
    // Face-on plate in still air and no gravity never lands.
    let mut sim = Simulation::builder()
        .initial_state(start())
        .environment(Environment {
            air_density: 1.225,
            gravity: 0.0,
        })
        .time_limit(0.5)
        .build()
        .unwrap();
    assert_eq!(sim.run_to_impact(), Err(Error::TimeLimit { t_max: 0.5 }));
}

#[derive(Debug)]
struct Poison;
impl CoefficientModel for Poison {
    fn coefficients(&self, epsilon: f64, _g: f64, _ar: f64) -> AeroCoefficients {
        AeroCoefficients {
            normal: if epsilon > 1.0 { f64::NAN } else { 1.0 },
            centre_of_pressure: 0.0,
        }
    }
}

#[test]
fn non_finite_state_is_an_error_with_the_time() {
    let mut sim = Simulation::builder()
        .initial_state(start())
        .wind_speed(30.0)
        .coefficients(Poison)
        .build()
        .unwrap();
    assert_eq!(sim.run_to_impact(), Err(Error::NonFinite { time: 0.0 }));
}

#[test]
fn stepping_after_impact_is_an_error() {
    let mut sim = Simulation::builder()
        .initial_state(start())
        .environment(Environment::vacuum())
        .build()
        .unwrap();
    let imp = sim.run_to_impact().unwrap();
    assert_eq!(sim.step(), Err(Error::FlightOver { time: imp.time() }));
}

#[test]
fn bad_ou_gusts() {
    // (uniform-gust and pattern errors are tested beside their code in src/gust/uniform.rs)
    assert!(matches!(
        OuGust::vertical_lateral(0.1, 0.1, 0.0),
        Err(Error::InvalidParameter {
            name: "gust.time_scale",
            ..
        })
    ));
    assert!(matches!(
        OuGust::vertical_lateral(-0.1, 0.1, 1.0),
        Err(Error::InvalidParameter {
            name: "gust.intensity",
            ..
        })
    ));
}

#[test]
fn inputs_that_would_hang_or_flip_the_physics_are_refused() {
    let build = |b: windborne::simulation::SimulationBuilder| b.initial_state(start()).build().map(|_| ());
    // 60 s at 1e-12 s is 6e13 steps: refused, naming the step
    let e = build(Simulation::builder().time_step(1e-12)).unwrap_err();
    assert!(matches!(e, Error::InvalidParameter { name: "time_step", .. }), "{e}");
    // the limit is time_limit / time_step: the same step over 1 ms is fine
    assert!(build(Simulation::builder().time_step(1e-12).time_limit(1e-4)).is_ok());
    assert!(build(Simulation::builder().time_step(6e-7)).is_ok());
    // gravity pointing up is a sign slip; zero gravity stays allowed (analytic limits)
    let up = Environment {
        air_density: 1.225,
        gravity: -9.81,
    };
    let e = build(Simulation::builder().environment(up)).unwrap_err();
    assert!(
        matches!(
            e,
            Error::InvalidParameter {
                name: "environment.gravity",
                ..
            }
        ),
        "{e}"
    );
    let zero_g = Environment {
        air_density: 1.225,
        gravity: 0.0,
    };
    assert!(build(Simulation::builder().environment(zero_g)).is_ok());
    // a damping coefficient > 0 would feed the rotation
    let pumping = AeroOptions {
        damping_coefficients: glam::DVec3::new(-0.01, 0.185, -0.2),
        ..AeroOptions::default()
    };
    let e = build(Simulation::builder().aero_options(pumping)).unwrap_err();
    assert!(
        matches!(e, Error::InvalidParameter { name: "aero_options.damping_coefficients", value, .. } if value == 0.185),
        "{e}"
    );
}

#[test]
fn a_step_above_the_plates_aerodynamic_time_scale_is_refused() {
    use windborne::simulation::max_time_step;
    // τ_a = m/(ρ A U) = 21.9456/(1.225 · 2.88 · 56) = 0.11111 s for the roof panel at 56 m/s
    let tau = 21.9456 / (1.225 * 2.88 * 56.0);
    let plate = Plate::roof_sheathing();
    let (limit, speed) = max_time_step(&plate, &Environment::default(), 56.0);
    assert!((limit - tau).abs() < 1e-12 && speed == 56.0, "{limit}");
    // in still air the scale is the face-on terminal speed √(2 m g/(ρ A 1.17)) = 10.21 m/s
    let v_t = (2.0f64 * 21.9456 * 9.81 / (1.225 * 2.88 * 1.17)).sqrt();
    let (still, s) = max_time_step(&plate, &Environment::default(), 0.0);
    assert!((s - v_t).abs() < 1e-9 && (still - 21.9456 / (1.225 * 2.88 * v_t)).abs() < 1e-12);
    assert_eq!(max_time_step(&plate, &Environment::vacuum(), 56.0).0, f64::INFINITY);
    // the cases: h = 0.2 s (x = 137.5 m instead of 78), 1 s (upwind), 100 s
    let start = windborne::scenario::start_state(0.0);
    for h in [0.2, 1.0, 100.0] {
        let e = Simulation::builder()
            .initial_state(start)
            .wind_speed(56.0)
            .time_step(h)
            .time_limit(1000.0)
            .build()
            .unwrap_err();
        assert!(
            matches!(e, Error::TimeStepTooLarge { time_step, limit, .. } if time_step == h && (limit - tau).abs() < 1e-12),
            "{e}"
        );
    }
    // the paper's step, and steps up to the limit, are fine
    for h in [0.05, 0.1, 0.111] {
        let mut sim = Simulation::builder()
            .initial_state(start)
            .wind_speed(56.0)
            .time_step(h)
            .build()
            .unwrap();
        let x = sim.run_to_impact().unwrap().position().x;
        assert!((x - 78.17).abs() < 0.05 * 78.17, "h = {h}: x = {x}");
    }
    // in a Monte Carlo run each such flight is a counted failure, never a wrong landing
    let mut sc = windborne::scenario::kordi_paper_scenario_deg(0.0).unwrap();
    sc.integration.time_step = 0.2;
    let t = windborne::montecarlo::MonteCarlo::builder(sc)
        .flights(50)
        .build()
        .unwrap()
        .run_summary()
        .unwrap()
        .totals()
        .tally;
    assert_eq!((t.time_step_too_large, t.landed, t.failed()), (50, 0, 50));
}
