//! `modgen build`.

use super::check::{check_error, CheckFlags};
use super::{print_json, CliError, DesignFlags};
use crate::export::{build_files, write_atomically};
use crate::pipeline::{build, GaitSettings, GaitStage, LoopError, LoopOptions};
use crate::verdict::{FixOptions, PowerOptions, VerdictOptions};
use clap::Args;
use serde_json::json;
use std::path::PathBuf;

/// The gait and verdict flags of `modgen build` (the gait angle is the
/// checks' `--gait-angle`).
#[derive(Debug, Clone, Args)]
pub struct LoopFlags {
    /// Skip the gait and the servo and battery verdict.
    #[arg(long)]
    pub no_gait: bool,
    /// Gait step time t_s, s.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub step_time: f64,
    /// Coulomb coefficient at the sliding contact.
    #[arg(
        long,
        value_name = "MU",
        default_value_t = 0.4,
        allow_negative_numbers = true
    )]
    pub mu: f64,
    /// Gait samples per step.
    #[arg(long, value_name = "M", default_value_t = 21)]
    pub samples: usize,
    /// Fraction of the servo's stall torque counted on.
    #[arg(
        long,
        value_name = "FRACTION",
        default_value_t = 0.5,
        allow_negative_numbers = true
    )]
    pub derate: f64,
    /// Runtime the mission needs, hours.
    #[arg(
        long,
        value_name = "H",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub runtime_h: f64,
    /// Distance the mission needs, metres.
    #[arg(
        long,
        value_name = "M",
        default_value_t = 300.0,
        allow_negative_numbers = true
    )]
    pub range_m: f64,
    /// Fraction of the pack's capacity that may be used.
    #[arg(
        long,
        value_name = "FRACTION",
        default_value_t = 0.8,
        allow_negative_numbers = true
    )]
    pub usable_capacity: f64,
    /// Board current each module draws besides its servos, A (default:
    /// the catalog board's `supply_current_ma`).
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    pub board_current: Option<f64>,
    /// Do not search fixes when the verdict fails.
    #[arg(long)]
    pub no_fixes: bool,
}

impl LoopFlags {
    /// The loop options, with the catalog's servos as fix candidates.
    pub fn options(
        &self,
        checks: crate::checks::CheckOptions,
        catalog: &crate::catalog::Catalog,
    ) -> LoopOptions {
        let gait = (!self.no_gait).then(|| GaitSettings {
            step_time_s: self.step_time,
            mu: self.mu,
            samples: self.samples,
            ..GaitSettings::default()
        });
        let fixes = (!self.no_fixes && !self.no_gait)
            .then(|| FixOptions::with_servos(catalog.servos.values().cloned().collect()));
        LoopOptions {
            checks,
            gait,
            verdict: VerdictOptions {
                derate: self.derate,
                power: PowerOptions {
                    usable_fraction: self.usable_capacity,
                    runtime_target_h: self.runtime_h,
                    range_target_m: self.range_m,
                    board_current_a: self.board_current,
                },
            },
            fixes,
        }
    }
}

/// Arguments of `modgen build`.
#[derive(Debug, Args)]
pub struct BuildArgs {
    /// The design.
    #[command(flatten)]
    pub design: DesignFlags,
    /// The check limits and --strict.
    #[command(flatten)]
    pub checks: CheckFlags,
    /// The gait and verdict.
    #[command(flatten)]
    pub gait: LoopFlags,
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
    /// Skip the mold tooling (and so the toolpaths): parts, checks, gait
    /// and cost only, as one row of `modgen sweep` evaluates a design.
    #[arg(long)]
    pub no_molds: bool,
}

/// Runs `modgen build`.
pub fn run(args: BuildArgs) -> Result<(), CliError> {
    let (catalog, design) = args.design.resolve()?;
    let opts = args.checks.options_with(&catalog)?;
    let (rates, quantity) = super::cost::cost_setup(&catalog, args.quantity)?;
    let loop_opts = args.gait.options(opts.clone(), &catalog);
    loop_opts
        .verdict
        .validate()
        .map_err(|e| CliError::Input(e.to_string()))?;
    let output = build(&design).map_err(|e| CliError::Failed(format!("geometry: {e}")))?;
    let output = output.checked(&opts).map_err(check_error)?;
    // The tooling (molds, then their programs) and the gait (with its
    // fixes) read only the checked build, not each other: both run at once.
    let tooling = || -> Result<_, CliError> {
        if args.no_molds {
            return Ok(None);
        }
        // The programs read the mold pieces, not the mold checks: the checks
        // run beside the programs.
        let mold_opts = crate::molds::MoldOptions::from_checks(&opts);
        let mut molds = crate::molds::build_molds(
            &output.design,
            &output.parts,
            &crate::molds::MoldOptions {
                run_checks: false,
                ..mold_opts.clone()
            },
        )
        .map_err(mold_error)?;
        let (checks, programs) = rayon::join(
            || crate::molds::check_molds(&molds.molds, &output.design, &output.parts, &mold_opts),
            || {
                crate::pipeline::plan_toolpaths(
                    &molds,
                    &output.design,
                    &catalog,
                    &crate::toolpath::ToolpathOptions::default(),
                )
            },
        );
        molds.checks = checks;
        let programs = programs.map_err(|e| CliError::Failed(format!("toolpaths: {e}")))?;
        Ok(Some((molds, programs)))
    };
    let (tooling, gait) = rayon::join(tooling, || output.gait_stage(&loop_opts));
    let (tooling, gait) = (tooling?, gait.map_err(loop_error)?);
    let mut output = output.with_gait_stage(gait);
    if let Some((molds, programs)) = tooling {
        output = output.with_mold_set(molds);
        if let Some(p) = programs {
            output = output.with_toolpath_set(p);
        }
    }
    let output = output
        .with_firmware()
        .map_err(|e| CliError::Failed(format!("firmware: {e}")))?;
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
            "gait": output.gait.as_ref().map(GaitStage::document),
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
    if let Some(tp) = &output.toolpaths {
        let total: f64 = tp.pieces.iter().map(|p| p.machining_time_s).sum();
        let gouge = tp
            .pieces
            .iter()
            .map(|p| p.verification.max_gouge_mm)
            .fold(0.0, f64::max);
        println!(
            "  toolpaths: {} programs (molds/*.nc, molds/toolpaths.json), machining {:.1} min, largest simulated gouge {:.4} mm",
            tp.pieces.len(),
            total / 60.0,
            gouge
        );
    }
    for w in &summary.warnings {
        println!("  warning: {w}");
    }
    if let Some(stage) = &output.gait {
        print!("{}", gait_text(stage));
    }
    println!(
        "  wrote {} files below {}",
        written.len(),
        args.out.display()
    );
    verdict(&args.checks, &output)
}

fn loop_error(e: LoopError) -> CliError {
    match e {
        LoopError::Checks(c) => check_error(c),
        LoopError::Gait(g) => CliError::Input(g.to_string()),
        LoopError::Verdict(v) => CliError::Input(v.to_string()),
        other => CliError::Failed(other.to_string()),
    }
}

/// Under `--strict`, a failed check or a failed verdict is exit code 3.
fn verdict(flags: &CheckFlags, output: &crate::pipeline::BuildOutput) -> Result<(), CliError> {
    if let Some(report) = &output.checks {
        flags.verdict(report)?;
    }
    match &output.gait {
        Some(stage) if flags.strict && !stage.pass() => Err(CliError::Strict(format!(
            "the servo and battery verdict failed: {}",
            stage.verdict.as_ref().map_or_else(
                || stage.not_run.clone().unwrap_or_default(),
                |v| v.reasons.join("; ")
            )
        ))),
        _ => Ok(()),
    }
}

fn margin(v: Option<f64>) -> String {
    v.map_or("n/a".into(), |v| format!("{v:.3}"))
}

/// The gait, verdict and fixes lines of the text summary.
fn gait_text(stage: &GaitStage) -> String {
    let p = &stage.params;
    let mut o = format!(
        "  gait: {} links of {:.1} mm, {:.1} g, I_zz {:.3e} kg m2 (the computed link); angle {:.1} deg, step {:.2} s, mu {}, pitch range ±{:.1} deg\n",
        p.link_count,
        p.link.length_m * 1e3,
        p.link.mass_kg * 1e3,
        p.link.izz_kg_m2,
        p.gait_angle_rad.to_degrees(),
        p.step_time_s,
        p.mu,
        p.joint_range_rad.to_degrees()
    );
    if let Some(why) = &stage.not_run {
        o += &format!("  verdict: FAIL: the gait cannot run: {why}\n");
    }
    if let (Some(g), Some(v)) = (&stage.result, &stage.verdict) {
        o += &format!(
            "    {}; effort {}, speed {:.2} cm/s ({:.2} cm per {:.1} s cycle)\n",
            if g.feasible { "feasible" } else { "INFEASIBLE" },
            g.total_effort_n2m2s
                .map_or("undefined".into(), |e| format!("{e:.4e} N2m2s")),
            g.speed_m_s * 100.0,
            g.advance_m * 100.0,
            g.cycle_time_s
        );
        let a = &v.actuator;
        o += &format!(
            "    servo at the shaft ({} at {:.1} V: stall {:.3} N m x derate {}, no-load {:.2} rad/s): torque margin {} (straight-line start {}), speed margin {} (start {})\n",
            a.line.servo,
            a.line.supply_v,
            a.line.stall_torque_nm,
            a.line.derate,
            a.line.no_load_speed_rad_s,
            margin(v.torque_margin),
            margin(a.straight_line_torque_margin),
            margin(v.speed_margin),
            margin(a.straight_line_speed_margin)
        );
        let pw = &v.power;
        o += &format!(
            "    power: {:.2} W from the packs, {:.0} J/m; peak module current {:.2} A (pack allows {:.2} A); runtime {:.2} h (target {}), range {:.0} m (target {})\n",
            pw.average_power_w,
            pw.energy_per_m_j,
            pw.peak_current_a,
            pw.battery_max_current_a,
            pw.runtime_h,
            pw.options.runtime_target_h,
            pw.range_m,
            pw.options.range_target_m
        );
        o += &format!("  verdict: {}\n", v.one_line());
    }
    if let Some(f) = &stage.fixes {
        let unfit = f
            .servos
            .iter()
            .filter(|s| s.module_mass_kg.is_none())
            .count();
        o += &format!(
            "  fixes: servos that pass: {} ({} tried, {} do not fit the layout)\n",
            if f.passing_servos.is_empty() {
                "none".into()
            } else {
                f.passing_servos.join(", ")
            },
            f.servos.len(),
            unfit
        );
        let best = f
            .servos
            .iter()
            .filter(|s| s.torque_margin.is_some())
            .max_by(|a, b| {
                a.torque_margin
                    .partial_cmp(&b.torque_margin)
                    .unwrap_or(std::cmp::Ordering::Equal)
            });
        if let (true, Some(b)) = (f.passing_servos.is_empty(), best) {
            o += &format!(
                "    best torque margin among them: {} ({})\n",
                b.servo,
                margin(b.torque_margin)
            );
        }
        o += &format!(
            "    gait settings where {} passes: {}\n",
            stage.verdict.as_ref().map_or("the servo".to_string(), |v| v
                .actuator
                .line
                .servo
                .clone()),
            if f.passing_gait_settings.is_empty() {
                format!("none of {} tried", f.gait_settings.len())
            } else {
                f.passing_gait_settings
                    .iter()
                    .map(|g| format!("{:.0} deg / {:.1} s", g.gait_angle_deg, g.step_time_s))
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        );
        if let Some(a) = f.largest_envelope_angle_deg {
            o += &format!(
                "    largest gait angle whose envelope fits the section limit: {a:.1} deg\n"
            );
        }
        if let Some(g) = &f.stable_gait {
            o += &format!(
                "    the gait is not stable ({}): no servo alone makes this robot walk\n",
                g.infeasible.join("; ")
            );
            o += &match g.smallest_stable_modules {
                Some(n) => {
                    format!("    smallest robot with a stable gait at this angle: {n} modules\n")
                }
                None if g.errors.iter().any(|e| e.contains("module count")) => String::new(),
                None => format!(
                    "    no stable gait at this angle on {} to {} modules\n",
                    g.modules_searched[0], g.modules_searched[1]
                ),
            };
            o += &match g.largest_stable_angle_deg {
                Some(a) => format!("    largest stable gait angle on this robot: {a:.1} deg\n"),
                None if g.errors.iter().any(|e| e.contains("gait angle")) => String::new(),
                None => format!(
                    "    no stable gait angle on this robot from {:.0} to {:.1} deg\n",
                    g.angles_searched_deg[0], g.angles_searched_deg[1]
                ),
            };
            for e in &g.errors {
                o += &format!("    {e}\n");
            }
        }
        if let Some(r) = &f.required_servo {
            o += &format!(
                "    this module needs a servo of at least {} kg cm stall at {:.2} rad/s no-load, or {} s/60 deg at {:.3} N m stall (derate {})\n",
                r.stall_torque_kg_cm.map_or("(no torque suffices)".into(), |t| format!("{t:.2}")),
                r.at_no_load_speed_rad_s,
                r.speed_s_per_60deg.map_or("(no speed suffices)".into(), |s| format!("{s:.3}")),
                r.at_stall_torque_nm,
                r.derate
            );
        }
    }
    o
}

/// A molds-stage error: a bad option is the user's (exit 2), a kernel
/// failure is ours.
pub(super) fn mold_error(e: crate::molds::MoldError) -> CliError {
    match e {
        crate::molds::MoldError::BadOption { .. } => CliError::Input(e.to_string()),
        other => CliError::Failed(format!("molds: {other}")),
    }
}
