//! End-to-end tests of `modgen gait` (issue 3): the JSON document, the
//! controls round trip, CSV output and the mass feed (bad input: the
//! table in tests/cli_errors.rs).

use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

/// `modgen gait` without the stability search (tests/gait_stability.rs
/// covers it; here it would only cost time).
fn modgen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_modgen"))
        .arg("gait")
        .args(args)
        .arg("--no-stability-search")
        .output()
        .expect("run modgen")
}

fn json_of(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is exactly one JSON document")
}

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("gait_cli_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn reference_gait_json_has_every_step_and_the_cycle_totals() {
    // The reference model's optimum (no stability constraints): every
    // step meets the reference constraints; steps 2-4 are flagged for
    // tipping their base (issue 7), and only for stability (steps 1 and 5
    // come within the 10 % reserve as well, step 4 slides).
    let doc = json_of(&modgen(&["--json", "--no-stability"]));
    let steps = doc["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 5);
    let mut sum = 0.0;
    for (i, s) in steps.iter().enumerate() {
        assert_eq!(s["step"], i + 1);
        let names = violation_names(s);
        assert!(
            names.iter().all(|n| [
                "base_tip_far_end",
                "base_tip_near_end",
                "base_slide",
                "tip_wedge",
                "group_lift"
            ]
            .contains(&n.as_str())),
            "step {}: {names:?}",
            i + 1
        );
        if (1..=3).contains(&i) {
            assert_eq!(s["feasible"], false, "step {} tips its base", i + 1);
        }
        let driven = s["driven_joints"].as_u64().unwrap() as usize;
        assert_eq!(s["controls"].as_array().unwrap().len(), driven);
        assert_eq!(s["peak_torque_nm"].as_array().unwrap().len(), driven);
        assert_eq!(s["rms_torque_nm"].as_array().unwrap().len(), driven);
        assert!(s["min_normal_force_n"].as_f64().unwrap() > 0.0);
        let o = &s["optimisation"];
        assert!(
            o["effort_end_n2m2s"].as_f64().unwrap() < o["effort_start_n2m2s"].as_f64().unwrap()
        );
        assert_eq!(o["constraints_satisfied"], s["feasible"]);
        sum += s["effort_n2m2s"].as_f64().unwrap();
    }
    assert_eq!(steps[0]["mechanism"], "M1", "closed step 1 is the cheaper");
    assert_eq!(steps[3]["mirrored"], true);
    assert!((doc["total_effort_n2m2s"].as_f64().unwrap() - sum).abs() < 1e-15);
    let advance = 2.0 * 0.14 * (1.0 - 45f64.to_radians().cos());
    assert!((doc["advance_m"].as_f64().unwrap() - advance).abs() < 1e-12);
    assert!((doc["speed_m_s"].as_f64().unwrap() - advance / 5.0).abs() < 1e-12);
}

#[test]
fn controls_round_trip_reproduces_the_optimised_efforts() {
    let doc = json_of(&modgen(&["--json", "--steps", "1,3"]));
    let steps: Vec<Value> = doc["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| serde_json::json!({"step": s["step"], "controls": s["controls"]}))
        .collect();
    let dir = scratch("roundtrip");
    let file = dir.join("controls.json");
    std::fs::write(&file, serde_json::json!({ "steps": steps }).to_string()).unwrap();
    let again = json_of(&modgen(&["--json", "--controls", file.to_str().unwrap()]));
    for (a, b) in doc["steps"]
        .as_array()
        .unwrap()
        .iter()
        .zip(again["steps"].as_array().unwrap())
    {
        assert_eq!(a["step"], b["step"]);
        let (ea, eb) = (
            a["effort_n2m2s"].as_f64().unwrap(),
            b["effort_n2m2s"].as_f64().unwrap(),
        );
        assert!((ea - eb).abs() <= 1e-12 * ea, "{ea} vs {eb}");
        assert!(b["optimisation"].is_null());
    }
}

fn evaluate_rows(name: &str, rows: Value) -> Value {
    let dir = scratch(name);
    let file = dir.join("controls.json");
    std::fs::write(
        &file,
        serde_json::json!({"steps": [{"step": 1, "controls": rows}]}).to_string(),
    )
    .unwrap();
    json_of(&modgen(&["--json", "--controls", file.to_str().unwrap()]))
}

fn violation_names(step: &Value) -> Vec<String> {
    step["violations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["constraint"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn infeasible_controls_are_evaluated_and_flagged() {
    let a = 45f64.to_radians();
    // Joint 1 dips below the level: joint 2 goes underground.
    let out = evaluate_rows(
        "underground",
        serde_json::json!([
            [0, 0, -0.2, -0.2, -0.1, a, a],
            [0, 0, 0.2, 0.2, 0.0, -a, -a]
        ]),
    );
    let s = &out["steps"][0];
    assert_eq!(s["feasible"], false);
    assert!(s["effort_n2m2s"].as_f64().unwrap() > 0.0, "still evaluated");
    assert!(
        violation_names(s).contains(&"ground_clearance".to_string()),
        "{:?}",
        violation_names(s)
    );
    assert_eq!(out["feasible"], false);
    // Link 3 cannot reach the ground: the dynamics are undefined, flagged.
    let out = evaluate_rows(
        "asin",
        serde_json::json!([
            [0, 0, -0.4, -0.4, -0.4, a, a],
            [0, 0, -0.6, -0.7, -0.75, -a, -a]
        ]),
    );
    let s = &out["steps"][0];
    assert_eq!(s["feasible"], false);
    assert!(s["effort_n2m2s"].is_null());
    assert_eq!(violation_names(s), ["asin_domain"]);
    assert!(out["total_effort_n2m2s"].is_null());
}

#[test]
fn csv_time_series_are_written_per_step() {
    let dir = scratch("csv");
    let out = dir.join("series");
    let doc = json_of(&modgen(&[
        "--json",
        "--samples",
        "11",
        "--csv",
        out.to_str().unwrap(),
    ]));
    assert_eq!(doc["steps"].as_array().unwrap().len(), 5);
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "step1.csv",
            "step2.csv",
            "step3.csv",
            "step4.csv",
            "step5.csv"
        ],
        "no temporary files left"
    );
    let text = std::fs::read_to_string(out.join("step3.csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 12);
    assert!(lines[0].starts_with("time_s,theta1_rad"));
    assert!(lines[0].contains("torque3_nm") && lines[0].contains("normal_force_n"));
    let cols = lines[0].split(',').count();
    assert!(lines[1..].iter().all(|l| l.split(',').count() == cols));
}

#[test]
fn mass_feed_supplies_the_link_and_joint_range() {
    let dir = scratch("feed");
    let feed = dir.join("mass.json");
    std::fs::write(&feed, r#"{"link": {"length_m": 0.1, "mass_kg": 0.02, "izz_kg_m2": 2.5e-5}, "joint_range_deg": {"pitch": 60}}"#).unwrap();
    let f = feed.to_str().unwrap();
    let doc = json_of(&modgen(&["--json", "--mass-feed", f, "--steps", "1"]));
    assert_eq!(doc["model"]["link_length_m"], 0.1);
    assert_eq!(doc["model"]["link_izz_kg_m2"], 2.5e-5);
    assert!((doc["model"]["joint_range_rad"].as_f64().unwrap() - 60f64.to_radians()).abs() < 1e-15);
    let doc = json_of(&modgen(&[
        "--json",
        "--mass-feed",
        f,
        "--steps",
        "1",
        "--joint-range",
        "50",
    ]));
    assert!((doc["model"]["joint_range_rad"].as_f64().unwrap() - 50f64.to_radians()).abs() < 1e-15);
}

#[test]
fn open_step_one_and_other_link_counts_run() {
    let doc = json_of(&modgen(&["--json", "--steps", "1", "--step1", "open"]));
    assert_eq!(doc["steps"][0]["mechanism"], "M1 open");
    assert_eq!(doc["steps"][0]["controls"].as_array().unwrap().len(), 3);
    assert!(doc["steps"][0]["min_normal_force_n"].is_null());
    let doc = json_of(&modgen(&["--json", "--links", "8"]));
    assert_eq!(doc["steps"].as_array().unwrap().len(), 7);
    assert!(
        (doc["speed_m_s"].as_f64().unwrap() - doc["advance_m"].as_f64().unwrap() / 7.0).abs()
            < 1e-15
    );
}

#[test]
fn text_summary_is_printed_without_json() {
    let out = modgen(&["--steps", "2"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("step 2 M2") && text.contains("total effort"),
        "{text}"
    );
}

#[test]
fn tent_gait_json_names_its_bump_and_round_trips_its_controls() {
    // --bump 2 on six links: six steps (N − b + 2), the tent's mechanisms,
    // the bump in the model block (the reference document has none), the
    // same advance 2 l (1 − cos α) over a cycle of six steps.
    // The tent's peak joint turns 2α = 90°: the range must allow it.
    let tent = ["--bump", "2", "--joint-range", "90"];
    let doc = json_of(&modgen(
        &[&tent[..], &["--json", "--no-stability"]].concat(),
    ));
    assert_eq!(doc["model"]["bump_links"], 2);
    let names: Vec<&str> = doc["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["mechanism"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["T1", "T2", "T3", "T3", "T2", "T1"]);
    let reference = json_of(&modgen(&["--json", "--no-stability"]));
    assert!(reference["model"].get("bump_links").is_none());
    assert_eq!(doc["advance_m"], reference["advance_m"]);
    assert_eq!(doc["cycle_time_s"], 6.0);
    // The optimised controls, evaluated, give the same efforts.
    let dir = scratch("tent_controls");
    let path = dir.join("controls.json");
    std::fs::write(&path, serde_json::to_vec(&doc).unwrap()).unwrap();
    let controls = ["--json", "--controls", path.to_str().unwrap()];
    let again = json_of(&modgen(&[&tent[..], &controls[..]].concat()));
    for (a, b) in doc["steps"]
        .as_array()
        .unwrap()
        .iter()
        .zip(again["steps"].as_array().unwrap())
    {
        let (ea, eb) = (
            a["effort_n2m2s"].as_f64().unwrap(),
            b["effort_n2m2s"].as_f64().unwrap(),
        );
        assert!(
            (ea - eb).abs() <= 1e-12 * ea,
            "step {}: {ea} vs {eb}",
            a["step"]
        );
        // Closed chains: one passive joint at the tip, one more into T3's
        // flat group.
        let joints = a["global_joints"].as_array().unwrap().len();
        let passive = 1 + usize::from(a["mechanism"] == "T3");
        assert_eq!(a["driven_joints"], joints - passive, "step {}", a["step"]);
    }
}
