//! Waterline finishing: contours of constant tip height on the steep walls,
//! where raster rows along x stand too far apart across the slope.
//!
//! The cutter-location surface is sampled exactly on a grid; at each level
//! marching squares finds the cells the level crosses, and each crossing on
//! a grid edge is then placed by bisection with the exact drop-cutter to
//! within [`BISECTION_MM`], on the side where the tool clears the surface.
//! Only cells whose surface slope exceeds 1 (45°) keep their segments: the
//! raster's stepover is set for slopes up to 45°, the levels' spacing for
//! slopes above it.

use super::path::ClSurface;
use super::roughing::spaced;
use rayon::prelude::*;
use std::collections::HashMap;

/// How close a contour point is placed to the exact crossing, mm.
pub const BISECTION_MM: f64 = 1e-4;

/// Cutter-location heights on a grid of nodes.
pub struct ClGrid {
    /// Node x positions.
    pub xs: Vec<f64>,
    /// Node y positions.
    pub ys: Vec<f64>,
    /// Heights, row-major.
    pub z: Vec<f64>,
}

impl ClGrid {
    /// Samples `cl` on nodes spaced at most `step` over [lo, hi].
    pub fn sample(cl: &ClSurface, lo: [f64; 2], hi: [f64; 2], step: f64) -> ClGrid {
        let xs = spaced(lo[0], hi[0], step);
        let ys = spaced(lo[1], hi[1], step);
        // Rows on the available cores, collected in order.
        let z = ys
            .par_iter()
            .flat_map_iter(|&y| xs.iter().map(move |&x| cl.z(x, y)))
            .collect();
        ClGrid { xs, ys, z }
    }

    fn at(&self, i: usize, j: usize) -> f64 {
        self.z[j * self.xs.len() + i]
    }
}

/// Point on the edge from a to b (heights za ≤ level < zb or the reverse)
/// where the tool at `level` just clears the surface.
fn crossing(cl: &ClSurface, a: [f64; 2], b: [f64; 2], za: f64, level: f64) -> [f64; 3] {
    // Keep `safe` at a height not above the level.
    let (mut safe, mut over) = if za <= level { (a, b) } else { (b, a) };
    while ((over[0] - safe[0]).powi(2) + (over[1] - safe[1]).powi(2)).sqrt() > BISECTION_MM {
        let m = [0.5 * (safe[0] + over[0]), 0.5 * (safe[1] + over[1])];
        if cl.z(m[0], m[1]) <= level {
            safe = m;
        } else {
            over = m;
        }
    }
    [safe[0], safe[1], level]
}

/// The waterline polylines at levels spaced at most `dz` between the
/// grid's lowest and highest heights.
pub fn waterlines(cl: &ClSurface, grid: &ClGrid, dz: f64) -> Vec<Vec<[f64; 3]>> {
    let lo = grid.z.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = grid.z.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    // NaN heights give no levels.
    if (hi - lo).partial_cmp(&dz) != Some(std::cmp::Ordering::Greater) {
        return Vec::new();
    }
    let spaced_levels = spaced(lo, hi, dz);
    // The lowest and highest are the floor and top themselves; between
    // them the spaced levels, and a level just above each flat floor,
    // which runs the cutter along the foot of the walls round it (raster
    // rows parallel to a wall miss the strip between the last row and the
    // wall).
    let mut levels: Vec<f64> = spaced_levels[1..spaced_levels.len() - 1].to_vec();
    levels.extend(
        flat_heights(grid)
            .into_iter()
            .filter(|&h| h < hi - dz)
            .map(|h| h + FLOOR_LIFT_MM),
    );
    levels.sort_by(|a, b| b.total_cmp(a));
    levels.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
    // Levels on the available cores, kept in order.
    let per_level: Vec<Vec<Vec<[f64; 3]>>> = levels
        .par_iter()
        .map(|&level| level_contours(cl, grid, level))
        .collect();
    per_level.into_iter().flatten().collect()
}

/// How far above a flat floor its wall-foot contour runs, mm.
pub const FLOOR_LIFT_MM: f64 = 0.002;

/// Heights (to 1 µm) at which at least 16 grid nodes lie level with all
/// four neighbours: the flat floors and tops of the surface.
fn flat_heights(grid: &ClGrid) -> Vec<f64> {
    let (nx, ny) = (grid.xs.len(), grid.ys.len());
    let mut count: HashMap<i64, usize> = HashMap::new();
    for j in 1..ny.saturating_sub(1) {
        for i in 1..nx.saturating_sub(1) {
            let z = grid.at(i, j);
            let level = [
                grid.at(i - 1, j),
                grid.at(i + 1, j),
                grid.at(i, j - 1),
                grid.at(i, j + 1),
            ]
            .iter()
            .all(|&w| (w - z).abs() < 1e-6);
            if level {
                *count.entry((z * 1e3).round() as i64).or_default() += 1;
            }
        }
    }
    let mut out: Vec<f64> = count
        .into_iter()
        .filter(|&(_, n)| n >= 16)
        .map(|(k, _)| k as f64 * 1e-3)
        .collect();
    out.sort_by(f64::total_cmp);
    out
}

/// Edge key: horizontal edge (i, j)-(i+1, j) is 2 (j nx + i), vertical
/// (i, j)-(i, j+1) is 2 (j nx + i) + 1.
fn level_contours(cl: &ClSurface, grid: &ClGrid, level: f64) -> Vec<Vec<[f64; 3]>> {
    let nx = grid.xs.len();
    let ny = grid.ys.len();
    let mut segments: Vec<(usize, usize)> = Vec::new();
    let mut points: HashMap<usize, [f64; 3]> = HashMap::new();
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let c = [
                grid.at(i, j),
                grid.at(i + 1, j),
                grid.at(i + 1, j + 1),
                grid.at(i, j + 1),
            ];
            let above: Vec<bool> = c.iter().map(|&z| z > level).collect();
            let n_above = above.iter().filter(|&&a| a).count();
            if n_above == 0 || n_above == 4 {
                continue;
            }
            let (hx, hy) = (grid.xs[i + 1] - grid.xs[i], grid.ys[j + 1] - grid.ys[j]);
            let gx = 0.5 * ((c[1] - c[0]) + (c[2] - c[3])) / hx;
            let gy = 0.5 * ((c[3] - c[0]) + (c[2] - c[1])) / hy;
            if gx * gx + gy * gy <= 1.0 {
                continue; // shallow: the raster covers it
            }
            // Cell edges in order: bottom, right, top, left.
            let edges = [
                2 * (j * nx + i),
                2 * (j * nx + i + 1) + 1,
                2 * ((j + 1) * nx + i),
                2 * (j * nx + i) + 1,
            ];
            let crossed: Vec<usize> = (0..4).filter(|&e| above[e] != above[(e + 1) % 4]).collect();
            let pairs: Vec<(usize, usize)> = if crossed.len() == 2 {
                vec![(crossed[0], crossed[1])]
            } else {
                // Saddle: pair by the centre's side.
                let centre = 0.25 * c.iter().sum::<f64>() > level;
                if centre == above[0] {
                    vec![(0, 1), (2, 3)]
                } else {
                    vec![(3, 0), (1, 2)]
                }
            };
            let corner = |k: usize| -> [f64; 2] {
                match k {
                    0 => [grid.xs[i], grid.ys[j]],
                    1 => [grid.xs[i + 1], grid.ys[j]],
                    2 => [grid.xs[i + 1], grid.ys[j + 1]],
                    _ => [grid.xs[i], grid.ys[j + 1]],
                }
            };
            for &e in &crossed {
                points
                    .entry(edges[e])
                    .or_insert_with(|| crossing(cl, corner(e), corner((e + 1) % 4), c[e], level));
            }
            for (a, b) in pairs {
                segments.push((edges[a], edges[b]));
            }
        }
    }
    chain(&segments, &points)
}

/// Joins segments sharing an edge key into polylines.
fn chain(segments: &[(usize, usize)], points: &HashMap<usize, [f64; 3]>) -> Vec<Vec<[f64; 3]>> {
    let mut by_key: HashMap<usize, Vec<usize>> = HashMap::new();
    for (s, &(a, b)) in segments.iter().enumerate() {
        by_key.entry(a).or_default().push(s);
        by_key.entry(b).or_default().push(s);
    }
    let mut used = vec![false; segments.len()];
    let mut out = Vec::new();
    for s0 in 0..segments.len() {
        if used[s0] {
            continue;
        }
        // Walk back to an open end (or round a loop), then forward.
        let mut start_key = segments[s0].0;
        let mut s = s0;
        let mut guard = 0;
        loop {
            let next = by_key[&start_key].iter().copied().find(|&t| t != s);
            match next {
                Some(t) if t != s0 && guard < segments.len() => {
                    let (a, b) = segments[t];
                    start_key = if a == start_key { b } else { a };
                    s = t;
                    guard += 1;
                }
                _ => break,
            }
        }
        let mut line = vec![points[&start_key]];
        let mut key = start_key;
        let mut cur = Some(s);
        while let Some(t) = cur {
            if used[t] {
                break;
            }
            used[t] = true;
            let (a, b) = segments[t];
            key = if a == key { b } else { a };
            line.push(points[&key]);
            cur = by_key[&key].iter().copied().find(|&u| !used[u]);
        }
        out.push(line);
    }
    out
}
