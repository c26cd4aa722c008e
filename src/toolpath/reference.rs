//! Pieces for the toolpath tests and benchmark: a closed-form block with a
//! rounded pocket, whose every program result can be judged by hand, and
//! the reference design's mold pieces as the build programs them.

use super::PieceToMachine;
use crate::geometry::{cuboid, difference, rounded_box, Axis, GeometryError};
use nalgebra::Point3;

/// A 60 × 40 × 20 mm block with a 40 × 24 × 12 mm pocket whose corners are
/// rounded to 4 mm (vertical walls, a flat floor): the closed-form piece.
pub fn pocket_block() -> Result<PieceToMachine, GeometryError> {
    let block = cuboid(Point3::new(0.0, 0.0, 0.0), Point3::new(60.0, 40.0, 20.0))?;
    let pocket = rounded_box(
        Point3::new(10.0, 8.0, 8.0),
        Point3::new(50.0, 32.0, 25.0),
        Axis::Z,
        4.0,
    )?;
    Ok(PieceToMachine::one_setup(
        "pocket_block",
        difference(&block, &pocket)?,
        [0.0, 0.0, 0.0],
        [60.0, 40.0, 20.0],
        "tooling-board-md",
    ))
}

/// The reference design's mold set (the built-in catalog's defaults, molds
/// built without their checks) and every setup of its milled pieces in
/// their machining frames: what `modgen build` programs.
pub fn reference_mold_setups(
) -> Result<(crate::molds::MoldSet, Vec<PieceToMachine>), Box<dyn std::error::Error + Send + Sync>>
{
    let cat = crate::catalog::load_builtin()?;
    let d = crate::design::resolve(&Default::default(), &cat)?;
    let parts = crate::parts::build_module(&d)?;
    let opts = crate::molds::MoldOptions {
        run_checks: false,
        ..Default::default()
    };
    let set = crate::molds::build_molds(&d, &parts, &opts)?;
    let pieces = super::pieces_from_molds(&set, &d.tooling_material.name);
    Ok((set, pieces))
}
