//! Height-field stock simulation: each cutting move lowers the stock to
//! the lowest surface the cutter sweeps over each cell centre.
//!
//! For a straight move from P0 to P1 the cutter's axis passes a cell
//! centre c at (x, y) distance d(t), t ∈ [0, 1], with d² a quadratic in t;
//! the cutter covers c where d(t) ≤ R, an interval of t. A flat end's
//! bottom there is the tip height z(t), linear in t, lowest at an end of
//! the interval. A ball's surface over c is z(t) + R − √(R² − d(t)²), a
//! convex function of t (linear plus the negative of a concave root),
//! lowest at an interval end or where its derivative vanishes; setting
//! m + (d²)'/(2√(R² − d²)) = 0 and squaring gives a quadratic in t. So
//! each cell's cut is found exactly, not by stamping the cutter along the
//! move.

use super::cutter::{CutterShape, Tool, DRILL_POINT_RISE};
use super::height_grid::HeightGrid;

/// A straight move of one tool, tip positions in mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Start.
    pub from: [f64; 3],
    /// End.
    pub to: [f64; 3],
    /// A rapid (G0) move.
    pub rapid: bool,
}

/// What a simulation found besides the cut stock.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimulationLog {
    /// Rapid moves that touched the stock.
    pub rapid_collisions: usize,
    /// Deepest a rapid went into the stock, mm.
    pub worst_rapid_collision_mm: f64,
    /// Material removed by each simulated operation, mm³.
    pub removed_mm3: Vec<f64>,
}

/// Lowest height of the cutter's surface over (cx, cy) during the move, or
/// `None` when the cutter never covers it.
fn lowest_over(shape: CutterShape, r: f64, s: &Segment, cx: f64, cy: f64) -> Option<f64> {
    let (ux, uy, dz) = (
        s.to[0] - s.from[0],
        s.to[1] - s.from[1],
        s.to[2] - s.from[2],
    );
    let (dx, dy) = (s.from[0] - cx, s.from[1] - cy);
    // d(t)² = a t² + b t + c.
    let a = ux * ux + uy * uy;
    let b = 2.0 * (ux * dx + uy * dy);
    let c = dx * dx + dy * dy;
    let r2 = r * r;
    let (t0, t1) = if a < 1e-18 {
        if c > r2 {
            return None;
        }
        (0.0, 1.0)
    } else {
        let disc = b * b - 4.0 * a * (c - r2);
        if disc < 0.0 {
            return None;
        }
        let sq = disc.sqrt();
        let (lo, hi) = ((-b - sq) / (2.0 * a), (-b + sq) / (2.0 * a));
        if hi < 0.0 || lo > 1.0 {
            return None;
        }
        (lo.max(0.0), hi.min(1.0))
    };
    let z = |t: f64| s.from[2] + t * dz;
    match shape {
        CutterShape::Flat => Some(z(t0).min(z(t1))),
        // A drill moves along its axis: exact there (the point's cone over
        // the column). Any other move (a rapid above the stock) takes the
        // flat disc at the tip, lower than the cone: it never hides a cut.
        CutterShape::Drill if a < 1e-18 => Some(z(t0).min(z(t1)) + DRILL_POINT_RISE * c.sqrt()),
        CutterShape::Drill => Some(z(t0).min(z(t1))),
        CutterShape::Ball => {
            let f = |t: f64| {
                let d2 = (a * t * t + b * t + c).min(r2);
                z(t) + r - (r2 - d2).max(0.0).sqrt()
            };
            let mut best = f(t0).min(f(t1));
            // a(a + m²) t² + b(a + m²) t + (b²/4 − m²(R² − c)) = 0.
            let m = dz;
            let qa = a * (a + m * m);
            if qa > 1e-18 {
                let qb = b * (a + m * m);
                let qc = 0.25 * b * b - m * m * (r2 - c);
                // A level move's discriminant is 0 up to rounding: clamp it
                // (every candidate t is a real position of the tool, so an
                // extra one can only find a true lower point, never a false one).
                let sq = (qb * qb - 4.0 * qa * qc).max(0.0).sqrt();
                for t in [
                    (-qb - sq) / (2.0 * qa),
                    (-qb + sq) / (2.0 * qa),
                    -b / (2.0 * a),
                ] {
                    if t > t0 && t < t1 {
                        best = best.min(f(t));
                    }
                }
            }
            Some(best)
        }
    }
}

/// Cuts `stock` with `tool` along `segments`. Rapid moves do not cut; a
/// rapid whose cutter dips below the stock is logged (more than 1 µm).
/// Bands of rows are cut on the thread pool (each band sees every move,
/// so the result is the same as on one band): inside the toolpath stage,
/// whose pieces already keep every core busy, a band mostly runs on the
/// thread that asked for it instead of on threads of its own.
pub fn cut(stock: &mut HeightGrid, tool: &Tool, segments: &[Segment], log: &mut SimulationLog) {
    use rayon::prelude::*;
    let bands = rayon::current_num_threads().clamp(1, 8);
    let rows_per = stock.ny.div_ceil(bands).max(1);
    let nx = stock.nx;
    let geometry = stock.clone_shape();
    let band_worst: Vec<Vec<f64>> = stock
        .z
        .par_chunks_mut(rows_per * nx)
        .enumerate()
        .map(|(band, rows)| cut_band(&geometry, band * rows_per, rows, tool, segments))
        .collect();
    let mut worst = vec![0.0f64; segments.len()];
    for b in band_worst {
        for (w, b) in worst.iter_mut().zip(b) {
            *w = w.max(b);
        }
    }
    for w in worst {
        if w > 1e-3 {
            log.rapid_collisions += 1;
            log.worst_rapid_collision_mm = log.worst_rapid_collision_mm.max(w);
        }
    }
}

/// Cuts the rows from `j_first` held in `rows`; returns how deep each
/// rapid went into them.
///
/// Three cullings keep this from evaluating every cell of every move's box,
/// none changing a result:
/// - each row visits only the x interval of the move's swept disc (the
///   capsule round its (x, y) line), and skips the cells already at or
///   below the lowest the cutter could reach in that row (its lowest tip
///   height plus its profile at the row's distance from the move), which
///   the move cannot lower; a run of cells whose highest is at or below
///   that is skipped whole ([`Tops`]);
/// - a slab of [`TILE_ROWS`] rows is skipped whole when the highest of each
///   run in it is at or below the slab's lowest bound (most moves lower
///   nothing: the cell's top is what an earlier pass left);
/// - a ball's cell is then held to the same bound at the cell's own (x, y)
///   distance from the move (a short move's end discs are most of its
///   capsule, where that distance is far above the row's).
fn cut_band(
    g: &HeightGrid,
    j_first: usize,
    rows: &mut [f64],
    tool: &Tool,
    segments: &[Segment],
) -> Vec<f64> {
    let r = tool.radius_mm;
    let nx = g.nx;
    let j_last = j_first + rows.len() / nx - 1;
    let mut tops = Tops::new(rows, nx);
    let mut worst = vec![0.0f64; segments.len()];
    for (k, s) in segments.iter().enumerate() {
        let (ya, yb) = (s.from[1].min(s.to[1]), s.from[1].max(s.to[1]));
        let Some((j0, j1)) = g.span(1, ya - r, yb + r) else {
            continue;
        };
        let (j0, j1) = (j0.max(j_first), j1.min(j_last));
        if j0 > j1 {
            continue; // the move's rows are another band's
        }
        let z_low = s.from[2].min(s.to[2]);
        let capsule = Capsule::new(s, r);
        let row_y = |j: usize| g.y0 + j as f64 * g.cell_mm;
        // The cutter's lowest surface at distance dy (≥ 0) off the move's
        // y extent, less a margin for the rounding of the exact evaluation.
        let floor_at = |dy: f64| z_low + tool.profile_mm(dy.min(r)) - ROW_PAD_MM;
        let off = |cy: f64| (ya - cy).max(cy - yb).max(0.0);
        for slab in (j0 - j_first) / TILE_ROWS..=(j1 - j_first) / TILE_ROWS {
            let ja = j0.max(j_first + slab * TILE_ROWS);
            let jb = j1.min(j_first + slab * TILE_ROWS + TILE_ROWS - 1);
            let (y_lo, y_hi) = (row_y(ja), row_y(jb));
            let Some((xa, xb)) = capsule.slab(y_lo, y_hi) else {
                continue;
            };
            let Some((i0, i1)) = g.span(0, xa - 2.0 * ROW_PAD_MM, xb + 2.0 * ROW_PAD_MM) else {
                continue;
            };
            // The rows' least distance off the move bounds every row's floor.
            let dy_least = if y_hi < ya {
                ya - y_hi
            } else if y_lo > yb {
                y_lo - yb
            } else {
                0.0
            };
            if tops.slab_at_or_below(slab, i0 / BLOCK, i1 / BLOCK, floor_at(dy_least)) {
                continue;
            }
            for j in ja..=jb {
                let cy = row_y(j);
                let Some((xa, xb)) = capsule.row(cy) else {
                    continue;
                };
                let Some((i0, i1)) = g.span(0, xa - ROW_PAD_MM, xb + ROW_PAD_MM) else {
                    continue;
                };
                let floor = floor_at(off(cy));
                let local = j - j_first;
                let row = local * nx;
                for b in i0 / BLOCK..=i1 / BLOCK {
                    if tops.run(local, b) <= floor {
                        continue;
                    }
                    let mut lowered = false;
                    for i in i0.max(b * BLOCK)..=i1.min(b * BLOCK + BLOCK - 1) {
                        let h = &mut rows[row + i];
                        if *h <= floor {
                            continue;
                        }
                        let cx = g.x0 + i as f64 * g.cell_mm;
                        if tool.shape == CutterShape::Ball
                            && ball_cannot_reach(r, *h - z_low + ROW_PAD_MM, s, cx, cy)
                        {
                            continue; // the same bound at the cell's own distance
                        }
                        if let Some(z) = lowest_over(tool.shape, r, s, cx, cy) {
                            if s.rapid {
                                worst[k] = worst[k].max(*h - z);
                            } else if z < *h {
                                *h = z;
                                lowered = true;
                            }
                        }
                    }
                    if lowered {
                        tops.lowered(rows, local, b);
                    }
                }
            }
        }
    }
    worst
}

/// Cells of a row whose highest [`cut_band`] keeps.
const BLOCK: usize = 8;

/// Rows of a slab whose highest per run [`cut_band`] keeps.
const TILE_ROWS: usize = 8;

/// The highest cell of each run of [`BLOCK`] cells of a band's rows, and of
/// each run's column over a slab of [`TILE_ROWS`] rows, kept exact as cells
/// are lowered.
struct Tops {
    nx: usize,
    blocks: usize,
    rows: usize,
    /// Per (row, run).
    run: Vec<f64>,
    /// Per (slab, run).
    slab: Vec<f64>,
}

impl Tops {
    fn new(z: &[f64], nx: usize) -> Tops {
        let blocks = nx.div_ceil(BLOCK);
        let rows = z.len() / nx;
        let run: Vec<f64> = z
            .chunks(nx)
            .flat_map(|row| row.chunks(BLOCK).map(highest))
            .collect();
        let mut slab = vec![f64::NEG_INFINITY; rows.div_ceil(TILE_ROWS) * blocks];
        for (j, row) in run.chunks(blocks).enumerate() {
            let s = &mut slab[(j / TILE_ROWS) * blocks..][..blocks];
            for (t, &h) in s.iter_mut().zip(row) {
                *t = t.max(h);
            }
        }
        Tops {
            nx,
            blocks,
            rows,
            run,
            slab,
        }
    }

    fn run(&self, row: usize, b: usize) -> f64 {
        self.run[row * self.blocks + b]
    }

    /// Whether every run from `b0` to `b1` of the slab is at or below `floor`.
    fn slab_at_or_below(&self, slab: usize, b0: usize, b1: usize, floor: f64) -> bool {
        self.slab[slab * self.blocks + b0..=slab * self.blocks + b1]
            .iter()
            .all(|&t| t <= floor)
    }

    /// Run `b` of `row` had a cell lowered: its highest and its slab's again.
    fn lowered(&mut self, z: &[f64], row: usize, b: usize) {
        let start = row * self.nx + b * BLOCK;
        let end = row * self.nx + (b * BLOCK + BLOCK).min(self.nx);
        self.run[row * self.blocks + b] = highest(&z[start..end]);
        let slab = row / TILE_ROWS;
        let last = (slab * TILE_ROWS + TILE_ROWS).min(self.rows);
        self.slab[slab * self.blocks + b] = (slab * TILE_ROWS..last)
            .map(|j| self.run[j * self.blocks + b])
            .fold(f64::NEG_INFINITY, f64::max);
    }
}

fn highest(z: &[f64]) -> f64 {
    z.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

/// Whether a ball of radius `r` whose tip passes `rise` below a cell's
/// height (the cell's height less the move's lowest tip, plus the margin)
/// stays above the cell all along the move: its profile at the cell's
/// least (x, y) distance d from the move's line is at least `rise`, i.e.
/// r − √(r² − d²) ≥ rise, squared so no root is taken.
fn ball_cannot_reach(r: f64, rise: f64, s: &Segment, cx: f64, cy: f64) -> bool {
    let q = r - rise;
    q >= 0.0 && nearest_squared(s, cx, cy) >= r * r - q * q
}

/// Least (x, y) distance from (cx, cy) to the move's (x, y) line, squared, mm².
fn nearest_squared(s: &Segment, cx: f64, cy: f64) -> f64 {
    let (ux, uy) = (s.to[0] - s.from[0], s.to[1] - s.from[1]);
    let (dx, dy) = (cx - s.from[0], cy - s.from[1]);
    let a = ux * ux + uy * uy;
    let t = if a > 0.0 {
        ((ux * dx + uy * dy) / a).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (dx - t * ux).powi(2) + (dy - t * uy).powi(2)
}

/// Margin of the cullings in [`cut_band`], mm: far above rounding, far
/// below a cell.
const ROW_PAD_MM: f64 = 1e-6;

/// The disc of radius `r` swept along a move's (x, y) projection: the two
/// end discs and the band between them, the band's corners worked out
/// once per move (in order round it).
struct Capsule {
    ends: [[f64; 2]; 2],
    r: f64,
    corners: Option<[[f64; 2]; 4]>,
}

impl Capsule {
    fn new(s: &Segment, r: f64) -> Capsule {
        let (ux, uy) = (s.to[0] - s.from[0], s.to[1] - s.from[1]);
        let len = (ux * ux + uy * uy).sqrt();
        let corners = (len > 1e-12).then(|| {
            let (nx, ny) = (-uy / len * r, ux / len * r);
            [
                [s.from[0] + nx, s.from[1] + ny],
                [s.to[0] + nx, s.to[1] + ny],
                [s.to[0] - nx, s.to[1] - ny],
                [s.from[0] - nx, s.from[1] - ny],
            ]
        });
        Capsule {
            ends: [[s.from[0], s.from[1]], [s.to[0], s.to[1]]],
            r,
            corners,
        }
    }

    /// The x interval where the line y = `cy` meets the capsule (all its
    /// parts are convex, so their hull in the row is the interval from the
    /// least low end to the greatest high end).
    fn row(&self, cy: f64) -> Option<(f64, f64)> {
        let r = self.r;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for p in &self.ends {
            let dy = cy - p[1];
            if dy.abs() <= r {
                let w = (r * r - dy * dy).sqrt();
                lo = lo.min(p[0] - w);
                hi = hi.max(p[0] + w);
            }
        }
        if let Some(c) = &self.corners {
            side_crossings(c, cy, &mut lo, &mut hi);
        }
        (lo <= hi).then_some((lo, hi))
    }

    /// The x interval the capsule covers between the lines y = `y_lo` and
    /// y = `y_hi`: each end disc at its point nearest the slab, and the
    /// band's corners inside the slab with its sides' crossings of both
    /// lines (the hull of the convex parts' own intervals). It holds every
    /// [`Capsule::row`] of a line in the slab, up to the rounding of a side's
    /// crossing.
    fn slab(&self, y_lo: f64, y_hi: f64) -> Option<(f64, f64)> {
        let r = self.r;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for p in &self.ends {
            let dy = (y_lo - p[1]).max(p[1] - y_hi).max(0.0);
            if dy <= r {
                let w = (r * r - dy * dy).sqrt();
                lo = lo.min(p[0] - w);
                hi = hi.max(p[0] + w);
            }
        }
        if let Some(c) = &self.corners {
            for p in c.iter().filter(|p| (y_lo..=y_hi).contains(&p[1])) {
                lo = lo.min(p[0]);
                hi = hi.max(p[0]);
            }
            side_crossings(c, y_lo, &mut lo, &mut hi);
            side_crossings(c, y_hi, &mut lo, &mut hi);
        }
        (lo <= hi).then_some((lo, hi))
    }
}

/// Widens [`lo`, `hi`] to the x where the band's sides (between its
/// `corners`, in order round it) cross the line y = `cy`.
fn side_crossings(corners: &[[f64; 2]; 4], cy: f64, lo: &mut f64, hi: &mut f64) {
    for e in 0..4 {
        let (a, b) = (corners[e], corners[(e + 1) % 4]);
        if (a[1] - cy) * (b[1] - cy) <= 0.0 && a[1] != b[1] {
            let x = a[0] + (cy - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            *lo = lo.min(x);
            *hi = hi.max(x);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tool(shape: CutterShape) -> Tool {
        Tool {
            number: 1,
            name: "t".into(),
            shape,
            radius_mm: 1.0,
            reach_mm: 10.0,
            spindle_rpm: 1.0,
            feed_mm_per_min: 1.0,
            plunge_mm_per_min: 1.0,
        }
    }

    #[test]
    fn a_level_ball_pass_cuts_a_round_groove() {
        let mut g = HeightGrid::level([0.0, 0.0], [10.0, 4.0], 0.05, 5.0);
        let s = Segment {
            from: [1.0, 2.0, 4.5],
            to: [9.0, 2.0, 4.5],
            rapid: false,
        };
        cut(
            &mut g,
            &tool(CutterShape::Ball),
            &[s],
            &mut SimulationLog::default(),
        );
        for j in 0..g.ny {
            let (x, y) = g.xy(100, j);
            assert!((x - 5.025).abs() < 1e-9);
            let d = (y - 2.0).abs();
            let want = if d < 1.0 {
                (4.5 + 1.0 - (1.0 - d * d).sqrt()).min(5.0)
            } else {
                5.0
            };
            assert!((g.z[j * g.nx + 100] - want).abs() < 1e-12, "y {y}");
        }
    }

    #[test]
    fn a_sloped_ball_move_is_lowest_where_the_derivative_vanishes() {
        // Brute force over t against the closed form.
        let s = Segment {
            from: [0.0, 0.0, 0.0],
            to: [2.0, 0.3, -1.0],
            rapid: false,
        };
        for (cx, cy) in [(1.0, 0.5), (0.2, -0.4), (1.9, 0.9), (2.5, 0.3)] {
            let exact = lowest_over(CutterShape::Ball, 1.0, &s, cx, cy);
            let mut brute = f64::INFINITY;
            for k in 0..=200_000 {
                let t = k as f64 / 200_000.0;
                let (x, y, z) = (2.0 * t, 0.3 * t, -t);
                let d2 = (x - cx).powi(2) + (y - cy).powi(2);
                if d2 <= 1.0 {
                    brute = brute.min(z + 1.0 - (1.0 - d2).sqrt());
                }
            }
            match exact {
                Some(e) => assert!((e - brute).abs() < 1e-5, "{e} {brute}"),
                None => assert!(brute.is_infinite()),
            }
        }
    }
}
