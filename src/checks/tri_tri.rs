//! Triangle-triangle intersection (touching counts), after T. Möller, "A
//! fast triangle-triangle intersection test", J. Graphics Tools 2(2), 1997:
//! reject when one triangle lies strictly on one side of the other's plane,
//! else compare the two triangles' intervals on the line where the planes
//! meet; coplanar triangles are tested in 2-D.
//!
//! The range-of-motion sweep uses it on the leaf pairs of two parry BVHs:
//! about twenty times faster than parry's GJK on each pair, which matters
//! for a pin in its bore, where hundreds of sliver facets lie 0.15 mm apart.

use nalgebra::{Point3, Vector3};

/// Distance to a plane, mm, below which a vertex counts as on it.
const ON_PLANE_MM: f64 = 1e-10;

type Tri = [Point3<f64>; 3];

/// Signed distances of `t`'s corners to the plane of `p` (unit normal), or
/// `None` when `p` is degenerate.
fn distances(p: &Tri, t: &Tri) -> Option<(Vector3<f64>, [f64; 3])> {
    let n = (p[1] - p[0]).cross(&(p[2] - p[0]));
    let len = n.norm();
    if len < 1e-300 {
        return None;
    }
    let n = n / len;
    let d = t.map(|v| {
        let s = n.dot(&(v - p[0]));
        if s.abs() < ON_PLANE_MM {
            0.0
        } else {
            s
        }
    });
    Some((n, d))
}

fn one_side(d: &[f64; 3]) -> bool {
    (d[0] > 0.0 && d[1] > 0.0 && d[2] > 0.0) || (d[0] < 0.0 && d[1] < 0.0 && d[2] < 0.0)
}

/// The interval a triangle covers on the planes' common line, from its
/// corners' projections `p` on the line and distances `d` to the other
/// plane; `None` when the triangle lies in the other plane.
fn interval(p: [f64; 3], d: [f64; 3]) -> Option<(f64, f64)> {
    // The corner alone on its side of the plane (Möller's case analysis).
    let k = if d[0] * d[1] > 0.0 {
        2
    } else if d[0] * d[2] > 0.0 {
        1
    } else if d[1] * d[2] > 0.0 || d[0] != 0.0 {
        0
    } else if d[1] != 0.0 {
        1
    } else if d[2] != 0.0 {
        2
    } else {
        return None;
    };
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    let a = p[k] + (p[i] - p[k]) * d[k] / (d[k] - d[i]);
    let b = p[k] + (p[j] - p[k]) * d[k] / (d[k] - d[j]);
    Some((a.min(b), a.max(b)))
}

/// True when the triangles intersect or touch.
pub(crate) fn triangles_intersect(v: &Tri, u: &Tri) -> bool {
    let Some((nu, dv)) = distances(u, v) else {
        return false;
    };
    if one_side(&dv) {
        return false;
    }
    let Some((nv, du)) = distances(v, u) else {
        return false;
    };
    if one_side(&du) {
        return false;
    }
    let line = nv.cross(&nu);
    let axis = line.iamax();
    if line[axis].abs() < 1e-12 {
        return coplanar(&nv, v, u);
    }
    let pv = v.map(|q| q[axis]);
    let pu = u.map(|q| q[axis]);
    match (interval(pv, dv), interval(pu, du)) {
        (Some(a), Some(b)) => a.1 >= b.0 && b.1 >= a.0,
        _ => coplanar(&nv, v, u),
    }
}

fn cross2(o: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
}

fn segments_meet(p: (f64, f64), q: (f64, f64), r: (f64, f64), s: (f64, f64)) -> bool {
    let (d1, d2) = (cross2(r, s, p), cross2(r, s, q));
    let (d3, d4) = (cross2(p, q, r), cross2(p, q, s));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |a: (f64, f64), b: (f64, f64), c: (f64, f64), d: f64| {
        d == 0.0
            && c.0 >= a.0.min(b.0)
            && c.0 <= a.0.max(b.0)
            && c.1 >= a.1.min(b.1)
            && c.1 <= a.1.max(b.1)
    };
    on(r, s, p, d1) || on(r, s, q, d2) || on(p, q, r, d3) || on(p, q, s, d4)
}

fn inside2(t: &[(f64, f64); 3], p: (f64, f64)) -> bool {
    let s = [
        cross2(t[0], t[1], p),
        cross2(t[1], t[2], p),
        cross2(t[2], t[0], p),
    ];
    (s[0] >= 0.0 && s[1] >= 0.0 && s[2] >= 0.0) || (s[0] <= 0.0 && s[1] <= 0.0 && s[2] <= 0.0)
}

/// Two triangles in one plane (normal `n`): projected on the coordinate
/// plane the normal is most along.
fn coplanar(n: &Vector3<f64>, v: &Tri, u: &Tri) -> bool {
    let drop = n.iamax();
    let (a, b) = match drop {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    let pv = v.map(|q| (q[a], q[b]));
    let pu = u.map(|q| (q[a], q[b]));
    for i in 0..3 {
        for j in 0..3 {
            if segments_meet(pv[i], pv[(i + 1) % 3], pu[j], pu[(j + 1) % 3]) {
                return true;
            }
        }
    }
    inside2(&pu, pv[0]) || inside2(&pv, pu[0])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64, z: f64) -> Point3<f64> {
        Point3::new(x, y, z)
    }

    #[test]
    fn crossing_touching_apart_and_coplanar() {
        let t = [p(0.0, 0.0, 0.0), p(2.0, 0.0, 0.0), p(0.0, 2.0, 0.0)];
        // Pierces t.
        assert!(triangles_intersect(
            &t,
            &[p(0.5, 0.5, -1.0), p(0.5, 0.5, 1.0), p(3.0, 3.0, 0.5)]
        ));
        // Above t.
        assert!(!triangles_intersect(
            &t,
            &[p(0.5, 0.5, 0.1), p(0.5, 0.6, 1.0), p(3.0, 3.0, 0.5)]
        ));
        // Crosses t's plane outside t.
        assert!(!triangles_intersect(
            &t,
            &[p(3.0, 3.0, -1.0), p(3.0, 3.0, 1.0), p(4.0, 3.0, 0.0)]
        ));
        // Touches t's edge with a vertex.
        assert!(triangles_intersect(
            &t,
            &[p(1.0, 0.0, 0.0), p(1.0, -1.0, 1.0), p(1.0, -1.0, -1.0)]
        ));
        // Coplanar overlapping and coplanar apart.
        assert!(triangles_intersect(
            &t,
            &[p(0.5, 0.5, 0.0), p(3.0, 0.5, 0.0), p(0.5, 3.0, 0.0)]
        ));
        assert!(!triangles_intersect(
            &t,
            &[p(3.0, 3.0, 0.0), p(4.0, 3.0, 0.0), p(3.0, 4.0, 0.0)]
        ));
    }
}
