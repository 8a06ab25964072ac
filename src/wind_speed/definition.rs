//! What a wind speed is ([`SpeedDefinition`]) and the gust-factor models that convert it.

use crate::error::{finite, positive, Error, Result};

/// What the wind speed V_H of a scenario is, and so the mean wind U_ref = r V_H a flight flies
/// in ([`flight_wind_ratio`](Self::flight_wind_ratio)).
///
/// V_H itself is what the scenario's speed distribution draws and what impact speeds are
/// normalised by (V̄ = |v|/V_H) whatever its definition; the definition only decides the mean
/// wind.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[non_exhaustive]
pub enum SpeedDefinition {
    /// V_H is the mean wind speed at the height where the mean field is normalised: r = 1
    /// (the paper's assumption, "the initial wind speed … is the mean wind speed during the
    /// flight"; the default).
    Mean,
    /// V_H is a peak gust ([`GustSpeed`]): r = 1/G from its gust-factor model.
    Gust(GustSpeed),
    /// A stated ratio r = U_ref / V_H (≥ 0), for callers who hold their own conversion and for
    /// calibration studies that vary r. It says nothing about what V_H is: a report that uses
    /// it should say where r comes from. This is what the former `flight_wind_ratio` field of
    /// a scenario was.
    Ratio(f64),
}

impl Default for SpeedDefinition {
    /// [`SpeedDefinition::Mean`] (the paper's assumption).
    fn default() -> Self {
        SpeedDefinition::Mean
    }
}

impl SpeedDefinition {
    /// The 3-s gust at `height` (m) over open country of roughness `roughness` (m), converted
    /// to the hourly mean by Cook (1985) ([`GustFactorModel::Cook`]).
    ///
    /// # Errors
    /// Those of [`GustSpeed::gust_factor`].
    pub fn three_second_gust(height: f64, roughness: f64) -> Result<Self> {
        let g = GustSpeed {
            duration: 3.0,
            height,
            roughness,
            mean_period: 3600.0,
            model: GustFactorModel::Cook,
        };
        g.gust_factor()?;
        Ok(SpeedDefinition::Gust(g))
    }

    /// r = U_ref / V_H: 1 for a mean speed, 1/G for a gust, the stated ratio otherwise.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `wind.flight_wind_ratio` (a ratio that is not finite
    /// and ≥ 0) or the gust's bad parameter ([`GustSpeed::gust_factor`]).
    pub fn flight_wind_ratio(&self) -> Result<f64> {
        match *self {
            SpeedDefinition::Mean => Ok(1.0),
            SpeedDefinition::Gust(g) => Ok(1.0 / g.gust_factor()?),
            SpeedDefinition::Ratio(r) => crate::error::non_negative("wind.flight_wind_ratio", r),
        }
    }

    /// Checks the definition ([`flight_wind_ratio`](Self::flight_wind_ratio) succeeds).
    ///
    /// # Errors
    /// Those of [`flight_wind_ratio`](Self::flight_wind_ratio).
    pub fn validate(&self) -> Result<()> {
        self.flight_wind_ratio().map(|_| ())
    }
}

/// A peak gust speed: the largest `duration`-second average within a `mean_period`-second
/// record, at `height` above ground over terrain of roughness length `roughness`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct GustSpeed {
    /// Averaging time t of the gust, s (> 0; 3 for the ASCE 7 basic wind speed).
    pub duration: f64,
    /// Height z above ground, m (> `roughness`).
    pub height: f64,
    /// Terrain roughness length z₀, m (> 0; open country about 0.03).
    pub roughness: f64,
    /// Averaging time T of the mean it is converted to, s (> `duration`; 3600: hourly).
    pub mean_period: f64,
    /// The gust-factor model.
    pub model: GustFactorModel,
}

/// A published gust-factor model.
///
/// What a wind speed V_H *is*: its averaging time, height and terrain, and the mean wind it
/// implies (docs/MODEL.md §6).
///
/// A measured or tabulated wind speed is always some average: a 3-s gust, a 10-min or hourly
/// mean, at some height over some terrain. The flight flies in the *mean* wind of a field
/// (U_ref, to which the field is normalised) and adds turbulence on top, so a gust speed must
/// be converted to a mean speed before it is flown, or the gust is counted twice. A
/// [`SpeedDefinition`] states what V_H is; [`SpeedDefinition::flight_wind_ratio`] derives
/// r = U_ref / V_H from it.
///
/// ## Gust factors
/// The gust factor G = V_t / V_T of a t-second gust to the T-second mean at height z over
/// terrain of roughness length z₀ comes from one of two published models ([`GustFactorModel`]):
///
/// * **Cook (1985)**: G = 1 + 0.42 I_u ln(T/t), with the longitudinal turbulence intensity of
///   the neutral log-law surface layer I_u = 1/ln(z/z₀) (σ_u = u*/κ = 2.44 u*, within 2 % of
///   the 2.39 u* Panofsky & Dutton (1984) give for neutral flow over flat terrain). Height and
///   terrain enter through I_u. Source: N. J. Cook, *The designer's guide to wind loading of
///   building structures*, Part 1 (BRE, 1985), as quoted in the ScientiMate library's
///   `windgustfactor` (read in its documentation; the book itself is not in the searchable
///   corpus).
/// * **Durst (1960)**: the curve of V_t / V_3600 at 10 m over open terrain (the ASCE 7
///   commentary's Fig. C26.5-1), in the fit D(t) = 0.977 + 0.64/(1 + (t/38.14)^0.685) that
///   ScientiMate attributes to ASCE 7-05, taken as D(t)/D(T); corrected to height z with the
///   ASCE 7-16 Table 26.11-1 power laws of exposure C, the 3-s gust's α̂ = 1/9.5 and the
///   hourly mean's ᾱ = 1/6.5: G(z) = G(10 m) (z/10 m)^(α̂ − ᾱ). Open terrain only (exposure C,
///   0.01 m ≤ z₀ < 0.15 m): another z₀ is refused, not silently treated as open country. The
///   height correction is the 3-s gust's; for other durations it is an approximation.
///
/// For the Kordi et al. (2010) tunnel (3-s gust at the mean roof height 6.76 m, open country
/// with z₀ = 0.03 m, hourly mean) they give G = 1.550 (Cook) and 1.544 (Durst): r ≈ 0.645.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[non_exhaustive]
pub enum GustFactorModel {
    /// Cook (1985): G = 1 + 0.42 I_u ln(T/t), I_u = 1/ln(z/z₀).
    Cook,
    /// Durst (1960), open terrain, with the ASCE 7-16 exposure-C height correction.
    Durst,
}

/// Cook's (1985) coefficient of I_u ln(T/t).
pub const COOK_COEFFICIENT: f64 = 0.42;
/// ASCE 7-16 Table 26.11-1, exposure C: the 3-s gust's power-law exponent α̂ = 1/9.5.
pub const EXPOSURE_C_GUST_EXPONENT: f64 = 1.0 / 9.5;
/// ASCE 7-16 Table 26.11-1, exposure C: the hourly mean's power-law exponent ᾱ = 1/6.5.
pub const EXPOSURE_C_MEAN_EXPONENT: f64 = 1.0 / 6.5;
/// The roughness lengths of ASCE 7's exposure C (open terrain), m: [0.01, 0.15).
pub const EXPOSURE_C_ROUGHNESS: (f64, f64) = (0.01, 0.15);

/// The Durst curve V_t / V_3600 at 10 m over open terrain, as fitted:
/// 0.977 + 0.64/(1 + (t/38.14)^0.685).
fn durst(t: f64) -> f64 {
    0.977 + 0.64 / (1.0 + (t / 38.14).powf(0.685))
}

impl GustSpeed {
    /// The longitudinal turbulence intensity of the neutral log-law surface layer at this
    /// height and roughness, I_u = 1/ln(z/z₀).
    ///
    /// # Errors
    /// Those of [`gust_factor`](Self::gust_factor) for `height` and `roughness`.
    pub fn turbulence_intensity(&self) -> Result<f64> {
        let z0 = positive("gust_speed.roughness", self.roughness)?;
        let z = finite("gust_speed.height", self.height)?;
        if z <= z0 {
            return Err(Error::InvalidParameter {
                name: "gust_speed.height",
                value: z,
                reason: "must be above the roughness length (a log-law intensity needs z > z0)",
            });
        }
        Ok(1.0 / (z / z0).ln())
    }

    /// G = V_t / V_T, the gust factor of this gust (≥ 1).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `gust_speed.duration` (not finite and > 0),
    /// `gust_speed.mean_period` (not above the duration), `gust_speed.roughness` (not finite
    /// and > 0; for Durst outside open terrain), `gust_speed.height` (not above the roughness).
    pub fn gust_factor(&self) -> Result<f64> {
        let t = positive("gust_speed.duration", self.duration)?;
        let period = finite("gust_speed.mean_period", self.mean_period)?;
        if period <= t {
            return Err(Error::InvalidParameter {
                name: "gust_speed.mean_period",
                value: period,
                reason: "must be longer than the gust's duration",
            });
        }
        let intensity = self.turbulence_intensity()?;
        Ok(match self.model {
            GustFactorModel::Cook => 1.0 + COOK_COEFFICIENT * intensity * (period / t).ln(),
            GustFactorModel::Durst => {
                let (lo, hi) = EXPOSURE_C_ROUGHNESS;
                if !(lo..hi).contains(&self.roughness) {
                    return Err(Error::InvalidParameter {
                        name: "gust_speed.roughness",
                        value: self.roughness,
                        reason: "Durst's curve is for open terrain (ASCE 7 exposure C, 0.01 <= z0 < 0.15 m)",
                    });
                }
                let height_correction = (self.height / 10.0).powf(EXPOSURE_C_GUST_EXPONENT - EXPOSURE_C_MEAN_EXPONENT);
                durst(t) / durst(period) * height_correction
            }
        })
    }
}

/// Deserialises a [`SpeedDefinition`], or a bare number as [`SpeedDefinition::Ratio`] (the
/// former `flight_wind_ratio` of a scenario).
#[cfg(feature = "serde")]
pub(crate) fn speed_definition_or_ratio<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<SpeedDefinition, D::Error> {
    #[derive(serde::Deserialize)]
    #[serde(untagged)]
    enum Either {
        Ratio(f64),
        Definition(SpeedDefinition),
    }
    Ok(match serde::Deserialize::deserialize(d)? {
        Either::Ratio(r) => SpeedDefinition::Ratio(r),
        Either::Definition(s) => s,
    })
}

/// [`speed_definition_or_ratio`] for an optional field (the flat scenario form's).
#[cfg(feature = "serde")]
pub(crate) fn speed_definition_or_ratio_opt<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<Option<SpeedDefinition>, D::Error> {
    speed_definition_or_ratio(d).map(Some)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn gust(model: GustFactorModel, height: f64, roughness: f64) -> GustSpeed {
        GustSpeed {
            duration: 3.0,
            height,
            roughness,
            mean_period: 3600.0,
            model,
        }
    }

    #[test]
    fn cook_by_hand() {
        // 10 m over z0 = 0.03 m: I_u = 1/ln(333.33) = 1/5.80914 = 0.172143;
        // G = 1 + 0.42 · 0.172143 · ln(1200) = 1 + 0.42 · 0.172142 · 7.09008 = 1.512611
        let g = gust(GustFactorModel::Cook, 10.0, 0.03).gust_factor().unwrap();
        assert_relative_eq!(g, 1.512611, max_relative = 2e-6);
        // the Kordi roof height 6.7617 m: I_u = 1/ln(225.389) = 1/5.41783 = 0.184576;
        // G = 1 + 0.42 · 0.184576 · 7.09008 = 1.549636
        let g = gust(GustFactorModel::Cook, 6.0 + 9.14 / 12.0, 0.03)
            .gust_factor()
            .unwrap();
        assert_relative_eq!(g, 1.549636, max_relative = 2e-6);
        // no averaging difference, no gust: the limit t → T gives G → 1
        let near = GustSpeed {
            duration: 3599.999,
            ..gust(GustFactorModel::Cook, 10.0, 0.03)
        };
        assert_relative_eq!(near.gust_factor().unwrap(), 1.0, epsilon = 1e-7);
        // rougher terrain, larger intensity, larger factor
        let rough = gust(GustFactorModel::Cook, 10.0, 0.3).gust_factor().unwrap();
        assert!(rough > 1.6, "{rough}");
    }

    #[test]
    fn durst_matches_its_curve_and_the_asce_height_laws() {
        // at 10 m the height correction is 1 and the ratio is the curve's D(3)/D(3600):
        // D(3) = 0.977 + 0.64/(1 + 0.078658^0.685) = 0.977 + 0.64/1.175219 = 1.521579,
        // D(3600) = 0.977 + 0.64/(1 + 94.3891^0.685) = 0.977 + 0.64/23.5331 = 1.004196
        let g10 = gust(GustFactorModel::Durst, 10.0, 0.03).gust_factor().unwrap();
        assert_relative_eq!(g10, 1.521579 / 1.004196, max_relative = 1e-5);
        // the ASCE 7 commentary's Fig. C26.5-1 reads 1.52-1.53 at 3 s
        assert!((1.50..1.54).contains(&g10), "{g10}");
        // ASCE 7-16 exposure C: a 3-s gust grows as z^(1/9.5), the hourly mean as z^(1/6.5):
        // G(z)/G(10 m) = (z/10)^(1/9.5 − 1/6.5); at 6.7617 m that is 1.019193
        let g = gust(GustFactorModel::Durst, 6.0 + 9.14 / 12.0, 0.03)
            .gust_factor()
            .unwrap();
        assert_relative_eq!(g / g10, 1.019193, max_relative = 2e-6);
        // only open terrain
        let err = gust(GustFactorModel::Durst, 10.0, 0.3).gust_factor().unwrap_err();
        assert!(matches!(
            err,
            Error::InvalidParameter {
                name: "gust_speed.roughness",
                ..
            }
        ));
    }

    #[test]
    fn the_ratio_of_each_definition() {
        assert_eq!(SpeedDefinition::Mean.flight_wind_ratio().unwrap(), 1.0);
        assert_eq!(SpeedDefinition::Ratio(0.7).flight_wind_ratio().unwrap(), 0.7);
        let d = SpeedDefinition::three_second_gust(6.0 + 9.14 / 12.0, 0.03).unwrap();
        assert_relative_eq!(d.flight_wind_ratio().unwrap(), 1.0 / 1.549636, max_relative = 2e-6);
        assert_eq!(SpeedDefinition::default(), SpeedDefinition::Mean);
    }

    #[test]
    fn bad_definitions_name_their_parameter() {
        let name = |d: SpeedDefinition| match d.validate() {
            Err(Error::InvalidParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        let ok = gust(GustFactorModel::Cook, 10.0, 0.03);
        assert_eq!(name(SpeedDefinition::Ratio(f64::NAN)), "wind.flight_wind_ratio");
        assert_eq!(name(SpeedDefinition::Ratio(-0.5)), "wind.flight_wind_ratio");
        let cases = [
            (GustSpeed { duration: 0.0, ..ok }, "gust_speed.duration"),
            (
                GustSpeed {
                    duration: f64::NAN,
                    ..ok
                },
                "gust_speed.duration",
            ),
            (GustSpeed { mean_period: 3.0, ..ok }, "gust_speed.mean_period"),
            (GustSpeed { roughness: 0.0, ..ok }, "gust_speed.roughness"),
            (GustSpeed { height: 0.02, ..ok }, "gust_speed.height"),
            (
                GustSpeed {
                    height: f64::INFINITY,
                    ..ok
                },
                "gust_speed.height",
            ),
        ];
        for (g, expected) in cases {
            assert_eq!(name(SpeedDefinition::Gust(g)), expected, "{g:?}");
        }
        assert!(SpeedDefinition::three_second_gust(-1.0, 0.03).is_err());
    }
}
