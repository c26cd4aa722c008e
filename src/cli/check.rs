//! `modgen check`: builds the module in memory and runs every design check.

use super::{print_json, CliError, DesignFlags};
use crate::checks::{run_all, CheckError, CheckOptions, CheckReport};
use clap::Args;

/// Arguments of `modgen check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The design.
    #[command(flatten)]
    pub design: DesignFlags,
    /// The check limits.
    #[command(flatten)]
    pub checks: CheckFlags,
    /// Print one JSON document instead of the text table.
    #[arg(long)]
    pub json: bool,
}

/// Check limits and `--strict`, shared by `check` and `build`.
#[derive(Debug, Clone, Args)]
pub struct CheckFlags {
    /// Largest allowed frontal cross-section (module and gait envelope), cm².
    #[arg(
        long,
        value_name = "CM2",
        default_value_t = 50.0,
        allow_negative_numbers = true
    )]
    pub max_section: f64,
    /// Gait lift angle, degrees: the pitch range must reach it.
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 45.0,
        allow_negative_numbers = true
    )]
    pub gait_angle: f64,
    /// The mold cutters the shop has, comma-separated catalog names (all
    /// catalog cutters by default); machinability reads their reach and
    /// diameter.
    #[arg(long, value_name = "NAMES", value_delimiter = ',')]
    pub cutters: Option<Vec<String>>,
    /// Safety factor the structural check asks of the casing material's
    /// strength over its stress at servo stall.
    #[arg(
        long,
        value_name = "FACTOR",
        default_value_t = 3.0,
        allow_negative_numbers = true
    )]
    pub safety_factor: f64,
    /// Exit with code 3 when any check fails (outputs are still written).
    #[arg(long)]
    pub strict: bool,
}

impl CheckFlags {
    /// The validated check options.
    pub fn options(&self) -> Result<CheckOptions, CliError> {
        let opts = CheckOptions {
            max_section_cm2: self.max_section,
            gait_angle_deg: self.gait_angle,
            safety_factor: self.safety_factor,
            ..CheckOptions::default()
        };
        opts.validate().map_err(check_error)?;
        Ok(opts)
    }

    /// The check options with the cutters of `catalog` (a user's
    /// `--catalog` included) that `--cutters` names.
    pub fn options_with(
        &self,
        catalog: &crate::catalog::Catalog,
    ) -> Result<CheckOptions, CliError> {
        let mut opts = self.options()?;
        opts.cutters = match &self.cutters {
            None => catalog.cutters.values().cloned().collect(),
            Some(names) => names
                .iter()
                .map(|n| {
                    catalog.cutters.get(n.trim()).cloned().ok_or_else(|| {
                        let known: Vec<&str> = catalog.cutters.keys().map(String::as_str).collect();
                        CliError::Input(format!(
                            "--cutters = {n}: allowed: catalog cutters {}",
                            known.join(", ")
                        ))
                    })
                })
                .collect::<Result<_, _>>()?,
        };
        if opts.cutters.is_empty() {
            return Err(CliError::Input(
                "--cutters = (none): allowed: at least one catalog cutter".into(),
            ));
        }
        Ok(opts)
    }

    /// Under `--strict`, a failed check is exit code 3.
    pub fn verdict(&self, report: &CheckReport) -> Result<(), CliError> {
        if self.strict && !report.all_pass {
            let names: Vec<&str> = report.failed().map(|c| c.name.as_str()).collect();
            return Err(CliError::Strict(format!(
                "{} design checks failed: {}",
                names.len(),
                names.join(", ")
            )));
        }
        Ok(())
    }
}

pub(super) fn check_error(e: CheckError) -> CliError {
    match e {
        CheckError::BadOption {
            name,
            value,
            allowed,
        } => {
            let flag = match name {
                "max_section_cm2" => "--max-section",
                "gait_angle_deg" => "--gait-angle",
                "safety_factor" => "--safety-factor",
                other => other,
            };
            CliError::Input(format!("{flag} = {value}: allowed: {allowed}"))
        }
        other => CliError::Failed(other.to_string()),
    }
}

/// The text table: one line per check.
pub fn format_table(report: &CheckReport) -> String {
    let mut out = String::new();
    out.push_str(&format!(
        "{:<36} {:>10}    {:>10} {:<5} {}\n",
        "check", "value", "limit", "unit", "pass"
    ));
    for c in &report.checks {
        let verdict = if c.pass { "pass" } else { "FAIL" };
        out.push_str(&format!(
            "{:<36} {:>10.3} {} {:>10.3} {:<5} {}  {}\n",
            c.name,
            c.value,
            c.bound.symbol(),
            c.limit,
            c.unit,
            verdict,
            c.detail
        ));
    }
    let failed = report.failed().count();
    out.push_str(&format!(
        "{} checks, {} failed; {} collision queries in the range-of-motion sweep\n",
        report.checks.len(),
        failed,
        report.range_of_motion.collision_queries
    ));
    for m in &report.moldability {
        let zero: f64 = m
            .draft
            .iter()
            .filter(|b| b.to_deg <= 0.01)
            .map(|b| b.area_mm2)
            .fold(0.0, |a, b| a + b);
        let near: f64 = m.draft.iter().map(|b| b.area_mm2).fold(0.0, |a, b| a + b);
        out.push_str(&format!(
            "draft {}: {near:.0} mm2 of faces within 10 deg of the pull, {zero:.0} mm2 of them at 0 deg\n",
            m.part.file_stem()
        ));
    }
    out
}

/// Runs `modgen check`.
pub fn run(args: CheckArgs) -> Result<(), CliError> {
    let (catalog, design) = args.design.resolve()?;
    let opts = args.checks.options_with(&catalog)?;
    let parts = crate::parts::build_module(&design).map_err(|e| CliError::Failed(e.to_string()))?;
    let report = run_all(&design, &parts, &opts).map_err(check_error)?;
    if args.json {
        print_json(&report)?;
    } else {
        print!("{}", format_table(&report));
    }
    args.checks.verdict(&report)
}
