//! Rows of a file placed on a rectilinear grid: the distinct values of each coordinate are
//! the axes, every combination must appear exactly once. One home for the coefficient-table,
//! gridded-field and roof-pressure loaders; each maps the two failures to its own error type.

/// Why rows do not make a full rectilinear grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Misfit {
    /// Row `.0` repeats a node an earlier row gave.
    Duplicate(usize),
    /// The node with flat index `.0` (row-major, last axis fastest) is given by no row.
    Hole(usize),
}

/// The sorted distinct values of each of the `D` coordinates of `coords` (finite values).
pub(crate) fn axes<const D: usize>(coords: impl Iterator<Item = [f64; D]> + Clone) -> [Vec<f64>; D] {
    std::array::from_fn(|c| {
        let mut a: Vec<f64> = coords.clone().map(|p| p[c]).collect();
        a.sort_by(f64::total_cmp);
        a.dedup();
        a
    })
}

/// The flat index (row-major, last axis fastest) of each row's node on `axes`, which hold
/// every row's coordinates; a repeated node or a node no row gives is a [`Misfit`].
pub(crate) fn place<const D: usize>(
    axes: &[Vec<f64>; D],
    coords: impl Iterator<Item = [f64; D]>,
) -> Result<Vec<usize>, Misfit> {
    let n: usize = axes.iter().map(Vec::len).product();
    let mut seen = vec![false; n];
    let mut out = Vec::new();
    for (row, p) in coords.enumerate() {
        let mut k = 0;
        for (a, &t) in axes.iter().zip(&p) {
            k = k * a.len() + a.partition_point(|&v| v < t);
        }
        if seen[k] {
            return Err(Misfit::Duplicate(row));
        }
        seen[k] = true;
        out.push(k);
    }
    match seen.iter().position(|s| !s) {
        Some(k) => Err(Misfit::Hole(k)),
        None => Ok(out),
    }
}

/// The node of flat index `k` on `axes`.
pub(crate) fn node<const D: usize>(axes: &[Vec<f64>; D], mut k: usize) -> [f64; D] {
    let mut p = [0.0; D];
    for c in (0..D).rev() {
        let n = axes[c].len();
        p[c] = axes[c][k % n];
        k /= n;
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_in_any_order_duplicates_and_holes() {
        let rows = [[1.0, 0.0], [0.0, 0.0], [0.0, 2.0], [1.0, 2.0]];
        let ax = axes(rows.iter().copied());
        assert_eq!(ax, [vec![0.0, 1.0], vec![0.0, 2.0]]);
        assert_eq!(place(&ax, rows.iter().copied()), Ok(vec![2, 0, 1, 3]));
        assert_eq!(node(&ax, 2), [1.0, 0.0]);
        let dup = [[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [1.0, 2.0]];
        assert_eq!(
            place(&axes(dup.iter().copied()), dup.iter().copied()),
            Err(Misfit::Duplicate(2))
        );
        let holed = [[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]];
        let ax = axes(holed.iter().copied());
        assert_eq!(place(&ax, holed.iter().copied()), Err(Misfit::Hole(1)));
        assert_eq!(node(&ax, 1), [0.0, 2.0]);
        // three axes, last fastest
        let ax3 = [vec![0.0, 1.0], vec![0.0, 1.0, 2.0], vec![5.0, 6.0]];
        assert_eq!(node(&ax3, 7), [1.0, 0.0, 6.0]);
    }
}
