//! What a cutter can reach at all: the surface an ideal, dense set of its
//! positions on the grid would leave, `M(p) = min over |p − q| ≤ R of
//! (CL(q) + b(|p − q|))` with CL the exact drop-cutter height at the grid's
//! cell centres and b the cutter's profile. Material above the target there
//! is out of the cutter's reach (a corner sharper than its radius, a slot
//! narrower than it, a cavity deeper than its reach), whatever the path.

use super::cutter::Tool;
use super::height_grid::HeightGrid;
use super::path::ClSurface;
use rayon::prelude::*;

/// What a cutter reaches over a grid: its exact cutter-location heights
/// at the cell centres and the ideal surface they leave.
#[derive(Debug, Clone)]
pub struct Reach {
    /// Cutter-location height at each cell centre, mm.
    pub cl: HeightGrid,
    /// The ideal machined surface, mm.
    pub reached: HeightGrid,
    /// The cells where `reached` is the disc minimum (`None`: all); on the
    /// others it is the cutter-location height itself.
    pub only: Option<Vec<bool>>,
}

impl Reach {
    /// Whether `reached` holds the disc minimum at cell `c`.
    pub fn is_minimum_at(&self, c: usize) -> bool {
        self.only.as_ref().is_none_or(|m| m[c])
    }
}

/// The ideal machined surface of `tool` over `grid`'s cells. With `only`,
/// the surface is worked out on those cells alone (a further setup's zone)
/// and elsewhere is the cutter-location height itself.
pub fn reachable_surface(
    grid: &HeightGrid,
    tool: &Tool,
    cl: &ClSurface,
    only: Option<&[bool]>,
) -> Reach {
    let mut clg = grid.clone();
    // Rows on the available cores: every cell is computed on its own, so
    // the result does not depend on the split.
    clg.z
        .par_chunks_mut(grid.nx)
        .enumerate()
        .for_each(|(j, row)| {
            for (i, z) in row.iter_mut().enumerate() {
                let (x, y) = grid.xy(i, j);
                *z = cl.z(x, y);
            }
        });
    let reached = disc_minimum(&clg, tool, only);
    Reach {
        cl: clg,
        reached,
        only: only.map(<[bool]>::to_vec),
    }
}

/// `M(p) = min over |p − q| ≤ R of (CL(q) + b(|p − q|))` over the cells
/// of `clg` (on `only`'s alone when given; elsewhere CL itself).
fn disc_minimum(clg: &HeightGrid, tool: &Tool, only: Option<&[bool]>) -> HeightGrid {
    let r = tool.radius_mm;
    let k = (r / clg.cell_mm).floor() as i64;
    let mut disc: Vec<(i64, i64, f64)> = Vec::new();
    for dj in -k..=k {
        for di in -k..=k {
            let d = ((di * di + dj * dj) as f64).sqrt() * clg.cell_mm;
            if d <= r {
                disc.push((di, dj, tool.profile_mm(d)));
            }
        }
    }
    // Nearest first: once an offset's profile plus the least height under
    // the disc's square reaches the minimum so far, no later offset (a
    // larger profile over a height at least that least) can lower it, so
    // the scan stops there with the minimum it would end with.
    disc.sort_by(|a, b| a.2.total_cmp(&b.2));
    let low = square_minimum(clg, k as usize);
    let (nx, ny) = (clg.nx as i64, clg.ny as i64);
    let mut out = clg.clone();
    out.z
        .par_chunks_mut(clg.nx)
        .enumerate()
        .for_each(|(j, row)| {
            let j = j as i64;
            for (i, z) in row.iter_mut().enumerate() {
                let cell = j as usize * clg.nx + i;
                if only.is_some_and(|m| !m[cell]) {
                    *z = clg.z[cell];
                    continue;
                }
                let i = i as i64;
                let mut m = f64::INFINITY;
                let least = low[cell];
                for &(di, dj, b) in &disc {
                    if b + least >= m {
                        break;
                    }
                    let (ii, jj) = (i + di, j + dj);
                    if ii >= 0 && jj >= 0 && ii < nx && jj < ny {
                        m = m.min(clg.z[(jj * nx + ii) as usize] + b);
                    }
                }
                *z = m;
            }
        });
    out
}

/// The least of `g`'s heights over the square of cells within `k` of each
/// cell (clipped to the grid), row-major.
fn square_minimum(g: &HeightGrid, k: usize) -> Vec<f64> {
    let (nx, ny) = (g.nx, g.ny);
    let mut rows = vec![0.0; nx * ny];
    for j in 0..ny {
        for i in 0..nx {
            rows[j * nx + i] = g.z[j * nx + i.saturating_sub(k)..=j * nx + (i + k).min(nx - 1)]
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min);
        }
    }
    let mut out = vec![0.0; nx * ny];
    for j in 0..ny {
        for i in 0..nx {
            out[j * nx + i] = (j.saturating_sub(k)..=(j + k).min(ny - 1))
                .map(|jj| rows[jj * nx + i])
                .fold(f64::INFINITY, f64::min);
        }
    }
    out
}

/// Cells where `reached` stands more than `tol` above `target`.
pub fn left_mask(reached: &HeightGrid, target: &HeightGrid, tol: f64) -> Vec<bool> {
    reached
        .z
        .iter()
        .zip(&target.z)
        .map(|(r, t)| r - t > tol)
        .collect()
}

/// `mask` grown by `k` cells in x and y (a square window).
pub fn dilate(mask: &[bool], nx: usize, ny: usize, k: usize) -> Vec<bool> {
    let mut rows = vec![false; mask.len()];
    for j in 0..ny {
        for i in 0..nx {
            if mask[j * nx + i] {
                for ii in i.saturating_sub(k)..=(i + k).min(nx - 1) {
                    rows[j * nx + ii] = true;
                }
            }
        }
    }
    let mut out = vec![false; mask.len()];
    for j in 0..ny {
        for i in 0..nx {
            if rows[j * nx + i] {
                for jj in j.saturating_sub(k)..=(j + k).min(ny - 1) {
                    out[jj * nx + i] = true;
                }
            }
        }
    }
    out
}
