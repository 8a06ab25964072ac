//! One axis of a [`GriddedField`](super::GriddedField): the cubic Hermite weights of a
//! point from its cell, with three-point slopes on a non-uniform axis (C¹, third order).

/// One axis with what the interpolation needs precomputed: the reciprocal cell widths, the
/// three-point slope weights of every node, and a bucket table that finds a cell without a
/// search.
#[derive(Debug, Clone)]
pub(crate) struct Axis {
    nodes: Vec<f64>,
    inv_width: Vec<f64>,
    /// Per cell i: the first stencil node and the cubic coefficients (in τ, constant term
    /// first) of its four weights.
    cells: Vec<(usize, [[f64; 4]; 4])>,
    /// Cell index of the bucket floor((t − a₀)/δ), δ no wider than the narrowest cell.
    bucket: Vec<usize>,
    inv_bucket: f64,
}

impl PartialEq for Axis {
    fn eq(&self, o: &Self) -> bool {
        self.nodes == o.nodes
    }
}

impl std::ops::Deref for Axis {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        &self.nodes
    }
}

impl Axis {
    /// An axis of at least 4 strictly increasing finite nodes (checked by the caller).
    pub(crate) fn new(nodes: Vec<f64>) -> Self {
        let n = nodes.len();
        let inv_width = nodes.windows(2).map(|w| 1.0 / (w[1] - w[0])).collect();
        // the weights as polynomials in τ: H00 = 1 − 3τ² + 2τ³, H10 = τ − 2τ² + τ³,
        // H01 = 3τ² − 2τ³, H11 = −τ² + τ³ (coefficients of τ⁰…τ³)
        const H00: [f64; 4] = [1.0, 0.0, -3.0, 2.0];
        const H10: [f64; 4] = [0.0, 1.0, -2.0, 1.0];
        const H01: [f64; 4] = [0.0, 0.0, 3.0, -2.0];
        const H11: [f64; 4] = [0.0, 0.0, -1.0, 1.0];
        let cells = (0..n - 1)
            .map(|i| {
                let base = i.saturating_sub(1).min(n - 4);
                let h = nodes[i + 1] - nodes[i];
                let mut c = [[0.0; 4]; 4];
                for p in 0..4 {
                    c[i - base][p] += H00[p];
                    c[i + 1 - base][p] += H01[p];
                }
                for (m, basis) in [(i, H10), (i + 1, H11)] {
                    let (idx, sw) = slope_weights(&nodes, m);
                    for (node, w) in idx.into_iter().zip(sw) {
                        for p in 0..4 {
                            c[node - base][p] += basis[p] * h * w;
                        }
                    }
                }
                (base, c)
            })
            .collect();
        let narrowest = nodes.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
        let span = nodes[n - 1] - nodes[0];
        let count = ((span / narrowest).ceil() as usize).clamp(1, 1 << 20);
        let inv_bucket = count as f64 / span;
        let bucket = (0..=count)
            .map(|b| {
                let t = nodes[0] + b as f64 / inv_bucket;
                nodes.partition_point(|&v| v <= t).clamp(1, n - 1) - 1
            })
            .collect();
        Self {
            nodes,
            inv_width,
            cells,
            bucket,
            inv_bucket,
        }
    }

    /// The cell i with a[i] ≤ t < a[i+1], clamped to the grid.
    #[inline(always)]
    fn cell(&self, t: f64) -> usize {
        let n = self.nodes.len();
        let b = ((t - self.nodes[0]) * self.inv_bucket).clamp(0.0, (self.bucket.len() - 1) as f64) as usize;
        let mut i = self.bucket[b];
        // a bucket is no wider than a cell: at most a step or two onwards
        while i + 2 < n && t >= self.nodes[i + 1] {
            i += 1;
        }
        while i > 0 && t < self.nodes[i] {
            i -= 1;
        }
        i
    }

    /// Four weights of the cubic Hermite interpolant over the nodes `base .. base + 4`.
    #[inline(always)]
    pub(crate) fn weights(&self, t: f64) -> (usize, [f64; 4]) {
        let i = self.cell(t);
        let tau = (t - self.nodes[i]) * self.inv_width[i];
        let (base, c) = &self.cells[i];
        // written out: `array::map` stayed out of line in the lane loop (measured)
        let poly = |k: &[f64; 4]| k[0] + tau * (k[1] + tau * (k[2] + tau * k[3]));
        (*base, [poly(&c[0]), poly(&c[1]), poly(&c[2]), poly(&c[3])])
    }
}

/// The three-point slope at node `m`: (nodes, weights), second order on a non-uniform axis
/// (central inside, one-sided at the ends).
#[inline]
fn slope_weights(a: &[f64], m: usize) -> ([usize; 3], [f64; 3]) {
    let n = a.len();
    if m == 0 {
        let (h1, h2) = (a[1] - a[0], a[2] - a[1]);
        (
            [0, 1, 2],
            [
                -(2.0 * h1 + h2) / (h1 * (h1 + h2)),
                (h1 + h2) / (h1 * h2),
                -h1 / (h2 * (h1 + h2)),
            ],
        )
    } else if m == n - 1 {
        let (h1, h2) = (a[n - 2] - a[n - 3], a[n - 1] - a[n - 2]);
        (
            [n - 3, n - 2, n - 1],
            [
                h2 / (h1 * (h1 + h2)),
                -(h1 + h2) / (h1 * h2),
                (h1 + 2.0 * h2) / (h2 * (h1 + h2)),
            ],
        )
    } else {
        let (h1, h2) = (a[m] - a[m - 1], a[m + 1] - a[m]);
        (
            [m - 1, m, m + 1],
            [-h2 / (h1 * (h1 + h2)), (h2 - h1) / (h1 * h2), h1 / (h2 * (h1 + h2))],
        )
    }
}
