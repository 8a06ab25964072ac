//! One error family for gridded data: a coefficient table, a gridded wind field and a roof
//! pressure map report the same fault with the same [`DataError`] variant, inside the
//! [`Error`] variant that names which data it was, and name the node in the data's own
//! coordinates ([`Node`]).

use windborne::aero::CoefficientTable;
use windborne::error::{DataError, Error, Node};
use windborne::wind::{GriddedField, RoofPressureMap};

/// A valid 4×4×4 grid's CSV (u = 1 everywhere), nodes at 0, 1, 2, 3 m on each axis.
fn grid_csv() -> String {
    let mut s = String::from("x,y,z,u,v,w\n");
    for x in 0..4 {
        for y in 0..4 {
            for z in 0..4 {
                s += &format!("{x},{y},{z},1,0,0\n");
            }
        }
    }
    s
}

const TABLE: &str = "epsilon_deg,gamma_deg,c_n,h\n0,0,0,0.25\n0,90,0.1,0.25\n90,0,1.17,0\n90,90,1.17,0\n";
const MAP: &str = "u,w,cp\n0,0,1\n0,1,1\n1,0,1\n1,1,1\n";

fn table(text: &str) -> DataError {
    match CoefficientTable::from_csv_str(text) {
        Err(Error::Table(e)) => e,
        other => panic!("expected Error::Table, got {other:?}"),
    }
}

fn grid(text: &str) -> DataError {
    match GriddedField::from_csv(text) {
        Err(Error::Grid(e)) => e,
        other => panic!("expected Error::Grid, got {other:?}"),
    }
}

fn map(text: &str) -> DataError {
    match RoofPressureMap::from_csv(text) {
        Err(Error::RoofPressure(e)) => e,
        other => panic!("expected Error::RoofPressure, got {other:?}"),
    }
}

#[test]
fn node_names_read_as_written() {
    let a = Node::Angles {
        epsilon_deg: 12.5,
        gamma_deg: 90.0,
    };
    assert_eq!(a.to_string(), "epsilon = 12.5 deg, gamma = 90 deg");
    assert_eq!(
        Node::Point {
            x: -1.0,
            y: 2.0,
            z: 0.5
        }
        .to_string(),
        "(-1, 2, 0.5) m"
    );
    assert_eq!(Node::Roof { u: 3.0, w: -4.25 }.to_string(), "(u, w) = (3, -4.25) m");
}

#[test]
fn a_wrong_header_is_one_variant_naming_what_was_expected() {
    for (e, expected) in [
        (table("eps,gamma\n"), "epsilon_deg,gamma_deg,c_n,h"),
        (grid("x,y,z\n"), "x,y,z,u,v,w[,k[,epsilon]]"),
        (map("x,y\n"), "u,w,cp"),
    ] {
        match e {
            DataError::Header {
                line: 1, expected: x, ..
            } => assert_eq!(x, expected),
            other => panic!("{other:?}"),
        }
    }
    // an empty file: the header is missing, found as ""
    for e in [table(""), grid(""), map("")] {
        assert!(
            matches!(e, DataError::Header { line: 1, ref found, .. } if found.is_empty()),
            "{e:?}"
        );
    }
}

#[test]
fn a_duplicate_node_is_one_variant_with_the_node_in_its_own_coordinates() {
    // the duplicate is the last line of each file
    let t = table(&format!("{TABLE}90,90,1.0,0\n"));
    assert_eq!(
        t,
        DataError::Duplicate {
            node: Node::Angles {
                epsilon_deg: 90.0,
                gamma_deg: 90.0
            },
            line: 6
        }
    );
    let g = grid(&format!("{}2,3,1,1,0,0\n", grid_csv()));
    assert_eq!(
        g,
        DataError::Duplicate {
            node: Node::Point { x: 2.0, y: 3.0, z: 1.0 },
            line: 66
        }
    );
    let m = map(&format!("{MAP}1,0,2\n"));
    assert_eq!(
        m,
        DataError::Duplicate {
            node: Node::Roof { u: 1.0, w: 0.0 },
            line: 6
        }
    );
    let texts: Vec<String> = [Error::Table(t), Error::Grid(g), Error::RoofPressure(m)]
        .iter()
        .map(ToString::to_string)
        .collect();
    assert_eq!(
        texts,
        [
            "coefficient table: duplicate node epsilon = 90 deg, gamma = 90 deg (line 6)",
            "gridded wind field: duplicate node (2, 3, 1) m (line 66)",
            "roof pressure map: duplicate node (u, w) = (1, 0) m (line 6)",
        ]
    );
}

#[test]
fn a_hole_is_one_variant_naming_the_missing_node() {
    // drop one node from each
    let t = table(&TABLE.replace("0,90,0.1,0.25\n", ""));
    assert_eq!(
        t,
        DataError::Hole {
            node: Node::Angles {
                epsilon_deg: 0.0,
                gamma_deg: 90.0
            }
        }
    );
    let g = grid(&grid_csv().replace("1,2,3,1,0,0\n", ""));
    assert_eq!(
        g,
        DataError::Hole {
            node: Node::Point { x: 1.0, y: 2.0, z: 3.0 }
        }
    );
    let m = map(&MAP.replace("1,0,1\n", ""));
    assert_eq!(
        m,
        DataError::Hole {
            node: Node::Roof { u: 1.0, w: 0.0 }
        }
    );
}

#[test]
fn a_non_finite_value_names_its_column_and_node() {
    let t = table(&TABLE.replace("90,0,1.17,0", "90,0,inf,0"));
    assert_eq!(
        t,
        DataError::NonFinite {
            column: "c_n",
            value: f64::INFINITY,
            node: Node::Angles {
                epsilon_deg: 90.0,
                gamma_deg: 0.0
            }
        }
    );
    let g = grid(&grid_csv().replace("0,0,2,1,0,0", "0,0,2,1,NaN,0"));
    assert!(
        matches!(g, DataError::NonFinite { column: "v", node: Node::Point { x: 0.0, y: 0.0, z: 2.0 }, value } if value.is_nan()),
        "{g:?}"
    );
    let m = match RoofPressureMap::new(vec![0.0, 1.0], vec![0.0, 1.0], vec![1.0, 1.0, f64::NAN, 1.0]) {
        Err(Error::RoofPressure(e)) => e,
        other => panic!("{other:?}"),
    };
    // u-major order: value 2 is (u, w) = (1, 0)
    assert!(
        matches!(m, DataError::NonFinite { column: "cp", node: Node::Roof { u, w }, .. } if (u, w) == (1.0, 0.0)),
        "{m:?}"
    );
}

#[test]
fn too_few_nodes_says_how_many_each_kind_needs() {
    // a table's bilinear lookup needs 2 per axis, a field's cubic interpolation 4
    assert_eq!(
        table("epsilon_deg,gamma_deg,c_n,h\n0,0,0,0.25\n90,0,1.17,0\n"),
        DataError::TooFewNodes {
            axis: "gamma_deg",
            count: 1,
            needed: 2
        }
    );
    let three = grid_csv()
        .lines()
        .filter(|l| !l.starts_with('3'))
        .collect::<Vec<_>>()
        .join("\n");
    assert_eq!(
        grid(&three),
        DataError::TooFewNodes {
            axis: "x",
            count: 3,
            needed: 4
        }
    );
}

#[test]
fn the_old_names_still_compile_as_aliases_of_the_one_family() {
    #[allow(deprecated)]
    fn old(e: windborne::TableError) -> windborne::error::GridError {
        e
    }
    let e = table("");
    assert_eq!(old(e.clone()), e);
}
