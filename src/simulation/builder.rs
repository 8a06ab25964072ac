//! [`SimulationBuilder`]: the inputs of one flight, validated by `build`.

use super::target_set::target_sets;
use super::Simulation;
use crate::aero::AeroOptions;
use crate::aero::{AnalyticPlate, CoefficientModel};
use crate::dynamics::FlightModel;
use crate::environment::Environment;
use crate::error::{Error, Result};
use crate::gust::{GustModel, NoGust};
use crate::plate::Plate;
use crate::rng::{flight_rng, FlightRng};
use crate::scenario::{Scenario, Targets, WindSetup};
use crate::state::RigidState;
use crate::targets::{Building, CustomTarget, Facade};
use crate::wind::{MeanWind, SurfacePressureLoad, WindFieldSpec};
use crate::wind_speed::{SpeedDefinition, WindSpeedSampler, WindSpeedSpec};
use std::sync::Arc;

/// Builder for a [`Simulation`]: a thin builder over a [`Scenario`], which holds every setting
/// (each has one home), plus the coefficient model and the flight's RNG. Obtain with
/// [`Simulation::builder`] (the defaults below) or [`SimulationBuilder::from_scenario`]; every
/// setter is optional except [`initial_state`](Self::initial_state) for the former;
/// [`build`](Self::build) validates, once.
///
/// The flight's V_H is the scenario's [`wind.speed`](crate::scenario::WindSetup::speed): the fixed value
/// of [`wind_speed`](Self::wind_speed) (default 0: still air), or a draw from a distribution
/// with the flight's RNG, as the Monte Carlo engine draws it.
#[derive(Debug, Clone)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct SimulationBuilder<G = NoGust, C = AnalyticPlate> {
    scenario: Scenario<G>,
    has_initial: bool,
    rng: FlightRng,
    coefficients: C,
}

impl Default for SimulationBuilder {
    fn default() -> Self {
        Self {
            scenario: Scenario {
                name: "simulation".into(),
                wind: WindSetup {
                    speed: WindSpeedSpec::Fixed(0.0),
                    ..WindSetup::default()
                },
                targets: Targets::default(),
                ..Scenario::default()
            }
            .with_gust(NoGust),
            has_initial: false,
            rng: flight_rng(0, 0),
            coefficients: AnalyticPlate::default(),
        }
    }
}

/// The flights of a scenario (here, beside the builder they use, so that `scenario` stays
/// below `simulation` in the module order).
impl<G: GustModel + Clone> Scenario<G> {
    /// A simulation of one flight of this scenario with the coefficient model `coefficients`:
    /// [`flight`](Self::flight)`(coefficients, 0, 0)`, flight 0 of seed 0 (its V_H the fixed
    /// value or a draw from the distribution). [`Simulation::restart`] flies it again in another
    /// wind.
    ///
    /// # Errors
    /// Those of [`SimulationBuilder::build`](crate::simulation::SimulationBuilder::build).
    ///
    /// # Examples
    /// ```
    /// use windborne::aero::AnalyticPlate;
    /// use windborne::prelude::*;
    /// use windborne::scenario::kordi_scenario_deg;
    ///
    /// // one deterministic flight of the 0° preset, at the Table 1 mean speed and no gusts
    /// let mut sc = kordi_scenario_deg(0.0)?;
    /// sc.gust = GustSpec::None;
    /// let mut sim = sc.simulation(AnalyticPlate::default())?;
    /// sim.restart(sc.initial_state, MeanWind::new(56.0), windborne::rng::flight_rng(0, 0))?;
    /// let x = sim.run_to_impact()?.position().x;
    /// assert!((x - 78.2).abs() < 1.0, "{x}");
    /// # Ok::<(), windborne::Error>(())
    /// ```
    pub fn simulation<C: CoefficientModel>(&self, coefficients: C) -> Result<Simulation<G, C>> {
        SimulationBuilder::from_scenario(self.clone())
            .coefficients(coefficients)
            .build()
    }

    /// Flight `index` of the Monte Carlo run of this scenario with master seed `seed`, to fly
    /// alone: its V_H and gusts drawn from [`flight_rng`]`(seed, index)`
    /// as the engine draws them, so that it lands, bit for bit, where that run's flight
    /// `index` lands.
    ///
    /// # Errors
    /// Those of [`SimulationBuilder::build`], including
    /// [`Error::TimeStepTooLarge`] for this flight's V_H.
    pub fn flight<C: CoefficientModel>(&self, coefficients: C, seed: u64, index: u64) -> Result<Simulation<G, C>> {
        SimulationBuilder::from_scenario(self.clone())
            .coefficients(coefficients)
            .rng(crate::rng::flight_rng(seed, index))
            .build()
    }

    /// The Monte Carlo engine's prototype flight: V_H = 0 (each flight's V_H is drawn when it
    /// is restarted), so that building it checks everything but the per-flight time-step limit.
    pub(crate) fn prototype<C: CoefficientModel>(&self, coefficients: C) -> Result<Simulation<G, C>> {
        let mut prototype = self.clone();
        prototype.wind.speed = WindSpeedSpec::Fixed(0.0);
        prototype.simulation(coefficients)
    }
}

impl<G: GustModel + Clone> SimulationBuilder<G, AnalyticPlate> {
    /// A builder of one flight of `scenario` (its start state included), with analytic
    /// coefficients and the RNG [`flight_rng`]`(0, 0)` (flight 0 of seed 0).
    pub fn from_scenario(scenario: Scenario<G>) -> Self {
        Self {
            scenario,
            has_initial: true,
            rng: flight_rng(0, 0),
            coefficients: AnalyticPlate::default(),
        }
    }
}

impl<G: GustModel + Clone, C: CoefficientModel> SimulationBuilder<G, C> {
    /// The plate (default [`Plate::roof_sheathing`]).
    pub fn plate(mut self, plate: Plate) -> Self {
        self.scenario.plate = plate;
        self
    }
    /// Initial state (required). Must be finite and above the ground.
    pub fn initial_state(mut self, state: RigidState) -> Self {
        self.scenario.initial_state = state;
        self.has_initial = true;
        self
    }
    /// V_H, the reference wind speed, m/s (default 0: still air). The mean wind is r V_H.
    pub fn wind_speed(mut self, v_h: f64) -> Self {
        self.scenario.wind.speed = WindSpeedSpec::Fixed(v_h);
        self
    }
    /// What V_H is (default [`SpeedDefinition::Mean`], r = 1): see
    /// [`WindSetup::definition`](crate::scenario::WindSetup::definition).
    pub fn speed_definition(mut self, definition: SpeedDefinition) -> Self {
        self.scenario.wind.definition = definition;
        self
    }
    /// A stated flight-wind ratio r = U_x / V_H: the same as
    /// `speed_definition(SpeedDefinition::Ratio(r))`.
    #[deprecated(
        since = "0.1.0",
        note = "say what V_H is with `speed_definition` (a `SpeedDefinition::Gust` derives r; `SpeedDefinition::Ratio(r)` states it)"
    )]
    pub fn flight_wind_ratio(self, r: f64) -> Self {
        self.speed_definition(SpeedDefinition::Ratio(r))
    }
    /// Mean wind (V_H and a stated r together).
    pub fn mean_wind(mut self, wind: MeanWind) -> Self {
        self.scenario.wind.speed = WindSpeedSpec::Fixed(wind.wind_speed);
        self.scenario.wind.definition = SpeedDefinition::Ratio(wind.flight_wind_ratio);
        self
    }
    /// The mean wind field's shape (default [`WindFieldSpec::Uniform`], the paper's wind):
    /// the wind at a stage is r V_H (u(x, t) + δ), see [`crate::wind`]. Accepts a
    /// [`WindFieldSpec`], a [`BoundaryLayer`](crate::wind::BoundaryLayer), a
    /// [`BuildingWake`](crate::wind::BuildingWake), a [`GriddedField`](crate::wind::GriddedField)
    /// or an `Arc<dyn WindField>`.
    pub fn wind_field(mut self, field: impl Into<WindFieldSpec>) -> Self {
        self.scenario.wind.field = field.into();
        self
    }
    /// The roof's surface-pressure load near a building ([`SurfacePressureLoad`], a model
    /// extension; default none). The Monte Carlo engine flies such flights in its lanes too,
    /// the load asked lane by lane on each stage's attitude (the same bits as alone).
    pub fn surface_pressure(mut self, load: Option<SurfacePressureLoad>) -> Self {
        self.scenario.wind.surface_pressure = load;
        self
    }
    /// Gust model (default [`NoGust`]).
    pub fn gust<G2: GustModel + Clone>(self, gust: G2) -> SimulationBuilder<G2, C> {
        SimulationBuilder {
            scenario: self.scenario.with_gust(gust),
            has_initial: self.has_initial,
            rng: self.rng,
            coefficients: self.coefficients,
        }
    }
    /// Coefficient model (default [`AnalyticPlate`]).
    pub fn coefficients<C2: CoefficientModel>(self, coefficients: C2) -> SimulationBuilder<G, C2> {
        SimulationBuilder {
            scenario: self.scenario,
            has_initial: self.has_initial,
            rng: self.rng,
            coefficients,
        }
    }

    /// The scenario the builder holds (every setting but the coefficient model and the RNG).
    pub fn scenario(&self) -> &Scenario<G> {
        &self.scenario
    }
    /// Air density and gravity (default [`Environment::default`]).
    pub fn environment(mut self, environment: Environment) -> Self {
        self.scenario.environment = environment;
        self
    }
    /// Aerodynamic model switches (default: all on).
    pub fn aero_options(mut self, aero: AeroOptions) -> Self {
        self.scenario.aero = aero;
        self
    }
    /// RK4 step h, s (default 0.05).
    pub fn time_step(mut self, h: f64) -> Self {
        self.scenario.integration.time_step = h;
        self
    }
    /// Ground height y_g, m (default 0).
    pub fn ground_height(mut self, y_g: f64) -> Self {
        self.scenario.targets.ground_height = y_g;
        self
    }
    /// Simulated-time limit t_max, s (default 60).
    pub fn time_limit(mut self, t_max: f64) -> Self {
        self.scenario.integration.time_limit = t_max;
        self
    }
    /// Vertical recording planes x = X_k, m (default none; the paper uses 20 and 30).
    pub fn record_planes(mut self, planes: &[f64]) -> Self {
        self.scenario.targets.planes = planes.to_vec();
        self
    }
    /// Solid building targets: the flight ends at the first contact of the centroid with any
    /// of them (a roof under [`roof_contact`](Self::roof_contact) excepted) or with the ground
    /// (default none). The start must be outside all of them.
    pub fn buildings(mut self, buildings: &[Building]) -> Self {
        self.scenario.targets.buildings = buildings.to_vec();
        self
    }
    /// The buildings' roof contact model (default none: a roof contact ends the flight like
    /// any other): with one, a panel that comes down on a roof bounces or slides off it
    /// ([`RoofContact`](crate::targets::RoofContact)).
    pub fn roof_contact(mut self, contact: crate::targets::RoofContact) -> Self {
        self.scenario.targets.roof_contact = Some(contact);
        self
    }
    /// Facades that record every pass of the panel without ending the flight (default none).
    pub fn facades(mut self, facades: &[Facade]) -> Self {
        self.scenario.targets.facades = facades.to_vec();
        self
    }
    /// What passes a facade (default [`ContactGeometry::Plate`](crate::targets::ContactGeometry):
    /// the panel's whole rectangle; `Centroid`: its centroid, as before finite contact).
    pub fn facade_contact(mut self, geometry: crate::targets::ContactGeometry) -> Self {
        self.scenario.targets.facade_contact = geometry;
        self
    }
    /// What touches a building (default `Centroid`; `Plate`: the panel's rectangle, refused
    /// with a roof contact model).
    pub fn building_contact(mut self, geometry: crate::targets::ContactGeometry) -> Self {
        self.scenario.targets.building_contact = geometry;
        self
    }
    /// What touches the ground (default `Centroid`; with `Plate` the first corner touch is
    /// recorded too, [`Simulation::ground_touch`]; the flight lands where the centroid does).
    pub fn ground_contact(mut self, geometry: crate::targets::ContactGeometry) -> Self {
        self.scenario.targets.ground_contact = geometry;
        self
    }
    /// Adds a target of the caller's own ([`CustomTarget`]): a
    /// [`Terminal`](crate::targets::Terminal) ends the flight at its first contact
    /// ([`Surface::Target`](crate::impact::Surface::Target)), a
    /// [`Recorder`](crate::targets::Recorder) records passes
    /// ([`Simulation::target_passes`]). Targets are numbered in the order added.
    pub fn custom_target(mut self, target: CustomTarget) -> Self {
        self.scenario.targets.custom.push(target);
        self
    }
    /// Seeds the flight's RNG with [`flight_rng`]`(seed, 0)` (default seed 0). Only gust
    /// models draw from it.
    pub fn seed(mut self, seed: u64) -> Self {
        self.rng = flight_rng(seed, 0);
        self
    }
    /// Uses this RNG for the flight.
    pub fn rng(mut self, rng: FlightRng) -> Self {
        self.rng = rng;
        self
    }

    /// Validates every input and builds the simulation at t = 0.
    ///
    /// # Errors
    /// * [`Error::Missing`] without an initial state;
    /// * [`Error::InvalidParameter`] naming the input that is out of its domain (environment,
    ///   model switches, wind, field, gust model, time step and limit, ground, planes,
    ///   targets, the step count `time_limit / time_step` above
    ///   [`MAX_STEPS`](crate::scenario::MAX_STEPS));
    /// * [`Error::StartBelowGround`] or a start inside a building;
    /// * [`Error::TimeStepTooLarge`] when h exceeds [`max_time_step`](super::max_time_step)
    ///   for the builder's wind.
    ///
    /// # Examples
    /// ```
    /// use windborne::prelude::*;
    ///
    /// let start = windborne::scenario::start_state(0.0); // the Kordi panel at 0°
    /// let sim = Simulation::builder().initial_state(start).wind_speed(56.0).build()?;
    /// assert_eq!(sim.time(), 0.0);
    /// // a step the plate cannot be integrated with is refused, not flown
    /// let too_coarse = Simulation::builder().initial_state(start).wind_speed(56.0).time_step(0.5).build();
    /// assert!(matches!(too_coarse, Err(Error::TimeStepTooLarge { .. })));
    /// # Ok::<(), windborne::Error>(())
    /// ```
    pub fn build(self) -> Result<Simulation<G, C>> {
        let Self {
            scenario: sc,
            has_initial,
            mut rng,
            coefficients,
        } = self;
        if !has_initial {
            return Err(Error::Missing { name: "initial_state" });
        }
        sc.validate_flight_parts()?;
        // the flight's V_H: a fixed value draws nothing (as in the Monte Carlo engine)
        let wind = MeanWind {
            wind_speed: sc.wind.speed.sample_speed(&mut rng),
            flight_wind_ratio: sc.flight_wind_ratio()?,
        };
        let initial = sc.initial_state;
        let (terminals, recorders) = target_sets(sc.targets, &sc.plate);
        let mut sim = Simulation {
            model: FlightModel::new(sc.plate, sc.environment, sc.aero, coefficients),
            gust: sc.gust,
            wind,
            field: sc.wind.field,
            pressure: sc.wind.surface_pressure.map(Arc::new),
            rng,
            integration: sc.integration,
            terminals,
            recorders,
            state: initial,
            step_index: 0,
            contact: None,
        };
        sim.restart_with(initial, wind, None)?;
        Ok(sim)
    }
}
