//! A stage-1 mold: one casing half in a block of tooling board.
//!
//! The block is the part's box grown by the margin. The parting surface is
//! the plane `z = plane` where the part allows it and steps down into every
//! cut open to the top (a pocket's board belongs to the top half all the way
//! down to the pocket floor, even below the plane). Each core the part
//! declares is its own piece with a flange seated in the halves. The sprue
//! stands on the cavity's highest point, a vent on every other high point,
//! and four round keys on the parting plane locate the halves. Demolding
//! order ([`super::Mold::demold_step`]): the cores slide out of the closed
//! mold, the top lifts off, and the part is lifted off the bottom.
//!
//! Everything is built around the part at its design size, in the module
//! frame, and then scaled about the joint centre by the shrinkage factor:
//! faces that meet stay exactly flush, and the margin, keys and openings
//! are sized so that after scaling they have their stated sizes.

use super::openings::high_points;
use super::parting::{halves, PartingRegions};
use super::solids::{block, core_pull, core_solid, grown, opening, scaled};
use super::Mold;
use super::{MoldError, MoldPiece, MoldStage, Opening, PieceKind, PostOperation};
use crate::geometry::{difference, difference_all, intersection, union_all, Aabb, Mesh};
use crate::parts::{CastingPlan, Part};

/// Sprue diameter in cutter diameters: two, so the 1/8 in end mill cuts it
/// by helical interpolation and a syringe tip fits.
pub const SPRUE_DIAMETER_PER_CUTTER: f64 = 2.0;
/// Vent diameter in cutter diameters: one (a plunge of the same cutter).
pub const VENT_DIAMETER_PER_CUTTER: f64 = 1.0;
/// Key height above the parting plane in cutter diameters.
pub const KEY_HEIGHT_PER_CUTTER: f64 = 1.0;

/// What a stage-1 mold is built from.
pub struct Stage1Input<'a> {
    /// The casing half.
    pub part: &'a Part,
    /// How it is made.
    pub plan: &'a CastingPlan,
    /// Block margin around the part, mm (as cast).
    pub margin_mm: f64,
    /// Linear shrinkage, percent.
    pub shrinkage_percent: f64,
    /// Mold cutter diameter, mm.
    pub cutter_mm: f64,
    /// Reach of the longest mold cutter below its holder, mm (the pieces'
    /// machining setups).
    pub cutter_reach_mm: f64,
    /// The shop's twist drills, largest first.
    pub drills: &'a [super::ShopDrill],
}

/// Builds one stage-1 mold.
pub fn stage1_mold(input: &Stage1Input) -> Result<Mold, MoldError> {
    let name = format!("stage1_{}", input.part.kind.file_stem());
    let geo = |source| MoldError::Geometry {
        mold: name.clone(),
        source,
    };
    let k = 1.0 + input.shrinkage_percent / 100.0;
    // Sizes that are stated as cast are divided by k here, so that after
    // the final scaling they come out as stated.
    let (margin, cutter) = (input.margin_mm / k, input.cutter_mm / k);
    // The pieces are set up at their final (scaled) size: the reach as is.
    let reach = input.cutter_reach_mm;
    let plane = input.part.parting.plane_mm;
    // The solid with the halves' cuts: the cores' features still filled.
    let uncored = difference_all(&input.plan.solid, &input.plan.molded_cuts).map_err(geo)?;
    let part_box = uncored
        .aabb()
        .ok_or_else(|| geo(empty("the formed part")))?;
    let bb = grown(&part_box, margin);
    let block_mesh = block(&bb).map_err(geo)?;

    let mut pieces: Vec<(String, PieceKind, Mesh, [f64; 3])> = Vec::new();
    // Halves first (milled), then the cores: pins are turned.
    let mut turned = vec![false, false];
    turned.extend(
        input
            .plan
            .cores
            .iter()
            .map(|c| matches!(c.shape, crate::parts::CoreShape::Pin { .. })),
    );
    let mut core_solids = Vec::new();
    for core in &input.plan.cores {
        let solid = core_solid(core, &bb, cutter).map_err(geo)?;
        let piece = intersection(&solid, &block_mesh).map_err(geo)?;
        let pull = core_pull(core);
        pieces.push((
            format!(
                "{}_core_{}",
                core_kind_name(input.part, &core.feature),
                core.name
            ),
            PieceKind::Core,
            piece,
            [pull.x, pull.y, pull.z],
        ));
        core_solids.push(solid);
    }
    // The part as cast: the cores take their features out of the solid.
    let formed = if core_solids.is_empty() {
        uncored.clone()
    } else {
        difference(&uncored, &union_all(&core_solids).map_err(geo)?).map_err(geo)?
    };
    // The drills' sizes are stated as cast, like the cutter's.
    let drills: Vec<super::ShopDrill> = input
        .drills
        .iter()
        .map(|d| super::ShopDrill {
            diameter_mm: d.diameter_mm / k,
            ..d.clone()
        })
        .collect();
    let (sprue, vents, openings) = openings(&formed, &bb, cutter, &drills).map_err(geo)?;
    let mut cavity_solids = vec![formed.clone()];
    cavity_solids.extend(openings.iter().cloned());
    let cavity = union_all(&cavity_solids).map_err(geo)?;
    let mut taken_solids = vec![uncored];
    taken_solids.extend(openings);
    taken_solids.extend(core_solids);
    let taken = union_all(&taken_solids).map_err(geo)?;
    let regions = PartingRegions {
        to_top: &input.plan.open_cuts,
        to_bottom: &input.plan.under_hangs,
    };
    let (top, bottom) = halves(&bb, plane, &regions, &taken, margin, cutter).map_err(geo)?;
    let pull = input.part.parting.pull;
    pieces.insert(
        0,
        (
            "bottom".into(),
            PieceKind::Half,
            bottom,
            [-pull.x, -pull.y, -pull.z],
        ),
    );
    pieces.insert(
        0,
        ("top".into(), PieceKind::Half, top, [pull.x, pull.y, pull.z]),
    );

    let cavity_in_block = intersection(&cavity, &block_mesh).map_err(geo)?;
    let cast = scaled(&cavity_in_block, k);
    // Scaling by k multiplies every volume by k³.
    let part_volume_m3 = formed.signed_volume() * k.powi(3) * 1e-9;
    let block_box = Aabb {
        min: bb.min.map(|v| v * k),
        max: bb.max.map(|v| v * k),
    };
    let size = block_box.size();
    let pieces = pieces
        .into_iter()
        .map(|(piece, kind, mesh, pull)| {
            MoldPiece::new(&name, &piece, kind, scaled(&mesh, k), pull, reach)
        })
        .zip(turned)
        .map(|(piece, turned)| if turned { piece.turned() } else { piece })
        .collect();
    Ok(Mold {
        name: name.clone(),
        stage: MoldStage::Stage1,
        part: input.part.kind,
        inserts: Vec::new(),
        pull_direction: [pull.x, pull.y, pull.z],
        parting_plane_mm: plane * k,
        shrinkage_scale: k,
        pieces,
        sprue: scaled_opening(sprue, k),
        vents: vents.into_iter().map(|v| scaled_opening(v, k)).collect(),
        casting_volume_m3: cast.signed_volume() * 1e-9,
        cavity: cast,
        part_volume_m3,
        insert_volume_m3: 0.0,
        insert_meshes: Vec::new(),
        formed_part: formed,
        block_min_mm: block_box.min.into(),
        block_max_mm: block_box.max.into(),
        block_volume_m3: size.x * size.y * size.z * 1e-9,
        stock_mm: [size.x.ceil(), size.y.ceil(), size.z.ceil()],
        post_operations: post_operations(input.plan),
    })
}

/// The name stem of a core: the moldability kind of the feature it forms.
fn core_kind_name(part: &Part, feature: &str) -> &'static str {
    match part
        .features
        .iter()
        .find(|f| f.name == feature)
        .map(|f| f.kind)
    {
        Some(crate::parts::FeatureKind::SideCore) => "side",
        _ => "split",
    }
}

fn empty(what: &str) -> crate::geometry::GeometryError {
    crate::geometry::GeometryError::Boolean {
        op: "mold",
        reason: format!("{what} is empty"),
    }
}

/// The sprue and vents of a cavity with their solids: the sprue on its
/// highest point, a vent on each other high point, each running up to
/// [`super::solids::OVERSHOOT_MM`] past the top of block `bb`. An opening
/// the crest narrows below the `cutter` is bored with the largest of
/// `drills` (largest first) that fits, at its size.
pub(super) fn openings(
    formed: &Mesh,
    bb: &Aabb,
    cutter: f64,
    drills: &[super::ShopDrill],
) -> Result<(Opening, Vec<Opening>, Vec<Mesh>), crate::geometry::GeometryError> {
    let r_sprue = 0.5 * SPRUE_DIAMETER_PER_CUTTER * cutter;
    let r_vent = 0.5 * VENT_DIAMETER_PER_CUTTER * cutter;
    let points = high_points(formed, r_sprue, r_vent);
    let mut described = Vec::new();
    let mut solids = Vec::new();
    for (n, p) in points.iter().enumerate() {
        let narrowed = p.radius < 0.5 * cutter - 1e-9;
        let drill = drills
            .iter()
            .find(|d| narrowed && 0.5 * d.diameter_mm <= p.radius + 1e-9);
        let r = drill.map_or(p.radius, |d| 0.5 * d.diameter_mm);
        solids.push(opening(p.at.x, p.at.y, p.start_z, r, bb, drill.is_some())?);
        described.push(Opening {
            name: if n == 0 {
                "sprue".into()
            } else {
                format!("vent_{n}")
            },
            at_mm: p.at.into(),
            diameter_mm: 2.0 * r,
            length_mm: bb.max.z - p.at.z,
            start_z_mm: p.start_z,
            drill: drill.map(|d| d.name.clone()),
        });
    }
    let mut it = described.into_iter();
    let sprue = it.next().ok_or_else(|| empty("the cavity's high points"))?;
    Ok((sprue, it.collect(), solids))
}

fn scaled_opening(o: Opening, k: f64) -> Opening {
    Opening {
        at_mm: o.at_mm.map(|v| v * k),
        diameter_mm: o.diameter_mm * k,
        length_mm: o.length_mm * k,
        start_z_mm: o.start_z_mm * k,
        ..o
    }
}

/// The drilled holes, drilled into the cast part after demolding (at the
/// part's design size: it has shrunk to it by then).
fn post_operations(plan: &CastingPlan) -> Vec<PostOperation> {
    plan.drilled
        .iter()
        .map(|h| PostOperation {
            operation: "drill".into(),
            feature: h.feature.clone(),
            axis: h.axis.into(),
            mouth_mm: h.mouth_mm.into(),
            diameter_mm: h.diameter_mm,
            depth_mm: h.depth_mm,
        })
        .collect()
}
