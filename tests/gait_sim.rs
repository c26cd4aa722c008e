//! The gait model against an independent contact simulation (issue 7,
//! item 4): `modgen gait --json --csv` replayed in MuJoCo by
//! `tests/sim/planar_chain.py` (a planar chain of the same links on a
//! Coulomb floor, driven joints PD-tracking the CSV trajectories, passive
//! joints free; its choices are in its docstring).
//!
//! mujoco comes from PyPI through `.ci/setup`; without it these tests fail.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("gait_sim_{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn require_mujoco() {
    let ok = Command::new("python3")
        .args(["-c", "import mujoco, numpy"])
        .status()
        .map(|s| s.success())
        .unwrap_or(false);
    assert!(
        ok,
        "python3 cannot import mujoco: run `bash .ci/setup` (pip install mujoco)"
    );
}

/// Optimises a gait with `args`, writes its JSON and CSV into a scratch
/// folder and returns the folder.
fn gait(name: &str, args: &[&str]) -> PathBuf {
    let dir = scratch(name);
    let csv = dir.join("csv");
    let out = Command::new(env!("CARGO_BIN_EXE_modgen"))
        .arg("gait")
        .args(args)
        .args([
            "--json",
            "--no-stability-search",
            "--csv",
            csv.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "modgen gait {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::write(dir.join("gait.json"), &out.stdout).unwrap();
    dir
}

/// Replays a gait folder in MuJoCo.
fn simulate(dir: &Path, extra: &[&str]) -> Value {
    require_mujoco();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/sim/planar_chain.py");
    let out = Command::new("python3")
        .arg(script)
        .arg(dir.join("gait.json"))
        .arg(dir.join("csv"))
        .args(extra)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "simulation: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

/// Checks a welded replay against the model: the advance within 2 %, and
/// the RMS torque of every joint carrying a tenth of its step's largest RMS
/// or more within `worst` of the model's, their relative errors within
/// `rms` as an RMS over those joints and all steps; the welded base stays
/// on the floor. Returns (worst, RMS) relative error for the messages.
fn assert_welded_matches_the_model(sim: &Value, worst: f64, rms: f64) -> (f64, f64) {
    let ratio = f(&sim["advance_ratio"]);
    assert!((ratio - 1.0).abs() < 0.02, "advance ratio {ratio}");
    let mut errors = Vec::new();
    for s in sim["steps"].as_array().unwrap() {
        let simulated: Vec<f64> = s["rms_torque_nm"]
            .as_array()
            .unwrap()
            .iter()
            .map(f)
            .collect();
        let model: Vec<f64> = s["rms_torque_model_nm"]
            .as_array()
            .unwrap()
            .iter()
            .map(f)
            .collect();
        let largest = model.iter().cloned().fold(0.0, f64::max);
        for (j, (a, b)) in simulated.iter().zip(&model).enumerate() {
            // Joints carrying a tenth of the step's largest RMS or more.
            if *b >= 0.1 * largest {
                let e = (a - b) / b;
                assert!(
                    e.abs() <= worst,
                    "step {} joint {}: simulated RMS {a} N·m, model {b} N·m",
                    s["step"],
                    j + 1
                );
                errors.push(e);
            }
        }
        assert!(f(&s["base_lift_m"]) < 2e-3, "welded base moved: {s}");
    }
    assert!(!errors.is_empty());
    let largest = errors.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    let spread = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
    assert!(
        spread <= rms,
        "RMS torque errors: {spread} as an RMS over {} joints (worst {largest})",
        errors.len()
    );
    (largest, spread)
}

#[test]
fn welded_base_reproduces_the_models_advance_and_rms_torques() {
    // Measured: advance 0.9998 of the model's, RMS torques within 15 %
    // (worst joint) and 5.8 % (RMS over the joints and steps).
    let dir = gait("welded", &["--no-stability"]);
    let sim = simulate(&dir, &["--weld-base"]);
    assert_welded_matches_the_model(&sim, 0.2, 0.1);
}

#[test]
fn a_stable_gait_with_its_base_welded_makes_the_models_advance_and_torques() {
    // The stable 11-link gait of the free-base test below, welded:
    // measured advance 0.9995, RMS torques within 17 % (worst joint: the
    // last driven joint of the tail-side steps) and 6.1 % (RMS).
    let dir = gait("stable_welded", STABLE);
    let sim = simulate(&dir, &["--weld-base"]);
    assert_welded_matches_the_model(&sim, 0.2, 0.1);
}

/// An 11-link gait at 30° with a 60° joint range, stable by the model.
const STABLE: &[&str] = &["--links", "11", "--gait-angle", "30", "--joint-range", "60"];

#[test]
fn reference_cycle_without_stability_tips_its_base_and_falls_short() {
    let dir = gait("reference", &["--no-stability"]);
    let sim = simulate(&dir, &[]);
    let l = 0.14;
    // The far end of some base lifts by several centimetres ...
    assert!(
        f(&sim["max_base_lift_m"]) > 0.1 * l,
        "max base lift {}",
        sim["max_base_lift_m"]
    );
    // ... and the robot makes well under the predicted advance at mu 0.4.
    let ratio = f(&sim["advance_ratio"]);
    assert!(ratio < 0.75, "advance ratio {ratio}");
}

#[test]
fn a_gait_the_model_calls_stable_keeps_its_base_down_and_walks() {
    let dir = gait("stable", STABLE);
    let doc: Value =
        serde_json::from_slice(&std::fs::read(dir.join("gait.json")).unwrap()).unwrap();
    assert_eq!(doc["feasible"], true, "the model calls it stable");
    let sim = simulate(&dir, &[]);
    let l = 0.14;
    // Every base stays within 1 % of l of the floor (measured 0.15 mm; the
    // unstable reference lifts by 4-9 cm) ...
    assert!(
        f(&sim["max_base_lift_m"]) < 0.01 * l,
        "max base lift {}",
        sim["max_base_lift_m"]
    );
    // ... and the robot makes its predicted advance, within the issue's
    // 10 %: measured 1.003 of 2 l (1 - cos α).
    let ratio = f(&sim["advance_ratio"]);
    assert!((ratio - 1.0).abs() < 0.1, "advance ratio {ratio}");
}

/// The two-link tent (`--bump 2`) at 30° with a 60° joint range (its peak
/// joint turns 2α = 60°).
const TENT: [&str; 6] = ["--bump", "2", "--gait-angle", "30", "--joint-range", "60"];

#[test]
fn a_tent_gait_the_model_calls_stable_keeps_its_base_down_and_walks() {
    // Eight links: the smallest count the search finds stable at 30°.
    let args = [&TENT[..], &["--links", "8"]].concat();
    let dir = gait("tent_stable", &args);
    let doc: Value =
        serde_json::from_slice(&std::fs::read(dir.join("gait.json")).unwrap()).unwrap();
    assert_eq!(doc["feasible"], true, "the model calls it stable");
    assert_eq!(doc["model"]["bump_links"], 2);
    let sim = simulate(&dir, &[]);
    let l = 0.14;
    // Measured 0.03 mm.
    assert!(
        f(&sim["max_base_lift_m"]) < 0.01 * l,
        "max base lift {}",
        sim["max_base_lift_m"]
    );
    // Measured 1.006 of 2 l (1 − cos α); the 10 %.
    let ratio = f(&sim["advance_ratio"]);
    assert!((ratio - 1.0).abs() < 0.1, "advance ratio {ratio}");
}

#[test]
fn a_tent_on_six_links_tips_its_base_in_the_steps_the_model_flags() {
    // The reference model's optimum (no stability constraints): the middle
    // steps stand on two links. Every step the model calls stable keeps
    // its base within 1 % of l of the floor in the simulation (measured
    // under 0.5 mm), and the base lifts by a tenth of l or more in a step
    // the model flags for tipping (measured 10 cm in step 4).
    let dir = gait("tent_tips", &[&TENT[..], &["--no-stability"]].concat());
    let doc: Value =
        serde_json::from_slice(&std::fs::read(dir.join("gait.json")).unwrap()).unwrap();
    let sim = simulate(&dir, &[]);
    let l = 0.14;
    let mut flagged_lift = 0.0f64;
    for (model, simulated) in doc["steps"]
        .as_array()
        .unwrap()
        .iter()
        .zip(sim["steps"].as_array().unwrap())
    {
        let lift = f(&simulated["base_lift_m"]);
        let tips = model["violations"]
            .as_array()
            .unwrap()
            .iter()
            .any(|v| v["constraint"] == "base_tip_far_end");
        if model["feasible"] == true {
            assert!(lift < 0.01 * l, "step {}: lift {lift} m", model["step"]);
        }
        if tips {
            flagged_lift = flagged_lift.max(lift);
        }
    }
    assert!(
        flagged_lift > 0.1 * l,
        "largest flagged lift {flagged_lift}"
    );
    // Welded, the same trajectories make the model's advance (measured
    // within 0.2 %).
    let welded = simulate(&dir, &["--weld-base"]);
    let ratio = f(&welded["advance_ratio"]);
    assert!((ratio - 1.0).abs() < 0.02, "welded advance ratio {ratio}");
}
