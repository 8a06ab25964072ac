//! The crate's built-in wind data: the CFD fields and roof pressure maps of the Kordi et al.
//! (2010) building (tools/cfd), compiled into the library by the default `cfd-data` feature,
//! so that the presets that use them work wherever the library or a program built with it
//! runs (no file is read at run time). Without the feature the names are still known and
//! asking for one is an error that says how to get it.
//!
//! Each grid is parsed on first use and shared afterwards (the node data behind an `Arc`).

use super::{GriddedField, RoofPressureMap};
use crate::error::{DataError, Error, Result};
use std::sync::OnceLock;

/// The built-in gridded fields, by name: the CFD field of the Kordi building for each
/// tabulated wind direction (`kordi_<θ>`, θ = 0, 15, 30, 45, 60), in the building's turned
/// global frame, not placed (see `scenario::kordi_placed_grid`).
pub const BUILTIN_GRIDS: [&str; 5] = ["kordi_0", "kordi_15", "kordi_30", "kordi_45", "kordi_60"];

/// The built-in roof pressure maps, by name: the Kordi roof's C_p for each CFD direction
/// (`kordi_<θ>_roof_cp`).
pub const BUILTIN_ROOF_MAPS: [&str; 5] = [
    "kordi_0_roof_cp",
    "kordi_15_roof_cp",
    "kordi_30_roof_cp",
    "kordi_45_roof_cp",
    "kordi_60_roof_cp",
];

#[cfg(feature = "cfd-data")]
static GRID_BYTES: [&[u8]; 5] = [
    include_bytes!("../../data/cfd/kordi_0.wbg.gz"),
    include_bytes!("../../data/cfd/kordi_15.wbg.gz"),
    include_bytes!("../../data/cfd/kordi_30.wbg.gz"),
    include_bytes!("../../data/cfd/kordi_45.wbg.gz"),
    include_bytes!("../../data/cfd/kordi_60.wbg.gz"),
];

#[cfg(feature = "cfd-data")]
static ROOF_TEXT: [&str; 5] = [
    include_str!("../../data/cfd/kordi_0_roof_cp.csv"),
    include_str!("../../data/cfd/kordi_15_roof_cp.csv"),
    include_str!("../../data/cfd/kordi_30_roof_cp.csv"),
    include_str!("../../data/cfd/kordi_45_roof_cp.csv"),
    include_str!("../../data/cfd/kordi_60_roof_cp.csv"),
];

static GRIDS: [OnceLock<GriddedField>; 5] = [const { OnceLock::new() }; 5];

/// The index of `name` in `names`, or the error `wrap` makes of its absence.
fn index_of(names: &[&str], name: &str, wrap: fn(DataError) -> Error) -> Result<usize> {
    names.iter().position(|&n| n == name).ok_or_else(|| {
        wrap(DataError::NotBuiltIn {
            name: name.to_string(),
            reason: format!("the built-in names are {}", names.join(", ")),
        })
    })
}

#[cfg(not(feature = "cfd-data"))]
fn not_compiled(name: &str, wrap: fn(DataError) -> Error) -> Error {
    wrap(DataError::NotBuiltIn {
        name: name.to_string(),
        reason: "windborne was built without its `cfd-data` feature (on by default), which holds the CFD data".into(),
    })
}

/// The built-in gridded field `name` (one of [`BUILTIN_GRIDS`]).
///
/// # Errors
/// [`DataError::NotBuiltIn`] for an unknown name, or when the crate was built without the
/// `cfd-data` feature.
pub fn builtin_grid(name: &str) -> Result<GriddedField> {
    let i = index_of(&BUILTIN_GRIDS, name, Error::Grid)?;
    if let Some(g) = GRIDS[i].get() {
        return Ok(g.clone());
    }
    #[cfg(feature = "cfd-data")]
    {
        let g = GriddedField::from_bytes(GRID_BYTES[i])?.with_source(super::GridSource::Builtin(name.to_string()));
        Ok(GRIDS[i].get_or_init(|| g).clone())
    }
    #[cfg(not(feature = "cfd-data"))]
    Err(not_compiled(name, Error::Grid))
}

/// The built-in roof pressure map `name` (one of [`BUILTIN_ROOF_MAPS`]).
///
/// # Errors
/// [`DataError::NotBuiltIn`] for an unknown name, or when the crate was built without the
/// `cfd-data` feature.
pub fn builtin_roof_map(name: &str) -> Result<RoofPressureMap> {
    let i = index_of(&BUILTIN_ROOF_MAPS, name, Error::RoofPressure)?;
    #[cfg(feature = "cfd-data")]
    {
        RoofPressureMap::from_csv(ROOF_TEXT[i])
    }
    #[cfg(not(feature = "cfd-data"))]
    {
        let _ = i;
        Err(not_compiled(name, Error::RoofPressure))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;

    #[cfg(feature = "cfd-data")]
    #[test]
    fn the_builtin_data_are_the_committed_files() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/cfd");
        for name in BUILTIN_GRIDS {
            let built_in = builtin_grid(name).unwrap();
            let file = GriddedField::load(dir.join(format!("{name}.wbg.gz"))).unwrap();
            assert_eq!(built_in, file, "{name}");
            assert_eq!(built_in.origin(), &super::super::GridSource::Builtin(name.to_string()));
        }
        for name in BUILTIN_ROOF_MAPS {
            let file = RoofPressureMap::load(dir.join(format!("{name}.csv"))).unwrap();
            assert_eq!(builtin_roof_map(name).unwrap(), file, "{name}");
        }
    }

    #[test]
    fn unknown_names_are_refused_with_the_known_ones() {
        match builtin_grid("kordi_20").unwrap_err() {
            Error::Grid(DataError::NotBuiltIn { reason, .. }) => assert!(reason.contains("kordi_15"), "{reason}"),
            other => panic!("{other:?}"),
        }
        match builtin_roof_map("kordi_0").unwrap_err() {
            Error::RoofPressure(DataError::NotBuiltIn { reason, .. }) => {
                assert!(reason.contains("kordi_15_roof_cp"), "{reason}")
            }
            other => panic!("{other:?}"),
        }
    }

    #[cfg(not(feature = "cfd-data"))]
    #[test]
    fn without_the_feature_the_data_are_named_as_missing() {
        match builtin_grid("kordi_0").unwrap_err() {
            Error::Grid(DataError::NotBuiltIn { reason, .. }) => assert!(reason.contains("cfd-data"), "{reason}"),
            other => panic!("{other:?}"),
        }
    }
}
