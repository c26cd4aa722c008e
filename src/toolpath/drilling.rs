//! Peck drilling of the holes no end mill fits: a mold's vents and sprue
//! where the cavity's crest is narrower than the smallest end mill.
//!
//! Each hole is drilled from the stock's top face along −z with the
//! catalog twist drill of its diameter, in pecks of [`PECK_DIAMETERS`]
//! diameters, retracting to the approach height after each to clear the
//! chips and returning at the cutting feed to [`REENTRY_MM`] above the last
//! depth (what G83 does, written out as G0/G1 moves so the program's own
//! reader and simulator see every move). The point (118°) goes
//! [`POINT_LENGTH_PER_DIAMETER`] diameters below the full diameter, so the
//! tip is taken that far below the depth the full diameter must reach. The
//! stock simulation cuts the point's cone along the drill's axis
//! ([`super::cutter::CutterShape::Drill`]).
//!
//! The opening's faceted wall is a polygon circumscribed about the drill's
//! circle (the molds stage sizes it so), so the drill's round hole never
//! cuts past a facet and leaves at most the corners' sliver.

use super::cutter::Tool;
use super::height_grid::HeightGrid;
use super::path::{Clearance, Move, Operation, OperationKind};
use crate::geometry::Mesh;

/// Depth of one peck, in drill diameters (tooling board chips freely; deep
/// holes in plastics are pecked at 1–3 diameters).
pub const PECK_DIAMETERS: f64 = 2.0;
/// Height above the last depth a peck returns to before feeding again, mm.
pub const REENTRY_MM: f64 = 0.2;
/// Length of a 118° point below the full diameter, in diameters: the
/// cone rises cot 59° per mm from the axis, so ½ cot 59° = 0.30.
pub const POINT_LENGTH_PER_DIAMETER: f64 = 0.5 * super::cutter::DRILL_POINT_RISE;

/// One hole to drill, in a setup's machining frame (+z towards the
/// spindle), mm.
#[derive(Debug, Clone, PartialEq)]
pub struct DrillHole {
    /// What it is (`sprue`, `vent_2`).
    pub name: String,
    /// The catalog drill that makes it.
    pub drill: String,
    /// Axis position.
    pub x: f64,
    /// Axis position.
    pub y: f64,
    /// Diameter.
    pub diameter_mm: f64,
    /// Lowest height the full diameter must reach (the hole's end, past
    /// where it breaks into the cavity).
    pub bottom_z: f64,
}

impl DrillHole {
    /// The same hole in the work frame (origin at the stock's (x, y)
    /// minimum on its top face: subtract `lo` and the top `top_z`).
    pub fn in_work_frame(&self, lo: [f64; 2], top_z: f64) -> DrillHole {
        DrillHole {
            x: self.x - lo[0],
            y: self.y - lo[1],
            bottom_z: self.bottom_z - top_z,
            ..self.clone()
        }
    }

    /// Tip depth (work frame, the stock top at z = 0) of `tool` drilling it.
    pub fn tip_z(&self, tool: &Tool) -> f64 {
        self.bottom_z - POINT_LENGTH_PER_DIAMETER * 2.0 * tool.radius_mm
    }
}

/// The peck-drilling operation of `tool` over `holes` (work frame), in the
/// order given.
pub fn drilling(tool: &Tool, holes: &[&DrillHole], clear: Clearance) -> Operation {
    let mut moves = Vec::new();
    let rapid = |to: [f64; 3]| Move {
        to,
        rapid: true,
        feed_mm_per_min: 0.0,
    };
    let feed = |to: [f64; 3], f: f64| Move {
        to,
        rapid: false,
        feed_mm_per_min: f,
    };
    let peck = PECK_DIAMETERS * 2.0 * tool.radius_mm;
    for h in holes {
        let tip = h.tip_z(tool);
        moves.push(rapid([h.x, h.y, clear.safe_z]));
        moves.push(rapid([h.x, h.y, clear.approach_z]));
        let n = ((-tip / peck).ceil().max(1.0)) as usize;
        for k in 1..=n {
            let z = tip * k as f64 / n as f64;
            let last = tip * (k - 1) as f64 / n as f64;
            if k > 1 {
                moves.push(feed([h.x, h.y, last + REENTRY_MM], tool.feed_mm_per_min));
            }
            moves.push(feed([h.x, h.y, z], tool.plunge_mm_per_min));
            moves.push(rapid([h.x, h.y, clear.approach_z]));
        }
        moves.push(rapid([h.x, h.y, clear.safe_z]));
    }
    Operation {
        kind: OperationKind::Drilling,
        tool: tool.clone(),
        moves,
    }
}

/// Lowest point of the bore the piece `mesh` (work frame) has round
/// `hole`'s axis: the lowest vertex within two cells of the hole's wall,
/// where the wall meets the cavity it breaks into (measured on the piece,
/// not taken from the hole, so a drill planned too short is caught).
/// `None` when the piece has no wall there.
pub fn bore_end_z(mesh: &Mesh, hole: &DrillHole, cell_mm: f64) -> Option<f64> {
    let r = 0.5 * hole.diameter_mm;
    mesh.vertices
        .iter()
        .filter(|v| ((v.x - hole.x).hypot(v.y - hole.y) - r).abs() <= 2.0 * cell_mm)
        .map(|v| v.z)
        .reduce(f64::min)
}

/// Per cell of `grid`: the bore end ([`bore_end_z`] on `mesh`) of the
/// drilled hole whose bore holds the cell's centre (less a cell, so a
/// cell the drill only grazes is not counted), −∞ for cells in no hole.
/// These are the cells the drill forms, which the end mills' reach model
/// calls unreachable; the bore is judged down to its end, and what lies
/// below it is the cavity it breaks into.
pub fn drilled_floor(grid: &HeightGrid, mesh: &Mesh, holes: &[DrillHole]) -> Vec<f64> {
    let mut out = vec![f64::NEG_INFINITY; grid.nx * grid.ny];
    for h in holes {
        let r = 0.5 * h.diameter_mm - grid.cell_mm;
        let Some(end) = bore_end_z(mesh, h, grid.cell_mm) else {
            continue;
        };
        if r <= 0.0 {
            continue;
        }
        let (Some((i0, i1)), Some((j0, j1))) = (
            grid.span(0, h.x - r, h.x + r),
            grid.span(1, h.y - r, h.y + r),
        ) else {
            continue;
        };
        for j in j0..=j1 {
            for i in i0..=i1 {
                let (x, y) = (
                    grid.x0 + i as f64 * grid.cell_mm,
                    grid.y0 + j as f64 * grid.cell_mm,
                );
                if (x - h.x).powi(2) + (y - h.y).powi(2) <= r * r {
                    let f = &mut out[j * grid.nx + i];
                    *f = f.max(end);
                }
            }
        }
    }
    out
}
