//! Frontal cross-section: the area of the module's silhouette seen along
//! the body axis (projected on the y-z plane), and the gait envelope.
//!
//! The silhouette of a closed solid is covered by the projections of its
//! triangles facing the viewer (every line through the solid leaves it
//! through a front face), so the area is that of the union of the
//! front-facing triangles' projections. It is computed exactly by slabs:
//! between consecutive vertex y values each projected triangle covers a z
//! interval whose ends move linearly, so the length of the union of the
//! intervals is linear in y (piecewise, where edges cross) and its midpoint
//! value times the slab width is the slab's area. Slabs are split to at
//! most `MAX_SLAB_MM` so crossings inside a slab cost at most a sliver.

use super::{Bound, CheckError, CheckOptions, CheckResult};
use crate::geometry::{cylinder_between, Axis, GeometryError, Mesh};
use crate::parts::ModuleParts;
use serde::Serialize;

/// Widest slab, mm, before it is split.
const MAX_SLAB_MM: f64 = 0.25;
/// A silhouette's area and extent on the y-z plane.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Silhouette {
    /// True area of the silhouette, mm².
    pub area_mm2: f64,
    /// Area of its bounding box, mm².
    pub bounding_box_mm2: f64,
    /// Width along y, mm.
    pub width_mm: f64,
    /// Height along z, mm.
    pub height_mm: f64,
}

/// Area of the union of the projections of `meshes` on the y-z plane (the
/// silhouette seen along x), with its bounding box. Meshes must be closed
/// and outward-oriented.
pub fn silhouette_yz(meshes: &[&Mesh]) -> Silhouette {
    // Front-facing triangles (normal towards +x), projected to (y, z).
    let mut tris: Vec<[(f64, f64); 3]> = Vec::new();
    for m in meshes {
        for t in 0..m.triangles.len() {
            if m.triangle_normal(t).x > 1e-12 {
                let p = m.triangle_points(t);
                tris.push(p.map(|q| (q.y, q.z)));
            }
        }
    }
    if tris.is_empty() {
        return Silhouette {
            area_mm2: 0.0,
            bounding_box_mm2: 0.0,
            width_mm: 0.0,
            height_mm: 0.0,
        };
    }
    let (mut y0, mut y1, mut z0, mut z1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    let mut events: Vec<f64> = Vec::with_capacity(tris.len() * 3);
    for t in &tris {
        for &(y, z) in t {
            events.push(y);
            y0 = y0.min(y);
            y1 = y1.max(y);
            z0 = z0.min(z);
            z1 = z1.max(z);
        }
    }
    events.sort_by(f64::total_cmp);
    events.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    // Triangles in order of their smallest y, swept with an active list.
    let ymin = |t: &[(f64, f64); 3]| t.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let ymax = |t: &[(f64, f64); 3]| t.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    tris.sort_by(|a, b| ymin(a).total_cmp(&ymin(b)));
    let mut next = 0;
    let mut active: Vec<usize> = Vec::new();
    let mut intervals: Vec<(f64, f64)> = Vec::new();
    let mut area = 0.0;
    for w in events.windows(2) {
        let (a, b) = (w[0], w[1]);
        let pieces = ((b - a) / MAX_SLAB_MM).ceil().max(1.0) as usize;
        let width = (b - a) / pieces as f64;
        for k in 0..pieces {
            let y = a + (k as f64 + 0.5) * width;
            while next < tris.len() && ymin(&tris[next]) <= y {
                active.push(next);
                next += 1;
            }
            active.retain(|&t| ymax(&tris[t]) >= y);
            intervals.clear();
            for &t in &active {
                if let Some(iv) = cut_at(&tris[t], y) {
                    intervals.push(iv);
                }
            }
            area += union_length(&mut intervals) * width;
        }
    }
    let (width_mm, height_mm) = (y1 - y0, z1 - z0);
    Silhouette {
        area_mm2: area,
        bounding_box_mm2: width_mm * height_mm,
        width_mm,
        height_mm,
    }
}

/// The z interval where the line at `y` crosses a projected triangle.
fn cut_at(t: &[(f64, f64); 3], y: f64) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..3 {
        let (p, q) = (t[i], t[(i + 1) % 3]);
        let (ya, yb) = (p.0.min(q.0), p.0.max(q.0));
        if y < ya || y > yb || yb - ya < 1e-15 {
            continue;
        }
        let z = p.1 + (q.1 - p.1) * (y - p.0) / (q.0 - p.0);
        lo = lo.min(z);
        hi = hi.max(z);
    }
    (hi > lo).then_some((lo, hi))
}

/// Total length of the union of intervals (sorts them in place).
fn union_length(iv: &mut [(f64, f64)]) -> f64 {
    iv.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut total = 0.0;
    let mut cur: Option<(f64, f64)> = None;
    for &(a, b) in iv.iter() {
        match cur {
            Some((ca, cb)) if a <= cb => cur = Some((ca, cb.max(b))),
            Some((ca, cb)) => {
                total += cb - ca;
                cur = Some((a, b));
            }
            None => cur = Some((a, b)),
        }
    }
    if let Some((a, b)) = cur {
        total += b - a;
    }
    total
}

/// A closed prism of radius `r` between two points (for projection).
/// The protrusions outside the casings: component envelopes (switch lever,
/// servo shafts), push-rods between the ball links at neutral, and the ball
/// links (a ball seen along x projects as a disc, so a cylinder along x of
/// the ball radius stands for it exactly in this view), and the servo horns.
fn protrusions(parts: &ModuleParts) -> Result<Vec<Mesh>, GeometryError> {
    let mut out: Vec<Mesh> = parts
        .components
        .iter()
        .map(|c| c.envelope.clone())
        .collect();
    out.extend(parts.horns.iter().map(|h| h.mesh.clone()));
    for rod in &parts.rods {
        let (h, l) = (rod.horn_point_mm(), rod.lever_point_mm);
        out.push(rod.solid()?);
        for p in [h, l] {
            let r = rod.ball_radius_mm;
            out.push(cylinder_between(Axis::X, p, r, p.x - r, p.x + r)?);
        }
    }
    Ok(out)
}

/// The cross-section check's findings.
#[derive(Debug, Clone, Serialize)]
pub struct CrossSection {
    /// Casings and cross only.
    pub body: Silhouette,
    /// With the protrusions (switch lever, servo shafts, rods, ball links).
    pub with_protrusions: Silhouette,
    /// Gait lift angle α, degrees.
    pub gait_angle_deg: f64,
    /// Gait link length l, mm.
    pub link_length_mm: f64,
    /// Gait envelope height l sin α + module height (with protrusions), mm.
    pub gait_envelope_height_mm: f64,
    /// Gait envelope area: its height times the module width, cm².
    pub gait_envelope_cm2: f64,
    /// Check results.
    #[serde(skip)]
    pub results: Vec<CheckResult>,
}

/// Measures the frontal silhouettes and the gait envelope against
/// `opts.max_section_cm2`.
pub fn check_cross_section(
    parts: &ModuleParts,
    opts: &CheckOptions,
) -> Result<CrossSection, CheckError> {
    let body_meshes: Vec<&Mesh> = parts.parts().iter().map(|p| &p.mesh).collect();
    let body = silhouette_yz(&body_meshes);
    let extra = protrusions(parts).map_err(|e| CheckError::BadMesh {
        body: "protrusions".into(),
        reason: e.to_string(),
    })?;
    let all: Vec<&Mesh> = body_meshes.iter().copied().chain(extra.iter()).collect();
    let full = silhouette_yz(&all);
    let l = parts.layout.link_length_mm;
    let height = l * opts.gait_angle_deg.to_radians().sin() + full.height_mm;
    let envelope_cm2 = height * full.width_mm / 100.0;
    let lim = opts.max_section_cm2;
    let results = vec![
        CheckResult::new(
            "frontal_section",
            full.area_mm2 / 100.0,
            lim,
            "cm2",
            Bound::AtMost,
            format!(
                "silhouette with protrusions {:.2} cm2 ({:.1} x {:.1} mm, bounding box {:.2} cm2)",
                full.area_mm2 / 100.0,
                full.width_mm,
                full.height_mm,
                full.bounding_box_mm2 / 100.0
            ),
        ),
        CheckResult::new(
            "frontal_section_body",
            body.area_mm2 / 100.0,
            lim,
            "cm2",
            Bound::AtMost,
            format!(
                "casings and cross only: {:.1} x {:.1} mm, bounding box {:.2} cm2",
                body.width_mm,
                body.height_mm,
                body.bounding_box_mm2 / 100.0
            ),
        ),
        CheckResult::new(
            "gait_envelope",
            envelope_cm2,
            lim,
            "cm2",
            Bound::AtMost,
            format!(
                "(l sin a + h) x w = ({l:.1} mm x sin {:.1} deg + {:.1} mm) x {:.1} mm",
                opts.gait_angle_deg, full.height_mm, full.width_mm
            ),
        ),
    ];
    Ok(CrossSection {
        body,
        with_protrusions: full,
        gait_angle_deg: opts.gait_angle_deg,
        link_length_mm: l,
        gait_envelope_height_mm: height,
        gait_envelope_cm2: envelope_cm2,
        results,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{cuboid, extrude_convex, segments_for_radius, union_all};
    use nalgebra::Point3;

    #[test]
    fn box_section_is_exact() {
        let b = cuboid(Point3::new(-5.0, -3.0, -2.0), Point3::new(7.0, 4.0, 9.0)).unwrap();
        let s = silhouette_yz(&[&b]);
        assert!((s.area_mm2 - 7.0 * 11.0).abs() < 1e-9, "{s:?}");
        assert!((s.bounding_box_mm2 - 77.0).abs() < 1e-9);
        // The same box made of four flush pieces (more, different triangles).
        let parts: Vec<Mesh> = [(-3.0, 0.0), (0.0, 4.0)]
            .iter()
            .flat_map(|&(y0, y1)| {
                [(-2.0, 3.0), (3.0, 9.0)].map(|(z0, z1)| {
                    cuboid(Point3::new(-5.0, y0, z0), Point3::new(7.0, y1, z1)).unwrap()
                })
            })
            .collect();
        let joined = union_all(&parts).unwrap();
        assert!((silhouette_yz(&[&joined]).area_mm2 - 77.0).abs() < 1e-9);
    }

    #[test]
    fn cylinder_section_is_its_polygon_and_a_side_cylinder_its_rectangle() {
        let r = 6.0;
        let c = cylinder_between(Axis::X, Point3::new(0.0, 1.0, 2.0), r, -10.0, 10.0).unwrap();
        let n = segments_for_radius(r) as f64;
        let polygon = 0.5 * n * r * r * (std::f64::consts::TAU / n).sin();
        assert!((silhouette_yz(&[&c]).area_mm2 - polygon).abs() < 1e-9);
        // Along z: seen from the front it is a rectangle 2r (polygon width) by its length.
        let c = cylinder_between(Axis::Z, Point3::origin(), r, 0.0, 15.0).unwrap();
        let s = silhouette_yz(&[&c]);
        assert!((s.area_mm2 - s.width_mm * 15.0).abs() < 1e-9, "{s:?}");
    }

    #[test]
    fn section_is_stable_under_refinement() {
        let r = 10.0;
        let area = |n: usize| {
            let profile: Vec<(f64, f64)> = (0..n)
                .map(|i| std::f64::consts::TAU * i as f64 / n as f64)
                .map(|t| (r * t.cos(), r * t.sin()))
                .collect();
            // A cylinder along x plus a box across it: overlapping projections.
            let cyl = extrude_convex(Axis::X, &profile, -5.0, 5.0).unwrap();
            let bar = cuboid(Point3::new(-2.0, -15.0, -2.0), Point3::new(2.0, 15.0, 2.0)).unwrap();
            silhouette_yz(&[&cyl, &bar]).area_mm2
        };
        let (a32, a64, a128) = (area(32), area(64), area(128));
        assert!(
            (a64 - a32).abs() / a64 < 0.01 && (a128 - a64).abs() / a128 < 0.01,
            "{a32} {a64} {a128}"
        );
        // Converges to the true area: circle + bar − their overlap, the
        // overlap being ∫ 2√(r²−z²) dz over |z| ≤ 2 = 2 (2√(r²−4) + r² asin(2/r)).
        let overlap = 2.0 * (2.0 * (r * r - 4.0f64).sqrt() + r * r * (2.0 / r).asin());
        let exact = std::f64::consts::PI * r * r + 120.0 - overlap;
        assert!((a128 - exact).abs() / exact < 0.01, "{a128} vs {exact}");
    }

    #[test]
    fn reference_section_and_envelope() {
        let (_, p) = crate::checks::test_support::reference();
        let r = check_cross_section(&p, &CheckOptions::default()).unwrap();
        eprintln!(
            "{:?} {:?} {}",
            r.body, r.with_protrusions, r.gait_envelope_cm2
        );
        assert!(r.with_protrusions.area_mm2 > r.body.area_mm2);
        assert!(r.body.area_mm2 < r.body.bounding_box_mm2);
        assert!((r.with_protrusions.width_mm - p.layout.width_over_rods_mm).abs() < 1.0);
        // A limit below the section fails it.
        let tight = CheckOptions {
            max_section_cm2: 5.0,
            ..CheckOptions::default()
        };
        assert!(check_cross_section(&p, &tight)
            .unwrap()
            .results
            .iter()
            .all(|c| !c.pass));
    }
}
