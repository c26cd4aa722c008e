//! Bad design input through `modgen build`: exit code 2, a one-line message
//! naming the field, the value and what is allowed, and nothing written.

mod common;
use common::{modgen, scratch, write};

use std::path::Path;

/// Runs `modgen build --out <fresh dir> ARGS` and asserts a bad-input exit:
/// code 2, one stderr line holding every needle, no output folder created.
fn assert_rejected(dir: &Path, args: &[&str], needles: &[&str]) {
    let out = dir.join("out");
    let out_s = out.display().to_string();
    let mut all = vec!["build", "--out", out_s.as_str()];
    all.extend_from_slice(args);
    let o = modgen(&all);
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{args:?}: one line: {err}");
    assert!(err.starts_with("modgen: "), "{err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: '{n}' not in: {err}");
    }
    assert!(
        o.stdout.is_empty(),
        "{args:?}: stdout {}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert!(!out.exists(), "{args:?}: {} was written", out.display());
}

#[test]
fn bad_flags_exit_2_naming_field_value_and_allowed() {
    let dir = scratch("flags");
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["--servo", "hs99"],
            &["servo: unknown servo 'hs99'", "known: ", "hs55"],
        ),
        (
            &["--battery", "aa"],
            &["battery: unknown battery 'aa'", "lipo-2s-145"],
        ),
        (
            &["--material", "unobtainium"],
            &["material: unknown material 'unobtainium'", "ie-72dc"],
        ),
        (&["--material", "abs"], &["material = abs", "casting"]),
        (
            &["--clearance", "0"],
            &["component_clearance_mm = 0", "more than 0"],
        ),
        (
            &["--clearance", "-0.5"],
            &["component_clearance_mm = -0.5", "more than 0"],
        ),
        (
            &["--wall", "2"],
            &["wall_mm = 2", "at least the cutter diameter (3.175 mm)"],
        ),
        (
            &["--wall", "3.5", "--cutter", "4"],
            &["wall_mm = 3.5", "cutter diameter (4 mm)"],
        ),
        (
            &["--cutter", "0"],
            &["cutter_diameter_mm = 0", "more than 0"],
        ),
        (&["--modules", "0"], &["modules = 0", "1 to 64"]),
        (&["--pin-diameter", "-3"], &["pin_diameter_mm = -3"]),
        (&["--joint-range", "0"], &["joint_range_deg = 0"]),
    ];
    for (args, needles) in cases {
        assert_rejected(&dir, args, needles);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_design_files_exit_2_naming_the_key() {
    let dir = scratch("files");
    let unknown = write(&dir, "unknown.toml", "servo = \"hs55\"\nwal_mm = 3.5\n");
    assert_rejected(&dir, &["--design", &unknown], &["unknown.toml", "wal_mm"]);
    let typed = write(&dir, "typed.toml", "modules = \"six\"\n");
    assert_rejected(&dir, &["--design", &typed], &["typed.toml"]);
    let bad_value = write(&dir, "bad-value.toml", "component_clearance_mm = 0.0\n");
    assert_rejected(
        &dir,
        &["--design", &bad_value],
        &["component_clearance_mm = 0"],
    );
    assert_rejected(
        &dir,
        &["--design", "/nonexistent/modgen/design.toml"],
        &["/nonexistent/modgen/design.toml"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn flags_override_the_design_file() {
    let dir = scratch("override");
    // The file's good value is overridden by a bad flag: the flag's value is reported.
    let good = write(&dir, "good.toml", "servo = \"sg90\"\nmodules = 4\n");
    assert_rejected(
        &dir,
        &["--design", &good, "--modules", "0"],
        &["modules = 0"],
    );
    assert_rejected(
        &dir,
        &["--design", &good, "--servo", "nosuch"],
        &["unknown servo 'nosuch'"],
    );
    // The file's bad value is overridden by a good flag: resolution passes.
    let bad = write(&dir, "bad.toml", "servo = \"nosuch\"\nmodules = 0\n");
    let out = dir.join("out").display().to_string();
    let o = modgen(&[
        "build",
        "--out",
        &out,
        "--design",
        &bad,
        "--servo",
        "hs55",
        "--modules",
        "6",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "the flags fixed every bad value: {err}");
    let urdf = std::fs::read_to_string(dir.join("out/reports/robot.urdf")).unwrap();
    assert!(
        urdf.contains("modgen_snake_6"),
        "the --modules flag won over the file"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn servo_too_big_for_any_layout_exits_2() {
    let dir = scratch("too-big");
    let cat = write(
        &dir,
        "giant.toml",
        r#"
[[servo]]
name = "giant"
model = "quarter-scale servo"
body_mm = [40.0, 60.0, 20.0]
mass_g = 60.0
ear_span_mm = 54.0
ear_thickness_mm = 2.5
ear_underside_z_mm = 12.0
mount_hole_diameter_mm = 4.0
shaft_from_near_end_mm = 10.0
shaft_top_z_mm = 26.0
horn_radius_mm = 12.0
travel_deg = 45.0
stall_current_a = 2.0
gears = "metal"
ratings = [{ volts = 6.0, stall_torque_kg_cm = 20.0, speed_s_per_60deg = 0.2 }]
price_usd = [{ qty = 1, usd = 30.0 }]
estimate = true
"#,
    );
    assert_rejected(
        &dir,
        &["--catalog", &cat, "--servo", "giant"],
        &[
            "servo = giant",
            "too big for any layout",
            "max_width_mm = 60",
        ],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn malformed_user_catalog_in_build_exits_2() {
    let dir = scratch("bad-catalog");
    let cat = write(&dir, "cat.toml", "[[battery]]\nname = \"b\"\ncolour = 1\n");
    assert_rejected(&dir, &["--catalog", &cat], &["cat.toml"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn tooling_board_is_not_a_casting_material() {
    let dir = scratch("tooling-as-part");
    assert_rejected(
        &dir,
        &["--material", "tooling-board-md"],
        &["material = tooling-board-md", "casting"],
    );
}

#[test]
fn design_file_with_a_syntax_error_names_the_file() {
    let dir = scratch("syntax");
    let p = write(&dir, "design.toml", "servo = \"hs55\"\nwall_mm = [\n");
    assert_rejected(&dir, &["--design", &p], &["design file", "design.toml"]);
}

#[test]
fn walls_too_thick_for_the_width_limit_name_the_wall_not_the_servo() {
    let dir = scratch("thick-walls");
    assert_rejected(
        &dir,
        &["--clearance", "4.5", "--wall", "12"],
        &["wall_mm = 12", "max_width_mm = 60"],
    );
    // Thick walls also lengthen the yaw lever past a horn crank (wall 6 mm
    // and up on the HS-55), so the limit case is a thinner wall: too wide
    // for 40 mm, and through once the limit allows its 41.2 mm.
    assert_rejected(
        &dir,
        &["--clearance", "5", "--wall", "4.6", "--max-width", "40"],
        &["wall_mm = 4.6", "max_width_mm = 40"],
    );
    let out = dir.join("allowed").display().to_string();
    let o = modgen(&[
        "build",
        "--clearance",
        "5",
        "--wall",
        "4.6",
        "--max-width",
        "45",
        "--out",
        &out,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}
