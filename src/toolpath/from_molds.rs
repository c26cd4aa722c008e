//! The pieces the molds stage hands over, turned into their machining
//! frames: each piece with a machining side is rotated so that side's
//! outward axis points at the spindle (+z); its stock is the rotated
//! piece's bounding box (the mold pieces are cut from blocks of that size).

use super::PieceToMachine;
use crate::geometry::Mesh;
use crate::molds::MoldSet;
use nalgebra::{Point3, Rotation3, Vector3};

/// Every piece of `set` with a machining side, in file order, cut from
/// `material` (a catalog tooling material).
pub fn pieces_from_molds(set: &MoldSet, material: &str) -> Vec<PieceToMachine> {
    set.pieces()
        .filter_map(|(_, p)| {
            let side = p.machining_side.as_ref()?;
            let up = Vector3::new(side.up[0], side.up[1], side.up[2]).try_normalize(1e-12)?;
            let rot = Rotation3::rotation_between(&up, &Vector3::z()).unwrap_or_else(|| {
                Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
            });
            let mesh = Mesh::new(
                p.mesh
                    .vertices
                    .iter()
                    .map(|v| rot * v)
                    .collect::<Vec<Point3<f64>>>(),
                p.mesh.triangles.clone(),
            );
            let b = mesh.aabb()?;
            Some(PieceToMachine {
                name: p.file_stem.clone(),
                mesh,
                stock_min: [b.min.x, b.min.y, b.min.z],
                stock_max: [b.max.x, b.max.y, b.max.z],
                material: material.to_string(),
            })
        })
        .collect()
}
