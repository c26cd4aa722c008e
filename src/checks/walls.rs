//! Walls and clearances: the thinnest wall of each part against the cutter,
//! each component's clearance to its pocket, and interference anywhere in
//! the assembly at the neutral pose.
//!
//! Wall thickness is measured by rays: from each face whose normal lies
//! within 60° of perpendicular to the pull direction (`|n·pull| ≤ 0.5`: the
//! walls a vertical cutter must pass between or around), a ray goes into
//! the material along −n; the distance to where it leaves is the local
//! wall. A part wall is a slot in its mold cavity, so it must be at least
//! the cutter diameter. Drilled holes are not molded: faces inside a
//! drilled feature's region neither start rays nor stop them.

use super::collision::{rod_body, trimesh_shape, Body, QueryCount};
use super::raycast::TriangleSoup;
use super::{Bound, CheckError, CheckResult};
use crate::design::ResolvedDesign;
use crate::geometry::{Aabb, Mesh};
use crate::parts::{FeatureKind, ModuleParts, Part, PartKind};
use nalgebra::{Isometry3, Point3, Vector3};
use serde::Serialize;

/// Largest |n·pull| of a face whose wall is measured (normal within 60° of
/// perpendicular to the pull).
const WALL_FACE_MAX_PULL_COS: f64 = 0.5;
/// Offset of a ray start inside the face, mm (well below any feature).
/// Each face is sampled at four points (centroid and three points towards the corners).
const RAY_START_MM: f64 = 1e-6;
/// Clearances are compared at this resolution, mm (the exact boxes would
/// otherwise fail on the last floating-point digit).
const CLEARANCE_RESOLUTION_MM: f64 = 1e-6;

/// The thinnest wall found on a part.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WallThickness {
    /// Part or mesh name.
    pub part: String,
    /// Thinnest wall, mm (infinite when no face was measured).
    pub min_mm: f64,
    /// Ray start of the thinnest wall, mm.
    pub at_mm: [f64; 3],
    /// Faces measured.
    pub faces_measured: usize,
    /// Area of the faces whose wall is thinner than the limit, mm².
    pub thin_area_mm2: f64,
}

/// Tolerance of a point-in-region test, mm: region faces computed from the
/// same numbers as the cut may differ in the last digits.
pub(crate) const REGION_TOLERANCE_MM: f64 = 1e-6;

/// True when `p` lies in `b` (within [`REGION_TOLERANCE_MM`]).
pub(crate) fn inside(b: &Aabb, p: &Point3<f64>) -> bool {
    (0..3).all(|i| p[i] >= b.min[i] - REGION_TOLERANCE_MM && p[i] <= b.max[i] + REGION_TOLERANCE_MM)
}

/// Thinnest wall of `mesh` across `pull`; faces whose centroid is in one of
/// `unmolded` regions are skipped as starts and as hits, and faces `skip`
/// accepts are not measured. `limit_mm` counts the thin area.
pub fn wall_thickness(
    name: &str,
    mesh: &Mesh,
    pull: &Vector3<f64>,
    unmolded: &[Aabb],
    skip: impl Fn(&Point3<f64>, &Vector3<f64>) -> bool,
    limit_mm: f64,
) -> WallThickness {
    let soup = TriangleSoup::new(mesh);
    let ignored: Vec<bool> = (0..soup.len())
        .map(|t| unmolded.iter().any(|r| inside(r, &soup.centroid[t])))
        .collect();
    let mut best = WallThickness {
        part: name.into(),
        min_mm: f64::INFINITY,
        at_mm: [0.0; 3],
        faces_measured: 0,
        thin_area_mm2: 0.0,
    };
    for t in 0..soup.len() {
        let n = soup.normal[t];
        if ignored[t]
            || soup.area[t] <= 0.0
            || n.dot(pull).abs() > WALL_FACE_MAX_PULL_COS
            || skip(&soup.centroid[t], &n)
        {
            continue;
        }
        best.faces_measured += 1;
        for p in soup.samples(t) {
            let origin = p - n * RAY_START_MM;
            let Some((s, _)) =
                soup.first_hit(&origin, &(-n), RAY_START_MM, |h| !ignored[h] && h != t)
            else {
                continue;
            };
            let s = s + RAY_START_MM;
            if s < limit_mm {
                best.thin_area_mm2 += 0.25 * soup.area[t];
            }
            if s < best.min_mm {
                best.min_mm = s;
                best.at_mm = p.coords.into();
            }
        }
    }
    best
}

/// Wall of one molded part. The cross's pins are cast inside the casings'
/// bores (the second shot), so their faces are formed by the bores, not
/// milled, and are not measured.
fn part_wall(part: &Part, parts: &ModuleParts, cutter_mm: f64) -> WallThickness {
    let unmolded: Vec<Aabb> = part
        .features
        .iter()
        .filter(|f| f.kind == FeatureKind::Drilled)
        .map(|f| f.region)
        .collect();
    let (pin_r, half) = (parts.layout.pin_radius_mm, parts.layout.cross_half_size_mm);
    let is_cross = part.kind == PartKind::Cross;
    let on_pin = move |c: &Point3<f64>, _: &Vector3<f64>| {
        is_cross
            && ((c.y.abs() > half - 1e-9 && ((c.x * c.x + c.z * c.z).sqrt() - pin_r).abs() < 0.05)
                || (c.z.abs() > half - 1e-9
                    && ((c.x * c.x + c.y * c.y).sqrt() - pin_r).abs() < 0.05))
    };
    wall_thickness(
        part.kind.file_stem(),
        &part.mesh,
        &part.parting.pull,
        &unmolded,
        on_pin,
        cutter_mm,
    )
}

/// Clearance of one component.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComponentClearance {
    /// Component role.
    pub component: String,
    /// Smallest distance from its envelope to its carrier half, mm (0 when
    /// they touch or overlap).
    pub clearance_mm: f64,
    /// Smallest gap between its body box and its pocket box, mm.
    pub pocket_box_gap_mm: f64,
}

/// A pair of bodies that overlap at the neutral pose.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Interference {
    /// First body.
    pub a: String,
    /// Second body.
    pub b: String,
    /// `surfaces_cross` or `contained` (one wholly inside the other).
    pub how: &'static str,
}

/// The walls-and-clearances check's findings.
#[derive(Debug, Clone, Serialize)]
pub struct WallsReport {
    /// Per part.
    pub walls: Vec<WallThickness>,
    /// Per component.
    pub clearances: Vec<ComponentClearance>,
    /// Overlapping pairs at neutral.
    pub interferences: Vec<Interference>,
    /// Bodies tested for interference.
    pub bodies: Vec<String>,
    /// Check results.
    #[serde(skip)]
    pub results: Vec<CheckResult>,
}

fn box_gap(body: &Aabb, pocket: &Aabb) -> f64 {
    (0..3)
        .map(|i| (body.min[i] - pocket.min[i]).min(pocket.max[i] - body.max[i]))
        .fold(f64::INFINITY, f64::min)
}

/// Checks walls, clearances and neutral-pose interference.
pub fn check_walls(
    design: &ResolvedDesign,
    parts: &ModuleParts,
) -> Result<WallsReport, CheckError> {
    let cutter = design.cutter_diameter_mm;
    let mut results = Vec::new();
    let walls: Vec<WallThickness> = parts
        .parts()
        .iter()
        .map(|p| part_wall(p, parts, cutter))
        .collect();
    for w in &walls {
        results.push(CheckResult::new(
            format!("wall_{}", w.part),
            w.min_mm,
            cutter,
            "mm",
            Bound::AtLeast,
            format!(
                "thinnest wall across the pull at ({:.1}, {:.1}, {:.1}) mm; {:.1} mm2 thinner than the cutter; {} faces measured",
                w.at_mm[0], w.at_mm[1], w.at_mm[2], w.thin_area_mm2, w.faces_measured
            ),
        ));
    }
    let mut q = QueryCount::default();
    let mut clearances = Vec::new();
    for c in &parts.components {
        let carrier = parts.part(c.carrier.part());
        let a = Body {
            name: c.name.clone(),
            shape: trimesh_shape(&c.name, &c.envelope)?,
            iso: Isometry3::identity(),
        };
        let b = Body {
            name: carrier.kind.file_stem().into(),
            shape: trimesh_shape(carrier.kind.file_stem(), &carrier.mesh)?,
            iso: Isometry3::identity(),
        };
        let mut d = q.distance(&a, &b)?;
        if c.envelope
            .vertices
            .first()
            .is_some_and(|p| TriangleSoup::new(&carrier.mesh).contains(p))
        {
            d = 0.0;
        }
        let d = (d / CLEARANCE_RESOLUTION_MM).round() * CLEARANCE_RESOLUTION_MM;
        let gap = box_gap(&c.body, &c.pocket);
        results.push(CheckResult::new(
            format!("clearance_{}", c.name),
            d,
            design.component_clearance_mm,
            "mm",
            Bound::AtLeast,
            format!(
                "{} ({}) to {}: envelope distance; body-to-pocket box gap {gap:.3} mm",
                c.name,
                c.catalog_name,
                carrier.kind.file_stem()
            ),
        ));
        clearances.push(ComponentClearance {
            component: c.name.clone(),
            clearance_mm: d,
            pocket_box_gap_mm: gap,
        });
    }
    results.extend(horn_clearances(design, parts, &mut q)?);
    let (interferences, bodies) = interferences(parts, &mut q)?;
    results.push(CheckResult::new(
        "interference_neutral",
        interferences.len() as f64,
        0.0,
        "count",
        Bound::AtMost,
        if interferences.is_empty() {
            format!(
                "no overlap among {} bodies at the neutral pose",
                bodies.len()
            )
        } else {
            interferences
                .iter()
                .map(|i| format!("{} / {} ({})", i.a, i.b, i.how))
                .collect::<Vec<_>>()
                .join(", ")
        },
    ));
    Ok(WallsReport {
        walls,
        clearances,
        interferences,
        bodies,
        results,
    })
}

/// Horn angles sampled per degree of servo travel.
const HORN_SAMPLES_PER_DEG: f64 = 1.0;
/// Allowance for GJK's rounding in a horn triangle's distance bound, mm:
/// the bound holds for exact distances and GJK's are some 1e-12 mm off, so
/// a triangle is skipped only when its bound clears the best distance so
/// far by this twice over (for the distance it was bounded from and for
/// its own).
const HORN_ROUNDING_MM: f64 = 1e-6;

/// A horn turning about its shaft against its fixed half, measured the
/// way parry measures a triangle mesh against a shape (the least over the
/// horn's triangles of each triangle's distance to the half, the same
/// calls), but skipping triangles that cannot be the nearest: turning by
/// Δ about the shaft moves each point of a triangle by at most its radius
/// from the shaft axis times Δ (the arc), so a triangle's distance at this
/// angle is at least its distance where last measured less that. Triangles
/// are tried from the lowest bound up and the rest skipped once their
/// bound reaches the best distance found: the least is exactly parry's.
struct TurningHorn {
    triangles: Vec<parry3d_f64::shape::Triangle>,
    /// Largest distance of each triangle's corners from the shaft axis, mm.
    radius: Vec<f64>,
    /// Each triangle's distance when last measured, mm, and the angle then,
    /// rad (`None` before the first).
    last: Vec<Option<(f64, f64)>>,
}

impl TurningHorn {
    fn new(
        shape: &parry3d_f64::shape::SharedShape,
        centre: Point3<f64>,
        axis: Vector3<f64>,
    ) -> Self {
        let u = axis.normalize();
        let triangles: Vec<_> = shape
            .as_trimesh()
            .map(|m| m.triangles().collect())
            .unwrap_or_default();
        let radius = triangles
            .iter()
            .map(|t| {
                [t.a, t.b, t.c]
                    .iter()
                    .map(|p| {
                        let r = p - centre;
                        (r - u * r.dot(&u)).norm()
                    })
                    .fold(0.0, f64::max)
            })
            .collect();
        let last = vec![None; triangles.len()];
        TurningHorn {
            triangles,
            radius,
            last,
        }
    }

    /// The distance from the horn `a` (turned to `angle_rad`) to its half
    /// `b`, as `q.distance(a, b)` gives it.
    fn distance(&mut self, a: &Body, b: &Body, angle_rad: f64, q: &mut QueryCount) -> f64 {
        use parry3d_f64::query::{DefaultQueryDispatcher, QueryDispatcher};
        q.0 += 1;
        // What parry's query::distance hands its composite-shape search.
        let pos12 = a.iso.inv_mul(&b.iso);
        let bound = |t: usize| match self.last[t] {
            Some((d, at)) => d - self.radius[t] * (angle_rad - at).abs() - 2.0 * HORN_ROUNDING_MM,
            None => f64::NEG_INFINITY,
        };
        let mut order: Vec<(f64, usize)> =
            (0..self.triangles.len()).map(|t| (bound(t), t)).collect();
        order.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        let mut best = f64::MAX;
        for (lb, t) in order {
            if lb >= best {
                break;
            }
            if let Ok(d) =
                DefaultQueryDispatcher.distance(&pos12, &self.triangles[t], b.shape.as_ref())
            {
                self.last[t] = Some((d, angle_rad));
                if d < best {
                    best = d;
                }
            }
        }
        best
    }
}

/// Per horn: the smallest distance from the horn, turned about its shaft
/// over the servo's whole travel (the recess is sized for it), to the half
/// carrying its servo, against the component clearance. A horn that rubs
/// its recess loads the servo before any joint moves.
fn horn_clearances(
    design: &ResolvedDesign,
    parts: &ModuleParts,
    q: &mut QueryCount,
) -> Result<Vec<CheckResult>, CheckError> {
    let travel = design.servo.travel_deg;
    let steps = (2.0 * travel * HORN_SAMPLES_PER_DEG).ceil().max(2.0) as usize;
    let mut rows = Vec::new();
    for h in &parts.horns {
        let axis = match h.axis {
            crate::parts::JointAxis::Pitch => "pitch",
            crate::parts::JointAxis::Yaw => "yaw",
        };
        let name = format!("horn_{axis}");
        let carrier = parts.part(h.carrier.part());
        let b = Body {
            name: carrier.kind.file_stem().into(),
            shape: trimesh_shape(carrier.kind.file_stem(), &carrier.mesh)?,
            iso: Isometry3::identity(),
        };
        let shape = trimesh_shape(&name, &h.mesh)?;
        let mut horn = TurningHorn::new(&shape, h.shaft_center_mm, h.shaft_axis);
        let (mut least, mut at_deg) = (f64::INFINITY, 0.0);
        for k in 0..=steps {
            let deg = -travel + 2.0 * travel * k as f64 / steps as f64;
            let a = Body {
                name: name.clone(),
                shape: shape.clone(),
                iso: about_shaft(h.shaft_center_mm, h.shaft_axis, deg.to_radians()),
            };
            let d = horn.distance(&a, &b, deg.to_radians(), q);
            if d < least {
                (least, at_deg) = (d, deg);
            }
        }
        let least = (least / CLEARANCE_RESOLUTION_MM).round() * CLEARANCE_RESOLUTION_MM;
        rows.push(CheckResult::new(
            format!("clearance_{name}"),
            least,
            design.component_clearance_mm,
            "mm",
            Bound::AtLeast,
            format!(
                "{name} on {} to {}, turned over the servo's ±{travel} deg travel ({} angles): nearest at {at_deg:.1} deg",
                h.servo,
                carrier.kind.file_stem(),
                steps + 1
            ),
        ));
    }
    Ok(rows)
}

/// A turn of `angle_rad` about the line through `centre` along `axis`.
fn about_shaft(centre: Point3<f64>, axis: Vector3<f64>, angle_rad: f64) -> Isometry3<f64> {
    let turn = nalgebra::UnitQuaternion::from_scaled_axis(axis.normalize() * angle_rad);
    let c = nalgebra::Translation3::from(centre.coords);
    c * Isometry3::from_parts(nalgebra::Translation3::identity(), turn) * c.inverse()
}

/// Every overlapping pair among parts, components and rods at neutral.
fn interferences(
    parts: &ModuleParts,
    q: &mut QueryCount,
) -> Result<(Vec<Interference>, Vec<String>), CheckError> {
    let mut meshes: Vec<(String, &Mesh)> = parts
        .parts()
        .iter()
        .map(|p| (p.kind.file_stem().to_string(), &p.mesh))
        .collect();
    meshes.extend(
        parts
            .components
            .iter()
            .map(|c| (c.name.clone(), &c.envelope)),
    );
    meshes.extend(parts.horns.iter().map(|h| {
        let axis = if h.axis == crate::parts::JointAxis::Pitch {
            "pitch"
        } else {
            "yaw"
        };
        (format!("horn_{axis}"), &h.mesh)
    }));
    let mut bodies = Vec::new();
    let mut probes: Vec<Point3<f64>> = Vec::new();
    for (n, m) in &meshes {
        bodies.push(Body {
            name: n.clone(),
            shape: trimesh_shape(n, m)?,
            iso: Isometry3::identity(),
        });
        probes.push(m.vertices.first().copied().unwrap_or_else(Point3::origin));
    }
    let soups: Vec<TriangleSoup> = meshes.iter().map(|(_, m)| TriangleSoup::new(m)).collect();
    for rod in &parts.rods {
        let (h, l) = (rod.horn_point_mm(), rod.lever_point_mm);
        let along = (l - h).normalize() * rod.ball_radius_mm;
        let name = format!(
            "push_rod_{}",
            if rod.axis == crate::parts::JointAxis::Pitch {
                "pitch"
            } else {
                "yaw"
            }
        );
        bodies.push(rod_body(
            &name,
            h + along,
            l - along,
            0.5 * rod.rod_diameter_mm,
        ));
        probes.push(nalgebra::center(&h, &l));
    }
    let mut out = Vec::new();
    for i in 0..bodies.len() {
        for j in i + 1..bodies.len() {
            let how = if q.intersects(&bodies[i], &bodies[j])? {
                Some("surfaces_cross")
            } else if (j < soups.len() && soups[j].contains(&probes[i]))
                || (i < soups.len() && soups[i].contains(&probes[j]))
            {
                Some("contained")
            } else {
                None
            };
            if let Some(how) = how {
                out.push(Interference {
                    a: bodies[i].name.clone(),
                    b: bodies[j].name.clone(),
                    how,
                });
            }
        }
    }
    Ok((out, bodies.iter().map(|b| b.name.clone()).collect()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::checks::test_support;
    use crate::geometry::{cuboid, difference};

    /// An open-top box with walls `t` thick.
    fn tray(t: f64) -> Mesh {
        let outer = cuboid(Point3::new(0.0, 0.0, 0.0), Point3::new(30.0, 20.0, 10.0)).unwrap();
        let inner = cuboid(
            Point3::new(t, t, 2.0),
            Point3::new(30.0 - t, 20.0 - t, 11.0),
        )
        .unwrap();
        difference(&outer, &inner).unwrap()
    }

    #[test]
    fn a_wall_thinner_than_the_cutter_fails_with_its_thickness() {
        let cutter = 3.175;
        let w = wall_thickness("thin", &tray(2.0), &Vector3::z(), &[], |_, _| false, cutter);
        assert!((w.min_mm - 2.0).abs() < 1e-9, "{w:?}");
        assert!(w.thin_area_mm2 > 0.0);
        let r = CheckResult::new("wall_thin", w.min_mm, cutter, "mm", Bound::AtLeast, "");
        assert!(!r.pass);
        let ok = wall_thickness(
            "thick",
            &tray(3.5),
            &Vector3::z(),
            &[],
            |_, _| false,
            cutter,
        );
        assert!(
            (ok.min_mm - 3.5).abs() < 1e-9 && ok.thin_area_mm2 == 0.0,
            "{ok:?}"
        );
    }

    #[test]
    fn drilled_regions_are_not_walls() {
        // A 1 mm hole 1.5 mm from a side face: the web is thin but drilled.
        let block = cuboid(Point3::new(0.0, 0.0, 0.0), Point3::new(20.0, 20.0, 10.0)).unwrap();
        let hole = crate::geometry::cylinder_between(
            crate::geometry::Axis::Y,
            Point3::new(2.0, 0.0, 5.0),
            0.5,
            -1.0,
            8.0,
        )
        .unwrap();
        let m = difference(&block, &hole).unwrap();
        let thin = wall_thickness("b", &m, &Vector3::z(), &[], |_, _| false, 3.175);
        assert!(thin.min_mm < 1.6, "{thin:?}");
        let region = Aabb {
            min: Point3::new(1.3, -1.0, 4.3),
            max: Point3::new(2.7, 8.5, 5.7),
        };
        let drilled = wall_thickness("b", &m, &Vector3::z(), &[region], |_, _| false, 3.175);
        assert!(drilled.min_mm >= 10.0 - 1e-9, "{drilled:?}");
    }

    #[test]
    fn reference_walls_clearances_and_no_interference() {
        let (d, p) = test_support::reference();
        let r = check_walls(&d, &p).unwrap();
        for c in &r.results {
            eprintln!("{} {:.4} {} {}", c.name, c.value, c.pass, c.detail);
        }
        assert!(r.interferences.is_empty(), "{:?}", r.interferences);
        for c in &r.clearances {
            assert!(c.clearance_mm >= d.component_clearance_mm - 1e-6, "{c:?}");
        }
    }

    #[test]
    fn the_reference_horns_clear_their_recesses_and_a_horn_nearer_its_recess_end_is_caught() {
        let (mut d, mut p) = test_support::reference();
        let rows = |d: &ResolvedDesign, p: &ModuleParts| {
            let mut q = QueryCount::default();
            horn_clearances(d, p, &mut q).unwrap()
        };
        let ok = rows(&d, &p);
        assert_eq!(ok.len(), 2);
        for r in &ok {
            assert!(r.pass, "{r:?}");
        }
        // A turn about the shaft keeps the shaft point where it is.
        let h = &p.horns[0];
        let iso = about_shaft(h.shaft_center_mm, h.shaft_axis, 0.7);
        assert!((iso * h.shaft_center_mm - h.shaft_center_mm).norm() < 1e-12);
        // The pitch horn moved 3 mm along the body comes nearer the end of
        // its recess at the end of its travel; with a clearance asked above
        // what is left it fails, and the yaw horn is untouched.
        let h = &mut p.horns[0];
        h.mesh = h.mesh.translated(Vector3::new(3.0, 0.0, 0.0));
        let moved = rows(&d, &p);
        assert!(
            moved[0].value < ok[0].value - 0.2,
            "{:?} {:?}",
            moved[0],
            ok[0]
        );
        d.component_clearance_mm = 0.5 * (moved[0].value + ok[0].value);
        let bad = rows(&d, &p);
        assert!(!bad[0].pass, "{:?}", bad[0]);
        assert_eq!(bad[1].value, ok[1].value);
    }

    #[test]
    fn horn_clearances_on_the_near_parts_are_the_whole_bodies() {
        // The old exhaustive form: every angle measured on the whole horn
        // and casing. The rows must agree to the last digit, lightened or
        // not, and with the horn moved nearer its recess end.
        for lightening in [false, true] {
            let (d, mut p) = test_support::design_with(crate::design::DesignInput {
                lightening: Some(lightening),
                ..Default::default()
            });
            for shift in [0.0, 3.0] {
                p.horns[0].mesh = p.horns[0].mesh.translated(Vector3::new(shift, 0.0, 0.0));
                let mut q = QueryCount::default();
                let rows = horn_clearances(&d, &p, &mut q).unwrap();
                let travel = d.servo.travel_deg;
                let steps = (2.0 * travel * HORN_SAMPLES_PER_DEG).ceil().max(2.0) as usize;
                for (h, row) in p.horns.iter().zip(&rows) {
                    let carrier = p.part(h.carrier.part());
                    let b = Body {
                        name: "casing".into(),
                        shape: trimesh_shape("casing", &carrier.mesh).unwrap(),
                        iso: Isometry3::identity(),
                    };
                    let shape = trimesh_shape("horn", &h.mesh).unwrap();
                    let (mut least, mut at_deg) = (f64::INFINITY, 0.0);
                    for k in 0..=steps {
                        let deg = -travel + 2.0 * travel * k as f64 / steps as f64;
                        let a = Body {
                            name: "horn".into(),
                            shape: shape.clone(),
                            iso: about_shaft(h.shaft_center_mm, h.shaft_axis, deg.to_radians()),
                        };
                        let dist = q.distance(&a, &b).unwrap();
                        if dist < least {
                            (least, at_deg) = (dist, deg);
                        }
                    }
                    let least = (least / CLEARANCE_RESOLUTION_MM).round() * CLEARANCE_RESOLUTION_MM;
                    assert_eq!(row.value, least, "{}", row.name);
                    assert!(
                        row.detail.contains(&format!("nearest at {at_deg:.1} deg")),
                        "{}",
                        row.detail
                    );
                }
            }
        }
    }

    #[test]
    fn a_component_in_the_wall_is_caught() {
        let (d, mut p) = test_support::reference();
        // Push the battery 3 mm down into the casing floor.
        let bat = p
            .components
            .iter_mut()
            .find(|c| c.name == "battery")
            .unwrap();
        bat.envelope = bat.envelope.translated(Vector3::new(0.0, 0.0, -3.0));
        let r = check_walls(&d, &p).unwrap();
        let clear = r
            .results
            .iter()
            .find(|c| c.name == "clearance_battery")
            .unwrap();
        assert!(!clear.pass && clear.value == 0.0, "{clear:?}");
        let inter = r
            .results
            .iter()
            .find(|c| c.name == "interference_neutral")
            .unwrap();
        assert!(!inter.pass && inter.detail.contains("battery"), "{inter:?}");
    }
}
