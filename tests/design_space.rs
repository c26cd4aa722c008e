//! Properties over the whole valid design space: random servo, battery,
//! casting material, clearance, cutter, wall, joint gap, pin, joint range,
//! width limit and module count, each within its allowed range.
//!
//! For every random design: either resolution rejects it with one line
//! naming a design field (a servo too big for the width, a margin too thin
//! for the cutter), or every stage runs without panicking and
//! - every part and component solid is watertight and outward (our check),
//! - every mass is positive and finite,
//! - every design check returns a finite number, or a NaN with a named
//!   reason in its detail (never a silent NaN),
//! - every mold piece is watertight, and each mold's closed block equals
//!   its pieces plus the casting and the inserts (the volume identity),
//!   and every mold check returns a number or a named reason,
//! - every piece's CNC program is accepted by LinuxCNC's `rs274` and its
//!   simulated gouge and leftover are finite,
//! - the gait and its verdict run (or the gait names why it cannot: too
//!   many or too few modules), and every output file is rendered.
//!
//! Few cases: each runs the whole build (seconds). Designs are drawn until
//! `RESOLVED` of them resolve (at most `ATTEMPTS` draws), so the properties
//! are always tested on whole builds, not only on rejections.

mod common;
use modgen::catalog::{load_builtin, Catalog};
use modgen::checks::{CheckOptions, CheckResult};
use modgen::design::{resolve, DesignInput};
use modgen::geometry::check_solid;
use modgen::molds::{build_molds, MoldOptions};
use modgen::pipeline::{build, plan_toolpaths, LoopOptions};
use modgen::toolpath::ToolpathOptions;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;
use std::sync::OnceLock;

fn catalog() -> &'static Catalog {
    static C: OnceLock<Catalog> = OnceLock::new();
    C.get_or_init(|| load_builtin().unwrap())
}

/// The design fields a rejection may name (design-file keys).
const FIELDS: &[&str] = &[
    "servo",
    "battery",
    "material",
    "modules",
    "component_clearance_mm",
    "wall_mm",
    "cutter_diameter_mm",
    "joint_gap_mm",
    "pin_diameter_mm",
    "joint_range_deg",
    "max_width_mm",
    "mold_margin_mm",
];

fn casting_materials() -> Vec<String> {
    catalog()
        .materials
        .values()
        .filter(|m| m.kind == "casting")
        .map(|m| m.name.clone())
        .collect()
}

prop_compose! {
    fn design_input()(
        servo in 0..catalog().servos.len(),
        battery in 0..catalog().batteries.len(),
        material in 0..casting_materials().len(),
        modules in prop_oneof![1u32..=64, 4u32..=19],
        clearance in 0.05f64..3.0,
        cutter in 1.0f64..4.0,
        extra_wall in 0.0f64..3.0,
        gap in 0.2f64..2.0,
        pin in 1.5f64..5.0,
        range in 15.0f64..80.0,
        max_width in 45.0f64..120.0,
    ) -> DesignInput {
        let c = catalog();
        DesignInput {
            servo: c.servos.keys().nth(servo).cloned(),
            battery: c.batteries.keys().nth(battery).cloned(),
            material: Some(casting_materials()[material].clone()),
            modules: Some(modules),
            component_clearance_mm: Some(clearance),
            cutter_diameter_mm: Some(cutter),
            wall_mm: Some(cutter + extra_wall),
            joint_gap_mm: Some(gap),
            pin_diameter_mm: Some(pin),
            joint_range_deg: Some(range),
            max_width_mm: Some(max_width),
            ..DesignInput::default()
        }
    }
}

/// Resolved designs each run must test.
const RESOLVED: usize = 4;
/// Draws allowed to find them.
const ATTEMPTS: usize = 60;

/// A check row is a number, or a NaN whose detail says why.
fn numbered(c: &CheckResult) -> Result<(), String> {
    if !c.value.is_finite() && c.detail.trim().is_empty() {
        return Err(format!("{}: value {} with no reason", c.name, c.value));
    }
    if !c.limit.is_finite() {
        return Err(format!("{}: limit {}", c.name, c.limit));
    }
    Ok(())
}

/// Every stage of one design, or what broke.
fn whole_build(input: &DesignInput) -> Result<bool, String> {
    let design = match resolve(input, catalog()) {
        Ok(d) => d,
        Err(e) => {
            let msg = e.to_string();
            eprintln!("rejected: {msg}");
            if msg.contains('\n') || !FIELDS.iter().any(|f| msg.contains(f)) {
                return Err(format!(
                    "a rejection must be one line naming a field: {msg}"
                ));
            }
            return Ok(false);
        }
    };
    eprintln!(
        "resolved: {} {} {} modules",
        design.servo.name, design.battery.name, design.modules
    );
    let fail = |stage: &'static str| move |e: String| format!("{input:?}: {stage}: {e}");
    let out = build(&design).map_err(|e| fail("build")(e.to_string()))?;
    for p in out.parts.parts() {
        check_solid(p.kind.file_stem(), &p.mesh).map_err(|e| fail("part")(e.to_string()))?;
    }
    for c in &out.parts.components {
        check_solid(&c.name, &c.envelope).map_err(|e| fail("component")(e.to_string()))?;
    }
    for p in &out.mass.parts {
        if !(p.mass_kg.is_finite() && p.mass_kg > 0.0) {
            return Err(fail("mass")(format!("{}: {}", p.name, p.mass_kg)));
        }
    }
    let link = &out.mass.link;
    if !(link.mass_kg > 0.0 && link.izz_kg_m2 > 0.0 && link.length_m > 0.0) {
        return Err(fail("link")(format!("{link:?}")));
    }
    let out = out
        .checked(&CheckOptions::default())
        .map_err(|e| fail("checks")(e.to_string()))?;
    let report = out.checks.as_ref().unwrap();
    if report.checks.is_empty() {
        return Err(fail("checks")("no rows".into()));
    }
    report
        .checks
        .iter()
        .try_for_each(numbered)
        .map_err(fail("checks"))?;
    let molds = build_molds(&design, &out.parts, &MoldOptions::default())
        .map_err(|e| fail("molds")(e.to_string()))?;
    for (mold, piece) in molds.pieces() {
        check_solid(&piece.name, &piece.mesh)
            .map_err(|e| fail("mold piece")(format!("{}: {e}", mold.name)))?;
    }
    for m in &molds.molds {
        let pieces: f64 = m.pieces.iter().map(|p| p.volume_m3).sum();
        let filled = pieces + m.casting_volume_m3 + m.insert_volume_m3;
        if (filled - m.block_volume_m3).abs() > 1e-6 * m.block_volume_m3 {
            return Err(fail("mold identity")(format!(
                "{}: block {} m3, pieces + casting + inserts {filled} m3",
                m.name, m.block_volume_m3
            )));
        }
    }
    molds
        .checks
        .iter()
        .try_for_each(numbered)
        .map_err(fail("mold checks"))?;
    let toolpaths = plan_toolpaths(&molds, &design, catalog(), &ToolpathOptions::default())
        .map_err(|e| fail("toolpaths")(e.to_string()))?;
    for p in toolpaths.iter().flat_map(|t| &t.pieces) {
        let v = &p.verification;
        if !(v.max_gouge_mm.is_finite() && v.max_leftover_mm.is_finite()) {
            return Err(fail("toolpath verification")(format!("{}: {v:?}", p.piece)));
        }
        common::rs274(&p.program, &p.tool_table)
            .map_err(|e| fail("rs274")(format!("{}: {e}", p.piece)))?;
    }
    let out = match out.with_gait(&LoopOptions::with_gait()) {
        Ok(o) => o,
        Err(e) => {
            // Only a module count the gait model does not take may stop it.
            let msg = e.to_string();
            if msg.contains('\n') || !msg.contains("modules") {
                return Err(fail("gait")(msg));
            }
            eprintln!("gait not run: {msg}");
            return Ok(true);
        }
    };
    let mut out = out.with_mold_set(molds);
    if let Some(t) = toolpaths {
        out = out.with_toolpath_set(t);
    }
    let files = modgen::export::build_files(&out).map_err(fail("export"))?;
    if let Some(f) = files.iter().find(|f| f.bytes.is_empty()) {
        return Err(fail("export")(format!("{} is empty", f.path.display())));
    }
    Ok(true)
}

#[test]
fn every_valid_design_runs_every_stage_to_watertight_solids_numbers_and_accepted_programs() {
    common::require_tool("rs274");
    let mut runner = TestRunner::default();
    let strategy = design_input();
    let (mut resolved, mut drawn) = (0, 0);
    while resolved < RESOLVED && drawn < ATTEMPTS {
        let input = strategy.new_tree(&mut runner).unwrap().current();
        drawn += 1;
        match whole_build(&input) {
            Ok(true) => resolved += 1,
            Ok(false) => {}
            Err(e) => panic!("{e}"),
        }
    }
    assert!(
        resolved >= RESOLVED,
        "only {resolved} of {drawn} random designs resolved: the valid design space shrank"
    );
}

/// A design the random search drew that broke stage 2: boolmesh left a
/// cap (three collinear vertices, 1.7e-16 mm2) in the left side slide,
/// which no solid may keep. Caps are now flipped away after each boolean.
#[test]
fn a_design_whose_side_slide_came_out_with_a_cap_runs_every_stage() {
    common::require_tool("rs274");
    let input = DesignInput {
        servo: Some("hs55".into()),
        battery: Some("lipo-2s-145".into()),
        material: Some("smooth-cast-325".into()),
        modules: Some(8),
        component_clearance_mm: Some(2.528016822838179),
        wall_mm: Some(1.9109610211321766),
        cutter_diameter_mm: Some(1.9010069108336456),
        joint_gap_mm: Some(1.3392938696390932),
        pin_diameter_mm: Some(1.6039094765795063),
        joint_range_deg: Some(69.55100681549307),
        max_width_mm: Some(91.83857084620323),
        ..Default::default()
    };
    assert_eq!(whole_build(&input), Ok(true));
}
