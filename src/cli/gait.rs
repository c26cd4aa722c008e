//! `modgen gait`: parses the flags (and a mass feed or a controls file),
//! hands the work to [`crate::gait`], prints the summary or one JSON
//! document, and writes the optional CSV time series atomically.

use super::{print_json, CliError};
use crate::export::{write_atomically, OutputFile};
use crate::gait::bspline::CONTROL_COUNT;
use crate::gait::gait_run::StepControls;
use crate::gait::{
    evaluate_gait, largest_stable_angle, optimise_gait, smallest_stable_links, Bump, GaitError,
    GaitParams, GaitResult, LinkParams, OptimiseOptions, Step1Choice, StepOutcome,
};
use clap::{Args, ValueEnum};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// Arguments of `modgen gait`. Defaults are the spec's reference case.
#[derive(Debug, Args)]
pub struct GaitArgs {
    /// Link mass, kg [default: 0.015].
    #[arg(long, value_name = "KG", allow_hyphen_values = true)]
    pub link_mass: Option<f64>,
    /// Link length (joint to joint), m [default: 0.14].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub link_length: Option<f64>,
    /// Link centroidal pitch inertia, kg·m² [default: thin rod m l²/12].
    #[arg(
        long,
        value_name = "KG_M2",
        allow_hyphen_values = true,
        conflicts_with = "inertia"
    )]
    pub link_inertia: Option<f64>,
    /// Inertia model instead of a value: `rod` (m l²/12).
    #[arg(long, value_name = "MODEL")]
    pub inertia: Option<String>,
    /// Link centre of mass: distance from the link's rear joint, m
    /// [default: half the link length].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub link_com: Option<f64>,
    /// A build's reports/mass.json: link.length_m, link.mass_kg,
    /// link.izz_kg_m2, link.com_m (its x: the centre of mass ahead of the
    /// rear pitch axis) and, if present, joint_range_deg.pitch.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["link_mass", "link_length", "link_inertia", "inertia", "link_com"])]
    pub mass_feed: Option<PathBuf>,
    /// Number of links N (N − b + 2 steps for a bump of b links).
    #[arg(long, value_name = "N", default_value_t = 6)]
    pub links: usize,
    /// Links in the travelling bump: 3 (the reference bump: up-slope,
    /// flat, down-slope) or 2 (a tent: up-slope, down-slope).
    #[arg(long, value_name = "B", default_value_t = 3)]
    pub bump: usize,
    /// Gait angle α, degrees.
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 45.0,
        allow_hyphen_values = true
    )]
    pub gait_angle: f64,
    /// Step time t_s, s.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1.0,
        allow_hyphen_values = true
    )]
    pub step_time: f64,
    /// Coulomb coefficient at the sliding contact.
    #[arg(
        long,
        value_name = "MU",
        default_value_t = 0.4,
        allow_hyphen_values = true
    )]
    pub mu: f64,
    /// Joint range ±, degrees [default: the mass feed's pitch range, else 45].
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub joint_range: Option<f64>,
    /// Samples per step M.
    #[arg(long, value_name = "M", default_value_t = 21)]
    pub samples: usize,
    /// Only these steps (1-based, comma separated).
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    pub steps: Vec<usize>,
    /// Step 1 actuation.
    #[arg(long, value_enum, default_value_t = Step1Arg::Best)]
    pub step1: Step1Arg,
    /// Evaluate these trajectories instead of optimising (JSON).
    #[arg(long, value_name = "FILE")]
    pub controls: Option<PathBuf>,
    /// Write the time series of each step as DIR/stepN.csv.
    #[arg(long, value_name = "DIR")]
    pub csv: Option<PathBuf>,
    /// Optimise without the base-stability constraints (the reference
    /// model's optimum); the result still reports the margins and is
    /// flagged where they break.
    #[arg(long)]
    pub no_stability: bool,
    /// Skip the search for the smallest stable number of links and the
    /// largest stable gait angle (each a series of optimisations).
    #[arg(long)]
    pub no_stability_search: bool,
    /// Print one JSON document instead of the text summary.
    #[arg(long)]
    pub json: bool,
}

/// `--step1` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Step1Arg {
    /// Lifted clear, all the bump's joints driven (three; two for the tent).
    Open,
    /// Tip sliding, one joint fewer driven.
    Closed,
    /// Both, the cheaper kept.
    Best,
}

impl From<GaitError> for CliError {
    fn from(e: GaitError) -> Self {
        CliError::Input(e.to_string())
    }
}

fn input(field: &str, value: impl std::fmt::Display, allowed: &str) -> CliError {
    CliError::Input(format!("{field} = {value}: {allowed}"))
}

fn read_text(flag: &str, path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path)
        .map_err(|e| input(flag, path.display(), &format!("a readable file ({e})")))
}

fn parse_json(flag: &str, text: &str, shown: &str) -> Result<Value, CliError> {
    serde_json::from_str(text).map_err(|e| input(flag, shown, &format!("a JSON document ({e})")))
}

/// Parses a mass feed (a build's `reports/mass.json`) shown as `shown` in
/// messages: the link parameters and the usable pitch range (degrees), if
/// the feed has one.
pub fn parse_mass_feed(text: &str, shown: &str) -> Result<(LinkParams, Option<f64>), CliError> {
    let doc = parse_json("mass-feed", text, shown)?;
    let num = |ptr: &str, unit: &str| {
        doc.pointer(ptr).and_then(Value::as_f64).ok_or_else(|| {
            input(
                "mass-feed",
                shown,
                &format!(
                    "needs the number {} ({unit})",
                    ptr.trim_start_matches('/').replace('/', ".")
                ),
            )
        })
    };
    let length_m = num("/link/length_m", "m")?;
    let link = LinkParams {
        mass_kg: num("/link/mass_kg", "kg")?,
        length_m,
        izz_kg_m2: num("/link/izz_kg_m2", "kg·m²")?,
        // The link frame sits at the rear pitch axis, x towards the head.
        com_from_rear_m: match doc.pointer("/link/com_m/0") {
            None => 0.5 * length_m,
            Some(_) => num("/link/com_m/0", "m")?,
        },
    };
    let range = match doc.pointer("/joint_range_deg/pitch") {
        None => None,
        Some(v) => Some(v.as_f64().ok_or_else(|| {
            input(
                "mass-feed",
                shown,
                "joint_range_deg.pitch must be a number (degrees)",
            )
        })?),
    };
    Ok((link, range))
}

/// Link parameters and the feed's joint range (degrees), if any.
fn link_from_args(args: &GaitArgs) -> Result<(LinkParams, Option<f64>), CliError> {
    if let Some(path) = &args.mass_feed {
        return parse_mass_feed(&read_text("mass-feed", path)?, &path.display().to_string());
    }
    let reference = GaitParams::reference().link;
    let mass_kg = args.link_mass.unwrap_or(reference.mass_kg);
    let length_m = args.link_length.unwrap_or(reference.length_m);
    if let Some(model) = &args.inertia {
        if model != "rod" {
            return Err(input(
                "inertia",
                model,
                "rod (thin rod, m l²/12), or give --link-inertia",
            ));
        }
    }
    let izz_kg_m2 = args
        .link_inertia
        .unwrap_or(mass_kg * length_m * length_m / 12.0);
    Ok((
        LinkParams {
            mass_kg,
            length_m,
            izz_kg_m2,
            com_from_rear_m: args.link_com.unwrap_or(0.5 * length_m),
        },
        None,
    ))
}

fn params_from_args(args: &GaitArgs) -> Result<GaitParams, CliError> {
    let (link, feed_range_deg) = link_from_args(args)?;
    let range_deg = args.joint_range.or(feed_range_deg).unwrap_or(45.0);
    let bump =
        Bump::from_links(args.bump).ok_or_else(|| input("bump", args.bump, Bump::ALLOWED))?;
    let params = GaitParams {
        link,
        link_count: args.links,
        gait_angle_rad: args.gait_angle.to_radians(),
        step_time_s: args.step_time,
        mu: args.mu,
        joint_range_rad: range_deg.to_radians(),
        samples: args.samples,
        bump,
    };
    params.validate()?;
    Ok(params)
}

fn read_controls(path: &Path) -> Result<Vec<StepControls>, CliError> {
    parse_controls(&read_text("controls", path)?, &path.display().to_string())
}

/// Parses a controls document, shown as `shown` in messages:
/// `{"steps": [{"step": 1, "controls": [[7 numbers], …]}, …]}`.
pub fn parse_controls(text: &str, shown: &str) -> Result<Vec<StepControls>, CliError> {
    let doc = parse_json("controls", text, shown)?;
    let bad = |at: String, what: &str| input("controls", shown, &format!("{at}: {what}"));
    let steps = doc
        .get("steps")
        .and_then(Value::as_array)
        .ok_or_else(|| bad("steps".into(), "expected a list of steps"))?;
    if steps.is_empty() {
        return Err(bad("steps".into(), "expected at least one step"));
    }
    steps
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let step = s.get("step").and_then(Value::as_u64).ok_or_else(|| {
                bad(
                    format!("steps[{i}].step"),
                    "expected a step number (integer from 1)",
                )
            })?;
            let rows = s
                .get("controls")
                .and_then(Value::as_array)
                .ok_or_else(|| bad(format!("steps[{i}].controls"), "expected a list of rows"))?;
            let controls = rows
                .iter()
                .enumerate()
                .map(|(j, r)| {
                    let at = format!("steps[{i}].controls[{j}]");
                    let values = r
                        .as_array()
                        .ok_or_else(|| bad(at.clone(), "expected a row of 7 numbers (rad)"))?;
                    if values.len() != CONTROL_COUNT {
                        return Err(bad(
                            at,
                            &format!("expected 7 numbers (rad), found {}", values.len()),
                        ));
                    }
                    let mut row = [0.0; CONTROL_COUNT];
                    for (k, v) in values.iter().enumerate() {
                        row[k] = v
                            .as_f64()
                            .ok_or_else(|| bad(format!("{at}[{k}]"), "expected a number (rad)"))?;
                    }
                    Ok(row)
                })
                .collect::<Result<Vec<_>, CliError>>()?;
            Ok(StepControls {
                step: step as usize,
                controls,
            })
        })
        .collect()
}

/// Runs `modgen gait`.
pub fn run(args: GaitArgs) -> Result<(), CliError> {
    let params = params_from_args(&args)?;
    let step1 = match args.step1 {
        Step1Arg::Open => Step1Choice::Open,
        Step1Arg::Closed => Step1Choice::Closed,
        Step1Arg::Best => Step1Choice::Best,
    };
    let result = match &args.controls {
        Some(path) => {
            let mut given = read_controls(path)?;
            if !args.steps.is_empty() {
                for s in &args.steps {
                    if !given.iter().any(|g| g.step == *s) {
                        return Err(input("steps", s, "steps present in the controls file"));
                    }
                }
                given.retain(|g| args.steps.contains(&g.step));
            }
            evaluate_gait(&params, &given, step1).map_err(|e| match e {
                GaitError::Controls { location, reason } => {
                    input("controls", path.display(), &format!("{location}: {reason}"))
                }
                other => other.into(),
            })?
        }
        None => optimise_gait(&params, &args.steps, step1, &options(&args))?,
    };
    let search = if args.no_stability_search {
        None
    } else {
        Some(StabilitySearch {
            smallest_links: smallest_stable_links(&params, step1, &options(&args))?,
            largest_angle_rad: largest_stable_angle(&params, step1, &options(&args))?,
        })
    };
    if let Some(dir) = &args.csv {
        write_csv(dir, &result)?;
    }
    if args.json {
        let mut doc = to_json(&result);
        doc["stability_search"] = search.map_or(Value::Null, |s| s.to_json());
        print_json(&doc)
    } else {
        print_summary(&result, search.as_ref());
        Ok(())
    }
}

fn options(args: &GaitArgs) -> OptimiseOptions {
    OptimiseOptions {
        base_stability: !args.no_stability,
        ..OptimiseOptions::default()
    }
}

/// The two fixes for an unstable gait (crate::gait::stability).
struct StabilitySearch {
    smallest_links: Option<usize>,
    largest_angle_rad: Option<f64>,
}

impl StabilitySearch {
    fn to_json(&self) -> Value {
        json!({
            "smallest_stable_links": self.smallest_links,
            "largest_stable_angle_rad": self.largest_angle_rad,
            "largest_stable_angle_deg": self.largest_angle_rad.map(f64::to_degrees),
        })
    }
    fn summary(&self, g: &GaitResult) -> String {
        let links = self.smallest_links.map_or(
            "no link count up to 20 gives a stable gait".to_string(),
            |n| format!("smallest stable number of links {n}"),
        );
        let angle = self.largest_angle_rad.map_or(
            format!("no stable gait angle on {} links", g.params.link_count),
            |a| {
                format!(
                    "largest stable gait angle on {} links {:.2}°",
                    g.params.link_count,
                    a.to_degrees()
                )
            },
        );
        format!(
            "stability at {:.2}°: {links}; {angle}\n",
            g.params.gait_angle_rad.to_degrees()
        )
    }
}

fn stability_json(s: &StepOutcome) -> Value {
    let Some(m) = &s.result.stability else {
        return Value::Null;
    };
    json!({
        "base_links": m.base.links,
        "base_weight_n": m.base.weight_n,
        "base_com_from_base_joint_m": m.base.com_from_near_end_m,
        "base_weight_moment_nm": m.base.weight_moment_nm(),
        "min_tip_far_end_margin_nm": m.min_tip_far_end_nm(),
        "min_tip_near_end_margin_nm": m.min_tip_near_end_nm(),
        "min_slide_margin_n": m.min_slide_n(),
        "min_wedge_margin": m.min_wedge(),
        "min_group_lift_margin_n": m.min_group_lift_n(),
    })
}

fn step_json(s: &StepOutcome) -> Value {
    let r = &s.result;
    json!({
        "base_links": s.result.stability.as_ref().map(|m| m.base.links),
        "stability": stability_json(s),
        "step": r.step,
        "mechanism": r.mechanism.name(),
        "closed": r.mechanism.is_closed(),
        "mirrored": r.mirrored,
        "global_joints": r.global_joints,
        "driven_joints": r.mechanism.driven_joints(),
        "controls": r.controls_rad,
        "effort_n2m2s": r.effort_n2m2s,
        "peak_torque_nm": r.peak_torque_nm(),
        "rms_torque_nm": r.rms_torque_nm(),
        "peak_joint_speed_rad_s": r.peak_joint_speed_rad_s(),
        "min_normal_force_n": r.min_normal_force_n(),
        "peak_base_friction_demand": r.peak_base_friction_demand(),
        "feasible": r.feasible(),
        "violations": r.violations,
        "optimisation": s.optimisation,
        "alternatives": s.alternatives.iter().map(|(m, e)| json!({"mechanism": m.name(), "effort_n2m2s": e})).collect::<Vec<_>>(),
    })
}

fn to_json(g: &GaitResult) -> Value {
    let p = &g.params;
    let mut doc = json!({
        "model": {
            "links": p.link_count,
            "link_mass_kg": p.link.mass_kg,
            "link_length_m": p.link.length_m,
            "link_izz_kg_m2": p.link.izz_kg_m2,
            "link_com_from_rear_m": p.link.com_from_rear_m,
            "gait_angle_rad": p.gait_angle_rad,
            "step_time_s": p.step_time_s,
            "mu": p.mu,
            "joint_range_rad": p.joint_range_rad,
            "samples": p.samples,
        },
        "steps": g.steps.iter().map(step_json).collect::<Vec<_>>(),
        "total_effort_n2m2s": g.total_effort_n2m2s,
        "advance_m": g.advance_m,
        "cycle_time_s": g.cycle_time_s,
        "speed_m_s": g.speed_m_s,
        "feasible": g.feasible,
    });
    // The reference bump's documents keep their form; any other says so.
    if !p.bump.is_reference() {
        doc["model"]["bump_links"] = json!(p.bump.links());
    }
    doc
}

fn fmt_list(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.4}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Prints the text summary; a closed stdout (e.g. a pipe into `head`) is
/// not worth a panic.
fn print_summary(g: &GaitResult, search: Option<&StabilitySearch>) {
    use std::io::Write;
    let mut text = summary(g);
    if let Some(s) = search {
        text += &s.summary(g);
    }
    let _ = std::io::stdout().write_all(text.as_bytes());
}

fn summary(g: &GaitResult) -> String {
    let bump = if g.params.bump.is_reference() {
        String::new()
    } else {
        format!(", {}-link bump", g.params.bump.links())
    };
    let mut o = format!(
        "gait: {} links{bump}, {} steps computed\n",
        g.params.link_count,
        g.steps.len()
    );
    for s in &g.steps {
        let r = &s.result;
        let effort = r
            .effort_n2m2s
            .map_or("undefined".to_string(), |e| format!("{e:.5e}"));
        let state = if r.feasible() {
            "feasible".to_string()
        } else {
            let names: Vec<&str> = r.violations.iter().map(|v| v.constraint.name()).collect();
            format!("INFEASIBLE ({})", names.join(", "))
        };
        o += &format!(
            "  step {} {}{}: effort {effort} N²m²s, peak torque [{}] N·m, rms [{}] N·m, {state}\n",
            r.step,
            r.mechanism.name(),
            if r.mirrored { " mirrored" } else { "" },
            fmt_list(&r.peak_torque_nm()),
            fmt_list(&r.rms_torque_nm()),
        );
        if let Some(opt) = &s.optimisation {
            let e = |v: Option<f64>| v.map_or("undefined".to_string(), |v| format!("{v:.5e}"));
            o +=
                &format!(
                "    optimiser: start {:?}, {} iterations, effort {} -> {} N²m²s, constraints {}\n",
                opt.start,
                opt.iterations,
                e(opt.effort_start_n2m2s),
                e(opt.effort_end_n2m2s),
                if opt.constraints_satisfied { "satisfied" } else { "VIOLATED" }
            );
        }
    }
    o += &match g.total_effort_n2m2s {
        Some(e) => format!("total effort {e:.5e} N²m²s\n"),
        None => "total effort undefined\n".to_string(),
    };
    o += &format!(
        "advance {:.4} m per {:.2} s cycle, speed {:.5} m/s\n",
        g.advance_m, g.cycle_time_s, g.speed_m_s
    );
    o
}

fn csv_text(s: &StepOutcome) -> String {
    let r = &s.result;
    let mut head = vec!["time_s".to_string()];
    head.extend((1..=r.theta_rad.len()).map(|j| format!("theta{j}_rad")));
    head.extend((1..=r.theta_dot_rad_s.len()).map(|j| format!("theta{j}_dot_rad_s")));
    head.extend((1..=r.torque_nm.len()).map(|j| format!("torque{j}_nm")));
    head.extend(
        [
            "normal_force_n",
            "friction_n",
            "base_force_x_n",
            "base_force_y_n",
            "tip_far_end_margin_nm",
            "tip_near_end_margin_nm",
            "slide_margin_n",
            "wedge_margin",
            "group_lift_margin_n",
        ]
        .map(String::from),
    );
    let mut out = head.join(",") + "\n";
    for m in 0..r.time_s.len() {
        let mut row = vec![r.time_s[m]];
        row.extend(r.theta_rad.iter().map(|t| t[m]));
        row.extend(r.theta_dot_rad_s.iter().map(|t| t[m]));
        row.extend(r.torque_nm.iter().map(|t| t[m]));
        let opt = |v: &Vec<f64>| v.get(m).copied().unwrap_or(f64::NAN);
        row.push(opt(&r.normal_force_n));
        row.push(opt(&r.friction_n));
        row.push(r.base_force_n.get(m).map_or(f64::NAN, |f| f[0]));
        row.push(r.base_force_n.get(m).map_or(f64::NAN, |f| f[1]));
        match &r.stability {
            Some(st) => {
                for v in [
                    &st.tip_far_end_nm,
                    &st.tip_near_end_nm,
                    &st.slide_n,
                    &st.wedge,
                    &st.group_lift_n,
                ] {
                    row.push(opt(v));
                }
            }
            None => row.extend([f64::NAN; 5]),
        }
        let cells: Vec<String> = row
            .iter()
            .map(|v| {
                if v.is_nan() {
                    String::new()
                } else {
                    format!("{v:e}")
                }
            })
            .collect();
        out += &(cells.join(",") + "\n");
    }
    out
}

/// Writes DIR/stepN.csv per step, atomically (the export stage's writer).
fn write_csv(dir: &Path, g: &GaitResult) -> Result<(), CliError> {
    let files: Vec<OutputFile> = g
        .steps
        .iter()
        .map(|s| OutputFile {
            path: format!("step{}.csv", s.result.step).into(),
            bytes: csv_text(s).into_bytes(),
        })
        .collect();
    write_atomically(dir, &files)
        .map_err(|e| CliError::Failed(format!("csv: cannot write: {e}")))?;
    Ok(())
}
