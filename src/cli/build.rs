//! `modgen build`.

use super::check::{check_error, CheckFlags};
use super::{print_json, CliError, DesignFlags};
use crate::export::{build_files, write_atomically};
use crate::pipeline::build;
use clap::Args;
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `modgen build`.
#[derive(Debug, Args)]
pub struct BuildArgs {
    /// The design.
    #[command(flatten)]
    pub design: DesignFlags,
    /// The check limits and --strict.
    #[command(flatten)]
    pub checks: CheckFlags,
    /// Output folder; parts/, molds/ and reports/ go below it.
    #[arg(long, value_name = "DIR", default_value = ".")]
    pub out: PathBuf,
    /// Print one JSON document instead of the text summary.
    #[arg(long)]
    pub json: bool,
    /// Production quantity in modules the BOM and the cost headline use
    /// (default: one robot's modules).
    #[arg(long, value_name = "N")]
    pub quantity: Option<u64>,
}

/// Runs `modgen build`.
pub fn run(args: BuildArgs) -> Result<(), CliError> {
    let (catalog, design) = args.design.resolve()?;
    let opts = args.checks.options()?;
    let (rates, quantity) = super::cost::cost_setup(&catalog, args.quantity)?;
    let output = build(&design).map_err(|e| CliError::Failed(format!("geometry: {e}")))?;
    let output = output.checked(&opts).map_err(check_error)?;
    let output = output
        .costed(&catalog.electronics, &rates, quantity)
        .map_err(|e| CliError::Input(e.to_string()))?;
    let files = build_files(&output).map_err(CliError::Failed)?;
    let written = write_atomically(&args.out, &files)
        .map_err(|e| CliError::Failed(format!("cannot write output: {e}")))?;
    let summary = output.summary();
    if args.json {
        let paths: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
        print_json(&json!({
            "summary": summary,
            "mass": output.mass_feed(),
            "checks": output.checks.as_ref().map(|c| &c.checks),
            "written": paths,
        }))?;
        return verdict(&args.checks, &output);
    }
    println!(
        "modgen build: servo {}, battery {}, material {}",
        summary.servo, summary.battery, summary.material
    );
    for p in &output.mass.parts {
        println!(
            "  {:<13} volume {:>8.2} cm3  mass {:>6.1} g",
            p.name,
            p.volume_m3.unwrap_or(0.0) * 1e6,
            p.mass_kg * 1e3
        );
    }
    let m = &output.mass;
    println!(
        "  module mass {:.1} g ({:.1} g molded, {:.1} g components, {:.1} g hardware; {:.1}x the 15 g thin-rod guess)",
        m.module.mass_kg * 1e3,
        m.module.parts_mass_kg * 1e3,
        m.module.components_mass_kg * 1e3,
        m.module.hardware_mass_kg * 1e3,
        m.module.ratio_to_thin_rod_guess
    );
    println!(
        "  link: length {:.1} mm, mass {:.1} g, I_zz {:.3e} kg m2 (thin rod {:.3e})",
        m.link.length_m * 1e3,
        m.link.mass_kg * 1e3,
        m.link.izz_kg_m2,
        m.link.izz_thin_rod_kg_m2
    );
    println!(
        "  envelope: {:.1} mm wide over the push-rods, {:.1} mm high; frontal section {:.1} cm2 ({:.1} cm2 without rods and switch lever; bounding box {:.1} cm2)",
        summary.width_over_rods_m * 1e3,
        summary.height_m * 1e3,
        summary.frontal_section_m2.unwrap_or(f64::NAN) * 1e4,
        summary.frontal_section_body_m2.unwrap_or(f64::NAN) * 1e4,
        summary.frontal_section_bbox_m2 * 1e4
    );
    let joint = |a| output.usable_range_deg(a);
    println!(
        "  usable joint range: pitch ±{:.1} deg, yaw ±{:.1} deg (required ±{:.1})",
        joint(crate::parts::JointAxis::Pitch),
        joint(crate::parts::JointAxis::Yaw),
        output.design.joint_range_deg
    );
    println!(
        "  checks: {} run, {} failed{}{} (reports/checks.json; `modgen check` prints the table)",
        summary.checks_run,
        summary.checks_failed.len(),
        if summary.checks_failed.is_empty() {
            ""
        } else {
            ": "
        },
        summary.checks_failed.join(", ")
    );
    if let Some(c) = &output.cost {
        let q = c.chosen();
        println!(
            "  cost: {:.2} USD per module, {:.2} per robot at {} modules ({:.2} of it parts); DFA index {:.3} (reports/cost.json, reports/bom.csv; `modgen cost` prints the table)",
            q.per_module_usd, q.per_robot_usd, q.quantity, q.parts_per_module_usd, c.assembly.dfa_index
        );
    }
    for w in &summary.warnings {
        println!("  warning: {w}");
    }
    println!(
        "  wrote {} files below {}",
        written.len(),
        args.out.display()
    );
    verdict(&args.checks, &output)
}

fn verdict(flags: &CheckFlags, output: &crate::pipeline::BuildOutput) -> Result<(), CliError> {
    match &output.checks {
        Some(report) => flags.verdict(report),
        None => Ok(()),
    }
}
