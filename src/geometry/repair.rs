//! Repairs of what a boolean can leave behind that a solid must not have.

use super::Mesh;
use std::collections::HashMap;

/// Area below which a triangle is a cap, mm² (as [`super::check_solid`]
/// counts a triangle degenerate).
const CAP_AREA_MM2: f64 = 1e-12;

/// `mesh` with its caps flipped away: a cap is a triangle whose three
/// vertices lie on one line, the apex between the ends of the long edge (a
/// boolean's split vertex on a face's edge, off the plane by 1e-16). The
/// long edge is flipped with the triangle across it, which splits that
/// triangle at the apex: the surface and its volume are unchanged, both
/// new triangles have area, and the mesh stays closed and consistently
/// oriented. A cap whose flip would duplicate an edge, or a needle (two
/// coincident vertices), is left as it is.
pub fn without_caps(mesh: &Mesh) -> Mesh {
    let mut tris = mesh.triangles.clone();
    let area = |t: &[u32; 3], tris_v: &[nalgebra::Point3<f64>]| {
        let [a, b, c] = t.map(|i| tris_v[i as usize]);
        0.5 * (b - a).cross(&(c - a)).norm()
    };
    let caps: Vec<usize> = (0..tris.len())
        .filter(|&k| area(&tris[k], &mesh.vertices) < CAP_AREA_MM2)
        .collect();
    if caps.is_empty() {
        return mesh.clone();
    }
    // Directed edge -> triangle.
    let mut edge: HashMap<(u32, u32), usize> = HashMap::new();
    for (k, t) in tris.iter().enumerate() {
        for e in 0..3 {
            edge.insert((t[e], t[(e + 1) % 3]), k);
        }
    }
    for k in caps {
        let t = tris[k];
        if area(&t, &mesh.vertices) >= CAP_AREA_MM2 {
            continue;
        }
        // The long edge p -> q (in t's order) and the apex r.
        let len = |i: u32, j: u32| (mesh.vertices[i as usize] - mesh.vertices[j as usize]).norm();
        let e = (0..3)
            .max_by(|&a, &b| len(t[a], t[(a + 1) % 3]).total_cmp(&len(t[b], t[(b + 1) % 3])))
            .unwrap_or(0);
        let (p, q, r) = (t[e], t[(e + 1) % 3], t[(e + 2) % 3]);
        let shortest = (0..3)
            .map(|a| len(t[a], t[(a + 1) % 3]))
            .fold(f64::INFINITY, f64::min);
        let Some(&u) = edge.get(&(q, p)) else {
            continue;
        };
        let tu = tris[u];
        let Some(s) = tu.iter().copied().find(|&v| v != p && v != q) else {
            continue;
        };
        if shortest <= 0.0 || u == k || edge.contains_key(&(r, s)) || edge.contains_key(&(s, r)) {
            continue;
        }
        // The quad p, s, q, r split on r-s instead of p-q.
        let (a, b) = ([p, s, r], [s, q, r]);
        for old in [t, tu] {
            for e in 0..3 {
                edge.remove(&(old[e], old[(e + 1) % 3]));
            }
        }
        tris[k] = a;
        tris[u] = b;
        for (idx, new) in [(k, a), (u, b)] {
            for e in 0..3 {
                edge.insert((new[e], new[(e + 1) % 3]), idx);
            }
        }
    }
    Mesh::new(mesh.vertices.clone(), tris)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{check_solid, cuboid};
    use nalgebra::Point3;

    #[test]
    fn a_cap_on_a_box_edge_is_flipped_away_and_the_box_stays_closed() {
        // A unit box whose top triangle on the edge i-j (y = 0, z = 1) is
        // split at m, the edge's midpoint, and the cap (i, j, m) closes the
        // seam against the front face, as a boolean leaves a split vertex.
        let b = cuboid(Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 1.0, 1.0)).unwrap();
        let mut v = b.vertices.clone();
        let at = |p: [f64; 3]| {
            v.iter()
                .position(|q| (q - Point3::from(p)).norm() < 1e-12)
                .unwrap() as u32
        };
        let (a, c) = (at([0.0, 0.0, 1.0]), at([1.0, 0.0, 1.0]));
        let m = v.len() as u32;
        v.push(Point3::new(0.5, 0.0, 1.0));
        let mut tris = Vec::new();
        let mut cap = None;
        for t in &b.triangles {
            let on_top = t.iter().all(|&q| v[q as usize].z == 1.0);
            let e = (0..3).find(|&e| {
                let (i, j) = (t[e], t[(e + 1) % 3]);
                (i, j) == (a, c) || (i, j) == (c, a)
            });
            match (on_top, e) {
                (true, Some(e)) => {
                    let (i, j, k) = (t[e], t[(e + 1) % 3], t[(e + 2) % 3]);
                    tris.push([i, m, k]);
                    tris.push([m, j, k]);
                    cap = Some([i, j, m]);
                }
                _ => tris.push(*t),
            }
        }
        tris.push(cap.expect("the box has a top triangle on that edge"));
        let capped = Mesh::new(v, tris);
        let before = check_solid("capped", &capped);
        assert!(before.is_err(), "a cap is degenerate: {before:?}");
        let fixed = without_caps(&capped);
        check_solid("fixed", &fixed).unwrap();
        assert_eq!(fixed.triangles.len(), capped.triangles.len());
        assert!((fixed.signed_volume() - 1.0).abs() < 1e-12);
        // A mesh with no cap comes back as it was.
        assert_eq!(without_caps(&b), b);
    }
}
