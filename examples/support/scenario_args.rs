//! The scenario options that `roof_panel` and `throughput` share, under one set of names.

use super::cfd_axes::cfd_like_axes;
use windborne::gust::{GustSpec, LocalTurbulenceGust};
use windborne::scenario::{
    kordi_building_flow_scenario_deg, kordi_paper_scenario_deg, kordi_placed_grid, kordi_scenario_deg,
    kordi_scenario_with_deg, KordiField, Scenario, KORDI_SPEED,
};
use windborne::targets::{Building, RoofContact};
use windborne::wind::{GriddedField, WindFieldSpec};
use windborne::wind_speed::SpeedDefinition;

/// Which Kordi scenario to fly, and what to change in it.
#[derive(clap::Args, Debug, Clone)]
pub struct ScenarioArgs {
    /// Mean wind field: preset (the preset kordi_scenario_deg, as it is), paper (the paper's
    /// case: uniform wind, no building, its uniform gusts, V_H taken as the mean), uniform,
    /// profile (open-country log law), prime-wake (profile + PRIME wake of the source
    /// building), cfd (the built-in CFD field), grid-wake (the PRIME wake tabulated on a
    /// CFD-like grid), buildings-load (the preset kordi_building_flow_scenario_deg: the
    /// buildings' analytic flow with EN 1991-1-4's roof pressures at release, as it is) or
    /// grid:FILE (a gridded field file, placed at the building centre, profile outside); the
    /// named fields come with the source building solid, uniform gusts
    /// and V_H as the mean unless the options below say otherwise [default: preset for
    /// roof_panel, paper for throughput]
    #[arg(long)]
    pub field: Option<String>,
    /// Source building as a solid target: as the field comes, yes or no
    #[arg(long, default_value = "as-field", value_parser = ["as-field", "yes", "no"])]
    pub building: String,
    /// Gusts: as the field comes, uniform (the paper's uniform gusts, Table 3 midpoints),
    /// local (Ornstein-Uhlenbeck gusts from the field's own k and ε: needs a field with
    /// turbulence, e.g. --field cfd), or none
    #[arg(long, default_value = "as-field", value_parser = ["as-field", "uniform", "local", "none"])]
    pub gust: String,
    /// What V_H is: as the field comes, mean (V_H is the mean wind, r = 1, the paper's
    /// assumption) or gust (V_H is Kordi et al.'s 3-s gust; the mean wind is V_H/1.550)
    #[arg(long, default_value = "as-field", value_parser = ["as-field", "mean", "gust"])]
    pub speed: String,
    /// Roof contact: as the field comes, bounce (panels that come down on the roof bounce or
    /// slide off it: e = 0, μ = 0.5) or end (a roof contact ends the flight)
    #[arg(long, default_value = "as-field", value_parser = ["as-field", "bounce", "end"])]
    pub roof_contact: String,
}

impl ScenarioArgs {
    /// The scenario for direction `dir` (degrees); `default_field` when `--field` is not given.
    pub fn scenario(&self, dir: f64, default_field: &str) -> Result<Scenario, Box<dyn std::error::Error>> {
        let name = self.field.as_deref().unwrap_or(default_field);
        let mut sc = match name {
            "preset" => kordi_scenario_deg(dir)?,
            "paper" => kordi_paper_scenario_deg(dir)?,
            "buildings-load" => kordi_building_flow_scenario_deg(dir)?,
            "grid-wake" => {
                let mut sc = kordi_scenario_with_deg(dir, KordiField::PrimeWake, true)?;
                let WindFieldSpec::Wake(w) = &sc.wind.field else {
                    unreachable!("a PRIME-wake preset")
                };
                let (x, y, z) = cfd_like_axes();
                sc.wind.field = kordi_placed_grid(GriddedField::sample(w, x, y, z, 0.0)?)?.into();
                sc
            }
            other => match other.strip_prefix("grid:") {
                Some(file) => {
                    let mut sc = kordi_scenario_with_deg(dir, KordiField::Uniform, true)?;
                    sc.wind.field = WindFieldSpec::Gridded(kordi_placed_grid(GriddedField::load(file)?)?);
                    sc
                }
                None => {
                    let f = KordiField::from_name(other).ok_or_else(|| {
                        format!("unknown --field `{other}` (preset, paper, buildings-load, uniform, profile, prime-wake, cfd, buildings, grid-wake, grid:FILE)")
                    })?;
                    kordi_scenario_with_deg(dir, f, true)?
                }
            },
        };
        match self.building.as_str() {
            "yes" if sc.targets.buildings.is_empty() => {
                sc.targets.buildings = vec![Building::kordi(dir.to_radians()).unwrap()]
            }
            "no" => sc.targets.buildings.clear(),
            _ => {}
        }
        match self.gust.as_str() {
            "uniform" => sc.gust = kordi_paper_scenario_deg(dir)?.gust,
            "local" => sc.gust = GustSpec::LocalTurbulence(LocalTurbulenceGust::isotropic()),
            "none" => sc.gust = GustSpec::None,
            _ => {}
        }
        match self.speed.as_str() {
            "mean" => sc.wind.definition = SpeedDefinition::Mean,
            "gust" => sc.wind.definition = KORDI_SPEED,
            _ => {}
        }
        match self.roof_contact.as_str() {
            "bounce" => sc.targets.roof_contact = Some(RoofContact::KORDI),
            "end" => sc.targets.roof_contact = None,
            _ => {}
        }
        Ok(sc)
    }
}
