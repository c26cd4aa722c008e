//! The solids a mold is cut from: the block and its two regions either side
//! of the parting surface, the cores with their seats, the registration
//! keys and the openings. Every solid that meets a part face is built from
//! the same primitive the part was cut with, so the faces meet exactly.

use crate::geometry::{cuboid, cylinder_between, union, Aabb, Axis, GeometryError, Mesh};
use crate::parts::{CoreShape, CoreSpec};
use nalgebra::{Point3, Vector3};

/// How far a solid that must run out of the block runs past its face, mm
/// (so no boolean meets a face flush with the block).
pub const OVERSHOOT_MM: f64 = 1.0;
/// Length of a core's locating flange inside the block face, mm.
pub const FLANGE_LENGTH_MM: f64 = 5.0;
/// Radial step of a core's flange over its body, mm: the shoulder that
/// stops the core at its depth in the halves' seat.
pub const FLANGE_STEP_MM: f64 = 1.5;

/// A box from an [`Aabb`].
pub fn block(b: &Aabb) -> Result<Mesh, GeometryError> {
    cuboid(b.min, b.max)
}

/// `b` grown by `d` on every side.
pub fn grown(b: &Aabb, d: f64) -> Aabb {
    Aabb {
        min: b.min.map(|v| v - d),
        max: b.max.map(|v| v + d),
    }
}

/// The part of box `b` on one side of the plane `z = plane`: above it when
/// `upper`, else below.
pub fn z_slab(b: &Aabb, plane: f64, upper: bool) -> Aabb {
    let mut s = *b;
    if upper {
        s.min.z = plane;
    } else {
        s.max.z = plane;
    }
    s
}

/// The block face coordinate along `axis` a core leaves through.
fn face(block: &Aabb, axis: Axis, outward: f64) -> f64 {
    if outward > 0.0 {
        block.max[axis.index()]
    } else {
        block.min[axis.index()]
    }
}

/// `lo..hi` sorted.
fn span(a: f64, b: f64) -> (f64, f64) {
    (a.min(b), a.max(b))
}

/// A core's solid: its body from the inner end out to the flange, and the
/// flange (one [`FLANGE_STEP_MM`] larger) from [`FLANGE_LENGTH_MM`] inside
/// the block face to [`OVERSHOOT_MM`] past it. The halves get its shape as
/// a seat, and the shoulder sets its depth.
pub fn core_solid(
    core: &CoreSpec,
    block_box: &Aabb,
    cutter_mm: f64,
) -> Result<Mesh, GeometryError> {
    let o = core.outward;
    let f = face(block_box, core.axis, o);
    let flange_start = f - o * FLANGE_LENGTH_MM;
    let a = core.axis.index();
    match &core.shape {
        CoreShape::Pin {
            centre,
            radius_mm,
            inner_mm,
        } => {
            // The body runs half a millimetre into the flange so the two
            // overlap instead of meeting at the shoulder face.
            let (b0, b1) = span(*inner_mm, flange_start + 0.5 * o);
            let (f0, f1) = span(flange_start, f + o * OVERSHOOT_MM);
            let body = cylinder_between(core.axis, *centre, *radius_mm, b0, b1)?;
            let rf = radius_mm + FLANGE_STEP_MM;
            let flange = cylinder_between(core.axis, *centre, rf, f0, f1)?;
            let pin = union(&body, &flange)?;
            if core.axis == Axis::Z {
                // A vertical pin's flange is a disc in the plane: its seat is
                // a round hole, no flats.
                return Ok(pin);
            }
            union(
                &pin,
                &flange_flats(core.axis, centre, rf, (f0, f1), cutter_mm)?,
            )
        }
        CoreShape::Slide { region } => {
            let mut body = *region;
            let (b0, b1) = span(
                if o > 0.0 {
                    region.min[a]
                } else {
                    region.max[a]
                },
                flange_start + 0.5 * o,
            );
            body.min[a] = b0;
            body.max[a] = b1;
            // The flange grows across the axis on every side but -z, so the
            // core stays a height field from +z (milled from one side).
            let mut fl = *region;
            for i in 0..3 {
                if i != a {
                    fl.min[i] -= if i == 2 { 0.0 } else { FLANGE_STEP_MM };
                    fl.max[i] += FLANGE_STEP_MM;
                }
            }
            let (f0, f1) = span(flange_start, f + o * OVERSHOOT_MM);
            fl.min[a] = f0;
            fl.max[a] = f1;
            union(&block(&body)?, &block(&fl)?)
        }
    }
}

/// Flats on a horizontal pin's flange where the parting plane halves it, so
/// each half's seat is a trough a flat end mill reaches up to the shoulder
/// (see [`crate::parts::floor_flat_half_width_mm`]).
fn flange_flats(
    axis: Axis,
    centre: &Point3<f64>,
    rf: f64,
    (f0, f1): (f64, f64),
    cutter_mm: f64,
) -> Result<Mesh, GeometryError> {
    let a = crate::parts::floor_flat_half_width_mm(cutter_mm).min(rf);
    let (mut lo, mut hi) = (
        centre.coords - Vector3::repeat(a),
        centre.coords + Vector3::repeat(a),
    );
    lo.z = centre.z - rf;
    hi.z = centre.z + rf;
    lo[axis.index()] = f0;
    hi[axis.index()] = f1;
    cuboid(Point3::from(lo), Point3::from(hi))
}

/// A core's unit pull direction.
pub fn core_pull(core: &CoreSpec) -> Vector3<f64> {
    core.axis.unit() * core.outward.signum()
}

/// The registration keys of a mold: a round boss at each corner of the
/// parting plane, centred in the margin, standing `height` above the plane
/// (and reaching 1 mm below it, into the half that carries it).
pub fn keys(
    block_box: &Aabb,
    margin: f64,
    plane: f64,
    radius: f64,
    height: f64,
) -> Result<Vec<Mesh>, GeometryError> {
    let inset = 0.5 * margin;
    let xs = [block_box.min.x + inset, block_box.max.x - inset];
    let ys = [block_box.min.y + inset, block_box.max.y - inset];
    let mut out = Vec::with_capacity(4);
    for x in xs {
        for y in ys {
            out.push(cylinder_between(
                Axis::Z,
                Point3::new(x, y, 0.0),
                radius,
                plane - 1.0,
                plane + height,
            )?);
        }
    }
    Ok(out)
}

/// Largest sliver a drilled opening's facets leave beyond the drill's
/// circle, mm: the mill's 0.005 mm repeatability, so the drilled hole
/// matches the faceted opening within what the toolpaths may leave.
pub const DRILLED_FACET_MM: f64 = 0.005;

/// A vertical opening (sprue or vent) of `radius` at `(x, y)` from
/// `start_z` to [`OVERSHOOT_MM`] above the block top. A milled one is the
/// usual faceted cylinder (a polygon inside the circle); a `drilled` one is
/// a polygon circumscribed about the drill's circle (every facet touches
/// it, so the drill never cuts past one), fine enough that its corners
/// stand at most [`DRILLED_FACET_MM`] beyond the circle.
pub fn opening(
    x: f64,
    y: f64,
    start_z: f64,
    radius: f64,
    block_box: &Aabb,
    drilled: bool,
) -> Result<Mesh, GeometryError> {
    let top = block_box.max.z + OVERSHOOT_MM;
    if !drilled {
        return cylinder_between(Axis::Z, Point3::new(x, y, 0.0), radius, start_z, top);
    }
    // Corner excess r (sec(π/n) − 1) <= tol: n >= π / acos(r / (r + tol)).
    let n = (std::f64::consts::PI / (radius / (radius + DRILLED_FACET_MM)).acos()).ceil() as usize;
    let n = n.div_ceil(4).max(4) * 4;
    let corner = radius / (std::f64::consts::PI / n as f64).cos();
    let profile: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            (x + corner * a.cos(), y + corner * a.sin())
        })
        .collect();
    crate::geometry::extrude_convex(Axis::Z, &profile, start_z, top)
}

/// `mesh` scaled by `k` about the origin (the U-joint centre).
pub fn scaled(mesh: &Mesh, k: f64) -> Mesh {
    if k == 1.0 {
        return mesh.clone();
    }
    Mesh::new(
        mesh.vertices
            .iter()
            .map(|p| Point3::from(p.coords * k))
            .collect(),
        mesh.triangles.clone(),
    )
}
