//! The triangle mesh type shared by every stage.

use nalgebra::{Isometry3, Point3, Vector3};

/// A triangle mesh in millimetres. A solid is closed and its triangles wind
/// counter-clockwise seen from outside (outward normals).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions, mm.
    pub vertices: Vec<Point3<f64>>,
    /// Vertex indices of each triangle, counter-clockwise from outside.
    pub triangles: Vec<[u32; 3]>,
}

/// An axis-aligned box, mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Smallest corner.
    pub min: Point3<f64>,
    /// Largest corner.
    pub max: Point3<f64>,
}

impl Aabb {
    /// Edge lengths along x, y and z.
    pub fn size(&self) -> Vector3<f64> {
        self.max - self.min
    }
    /// Centre point.
    pub fn center(&self) -> Point3<f64> {
        nalgebra::center(&self.min, &self.max)
    }
}

impl Mesh {
    /// Builds a mesh from raw parts.
    pub fn new(vertices: Vec<Point3<f64>>, triangles: Vec<[u32; 3]>) -> Self {
        Self {
            vertices,
            triangles,
        }
    }

    /// True when the mesh has no triangles.
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// The three corner points of triangle `t`.
    pub fn triangle_points(&self, t: usize) -> [Point3<f64>; 3] {
        let [a, b, c] = self.triangles[t];
        [
            self.vertices[a as usize],
            self.vertices[b as usize],
            self.vertices[c as usize],
        ]
    }

    /// Iterates over the corner points of every triangle.
    pub fn triangles_points(&self) -> impl Iterator<Item = [Point3<f64>; 3]> + '_ {
        (0..self.triangles.len()).map(|t| self.triangle_points(t))
    }

    /// Unnormalised outward normal of triangle `t` (length = twice its area).
    pub fn triangle_normal(&self, t: usize) -> Vector3<f64> {
        let [a, b, c] = self.triangle_points(t);
        (b - a).cross(&(c - a))
    }

    /// Signed volume by the divergence theorem, mm³; positive for an
    /// outward-oriented closed mesh.
    pub fn signed_volume(&self) -> f64 {
        self.triangles_points()
            .map(|[a, b, c]| a.coords.dot(&b.coords.cross(&c.coords)))
            .sum::<f64>()
            / 6.0
    }

    /// Total surface area, mm².
    pub fn surface_area(&self) -> f64 {
        (0..self.triangles.len())
            .map(|t| self.triangle_normal(t).norm() * 0.5)
            .sum()
    }

    /// Bounding box; `None` for an empty mesh.
    pub fn aabb(&self) -> Option<Aabb> {
        let first = *self.vertices.first()?;
        let (mut min, mut max) = (first, first);
        for p in &self.vertices {
            min = min.inf(p);
            max = max.sup(p);
        }
        Some(Aabb { min, max })
    }

    /// A copy moved by a rigid transform.
    pub fn transformed(&self, iso: &Isometry3<f64>) -> Mesh {
        Mesh {
            vertices: self.vertices.iter().map(|p| iso * p).collect(),
            triangles: self.triangles.clone(),
        }
    }

    /// A copy moved by a translation, mm.
    pub fn translated(&self, offset: Vector3<f64>) -> Mesh {
        Mesh {
            vertices: self.vertices.iter().map(|p| p + offset).collect(),
            triangles: self.triangles.clone(),
        }
    }

    /// A copy mirrored in the plane `axis = 0` (winding flipped so the
    /// result is still outward-oriented).
    pub fn mirrored(&self, axis: usize) -> Mesh {
        let vertices = self
            .vertices
            .iter()
            .map(|p| {
                let mut q = *p;
                q[axis] = -q[axis];
                q
            })
            .collect();
        let triangles = self.triangles.iter().map(|&[a, b, c]| [a, c, b]).collect();
        Mesh {
            vertices,
            triangles,
        }
    }

    /// Appends another mesh's triangles (no boolean: the result is a
    /// multi-shell mesh, used for assemblies meant only for viewing).
    pub fn append(&mut self, other: &Mesh) {
        let base = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.triangles
            .extend(other.triangles.iter().map(|t| t.map(|i| i + base)));
    }

    /// A parry3d triangle mesh for collision and mass queries.
    pub fn to_trimesh(&self) -> Option<parry3d_f64::shape::TriMesh> {
        parry3d_f64::shape::TriMesh::new(self.vertices.clone(), self.triangles.clone()).ok()
    }
}
