//! Slivers of board: where a box region of the molds stage has a side
//! face that passes closer to a solid taken out of the board (the cavity,
//! a core, an opening, in stage 2 an insert or the cross) than the mold
//! cutter, the board left between the two is a fin the cutter cannot leave
//! and the board would not survive. One rule for every such box: the face
//! moves by what the thinnest board there lacks of a cutter, out of the
//! box when the box carries board a piece must form, into it when the box
//! is only a path. The move is a slab over the span of the face where the
//! board is thin (full height), made only where the board it moves still
//! leaves the cast part with the piece that then holds it; a sliver that no
//! such slab clears is left for the wall check to report.
//!
//! - A step of the parting surface (board the top half takes below the
//!   plane, or the bottom half above it) widens out of its face
//!   ([`widening_slabs`]): the half gets a wall the cutter can leave, the
//!   other half a step face it can mill (a core pin 0.36 mm inside a
//!   bracket's step; a bracket pad's end 0.5 mm inside its step). It never
//!   moves in: that would hand the step's own board to the other half.
//! - A side piece's run-out, the path it leaves the block along, steps
//!   back from a solid it passes ([`run_out_slabs`]): the halves get a
//!   cutter of board there (casing 2's rounded body edge, 0.01 mm past the
//!   run-out's end), through the piece's run-outs stacked on it (the half
//!   lifts the whole column before the side piece leaves). Where another
//!   of the piece's run-outs lies against the face, what is beyond is the
//!   piece's own path, not board: the slab stops short of those heights
//!   (the yoke's run-out beside the one over casing 1's lug, whose disc it
//!   meets edge-on: the bottom gets a cutter of board below the plane, the
//!   side piece keeps its board above it).
//!
//! The thickness is measured as the wall check measures it: across the
//! face, along its normal, on a grid of rays over the face.

use crate::checks::raycast::TriangleSoup;
use crate::geometry::Aabb;
use nalgebra::{Point3, Vector3};

/// Spacing of the rays over a face, mm (the machinability grid's cell).
const RAY_SPACING_MM: f64 = 0.2;
/// Board thinner than this is a face meeting a solid flush, not a sliver,
/// mm (a micrometre: the kernel's rounding, and the faces the parts stage
/// sets a hair apart).
const FLUSH_MM: f64 = 1e-3;
/// What a widened wall gets over a cutter, mm (so it is never a rounding
/// short of one).
const WIDEN_MARGIN_MM: f64 = 0.01;
/// How far a slab reaches back into the step it grows from, mm: the two
/// overlap instead of meeting flush, and two slabs at a corner overlap
/// there instead of touching along an edge (a union that is no manifold).
const OVERLAP_MM: f64 = 0.01;
/// Most slabs one face grows (each can bring the next solid within a
/// cutter of its face).
const MAX_MOVES: usize = 8;
/// Halvings that find where a slab ends along its face, to
/// [`RAY_SPACING_MM`] / 2^30.
const BISECTIONS: usize = 30;
/// Furthest a slab's end moves onto a facet corner, mm.
const SNAP_MM: f64 = 1e-6;
/// Spacing of the points a slab's sweep is tested from, mm.
const SWEEP_SPACING_MM: f64 = 0.4;
/// How far inside a slab's faces its sweep's outermost points lie, mm.
const SWEEP_INSET_MM: f64 = 1e-4;

/// One face of a box: the axis it is normal to and the side (+1: the
/// `max` face, -1: the `min` face).
#[derive(Debug, Clone, Copy)]
pub(super) struct BoxFace {
    pub axis: usize,
    pub side: f64,
}

/// The faces of a box normal to x and y: the ones across which the wall
/// check measures a half's board (the halves are milled along z).
pub(super) const SIDE_FACES: [BoxFace; 4] = [
    BoxFace {
        axis: 0,
        side: -1.0,
    },
    BoxFace { axis: 0, side: 1.0 },
    BoxFace {
        axis: 1,
        side: -1.0,
    },
    BoxFace { axis: 1, side: 1.0 },
];

/// The pull of the half that holds the board at a point (the parting
/// surface decides which).
pub(super) type HalfPull<'a> = &'a dyn Fn(&Point3<f64>) -> Vector3<f64>;

/// What a step's faces are cleared against.
pub(super) struct Clearance<'a> {
    /// The solids taken out of the board.
    pub taken: &'a TriangleSoup,
    /// The thinnest wall the mold cutter leaves, mm.
    pub cutter_mm: f64,
    /// The block: no slab reaches past it.
    pub block: &'a Aabb,
}

/// What a ray from a point of a face meets.
enum Run {
    /// The point lies inside a taken solid: no board there.
    Inside,
    /// Board all the way: no solid is met.
    Clear,
    /// Board for this length, then a solid.
    Board(f64),
}

/// How far the board runs from `origin` along `dir`.
fn run(taken: &TriangleSoup, origin: &Point3<f64>, dir: &Vector3<f64>) -> Run {
    match taken.first_hit(origin, dir, 0.0, |_| true) {
        None => Run::Clear,
        // A facet met from behind: the ray started inside the solid.
        Some((_, t)) if taken.normal[t].dot(dir) >= 0.0 => Run::Inside,
        Some((s, _)) => Run::Board(s),
    }
}

fn face_at(b: &Aabb, face: BoxFace) -> f64 {
    if face.side > 0.0 {
        b.max[face.axis]
    } else {
        b.min[face.axis]
    }
}

/// The points of `face` of `b` a ray starts from: the centres of a grid
/// over its span (clipped to the block).
fn face_points(b: &Aabb, face: BoxFace, block: &Aabb) -> Vec<Point3<f64>> {
    let a = face.axis;
    let others: Vec<usize> = (0..3).filter(|&i| i != a).collect();
    let spans: Vec<(f64, f64, usize)> = others
        .iter()
        .map(|&i| {
            let (lo, hi) = (b.min[i].max(block.min[i]), b.max[i].min(block.max[i]));
            let n = ((hi - lo) / RAY_SPACING_MM).ceil().max(1.0) as usize;
            (lo, hi, n)
        })
        .collect();
    let (u, v) = (spans[0], spans[1]);
    if u.1 <= u.0 || v.1 <= v.0 {
        return Vec::new();
    }
    let centre =
        |(lo, hi, n): (f64, f64, usize), k: usize| lo + (hi - lo) * (k as f64 + 0.5) / n as f64;
    let mut out = Vec::with_capacity(u.2 * v.2);
    for i in 0..u.2 {
        for j in 0..v.2 {
            let mut p = Point3::origin();
            p[a] = face_at(b, face);
            p[others[0]] = centre(u, i);
            p[others[1]] = centre(v, j);
            out.push(p);
        }
    }
    out
}

/// A face's thin board, measured from its points along `sign` × its axis
/// (−1: into the box, +1: out of it): the points whose board runs less
/// than `depth` before a taken solid (more than a flush hair), the
/// thinnest such run, and the test itself (for where the thin span ends);
/// `None` when no point is thin.
#[allow(clippy::type_complexity)]
fn thin_board<'a>(
    from: &Aabb,
    face: BoxFace,
    sign: f64,
    depth: f64,
    c: &'a Clearance,
) -> Option<(
    Vec<(Point3<f64>, f64)>,
    f64,
    impl Fn(&Point3<f64>) -> Option<f64> + 'a,
)> {
    let mut dir = Vector3::zeros();
    dir[face.axis] = sign;
    let board = move |p: &Point3<f64>| match run(c.taken, p, &dir) {
        Run::Board(s) if s < depth => Some(s),
        _ => None,
    };
    let thin: Vec<(Point3<f64>, f64)> = face_points(from, face, c.block)
        .into_iter()
        .filter_map(|p| board(&p).filter(|&s| s > FLUSH_MM).map(|s| (p, s)))
        .collect();
    let thinnest = thin.iter().map(|t| t.1).fold(f64::INFINITY, f64::min);
    thinnest.is_finite().then_some((thin, thinnest, board))
}

/// The slab one move of `face` of `from` adds, or `None` when the face
/// leaves no sliver: out by what the thinnest board behind it lacks of a
/// cutter, over the span along the other horizontal axis where the board
/// is thin and over the face's whole height. `far_face`: the coordinate of
/// the step's opposite face (its board ends there).
fn slab(from: &Aabb, face: BoxFace, far_face: f64, c: &Clearance) -> Option<Aabb> {
    let (a, o) = (face.axis, 1 - face.axis);
    let at = face_at(from, face);
    let depth = (at - far_face).abs().min(c.cutter_mm);
    let (thin, thinnest, board) = thin_board(from, face, -face.side, depth, c)?;
    // The slab's ends: where any board at all is left within a cutter (a
    // sliver tapers to nothing at a tangent).
    let (lo, hi) = thin_span(&thin, o, (from.min[o], from.max[o]), |p| board(p).is_some());
    let corners = corner_coordinates(c.taken, o);
    let mut s = *from;
    s.min[o] = snapped(lo, &corners).max(from.min[o]);
    s.max[o] = snapped(hi, &corners).min(from.max[o]);
    let to = at + face.side * (WIDEN_MARGIN_MM + c.cutter_mm - thinnest);
    let back = at - face.side * OVERLAP_MM;
    s.min[a] = back.min(to).max(c.block.min[a]);
    s.max[a] = back.max(to).min(c.block.max[a]);
    (s.max[a] - s.min[a] > OVERLAP_MM + FLUSH_MM).then_some(s)
}

/// The span along axis `o` of a face's thin rays, each end found between
/// the outermost thin ray and the next one out (or the face's edge) to a
/// hair, where the board stops being thin: so a slab ends where its sliver
/// does (at a solid's face or tangent) and leaves none of it beside its
/// ends.
fn thin_span(
    thin: &[(Point3<f64>, f64)],
    o: usize,
    edges: (f64, f64),
    is_thin: impl Fn(&Point3<f64>) -> bool,
) -> (f64, f64) {
    let end = |t: Option<&(Point3<f64>, f64)>, edge: f64| {
        let Some((p, _)) = t else {
            return edge;
        };
        let step = if edge < p[o] {
            -RAY_SPACING_MM
        } else {
            RAY_SPACING_MM
        };
        let mut probe = *p;
        probe[o] = p[o] + step;
        if (probe[o] - edge) * step.signum() >= 0.0 || is_thin(&probe) {
            return edge;
        }
        let (mut thin_at, mut clear_at) = (p[o], probe[o]);
        for _ in 0..BISECTIONS {
            probe[o] = 0.5 * (thin_at + clear_at);
            if is_thin(&probe) {
                thin_at = probe[o];
            } else {
                clear_at = probe[o];
            }
        }
        clear_at
    };
    let first = thin.iter().min_by(|a, b| a.0[o].total_cmp(&b.0[o]));
    let last = thin.iter().max_by(|a, b| a.0[o].total_cmp(&b.0[o]));
    (end(first, edges.0), end(last, edges.1))
}

/// The coordinates along axis `o` of the corners of `taken`'s facets,
/// sorted.
fn corner_coordinates(taken: &TriangleSoup, o: usize) -> Vec<f64> {
    let mut v: Vec<f64> = (0..taken.len())
        .flat_map(|t| taken.triangle_vertices(t))
        .map(|p| p[o])
        .collect();
    v.sort_by(f64::total_cmp);
    v
}

/// `x` moved onto the nearest of `corners` within [`SNAP_MM`]: a slab end
/// found by halving lies a hair off the face it found, and a hair of board
/// is a sliver of its own.
fn snapped(x: f64, corners: &[f64]) -> f64 {
    let i = corners.partition_point(|&c| c < x);
    [i.checked_sub(1), Some(i)]
        .into_iter()
        .flatten()
        .filter_map(|k| corners.get(k))
        .filter(|&&c| (c - x).abs() <= SNAP_MM)
        .min_by(|a, b| (*a - x).abs().total_cmp(&(*b - x).abs()))
        .copied()
        .unwrap_or(x)
}

/// Whether the board of `slab` (what of it no solid takes) leaves along
/// `pull` (of the piece that holds each point) without running into a
/// taken solid, tested from a grid of points
/// from face to face (a hair inside, so a slab that overlaps a solid by a
/// hair is tested there too).
fn sweeps_clear(slab: &Aabb, pull: impl Fn(&Point3<f64>) -> Vector3<f64>, c: &Clearance) -> bool {
    let n: Vec<usize> = (0..3)
        .map(|i| {
            ((slab.max[i] - slab.min[i]) / SWEEP_SPACING_MM)
                .ceil()
                .max(1.0) as usize
        })
        .collect();
    let at = |i: usize, k: usize| {
        let (lo, hi) = (slab.min[i] + SWEEP_INSET_MM, slab.max[i] - SWEEP_INSET_MM);
        lo + (hi - lo) * k as f64 / n[i] as f64
    };
    (0..=n[0]).all(|i| {
        (0..=n[1]).all(|j| {
            (0..=n[2]).all(|k| {
                let p = Point3::new(at(0, i), at(1, j), at(2, k));
                !matches!(run(c.taken, &p, &pull(&p)), Run::Board(_))
            })
        })
    })
}

/// The slabs that widen the board behind `step`'s side faces to a cutter
/// (see the module docs), for the half that owns the step and leaves along
/// `pull`.
pub(super) fn widening_slabs(step: &Aabb, c: &Clearance, pull: &Vector3<f64>) -> Vec<Aabb> {
    let mut out = Vec::new();
    for face in SIDE_FACES {
        let opposite = BoxFace {
            side: -face.side,
            ..face
        };
        let far_face = face_at(step, opposite);
        let mut from = *step;
        for _ in 0..MAX_MOVES {
            let Some(s) = slab(&from, face, far_face, c).filter(|s| sweeps_clear(s, |_| *pull, c))
            else {
                break;
            };
            out.push(s);
            from = s;
        }
    }
    out
}

/// The slabs a side piece's run-out gives up to the halves: where a face
/// of `run_out` (across the pull, `faces`) passes a solid beyond it closer
/// than a cutter, the run-out steps back by what the board there lacks of
/// a cutter, over the span where it is thin and a cutter more each side
/// (a rounded edge's board is measured across its facets, aslant). The
/// run-out is only the path the piece leaves the block along, not board it
/// must form, so the halves may hold that board instead, where the half
/// that holds a point of it (`half_pull`: that half's pull) leaves the
/// cast part with it. Each slab runs up and down through the boxes of
/// `stack` (the piece's other run-outs) on its footprint, so the half lifts its
/// whole column with no run-out left over it.
pub(super) fn run_out_slabs(
    run_out: &Aabb,
    faces: &[BoxFace],
    c: &Clearance,
    half_pull: HalfPull,
    stack: &[Aabb],
) -> Vec<Aabb> {
    let mut out = Vec::new();
    for &face in faces {
        // Each step back can bring the next solid within a cutter of the
        // new face; the face's slabs are kept only if all of them leave.
        let (mut from, mut slabs) = (*run_out, Vec::new());
        let cleared = (0..MAX_MOVES).try_for_each(|_| {
            let Some(mut s) = step_back(&from, face, c, stack) else {
                return Err(true);
            };
            // The next move measures the moved face only, over the heights
            // this one moved it.
            (from.min.z, from.max.z) = (s.min.z, s.max.z);
            stacked_through(&mut s, stack);
            if !sweeps_clear(&s, half_pull, c) {
                return Err(false);
            }
            let a = face.axis;
            let o = 1 - a;
            (from.min[o], from.max[o]) = (s.min[o], s.max[o]);
            if face.side > 0.0 {
                from.max[a] = s.min[a];
            } else {
                from.min[a] = s.max[a];
            }
            slabs.push(s);
            Ok(())
        });
        if cleared == Err(true) {
            out.extend(slabs);
        }
    }
    out
}

/// Whether two boxes overlap along axis `i` (more than touch).
pub(super) fn overlaps(p: &Aabb, q: &Aabb, i: usize) -> bool {
    p.min[i] < q.max[i] && q.min[i] < p.max[i]
}

/// `slab` run up and down through every box of `stack` (the piece's other
/// run-outs) stacked on its footprint: the half that takes the slab lifts
/// its whole column, so no run-out may stay over (or under) it.
fn stacked_through(slab: &mut Aabb, stack: &[Aabb]) {
    loop {
        let (lo, hi) = (slab.min.z, slab.max.z);
        // A box the slab reaches into only by its overlap behind the face
        // is the run-out beside the face, not one stacked on the slab.
        let footprint = *slab;
        let deep = |i: usize, r: &Aabb| {
            r.min[i] + OVERLAP_MM + FLUSH_MM < footprint.max[i]
                && footprint.min[i] + OVERLAP_MM + FLUSH_MM < r.max[i]
        };
        for r in stack {
            if !(deep(0, r) && deep(1, r)) {
                continue;
            }
            if r.min.z <= slab.max.z && r.max.z > slab.max.z {
                slab.max.z = r.max.z;
            }
            if r.max.z >= slab.min.z && r.min.z < slab.min.z {
                slab.min.z = r.min.z;
            }
        }
        if (slab.min.z, slab.max.z) == (lo, hi) {
            return;
        }
    }
}

/// The slab a run-out gives up behind `face` of `from` so the board
/// beyond is a cutter thick, or `None` when it already is. What lies
/// beyond the face in another of the piece's run-outs (`stack`) is the
/// piece's own path, not board: it is not thin, and the slab stops short of
/// the heights where such a run-out lies against the face (it would take
/// that run-out's board, and the side piece's wall beside it, for the
/// halves).
fn step_back(from: &Aabb, face: BoxFace, c: &Clearance, stack: &[Aabb]) -> Option<Aabb> {
    let (a, o) = (face.axis, 1 - face.axis);
    let at = face_at(from, face);
    let beside: Vec<&Aabb> = stack
        .iter()
        .filter(|r| {
            let x = at + face.side * OVERLAP_MM;
            r.min[a] < x && x < r.max[a] && overlaps(r, from, o) && overlaps(r, from, 2)
        })
        .collect();
    let own = |p: &Point3<f64>| {
        let mut q = *p;
        q[a] += face.side * OVERLAP_MM;
        beside
            .iter()
            .any(|r| (0..3).all(|i| r.min[i] < q[i] && q[i] < r.max[i]))
    };
    let (mut thin, _, board) = thin_board(from, face, face.side, c.cutter_mm, c)?;
    thin.retain(|(p, _)| !own(p));
    let thinnest = thin.iter().map(|t| t.1).fold(f64::INFINITY, f64::min);
    if !thinnest.is_finite() {
        return None;
    }
    let edges = (from.min[o], from.max[o]);
    let (lo, hi) = thin_span(&thin, o, edges, |p| board(p).is_some() && !own(p));
    let mut s = *from;
    s.min[o] = (lo - c.cutter_mm).max(edges.0);
    s.max[o] = (hi + c.cutter_mm).min(edges.1);
    let (z_lo, z_hi) = thin
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), (p, _)| {
            (l.min(p.z), h.max(p.z))
        });
    for r in &beside {
        if z_hi <= r.min.z {
            s.max.z = s.max.z.min(r.min.z);
        }
        if z_lo >= r.max.z {
            s.min.z = s.min.z.max(r.max.z);
        }
    }
    let (to, past) = (
        at - face.side * (WIDEN_MARGIN_MM + c.cutter_mm - thinnest),
        at + face.side * OVERLAP_MM,
    );
    s.min[a] = to.min(past);
    s.max[a] = to.max(past);
    Some(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{cuboid, cylinder_between, union, Axis};

    const CUTTER: f64 = 3.175;

    fn aabb(min: [f64; 3], max: [f64; 3]) -> Aabb {
        Aabb {
            min: Point3::from(min),
            max: Point3::from(max),
        }
    }

    /// The block all the tests' slabs stay in.
    const BLOCK: Aabb = Aabb {
        min: Point3::new(-20.0, -20.0, -20.0),
        max: Point3::new(20.0, 20.0, 20.0),
    };

    /// What a slab keeps a cutter clear of, in [`BLOCK`].
    fn clearance(taken: &TriangleSoup) -> Clearance<'_> {
        Clearance {
            taken,
            cutter_mm: CUTTER,
            block: &BLOCK,
        }
    }

    /// A body 0.01 mm beyond a run-out's +x face at x = 10.
    fn body_beyond_x10() -> TriangleSoup {
        let body = cuboid(Point3::new(10.01, -5.0, -5.0), Point3::new(15.0, 5.0, 5.0)).unwrap();
        TriangleSoup::new(&body)
    }

    /// A pin along y 0.35 mm inside a step's +x face.
    fn pin() -> crate::geometry::Mesh {
        cylinder_between(Axis::Y, Point3::origin(), 1.65, -10.0, 10.0).unwrap()
    }

    #[test]
    fn a_step_face_near_a_pin_widens_the_board_to_a_cutter() {
        let taken = TriangleSoup::new(&pin());
        let c = clearance(&taken);
        let step = aabb([-5.0, -5.0, -3.0], [2.0, 5.0, 0.0]);
        let slabs = widening_slabs(&step, &c, &Vector3::z());
        let reach = slabs.iter().map(|s| s.max.x).fold(step.max.x, f64::max);
        // The faceted pin's furthest point beside the step.
        let pin_x = pin()
            .vertices
            .iter()
            .filter(|v| v.z <= step.max.z && v.z >= step.min.z)
            .map(|v| v.x)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            reach - pin_x >= CUTTER,
            "the step reaches {reach} mm, the pin {pin_x} mm"
        );
        // The other faces are more than a cutter from the pin: untouched.
        assert!(slabs
            .iter()
            .all(|s| s.min.x >= step.max.x - OVERLAP_MM - 1e-9));
    }

    #[test]
    fn a_slab_the_half_could_not_pull_out_is_not_made() {
        // A ledge of the part over where the slab would go: board there
        // would lock the top half.
        let ledge = cuboid(Point3::new(2.5, -5.0, 1.0), Point3::new(8.0, 5.0, 2.0)).unwrap();
        let taken = TriangleSoup::new(&union(&pin(), &ledge).unwrap());
        let c = clearance(&taken);
        let step = aabb([-5.0, -5.0, -3.0], [2.0, 5.0, 0.0]);
        assert!(widening_slabs(&step, &c, &Vector3::z()).is_empty());
    }

    #[test]
    fn a_run_out_steps_back_from_a_solid_it_passes() {
        // A body 0.01 mm beyond a run-out's +x face.
        let taken = body_beyond_x10();
        let c = clearance(&taken);
        let run_out = aabb([0.0, -8.0, -4.0], [10.0, 8.0, 4.0]);
        let faces = [BoxFace { axis: 0, side: 1.0 }];
        let slabs = run_out_slabs(&run_out, &faces, &c, &|_| Vector3::z(), &[]);
        let back = slabs.iter().map(|s| s.min.x).fold(run_out.max.x, f64::min);
        assert!(10.01 - back >= CUTTER, "the run-out ends {back} mm");
    }

    #[test]
    fn a_step_back_runs_through_the_run_outs_stacked_on_it() {
        // The body 0.01 mm beyond a run-out's +x face, and a second run-out
        // of the piece standing on the first over the whole span.
        let taken = body_beyond_x10();
        let c = clearance(&taken);
        let run_out = aabb([0.0, -8.0, -4.0], [10.0, 8.0, 4.0]);
        let stacked = aabb([0.0, -8.0, 3.0], [10.0, 8.0, 7.0]);
        let faces = [BoxFace { axis: 0, side: 1.0 }];
        let up = |_: &Point3<f64>| Vector3::z();
        // Alone, the slab keeps the run-out's own height: the run-out over
        // it would stay in the half's way.
        let alone = run_out_slabs(&run_out, &faces, &c, &up, &[]);
        assert!(!alone.is_empty() && alone.iter().all(|s| s.max.z == run_out.max.z));
        // With the stack, every slab reaches the top of the run-out on it.
        let slabs = run_out_slabs(&run_out, &faces, &c, &up, &[stacked]);
        assert!(!slabs.is_empty());
        for s in &slabs {
            assert_eq!((s.min.z, s.max.z), (run_out.min.z, stacked.max.z), "{s:?}");
        }
    }

    #[test]
    fn a_step_back_stops_short_of_a_run_out_beside_its_face() {
        // A body 0.01 mm beyond a run-out's +x face, and another run-out of
        // the piece against that face over its upper half (z 0 to 4): only
        // the lower half's board is thin, and only there does it step back.
        let taken = body_beyond_x10();
        let c = clearance(&taken);
        let run_out = aabb([0.0, -8.0, -4.0], [10.0, 8.0, 4.0]);
        let beside = aabb([10.0, -8.0, 0.0], [12.0, 8.0, 4.0]);
        let faces = [BoxFace { axis: 0, side: 1.0 }];
        let up = |_: &Point3<f64>| Vector3::z();
        let slabs = run_out_slabs(&run_out, &faces, &c, &up, &[beside]);
        assert!(!slabs.is_empty());
        for s in &slabs {
            assert_eq!((s.min.z, s.max.z), (run_out.min.z, beside.min.z), "{s:?}");
        }
    }
}
