//! The CLI error table: every documented bad input, end to end through the
//! binary, with its exit code and the fragments its message must hold (the
//! field, the value and what is allowed). The README's exit-code section
//! points here; a new documented error gets a row.
//!
//! For every row: the exit code matches, the message is printed once on
//! stderr prefixed `modgen: ` (clap's own usage errors excepted: they are
//! clap's format, several lines naming the flag), and a rejected input
//! (exit 2) prints nothing on stdout and writes nothing: no file or folder
//! appears in the row's working directory besides the row's own files.
//! This is the only table of bad inputs: other test files do not repeat
//! these cases.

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

/// A user servo entry (every field but `mass_g` and `source`, which the
/// rows give or leave out) followed by `$line`s.
macro_rules! user_servo {
    ($($line:literal),*) => {
        concat!(
            "[[servo]]\nname = \"my-servo\"\nmodel = \"My Servo 7\"\n",
            "body_mm = [20.0, 10.0, 22.0]\near_span_mm = 30.0\near_thickness_mm = 2.0\n",
            "ear_underside_z_mm = 14.0\nmount_hole_diameter_mm = 2.0\nshaft_from_near_end_mm = 5.0\n",
            "shaft_top_z_mm = 26.0\nhorn_radius_mm = 8.9\ntravel_deg = 40.0\nstall_current_a = 0.6\n",
            "gears = \"nylon\"\n",
            "ratings = [{ volts = 4.8, stall_torque_kg_cm = 1.0, speed_s_per_60deg = 0.12 }]\n",
            "price_usd = [{ qty = 1, usd = 5.0 }, { qty = 10, usd = 4.0 }]\n",
            $($line, "\n"),*
        )
    };
}

/// A catalog file with one `[[rate]]` entry.
macro_rules! rate {
    ($name:literal, $value:literal) => {
        concat!(
            "[[rate]]\nname = \"",
            $name,
            "\"\nvalue = ",
            $value,
            "\nunit = \"USD/h\"\ndescription = \"test\"\nestimate = true\n"
        )
    };
}

/// A shard of a two-design sweep (`--servos hs55,sg90 --shard 1/2`) as
/// `modgen sweep` wrote it: its sweep.json and sweep.csv.
const SHARD_JSON: &str = include_str!("../fuzz/corpus/sweep_json/shard_1_of_2.json");
const SHARD_CSV: &str = include_str!("../fuzz/corpus/sweep_csv/shard_1_of_2.csv");

const BIG_SERVO: &str = include_str!("data/big_servo.toml");
const ALLOWED_RANGE: &str = "allowed: more than";

/// The table. `build` rows get `--out out` and `gait` rows `--csv out`
/// added (`molds` and `sweep` write below the working directory by
/// default); exit 2 rows must leave nothing behind.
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
    // The bump: a length the model has (2 or 3 links), and enough links
    // for it (b + 2), named with what is allowed.
    row(&["gait", "--bump", "1"], 2, &["bump = 1", "2 (the two-link tent) or 3 (the reference three-link bump)"]),
    row(&["gait", "--bump", "4"], 2, &["bump = 4", "2 (the two-link tent) or 3 (the reference three-link bump)"]),
    row(&["gait", "--bump", "0", "--links", "3"], 2, &["bump = 0", "2 (the two-link tent) or 3"]),
    row(&["gait", "--bump", "2", "--links", "3"], 2, &["links = 3", "an integer from 4 to 20 for bump = 2", "at least b + 2"]),
    row(&["gait", "--bump", "3", "--links", "4"], 2, &["links = 4", "an integer from 5 to 20 for bump = 3"]),
    row(&["gait", "--bump", "2", "--links", "21"], 2, &["links = 21", "an integer from 4 to 20 for bump = 2"]),
    row(&["gait", "--bump", "2", "--joint-range", "90", "--steps", "7"], 2, &["steps = 7", "from 1 to 6"]),
    row(&["gait", "--bump", "2"], 2, &["joint-range = 45°", "at or above the bump's peak joint angle (90°, for bump = 2)"]),
    with_files(&["gait", "--bump", "2", "--joint-range", "90", "--controls", "c.json"], &[("c.json", "{\"steps\": [{\"step\": 1, \"controls\": [[0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0]]}]}")], 2,
        &["controls = c.json", "steps[0].controls: 3 rows; allowed 1 row (closed T1) or 2 rows (open T1)"]),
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
    // Design values through the other subcommands and with a design file
    // (a flag overrides the file's value and is the one reported).
    row(&["build", "--pin-diameter", "-3"], 2, &["pin_diameter_mm = -3", "more than 1 and at most 12 mm"]),
    row(&["build", "--wall", "3.5", "--cutter", "4"], 2, &["wall_mm = 3.5", "at least the cutter diameter (4 mm)"]),
    row(&["build", "--material", "tooling-board-md"], 2, &["material = tooling-board-md", "a casting material"]),
    row(&["build", "--clearance", "4.5", "--wall", "12"], 2, &["wall_mm = 12", "max_width_mm = 60"]),
    row(&["build", "--clearance", "5", "--wall", "4.6", "--max-width", "40"], 2, &["wall_mm = 4.6", "max_width_mm = 40"]),
    row(&["build", "--margin", "3"], 2, &["mold_margin_mm = 3", "must be at least", "registration key"]),
    row(&["build", "--margin", "201"], 2, &["mold_margin_mm = 201", "at most 200 mm"]),
    row(&["build", "--shrinkage", "-1"], 2, &["shrinkage_percent = -1", "allowed: 0 to 5 percent"]),
    row(&["build", "--shrinkage", "6"], 2, &["shrinkage_percent = 6", "allowed: 0 to 5 percent"]),
    row(&["build", "--pin-clearance", "-0.1"], 2, &["pin_interface_clearance_mm = -0.1", "allowed: 0 (cast against the bores) to the bore clearance"]),
    row(&["molds", "--shrinkage", "-1"], 2, &["shrinkage_percent = -1", "allowed: 0 to 5 percent"]),
    row(&["molds", "--margin", "3"], 2, &["mold_margin_mm = 3", "must be at least"]),
    row(&["molds", "--cutters", "em-nope"], 2, &["--cutters = em-nope", "allowed: catalog cutters"]),
    row(&["molds", "--max-section", "0"], 2, &["--max-section = 0", "allowed: more than 0"]),
    row(&["molds", "--gait-angle", "91"], 2, &["--gait-angle = 91", "at most 90"]),
    row(&["cost", "--wall", "2"], 2, &["wall_mm = 2", "at least the cutter diameter (3.175 mm)"]),
    row(&["check", "--wall", "2"], 2, &["wall_mm = 2", "at least the cutter diameter (3.175 mm)"]),
    row(&["check", "--servo", "nope"], 2, &["servo: unknown servo 'nope'", "hs55"]),
    row(&["check", "--max-section", "-5"], 2, &["--max-section = -5", "allowed: more than 0"]),
    with_files(&["build", "--design", "d.toml", "--modules", "0"], &[("d.toml", "servo = \"sg90\"\nmodules = 4\n")], 2,
        &["modules = 0", "allowed: 1 to 64"]),
    with_files(&["build", "--design", "d.toml", "--servo", "nosuch"], &[("d.toml", "servo = \"sg90\"\nmodules = 4\n")], 2,
        &["servo: unknown servo 'nosuch'"]),
    with_files(&["build", "--design", "d.toml"], &[("d.toml", "component_clearance_mm = 0.0\n")], 2,
        &["component_clearance_mm = 0", ALLOWED_RANGE]),
    with_files(&["build", "--design", "d.toml"], &[("d.toml", "servo = \"hs55\"\nwall_mm = [\n")], 2,
        &["design file 'd.toml'", "line 2"]),
    // The verdict and the gait of `build` (flag names as the flags).
    row(&["build", "--derate", "0"], 2, &["--derate = 0", "more than 0 and at most 1"]),
    row(&["build", "--derate", "1.5"], 2, &["--derate = 1.5", "more than 0 and at most 1"]),
    row(&["build", "--runtime-h", "-1"], 2, &["--runtime-h = -1", "more than 0 and at most 10000"]),
    row(&["build", "--range-m", "nan"], 2, &["--range-m = NaN", "more than 0 and at most 10000000"]),
    row(&["build", "--usable-capacity", "0"], 2, &["--usable-capacity = 0", "more than 0 and at most 1"]),
    row(&["build", "--board-current", "-1"], 2, &["--board-current = -1", "allowed: from 0 to 10"]),
    row(&["build", "--board-current", "11"], 2, &["--board-current = 11", "allowed: from 0 to 10"]),
    row(&["build", "--step-time", "0"], 2, &["step-time = 0", "at most 10000 s"]),
    row(&["build", "--mu", "-0.1"], 2, &["mu = -0.1", "a number from 0 to 10"]),
    row(&["build", "--samples", "2"], 2, &["samples = 2", "an integer from 3 to 2001"]),
    row(&["build", "--modules", "3"], 2, &["modules = 3", "4 to 19 modules for the gait", "--no-gait"]),
    // Cost: the quantity and the catalog's rates and prices.
    row(&["build", "--quantity", "0"], 2, &["quantity = 0", "at least 1"]),
    row(&["cost", "--quantity", "0"], 2, &["quantity = 0", "at least 1"]),
    row(&["cost", "--quantity", "4294967296"], 2, &["quantity = 4294967296", "a whole number of modules"]),
    with_files(&["build", "--catalog", "c.toml"], &[("c.toml", rate!("machine_usd_per_h", "-65.0"))], 2,
        &["rate 'machine_usd_per_h'", "'value' = -65", "a non-negative number"]),
    with_files(&["build", "--catalog", "c.toml"], &[("c.toml", rate!("machining_usd_per_h", "65.0"))], 2,
        &["rate 'machining_usd_per_h': unknown rate", "known: ", "machine_usd_per_h"]),
    with_files(&["cost", "--catalog", "c.toml"], &[("c.toml", rate!("machining_usd_per_h", "65.0"))], 2,
        &["rate 'machining_usd_per_h': unknown rate", "machine_usd_per_h"]),
    with_files(&["cost", "--catalog", "c.toml"], &[("c.toml", rate!("mold_life_shots", "0.0"))], 2,
        &["rate 'mold_life_shots' = 0", "allowed: at least 1 shot"]),
    with_files(&["build", "--catalog", "c.toml"], &[("c.toml", "[[electronic]]\nname = \"pcb-22x16\"\nmodel = \"pcb\"\npins = 0\nprice_usd = [{ qty = 1, usd = -1.0 }]\nestimate = true\n")], 2,
        &["pcb-22x16", "price_usd"]),
    // User catalogs: the file and the entry's field.
    with_files(&["catalog", "list", "--catalog", "c.toml"], &[("c.toml", user_servo!("mass_g = 7.0", "source = \"bench\"", "colour = \"red\""))], 2,
        &["'c.toml' is malformed", "colour"]),
    with_files(&["catalog", "show", "hs55", "--catalog", "c.toml"], &[("c.toml", user_servo!("mass_g = 7.0", "source = \"bench\"", "colour = \"red\""))], 2,
        &["'c.toml' is malformed", "colour"]),
    with_files(&["catalog", "list", "--catalog", "c.toml"], &[("c.toml", user_servo!("mass_g = -7.0", "source = \"bench\""))], 2,
        &["servo 'my-servo'", "'mass_g' = -7", "a positive number"]),
    with_files(&["catalog", "list", "--catalog", "c.toml"], &[("c.toml", user_servo!("mass_g = 7.0"))], 2,
        &["servo 'my-servo'", "'source'", "estimate = true"]),
    with_files(&["catalog", "list", "--catalog", "c.toml"], &[("c.toml", user_servo!("source = \"bench\""))], 2,
        &["'c.toml' is malformed", "mass_g"]),
    with_files(&["catalog", "list", "--catalog", "c.toml"], &[("c.toml", "[[motor]]\nname = \"m\"\n")], 2,
        &["'c.toml' is malformed", "motor"]),
    with_files(&["build", "--catalog", "c.toml"], &[("c.toml", "[[battery]]\nname = \"b\"\ncolour = 1\n")], 2,
        &["'c.toml' is malformed", "missing field `model`"]),
    // Gait: more parameters and controls files.
    row(&["gait", "--link-mass", "-0.1"], 2, &["link-mass = -0.1", "above 0"]),
    row(&["gait", "--links", "21"], 2, &["links = 21", "an integer from 5 to 20"]),
    row(&["gait", "--samples", "2002"], 2, &["samples = 2002", "an integer from 3 to 2001"]),
    row(&["gait", "--gait-angle", "0"], 2, &["gait-angle = 0", "strictly between 0 and 90"]),
    row(&["gait", "--gait-angle", "-10"], 2, &["gait-angle = -10", "strictly between 0 and 90"]),
    row(&["gait", "--steps", "1,1"], 2, &["steps = ", "each step at most once"]),
    row(&["gait", "--link-com", "0.2"], 2, &["link-com = 0.2", "from 0 to the link length"]),
    row(&["gait", "--link-com", "-0.01"], 2, &["link-com = -0.01", "from 0 to the link length"]),
    with_files(&["gait", "--controls", "c.json"], &[("c.json", "not json at all")], 2,
        &["controls = c.json", "a JSON document"]),
    with_files(&["gait", "--controls", "c.json"], &[("c.json", "{\"steps\": [{\"step\": 1, \"controls\": [[0, 0, 0.1, 0.2, 0.3, 0.5, 0.5], [0, 0, 0, 0, 0, 0, 0]]}]}")], 2,
        &["controls = c.json", "steps[0].controls[0][5]"]),
    with_files(&["gait", "--controls", "c.json"], &[("c.json", "{\"steps\": [{\"step\": 1, \"controls\": [[0, 0, \"x\", 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0]]}]}")], 2,
        &["controls = c.json", "steps[0].controls[0][2]"]),
    // Sweep: the grid's axes, the shard, the filters, the grid file and
    // the merge's inputs.
    row(&["sweep", "--servos", "nosuch"], 2, &["servos = nosuch", "catalog names: ", "hs55"]),
    row(&["sweep", "--materials", "tooling-board-mdx"], 2, &["materials = tooling-board-mdx", "catalog names: "]),
    row(&["sweep", "--batteries", "aaa"], 2, &["batteries = aaa", "catalog names: ", "lipo-2s-145"]),
    row(&["sweep", "--servos", "hs55,hs55"], 2, &["servos = hs55", "each name at most once"]),
    row(&["sweep", "--gait-angles", "95"], 2, &["gait-angles = 95", "strictly between 0 and 90"]),
    row(&["sweep", "--gait-angles", "40,40"], 2, &["gait-angles = 40", "each value at most once"]),
    row(&["sweep", "--step-times", "0"], 2, &["step-times = 0", "above 0 and at most 10000"]),
    row(&["sweep", "--shard", "4/3"], 2, &["shard = 4/3", "K/N with whole numbers 1 <= K <= N"]),
    row(&["sweep", "--shard", "x"], 2, &["shard = x", "K/N with whole numbers 1 <= K <= N"]),
    row(&["sweep", "--min-speed", "-1"], 2, &["min-speed = -1", "a number at or above 0"]),
    row(&["sweep", "--max-cost", "-1"], 2, &["max-cost = -1", "a number at or above 0"]),
    row(&["sweep", "--max-section", "-1"], 2, &["max-section = -1", "a number at or above 0"]),
    row(&["sweep", "--mu", "-1"], 2, &["mu = -1", "a number from 0 to 10"]),
    row(&["sweep", "--samples", "2"], 2, &["samples = 2", "an integer from 3 to 2001"]),
    row(&["sweep", "--wall", "2"], 2, &["wall_mm = 2", "at least the cutter diameter (3.175 mm)"]),
    row(&["sweep", "--grid", "missing.toml"], 2, &["grid = missing.toml", "a readable file"]),
    with_files(&["sweep", "--grid", "g.toml"], &[("g.toml", "servos = [\"hs55\"]\nspeeds = [1]\n")], 2,
        &["grid = g.toml", "unknown field `speeds`"]),
    row(&["sweep", "--merge", "nowhere"], 2, &["merge = nowhere/reports/sweep.json", "a shard's output folder"]),
    with_files(&["sweep", "--merge", "s"], &[("s/reports/sweep.json", "{}"), ("s/reports/sweep.csv", "")], 2,
        &["merge = s: reports/sweep.json with the grid"]),
    with_files(&["sweep", "--merge", "s"], &[("s/reports/sweep.json", "{\"grid\": [")], 2,
        &["merge = s: reports/sweep.json of a sweep"]),
    with_files(&["sweep", "--merge", "s"], &[("s/reports/sweep.json", SHARD_JSON)], 2,
        &["merge = s/reports/sweep.csv", "a shard's output folder"]),
    with_files(&["sweep", "--merge", "s"], &[("s/reports/sweep.json", SHARD_JSON), ("s/reports/sweep.csv", "index,servo\nx,y\n")], 2,
        &["merge = s: reports/sweep.csv of a sweep"]),
    // One shard of two alone: the other's designs are missing.
    with_files(&["sweep", "--merge", "s"], &[("s/reports/sweep.json", SHARD_JSON), ("s/reports/sweep.csv", SHARD_CSV)], 2,
        &["merge = 1 of 2 designs", "a design is missing"]),
    // clap's own parse errors: exit 2, naming the flag or the argument.
    clap(&["build", "--wall", "abc"], &["'abc'", "--wall"]),
    clap(&["build", "--modules", "-1"], &["'-1'", "--modules"]),
    clap(&["build", "--bogus"], &["'--bogus'"]),
    clap(&["gait", "--step1", "sideways"], &["'sideways'", "--step1", "open, closed, best"]),
    clap(&["gait", "--bump", "tent"], &["'tent'", "--bump"]),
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
        if let Some(parent) = Path::new(name).parent() {
            std::fs::create_dir_all(dir.join(parent)).unwrap();
        }
        write(&dir, name, text);
    }
    // `build` writes below `--out` and `gait` below `--csv`; the others
    // (molds, sweep) write below the working directory by default.
    let mut args: Vec<&str> = r.args.to_vec();
    if r.args[0] == "build" && !r.args.contains(&"--out") {
        args.extend(["--out", "out"]);
    }
    if r.args[0] == "gait" && !r.args.contains(&"--csv") {
        args.extend(["--csv", "out"]);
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
        // Nothing new below the row's folder, not even an empty folder:
        // only the row's own files and the folders holding them.
        let given = |p: &Path| {
            r.files
                .iter()
                .any(|(n, _)| dir.join(n).ancestors().any(|a| a == p))
        };
        let written: Vec<_> = paths_below(&dir, true)
            .into_iter()
            .filter(|p| !given(p))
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
    // Every row runs; the failures (each printed as it panics) are counted
    // at the end, so one bad row does not hide the others.
    let failed: Vec<usize> = TABLE
        .iter()
        .enumerate()
        .filter(|(i, r)| std::panic::catch_unwind(|| run_row(*i, r)).is_err())
        .map(|(i, _)| i)
        .collect();
    assert!(failed.is_empty(), "rows {failed:?} failed (above)");
}

#[test]
fn the_table_covers_every_subcommand_and_exit_code() {
    // The subcommands as `modgen --help` lists them, so a new one without
    // a row fails here.
    let help = modgen(&["--help"]);
    let help = String::from_utf8(help.stdout).unwrap();
    let commands: Vec<&str> = help
        .split("Commands:")
        .nth(1)
        .expect("a Commands section")
        .lines()
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        // A command starts its line after two spaces; a wrapped
        // description is indented further.
        .filter(|l| l.starts_with("  ") && !l.starts_with("   "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|w| *w != "help")
        .collect();
    assert!(commands.len() >= 7, "{commands:?} from:\n{help}");
    for cmd in commands {
        assert!(
            TABLE.iter().any(|r| r.args[0] == cmd && r.code == 2),
            "no exit-2 row for {cmd}"
        );
    }
    for code in [1, 2, 3] {
        assert!(TABLE.iter().any(|r| r.code == code), "exit {code}");
    }
}
