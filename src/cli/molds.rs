//! `modgen molds`: just the molds stage. Builds the parts in memory, then
//! the stage-1 molds of both casing halves and the stage-2 overmold, and
//! writes `molds/*.stl` and `molds/manifest.json` (nothing else); the mold
//! checks are printed, not written (`modgen build` puts them in
//! `reports/checks.json`).

use super::check::CheckFlags;
use super::{print_json, CliError, DesignFlags};
use crate::export::{mold_files, write_atomically};
use crate::molds::{build_molds, manifest::manifest, MoldOptions};
use crate::pipeline::build;
use clap::Args;
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `modgen molds`.
#[derive(Debug, Args)]
pub struct MoldsArgs {
    /// The design (`--margin` and `--shrinkage` set the blocks and cavities).
    #[command(flatten)]
    pub design: DesignFlags,
    /// The machinability grid and cutters the mold checks use.
    #[command(flatten)]
    pub checks: CheckFlags,
    /// Output folder; molds/ goes below it.
    #[arg(long, value_name = "DIR", default_value = ".")]
    pub out: PathBuf,
    /// Print one JSON document (the manifest, the checks, the files
    /// written) instead of the text summary.
    #[arg(long)]
    pub json: bool,
}

/// Runs `modgen molds`.
pub fn run(args: MoldsArgs) -> Result<(), CliError> {
    let (catalog, design) = args.design.resolve()?;
    let opts = args.checks.options_with(&catalog)?;
    let output = build(&design).map_err(|e| CliError::Failed(format!("geometry: {e}")))?;
    let set = build_molds(&design, &output.parts, &MoldOptions::from_checks(&opts))
        .map_err(super::build::mold_error)?;
    let files = mold_files(&set).map_err(CliError::Failed)?;
    let written = write_atomically(&args.out, &files)
        .map_err(|e| CliError::Failed(format!("cannot write output: {e}")))?;
    if args.json {
        let paths: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
        return print_json(&json!({
            "manifest": manifest(&set),
            "checks": set.checks,
            "written": paths,
        }));
    }
    println!(
        "modgen molds: servo {}, margin {} mm, shrinkage {} %",
        design.servo.name, design.mold_margin_mm, design.shrinkage_percent
    );
    for m in &set.molds {
        let not_milled = m
            .pieces
            .iter()
            .filter(|p| p.machining_side.is_none())
            .count();
        let two_sided = m
            .pieces
            .iter()
            .filter(|p| !p.further_setups.is_empty())
            .count();
        println!(
            "  {}: {} pieces ({} milled in more than one setup, {} not milled), casting {:.2} cm3, stock {} x {} x {} mm",
            m.name,
            m.pieces.len(),
            two_sided,
            not_milled,
            m.casting_volume_m3 * 1e6,
            m.stock_mm[0],
            m.stock_mm[1],
            m.stock_mm[2]
        );
    }
    let failed: Vec<&str> = set
        .checks
        .iter()
        .filter(|c| !c.pass)
        .map(|c| c.name.as_str())
        .collect();
    println!(
        "  mold checks: {} of {} pass{}",
        set.checks.len() - failed.len(),
        set.checks.len(),
        if failed.is_empty() {
            String::new()
        } else {
            format!("; failing: {}", failed.join(", "))
        }
    );
    println!(
        "  wrote {} files below {}",
        written.len(),
        args.out.display()
    );
    Ok(())
}
