//! [`SimulationBuilder`]: the inputs of one flight, validated by `build`.

use super::events::{FacadeLog, Ground, Planes};
use super::{Simulation, DEFAULT_TIME_LIMIT, DEFAULT_TIME_STEP, MAX_STEPS};
use crate::aero::{AnalyticPlate, CoefficientModel};
use crate::dynamics::FlightModel;
use crate::environment::{AeroOptions, Environment};
use crate::error::{finite, positive, Error, Result};
use crate::gust::{GustModel, NoGust};
use crate::plate::Plate;
use crate::rng::{flight_rng, FlightRng};
use crate::state::RigidState;
use crate::targets::{Building, Facade};
use crate::wind::{MeanWind, SurfacePressureLoad, WindField, WindFieldSpec};
use std::sync::Arc;

/// Builder for a [`Simulation`]. Obtain with [`Simulation::builder`]; every setter is
/// optional except [`initial_state`](Self::initial_state); [`build`](Self::build) validates.
#[derive(Debug, Clone)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct SimulationBuilder<G = NoGust, C = AnalyticPlate> {
    settings: Settings,
    gust: G,
    coefficients: C,
}

/// The builder's inputs that do not depend on its type parameters.
#[derive(Debug, Clone)]
struct Settings {
    plate: Plate,
    initial: Option<RigidState>,
    wind: MeanWind,
    environment: Environment,
    aero: AeroOptions,
    time_step: f64,
    ground_height: f64,
    time_limit: f64,
    planes: Vec<f64>,
    buildings: Vec<Building>,
    facades: Vec<Facade>,
    rng: FlightRng,
    field: WindFieldSpec,
    pressure: Option<Arc<SurfacePressureLoad>>,
}

impl Default for SimulationBuilder {
    fn default() -> Self {
        Self {
            settings: Settings {
                plate: Plate::roof_sheathing(),
                initial: None,
                wind: MeanWind::new(0.0),
                environment: Environment::default(),
                aero: AeroOptions::default(),
                time_step: DEFAULT_TIME_STEP,
                ground_height: 0.0,
                time_limit: DEFAULT_TIME_LIMIT,
                planes: Vec::new(),
                buildings: Vec::new(),
                facades: Vec::new(),
                rng: flight_rng(0, 0),
                field: WindFieldSpec::Uniform,
                pressure: None,
            },
            gust: NoGust,
            coefficients: AnalyticPlate::default(),
        }
    }
}

impl<G: GustModel, C: CoefficientModel> SimulationBuilder<G, C> {
    /// The plate (default [`Plate::roof_sheathing`]).
    pub fn plate(mut self, plate: Plate) -> Self {
        self.settings.plate = plate;
        self
    }
    /// Initial state (required). Must be finite and above the ground.
    pub fn initial_state(mut self, state: RigidState) -> Self {
        self.settings.initial = Some(state);
        self
    }
    /// V_H, the reference wind speed, m/s (default 0: still air). The mean wind is r V_H.
    pub fn wind_speed(mut self, v_h: f64) -> Self {
        self.settings.wind.reference_speed = v_h;
        self
    }
    /// Flight-wind ratio r = U_x / V_H (default 1).
    pub fn flight_wind_ratio(mut self, r: f64) -> Self {
        self.settings.wind.flight_wind_ratio = r;
        self
    }
    /// Mean wind (V_H and r together).
    pub fn mean_wind(mut self, wind: MeanWind) -> Self {
        self.settings.wind = wind;
        self
    }
    /// The mean wind field's shape (default [`WindFieldSpec::Uniform`], the paper's wind):
    /// the wind at a stage is r V_H (u(x, t) + δ), see [`crate::wind`]. Accepts a
    /// [`WindFieldSpec`], a [`BoundaryLayer`](crate::wind::BoundaryLayer), a
    /// [`BuildingWake`](crate::wind::BuildingWake), a [`GriddedField`](crate::wind::GriddedField)
    /// or an `Arc<dyn WindField>`.
    pub fn wind_field(mut self, field: impl Into<WindFieldSpec>) -> Self {
        self.settings.field = field.into();
        self
    }
    /// The roof's surface-pressure load near a building ([`SurfacePressureLoad`], a model
    /// extension; default none). A flight with it is stepped one at a time, also in the
    /// Monte Carlo engine's lanes.
    pub fn surface_pressure(mut self, load: Option<SurfacePressureLoad>) -> Self {
        self.settings.pressure = load.map(Arc::new);
        self
    }
    /// Gust model (default [`NoGust`]).
    pub fn gust<G2: GustModel>(self, gust: G2) -> SimulationBuilder<G2, C> {
        SimulationBuilder {
            settings: self.settings,
            gust,
            coefficients: self.coefficients,
        }
    }
    /// Coefficient model (default [`AnalyticPlate`]).
    pub fn coefficients<C2: CoefficientModel>(self, coefficients: C2) -> SimulationBuilder<G, C2> {
        SimulationBuilder {
            settings: self.settings,
            gust: self.gust,
            coefficients,
        }
    }
    /// Air density and gravity (default [`Environment::default`]).
    pub fn environment(mut self, environment: Environment) -> Self {
        self.settings.environment = environment;
        self
    }
    /// Aerodynamic model switches (default: all on).
    pub fn aero_options(mut self, aero: AeroOptions) -> Self {
        self.settings.aero = aero;
        self
    }
    /// RK4 step h, s (default 0.05).
    pub fn time_step(mut self, h: f64) -> Self {
        self.settings.time_step = h;
        self
    }
    /// Ground height y_g, m (default 0).
    pub fn ground_height(mut self, y_g: f64) -> Self {
        self.settings.ground_height = y_g;
        self
    }
    /// Simulated-time limit t_max, s (default 60).
    pub fn time_limit(mut self, t_max: f64) -> Self {
        self.settings.time_limit = t_max;
        self
    }
    /// Vertical recording planes x = X_k, m (default none; the paper uses 20 and 30).
    pub fn record_planes(mut self, planes: &[f64]) -> Self {
        self.settings.planes = planes.to_vec();
        self
    }
    /// Solid building targets: the flight ends at the first contact of the centroid with any
    /// of them or with the ground (default none). The start must be outside all of them.
    pub fn buildings(mut self, buildings: &[Building]) -> Self {
        self.settings.buildings = buildings.to_vec();
        self
    }
    /// Facades that record every pass of the centroid without ending the flight (default none).
    pub fn facades(mut self, facades: &[Facade]) -> Self {
        self.settings.facades = facades.to_vec();
        self
    }
    /// Seeds the flight's RNG with [`flight_rng`]`(seed, 0)` (default seed 0). Only gust
    /// models draw from it.
    pub fn seed(mut self, seed: u64) -> Self {
        self.settings.rng = flight_rng(seed, 0);
        self
    }
    /// Uses this RNG for the flight.
    pub fn rng(mut self, rng: FlightRng) -> Self {
        self.settings.rng = rng;
        self
    }

    /// Validates every input and builds the simulation at t = 0.
    ///
    /// # Errors
    /// * [`Error::Missing`] without an initial state;
    /// * [`Error::InvalidParameter`] naming the input that is out of its domain (environment,
    ///   model switches, wind, field, gust model, time step and limit, ground, planes,
    ///   targets, the step count `time_limit / time_step` above
    ///   [`MAX_STEPS`](super::MAX_STEPS));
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
            settings: st,
            gust,
            coefficients,
        } = self;
        let initial = st.initial.ok_or(Error::Missing { name: "initial_state" })?;
        st.environment.validate()?;
        st.aero.validate()?;
        st.wind.validate()?;
        st.field.validate()?;
        if let Some(p) = &st.pressure {
            p.validate()?;
        }
        gust.validate()?;
        positive("time_step", st.time_step)?;
        positive("time_limit", st.time_limit)?;
        // no input may hang a flight: at about 0.1–0.2 µs per step, MAX_STEPS is a minute
        // of one core at most
        if st.time_limit / st.time_step > MAX_STEPS as f64 {
            return Err(Error::InvalidParameter {
                name: "time_step",
                value: st.time_step,
                reason: "time_limit / time_step exceeds MAX_STEPS (1e8 steps per flight)",
            });
        }
        finite("ground_height", st.ground_height)?;
        for &x in &st.planes {
            finite("record_planes", x)?;
        }
        let mut sim = Simulation {
            model: FlightModel::new(st.plate, st.environment, st.aero, coefficients),
            gust,
            wind: st.wind,
            field: st.field,
            pressure: st.pressure,
            rng: st.rng,
            h: st.time_step,
            ground: Ground {
                height: st.ground_height,
            },
            t_max: st.time_limit,
            planes: Planes::new(st.planes),
            buildings: st.buildings,
            facades: FacadeLog::new(st.facades),
            state: initial,
            step_index: 0,
            contact: None,
        };
        sim.restart_with(initial, st.wind, None)?;
        Ok(sim)
    }
}
