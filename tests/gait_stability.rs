//! End-to-end tests of the gait's base stability (issue 7): the margins in
//! the JSON and CSV, the stability search, bad input, and `--controls`
//! rows written with four decimals (issue 8, item 5).

use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

fn modgen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_modgen"))
        .arg("gait")
        .args(args)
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
    serde_json::from_slice(&out.stdout).expect("one JSON document")
}

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("gait_stability_{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn assert_bad_input(out: &Output, field: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(err.contains(field), "names {field}: {err}");
    assert!(out.stdout.is_empty());
}

const STABLE: [&str; 6] = ["--links", "11", "--gait-angle", "30", "--joint-range", "60"];

#[test]
fn a_stable_gait_reports_its_margins_in_json_and_csv() {
    let dir = scratch("stable");
    let csv = dir.join("csv");
    let mut args = STABLE.to_vec();
    args.extend([
        "--json",
        "--no-stability-search",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let doc = json_of(&modgen(&args));
    assert_eq!(doc["feasible"], true);
    for s in doc["steps"].as_array().unwrap() {
        let st = &s["stability"];
        assert_eq!(st["base_links"], s["base_links"]);
        for key in [
            "min_tip_far_end_margin_nm",
            "min_tip_near_end_margin_nm",
            "min_slide_margin_n",
        ] {
            assert!(
                st[key].as_f64().unwrap() >= 0.0,
                "step {} {key}: {st}",
                s["step"]
            );
        }
        assert!(st["min_wedge_margin"].as_f64().unwrap() >= 0.0);
        // The weight moment is the base's weight times its centre of mass's
        // distance from the base joint (uniform links: n² m g l / 2).
        let n = st["base_links"].as_f64().unwrap();
        let mgl = 0.015 * 9.81 * 0.14;
        assert!((st["base_weight_moment_nm"].as_f64().unwrap() - n * n * mgl / 2.0).abs() < 1e-12);
    }
    let text = std::fs::read_to_string(csv.join("step6.csv")).unwrap();
    let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    for col in [
        "tip_far_end_margin_nm",
        "tip_near_end_margin_nm",
        "slide_margin_n",
        "wedge_margin",
        "group_lift_margin_n",
    ] {
        assert!(head.contains(&col), "{col} in {head:?}");
    }
}

#[test]
fn the_reference_cycle_says_which_margin_breaks_and_what_would_hold() {
    // Six links at 30°: the middle step stands on one link and tips; the
    // search names the smallest stable count and finds no stable angle on
    // six links.
    let doc = json_of(&modgen(&[
        "--json",
        "--gait-angle",
        "30",
        "--joint-range",
        "60",
    ]));
    assert_eq!(doc["feasible"], false);
    let step3 = &doc["steps"][2];
    let broken: Vec<&str> = step3["violations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["constraint"].as_str().unwrap())
        .collect();
    assert!(broken.contains(&"base_tip_far_end"), "{broken:?}");
    let tip = step3["violations"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["constraint"] == "base_tip_far_end")
        .unwrap();
    assert!(tip["value"].as_f64().unwrap() > tip["limit"].as_f64().unwrap());
    assert!(tip["time_s"].as_f64().is_some());
    let search = &doc["stability_search"];
    let n = search["smallest_stable_links"]
        .as_u64()
        .expect("a stable count");
    assert!((7..=20).contains(&n), "{n}");
    assert!(search["largest_stable_angle_deg"].is_null());
    // That count, optimised, is stable.
    let ns = n.to_string();
    let again = json_of(&modgen(&[
        "--json",
        "--gait-angle",
        "30",
        "--joint-range",
        "60",
        "--links",
        &ns,
        "--no-stability-search",
    ]));
    assert_eq!(again["feasible"], true);
}

#[test]
fn controls_written_with_four_decimals_are_accepted_and_snapped() {
    let dir = scratch("snap");
    let write = |name: &str, a: f64| {
        let rows = serde_json::json!([
            [0, 0, 0.2, 0.4, 0.6, a, a],
            [0, 0, -0.2, -0.4, -0.6, -a, -a]
        ]);
        let file = dir.join(name);
        std::fs::write(
            &file,
            serde_json::json!({"steps": [{"step": 1, "controls": rows}]}).to_string(),
        )
        .unwrap();
        file
    };
    let exact = write("exact.json", 45f64.to_radians());
    // 45° written with four decimals, as a user's file would hold it.
    let rounded = write("rounded.json", (45f64.to_radians() * 1e4).round() / 1e4);
    let run = |f: &PathBuf| {
        modgen(&[
            "--json",
            "--no-stability-search",
            "--controls",
            f.to_str().unwrap(),
        ])
    };
    let (a, b) = (json_of(&run(&exact)), json_of(&run(&rounded)));
    // Snapped: the same trajectories, the same effort.
    assert_eq!(a["steps"][0]["controls"], b["steps"][0]["controls"]);
    assert_eq!(a["steps"][0]["effort_n2m2s"], b["steps"][0]["effort_n2m2s"]);
    // 2e-3 rad off is still rejected, naming the place.
    let off = write("off.json", 45f64.to_radians() + 2e-3);
    let out = run(&off);
    assert_bad_input(&out, "controls");
    assert!(String::from_utf8_lossy(&out.stderr).contains("steps[0].controls[0][5]"));
}

#[test]
fn the_search_answers_for_the_requested_bump() {
    // The tent at 30° (peak joint 60°, the range): the search's smallest
    // stable count is below the reference bump's, walks when optimised,
    // and its largest stable angle is within what the range allows the
    // tent (half of it).
    let tent = [
        "--json",
        "--bump",
        "2",
        "--gait-angle",
        "30",
        "--joint-range",
        "60",
    ];
    let doc = json_of(&modgen(&tent));
    assert_eq!(doc["model"]["bump_links"], 2);
    let n = doc["stability_search"]["smallest_stable_links"]
        .as_u64()
        .expect("a stable tent count");
    let reference = json_of(&modgen(
        &tent[..1]
            .iter()
            .chain(&tent[3..])
            .copied()
            .collect::<Vec<_>>(),
    ));
    assert!(reference["model"].get("bump_links").is_none());
    let n_reference = reference["stability_search"]["smallest_stable_links"]
        .as_u64()
        .expect("a stable reference count");
    assert!(n < n_reference, "tent {n}, reference {n_reference}");
    let ns = n.to_string();
    let args = [&tent[..], &["--links", &ns]].concat();
    let on_n = json_of(&modgen(&args));
    assert_eq!(on_n["feasible"], true);
    let alpha = on_n["stability_search"]["largest_stable_angle_deg"]
        .as_f64()
        .expect("a stable tent angle");
    assert!((29.99..=30.0 + 1e-9).contains(&alpha), "{alpha}");
}
