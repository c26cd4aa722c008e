//! A closed-form piece for the toolpath tests: a block with a rounded
//! pocket, whose every program result can be judged by hand (the mold
//! pieces themselves come from the molds stage).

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
