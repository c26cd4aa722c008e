//! Collision bodies and the counted parry3d queries the range-of-motion and
//! interference checks share.

use super::CheckError;
use crate::geometry::Mesh;
use nalgebra::{Isometry3, Point3};
use parry3d_f64::bounding_volume::BoundingVolume;
use parry3d_f64::partitioning::BvhNode;
use parry3d_f64::query;
use parry3d_f64::shape::{Capsule, SharedShape, TriMesh};

/// A body placed in the module frame for one query.
#[derive(Clone)]
pub(crate) struct Body {
    /// Name reported when it touches something.
    pub name: String,
    /// Collision shape in the body's own frame.
    pub shape: SharedShape,
    /// Where the body is.
    pub iso: Isometry3<f64>,
}

/// A parry triangle mesh of `mesh`.
pub(crate) fn trimesh_shape(name: &str, mesh: &Mesh) -> Result<SharedShape, CheckError> {
    let tm = mesh.to_trimesh().ok_or_else(|| CheckError::BadMesh {
        body: name.to_string(),
        reason: "not a valid triangle mesh".into(),
    })?;
    Ok(SharedShape::new(tm))
}

/// A rod between two points, in the module frame (identity pose).
pub(crate) fn rod_body(name: &str, a: Point3<f64>, b: Point3<f64>, radius_mm: f64) -> Body {
    Body {
        name: name.to_string(),
        shape: SharedShape::new(Capsule::new(a, b, radius_mm)),
        iso: Isometry3::identity(),
    }
}

/// True when the surfaces of two placed triangle meshes cross or touch:
/// parry's BVHs traversed together, each leaf pair tested with
/// [`super::tri_tri`] (the same surface test as parry's, faster).
pub(crate) fn meshes_intersect(
    iso1: &Isometry3<f64>,
    t1: &TriMesh,
    iso2: &Isometry3<f64>,
    t2: &TriMesh,
) -> bool {
    // Everything in mesh 2's frame.
    let rel = iso2.inverse() * iso1;
    let check = |n1: &BvhNode, n2: &BvhNode| n1.aabb().transform_by(&rel).intersects(&n2.aabb());
    for (i, j) in t1.bvh().leaf_pairs(t2.bvh(), check) {
        let (a, b) = (t1.triangle(i), t2.triangle(j));
        if super::tri_tri::triangles_intersect(&[rel * a.a, rel * a.b, rel * a.c], &[b.a, b.b, b.c])
        {
            return true;
        }
    }
    false
}

/// Counts the collision queries a check makes (no global state: the
/// counter travels with the sweep).
#[derive(Debug, Default, Clone, Copy)]
pub(crate) struct QueryCount(pub u64);

impl QueryCount {
    /// True when `a` and `b` overlap (surfaces cross or touch). parry's
    /// triangle-mesh tests are surface tests: a body wholly inside another
    /// is not seen, which a sweep that starts free and steps less than a
    /// wall thickness never meets; the neutral-pose interference check adds
    /// a point-in-solid test for it.
    pub fn intersects(&mut self, a: &Body, b: &Body) -> Result<bool, CheckError> {
        self.0 += 1;
        if let (Some(t1), Some(t2)) = (a.shape.as_trimesh(), b.shape.as_trimesh()) {
            return Ok(meshes_intersect(&a.iso, t1, &b.iso, t2));
        }
        query::intersection_test(&a.iso, a.shape.as_ref(), &b.iso, b.shape.as_ref()).map_err(|_| {
            CheckError::UnsupportedQuery {
                a: a.name.clone(),
                b: b.name.clone(),
            }
        })
    }

    /// Smallest distance between `a` and `b`, mm (0 when they touch).
    pub fn distance(&mut self, a: &Body, b: &Body) -> Result<f64, CheckError> {
        self.0 += 1;
        query::distance(&a.iso, a.shape.as_ref(), &b.iso, b.shape.as_ref()).map_err(|_| {
            CheckError::UnsupportedQuery {
                a: a.name.clone(),
                b: b.name.clone(),
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn mesh_test_agrees_with_parry_on_the_reference_bodies() {
        let (_, p) = crate::checks::test_support::reference();
        let shapes = [
            trimesh_shape("c1", &p.casing_1.mesh).unwrap(),
            trimesh_shape("c2", &p.casing_2.mesh).unwrap(),
            trimesh_shape("x", &p.cross.mesh).unwrap(),
        ];
        let (mut hits, mut total) = (0, 0);
        // A deterministic spread of poses over ±90° on both axes.
        for k in 0..120 {
            let pitch = ((k * 37) % 181) as f64 - 90.0;
            let yaw = ((k * 53) % 181) as f64 - 90.0;
            let isos = [
                Isometry3::rotation(Vector3::y() * pitch.to_radians()),
                Isometry3::rotation(Vector3::z() * yaw.to_radians()),
                Isometry3::identity(),
            ];
            for (i, j) in [(0, 1), (0, 2), (1, 2)] {
                let ours = meshes_intersect(
                    &isos[i],
                    shapes[i].as_trimesh().unwrap(),
                    &isos[j],
                    shapes[j].as_trimesh().unwrap(),
                );
                let parry = query::intersection_test(
                    &isos[i],
                    shapes[i].as_ref(),
                    &isos[j],
                    shapes[j].as_ref(),
                )
                .unwrap();
                assert_eq!(ours, parry, "pose {pitch} {yaw}, pair {i} {j}");
                hits += ours as usize;
                total += 1;
            }
        }
        // Both outcomes were exercised.
        assert!(hits > 10 && hits < total - 10, "{hits} of {total}");
    }
}
