//! Mean wind during the flight (PHYSICS.md §6).

use crate::error::{non_negative, Result};
use glam::DVec3;

/// The mean wind: U_x = r · V_H along +x, uniform in space and time.
///
/// `reference_speed` is V_H, the flight's initial (3-s gust, roof-height) wind speed that also
/// normalises impact speeds (V̄ = |v|/V_H); `flight_wind_ratio` is r (default 1.0, the paper's
/// assumption; r < 1 models shelter by the source building).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MeanWind {
    /// V_H, m/s (≥ 0).
    pub reference_speed: f64,
    /// r, dimensionless (≥ 0).
    pub flight_wind_ratio: f64,
}

impl MeanWind {
    /// Mean wind of speed V_H with r = 1.
    pub fn new(reference_speed: f64) -> Self {
        Self {
            reference_speed,
            flight_wind_ratio: 1.0,
        }
    }

    /// U_x = r V_H, m/s.
    #[inline]
    pub fn u_x(&self) -> f64 {
        self.flight_wind_ratio * self.reference_speed
    }

    /// Wind vector for dimensionless gust factors δ = (δ_u, δ_v, δ_w):
    /// W = U_x (1 + δ_u, δ_v, δ_w), m/s (Eq. 16 with a longitudinal part for OU gusts).
    #[inline]
    pub fn with_gust(&self, gust: DVec3) -> DVec3 {
        self.u_x() * (DVec3::X + gust)
    }

    /// Checks V_H and r are finite and ≥ 0 (NaN wind is rejected).
    pub fn validate(&self) -> Result<()> {
        non_negative("wind.reference_speed", self.reference_speed)?;
        non_negative("wind.flight_wind_ratio", self.flight_wind_ratio)?;
        Ok(())
    }
}
