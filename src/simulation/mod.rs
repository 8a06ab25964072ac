//! The [`Simulation`] builder and driver: one plate, one flight, stepped or run to impact.

use crate::aero::{AnalyticPlate, CoefficientModel};
use crate::dynamics::FlightModel;
use crate::environment::Environment;
use crate::error::{Error, Result};
use crate::gust::{GustModel, NoGust, StageClock};
use crate::impact::{Contact, Impact, PlaneCrossing};
use crate::plate::Plate;
use crate::rng::FlightRng;
use crate::scenario::IntegrationParameters;
use crate::state::RigidState;
use crate::stepper::rk4_step;
use crate::targets::{Building, Facade, FacadePass, GroundTouch, RoofContact, TargetPass};
use crate::wind::{MeanWind, SurfacePressureLoad, WindField, WindFieldSpec};
use glam::DVec3;
use std::sync::Arc;

/// The largest time step the crate accepts, as a multiple of the plate's aerodynamic time
/// scale τ_a = m/(ρ_a A U) (see [`max_time_step`]).
pub const MAX_STEP_OVER_TAU: f64 = 1.0;

/// The largest turn of the start's angular velocity in one step, |ω| h, rad: RK4 on the
/// quaternion equation loses its accuracy (and, near 2.8 rad, its stability) beyond it.
pub const MAX_TURN_PER_STEP: f64 = 1.0;

/// Face-on normal-force coefficient used for the still-air speed scale of [`max_time_step`]:
/// the analytic plate's, whatever the flight's coefficient model, because the limit is a speed
/// scale with a margin (1.0 τ_a against the 1.39 τ_a of the instability), not a load; a table
/// whose face-on C_N differs by ±20 % moves the terminal speed by −9 % / +12 % (∝ C_N^−½).
const C_N90: f64 = 1.17;

/// The largest time step (s) for `plate` in air of density ρ_a (`environment`) in the mean
/// wind of speed `mean_speed` = U_ref = r V_H (m/s), and the speed U it was computed for:
/// ([`MAX_STEP_OVER_TAU`] · τ_a, U), with
/// τ_a = m/(ρ_a A U) the time in which quadratic drag at speed U changes the plate's
/// velocity by U, and U the larger of the wind speed and the face-on terminal speed
/// √(2 m g/(ρ_a A C_N90)) (the relative speed of a plate falling in still air).
/// `f64::INFINITY` without air.
///
/// Why: linearised, quadratic drag relaxes the relative velocity at the rate λ = 2/τ_a, and
/// classical RK4 is unstable for h λ > 2.785, i.e. h > 1.39 τ_a. Measured on the Kordi
/// flights (no gusts; landing x against h = 0.0005 s; 0°/56 m/s, 30°/41 m/s, 0°/100 m/s,
/// 30°/80 m/s): |error| ≤ 0.4 % for h ≤ 0.5 τ_a, 1–6 % between 0.6 and 1.35 τ_a, and
/// +67 % to +76 %, NaN or a landing upwind from 1.6 τ_a on. The paper's h = 0.05 s is 0.45 τ_a
/// at 56 m/s; the limit (1.0 τ_a) leaves a margin below the instability.
pub fn max_time_step(plate: &Plate, environment: &Environment, mean_speed: f64) -> (f64, f64) {
    let (rho, area, m) = (environment.air_density, plate.area(), plate.mass());
    if rho <= 0.0 {
        return (f64::INFINITY, mean_speed.abs());
    }
    let terminal = (2.0 * m * environment.gravity / (rho * area * C_N90)).sqrt();
    let speed = mean_speed.abs().max(terminal);
    (MAX_STEP_OVER_TAU * m / (rho * area * speed), speed)
}

mod builder;
mod detect;
mod halt;
mod lane_step;
mod stage;
mod target_set;

pub use builder::SimulationBuilder;
pub(crate) use halt::Halt;
use stage::stage_wind;
pub(crate) use stage::{with_mean_kind, FieldMean, LoadedMean, MeanWindOf, UniformMean};
use target_set::{RecorderSet, TerminalSet};

/// What one call to [`Simulation::step`] did.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum StepEvent {
    /// Advanced one full step; nothing recorded.
    Advanced,
    /// Advanced one full step in which a recorder recorded something: what it recorded, as
    /// counts of the new entries ([`StepRecords`]).
    Recorded(StepRecords),
    /// Hit the ground or a building inside the step; the flight is over. Crossings in the same step that
    /// were not later than the impact are included in the report.
    Impact(Box<Impact>),
}

/// What the recorders recorded in one step ([`StepEvent::Recorded`]): how many new entries each
/// list gained, the entries themselves being the last ones of [`Simulation::crossings`] (the
/// planes crossed for the first time), [`Simulation::facade_passes`] and
/// [`Simulation::target_passes`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StepRecords {
    /// Recording planes crossed for the first time.
    pub planes: usize,
    /// Passes through facades.
    pub facade_passes: usize,
    /// Passes through custom recorders.
    pub target_passes: usize,
    /// Whether the panel's first touch of the ground ([`Simulation::ground_touch`]) was in
    /// this step.
    pub ground_touch: bool,
}

impl StepRecords {
    /// Whether anything was recorded.
    pub fn any(&self) -> bool {
        self.planes + self.facade_passes + self.target_passes > 0 || self.ground_touch
    }
}

/// One flight of one plate. Drive it with [`step`](Self::step) or
/// [`run_to_impact`](Self::run_to_impact); reuse it for another flight with
/// [`restart`](Self::restart) (no reallocation).
///
/// The step loop performs no heap allocation; only the final [`Impact`] report allocates
/// (its crossing list).
///
/// # Examples
/// Step by step, then reuse for a second flight:
/// ```
/// use windborne::prelude::*;
///
/// let start = windborne::scenario::start_state(0.0);
/// let mut sim = Simulation::builder()
///     .initial_state(start)
///     .wind_speed(56.0)
///     .record_planes(&[20.0])
///     .build()?;
/// let mut crossed = false;
/// let impact = loop {
///     match sim.step()? {
///         StepEvent::Recorded(r) => crossed |= r.planes > 0,
///         StepEvent::Impact(impact) => break impact,
///         _ => {}
///     }
/// };
/// assert!(crossed && impact.position().x > 20.0);
/// // the same plate and settings, another wind
/// sim.restart(start, MeanWind::new(40.0), windborne::rng::flight_rng(0, 1))?;
/// assert!(sim.run_to_impact()?.position().x < impact.position().x);
/// # Ok::<(), windborne::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Simulation<G = NoGust, C = AnalyticPlate> {
    model: FlightModel<C>,
    gust: G,
    wind: MeanWind,
    field: WindFieldSpec,
    pressure: Option<Arc<SurfacePressureLoad>>,
    rng: FlightRng,
    integration: IntegrationParameters,
    terminals: TerminalSet,
    recorders: RecorderSet,
    state: RigidState,
    step_index: u64,
    contact: Option<Contact>,
}

impl Simulation {
    /// A builder with the defaults: roof-sheathing plate, still air, no gusts, analytic
    /// coefficients, h = 0.05 s, ground at y = 0, t_max = 60 s, no planes, seed 0.
    pub fn builder() -> SimulationBuilder {
        SimulationBuilder::default()
    }
}

impl<G: GustModel, C: CoefficientModel> Simulation<G, C> {
    /// Current time t = n h, s.
    pub fn time(&self) -> f64 {
        self.step_index as f64 * self.integration.time_step
    }
    /// Number of completed steps.
    pub fn steps(&self) -> u64 {
        self.step_index
    }
    /// Current state at the end of the last completed step (orientation as integrated;
    /// use [`RigidState::canonicalized`] for the w ≥ 0 form).
    pub fn state(&self) -> &RigidState {
        &self.state
    }
    /// The integration parameters (h and t_max).
    pub fn integration(&self) -> &IntegrationParameters {
        &self.integration
    }
    /// The time step h, s.
    pub fn time_step(&self) -> f64 {
        self.integration.time_step
    }
    /// The flight model (plate, environment, switches, coefficients).
    pub fn model(&self) -> &FlightModel<C> {
        &self.model
    }
    /// The mean wind's scale (V_H and r).
    pub fn mean_wind(&self) -> &MeanWind {
        &self.wind
    }
    /// The mean wind field's shape.
    pub fn wind_field(&self) -> &WindFieldSpec {
        &self.field
    }
    /// The surface-pressure load, if any.
    pub fn surface_pressure(&self) -> Option<&SurfacePressureLoad> {
        self.pressure.as_deref()
    }
    /// The wind W = r V_H u(x, t), m/s, of the mean field (no gust) at a global position.
    pub fn mean_wind_at(&self, position: DVec3, time: f64) -> DVec3 {
        self.wind.at(self.field.velocity(position, time), DVec3::ZERO)
    }
    /// The recording planes x = X_k, m.
    pub fn planes(&self) -> &[f64] {
        &self.recorders.planes.x
    }
    /// First crossing of each recording plane so far (`None`: not crossed yet).
    pub fn crossings(&self) -> &[Option<PlaneCrossing>] {
        &self.recorders.planes.first
    }
    /// The building targets.
    pub fn buildings(&self) -> &[Building] {
        &self.terminals.buildings
    }
    /// The roof contact model, if any ([`RoofContact`]).
    pub fn roof_contact(&self) -> Option<&RoofContact> {
        self.terminals.roof_contact.as_ref()
    }
    /// How many times this flight has touched a roof and gone on (bounced or slid) under the
    /// roof contact model; 0 without one.
    pub fn roof_touches(&self) -> u32 {
        self.terminals.roof_touches
    }
    /// How many times this flight has touched a custom terminal target that continued it
    /// ([`Terminal::respond`](crate::targets::Terminal::respond)); 0 without one.
    pub fn target_touches(&self) -> u32 {
        self.terminals.target_touches
    }
    /// The facades.
    pub fn facades(&self) -> &[Facade] {
        &self.recorders.facades.facades
    }
    /// Facade passes so far, in time order.
    pub fn facade_passes(&self) -> &[FacadePass] {
        &self.recorders.facades.passes
    }
    /// The first touch of the ground by a corner of the panel, when the scenario's
    /// `targets.ground_contact` is [`ContactGeometry::Plate`](crate::targets::ContactGeometry)
    /// and a corner has touched (the flight still ends where the centroid lands).
    pub fn ground_touch(&self) -> Option<GroundTouch> {
        self.recorders.ground_touch.touch
    }
    /// Passes through the custom [`Recorder`](crate::targets::Recorder) targets so far, in
    /// the order recorded: by step, then by target, then by time.
    pub fn target_passes(&self) -> &[TargetPass] {
        &self.recorders.custom.passes
    }
    /// The contact, once the flight has ended.
    pub fn contact(&self) -> Option<&Contact> {
        self.contact.as_ref()
    }
    /// True once the flight has hit a surface.
    pub fn is_finished(&self) -> bool {
        self.contact.is_some()
    }

    /// Starts a new flight from `initial` in `wind`, drawing from `rng` (the gust model is
    /// reset with it). Configuration (plate, h, planes, ...) is kept.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a bad wind or start
    /// state (including a start spinning faster than [`MAX_TURN_PER_STEP`] per step);
    /// [`Error::StartBelowGround`]; a start inside a building; a recording plane at or behind
    /// the start (`record_planes`); [`Error::TimeStepTooLarge`]
    /// for this wind.
    pub fn restart(&mut self, initial: RigidState, wind: MeanWind, rng: FlightRng) -> Result<()> {
        self.restart_with(initial, wind, Some(rng))
    }

    /// Checks a start state without starting a flight: finite, a non-zero quaternion, above
    /// the ground and outside every building and custom terminal, with every recording plane
    /// ahead of it (what [`restart`](Self::restart) checks of the state).
    ///
    /// # Errors
    /// As [`restart`](Self::restart), for the state.
    pub fn check_start(&self, initial: &RigidState) -> Result<()> {
        initial.check("initial_state")?;
        self.terminals.check_start(initial.position)?;
        if let Some(&x) = self.recorders.planes.x.iter().find(|&&x| x <= initial.position.x) {
            return Err(Error::InvalidParameter {
                name: "record_planes",
                value: x,
                reason: "a recording plane at or behind the start (x <= the start's x): planes record where the panel passes downwind (+x) and must lie ahead of it",
            });
        }
        Ok(())
    }

    fn restart_with(&mut self, initial: RigidState, wind: MeanWind, rng: Option<FlightRng>) -> Result<()> {
        wind.validate()?;
        self.check_start(&initial)?;
        let (q, norm) = (initial.orientation, initial.orientation.length());
        let spin = initial.angular_velocity.length();
        if spin * self.integration.time_step > MAX_TURN_PER_STEP {
            return Err(Error::InvalidParameter {
                name: "initial_state.angular_velocity",
                value: spin,
                reason: "|omega| h must be <= 1 rad (a start turning more than a radian per RK4 step; degrees per second passed as radians? else a smaller time step)",
            });
        }
        let (limit, speed) = max_time_step(self.model.plate(), self.model.environment(), wind.mean_speed());
        if self.integration.time_step > limit {
            return Err(Error::TimeStepTooLarge {
                time_step: self.integration.time_step,
                limit,
                speed,
            });
        }
        if let Some(r) = rng {
            self.rng = r;
        }
        self.wind = wind;
        self.state = RigidState {
            orientation: q / norm,
            ..initial
        };
        self.step_index = 0;
        self.contact = None;
        self.terminals.reset();
        self.recorders.reset();
        self.gust.start_flight(wind.mean_speed(), &mut self.rng);
        Ok(())
    }

    /// Advances one step (or to the impact inside it). Errors: [`Error::FlightOver`] after
    /// the impact, [`Error::TimeLimit`] when the step would start at or after t_max,
    /// [`Error::NonFinite`] when the state turns NaN/inf (the state is left at the start of
    /// the failed step).
    ///
    /// # Errors
    /// [`Error::FlightOver`] after the impact,
    /// [`Error::TimeLimit`] when the step would start at or after
    /// t_max, [`Error::NonFinite`] when the state turns NaN or
    /// infinite.
    pub fn step(&mut self) -> Result<StepEvent> {
        let counts = |s: &Self| {
            (
                s.crossings().iter().filter(|c| c.is_some()).count(),
                s.facade_passes().len(),
                s.target_passes().len(),
                s.ground_touch().is_some(),
            )
        };
        let before = counts(self);
        if self.advance()? {
            return Ok(StepEvent::Impact(Box::new(self.impact_report())));
        }
        let after = counts(self);
        let records = StepRecords {
            planes: after.0 - before.0,
            facade_passes: after.1 - before.1,
            target_passes: after.2 - before.2,
            ground_touch: after.3 && !before.3,
        };
        Ok(if records.any() {
            StepEvent::Recorded(records)
        } else {
            StepEvent::Advanced
        })
    }

    /// Runs until the impact and returns its report.
    ///
    /// # Errors
    /// Those of [`step`](Self::step).
    pub fn run_to_impact(&mut self) -> Result<Impact> {
        self.run_to_contact()?;
        Ok(self.impact_report())
    }

    /// Runs until the impact, calling `observer(t, state)` at the start, after every full
    /// step, and once with the impact state (built from the contact). Use it to record a
    /// trajectory; the plain [`run_to_impact`](Self::run_to_impact) pays nothing for it.
    ///
    /// # Errors
    /// Those of [`step`](Self::step).
    pub fn run_observed(&mut self, mut observer: impl FnMut(f64, &RigidState)) -> Result<Impact> {
        if self.contact.is_none() {
            observer(self.time(), &self.state);
        }
        while !self.advance()? {
            observer(self.time(), &self.state);
        }
        let c = self.contact.expect("advance returned true");
        observer(
            c.time,
            &RigidState {
                position: c.position,
                velocity: c.velocity,
                orientation: c.orientation,
                angular_velocity: c.angular_velocity,
            },
        );
        Ok(self.impact_report())
    }

    /// Runs until the impact without building a report (no allocation); the result is in
    /// [`contact`](Self::contact) and [`crossings`](Self::crossings).
    ///
    /// # Errors
    /// Those of [`step`](Self::step).
    pub fn run_to_contact(&mut self) -> Result<Contact> {
        Ok(self.run_halting()?)
    }

    /// [`run_to_contact`](Self::run_to_contact) with the engine's small stop reason.
    pub(crate) fn run_halting(&mut self) -> std::result::Result<Contact, Halt> {
        // one loop per kind of field, each its own function (see `advance`)
        with_mean_kind!(self.pressure.is_some(), self.field, M => self.run_with::<M>())
    }

    #[inline]
    fn run_with<M: MeanWindOf>(&mut self) -> std::result::Result<Contact, Halt> {
        while !self.advance_in::<M>()? {}
        Ok(self.contact.expect("advance returned true"))
    }

    fn impact_report(&self) -> Impact {
        let contact = self.contact.expect("impact_report after contact");
        let mut impact = Impact::new(
            self.model.plate(),
            contact,
            self.crossings().iter().flatten().copied().collect(),
            self.recorders.facades.passes.clone(),
        );
        impact.target_passes = self.recorders.custom.passes.clone();
        impact
    }

    /// One step; returns true when the flight ended inside it.
    #[inline]
    fn advance(&mut self) -> std::result::Result<bool, Halt> {
        // the uniform field is a monomorphised path of its own: it never needs the stage
        // position, and the paper's flights keep their speed
        with_mean_kind!(self.pressure.is_some(), self.field, M => self.advance_in::<M>())
    }

    /// [`advance`](Self::advance) with the normalised mean wind of `M`.
    #[inline(always)]
    fn advance_in<M: MeanWindOf>(&mut self) -> std::result::Result<bool, Halt> {
        if M::LOADED {
            return self.advance_loaded::<M>();
        }
        let t = self.step_start()?;
        let n = self.step_index;
        let (gust, rng, wind, field) = (&mut self.gust, &mut self.rng, self.wind, &self.field);
        let next = rk4_step(
            &self.model,
            &self.state,
            t,
            self.integration.time_step,
            |stage, time, elapsed, position| {
                let clock = StageClock {
                    step: n,
                    stage,
                    time,
                    elapsed,
                };
                stage_wind::<M, G>(gust, rng, wind, field, clock, position)
            },
        );
        self.step_end(t, next)
    }

    /// [`advance_in`](Self::advance_in) with the surface-pressure load at every stage: the
    /// loaded lane step in one lane.
    #[inline(never)]
    fn advance_loaded<M: MeanWindOf>(&mut self) -> std::result::Result<bool, Halt> {
        let t = self.step_start()?;
        let (h, clock) = (self.integration.time_step, (self.step_index, self.wind));
        let [next] = Self::loaded_lanes::<f64, 1, M>(&mut [&mut *self], [t], h, [clock]);
        self.step_end(t, next)
    }

    /// The checks before a step; returns the step's start time.
    #[inline]
    fn step_start(&self) -> std::result::Result<f64, Halt> {
        if let Some(c) = &self.contact {
            return Err(Halt::FlightOver { time: c.time });
        }
        let t = self.step_index as f64 * self.integration.time_step;
        if t >= self.integration.time_limit {
            return Err(Halt::TimeLimit {
                t_max: self.integration.time_limit,
            });
        }
        Ok(t)
    }
}
