//! Runs the loop for every design of a shard on every core.
//!
//! The designs of a grid share most of their work: the parts depend only
//! on the servo and battery (the material changes masses, not shapes), the
//! checks also on the gait angle, and only the gait on everything. So each
//! geometry is built once, checked once per gait angle, and re-massed per
//! material, with the same stage functions `modgen build` calls; a test
//! holds every row equal to building that design alone.

use super::grid::{DesignPoint, SweepGrid};
use super::row::SweepRow;
use crate::catalog::Catalog;
use crate::checks::CheckOptions;
use crate::cost::{cost_report, CostInputs, CostRates};
use crate::design::{resolve, DesignInput};
use crate::gait::GaitParams;
use crate::mass::mass_report;
use crate::pipeline::{build, BuildOutput, GaitSettings, GaitStage, LoopOptions};
use crate::verdict::VerdictOptions;
use rayon::prelude::*;
use std::collections::BTreeMap;

/// How every design of a sweep is evaluated.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOptions {
    /// Check limits (the gait angle is each design's own).
    pub checks: CheckOptions,
    /// Coulomb coefficient at the sliding contact.
    pub mu: f64,
    /// Samples per gait step.
    pub samples: usize,
    /// Derating and the runtime and range targets of the verdict.
    pub verdict: VerdictOptions,
}

impl Default for SweepOptions {
    fn default() -> Self {
        let r = GaitParams::reference();
        SweepOptions {
            checks: CheckOptions::default(),
            mu: r.mu,
            samples: r.samples,
            verdict: VerdictOptions::default(),
        }
    }
}

/// The loop options of one design of the sweep: `modgen build`'s own gait
/// and verdict (the same [`BuildOutput::gait_stage`], N = modules + 1
/// links, the computed link and usable pitch range) at the design's gait
/// angle and step time, without the fixes search.
pub fn loop_options(gait_angle_deg: f64, step_time_s: f64, opts: &SweepOptions) -> LoopOptions {
    LoopOptions {
        checks: CheckOptions {
            gait_angle_deg,
            ..opts.checks.clone()
        },
        gait: Some(GaitSettings {
            step_time_s,
            mu: opts.mu,
            samples: opts.samples,
            ..GaitSettings::default()
        }),
        verdict: opts.verdict,
        fixes: None,
    }
}

/// The gait parameters a design of the sweep runs with.
pub fn gait_params(
    out: &BuildOutput,
    gait_angle_deg: f64,
    step_time_s: f64,
    opts: &SweepOptions,
) -> GaitParams {
    let l = loop_options(gait_angle_deg, step_time_s, opts);
    out.gait_params(
        l.gait.as_ref().expect("the sweep always runs the gait"),
        gait_angle_deg,
    )
}

fn design_input(base: &DesignInput, p: &DesignPoint) -> DesignInput {
    DesignInput {
        servo: Some(p.servo.clone()),
        battery: Some(p.battery.clone()),
        material: Some(p.material.clone()),
        ..base.clone()
    }
}

/// A row from a checked build, its gait stage (or the loop's error) and
/// its cost.
fn row_of(
    p: &DesignPoint,
    out: &BuildOutput,
    stage: Result<Option<GaitStage>, String>,
    cost_per_module_usd: Result<f64, String>,
) -> SweepRow {
    let mut r = SweepRow::failed(p, String::new());
    r.reason = None;
    r.binding = None;
    r.built = true;
    r.module_mass_kg = Some(out.mass.module.mass_kg);
    r.link_mass_kg = Some(out.mass.link.mass_kg);
    r.link_length_m = Some(out.mass.link.length_m);
    let checks = out.checks.as_ref();
    r.section_cm2 = checks.map(|c| c.cross_section.with_protrusions.area_mm2 * 1e-2);
    let failed: Vec<&str> = checks.map_or(Vec::new(), |c| {
        c.failed().map(|f| f.name.as_str()).collect()
    });
    r.checks_failed = Some(failed.len());
    r.first_failed_check = failed.first().map(|s| s.to_string());
    let mut binding = failed.first().map(|s| format!("check {s}"));
    match cost_per_module_usd {
        Ok(c) => r.cost_per_module_usd = Some(c),
        Err(e) => r.reason = Some(format!("cost: {e}")),
    }
    match stage {
        Ok(Some(stage)) => binding = binding.or(gait_columns(&mut r, &stage)),
        Ok(None) => {}
        Err(e) => {
            r.gait_feasible = Some(false);
            binding = binding
                .or_else(|| Some(format!("gait {}", e.split(' ').next().unwrap_or("error"))));
            r.reason = Some(format!("gait: {e}"));
        }
    }
    r.feasible = binding.is_none() && r.cost_per_module_usd.is_some();
    r.binding = binding;
    r
}

/// Fills the gait and verdict columns from a gait stage; returns what
/// binds (the first gait violation, else the verdict's first reason).
fn gait_columns(r: &mut SweepRow, stage: &GaitStage) -> Option<String> {
    let Some(g) = &stage.result else {
        r.gait_feasible = Some(false);
        return Some(format!(
            "gait not run: {}",
            stage.not_run.as_deref().unwrap_or("no result")
        ));
    };
    r.effort_n2m2s = g.total_effort_n2m2s;
    r.speed_m_s = Some(g.speed_m_s);
    r.gait_feasible = Some(g.feasible);
    let v = stage.verdict.as_ref()?;
    r.torque_margin = v.torque_margin;
    r.speed_margin = v.speed_margin;
    r.runtime_h = Some(v.runtime_h);
    r.range_m = Some(v.range_m);
    r.verdict = Some(if v.pass { "pass" } else { "fail" }.to_string());
    if !g.feasible {
        let kind = g
            .steps
            .iter()
            .find_map(|s| s.result.violations.first())
            .map_or("infeasible".to_string(), |v| {
                v.constraint.name().to_string()
            });
        return Some(format!("gait {kind}"));
    }
    (!v.pass).then(|| {
        format!(
            "verdict {}",
            v.reasons.first().map_or("fail", String::as_str)
        )
    })
}

/// Work done so far, for a progress display.
pub trait Progress: Sync {
    /// `n` more units of work are done.
    fn advance(&self, n: u64);
}

/// No progress display.
pub struct Silent;

impl Progress for Silent {
    fn advance(&self, _: u64) {}
}

/// Units of work [`run_points`] reports for `points`: one per geometry,
/// one per geometry and gait angle, one per design.
pub fn work_units(points: &[DesignPoint]) -> u64 {
    let geometries: std::collections::BTreeSet<_> =
        points.iter().map(|p| (&p.servo, &p.battery)).collect();
    let checked: std::collections::BTreeSet<_> = points
        .iter()
        .map(|p| (&p.servo, &p.battery, p.gait_angle_deg.to_bits()))
        .collect();
    (geometries.len() + checked.len() + points.len()) as u64
}

type Key = (String, String);

/// Evaluates `points` (any subset of a grid) on the current rayon pool;
/// rows in the order of `points`.
pub fn run_points(
    base: &DesignInput,
    catalog: &Catalog,
    points: &[DesignPoint],
    opts: &SweepOptions,
    progress: &dyn Progress,
) -> Vec<SweepRow> {
    // One build per geometry (servo, battery), with the first material of
    // the shard that uses it.
    let mut first: BTreeMap<Key, &DesignPoint> = BTreeMap::new();
    for p in points {
        first
            .entry((p.servo.clone(), p.battery.clone()))
            .or_insert(p);
    }
    let builds: BTreeMap<Key, Result<BuildOutput, String>> = first
        .par_iter()
        .map(|(k, p)| {
            let out = resolve(&design_input(base, p), catalog)
                .map_err(|e| format!("design: {e}"))
                .and_then(|d| build(&d).map_err(|e| format!("geometry: {e}")));
            progress.advance(1);
            (k.clone(), out)
        })
        .collect();
    // Checks per geometry and gait angle.
    let mut angles: BTreeMap<(String, String, u64), f64> = BTreeMap::new();
    for p in points {
        angles.insert(
            (
                p.servo.clone(),
                p.battery.clone(),
                p.gait_angle_deg.to_bits(),
            ),
            p.gait_angle_deg,
        );
    }
    let checked: BTreeMap<(String, String, u64), Result<BuildOutput, String>> = angles
        .par_iter()
        .map(|(k, &angle)| {
            let out = match &builds[&(k.0.clone(), k.1.clone())] {
                Ok(b) => b
                    .clone()
                    .checked(&CheckOptions {
                        gait_angle_deg: angle,
                        ..opts.checks.clone()
                    })
                    .map_err(|e| format!("checks: {e}")),
                Err(e) => Err(e.clone()),
            };
            progress.advance(1);
            (k.clone(), out)
        })
        .collect();
    points
        .par_iter()
        .map(|p| {
            let row = design_row(
                base,
                catalog,
                p,
                &checked[&(
                    p.servo.clone(),
                    p.battery.clone(),
                    p.gait_angle_deg.to_bits(),
                )],
                opts,
            );
            progress.advance(1);
            row
        })
        .collect()
}

/// One design: the checked geometry re-massed for its material, then the
/// gait.
fn design_row(
    base: &DesignInput,
    catalog: &Catalog,
    p: &DesignPoint,
    checked: &Result<BuildOutput, String>,
    opts: &SweepOptions,
) -> SweepRow {
    let geometry = match checked {
        Ok(g) => g,
        Err(e) => return SweepRow::failed(p, e.clone()),
    };
    let out = if geometry.design.material.name == p.material {
        geometry.clone()
    } else {
        let design = match resolve(&design_input(base, p), catalog) {
            Ok(d) => d,
            Err(e) => return SweepRow::failed(p, format!("design: {e}")),
        };
        BuildOutput {
            mass: mass_report(&design, &geometry.parts),
            design,
            ..geometry.clone()
        }
    };
    let stage = out
        .gait_stage(&loop_options(p.gait_angle_deg, p.step_time_s, opts))
        .map_err(|e| e.to_string());
    let cost = cost_per_module(catalog, &out);
    row_of(p, &out, stage, cost)
}

/// The cost per module at one robot's quantity, as `modgen build` prints it.
fn cost_per_module(catalog: &Catalog, out: &BuildOutput) -> Result<f64, String> {
    let rates = CostRates::from_catalog(catalog).map_err(|e| e.to_string())?;
    let molds = out.molds.as_ref().and_then(crate::cost::molds_from_set);
    let report = cost_report(&CostInputs {
        design: &out.design,
        parts: &out.parts,
        board_parts: &catalog.electronics,
        rates: &rates,
        molds: molds.as_deref(),
        quantity: None,
    })
    .map_err(|e| e.to_string())?;
    Ok(report.chosen().per_module_usd)
}

/// The rows of one shard of `grid`, on a pool of `threads` threads (0: one
/// per core).
pub fn run_sweep(
    base: &DesignInput,
    catalog: &Catalog,
    grid: &SweepGrid,
    shard: super::Shard,
    opts: &SweepOptions,
    threads: usize,
    progress: &dyn Progress,
) -> Result<Vec<SweepRow>, String> {
    let points = grid.points(shard);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| e.to_string())?;
    Ok(pool.install(|| run_points(base, catalog, &points, opts, progress)))
}
