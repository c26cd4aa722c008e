//! Bad input: exit code 2, a one-line message naming the field, the value
//! and what is allowed, and nothing written.

mod common;
use common::*;

fn rejects(name: &str, args: &[&str], expect: &[&str]) {
    let dir = scratch(name);
    let mut all: Vec<&str> = vec!["build", "--out", dir.to_str().unwrap()];
    all.extend_from_slice(args);
    let out = modgen(&all);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{name}: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{name}: not one line: {err}"
    );
    assert!(err.starts_with("modgen: "), "{err}");
    for e in expect {
        assert!(err.contains(e), "{name}: expected '{e}' in: {err}");
    }
    assert!(
        files_below(&dir)
            .iter()
            .all(|p| p.extension().is_some_and(|e| e == "toml")),
        "{name}: wrote {:?}",
        files_below(&dir)
    );
}

fn write(dir_name: &str, file: &str, text: &str) -> String {
    let dir = scratch(&format!("{dir_name}_in"));
    let p = dir.join(file);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn unknown_servo() {
    rejects(
        "unknown_servo",
        &["--servo", "hs99"],
        &["servo", "hs99", "hs55"],
    );
}

#[test]
fn unknown_battery_and_material() {
    rejects(
        "unknown_battery",
        &["--battery", "nope"],
        &["battery", "nope", "lipo-2s-145"],
    );
    rejects(
        "unknown_material",
        &["--material", "steel"],
        &["material", "steel", "ie-72dc"],
    );
}

#[test]
fn tooling_board_is_not_a_casting_material() {
    rejects(
        "tooling_as_part",
        &["--material", "tooling-board-md"],
        &["material", "tooling-board-md", "casting"],
    );
}

#[test]
fn negative_or_zero_dimensions() {
    rejects(
        "neg_clearance",
        &["--clearance", "-0.5"],
        &["component_clearance_mm", "-0.5", "more than 0"],
    );
    rejects(
        "zero_pin",
        &["--pin-diameter", "0"],
        &["pin_diameter_mm", "0"],
    );
    rejects(
        "zero_modules",
        &["--modules", "0"],
        &["modules", "0", "1 to 64"],
    );
}

#[test]
fn wall_thinner_than_the_cutter() {
    rejects(
        "thin_wall",
        &["--wall", "2.0"],
        &["wall_mm", "2", "cutter diameter (3.175 mm)"],
    );
    rejects(
        "big_cutter",
        &["--cutter", "6.35"],
        &["wall_mm", "3.2", "6.35"],
    );
}

#[test]
fn servo_too_big_for_any_layout() {
    let cat = write("too_big", "big.toml", include_str!("data/big_servo.toml"));
    rejects(
        "too_big",
        &["--catalog", &cat, "--servo", "standard-servo"],
        &[
            "servo",
            "standard-servo",
            "too big for any layout",
            "max_width_mm",
        ],
    );
}

#[test]
fn malformed_design_file() {
    let p = write(
        "bad_design",
        "design.toml",
        "servo = \"hs55\"\nwall_mm = [\n",
    );
    rejects(
        "bad_design",
        &["--design", &p],
        &["design file", "design.toml"],
    );
    let p = write(
        "unknown_key",
        "design.toml",
        "servo = \"hs55\"\nwal_mm = 3.5\n",
    );
    rejects("unknown_key", &["--design", &p], &["wal_mm"]);
    rejects(
        "missing_design",
        &["--design", "/nonexistent/design.toml"],
        &["design file", "/nonexistent/design.toml"],
    );
}

#[test]
fn design_file_values_are_validated_and_flags_override_them() {
    let p = write("design_thin", "design.toml", "wall_mm = 1.0\n");
    rejects("design_thin", &["--design", &p], &["wall_mm", "1"]);
    // A flag overrides the file's bad value, so the build goes through.
    let dir = scratch("design_override");
    let out = modgen(&[
        "build",
        "--design",
        &p,
        "--wall",
        "3.5",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn malformed_catalog_file() {
    let p = write("bad_catalog", "cat.toml", "[[servo]]\nname = \"x\"\n");
    rejects("bad_catalog", &["--catalog", &p], &["catalog", "cat.toml"]);
}

#[test]
fn walls_too_thick_for_the_width_limit_name_the_wall_not_the_servo() {
    rejects(
        "thick_walls",
        &["--clearance", "4.5", "--wall", "12"],
        &["wall_mm = 12", "max_width_mm = 60"],
    );
    // Raising the limit lets the same design through.
    let dir = scratch("thick_walls_allowed");
    let out = modgen(&[
        "build",
        "--clearance",
        "4.5",
        "--wall",
        "12",
        "--max-width",
        "80",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
