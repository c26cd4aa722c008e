//! Molds: the two-stage tooling for gravity-cast urethane, generated from
//! the parts and the moldability declarations.
//!
//! # Purpose and design
//! Stage 1 is one mold per casing half: a block of tooling board around the
//! part (grown by the design's `mold_margin_mm`), split by a parting surface
//! normal to the part's pull direction into `top` and `bottom`, with every
//! core the moldability check declares as its own piece, a pour sprue at the
//! cavity's highest point, vents at its other local high points and
//! registration keys between the halves. Drilled holes are not molded: the
//! cavity is the part with them filled, and the mold lists them as
//! post-operations. Stage 2 holds both stage-1 parts as inserts and forms
//! the U-joint cross between them.
//!
//! Everything is derived from [`ModuleParts`] (meshes, features, parting
//! directions) and the design: no dimension is typed in for one servo.
//! The pieces of a mold, the cavity and the inserts tile the closed block
//! exactly (the tests check the volume identity).

mod checks;
mod error;
pub mod manifest;
pub mod openings;
mod parting;
mod sides;
mod slivers;
pub use sides::{faces_cut_from, machining_rotation};
pub mod solids;
mod stage1;
mod stage2;
mod types;

pub use error::MoldError;
pub use stage1::{
    stage1_mold, Stage1Input, KEY_HEIGHT_PER_CUTTER, SPRUE_DIAMETER_PER_CUTTER,
    VENT_DIAMETER_PER_CUTTER,
};
pub use stage2::{stage2_mold, Stage2Input};
pub use types::*;

use crate::checks::CheckOptions;
use crate::design::ResolvedDesign;
use crate::parts::ModuleParts;
use serde::Serialize;

/// Options of the molds stage that are not part of the design (the design
/// carries the margin, shrinkage and pin-interface clearance).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MoldOptions {
    /// Cell size of the cutter-reachability height fields, mm (the
    /// machinability check's analysis).
    pub machining_grid_mm: f64,
    /// Reach below the holder of the mold cutter, mm: the longest of the
    /// shop's cutters (`CheckOptions::cutters`).
    pub cutter_reach_mm: f64,
    /// The shop's twist drills, largest first: an opening narrower than
    /// the mold cutter is bored with the largest that fits.
    pub drills: Vec<ShopDrill>,
    /// Run the mold checks (reachability, demolding, interference, walls).
    pub run_checks: bool,
}

impl Default for MoldOptions {
    fn default() -> Self {
        MoldOptions::from_checks(&CheckOptions::default())
    }
}

impl MoldOptions {
    /// The mold options that go with a set of design-check options (same
    /// grid and cutter).
    pub fn from_checks(opts: &CheckOptions) -> Self {
        MoldOptions {
            machining_grid_mm: opts.machining_grid_mm,
            // The molds stage reads one reach: the longest the shop has.
            cutter_reach_mm: opts.longest_reach_mm(),
            drills: drills_of(&opts.cutters),
            run_checks: true,
        }
    }
}

/// A twist drill of the shop, as the molds stage sizes openings by it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShopDrill {
    /// Catalog name.
    pub name: String,
    /// Diameter, mm.
    pub diameter_mm: f64,
    /// Deepest hole it drills (its flute length), mm.
    pub reach_mm: f64,
}

/// The twist drills among `cutters`, largest first (ties by name).
fn drills_of(cutters: &[crate::catalog::Cutter]) -> Vec<ShopDrill> {
    let mut d: Vec<ShopDrill> = cutters
        .iter()
        .filter(|c| !c.is_end_mill())
        .map(|c| ShopDrill {
            name: c.name.clone(),
            diameter_mm: c.diameter_mm,
            reach_mm: c.reach_mm,
        })
        .collect();
    d.sort_by(|a, b| {
        b.diameter_mm
            .total_cmp(&a.diameter_mm)
            .then(a.name.cmp(&b.name))
    });
    d
}

/// Diameter of a registration key between two mold halves, in cutter
/// diameters: a round boss the cutter can mill around and its pocket the
/// cutter can plunge, twice the cutter across so the pocket is not a
/// single plunge hole.
pub const KEY_DIAMETER_PER_CUTTER: f64 = 2.0;

/// Smallest block margin around the cavity, mm, that holds a registration
/// key of [`KEY_DIAMETER_PER_CUTTER`] cutter diameters with a cutter-wide
/// wall of board on either side of its pocket (the thinnest wall the
/// cutter can leave, shared/spec/module.md).
pub fn min_mold_margin_mm(cutter_diameter_mm: f64) -> f64 {
    (KEY_DIAMETER_PER_CUTTER + 2.0) * cutter_diameter_mm
}

/// Builds the stage-1 molds (one per casing half) and the stage-2 overmold
/// of a module, with their checks.
///
/// Inputs: the resolved design (cutter, margin, shrinkage, pin-interface
/// clearance), the parts (meshes, declared cores and drilled holes,
/// parting directions). Output: plain data; nothing is written.
pub fn build_molds(
    design: &ResolvedDesign,
    parts: &ModuleParts,
    opts: &MoldOptions,
) -> Result<MoldSet, MoldError> {
    let cutter = design.cutter_diameter_mm;
    let min_margin = min_mold_margin_mm(cutter);
    // NaN fails this test too.
    if design.mold_margin_mm.is_nan() || design.mold_margin_mm < min_margin {
        return Err(MoldError::BadOption {
            field: "mold_margin_mm",
            value: design.mold_margin_mm,
            allowed: format!(
                "at least {min_margin:.2} mm (a key of {KEY_DIAMETER_PER_CUTTER} cutter diameters with a cutter-wide wall each side)"
            ),
        });
    }
    if !(design.shrinkage_percent.is_finite() && (0.0..=5.0).contains(&design.shrinkage_percent)) {
        return Err(MoldError::BadOption {
            field: "shrinkage_percent",
            value: design.shrinkage_percent,
            allowed: "0 to 5 percent".into(),
        });
    }
    // The casings' molds are independent: on rayon's pool, each result in
    // the casings' order (so the first error reported is the first casing's).
    use rayon::prelude::*;
    let molds: Vec<Result<Mold, MoldError>> = parts
        .casting
        .par_iter()
        .map(|plan| {
            stage1_mold(&Stage1Input {
                part: parts.part(plan.part),
                plan,
                margin_mm: design.mold_margin_mm,
                shrinkage_percent: design.shrinkage_percent,
                cutter_mm: cutter,
                cutter_reach_mm: opts.cutter_reach_mm,
                drills: &opts.drills,
            })
        })
        .collect();
    let mut molds = molds.into_iter().collect::<Result<Vec<_>, _>>()?;
    let overmold = stage2_mold(&Stage2Input {
        parts,
        casings: [&molds[0].formed_part, &molds[1].formed_part],
        margin_mm: design.mold_margin_mm,
        cutter_mm: cutter,
        cutter_reach_mm: opts.cutter_reach_mm,
        drills: &opts.drills,
    })?;
    molds.push(overmold);
    let checks = if opts.run_checks {
        check_molds(&molds, design, parts, opts)
    } else {
        Vec::new()
    };
    Ok(MoldSet { molds, checks })
}

/// The checks of built molds (what [`build_molds`] adds with
/// `opts.run_checks`): a caller with other work that reads only the molds
/// (their programs) can build them without checks and run these beside it.
pub fn check_molds(
    molds: &[Mold],
    design: &ResolvedDesign,
    parts: &ModuleParts,
    opts: &MoldOptions,
) -> Vec<crate::checks::CheckResult> {
    use rayon::prelude::*;
    // Each mold's rows in order, the molds on rayon's pool.
    molds
        .par_iter()
        .map(|m| checks::mold_checks(m, parts, design.cutter_diameter_mm, opts))
        .collect::<Vec<_>>()
        .concat()
}
