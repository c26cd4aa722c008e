//! Primitive solids: prisms over convex profiles along a principal axis.
//!
//! Principal axes are mapped by cyclic coordinate permutation, never by a
//! rotation matrix, so a face meant to lie on `x = 3` lies exactly there and
//! flush faces stay flush for the boolean kernel.

use super::{GeometryError, Mesh};
use nalgebra::{Point3, Vector3};

/// The largest gap, mm, allowed between a true circle and its facets. 0.02 mm
/// is below the 0.05 mm repeatability of a hobby CNC mill and of cast
/// urethane shrinkage, so the facets are not visible in the made part.
pub const CHORD_TOLERANCE_MM: f64 = 0.02;

/// A principal axis of the part frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    /// Along the body, towards the head.
    X,
    /// To the side.
    Y,
    /// Up.
    Z,
}

impl Axis {
    /// Index 0, 1 or 2.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }

    /// Unit vector.
    pub fn unit(self) -> Vector3<f64> {
        let mut v = Vector3::zeros();
        v[self.index()] = 1.0;
        v
    }

    /// Maps profile coordinates (u, v) and the extrusion coordinate w to the
    /// part frame. The permutation is cyclic, so orientation is preserved.
    fn to_world(self, u: f64, v: f64, w: f64) -> Point3<f64> {
        match self {
            Axis::Z => Point3::new(u, v, w),
            Axis::X => Point3::new(w, u, v),
            Axis::Y => Point3::new(v, w, u),
        }
    }

    /// The (u, v) profile coordinates of a world point for this axis.
    pub fn profile_coords(self, p: &Point3<f64>) -> (f64, f64) {
        match self {
            Axis::Z => (p.x, p.y),
            Axis::X => (p.y, p.z),
            Axis::Y => (p.z, p.x),
        }
    }
}

/// Facet count for a circle of `radius_mm` so the chord gap stays under
/// `CHORD_TOLERANCE_MM`; a multiple of four (so the circle's extreme points
/// along the profile axes are vertices), between 16 and 128.
pub fn segments_for_radius(radius_mm: f64) -> usize {
    let ratio =
        (1.0 - CHORD_TOLERANCE_MM / radius_mm.max(CHORD_TOLERANCE_MM * 2.0)).clamp(-1.0, 1.0);
    let n = (std::f64::consts::PI / ratio.acos()).ceil() as usize;
    (n.div_ceil(4) * 4).clamp(16, 128)
}

fn positive(what: &'static str, value: f64) -> Result<(), GeometryError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(GeometryError::BadDimension { what, value })
    }
}

/// A prism: the convex polygon `profile` (counter-clockwise in (u, v)) swept
/// along `axis` from `w0` to `w1`.
pub fn extrude_convex(
    axis: Axis,
    profile: &[(f64, f64)],
    w0: f64,
    w1: f64,
) -> Result<Mesh, GeometryError> {
    positive("extrusion length", w1 - w0)?;
    let n = profile.len();
    if n < 3 {
        return Err(GeometryError::BadDimension {
            what: "profile vertex count",
            value: n as f64,
        });
    }
    let mut vertices = Vec::with_capacity(2 * n);
    for &w in &[w0, w1] {
        vertices.extend(profile.iter().map(|&(u, v)| axis.to_world(u, v, w)));
    }
    let n32 = n as u32;
    let mut triangles = Vec::with_capacity(4 * n);
    for i in 1..n32 - 1 {
        triangles.push([0, i + 1, i]); // bottom, seen from -w
        triangles.push([n32, n32 + i, n32 + i + 1]); // top, seen from +w
    }
    for i in 0..n32 {
        let j = (i + 1) % n32;
        triangles.push([i, j, n32 + j]);
        triangles.push([i, n32 + j, n32 + i]);
    }
    Ok(Mesh::new(vertices, triangles))
}

/// An axis-aligned box between two corners, mm.
pub fn cuboid(min: Point3<f64>, max: Point3<f64>) -> Result<Mesh, GeometryError> {
    positive("box length along x", max.x - min.x)?;
    positive("box width along y", max.y - min.y)?;
    let profile = [
        (min.x, min.y),
        (max.x, min.y),
        (max.x, max.y),
        (min.x, max.y),
    ];
    extrude_convex(Axis::Z, &profile, min.z, max.z)
}

/// A box whose four edges parallel to `axis` are rounded with
/// `corner_radius_mm` (0 gives sharp edges).
pub fn rounded_box(
    min: Point3<f64>,
    max: Point3<f64>,
    axis: Axis,
    corner_radius_mm: f64,
) -> Result<Mesh, GeometryError> {
    let (u0, v0) = axis.profile_coords(&min);
    let (u1, v1) = axis.profile_coords(&max);
    positive("box profile width", u1 - u0)?;
    positive("box profile height", v1 - v0)?;
    let r = corner_radius_mm.min(0.5 * (u1 - u0)).min(0.5 * (v1 - v0));
    let (w0, w1) = (min[axis.index()], max[axis.index()]);
    if r <= 1e-9 {
        return extrude_convex(axis, &[(u0, v0), (u1, v0), (u1, v1), (u0, v1)], w0, w1);
    }
    let quarter = segments_for_radius(r) / 4;
    let corners = [
        (u1 - r, v0 + r),
        (u1 - r, v1 - r),
        (u0 + r, v1 - r),
        (u0 + r, v0 + r),
    ];
    let mut profile = Vec::with_capacity(4 * (quarter + 1));
    for (k, &(cu, cv)) in corners.iter().enumerate() {
        let start = -std::f64::consts::FRAC_PI_2 + k as f64 * std::f64::consts::FRAC_PI_2;
        for s in 0..=quarter {
            let a = start + std::f64::consts::FRAC_PI_2 * s as f64 / quarter as f64;
            profile.push((cu + r * a.cos(), cv + r * a.sin()));
        }
    }
    profile.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12);
    extrude_convex(axis, &profile, w0, w1)
}

/// A cylinder of `radius_mm` along `axis` through `center` (its coordinate
/// along the axis is ignored), from `w0` to `w1` along the axis.
pub fn cylinder_between(
    axis: Axis,
    center: Point3<f64>,
    radius_mm: f64,
    w0: f64,
    w1: f64,
) -> Result<Mesh, GeometryError> {
    positive("cylinder radius", radius_mm)?;
    let (cu, cv) = axis.profile_coords(&center);
    let n = segments_for_radius(radius_mm);
    let profile: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            (cu + radius_mm * a.cos(), cv + radius_mm * a.sin())
        })
        .collect();
    extrude_convex(axis, &profile, w0, w1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_volume_and_orientation() {
        let b = cuboid(Point3::new(-1.0, -2.0, -3.0), Point3::new(2.0, 3.0, 4.0)).unwrap();
        assert!((b.signed_volume() - 3.0 * 5.0 * 7.0).abs() < 1e-9);
        assert!(crate::geometry::check_solid("box", &b).is_ok());
    }

    #[test]
    fn cylinder_volume_matches_regular_polygon_on_every_axis() {
        for axis in [Axis::X, Axis::Y, Axis::Z] {
            let c = cylinder_between(axis, Point3::new(1.0, 2.0, 3.0), 2.5, -1.0, 3.0).unwrap();
            let n = segments_for_radius(2.5) as f64;
            let polygon_area = 0.5 * n * 2.5f64.powi(2) * (std::f64::consts::TAU / n).sin();
            assert!(
                (c.signed_volume() - polygon_area * 4.0).abs() < 1e-9,
                "{axis:?}"
            );
            assert!(crate::geometry::check_solid("cyl", &c).is_ok());
        }
    }

    #[test]
    fn facets_stay_within_chord_tolerance() {
        for r in [0.8, 1.5, 4.0, 12.0] {
            let n = segments_for_radius(r) as f64;
            let sagitta = r * (1.0 - (std::f64::consts::PI / n).cos());
            assert!(
                sagitta <= CHORD_TOLERANCE_MM + 1e-12 || n == 128.0,
                "r {r}: {sagitta}"
            );
        }
    }

    #[test]
    fn rounded_box_area_is_rectangle_minus_corners() {
        let b = rounded_box(
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(10.0, 6.0, 2.0),
            Axis::Z,
            2.0,
        )
        .unwrap();
        let n = segments_for_radius(2.0) as f64;
        let circle_polygon = 0.5 * n * 4.0 * (std::f64::consts::TAU / n).sin();
        let area = 60.0 - 16.0 + circle_polygon;
        assert!((b.signed_volume() - 2.0 * area).abs() < 1e-9);
    }

    #[test]
    fn bad_sizes_are_errors() {
        assert!(cuboid(Point3::new(0.0, 0.0, 0.0), Point3::new(0.0, 1.0, 1.0)).is_err());
        assert!(cylinder_between(Axis::Z, Point3::origin(), -1.0, 0.0, 1.0).is_err());
        assert!(cylinder_between(Axis::Z, Point3::origin(), f64::NAN, 0.0, 1.0).is_err());
    }
}
