//! The closed loop: build -> mass -> optimised gait -> servo and battery
//! verdict -> fixes. End to end through `modgen build`, and through the
//! library entry [`modgen::pipeline::run_loop`].

mod common;
use common::*;
use modgen::catalog::load_builtin;
use modgen::design::{resolve, DesignInput};
use modgen::gait::{gait_steps, StepModel};
use modgen::pipeline::{run_loop, LoopOptions};
use serde_json::Value;

const SERVOS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/loop_servos.toml");

/// A gait the model can walk with the reference module (more modules and a
/// flatter bump than the reference 6-link, 45° cycle), with mission targets
/// small enough that only the servo decides.
const WALKABLE: &[&str] = &[
    "--modules",
    "10",
    "--gait-angle",
    "20",
    "--runtime-h",
    "0.1",
    "--range-m",
    "1",
];

fn build_json(name: &str, extra: &[&str]) -> Value {
    let dir = scratch(name);
    let mut args = vec![
        "build",
        "--json",
        "--catalog",
        SERVOS,
        "--out",
        dir.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let out = modgen(&args);
    assert!(
        out.status.success(),
        "build {extra:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn num(v: &Value, ptr: &str) -> f64 {
    v.pointer(ptr)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("{ptr} is not a number in {v}"))
}

#[test]
fn the_gait_gets_exactly_the_computed_link_and_its_torques_follow_the_density() {
    let mut catalog = load_builtin().unwrap();
    let design = resolve(&DesignInput::default(), &catalog).unwrap();
    let opts = LoopOptions::with_gait();
    let light = run_loop(&design, &opts).unwrap();
    let rho = design.material.density_kg_m3;
    catalog
        .materials
        .get_mut(&design.material.name)
        .unwrap()
        .density_kg_m3 = 2.0 * rho;
    let heavy_design = resolve(&DesignInput::default(), &catalog).unwrap();
    let heavy = run_loop(&heavy_design, &opts).unwrap();
    // Molded volume in the link: the parts' own volumes (from their meshes).
    let volume: f64 = light.mass.parts.iter().map(|p| p.volume_m3.unwrap()).sum();
    let dm = heavy.mass.link.mass_kg - light.mass.link.mass_kg;
    assert!(
        (dm - volume * rho).abs() < 1e-9,
        "link mass change {dm} kg, casing volume x density change {} kg",
        volume * rho
    );
    for b in [&light, &heavy] {
        let g = b.gait.as_ref().unwrap();
        let l = &b.mass.link;
        assert_eq!(g.link.mass_kg, l.mass_kg);
        assert_eq!(g.link.length_m, l.length_m);
        assert_eq!(g.link.izz_kg_m2, l.izz_kg_m2);
        assert_eq!(g.link.com_from_rear_m, l.com_m[0]);
        // One pitch joint per module, an end link at each end.
        assert_eq!(g.params.link_count, b.design.modules as usize + 1);
        assert_eq!(
            g.params.joint_range_rad,
            b.usable_range_deg(modgen::parts::JointAxis::Pitch)
                .to_radians()
        );
    }
    // Re-evaluating the loop's optimised trajectories on a step model built
    // from the mass report's link gives the loop's torques exactly: the gait
    // ran on that link. Doubling the casing density raises every step's
    // peak torque.
    let peaks = |b: &modgen::pipeline::BuildOutput| -> Vec<f64> {
        let stage = b.gait.as_ref().unwrap();
        let l = &b.mass.link;
        let link = modgen::gait::LinkParams {
            mass_kg: l.mass_kg,
            length_m: l.length_m,
            izz_kg_m2: l.izz_kg_m2,
            com_from_rear_m: l.com_m[0],
        };
        let p = modgen::gait::GaitParams {
            link,
            ..stage.params
        };
        let plans = gait_steps(p.link_count, p.gait_angle_rad, p.bump);
        stage
            .result
            .as_ref()
            .unwrap()
            .steps
            .iter()
            .map(|s| {
                let m = StepModel::new(
                    plans[s.result.step - 1].with_mechanism(s.result.mechanism),
                    p,
                );
                let again = m.evaluate(&StepModel::params_from_rows(&s.result.controls_rad));
                assert_eq!(
                    again.torque_nm, s.result.torque_nm,
                    "step {}",
                    s.result.step
                );
                again.peak_torque_nm().into_iter().fold(0.0, f64::max)
            })
            .collect()
    };
    let (a, b) = (peaks(&light), peaks(&heavy));
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        assert!(y > &(1.3 * x), "step {}: {x} -> {y} N m", i + 1);
    }
}

#[test]
fn a_huge_servo_passes_a_tiny_one_fails_and_the_margin_is_the_json_ratio() {
    let mut args = vec!["--servo", "mega-micro", "--no-fixes"];
    args.extend_from_slice(WALKABLE);
    let mega = build_json("loop_mega", &args);
    let g = &mega["gait"];
    assert_eq!(
        g["feasible"], true,
        "the test gait must be walkable: {}",
        g["steps"]
    );
    let v = &g["verdict"];
    assert_eq!(v["pass"], true, "reasons: {}", v["reasons"]);
    // The line by hand from the catalog figures: 400 kg cm, 0.02 s/60° at
    // 4.8 V (the highest rating not above the board's 5 V), derate 0.5.
    let stall_nm = 400.0 * 0.0980665;
    let no_load = (std::f64::consts::PI / 3.0) / 0.02;
    let mut min_margin = f64::INFINITY;
    for d in v["actuator"]["optimised"].as_array().unwrap() {
        let t = &d["torque"];
        if t.is_null() {
            continue;
        }
        let (demand, available, at) = (num(t, "/demand"), num(t, "/available"), num(t, "/at"));
        let by_hand = 0.5 * stall_nm * (1.0 - at / no_load);
        assert!(
            (available - by_hand).abs() < 1e-9 * by_hand,
            "{available} vs {by_hand}"
        );
        assert!((num(t, "/margin") - available / demand).abs() < 1e-12 * available / demand);
        min_margin = min_margin.min(available / demand);
    }
    assert!(min_margin.is_finite());
    assert!((num(v, "/torque_margin") - min_margin).abs() < 1e-12 * min_margin);
    assert!(min_margin >= 1.0);

    args[1] = "nano-micro";
    let nano = build_json("loop_nano", &args);
    let v = &nano["gait"]["verdict"];
    assert_eq!(v["pass"], false);
    assert!(num(v, "/torque_margin") < 1.0);
    assert!(
        v["reasons"]
            .as_array()
            .unwrap()
            .iter()
            .any(|r| r.as_str().unwrap().contains("torque")),
        "{}",
        v["reasons"]
    );
    // Same module (same case and mass), so the same link and demands.
    assert_eq!(nano["gait"]["link"], mega["gait"]["link"]);
}

/// The built-in catalog with the test servos merged in.
fn test_catalog() -> modgen::catalog::Catalog {
    let mut cat = load_builtin().unwrap();
    let text = std::fs::read_to_string(SERVOS).unwrap();
    modgen::catalog::parse_catalog(&text, SERVOS, &mut cat).unwrap();
    cat
}

/// The walkable gait of [`WALKABLE`] as loop options, with the fixes
/// searched over `servos` at the requested gait setting only.
fn walkable_options(servos: Vec<modgen::catalog::Servo>) -> LoopOptions {
    let mut o = LoopOptions::with_gait();
    o.checks.gait_angle_deg = 20.0;
    o.verdict.power.runtime_target_h = 0.1;
    o.verdict.power.range_target_m = 1.0;
    o.fixes = Some(modgen::verdict::FixOptions {
        gait_angles_deg: vec![20.0],
        step_times_s: vec![1.0],
        ..modgen::verdict::FixOptions::with_servos(servos)
    });
    o
}

#[test]
fn a_suggested_servo_built_on_its_own_passes_its_own_verdict() {
    let cat = test_catalog();
    // A casting material strong enough for a servo that walks this gait:
    // in the reference urethane the structural check rejects any such servo
    // (the U-joint pins would not bear its stall torque).
    let input = |servo: &str| DesignInput {
        servo: Some(servo.into()),
        modules: Some(10),
        material: Some("strong-resin".into()),
        ..DesignInput::default()
    };
    let candidates = vec![
        cat.servos["mega-micro"].clone(),
        cat.servos["strong-micro"].clone(),
        cat.servos["nano-micro"].clone(),
        cat.servos["sg90"].clone(),
        cat.servos["mega-standard"].clone(),
    ];
    let opts = walkable_options(candidates);
    let failing = run_loop(&resolve(&input("hs55"), &cat).unwrap(), &opts).unwrap();
    let stage = failing.gait.as_ref().unwrap();
    assert!(!stage.pass());
    let fixes = stage
        .fixes
        .as_ref()
        .expect("a failed verdict searches fixes");
    assert_eq!(
        fixes.passing_servos,
        vec!["strong-micro".to_string()],
        "{:?}",
        fixes.servos
    );
    assert_eq!(fixes.servos.len(), 5);
    // Ten times stronger again: its stall torque would break the casing
    // even in the strong material, and the structural rows say so.
    let mega = fixes
        .servos
        .iter()
        .find(|t| t.servo == "mega-micro")
        .unwrap();
    assert!(!mega.pass && mega.torque_margin.unwrap() >= 1.0);
    assert!(
        mega.reasons
            .iter()
            .any(|r| r.starts_with("check structure_")),
        "{:?}",
        mega.reasons
    );
    // As strong as the mega servo in a tall standard case: the layout
    // raises its pitch lever until its linkage drives the range (issue 9),
    // so the linkage rows pass, but its stall torque breaks the casing as
    // the mega servo's does: rejected, naming the structural rows, its own
    // verdict aside.
    let tall = fixes
        .servos
        .iter()
        .find(|t| t.servo == "mega-standard")
        .unwrap();
    assert!(!tall.pass);
    assert!(tall.torque_margin.unwrap() >= 1.0, "{tall:?}");
    assert!(
        tall.reasons
            .iter()
            .any(|r| r.starts_with("check structure_"))
            && !tall.reasons.iter().any(|r| r.starts_with("check linkage_")),
        "{:?}",
        tall.reasons
    );
    for name in &fixes.passing_servos {
        let alone = run_loop(
            &resolve(&input(name), &cat).unwrap(),
            &LoopOptions {
                fixes: None,
                ..opts.clone()
            },
        )
        .unwrap();
        let v = alone.gait.as_ref().unwrap().verdict.as_ref().unwrap();
        assert!(v.pass, "{name}: {:?}", v.reasons);
        let trial = fixes.servos.iter().find(|t| &t.servo == name).unwrap();
        assert!(trial.confirmed);
        let m = trial.module_mass_kg.unwrap();
        assert!((m - alone.mass.module.mass_kg).abs() < 1e-12 * m);
    }
}

#[test]
fn the_required_servo_put_on_the_module_sits_on_the_line() {
    let cat = load_builtin().unwrap();
    let design = resolve(&DesignInput::default(), &cat).unwrap();
    let mut opts = LoopOptions::with_gait();
    opts.fixes = Some(modgen::verdict::FixOptions {
        gait_angles_deg: vec![],
        step_times_s: vec![],
        ..modgen::verdict::FixOptions::with_servos(vec![])
    });
    let out = run_loop(&design, &opts).unwrap();
    let stage = out.gait.as_ref().unwrap();
    let req = stage
        .fixes
        .as_ref()
        .unwrap()
        .required_servo
        .clone()
        .unwrap();
    let stall_kg_cm = req.stall_torque_kg_cm.unwrap();
    // The HS-55 with that stall torque at its own 4.8 V speed: the module is
    // the same (only the torque figure changes), so the same demands.
    let with = |kg_cm: f64| {
        let mut s = design.servo.clone();
        for r in &mut s.ratings {
            r.stall_torque_kg_cm = kg_cm;
        }
        modgen::verdict::fixes::judge_with(&out, stage, &s, &opts).unwrap()
    };
    let on = with(stall_kg_cm);
    assert!(
        (on.torque_margin.unwrap() - 1.0).abs() < 1e-9,
        "{:?}",
        on.torque_margin
    );
    let below = with(0.99 * stall_kg_cm);
    assert!(below.torque_margin.unwrap() < 1.0);
    assert!(
        stall_kg_cm > 10.0 * 1.1,
        "the HS-55's 1.1 kg cm is far short: {stall_kg_cm}"
    );
}

#[test]
fn the_reference_build_says_its_verdict_and_what_the_module_would_need() {
    let dir = scratch("loop_reference_text");
    let out = modgen(&["build", "--servo", "hs55", "--out", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("verdict:"))
        .unwrap_or_else(|| panic!("no verdict line in\n{text}"));
    assert!(
        line.contains("FAIL") && line.contains("hs55") && line.contains("torque margin"),
        "{line}"
    );
    assert!(
        text.contains("this module needs a servo of at least"),
        "{text}"
    );
    let doc: Value =
        serde_json::from_slice(&std::fs::read(dir.join("reports/gait.json")).unwrap()).unwrap();
    let mass: Value =
        serde_json::from_slice(&std::fs::read(dir.join("reports/mass.json")).unwrap()).unwrap();
    assert_eq!(doc["link"]["mass_kg"], mass["link"]["mass_kg"]);
    assert_eq!(doc["link"]["length_m"], mass["link"]["length_m"]);
    assert_eq!(doc["link"]["izz_kg_m2"], mass["link"]["izz_kg_m2"]);
    assert!(num(&doc, "/suggestions/required_servo/stall_torque_nm") > 0.0);
}

#[test]
fn no_gait_skips_the_gait() {
    let dir = scratch("loop_no_gait");
    let out = modgen(&[
        "build",
        "--no-gait",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(doc["gait"].is_null());
    assert!(!dir.join("reports/gait.json").exists());
}

#[test]
fn a_robot_too_short_to_stay_down_is_told_the_smallest_stable_one_and_that_one_walks() {
    // The reference's six modules at 20 deg: the lying base tips.
    let cat = load_builtin().unwrap();
    let at = |modules: usize| {
        let design = resolve(
            &DesignInput {
                modules: Some(modules as u32),
                ..DesignInput::default()
            },
            &cat,
        )
        .unwrap();
        let mut o = walkable_options(Vec::new());
        o.fixes = Some(modgen::verdict::FixOptions {
            gait_angles_deg: Vec::new(),
            ..modgen::verdict::FixOptions::with_servos(Vec::new())
        });
        run_loop(&design, &o).unwrap()
    };
    let short = at(6);
    let stage = short.gait.as_ref().unwrap();
    assert_eq!(stage.result.as_ref().map(|g| g.feasible), Some(false));
    let stable = stage
        .fixes
        .as_ref()
        .and_then(|f| f.stable_gait.clone())
        .expect("an infeasible gait gets the stable alternatives");
    assert!(
        stable.infeasible.iter().any(|s| s.contains("base_tip")),
        "{:?}",
        stable.infeasible
    );
    let n = stable
        .smallest_stable_modules
        .expect("a stable robot exists at 20 deg");
    assert!(n > 6, "{n}");
    // Built with that many modules the optimised gait is feasible; with one
    // fewer it is not (the search is the smallest, found by re-running).
    let walks = |m: usize| at(m).gait.unwrap().result.unwrap().feasible;
    assert!(walks(n));
    assert!(!walks(n - 1));
}

#[test]
fn the_board_current_comes_from_the_catalog_and_the_flag_replaces_it() {
    // The catalog board's supply_current_ma, and --board-current in its
    // place: every module's average current moves by exactly the
    // difference, and the runtime is the usable capacity over the worst.
    let catalog = load_builtin().unwrap();
    let design = resolve(&DesignInput::default(), &catalog).unwrap();
    let board_a = design.board.supply_current_ma * 1e-3;
    assert!(board_a > 0.0);
    let mut opts = LoopOptions::with_gait();
    let built = run_loop(&design, &opts).unwrap();
    let stage = built.gait.as_ref().unwrap();
    let p0 = &stage.verdict.as_ref().unwrap().power;
    assert!((p0.board_current_a - board_a).abs() < 1e-15);
    opts.verdict.power.board_current_a = Some(0.05);
    let p1 = built
        .gait_stage(&opts)
        .unwrap()
        .unwrap()
        .verdict
        .unwrap()
        .power;
    assert_eq!(p1.board_current_a, 0.05);
    for (a, b) in p0.modules.iter().zip(&p1.modules) {
        let moved = b.average_current_a - a.average_current_a;
        assert!((moved - (0.05 - board_a)).abs() < 1e-12, "{moved}");
    }
    let worst = p1
        .modules
        .iter()
        .map(|m| m.average_current_a)
        .fold(0.0, f64::max);
    assert!((p1.runtime_h - p1.usable_capacity_ah / worst).abs() < 1e-12 * p1.runtime_h);
    assert!(p1.runtime_h < p0.runtime_h);
}

#[test]
fn the_screening_checks_read_the_same_pitch_range_and_rows_as_the_full_checks() {
    // A fixes candidate is screened with the gait scope (linkages, pitch
    // sweeps, section, structure) and confirmed in full only if it passes:
    // the screen must see the same linkage, section and structural rows,
    // and a pitch range at most its bisection tolerance short of the full
    // one (never past it), so it cannot reject a servo the full checks pass
    // for a range it does not have.
    use modgen::parts::JointAxis;
    let cat = load_builtin().unwrap();
    let full_opts = modgen::checks::CheckOptions::default();
    let screen_opts = modgen::verdict::fixes::screening_checks(&full_opts);
    for servo in ["hs55", "hs40", "mg90s", "hs311"] {
        let input = DesignInput {
            servo: Some(servo.into()),
            ..DesignInput::default()
        };
        let d = resolve(&input, &cat).unwrap();
        let built = modgen::pipeline::build(&d).unwrap();
        let full = built.clone().checked(&full_opts).unwrap();
        let screen = built.checked(&screen_opts).unwrap();
        let (f, s) = (
            full.usable_range_deg(JointAxis::Pitch),
            screen.usable_range_deg(JointAxis::Pitch),
        );
        assert!(
            s <= f + 1e-9 && s >= f - screen_opts.rom_tolerance_deg - full_opts.rom_tolerance_deg,
            "{servo}: screened {s} vs full {f}"
        );
        let fc = &full.checks.as_ref().unwrap().checks;
        let sc = &screen.checks.as_ref().unwrap().checks;
        assert!(sc.len() < fc.len(), "{servo}: the screen runs fewer checks");
        for row in sc.iter().filter(|r| !r.name.starts_with("rom_")) {
            let twin = fc.iter().find(|r| r.name == row.name).unwrap();
            assert_eq!(row, twin, "{servo}");
        }
    }
}
