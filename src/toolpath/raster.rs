//! Raster finishing: zigzag rows along x, each an adaptive drop-cutter
//! polyline. Rows are sampled at a base step and a span is halved while its
//! midpoint's exact height differs from the chord by more than
//! [`CHORD_TOLERANCE_MM`], so a straight move neither cuts into a ridge nor
//! leaves a dip between samples; collinear points are then merged.

use super::cutter::Tool;
use super::path::{ClSurface, Clearance, Operation, OperationKind, PathBuilder};
use super::roughing::spaced;
use rayon::prelude::*;

/// Largest gap between a move and the exact cutter-location curve, mm.
pub const CHORD_TOLERANCE_MM: f64 = 0.001;

/// Smallest span the adaptive sampling halves, mm.
const MIN_SPAN_MM: f64 = 0.005;

/// The adaptive drop-cutter polyline from (xa, y) to (xb, y).
pub fn row_points(cl: &ClSurface, xa: f64, xb: f64, y: f64, step: f64) -> Vec<[f64; 3]> {
    let xs = spaced(xa.min(xb), xa.max(xb), step);
    let mut pts: Vec<[f64; 3]> = vec![[xs[0], y, cl.z(xs[0], y)]];
    for w in xs.windows(2) {
        let b = [w[1], y, cl.z(w[1], y)];
        refine(cl, *pts.last().expect("started with a point"), b, &mut pts);
    }
    if xa > xb {
        pts.reverse();
    }
    simplify(&pts)
}

/// Pushes the points after `a` up to `b`, halving where the chord is off.
/// A span still off at the smallest size is a cliff of the cutter-location
/// surface (a ball leaving a vertex at its equator drops at once to the
/// floor below): it is crossed as a step, rising at the low end or
/// descending at the far one, never on the diagonal, which would sweep the
/// cutter's side through the edge above.
fn refine(cl: &ClSurface, a: [f64; 3], b: [f64; 3], out: &mut Vec<[f64; 3]>) {
    let span = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
    // At the smallest span only a jump between the ends can hide a cliff
    // (the surface is within the tolerance of its chord otherwise).
    if span <= MIN_SPAN_MM && (a[2] - b[2]).abs() <= CHORD_TOLERANCE_MM {
        out.push(b);
        return;
    }
    let (mx, my) = (0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]));
    let mz = cl.z(mx, my);
    let off = (mz - 0.5 * (a[2] + b[2])).abs() > CHORD_TOLERANCE_MM;
    if off && span > MIN_SPAN_MM {
        let m = [mx, my, mz];
        refine(cl, a, m, out);
        refine(cl, m, b, out);
        return;
    }
    if off {
        let top = a[2].max(b[2]).max(mz);
        if a[2] < top {
            out.push([a[0], a[1], top]);
        }
        if b[2] < top {
            out.push([b[0], b[1], top]);
        }
    }
    out.push(b);
}

/// Drops points that lie on the chord of their neighbours (within a
/// tenth of the chord tolerance), keeping the path's shape: from each kept
/// point (the anchor) the chord runs as far as it passes within the
/// tolerance of every point it replaces, at most `MAX_MERGED` of them.
pub fn simplify(pts: &[[f64; 3]]) -> Vec<[f64; 3]> {
    if pts.len() < 3 {
        return pts.to_vec();
    }
    if pts.iter().all(|p| p[1] == pts[0][1]) {
        return simplify_in_row(pts);
    }
    simplify_any(pts)
}

/// [`simplify`] for any polyline: each chord is checked against every
/// point it would replace.
fn simplify_any(pts: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let mut out = vec![pts[0]];
    let mut anchor = 0;
    for k in 1..pts.len() - 1 {
        // Can the chord from the anchor to k+1 replace everything between?
        let (a, b) = (pts[anchor], pts[k + 1]);
        let ok = k - anchor < MAX_MERGED
            && (anchor + 1..=k).all(|m| off_chord(a, b, pts[m]) <= MERGE_TOLERANCE_MM);
        if !ok {
            out.push(pts[k]);
            anchor = k;
        }
    }
    out.push(pts[pts.len() - 1]);
    out
}

/// How far a merged point may lie off the chord that replaces it, mm.
const MERGE_TOLERANCE_MM: f64 = 0.1 * CHORD_TOLERANCE_MM;

/// Most points one chord replaces.
const MAX_MERGED: usize = 256;

/// [`simplify`] for a raster row (every point at one y), in time linear in
/// the points instead of quadratic: in the row's (x, z) plane a point v
/// (from the anchor) lies within t of the chord's line exactly when the
/// chord's angle is within asin(t / |v|) of v's, so the chords that pass
/// near every point so far form an interval of angles, narrowed as each
/// point joins. The distance to the chord as a segment equals that to its
/// line when every point projects inside it, which holds when the chord is
/// at least as long as the farthest point from the anchor (and the point
/// is within 90° of it, which the interval ensures for points farther than
/// t; nearer ones are within t of the anchor itself). A row along −x is
/// mirrored so its angles stay away from ±π, where atan2 wraps (a wrap
/// could only reject a chord, never accept one).
fn simplify_in_row(pts: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let t = MERGE_TOLERANCE_MM;
    let sx = if pts[pts.len() - 1][0] < pts[0][0] {
        -1.0
    } else {
        1.0
    };
    let mut out = vec![pts[0]];
    let mut anchor = 0;
    // Angle interval of the chords that pass every merged point, and the
    // merged points' greatest distance from the anchor.
    let (mut lo, mut hi, mut reach) = (f64::NEG_INFINITY, f64::INFINITY, 0.0f64);
    for k in 1..pts.len() - 1 {
        let a = pts[anchor];
        // Point k joins the merged points.
        let (vx, vz) = (sx * (pts[k][0] - a[0]), pts[k][2] - a[2]);
        let len = vx.hypot(vz);
        if len > t {
            let (angle, half) = (vz.atan2(vx), (t / len).asin());
            lo = lo.max(angle - half);
            hi = hi.min(angle + half);
        }
        reach = reach.max(len);
        let b = pts[k + 1];
        let (ux, uz) = (sx * (b[0] - a[0]), b[2] - a[2]);
        let chord = ux.hypot(uz);
        let angle = uz.atan2(ux);
        let ok = k - anchor < MAX_MERGED && chord >= reach && angle >= lo && angle <= hi;
        if !ok {
            out.push(pts[k]);
            anchor = k;
            (lo, hi, reach) = (f64::NEG_INFINITY, f64::INFINITY, 0.0);
        }
    }
    out.push(pts[pts.len() - 1]);
    out
}

/// Distance of p from the segment a-b (3-D), mm.
fn off_chord(a: [f64; 3], b: [f64; 3], p: [f64; 3]) -> f64 {
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
    let uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    let t = if uu > 0.0 {
        ((u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) / uu).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((v[0] - t * u[0]).powi(2) + (v[1] - t * u[1]).powi(2) + (v[2] - t * u[2]).powi(2)).sqrt()
}

/// Rows of the raster, as polylines, zigzag ordered.
pub fn raster_rows(
    cl: &ClSurface,
    lo: [f64; 2],
    hi: [f64; 2],
    stepover: f64,
    step: f64,
) -> Vec<Vec<[f64; 3]>> {
    // Rows on the available cores, collected in order.
    spaced(lo[1], hi[1], stepover)
        .par_iter()
        .enumerate()
        .map(|(j, &y)| {
            let (xa, xb) = if j % 2 == 0 {
                (lo[0], hi[0])
            } else {
                (hi[0], lo[0])
            };
            row_points(cl, xa, xb, y, step)
        })
        .collect()
}

/// An operation cutting each polyline in turn.
pub fn passes_operation(
    kind: OperationKind,
    tool: &Tool,
    cl: &ClSurface,
    passes: &[Vec<[f64; 3]>],
    clear: Clearance,
) -> Operation {
    let mut b = PathBuilder::new(tool, clear);
    for p in passes.iter().filter(|p| !p.is_empty()) {
        b.start_pass(p[0], cl);
        for &q in &p[1..] {
            b.feed_to(q);
        }
    }
    Operation {
        kind,
        tool: tool.clone(),
        moves: b.finish(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row at y = 2 sampled every 0.05 mm: a flat floor, a quarter
    /// circle up a wall (radius 3), a cliff (two points at one x) and a
    /// plateau; both ways along x.
    fn rows() -> Vec<Vec<[f64; 3]>> {
        let mut row = Vec::new();
        for k in 0..=400 {
            let x = k as f64 * 0.05;
            let z = if x < 8.0 {
                0.0
            } else if x < 11.0 {
                3.0 - (9.0 - (x - 8.0).powi(2)).sqrt()
            } else {
                3.0 + 0.01 * (x - 11.0)
            };
            row.push([x, 2.0, z]);
            if k == 300 {
                row.push([x, 2.0, 5.0]);
            }
        }
        let back: Vec<_> = row.iter().rev().copied().collect();
        vec![row, back]
    }

    #[test]
    fn a_row_simplified_in_linear_time_stays_within_the_tolerance_of_every_point() {
        for row in rows() {
            let fast = simplify(&row);
            let slow = simplify_any(&row);
            assert_eq!(fast.first(), row.first());
            assert_eq!(fast.last(), row.last());
            // Every point lies within the tolerance of the chord that
            // replaced it (its kept neighbours are in order along the row).
            let mut k = 0;
            for w in fast.windows(2) {
                while row[k] != w[1] {
                    assert!(off_chord(w[0], w[1], row[k]) <= MERGE_TOLERANCE_MM * (1.0 + 1e-9));
                    k += 1;
                }
            }
            // It merges as much as the quadratic search.
            assert!(
                fast.len() <= slow.len() + 1,
                "{} {}",
                fast.len(),
                slow.len()
            );
            assert!(
                fast.len() < row.len() / 4,
                "{} of {}",
                fast.len(),
                row.len()
            );
        }
    }
}
