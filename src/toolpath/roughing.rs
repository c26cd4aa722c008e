//! Z-level roughing: at each level, every cutter position whose
//! cutter-location height (target plus stock to leave) is at or below the
//! level is cleared by zigzag rows; levels step down by the axial depth.
//!
//! The stock to leave s is kept by dropping a flat cutter of radius R + s
//! and raising it by s: that cylinder contains every point within s of the
//! R cutter, so the real cutter stays at least s from the target in every
//! direction. The positions cleared at a level are a subset of those at the
//! level above, so each level cuts at most the axial depth of material.

use super::cutter::Tool;
use super::path::{ClSurface, Clearance, Operation, OperationKind, PathBuilder};
use rayon::prelude::*;

/// Where and how deep roughing cuts.
#[derive(Debug, Clone, Copy)]
pub struct RoughingPlan {
    /// The stock's (x, y) box, mm.
    pub lo: [f64; 2],
    /// Its far corner.
    pub hi: [f64; 2],
    /// Top of the stock, mm.
    pub top_z: f64,
    /// Largest depth per level, mm.
    pub axial_mm: f64,
    /// Distance between rows, mm.
    pub stepover_mm: f64,
    /// Spacing of the samples along a row, mm.
    pub sample_mm: f64,
}

/// Evenly spaced positions from a to b, at most `step` apart (ends included).
pub fn spaced(a: f64, b: f64, step: f64) -> Vec<f64> {
    let n = ((b - a) / step).ceil().max(1.0) as usize;
    (0..=n).map(|k| a + (b - a) * k as f64 / n as f64).collect()
}

/// The roughing operation. `cl` must be the offset surface described in the
/// module doc (radius R + s, raised by s).
pub fn roughing(tool: &Tool, cl: &ClSurface, plan: &RoughingPlan, clear: Clearance) -> Operation {
    let ys = spaced(plan.lo[1], plan.hi[1], plan.stepover_mm);
    let xs = spaced(plan.lo[0], plan.hi[0], plan.sample_mm);
    let heights: Vec<Vec<f64>> = ys
        .par_iter()
        .map(|&y| xs.iter().map(|&x| cl.z(x, y)).collect())
        .collect();
    let lowest = heights
        .iter()
        .flatten()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let mut b = PathBuilder::new(tool, clear);
    b.lift_links = false;
    b.max_link_mm = 2.0 * plan.stepover_mm.max(plan.sample_mm);
    if lowest < plan.top_z - 1e-6 {
        let n = ((plan.top_z - lowest) / plan.axial_mm).ceil() as usize;
        for k in 1..=n {
            let z = plan.top_z - (plan.top_z - lowest) * k as f64 / n as f64;
            for (j, row) in heights.iter().enumerate() {
                let mut runs = runs_at(row, z);
                if j % 2 == 1 {
                    runs.reverse();
                    for r in &mut runs {
                        *r = (r.1, r.0);
                    }
                }
                for (s, e) in runs {
                    b.start_pass([xs[s], ys[j], z], cl);
                    b.feed_to([xs[e], ys[j], z]);
                }
            }
        }
    }
    Operation {
        kind: OperationKind::Roughing,
        tool: tool.clone(),
        moves: b.finish(),
    }
}

/// Maximal runs (first, last sample) of a row at or below `z`.
fn runs_at(row: &[f64], z: f64) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, &h) in row.iter().enumerate() {
        match (h <= z + 1e-9, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                out.push((s, i - 1));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, row.len() - 1));
    }
    out
}
