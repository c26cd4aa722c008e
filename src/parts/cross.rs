//! The U-joint cross: a centre block and four pins, two on the pitch axis
//! (y) into casing 1's bores and two on the yaw axis (z) into casing 2's.

use super::layout::Layout;
use super::model::{Part, PartKind, PartingDirection};
use crate::geometry::{cuboid, cylinder_between, union_all, Axis, GeometryError};
use nalgebra::{Point3, Vector3};

/// Builds the cross. Each pin runs from inside the block out to the outer
/// face of its lug, so the second shot fills the bore end to end.
pub(super) fn cross(l: &Layout) -> Result<Part, GeometryError> {
    let h = l.cross_half;
    let reach = l.lug_inner + l.lug_t;
    let block = cuboid(Point3::new(-h, -h, -h), Point3::new(h, h, h))?;
    let mesh = union_all(&[
        block,
        cylinder_between(Axis::Y, Point3::origin(), l.pin_r, -reach, reach)?,
        cylinder_between(Axis::Z, Point3::origin(), l.pin_r, -reach, reach)?,
    ])?;
    // Stage 2: the cross's own mold splits on the plane through both pin axes' centre.
    Ok(Part {
        kind: PartKind::Cross,
        mesh,
        features: Vec::new(),
        parting: PartingDirection {
            pull: Vector3::z(),
            plane_mm: 0.0,
        },
    })
}
