//! The switches of the aerodynamic model (docs/MODEL.md §4).

use crate::error::Result;
use glam::DVec3;

/// Switches for the parts of the aerodynamic model, all on by default.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct AeroOptions {
    /// Rotational correction ΔC_N of Eq. 10 (the Magnus-like force).
    pub rotational_normal_force: bool,
    /// Moment of the normal force about the centroid through the centre of pressure.
    pub centre_of_pressure_moment: bool,
    /// Damping moment of Eq. 13.
    pub damping_moment: bool,
    /// Damping coefficients C_DM about the body axes (X, Y, Z); default (−0.01, −0.185, −0.2).
    #[cfg_attr(feature = "schema", schemars(with = "[f64; 3]"))]
    pub damping_coefficients: DVec3,
}

impl Default for AeroOptions {
    fn default() -> Self {
        Self {
            rotational_normal_force: true,
            centre_of_pressure_moment: true,
            damping_moment: true,
            damping_coefficients: DVec3::new(-0.01, -0.185, -0.2),
        }
    }
}

impl AeroOptions {
    /// Checks the damping coefficients are finite and ≤ 0: a damping moment opposes the
    /// rotation (Eq. 13); a positive coefficient would feed energy into it.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::error::Error::InvalidParameter) naming
    /// `aero_options.damping_coefficients` and the bad component.
    pub fn validate(&self) -> Result<()> {
        for c in self.damping_coefficients.to_array() {
            if !(c.is_finite() && c <= 0.0) {
                return Err(crate::error::Error::InvalidParameter {
                    name: "aero_options.damping_coefficients",
                    value: c,
                    reason: "each must be finite and <= 0 (damping opposes the rotation)",
                });
            }
        }
        Ok(())
    }
}
