//! Risk outputs from a Monte Carlo run: hit probabilities of targets with Wilson intervals,
//! impact points on their surfaces, and momentum / energy exceedance curves
//! (the ingredients of Lin & Vanmarcke's P(hit) × P(momentum > capacity)).
//!
//! Probabilities are per flight attempted: the denominator is every flight of the run,
//! including failed ones (which hit nothing and are reported in the run's tally).

use crate::impact::Surface;
use crate::montecarlo::{FlightOutcome, MonteCarloRun};
use crate::targets::Face;

/// Wilson score interval for a binomial proportion k/n at normal quantile `z`
/// (1.959964 for 95 %). Returns (0, 1) for n = 0.
pub fn wilson_interval(k: u64, n: u64, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = z / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// z for a two-sided 95 % interval.
pub const Z95: f64 = 1.959_963_984_540_054;

/// A hit probability with its 95 % Wilson interval.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HitProbability {
    /// Flights that hit.
    pub hits: u64,
    /// Flights attempted.
    pub flights: u64,
    /// hits / flights.
    pub probability: f64,
    /// 95 % Wilson interval (low, high).
    pub interval95: (f64, f64),
}

impl HitProbability {
    /// From counts.
    pub fn new(hits: u64, flights: u64) -> Self {
        Self {
            hits,
            flights,
            probability: if flights == 0 {
                f64::NAN
            } else {
                hits as f64 / flights as f64
            },
            interval95: wilson_interval(hits, flights, Z95),
        }
    }
}

/// One point of an exceedance curve.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Exceedance {
    /// The level (kg m/s for momentum, J for energy).
    pub level: f64,
    /// P(value > level | hit).
    pub given_hit: f64,
    /// P(hit and value > level) per flight attempted.
    pub per_flight: f64,
}

/// Impacts on one building target.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BuildingHits {
    /// Index of the building in the scenario.
    pub building: usize,
    /// Hit probability.
    pub hit: HitProbability,
    /// Each hit: face, point on the face ([`Building::face_coordinates`](crate::targets::Building::face_coordinates)),
    /// momentum (kg m/s), kinetic energy (J), incidence angle (rad).
    pub impacts: Vec<TargetImpact>,
}

/// One impact on a target.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TargetImpact {
    /// Flight index.
    pub index: u64,
    /// Face hit (for facades: `None`).
    pub face: Option<Face>,
    /// Point on the surface, m (see the field docs of the producing type).
    pub point: (f64, f64),
    /// Momentum magnitude, kg m/s.
    pub momentum: f64,
    /// Total kinetic energy, J.
    pub energy: f64,
    /// Incidence angle, rad.
    pub incidence_angle: f64,
}

fn exceedance(values: &[f64], flights: u64, levels: &[f64]) -> Vec<Exceedance> {
    let hits = values.len() as f64;
    levels
        .iter()
        .map(|&level| {
            let k = values.iter().filter(|&&v| v > level).count() as f64;
            Exceedance {
                level,
                given_hit: if hits > 0.0 { k / hits } else { f64::NAN },
                per_flight: k / flights as f64,
            }
        })
        .collect()
}

impl BuildingHits {
    /// Collects the impacts on building `building` of `run`.
    pub fn from_run(run: &MonteCarloRun, building: usize) -> Self {
        let flights = run.summary.totals().tally.flights;
        let impacts: Vec<TargetImpact> = run
            .outcomes
            .iter()
            .filter_map(|o| match o.surface {
                Surface::Building { index, face } if index == building => {
                    Some(impact_of(o, Some(face), o.surface_point))
                }
                _ => None,
            })
            .collect();
        Self {
            building,
            hit: HitProbability::new(impacts.len() as u64, flights),
            impacts,
        }
    }
    /// Momentum exceedance at `levels` (kg m/s).
    pub fn momentum_exceedance(&self, levels: &[f64]) -> Vec<Exceedance> {
        let v: Vec<f64> = self.impacts.iter().map(|i| i.momentum).collect();
        exceedance(&v, self.hit.flights, levels)
    }
    /// Energy exceedance at `levels` (J).
    pub fn energy_exceedance(&self, levels: &[f64]) -> Vec<Exceedance> {
        let v: Vec<f64> = self.impacts.iter().map(|i| i.energy).collect();
        exceedance(&v, self.hit.flights, levels)
    }
    /// Hits per face.
    pub fn face_counts(&self) -> Vec<(Face, u64)> {
        let mut out: Vec<(Face, u64)> = Vec::new();
        for i in &self.impacts {
            let f = i.face.expect("building impacts have a face");
            match out.iter_mut().find(|(g, _)| *g == f) {
                Some((_, c)) => *c += 1,
                None => out.push((f, 1)),
            }
        }
        out
    }
}

fn impact_of(o: &FlightOutcome, face: Option<Face>, point: (f64, f64)) -> TargetImpact {
    TargetImpact {
        index: o.index,
        face,
        point,
        momentum: o.momentum,
        energy: o.kinetic_energy.total(),
        incidence_angle: o.incidence_angle,
    }
}

/// Inbound passes through one facade (the first inbound pass of each flight counts).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FacadeHits {
    /// Index of the facade in the scenario.
    pub facade: usize,
    /// Probability that a flight passes inbound through the facade.
    pub hit: HitProbability,
    /// The passes: point = (lateral, height) on the facade; momentum and energy at the pass.
    pub impacts: Vec<TargetImpact>,
}

impl FacadeHits {
    /// Collects the first inbound pass of each flight through facade `facade`.
    ///
    /// `mass` is the plate mass (kg) for momentum m|v| and translational energy ½ m |v|² at
    /// the pass (the rotation rate at a pass is not recorded).
    pub fn from_run(run: &MonteCarloRun, facade: usize, mass: f64) -> Self {
        let flights = run.summary.totals().tally.flights;
        let impacts: Vec<TargetImpact> = run
            .outcomes
            .iter()
            .filter_map(|o| {
                let p = o.facade_passes.iter().find(|p| p.facade == facade && p.inbound)?;
                let speed = p.velocity.length();
                Some(TargetImpact {
                    index: o.index,
                    face: None,
                    point: (p.lateral, p.height),
                    momentum: mass * speed,
                    energy: 0.5 * mass * speed * speed,
                    incidence_angle: p.incidence_angle,
                })
            })
            .collect();
        Self {
            facade,
            hit: HitProbability::new(impacts.len() as u64, flights),
            impacts,
        }
    }
    /// Momentum exceedance at `levels` (kg m/s).
    pub fn momentum_exceedance(&self, levels: &[f64]) -> Vec<Exceedance> {
        let v: Vec<f64> = self.impacts.iter().map(|i| i.momentum).collect();
        exceedance(&v, self.hit.flights, levels)
    }
    /// Translational-energy exceedance at `levels` (J).
    pub fn energy_exceedance(&self, levels: &[f64]) -> Vec<Exceedance> {
        let v: Vec<f64> = self.impacts.iter().map(|i| i.energy).collect();
        exceedance(&v, self.hit.flights, levels)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_by_hand() {
        // k = 10, n = 100, z = 1.96: centre = (0.1 + 0.019208)/1.038416 = 0.114796,
        // half = 1.96/1.038416 · √(0.0009 + 0.00009604) = 0.059575 → (0.0552, 0.1744)
        let (lo, hi) = wilson_interval(10, 100, 1.96);
        assert!((lo - 0.05523).abs() < 1e-4 && (hi - 0.17437).abs() < 1e-4, "{lo} {hi}");
        let (lo, hi) = wilson_interval(0, 50, Z95);
        assert_eq!(lo, 0.0);
        assert!(hi > 0.05 && hi < 0.09);
        assert_eq!(wilson_interval(0, 0, Z95), (0.0, 1.0));
    }
}
