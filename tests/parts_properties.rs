//! Properties of the generated parts over randomised valid designs.

use modgen::catalog::load_builtin;
use modgen::design::{resolve, DesignInput};
use modgen::geometry::check_solid;
use modgen::parts::build_module;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, .. ProptestConfig::default() })]

    /// Every output solid is closed and consistently, outwardly oriented for
    /// any valid combination of the geometric design parameters.
    #[test]
    fn every_solid_is_watertight(
        clearance in 0.1f64..2.0,
        cutter in 1.5f64..4.0,
        extra_wall in 0.0f64..3.0,
        pin in 2.0f64..5.0,
        gap in 0.3f64..2.0,
        bore in 0.05f64..0.4,
        range in 20.0f64..70.0,
    ) {
        let input = DesignInput {
            component_clearance_mm: Some(clearance),
            cutter_diameter_mm: Some(cutter),
            wall_mm: Some(cutter + extra_wall),
            pin_diameter_mm: Some(pin),
            joint_gap_mm: Some(gap),
            bore_clearance_mm: Some(bore),
            joint_range_deg: Some(range),
            ..DesignInput::default()
        };
        // A wide joint range or a thick wall can need a horn arm longer
        // than a crank allows or a module wider than the limit: resolve
        // refuses it by name, and proptest
        // draws another case (it fails if too many are refused).
        let design = match resolve(&input, &load_builtin().unwrap()) {
            Ok(d) => d,
            Err(e) => {
                let m = e.to_string();
                prop_assert!(
                    m.contains("horn crank allowed") || m.contains("max_width_mm"),
                    "{m}"
                );
                prop_assume!(false);
                unreachable!()
            }
        };
        let parts = build_module(&design).unwrap();
        for p in parts.parts() {
            let r = check_solid(p.kind.file_stem(), &p.mesh);
            prop_assert!(r.is_ok(), "{:?}", r);
        }
        for c in &parts.components {
            let r = check_solid(&c.name, &c.envelope);
            prop_assert!(r.is_ok(), "{:?}", r);
        }
        // The module grows with the wall: the body is wider than the
        // widest component across the body plus two walls and two
        // clearances. Servos stand upright, so a servo's case width (its
        // body's y) is what it takes across the body.
        let widest = [
            design.servo.body_mm[1],
            design.battery.body_mm[1],
            design.board.body_mm[1],
            design.switch.body_mm[0],
        ]
        .into_iter()
        .fold(0.0, f64::max);
        prop_assert!(parts.layout.body_width_mm >= widest + 2.0 * (clearance + design.wall_mm) - 1e-9);
    }
}
