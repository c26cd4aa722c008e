//! End-to-end tests of `modgen molds`: watertight pieces (own check and
//! admesh), the volume identity of each mold, an independent kernel
//! (manifold3d) agreeing on the volumes and on no overlap, and bad input.

mod common;
use common::*;
use serde_json::Value;
use std::process::Command;

fn molds(name: &str, extra: &[&str]) -> (std::path::PathBuf, Value) {
    let dir = scratch(name);
    let mut args = vec!["molds", "--json", "--out", dir.to_str().unwrap()];
    args.extend_from_slice(extra);
    let out = modgen(&args);
    assert!(
        out.status.success(),
        "molds failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: Value = serde_json::from_slice(&out.stdout).expect("one JSON document");
    (dir, doc)
}

#[test]
fn reference_molds_tile_their_blocks_and_pass_admesh_and_manifold3d() {
    let (dir, doc) = molds("molds_reference", &[]);
    let set = &doc["molds"];
    let molds = set["molds"].as_array().unwrap();
    assert!(molds.len() >= 2, "a stage-1 mold per casing half");
    for m in molds {
        let name = m["name"].as_str().unwrap();
        let pieces: f64 = m["pieces"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["volume_m3"].as_f64().unwrap())
            .sum();
        let block = m["block_volume_m3"].as_f64().unwrap();
        let cavity = m["casting_volume_m3"].as_f64().unwrap();
        let inserts = m["insert_volume_m3"].as_f64().unwrap();
        // Block = pieces + cavity (part, sprue, vents) + inserts, to 0.05 mm3.
        assert!(
            (block - pieces - cavity - inserts).abs() < 0.05e-9,
            "{name}: {block} vs {pieces} + {cavity} + {inserts}"
        );
        // The casting is the part plus the sprue and vents.
        assert!(cavity > m["part_volume_m3"].as_f64().unwrap(), "{name}");
        for p in m["pieces"].as_array().unwrap() {
            let stem = p["file_stem"].as_str().unwrap();
            let path = dir.join(format!("molds/{stem}.stl"));
            assert!(path.is_file(), "{stem}");
            // A piece not cut from one side is flagged, never silently passed.
            assert!(
                p["machining_side"].is_object() != p["machining_flag"].is_string(),
                "{stem}: {p}"
            );
        }
    }
    for c in set["checks"].as_array().unwrap() {
        let n = c["name"].as_str().unwrap();
        if n.starts_with("mold_watertight_") || n.starts_with("mold_volume_identity_") {
            assert!(c["pass"].as_bool().unwrap(), "{c}");
        }
    }
    require_tool("admesh");
    for f in files_below(&dir.join("molds")) {
        if f.extension().is_some_and(|e| e == "stl") {
            let out = Command::new("admesh")
                .arg("--exact")
                .arg(&f)
                .output()
                .unwrap();
            let text = String::from_utf8_lossy(&out.stdout);
            for key in ["Edges fixed", "Facets removed", "Facets added"] {
                let line = text
                    .lines()
                    .find(|l| l.contains(key))
                    .unwrap_or_else(|| panic!("{key}: {text}"));
                assert!(line.trim_end().ends_with(" 0"), "{}: {line}", f.display());
            }
        }
    }
    require_tool("python3");
    let script = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/validators/manifold_molds.py"
    );
    let out = Command::new("python3")
        .arg(script)
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "manifold3d failed (run bash .ci/setup): {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let check: Value = serde_json::from_slice(&out.stdout).unwrap();
    for m in check["molds"].as_array().unwrap() {
        assert!(m["overlap_mm3"].as_f64().unwrap() < 0.05, "{m}");
        for p in m["pieces"].as_array().unwrap() {
            assert_eq!(p["status"], "No error", "{p}");
            let (v, ours) = (
                p["volume_mm3"].as_f64().unwrap(),
                p["manifest_mm3"].as_f64().unwrap(),
            );
            // float32 STL coordinates: agreement to 1e-6 relative.
            assert!((v - ours).abs() <= 1e-6 * ours.abs() + 1e-6, "{p}");
        }
    }
}

#[test]
fn changing_the_servo_or_the_wall_changes_the_tooling() {
    let (_, a) = molds("molds_ref_small", &[]);
    let (_, b) = molds("molds_wall", &["--wall", "3.6"]);
    let vol = |d: &Value| d["molds"]["molds"][0]["part_volume_m3"].as_f64().unwrap();
    let block = |d: &Value| d["molds"]["molds"][0]["block_volume_m3"].as_f64().unwrap();
    assert!(vol(&b) > vol(&a), "thicker walls cast more urethane");
    assert!(block(&b) > block(&a), "and need a larger block");
}

#[test]
fn bad_mold_parameters_exit_2_naming_the_field_and_write_nothing() {
    for (flag, value, field) in [
        ("--shrinkage", "-1", "shrinkage_percent"),
        ("--margin", "5", "mold_margin_mm"),
        ("--pin-clearance", "0.5", "pin_interface_clearance_mm"),
    ] {
        let dir = scratch(&format!("molds_bad_{field}"));
        let out = modgen(&["molds", flag, value, "--out", dir.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{flag} {value}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(field) && err.lines().count() == 1, "{err}");
        assert!(
            files_below(&dir).is_empty(),
            "nothing written for {flag} {value}"
        );
    }
}
