//! Ray casting against our own [`Mesh`] that can skip triangles a check
//! must ignore (drilled holes), and point-in-solid tests by counting
//! crossings. First hits go through parry3d's BVH (re-cast past a skipped
//! triangle); the crossing count is brute force (a handful of calls).

use crate::geometry::Mesh;
use nalgebra::{Point3, Vector3};
use parry3d_f64::query::{Ray, RayCast};
use parry3d_f64::shape::{FeatureId, TriMesh};

/// A mesh's triangles prepared for ray tests, mm.
#[derive(Debug, Clone)]
pub(crate) struct TriangleSoup {
    a: Vec<Point3<f64>>,
    e1: Vec<Vector3<f64>>,
    e2: Vec<Vector3<f64>>,
    /// Unit outward normal of each triangle (zero for degenerate ones).
    pub normal: Vec<Vector3<f64>>,
    /// Area of each triangle, mm².
    pub area: Vec<f64>,
    /// Centroid of each triangle, mm.
    pub centroid: Vec<Point3<f64>>,
    /// The same triangles in a BVH for first-hit queries.
    bvh: Option<TriMesh>,
}

/// Determinant below which a ray counts as parallel to a triangle.
const PARALLEL_EPS: f64 = 1e-12;

impl TriangleSoup {
    /// Prepares `mesh`.
    pub fn new(mesh: &Mesh) -> Self {
        let n = mesh.triangles.len();
        let mut s = TriangleSoup {
            a: Vec::with_capacity(n),
            e1: Vec::with_capacity(n),
            e2: Vec::with_capacity(n),
            normal: Vec::with_capacity(n),
            area: Vec::with_capacity(n),
            centroid: Vec::with_capacity(n),
            bvh: mesh.to_trimesh(),
        };
        for [a, b, c] in mesh.triangles_points() {
            let (e1, e2) = (b - a, c - a);
            let cr = e1.cross(&e2);
            let len = cr.norm();
            s.a.push(a);
            s.e1.push(e1);
            s.e2.push(e2);
            s.normal.push(if len > 0.0 {
                cr / len
            } else {
                Vector3::zeros()
            });
            s.area.push(0.5 * len);
            s.centroid
                .push(Point3::from((a.coords + b.coords + c.coords) / 3.0));
        }
        s
    }

    /// Four points spread over triangle `t`: its centroid and the points
    /// halfway from the centroid to each corner.
    pub fn samples(&self, t: usize) -> [Point3<f64>; 4] {
        let c = self.centroid[t];
        let corners = [self.a[t], self.a[t] + self.e1[t], self.a[t] + self.e2[t]];
        [
            c,
            nalgebra::center(&c, &corners[0]),
            nalgebra::center(&c, &corners[1]),
            nalgebra::center(&c, &corners[2]),
        ]
    }

    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.a.len()
    }

    /// Ray parameter of the hit on triangle `t` (Möller–Trumbore), if the
    /// ray `origin + s dir` with `s > min_s` crosses it.
    fn hit(&self, t: usize, origin: &Point3<f64>, dir: &Vector3<f64>, min_s: f64) -> Option<f64> {
        let p = dir.cross(&self.e2[t]);
        let det = self.e1[t].dot(&p);
        if det.abs() < PARALLEL_EPS {
            return None;
        }
        let inv = 1.0 / det;
        let s = origin - self.a[t];
        let u = s.dot(&p) * inv;
        if !(0.0..=1.0).contains(&u) {
            return None;
        }
        let q = s.cross(&self.e1[t]);
        let v = dir.dot(&q) * inv;
        if v < 0.0 || u + v > 1.0 {
            return None;
        }
        let dist = self.e2[t].dot(&q) * inv;
        (dist > min_s).then_some(dist)
    }

    /// The three corners of triangle `t`, mm.
    pub fn triangle_vertices(&self, t: usize) -> [Point3<f64>; 3] {
        let a = self.a[t];
        [a, a + self.e1[t], a + self.e2[t]]
    }

    /// The nearest hit past `min_s` on a triangle `keep` accepts: (ray
    /// parameter, triangle).
    pub fn first_hit(
        &self,
        origin: &Point3<f64>,
        dir: &Vector3<f64>,
        min_s: f64,
        keep: impl Fn(usize) -> bool,
    ) -> Option<(f64, usize)> {
        let Some(bvh) = &self.bvh else {
            return self.first_hit_brute(origin, dir, min_s, keep);
        };
        let (n, len) = (self.len(), dir.norm());
        let mut start = min_s;
        loop {
            let ray = Ray::new(origin + dir * start, *dir);
            let hit = bvh.cast_local_ray_and_get_normal(&ray, f64::MAX, false)?;
            let s = start + hit.time_of_impact;
            let FeatureId::Face(f) = hit.feature else {
                return None;
            };
            // Back-face hits are numbered past the last triangle.
            let t = (f as usize) % n.max(1);
            if s > min_s && keep(t) {
                return Some((s, t));
            }
            // Step past the skipped triangle (1 nm along the ray).
            start = s + 1e-6 / len.max(1e-300);
        }
    }

    /// [`Self::first_hit`] by testing every triangle.
    pub fn first_hit_brute(
        &self,
        origin: &Point3<f64>,
        dir: &Vector3<f64>,
        min_s: f64,
        keep: impl Fn(usize) -> bool,
    ) -> Option<(f64, usize)> {
        let mut best: Option<(f64, usize)> = None;
        for t in 0..self.len() {
            if let Some(s) = self.hit(t, origin, dir, min_s) {
                if best.is_none_or(|(b, _)| s < b) && keep(t) {
                    best = Some((s, t));
                }
            }
        }
        best
    }

    /// True when `p` lies inside the closed mesh (odd number of crossings of
    /// a ray in a direction no part edge is likely to be parallel to).
    pub fn contains(&self, p: &Point3<f64>) -> bool {
        let dir = Vector3::new(0.577_215_664_9, 0.618_033_988_7, 0.533_333_1).normalize();
        (0..self.len())
            .filter(|&t| self.hit(t, p, &dir, 0.0).is_some())
            .count()
            % 2
            == 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::cuboid;

    #[test]
    fn box_hits_and_containment() {
        let b = cuboid(Point3::new(0.0, 0.0, 0.0), Point3::new(2.0, 3.0, 4.0)).unwrap();
        let s = TriangleSoup::new(&b);
        let (d, t) = s
            .first_hit(&Point3::new(1.0, 1.0, -1.0), &Vector3::z(), 0.0, |_| true)
            .unwrap();
        assert!((d - 1.0).abs() < 1e-12);
        assert!(s.normal[t].z < -0.99);
        assert!(s.contains(&Point3::new(1.0, 1.5, 2.0)));
        assert!(!s.contains(&Point3::new(3.0, 1.5, 2.0)));
        // BVH and brute force agree, also when skipping the nearest face.
        let (o, d) = (
            Point3::new(1.0, 1.2, 2.0),
            Vector3::new(0.3, 1.0, 0.1).normalize(),
        );
        let skip = |t: usize| s.normal[t].y < 0.99;
        let (a, b) = (
            s.first_hit(&o, &d, 0.0, |_| true).unwrap(),
            s.first_hit_brute(&o, &d, 0.0, |_| true).unwrap(),
        );
        assert!((a.0 - b.0).abs() < 1e-9 && a.1 == b.1, "{a:?} {b:?}");
        assert_eq!(
            s.first_hit(&o, &d, 0.0, skip).map(|h| h.1),
            s.first_hit_brute(&o, &d, 0.0, skip).map(|h| h.1)
        );
        assert!(s.first_hit(&o, &d, 0.0, |_| false).is_none());
    }
}
