//! Stage 1: one mold per casing half.

use super::cavity::{filled_part, high_points, openings, scaled, scaled_box};
use super::solids::Dir;
use super::tooling::{
    self, core_along, corner_keys, halves, split, steps, undercut_volume, Key, Step,
};
use super::types::{Mold, MoldPiece, MoldStage, PieceKind};
use super::{MoldError, MoldOptions, KEY_DIAMETER_PER_CUTTER};
use crate::design::ResolvedDesign;
use crate::geometry::{union_all, Aabb, GeometryError, Mesh};
use crate::parts::{FeatureKind, Part};
use nalgebra::Point3;

/// Depth below which an air pocket is not worth a vent, in grid cells (the
/// columns resolve heights to about a cell on sloped ceilings).
pub(super) const VENT_MIN_DEPTH_CELLS: f64 = 2.0;
/// How far an opening reaches down into the cavity it opens, mm, so the
/// union joins through a face, not along an edge.
pub(super) const OPENING_OVERLAP_MM: f64 = 0.5;
/// Sprue diameter in cutter diameters (a syringe nozzle fits a 1/4 in hole).
pub(super) const SPRUE_PER_CUTTER: f64 = 2.0;

/// Everything that goes into a mold before it is cut into pieces.
pub(super) struct Layout {
    /// Parting surface steps.
    pub steps: Vec<Step>,
    /// Notes about the parting surface (conflicting steps).
    pub notes: Vec<String>,
    /// Registration keys.
    pub keys: Vec<Key>,
}

pub(super) fn geo(mold: &str) -> impl Fn(GeometryError) -> MoldError + '_ {
    move |source| MoldError::Geometry {
        mold: mold.to_string(),
        source,
    }
}

/// The block around `extent` grown by `margin` on every side.
pub(super) fn block_around(extent: &Aabb, margin: f64) -> Aabb {
    Aabb {
        min: extent.min.map(|v| v - margin),
        max: extent.max.map(|v| v + margin),
    }
}

/// The parting surface steps and keys of a block around the kept solid.
pub(super) fn layout(
    design: &ResolvedDesign,
    block: Aabb,
    solids: &[&Mesh],
    plane_z: f64,
) -> Layout {
    let cutter = design.cutter_diameter_mm;
    let (steps, notes) = steps(solids, plane_z, 2.0 * cutter, &block);
    let keys = corner_keys(
        &block,
        design.mold_margin_mm,
        plane_z,
        &steps,
        KEY_DIAMETER_PER_CUTTER * cutter,
        cutter,
    );
    Layout { steps, notes, keys }
}

/// A core piece with its pull direction.
pub(super) struct Core {
    pub name: String,
    pub feature: String,
    pub mesh: Mesh,
    pub pull: Dir,
}

/// The cores of a part's declared split and side cores whose axis is not
/// the halves' pull (those the halves form with their own pins).
fn cores(
    part_cavity: &Mesh,
    part: &Part,
    k: f64,
    block: &Aabb,
    skipped: &mut Vec<String>,
) -> Vec<Core> {
    let mut out = Vec::new();
    for f in &part.features {
        let tag = match f.kind {
            FeatureKind::SplitCore => "split_core",
            FeatureKind::SideCore => "side_core",
            _ => continue,
        };
        let Some(axis) = f.axis else { continue };
        let a = axis.index();
        if a == 2 {
            continue; // along the pull: the halves' own pins form it
        }
        let region = scaled_box(&f.region, k);
        let dbg = std::env::var("MOLDS_DEBUG").is_ok();
        let u = match undercut_volume(part_cavity, &region) {
            Ok(Some(u)) if super::tooling::dup_edges(&u) == 0 => u,
            Ok(None) => continue,
            Ok(Some(_)) | Err(_) => {
                skipped.push(f.name.clone());
                continue;
            }
        };
        if dbg {
            eprintln!(
                "U of {}: {:?} vol {}",
                f.name,
                crate::geometry::check_solid("u", &u).map(|r| r.triangles),
                u.signed_volume()
            );
            let _ = std::fs::write(
                format!("/tmp/u_{}.stl", f.name),
                crate::export::stl_bytes(&u),
            );
        }
        let plus = Dir { axis: a, sign: 1.0 };
        let minus = plus.reversed();
        let mut made = Vec::new();
        if f.kind == FeatureKind::SplitCore {
            // Two halves pulled apart from the region's middle, when both
            // pull free (a kernel failure on the split falls back to one piece).
            let mid = region.center()[a];
            let halves = || -> Result<Option<[(Mesh, f64); 2]>, GeometryError> {
                let (Some(lo), Some(hi)) = split(&u, a, mid)? else {
                    return Ok(None);
                };
                let l = core_along(&lo, part_cavity, minus, block)?;
                let h = core_along(&hi, part_cavity, plus, block)?;
                Ok(match (l, h) {
                    (Some(l), Some(h)) if l.1 <= 1e-6 && h.1 <= 1e-6 => Some([l, h]),
                    _ => None,
                })
            };
            if let Ok(Some([(lm, lb), (hm, hb)])) = halves() {
                made.push((
                    format!("{tag}_{}_{}", f.name, minus.label().replace('-', "minus_")),
                    lm,
                    minus,
                    lb,
                ));
                made.push((
                    format!("{tag}_{}_{}", f.name, plus.label().replace('+', "plus_")),
                    hm,
                    plus,
                    hb,
                ));
            }
        }
        if made.is_empty() {
            // One piece: the direction that pulls free, else the one that
            // cuts least (the demolding check then reports it).
            let mut best: Option<(Mesh, Dir, f64)> = None;
            for d in [plus, minus] {
                let Ok(found) = core_along(&u, part_cavity, d, block) else {
                    continue;
                };
                if let Some((m, blocked)) = found {
                    let better = match &best {
                        None => true,
                        Some((bm, _, bb)) => {
                            blocked < bb - 1e-6
                                || (blocked <= bb + 1e-6 && m.signed_volume() < bm.signed_volume())
                        }
                    };
                    if better {
                        best = Some((m, d, blocked));
                    }
                }
            }
            match best {
                Some((m, d, b)) => made.push((format!("{tag}_{}", f.name), m, d, b)),
                None => skipped.push(f.name.clone()),
            }
        }
        for (name, mesh, pull, _blocked) in made {
            out.push(Core {
                name,
                feature: f.name.clone(),
                mesh,
                pull,
            });
        }
    }
    out
}

/// Builds a piece record.
pub(super) fn piece(
    mold: &str,
    name: &str,
    kind: PieceKind,
    mesh: Mesh,
    pull: Dir,
    machine_from: Dir,
) -> MoldPiece {
    let mesh = super::solids::without_slivers(&mesh);
    let bb = mesh.aabb().unwrap_or(Aabb {
        min: Point3::origin(),
        max: Point3::origin(),
    });
    let (side, flag) = match kind {
        PieceKind::Sleeve => (
            None,
            Some("release sleeve: cut from PTFE tube of this wall, not machined".to_string()),
        ),
        _ => match tooling::machining_side(&mesh, machine_from) {
            Ok(s) => (Some(s), None),
            Err(e) => (None, Some(e)),
        },
    };
    MoldPiece {
        name: name.to_string(),
        kind,
        file_stem: format!("{mold}_{name}"),
        volume_m3: mesh.signed_volume() * 1e-9,
        pull_direction: tooling::dir_array(pull),
        machining_side: side,
        machining_flag: flag,
        bbox_min_mm: bb.min.coords.into(),
        bbox_max_mm: bb.max.coords.into(),
        mesh,
    }
}

/// The stage-1 mold of a casing half.
pub fn stage1_mold(
    design: &ResolvedDesign,
    part: &Part,
    opts: &MoldOptions,
) -> Result<(Mold, Vec<Core>, Layout), MoldError> {
    let mold = format!("stage1_{}", part.kind.file_stem());
    let g = geo(&mold);
    match Dir::of(&part.parting.pull) {
        Some(Dir { axis: 2, sign }) if sign > 0.0 => {}
        _ => {
            return Err(MoldError::Unsupported {
                mold: mold.clone(),
                reason: "the molds stage builds halves for a +z pull only".into(),
            })
        }
    }
    let k = 1.0 + design.shrinkage_percent / 100.0;
    let dbg = std::env::var("MOLDS_DEBUG").is_ok();
    let (filled, post_operations) = filled_part(part).map_err(&g)?;
    if dbg {
        eprintln!("filled ok");
    }
    let cast = scaled(&filled, k);
    let plane_z = part.parting.plane_mm * k;
    let extent = cast.aabb().expect("a part is not empty");
    let block = block_around(&extent, design.mold_margin_mm);
    let mut skipped = Vec::new();
    let cores = cores(&cast, part, k, &block, &mut skipped);
    if dbg {
        eprintln!("cores ok {}", cores.len());
    }
    // Openings from the cast part's high points up to the block top.
    let cutter = design.cutter_diameter_mm;
    let cell = opts.machining_grid_mm;
    let points = high_points(&cast, cell, VENT_MIN_DEPTH_CELLS * cell);
    let (sprue, vents, opening_solids) = openings(
        &points,
        block.max.z,
        SPRUE_PER_CUTTER * cutter,
        cutter,
        OPENING_OVERLAP_MM,
    )
    .map_err(&g)?;
    let mut cav = vec![cast.clone()];
    cav.extend(opening_solids);
    let cavity = union_all(&cav).map_err(&g)?;
    if dbg {
        eprintln!("cavity ok");
    }
    let core_meshes: Vec<&Mesh> = cores.iter().map(|c| &c.mesh).collect();
    let mut solids = vec![&cavity];
    solids.extend(core_meshes.iter().copied());
    let lay = layout(design, block, &solids, plane_z);
    let (top, bottom) = halves(
        &block,
        &cavity,
        &core_meshes,
        plane_z,
        &lay.steps,
        &lay.keys,
    )
    .map_err(&g)?;
    if dbg {
        eprintln!("halves ok");
    }
    let up = Dir { axis: 2, sign: 1.0 };
    let mut pieces = vec![
        piece(&mold, "top", PieceKind::Half, top, up, up.reversed()),
        piece(&mold, "bottom", PieceKind::Half, bottom, up.reversed(), up),
    ];
    for c in &cores {
        // A core is milled lying on a side across its pull (up +z first).
        pieces.push(piece(
            &mold,
            &c.name,
            PieceKind::Core,
            c.mesh.clone(),
            c.pull,
            up,
        ));
    }
    let size = block.size();
    let m = Mold {
        name: mold.clone(),
        stage: MoldStage::Stage1,
        part: part.kind,
        inserts: Vec::new(),
        pull_direction: [0.0, 0.0, 1.0],
        parting_plane_mm: plane_z,
        shrinkage_scale: k,
        pieces,
        sprue,
        vents,
        casting_volume_m3: cavity.signed_volume() * 1e-9,
        part_volume_m3: cast.signed_volume() * 1e-9,
        insert_volume_m3: 0.0,
        cavity,
        block_min_mm: block.min.coords.into(),
        block_max_mm: block.max.coords.into(),
        block_volume_m3: size.x * size.y * size.z * 1e-9,
        stock_mm: [size.x.ceil(), size.y.ceil(), size.z.ceil()],
        post_operations,
    };
    let mut lay = lay;
    lay.notes.extend(
        skipped
            .iter()
            .map(|f| format!("core for '{f}' could not be built (boolean kernel): not formed")),
    );
    Ok((m, cores, lay))
}
