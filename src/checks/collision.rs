//! Collision bodies and the counted parry3d queries the range-of-motion and
//! interference checks share.

use super::CheckError;
use crate::geometry::Mesh;
use nalgebra::{Isometry3, Point2, Point3, Unit, Vector3};
use parry3d_f64::query::{self, PointQuery};
use parry3d_f64::shape::{Capsule, SharedShape, Triangle};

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

/// A quantity of each point that a pair's relative motion keeps, so two
/// triangles whose ranges of it lie apart can never touch at any pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Invariant {
    /// The bodies turn relative to each other about this axis through the
    /// origin: each point keeps its coordinate along the axis and its
    /// distance from it.
    AxisTurn(Unit<Vector3<f64>>),
    /// The bodies turn relative to each other about the origin (about any
    /// axes through it): each point keeps its distance from the origin.
    OriginTurn,
}

/// Gap below which two triangles' invariant ranges count as overlapping,
/// mm. The ranges bound the distance between the triangles from below
/// (|p − q| ≥ |f(p) − f(q)| for a coordinate along an axis, a distance from
/// the axis or from the origin: each is 1-Lipschitz), so a pair whose gap
/// is larger cannot touch. 1 µm is nine orders of magnitude above the
/// rounding of the ranges and of GJK's own tolerance, and six below any
/// clearance in the module, so no pair parry could find touching is
/// dropped.
const INVARIANT_GAP_MM: f64 = 1e-3;

/// Per triangle of `mesh`, the ranges of the invariant's quantities
/// over the whole triangle (not only its corners), for a turn about an axis
/// (or a point) through `centre`: `[lo, hi]` of the coordinate along the
/// axis (unused for [`Invariant::OriginTurn`]) and of the distance from the
/// axis (or the centre).
fn invariant_ranges(mesh: &Mesh, inv: Invariant, centre: &Point3<f64>) -> Vec<[[f64; 2]; 2]> {
    mesh.triangles_points()
        .map(|t| t.map(|p| Point3::from(p - centre)))
        .map(|[a, b, c]| match inv {
            Invariant::AxisTurn(u) => {
                let along = [a, b, c].map(|p| p.coords.dot(&u));
                // The triangle seen along the axis: a 2-D triangle whose
                // distance from the origin bounds the distance from the axis
                // (largest at a corner, the distance being convex).
                let (e1, e2) = orthonormal_pair(&u);
                let flat = [a, b, c].map(|p| Point2::new(p.coords.dot(&e1), p.coords.dot(&e2)));
                let radius = flat.map(|p| p.coords.norm());
                [
                    [min3(along), max3(along)],
                    [distance_to_origin_2d(&flat), max3(radius)],
                ]
            }
            Invariant::OriginTurn => {
                let near = Triangle::new(a, b, c).distance_to_local_point(&Point3::origin(), true);
                let far = [a, b, c].map(|p| p.coords.norm());
                [[0.0, 0.0], [near, max3(far)]]
            }
        })
        .collect()
}

fn min3(v: [f64; 3]) -> f64 {
    v[0].min(v[1]).min(v[2])
}

fn max3(v: [f64; 3]) -> f64 {
    v[0].max(v[1]).max(v[2])
}

/// Two unit vectors completing `u` to an orthonormal frame.
fn orthonormal_pair(u: &Unit<Vector3<f64>>) -> (Vector3<f64>, Vector3<f64>) {
    let helper = if u.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = u.cross(&helper).normalize();
    (e1, u.cross(&e1))
}

/// Distance from the origin to a 2-D triangle (0 when it contains the
/// origin; a degenerate triangle is its edges).
fn distance_to_origin_2d(t: &[Point2<f64>; 3]) -> f64 {
    let cross = |p: &Point2<f64>, q: &Point2<f64>| p.x * q.y - p.y * q.x;
    let side = [0, 1, 2].map(|k| cross(&t[k], &t[(k + 1) % 3]));
    let inside = side.iter().all(|&s| s >= 0.0) || side.iter().all(|&s| s <= 0.0);
    let area = cross(&(t[1] - t[0]).into(), &(t[2] - t[0]).into());
    if inside && area != 0.0 {
        return 0.0;
    }
    (0..3)
        .map(|k| {
            let (p, q) = (t[k].coords, t[(k + 1) % 3].coords);
            let d = q - p;
            let len2 = d.norm_squared();
            let s = if len2 > 0.0 {
                (-p.dot(&d) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (p + d * s).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

/// A box holding every place a triangle takes while it turns about the
/// coordinate axis `axis` (0, 1, 2 for x, y, z) through the origin by any
/// angle up to `max_rad` either way, mm: the triangle's range along the
/// axis, and across it the box of the annular sector its projection sweeps
/// (its distance range from the axis, its polar angle range widened by the
/// turn; the whole disc when the projection holds the axis or the turn
/// wraps).
fn swept_box(tri: &[Point3<f64>; 3], axis: usize, max_rad: f64) -> [[f64; 2]; 3] {
    use std::f64::consts::{PI, TAU};
    // Across the axis: coordinates (c1, c2) in a right-handed order.
    let (c1, c2) = ((axis + 1) % 3, (axis + 2) % 3);
    let flat = tri.map(|p| Point2::new(p[c1], p[c2]));
    let r_hi = max3(flat.map(|p| p.coords.norm()));
    let r_lo = distance_to_origin_2d(&flat);
    let mut out = [[0.0; 2]; 3];
    let along = tri.map(|p| p[axis]);
    out[axis] = [min3(along), max3(along)];
    let disc = [[-r_hi, r_hi], [-r_hi, r_hi]];
    let across = if r_lo <= 0.0 {
        disc
    } else {
        // The projection misses the origin, so it subtends less than half
        // a turn: its corners' angles taken relative to the first corner's
        // lie in (-π, π) and their extremes bound it.
        let a0 = flat[0].y.atan2(flat[0].x);
        let rel = flat.map(|p| {
            let mut d = p.y.atan2(p.x) - a0;
            if d > PI {
                d -= TAU;
            } else if d < -PI {
                d += TAU;
            }
            d
        });
        let (lo, hi) = (a0 + min3(rel) - max_rad, a0 + max3(rel) + max_rad);
        if hi - lo >= TAU {
            disc
        } else {
            // Range of cos and sin over [lo, hi]: the ends and every
            // multiple of π/2 inside.
            let (mut cos, mut sin) = (
                [lo.cos().min(hi.cos()), lo.cos().max(hi.cos())],
                [lo.sin().min(hi.sin()), lo.sin().max(hi.sin())],
            );
            let mut k = (lo / (0.5 * PI)).ceil();
            while k * 0.5 * PI <= hi {
                match (k as i64).rem_euclid(4) {
                    0 => cos[1] = 1.0,
                    1 => sin[1] = 1.0,
                    2 => cos[0] = -1.0,
                    _ => sin[0] = -1.0,
                }
                k += 1.0;
            }
            // x = r cos a over r in [r_lo, r_hi]: largest at r_hi where the
            // cosine is positive, at r_lo where negative (and likewise the
            // least).
            let span = |c: [f64; 2]| {
                let at = |v: f64, big: bool| {
                    if (v >= 0.0) == big {
                        r_hi * v
                    } else {
                        r_lo * v
                    }
                };
                [at(c[0], false), at(c[1], true)]
            };
            [span(cos), span(sin)]
        }
    };
    out[c1] = across[0];
    out[c2] = across[1];
    out
}

/// The parts of two meshes that can touch while `a` turns about the
/// coordinate axis `axis_a` and `b` about `axis_b`, both through the
/// origin, each by at most `max_rad` either way: each cut down to the
/// triangles whose [`swept_box`] comes within [`INVARIANT_GAP_MM`] of the
/// swept box of some triangle of the other that is also within reach under
/// `inv` (the relative motion's invariant). A pair with a dropped triangle
/// is apart at every pose in range. `None` when no triangle is left.
pub(crate) fn touching_parts_in_range(
    a: &Mesh,
    b: &Mesh,
    inv: Invariant,
    (axis_a, axis_b): (usize, usize),
    max_rad: f64,
) -> Result<Option<TouchingParts>, CheckError> {
    let o = Point3::origin();
    let (ra, rb) = (invariant_ranges(a, inv, &o), invariant_ranges(b, inv, &o));
    let sa: Vec<_> = a
        .triangles_points()
        .map(|t| swept_box(&t, axis_a, max_rad))
        .collect();
    let sb: Vec<_> = b
        .triangles_points()
        .map(|t| swept_box(&t, axis_b, max_rad))
        .collect();
    let g = INVARIANT_GAP_MM;
    let apart = |p: &[f64; 2], q: &[f64; 2]| p[0] > q[1] + g || q[0] > p[1] + g;
    let mut keep_a = vec![false; ra.len()];
    let mut keep_b = vec![false; rb.len()];
    for i in 0..ra.len() {
        for j in 0..rb.len() {
            if (0..3).any(|k| apart(&sa[i][k], &sb[j][k])) {
                continue;
            }
            if apart(&ra[i][0], &rb[j][0]) || apart(&ra[i][1], &rb[j][1]) {
                continue;
            }
            keep_a[i] = true;
            keep_b[j] = true;
        }
    }
    match (cut_mesh(a, &keep_a)?, cut_mesh(b, &keep_b)?) {
        (Some(sa), Some(sb)) => Ok(Some((sa, sb))),
        _ => Ok(None),
    }
}

/// A collision shape of the triangles of `m` that `keep` marks (`None`
/// when none is).
fn cut_mesh(m: &Mesh, keep: &[bool]) -> Result<Option<SharedShape>, CheckError> {
    let triangles: Vec<[u32; 3]> = m
        .triangles
        .iter()
        .zip(keep)
        .filter(|(_, k)| **k)
        .map(|(t, _)| *t)
        .collect();
    if triangles.is_empty() {
        return Ok(None);
    }
    trimesh_shape("near part", &Mesh::new(m.vertices.clone(), triangles)).map(Some)
}

/// The cut-down shapes of two bodies, in the order given.
pub(crate) type TouchingParts = (SharedShape, SharedShape);

/// The parts of two meshes that can touch under a relative motion that
/// keeps `inv`: each mesh cut down to the triangles whose invariant ranges
/// come within [`INVARIANT_GAP_MM`] of some triangle of the other. A
/// triangle-mesh intersection test is a test of every triangle pair (parry
/// tests surfaces, not volumes), so the cut meshes intersect exactly when
/// the whole ones do, at every pose the motion reaches. `None` when no
/// triangle is left: the bodies never touch.
pub(crate) fn touching_parts(
    a: &Mesh,
    b: &Mesh,
    inv: Invariant,
) -> Result<Option<TouchingParts>, CheckError> {
    parts_within(a, b, inv, &Point3::origin(), INVARIANT_GAP_MM)
}

/// The parts of two meshes that can come within `reach_mm` of each other
/// under a relative turn about an axis (or a point) through `centre` that
/// keeps `inv`: each mesh cut down to the triangles whose invariant ranges
/// come within `reach_mm` of some triangle of the other. Every pair with a
/// dropped triangle stays farther apart than `reach_mm` at every angle.
/// `None` when no triangle is left.
pub(crate) fn parts_within(
    a: &Mesh,
    b: &Mesh,
    inv: Invariant,
    centre: &Point3<f64>,
    reach_mm: f64,
) -> Result<Option<TouchingParts>, CheckError> {
    let (ra, rb) = (
        invariant_ranges(a, inv, centre),
        invariant_ranges(b, inv, centre),
    );
    let apart = |p: &[f64; 2], q: &[f64; 2]| p[0] > q[1] + reach_mm || q[0] > p[1] + reach_mm;
    let near = |x: &[[f64; 2]; 2], y: &[[f64; 2]; 2]| !apart(&x[0], &y[0]) && !apart(&x[1], &y[1]);
    let mut keep_a = vec![false; ra.len()];
    let mut keep_b = vec![false; rb.len()];
    for (i, x) in ra.iter().enumerate() {
        for (j, y) in rb.iter().enumerate() {
            if near(x, y) {
                keep_a[i] = true;
                keep_b[j] = true;
            }
        }
    }
    match (cut_mesh(a, &keep_a)?, cut_mesh(b, &keep_b)?) {
        (Some(sa), Some(sb)) => Ok(Some((sa, sb))),
        _ => Ok(None),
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

    /// [`Self::intersects`] of `a` and `b` with the shapes `sa` and `sb`
    /// in place of theirs (their [`touching_parts`]).
    pub fn intersects_parts(
        &mut self,
        a: &Body,
        sa: &SharedShape,
        b: &Body,
        sb: &SharedShape,
    ) -> Result<bool, CheckError> {
        self.0 += 1;
        query::intersection_test(&a.iso, sa.as_ref(), &b.iso, sb.as_ref()).map_err(|_| {
            CheckError::UnsupportedQuery {
                a: a.name.clone(),
                b: b.name.clone(),
            }
        })
    }

    /// Counts a query answered without parry: the pair's
    /// [`touching_parts`] are empty, so it is free at every pose.
    pub fn proven_apart(&mut self) -> bool {
        self.0 += 1;
        false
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

    /// A small deterministic generator (the tests need no seed file).
    fn lcg(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn invariant_ranges_hold_every_point_of_each_triangle_and_are_tight() {
        // Triangles of all sizes and places, some crossing an axis or
        // containing the origin's projection; points over each triangle
        // must fall inside its ranges, and the ranges' ends must be met
        // to within the sampling's reach.
        let mut s = 7u64;
        let mut vertices = Vec::new();
        let mut triangles = Vec::new();
        for t in 0..300u32 {
            let scale = if t % 3 == 0 { 2.0 } else { 40.0 };
            for _ in 0..3 {
                vertices.push(Point3::new(
                    scale * (lcg(&mut s) - 0.5),
                    scale * (lcg(&mut s) - 0.5),
                    scale * (lcg(&mut s) - 0.5),
                ));
            }
            triangles.push([3 * t, 3 * t + 1, 3 * t + 2]);
        }
        let mesh = Mesh::new(vertices, triangles);
        let axis = Unit::new_normalize(Vector3::new(0.3, -1.0, 0.2));
        for inv in [
            Invariant::AxisTurn(Vector3::y_axis()),
            Invariant::AxisTurn(axis),
            Invariant::OriginTurn,
        ] {
            let ranges = invariant_ranges(&mesh, inv, &Point3::origin());
            for (t, r) in ranges.iter().enumerate() {
                let [a, b, c] = mesh.triangle_points(t);
                let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
                let n = 60;
                for i in 0..=n {
                    for j in 0..=n - i {
                        let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
                        let p = a + (b - a) * u + (c - a) * v;
                        let q = match inv {
                            Invariant::AxisTurn(u) => {
                                let along = p.coords.dot(&u);
                                [along, (p.coords - u.into_inner() * along).norm()]
                            }
                            Invariant::OriginTurn => [0.0, p.coords.norm()],
                        };
                        for k in 0..2 {
                            assert!(
                                q[k] >= r[k][0] - 1e-9 && q[k] <= r[k][1] + 1e-9,
                                "{inv:?} triangle {t}: {q:?} outside {r:?}"
                            );
                            lo[k] = lo[k].min(q[k]);
                            hi[k] = hi[k].max(q[k]);
                        }
                    }
                }
                // The grid's spacing is a sixtieth of the longest edge.
                let reach = [a, b, c]
                    .iter()
                    .zip([b, c, a])
                    .map(|(p, q)| (q - p).norm())
                    .fold(0.0, f64::max)
                    / n as f64;
                for k in 0..2 {
                    assert!(lo[k] - r[k][0] <= reach, "{inv:?} {t}: low {lo:?} {r:?}");
                    assert!(r[k][1] - hi[k] <= 1e-9, "{inv:?} {t}: high {hi:?} {r:?}");
                }
            }
        }
    }

    #[test]
    fn swept_boxes_hold_every_turned_point() {
        // Triangles turned about each axis by angles over the range (ends
        // included): every point of every turned copy lies in the box.
        let mut s = 11u64;
        for axis in 0..3 {
            for t in 0..200 {
                let scale = if t % 4 == 0 { 3.0 } else { 60.0 };
                let tri = [0; 3].map(|_| {
                    Point3::new(
                        scale * (lcg(&mut s) - 0.5),
                        scale * (lcg(&mut s) - 0.5),
                        scale * (lcg(&mut s) - 0.5),
                    )
                });
                let max_rad = [0.3, 1.2, 1.6, 3.5][t % 4];
                let b = swept_box(&tri, axis, max_rad);
                let mut u = Vector3::zeros();
                u[axis] = 1.0;
                for k in 0..=40 {
                    let angle = -max_rad + 2.0 * max_rad * k as f64 / 40.0;
                    let rot = nalgebra::Rotation3::from_axis_angle(&Unit::new_normalize(u), angle);
                    for i in 0..=10 {
                        for j in 0..=10 - i {
                            let (w1, w2) = (i as f64 / 10.0, j as f64 / 10.0);
                            let p = tri[0] + (tri[1] - tri[0]) * w1 + (tri[2] - tri[0]) * w2;
                            let q = rot * p;
                            for c in 0..3 {
                                assert!(
                                    q[c] >= b[c][0] - 1e-9 && q[c] <= b[c][1] + 1e-9,
                                    "axis {axis} triangle {t} angle {angle}: {q:?} outside {b:?}"
                                );
                            }
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn a_pin_in_its_bore_is_apart_and_a_lug_beside_a_block_is_kept() {
        use crate::geometry::{cuboid, cylinder_between, difference, Axis};
        // A pin along y in a bore 0.2 mm larger, the bored block turning
        // about y: the surfaces never meet at any angle.
        let pin = cylinder_between(Axis::Y, Point3::origin(), 1.5, -5.0, 5.0).unwrap();
        let block = cuboid(Point3::new(-6.0, -3.0, -6.0), Point3::new(6.0, 3.0, 6.0)).unwrap();
        let bore = cylinder_between(Axis::Y, Point3::origin(), 1.7, -4.0, 4.0).unwrap();
        let bored = difference(&block, &bore).unwrap();
        let turn = Invariant::AxisTurn(Vector3::y_axis());
        assert!(touching_parts(&bored, &pin, turn).unwrap().is_none());
        // The same turn about z swings the pin through the block's faces.
        let swing = Invariant::AxisTurn(Vector3::z_axis());
        assert!(touching_parts(&bored, &pin, swing).unwrap().is_some());
        // A block beside the bored one turning about the origin reaches it.
        let side = cuboid(Point3::new(-2.0, 3.1, -2.0), Point3::new(2.0, 5.0, 2.0)).unwrap();
        let (a, b) = touching_parts(&bored, &side, Invariant::OriginTurn)
            .unwrap()
            .expect("within reach");
        assert!(a.as_trimesh().unwrap().indices().len() <= bored.triangles.len());
        assert!(!b.as_trimesh().unwrap().indices().is_empty());
    }
}
