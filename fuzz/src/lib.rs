//! The bodies of modgen's fuzz targets, one per file the tool reads.
//!
//! Each takes arbitrary bytes, feeds them to the same parser and resolver
//! the command line uses, and panics only if modgen misbehaves: a panic
//! inside modgen, or a rejection whose message is empty or more than one
//! line (the CLI prints it as its one-line error). What is accepted goes on
//! to the next stage the CLI would run (a design is resolved against the
//! catalog, a catalog's new entries are resolved into a design, controls
//! and a mass feed are evaluated by the gait model), so a value that parses
//! but breaks a later stage is found too.
//!
//! The same functions run under `cargo fuzz` (fuzz_targets/, nightly Rust)
//! and as bounded property tests in the ordinary test run
//! (tests/fuzz_bodies.rs includes this file), so stable-only machines still
//! run them.

use modgen::catalog::{load_builtin, parse_catalog, Catalog};
use modgen::cli::{parse_controls, parse_mass_feed, CliError};
use modgen::design::{resolve, DesignInput};
use modgen::gait::bspline::{controls, straight_line};
use modgen::gait::gait_run::StepControls;
use modgen::gait::{evaluate_gait, gait_steps, GaitParams, Step1Choice};
use std::sync::OnceLock;

/// How far an input got: the tests use it to show the mutations reach the
/// later stages, not only the parser.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Reached {
    /// Not UTF-8: the CLI's read rejects it before any parser.
    NotText,
    /// Rejected by the parser (stage 0) or a later stage (1, 2, …), with a
    /// one-line message.
    Rejected(u8),
    /// Accepted by every stage.
    Accepted,
}

/// The built-in catalog, loaded once per process.
fn builtin() -> &'static Catalog {
    static CATALOG: OnceLock<Catalog> = OnceLock::new();
    CATALOG.get_or_init(|| load_builtin().expect("the built-in catalog loads"))
}

/// A rejection as the user sees it: one non-empty line.
fn assert_message(what: &str, message: &str, stage: u8) -> Reached {
    assert!(!message.trim().is_empty(), "{what}: empty error message");
    assert!(
        !message.contains('\n'),
        "{what}: error message spans lines: {message:?}"
    );
    Reached::Rejected(stage)
}

fn cli_message(e: &CliError) -> String {
    match e {
        CliError::Input(m) | CliError::Strict(m) | CliError::Failed(m) => m.clone(),
    }
}

/// A design file (`--design FILE.toml`): parsed, then resolved against the
/// built-in catalog.
pub fn design_toml(data: &[u8]) -> Reached {
    let Ok(text) = std::str::from_utf8(data) else {
        return Reached::NotText; // the CLI's read_to_string rejects it
    };
    match DesignInput::from_toml(text, "fuzz.toml") {
        Err(e) => assert_message("design file", &e.to_string(), 0),
        Ok(input) => match resolve(&input, builtin()) {
            Err(e) => assert_message("design resolve", &e.to_string(), 1),
            Ok(_) => Reached::Accepted,
        },
    }
}

/// The names of `a`'s entries that `b` lacks or holds with other values.
fn changed<T: PartialEq>(
    a: &std::collections::BTreeMap<String, T>,
    b: &std::collections::BTreeMap<String, T>,
) -> Vec<String> {
    a.iter()
        .filter(|(k, v)| b.get(*k) != Some(*v))
        .map(|(k, _)| k.clone())
        .collect()
}

/// A user catalog file (`--catalog FILE.toml`): merged over the built-in
/// catalog; then a design is resolved with each entry the file added or
/// changed, so its dimensions reach the layout check.
pub fn catalog_toml(data: &[u8]) -> Reached {
    let Ok(text) = std::str::from_utf8(data) else {
        return Reached::NotText;
    };
    let base = builtin();
    let mut catalog = base.clone();
    if let Err(e) = parse_catalog(text, "fuzz.toml", &mut catalog) {
        return assert_message("catalog file", &e.to_string(), 0);
    }
    let mut designs = Vec::new();
    for name in changed(&catalog.servos, &base.servos) {
        designs.push(DesignInput {
            servo: Some(name),
            ..Default::default()
        });
    }
    for name in changed(&catalog.batteries, &base.batteries) {
        designs.push(DesignInput {
            battery: Some(name),
            ..Default::default()
        });
    }
    for name in changed(&catalog.boards, &base.boards) {
        designs.push(DesignInput {
            board: Some(name),
            ..Default::default()
        });
    }
    for name in changed(&catalog.switches, &base.switches) {
        designs.push(DesignInput {
            switch: Some(name),
            ..Default::default()
        });
    }
    for name in changed(&catalog.materials, &base.materials) {
        designs.push(DesignInput {
            material: Some(name),
            ..Default::default()
        });
    }
    // Hardware entries reach every design; resolve the reference once.
    designs.push(DesignInput::default());
    let mut reached = Reached::Accepted;
    for d in designs {
        if let Err(e) = resolve(&d, &catalog) {
            reached = assert_message("catalog entry in a design", &e.to_string(), 1);
        }
    }
    reached
}

/// A controls file (`modgen gait --controls FILE.json`): parsed, then
/// evaluated by the reference gait model with each step-1 choice.
pub fn gait_controls(data: &[u8]) -> Reached {
    let Ok(text) = std::str::from_utf8(data) else {
        return Reached::NotText;
    };
    let given = match parse_controls(text, "fuzz.json") {
        Err(e) => return assert_message("controls file", &cli_message(&e), 0),
        Ok(g) => g,
    };
    // Long fuzzed lists cost time without reaching new code.
    if given.len() > 16 || given.iter().any(|s| s.controls.len() > 8) {
        return Reached::Accepted;
    }
    let params = GaitParams::reference();
    let mut reached = Reached::Accepted;
    for choice in [Step1Choice::Best, Step1Choice::Open, Step1Choice::Closed] {
        if let Err(e) = evaluate_gait(&params, &given, choice) {
            reached = assert_message("controls evaluation", &e.to_string(), 1);
        }
    }
    reached
}

/// A mass feed (`modgen gait --mass-feed reports/mass.json`): parsed, its
/// link and pitch range checked as the CLI does, and, if accepted, a
/// straight-line gait evaluated with that link (few samples: the link
/// values are what is being fuzzed).
pub fn mass_feed(data: &[u8]) -> Reached {
    let Ok(text) = std::str::from_utf8(data) else {
        return Reached::NotText;
    };
    let (link, range_deg) = match parse_mass_feed(text, "fuzz.json") {
        Err(e) => return assert_message("mass feed", &cli_message(&e), 0),
        Ok(v) => v,
    };
    let reference = GaitParams::reference();
    let params = GaitParams {
        link,
        joint_range_rad: range_deg.unwrap_or(45.0).to_radians(),
        samples: 5,
        ..reference
    };
    if let Err(e) = params.validate() {
        return assert_message("mass feed parameters", &e.to_string(), 1);
    }
    let steps: Vec<StepControls> =
        gait_steps(params.link_count, params.gait_angle_rad, params.bump)
            .iter()
            .map(|plan| StepControls {
                step: plan.step,
                controls: (0..plan.mechanism.driven_joints())
                    .map(|j| {
                        let (a, b) = (plan.start_rad[j], plan.end_rad[j]);
                        controls(a, &straight_line(a, b), b)
                    })
                    .collect(),
            })
            .collect();
    match evaluate_gait(&params, &steps, Step1Choice::Closed) {
        Err(e) => assert_message("mass feed gait", &e.to_string(), 2),
        Ok(_) => Reached::Accepted,
    }
}

/// A sweep grid file (`modgen sweep --grid FILE.toml`): parsed, filled
/// with the reference design's values where a key is missing (as the CLI
/// does with no flags), validated, and its names looked up in the built-in
/// catalog; an accepted grid then yields its first and last designs and
/// its shards.
pub fn sweep_grid_toml(data: &[u8]) -> Reached {
    use modgen::sweep::{GridFile, Shard, SweepGrid};
    let Ok(text) = std::str::from_utf8(data) else {
        return Reached::NotText;
    };
    let file = match GridFile::from_toml(text) {
        Err(e) => return assert_message("grid file", &e, 0),
        Ok(f) => f,
    };
    let names = |v: Option<Vec<String>>, d: &str| v.unwrap_or_else(|| vec![d.to_string()]);
    let grid = SweepGrid {
        servos: names(file.servos, "hs55"),
        batteries: names(file.batteries, "lipo-2s-145"),
        materials: names(file.materials, "ie-72dc"),
        gait_angles_deg: file.gait_angles_deg.unwrap_or_else(|| vec![45.0]),
        step_times_s: file.step_times_s.unwrap_or_else(|| vec![1.0]),
    };
    if let Err(e) = grid.validate() {
        return assert_message("grid validate", &e.to_string(), 1);
    }
    let c = builtin();
    let known = grid.servos.iter().all(|n| c.servos.contains_key(n))
        && grid.batteries.iter().all(|n| c.batteries.contains_key(n))
        && grid.materials.iter().all(|n| c.materials.contains_key(n));
    if !known {
        return Reached::Rejected(2);
    }
    let n = grid.len();
    assert!(n > 0, "a validated grid is never empty");
    assert_eq!(grid.point(0).index, 0);
    assert_eq!(grid.point(n - 1).index, n - 1);
    if n <= 10_000 {
        let halves: usize = ["1/2", "2/2"]
            .iter()
            .map(|s| grid.points(Shard::parse(s).expect("a valid shard")).len())
            .sum();
        assert_eq!(halves, n, "two shards cover the grid once");
    }
    Reached::Accepted
}

/// A shard's `reports/sweep.csv` as `modgen sweep --merge` reads it: rows
/// read back write the same bytes again, and merging them as one shard
/// either succeeds or says in one line what is missing or doubled.
pub fn sweep_csv(data: &[u8]) -> Reached {
    use modgen::sweep::{merge_rows, read_sweep_csv, sweep_csv};
    let Ok(text) = std::str::from_utf8(data) else {
        return Reached::NotText;
    };
    let rows = match read_sweep_csv(text) {
        Err(e) => return assert_message("sweep csv", &e, 0),
        Ok(r) => r,
    };
    let once = sweep_csv(&rows).expect("rows read from a CSV write back");
    let again = read_sweep_csv(&once).expect("a written CSV reads back");
    assert_eq!(
        sweep_csv(&again).expect("rows read back write again"),
        once,
        "a CSV read back must write the same bytes"
    );
    let total = rows.len();
    match merge_rows(vec![rows], total) {
        Err(e) => assert_message("sweep merge", &e.to_string(), 1),
        Ok(_) => Reached::Accepted,
    }
}

/// A shard's `reports/sweep.json` as `modgen sweep --merge` reads it: its
/// grid (validated) and recorded filters, or a one-line reason. What is
/// accepted is written again as a whole sweep's `sweep.json` and must read
/// back to the same grid and filters (numbers to serde_json's best-effort
/// float parsing, within a few ulps: the crate's `float_roundtrip` feature
/// is off), so a merge of merged outputs sees the grid its shards ran.
pub fn sweep_json(data: &[u8]) -> Reached {
    use modgen::sweep::{read_sweep_json, summarise, sweep_json, Shard};
    let Ok(text) = std::str::from_utf8(data) else {
        return Reached::NotText;
    };
    let (grid, filters) = match read_sweep_json(text) {
        Err(e) => return assert_message("sweep json", &e, 0),
        Ok(v) => v,
    };
    assert!(!grid.is_empty(), "a validated grid is never empty");
    let written = serde_json::to_string(&sweep_json(&grid, Shard::ALL, &filters, &summarise(&[])))
        .expect("a sweep.json serialises");
    let (again, refiltered) = read_sweep_json(&written).expect("a written sweep.json reads back");
    let near = |a: f64, b: f64| (a - b).abs() <= 1e-15 * a.abs().max(b.abs());
    let near_all =
        |a: &[f64], b: &[f64]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| near(*x, *y));
    let near_opt = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(x), Some(y)) => near(x, y),
        (x, y) => x == y,
    };
    assert_eq!(
        (&again.servos, &again.batteries, &again.materials),
        (&grid.servos, &grid.batteries, &grid.materials),
        "the grid's names read back"
    );
    assert!(
        near_all(&again.gait_angles_deg, &grid.gait_angles_deg)
            && near_all(&again.step_times_s, &grid.step_times_s),
        "the grid's numbers read back: {grid:?} vs {again:?}"
    );
    assert!(
        near_opt(refiltered.min_speed_m_s, filters.min_speed_m_s)
            && near_opt(refiltered.max_section_cm2, filters.max_section_cm2)
            && near_opt(refiltered.max_cost_usd, filters.max_cost_usd),
        "the filters read back: {filters:?} vs {refiltered:?}"
    );
    Reached::Accepted
}
