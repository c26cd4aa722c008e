//! The optimised gait as one cycle of joint angles at the control tick.
//!
//! Each step's trajectories are re-evaluated with one sample per control
//! tick (the driven joints are B-splines of their control points, the
//! passive ones follow from the contact constraint), so every tick carries
//! the angle the optimised trajectory gives at that instant, not an
//! interpolation between the optimiser's samples. Joints a step does not
//! move hold their angle.
//!
//! Joint numbering: the gait's global joint j (1-based, j = 1 next to the
//! head link) is the robot's pitch joint of module `N − j` for N links
//! (module 1 at the tail, as in the URDF).

use super::error::FirmwareError;
use crate::gait::{gait_steps, GaitParams, GaitResult, StepModel};
use serde::Serialize;

/// One step of the cycle as a replay needs it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycleStep {
    /// 1-based step number.
    pub step: usize,
    /// Mechanism name ("M1", "M1 open", …).
    pub mechanism: &'static str,
    /// Whether the base is the tail.
    pub mirrored: bool,
    /// Global joint of each local joint.
    pub global_joints: Vec<usize>,
    /// Links of the lying base (the model holds them still).
    pub base_links: usize,
    /// First tick of the step.
    pub start_tick: usize,
}

/// One gait cycle sampled at the control tick.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycleTrajectory {
    /// The gait's parameters.
    pub params: GaitParams,
    /// The steps in order.
    pub steps: Vec<CycleStep>,
    /// Control tick, s (the step time divided into whole ticks).
    pub tick_s: f64,
    /// Ticks per gait step.
    pub ticks_per_step: usize,
    /// Time of each tick from the start of the cycle, s; the last entry
    /// closes the cycle (time = cycle time, the pose of tick 0 again).
    pub time_s: Vec<f64>,
    /// Global joint angle θ_j of the gait model, rad, `[j − 1][tick]`.
    pub theta_rad: Vec<Vec<f64>>,
    /// Step (1-based) each tick belongs to (the closing tick: the last).
    pub step_of_tick: Vec<usize>,
}

impl CycleTrajectory {
    /// Ticks per cycle (the closing tick not counted).
    pub fn ticks(&self) -> usize {
        self.time_s.len() - 1
    }

    /// Number of joints (N − 1 for N links).
    pub fn joints(&self) -> usize {
        self.theta_rad.len()
    }

    /// The gait joint (1-based) that module `module` (1-based from the
    /// tail) drives with its pitch servo.
    pub fn gait_joint_of_module(&self, module: usize) -> usize {
        self.joints() + 1 - module
    }

    /// First tick at which `gait_joint` (1-based) moves: where the
    /// travelling wave reaches it.
    pub fn wave_arrival_tick(&self, gait_joint: usize) -> usize {
        let row = &self.theta_rad[gait_joint - 1];
        row.windows(2).position(|w| w[0] != w[1]).unwrap_or(0)
    }
}

/// The control tick, s, used when none is given: the 50 Hz frame of hobby
/// servos (one pulse every 20 ms).
pub const SERVO_FRAME_S: f64 = 0.02;

/// Samples `gait` (every step of the cycle, in order) at the tick nearest
/// `tick_s` that divides the step time into whole ticks.
pub fn cycle_trajectory(gait: &GaitResult, tick_s: f64) -> Result<CycleTrajectory, FirmwareError> {
    let params = gait.params;
    let plans = gait_steps(params.link_count, params.gait_angle_rad, params.bump);
    let got: Vec<usize> = gait.steps.iter().map(|s| s.result.step).collect();
    if got != (1..=plans.len()).collect::<Vec<_>>() {
        return Err(FirmwareError::PartialCycle {
            steps: got,
            expected: plans.len(),
        });
    }
    if !(tick_s.is_finite() && tick_s > 0.0 && tick_s <= params.step_time_s / 2.0) {
        return Err(FirmwareError::bad(
            "tick",
            format!("{tick_s} s"),
            &format!(
                "a time above 0 and at most half the step time ({} s)",
                params.step_time_s / 2.0
            ),
        ));
    }
    // samples = ticks + 1 must be an allowed sample count of the model.
    let ticks_per_step = ((params.step_time_s / tick_s).round() as usize)
        .clamp(2, *crate::gait::SAMPLES_RANGE.end() - 1);
    let dt = params.step_time_s / ticks_per_step as f64;
    let joints = params.link_count - 1;
    let mut theta = vec![Vec::with_capacity(plans.len() * ticks_per_step + 1); joints];
    let mut step_of_tick = Vec::new();
    let mut steps = Vec::with_capacity(plans.len());
    let mut current = vec![0.0; joints];
    let mut sampled = params;
    sampled.samples = ticks_per_step + 1;
    for (plan, outcome) in plans.iter().zip(&gait.steps) {
        let model = StepModel::new(plan.with_mechanism(outcome.result.mechanism), sampled);
        let r = model.evaluate(&StepModel::params_from_rows(&outcome.result.controls_rad));
        steps.push(CycleStep {
            step: plan.step,
            mechanism: outcome.result.mechanism.name(),
            mirrored: plan.mirrored,
            global_joints: plan.global_joints.clone(),
            base_links: plan.base_links,
            start_tick: step_of_tick.len(),
        });
        for tick in 0..ticks_per_step {
            for (local, &g) in r.global_joints.iter().enumerate() {
                current[g - 1] = r.theta_rad[local][tick];
            }
            for (row, &v) in theta.iter_mut().zip(&current) {
                row.push(v);
            }
            step_of_tick.push(plan.step);
        }
        for (local, &g) in r.global_joints.iter().enumerate() {
            current[g - 1] = r.theta_rad[local][ticks_per_step];
        }
    }
    for (row, &v) in theta.iter_mut().zip(&current) {
        row.push(v);
    }
    step_of_tick.push(plans.len());
    let total = plans.len() * ticks_per_step;
    Ok(CycleTrajectory {
        params,
        steps,
        tick_s: dt,
        ticks_per_step,
        time_s: (0..=total).map(|k| k as f64 * dt).collect(),
        theta_rad: theta,
        step_of_tick,
    })
}
