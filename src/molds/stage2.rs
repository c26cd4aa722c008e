//! The stage-2 overmold: the cross cast between the two finished casing
//! halves.
//!
//! Both casings, as they left their stage-1 molds (drilled holes still
//! solid: they are drilled after the second shot), sit in one block that
//! spans the joint from a seat in casing 1's body end to a seat in casing
//! 2's. The block less the inserts, the cross and its openings is the
//! board; it splits on the plane through the pitch axis (`z = 0`) into
//! `top` and `bottom`, with the steps of both casings' stage-1 parting
//! surfaces (the board over a bracket below the plane goes up, the board
//! under one above it goes down). What can leave neither up nor down is
//! declared by the parts stage: the side pieces (casing 2's yoke, the board
//! over casing 1's lugs, the space under the pitch bracket) slide out
//! through the block's sides, and release shims of PTFE sheet hold the four
//! joint gaps between the cross block and the lugs, each in two halves that
//! slide out along x away from the pin crossing the gap. A release sleeve
//! lines each bore when the pin-interface clearance is above zero, so the
//! cured pins turn free. Demolding order ([`Mold::demold_step`]): the top
//! lifts off, the cast joint is lifted off the bottom with the side pieces,
//! shims and sleeves still in it (the side pieces' run-outs give board to
//! the halves across their path, and the tail shims face the halves' board
//! beyond the cross, so neither can leave while the halves are closed),
//! then the side pieces slide out of the joint, and last the shims (into
//! the space the side pieces leave) and the sleeves. So that the halves can
//! leave first, neither holds board in a side piece's column: a run-out on
//! the plane over board the parting surface would give the top below it
//! (over casing 1's yaw bracket) reaches down and takes that board, and a
//! run-out's step-back runs through the piece's run-outs stacked on it.
//!
//! The block is not scaled for shrinkage: the inserts are finished parts
//! and fix the cavity's size; the cross shrinks onto nothing (its pins
//! shrink away from their bores, which only frees the joint).

use super::parting::{halves, PartingRegions};
use super::slivers::{overlaps, run_out_slabs, BoxFace, Clearance, HalfPull, SIDE_FACES};
use super::solids::{block, grown, OVERSHOOT_MM};
use super::stage1::openings;
use super::{Mold, MoldError, MoldPiece, MoldStage, PieceKind};
use crate::checks::raycast::TriangleSoup;
use crate::geometry::{
    cylinder_between, difference, intersection, union_all, Aabb, GeometryError, Mesh,
};
use crate::parts::{ModuleParts, PartKind, PinBore, SlidePlan};
use nalgebra::{Point3, Vector3};

/// What the overmold is built from.
pub struct Stage2Input<'a> {
    /// The parts with their casting plans and the overmold plan.
    pub parts: &'a ModuleParts,
    /// Casings 1 and 2 as their stage-1 molds form them (drilled holes
    /// still solid), mm.
    pub casings: [&'a Mesh; 2],
    /// Block margin around the joint, mm.
    pub margin_mm: f64,
    /// Mold cutter diameter, mm.
    pub cutter_mm: f64,
    /// Reach of the longest mold cutter below its holder, mm (the pieces'
    /// machining setups).
    pub cutter_reach_mm: f64,
    /// The shop's twist drills, largest first.
    pub drills: &'a [super::ShopDrill],
}

/// Builds the stage-2 overmold.
pub fn stage2_mold(input: &Stage2Input) -> Result<Mold, MoldError> {
    let name = "stage2".to_string();
    let geo = |source| MoldError::Geometry {
        mold: name.clone(),
        source,
    };
    let parts = input.parts;
    let plan = &parts.overmold;
    let (margin, cutter) = (input.margin_mm, input.cutter_mm);
    let reach = input.cutter_reach_mm;
    let span = joint_span(parts, plan.joint_x).map_err(geo)?;
    let span_box = block(&span).map_err(geo)?;
    let clipped = input
        .casings
        .iter()
        .map(|m| intersection(m, &span_box))
        .collect::<Result<Vec<_>, _>>()
        .map_err(geo)?;
    let cb = [&clipped[0], &clipped[1], &parts.cross.mesh]
        .iter()
        .filter_map(|m| m.aabb())
        .reduce(|a, b| Aabb {
            min: Point3::from(a.min.coords.zip_map(&b.min.coords, f64::min)),
            max: Point3::from(a.max.coords.zip_map(&b.max.coords, f64::max)),
        })
        .ok_or_else(|| geo(empty("the joint's inserts")))?;
    let mut bb = grown(&cb, margin);
    bb.min.x = span.min.x;
    bb.max.x = span.max.x;
    let block_mesh = block(&bb).map_err(geo)?;
    let inserts = clipped
        .iter()
        .map(|m| intersection(m, &block_mesh))
        .collect::<Result<Vec<_>, _>>()
        .map_err(geo)?;
    let cross = &parts.cross.mesh;
    let (sprue, vents, opening_solids) = openings(cross, &bb, cutter, input.drills).map_err(geo)?;
    let mut cavity_solids = vec![cross.clone()];
    cavity_solids.extend(opening_solids);
    let cavity =
        intersection(&union_all(&cavity_solids).map_err(geo)?, &block_mesh).map_err(geo)?;
    let sleeves = plan
        .bores
        .iter()
        .filter(|b| b.bore_radius_mm > b.pin_radius_mm)
        .map(|b| Ok((b, sleeve(b)?)))
        .collect::<Result<Vec<_>, GeometryError>>()
        .map_err(geo)?;
    // What the board is cut away from: the inserts, the cavity, and each
    // bore filled by a plug a hundredth of a millimetre over the bore (so
    // the plug overlaps the lug instead of meeting the bore face flush, and
    // the sleeve, which does meet it flush, is never united with it).
    let mut taken_solids = inserts.clone();
    taken_solids.push(cavity.clone());
    for b in &plan.bores {
        taken_solids.push(bore_plug(b).map_err(geo)?);
    }
    let taken = union_all(&taken_solids).map_err(geo)?;
    // The shims: their gaps less the cross's block and pins (they meet the
    // lugs only at faces).
    let shims = plan
        .shims
        .iter()
        .map(|s| Ok((s, difference(&slide_solid(s, &bb, None)?, &cavity)?)))
        .collect::<Result<Vec<_>, GeometryError>>()
        .map_err(geo)?;
    // The board never fills the gaps: the shims' zone joins what is taken
    // before any piece is cut (cut afterwards, it would meet the faces the
    // lugs left in the board flush and leave zero-thickness films).
    let zone = shim_zone(&plan.shims).map_err(geo)?;
    let board_off = crate::geometry::union(&taken, &zone).map_err(geo)?;
    // A side piece's run-out that passes an insert (casing 2's rounded body
    // edge) closer than a cutter would leave the halves a fin there.
    let soup = TriangleSoup::new(&board_off);
    let clearance = Clearance {
        taken: &soup,
        cutter_mm: cutter,
        block: &bb,
    };
    let half_pull = |p: &Point3<f64>| half_pull(parts, p);
    let tongues = top_tongues(parts, &bb);
    let run_outs = RunOuts {
        clearance: &clearance,
        half_pull: &half_pull,
        tongues: &tongues,
    };
    let slides = plan
        .slides
        .iter()
        .map(|s| Ok((s, slide_solid(s, &bb, Some(&run_outs))?)))
        .collect::<Result<Vec<_>, GeometryError>>()
        .map_err(geo)?;
    let slide_union =
        union_all(&slides.iter().map(|(_, m)| m.clone()).collect::<Vec<_>>()).map_err(geo)?;
    let (top, bottom) =
        halves_of(parts, &bb, &slide_union, &board_off, margin, cutter).map_err(geo)?;
    let mut pieces = vec![
        MoldPiece::new(&name, "top", PieceKind::Half, top, [0.0, 0.0, 1.0], reach),
        MoldPiece::new(
            &name,
            "bottom",
            PieceKind::Half,
            bottom,
            [0.0, 0.0, -1.0],
            reach,
        ),
    ];
    for (s, solid) in &slides {
        let piece =
            difference(&intersection(solid, &block_mesh).map_err(geo)?, &board_off).map_err(geo)?;
        pieces.push(MoldPiece::new(
            &name,
            &s.name,
            PieceKind::Core,
            piece,
            [s.pull.x, s.pull.y, s.pull.z],
            reach,
        ));
    }
    for (s, m) in shims {
        pieces.push(
            MoldPiece::new(
                &name,
                &s.name,
                PieceKind::Shim,
                m,
                [s.pull.x, s.pull.y, s.pull.z],
                reach,
            )
            .cut_from_sheet(),
        );
    }
    for (b, m) in sleeves {
        let pull = b.axis.unit() * b.outward;
        pieces.push(
            MoldPiece::new(
                &name,
                &format!("sleeve_{}", b.name),
                PieceKind::Sleeve,
                m,
                [pull.x, pull.y, pull.z],
                reach,
            )
            .cut_from_tube(),
        );
    }
    let size = bb.size();
    let insert_volume: f64 = inserts.iter().map(|m| m.signed_volume()).sum();
    Ok(Mold {
        name: name.clone(),
        stage: MoldStage::Stage2,
        part: PartKind::Cross,
        inserts: vec![PartKind::Casing1, PartKind::Casing2],
        pull_direction: [0.0, 0.0, 1.0],
        parting_plane_mm: parts.cross.parting.plane_mm,
        shrinkage_scale: 1.0,
        pieces,
        sprue,
        vents,
        casting_volume_m3: cavity.signed_volume() * 1e-9,
        cavity,
        part_volume_m3: cross.signed_volume() * 1e-9,
        insert_volume_m3: insert_volume * 1e-9,
        insert_meshes: inserts,
        formed_part: cross.clone(),
        block_min_mm: bb.min.into(),
        block_max_mm: bb.max.into(),
        block_volume_m3: size.x * size.y * size.z * 1e-9,
        stock_mm: [size.x.ceil(), size.y.ceil(), size.z.ceil()],
        post_operations: Vec::new(),
    })
}

fn empty(what: &str) -> GeometryError {
    GeometryError::Boolean {
        op: "mold",
        reason: format!("{what} is empty"),
    }
}

/// The x slab of the joint, across the whole module.
fn joint_span(parts: &ModuleParts, x: [f64; 2]) -> Result<Aabb, GeometryError> {
    let mut b = parts
        .casing_1
        .mesh
        .aabb()
        .ok_or_else(|| empty("casing 1"))?;
    if let Some(c) = parts.casing_2.mesh.aabb() {
        b.min = Point3::from(b.min.coords.zip_map(&c.min.coords, f64::min));
        b.max = Point3::from(b.max.coords.zip_map(&c.max.coords, f64::max));
    }
    b.min.x = x[0];
    b.max.x = x[1];
    Ok(grown_yz(&b, 1.0))
}

fn grown_yz(b: &Aabb, d: f64) -> Aabb {
    let mut g = grown(b, d);
    g.min.x = b.min.x;
    g.max.x = b.max.x;
    g
}

/// Every shim's gap as one solid (the cavity's pins run through it). United
/// one box at a time within each half (x >= 0, x <= 0), whose boxes meet
/// each other at faces, then the two halves, which meet on x = 0: in any
/// other order two boxes that touch only along an edge would be united on
/// their own, and that solid is not a manifold.
fn shim_zone(shims: &[SlidePlan]) -> Result<Mesh, GeometryError> {
    let half = |sign: f64| -> Result<Option<Mesh>, GeometryError> {
        let mut acc: Option<Mesh> = None;
        for r in shims
            .iter()
            .filter(|s| s.pull.x * sign > 0.0)
            .flat_map(|s| &s.regions)
        {
            let b = block(r)?;
            acc = Some(match acc {
                None => b,
                Some(a) => crate::geometry::union(&a, &b)?,
            });
        }
        Ok(acc)
    };
    match (half(1.0)?, half(-1.0)?) {
        (Some(a), Some(b)) => crate::geometry::union(&a, &b),
        (Some(a), None) | (None, Some(a)) => Ok(a),
        (None, None) => Err(empty("the shims")),
    }
}

/// A plug that fills a bore over its lug's band, a hair over its radius.
fn bore_plug(b: &PinBore) -> Result<Mesh, GeometryError> {
    cylinder_between(
        b.axis,
        Point3::origin(),
        b.bore_radius_mm + PLUG_OVERSIZE_MM,
        b.band[0],
        b.band[1],
    )
}

/// Radial oversize of a bore plug, mm.
const PLUG_OVERSIZE_MM: f64 = 0.01;

/// A release sleeve: the annulus between the cast pin and the bore over
/// the lug's band (PTFE tube of the pin-interface clearance's wall).
fn sleeve(b: &PinBore) -> Result<Mesh, GeometryError> {
    let outer = cylinder_between(
        b.axis,
        Point3::origin(),
        b.bore_radius_mm,
        b.band[0],
        b.band[1],
    )?;
    let inner = cylinder_between(
        b.axis,
        Point3::origin(),
        b.pin_radius_mm,
        b.band[0] - OVERSHOOT_MM,
        b.band[1] + OVERSHOOT_MM,
    )?;
    difference(&outer, &inner)
}

/// What a side piece's run-outs are fitted to.
struct RunOuts<'a> {
    /// The solids a run-out passes, for its step-backs.
    clearance: &'a Clearance<'a>,
    /// The pull of the half that holds a point's board.
    half_pull: HalfPull<'a>,
    /// The board the parting surface gives the top below the plane (each
    /// cut open to the top, clipped to the block and the plane).
    tongues: &'a [Aabb],
}

/// The board below the cross's parting plane that the parting surface
/// gives the top ([`halves_of`]'s steps down into the cuts open to +z),
/// each clipped to the block and ending at the plane.
fn top_tongues(parts: &ModuleParts, bb: &Aabb) -> Vec<Aabb> {
    let plane = parts.cross.parting.plane_mm;
    parts
        .casting
        .iter()
        .flat_map(|c| &c.open_cuts)
        .filter_map(|c| {
            let mut t = Aabb {
                min: Point3::from(c.min.coords.zip_map(&bb.min.coords, f64::max)),
                max: Point3::from(c.max.coords.zip_map(&bb.max.coords, f64::min)),
            };
            t.max.z = t.max.z.min(plane);
            (0..3).all(|i| t.max[i] > t.min[i]).then_some(t)
        })
        .collect()
}

/// A side piece's solid: its regions, each run out along the pull to
/// [`OVERSHOOT_MM`] past the block face, less what the run-outs give up to
/// the halves where they pass a solid closer than a cutter
/// ([`run_out_slabs`] against the clearance, whose board leaves with the
/// half that holds it); a shim's: its regions as they are.
///
/// The halves leave first ([`Mold::demold_step`]), so no half may hold
/// board in a side piece's column: the top lifts through everything above
/// its board. Where a run-out lies on the parting plane over a tongue the
/// parting surface gives the top below it (the board over casing 1's yaw
/// bracket, under the run-out over its lug), the run-out reaches down to
/// the tongue's floor, over its own width (the bottom keeps no fin between
/// it and the next run-out) and from the tongue out to the block face (its
/// path stays a prism), and the side piece takes that board. A step-back
/// slab runs through every run-out of the piece stacked on it (the pitch
/// bracket's over the yoke's), so the half lifts the whole column.
fn slide_solid(s: &SlidePlan, bb: &Aabb, fit: Option<&RunOuts>) -> Result<Mesh, GeometryError> {
    if !s.runs_out {
        return union_all(&s.regions.iter().map(block).collect::<Result<Vec<_>, _>>()?);
    }
    let a = (0..3)
        .max_by(|&i, &j| s.pull[i].abs().total_cmp(&s.pull[j].abs()))
        .unwrap_or(1);
    // The horizontal axis across the pull (the run-outs' width).
    let o = if a == 0 { 1 } else { 0 };
    let across: Vec<BoxFace> = SIDE_FACES.into_iter().filter(|f| f.axis != a).collect();
    let mut boxes = Vec::new();
    let mut run_outs = Vec::new();
    for r in &s.regions {
        let (mut full, mut run_out) = (*r, *r);
        if s.pull[a] > 0.0 {
            full.max[a] = bb.max[a] + OVERSHOOT_MM;
            (run_out.min[a], run_out.max[a]) = (r.max[a], bb.max[a]);
        } else {
            full.min[a] = bb.min[a] - OVERSHOOT_MM;
            (run_out.min[a], run_out.max[a]) = (bb.min[a], r.min[a]);
        }
        boxes.push(full);
        run_outs.push(run_out);
    }
    let Some(fit) = fit else {
        return union_all(&boxes.iter().map(block).collect::<Result<Vec<_>, _>>()?);
    };
    let mut reach_down = Vec::new();
    for ro in &run_outs {
        for t in fit.tongues {
            // A tongue below the run-out's floor, under its footprint.
            if t.max.z < ro.min.z
                || t.min.z >= ro.min.z
                || !overlaps(t, ro, o)
                || !overlaps(t, ro, a)
            {
                continue;
            }
            let mut d = *ro;
            d.min.z = t.min.z;
            if s.pull[a] > 0.0 {
                d.min[a] = t.min[a].max(ro.min[a]);
            } else {
                d.max[a] = t.max[a].min(ro.max[a]);
            }
            reach_down.push(d);
        }
    }
    for d in &reach_down {
        let mut full = *d;
        if s.pull[a] > 0.0 {
            full.max[a] = bb.max[a] + OVERSHOOT_MM;
        } else {
            full.min[a] = bb.min[a] - OVERSHOOT_MM;
        }
        boxes.push(full);
    }
    run_outs.extend(reach_down);
    let given_up: Vec<Aabb> = (0..run_outs.len())
        .flat_map(|i| {
            let others: Vec<Aabb> = (0..run_outs.len())
                .filter(|&j| j != i)
                .map(|j| run_outs[j])
                .collect();
            run_out_slabs(&run_outs[i], &across, fit.clearance, fit.half_pull, &others)
        })
        .collect();
    let solid = union_all(&boxes.iter().map(block).collect::<Result<Vec<_>, _>>()?)?;
    if given_up.is_empty() {
        return Ok(solid);
    }
    let cuts = given_up
        .into_iter()
        .map(|mut g| {
            // What reaches the block face runs past the run-out's end.
            if g.max[a] >= bb.max[a] {
                g.max[a] = bb.max[a] + 2.0 * OVERSHOOT_MM;
            }
            if g.min[a] <= bb.min[a] {
                g.min[a] = bb.min[a] - 2.0 * OVERSHOOT_MM;
            }
            block(&g)
        })
        .collect::<Result<Vec<_>, _>>()?;
    difference(&solid, &union_all(&cuts)?)
}

/// The pull of the half that holds the board at `p`: the top above the
/// cross's parting plane but under a hanging feature of either casing,
/// the bottom below it but in a cut open to the top (as [`halves_of`]
/// steps the surface).
fn half_pull(parts: &ModuleParts, p: &Point3<f64>) -> Vector3<f64> {
    let plane = parts.cross.parting.plane_mm;
    let within = |b: &Aabb| (0..3).all(|i| p[i] >= b.min[i] && p[i] <= b.max[i]);
    let up = if p.z > plane {
        !parts
            .casting
            .iter()
            .any(|c| c.under_hangs.iter().any(within))
    } else {
        parts.casting.iter().any(|c| c.open_cuts.iter().any(within))
    };
    if up {
        Vector3::z()
    } else {
        -Vector3::z()
    }
}

/// Top and bottom: the block either side of the cross's parting plane,
/// stepped like both casings' stage-1 parting surfaces, less the side
/// pieces and everything taken.
fn halves_of(
    parts: &ModuleParts,
    bb: &Aabb,
    slides: &Mesh,
    taken: &Mesh,
    margin: f64,
    cutter: f64,
) -> Result<(Mesh, Mesh), GeometryError> {
    let to_top: Vec<Aabb> = parts
        .casting
        .iter()
        .flat_map(|p| p.open_cuts.clone())
        .collect();
    let to_bottom: Vec<Aabb> = parts
        .casting
        .iter()
        .flat_map(|p| p.under_hangs.clone())
        .collect();
    let regions = PartingRegions {
        to_top: &to_top,
        to_bottom: &to_bottom,
    };
    let off = union_all(&[slides.clone(), taken.clone()])?;
    halves(
        bb,
        parts.cross.parting.plane_mm,
        &regions,
        &off,
        margin,
        cutter,
    )
}
