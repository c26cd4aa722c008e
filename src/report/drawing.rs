//! Line drawings of a part from its mesh: the feature edges (sharp edges,
//! where the faces meet at more than [`SHARP_DEG`]) and the silhouette of
//! the curved faces, seen in three orthographic views and an isometric,
//! with the hidden parts of each edge removed by a depth buffer.

use crate::geometry::Mesh;
use nalgebra::{Point3, Vector3};

/// Faces meeting at more than this angle draw their edge, degrees.
pub const SHARP_DEG: f64 = 25.0;

/// Depth-buffer resolution, cells per mm of the part.
const CELLS_PER_MM: f64 = 2.0;
/// An edge point is hidden only by a surface more than this in front of
/// it, mm (an edge lies exactly on its own faces).
const DEPTH_TOLERANCE_MM: f64 = 0.01;

/// A view: screen right and up, and the direction towards the viewer.
#[derive(Debug, Clone, Copy)]
pub struct View {
    /// Name on the drawing.
    pub name: &'static str,
    /// Screen x in the module frame (unit).
    pub right: Vector3<f64>,
    /// Screen y (unit).
    pub up: Vector3<f64>,
}

impl View {
    fn toward_viewer(&self) -> Vector3<f64> {
        self.right.cross(&self.up)
    }
    fn project(&self, p: &Point3<f64>) -> (f64, f64, f64) {
        let v = p.coords;
        (
            v.dot(&self.right),
            v.dot(&self.up),
            v.dot(&self.toward_viewer()),
        )
    }
}

/// Top view (looking down), front view (from the side, -y), right view
/// (from the head end, +x), isometric (from +x, -y, +z): third-angle layout.
pub fn standard_views() -> [View; 4] {
    let iso_d = Vector3::new(1.0, -1.0, 1.0).normalize();
    let iso_r = Vector3::z().cross(&iso_d).normalize();
    [
        View {
            name: "top",
            right: Vector3::x(),
            up: Vector3::y(),
        },
        View {
            name: "front",
            right: Vector3::x(),
            up: Vector3::z(),
        },
        View {
            name: "right",
            right: Vector3::y(),
            up: Vector3::z(),
        },
        View {
            name: "isometric",
            right: iso_r,
            up: iso_d.cross(&iso_r),
        },
    ]
}

/// The visible lines of one view, in view millimetres (x right, y up).
#[derive(Debug, Clone, PartialEq)]
pub struct ViewDrawing {
    /// View name.
    pub name: &'static str,
    /// Visible line segments.
    pub segments: Vec<[(f64, f64); 2]>,
    /// Extent of the part in this view: min corner.
    pub min: (f64, f64),
    /// Extent: max corner.
    pub max: (f64, f64),
}

/// Each edge with its one or two faces.
struct EdgeTable {
    /// (vertex a, vertex b, face 1, face 2 or u32::MAX on a boundary).
    edges: Vec<(u32, u32, u32, u32)>,
    normals: Vec<Vector3<f64>>,
}

fn edge_table(mesh: &Mesh) -> EdgeTable {
    let normals = (0..mesh.triangles.len())
        .map(|t| mesh.triangle_normal(t))
        .collect();
    let mut half: Vec<(u32, u32, u32)> = Vec::with_capacity(mesh.triangles.len() * 3);
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            half.push((a.min(b), a.max(b), t as u32));
        }
    }
    half.sort_unstable();
    let mut edges = Vec::with_capacity(half.len() / 2);
    let mut i = 0;
    while i < half.len() {
        let (a, b, f1) = half[i];
        let f2 = match half.get(i + 1) {
            Some(&(a2, b2, f)) if a2 == a && b2 == b => {
                i += 1;
                f
            }
            _ => u32::MAX,
        };
        edges.push((a, b, f1, f2));
        i += 1;
    }
    EdgeTable { edges, normals }
}

/// A depth buffer over the view's extent that keeps, per cell, the nearest
/// triangle; visibility is then decided on the exact triangles.
struct DepthBuffer {
    w: usize,
    h: usize,
    x0: f64,
    y0: f64,
    depth: Vec<f64>,
    tri: Vec<u32>,
}

/// Barycentric weights of `p` in the projected triangle, or `None` when
/// degenerate.
fn barycentric(c: &[(f64, f64, f64); 3], px: f64, py: f64) -> Option<(f64, f64, f64)> {
    let area = (c[1].0 - c[0].0) * (c[2].1 - c[0].1) - (c[2].0 - c[0].0) * (c[1].1 - c[0].1);
    if area.abs() < 1e-14 {
        return None;
    }
    let w0 = ((c[1].0 - px) * (c[2].1 - py) - (c[2].0 - px) * (c[1].1 - py)) / area;
    let w1 = ((c[2].0 - px) * (c[0].1 - py) - (c[0].0 - px) * (c[2].1 - py)) / area;
    Some((w0, w1, 1.0 - w0 - w1))
}

impl DepthBuffer {
    fn new(min: (f64, f64), max: (f64, f64)) -> Self {
        let w = (((max.0 - min.0) * CELLS_PER_MM).ceil() as usize + 3).min(2000);
        let h = (((max.1 - min.1) * CELLS_PER_MM).ceil() as usize + 3).min(2000);
        DepthBuffer {
            w,
            h,
            x0: min.0 - 1.0 / CELLS_PER_MM,
            y0: min.1 - 1.0 / CELLS_PER_MM,
            depth: vec![f64::NEG_INFINITY; w * h],
            tri: vec![u32::MAX; w * h],
        }
    }
    fn cell(&self, x: f64, y: f64) -> (f64, f64) {
        ((x - self.x0) * CELLS_PER_MM, (y - self.y0) * CELLS_PER_MM)
    }
    /// Rasterises projected triangle `t`, keeping the nearest per cell.
    fn triangle(&mut self, t: u32, p: [(f64, f64, f64); 3]) {
        let to_cell = |q: (f64, f64, f64)| {
            let (cx, cy) = self.cell(q.0, q.1);
            (cx, cy, q.2)
        };
        let c = [to_cell(p[0]), to_cell(p[1]), to_cell(p[2])];
        let xs = [c[0].0, c[1].0, c[2].0];
        let ys = [c[0].1, c[1].1, c[2].1];
        let lo_x = xs
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
            .floor()
            .max(0.0) as usize;
        let hi_x = (xs
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
            .ceil()
            .max(0.0) as usize)
            .min(self.w - 1);
        let lo_y = ys
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
            .floor()
            .max(0.0) as usize;
        let hi_y = (ys
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
            .ceil()
            .max(0.0) as usize)
            .min(self.h - 1);
        for j in lo_y..=hi_y {
            for i in lo_x..=hi_x {
                let Some((w0, w1, w2)) = barycentric(&c, i as f64 + 0.5, j as f64 + 0.5) else {
                    return;
                };
                if w0 < -1e-9 || w1 < -1e-9 || w2 < -1e-9 {
                    continue;
                }
                let z = w0 * c[0].2 + w1 * c[1].2 + w2 * c[2].2;
                let k = j * self.w + i;
                if z > self.depth[k] {
                    self.depth[k] = z;
                    self.tri[k] = t;
                }
            }
        }
    }
    /// True when no triangle nearest in the point's cell or its neighbours
    /// covers the point in front of it (exact depth on that triangle).
    fn visible(
        &self,
        x: f64,
        y: f64,
        z: f64,
        corners: &dyn Fn(u32) -> [(f64, f64, f64); 3],
    ) -> bool {
        let (cx, cy) = self.cell(x, y);
        let (i, j) = (cx.floor() as isize, cy.floor() as isize);
        let mut seen = [u32::MAX; 9];
        let mut n = 0;
        for dj in -1..=1 {
            for di in -1..=1 {
                let (a, b) = (i + di, j + dj);
                if a < 0 || b < 0 || a as usize >= self.w || b as usize >= self.h {
                    continue;
                }
                let t = self.tri[b as usize * self.w + a as usize];
                if t == u32::MAX || seen[..n].contains(&t) {
                    continue;
                }
                seen[n] = t;
                n += 1;
                let c = corners(t);
                let Some((w0, w1, w2)) = barycentric(&c, x, y) else {
                    continue;
                };
                if w0 < -1e-9 || w1 < -1e-9 || w2 < -1e-9 {
                    continue; // the point is outside this triangle
                }
                if w0 * c[0].2 + w1 * c[1].2 + w2 * c[2].2 > z + DEPTH_TOLERANCE_MM {
                    return false;
                }
            }
        }
        true
    }
}

/// The drawing of `mesh` in `view`.
pub fn draw_view(mesh: &Mesh, view: &View) -> ViewDrawing {
    draw_with_table(mesh, &edge_table(mesh), view)
}

/// The drawings of `mesh` in each of `views` (the edge table built once).
pub fn draw_views(mesh: &Mesh, views: &[View]) -> Vec<ViewDrawing> {
    let table = edge_table(mesh);
    views
        .iter()
        .map(|v| draw_with_table(mesh, &table, v))
        .collect()
}

fn draw_with_table(mesh: &Mesh, table: &EdgeTable, view: &View) -> ViewDrawing {
    let proj: Vec<(f64, f64, f64)> = mesh.vertices.iter().map(|p| view.project(p)).collect();
    let mut min = (f64::INFINITY, f64::INFINITY);
    let mut max = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for &(x, y, _) in &proj {
        min = (min.0.min(x), min.1.min(y));
        max = (max.0.max(x), max.1.max(y));
    }
    if proj.is_empty() {
        return ViewDrawing {
            name: view.name,
            segments: Vec::new(),
            min: (0.0, 0.0),
            max: (0.0, 0.0),
        };
    }
    let mut zbuf = DepthBuffer::new(min, max);
    let corners = |t: u32| {
        let v = mesh.triangles[t as usize];
        [
            proj[v[0] as usize],
            proj[v[1] as usize],
            proj[v[2] as usize],
        ]
    };
    for t in 0..mesh.triangles.len() as u32 {
        zbuf.triangle(t, corners(t));
    }
    let d = view.toward_viewer();
    let cos_sharp = SHARP_DEG.to_radians().cos();
    let mut segments = Vec::new();
    for &(a, b, f1, f2) in &table.edges {
        let drawn = if f2 == u32::MAX {
            true
        } else {
            let (n1, n2) = (table.normals[f1 as usize], table.normals[f2 as usize]);
            n1.dot(&n2) < cos_sharp || (n1.dot(&d) > 0.0) != (n2.dot(&d) > 0.0)
        };
        if drawn {
            visible_pieces(
                &zbuf,
                &corners,
                proj[a as usize],
                proj[b as usize],
                &mut segments,
            );
        }
    }
    ViewDrawing {
        name: view.name,
        segments,
        min,
        max,
    }
}

/// Splits the edge a-b into its visible runs, sampled every half cell.
fn visible_pieces(
    zbuf: &DepthBuffer,
    corners: &dyn Fn(u32) -> [(f64, f64, f64); 3],
    a: (f64, f64, f64),
    b: (f64, f64, f64),
    out: &mut Vec<[(f64, f64); 2]>,
) {
    let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
    let n = ((len * CELLS_PER_MM).ceil() as usize).max(1);
    let at = |s: f64| {
        (
            a.0 + s * (b.0 - a.0),
            a.1 + s * (b.1 - a.1),
            a.2 + s * (b.2 - a.2),
        )
    };
    let mut run_start: Option<f64> = None;
    for k in 0..=n {
        let s = k as f64 / n as f64;
        let (x, y, z) = at(s);
        let vis = zbuf.visible(x, y, z, corners);
        match (vis, run_start) {
            (true, None) => run_start = Some(s),
            (false, Some(s0)) => {
                let s1 = (k as f64 - 0.5) / n as f64;
                if s1 > s0 {
                    let (p, q) = (at(s0), at(s1));
                    out.push([(p.0, p.1), (q.0, q.1)]);
                }
                run_start = None;
            }
            _ => {}
        }
    }
    if let Some(s0) = run_start {
        let p = at(s0);
        out.push([(p.0, p.1), (b.0, b.1)]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{cuboid, cylinder_between, Axis};

    #[test]
    fn a_box_seen_from_the_top_shows_its_four_outline_edges_only() {
        let m = cuboid(Point3::new(0.0, 0.0, 0.0), Point3::new(20.0, 10.0, 5.0)).unwrap();
        let top = draw_view(&m, &standard_views()[0]);
        let total: f64 = top
            .segments
            .iter()
            .map(|[p, q]| ((q.0 - p.0).powi(2) + (q.1 - p.1).powi(2)).sqrt())
            .sum();
        // The outline is 2 (20 + 10) = 60 mm; the bottom face's edges lie
        // under the top ones and the vertical edges project to points.
        assert!((total - 60.0).abs() < 1.0, "{total}");
        assert!(((top.max.0 - top.min.0) - 20.0).abs() < 1e-9);
    }

    #[test]
    fn the_isometric_box_hides_its_three_back_edges() {
        let m = cuboid(Point3::new(0.0, 0.0, 0.0), Point3::new(10.0, 10.0, 10.0)).unwrap();
        let iso = draw_view(&m, &standard_views()[3]);
        let total: f64 = iso
            .segments
            .iter()
            .map(|[p, q]| ((q.0 - p.0).powi(2) + (q.1 - p.1).powi(2)).sqrt())
            .sum();
        // 12 edges of 10 mm; 3 are hidden. Each projects to 10 sqrt(2/3).
        let each = 10.0 * (2.0f64 / 3.0).sqrt();
        assert!(
            (total - 9.0 * each).abs() < 0.05 * each * 9.0,
            "{total} vs {}",
            9.0 * each
        );
    }

    #[test]
    fn a_cylinder_from_the_side_draws_its_silhouette() {
        let m = cylinder_between(Axis::Z, Point3::new(0.0, 0.0, 0.0), 5.0, 0.0, 20.0).unwrap();
        let front = draw_view(&m, &standard_views()[1]);
        // Two silhouette lines of 20 mm and two end lines of 10 mm.
        let vertical: f64 = front
            .segments
            .iter()
            .filter(|[p, q]| (q.0 - p.0).abs() < 1e-6)
            .map(|[p, q]| (q.1 - p.1).abs())
            .sum();
        assert!((vertical - 40.0).abs() < 1.5, "{vertical}");
    }
}
