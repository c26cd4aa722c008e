//! The pieces of a mold around a set of solids that must stay free of
//! tooling (the cavity, the cores, the inserts): the two halves split by a
//! stepped parting surface, the cores of declared undercut features, the
//! registration keys, and the side of each piece a mill cuts it from.
//!
//! With the pull along +z, the bottom half is every point of the block
//! below the parting surface with nothing of the kept solids below it
//! (`block ∩ {z < S} − sweep_up(X)`), so it leaves downwards by
//! construction; the top half is the rest of the block. The parting
//! surface `S` is the mold's plane, stepped to the height of any
//! silhouette edge of the kept solids (a horizontal edge between a face
//! that looks up and one that looks down) that lies off the plane, over a
//! rectangle around it: without the step a half would end in a knife edge
//! along the silhouette.

use super::solids::{sweep, Dir};
use super::types::MachiningSide;
use crate::geometry::{
    cuboid, cylinder_between, difference, intersection, union_all, Aabb, Axis, GeometryError, Mesh,
};
use nalgebra::{Point3, Vector3};
use std::collections::HashMap;

/// Heights closer than this are the same silhouette level, mm.
const LEVEL_TOLERANCE_MM: f64 = 1e-3;

/// A box solid.
pub fn box_mesh(b: &Aabb) -> Result<Mesh, GeometryError> {
    cuboid(b.min, b.max)
}

/// `a ∩ b`, `None` when it is empty.
pub fn intersect(a: &Mesh, b: &Mesh) -> Result<Option<Mesh>, GeometryError> {
    let (Some(ba), Some(bb)) = (a.aabb(), b.aabb()) else {
        return Ok(None);
    };
    if (0..3).any(|i| ba.min[i] >= bb.max[i] || bb.min[i] >= ba.max[i]) {
        return Ok(None);
    }
    empty_is_none(intersection(a, b))
}

/// `a − b`, `None` when nothing is left.
pub fn subtract(a: &Mesh, b: &Mesh) -> Result<Option<Mesh>, GeometryError> {
    empty_is_none(difference(a, b))
}

fn empty_is_none(r: Result<Mesh, GeometryError>) -> Result<Option<Mesh>, GeometryError> {
    match r {
        Ok(m) if m.signed_volume().abs() > 1e-9 => Ok(Some(m)),
        Ok(_) => Ok(None),
        Err(GeometryError::Boolean { reason, .. }) if reason.contains("empty") => Ok(None),
        Err(e) => Err(e),
    }
}

/// A rectangle of the parting surface at another height than the plane.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Smallest (x, y), mm.
    pub min: [f64; 2],
    /// Largest (x, y), mm.
    pub max: [f64; 2],
    /// Height of the parting surface over the rectangle, mm.
    pub z: f64,
}

impl Step {
    fn overlaps(&self, o: &Step) -> bool {
        (0..2).all(|i| self.min[i] < o.max[i] && o.min[i] < self.max[i])
    }
}

/// The steps of the parting surface for the kept solids `x`: one per
/// group of overlapping silhouette edges off the plane `plane_z`, grown
/// by `grow_mm`, clipped to the block. Steps of different heights that
/// would overlap keep the first (the one with the larger silhouette) and
/// report the other in `conflicts`.
pub fn steps(
    solids: &[&Mesh],
    plane_z: f64,
    grow_mm: f64,
    block: &Aabb,
) -> (Vec<Step>, Vec<String>) {
    let mut found: Vec<(Step, f64)> = Vec::new();
    for x in solids {
        silhouette_steps(x, plane_z, grow_mm, &mut found);
    }
    merge_steps(found, block)
}

fn silhouette_steps(x: &Mesh, plane_z: f64, grow_mm: f64, found: &mut Vec<(Step, f64)>) {
    let x = &super::solids::welded(x);
    let mut edges: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for (t, tri) in x.triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            edges.entry((a.min(b), a.max(b))).or_default().push(t);
        }
    }
    let nz = |t: usize| {
        let n = x.triangle_normal(t);
        n.z / n.norm().max(1e-300)
    };
    let mut keys: Vec<_> = edges.into_iter().collect();
    keys.sort_by_key(|(k, _)| *k);
    for ((a, b), ts) in keys {
        if ts.len() != 2 {
            continue;
        }
        let (na, nb) = (nz(ts[0]), nz(ts[1]));
        if !(na * nb < 0.0 && na.abs() > 1e-6 && nb.abs() > 1e-6) {
            continue;
        }
        let (p, q) = (x.vertices[a as usize], x.vertices[b as usize]);
        if (p.z - q.z).abs() > LEVEL_TOLERANCE_MM || (p.z - plane_z).abs() <= LEVEL_TOLERANCE_MM {
            continue;
        }
        let step = Step {
            min: [p.x.min(q.x) - grow_mm, p.y.min(q.y) - grow_mm],
            max: [p.x.max(q.x) + grow_mm, p.y.max(q.y) + grow_mm],
            z: 0.5 * (p.z + q.z),
        };
        found.push((step, (p - q).norm()));
    }
}

fn merge_steps(found: Vec<(Step, f64)>, block: &Aabb) -> (Vec<Step>, Vec<String>) {
    // Merge overlapping rectangles of one level until none overlap.
    let mut merged: Vec<(Step, f64)> = Vec::new();
    for (s, len) in found {
        let mut cur = (s, len);
        loop {
            let hit = merged.iter().position(|(m, _)| {
                (m.z - cur.0.z).abs() <= LEVEL_TOLERANCE_MM && m.overlaps(&cur.0)
            });
            match hit {
                Some(i) => {
                    let (m, l) = merged.swap_remove(i);
                    cur = (
                        Step {
                            min: [m.min[0].min(cur.0.min[0]), m.min[1].min(cur.0.min[1])],
                            max: [m.max[0].max(cur.0.max[0]), m.max[1].max(cur.0.max[1])],
                            z: m.z,
                        },
                        l + cur.1,
                    );
                }
                None => break,
            }
        }
        merged.push(cur);
    }
    merged.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.z.total_cmp(&b.0.z)));
    let mut kept: Vec<Step> = Vec::new();
    let mut conflicts = Vec::new();
    for (mut s, _) in merged {
        for i in 0..2 {
            s.min[i] = s.min[i].max(block.min[i]);
            s.max[i] = s.max[i].min(block.max[i]);
        }
        if s.min[0] >= s.max[0] || s.min[1] >= s.max[1] {
            continue;
        }
        if let Some(k) = kept.iter().find(|k| k.overlaps(&s)) {
            conflicts.push(format!(
                "a silhouette at z = {:.2} mm near ({:.1}, {:.1}) mm overlaps the step at z = {:.2} mm: left on that step",
                s.z,
                0.5 * (s.min[0] + s.max[0]),
                0.5 * (s.min[1] + s.max[1]),
                k.z
            ));
            continue;
        }
        kept.push(s);
    }
    (kept, conflicts)
}

/// The block below the stepped parting surface.
fn below_surface(block: &Aabb, plane_z: f64, steps: &[Step]) -> Result<Mesh, GeometryError> {
    let mut base = block_part(block, block.min.z, plane_z)?;
    let mut raise = Vec::new();
    let mut lower = Vec::new();
    for s in steps {
        // Rectangles that reach the block's side overshoot it when cut
        // (no coincident faces) and stay flush when added.
        let out = |v: f64, edge: f64, dir: f64| {
            if (v - edge).abs() < 1e-9 {
                edge + dir
            } else {
                v
            }
        };
        if s.z > plane_z {
            raise.push(cuboid(
                Point3::new(s.min[0], s.min[1], plane_z),
                Point3::new(s.max[0], s.max[1], s.z),
            )?);
        } else {
            lower.push(cuboid(
                Point3::new(
                    out(s.min[0], block.min.x, -1.0),
                    out(s.min[1], block.min.y, -1.0),
                    s.z,
                ),
                Point3::new(
                    out(s.max[0], block.max.x, 1.0),
                    out(s.max[1], block.max.y, 1.0),
                    plane_z + 1.0,
                ),
            )?);
        }
    }
    if !raise.is_empty() {
        raise.push(base);
        base = union_all(&raise)?;
    }
    if !lower.is_empty() {
        base = difference(&base, &union_all(&lower)?)?;
    }
    Ok(base)
}

fn block_part(block: &Aabb, z0: f64, z1: f64) -> Result<Mesh, GeometryError> {
    cuboid(
        Point3::new(block.min.x, block.min.y, z0),
        Point3::new(block.max.x, block.max.y, z1),
    )
}

/// A registration key: a round boss on the bottom half's parting face and
/// its pocket in the top half.
#[derive(Debug, Clone, PartialEq)]
pub struct Key {
    /// Centre on the parting face, mm.
    pub at: Point3<f64>,
    /// Diameter, mm.
    pub diameter_mm: f64,
    /// Height above the parting face, mm.
    pub height_mm: f64,
}

/// Keys at the four corners of the block's margin, on the plane (a corner
/// inside a step is left out).
pub fn corner_keys(
    block: &Aabb,
    margin: f64,
    plane_z: f64,
    steps: &[Step],
    diameter: f64,
    height: f64,
) -> Vec<Key> {
    let inset = 0.5 * margin;
    let mut keys = Vec::new();
    for (x, y) in [
        (block.min.x + inset, block.min.y + inset),
        (block.max.x - inset, block.min.y + inset),
        (block.max.x - inset, block.max.y - inset),
        (block.min.x + inset, block.max.y - inset),
    ] {
        let r = 0.5 * diameter;
        let clear = steps
            .iter()
            .all(|s| x + r < s.min[0] || x - r > s.max[0] || y + r < s.min[1] || y - r > s.max[1]);
        if clear {
            keys.push(Key {
                at: Point3::new(x, y, plane_z),
                diameter_mm: diameter,
                height_mm: height,
            });
        }
    }
    keys
}

/// The two halves around the cavity `cavity` and the `cores` (solids that
/// touch it): `(top, bottom)`, the bottom carrying the key bosses and the
/// top their pockets. Only differences and volume-overlapping unions are
/// used (the kernel keeps solids that merely touch as separate shells).
pub fn halves(
    block: &Aabb,
    cavity: &Mesh,
    cores: &[&Mesh],
    plane_z: f64,
    steps: &[Step],
    keys: &[Key],
) -> Result<(Mesh, Mesh), GeometryError> {
    let below = below_surface(block, plane_z, steps)?;
    let s_max = steps.iter().map(|s| s.z).fold(plane_z, f64::max);
    let up = Dir { axis: 2, sign: 1.0 };
    let low = |tri: &[Point3<f64>; 3]| tri.iter().any(|p| p.z < s_max);
    let dbg = std::env::var("MOLDS_DEBUG").is_ok();
    let shadow = sweep(cavity, up, block.max.z + 1.0, low)?;
    if dbg {
        eprintln!("  shadow ok {}", dup_edges(&shadow));
    }
    let mut bottom = difference(&below, &shadow)?;
    if dbg {
        eprintln!("  bottom ok {}", dup_edges(&bottom));
    }
    for core in cores {
        let sc = sweep(core, up, block.max.z + 1.0, low)?;
        if dbg {
            eprintln!("  core shadow ok {}", dup_edges(&sc));
        }
        if let Some(b) = subtract(&bottom, &sc)? {
            bottom = b;
        }
        if dbg {
            eprintln!("  bottom-core ok {}", dup_edges(&bottom));
        }
    }
    if !keys.is_empty() {
        let mut bosses = vec![bottom];
        for k in keys {
            // The boss reaches a millimetre down into the half it stands
            // on, so the union overlaps instead of touching.
            bosses.push(cylinder_between(
                Axis::Z,
                k.at,
                0.5 * k.diameter_mm,
                k.at.z - 1.0,
                k.at.z + k.height_mm,
            )?);
        }
        bottom = union_all(&bosses)?;
    }
    // The top half: the block less the cavity and cores (each reaching a
    // millimetre past the block where it ends on a block face, so those
    // cuts overshoot), less the bottom half.
    let grown = |m: &Mesh| -> Result<Mesh, GeometryError> { overshoot(m, block) };
    let mut top = difference(
        &block_part(block, block.min.z, block.max.z)?,
        &grown(cavity)?,
    )?;
    if dbg {
        eprintln!("  top-cavity {}", dup_edges(&top));
    }
    for core in cores {
        // A core lies against the cavity face to face; cutting it exactly
        // leaves the kernel a zero-width seam, so the cut is the core grown
        // by a millionth about its centre (well under a micrometre).
        top = difference(&top, &inflated(&grown(core)?, 1e-6))?;
        if dbg {
            eprintln!("  top-core {}", dup_edges(&top));
        }
    }
    top = difference(&top, &bottom)?;
    if dbg {
        eprintln!("  top-bottom {}", dup_edges(&top));
    }
    Ok((top, bottom))
}

/// The undercut volume of the kept solid `c` inside `region` with respect
/// to the halves' pull (z): points of the region not in `c` with `c` both
/// above and below them.
pub fn undercut_volume(c: &Mesh, region: &Aabb) -> Result<Option<Mesh>, GeometryError> {
    let rbox = box_mesh(region)?;
    let Some(inside) = intersect(c, &rbox)? else {
        return Ok(None);
    };
    let dbg = std::env::var("MOLDS_DEBUG").is_ok();
    if dbg {
        eprintln!("  inside {} tris", inside.triangles.len());
    }
    let down = sweep(
        &inside,
        Dir {
            axis: 2,
            sign: -1.0,
        },
        region.min.z - 1.0,
        |_| true,
    )?;
    if dbg {
        eprintln!("  down ok");
    }
    let up = sweep(
        &inside,
        Dir { axis: 2, sign: 1.0 },
        region.max.z + 1.0,
        |_| true,
    )?;
    if dbg {
        eprintln!("  up ok");
        let _ = std::fs::write("/tmp/inside.stl", crate::export::stl_bytes(&inside));
        let _ = std::fs::write("/tmp/down.stl", crate::export::stl_bytes(&down));
        let _ = std::fs::write("/tmp/up.stl", crate::export::stl_bytes(&up));
    }
    let Some(a) = intersect(&rbox, &down)? else {
        return Ok(None);
    };
    let Some(b) = intersect(&a, &up)? else {
        return Ok(None);
    };
    subtract(&b, c)
}

/// A core: the undercut volume `u` swept along `d` to the block face,
/// less the kept solid; and the volume of the kept solid its path cuts
/// (0 when it pulls free).
pub fn core_along(
    u: &Mesh,
    c: &Mesh,
    d: Dir,
    block: &Aabb,
) -> Result<Option<(Mesh, f64)>, GeometryError> {
    let face = if d.sign > 0.0 {
        block.max[d.axis]
    } else {
        block.min[d.axis]
    };
    let swept = sweep(u, d, face, |_| true)?;
    let Some(inside) = intersect(&swept, &box_mesh(block)?)? else {
        return Ok(None);
    };
    let Some(core) = subtract(&inside, c)? else {
        return Ok(None);
    };
    let blocked = (inside.signed_volume() - core.signed_volume()).max(0.0);
    Ok(Some((core, blocked)))
}

/// Splits `m` by the plane `axis = at`: (below, above).
pub fn split(
    m: &Mesh,
    axis: usize,
    at: f64,
) -> Result<(Option<Mesh>, Option<Mesh>), GeometryError> {
    let b = m.aabb().expect("a solid has a box");
    let mut lo = Aabb {
        min: b.min.map(|v| v - 1.0),
        max: b.max.map(|v| v + 1.0),
    };
    let mut hi = lo;
    lo.max[axis] = at;
    hi.min[axis] = at;
    if lo.max[axis] <= lo.min[axis] || hi.max[axis] <= hi.min[axis] {
        return Ok((None, Some(m.clone())));
    }
    Ok((
        intersect(m, &box_mesh(&lo)?)?,
        intersect(m, &box_mesh(&hi)?)?,
    ))
}

/// The side a 3-axis mill cuts `mesh` from: the first of the candidate
/// up directions (preferred first, then ±z, ±x, ±y) from which every face
/// is either seen (a ray from it along `up` leaves the piece) or lies on
/// the stock's bottom. `Err` names the area no side sees.
pub fn machining_side(mesh: &Mesh, preferred: Dir) -> Result<MachiningSide, String> {
    let mut candidates = vec![preferred];
    for axis in [2usize, 0, 1] {
        for sign in [1.0, -1.0] {
            let d = Dir { axis, sign };
            if d != preferred {
                candidates.push(d);
            }
        }
    }
    let bb = mesh.aabb().expect("a piece is not empty");
    let mut least = f64::INFINITY;
    for d in candidates {
        let up = d.vector();
        let bottom = if d.sign > 0.0 {
            bb.min[d.axis]
        } else {
            bb.max[d.axis]
        };
        let mut hidden = 0.0;
        for t in 0..mesh.triangles.len() {
            let n = mesh.triangle_normal(t);
            let area = 0.5 * n.norm();
            if area < 1e-12 {
                continue;
            }
            let n = n / (2.0 * area);
            let tri = mesh.triangle_points(t);
            let c = Point3::from((tri[0].coords + tri[1].coords + tri[2].coords) / 3.0);
            let on_bottom = n.dot(&up) < -1.0 + 1e-9 && (c[d.axis] - bottom).abs() < 1e-6;
            if on_bottom {
                continue;
            }
            let seen = n.dot(&up) >= -1e-9 && {
                let o = c + n * 1e-5;
                super::solids::first_hit(mesh, &o, &up).is_none()
            };
            if !seen {
                hidden += area;
            }
        }
        if hidden <= 1e-6 {
            return Ok(MachiningSide {
                face: d.label(),
                up: up.into(),
            });
        }
        least = least.min(hidden);
    }
    Err(format!(
        "no single side sees every face: at least {least:.1} mm2 is hidden from each of the six"
    ))
}

/// The unit vector of a direction as an array.
pub fn dir_array(d: Dir) -> [f64; 3] {
    let v: Vector3<f64> = d.vector();
    v.into()
}

/// Edges shared by more than two triangles once vertices at one position
/// are one (what the kernel rejects), for diagnostics.
pub fn dup_edges(m: &Mesh) -> usize {
    let mut id: HashMap<(u64, u64, u64), u32> = HashMap::new();
    let map: Vec<u32> = m
        .vertices
        .iter()
        .map(|p| {
            let n = id.len() as u32;
            *id.entry((p.x.to_bits(), p.y.to_bits(), p.z.to_bits()))
                .or_insert(n)
        })
        .collect();
    let mut count: HashMap<(u32, u32), u32> = HashMap::new();
    for t in &m.triangles {
        for k in 0..3 {
            let (a, b) = (map[t[k] as usize], map[t[(k + 1) % 3] as usize]);
            *count.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    count.values().filter(|&&c| c > 2).count()
}

/// `m` with every face that lies on a face of `block` pushed a millimetre
/// outwards (its vertices moved off the block face), so a cut by it
/// overshoots the block instead of ending flush with it.
pub fn overshoot(m: &Mesh, block: &Aabb) -> Result<Mesh, GeometryError> {
    let mut out = m.clone();
    for p in &mut out.vertices {
        for i in 0..3 {
            if (p[i] - block.min[i]).abs() < 1e-9 {
                p[i] = block.min[i] - 1.0;
            } else if (p[i] - block.max[i]).abs() < 1e-9 {
                p[i] = block.max[i] + 1.0;
            }
        }
    }
    Ok(out)
}

/// `m` scaled by `1 + rel` about its bounding-box centre.
pub fn inflated(m: &Mesh, rel: f64) -> Mesh {
    let c = m.aabb().map_or(Point3::origin(), |b| b.center());
    Mesh::new(
        m.vertices
            .iter()
            .map(|p| c + (p - c) * (1.0 + rel))
            .collect(),
        m.triangles.clone(),
    )
}
