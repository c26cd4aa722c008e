//! A height field over a regular (x, y) grid: the stock during simulation,
//! the target surface of a piece, the cutter-location surface.

use super::cutter::CutterShape;
use super::drop_cutter::DropCutter;
use crate::geometry::Mesh;
use rayon::prelude::*;

/// Heights at cell centres, mm.
#[derive(Debug, Clone, PartialEq)]
pub struct HeightGrid {
    /// x of cell (0, 0)'s centre, mm.
    pub x0: f64,
    /// y of cell (0, 0)'s centre, mm.
    pub y0: f64,
    /// Cell size, mm.
    pub cell_mm: f64,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Height per cell, row-major (y rows of x cells), mm.
    pub z: Vec<f64>,
}

impl HeightGrid {
    /// A level grid at `z` covering [lo, hi] in (x, y) with cells of `cell_mm`.
    pub fn level(lo: [f64; 2], hi: [f64; 2], cell_mm: f64, z: f64) -> HeightGrid {
        let nx = ((hi[0] - lo[0]) / cell_mm).round().max(1.0) as usize;
        let ny = ((hi[1] - lo[1]) / cell_mm).round().max(1.0) as usize;
        // Cells centred in the box: x0 = lo + half a cell.
        let cx = (hi[0] - lo[0]) / nx as f64;
        let cy = (hi[1] - lo[1]) / ny as f64;
        let cell = 0.5 * (cx + cy);
        HeightGrid {
            x0: lo[0] + 0.5 * cx,
            y0: lo[1] + 0.5 * cy,
            cell_mm: cell,
            nx,
            ny,
            z: vec![z; nx * ny],
        }
    }

    /// The same grid with no heights (its shape only).
    pub fn clone_shape(&self) -> HeightGrid {
        HeightGrid {
            z: Vec::new(),
            ..*self
        }
    }

    /// Centre of cell (i, j), mm.
    pub fn xy(&self, i: usize, j: usize) -> (f64, f64) {
        (
            self.x0 + i as f64 * self.cell_mm,
            self.y0 + j as f64 * self.cell_mm,
        )
    }

    /// The top of `mesh` over each cell of a grid shaped like `self`
    /// (the highest surface point straight above the centre), at least
    /// `floor`.
    pub fn top_of(&self, mesh: &Mesh, floor: f64) -> HeightGrid {
        // A flat cutter of vanishing radius is an exact ray from above.
        let probe = DropCutter::new(mesh, CutterShape::Flat, 1e-9);
        let mut out = self.clone();
        // Rows on the available cores; each cell is its own query, so the
        // result does not depend on the split.
        out.z
            .par_chunks_mut(self.nx)
            .enumerate()
            .for_each(|(j, row)| {
                for (i, z) in row.iter_mut().enumerate() {
                    let (x, y) = self.xy(i, j);
                    *z = probe.tip_z(x, y).unwrap_or(floor).max(floor);
                }
            });
        out
    }

    /// Cell index range [lo, hi] (inclusive, clipped) of the cells whose
    /// centres lie within [a, b] along x (`axis` 0) or y (1).
    pub fn span(&self, axis: usize, a: f64, b: f64) -> Option<(usize, usize)> {
        let (o, n) = if axis == 0 {
            (self.x0, self.nx)
        } else {
            (self.y0, self.ny)
        };
        // ⌈lo⌉ and ⌊hi⌋ by truncation of values clamped to [0, n] (the
        // baseline x86-64 target calls libm for `ceil` and `floor`, and this
        // runs once per row of every simulated move). A NaN clamps as
        // `max`/`min` take it: lo to 0, hi to n − 1.
        let lo = ((a - o) / self.cell_mm).max(0.0).min(n as f64);
        let hi = ((b - o) / self.cell_mm).min(n as f64 - 1.0);
        if hi < 0.0 {
            return None;
        }
        let lo_i = lo as i64;
        let lo_i = if (lo_i as f64) < lo { lo_i + 1 } else { lo_i };
        let hi_i = hi as i64;
        (lo_i <= hi_i).then_some((lo_i as usize, hi_i as usize))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The span by `ceil` and `floor`, as it was written before truncation.
    fn span_by_rounding(g: &HeightGrid, a: f64, b: f64) -> Option<(usize, usize)> {
        let lo = ((a - g.x0) / g.cell_mm).ceil().max(0.0);
        let hi = ((b - g.x0) / g.cell_mm).floor().min(g.nx as f64 - 1.0);
        (lo <= hi).then_some((lo as usize, hi as usize))
    }

    #[test]
    fn a_span_by_truncation_is_the_span_by_rounding() {
        let g = HeightGrid::level([0.0, 0.0], [10.0, 3.0], 0.1, 0.0);
        let mut probes = vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300];
        // Cell centres exactly, a hair either side, and points between.
        for k in -30..=130 {
            let c = g.x0 + k as f64 * g.cell_mm;
            probes.extend([c, c - 1e-12, c + 1e-12, c + 0.5 * g.cell_mm, -0.0]);
        }
        for &a in &probes {
            for &b in &probes {
                assert_eq!(g.span(0, a, b), span_by_rounding(&g, a, b), "[{a}, {b}]");
            }
        }
    }
}
