//! `modgen molds`: just the molds stage.

use super::check::CheckFlags;
use super::{print_json, CliError, DesignFlags};
use crate::export::{mold_files, write_atomically};
use crate::molds::{build_molds, MoldOptions};
use clap::Args;
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `modgen molds`.
#[derive(Debug, Args)]
pub struct MoldsArgs {
    /// The design (including --margin, --shrinkage, --pin-clearance).
    #[command(flatten)]
    pub design: DesignFlags,
    /// The check limits (cutter flute length, machining grid).
    #[command(flatten)]
    pub checks: CheckFlags,
    /// Output folder; molds/ goes below it.
    #[arg(long, value_name = "DIR", default_value = ".")]
    pub out: PathBuf,
    /// Print one JSON document (the manifest and the mold checks).
    #[arg(long)]
    pub json: bool,
}

/// Runs `modgen molds`.
pub fn run(args: MoldsArgs) -> Result<(), CliError> {
    let (_catalog, design) = args.design.resolve()?;
    let opts = args.checks.options()?;
    let parts = crate::parts::build_module(&design)
        .map_err(|e| CliError::Failed(format!("geometry: {e}")))?;
    let molds =
        build_molds(&design, &parts, &MoldOptions::from_checks(&opts)).map_err(|e| match e {
            crate::molds::MoldError::BadOption { .. } => CliError::Input(e.to_string()),
            _ => CliError::Failed(format!("molds: {e}")),
        })?;
    let files = mold_files(&molds).map_err(CliError::Failed)?;
    let written = write_atomically(&args.out, &files)
        .map_err(|e| CliError::Failed(format!("cannot write output: {e}")))?;
    if args.json {
        let paths: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
        return print_json(&json!({ "molds": molds, "written": paths }));
    }
    for m in &molds.molds {
        println!(
            "{}: block {:.0} x {:.0} x {:.0} mm, casting {:.2} cm3 (part {:.2} cm3), {} pieces, {} vents",
            m.name,
            m.stock_mm[0],
            m.stock_mm[1],
            m.stock_mm[2],
            m.casting_volume_m3 * 1e6,
            m.part_volume_m3 * 1e6,
            m.pieces.len(),
            m.vents.len()
        );
        for p in &m.pieces {
            println!(
                "  {:<40} pull {:>5}  {}",
                p.file_stem,
                crate::molds::pull_label(&p.pull_direction),
                p.machining_side
                    .as_ref()
                    .map(|s| format!("machined from {}", s.face))
                    .unwrap_or_else(|| format!(
                        "FLAGGED: {}",
                        p.machining_flag.clone().unwrap_or_default()
                    ))
            );
        }
    }
    let failed: Vec<&str> = molds
        .checks
        .iter()
        .filter(|c| !c.pass)
        .map(|c| c.name.as_str())
        .collect();
    println!(
        "  mold checks: {} run, {} failed{}{}",
        molds.checks.len(),
        failed.len(),
        if failed.is_empty() { "" } else { ": " },
        failed.join(", ")
    );
    println!(
        "  wrote {} files below {}",
        written.len(),
        args.out.display()
    );
    Ok(())
}
