//! Air and gravity (docs/MODEL.md §1).

use crate::error::{non_negative, Result};

/// Physical surroundings of a flight.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Environment {
    /// Air density ρ_a, kg/m³ (default 1.225). Zero switches all aerodynamics off.
    pub air_density: f64,
    /// Gravitational acceleration g, m/s², acting along −y (default 9.81).
    pub gravity: f64,
}

impl Default for Environment {
    fn default() -> Self {
        Self {
            air_density: 1.225,
            gravity: 9.81,
        }
    }
}

impl Environment {
    /// Vacuum with gravity: ρ_a = 0, g = 9.81 (free-fall tests).
    pub fn vacuum() -> Self {
        Self {
            air_density: 0.0,
            gravity: 9.81,
        }
    }

    /// Checks ρ_a ≥ 0 and g ≥ 0, both finite. g = 0 is allowed for analytic limits
    /// (torque-free rotation, drag-only flight); a negative g (gravity pointing up, usually a
    /// sign slip) is an error.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::error::Error::InvalidParameter) naming
    /// `environment.air_density` or `environment.gravity`.
    pub fn validate(&self) -> Result<()> {
        non_negative("environment.air_density", self.air_density)?;
        non_negative("environment.gravity", self.gravity)?;
        Ok(())
    }
}
