//! Peck drilling of a hole no end mill fits, on a block shaped like a mold
//! half's vent: a 2 mm bore from the top face down to a pocket's ceiling.
//! The drilled program is simulated from its own text: it neither gouges
//! nor leaves the bore; a drill that stops short leaves the bore's end and
//! one set off its axis cuts into the wall, and the verification says so.

use modgen::catalog::load_builtin;
use modgen::geometry::{cuboid, difference, Aabb, Mesh};
use modgen::molds::solids::opening;
use modgen::toolpath::drilling::{DrillHole, PECK_DIAMETERS, POINT_LENGTH_PER_DIAMETER};
use modgen::toolpath::path::OperationKind;
use modgen::toolpath::{numbered_cutters, plan_piece, PieceToMachine, PieceToolpaths};
use modgen::toolpath::{CutterShape, ToolpathOptions};
use nalgebra::Point3;

const DRILL: &str = "twist-drill-2_0mm-long";
/// Block 20 x 20 x 30 mm; a pocket 12 x 12 x 10 mm open at the bottom; the
/// bore from the pocket's ceiling (z = 10) to the top.
const CEILING_Z: f64 = 10.0;
/// The bore's solid starts this far below the ceiling (as a mold opening
/// is sunk into its cavity).
const SINK_MM: f64 = 0.2;

fn block_with_bore() -> Mesh {
    let lo = Point3::new(0.0, 0.0, 0.0);
    let hi = Point3::new(20.0, 20.0, 30.0);
    let block = cuboid(lo, hi).unwrap();
    let pocket = cuboid(
        Point3::new(4.0, 4.0, -1.0),
        Point3::new(16.0, 16.0, CEILING_Z),
    )
    .unwrap();
    let drilled = true;
    let bore = opening(
        10.0,
        10.0,
        CEILING_Z - SINK_MM,
        1.0,
        &Aabb { min: lo, max: hi },
        drilled,
    )
    .unwrap();
    difference(&difference(&block, &pocket).unwrap(), &bore).unwrap()
}

fn plan_with(hole: Option<DrillHole>) -> PieceToolpaths {
    let cat = load_builtin().unwrap();
    let cutters = numbered_cutters(&cat);
    let m = cat.machining.values().next().unwrap();
    let mut piece = PieceToMachine::one_setup(
        "bored",
        block_with_bore(),
        [0.0, 0.0, 0.0],
        [20.0, 20.0, 30.0],
        &m.material,
    );
    piece.drill_holes = hole.into_iter().collect();
    plan_piece(&piece, &cutters, m, &ToolpathOptions::default()).unwrap()
}

fn bore(dx: f64, bottom_z: f64) -> DrillHole {
    DrillHole {
        name: "vent_1".into(),
        drill: DRILL.into(),
        x: 10.0 + dx,
        y: 10.0,
        diameter_mm: 2.0,
        bottom_z,
    }
}

#[test]
fn a_drilled_bore_is_cut_to_its_end_without_a_gouge() {
    let p = plan_with(Some(bore(0.0, CEILING_Z - SINK_MM)));
    let v = &p.verification;
    assert!(v.max_gouge_mm <= 0.002, "{v:?}");
    assert!(v.max_leftover_mm <= v.leftover_limit_mm, "{v:?}");
    assert_eq!(v.rapid_collisions, 0);
    let drilling: Vec<_> = p
        .operations
        .iter()
        .filter(|o| o.operation == OperationKind::Drilling)
        .collect();
    assert_eq!(drilling.len(), 1);
    assert_eq!(drilling[0].cutter, DRILL);
    let tool = p.tools.iter().find(|t| t.name == DRILL).unwrap();
    assert_eq!(tool.shape, CutterShape::Drill);
    // The tip goes the point's length below the bore's end, in pecks of
    // two diameters from the top (work z = 0 at the block top, 30 mm).
    let tip = CEILING_Z - SINK_MM - 30.0 - POINT_LENGTH_PER_DIAMETER * 2.0;
    let pecks = (-tip / (PECK_DIAMETERS * 2.0)).ceil() as usize;
    let program = &p.program;
    let at_tip = format!("G1 X10.0000 Y10.0000 Z{tip:.4}");
    assert!(program.contains(&at_tip), "{at_tip} not in the program");
    let plunges = program
        .lines()
        .skip_while(|l| !l.contains("Drilling"))
        .filter(|l| l.starts_with("G1") && l.contains("X10.0000 Y10.0000"))
        .count();
    // Each peck feeds down once, and every peck after the first also
    // returns at the cutting feed to just above its last depth.
    assert_eq!(plunges, 2 * pecks - 1, "{pecks} pecks");
    // The bore's cells are judged, not left out as unreachable: what the
    // end mills alone cannot reach is only the bore's rim (under a cell).
    let without = plan_with(None);
    let bore_area = std::f64::consts::PI * 1.0;
    assert!(
        without.verification.unreachable_area_mm2 - v.unreachable_area_mm2 > 0.5 * bore_area,
        "with the drill {} mm2 unreachable, without {}",
        v.unreachable_area_mm2,
        without.verification.unreachable_area_mm2
    );
}

#[test]
fn a_drill_stopping_short_leaves_the_bore_end() {
    // 3 mm short: the leftover is measured as the distance from the
    // simulated surface to the piece, here the bore's wall 1 mm away.
    let p = plan_with(Some(bore(0.0, CEILING_Z + 3.0)));
    let v = &p.verification;
    assert!(v.max_leftover_mm > 0.5, "{v:?}");
}

#[test]
fn a_drill_off_its_axis_is_caught_as_a_gouge() {
    let p = plan_with(Some(bore(0.3, CEILING_Z - SINK_MM)));
    let v = &p.verification;
    assert!(v.max_gouge_mm > 0.2, "{v:?}");
}
