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

use super::height_grid::HeightGrid;
use super::path::ClSurface;
use super::roughing::spaced;
use rayon::prelude::*;
use std::collections::{HashMap, HashSet};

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
    /// The nodes of a grid of exact cutter-location heights at its cell
    /// centres (a reach's `cl`: the same heights, not sampled again).
    pub fn from_cell_centres(cl: &HeightGrid) -> ClGrid {
        ClGrid {
            xs: (0..cl.nx).map(|i| cl.xy(i, 0).0).collect(),
            ys: (0..cl.ny).map(|j| cl.xy(0, j).1).collect(),
            z: cl.z.clone(),
        }
    }

    fn at(&self, i: usize, j: usize) -> f64 {
        self.z[j * self.xs.len() + i]
    }
}

/// The heights found on one edge, by the midpoint's (x, y) bits.
type Memo = HashMap<[u64; 2], f64, std::hash::BuildHasherDefault<BitsHasher>>;

/// A hasher for a few keys of float bits, looked up millions of times:
/// a multiply-rotate mix (the scheme of rustc's FxHash), where the
/// standard SipHash, built against hostile keys, was a fiftieth of the
/// toolpath stage. Only lookups read the map, so its order matters not.
#[derive(Default)]
struct BitsHasher(u64);

impl std::hash::Hasher for BitsHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(word));
        }
    }

    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }

    fn finish(&self) -> u64 {
        self.0
    }
}

/// Point on the edge from a to b (heights za ≤ level < zb or the reverse)
/// where the tool at `level` just clears the surface.
///
/// `memo` holds the heights already found on this edge: the bisection's
/// midpoints are the nodes of one binary tree over the edge whatever the
/// level (a midpoint is the same sum of the same two ends either way
/// round), so the levels crossing one edge (a cliff of the cutter-location
/// surface is crossed by all of them) share its evaluations, and each
/// level's point is the one it would find alone.
fn crossing(
    cl: &ClSurface,
    a: [f64; 2],
    b: [f64; 2],
    za: f64,
    level: f64,
    memo: &mut Memo,
) -> [f64; 3] {
    // Keep `safe` at a height not above the level.
    let (mut safe, mut over) = if za <= level { (a, b) } else { (b, a) };
    while ((over[0] - safe[0]).powi(2) + (over[1] - safe[1]).powi(2)).sqrt() > BISECTION_MM {
        let m = [0.5 * (safe[0] + over[0]), 0.5 * (safe[1] + over[1])];
        let z = *memo
            .entry([m[0].to_bits(), m[1].to_bits()])
            .or_insert_with(|| cl.z(m[0], m[1]));
        if z <= level {
            safe = m;
        } else {
            over = m;
        }
    }
    [safe[0], safe[1], level]
}

/// Levels crossing one grid edge from which it is taken for a cliff.
const CLIFF_LEVELS: usize = 3;

/// [`crossing`] by bracketed interpolation: each round estimates the
/// crossing from the bracket's end heights and evaluates a point just
/// short of it and one just past (half a [`BISECTION_MM`] apart), which
/// closes the bracket in one round where the surface is near linear; a
/// round that does not halve the bracket is followed by a bisection
/// step, so a kink costs no more than bisection. The point returned is,
/// like [`crossing`]'s, on the side where the tool clears the level and
/// within [`BISECTION_MM`] of the crossing.
fn interpolated_crossing(
    cl: &ClSurface,
    (a, za): ([f64; 2], f64),
    (b, zb): ([f64; 2], f64),
    level: f64,
) -> [f64; 3] {
    let ((mut safe, mut z_safe), (mut over, mut z_over)) = if za <= level {
        ((a, za), (b, zb))
    } else {
        ((b, zb), (a, za))
    };
    let at =
        |p: [f64; 2], q: [f64; 2], t: f64| [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
    let width = |p: [f64; 2], q: [f64; 2]| ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt();
    let mut bisect = false;
    loop {
        let w = width(safe, over);
        if w <= BISECTION_MM {
            return [safe[0], safe[1], level];
        }
        let t = (level - z_safe) / (z_over - z_safe);
        let probes: Vec<[f64; 2]> = if bisect || !t.is_finite() {
            vec![at(safe, over, 0.5)]
        } else {
            let h = 0.25 * BISECTION_MM / w;
            [t - h, t + h]
                .into_iter()
                .filter(|&u| u > 0.0 && u < 1.0)
                .map(|u| at(safe, over, u))
                .collect()
        };
        let probes = if probes.is_empty() {
            vec![at(safe, over, 0.5)]
        } else {
            probes
        };
        for m in probes {
            // Probes run from the safe end: once one lands over the
            // level, the next lies past the new bracket.
            if width(safe, m) >= width(safe, over) {
                break;
            }
            let z = cl.z(m[0], m[1]);
            if z <= level {
                (safe, z_safe) = (m, z);
            } else {
                (over, z_over) = (m, z);
                break;
            }
        }
        bisect = width(safe, over) > 0.5 * w;
    }
}

/// The waterline polylines at levels spaced at most `dz` between the
/// grid's lowest and highest heights.
///
/// With `kept`, the caller keeps only the points of the polylines that lie
/// in `kept`'s cells (and the points a mask inserts along their moves):
/// a crossing is then placed exactly only on the edges of the grid cells
/// that can hold such a point, elsewhere at its edge's midpoint. The
/// polylines are chained as before and every point that can be kept is
/// the exact one, so what is kept is the same as without `kept`.
pub fn waterlines(
    cl: &ClSurface,
    grid: &ClGrid,
    dz: f64,
    kept: Option<(&HeightGrid, &[bool])>,
) -> Vec<Vec<[f64; 3]>> {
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
    let steep = steep_cells(grid);
    let exact = kept.map(|(g, m)| cells_near(grid, g, m));
    let exact = exact.as_deref();
    // Levels on the available cores, kept in order: the segments of each
    // and the crossings it needs; then the crossings edge by edge, each
    // edge's levels together; then each level's polylines.
    let cells: Vec<LevelCells> = levels
        .par_iter()
        .map(|&level| level_cells(grid, &steep, exact, level))
        .collect();
    let mut wanted: Vec<(usize, usize, usize)> = Vec::new();
    for (l, c) in cells.iter().enumerate() {
        for (k, x) in c.crossings.iter().enumerate() {
            if x.exact {
                wanted.push((x.edge, l, k));
            }
        }
    }
    wanted.sort_unstable();
    let mut groups: Vec<&[(usize, usize, usize)]> = Vec::new();
    let mut rest = wanted.as_slice();
    while let Some(&(edge, _, _)) = rest.first() {
        let n = rest.iter().take_while(|w| w.0 == edge).count();
        let (g, r) = rest.split_at(n);
        groups.push(g);
        rest = r;
    }
    let placed: Vec<Vec<(usize, usize, [f64; 3])>> = groups
        .par_iter()
        .map(|g| {
            let mut memo = Memo::default();
            // An edge crossed by many levels is a cliff of the surface
            // (a ball stepping off a wall's top): its levels share one
            // memoised bisection. One or two levels on a slope converge
            // faster by interpolation.
            let cliff = g.len() >= CLIFF_LEVELS;
            g.iter()
                .map(|&(_, l, k)| {
                    let x = &cells[l].crossings[k];
                    let p = if cliff {
                        crossing(cl, x.a, x.b, x.za, levels[l], &mut memo)
                    } else {
                        interpolated_crossing(cl, (x.a, x.za), (x.b, x.zb), levels[l])
                    };
                    (l, k, p)
                })
                .collect()
        })
        .collect();
    let mut points: Vec<Vec<[f64; 3]>> = cells
        .iter()
        .zip(&levels)
        .map(|(c, &level)| {
            c.crossings
                .iter()
                .map(|x| {
                    // No point near this edge is kept.
                    [0.5 * (x.a[0] + x.b[0]), 0.5 * (x.a[1] + x.b[1]), level]
                })
                .collect()
        })
        .collect();
    for (l, k, p) in placed.into_iter().flatten() {
        points[l][k] = p;
    }
    let per_level: Vec<Vec<Vec<[f64; 3]>>> = cells
        .par_iter()
        .zip(points.par_iter())
        .map(|(c, pts)| {
            let by_edge: HashMap<usize, [f64; 3]> = c
                .crossings
                .iter()
                .zip(pts)
                .map(|(x, &p)| (x.edge, p))
                .collect();
            chain(&c.segments, &by_edge)
        })
        .collect();
    per_level.into_iter().flatten().collect()
}

/// One crossing a level needs: on grid edge `edge`, from node `a` (height
/// `za`) to node `b` (height `zb`); placed exactly when `exact`.
struct Crossing {
    edge: usize,
    a: [f64; 2],
    b: [f64; 2],
    za: f64,
    zb: f64,
    exact: bool,
}

/// The segments of one level (pairs of edge keys) and the crossings on
/// their edges, each edge once.
struct LevelCells {
    segments: Vec<(usize, usize)>,
    crossings: Vec<Crossing>,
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

/// The grid cells whose surface slope exceeds 1 (45°), row-major: the
/// raster covers the shallower ones, so no level keeps a segment there.
/// Each with its corner heights (bottom-left, bottom-right, top-right,
/// top-left).
fn steep_cells(grid: &ClGrid) -> Vec<(usize, usize, [f64; 4])> {
    let (nx, ny) = (grid.xs.len(), grid.ys.len());
    let mut out = Vec::new();
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let c = [
                grid.at(i, j),
                grid.at(i + 1, j),
                grid.at(i + 1, j + 1),
                grid.at(i, j + 1),
            ];
            let (hx, hy) = (grid.xs[i + 1] - grid.xs[i], grid.ys[j + 1] - grid.ys[j]);
            let gx = 0.5 * ((c[1] - c[0]) + (c[2] - c[3])) / hx;
            let gy = 0.5 * ((c[3] - c[0]) + (c[2] - c[1])) / hy;
            if gx * gx + gy * gy <= 1.0 {
                continue; // shallow: the raster covers it
            }
            out.push((i, j, c));
        }
    }
    out
}

/// Per grid cell (row-major, `nx − 1` by `ny − 1`): can a point inside it
/// fall in one of `mask`'s cells (of `g`)? A point takes its nearest mask cell, and
/// rounding is monotone, so the cells a grid cell's points can take span
/// the rounded indices of its corners.
fn cells_near(grid: &ClGrid, g: &HeightGrid, mask: &[bool]) -> Vec<bool> {
    let index = |v: f64, v0: f64, n: usize| {
        ((v - v0) / g.cell_mm).round().clamp(0.0, n as f64 - 1.0) as usize
    };
    // Prefix sums of the mask: any cell in a rectangle in O(1).
    let w = g.nx + 1;
    let mut sum = vec![0u32; w * (g.ny + 1)];
    for j in 0..g.ny {
        for i in 0..g.nx {
            sum[(j + 1) * w + i + 1] = sum[j * w + i + 1] + sum[(j + 1) * w + i] - sum[j * w + i]
                + u32::from(mask[j * g.nx + i]);
        }
    }
    let (nx, ny) = (grid.xs.len(), grid.ys.len());
    let mut out = Vec::with_capacity((nx - 1) * (ny - 1));
    for j in 0..ny - 1 {
        let (j0, j1) = (
            index(grid.ys[j], g.y0, g.ny),
            index(grid.ys[j + 1], g.y0, g.ny),
        );
        for i in 0..nx - 1 {
            let (i0, i1) = (
                index(grid.xs[i], g.x0, g.nx),
                index(grid.xs[i + 1], g.x0, g.nx),
            );
            let n = sum[(j1 + 1) * w + i1 + 1] + sum[j0 * w + i0]
                - sum[j0 * w + i1 + 1]
                - sum[(j1 + 1) * w + i0];
            out.push(n > 0);
        }
    }
    out
}

/// The segments of one level over the steep cells. Edge key: horizontal
/// edge (i, j)-(i+1, j) is 2 (j nx + i), vertical (i, j)-(i, j+1) is
/// 2 (j nx + i) + 1. With `exact` (per grid cell), a crossing is bisected
/// only on an edge of a marked cell.
fn level_cells(
    grid: &ClGrid,
    steep: &[(usize, usize, [f64; 4])],
    exact: Option<&[bool]>,
    level: f64,
) -> LevelCells {
    let nx = grid.xs.len();
    let ny = grid.ys.len();
    let marked =
        |i: usize, j: usize| i < nx - 1 && j < ny - 1 && exact.is_none_or(|m| m[j * (nx - 1) + i]);
    let mut segments: Vec<(usize, usize)> = Vec::new();
    let mut crossings: Vec<Crossing> = Vec::new();
    let mut seen: HashSet<usize> = HashSet::new();
    for &(i, j, c) in steep {
        let above = c.map(|z| z > level);
        let n_above = above.iter().filter(|&&a| a).count();
        if n_above == 0 || n_above == 4 {
            continue;
        }
        // Cell edges in order: bottom, right, top, left.
        let edges = [
            2 * (j * nx + i),
            2 * (j * nx + i + 1) + 1,
            2 * ((j + 1) * nx + i),
            2 * (j * nx + i) + 1,
        ];
        // The cell on the other side of each edge (wrapping below 0 to a
        // cell that is not on the grid).
        let other = [
            (i, j.wrapping_sub(1)),
            (i + 1, j),
            (i, j + 1),
            (i.wrapping_sub(1), j),
        ];
        let mut crossed = [0usize; 4];
        let mut n_crossed = 0;
        for e in 0..4 {
            if above[e] != above[(e + 1) % 4] {
                crossed[n_crossed] = e;
                n_crossed += 1;
            }
        }
        let crossed = &crossed[..n_crossed];
        let pairs: &[(usize, usize)] = if crossed.len() == 2 {
            &[(crossed[0], crossed[1])]
        } else {
            // Saddle: pair by the centre's side.
            let centre = 0.25 * c.iter().sum::<f64>() > level;
            if centre == above[0] {
                &[(0, 1), (2, 3)]
            } else {
                &[(3, 0), (1, 2)]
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
        for &e in crossed {
            if seen.insert(edges[e]) {
                crossings.push(Crossing {
                    edge: edges[e],
                    a: corner(e),
                    b: corner((e + 1) % 4),
                    za: c[e],
                    zb: c[(e + 1) % 4],
                    exact: marked(i, j) || marked(other[e].0, other[e].1),
                });
            }
        }
        for &(a, b) in pairs {
            segments.push((edges[a], edges[b]));
        }
    }
    LevelCells {
        segments,
        crossings,
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::cuboid;
    use crate::toolpath::drop_cutter::DropCutter;
    use crate::toolpath::CutterShape;
    use nalgebra::Point3;

    /// Beside a 10 mm block whose top is at z = 0, a 1 mm ball's tip runs
    /// down the arc round the top edge, z = √(1 − (x − 10)²) − 1, and at
    /// x = 11 drops to the floor at −5: a slope, then a cliff.
    #[test]
    fn interpolation_places_a_crossing_as_bisection_does_on_a_slope_and_a_cliff() {
        let block = cuboid(Point3::new(0.0, 0.0, -5.0), Point3::new(10.0, 10.0, 0.0)).unwrap();
        let dc = DropCutter::new(&block, CutterShape::Ball, 1.0);
        let cl = ClSurface {
            dc: &dc,
            floor_z: -5.0,
            offset_z: 0.0,
            within: None,
        };
        let (a, b) = ([10.5, 5.0], [11.5, 5.0]);
        let (za, zb) = (cl.z(a[0], a[1]), cl.z(b[0], b[1]));
        for (level, exact_x) in [(-0.5, 10.0 + 0.75f64.sqrt()), (-3.0, 11.0)] {
            for (from, to) in [((a, za), (b, zb)), ((b, zb), (a, za))] {
                let p = interpolated_crossing(&cl, from, to, level);
                let q = crossing(&cl, from.0, to.0, from.1, level, &mut Memo::default());
                for r in [p, q] {
                    assert!(cl.z(r[0], r[1]) <= level, "{r:?} above {level}");
                    assert!(r[0] >= exact_x - 1e-9, "{r:?} short of {exact_x}");
                    assert!(r[0] - exact_x <= BISECTION_MM, "{r:?} past {exact_x}");
                    assert_eq!((r[1], r[2]), (5.0, level));
                }
            }
        }
    }
}
