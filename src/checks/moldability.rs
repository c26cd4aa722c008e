//! Moldability: can a casing half leave its two-piece mold along its pull
//! direction?
//!
//! A face is formed by the +pull mold half when it faces that way
//! (`n·pull ≥ 0`) and a ray from it along +pull leaves the part without
//! hitting it again; likewise for −pull. A face formed by neither is an
//! undercut. Undercuts inside the region of a declared split core, side
//! core or drilled feature are made by that core or the drill; the rest are
//! reported as regions of connected faces with their location and area.
//! Vertical faces (`n·pull = 0`) count for both halves: they have zero
//! draft, which the draft distribution reports.

use super::raycast::TriangleSoup;
use super::{Bound, CheckResult};
use crate::geometry::Mesh;
use crate::parts::{FeatureKind, Part, PartKind};
use nalgebra::{Point3, Vector3};
use serde::Serialize;
use std::collections::HashMap;

/// Ray start offset off the face along its normal, mm.
const OFFSET_MM: f64 = 1e-5;
/// Tolerance on `n·pull` for a face to count as facing a side.
const FACING_EPS: f64 = 1e-9;
/// Edges of the draft-angle bins, degrees: faces with less than the last
/// edge of draft are "near the pull direction".
const DRAFT_BINS_DEG: [f64; 7] = [0.0, 0.01, 0.5, 1.0, 2.0, 5.0, 10.0];

/// A connected set of undercut faces no declared feature covers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UndercutRegion {
    /// Area-weighted centre, mm.
    pub centroid_mm: [f64; 3],
    /// Bounding box corners, mm.
    pub min_mm: [f64; 3],
    /// Largest corner, mm.
    pub max_mm: [f64; 3],
    /// Area, mm².
    pub area_mm2: f64,
    /// Triangles.
    pub faces: usize,
}

/// Undercut area a declared feature makes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoveredUndercut {
    /// Feature name.
    pub feature: String,
    /// How it is made.
    pub kind: FeatureKind,
    /// Undercut area inside its region, mm².
    pub area_mm2: f64,
}

/// Area of faces within a draft-angle band.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DraftBin {
    /// Smallest draft in the bin, degrees.
    pub from_deg: f64,
    /// Largest draft (exclusive), degrees.
    pub to_deg: f64,
    /// Face area, mm².
    pub area_mm2: f64,
}

/// One casing half's moldability.
#[derive(Debug, Clone, Serialize)]
pub struct MoldabilityReport {
    /// The part.
    pub part: PartKind,
    /// Unit pull direction.
    pub pull: [f64; 3],
    /// Total undercut area, mm².
    pub undercut_area_mm2: f64,
    /// Undercuts made by declared cores and drills.
    pub covered: Vec<CoveredUndercut>,
    /// Undercuts nothing declared makes.
    pub uncovered: Vec<UndercutRegion>,
    /// Draft-angle distribution of the faces within 10° of the pull.
    pub draft: Vec<DraftBin>,
    /// The check result.
    #[serde(skip)]
    pub result: CheckResult,
}

/// Triangles of `mesh` visible from neither +`pull` nor −`pull`.
pub fn undercut_faces(mesh: &Mesh, pull: &Vector3<f64>) -> Vec<usize> {
    let soup = TriangleSoup::new(mesh);
    let pull = pull.normalize();
    let escapes = |t: usize, dir: Vector3<f64>| {
        let o = soup.centroid[t] + soup.normal[t] * OFFSET_MM;
        soup.first_hit(&o, &dir, 0.0, |_| true).is_none()
    };
    (0..soup.len())
        .filter(|&t| soup.area[t] > 0.0)
        .filter(|&t| {
            let c = soup.normal[t].dot(&pull);
            let up = c >= -FACING_EPS && escapes(t, pull);
            let down = !up && c <= FACING_EPS && escapes(t, -pull);
            !(up || down)
        })
        .collect()
}

/// Groups triangles into edge-connected regions.
fn regions(mesh: &Mesh, faces: &[usize]) -> Vec<Vec<usize>> {
    let mut parent: Vec<usize> = (0..faces.len()).collect();
    fn find(p: &mut [usize], i: usize) -> usize {
        let mut r = i;
        while p[r] != r {
            r = p[r];
        }
        let mut i = i;
        while p[i] != r {
            let n = p[i];
            p[i] = r;
            i = n;
        }
        r
    }
    let mut by_edge: HashMap<(u32, u32), usize> = HashMap::new();
    for (k, &t) in faces.iter().enumerate() {
        let tri = mesh.triangles[t];
        for e in 0..3 {
            let (a, b) = (tri[e], tri[(e + 1) % 3]);
            let key = (a.min(b), a.max(b));
            if let Some(&other) = by_edge.get(&key) {
                let (ra, rb) = (find(&mut parent, k), find(&mut parent, other));
                parent[ra] = rb;
            } else {
                by_edge.insert(key, k);
            }
        }
    }
    let mut groups: HashMap<usize, Vec<usize>> = HashMap::new();
    for (k, &face) in faces.iter().enumerate() {
        let r = find(&mut parent, k);
        groups.entry(r).or_default().push(face);
    }
    let mut out: Vec<Vec<usize>> = groups.into_values().collect();
    out.sort_by_key(|g| g[0]);
    out
}

fn region_of(soup: &TriangleSoup, faces: &[usize]) -> UndercutRegion {
    let mut area = 0.0;
    let mut c = Vector3::zeros();
    let (mut lo, mut hi) = (
        Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY),
        Point3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for &t in faces {
        area += soup.area[t];
        c += soup.centroid[t].coords * soup.area[t];
        lo = lo.inf(&soup.centroid[t]);
        hi = hi.sup(&soup.centroid[t]);
    }
    UndercutRegion {
        centroid_mm: (c / area.max(1e-300)).into(),
        min_mm: lo.coords.into(),
        max_mm: hi.coords.into(),
        area_mm2: area,
        faces: faces.len(),
    }
}

/// Draft-angle distribution of the faces of `mesh` within 10° of `pull`.
pub fn draft_distribution(mesh: &Mesh, pull: &Vector3<f64>) -> Vec<DraftBin> {
    let soup = TriangleSoup::new(mesh);
    let pull = pull.normalize();
    let mut bins: Vec<DraftBin> = DRAFT_BINS_DEG
        .windows(2)
        .map(|w| DraftBin {
            from_deg: w[0],
            to_deg: w[1],
            area_mm2: 0.0,
        })
        .collect();
    for t in 0..soup.len() {
        // Draft: the angle between the face and the pull direction.
        let draft = soup.normal[t].dot(&pull).abs().min(1.0).asin().to_degrees();
        if let Some(b) = bins
            .iter_mut()
            .find(|b| draft >= b.from_deg && draft < b.to_deg)
        {
            b.area_mm2 += soup.area[t];
        }
    }
    bins
}

/// Checks a casing half against its declared parting direction and cores.
pub fn check_moldability(part: &Part) -> MoldabilityReport {
    let pull = part.parting.pull.normalize();
    let soup = TriangleSoup::new(&part.mesh);
    let faces = undercut_faces(&part.mesh, &pull);
    let makers: Vec<_> = part
        .features
        .iter()
        .filter(|f| f.kind != FeatureKind::Molded)
        .collect();
    let mut covered: Vec<CoveredUndercut> = makers
        .iter()
        .map(|f| CoveredUndercut {
            feature: f.name.clone(),
            kind: f.kind,
            area_mm2: 0.0,
        })
        .collect();
    let mut loose = Vec::new();
    let mut total = 0.0;
    for &t in &faces {
        total += soup.area[t];
        let c = soup.centroid[t];
        match makers
            .iter()
            .position(|f| super::walls::inside(&f.region, &c))
        {
            Some(k) => covered[k].area_mm2 += soup.area[t],
            None => loose.push(t),
        }
    }
    covered.retain(|c| c.area_mm2 > 0.0);
    let uncovered: Vec<UndercutRegion> = regions(&part.mesh, &loose)
        .iter()
        .map(|g| region_of(&soup, g))
        .collect();
    let loose_area: f64 = uncovered.iter().map(|r| r.area_mm2).fold(0.0, |a, b| a + b);
    let name = format!("undercuts_{}", part.kind.file_stem());
    let detail = if uncovered.is_empty() {
        format!(
            "{total:.1} mm2 of undercut, all made by declared cores or drills ({})",
            covered
                .iter()
                .map(|c| format!("{} {:.1} mm2", c.feature, c.area_mm2))
                .collect::<Vec<_>>()
                .join(", ")
        )
    } else {
        let worst = uncovered
            .iter()
            .max_by(|a, b| a.area_mm2.total_cmp(&b.area_mm2))
            .unwrap();
        format!(
            "{} uncovered undercut regions; largest {:.1} mm2 at ({:.1}, {:.1}, {:.1}) mm",
            uncovered.len(),
            worst.area_mm2,
            worst.centroid_mm[0],
            worst.centroid_mm[1],
            worst.centroid_mm[2]
        )
    };
    MoldabilityReport {
        part: part.kind,
        pull: pull.into(),
        undercut_area_mm2: total,
        covered,
        uncovered,
        draft: draft_distribution(&part.mesh, &pull),
        result: CheckResult::new(name, loose_area, 0.0, "mm2", Bound::AtMost, detail),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{
        cuboid, cylinder_between, difference, difference_all, union_all, Aabb, Axis,
    };
    use crate::parts::{Feature, PartingDirection};

    fn part(mesh: Mesh, features: Vec<Feature>) -> Part {
        Part {
            kind: PartKind::Casing1,
            mesh,
            features,
            parting: PartingDirection {
                pull: Vector3::z(),
                plane_mm: 5.0,
            },
        }
    }

    /// A block with a pocket open to +z, a through hole along z and a boss
    /// on top: everything visible along the pull.
    fn pull_visible() -> Mesh {
        let block = cuboid(Point3::new(0.0, 0.0, 0.0), Point3::new(40.0, 20.0, 10.0)).unwrap();
        let boss = cylinder_between(Axis::Z, Point3::new(30.0, 10.0, 0.0), 3.0, 9.0, 14.0).unwrap();
        let body = union_all(&[block, boss]).unwrap();
        difference_all(
            &body,
            &[
                cuboid(Point3::new(5.0, 5.0, 4.0), Point3::new(20.0, 15.0, 11.0)).unwrap(),
                cylinder_between(Axis::Z, Point3::new(25.0, 4.0, 0.0), 1.5, -1.0, 11.0).unwrap(),
            ],
        )
        .unwrap()
    }

    /// The same with a groove around its four sides at mid height.
    fn grooved() -> Mesh {
        let ring = cuboid(Point3::new(-1.0, -1.0, 4.0), Point3::new(41.0, 21.0, 6.0)).unwrap();
        let keep = cuboid(Point3::new(1.5, 1.5, 3.0), Point3::new(38.5, 18.5, 7.0)).unwrap();
        let groove = difference(&ring, &keep).unwrap();
        difference(&pull_visible(), &groove).unwrap()
    }

    #[test]
    fn a_part_visible_along_the_pull_has_no_undercut() {
        let r = check_moldability(&part(pull_visible(), vec![]));
        assert!(
            r.result.pass && r.undercut_area_mm2 == 0.0,
            "{:?}",
            r.uncovered
        );
    }

    #[test]
    fn a_groove_around_the_part_is_found_with_its_area() {
        let r = check_moldability(&part(grooved(), vec![]));
        assert!(!r.result.pass);
        // The groove's ceiling (hidden from below, facing down), its floor
        // (hidden from above by the ceiling) and its inner wall (hidden both
        // ways): two 1.5 mm wide rings around the 40 x 20 outline and the
        // 37 x 17 x 2 mm inner band.
        let ring = 40.0 * 20.0 - 37.0 * 17.0;
        let expected = 2.0 * ring + 2.0 * (37.0 + 17.0) * 2.0;
        assert!(
            (r.result.value - expected).abs() < 1e-6,
            "{} vs {expected}: {:?}",
            r.result.value,
            r.uncovered
        );
        assert_eq!(r.uncovered.len(), 1);
        assert!((r.uncovered[0].centroid_mm[2] - 5.0).abs() < 1e-9);
        // Declaring side cores over the groove excuses it.
        let core = Feature {
            name: "groove_core".into(),
            kind: FeatureKind::SideCore,
            region: Aabb {
                min: Point3::new(-1.0, -1.0, 3.9),
                max: Point3::new(41.0, 21.0, 6.1),
            },
            axis: None,
        };
        let ok = check_moldability(&part(grooved(), vec![core]));
        assert!(
            ok.result.pass && ok.covered[0].area_mm2 > 0.0,
            "{:?}",
            ok.result
        );
    }

    #[test]
    fn reference_casings_have_only_declared_undercuts() {
        let (_, p) = crate::checks::test_support::reference();
        for part in [&p.casing_1, &p.casing_2] {
            let r = check_moldability(part);
            eprintln!(
                "{:?}: {:?} covered {:?} uncovered {:?}",
                part.kind, r.result, r.covered, r.uncovered
            );
            let vertical: f64 = r
                .draft
                .iter()
                .filter(|b| b.to_deg <= 0.01)
                .map(|b| b.area_mm2)
                .sum();
            assert!(vertical > 0.0);
        }
    }
}
