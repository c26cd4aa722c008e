//! The CLI error table: every documented bad input, end to end through the
//! binary, with its exit code and the fragments its message must hold (the
//! field, the value and what is allowed). The README's exit-code section
//! points here; a new documented error gets a row.
//!
//! For every row: the exit code matches, the message is printed once on
//! stderr prefixed `modgen: ` (clap's own usage errors excepted: they are
//! clap's format, several lines naming the flag), and a rejected `build`
//! writes nothing: its `--out` folder does not appear.

mod common;
use common::*;
use std::path::Path;
use std::process::Command;

/// Where a row's message comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Source {
    /// modgen's own one-line error, `modgen: …`.
    Modgen,
    /// clap's argument parser (unknown flag, not a number, bad choice).
    Clap,
}

/// One documented bad input.
struct Row {
    /// Command-line arguments; files named in them are made from `files`.
    args: &'static [&'static str],
    /// Files written into the row's folder first: (name, contents).
    files: &'static [(&'static str, &'static str)],
    /// Expected exit code.
    code: i32,
    /// Every fragment must appear in stderr.
    says: &'static [&'static str],
    /// Who prints it.
    source: Source,
}

const fn row(args: &'static [&'static str], code: i32, says: &'static [&'static str]) -> Row {
    Row {
        args,
        files: &[],
        code,
        says,
        source: Source::Modgen,
    }
}

const fn with_files(
    args: &'static [&'static str],
    files: &'static [(&'static str, &'static str)],
    code: i32,
    says: &'static [&'static str],
) -> Row {
    Row {
        args,
        files,
        code,
        says,
        source: Source::Modgen,
    }
}

const fn clap(args: &'static [&'static str], says: &'static [&'static str]) -> Row {
    Row {
        args,
        files: &[],
        code: 2,
        says,
        source: Source::Clap,
    }
}

const BIG_SERVO: &str = include_str!("data/big_servo.toml");
const ALLOWED_RANGE: &str = "allowed: more than";

/// The table. `build` rows get `--out out` added; exit 2 rows must leave no
/// `out` folder behind.
#[rustfmt::skip]
const TABLE: &[Row] = &[
    // Unknown catalog names: the field, the name, the known names.
    row(&["build", "--servo", "hs99"], 2, &["servo: unknown servo 'hs99'", "known: ", "hs55"]),
    row(&["build", "--battery", "aaa"], 2, &["battery: unknown battery 'aaa'", "lipo-2s-145"]),
    row(&["build", "--board", "arduino"], 2, &["board: unknown board 'arduino'", "pic12-board"]),
    row(&["build", "--switch", "reed"], 2, &["switch: unknown switch 'reed'", "toggle-3way"]),
    row(&["build", "--material", "unobtainium"], 2, &["material: unknown material 'unobtainium'", "ie-72dc"]),
    row(&["build", "--material", "abs"], 2, &["material = abs", "a casting material"]),
    // Numbers out of range: field = value: what is allowed.
    row(&["build", "--modules", "0"], 2, &["modules = 0", "allowed: 1 to 64"]),
    row(&["build", "--modules", "65"], 2, &["modules = 65", "allowed: 1 to 64"]),
    row(&["build", "--clearance", "0"], 2, &["component_clearance_mm = 0", ALLOWED_RANGE, "at most 5 mm"]),
    row(&["build", "--clearance", "-0.5"], 2, &["component_clearance_mm = -0.5", ALLOWED_RANGE]),
    row(&["build", "--clearance", "6"], 2, &["component_clearance_mm = 6", "at most 5 mm"]),
    row(&["build", "--wall", "0"], 2, &["wall_mm = 0", ALLOWED_RANGE, "at most 20 mm"]),
    row(&["build", "--wall", "2"], 2, &["wall_mm = 2", "at least the cutter diameter (3.175 mm)"]),
    row(&["build", "--cutter", "0"], 2, &["cutter_diameter_mm = 0", "at most 25.4 mm"]),
    row(&["build", "--cutter", "30"], 2, &["cutter_diameter_mm = 30", "at most 25.4 mm"]),
    row(&["build", "--joint-gap", "0"], 2, &["joint_gap_mm = 0", "at most 10 mm"]),
    row(&["build", "--pin-diameter", "0.5"], 2, &["pin_diameter_mm = 0.5", "more than 1 and at most 12 mm"]),
    row(&["build", "--joint-range", "0"], 2, &["joint_range_deg = 0", "at most 90 degrees"]),
    row(&["build", "--joint-range", "91"], 2, &["joint_range_deg = 91", "at most 90 degrees"]),
    row(&["build", "--max-width", "5"], 2, &["max_width_mm = 5", "more than 10 and at most 500 mm"]),
    row(&["build", "--max-width", "20"], 2, &["servo = hs55", "too big for any layout", "max_width_mm = 20 mm"]),
    row(&["check", "--wall", "-1"], 2, &["wall_mm = -1", ALLOWED_RANGE]),
    // Check limits.
    row(&["build", "--max-section", "0"], 2, &["--max-section = 0", "allowed: more than 0"]),
    row(&["build", "--gait-angle", "0"], 2, &["--gait-angle = 0", "at most 90"]),
    row(&["build", "--safety-factor", "0"], 2, &["--safety-factor = 0", "allowed: more than 0 and at most 100"]),
    row(&["check", "--safety-factor", "-1"], 2, &["--safety-factor = -1", "allowed: more than 0"]),
    row(&["check", "--cutters", "em-nope"], 2, &["--cutters = em-nope", "allowed: catalog cutters", "em-eighth-ball-long"]),
    // Design files.
    with_files(&["build", "--design", "d.toml"], &[("d.toml", "wal_mm = 3.0\n")], 2,
        &["design file 'd.toml'", "unknown field `wal_mm`", "expected one of", "wall_mm"]),
    with_files(&["build", "--design", "d.toml"], &[("d.toml", "servo = \"hs55\"\nmodules = \"six\"\n")], 2,
        &["design file 'd.toml'", "line 2, modules", "expected u32"]),
    with_files(&["build", "--design", "d.toml"], &[("d.toml", "servo = [\n")], 2,
        &["design file 'd.toml'", "line 1"]),
    with_files(&["build", "--design", "d.toml"], &[("d.toml", "tooling_material = \"ie-72dc\"\n")], 2,
        &["tooling_material = ie-72dc", "a mold tooling material"]),
    with_files(&["build", "--design", "d.toml"], &[("d.toml", "bore_clearance_mm = 2.0\n")], 2,
        &["bore_clearance_mm = 2", "at most 1 mm"]),
    with_files(&["build", "--design", "d.toml"], &[("d.toml", "lightening_margin_mm = 2.0\n")], 2,
        &["lightening_margin_mm = 2", "at least the cutter diameter (3.175 mm)", "at most 20 mm"]),
    with_files(&["build", "--design", "d.toml"], &[("d.toml", "lightening = \"yes\"\n")], 2,
        &["design file 'd.toml'", "line 1, lightening"]),
    row(&["build", "--design", "missing.toml"], 2, &["design file 'missing.toml'", "No such file"]),
    // Catalog files.
    row(&["build", "--catalog", "missing.toml"], 2, &["catalog: cannot read 'missing.toml'", "No such file"]),
    row(&["catalog", "list", "--catalog", "missing.toml"], 2, &["catalog: cannot read 'missing.toml'"]),
    with_files(&["build", "--catalog", "c.toml"], &[("c.toml", "[[servo]\nname = 1\n")], 2,
        &["catalog: 'c.toml' is malformed", "line 1"]),
    with_files(&["build", "--catalog", "c.toml"], &[("c.toml", "[[servo]]\nname = \"x\"\nmass_g = 1.0\n")], 2,
        &["catalog: 'c.toml' is malformed", "missing field"]),
    with_files(&["build", "--catalog", "c.toml", "--servo", "standard-servo"], &[("c.toml", BIG_SERVO)], 2,
        &["servo = standard-servo", "too big for any layout", "max_width_mm = 60 mm"]),
    row(&["catalog", "show", "hs99"], 2, &["name: unknown catalog entry 'hs99'", "known: "]),
    // Gait parameters (flag names as the flags).
    row(&["gait", "--links", "4"], 2, &["links = 4", "an integer from 5 to 20"]),
    row(&["gait", "--gait-angle", "90"], 2, &["gait-angle = 90", "strictly between 0 and 90"]),
    row(&["gait", "--mu", "-1"], 2, &["mu = -1", "a number from 0 to 10"]),
    row(&["gait", "--samples", "2"], 2, &["samples = 2", "an integer from 3 to 2001"]),
    row(&["gait", "--joint-range", "30"], 2, &["joint-range = ", "at or above the gait angle"]),
    row(&["gait", "--link-mass", "0"], 2, &["link-mass = 0", "above 0 and at most 1000 kg"]),
    row(&["gait", "--link-length", "0"], 2, &["link-length = 0", "at most 100 m"]),
    row(&["gait", "--link-inertia", "-1"], 2, &["link-inertia = -1", "at most 1000 kg"]),
    row(&["gait", "--step-time", "0"], 2, &["step-time = 0", "at most 10000 s"]),
    row(&["gait", "--inertia", "disk"], 2, &["inertia = disk", "rod"]),
    row(&["gait", "--steps", "9"], 2, &["steps = 9", "from 1 to 5"]),
    // Gait files.
    row(&["gait", "--mass-feed", "missing.json"], 2, &["mass-feed = missing.json", "a readable file"]),
    with_files(&["gait", "--mass-feed", "m.json"], &[("m.json", "{\"link\": {\"mass_kg\": 0.01, \"length_m\": 0.1}}")], 2,
        &["mass-feed = m.json", "link.izz_kg_m2"]),
    with_files(&["gait", "--mass-feed", "m.json"], &[("m.json", "{\"link\": {\"mass_kg\": 0.01, \"length_m\": 0.1, \"izz_kg_m2\": 1e-5}, \"joint_range_deg\": {\"pitch\": \"wide\"}}")], 2,
        &["mass-feed = m.json", "joint_range_deg.pitch must be a number"]),
    with_files(&["gait", "--mass-feed", "m.json"], &[("m.json", "{\"link\": {\"mass_kg\": -1, \"length_m\": 0.1, \"izz_kg_m2\": 1e-5}}")], 2,
        &["link-mass = -1", "above 0"]),
    row(&["gait", "--controls", "missing.json"], 2, &["controls = missing.json", "a readable file"]),
    with_files(&["gait", "--controls", "c.json"], &[("c.json", "{\"steps\": [")], 2,
        &["controls = c.json", "a JSON document"]),
    with_files(&["gait", "--controls", "c.json"], &[("c.json", "{\"steps\": []}")], 2,
        &["controls = c.json", "steps: expected at least one step"]),
    with_files(&["gait", "--controls", "c.json"], &[("c.json", "{\"steps\": [{\"step\": 1, \"controls\": [[0, 0, 1, 1]]}]}")], 2,
        &["controls = c.json", "steps[0].controls[0]", "expected 7 numbers (rad), found 4"]),
    with_files(&["gait", "--controls", "c.json"], &[("c.json", "{\"steps\": [{\"step\": 9, \"controls\": [[0, 0, 0, 0, 0, 0, 0]]}]}")], 2,
        &["controls = c.json", "steps[0].step", "9 is not a step; allowed 1 to 5"]),
    with_files(&["gait", "--controls", "c.json"], &[("c.json", "{\"steps\": [{\"step\": 2, \"controls\": [[0, 0, 0, 0, 0, 0, 0]]}]}")], 2,
        &["controls = c.json", "steps[0]"]),
    with_files(&["gait", "--controls", "c.json", "--steps", "3"], &[("c.json", "{\"steps\": [{\"step\": 2, \"controls\": [[0, 0, 0, 0, 0, 0, 0]]}]}")], 2,
        &["steps = 3", "steps present in the controls file"]),
    // clap's own parse errors: exit 2, naming the flag or the argument.
    clap(&["build", "--wall", "abc"], &["'abc'", "--wall"]),
    clap(&["build", "--modules", "-1"], &["'-1'", "--modules"]),
    clap(&["build", "--bogus"], &["'--bogus'"]),
    clap(&["gait", "--step1", "sideways"], &["'sideways'", "--step1", "open, closed, best"]),
    clap(&["catalog", "frobnicate"], &["'frobnicate'"]),
    clap(&["frobnicate"], &["'frobnicate'"]),
    // Exit 1: an output that cannot be written names its path.
    with_files(&["build", "--out", "plain/sub"], &[("plain", "a file, not a folder")], 1,
        &["cannot write output", "plain/sub", "Not a directory"]),
    with_files(&["gait", "--steps", "1", "--csv", "plain/sub"], &[("plain", "a file, not a folder")], 1,
        &["csv: cannot write", "plain/sub"]),
    // Exit 3: a failed design check under --strict (a 1 cm² section limit
    // no module meets); outputs are still written.
    row(&["build", "--strict", "--max-section", "1"], 3, &["design checks failed", "frontal_section"]),
];

fn run_row(i: usize, r: &Row) {
    let dir = scratch(&format!("cli_errors_{i}"));
    for (name, text) in r.files {
        write(&dir, name, text);
    }
    let mut args: Vec<&str> = r.args.to_vec();
    let default_out = r.args[0] == "build" && !r.args.contains(&"--out");
    if default_out {
        args.extend(["--out", "out"]);
    }
    let out = Command::new(env!("CARGO_BIN_EXE_modgen"))
        .args(&args)
        .current_dir(&dir)
        .output()
        .expect("modgen runs");
    let err = String::from_utf8_lossy(&out.stderr);
    let shown = format!("row {i} {:?}: stderr:\n{err}", r.args);
    assert_eq!(out.status.code(), Some(r.code), "{shown}");
    for s in r.says {
        assert!(err.contains(s), "{shown}\nmissing {s:?}");
    }
    match r.source {
        Source::Modgen => {
            assert!(err.starts_with("modgen: "), "{shown}");
            assert_eq!(err.lines().count(), 1, "one line: {shown}");
        }
        Source::Clap => assert!(err.starts_with("error: "), "{shown}"),
    }
    if r.code == 2 {
        assert!(
            out.stdout.is_empty(),
            "{shown}\nstdout: {}",
            String::from_utf8_lossy(&out.stdout)
        );
        let written: Vec<_> = files_below(&dir)
            .into_iter()
            .filter(|p| !r.files.iter().any(|(n, _)| p == &dir.join(n)))
            .collect();
        assert!(written.is_empty(), "{shown}\nwrote {written:?}");
    }
    if r.code == 3 {
        assert!(
            Path::new(&dir).join("out/reports/checks.json").is_file(),
            "{shown}"
        );
    }
}

#[test]
fn every_documented_bad_input_gets_its_exit_code_and_names_the_field() {
    for (i, r) in TABLE.iter().enumerate() {
        run_row(i, r);
    }
}

#[test]
fn the_table_covers_every_subcommand_and_exit_code() {
    for cmd in ["build", "check", "gait", "catalog"] {
        assert!(TABLE.iter().any(|r| r.args[0] == cmd), "{cmd}");
    }
    for code in [1, 2, 3] {
        assert!(TABLE.iter().any(|r| r.code == code), "exit {code}");
    }
}
