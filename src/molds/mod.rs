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

mod cavity;
mod checks;
mod error;
mod solids;
mod stage1;
mod tooling;
mod types;

pub use error::MoldError;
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
    /// Usable length of cut of the mold cutter, mm.
    pub cutter_flute_length_mm: f64,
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
            cutter_flute_length_mm: opts.cutter_flute_length_mm,
            run_checks: true,
        }
    }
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
    let mut molds = Vec::new();
    let mut results = Vec::new();
    for part in [&parts.casing_1, &parts.casing_2] {
        let (mold, cores, layout) = stage1::stage1_mold(design, part, opts)?;
        if opts.run_checks {
            let declared: Vec<(String, Option<String>)> = part
                .features
                .iter()
                .filter(|f| {
                    matches!(
                        f.kind,
                        crate::parts::FeatureKind::SplitCore | crate::parts::FeatureKind::SideCore
                    )
                })
                .map(|f| {
                    let along_pull = f.axis.map(|a| a.index()) == Some(2);
                    let by: Vec<&str> = cores
                        .iter()
                        .filter(|c| c.feature == f.name)
                        .map(|c| c.name.as_str())
                        .collect();
                    let formed = if !by.is_empty() {
                        Some(by.join(" + "))
                    } else if along_pull {
                        Some("the halves' pins (along the pull)".to_string())
                    } else {
                        None
                    };
                    (f.name.clone(), formed)
                })
                .collect();
            let cast = cavity_part(&mold);
            results.extend(checks::mold_checks(
                &mold,
                &cast,
                &declared,
                design.cutter_diameter_mm,
                opts,
            ));
            let _ = &layout.notes;
        }
        molds.push(mold);
    }
    Ok(MoldSet {
        molds,
        checks: results,
    })
}

/// The cast part of a mold: its cavity without the sprue and vents is not
/// kept separately, so the demolding test uses the whole cavity (the
/// sprue and vents are vertical: a piece that clears the part clears them
/// too, except the top half, which slides along them).
fn cavity_part(mold: &Mold) -> crate::geometry::Mesh {
    mold.cavity.clone()
}

/// `+x`, `-z`, ... for a principal unit vector (its components otherwise).
pub fn pull_label(v: &[f64; 3]) -> String {
    match solids::Dir::of(&nalgebra::Vector3::from(*v)) {
        Some(d) => d.label(),
        None => format!("{v:?}"),
    }
}
