//! Boolean union, difference and intersection through boolmesh.

use super::{GeometryError, Mesh};
use boolmesh::prelude::{compute_boolean, Manifold, OpType};
use nalgebra::Point3;

fn to_manifold(mesh: &Mesh, op: &'static str) -> Result<Manifold, GeometryError> {
    let pos: Vec<f64> = mesh.vertices.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
    let idx: Vec<usize> = mesh
        .triangles
        .iter()
        .flat_map(|t| t.map(|i| i as usize))
        .collect();
    Manifold::new(&pos, &idx).map_err(|reason| GeometryError::Boolean { op, reason })
}

fn from_manifold(m: &Manifold) -> Mesh {
    let vertices = m.ps.iter().map(|p| Point3::new(p.x, p.y, p.z)).collect();
    let triangles =
        m.hs.chunks(3)
            .map(|h| [h[0].tail as u32, h[1].tail as u32, h[2].tail as u32])
            .collect();
    Mesh::new(vertices, triangles)
}

fn apply(a: &Mesh, b: &Mesh, op: OpType, name: &'static str) -> Result<Mesh, GeometryError> {
    #[cfg(feature = "boolean-trace")]
    let start = std::time::Instant::now();
    let (ma, mb) = (to_manifold(a, name)?, to_manifold(b, name)?);
    let out = compute_boolean(&ma, &mb, op)
        .map_err(|reason| GeometryError::Boolean { op: name, reason })?;
    // boolmesh can leave a split vertex a hair off its face (a cap: three
    // collinear vertices, area ~1e-16 mm2), which no solid may keep.
    let mesh = super::repair::without_caps(&from_manifold(&out));
    #[cfg(feature = "boolean-trace")]
    trace::push(name, a, b, start.elapsed().as_secs_f64());
    if mesh.is_empty() {
        return Err(GeometryError::Boolean {
            op: name,
            reason: "the result is empty".into(),
        });
    }
    Ok(mesh)
}

/// `a ∪ b`.
pub fn union(a: &Mesh, b: &Mesh) -> Result<Mesh, GeometryError> {
    apply(a, b, OpType::Add, "union")
}

/// `a − b`.
///
/// ```
/// use modgen::geometry::{check_solid, cuboid, cylinder_between, difference, Axis};
/// use nalgebra::Point3;
/// let plate = cuboid(Point3::new(0.0, 0.0, 0.0), Point3::new(10.0, 10.0, 2.0)).unwrap();
/// // The drill overshoots both faces it cuts through.
/// let drill = cylinder_between(Axis::Z, Point3::new(5.0, 5.0, 0.0), 1.0, -1.0, 3.0).unwrap();
/// let holed = difference(&plate, &drill).unwrap();
/// assert!(check_solid("plate", &holed).is_ok());
/// assert!(holed.signed_volume() < 200.0 && holed.signed_volume() > 200.0 - 2.0 * std::f64::consts::PI);
/// ```
pub fn difference(a: &Mesh, b: &Mesh) -> Result<Mesh, GeometryError> {
    apply(a, b, OpType::Subtract, "difference")
}

/// `a ∩ b`. An empty intersection is an error (boolmesh has no empty solid);
/// use a collision query to test for overlap instead.
pub fn intersection(a: &Mesh, b: &Mesh) -> Result<Mesh, GeometryError> {
    apply(a, b, OpType::Intersect, "intersection")
}

/// Volume two solids share, mm³: zero when they only touch or are apart.
pub fn shared_volume(a: &Mesh, b: &Mesh) -> Result<f64, GeometryError> {
    let (ma, mb) = (
        to_manifold(a, "intersection")?,
        to_manifold(b, "intersection")?,
    );
    #[cfg(feature = "boolean-trace")]
    let start = std::time::Instant::now();
    let result = compute_boolean(&ma, &mb, OpType::Intersect);
    #[cfg(feature = "boolean-trace")]
    trace::push("intersection", a, b, start.elapsed().as_secs_f64());
    match result {
        Ok(out) => Ok(from_manifold(&out).signed_volume()),
        // boolmesh reports an empty result (solids that only touch) as an
        // error on a mesh with no vertices: nothing is shared.
        Err(reason) if reason.contains("empty pos") => Ok(0.0),
        Err(reason) => Err(GeometryError::Boolean {
            op: "intersection",
            reason,
        }),
    }
}

/// Union of several solids, folded pairwise (balanced, which keeps operand
/// sizes even and the kernel fast).
pub fn union_all(solids: &[Mesh]) -> Result<Mesh, GeometryError> {
    match solids.len() {
        0 => Err(GeometryError::Boolean {
            op: "union",
            reason: "no solids given".into(),
        }),
        1 => Ok(solids[0].clone()),
        n => union(&union_all(&solids[..n / 2])?, &union_all(&solids[n / 2..])?),
    }
}

/// `base` minus each of `tools` (the tools are united first: one cut).
pub fn difference_all(base: &Mesh, tools: &[Mesh]) -> Result<Mesh, GeometryError> {
    if tools.is_empty() {
        return Ok(base.clone());
    }
    difference(base, &union_all(tools)?)
}

/// A record of every boolean a closure runs, with its operands and the
/// time boolmesh took, so a benchmark can replay the same chain in another
/// kernel (`benches/manifold3d_chain.py`). Only in builds with the
/// `boolean-trace` feature (the molds bench); the recorder is per thread
/// and off outside [`trace::record`].
#[cfg(feature = "boolean-trace")]
pub mod trace {
    use super::Mesh;
    use std::cell::RefCell;

    /// One boolean: `a op b`.
    pub struct TracedOp {
        /// `union`, `difference` or `intersection`.
        pub op: &'static str,
        /// First operand.
        pub a: Mesh,
        /// Second operand.
        pub b: Mesh,
        /// Seconds boolmesh took, conversions included.
        pub seconds: f64,
    }

    thread_local! {
        static OPS: RefCell<Option<Vec<TracedOp>>> = const { RefCell::new(None) };
    }

    pub(super) fn push(op: &'static str, a: &Mesh, b: &Mesh, seconds: f64) {
        OPS.with(|o| {
            if let Some(ops) = o.borrow_mut().as_mut() {
                ops.push(TracedOp {
                    op,
                    a: a.clone(),
                    b: b.clone(),
                    seconds,
                });
            }
        });
    }

    /// Runs `f` and returns its result with every boolean it ran on this
    /// thread, in order.
    pub fn record<R>(f: impl FnOnce() -> R) -> (R, Vec<TracedOp>) {
        OPS.with(|o| *o.borrow_mut() = Some(Vec::new()));
        let r = f();
        let ops = OPS.with(|o| o.borrow_mut().take()).unwrap_or_default();
        (r, ops)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{check_solid, cuboid, cylinder_between, segments_for_radius, Axis};

    fn b(x0: f64, y0: f64, z0: f64, x1: f64, y1: f64, z1: f64) -> Mesh {
        cuboid(Point3::new(x0, y0, z0), Point3::new(x1, y1, z1)).unwrap()
    }

    #[test]
    fn box_with_through_hole_has_closed_form_volume() {
        let plate = b(0.0, 0.0, 0.0, 10.0, 10.0, 4.0);
        let hole = cylinder_between(Axis::Z, Point3::new(5.0, 5.0, 0.0), 2.0, -1.0, 5.0).unwrap();
        let m = difference(&plate, &hole).unwrap();
        let n = segments_for_radius(2.0) as f64;
        let hole_area = 0.5 * n * 4.0 * (std::f64::consts::TAU / n).sin();
        assert!((m.signed_volume() - (400.0 - 4.0 * hole_area)).abs() < 1e-6);
        check_solid("plate", &m).unwrap();
    }

    #[test]
    fn flush_union_is_watertight_and_exact() {
        let m = union(
            &b(0.0, 0.0, 0.0, 2.0, 2.0, 2.0),
            &b(2.0, 0.0, 0.0, 4.0, 2.0, 2.0),
        )
        .unwrap();
        assert!((m.signed_volume() - 16.0).abs() < 1e-9);
        check_solid("bar", &m).unwrap();
    }

    #[test]
    fn volume_identity_union_intersection() {
        let p = b(0.0, 0.0, 0.0, 3.0, 3.0, 3.0);
        let q = cylinder_between(Axis::X, Point3::new(0.0, 2.0, 2.0), 1.5, -1.0, 4.0).unwrap();
        let vu = union(&p, &q).unwrap().signed_volume();
        let vi = intersection(&p, &q).unwrap().signed_volume();
        assert!((vu + vi - p.signed_volume() - q.signed_volume()).abs() < 1e-6);
        let vd = difference(&p, &q).unwrap().signed_volume();
        assert!((vd + vi - p.signed_volume()).abs() < 1e-6);
    }

    #[test]
    fn disjoint_intersection_is_an_error_not_a_panic() {
        let r = intersection(
            &b(0.0, 0.0, 0.0, 1.0, 1.0, 1.0),
            &b(5.0, 5.0, 5.0, 6.0, 6.0, 6.0),
        );
        assert!(r.is_err());
    }
}
