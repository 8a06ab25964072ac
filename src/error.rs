//! Typed errors. Every variant names the offending parameter and value.

use thiserror::Error;

/// Convenience alias used throughout the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong when configuring or running a flight.
///
/// The enum is `#[non_exhaustive]`: new failure modes may be added in minor releases.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum Error {
    /// A numeric parameter is out of its domain (non-finite, non-positive, ...).
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Name of the parameter, as spelled in the API (e.g. `"time_step"`).
        name: &'static str,
        /// The rejected value (integers and flags are converted to `f64`).
        value: f64,
        /// What the parameter must satisfy.
        reason: &'static str,
    },
    /// A setting that is not a number is wrong: a run key, a form, a choice of model. The
    /// value is its text (numbers too large for an `f64`, such as 64-bit seeds, are reported
    /// here exactly).
    #[error("invalid setting `{name}` = {value}: {reason}")]
    InvalidSetting {
        /// Name of the setting, as spelled in the API or the serde form.
        name: &'static str,
        /// The rejected value, as text.
        value: String,
        /// What the setting must be.
        reason: &'static str,
    },
    /// The time step is too large for the plate in this wind: RK4 goes unstable (see
    /// [`crate::simulation::max_time_step`]).
    #[error("time step h = {time_step} s exceeds the stable limit {limit} s for this plate at {speed} m/s (the aerodynamic time scale m/(ρ_a A U); see docs/MODEL.md §2)")]
    TimeStepTooLarge {
        /// The step, s.
        time_step: f64,
        /// The largest step allowed, s.
        limit: f64,
        /// The speed U the limit was computed for, m/s.
        speed: f64,
    },
    /// A required builder input was not given.
    #[error("missing required parameter `{name}`")]
    Missing {
        /// Name of the missing parameter.
        name: &'static str,
    },
    /// The flight starts at or below the ground plane.
    #[error("start height y = {y} m is not above the ground y_g = {ground} m")]
    StartBelowGround {
        /// Start height of the centroid, m.
        y: f64,
        /// Ground height, m.
        ground: f64,
    },
    /// No impact happened before the simulated-time limit.
    #[error("no impact before the time limit t_max = {t_max} s")]
    TimeLimit {
        /// The time limit, s.
        t_max: f64,
    },
    /// The state became NaN or infinite.
    #[error("state became non-finite during the step starting at t = {time} s")]
    NonFinite {
        /// Start time of the step that produced the non-finite state, s.
        time: f64,
    },
    /// `step()` was called after the flight ended.
    #[error("the flight has already ended at t = {time} s")]
    FlightOver {
        /// Time of the impact, s.
        time: f64,
    },
    /// The run was stopped through its interrupt flag
    /// ([`MonteCarloBuilder::interrupt`](crate::montecarlo::MonteCarloBuilder::interrupt)).
    #[error("the run was interrupted")]
    Interrupted,
    /// A coefficient table could not be built or loaded.
    #[error("coefficient table: {0}")]
    Table(DataError),
    /// A gridded wind field could not be built or loaded.
    #[error("gridded wind field: {0}")]
    Grid(DataError),
    /// A roof pressure map could not be built or loaded.
    #[error("roof pressure map: {0}")]
    RoofPressure(DataError),
}

/// A node of gridded data, named in the data's own coordinates (for [`DataError`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Node {
    /// A node of a coefficient table: angle of attack ε and tilt γ, degrees.
    Angles {
        /// Angle of attack, degrees.
        epsilon_deg: f64,
        /// Tilt angle, degrees.
        gamma_deg: f64,
    },
    /// A node of a gridded wind field: a point in the scenario's frame, m.
    Point {
        /// x, m.
        x: f64,
        /// y (up), m.
        y: f64,
        /// z, m.
        z: f64,
    },
    /// A node of a roof pressure map: roof coordinates along the wind (u) and across it (w),
    /// m.
    Roof {
        /// Along-wind roof coordinate, m.
        u: f64,
        /// Cross-wind roof coordinate, m.
        w: f64,
    },
}

impl std::fmt::Display for Node {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Node::Angles { epsilon_deg, gamma_deg } => {
                write!(f, "epsilon = {epsilon_deg} deg, gamma = {gamma_deg} deg")
            }
            Node::Point { x, y, z } => write!(f, "({x}, {y}, {z}) m"),
            Node::Roof { u, w } => write!(f, "(u, w) = ({u}, {w}) m"),
        }
    }
}

/// Problems with gridded data or its files: a coefficient table
/// ([`CoefficientTable`](crate::aero::CoefficientTable), inside [`Error::Table`]), a gridded
/// wind field ([`GriddedField`](crate::wind::GriddedField), inside [`Error::Grid`]) or a roof
/// pressure map ([`RoofPressureMap`](crate::wind::RoofPressureMap), inside
/// [`Error::RoofPressure`]). One family for the three: the same fault has the same variant,
/// and [`Node`] names a node in the data's own coordinates.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum DataError {
    /// The CSV has no header or not the expected one.
    #[error("line {line}: expected header `{expected}`, found `{found}`")]
    Header {
        /// 1-based line number.
        line: usize,
        /// The header expected (optional columns in brackets).
        expected: &'static str,
        /// The text found instead (empty for an empty file).
        found: String,
    },
    /// A row or a binary record is malformed (wrong column count, not a number, truncated),
    /// or in-memory columns do not fit together.
    #[error("line {line}: {message}")]
    Malformed {
        /// 1-based line number (0 when not from a text file).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A value is NaN or infinite.
    #[error("non-finite `{column}` = {value} at node {node}")]
    NonFinite {
        /// Column name.
        column: &'static str,
        /// The value.
        value: f64,
        /// The node.
        node: Node,
    },
    /// A value outside what the quantity can be (a flat plate's C_N or centre of pressure).
    #[error("`{column}` = {value} at node {node} (line {line}) is outside {allowed}")]
    OutOfRange {
        /// Column name.
        column: &'static str,
        /// The value.
        value: f64,
        /// The node.
        node: Node,
        /// 1-based line number (0 when not from a file).
        line: usize,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// The same node appears twice.
    #[error("duplicate node {node} (line {line})")]
    Duplicate {
        /// The node.
        node: Node,
        /// 1-based line of the second occurrence (0 when not from a file).
        line: usize,
    },
    /// A node of the rectilinear grid is missing (a ragged or holed grid).
    #[error("missing node {node}: the grid is not a full rectilinear product of its axes")]
    Hole {
        /// The node.
        node: Node,
    },
    /// An axis is not strictly increasing or not finite.
    #[error("axis `{axis}` is not strictly increasing and finite at index {index} (value {value})")]
    NonMonotone {
        /// The axis, as its column is named.
        axis: &'static str,
        /// Index of the offending node.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// An axis does not cover the range the data must cover ([0, 90] degrees for a
    /// coefficient table).
    #[error("axis `{axis}` covers [{min}, {max}], which does not contain [{need_min}, {need_max}]")]
    Coverage {
        /// The axis, as its column is named.
        axis: &'static str,
        /// Smallest node.
        min: f64,
        /// Largest node.
        max: f64,
        /// Smallest value the axis must reach.
        need_min: f64,
        /// Largest value the axis must reach.
        need_max: f64,
    },
    /// Too few nodes on an axis (including empty data): a table's bilinear lookup needs two, a
    /// field's cubic interpolation four.
    #[error("axis `{axis}` has {count} node(s); at least {needed} are needed")]
    TooFewNodes {
        /// The axis, as its column is named.
        axis: &'static str,
        /// Number of distinct nodes.
        count: usize,
        /// Number needed.
        needed: usize,
    },
    /// The number of values does not match the axes (a ragged binary file or array).
    #[error("`{what}` has {found} values; the axes need {expected}")]
    Size {
        /// Which array.
        what: &'static str,
        /// Values found.
        found: usize,
        /// Values needed.
        expected: usize,
    },
    /// A binary file does not start with the format's magic bytes or has an unknown version,
    /// or a serialised reference is ambiguous.
    #[error("not a windborne data file: {message}")]
    Format {
        /// What is wrong.
        message: String,
    },
    /// Reading or writing the file failed.
    #[error("cannot access `{path}`: {message}")]
    Io {
        /// The path.
        path: String,
        /// The operating-system message.
        message: String,
    },
    /// A built-in field or map that this build does not have.
    #[error("no built-in `{name}`: {reason}")]
    NotBuiltIn {
        /// The name asked for.
        name: String,
        /// Why (an unknown name, with the known ones; or the crate built without `cfd-data`).
        reason: String,
    },
}

/// The error family of coefficient tables until this release: now [`DataError`] inside
/// [`Error::Table`].
#[deprecated(note = "one family for gridded data: use `DataError` (inside `Error::Table`)")]
pub type TableError = DataError;

/// The error family of gridded wind fields until this release: now [`DataError`] inside
/// [`Error::Grid`] (and [`Error::RoofPressure`] for roof pressure maps).
#[deprecated(note = "one family for gridded data: use `DataError` (inside `Error::Grid`)")]
pub type GridError = DataError;

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            reason: "must be finite and > 0",
        })
    }
}

/// Checks that `value` is finite and non-negative.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            reason: "must be finite and >= 0",
        })
    }
}

/// Checks that an angle `value` (radians) is finite and within [−2π, 2π]: a larger magnitude
/// is most likely degrees passed by mistake, and is refused rather than flown.
pub(crate) fn radians(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value.abs() <= std::f64::consts::TAU {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            reason: "an angle in radians must be finite and within [-2 pi, 2 pi] (degrees passed by mistake?)",
        })
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            reason: "must be finite",
        })
    }
}

/// Checks that every component of a vector is finite; reports the first bad one.
pub(crate) fn finite_vec(name: &'static str, v: glam::DVec3) -> Result<glam::DVec3> {
    for c in v.to_array() {
        finite(name, c)?;
    }
    Ok(v)
}
