//! Collision bodies and the counted parry3d queries the range-of-motion and
//! interference checks share.

use super::CheckError;
use crate::geometry::Mesh;
use nalgebra::{Isometry3, Point3};
use parry3d_f64::query;
use parry3d_f64::shape::{Capsule, SharedShape};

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
