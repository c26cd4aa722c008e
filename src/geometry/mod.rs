//! Geometry kernel: the project's own triangle mesh, primitives, rigid
//! transforms, booleans and the watertightness check every output passes.
//!
//! # Purpose and design
//! Parts are built as solids: closed, outward-oriented triangle meshes in
//! millimetres. [`Mesh`] is plain data (vertices and triangles) that converts
//! by copying to the crates doing the heavy lifting: `boolmesh` for the
//! booleans (the crate measured robust on flush faces and long chains, see
//! `shared/reference/geometry-kernel.md`), `parry3d-f64` for collision and
//! mass properties, `stl_io` for files. Nothing here knows about servos or
//! casings; the `parts` stage composes these operations into features.
//!
//! Curved surfaces are faceted. [`segments_for_radius`] chooses the facet
//! count from a chord tolerance, so a cylinder's volume is that of its
//! regular polygon, which tests compare against the closed form.

mod boolean;
mod columns;
mod error;
mod mesh;
mod primitives;
mod repair;
mod validate;

#[cfg(feature = "boolean-trace")]
pub use boolean::trace;
pub use boolean::{difference, difference_all, intersection, shared_volume, union, union_all};
pub use columns::{for_each_crossing, ColumnGrid, Facing};
pub use error::GeometryError;
pub use mesh::{Aabb, Mesh};
pub use primitives::{
    cuboid, cylinder_between, extrude_convex, rounded_box, segments_for_radius, Axis,
};
pub use validate::{check_solid, SolidReport};
