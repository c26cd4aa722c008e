//! Moves of one operation and the builder that links passes safely.

use super::cutter::Tool;
use super::drop_cutter::DropCutter;
use super::height_grid::HeightGrid;
use serde::Serialize;

/// One straight move, to a tip position in mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Move {
    /// Where the tip goes.
    pub to: [f64; 3],
    /// G0 (rapid) rather than G1.
    pub rapid: bool,
    /// Feed of a G1 move, mm/min (0 for rapids).
    pub feed_mm_per_min: f64,
}

/// What an operation does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OperationKind {
    /// Z-level clearing with stock to leave.
    Roughing,
    /// Drop-cutter raster over the whole piece.
    FinishingRaster,
    /// Constant-z contours on the steep walls.
    FinishingWaterline,
    /// Raster and waterline with a smaller cutter where the finishing
    /// cutter could not reach.
    Rest,
    /// Single plunges of a ball where the passes left material it reaches
    /// (a bore barely wider than the cutter, which no raster row crosses
    /// at its centre).
    RestPlunge,
    /// Peck drilling of the holes narrower than every end mill (a mold's
    /// vents and sprue), from the block's outer face through to the cavity.
    Drilling,
}

/// One operation of one tool.
#[derive(Debug, Clone, PartialEq)]
pub struct Operation {
    /// What it does.
    pub kind: OperationKind,
    /// The cutter.
    pub tool: Tool,
    /// Its moves, starting with a rapid at the safe height.
    pub moves: Vec<Move>,
}

/// The heights that keep moves clear of the stock, mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    /// Height of the rapid traverses (above the stock's top).
    pub safe_z: f64,
    /// Where a rapid descent stops and the feed takes over (above the
    /// stock's top, below `safe_z`).
    pub approach_z: f64,
}

/// A cutter-location surface: the drop-cutter plus the lowest height the
/// tool may go to (its reach below the stock top, or the stock bottom).
pub struct ClSurface<'a> {
    /// The drop-cutter.
    pub dc: &'a DropCutter,
    /// Lowest tip height allowed, mm.
    pub floor_z: f64,
    /// Added to every height (stock to leave for roughing), mm.
    pub offset_z: f64,
    /// The cells the tool works in (a further setup's zone); outside them
    /// the tip stays on the stock top, z = 0. `None`: everywhere.
    pub within: Option<&'a CellMask>,
}

/// A set of cells of a grid.
#[derive(Debug, Clone)]
pub struct CellMask {
    /// The grid's shape (its heights unused).
    pub grid: HeightGrid,
    /// Per cell, row-major.
    pub cells: Vec<bool>,
}

impl CellMask {
    /// Whether the cell holding (x, y) is in the set (points off the grid
    /// take the nearest cell).
    pub fn contains(&self, x: f64, y: f64) -> bool {
        let g = &self.grid;
        let i = ((x - g.x0) / g.cell_mm)
            .round()
            .clamp(0.0, g.nx as f64 - 1.0) as usize;
        let j = ((y - g.y0) / g.cell_mm)
            .round()
            .clamp(0.0, g.ny as f64 - 1.0) as usize;
        self.cells[j * g.nx + i]
    }
}

impl ClSurface<'_> {
    /// Tip height at (x, y), mm.
    pub fn z(&self, x: f64, y: f64) -> f64 {
        if self.within.is_some_and(|m| !m.contains(x, y)) {
            return 0.0;
        }
        self.dc
            .tip_z(x, y)
            .map_or(self.floor_z, |z| (z + self.offset_z).max(self.floor_z))
    }

    /// Highest tip height along the straight (x, y) line from a to b,
    /// sampled every `step` mm.
    pub fn max_along(&self, a: [f64; 2], b: [f64; 2], step: f64) -> f64 {
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        let n = (len / step).ceil().max(1.0) as usize;
        (0..=n)
            .map(|k| {
                let t = k as f64 / n as f64;
                self.z(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
            })
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// Builds an operation's moves: passes joined by short feed links where
/// the tool can stay down, by retract-rapid-descend elsewhere.
pub struct PathBuilder<'a> {
    tool: &'a Tool,
    clear: Clearance,
    moves: Vec<Move>,
    pos: Option<[f64; 3]>,
    /// Longest feed link, mm.
    pub max_link_mm: f64,
    /// Lift links over the surface (finishing) or only link where the
    /// tool can stay at its height (roughing).
    pub lift_links: bool,
}

impl<'a> PathBuilder<'a> {
    /// An empty path for `tool`.
    pub fn new(tool: &'a Tool, clear: Clearance) -> Self {
        PathBuilder {
            tool,
            clear,
            moves: Vec::new(),
            pos: None,
            max_link_mm: 8.0 * tool.radius_mm,
            lift_links: true,
        }
    }

    fn push(&mut self, to: [f64; 3], rapid: bool, feed: f64) {
        if self.pos == Some(to) {
            return;
        }
        self.moves.push(Move {
            to,
            rapid,
            feed_mm_per_min: if rapid { 0.0 } else { feed },
        });
        self.pos = Some(to);
    }

    /// A cutting move to `p`.
    pub fn feed_to(&mut self, p: [f64; 3]) {
        let down = self.pos.is_some_and(|q| {
            p[2] < q[2] - 1e-9 && (p[0] - q[0]).abs() < 1e-9 && (p[1] - q[1]).abs() < 1e-9
        });
        let f = if down {
            self.tool.plunge_mm_per_min
        } else {
            self.tool.feed_mm_per_min
        };
        self.push(p, false, f);
    }

    /// Up to the safe height (if down), across, down to `p`.
    fn travel_to(&mut self, p: [f64; 3]) {
        if let Some(q) = self.pos {
            self.push([q[0], q[1], self.clear.safe_z], true, 0.0);
        }
        self.push([p[0], p[1], self.clear.safe_z], true, 0.0);
        self.push([p[0], p[1], self.clear.approach_z.max(p[2])], true, 0.0);
        self.push(p, false, self.tool.plunge_mm_per_min);
    }

    /// Starts a pass at `p`: a feed link from the current position over
    /// `cl` where short and clear, else a travel.
    pub fn start_pass(&mut self, p: [f64; 3], cl: &ClSurface) {
        let Some(q) = self.pos else {
            return self.travel_to(p);
        };
        let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
        if d > self.max_link_mm {
            return self.travel_to(p);
        }
        // The tool stays above the cutter-location surface along the link.
        let step = (0.25 * self.tool.radius_mm).min(0.2);
        let top = cl.max_along([q[0], q[1]], [p[0], p[1]], step);
        let lift = q[2].max(p[2]);
        if !self.lift_links {
            // Roughing: stay at the level only where the whole link may be
            // cut at it (the surface carries the stock to leave).
            if top <= lift + 1e-9 && (p[2] - q[2]).abs() < 1e-9 {
                return self.feed_to(p);
            }
            return self.travel_to(p);
        }
        if d < 1e-6 {
            return self.feed_to(p);
        }
        let z = top.max(lift) + 0.2;
        if z >= self.clear.approach_z {
            return self.travel_to(p);
        }
        self.feed_to([q[0], q[1], z]);
        self.feed_to([p[0], p[1], z]);
        self.feed_to(p);
    }

    /// The moves, ending retracted to the safe height.
    pub fn finish(mut self) -> Vec<Move> {
        if let Some(q) = self.pos {
            self.push([q[0], q[1], self.clear.safe_z], true, 0.0);
        }
        self.moves
    }
}
