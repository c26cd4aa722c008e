//! Drop-cutter: the lowest height a vertical cutter's tip can take at a
//! point (x, y) without entering a triangle mesh.
//!
//! Each triangle is met exactly, in the three ways a cutter can first touch
//! it when lowered (the formulation of opencamlib's `dropCutter` and of
//! Yau, Chuang and Lee, "Efficient NC simulation for multi-axis solid
//! machining with a universal APT cutter", 2001):
//! - **vertex**: a corner under the cutter's end;
//! - **edge**: the end touching an edge inside its length;
//! - **facet**: the end resting on the triangle's plane inside it.
//!
//! For a flat end (a disc of radius R) the highest point of a planar
//! triangle under the disc lies at a corner inside the disc, where an edge
//! crosses the disc's rim, or at the rim point up the plane's slope. For a
//! ball (centre c, radius R) the centre height over a point q at distance
//! d is `q.z + √(R² − d²)`; its maximum lies at a corner, at the edge point
//! where the ball is tangent to the edge's line, or where the ball is
//! tangent to the plane (contact `c − R n`). The largest over the cases and
//! over the triangles near (x, y) is the answer; nothing is sampled.
//!
//! Triangles are bucketed on an (x, y) grid of about the cutter's diameter,
//! so a query reads at most a few buckets.

use super::cutter::CutterShape;
use crate::geometry::Mesh;

/// One triangle, with what the queries need precomputed.
#[derive(Debug, Clone, Copy)]
struct Tri {
    p: [[f64; 3]; 3],
    /// Unit normal, oriented upwards (n.z ≥ 0).
    n: [f64; 3],
    /// Plane offset: n · x = w.
    w: f64,
    lo: [f64; 2],
    hi: [f64; 2],
    zmax: f64,
    /// Per edge (from corner k to k + 1), what the ball's edge case needs.
    edges: [Edge; 3],
}

/// An edge's (x, y) length, unit direction, slope, √(1 + slope²) and the
/// slope over that root, worked out once (no division in a query).
#[derive(Debug, Clone, Copy)]
struct Edge {
    l: f64,
    ex: f64,
    ey: f64,
    m: f64,
    k: f64,
    m_over_k: f64,
}

impl Edge {
    fn new(a: [f64; 3], b: [f64; 3]) -> Edge {
        let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
        let l = (ux * ux + uy * uy).sqrt();
        let (ex, ey) = (ux / l, uy / l);
        let m = (b[2] - a[2]) / l;
        let k = (1.0 + m * m).sqrt();
        Edge {
            l,
            ex,
            ey,
            m,
            k,
            m_over_k: m / k,
        }
    }
}

/// A mesh prepared for drop-cutter queries with one cutter.
#[derive(Debug, Clone)]
pub struct DropCutter {
    shape: CutterShape,
    radius: f64,
    tris: Vec<Tri>,
    /// Bucket grid origin, cell and size.
    x0: f64,
    y0: f64,
    cell: f64,
    nx: usize,
    ny: usize,
    /// Triangle indices of each bucket (CSR layout), each bucket's list
    /// sorted by descending top height so a query can stop early.
    start: Vec<u32>,
    items: Vec<u32>,
}

impl DropCutter {
    /// Prepares `mesh` for a cutter of `shape` and `radius_mm`.
    pub fn new(mesh: &Mesh, shape: CutterShape, radius_mm: f64) -> DropCutter {
        let mut tris = Vec::with_capacity(mesh.triangles.len());
        for [a, b, c] in mesh.triangles_points() {
            let p = [[a.x, a.y, a.z], [b.x, b.y, b.z], [c.x, c.y, c.z]];
            let n = (b - a).cross(&(c - a));
            let len = n.norm();
            if len < 1e-15 {
                continue; // degenerate: its edges belong to neighbours
            }
            let mut n = n / len;
            if n.z < 0.0 {
                n = -n;
            }
            tris.push(Tri {
                p,
                n: [n.x, n.y, n.z],
                w: n.x * a.x + n.y * a.y + n.z * a.z,
                lo: [a.x.min(b.x).min(c.x), a.y.min(b.y).min(c.y)],
                hi: [a.x.max(b.x).max(c.x), a.y.max(b.y).max(c.y)],
                zmax: a.z.max(b.z).max(c.z),
                edges: [
                    Edge::new(p[0], p[1]),
                    Edge::new(p[1], p[2]),
                    Edge::new(p[2], p[0]),
                ],
            });
        }
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for t in &tris {
            for k in 0..2 {
                lo[k] = lo[k].min(t.lo[k]);
                hi[k] = hi[k].max(t.hi[k]);
            }
        }
        if tris.is_empty() {
            lo = [0.0; 2];
            hi = [0.0; 2];
        }
        let cell = (2.0 * radius_mm).max(0.5);
        let nx = (((hi[0] - lo[0]) / cell).floor() as usize + 1).min(4096);
        let ny = (((hi[1] - lo[1]) / cell).floor() as usize + 1).min(4096);
        let cell = cell
            .max((hi[0] - lo[0]) / nx as f64)
            .max((hi[1] - lo[1]) / ny as f64);
        let mut buckets: Vec<Vec<u32>> = vec![Vec::new(); nx * ny];
        let idx =
            |v: f64, v0: f64, n: usize| (((v - v0) / cell).floor().max(0.0) as usize).min(n - 1);
        for (k, t) in tris.iter().enumerate() {
            // A cutter centred within R of the triangle's box touches it.
            let (i0, i1) = (
                idx(t.lo[0] - radius_mm, lo[0], nx),
                idx(t.hi[0] + radius_mm, lo[0], nx),
            );
            let (j0, j1) = (
                idx(t.lo[1] - radius_mm, lo[1], ny),
                idx(t.hi[1] + radius_mm, lo[1], ny),
            );
            for j in j0..=j1 {
                for i in i0..=i1 {
                    buckets[j * nx + i].push(k as u32);
                }
            }
        }
        let mut start = Vec::with_capacity(nx * ny + 1);
        let mut items = Vec::new();
        for b in &mut buckets {
            b.sort_by(|&x, &y| tris[y as usize].zmax.total_cmp(&tris[x as usize].zmax));
            start.push(items.len() as u32);
            items.extend_from_slice(b);
        }
        start.push(items.len() as u32);
        DropCutter {
            shape,
            radius: radius_mm,
            tris,
            x0: lo[0],
            y0: lo[1],
            cell,
            nx,
            ny,
            start,
            items,
        }
    }

    /// The cutter's radius, mm.
    pub fn radius_mm(&self) -> f64 {
        self.radius
    }

    /// The cutter's shape.
    pub fn shape(&self) -> CutterShape {
        self.shape
    }

    /// Lowest tip height at (x, y) touching no triangle, mm; `None` where
    /// no triangle is under the cutter.
    pub fn tip_z(&self, x: f64, y: f64) -> Option<f64> {
        let r = self.radius;
        let (fi, fj) = ((x - self.x0) / self.cell, (y - self.y0) / self.cell);
        if fi < -1.0 || fj < -1.0 || fi >= self.nx as f64 + 1.0 || fj >= self.ny as f64 + 1.0 {
            return None;
        }
        // ⌊f⌋ clamped at 0 is f truncated once f ≥ 0 (no libm `floor` call
        // on the baseline target).
        let i = (fi.max(0.0) as usize).min(self.nx - 1);
        let j = (fj.max(0.0) as usize).min(self.ny - 1);
        let k = j * self.nx + i;
        let bucket = &self.items[self.start[k] as usize..self.start[k + 1] as usize];
        // Ball: the centre can rise R above a triangle's top at most.
        // A drill is never dropped (it only bores along its axis): taken
        // as a flat disc, the lowest it could be.
        let lift = match self.shape {
            CutterShape::Flat | CutterShape::Drill => 0.0,
            CutterShape::Ball => r,
        };
        let mut best = f64::NEG_INFINITY;
        for &t in bucket {
            let t = &self.tris[t as usize];
            if t.zmax + lift <= best {
                break; // sorted by top: no later triangle can beat it
            }
            if x + r < t.lo[0] || x - r > t.hi[0] || y + r < t.lo[1] || y - r > t.hi[1] {
                continue;
            }
            best = match self.shape {
                CutterShape::Flat | CutterShape::Drill => best.max(flat_contact(t, x, y, r)),
                CutterShape::Ball => ball_contact(t, x, y, r, best),
            };
        }
        match self.shape {
            CutterShape::Flat | CutterShape::Drill => best.is_finite().then_some(best),
            CutterShape::Ball => best.is_finite().then_some(best - r),
        }
    }
}

/// Is (x, y) inside the triangle's projection (edges included)?
fn inside_xy(t: &Tri, x: f64, y: f64) -> bool {
    let [a, b, c] = t.p;
    let d1 = (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]);
    let d2 = (c[0] - b[0]) * (y - b[1]) - (c[1] - b[1]) * (x - b[0]);
    let d3 = (a[0] - c[0]) * (y - c[1]) - (a[1] - c[1]) * (x - c[0]);
    let eps = 1e-12;
    let neg = d1 < -eps || d2 < -eps || d3 < -eps;
    let pos = d1 > eps || d2 > eps || d3 > eps;
    !(neg && pos)
}

/// Highest point of the triangle under a flat disc of radius r at (x, y).
fn flat_contact(t: &Tri, x: f64, y: f64, r: f64) -> f64 {
    let mut best = f64::NEG_INFINITY;
    let r2 = r * r;
    // Vertices inside the disc.
    for v in &t.p {
        let d2 = (v[0] - x).powi(2) + (v[1] - y).powi(2);
        if d2 <= r2 {
            best = best.max(v[2]);
        }
    }
    // Edges crossing the rim.
    for e in 0..3 {
        let (a, b) = (t.p[e], t.p[(e + 1) % 3]);
        let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
        let (dx, dy) = (a[0] - x, a[1] - y);
        let qa = ux * ux + uy * uy;
        if qa < 1e-24 {
            continue; // vertical edge: its ends are vertices
        }
        let qb = 2.0 * (ux * dx + uy * dy);
        let qc = dx * dx + dy * dy - r2;
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            continue;
        }
        let s = disc.sqrt();
        for u in [(-qb - s) / (2.0 * qa), (-qb + s) / (2.0 * qa)] {
            if (0.0..=1.0).contains(&u) {
                best = best.max(a[2] + u * (b[2] - a[2]));
            }
        }
    }
    // Facet: the rim point up the slope, or the centre on a level facet.
    let [nx, ny, nz] = t.n;
    if nz > 1e-12 {
        let g = (nx * nx + ny * ny).sqrt();
        let (px, py) = if g > 1e-12 {
            // z = (w − nx x − ny y) / nz rises along −(nx, ny).
            (x - r * nx / g, y - r * ny / g)
        } else {
            (x, y)
        };
        if inside_xy(t, px, py) {
            best = best.max((t.w - nx * px - ny * py) / nz);
        }
    }
    best
}

/// Highest ball-centre height touching the triangle, ball radius r at (x, y),
/// or `best` when none is higher. The plane's tangency comes first, and an
/// edge's or a corner's root is taken only when its bound (the ball's
/// radius in place of the root, which is never more) is above the best so
/// far: the answer is the same maximum, fewer roots are taken.
fn ball_contact(t: &Tri, x: f64, y: f64, r: f64, mut best: f64) -> f64 {
    let r2 = r * r;
    let [nx, ny, nz] = t.n;
    if nz > 1e-12 {
        // Tangent to the plane: contact at centre − r n.
        let (px, py) = (x - r * nx, y - r * ny);
        if inside_xy(t, px, py) {
            best = best.max((t.w - nx * px - ny * py) / nz + r * nz);
        }
    }
    for (
        e,
        &Edge {
            l,
            ex,
            ey,
            m,
            k,
            m_over_k,
        },
    ) in t.edges.iter().enumerate()
    {
        let a = t.p[e];
        if l < 1e-12 {
            continue; // vertical edge: its ends are vertices
        }
        // Position of (x, y) along the edge and its distance off the line.
        let s0 = (x - a[0]) * ex + (y - a[1]) * ey;
        let d = (x - a[0]) * ey - (y - a[1]) * ex;
        if d.abs() > r {
            continue;
        }
        // In the vertical plane of the edge the ball is a circle of radius
        // rc around (s0, zc); the edge is z = a.z + m s. Tangency: contact at
        // s = s0 + rc m / √(1 + m²), centre at a.z + m s0 + rc √(1 + m²).
        let base = a[2] + m * s0;
        if base + r * k <= best {
            continue;
        }
        let rc = (r2 - d * d).sqrt();
        let sc = s0 + rc * m_over_k;
        if (0.0..=l).contains(&sc) {
            best = best.max(base + rc * k);
        }
    }
    for v in &t.p {
        if v[2] + r <= best {
            continue;
        }
        let d2 = (v[0] - x).powi(2) + (v[1] - y).powi(2);
        if d2 <= r2 {
            best = best.max(v[2] + (r2 - d2).sqrt());
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;

    fn one(p: [[f64; 3]; 3]) -> Mesh {
        Mesh::new(
            p.iter().map(|v| Point3::new(v[0], v[1], v[2])).collect(),
            vec![[0, 1, 2]],
        )
    }

    #[test]
    fn each_contact_case_is_found() {
        // A level triangle at z = 1: facet contact anywhere inside.
        let m = one([[0.0, 0.0, 1.0], [10.0, 0.0, 1.0], [0.0, 10.0, 1.0]]);
        let flat = DropCutter::new(&m, CutterShape::Flat, 1.0);
        let ball = DropCutter::new(&m, CutterShape::Ball, 1.0);
        assert_eq!(flat.tip_z(2.0, 2.0), Some(1.0));
        assert!((ball.tip_z(2.0, 2.0).unwrap() - 1.0).abs() < 1e-12);
        // Outside past the corner at the origin, 0.6 mm away diagonally:
        // vertex contact; the ball rises by √(1 − 0.36) − 1 below its rim.
        let (x, y) = (-0.6 / 2f64.sqrt(), -0.6 / 2f64.sqrt());
        assert_eq!(flat.tip_z(x, y), Some(1.0));
        let want = 1.0 + (1.0f64 - 0.36).sqrt() - 1.0;
        assert!((ball.tip_z(x, y).unwrap() - want).abs() < 1e-12);
        // Beside the edge y = 0 at distance 0.5: edge contact.
        assert_eq!(flat.tip_z(5.0, -0.5), Some(1.0));
        let want = (1.0f64 - 0.25).sqrt();
        assert!((ball.tip_z(5.0, -0.5).unwrap() - want).abs() < 1e-12);
        // Out of reach.
        assert_eq!(flat.tip_z(5.0, -1.5), None);
    }
}
