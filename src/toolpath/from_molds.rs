//! The pieces the molds stage hands over, turned into their machining
//! frames: each milled piece once per setup, rotated so that setup's face
//! points at the spindle (+z); its stock is the rotated piece's bounding
//! box (the mold pieces are cut from blocks of that size). A further setup
//! carries the triangles it must form, as the molds stage assigned them:
//! those it forms and no earlier setup does (a pin seat bored through a
//! wall under the parting face, a sprue deeper than the reach).

use super::drilling::DrillHole;
use super::PieceToMachine;
use crate::geometry::Mesh;
use crate::molds::{machining_rotation, MachiningSide, Mold, MoldPiece, MoldSet};
use nalgebra::{Point3, Vector3};

/// Every setup of every milled piece of `set`, in file order, cut from
/// `material` (a catalog tooling material).
pub fn pieces_from_molds(set: &MoldSet, material: &str) -> Vec<PieceToMachine> {
    set.pieces()
        .flat_map(|(m, p)| setups_of(m, p, material))
        .collect()
}

/// The openings `p` drills ([`Mold::drilled_openings`]) as holes for its
/// setup with `up` towards the spindle: from its +z face, none otherwise.
fn drill_holes(mold: &Mold, p: &MoldPiece, up: &Vector3<f64>) -> Vec<DrillHole> {
    if (up - Vector3::z()).norm() > 1e-12 {
        return Vec::new();
    }
    mold.drilled_openings(p)
        .into_iter()
        .filter_map(|o| {
            Some(DrillHole {
                name: o.name.clone(),
                drill: o.drill.clone()?,
                x: o.at_mm[0],
                y: o.at_mm[1],
                diameter_mm: o.diameter_mm,
                // Down to where the opening's solid starts, sunk into the
                // part: cavity all the way, so the wall is formed to its end.
                bottom_z: o.start_z_mm,
            })
        })
        .collect()
}

fn setups_of(mold: &Mold, p: &MoldPiece, material: &str) -> Vec<PieceToMachine> {
    let Some(first) = &p.machining_side else {
        return Vec::new();
    };
    let sides: Vec<&MachiningSide> = std::iter::once(first).chain(&p.further_setups).collect();
    let mut out = Vec::new();
    for (k, side) in sides.iter().enumerate() {
        let up = Vector3::from(side.up);
        let cut_faces = if k > 0 {
            Some(p.setup_faces.get(k).cloned().unwrap_or_default())
        } else {
            None
        };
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
            drill_holes: drill_holes(mold, p, &up),
        });
    }
    out
}

/// `mesh` rotated so that `up` points along +z.
fn turned_up(mesh: &Mesh, up: &Vector3<f64>) -> Option<Mesh> {
    let rot = machining_rotation(&up.try_normalize(1e-12)?);
    Some(Mesh::new(
        mesh.vertices
            .iter()
            .map(|v| rot * v)
            .collect::<Vec<Point3<f64>>>(),
        mesh.triangles.clone(),
    ))
}
