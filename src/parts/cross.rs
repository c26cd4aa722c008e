//! The U-joint cross: a centre block and four pins, two on the pitch axis
//! (y) into casing 1's bores and two on the yaw axis (z) into casing 2's.

use super::layout::Layout;
use super::model::{OvermoldPlan, Part, PartKind, PartingDirection, PinBore, SlidePlan};
use crate::geometry::{cuboid, cylinder_between, union_all, Aabb, Axis, GeometryError};
use nalgebra::{Point3, Vector3};

/// Builds the cross. Each pin runs from inside the block out to the outer
/// face of its lug, so the second shot fills the bore end to end.
pub(super) fn cross(l: &Layout) -> Result<Part, GeometryError> {
    let h = l.cross_half;
    let reach = l.lug_inner + l.lug_t;
    let block = cuboid(Point3::new(-h, -h, -h), Point3::new(h, h, h))?;
    let mesh = union_all(&[
        block,
        cylinder_between(Axis::Y, Point3::origin(), l.cast_pin_r, -reach, reach)?,
        cylinder_between(Axis::Z, Point3::origin(), l.cast_pin_r, -reach, reach)?,
    ])?;
    // Stage 2: the cross's own mold splits on the plane through both pin axes' centre.
    Ok(Part {
        kind: PartKind::Cross,
        mesh,
        features: Vec::new(),
        parting: PartingDirection {
            pull: Vector3::z(),
            plane_mm: 0.0,
        },
    })
}

/// A box's y and z spans, mm.
type YzSpan = ([f64; 2], [f64; 2]);

/// How the cross is overmolded.
///
/// The four joint gaps between the cross block and the lugs (casing 2's
/// above and below it, casing 1's either side) are held by release shims
/// cut from PTFE sheet of the gap's thickness, each in two halves split on
/// the plane through the pin that crosses the gap (x = 0), so each half
/// slides out along x away from the pin into the space the side pieces
/// leave. The board that cannot leave up or down goes to two side pieces
/// (`side_left` +y, `side_right` -y), split on y = 0 through the yaw pins,
/// out through the block's sides: inside casing 2's yoke (between its lug
/// bars, from the cross block out to its body), over casing 1's lug on each
/// side up to the lugs' inner faces, and, on the pitch bracket's side, the
/// space between casing 2's upper lug bar and the bracket above it.
/// Everything else leaves up or down. `seat_mm` is how far the block
/// reaches past each body end face.
/// How far a side slide runs into casing 2's body face, mm.
const SLIDE_SEAT_MM: f64 = 0.01;

pub(super) fn overmold_plan(l: &Layout, seat_mm: f64) -> OvermoldPlan {
    let (h, li) = (l.cross_half, l.lug_inner);
    // Across y and z each shim reaches half a gap past the block's faces,
    // so the lug discs (of the block's half size) lie strictly inside its
    // faces rather than touching its edges.
    let e = 0.5 * (li - h);
    let boxed = |x: [f64; 2], y: [f64; 2], z: [f64; 2]| Aabb {
        min: Point3::new(x[0], y[0], z[0]),
        max: Point3::new(x[1], y[1], z[1]),
    };
    let side = |name: &str, s: f64| {
        let y = |lo: f64, hi: f64| if s > 0.0 { [lo, hi] } else { [-hi, -lo] };
        let mut regions = vec![
            // A hundredth past casing 2's body face, so the slide overlaps
            // the insert there instead of meeting it flush (the insert is
            // cut away from it again): flush, an opening in that face
            // whose edge lies in the slide's end face left the union
            // non-manifold for some joint gaps (0.38 mm on the reference).
            boxed([h, l.d2 + SLIDE_SEAT_MM], y(0.0, l.lug_r), [-li, li]),
            boxed([-h, h], y(h + e, li), [0.0, li]),
        ];
        let pb = &l.pitch_bracket;
        if pb.y[0] * s > 0.0 {
            // From the block's top (not the gap's), so it overlaps the upper
            // shims' zone instead of meeting it flush.
            regions.push(boxed([pb.x[0], l.d2], y(0.0, l.lug_r), [h, pb.z[0]]));
        }
        SlidePlan {
            name: name.into(),
            pull: Vector3::y() * s,
            regions,
            runs_out: true,
        }
    };
    // Across y and z each shim reaches half a gap past the block's faces
    // (`e`), so the lug discs (of the block's half size) lie strictly
    // inside its faces rather than touching its edges; where an upper or lower shim and a
    // side one would then overlap, the upper or lower one has it.
    let mut shims = Vec::new();
    let gaps: [(&str, Vec<YzSpan>); 4] = [
        ("upper", vec![([-h - e, h + e], [h, li])]),
        ("lower", vec![([-h - e, h + e], [-li, -h])]),
        (
            "left",
            vec![([h + e, li], [-h - e, h + e]), ([h, h + e], [-h, h])],
        ),
        (
            "right",
            vec![([-li, -h - e], [-h - e, h + e]), ([-h - e, -h], [-h, h])],
        ),
    ];
    // Along x each half ends at the cross block's face (x = ±h), flush
    // with it: past it a shim's end would stand in the halves' board (the
    // board beyond the cross), leaving them a slot of the gap's width and a
    // corner of half a gap that no cutter reaches.
    for (gap, yz) in &gaps {
        for (half, x, pull) in [("head", [0.0, h], 1.0), ("tail", [-h, 0.0], -1.0)] {
            shims.push(SlidePlan {
                name: format!("shim_{gap}_{half}"),
                pull: Vector3::x() * pull,
                regions: yz.iter().map(|&(y, z)| boxed(x, y, z)).collect(),
                runs_out: false,
            });
        }
    }
    let (a, b) = (l.lug_inner, l.lug_inner + l.lug_t);
    let bore = |name: &str, axis: Axis, outward: f64| PinBore {
        name: name.into(),
        axis,
        outward,
        band: if outward > 0.0 { [a, b] } else { [-b, -a] },
        bore_radius_mm: l.bore_r,
        pin_radius_mm: l.cast_pin_r,
    };
    OvermoldPlan {
        joint_x: [-l.d1 - seat_mm, l.d2 + seat_mm],
        seat_mm,
        slides: vec![side("side_right", -1.0), side("side_left", 1.0)],
        shims,
        bores: vec![
            bore("pitch_bore_right", Axis::Y, -1.0),
            bore("pitch_bore_left", Axis::Y, 1.0),
            bore("yaw_bore_lower", Axis::Z, -1.0),
            bore("yaw_bore_upper", Axis::Z, 1.0),
        ],
    }
}
