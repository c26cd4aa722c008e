//! The pieces the molds stage hands over, turned into their machining
//! frames: each milled piece once per setup, rotated so that setup's face
//! points at the spindle (+z); its stock is the rotated piece's bounding
//! box (the mold pieces are cut from blocks of that size). A further setup
//! carries the triangles it must form: those it sees and no earlier setup
//! does (a pin seat bored through a wall under the parting face).

use super::PieceToMachine;
use crate::geometry::Mesh;
use crate::molds::{faces_cut_from, MachiningSide, MoldPiece, MoldSet};
use nalgebra::{Point3, Rotation3, Vector3};

/// Every setup of every milled piece of `set`, in file order, cut from
/// `material` (a catalog tooling material).
pub fn pieces_from_molds(set: &MoldSet, material: &str) -> Vec<PieceToMachine> {
    set.pieces()
        .flat_map(|(_, p)| setups_of(p, material))
        .collect()
}

fn setups_of(p: &MoldPiece, material: &str) -> Vec<PieceToMachine> {
    let Some(first) = &p.machining_side else {
        return Vec::new();
    };
    let sides: Vec<&MachiningSide> = std::iter::once(first).chain(&p.further_setups).collect();
    let mut seen_before = vec![false; p.mesh.triangles.len()];
    let mut out = Vec::new();
    for (k, side) in sides.iter().enumerate() {
        let up = Vector3::from(side.up);
        let seen = faces_cut_from(&p.mesh, &up);
        let cut_faces = (k > 0).then(|| {
            seen.iter()
                .zip(&seen_before)
                .map(|(&s, &b)| s && !b)
                .collect::<Vec<bool>>()
        });
        for (b, s) in seen_before.iter_mut().zip(&seen) {
            *b |= s;
        }
        let Some(mesh) = turned_up(&p.mesh, &up) else {
            continue;
        };
        let Some(b) = mesh.aabb() else { continue };
        out.push(PieceToMachine {
            name: if k == 0 {
                p.file_stem.clone()
            } else {
                format!("{}_setup{}", p.file_stem, k + 1)
            },
            mold_piece: p.file_stem.clone(),
            setup: k + 1,
            side: side.face.clone(),
            mesh,
            cut_faces,
            stock_min: [b.min.x, b.min.y, b.min.z],
            stock_max: [b.max.x, b.max.y, b.max.z],
            material: material.to_string(),
        });
    }
    out
}

/// `mesh` rotated so that `up` points along +z.
fn turned_up(mesh: &Mesh, up: &Vector3<f64>) -> Option<Mesh> {
    let up = up.try_normalize(1e-12)?;
    let rot = Rotation3::rotation_between(&up, &Vector3::z())
        .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
    Some(Mesh::new(
        mesh.vertices
            .iter()
            .map(|v| rot * v)
            .collect::<Vec<Point3<f64>>>(),
        mesh.triangles.clone(),
    ))
}
