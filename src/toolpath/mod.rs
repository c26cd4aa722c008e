//! Toolpaths: CNC programs that cut each mold piece from tooling board on a
//! 3-axis mill, verified by simulating them on a height-field stock.
//!
//! For each setup of each piece, seen from that setup's side (+z towards
//! the spindle):
//! 1. **roughing** ([`roughing`]): z-levels with the largest flat cutter
//!    that reaches the cavity, leaving the table's stock to leave;
//! 2. **finishing** ([`raster`], [`waterline`]): a drop-cutter raster with
//!    the largest ball that reaches, stepover set by the scallop height, and
//!    constant-z contours on the walls steeper than 45°;
//! 3. **rest** ([`reach`]): the same with the smallest ball, only where the
//!    finishing ball cannot reach;
//! 4. **rest plunges**: the program is simulated, and every cell it left
//!    that the reach model says a ball reaches gets that ball plunged where
//!    the model's minimum is taken (a bore barely wider than the ball);
//! 5. **drilling** ([`drilling`]): the vents and sprue narrower than every
//!    end mill are peck-drilled from the block's outer face.
//!
//! A piece no single side serves ([`from_molds`]) is cut first from its
//! parting face and then from the sides that see the rest; a further
//! setup works only over the footprint of the faces it must form, down to
//! a little past the lowest of them, and is verified there.
//!
//! Heights come from an exact drop-cutter against the triangle mesh
//! ([`drop_cutter`]); the program ([`gcode`]) is read back and simulated
//! ([`simulate`], [`verify`]) to find gouges and leftover material; times
//! are path length over feed plus rapids and tool changes
//! ([`time_estimate`]).
//!
//! Units: mm, mm/min, s. The program's work zero is the stock's (x, y)
//! minimum corner on its top face.

pub mod cutter;
pub mod drilling;
pub mod drop_cutter;
mod error;
pub mod from_molds;
pub mod gcode;
pub mod height_grid;
pub mod path;
pub mod plan;
pub mod raster;
pub mod reach;
pub mod reference;
pub mod roughing;
pub mod simulate;
pub mod time_estimate;
pub mod verify;
pub mod waterline;

pub use cutter::{CutterShape, Tool};
pub use error::ToolpathError;
pub use from_molds::pieces_from_molds;
pub use plan::{plan_piece, PieceToolpaths};

use crate::catalog::Catalog;
use crate::geometry::Mesh;
use serde::Serialize;

/// A piece to machine in one setup, in that setup's machining frame: +z
/// points to the spindle, the stock box holds the piece.
#[derive(Debug, Clone)]
pub struct PieceToMachine {
    /// Name (the program's file stem): the mold piece's stem for its first
    /// setup, `<stem>_setup<k>` for a further one.
    pub name: String,
    /// The mold piece's file stem.
    pub mold_piece: String,
    /// Setup number, 1 for the first.
    pub setup: usize,
    /// The piece's face towards the spindle in this setup, e.g. `+y`.
    pub side: String,
    /// The piece's solid.
    pub mesh: Mesh,
    /// The triangles a further setup must form (those no earlier setup
    /// sees); `None` for a first setup, which cuts all it sees.
    pub cut_faces: Option<Vec<bool>>,
    /// Stock box minimum corner, mm.
    pub stock_min: [f64; 3],
    /// Stock box maximum corner, mm.
    pub stock_max: [f64; 3],
    /// The stock material (a catalog `machining` table's material).
    pub material: String,
    /// Holes this setup drills (in this frame): the openings no end mill
    /// fits, from the face towards the spindle.
    pub drill_holes: Vec<drilling::DrillHole>,
}

impl PieceToMachine {
    /// A piece cut whole in one setup from its `+z` face.
    pub fn one_setup(name: &str, mesh: Mesh, lo: [f64; 3], hi: [f64; 3], material: &str) -> Self {
        PieceToMachine {
            name: name.into(),
            mold_piece: name.into(),
            setup: 1,
            side: "+z".into(),
            mesh,
            cut_faces: None,
            stock_min: lo,
            stock_max: hi,
            material: material.into(),
            drill_holes: Vec::new(),
        }
    }
}

/// Settings of the toolpath stage.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ToolpathOptions {
    /// Grid of the waterline sampling, reach and stock simulation, mm.
    pub grid_mm: f64,
    /// Rapid height above the stock top, mm.
    pub clearance_mm: f64,
    /// Positioning repeatability of the mill added to the leftover limit, mm.
    pub repeatability_mm: f64,
}

impl Default for ToolpathOptions {
    fn default() -> Self {
        ToolpathOptions {
            grid_mm: 0.2,
            clearance_mm: 5.0,
            repeatability_mm: 0.005,
        }
    }
}

/// All pieces' toolpaths.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToolpathSet {
    /// Settings used.
    pub options: ToolpathOptions,
    /// Per piece.
    pub pieces: Vec<PieceToolpaths>,
    /// The shop's tool table (every catalog cutter, numbered).
    #[serde(skip)]
    pub tool_table: String,
}

/// Numbers the catalog's cutters (1, 2, ... in name order): the shop's
/// tool table, the same in every program.
pub fn numbered_cutters(cat: &Catalog) -> Vec<(u32, &crate::catalog::Cutter)> {
    cat.cutters
        .values()
        .enumerate()
        .map(|(k, c)| (k as u32 + 1, c))
        .collect()
}

/// The stock's face towards the spindle, mm²: what a piece's passes and
/// simulation scale with.
fn face_area_mm2(p: &PieceToMachine) -> f64 {
    (p.stock_max[0] - p.stock_min[0]) * (p.stock_max[1] - p.stock_min[1])
}

/// Plans every piece.
pub fn plan_pieces(
    pieces: &[PieceToMachine],
    cat: &Catalog,
    opts: &ToolpathOptions,
) -> Result<ToolpathSet, ToolpathError> {
    use rayon::prelude::*;
    let cutters = numbered_cutters(cat);
    // Each piece on its own core (the pieces share nothing), the largest
    // stock faces first: the cores take the next piece as they free up, so
    // the last to start are the quick ones and none waits long on a big
    // one (longest-first scheduling). Results in the pieces' order, so the
    // set is the same on any core count.
    let mut order: Vec<usize> = (0..pieces.len()).collect();
    order.sort_by(|&a, &b| face_area_mm2(&pieces[b]).total_cmp(&face_area_mm2(&pieces[a])));
    let next = std::sync::atomic::AtomicUsize::new(0);
    let take = || {
        let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        order.get(k).copied()
    };
    let mut planned: Vec<(usize, Result<PieceToolpaths, ToolpathError>)> = (0
        ..rayon::current_num_threads().min(pieces.len()))
        .into_par_iter()
        .flat_map_iter(|_| {
            std::iter::from_fn(take).map(|k| {
                let p = &pieces[k];
                let planned = cat
                    .machining
                    .values()
                    .find(|m| m.material == p.material)
                    .ok_or_else(|| ToolpathError::NoMachiningTable(p.material.clone()))
                    .and_then(|m| plan_piece(p, &cutters, m, opts));
                (k, planned)
            })
        })
        .collect();
    planned.sort_by_key(|(k, _)| *k);
    let out = planned
        .into_iter()
        .map(|(_, p)| p)
        .collect::<Result<Vec<_>, _>>()?;
    let all: Vec<Tool> = match cat.machining.values().next() {
        Some(m) => cutters
            .iter()
            .map(|(n, c)| Tool::from_catalog(*n, c, m))
            .collect(),
        None => Vec::new(),
    };
    Ok(ToolpathSet {
        options: *opts,
        pieces: out,
        tool_table: gcode::tool_table(&all),
    })
}
