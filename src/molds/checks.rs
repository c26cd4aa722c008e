//! Checks on every mold, in the design checks' form: pieces watertight,
//! the closed block tiled exactly (pieces + cavity + inserts), no two
//! solids overlapping, every piece pulling free of the cast part, cut from
//! one side, reachable by the cutter from that side (the machinability
//! check's height-field analysis), no wall thinner than the cutter, and
//! every declared core formed by a piece.

use super::solids::first_hit;
use super::tooling::intersect;
use super::types::{Mold, PieceKind};
use super::MoldOptions;
use crate::checks::machinability::{mold_height_field, unreachable_regions, MoldHalf};
use crate::checks::walls::wall_thickness;
use crate::checks::{Bound, CheckResult};
use crate::geometry::{check_solid, Mesh};
use nalgebra::{Point3, Rotation3, Vector3};

/// Allowed mismatch of the volume identity and of overlaps, mm³: the
/// sub-micrometre inflation of core cuts (see `tooling::halves`).
pub const VOLUME_TOLERANCE_MM3: f64 = 0.05;

/// The checks of one mold; `cast` is the part as cast (the solid the
/// pieces must pull free of), `declared` the cores the moldability check
/// declares with the piece that forms each (None: not formed).
pub fn mold_checks(
    mold: &Mold,
    cast: &Mesh,
    declared: &[(String, Option<String>)],
    cutter_mm: f64,
    opts: &MoldOptions,
) -> Vec<CheckResult> {
    let name = &mold.name;
    let mut out = Vec::new();
    // Watertight.
    let leaky: Vec<String> = mold
        .pieces
        .iter()
        .filter_map(|p| {
            check_solid(&p.file_stem, &p.mesh)
                .err()
                .map(|e| e.to_string())
        })
        .collect();
    out.push(CheckResult::new(
        format!("mold_watertight_{name}"),
        leaky.len() as f64,
        0.0,
        "count",
        Bound::AtMost,
        if leaky.is_empty() {
            format!("{} pieces closed and outward-oriented", mold.pieces.len())
        } else {
            leaky.join("; ")
        },
    ));
    // Volume identity: block = pieces + cavity + inserts.
    let pieces: f64 = mold.pieces.iter().map(|p| p.mesh.signed_volume()).sum();
    let block = mold.block_volume_m3 * 1e9;
    let rest = mold.cavity.signed_volume() + mold.insert_volume_m3 * 1e9;
    let mismatch = (block - pieces - rest).abs();
    out.push(CheckResult::new(
        format!("mold_volume_identity_{name}"),
        mismatch,
        VOLUME_TOLERANCE_MM3,
        "mm3",
        Bound::AtMost,
        format!("block {block:.3} mm3 = pieces {pieces:.3} + cavity and inserts {rest:.3} mm3, to {mismatch:.2e} mm3"),
    ));
    // Overlaps: every pair of pieces, and each piece with the cavity.
    let mut solids: Vec<(&str, &Mesh)> = mold
        .pieces
        .iter()
        .map(|p| (p.name.as_str(), &p.mesh))
        .collect();
    solids.push(("cavity", &mold.cavity));
    let mut overlap = 0.0;
    let mut worst = String::new();
    for i in 0..solids.len() {
        for j in i + 1..solids.len() {
            let v = match intersect(solids[i].1, solids[j].1) {
                Ok(Some(m)) => m.signed_volume().max(0.0),
                Ok(None) => 0.0,
                Err(e) => {
                    worst = format!("{} x {}: {e}", solids[i].0, solids[j].0);
                    f64::NAN
                }
            };
            if v > 1e-9 && worst.is_empty() {
                worst = format!("{} x {} {v:.3} mm3", solids[i].0, solids[j].0);
            }
            overlap += v;
        }
    }
    out.push(CheckResult::new(
        format!("mold_interference_{name}"),
        overlap,
        VOLUME_TOLERANCE_MM3,
        "mm3",
        Bound::AtMost,
        if worst.is_empty() {
            format!("no two of {} solids overlap", solids.len())
        } else {
            format!("overlap: {worst}")
        },
    ));
    // Demolding: rays from each piece face along its pull must not enter
    // the cast part within the block's size.
    let reach = (Point3::from(mold.block_max_mm) - Point3::from(mold.block_min_mm)).norm();
    let mut blocked = 0.0;
    let mut where_ = String::new();
    for p in &mold.pieces {
        if p.kind == PieceKind::Sleeve {
            continue;
        }
        let d = Vector3::from(p.pull_direction);
        let a = demold_blocked_area(&p.mesh, cast, &d, reach);
        if a > 0.0 && where_.is_empty() {
            where_ = format!("{} hits the part over {a:.1} mm2", p.name);
        }
        blocked += a;
    }
    out.push(CheckResult::new(
        format!("mold_demold_{name}"),
        blocked,
        0.0,
        "mm2",
        Bound::AtMost,
        if where_.is_empty() {
            "every piece pulls along its direction without touching the cast part".into()
        } else {
            where_
        },
    ));
    // One machining side.
    let flagged: Vec<String> = mold
        .pieces
        .iter()
        .filter(|p| p.machining_side.is_none())
        .map(|p| {
            format!(
                "{}: {}",
                p.name,
                p.machining_flag.clone().unwrap_or_default()
            )
        })
        .collect();
    out.push(CheckResult::new(
        format!("mold_one_side_{name}"),
        flagged.len() as f64,
        0.0,
        "count",
        Bound::AtMost,
        if flagged.is_empty() {
            "every piece is cut from one side".into()
        } else {
            flagged.join("; ")
        },
    ));
    // Reachability and walls from each piece's machining side.
    let mut unreached = 0.0;
    let mut thinnest = f64::INFINITY;
    let mut reach_detail = Vec::new();
    for p in &mold.pieces {
        let Some(side) = &p.machining_side else {
            continue;
        };
        let up = Vector3::from(side.up);
        let (area, depth) = unreachable_from(&p.mesh, &up, cutter_mm, opts);
        if area > 0.0 {
            reach_detail.push(format!(
                "{} {area:.1} mm2 (cavity {depth:.1} mm deep)",
                p.name
            ));
        }
        unreached += area;
        let w = wall_thickness(&p.file_stem, &p.mesh, &up, &[], |_, _| false, cutter_mm);
        thinnest = thinnest.min(w.min_mm);
    }
    out.push(CheckResult::new(
        format!("mold_reach_{name}"),
        unreached,
        0.0,
        "mm2",
        Bound::AtMost,
        if reach_detail.is_empty() {
            format!("the {cutter_mm} mm cutter reaches every surface of the one-side pieces")
        } else {
            format!(
                "unreached by the {cutter_mm} mm cutter ({} mm flutes): {}",
                opts.cutter_flute_length_mm,
                reach_detail.join(", ")
            )
        },
    ));
    out.push(CheckResult::new(
        format!("mold_wall_{name}"),
        thinnest,
        cutter_mm,
        "mm",
        Bound::AtLeast,
        format!("thinnest wall of the one-side pieces across their machining direction {thinnest:.2} mm"),
    ));
    let missing: Vec<&str> = declared
        .iter()
        .filter(|(_, p)| p.is_none())
        .map(|(f, _)| f.as_str())
        .collect();
    out.push(CheckResult::new(
        format!("mold_cores_{name}"),
        missing.len() as f64,
        0.0,
        "count",
        Bound::AtMost,
        if missing.is_empty() {
            format!(
                "every declared core is formed: {}",
                declared
                    .iter()
                    .map(|(f, p)| format!("{f} by {}", p.clone().unwrap_or_default()))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        } else {
            format!("declared but not formed by a piece: {}", missing.join(", "))
        },
    ));
    out
}

/// Area of the faces of `piece` whose ray along `pull` enters `part`
/// within `reach` mm (starting a hair inside the piece, so faces lying on
/// the part do not count as hits).
pub fn demold_blocked_area(piece: &Mesh, part: &Mesh, pull: &Vector3<f64>, reach: f64) -> f64 {
    let d = pull.normalize();
    let mut area = 0.0;
    for t in 0..piece.triangles.len() {
        let n = piece.triangle_normal(t);
        let a = 0.5 * n.norm();
        if a < 1e-9 {
            continue;
        }
        let n = n / (2.0 * a);
        let tri = piece.triangle_points(t);
        let c = Point3::from((tri[0].coords + tri[1].coords + tri[2].coords) / 3.0);
        let o = c - n * 1e-4;
        if let Some((s, hit)) = first_hit(part, &o, &d) {
            let hn = part.triangle_normal(hit);
            if s < reach && hn.dot(&d) < 0.0 {
                area += a;
            }
        }
    }
    area
}

/// Unreachable area (mm²) and depth (mm) of a piece machined with `up`
/// towards the spindle: the machinability check's rest-material analysis
/// on the piece's upper envelope.
fn unreachable_from(mesh: &Mesh, up: &Vector3<f64>, cutter: f64, opts: &MoldOptions) -> (f64, f64) {
    let rot = Rotation3::rotation_between(up, &Vector3::z())
        .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
    let m = Mesh::new(
        mesh.vertices.iter().map(|p| rot * p).collect(),
        mesh.triangles.clone(),
    );
    let Some(b) = m.aabb() else { return (0.0, 0.0) };
    // The field the check builds for a +pull half is minus the upper
    // envelope; negated it is the surface the cutter meets from above.
    let mut hf = mold_height_field(&m, -b.min.z, MoldHalf::Top, opts.machining_grid_mm, cutter);
    for h in &mut hf.height {
        *h = -*h;
    }
    let (depth, regions) = unreachable_regions(&hf, cutter, opts.cutter_flute_length_mm);
    (regions.iter().map(|r| r.area_mm2).sum(), depth)
}
