//! The checks on every mold piece, in the design checks' form: the piece
//! leaves the cast part along its pull without touching it, the cutter
//! reaches every surface of it from its machining side (the machinability
//! analysis of the design checks), no wall of it is thinner than the
//! cutter; per mold, the pieces and the cavity tile the block with no
//! overlap, and every declared core is formed by a piece and no piece forms
//! an undercut the moldability check did not declare.

use super::sides::machining_rotation;
use super::{Mold, MoldOptions, MoldPiece, PieceKind};
use crate::checks::machinability::{
    cut_field, mold_height_field, CutField, HeightField, MoldHalf, LEFT_TOLERANCE_MM,
};
use crate::checks::moldability::undercut_faces;
use crate::checks::raycast::TriangleSoup;
use crate::checks::walls::inside;
use crate::checks::walls::wall_thickness;
use crate::checks::{Bound, CheckResult};
use crate::geometry::{shared_volume, Mesh};
use crate::parts::{FeatureKind, ModuleParts};
use nalgebra::{Point3, Rotation3, Vector3};

/// Volume two solids may share or a tiling may miss through the kernel's
/// rounding, mm³.
pub const TILING_TOLERANCE_MM3: f64 = 1e-3;
/// Ray start inside the moving solid, mm: a face sliding along a flush
/// face of the other is then 0.1 µm from it, not on it.
const RAY_INSET_MM: f64 = 1e-4;

/// Every check of one mold.
pub fn mold_checks(
    mold: &Mold,
    parts: &ModuleParts,
    cutter_mm: f64,
    opts: &MoldOptions,
) -> Vec<CheckResult> {
    use rayon::prelude::*;
    let mut out = vec![tiling(mold), overlap(mold)];
    out.extend(cores_formed(mold, parts));
    // Each piece's rows are its own: the pieces on rayon's pool, their rows
    // in the pieces' order.
    let per_piece: Vec<Vec<CheckResult>> = mold
        .pieces
        .par_iter()
        .map(|p| {
            let mut rows = vec![demold(mold, p)];
            if let Some(side) = &p.machining_side {
                let up = Vector3::from(side.up);
                rows.push(reach(mold, p, cutter_mm, opts));
                rows.push(wall(p, &up, cutter_mm));
            }
            rows
        })
        .collect();
    out.extend(per_piece.into_iter().flatten());
    out
}

fn mm3(m3: f64) -> f64 {
    m3 * 1e9
}

/// Block volume = pieces + cavity + inserts.
fn tiling(mold: &Mold) -> CheckResult {
    let pieces: f64 = mold.pieces.iter().map(|p| mm3(p.volume_m3)).sum();
    let cavity = mm3(mold.casting_volume_m3);
    let inserts = mm3(mold.insert_volume_m3);
    let block = mm3(mold.block_volume_m3);
    let miss = (block - pieces - cavity - inserts).abs();
    CheckResult::new(
        format!("mold_tiling_{}", mold.name),
        miss,
        TILING_TOLERANCE_MM3,
        "mm3",
        Bound::AtMost,
        format!(
            "block {block:.3} mm3 = pieces {pieces:.3} + cavity (part, sprue, vents) {cavity:.3} + inserts {inserts:.3}, off by {miss:.2e}"
        ),
    )
}

/// Pieces and cavity share no volume: the sum over every pair of what the
/// two have in common. With the tiling identity this also rules out gaps.
fn overlap(mold: &Mold) -> CheckResult {
    let mut solids: Vec<(&str, &Mesh)> = mold
        .pieces
        .iter()
        .map(|p| (p.name.as_str(), &p.mesh))
        .collect();
    solids.push(("cavity", &mold.cavity));
    for (kind, m) in mold.inserts.iter().zip(&mold.insert_meshes) {
        solids.push((kind.file_stem(), m));
    }
    let name = format!("mold_overlap_{}", mold.name);
    let (mut shared, mut worst) = (0.0, None::<(f64, String)>);
    for i in 0..solids.len() {
        for j in i + 1..solids.len() {
            let pair = format!("{} and {}", solids[i].0, solids[j].0);
            let v = match shared_volume(solids[i].1, solids[j].1) {
                Ok(v) => v.max(0.0),
                Err(e) => {
                    let detail = format!("the intersection of {pair} failed: {e}");
                    return CheckResult::new(
                        name,
                        f64::MAX,
                        TILING_TOLERANCE_MM3,
                        "mm3",
                        Bound::AtMost,
                        detail,
                    );
                }
            };
            shared += v;
            if worst.as_ref().is_none_or(|(w, _)| v > *w) {
                worst = Some((v, pair));
            }
        }
    }
    let (w, pair) = worst.unwrap_or((0.0, "none".into()));
    CheckResult::new(
        name,
        shared,
        TILING_TOLERANCE_MM3,
        "mm3",
        Bound::AtMost,
        format!(
            "{shared:.2e} mm3 shared by the {} pieces, the cavity and {} inserts; most by {pair} ({w:.2e})",
            mold.pieces.len(),
            mold.insert_meshes.len()
        ),
    )
}

/// Undercut area of the part that no piece forms, and core pieces that
/// form no declared core feature. An undercut face is formed when it lies
/// in the region of a feature a core piece forms, or of a drilled feature
/// the mold lists as a post-operation (the moldability check's rule).
fn cores_formed(mold: &Mold, parts: &ModuleParts) -> Vec<CheckResult> {
    let part = parts.part(mold.part);
    let plan = parts.casting.iter().find(|c| c.part == mold.part);
    let formed: Vec<&str> = plan
        .map(|p| p.cores.iter().map(|c| c.feature.as_str()).collect())
        .unwrap_or_default();
    let regions: Vec<_> = part
        .features
        .iter()
        .filter(|f| match f.kind {
            FeatureKind::SplitCore | FeatureKind::SideCore => formed.contains(&f.name.as_str()),
            FeatureKind::Drilled => mold.post_operations.iter().any(|o| o.feature == f.name),
            FeatureKind::Molded => false,
        })
        .map(|f| f.region)
        .collect();
    let soup = TriangleSoup::new(&part.mesh);
    let (mut loose, mut worst) = (0.0, None::<(f64, Point3<f64>)>);
    for t in undercut_faces(&part.mesh, &part.parting.pull) {
        let c = soup.centroid[t];
        if !regions.iter().any(|r| inside(r, &c)) {
            loose += soup.area[t];
            if worst.is_none_or(|(a, _)| soup.area[t] > a) {
                worst = Some((soup.area[t], c));
            }
        }
    }
    let declared = |f: &&str| {
        part.features.iter().any(|p| {
            p.name == *f && matches!(p.kind, FeatureKind::SplitCore | FeatureKind::SideCore)
        })
    };
    let extra: Vec<&str> = formed.iter().filter(|f| !declared(f)).copied().collect();
    let pieces = mold
        .pieces
        .iter()
        .filter(|p| p.kind == PieceKind::Core)
        .count();
    let at = worst
        .map(|(_, c)| {
            format!(
                "; largest unformed face at ({:.1}, {:.1}, {:.1}) mm",
                c.x, c.y, c.z
            )
        })
        .unwrap_or_default();
    vec![
        CheckResult::new(
            format!("mold_undercuts_formed_{}", mold.name),
            loose,
            0.0,
            "mm2",
            Bound::AtMost,
            format!(
                "{loose:.2} mm2 of undercut formed by no piece; {pieces} cores form [{}], {} drilled holes are post-operations{at}",
                formed.join(", "),
                mold.post_operations.len()
            ),
        ),
        CheckResult::new(
            format!("mold_cores_declared_{}", mold.name),
            extra.len() as f64,
            0.0,
            "count",
            Bound::AtMost,
            format!("cores forming a feature the moldability check does not declare: [{}]", extra.join(", ")),
        ),
    ]
}

/// What `piece` must clear as it leaves, by name: the cast part, the
/// inserts and every other piece still in place when it moves (of its own
/// demolding step or a later one, [`Mold::demold_step`]).
fn still_in_place<'a>(mold: &'a Mold, piece: &MoldPiece) -> Vec<(&'a str, &'a Mesh)> {
    let mut out = vec![("the cast part", &mold.cavity)];
    for (kind, m) in mold.inserts.iter().zip(&mold.insert_meshes) {
        out.push((kind.file_stem(), m));
    }
    let step = mold.demold_step(piece);
    out.extend(
        mold.pieces
            .iter()
            .filter(|p| p.name != piece.name && mold.demold_step(p) >= step)
            .map(|p| (p.name.as_str(), &p.mesh)),
    );
    out
}

/// Area of the piece (and of what is still in place) that meets the other
/// when the piece moves along its pull far enough to clear all of it, mm².
fn demold(mold: &Mold, piece: &MoldPiece) -> CheckResult {
    demold_past(
        &piece.file_stem,
        &piece.mesh,
        &Vector3::from(piece.pull_direction),
        piece.kind == PieceKind::Shim,
        &still_in_place(mold, piece),
    )
}

/// [`demold`] of a solid `mesh` pulled along `d` past the named solids
/// `fixed` (the first is what the check's detail calls the cast part when
/// nothing is met). A shim only has to leave its gap: it slides its own
/// length out and is lifted away by hand; anything else moves until it
/// has passed all of `fixed`.
fn demold_past(
    file_stem: &str,
    mesh: &Mesh,
    d: &Vector3<f64>,
    shim: bool,
    fixed: &[(&str, &Mesh)],
) -> CheckResult {
    let extent = |m: &Mesh| {
        let (lo, hi) = m
            .vertices
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                let t = p.coords.dot(d);
                (a.min(t), b.max(t))
            });
        hi - lo
    };
    // One soup of everything fixed (rays only need the faces), with the
    // first triangle of each solid in it.
    let mut all = Mesh::new(Vec::new(), Vec::new());
    let mut starts = Vec::with_capacity(fixed.len());
    for (_, m) in fixed {
        starts.push(all.triangles.len());
        all.append(m);
    }
    let owner = |t: usize| starts.partition_point(|&s| s <= t).saturating_sub(1);
    let travel = if shim {
        extent(mesh)
    } else {
        extent(mesh) + extent(&all)
    };
    let (a, b) = (TriangleSoup::new(mesh), TriangleSoup::new(&all));
    let mut met = vec![0.0; fixed.len()];
    let (piece_area, at_piece) = swept_contact(&a, &b, d, travel, |_, hit, area| {
        met[owner(hit)] += area;
    });
    let (fixed_area, at_fixed) = swept_contact(&b, &a, &(-d), travel, |from, _, area| {
        met[owner(from)] += area;
    });
    let area = piece_area + fixed_area;
    let at = at_piece
        .or(at_fixed)
        .map(|c| {
            format!(
                "; largest contact face at ({:.1}, {:.1}, {:.1}) mm",
                c.x, c.y, c.z
            )
        })
        .unwrap_or_default();
    let mut hit: Vec<(&str, f64)> = fixed
        .iter()
        .zip(&met)
        .filter(|(_, &m)| m > 0.0)
        .map(|((n, _), &m)| (*n, m))
        .collect();
    hit.sort_by(|x, y| y.1.total_cmp(&x.1).then(x.0.cmp(y.0)));
    let names = |v: Vec<String>| v.join(", ");
    let what = if hit.is_empty() {
        format!(
            "clears {}",
            names(fixed.iter().map(|(n, _)| n.to_string()).collect())
        )
    } else {
        format!(
            "meets {}",
            names(
                hit.iter()
                    .map(|(n, m)| format!("{n} ({m:.2} mm2)"))
                    .collect()
            )
        )
    };
    CheckResult::new(
        format!("mold_demold_{file_stem}"),
        area,
        0.0,
        "mm2",
        Bound::AtMost,
        format!(
            "moved {travel:.1} mm along ({:.0}, {:.0}, {:.0}): {piece_area:.2} mm2 of the piece and {fixed_area:.2} mm2 of what is still in place meet the other; {what}{at}",
            d.x, d.y, d.z
        ),
    )
}

/// Area of `moving` whose surface, moved along `d` up to `travel`, enters
/// `fixed`; `met` hears each sample that does (the moving triangle, the
/// fixed triangle it meets first, the sample's share of the area).
fn swept_contact(
    moving: &TriangleSoup,
    fixed: &TriangleSoup,
    d: &Vector3<f64>,
    travel: f64,
    mut met: impl FnMut(usize, usize, f64),
) -> (f64, Option<Point3<f64>>) {
    let mut area = 0.0;
    let mut worst: Option<(f64, Point3<f64>)> = None;
    for t in 0..moving.len() {
        if moving.area[t] <= 0.0 {
            continue;
        }
        let n = moving.normal[t];
        for p in moving.samples(t) {
            let origin = p - n * RAY_INSET_MM;
            if let Some((s, hit)) = fixed.first_hit(&origin, d, 0.0, |_| true) {
                if s <= travel {
                    area += 0.25 * moving.area[t];
                    met(t, hit, 0.25 * moving.area[t]);
                    if worst.is_none_or(|(a, _)| moving.area[t] > a) {
                        worst = Some((moving.area[t], moving.centroid[t]));
                    }
                }
            }
        }
    }
    (area, worst.map(|(_, c)| c))
}

/// One setup of a piece: its machining frame, the piece's upper surface
/// seen from the spindle and what the mold cutter cuts of it.
struct SetupView {
    face: String,
    rot: Rotation3<f64>,
    hf: HeightField,
    cut: CutField,
    /// The piece's (x, y) box in the machining frame.
    inside: [[f64; 2]; 2],
}

impl SetupView {
    fn new(
        piece: &MoldPiece,
        face: &str,
        up: &Vector3<f64>,
        cutter_mm: f64,
        opts: &MoldOptions,
    ) -> Self {
        let rot = machining_rotation(up);
        let m = Mesh::new(
            piece
                .mesh
                .vertices
                .iter()
                .map(|v| rot * v)
                .collect::<Vec<Point3<f64>>>(),
            piece.mesh.triangles.clone(),
        );
        let b = m.aabb();
        let base = b.as_ref().map_or(0.0, |b| b.min.z);
        // The Top half's field is the negated upper surface; turned back it is
        // the piece's upper surface, what the cutter sees. The field reaches
        // a cutter and two cells past the piece on every side, so the cutter
        // can run round the piece's outer walls (a grid ending at the piece
        // would fence in the strip between a wall and its edge). Columns off
        // the piece (and through it) stand at the stock's bottom: the Top
        // field holds −plane there, and turned back that is `base`.
        let around = cutter_mm + 2.0 * opts.machining_grid_mm;
        let mut hf = mold_height_field(&m, base, MoldHalf::Top, opts.machining_grid_mm, around);
        for h in &mut hf.height {
            *h = -*h;
        }
        let cut = cut_field(&hf, cutter_mm, opts.cutter_reach_mm);
        let inside = b.map_or([[0.0; 2]; 2], |b| [[b.min.x, b.min.y], [b.max.x, b.max.y]]);
        SetupView {
            face: face.into(),
            rot,
            hf,
            cut,
            inside,
        }
    }

    fn cell_centre(&self, k: usize) -> (f64, f64) {
        let hf = &self.hf;
        (
            hf.x0 + (k % hf.nx) as f64 * hf.cell,
            hf.y0 + (k / hf.nx) as f64 * hf.cell,
        )
    }

    /// The cells on the piece this setup's cutters do not reach.
    fn unreached(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.hf.height.len()).filter(|&k| {
            let (x, y) = self.cell_centre(k);
            let [lo, hi] = self.inside;
            let on_piece = x >= lo[0] && y >= lo[1] && x <= hi[0] && y <= hi[1];
            on_piece && !self.cut.reached[k]
        })
    }

    /// Whether this setup's cutters cut away the material at `p` (module
    /// frame): it lies above the cut floor of its column, to within the
    /// left tolerance. The nearest four cells are asked, so a point one
    /// cell from a wall is not lost to the grid (the analysis errs towards
    /// reachable by a cell, as the fit and cover radii do).
    fn cuts_away(&self, p: &Point3<f64>) -> bool {
        let q = self.rot * p;
        let hf = &self.hf;
        let (fi, fj) = ((q.x - hf.x0) / hf.cell, (q.y - hf.y0) / hf.cell);
        let (i0, j0) = (fi.floor(), fj.floor());
        [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
            .iter()
            .any(|(di, dj)| {
                let (i, j) = (i0 + di, j0 + dj);
                if i < 0.0 || j < 0.0 || i >= hf.nx as f64 || j >= hf.ny as f64 {
                    return false;
                }
                let k = j as usize * hf.nx + i as usize;
                q.z >= self.cut.floor[k] - LEFT_TOLERANCE_MM
            })
    }

    /// Points (module frame) of the material this setup leaves at cell
    /// `k`: its column from the target surface up to the cut floor, a
    /// cell apart.
    fn left_material(&self, k: usize) -> Vec<Point3<f64>> {
        let (x, y) = self.cell_centre(k);
        let (lo, hi) = (self.hf.height[k] + LEFT_TOLERANCE_MM, self.cut.floor[k]);
        let n = ((hi - lo) / self.hf.cell).ceil().max(1.0) as usize;
        let back = self.rot.inverse();
        (0..=n)
            .map(|i| back * Point3::new(x, y, lo + (hi - lo) * i as f64 / n as f64))
            .collect()
    }
}

/// A drilled opening as the reach check credits it: the cylinder its drill
/// bores from the block's top face (+z) down past the cavity's crest.
struct DrilledOpening {
    x: f64,
    y: f64,
    radius: f64,
    bottom_z: f64,
}

impl DrilledOpening {
    /// Whether `p` lies in the bore (a cell of slack round the radius, for
    /// the grid's columns).
    fn holds(&self, p: &Point3<f64>, cell: f64) -> bool {
        let r = self.radius + cell;
        (p.x - self.x).powi(2) + (p.y - self.y).powi(2) <= r * r && p.z >= self.bottom_z
    }
}

/// The openings `piece` drills ([`Mold::drilled_openings`]) whose catalog
/// drill is long enough for them.
fn drilled_openings(mold: &Mold, piece: &MoldPiece, opts: &MoldOptions) -> Vec<DrilledOpening> {
    mold.drilled_openings(piece)
        .into_iter()
        .filter_map(|o| {
            let name = o.drill.as_ref()?;
            let d = opts.drills.iter().find(|d| &d.name == name)?;
            // The drill's full diameter reaches the opening's start.
            let bottom_z = o.start_z_mm;
            (d.reach_mm >= piece.bbox_max_mm[2] - bottom_z).then_some(DrilledOpening {
                x: o.at_mm[0],
                y: o.at_mm[1],
                radius: 0.5 * o.diameter_mm,
                bottom_z,
            })
        })
        .collect()
}

/// Area of the piece's surface the mold cutter reaches from none of its
/// setups, mm²: every cell a setup's cutters miss (too narrow, or deeper
/// than the reach) is credited when every point of the material left in
/// the cell's column is cut away by another setup or lies in an opening
/// the piece has drilled (a sprue through a block taller than the reach is
/// cut half from each face; a vent narrower than the end mills is drilled).
fn reach(mold: &Mold, piece: &MoldPiece, cutter_mm: f64, opts: &MoldOptions) -> CheckResult {
    reach_with(piece, &drilled_openings(mold, piece, opts), cutter_mm, opts)
}

/// [`reach`] with the openings the piece drills given.
fn reach_with(
    piece: &MoldPiece,
    drilled: &[DrilledOpening],
    cutter_mm: f64,
    opts: &MoldOptions,
) -> CheckResult {
    let views: Vec<SetupView> = piece
        .machining_side
        .iter()
        .chain(&piece.further_setups)
        .map(|s| SetupView::new(piece, &s.face, &Vector3::from(s.up), cutter_mm, opts))
        .collect();
    let cell_area = opts.machining_grid_mm * opts.machining_grid_mm;
    let (mut missed, mut credited) = (0.0, 0.0);
    let mut worst: Option<(f64, &str, [f64; 2])> = None;
    for (s, v) in views.iter().enumerate() {
        for k in v.unreached() {
            missed += cell_area;
            let left = v.left_material(k);
            let cut_elsewhere = |p: &Point3<f64>| {
                drilled.iter().any(|d| d.holds(p, opts.machining_grid_mm))
                    || views
                        .iter()
                        .enumerate()
                        .any(|(j, o)| j != s && o.cuts_away(p))
            };
            if left.iter().all(cut_elsewhere) {
                credited += cell_area;
                continue;
            }
            if worst.is_none_or(|(d, _, _)| v.cut.depth[k] > d) {
                let (x, y) = v.cell_centre(k);
                worst = Some((v.cut.depth[k], v.face.as_str(), [x, y]));
            }
        }
    }
    let area = missed - credited;
    let faces: Vec<&str> = views.iter().map(|v| v.face.as_str()).collect();
    let detail = match worst {
        Some((_, face, [x, y])) => format!(
            "{area:.1} mm2 the {cutter_mm} mm flat and ball miss from every setup ({}); deepest at {x:.1}, {y:.1} in the {face} frame",
            faces.join(", ")
        ),
        None => format!(
            "every cell reached from {}{}",
            faces.join(" or "),
            if credited > 0.0 {
                format!(" ({credited:.1} mm2 one setup misses is cut from another)")
            } else {
                String::new()
            }
        ),
    };
    CheckResult::new(
        format!("mold_reach_{}", piece.file_stem),
        area,
        0.0,
        "mm2",
        Bound::AtMost,
        detail,
    )
}

/// Thinnest wall of the piece across its machining direction.
fn wall(piece: &MoldPiece, up: &Vector3<f64>, cutter_mm: f64) -> CheckResult {
    let w = wall_thickness(
        &piece.file_stem,
        &piece.mesh,
        up,
        &[],
        |_, _| false,
        cutter_mm,
    );
    // No wall across the machining direction at all: the piece's own
    // smallest extent is its thinnest wall.
    let smallest = (0..3)
        .map(|i| piece.bbox_max_mm[i] - piece.bbox_min_mm[i])
        .fold(f64::INFINITY, f64::min);
    let min = if w.min_mm.is_finite() {
        w.min_mm
    } else {
        smallest
    };
    let value = min;
    CheckResult::new(
        format!("mold_wall_{}", piece.file_stem),
        value,
        cutter_mm,
        "mm",
        Bound::AtLeast,
        format!(
            "thinnest wall {:.3} mm at ({:.1}, {:.1}, {:.1}); {:.1} mm2 thinner than the cutter",
            min, w.at_mm[0], w.at_mm[1], w.at_mm[2], w.thin_area_mm2
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{cuboid, cylinder_between, difference, Axis};
    use crate::molds::MachiningSide;

    /// A 20 × 20 × 60 mm block bored through along z by an 8 mm hole:
    /// from one face the end mills (38.1 mm reach) stop 22 mm short of the
    /// far end of the bore.
    fn bored_block(setups: &[(&str, [f64; 3])]) -> MoldPiece {
        let block = cuboid(Point3::new(0.0, 0.0, 0.0), Point3::new(20.0, 20.0, 60.0)).unwrap();
        let bore =
            cylinder_between(Axis::Z, Point3::new(10.0, 10.0, 0.0), 4.0, -1.0, 61.0).unwrap();
        let mesh = difference(&block, &bore).unwrap();
        let side = |(face, up): &(&str, [f64; 3])| MachiningSide {
            face: face.to_string(),
            up: *up,
        };
        MoldPiece {
            name: "top".into(),
            kind: PieceKind::Half,
            file_stem: "bored_block".into(),
            mesh,
            pull_direction: [0.0, 0.0, 1.0],
            machining_side: setups.first().map(side),
            further_setups: setups.iter().skip(1).map(side).collect(),
            setup_faces: Vec::new(),
            machining_flag: None,
            bbox_min_mm: [0.0; 3],
            bbox_max_mm: [20.0, 20.0, 60.0],
            volume_m3: 0.0,
        }
    }

    fn unit_box(x: f64, y: f64) -> Mesh {
        cuboid(Point3::new(x, y, 0.0), Point3::new(x + 1.0, y + 1.0, 1.0)).unwrap()
    }

    #[test]
    fn a_piece_that_slides_into_a_piece_still_in_place_is_flagged_with_its_name() {
        // A 1 mm cube pulled along +x, a cast part beside it (off its path)
        // and another piece 1 mm ahead of it on its path.
        let (piece, part) = (unit_box(0.0, 0.0), unit_box(0.0, 2.0));
        let ahead = unit_box(2.0, 0.0);
        let x = Vector3::x();
        let fixed = [("the cast part", &part), ("bottom", &ahead)];
        let row = demold_past("cube", &piece, &x, false, &fixed);
        // Every point of its surface runs into the piece ahead (6 mm2), and
        // every point of that piece's surface, seen from the cube, runs
        // into the cube (6 mm2): 12 mm2, all of it charged to `bottom`.
        assert!(!row.pass, "{}", row.detail);
        assert!((row.value - 12.0).abs() < 1e-9, "{}", row.value);
        assert!(
            row.detail.contains("meets bottom (12.00 mm2)"),
            "{}",
            row.detail
        );
        assert!(!row.detail.contains("the cast part ("), "{}", row.detail);
        // Against the cast part alone (what the check swept before) it passes.
        let alone = demold_past("cube", &piece, &x, false, &fixed[..1]);
        assert!(alone.pass, "{}", alone.detail);
        assert!(
            alone.detail.contains("clears the cast part"),
            "{}",
            alone.detail
        );
        // A shim only slides its own length (1 mm): a piece 1.5 mm past its
        // end is not in its way, though it is in the way of anything else.
        let far = unit_box(2.5, 0.0);
        let fixed = [("the cast part", &part), ("bottom", &far)];
        assert!(demold_past("shim", &piece, &x, true, &fixed).pass);
        assert!(!demold_past("cube", &piece, &x, false, &fixed).pass);
        // Pulled the other way it clears both.
        assert!(demold_past("cube", &piece, &(-x), false, &fixed).pass);
    }

    #[test]
    fn a_bore_deeper_than_the_reach_is_reached_from_both_faces_and_not_from_one() {
        let opts = MoldOptions::default();
        let one = reach_with(&bored_block(&[("+z", [0.0, 0.0, 1.0])]), &[], 3.175, &opts);
        let both = bored_block(&[("+z", [0.0, 0.0, 1.0]), ("-z", [0.0, 0.0, -1.0])]);
        let both = reach_with(&both, &[], 3.175, &opts);
        // From +z alone the bore's wall below the reach is missed: the
        // bore's cells, about π · 4² = 50 mm².
        assert!(!one.pass, "{}", one.detail);
        assert!(one.value > 30.0 && one.value < 60.0, "{}", one.value);
        // Each face's cutters cut what the other's leave.
        assert!(both.pass, "{} mm2: {}", both.value, both.detail);
        assert!(both.detail.contains("cut from another"), "{}", both.detail);
        // A drill through the whole block credits the one face too.
        let drill = DrilledOpening {
            x: 10.0,
            y: 10.0,
            radius: 4.0,
            bottom_z: 0.0,
        };
        let drilled = reach_with(
            &bored_block(&[("+z", [0.0, 0.0, 1.0])]),
            &[drill],
            3.175,
            &opts,
        );
        assert!(drilled.pass, "{} mm2: {}", drilled.value, drilled.detail);
    }
}
