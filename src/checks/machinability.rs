//! Machinability preview: where a vertical cutter cannot reach in the
//! cavity of each stage-1 mold half.
//!
//! Each half is seen as a height field over a grid in the parting plane:
//! the +pull half's mold surface is the part's upper envelope (its top
//! faces; the parting plane outside the part), machined with the half
//! turned over, the −pull half's is the lower envelope. The cutter of
//! radius R is simulated on the grid as in 3-axis CAM "rest machining":
//! a tool centred at q descends until it rests on the material,
//! `T(q) = max over |d| ≤ R of (G(q+d) + b(d))`, and the machined surface
//! at p is the lowest tool surface covering it, `M(p) = min over |p−q| ≤ R
//! of (T(q) − b(p−q))`, with `b = 0` for a flat end mill and
//! `b = √(R² − d²)` (then `T` is the ball centre) for a ball end mill. A
//! cell is too narrow when both tools leave more than [`LEFT_TOLERANCE_MM`]
//! of material there (flat mills reach floor corners, ball mills curved
//! troughs), too deep when it lies more than the cutter's flute length
//! below the highest point of the half.
//!
//! The grid (default 0.2 mm) sets the resolution: the cutter is fitted one
//! cell under its radius and cuts one cell over it, so the grid errs
//! towards reachable (a slot or corner within a cell or two of the cutter
//! size passes; a sharp corner's sliver is found smaller than it is); wall thickness against the cutter is checked
//! exactly by [`super::walls`].

use super::{Bound, CheckOptions, CheckResult};
use crate::geometry::{for_each_crossing, ColumnGrid, Mesh};
use crate::parts::{Part, PartKind};
use nalgebra::{Point3, Rotation3, Vector3};
use serde::Serialize;

/// Material a cutter may leave before a cell counts as unreached, mm: the
/// 0.05 mm repeatability of a hobby mill (see geometry::CHORD_TOLERANCE_MM).
pub const LEFT_TOLERANCE_MM: f64 = 0.05;

/// A material height field over a grid, mm.
#[derive(Debug, Clone)]
pub struct HeightField {
    /// x of cell (0, 0)'s centre.
    pub x0: f64,
    /// y of cell (0, 0)'s centre.
    pub y0: f64,
    /// Cell size.
    pub cell: f64,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Material top at each cell, row-major (y rows of x cells).
    pub height: Vec<f64>,
}

/// Which mold half.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MoldHalf {
    /// The half on the +pull side (machined turned over).
    Top,
    /// The half on the −pull side.
    Bottom,
}

/// The mold-surface height field of one half of `mesh` (in a frame where
/// the pull is +z, the parting plane at `plane_z`), machining frame
/// upwards, with a margin of `margin` mm around the part.
pub fn mold_height_field(
    mesh: &Mesh,
    plane_z: f64,
    half: MoldHalf,
    cell: f64,
    margin: f64,
) -> HeightField {
    let b = mesh.aabb().expect("a part mesh is not empty");
    let (x0, y0) = (b.min.x - margin, b.min.y - margin);
    let nx = ((b.max.x - b.min.x + 2.0 * margin) / cell).ceil() as usize + 1;
    let ny = ((b.max.y - b.min.y + 2.0 * margin) / cell).ceil() as usize + 1;
    let mut top = vec![f64::NEG_INFINITY; nx * ny];
    let mut bot = vec![f64::INFINITY; nx * ny];
    let grid = ColumnGrid {
        x0,
        y0,
        cell,
        nx,
        ny,
    };
    // A line through an edge counts on both faces (1e-9 of slack), so no
    // column slips between two facets.
    for_each_crossing(mesh, &grid, 1e-9, |k, z, _| {
        top[k] = top[k].max(z);
        bot[k] = bot[k].min(z);
    });
    let height = (0..nx * ny)
        .map(|k| {
            let covered = top[k].is_finite();
            match half {
                // Turned over: the material below the part's top surface
                // becomes material below -z.
                MoldHalf::Top => -(if covered { top[k] } else { plane_z }),
                MoldHalf::Bottom => {
                    if covered {
                        bot[k]
                    } else {
                        plane_z
                    }
                }
            }
        })
        .collect();
    HeightField {
        x0,
        y0,
        cell,
        nx,
        ny,
        height,
    }
}

/// Per cell: material the better of a flat and a ball end mill leaves,
/// mm. Tool positions are tested with radius `r_fit` (the tool fits where
/// no material within `r_fit` is above it) and cut with radius `r_cover`;
/// `r_fit < r_cover` makes the grid err towards reachable.
pub fn rest_material(hf: &HeightField, r_fit: f64, r_cover: f64) -> Vec<f64> {
    let (flat, ball) = rest_material_by_shape(hf, r_fit, r_cover);
    flat.iter().zip(&ball).map(|(f, b)| f.min(*b)).collect()
}

/// Per cell: material a flat end mill leaves and material a ball end mill
/// of the same radius leaves, mm (as [`rest_material`]).
///
/// Both passes go over the disc a row pair (`dj = ±d`) at a time, nearest
/// first. Each grid row's extreme over the row's span (`|di| <= w`) comes
/// from one sliding-window pass (`row_window`, O(1) per cell), which
/// gives the flat end mill exactly and bounds the ball's row: a row whose
/// bound cannot beat the cell's value so far is skipped, the others are
/// scanned cell by cell. The result is exactly the direct definition's
/// (floating-point rounding is monotone, so the bounds hold as computed).
pub fn rest_material_by_shape(hf: &HeightField, r_fit: f64, r_cover: f64) -> (Vec<f64>, Vec<f64>) {
    let fit = DiscRows::new(r_fit, hf.cell);
    let cover = DiscRows::new(r_cover, hf.cell);
    let g = &hf.height;
    // Where the material is level over a square window, the tools rest on
    // it and leave nothing: skip the disc loops there (most of a mold).
    let level_k = level_over_square(hf, fit.k);
    let level_2k = level_over_square(hf, fit.k + cover.k);
    let mut flat_t = vec![f64::NEG_INFINITY; g.len()];
    let mut ball_c = vec![f64::NEG_INFINITY; g.len()];
    for idx in 0..g.len() {
        if level_k[idx] {
            flat_t[idx] = g[idx];
            ball_c[idx] = g[idx] + r_fit;
        }
    }
    // The tool tip over each cell: the highest material under the disc
    // (flat) and the ball centre resting on it.
    fit.pass(hf, g, g, &level_k, Extreme::Max, |idx, flat, ball| {
        flat_t[idx] = flat_t[idx].max(flat);
        let bound = ball(ball_c[idx]);
        ball_c[idx] = ball_c[idx].max(bound);
    });
    let mut left_flat = vec![0.0; g.len()];
    let mut left_ball = vec![0.0; g.len()];
    let mut flat_cut = vec![f64::INFINITY; g.len()];
    let mut ball_cut = vec![f64::INFINITY; g.len()];
    // What the tool cuts down to: the lowest tip over the cover disc.
    cover.pass(
        hf,
        &flat_t,
        &ball_c,
        &level_2k,
        Extreme::Min,
        |idx, flat, ball| {
            flat_cut[idx] = flat_cut[idx].min(flat);
            let bound = ball(ball_cut[idx]);
            ball_cut[idx] = ball_cut[idx].min(bound);
        },
    );
    for idx in 0..g.len() {
        if !level_2k[idx] {
            left_flat[idx] = (flat_cut[idx] - g[idx]).max(0.0);
            left_ball[idx] = (ball_cut[idx] - g[idx]).max(0.0);
        }
    }
    (left_flat, left_ball)
}

/// Which extreme a pass over the disc takes.
#[derive(Clone, Copy, PartialEq)]
enum Extreme {
    Max,
    Min,
}

/// A disc of grid cells (every offset `(di, dj)` whose centre lies within
/// `r`), stored as one row `|di| <= w` per `dj`, with the ball end mill's
/// height `sqrt(r² - d²)` at each offset.
struct DiscRows {
    /// Half-width in cells along y (and the widest row's along x).
    k: usize,
    /// Per `dj` from `-k` to `k`: the row's half-width `w` and its bumps
    /// for `di` from `-w` to `w`.
    rows: Vec<(usize, Vec<f64>)>,
}

impl DiscRows {
    fn new(r: f64, cell: f64) -> DiscRows {
        let k = (r / cell).floor().max(0.0) as i64;
        let rows = (-k..=k)
            .map(|dj| {
                let inside = |di: i64| ((di * di + dj * dj) as f64) * cell * cell <= r * r;
                let w = (0..=k).take_while(|&di| inside(di)).last().unwrap_or(0);
                let bumps = (-w..=w)
                    .map(|di| (r * r - ((di * di + dj * dj) as f64) * cell * cell).sqrt())
                    .collect();
                (w as usize, bumps)
            })
            .collect();
        DiscRows {
            k: k as usize,
            rows,
        }
    }

    /// One pass over the disc (see [`rest_material_by_shape`]): for each
    /// cell not `skip`ped and each row pair, `visit(idx, flat, ball)` with
    /// the row's flat extreme of `flat` and a function that, given the
    /// cell's ball value so far, returns the row's ball extreme of `ball`
    /// (`max(h + bump)` or `min(h - bump)`), or that value when the row's
    /// bound says it cannot beat it.
    fn pass(
        &self,
        hf: &HeightField,
        flat: &[f64],
        ball: &[f64],
        skip: &[bool],
        extreme: Extreme,
        mut visit: impl FnMut(usize, f64, &dyn Fn(f64) -> f64),
    ) {
        let (nx, ny) = (hf.nx, hf.ny);
        let (mut flat_win, mut ball_win) = (Vec::new(), Vec::new());
        let mut last_w = None;
        for d in 0..=self.k {
            let (w, bumps) = &self.rows[self.k + d];
            if last_w != Some(*w) {
                row_window(flat, nx, *w, extreme, &mut flat_win);
                if !std::ptr::eq(flat, ball) {
                    row_window(ball, nx, *w, extreme, &mut ball_win);
                }
                last_w = Some(*w);
            }
            let ball_win: &[f64] = if std::ptr::eq(flat, ball) {
                &flat_win
            } else {
                &ball_win
            };
            let bump0 = bumps[*w];
            for j in 0..ny {
                let rows = [j + d, j.wrapping_sub(d)];
                for jj in rows.iter().take(if d == 0 { 1 } else { 2 }).copied() {
                    if jj >= ny {
                        continue;
                    }
                    for i in 0..nx {
                        let idx = j * nx + i;
                        if skip[idx] {
                            continue;
                        }
                        let q = jj * nx + i;
                        let row_ball = |so_far: f64| -> f64 {
                            let lo = i.saturating_sub(*w);
                            let hi = (i + w).min(nx - 1);
                            let from = lo + w - i;
                            let cells = &ball[jj * nx + lo..=jj * nx + hi];
                            let bs = &bumps[from..from + cells.len()];
                            match extreme {
                                Extreme::Max => {
                                    if ball_win[q] + bump0 <= so_far {
                                        return so_far;
                                    }
                                    cells.iter().zip(bs).fold(so_far, |b, (h, u)| b.max(h + u))
                                }
                                Extreme::Min => {
                                    if ball_win[q] - bump0 >= so_far {
                                        return so_far;
                                    }
                                    cells.iter().zip(bs).fold(so_far, |b, (h, u)| b.min(h - u))
                                }
                            }
                        };
                        visit(idx, flat_win[q], &row_ball);
                    }
                }
            }
        }
    }
}

/// Per cell of each grid row (rows of `nx` in `values`): the extreme of the
/// cells `|di| <= w` along the row, clipped at its ends, into `out`. Van
/// Herk / Gil-Werman: the row padded by `w` neutral cells each side, split
/// into blocks of the window's length, with running extremes forward and
/// backward in each block; a window then spans at most two blocks.
fn row_window(values: &[f64], nx: usize, w: usize, extreme: Extreme, out: &mut Vec<f64>) {
    let (pad, pick): (f64, fn(f64, f64) -> f64) = match extreme {
        Extreme::Max => (f64::NEG_INFINITY, f64::max),
        Extreme::Min => (f64::INFINITY, f64::min),
    };
    let len = 2 * w + 1;
    let padded_len = nx + 2 * w;
    let mut row = vec![pad; padded_len];
    let (mut fwd, mut bwd) = (vec![pad; padded_len], vec![pad; padded_len]);
    out.clear();
    out.resize(values.len(), pad);
    for (src, dst) in values.chunks(nx).zip(out.chunks_mut(nx)) {
        row[w..w + nx].copy_from_slice(src);
        for x in 0..padded_len {
            fwd[x] = if x % len == 0 {
                row[x]
            } else {
                pick(fwd[x - 1], row[x])
            };
        }
        for x in (0..padded_len).rev() {
            let block_end = x % len == len - 1 || x == padded_len - 1;
            bwd[x] = if block_end {
                row[x]
            } else {
                pick(bwd[x + 1], row[x])
            };
        }
        for (i, o) in dst.iter_mut().enumerate() {
            // Window on the padded row: [i, i + 2w].
            *o = pick(bwd[i], fwd[i + 2 * w]);
        }
    }
}

/// Per cell: true when every cell within `k` cells along x and y (the
/// square window, clipped at the grid edge) has the same height.
fn level_over_square(hf: &HeightField, k: usize) -> Vec<bool> {
    let (nx, ny) = (hf.nx, hf.ny);
    let g = &hf.height;
    // A window holding two heights holds two neighbouring cells that
    // differ; mark every cell that differs from a 4-neighbour and count the
    // marks in each window with a summed-area table. (A mark caused by a
    // neighbour outside the window only makes the window look uneven:
    // slower, never wrong.)
    let rough = |i: usize, j: usize| {
        let h = g[j * nx + i];
        (i > 0 && g[j * nx + i - 1] != h)
            || (i + 1 < nx && g[j * nx + i + 1] != h)
            || (j > 0 && g[(j - 1) * nx + i] != h)
            || (j + 1 < ny && g[(j + 1) * nx + i] != h)
    };
    let w = nx + 1;
    let mut sat = vec![0u32; w * (ny + 1)];
    for j in 0..ny {
        for i in 0..nx {
            sat[(j + 1) * w + i + 1] =
                rough(i, j) as u32 + sat[j * w + i + 1] + sat[(j + 1) * w + i] - sat[j * w + i];
        }
    }
    let mut out = vec![false; g.len()];
    for j in 0..ny {
        let (j0, j1) = (j.saturating_sub(k), (j + k).min(ny - 1) + 1);
        for i in 0..nx {
            let (i0, i1) = (i.saturating_sub(k), (i + k).min(nx - 1) + 1);
            let count = sat[j1 * w + i1] + sat[j0 * w + i0] - sat[j0 * w + i1] - sat[j1 * w + i0];
            out[j * nx + i] = count == 0;
        }
    }
    out
}

/// A connected set of cells the cutter cannot reach.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnreachableRegion {
    /// `too_narrow` or `too_deep` (no cutter reaches it), or
    /// `smaller_cutter` (the largest cutter does not, others do).
    pub reason: &'static str,
    /// The cutters that reach every cell of the region (none for
    /// `too_narrow` and `too_deep`).
    pub reached_by: Vec<String>,
    /// Centre in the part frame (x, y), mm.
    pub centroid_mm: [f64; 2],
    /// Smallest corner (x, y), mm.
    pub min_mm: [f64; 2],
    /// Largest corner (x, y), mm.
    pub max_mm: [f64; 2],
    /// Area in the parting plane, mm².
    pub area_mm2: f64,
    /// Largest material left (too narrow) or depth below the half's top
    /// (too deep), mm.
    pub worst_mm: f64,
}

/// One mold half's machinability.
#[derive(Debug, Clone, Serialize)]
pub struct MachinabilityReport {
    /// The part the half molds.
    pub part: PartKind,
    /// Which half.
    pub half: MoldHalf,
    /// Grid cell, mm.
    pub grid_mm: f64,
    /// Largest cutter diameter, mm.
    pub cutter_diameter_mm: f64,
    /// Longest reach of the cutters, mm.
    pub flute_length_mm: f64,
    /// The cutters considered (catalog names).
    pub cutters: Vec<String>,
    /// Deepest point below the half's highest point, mm.
    pub cavity_depth_mm: f64,
    /// Total unreachable area, mm².
    pub unreachable_area_mm2: f64,
    /// The regions.
    pub regions: Vec<UnreachableRegion>,
    /// The check result.
    #[serde(skip)]
    pub result: CheckResult,
}

/// Connected regions (8-neighbour) of cells with the same nonzero class.
fn cell_regions(hf: &HeightField, class: &[u8], worst: &[f64]) -> Vec<UnreachableRegion> {
    let (nx, ny) = (hf.nx, hf.ny);
    let mut seen = vec![false; class.len()];
    let mut out = Vec::new();
    for start in 0..class.len() {
        if class[start] == 0 || seen[start] {
            continue;
        }
        let c = class[start];
        let mut stack = vec![start];
        seen[start] = true;
        let (mut n, mut sx, mut sy, mut w) = (0usize, 0.0, 0.0, 0.0f64);
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        while let Some(k) = stack.pop() {
            let (i, j) = (k % nx, k / nx);
            let (x, y) = (hf.x0 + i as f64 * hf.cell, hf.y0 + j as f64 * hf.cell);
            n += 1;
            sx += x;
            sy += y;
            w = w.max(worst[k]);
            lo = [lo[0].min(x), lo[1].min(y)];
            hi = [hi[0].max(x), hi[1].max(y)];
            for dj in -1i64..=1 {
                for di in -1i64..=1 {
                    let (ii, jj) = (i as i64 + di, j as i64 + dj);
                    if ii < 0 || jj < 0 || ii >= nx as i64 || jj >= ny as i64 {
                        continue;
                    }
                    let q = jj as usize * nx + ii as usize;
                    if !seen[q] && class[q] == c {
                        seen[q] = true;
                        stack.push(q);
                    }
                }
            }
        }
        out.push(UnreachableRegion {
            reason: match c {
                2 => "too_deep",
                3 => "smaller_cutter",
                _ => "too_narrow",
            },
            reached_by: Vec::new(),
            centroid_mm: [sx / n as f64, sy / n as f64],
            min_mm: lo,
            max_mm: hi,
            area_mm2: n as f64 * hf.cell * hf.cell,
            worst_mm: w,
        });
    }
    out
}

/// The unreachable regions of one half of a height field.
pub fn unreachable_regions(
    hf: &HeightField,
    cutter_diameter_mm: f64,
    flute_length_mm: f64,
) -> (f64, Vec<UnreachableRegion>) {
    // Tool centres snap to cell centres, up to 0.71 cell off the ideal
    // one, so the tool is fitted one cell under its radius and cuts one cell
    // over it: the grid never reports a miss the real cutter would not have
    // (a corner rounded to just over the cutter radius, as the casings'
    // are, passes), at the price of finding sharp corners' slivers smaller
    // than they are.
    let r = 0.5 * cutter_diameter_mm;
    let left = rest_material(hf, r - hf.cell, r + hf.cell);
    let top = hf.height.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let depth: Vec<f64> = hf.height.iter().map(|h| top - h).collect();
    let class: Vec<u8> = (0..left.len())
        .map(|k| {
            if depth[k] > flute_length_mm {
                2
            } else if left[k] > LEFT_TOLERANCE_MM {
                1
            } else {
                0
            }
        })
        .collect();
    let worst: Vec<f64> = (0..left.len())
        .map(|k| if class[k] == 2 { depth[k] } else { left[k] })
        .collect();
    let max_depth = depth.iter().copied().fold(0.0, f64::max);
    (max_depth, cell_regions(hf, &class, &worst))
}

/// A cutter as the check sees it.
#[derive(Debug, Clone)]
struct Reach {
    name: String,
    diameter_mm: f64,
    ball: bool,
    reach_mm: f64,
}

/// What the better of a flat and a ball end mill of one diameter and reach
/// cuts on a height field, per cell (the same analysis as the design
/// check, for a surface given directly: a mold piece in a machining frame).
#[derive(Debug, Clone)]
pub struct CutField {
    /// Cut to within [`LEFT_TOLERANCE_MM`] and within the reach.
    pub reached: Vec<bool>,
    /// The lowest height the cutters cut to, mm: the material top where
    /// they reach it; above it by the rest material where neither fits,
    /// and no lower than the reach below the field's top.
    pub floor: Vec<f64>,
    /// Depth of the material top below the field's top, mm.
    pub depth: Vec<f64>,
}

/// The cut of a flat and a ball end mill of `cutter_diameter_mm` reaching
/// `reach_mm` on `hf` (fitted one cell under and cut one cell over, as
/// [`unreachable_regions`]).
pub fn cut_field(hf: &HeightField, cutter_diameter_mm: f64, reach_mm: f64) -> CutField {
    let top = hf.height.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let r = 0.5 * cutter_diameter_mm;
    let (flat, ball) = rest_material_by_shape(hf, r - hf.cell, r + hf.cell);
    let depth: Vec<f64> = hf.height.iter().map(|h| top - h).collect();
    let reached = (0..depth.len())
        .map(|k| flat[k].min(ball[k]) <= LEFT_TOLERANCE_MM && depth[k] <= reach_mm)
        .collect();
    let floor = (0..depth.len())
        .map(|k| (hf.height[k] + flat[k].min(ball[k])).max(top - reach_mm))
        .collect();
    CutField {
        reached,
        floor,
        depth,
    }
}

/// Per cutter, per cell: does the cutter reach the cell (leaves no more
/// than [`LEFT_TOLERANCE_MM`] and the cell is within its reach)?
fn reached_cells(hf: &HeightField, cutters: &[Reach]) -> (Vec<Vec<bool>>, Vec<f64>) {
    use rayon::prelude::*;
    let top = hf.height.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let depth: Vec<f64> = hf.height.iter().map(|h| top - h).collect();
    // One rest-material pass per distinct diameter gives both shapes (the
    // passes are independent: on rayon's pool, in diameter order).
    let mut diameters: Vec<f64> = Vec::new();
    for c in cutters {
        if !diameters.iter().any(|d| (*d - c.diameter_mm).abs() < 1e-9) {
            diameters.push(c.diameter_mm);
        }
    }
    let by_diameter: Vec<(f64, Vec<f64>, Vec<f64>)> = diameters
        .par_iter()
        .map(|&d| {
            let r = 0.5 * d;
            // Fitted one cell under, cut one cell over (see unreachable_regions).
            let (f, b) = rest_material_by_shape(hf, r - hf.cell, r + hf.cell);
            (d, f, b)
        })
        .collect();
    let mut out = Vec::new();
    for c in cutters {
        let (_, f, b) = by_diameter
            .iter()
            .find(|(d, _, _)| (*d - c.diameter_mm).abs() < 1e-9)
            .expect("computed above");
        let left = if c.ball { b } else { f };
        out.push(
            (0..left.len())
                .map(|k| left[k] <= LEFT_TOLERANCE_MM && depth[k] <= c.reach_mm)
                .collect(),
        );
    }
    (out, depth)
}

/// Checks both stage-1 mold halves of a part against the shop's cutters
/// (`opts.cutters`; with none listed, a flat and a ball of
/// `cutter_diameter_mm` that reach nothing, so every cavity cell fails). Regions the
/// largest cutter misses are listed with the cutters that reach them; the
/// check fails on the area no cutter reaches.
pub fn check_machinability(
    part: &Part,
    cutter_diameter_mm: f64,
    opts: &CheckOptions,
) -> Vec<MachinabilityReport> {
    // Drills bore round holes along their axis; they form no cavity face.
    let mut cutters: Vec<Reach> = opts
        .cutters
        .iter()
        .filter(|c| c.is_end_mill())
        .map(|c| Reach {
            name: c.name.clone(),
            diameter_mm: c.diameter_mm,
            ball: c.shape == "ball",
            reach_mm: c.reach_mm,
        })
        .collect();
    if cutters.is_empty() {
        for ball in [false, true] {
            cutters.push(Reach {
                name: format!(
                    "{cutter_diameter_mm} mm {}",
                    if ball { "ball" } else { "flat" }
                ),
                diameter_mm: cutter_diameter_mm,
                ball,
                reach_mm: 0.0,
            });
        }
    }
    // Largest first (ties: longest reach).
    cutters.sort_by(|a, b| {
        b.diameter_mm
            .total_cmp(&a.diameter_mm)
            .then(b.reach_mm.total_cmp(&a.reach_mm))
            .then(a.name.cmp(&b.name))
    });
    let largest = cutters[0].diameter_mm;
    let longest = cutters.iter().map(|c| c.reach_mm).fold(0.0, f64::max);
    let names: Vec<String> = cutters.iter().map(|c| c.name.clone()).collect();
    // Work in a frame where the pull is +z.
    let pull = part.parting.pull.normalize();
    let rot = Rotation3::rotation_between(&pull, &Vector3::z())
        .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
    let mesh = Mesh::new(
        part.mesh
            .vertices
            .iter()
            .map(|p| rot * p)
            .collect::<Vec<Point3<f64>>>(),
        part.mesh.triangles.clone(),
    );
    let margin = largest + 2.0 * opts.machining_grid_mm;
    // The two halves are independent: on rayon's pool, in half order.
    use rayon::prelude::*;
    [MoldHalf::Top, MoldHalf::Bottom]
        .into_par_iter()
        .map(|half| {
            let hf = mold_height_field(&mesh, part.parting.plane_mm, half, opts.machining_grid_mm, margin);
            let (reached, depth) = reached_cells(&hf, &cutters);
            let largest_ok: Vec<bool> = (0..depth.len()).map(|k| cutters.iter().zip(&reached).any(|(c, r)| c.diameter_mm == largest && r[k])).collect();
            let any_ok: Vec<bool> = (0..depth.len()).map(|k| reached.iter().any(|r| r[k])).collect();
            let class: Vec<u8> = (0..depth.len())
                .map(|k| {
                    if largest_ok[k] {
                        0
                    } else if any_ok[k] {
                        3
                    } else if depth[k] > longest {
                        2
                    } else {
                        1
                    }
                })
                .collect();
            let worst: Vec<f64> = (0..depth.len()).map(|k| depth[k]).collect();
            let mut regions = cell_regions(&hf, &class, &worst);
            // Which cutters reach every cell of each region.
            for r in &mut regions {
                if r.reason != "smaller_cutter" {
                    continue;
                }
                let cells: Vec<usize> = (0..depth.len())
                    .filter(|&k| {
                        let (x, y) = (hf.x0 + (k % hf.nx) as f64 * hf.cell, hf.y0 + (k / hf.nx) as f64 * hf.cell);
                        class[k] == 3 && x >= r.min_mm[0] && x <= r.max_mm[0] && y >= r.min_mm[1] && y <= r.max_mm[1]
                    })
                    .collect();
                r.reached_by = cutters.iter().zip(&reached).filter(|(_, ok)| cells.iter().all(|&k| ok[k])).map(|(c, _)| c.name.clone()).collect();
            }
            let back = rot.inverse();
            for r in &mut regions {
                for v in [&mut r.centroid_mm, &mut r.min_mm, &mut r.max_mm] {
                    let p = back * Point3::new(v[0], v[1], 0.0);
                    *v = [p.x, p.y];
                }
            }
            let none: Vec<&UnreachableRegion> = regions.iter().filter(|r| r.reason != "smaller_cutter").collect();
            let area: f64 = none.iter().map(|r| r.area_mm2).sum();
            let narrow: f64 = none.iter().filter(|r| r.reason == "too_narrow").map(|r| r.area_mm2).sum();
            let smaller: Vec<&UnreachableRegion> = regions.iter().filter(|r| r.reason == "smaller_cutter").collect();
            let mut by: Vec<String> = smaller.iter().flat_map(|r| r.reached_by.iter().cloned()).collect();
            by.sort();
            by.dedup();
            let max_depth = depth.iter().copied().fold(0.0, f64::max);
            let tag = match half {
                MoldHalf::Top => "top",
                MoldHalf::Bottom => "bottom",
            };
            let detail = format!(
                "{} regions no cutter reaches ({narrow:.1} mm2 too narrow, {:.1} mm2 deeper than the longest reach {longest} mm; cavity {max_depth:.1} mm deep){}; {} regions ({:.1} mm2) too tight for the {largest} mm cutters, reached by {}",
                none.len(),
                area - narrow,
                none.iter()
                    .max_by(|a, b| a.area_mm2.total_cmp(&b.area_mm2))
                    .map(|r| format!(", largest {:.1} mm2 {} at ({:.1}, {:.1}) mm", r.area_mm2, r.reason, r.centroid_mm[0], r.centroid_mm[1]))
                    .unwrap_or_default(),
                smaller.len(),
                smaller.iter().map(|r| r.area_mm2).sum::<f64>(),
                if by.is_empty() { "no single cutter each".to_string() } else { by.join(", ") }
            );
            MachinabilityReport {
                part: part.kind,
                half,
                grid_mm: opts.machining_grid_mm,
                cutter_diameter_mm: largest,
                flute_length_mm: longest,
                cutters: names.clone(),
                cavity_depth_mm: max_depth,
                unreachable_area_mm2: area,
                regions,
                result: CheckResult::new(format!("machinability_{}_{tag}", part.kind.file_stem()), area, 0.0, "mm2", Bound::AtMost, detail),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{cuboid, difference, rounded_box, Axis};

    fn field(mesh: &Mesh, half: MoldHalf) -> HeightField {
        mold_height_field(mesh, 0.0, half, 0.1, 4.0)
    }

    /// The rest material by direct definition: every offset of the disc
    /// visited with a bounds test (the form the row spans replace).
    fn rest_by_definition(hf: &HeightField, r_fit: f64, r_cover: f64) -> (Vec<f64>, Vec<f64>) {
        let disc = |r: f64| {
            let k = (r / hf.cell).floor() as i64;
            let mut o = Vec::new();
            for dj in -k..=k {
                for di in -k..=k {
                    let d2 = ((di * di + dj * dj) as f64) * hf.cell * hf.cell;
                    if d2 <= r * r {
                        o.push((di, dj, (r * r - d2).sqrt()));
                    }
                }
            }
            o
        };
        let (nx, ny) = (hf.nx as i64, hf.ny as i64);
        let g = &hf.height;
        let at =
            |i: i64, j: i64| (i >= 0 && j >= 0 && i < nx && j < ny).then(|| (j * nx + i) as usize);
        let mut ft = vec![f64::NEG_INFINITY; g.len()];
        let mut bc = vec![f64::NEG_INFINITY; g.len()];
        for j in 0..ny {
            for i in 0..nx {
                for &(di, dj, bump) in &disc(r_fit) {
                    if let Some(q) = at(i + di, j + dj) {
                        let p = (j * nx + i) as usize;
                        ft[p] = ft[p].max(g[q]);
                        bc[p] = bc[p].max(g[q] + bump);
                    }
                }
            }
        }
        let (mut lf, mut lb) = (vec![0.0; g.len()], vec![0.0; g.len()]);
        for j in 0..ny {
            for i in 0..nx {
                let (mut f, mut b) = (f64::INFINITY, f64::INFINITY);
                for &(di, dj, bump) in &disc(r_cover) {
                    if let Some(q) = at(i + di, j + dj) {
                        f = f.min(ft[q]);
                        b = b.min(bc[q] - bump);
                    }
                }
                let p = (j * nx + i) as usize;
                lf[p] = (f - g[p]).max(0.0);
                lb[p] = (b - g[p]).max(0.0);
            }
        }
        (lf, lb)
    }

    #[test]
    fn row_spans_leave_exactly_the_material_the_disc_definition_leaves() {
        // A rough field (pseudo-random steps up to 3 mm, level patches
        // between) over which the skipped level windows and the clipped
        // spans at the edges are both exercised.
        let (nx, ny) = (61usize, 47usize);
        let mut seed = 12345u64;
        let height = (0..nx * ny)
            .map(|k| {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let (i, j) = (k % nx, k / nx);
                if (i / 12 + j / 12) % 2 == 0 {
                    1.0
                } else {
                    ((seed >> 33) % 30) as f64 * 0.1
                }
            })
            .collect();
        let hf = HeightField {
            x0: 0.0,
            y0: 0.0,
            cell: 0.1,
            nx,
            ny,
            height,
        };
        for (r_fit, r_cover) in [(0.45, 0.65), (1.4875, 1.6875), (0.05, 0.15)] {
            let fast = rest_material_by_shape(&hf, r_fit, r_cover);
            let slow = rest_by_definition(&hf, r_fit, r_cover);
            assert_eq!(fast.0, slow.0, "flat, r {r_fit}");
            assert_eq!(fast.1, slow.1, "ball, r {r_fit}");
            // (A disc of one cell, r 0.05, cuts everything it fits over.)
            let left = fast.0.iter().chain(&fast.1).filter(|&&v| v > 0.0).count();
            assert!(
                r_fit < 0.1 || left > 0,
                "nothing left over the rough field, r {r_fit}"
            );
        }
    }

    #[test]
    fn sharp_cavity_corners_leave_the_cutter_radius_fillet() {
        // A 30 x 20 x 2 mm plate with a 2 mm wide, 1 mm deep slot in its
        // top. In the top mold half the plate is a box cavity with sharp
        // corners and the slot a 2 mm rib of mold material the cutter goes
        // round.
        let plate = cuboid(Point3::new(0.0, 0.0, 0.0), Point3::new(30.0, 20.0, 2.0)).unwrap();
        let pocket = cuboid(Point3::new(5.0, 5.0, 1.0), Point3::new(7.0, 15.0, 3.0)).unwrap();
        let part = difference(&plate, &pocket).unwrap();
        let hf = field(&part, MoldHalf::Top);
        let (_, regions) = unreachable_regions(&hf, 3.175, 25.0);
        for r in &regions {
            let near = |v: f64, a: f64, b: f64| (v - a).abs() < 1.0 || (v - b).abs() < 1.0;
            assert!(
                near(r.centroid_mm[0], 0.0, 30.0) && near(r.centroid_mm[1], 0.0, 20.0),
                "{r:?}"
            );
        }
        // The cavity's four outer corners are sharp: each leaves
        // (1 − π/4) R² of material in plan, R = 1.5875 mm.
        let corner = (1.0 - std::f64::consts::FRAC_PI_4) * 1.5875f64.powi(2);
        let narrow: Vec<_> = regions
            .iter()
            .filter(|r| r.reason == "too_narrow")
            .collect();
        assert_eq!(narrow.len(), 4, "{narrow:?}");
        let total: f64 = narrow.iter().map(|r| r.area_mm2).sum();
        // Found at each corner, and (the grid errs towards reachable) no
        // larger than the true sliver.
        assert!(
            total > 0.0 && total <= 4.0 * corner,
            "{total} vs 4 x {corner}"
        );
    }

    #[test]
    fn rounded_corners_and_wide_slots_are_reachable_and_narrow_slots_are_not() {
        // A rounded block (corner radius above the cutter's) is reachable
        // everywhere from both sides.
        let r = 1.5875 + 0.1;
        let block = rounded_box(
            Point3::new(0.0, 0.0, -3.0),
            Point3::new(30.0, 20.0, 3.0),
            Axis::Z,
            r,
        )
        .unwrap();
        for half in [MoldHalf::Top, MoldHalf::Bottom] {
            let (_, regions) = unreachable_regions(&field(&block, half), 3.175, 25.0);
            assert!(regions.is_empty(), "{half:?}: {regions:?}");
        }
        // Two pockets with a 2 mm wall between them: in the top mold half
        // the pockets are cores and the wall a 2 mm slot between them,
        // narrower than the 3.175 mm cutter.
        let plate = rounded_box(
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(30.0, 20.0, 8.0),
            Axis::Z,
            r,
        )
        .unwrap();
        let two_pockets = [
            rounded_box(
                Point3::new(4.0, 4.0, 2.0),
                Point3::new(14.0, 16.0, 9.0),
                Axis::Z,
                r,
            )
            .unwrap(),
            rounded_box(
                Point3::new(16.0, 4.0, 2.0),
                Point3::new(26.0, 16.0, 9.0),
                Axis::Z,
                r,
            )
            .unwrap(),
        ];
        let part = crate::geometry::difference_all(&plate, &two_pockets).unwrap();
        let (_, regions) = unreachable_regions(&field(&part, MoldHalf::Top), 3.175, 25.0);
        let narrow: f64 = regions
            .iter()
            .filter(|r| r.reason == "too_narrow")
            .map(|r| r.area_mm2)
            .sum();
        // The 2 mm wall between the pockets, 12 mm long, minus the rounded ends.
        assert!(
            narrow > 2.0 * 8.0 && narrow < 2.0 * 12.5,
            "{narrow}: {regions:?}"
        );
        assert!(
            regions
                .iter()
                .all(|r| r.centroid_mm[0] > 14.0 && r.centroid_mm[0] < 16.0),
            "{regions:?}"
        );
        // Deeper than the flutes: the same part with 3 mm flutes.
        let (depth, deep) = unreachable_regions(&field(&part, MoldHalf::Top), 3.175, 3.0);
        assert!(
            depth > 5.9 && deep.iter().any(|r| r.reason == "too_deep"),
            "{depth} {deep:?}"
        );
    }

    #[test]
    fn reference_halves() {
        let (d, p) = crate::checks::test_support::reference();
        for part in [&p.casing_1, &p.casing_2] {
            for r in check_machinability(part, d.cutter_diameter_mm, &CheckOptions::default()) {
                eprintln!(
                    "{} depth {:.1}: {}",
                    r.result.name, r.cavity_depth_mm, r.result.detail
                );
                assert!(r.cavity_depth_mm > 5.0);
            }
        }
    }

    #[test]
    fn regions_name_the_cutters_that_reach_them() {
        // Two pockets with a 5 mm wall between them: in the top mold half a
        // 5 mm slot, too narrow for the 1/4 in cutters, open to the 1/8 in.
        let r = 3.4;
        let plate = rounded_box(
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(40.0, 24.0, 8.0),
            Axis::Z,
            r,
        )
        .unwrap();
        let pockets = [
            rounded_box(
                Point3::new(4.0, 4.0, 2.0),
                Point3::new(17.5, 20.0, 9.0),
                Axis::Z,
                r,
            )
            .unwrap(),
            rounded_box(
                Point3::new(22.5, 4.0, 2.0),
                Point3::new(36.0, 20.0, 9.0),
                Axis::Z,
                r,
            )
            .unwrap(),
        ];
        let mesh = crate::geometry::difference_all(&plate, &pockets).unwrap();
        let (_, parts) = crate::checks::test_support::reference();
        let part = Part {
            mesh,
            ..parts.casing_1.clone()
        };
        let opts = CheckOptions::default();
        assert!(opts.cutters.len() >= 4, "the built-in catalog's cutters");
        let top = &check_machinability(&part, 3.175, &opts)[0];
        let slot: Vec<_> = top
            .regions
            .iter()
            .filter(|g| g.centroid_mm[0] > 17.0 && g.centroid_mm[0] < 23.0)
            .collect();
        assert!(!slot.is_empty(), "{:?}", top.regions);
        for g in &slot {
            assert_eq!(g.reason, "smaller_cutter", "{g:?}");
            assert!(
                g.reached_by.iter().all(|n| n.starts_with("em-eighth")) && !g.reached_by.is_empty(),
                "{g:?}"
            );
        }
        // Only 1/4 in cutters: the slot is reached by none.
        let quarter = CheckOptions {
            cutters: opts
                .cutters
                .iter()
                .filter(|c| c.diameter_mm > 6.0)
                .cloned()
                .collect(),
            ..opts.clone()
        };
        let top = &check_machinability(&part, 3.175, &quarter)[0];
        assert!(
            top.regions.iter().any(|g| g.reason == "too_narrow"
                && g.centroid_mm[0] > 17.0
                && g.centroid_mm[0] < 23.0),
            "{:?}",
            top.regions
        );
        assert!(!top.result.pass);
    }
}
