//! The cavity a shot fills: the part with its drilled holes filled (they
//! are drilled after casting), scaled for shrinkage, plus the pour sprue
//! and the vents found from the cavity's local high points.

use super::solids::{contains, first_hit, Columns};
use super::types::{Opening, PostOperation};
use crate::geometry::{cylinder_between, union_all, Aabb, Axis, GeometryError, Mesh};
use crate::parts::{FeatureKind, Part};
use nalgebra::{Point3, Vector3};

/// How far a hole filler's radius stays inside its feature region, mm: the
/// region is drawn a little larger than the hole, so a filler of the
/// region's radius less this covers the hole and overlaps the material
/// around it without reaching past the region.
const FILLER_INSET_MM: f64 = 0.1;
/// How far inside a region end the probes of a filler start, mm.
const PROBE_MM: f64 = 0.25;

/// The part with its drilled holes filled, and the drilling operations.
pub fn filled_part(part: &Part) -> Result<(Mesh, Vec<PostOperation>), GeometryError> {
    let mut fillers = Vec::new();
    let mut ops = Vec::new();
    for f in part
        .features
        .iter()
        .filter(|f| f.kind == FeatureKind::Drilled)
    {
        let Some(axis) = f.axis else { continue };
        if let Some((filler, op)) = hole_filler(&part.mesh, &f.name, &f.region, axis)? {
            fillers.push(filler);
            ops.push(op);
        }
    }
    if fillers.is_empty() {
        return Ok((part.mesh.clone(), ops));
    }
    let mut all = vec![part.mesh.clone()];
    all.extend(fillers);
    Ok((union_all(&all)?, ops))
}

/// A cylinder that fills the drilled hole of a feature region: across the
/// axis the region's radius less [`FILLER_INSET_MM`]; along it from the
/// part's face at an open end (found by a ray from a probe beside the hole)
/// to the region end where the probe is in material.
fn hole_filler(
    mesh: &Mesh,
    name: &str,
    region: &Aabb,
    axis: Axis,
) -> Result<Option<(Mesh, PostOperation)>, GeometryError> {
    let a = axis.index();
    let (u, v) = ((a + 1) % 3, (a + 2) % 3);
    let c = region.center();
    let r_region = 0.5 * region.size()[u].min(region.size()[v]);
    let r = r_region - FILLER_INSET_MM;
    if r <= 0.0 {
        return Ok(None);
    }
    // Probes beside the hole (in the material around it) near each end.
    let beside = |w: f64| {
        let mut p = c;
        p[a] = w;
        p[u] += r_region - 0.5 * FILLER_INSET_MM;
        p
    };
    let mut ends = [region.min[a], region.max[a]];
    let mut mouths = Vec::new();
    for (k, inward) in [(0usize, 1.0), (1, -1.0)] {
        let probe = beside(ends[k] + inward * PROBE_MM);
        if contains(mesh, &probe) {
            continue; // buried end: the filler runs into material
        }
        let mut dir = Vector3::zeros();
        dir[a] = inward;
        match first_hit(mesh, &probe, &dir) {
            Some((t, _)) if t < region.size()[a] => {
                ends[k] += inward * (PROBE_MM + t);
                mouths.push(k);
            }
            _ => return Ok(None), // no material beside it: not a hole in this part
        }
    }
    if ends[1] - ends[0] <= 1e-6 || mouths.is_empty() {
        return Ok(None);
    }
    let filler = cylinder_between(axis, c, r, ends[0], ends[1])?;
    let mouth = mouths[0];
    let mut mouth_mm = c;
    mouth_mm[a] = ends[mouth];
    let mut axis_v = [0.0; 3];
    axis_v[a] = if mouth == 0 { 1.0 } else { -1.0 };
    Ok(Some((
        filler,
        PostOperation {
            operation: "drill".into(),
            feature: name.to_string(),
            axis: axis_v,
            mouth_mm: mouth_mm.coords.into(),
            // The region is the hole grown by the parts stage's margin; the
            // drill is the filler's diameter to within that margin.
            diameter_mm: 2.0 * r,
            depth_mm: ends[1] - ends[0],
        },
    )))
}

/// `mesh` scaled by `k` about the origin (the U-joint centre).
pub fn scaled(mesh: &Mesh, k: f64) -> Mesh {
    Mesh::new(
        mesh.vertices
            .iter()
            .map(|p| Point3::from(p.coords * k))
            .collect(),
        mesh.triangles.clone(),
    )
}

/// An Aabb scaled by `k` about the origin.
pub fn scaled_box(b: &Aabb, k: f64) -> Aabb {
    Aabb {
        min: Point3::from(b.min.coords * k),
        max: Point3::from(b.max.coords * k),
    }
}

/// A local high point of a cavity: where air collects as the cavity fills
/// from below.
#[derive(Debug, Clone, PartialEq)]
pub struct HighPoint {
    /// The point on the cavity's ceiling, mm.
    pub at: Point3<f64>,
    /// Radius of the flat (within the grid) ceiling around it, mm: an
    /// opening up to this radius stands on the ceiling.
    pub room_mm: f64,
    /// Height above the level where its air pocket joins a higher one
    /// (infinite for the highest point), mm.
    pub persistence_mm: f64,
}

/// The local high points of a closed cavity, highest first. The cavity is
/// cut into vertical column intervals; sweeping a level down from the top,
/// an interval whose top appears with no wet neighbour above the level
/// starts a new air pocket; two pockets merge where their intervals
/// overlap. A pocket that stands more than `min_depth_mm` above its merge
/// level traps air: it is a high point.
pub fn high_points(cavity: &Mesh, cell: f64, min_depth_mm: f64) -> Vec<HighPoint> {
    let cols = Columns::of(cavity, cell);
    // Every interval, with its column.
    let mut ids: Vec<(usize, [f64; 2])> = Vec::new();
    let mut first = vec![0usize; cols.intervals.len() + 1];
    for (k, iv) in cols.intervals.iter().enumerate() {
        first[k] = ids.len();
        ids.extend(iv.iter().map(|&i| (k, i)));
    }
    first[cols.intervals.len()] = ids.len();
    // Edges between overlapping intervals of 4-neighbour columns, at the
    // level they connect (the lower of the two tops).
    let (nx, ny) = (cols.nx, cols.ny);
    let mut edges: Vec<(f64, usize, usize)> = Vec::new();
    for k in 0..cols.intervals.len() {
        let (i, j) = (k % nx, k / nx);
        let mut neighbours = Vec::new();
        if i + 1 < nx {
            neighbours.push(k + 1);
        }
        if j + 1 < ny {
            neighbours.push(k + nx);
        }
        for q in neighbours {
            for a in first[k]..first[k + 1] {
                for b in first[q]..first[q + 1] {
                    let (ia, ib) = (ids[a].1, ids[b].1);
                    if ia[0].max(ib[0]) < ia[1].min(ib[1]) {
                        edges.push((ia[1].min(ib[1]), a, b));
                    }
                }
            }
        }
    }
    edges.sort_by(|p, q| q.0.total_cmp(&p.0));
    // Components: the top of each and its highest interval.
    let mut parent: Vec<usize> = (0..ids.len()).collect();
    fn find(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    let mut deaths: Vec<(usize, f64)> = Vec::new();
    for &(level, a, b) in &edges {
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        if ra == rb {
            continue;
        }
        // The lower-topped root dies at this level (ties: the larger index).
        let key = |r: usize| (ids[r].1[1], std::cmp::Reverse(r));
        let (keep, die) = if key(ra) >= key(rb) {
            (ra, rb)
        } else {
            (rb, ra)
        };
        deaths.push((die, ids[die].1[1] - level));
        parent[die] = keep;
    }
    let mut roots: Vec<(usize, f64)> = deaths
        .into_iter()
        .filter(|&(_, p)| p > min_depth_mm)
        .collect();
    for r in 0..ids.len() {
        if find(&mut parent, r) == r {
            roots.push((r, f64::INFINITY));
        }
    }
    let mut out: Vec<HighPoint> = roots
        .into_iter()
        .map(|(r, persistence)| {
            let top = ids[r].1[1];
            let (k, room) = flat_centre(&cols, &ids, &first, r, top, cell);
            let (x, y) = cols.center(k);
            HighPoint {
                at: Point3::new(x, y, top),
                room_mm: room,
                persistence_mm: persistence,
            }
        })
        .collect();
    out.sort_by(|a, b| b.at.z.total_cmp(&a.at.z).then(a.at.x.total_cmp(&b.at.x)));
    out
}

/// The column of the flat ceiling around interval `r` (columns whose
/// interval top is within a cell of `top` and connected to it) farthest
/// from the flat's edge, and that distance, mm.
fn flat_centre(
    cols: &Columns,
    ids: &[(usize, [f64; 2])],
    first: &[usize],
    r: usize,
    top: f64,
    cell: f64,
) -> (usize, f64) {
    let (nx, ny) = (cols.nx, cols.ny);
    let on_flat = |k: usize| {
        (first[k]..first[k + 1]).any(|a| (ids[a].1[1] - top).abs() <= cell && ids[a].1[0] < top)
    };
    // Flood the flat from the interval's column.
    let start = ids[r].0;
    let mut seen = std::collections::HashMap::new();
    let mut stack = vec![start];
    seen.insert(start, ());
    let mut flat = Vec::new();
    while let Some(k) = stack.pop() {
        flat.push(k);
        let (i, j) = (k % nx, k / nx);
        let mut nb = Vec::new();
        if i > 0 {
            nb.push(k - 1);
        }
        if i + 1 < nx {
            nb.push(k + 1);
        }
        if j > 0 {
            nb.push(k - nx);
        }
        if j + 1 < ny {
            nb.push(k + nx);
        }
        for q in nb {
            if !seen.contains_key(&q) && on_flat(q) {
                seen.insert(q, ());
                stack.push(q);
            }
        }
    }
    // Distance (in cells, 4-neighbour) from each flat cell to the nearest
    // cell off the flat, by breadth-first layers.
    let inside: std::collections::HashSet<usize> = flat.iter().copied().collect();
    let mut dist: std::collections::HashMap<usize, usize> = std::collections::HashMap::new();
    let mut layer: Vec<usize> = flat
        .iter()
        .copied()
        .filter(|&k| {
            let (i, j) = (k % nx, k / nx);
            i == 0
                || j == 0
                || i + 1 == nx
                || j + 1 == ny
                || [k - 1, k + 1, k - nx, k + nx]
                    .iter()
                    .any(|q| !inside.contains(q))
        })
        .collect();
    let mut d = 1;
    while !layer.is_empty() {
        let mut next = Vec::new();
        for &k in &layer {
            if dist.contains_key(&k) {
                continue;
            }
            dist.insert(k, d);
        }
        for &k in &layer {
            for q in [k.wrapping_sub(1), k + 1, k.wrapping_sub(nx), k + nx] {
                if inside.contains(&q) && !dist.contains_key(&q) {
                    next.push(q);
                }
            }
        }
        next.sort_unstable();
        next.dedup();
        layer = next;
        d += 1;
    }
    let (k, dd) = flat
        .iter()
        .map(|&k| (k, *dist.get(&k).unwrap_or(&1)))
        .max_by(|a, b| a.1.cmp(&b.1).then(b.0.cmp(&a.0)))
        .unwrap_or((start, 1));
    // A cell counted 1 touches the edge: its centre is half a cell in.
    (k, (dd as f64 - 0.5) * cell)
}

/// The sprue (at the highest point) and vents (at the others) as openings
/// to the block top at `top_z`, and their solids. An opening's diameter is
/// `wanted_mm` or, where the flat ceiling is narrower, the flat's width.
pub fn openings(
    points: &[HighPoint],
    top_z: f64,
    sprue_mm: f64,
    vent_mm: f64,
    overlap_mm: f64,
) -> Result<(Opening, Vec<Opening>, Vec<Mesh>), GeometryError> {
    let mut solids = Vec::new();
    let mut made = Vec::new();
    for (k, hp) in points.iter().enumerate() {
        let wanted = if k == 0 { sprue_mm } else { vent_mm };
        let d = wanted.min(2.0 * hp.room_mm).max(0.5);
        let bottom = hp.at.z - overlap_mm;
        solids.push(cylinder_between(Axis::Z, hp.at, 0.5 * d, bottom, top_z)?);
        made.push(Opening {
            name: if k == 0 {
                "sprue".into()
            } else {
                format!("vent_{k}")
            },
            at_mm: hp.at.coords.into(),
            diameter_mm: d,
            length_mm: top_z - hp.at.z,
        });
    }
    let mut it = made.into_iter();
    let sprue = it.next().ok_or(GeometryError::Boolean {
        op: "openings",
        reason: "the cavity has no high point".into(),
    })?;
    Ok((sprue, it.collect(), solids))
}
