//! The whole gait: every requested step optimised (or evaluated from given
//! controls), step 1 as the closed M1, the open M1, or the cheaper of both;
//! and the cycle totals (effort, advance Δx = 2 l (1 − cos α), speed
//! v = Δx / ((N − b + 2) t_s), (N − 1) t_s for the reference bump).

use super::bspline::CONTROL_COUNT;
use super::error::GaitError;
use super::optimise::{optimise_step, OptimiseOptions, Optimised};
use super::step_model::{StepModel, StepResult};
use super::steps::{gait_steps, Mechanism, StepPlan};
use super::GaitParams;
use serde::Serialize;
use std::cmp::Ordering;

/// How step 1 is actuated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Step1Choice {
    /// Lifted clear, all three joints driven.
    Open,
    /// Tip sliding, two joints driven.
    Closed,
    /// Both computed, the cheaper feasible one kept.
    Best,
}

/// One step's outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepOutcome {
    /// The evaluated trajectories.
    pub result: StepResult,
    /// How the optimiser got there (`None` when controls were given).
    pub optimisation: Option<Optimised>,
    /// For step 1 under `Best`: effort of each variant, N²·m²·s.
    pub alternatives: Vec<(Mechanism, Option<f64>)>,
}

/// The gait's outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GaitResult {
    /// The parameters used.
    pub params: GaitParams,
    /// The steps computed, in step order.
    pub steps: Vec<StepOutcome>,
    /// Sum of the computed steps' efforts, N²·m²·s (`None` if any is undefined).
    pub total_effort_n2m2s: Option<f64>,
    /// Advance per cycle, m.
    pub advance_m: f64,
    /// Cycle time, s.
    pub cycle_time_s: f64,
    /// Mean speed, m/s.
    pub speed_m_s: f64,
    /// Whether every computed step satisfies every constraint.
    pub feasible: bool,
}

fn plans(params: &GaitParams, steps: &[usize]) -> Result<Vec<StepPlan>, GaitError> {
    let all = gait_steps(params.link_count, params.gait_angle_rad, params.bump);
    if steps.is_empty() {
        return Ok(all);
    }
    if let Some(twice) = steps
        .iter()
        .enumerate()
        .find(|(i, s)| steps[..*i].contains(s))
    {
        return Err(GaitError::bad("steps", twice.1, "each step at most once"));
    }
    steps
        .iter()
        .map(|&s| {
            all.get(s.wrapping_sub(1)).cloned().ok_or_else(|| {
                GaitError::bad("steps", s, &format!("step numbers from 1 to {}", all.len()))
            })
        })
        .collect()
}

fn totals(params: GaitParams, steps: Vec<StepOutcome>) -> GaitResult {
    let total = steps
        .iter()
        .map(|s| s.result.effort_n2m2s)
        .sum::<Option<f64>>();
    let feasible = steps.iter().all(|s| s.result.feasible());
    GaitResult {
        params,
        steps,
        total_effort_n2m2s: total,
        advance_m: params.advance_m(),
        cycle_time_s: params.cycle_time_s(),
        speed_m_s: params.speed_m_s(),
        feasible,
    }
}

/// Optimises the requested steps (all if `steps` is empty, 1-based).
pub fn optimise_gait(
    params: &GaitParams,
    steps: &[usize],
    step1: Step1Choice,
    opts: &OptimiseOptions,
) -> Result<GaitResult, GaitError> {
    params.validate()?;
    let plans = plans(params, steps)?;
    let variants: Vec<Vec<Mechanism>> = plans
        .iter()
        .map(|plan| match (plan.step == 1, step1) {
            (true, Step1Choice::Open) => vec![plan.mechanism.open_variant()],
            (true, Step1Choice::Best) => vec![plan.mechanism, plan.mechanism.open_variant()],
            _ => vec![plan.mechanism],
        })
        .collect();
    // Every (step, variant) is an independent problem: optimise them on
    // the available cores. Each result depends only on its own problem, so
    // the outcome is the same as one after the other.
    let jobs: Vec<(usize, usize)> = variants
        .iter()
        .enumerate()
        .flat_map(|(i, v)| (0..v.len()).map(move |k| (i, k)))
        .collect();
    // Longest first (most free control points, largest system), so that
    // the last problem to start is a short one.
    let cost = |&(i, k): &(usize, usize)| {
        let m = variants[i][k];
        (m.driven_joints(), m.unknowns())
    };
    let results = run_parallel(&jobs, cost, |&(i, k)| {
        let model = StepModel::new(plans[i].with_mechanism(variants[i][k]), *params)
            .with_stability(opts.base_stability);
        let stable = optimise_step(&model, opts);
        if !opts.base_stability || stable.constraints_satisfied {
            return stable;
        }
        // No stable trajectory found: hand back the reference model's
        // optimum instead if it at least meets the reference constraints
        // (joint range, clearance, contact), which a penalty pushed
        // against an unmeetable margin may have given up. Either way the
        // result is flagged for the stability margins it breaks.
        let plain = optimise_step(&model.with_stability(false), opts);
        if tier(&plain) < tier(&stable) {
            plain
        } else {
            stable
        }
    });
    // Jobs are in (step, variant) order.
    let mut results = results.into_iter();
    let mut out = Vec::new();
    for variants in &variants {
        let mut runs: Vec<Optimised> = results.by_ref().take(variants.len()).collect();
        let alternatives = if variants.len() > 1 {
            variants
                .iter()
                .zip(&runs)
                .map(|(&m, r)| (m, r.effort_end_n2m2s))
                .collect()
        } else {
            Vec::new()
        };
        let best = (0..runs.len())
            .min_by(|&a, &b| {
                let (ra, rb) = (rank(&runs[a]), rank(&runs[b]));
                ra.0.cmp(&rb.0).then(ra.1.total_cmp(&rb.1))
            })
            .unwrap_or(0);
        let chosen = runs.swap_remove(best);
        out.push(StepOutcome {
            result: chosen.result.clone(),
            optimisation: Some(chosen),
            alternatives,
        });
    }
    Ok(totals(*params, out))
}

/// `work` applied to every job on up to the available cores (jobs taken
/// longest first by `cost`); the results in job order.
fn run_parallel<J: Sync, R: Send, K: Ord>(
    jobs: &[J],
    cost: impl Fn(&J) -> K,
    work: impl Fn(&J) -> R + Sync,
) -> Vec<R> {
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    order.sort_by_key(|&j| std::cmp::Reverse(cost(&jobs[j])));
    let workers = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(jobs.len());
    if workers <= 1 {
        return jobs.iter().map(&work).collect();
    }
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut done: Vec<(usize, R)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|_| {
                scope.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let n = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(&j) = order.get(n) else { break };
                        mine.push((j, work(&jobs[j])));
                    }
                    mine
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("an optimiser thread panicked"))
            .collect()
    });
    done.sort_by_key(|(j, _)| *j);
    done.into_iter().map(|(_, r)| r).collect()
}

/// 0: every constraint met; 1: all but the stability margins; 2: worse.
fn tier(r: &Optimised) -> u8 {
    if r.constraints_satisfied {
        0
    } else if r.result.feasible_ignoring_stability() {
        1
    } else {
        2
    }
}

/// Feasible results first, then those feasible but for stability, then
/// lower effort.
fn rank(r: &Optimised) -> (u8, f64) {
    (tier(r), r.effort_end_n2m2s.unwrap_or(f64::INFINITY))
}

/// Given trajectories of one step: its number and its control rows (rad).
#[derive(Debug, Clone, PartialEq)]
pub struct StepControls {
    /// 1-based step number.
    pub step: usize,
    /// One row of seven control points per driven joint, local joint order.
    pub controls: Vec<[f64; CONTROL_COUNT]>,
}

/// How far a row's repeated end points may sit from the step's boundary
/// angle, rad: trajectories are usually written with four decimals (0.7854
/// for π/4 is 7e-6 off), so 1e-3 leaves room for that and for hand-edited
/// files while still catching a row meant for another step or angle.
pub const BOUNDARY_TOL_RAD: f64 = 1e-3;

/// Evaluates given trajectories. Step 1 with two rows is the closed M1,
/// with three the open one. Rows whose ends are within
/// [`BOUNDARY_TOL_RAD`] of the boundary angles are accepted and snapped to
/// them (the model takes a row's free C1–C3 and the step's exact ends);
/// rows farther off are rejected; infeasible trajectories are evaluated
/// and flagged.
pub fn evaluate_gait(
    params: &GaitParams,
    given: &[StepControls],
    step1: Step1Choice,
) -> Result<GaitResult, GaitError> {
    params.validate()?;
    let all = gait_steps(params.link_count, params.gait_angle_rad, params.bump);
    let mut out = Vec::new();
    for (index, sc) in given.iter().enumerate() {
        let at = |s: &str| format!("steps[{index}]{s}");
        let Some(plan) = all.get(sc.step.wrapping_sub(1)) else {
            return Err(GaitError::Controls {
                location: at(".step"),
                reason: format!("{} is not a step; allowed 1 to {}", sc.step, all.len()),
            });
        };
        let mechanism = match (plan.step, sc.controls.len()) {
            (1, n) => {
                step1_variant(plan.mechanism, n, step1).map_err(|allowed| GaitError::Controls {
                    location: at(".controls"),
                    reason: format!("{n} rows; allowed {allowed}"),
                })?
            }
            (_, n) if n != plan.mechanism.driven_joints() => {
                return Err(GaitError::Controls {
                    location: at(".controls"),
                    reason: format!(
                        "{n} rows; step {} ({}) drives {} joints",
                        plan.step,
                        plan.mechanism.name(),
                        plan.mechanism.driven_joints()
                    ),
                });
            }
            _ => plan.mechanism,
        };
        check_ends(plan, &sc.controls, &at)?;
        let model = StepModel::new(plan.with_mechanism(mechanism), *params);
        let result = model.evaluate(&StepModel::params_from_rows(&sc.controls));
        out.push(StepOutcome {
            result,
            optimisation: None,
            alternatives: Vec::new(),
        });
    }
    Ok(totals(*params, out))
}

/// Step 1's variant for `rows` control rows (the closed lift drives one
/// joint fewer than the open one) under `step1`, or what is allowed.
fn step1_variant(lift: Mechanism, rows: usize, step1: Step1Choice) -> Result<Mechanism, String> {
    let open = lift.open_variant();
    let closed_rows = lift.driven_joints();
    let open_rows = open.driven_joints();
    let count = |n: usize| format!("{n} row{}", if n == 1 { "" } else { "s" });
    let closed_text = format!("{} (closed {})", count(closed_rows), lift.name());
    let open_text = format!("{} (open {})", count(open_rows), lift.name());
    match step1 {
        Step1Choice::Closed | Step1Choice::Best if rows == closed_rows => Ok(lift),
        Step1Choice::Open | Step1Choice::Best if rows == open_rows => Ok(open),
        Step1Choice::Closed => Err(closed_text),
        Step1Choice::Open => Err(open_text),
        Step1Choice::Best => Err(format!("{closed_text} or {open_text}")),
    }
}

fn check_ends(
    plan: &StepPlan,
    rows: &[[f64; CONTROL_COUNT]],
    at: &dyn Fn(&str) -> String,
) -> Result<(), GaitError> {
    for (j, row) in rows.iter().enumerate() {
        let ends = [
            (0, plan.start_rad[j], "start"),
            (1, plan.start_rad[j], "start"),
            (5, plan.end_rad[j], "end"),
            (6, plan.end_rad[j], "end"),
        ];
        for (k, want, which) in ends {
            // A NaN row end is rejected too.
            let within = (row[k] - want).abs().partial_cmp(&BOUNDARY_TOL_RAD);
            if !matches!(within, Some(Ordering::Less | Ordering::Equal)) {
                return Err(GaitError::Controls {
                    location: at(&format!(".controls[{j}][{k}]")),
                    reason: format!(
                        "{} rad does not match the step's {which} angle {want} rad of local joint {}; allowed within {BOUNDARY_TOL_RAD} rad",
                        row[k],
                        j + 1
                    ),
                });
            }
        }
    }
    Ok(())
}
