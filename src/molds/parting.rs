//! The parting surface of a two-piece mold: the plane `z = plane`, stepped
//! down into every cut open to +z (the top takes that board) and up under
//! every feature that hangs over the plane (the bottom takes it), with
//! round registration keys standing on the bottom. Stage 1 steps it for one
//! casing, stage 2 for both casings' steps at once.

use super::slivers::{widening_slabs, Clearance};
use super::solids::{block, keys, z_slab, OVERSHOOT_MM};
use super::stage1::KEY_HEIGHT_PER_CUTTER;
use super::KEY_DIAMETER_PER_CUTTER;
use crate::checks::raycast::TriangleSoup;
use crate::geometry::{difference, union, union_all, Aabb, GeometryError, Mesh};
use nalgebra::{Point3, Vector3};

/// Where the parting surface leaves the plane.
pub(super) struct PartingRegions<'a> {
    /// Cuts open to +z: the top takes their board below the plane.
    pub to_top: &'a [Aabb],
    /// Spaces under hanging features: the bottom takes them above the plane.
    pub to_bottom: &'a [Aabb],
}

/// The top and bottom halves: the block either side of the parting plane,
/// the top reaching down into each cut open to +z and the bottom up under
/// each hanging feature, less everything `taken` (cavity, openings and
/// cores), with the keys standing on the bottom.
pub(super) fn halves(
    bb: &Aabb,
    plane: f64,
    regions: &PartingRegions,
    taken: &Mesh,
    margin: f64,
    cutter: f64,
) -> Result<(Mesh, Mesh), GeometryError> {
    let clip = |c: &Aabb| Aabb {
        min: Point3::from(c.min.coords.zip_map(&bb.min.coords, f64::max)),
        max: Point3::from(c.max.coords.zip_map(&bb.max.coords, f64::min)),
    };
    let solid = |b: Aabb| (0..3).all(|i| b.max[i] > b.min[i]).then_some(b);
    // A step whose side face passes closer to what is taken than the
    // cutter would leave a fin of board there: its faces move out first.
    let soup = TriangleSoup::new(taken);
    let clearance = Clearance {
        taken: &soup,
        cutter_mm: cutter,
        block: bb,
    };
    let step = |c: Aabb, pull: Vector3<f64>| {
        let mut boxes = vec![c];
        boxes.extend(widening_slabs(&c, &clearance, &pull));
        boxes
    };
    // Each cut's board below the plane, clipped to the block, reaching 1 mm
    // above the plane so it overlaps the upper slab instead of meeting it.
    let tongues: Vec<Mesh> = regions
        .to_top
        .iter()
        .filter(|c| c.min.z < plane)
        .filter_map(|c| {
            let mut t = clip(c);
            t.max.z = plane;
            solid(t)
        })
        .flat_map(|t| step(t, Vector3::z()))
        .map(|mut t| {
            t.max.z = plane + OVERSHOOT_MM;
            block(&t)
        })
        .collect::<Result<_, _>>()?;
    // Under-hangs start on the plane: the bottom's face there stays flush.
    let hangs: Vec<Mesh> = regions
        .to_bottom
        .iter()
        .filter(|c| c.max.z > plane)
        .filter_map(|c| {
            let mut h = clip(c);
            h.min.z = h.min.z.max(plane);
            solid(h)
        })
        .flat_map(|h| step(h, -Vector3::z()))
        .map(|h| block(&h))
        .collect::<Result<_, _>>()?;
    let mut upper = block(&z_slab(bb, plane, true))?;
    let mut lower = block(&z_slab(bb, plane, false))?;
    if !tongues.is_empty() {
        let t = union_all(&tongues)?;
        upper = union(&upper, &t)?;
        lower = difference(&lower, &t)?;
    }
    if !hangs.is_empty() {
        let h = union_all(&hangs)?;
        upper = difference(&upper, &h)?;
        lower = union(&lower, &h)?;
    }
    let key_solids = keys(
        bb,
        margin,
        plane,
        0.5 * KEY_DIAMETER_PER_CUTTER * cutter,
        KEY_HEIGHT_PER_CUTTER * cutter,
    )?;
    let key_union = union_all(&key_solids)?;
    let top = difference(&upper, &union(taken, &key_union)?)?;
    let bottom = union(&difference(&lower, taken)?, &key_union)?;
    Ok((top, bottom))
}
