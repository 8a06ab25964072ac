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
    Table(#[from] TableError),
    /// A gridded wind field could not be built or loaded.
    #[error("gridded wind field: {0}")]
    Grid(#[from] GridError),
}

/// Problems with a gridded wind field ([`GriddedField`](crate::wind::GriddedField)) or its
/// files.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum GridError {
    /// The CSV header is not `x,y,z,u,v,w` optionally followed by `k` and `epsilon`.
    #[error("line {line}: expected header `x,y,z,u,v,w[,k[,epsilon]]`, found `{found}`")]
    Header {
        /// 1-based line number.
        line: usize,
        /// The text found instead.
        found: String,
    },
    /// A row or a binary record is malformed (wrong column count, not a number, truncated).
    #[error("line {line}: {message}")]
    Malformed {
        /// 1-based line number (0 for a binary file).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A value is NaN or infinite.
    #[error("non-finite `{column}` = {value} at node ({x}, {y}, {z}) m")]
    NonFinite {
        /// Column name.
        column: &'static str,
        /// The value.
        value: f64,
        /// Node x, m.
        x: f64,
        /// Node y, m.
        y: f64,
        /// Node z, m.
        z: f64,
    },
    /// The same node appears twice.
    #[error("duplicate node ({x}, {y}, {z}) m (line {line})")]
    Duplicate {
        /// Node x, m.
        x: f64,
        /// Node y, m.
        y: f64,
        /// Node z, m.
        z: f64,
        /// 1-based line of the second occurrence.
        line: usize,
    },
    /// A node of the rectilinear grid is missing (a ragged or holed grid).
    #[error("missing node ({x}, {y}, {z}) m: the grid is not a full rectilinear product of its axes")]
    Hole {
        /// Node x, m.
        x: f64,
        /// Node y, m.
        y: f64,
        /// Node z, m.
        z: f64,
    },
    /// An axis is not strictly increasing or not finite.
    #[error("axis `{axis}` is not strictly increasing and finite at index {index} (value {value})")]
    NonMonotone {
        /// `"x"`, `"y"` or `"z"`.
        axis: &'static str,
        /// Index of the offending node.
        index: usize,
        /// Its value, m.
        value: f64,
    },
    /// Fewer than four nodes on an axis (the cubic interpolation needs four).
    #[error("axis `{axis}` has {count} node(s); at least 4 are needed")]
    TooFewNodes {
        /// `"x"`, `"y"` or `"z"`.
        axis: &'static str,
        /// Number of distinct nodes.
        count: usize,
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
    /// A binary file does not start with the format's magic bytes or has an unknown version.
    #[error("not a windborne grid file: {message}")]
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

/// Problems with a gridded coefficient table or its CSV file.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum TableError {
    /// The CSV has no header or the header is not `epsilon_deg,gamma_deg,c_n,h`.
    #[error("line {line}: expected header `epsilon_deg,gamma_deg,c_n,h`, found `{found}`")]
    Header {
        /// 1-based line number.
        line: usize,
        /// The text found instead.
        found: String,
    },
    /// A data row does not have four comma-separated numbers.
    #[error("line {line}: {message}")]
    Malformed {
        /// 1-based line number.
        line: usize,
        /// What is wrong with the row.
        message: String,
    },
    /// A value is NaN or infinite.
    #[error("non-finite `{column}` = {value} at epsilon = {epsilon_deg} deg, gamma = {gamma_deg} deg")]
    NonFinite {
        /// Column name.
        column: &'static str,
        /// The value.
        value: f64,
        /// Node angle of attack, degrees.
        epsilon_deg: f64,
        /// Node tilt angle, degrees.
        gamma_deg: f64,
    },
    /// A value outside what a flat plate's coefficients can be.
    #[error("`{column}` = {value} at epsilon = {epsilon_deg} deg, gamma = {gamma_deg} deg (line {line}) is outside {allowed}")]
    OutOfRange {
        /// Column name (`c_n` or `h`).
        column: &'static str,
        /// The value.
        value: f64,
        /// Node angle of attack, degrees.
        epsilon_deg: f64,
        /// Node tilt angle, degrees.
        gamma_deg: f64,
        /// 1-based line number (0 when not from a file).
        line: usize,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// The same grid node appears twice.
    #[error("duplicate node epsilon = {epsilon_deg} deg, gamma = {gamma_deg} deg (line {line})")]
    Duplicate {
        /// Node angle of attack, degrees.
        epsilon_deg: f64,
        /// Node tilt angle, degrees.
        gamma_deg: f64,
        /// 1-based line number of the second occurrence (0 when not from a file).
        line: usize,
    },
    /// A node of the rectangular grid is missing.
    #[error("missing node epsilon = {epsilon_deg} deg, gamma = {gamma_deg} deg: the grid has a hole")]
    Hole {
        /// Node angle of attack, degrees.
        epsilon_deg: f64,
        /// Node tilt angle, degrees.
        gamma_deg: f64,
    },
    /// The grid does not cover [0, 90] degrees on an axis.
    #[error("axis `{axis}` covers [{min}, {max}] deg, which does not contain [0, 90] deg")]
    Coverage {
        /// `"epsilon_deg"` or `"gamma_deg"`.
        axis: &'static str,
        /// Smallest node, degrees.
        min: f64,
        /// Largest node, degrees.
        max: f64,
    },
    /// Fewer than two nodes on an axis (including an empty table).
    #[error("axis `{axis}` has {count} node(s); at least 2 are needed")]
    TooFewNodes {
        /// `"epsilon_deg"` or `"gamma_deg"`.
        axis: &'static str,
        /// Number of distinct nodes.
        count: usize,
    },
    /// Reading the file failed.
    #[error("cannot read `{path}`: {message}")]
    Io {
        /// The path.
        path: String,
        /// The operating-system message.
        message: String,
    },
}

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
