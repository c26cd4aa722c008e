//! The watertightness and orientation check run on every solid we output.

use super::{GeometryError, Mesh};
use std::collections::HashMap;

/// Smallest triangle area, mm², below which a triangle counts as degenerate.
const MIN_TRIANGLE_AREA_MM2: f64 = 1e-12;

/// What [`check_solid`] measured.
#[derive(Debug, Clone, PartialEq)]
pub struct SolidReport {
    /// Triangle count.
    pub triangles: usize,
    /// Undirected edges not shared by exactly two triangles.
    pub open_or_overshared_edges: usize,
    /// Directed edges used twice (neighbours wound against each other).
    pub inconsistent_edges: usize,
    /// Triangles of (near) zero area.
    pub degenerate_triangles: usize,
    /// Signed volume, mm³ (positive when outward-oriented).
    pub volume_mm3: f64,
}

impl SolidReport {
    /// True when the mesh is closed, consistently and outwardly oriented and
    /// free of degenerate triangles.
    pub fn is_valid(&self) -> bool {
        self.triangles > 0
            && self.open_or_overshared_edges == 0
            && self.inconsistent_edges == 0
            && self.degenerate_triangles == 0
            && self.volume_mm3 > 0.0
    }
}

/// Measures watertightness: every edge in exactly two triangles, each
/// directed edge once (consistent winding), no zero-area triangles, and a
/// positive enclosed volume (outward normals).
pub fn measure_solid(mesh: &Mesh) -> SolidReport {
    let mut undirected: HashMap<(u32, u32), u32> = HashMap::with_capacity(mesh.triangles.len() * 2);
    let mut directed: HashMap<(u32, u32), u32> = HashMap::with_capacity(mesh.triangles.len() * 3);
    let mut degenerate = 0;
    for (t, tri) in mesh.triangles.iter().enumerate() {
        if mesh.triangle_normal(t).norm() * 0.5 < MIN_TRIANGLE_AREA_MM2 {
            degenerate += 1;
        }
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            *undirected.entry((a.min(b), a.max(b))).or_default() += 1;
            *directed.entry((a, b)).or_default() += 1;
        }
    }
    SolidReport {
        triangles: mesh.triangles.len(),
        open_or_overshared_edges: undirected.values().filter(|&&n| n != 2).count(),
        inconsistent_edges: directed.values().filter(|&&n| n > 1).count(),
        degenerate_triangles: degenerate,
        volume_mm3: mesh.signed_volume(),
    }
}

/// `measure_solid` as a pass/fail naming the first failed property.
pub fn check_solid(name: &str, mesh: &Mesh) -> Result<SolidReport, GeometryError> {
    let r = measure_solid(mesh);
    let detail = if r.triangles == 0 {
        "it has no triangles".to_string()
    } else if r.open_or_overshared_edges > 0 {
        format!(
            "{} edges are not shared by exactly two triangles",
            r.open_or_overshared_edges
        )
    } else if r.inconsistent_edges > 0 {
        format!("{} edges are wound inconsistently", r.inconsistent_edges)
    } else if r.degenerate_triangles > 0 {
        format!("{} triangles have zero area", r.degenerate_triangles)
    } else if r.volume_mm3 <= 0.0 {
        format!("its normals point inward (volume {} mm3)", r.volume_mm3)
    } else {
        return Ok(r);
    };
    Err(GeometryError::NotWatertight {
        name: name.to_string(),
        detail,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::cuboid;
    use nalgebra::Point3;

    fn unit_box() -> Mesh {
        cuboid(Point3::origin(), Point3::new(1.0, 1.0, 1.0)).unwrap()
    }

    #[test]
    fn closed_box_passes() {
        assert!(check_solid("box", &unit_box()).unwrap().is_valid());
    }

    #[test]
    fn removing_a_triangle_is_caught() {
        let mut m = unit_box();
        m.triangles.pop();
        let e = check_solid("box", &m).unwrap_err().to_string();
        assert!(e.contains("not shared by exactly two"), "{e}");
    }

    #[test]
    fn flipped_triangle_is_caught() {
        let mut m = unit_box();
        m.triangles[0] = [m.triangles[0][0], m.triangles[0][2], m.triangles[0][1]];
        assert!(check_solid("box", &m)
            .unwrap_err()
            .to_string()
            .contains("inconsistently"));
    }

    #[test]
    fn inside_out_is_caught() {
        let m = unit_box();
        let flipped = Mesh::new(
            m.vertices.clone(),
            m.triangles.iter().map(|&[a, b, c]| [a, c, b]).collect(),
        );
        assert!(check_solid("box", &flipped)
            .unwrap_err()
            .to_string()
            .contains("inward"));
    }
}
