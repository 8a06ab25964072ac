//! Scenarios: everything that defines a population of flights except the coefficient model.

mod kordi;

mod radians;

mod setup;

#[cfg(feature = "schema")]
mod schema;
#[cfg(feature = "schema")]
pub use schema::scenario_schema;

pub use setup::{KordiGusts, KordiSetup, KORDI_SPEED};

pub use radians::{kordi_cfd_field, kordi_paper_scenario, kordi_roof_pressure, kordi_scenario, kordi_scenario_with};

pub use kordi::{
    interpolated_row_deg, kordi_cfd_field_deg, kordi_paper_scenario_deg, kordi_placed_grid, kordi_roof_pressure_deg,
    kordi_scenario_deg, kordi_scenario_with_deg, preset_gust_factors_deg, start_state, wind_tunnel_targets_deg,
    KordiField, KordiRow, WindTunnelTargets, CFD_DIRECTIONS_DEG, KORDI_INTERNAL_CP, KORDI_ROWS, MEAN_ROOF_HEIGHT,
    PAPER_SIMULATED, RELEASE_POINT, ROOF_ANGLE_DEG, WIND_TUNNEL,
};

/// Re-exported from [`crate::geometry`], its home (kept here for existing callers).
pub use crate::geometry::rotate_y;

use crate::environment::{AeroOptions, Environment};
use crate::error::{finite, positive, Error, Result};
use crate::gust::{GustModel, GustSpec};
use crate::plate::Plate;
use crate::state::RigidState;
use crate::targets::{Building, CustomTarget, Facade, RoofContact};
use crate::wind::{SurfacePressureLoad, WindField, WindFieldSpec};
use crate::wind_speed::{SpeedDefinition, WindSpeedSampler, WindSpeedSpec};
use glam::{DQuat, DVec3};

/// Default RK4 step, s (the paper's choice).
pub const DEFAULT_TIME_STEP: f64 = 0.05;
/// Default simulated-time limit, s.
pub const DEFAULT_TIME_LIMIT: f64 = 60.0;
/// Largest number of steps a flight may take, `time_limit / time_step` (10⁸): the builder
/// refuses a smaller step or a longer limit, so that no input can hang a flight (at
/// 0.1–0.2 µs per step, 10⁸ steps are 10–20 s of one core). The paper's flights take about
/// 40 steps at h = 0.05 s; a 1 µs step over the default 60 s is 6·10⁷.
pub const MAX_STEPS: u64 = 100_000_000;

/// A serialisable description of a family of flights.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Scenario<G = GustSpec> {
    /// Free-form label used in reports.
    pub name: String,
    /// The plate.
    pub plate: Plate,
    /// Start state of every flight.
    pub initial_state: RigidState,
    /// Distribution of V_H.
    pub wind_speed: WindSpeedSpec,
    /// What V_H is, which decides the mean wind U_ref = r V_H the flights fly in: a mean speed
    /// (the default, the paper's assumption: r = 1), a gust speed converted to the mean by a
    /// gust-factor model, or a stated ratio ([`SpeedDefinition`];
    /// [`flight_wind_ratio`](Self::flight_wind_ratio) gives r). A scenario written before this
    /// field existed carries `"flight_wind_ratio": r`, read as [`SpeedDefinition::Ratio`].
    #[cfg_attr(
        feature = "serde",
        serde(
            default,
            alias = "flight_wind_ratio",
            deserialize_with = "crate::wind_speed::speed_definition_or_ratio"
        )
    )]
    pub speed_definition: SpeedDefinition,
    /// Shape of the mean wind field (default: uniform, the paper's wind).
    #[cfg_attr(feature = "serde", serde(default))]
    pub wind_field: WindFieldSpec,
    /// The roof's surface-pressure load on the panel near the source building (a model
    /// extension beyond the paper; default none).
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "Option::is_none"))]
    pub surface_pressure: Option<SurfacePressureLoad>,
    /// Gust model ([`GustSpec`], the serialisable choice, by default; any
    /// [`ParallelGust`](crate::gust::ParallelGust) for Monte Carlo).
    pub gust: G,
    /// Air and gravity.
    pub environment: Environment,
    /// Model switches.
    pub aero: AeroOptions,
    /// RK4 step, s.
    pub time_step: f64,
    /// Ground height, m.
    pub ground_height: f64,
    /// Time limit per flight, s.
    pub time_limit: f64,
    /// Vertical recording planes x = X_k, m.
    pub planes: Vec<f64>,
    /// Solid building targets (a flight ends on contact, except with a roof under
    /// `roof_contact`).
    #[cfg_attr(feature = "serde", serde(default))]
    pub buildings: Vec<Building>,
    /// The contact model of the buildings' roofs (a model extension; default none: a contact
    /// with any face ends the flight). With one, a panel that comes down on a roof bounces or
    /// slides off it ([`RoofContact`]); walls and the ground still end the flight.
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "Option::is_none"))]
    pub roof_contact: Option<RoofContact>,
    /// Recording facades.
    #[cfg_attr(feature = "serde", serde(default))]
    pub facades: Vec<Facade>,
    /// Targets of the caller's own ([`CustomTarget`]: a [`Terminal`](crate::targets::Terminal)
    /// ends a flight on contact, a [`Recorder`](crate::targets::Recorder) records passes),
    /// numbered by their place in this list. They are code, not data: a scenario holding one
    /// refuses to be serialised, and the serde form has none (default empty).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Vec::is_empty", with = "crate::targets::serde_form")
    )]
    #[cfg_attr(feature = "schema", schemars(skip))]
    pub custom_targets: Vec<CustomTarget>,
    /// Suggested number of Monte Carlo flights.
    pub flights: usize,
}

impl Default for Scenario<GustSpec> {
    /// Roof panel 10 m up at 40 m/s, no gusts, h = 0.05 s, planes at 20 and 30 m, 1000 flights.
    fn default() -> Self {
        Self {
            name: "default".into(),
            plate: Plate::roof_sheathing(),
            initial_state: RigidState::at_rest(DVec3::new(0.0, 10.0, 0.0), DQuat::IDENTITY),
            wind_speed: WindSpeedSpec::Fixed(40.0),
            speed_definition: SpeedDefinition::Mean,
            wind_field: WindFieldSpec::Uniform,
            surface_pressure: None,
            gust: GustSpec::None,
            environment: Environment::default(),
            aero: AeroOptions::default(),
            time_step: DEFAULT_TIME_STEP,
            ground_height: 0.0,
            time_limit: DEFAULT_TIME_LIMIT,
            planes: vec![20.0, 30.0],
            buildings: Vec::new(),
            roof_contact: None,
            facades: Vec::new(),
            custom_targets: Vec::new(),
            flights: 1000,
        }
    }
}

impl<G: GustModel + Clone> Scenario<G> {
    /// The same scenario with another gust model.
    pub fn with_gust<G2: GustModel + Clone>(self, gust: G2) -> Scenario<G2> {
        Scenario {
            name: self.name,
            plate: self.plate,
            initial_state: self.initial_state,
            wind_speed: self.wind_speed,
            speed_definition: self.speed_definition,
            wind_field: self.wind_field,
            surface_pressure: self.surface_pressure,
            gust,
            environment: self.environment,
            aero: self.aero,
            time_step: self.time_step,
            ground_height: self.ground_height,
            time_limit: self.time_limit,
            planes: self.planes,
            buildings: self.buildings,
            roof_contact: self.roof_contact,
            facades: self.facades,
            custom_targets: self.custom_targets,
            flights: self.flights,
        }
    }

    /// r = U_ref / V_H, the ratio of the mean wind the flights fly in to V_H, from
    /// [`speed_definition`](Self::speed_definition).
    ///
    /// # Errors
    /// Those of [`SpeedDefinition::flight_wind_ratio`].
    pub fn flight_wind_ratio(&self) -> Result<f64> {
        self.speed_definition.flight_wind_ratio()
    }

    /// Checks every part; the simulation builder checks the rest when a flight is built.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first bad part (wind-speed distribution, gust
    /// model, speed definition, time step, wind field, surface-pressure load, `flights` = 0).
    pub fn validate(&self) -> Result<()> {
        self.wind_speed.validate()?;
        self.validate_flight_parts()?;
        if self.flights == 0 {
            return Err(Error::InvalidParameter {
                name: "scenario.flights",
                value: 0.0,
                reason: "must be >= 1",
            });
        }
        Ok(())
    }

    /// The checks of one flight's settings, the one place they are made (by
    /// [`SimulationBuilder::build`], and so by every flight): air and model switches, gust
    /// model, speed definition, wind field, surface-pressure load, roof contact, time step and limit (and their step count,
    /// at most [`MAX_STEPS`](crate::simulation::MAX_STEPS)), ground, planes. Not the V_H
    /// distribution (a population's, checked by [`validate`](Self::validate) and the Monte
    /// Carlo builder; a single flight takes any V_H ≥ 0), nor the start state and V_H, which
    /// each (re)start checks.
    pub(crate) fn validate_flight_parts(&self) -> Result<()> {
        self.speed_definition.validate()?;
        self.environment.validate()?;
        self.aero.validate()?;
        self.gust.validate()?;
        self.wind_field.validate()?;
        if let Some(p) = &self.surface_pressure {
            p.validate()?;
        }
        if let Some(c) = &self.roof_contact {
            c.validate()?;
        }
        positive("time_step", self.time_step)?;
        positive("time_limit", self.time_limit)?;
        // no input may hang a flight: at about 0.1–0.2 µs per step, MAX_STEPS is a minute
        // of one core at most
        if self.time_limit / self.time_step > MAX_STEPS as f64 {
            return Err(Error::InvalidParameter {
                name: "time_step",
                value: self.time_step,
                reason: "time_limit / time_step exceeds MAX_STEPS (1e8 steps per flight)",
            });
        }
        finite("ground_height", self.ground_height)?;
        for &x in &self.planes {
            finite("record_planes", x)?;
        }
        Ok(())
    }
}
