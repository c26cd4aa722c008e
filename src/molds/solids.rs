//! Solid operations the molds need beyond the geometry kernel: sweeping a
//! solid along a principal direction (the region a piece passes through as
//! it is pulled, or the shadow a part casts), point-in-solid by ray parity,
//! ray hits, and column intervals along z.
//!
//! A sweep along `d` of a closed solid `M` is `M` plus, for every triangle
//! facing `d`, the prism from the triangle to a plane across `d`: every
//! point that a ray from `M` along `d` reaches lies in one of them. The
//! prisms are convex (a triangle and its projection), so the sweep is one
//! balanced union of small convex solids.

use crate::geometry::{union_all, GeometryError, Mesh};
use nalgebra::{Point3, Vector3};

/// `|n·d|` below which a triangle counts as parallel to the direction.
const PARALLEL_EPS: f64 = 1e-9;

/// Vertices closer than this along every axis are one vertex, mm: the
/// kernel leaves slivers between a cylinder's vertex at `r·cos(π/2)` and a
/// box face at exactly 0; prisms standing on such slivers would meet
/// their neighbours along a line instead of a face.
pub const WELD_MM: f64 = 1e-9;

/// `mesh` with vertices within [`WELD_MM`] merged (the first one kept
/// exactly) and the triangles that collapse removed; the mesh unchanged
/// if merging would make an edge shared by more than two triangles.
pub fn welded(mesh: &Mesh) -> Mesh {
    use std::collections::HashMap;
    let key = |p: &Point3<f64>| {
        (
            (p.x / WELD_MM).round() as i64,
            (p.y / WELD_MM).round() as i64,
            (p.z / WELD_MM).round() as i64,
        )
    };
    let mut first: HashMap<(i64, i64, i64), u32> = HashMap::new();
    let mut map = Vec::with_capacity(mesh.vertices.len());
    let mut vertices = Vec::new();
    for p in &mesh.vertices {
        let k = key(p);
        let id = *first.entry(k).or_insert_with(|| {
            vertices.push(*p);
            (vertices.len() - 1) as u32
        });
        map.push(id);
    }
    if vertices.len() == mesh.vertices.len() {
        return mesh.clone();
    }
    let triangles: Vec<[u32; 3]> = mesh
        .triangles
        .iter()
        .map(|t| t.map(|i| map[i as usize]))
        .filter(|t| t[0] != t[1] && t[1] != t[2] && t[2] != t[0])
        .collect();
    let out = Mesh::new(vertices, triangles);
    if crate::geometry::check_solid("welded", &out).is_ok() {
        out
    } else {
        mesh.clone()
    }
}

/// Area below which a triangle of a piece counts as degenerate, mm² (the
/// watertightness check's limit).
const DEGENERATE_AREA_MM2: f64 = 1e-12;

/// `mesh` without the zero-area "cap" triangles the kernel leaves where a
/// cut passes through an edge (a vertex lying on the triangle's longest
/// edge): each cap and the triangle across that edge become the two
/// halves of the latter, split at the cap's vertex. The surface, the
/// volume and the edge pairing are unchanged; a cap whose neighbour the
/// split would leave degenerate too is left as it is (the check reports it).
pub fn without_caps(mesh: &Mesh) -> Mesh {
    use std::collections::HashMap;
    let mut m = mesh.clone();
    for _pass in 0..8 {
        let area = |m: &Mesh, t: usize| 0.5 * m.triangle_normal(t).norm();
        let mut by_edge: HashMap<(u32, u32), usize> = HashMap::new();
        for (t, tri) in m.triangles.iter().enumerate() {
            for k in 0..3 {
                by_edge.insert((tri[k], tri[(k + 1) % 3]), t);
            }
        }
        let mut touched = vec![false; m.triangles.len()];
        let mut changed = false;
        for t in 0..m.triangles.len() {
            if touched[t] || area(&m, t) >= DEGENERATE_AREA_MM2 {
                continue;
            }
            let tri = m.triangles[t];
            let len = |k: usize| {
                (m.vertices[tri[(k + 1) % 3] as usize] - m.vertices[tri[k] as usize]).norm()
            };
            let k = (0..3)
                .max_by(|&i, &j| len(i).total_cmp(&len(j)))
                .unwrap_or(0);
            let (a, b, c) = (tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]);
            let Some(&q) = by_edge.get(&(b, a)) else {
                continue;
            };
            if touched[q] {
                continue;
            }
            let d = m.triangles[q]
                .into_iter()
                .find(|&v| v != a && v != b)
                .unwrap_or(a);
            if c == d || by_edge.contains_key(&(c, d)) || by_edge.contains_key(&(d, c)) {
                continue; // the new edge c-d exists already: splitting would over-share it
            }
            let halves = [[b, c, d], [c, a, d]];
            let pts = |h: [u32; 3]| h.map(|v| m.vertices[v as usize]);
            let ok = halves.iter().all(|&h| {
                let [p, q2, r] = pts(h);
                0.5 * (q2 - p).cross(&(r - p)).norm() >= DEGENERATE_AREA_MM2
            });
            if !ok {
                continue;
            }
            m.triangles[t] = halves[0];
            m.triangles[q] = halves[1];
            touched[t] = true;
            touched[q] = true;
            changed = true;
        }
        if !changed {
            break;
        }
    }
    m
}

/// Edges shorter than this are collapsed when they make a zero-area
/// "needle" triangle, mm: far below the tooling's tolerances.
const NEEDLE_EDGE_MM: f64 = 1e-4;

/// `mesh` with the zero-area "needle" triangles (two vertices within
/// [`NEEDLE_EDGE_MM`]) removed by collapsing their short edge, each
/// collapse kept only when the mesh stays closed and consistently wound
/// (the link condition); then [`without_caps`].
pub fn without_slivers(mesh: &Mesh) -> Mesh {
    let mut m = without_caps(mesh);
    for _pass in 0..4 {
        let mut changed = false;
        let mut t = 0;
        while t < m.triangles.len() {
            if 0.5 * m.triangle_normal(t).norm() >= DEGENERATE_AREA_MM2 {
                t += 1;
                continue;
            }
            let tri = m.triangles[t];
            let short = (0..3).map(|k| (tri[k], tri[(k + 1) % 3])).find(|&(a, b)| {
                (m.vertices[a as usize] - m.vertices[b as usize]).norm() < NEEDLE_EDGE_MM
            });
            if let Some((keep, gone)) = short {
                let triangles: Vec<[u32; 3]> = m
                    .triangles
                    .iter()
                    .map(|t| t.map(|v| if v == gone { keep } else { v }))
                    .filter(|t| t[0] != t[1] && t[1] != t[2] && t[2] != t[0])
                    .collect();
                let trial = Mesh::new(m.vertices.clone(), triangles);
                if closed_and_consistent(&trial) {
                    m = trial;
                    changed = true;
                    continue;
                }
            }
            t += 1;
        }
        m = without_caps(&m);
        if !changed {
            break;
        }
    }
    m
}

/// Every directed edge once, with its reverse (closed, consistently wound).
fn closed_and_consistent(m: &Mesh) -> bool {
    let mut directed: Vec<(u32, u32)> = m
        .triangles
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3])))
        .collect();
    directed.sort_unstable();
    let unique = directed.windows(2).all(|w| w[0] != w[1]);
    unique
        && directed
            .iter()
            .all(|&(a, b)| directed.binary_search(&(b, a)).is_ok())
}

/// A principal direction: axis index and sign.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dir {
    /// 0, 1 or 2 for x, y, z.
    pub axis: usize,
    /// +1 or -1.
    pub sign: f64,
}

impl Dir {
    /// Unit vector.
    pub fn vector(self) -> Vector3<f64> {
        let mut v = Vector3::zeros();
        v[self.axis] = self.sign;
        v
    }
    /// The opposite direction.
    pub fn reversed(self) -> Dir {
        Dir {
            axis: self.axis,
            sign: -self.sign,
        }
    }
    /// `+x`, `-z`, ...
    pub fn label(self) -> String {
        format!(
            "{}{}",
            if self.sign > 0.0 { "+" } else { "-" },
            ["x", "y", "z"][self.axis]
        )
    }
    /// The principal direction of a unit vector, if it is one.
    pub fn of(v: &Vector3<f64>) -> Option<Dir> {
        (0..3).find_map(|axis| {
            let others = (0..3).filter(|&j| j != axis).all(|j| v[j].abs() < 1e-9);
            (others && v[axis].abs() > 0.5).then(|| Dir {
                axis,
                sign: v[axis].signum(),
            })
        })
    }
}

/// The prism between triangle `tri` and its projection along `d` onto the
/// plane where coordinate `d.axis` equals `w_end` (beyond every vertex
/// along `d`), outward-oriented; `None` when the triangle is parallel to
/// `d` (no volume).
pub fn prism_to_plane(tri: [Point3<f64>; 3], d: Dir, w_end: f64) -> Option<Mesh> {
    let n = (tri[1] - tri[0]).cross(&(tri[2] - tri[0]));
    if n.norm() < 1e-12 || (n[d.axis] / n.norm()).abs() < PARALLEL_EPS {
        return None;
    }
    let project = |p: &Point3<f64>| {
        let mut q = *p;
        q[d.axis] = w_end;
        q
    };
    // An edge along d projects to one point: the solid is then the
    // tetrahedron of the edge's far end from the plane, the third vertex,
    // the shared projection and the third vertex's projection.
    let scale = (tri[1] - tri[0]).norm() + (tri[2] - tri[1]).norm() + (tri[0] - tri[2]).norm();
    for i in 0..3 {
        let (a, b, c) = (tri[i], tri[(i + 1) % 3], tri[(i + 2) % 3]);
        if (project(&a) - project(&b)).norm() <= 1e-9 * scale {
            let far = if (a[d.axis] - w_end).abs() > (b[d.axis] - w_end).abs() {
                a
            } else {
                b
            };
            let mut m = Mesh::new(
                vec![far, c, project(&far), project(&c)],
                vec![[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]],
            );
            if m.signed_volume() < 0.0 {
                for t in &mut m.triangles {
                    t.swap(1, 2);
                }
            }
            return Some(m);
        }
    }
    let mut vertices = tri.to_vec();
    vertices.extend(tri.iter().map(project));
    // Faces for a triangle whose normal points along d (the cap at the
    // triangle faces against the sweep, the far cap along it).
    let mut triangles = vec![[0u32, 2, 1], [3, 4, 5]];
    for i in 0..3u32 {
        let j = (i + 1) % 3;
        triangles.push([i, j, j + 3]);
        triangles.push([i, j + 3, i + 3]);
    }
    let mut m = Mesh::new(vertices, triangles);
    if m.signed_volume() < 0.0 {
        for t in &mut m.triangles {
            t.swap(1, 2);
        }
    }
    Some(m)
}

/// How far a sweep prism's bottom sinks into the solid it stands on, mm,
/// so the two overlap in volume (the kernel keeps solids that only touch
/// face to face as separate shells). Vertices on a silhouette edge do not
/// sink: there the bottom would poke out of the solid.
const SINK_MM: f64 = 0.01;

/// The solid `mesh` swept along `d` up to the plane `w_end` (coordinate
/// `d.axis`), restricted to the triangles `keep` accepts: `mesh` united
/// with one prism per patch of edge-connected triangles facing `d`.
pub fn sweep(
    mesh: &Mesh,
    d: Dir,
    w_end: f64,
    keep: impl Fn(&[Point3<f64>; 3]) -> bool,
) -> Result<Mesh, GeometryError> {
    let mesh = welded(mesh);
    let mut all = vec![mesh.clone()];
    all.extend(facing_prisms(&mesh, d, w_end, keep));
    union_all(&all)
}

/// The prisms alone (see [`sweep`]), for a mesh already [`welded`].
pub fn facing_prisms(
    mesh: &Mesh,
    d: Dir,
    w_end: f64,
    keep: impl Fn(&[Point3<f64>; 3]) -> bool,
) -> Vec<Mesh> {
    use std::collections::HashMap;
    let dv = d.vector();
    let facing = |t: usize| {
        let n = mesh.triangle_normal(t);
        let len = n.norm();
        if len < 1e-12 {
            0.0
        } else {
            n.dot(&dv) / len
        }
    };
    let selected: Vec<bool> = (0..mesh.triangles.len())
        .map(|t| facing(t) > PARALLEL_EPS && keep(&mesh.triangle_points(t)))
        .collect();
    let mut by_edge: HashMap<(u32, u32), usize> = HashMap::new();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for e in 0..3 {
            by_edge.insert((tri[e], tri[(e + 1) % 3]), t);
        }
    }
    let mut seen = vec![false; mesh.triangles.len()];
    let mut out = Vec::new();
    for start in 0..mesh.triangles.len() {
        if !selected[start] || seen[start] {
            continue;
        }
        seen[start] = true;
        let mut patch = vec![start];
        let mut head = 0;
        while head < patch.len() {
            let t = patch[head];
            head += 1;
            let tri = mesh.triangles[t];
            for e in 0..3 {
                if let Some(&q) = by_edge.get(&(tri[(e + 1) % 3], tri[e])) {
                    if selected[q] && !seen[q] {
                        seen[q] = true;
                        patch.push(q);
                    }
                }
            }
        }
        match patch_prism(mesh, &patch, &selected, &by_edge, d, w_end, &facing) {
            Some(m) => out.push(m),
            None => {
                // A patch the one-piece prism cannot take (a vertical edge
                // on its rim): a prism per triangle, sunk the same way.
                for &t in &patch {
                    if let Some(m) = patch_prism(mesh, &[t], &selected, &by_edge, d, w_end, &facing)
                    {
                        out.push(m);
                    } else if let Some(m) =
                        prism_to_plane(mesh.triangle_points(t), d, far_end(mesh, &[t], d, w_end))
                    {
                        out.push(m);
                    }
                }
            }
        }
    }
    out
}

/// The end plane for a patch: `w_end`, or past its farthest vertex.
fn far_end(mesh: &Mesh, patch: &[usize], d: Dir, w_end: f64) -> f64 {
    let far = patch
        .iter()
        .flat_map(|&t| mesh.triangles[t])
        .map(|v| mesh.vertices[v as usize][d.axis] * d.sign)
        .fold(f64::NEG_INFINITY, f64::max);
    if far + 1e-6 >= w_end * d.sign {
        (far + 1.0) * d.sign
    } else {
        w_end
    }
}

/// One closed prism over a patch: its triangles (sunk by [`SINK_MM`] off
/// silhouettes) below, their projections on the end plane above, a wall
/// on every rim edge. `None` when that is not a valid solid.
#[allow(clippy::too_many_arguments)]
fn patch_prism(
    mesh: &Mesh,
    patch: &[usize],
    selected: &[bool],
    by_edge: &std::collections::HashMap<(u32, u32), usize>,
    d: Dir,
    w_end: f64,
    facing: &dyn Fn(usize) -> f64,
) -> Option<Mesh> {
    use std::collections::{HashMap, HashSet};
    let end = far_end(mesh, patch, d, w_end);
    let in_patch: HashSet<usize> = patch.iter().copied().collect();
    let dv = d.vector();
    let mut rim: Vec<(u32, u32)> = Vec::new();
    let mut silhouette: HashSet<u32> = HashSet::new();
    // Per rim vertex: the outward push (across rim edges whose neighbour
    // face rises along d, so the prism's wall cuts into that face instead
    // of lying on it face to face).
    let mut push: HashMap<u32, Vector3<f64>> = HashMap::new();
    for &t in patch {
        let tri = mesh.triangles[t];
        for e in 0..3 {
            let (a, b) = (tri[e], tri[(e + 1) % 3]);
            let other = by_edge.get(&(b, a)).copied();
            if other.is_some_and(|q| in_patch.contains(&q)) {
                continue;
            }
            rim.push((a, b));
            let Some(q) = other else {
                silhouette.insert(a);
                silhouette.insert(b);
                continue;
            };
            if facing(q) < -PARALLEL_EPS && !selected[q] {
                silhouette.insert(a);
                silhouette.insert(b);
                continue;
            }
            if facing(q).abs() <= PARALLEL_EPS {
                // A wall: does it rise along d from this edge?
                let [x, y, z] = mesh.triangles[q];
                let apex = [x, y, z]
                    .into_iter()
                    .find(|&v| v != a && v != b)
                    .unwrap_or(x);
                let (pa, pb) = (mesh.vertices[a as usize], mesh.vertices[b as usize]);
                let rise = (mesh.vertices[apex as usize] - pa).dot(&dv);
                if rise > 1e-9 {
                    // Outward normal of the edge in the plane across d.
                    let along = pb - pa;
                    let mut out = along.cross(&dv);
                    if out.norm() > 1e-12 {
                        out = out.normalize();
                        // Inside the patch lies on the left of a→b seen
                        // from +d: the cross product along×d points right.
                        *push.entry(a).or_insert_with(Vector3::zeros) += out;
                        *push.entry(b).or_insert_with(Vector3::zeros) += out;
                    }
                }
            }
        }
    }
    let mut vertices: Vec<Point3<f64>> = Vec::new();
    let mut bottom: HashMap<u32, u32> = HashMap::new();
    let mut top: HashMap<u32, u32> = HashMap::new();
    let mut top_at: HashMap<(u64, u64, u64), u32> = HashMap::new();
    for &t in patch {
        for v in mesh.triangles[t] {
            if bottom.contains_key(&v) {
                continue;
            }
            let p = mesh.vertices[v as usize];
            let mut sunk = if silhouette.contains(&v) {
                p
            } else {
                p - dv * SINK_MM
            };
            if let Some(o) = push.get(&v) {
                sunk += o * SINK_MM;
            }
            bottom.insert(v, vertices.len() as u32);
            vertices.push(sunk);
            let mut q = p;
            q[d.axis] = end;
            let key = (q.x.to_bits(), q.y.to_bits(), q.z.to_bits());
            let id = *top_at.entry(key).or_insert_with(|| {
                vertices.push(q);
                (vertices.len() - 1) as u32
            });
            top.insert(v, id);
        }
    }
    let mut triangles = Vec::new();
    for &t in patch {
        let [a, b, c] = mesh.triangles[t];
        triangles.push([bottom[&a], bottom[&c], bottom[&b]]);
        let tt = [top[&a], top[&b], top[&c]];
        if tt[0] == tt[1] || tt[1] == tt[2] || tt[0] == tt[2] {
            return None;
        }
        triangles.push(tt);
    }
    for (a, b) in rim {
        if top[&a] == top[&b] {
            return None;
        }
        triangles.push([bottom[&a], bottom[&b], top[&b]]);
        triangles.push([bottom[&a], top[&b], top[&a]]);
    }
    let m = Mesh::new(vertices, triangles);
    crate::geometry::check_solid("prism", &m).ok()?;
    Some(m)
}

/// Distance along the unit ray `o + t·dir` to triangle `tri` (Möller–Trumbore),
/// for `t > 0`.
pub fn ray_triangle(o: &Point3<f64>, dir: &Vector3<f64>, tri: &[Point3<f64>; 3]) -> Option<f64> {
    let e1 = tri[1] - tri[0];
    let e2 = tri[2] - tri[0];
    let p = dir.cross(&e2);
    let det = e1.dot(&p);
    if det.abs() < 1e-14 {
        return None;
    }
    let inv = 1.0 / det;
    let s = o - tri[0];
    let u = s.dot(&p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(&e1);
    let v = dir.dot(&q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(&q) * inv;
    (t > 0.0).then_some(t)
}

/// True when `p` is inside the closed solid `mesh` (parity of the crossings
/// of a ray in a direction no face of the project is aligned with).
pub fn contains(mesh: &Mesh, p: &Point3<f64>) -> bool {
    let dir = Vector3::new(0.356_789_1, 0.521_327_7, 0.775_012_3).normalize();
    mesh.triangles_points()
        .filter(|tri| ray_triangle(p, &dir, tri).is_some())
        .count()
        % 2
        == 1
}

/// First hit of a ray on `mesh`: distance and the triangle.
pub fn first_hit(mesh: &Mesh, o: &Point3<f64>, dir: &Vector3<f64>) -> Option<(f64, usize)> {
    let mut best: Option<(f64, usize)> = None;
    for (t, tri) in mesh.triangles_points().enumerate() {
        if let Some(s) = ray_triangle(o, dir, &tri) {
            if best.is_none_or(|(b, _)| s < b) {
                best = Some((s, t));
            }
        }
    }
    best
}

/// Crossings of one column line closer than this and in the same sense
/// are one crossing, mm (triangles sharing the edge the line meets).
const CROSSING_DEDUP_MM: f64 = 1e-9;

/// The z intervals of a closed solid along vertical lines over a grid:
/// for each column (row-major, `nx` per row, centres at
/// `x0 + (i + ½)·cell`, `y0 + (j + ½)·cell`), the sorted `[z_in, z_out]`
/// pairs where the line is inside the solid.
#[derive(Debug, Clone)]
pub struct Columns {
    /// Smallest x of the grid.
    pub x0: f64,
    /// Smallest y of the grid.
    pub y0: f64,
    /// Cell size, mm.
    pub cell: f64,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Intervals per column.
    pub intervals: Vec<Vec<[f64; 2]>>,
}

impl Columns {
    /// Centre of column `k`.
    pub fn center(&self, k: usize) -> (f64, f64) {
        let (i, j) = (k % self.nx, k / self.nx);
        (
            self.x0 + (i as f64 + 0.5) * self.cell,
            self.y0 + (j as f64 + 0.5) * self.cell,
        )
    }

    /// Rasterises `mesh` (closed, outward) onto columns of `cell` mm.
    pub fn of(mesh: &Mesh, cell: f64) -> Columns {
        let b = mesh.aabb().unwrap_or(crate::geometry::Aabb {
            min: Point3::origin(),
            max: Point3::origin(),
        });
        // Small irrational shifts, different along x and y, keep column
        // lines off vertices and edges that sit on round coordinates or
        // on the diagonals of square faces.
        let (x0, y0) = (
            b.min.x - cell + cell * 0.013_579,
            b.min.y - cell + cell * 0.027_183,
        );
        let nx = ((b.max.x - x0) / cell).ceil() as usize + 1;
        let ny = ((b.max.y - y0) / cell).ceil() as usize + 1;
        let mut hits: Vec<Vec<(f64, bool)>> = vec![Vec::new(); nx * ny];
        for t in 0..mesh.triangles.len() {
            let [a, bb, c] = mesh.triangle_points(t);
            let nz = mesh.triangle_normal(t).z;
            let det = (bb.x - a.x) * (c.y - a.y) - (c.x - a.x) * (bb.y - a.y);
            if det.abs() < 1e-14 {
                continue;
            }
            let lo_i = (((a.x.min(bb.x).min(c.x) - x0) / cell - 0.5)
                .floor()
                .max(0.0)) as usize;
            let hi_i = ((((a.x.max(bb.x).max(c.x) - x0) / cell - 0.5).ceil()) as usize).min(nx - 1);
            let lo_j = (((a.y.min(bb.y).min(c.y) - y0) / cell - 0.5)
                .floor()
                .max(0.0)) as usize;
            let hi_j = ((((a.y.max(bb.y).max(c.y) - y0) / cell - 0.5).ceil()) as usize).min(ny - 1);
            for j in lo_j..=hi_j {
                let y = y0 + (j as f64 + 0.5) * cell;
                for i in lo_i..=hi_i {
                    let x = x0 + (i as f64 + 0.5) * cell;
                    let l1 = ((bb.x - x) * (c.y - y) - (c.x - x) * (bb.y - y)) / det;
                    let l2 = ((c.x - x) * (a.y - y) - (a.x - x) * (c.y - y)) / det;
                    let l3 = 1.0 - l1 - l2;
                    if l1 < 0.0 || l2 < 0.0 || l3 < 0.0 {
                        continue;
                    }
                    let z = l1 * a.z + l2 * bb.z + l3 * c.z;
                    // A face pointing down is where an upward line enters.
                    hits[j * nx + i].push((z, nz < 0.0));
                }
            }
        }
        let intervals = hits
            .into_iter()
            .map(|mut h| {
                // Entries before exits at one height (a line grazing a
                // silhouette enters and leaves there), and one crossing
                // where a line meets an edge or vertex that several
                // triangles of one face share (each of them reports it).
                h.sort_by(|p, q| p.0.total_cmp(&q.0).then(q.1.cmp(&p.1)));
                h.dedup_by(|q, p| q.1 == p.1 && (q.0 - p.0).abs() <= CROSSING_DEDUP_MM);
                let mut out = Vec::new();
                let mut depth = 0i32;
                let mut start = 0.0;
                for (z, enter) in h {
                    if enter {
                        if depth == 0 {
                            start = z;
                        }
                        depth += 1;
                    } else if depth > 0 {
                        depth -= 1;
                        if depth == 0 && z > start {
                            out.push([start, z]);
                        }
                    }
                }
                out
            })
            .collect();
        Columns {
            x0,
            y0,
            cell,
            nx,
            ny,
            intervals,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{check_solid, cuboid, cylinder_between, Axis};

    #[test]
    fn sweeping_a_cylinder_down_gives_its_shadow_volume() {
        // A horizontal cylinder swept down to z = -10: its lower half plus
        // the box under it, r·2r·... = the closed form of a half-disc plus a
        // rectangle, times the length.
        let r = 2.0;
        let c = cylinder_between(Axis::Y, Point3::new(0.0, 0.0, 0.0), r, 0.0, 5.0).unwrap();
        let d = Dir {
            axis: 2,
            sign: -1.0,
        };
        let s = sweep(&c, d, -10.0, |_| true).unwrap();
        check_solid("sweep", &s).unwrap();
        let n = crate::geometry::segments_for_radius(r) as f64;
        let polygon = 0.5 * n * r * r * (std::f64::consts::TAU / n).sin();
        // The polygon has a vertex at each side, so the swept profile is the
        // upper half polygon plus the 2r x 10 rectangle.
        let expected = (0.5 * polygon + 2.0 * r * 10.0) * 5.0;
        assert!(
            (s.signed_volume() - expected).abs() < 1e-6,
            "{} vs {expected}",
            s.signed_volume()
        );
    }

    #[test]
    fn columns_over_a_slot_give_two_intervals_and_beside_it_one() {
        // A cube with a through slot across y: lines over the slot pass
        // the floor and the ceiling (two intervals), lines beside it one,
        // wherever they meet the triangulation's shared edges.
        let b = cuboid(Point3::new(0.0, 0.0, 0.0), Point3::new(10.0, 10.0, 10.0)).unwrap();
        let slot = cuboid(Point3::new(3.0, -1.0, 4.0), Point3::new(7.0, 11.0, 6.0)).unwrap();
        let m = crate::geometry::difference(&b, &slot).unwrap();
        let cols = Columns::of(&m, 0.5);
        let mut over = 0;
        for (k, iv) in cols.intervals.iter().enumerate() {
            let (x, y) = cols.center(k);
            let inside = (0.0..10.0).contains(&x) && (0.0..10.0).contains(&y);
            let expected: Vec<[f64; 2]> = if !inside {
                vec![]
            } else if (3.0..7.0).contains(&x) {
                over += 1;
                vec![[0.0, 4.0], [6.0, 10.0]]
            } else {
                vec![[0.0, 10.0]]
            };
            assert_eq!(iv.len(), expected.len(), "column at ({x}, {y}): {iv:?}");
            for (a, e) in iv.iter().zip(&expected) {
                let close = (a[0] - e[0]).abs() < 1e-9 && (a[1] - e[1]).abs() < 1e-9;
                assert!(close, "({x}, {y}): {iv:?}");
            }
        }
        assert!(over > 100, "the grid covers the slot");
    }

    #[test]
    fn a_cap_triangle_is_split_away_keeping_the_solid() {
        // A box with one top face edge split by a midpoint c (a cap: the
        // zero-area triangle a-b-c with c on a-b) becomes a clean solid of
        // the same volume.
        let mut m = cuboid(Point3::new(0.0, 0.0, 0.0), Point3::new(2.0, 3.0, 4.0)).unwrap();
        // Triangle 0 (a, b, x) becomes (a, c, x) and (c, b, x) with c the
        // midpoint of a-b, and the cap (a, b, c) closes the gap: it pairs
        // a->b with the neighbour's b->a and its other edges with the two
        // new triangles.
        let [a, b, x] = m.triangles[0];
        let mid =
            Point3::from((m.vertices[a as usize].coords + m.vertices[b as usize].coords) / 2.0);
        m.vertices.push(mid);
        let c = (m.vertices.len() - 1) as u32;
        m.triangles[0] = [a, c, x];
        m.triangles.push([c, b, x]);
        m.triangles.push([a, b, c]);
        assert!(check_solid("capped", &m).is_err(), "the cap is degenerate");
        let v = m.signed_volume();
        let clean = without_caps(&m);
        check_solid("clean", &clean).unwrap();
        assert!((clean.signed_volume() - v).abs() < 1e-12);
        assert!((v - 24.0).abs() < 1e-12);
    }

    #[test]
    fn point_in_solid_by_ray_parity() {
        let b = cuboid(Point3::new(0.0, 0.0, 0.0), Point3::new(4.0, 4.0, 6.0)).unwrap();
        let hole = cuboid(Point3::new(1.0, -1.0, 2.0), Point3::new(3.0, 5.0, 4.0)).unwrap();
        let m = crate::geometry::difference(&b, &hole).unwrap();
        assert!(contains(&m, &Point3::new(0.5, 2.0, 3.0)));
        assert!(!contains(&m, &Point3::new(2.0, 2.0, 3.0)));
    }
}
