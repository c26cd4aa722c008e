//! Stage: verdict. Whether the chosen servo and battery can walk the robot
//! the gait stage optimised, and (in [`fixes`]) what would.
//!
//! ## Purpose and design
//! Takes the optimised gait (and its straight-line start), the pitch
//! push-rod's [`LinkageMap`] from the checks, the servo and battery from
//! the design and the board's regulated voltage, and returns plain data:
//! per joint and step the servo-shaft demand against the servo's
//! torque-speed line ([`actuator`]), each module's current, runtime and
//! range ([`power`]), and one pass/fail with its reasons. No I/O, no
//! global state.
//!
//! | file | computes |
//! |---|---|
//! | [`actuator`] | torque and speed at the servo shaft through the linkage, against the derated line |
//! | [`power`] | servo and board current, runtime and range on the pack |
//! | [`fixes`] | passing servos, gait settings and the servo a module would need, by re-running the loop |
//!
//! ## Units
//! SI: N·m, rad/s, A, V, W, h for runtimes, m for ranges.

pub mod actuator;
pub mod error;
pub mod fixes;
pub mod power;

pub use actuator::{ActuatorVerdict, JointDemand, ServoLine};
pub use error::VerdictError;
pub use fixes::{FixOptions, Fixes};
pub use power::{PowerOptions, PowerVerdict};

use crate::catalog::{Battery, Servo};
use crate::checks::linkage::LinkageMap;
use crate::gait::{gait_steps, GaitResult, StepModel, StepOutcome};
use serde::Serialize;

/// Verdict options.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct VerdictOptions {
    /// Fraction of the servo's stall torque counted on (`--derate`).
    pub derate: f64,
    /// Runtime, range, capacity and board current.
    pub power: PowerOptions,
}

impl Default for VerdictOptions {
    fn default() -> Self {
        VerdictOptions {
            derate: 0.5,
            power: PowerOptions::default(),
        }
    }
}

impl VerdictOptions {
    /// Rejects values out of range, naming the option as its CLI flag.
    pub fn validate(&self) -> Result<(), VerdictError> {
        let p = &self.power;
        let rules: [(&'static str, f64, f64, f64); 5] = [
            ("--derate", self.derate, 0.0, 1.0),
            ("--usable-capacity", p.usable_fraction, 0.0, 1.0),
            ("--runtime-h", p.runtime_target_h, 0.0, 1e4),
            ("--range-m", p.range_target_m, 0.0, 1e7),
            (
                "--board-current",
                p.board_current_a.unwrap_or(0.0),
                -1e-300,
                10.0,
            ),
        ];
        for (name, value, lo, hi) in rules {
            if !(value.is_finite() && value > lo && value <= hi) {
                return Err(VerdictError::BadOption {
                    name,
                    value,
                    allowed: if lo < 0.0 {
                        format!("from 0 to {hi}")
                    } else {
                        format!("more than {lo} and at most {hi}")
                    },
                });
            }
        }
        Ok(())
    }
}

/// The verdict on one build's gait.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// Smallest torque margin over joints and steps (available over
    /// required at the servo shaft; `None` if no torque is asked).
    pub torque_margin: Option<f64>,
    /// Smallest speed margin over joints and steps.
    pub speed_margin: Option<f64>,
    /// Robot runtime on its packs, h.
    pub runtime_h: f64,
    /// Range at the gait speed in that time, m.
    pub range_m: f64,
    /// Whether the gait itself is feasible (every step within its
    /// constraints).
    pub gait_feasible: bool,
    /// Gait feasible, actuator and power verdicts passed.
    pub pass: bool,
    /// Why it fails, one short phrase each (empty when it passes).
    pub reasons: Vec<String>,
    /// Servo-shaft demands against the line.
    pub actuator: ActuatorVerdict,
    /// Currents, runtime, range.
    pub power: PowerVerdict,
}

impl Verdict {
    /// The verdict in one line a designer reads.
    pub fn one_line(&self) -> String {
        let m = |v: Option<f64>| v.map_or("n/a".to_string(), |v| format!("{v:.2}"));
        let head = if self.pass { "PASS" } else { "FAIL" };
        let mut s = format!(
            "{head}: servo {} torque margin {}, speed margin {} (derate {}); runtime {:.2} h, range {:.0} m",
            self.actuator.line.servo,
            m(self.torque_margin),
            m(self.speed_margin),
            self.actuator.line.derate,
            self.runtime_h,
            self.range_m
        );
        if !self.reasons.is_empty() {
            s += &format!(" — {}", self.reasons.join("; "));
        }
        s
    }
}

/// The straight-line start of every step of `gait` (same mechanisms),
/// evaluated: what the optimiser started from.
pub fn straight_line_gait(gait: &GaitResult) -> GaitResult {
    let p = gait.params;
    let plans = gait_steps(p.link_count, p.gait_angle_rad, p.bump);
    let steps: Vec<StepOutcome> = gait
        .steps
        .iter()
        .filter_map(|s| {
            let plan = plans.get(s.result.step.checked_sub(1)?)?;
            let model = StepModel::new(plan.with_mechanism(s.result.mechanism), p);
            Some(StepOutcome {
                result: model.evaluate(&model.straight_line()),
                optimisation: None,
                alternatives: Vec::new(),
            })
        })
        .collect();
    GaitResult {
        params: p,
        total_effort_n2m2s: steps.iter().map(|s| s.result.effort_n2m2s).sum(),
        feasible: steps.iter().all(|s| s.result.feasible()),
        steps,
        advance_m: gait.advance_m,
        cycle_time_s: gait.cycle_time_s,
        speed_m_s: gait.speed_m_s,
    }
}

/// What the verdict needs of a build: the pitch linkage, the servo, the
/// battery and the voltage the board gives the servos.
#[derive(Debug, Clone, Copy)]
pub struct Drive<'a> {
    /// The pitch push-rod's map.
    pub pitch_linkage: &'a LinkageMap,
    /// The servo.
    pub servo: &'a Servo,
    /// The battery.
    pub battery: &'a Battery,
    /// Servo supply, V (the board's regulated output).
    pub supply_v: f64,
    /// The board's own current, A (the catalog's `supply_current_ma`).
    pub board_current_a: f64,
}

impl<'a> Drive<'a> {
    /// The drive of a design: its servo, battery and board, on `pitch_linkage`.
    pub fn of(design: &'a crate::design::ResolvedDesign, pitch_linkage: &'a LinkageMap) -> Self {
        Self::with_servo(design, pitch_linkage, &design.servo)
    }

    /// The drive of a design with `servo` in place of its own.
    pub fn with_servo(
        design: &'a crate::design::ResolvedDesign,
        pitch_linkage: &'a LinkageMap,
        servo: &'a Servo,
    ) -> Self {
        Drive {
            pitch_linkage,
            servo,
            battery: &design.battery,
            supply_v: design.board.output_v,
            board_current_a: design.board.supply_current_ma * 1e-3,
        }
    }
}

/// Judges `gait` (optimised) on `drive`.
pub fn judge(gait: &GaitResult, drive: Drive<'_>, opts: &VerdictOptions) -> Verdict {
    let line = ServoLine::new(drive.servo, drive.supply_v, opts.derate);
    let straight = straight_line_gait(gait);
    let power = power::power_verdict(
        gait,
        drive.pitch_linkage,
        &line,
        drive.battery,
        drive.board_current_a,
        &opts.power,
    );
    let actuator = actuator::actuator_verdict(gait, &straight, drive.pitch_linkage, line);
    let mut reasons = Vec::new();
    if !gait.feasible {
        let names: Vec<String> = gait
            .steps
            .iter()
            .filter(|s| !s.result.feasible())
            .map(|s| {
                let what: Vec<&str> = s
                    .result
                    .violations
                    .iter()
                    .map(|v| v.constraint.name())
                    .collect();
                format!("step {} ({})", s.result.step, what.join(", "))
            })
            .collect();
        reasons.push(format!("gait infeasible: {}", names.join(", ")));
    }
    let l = &actuator.line;
    if !l.supply_in_range {
        reasons.push(format!(
            "servo runs on {:.1}-{:.1} V, the board supplies {:.1} V",
            l.supply_range_v[0], l.supply_range_v[1], l.supply_v
        ));
    }
    if actuator.optimised.iter().any(|d| !d.reachable) {
        reasons.push("the push-rod cannot reach a gait angle (past a toggle)".into());
    }
    if let Some(t) = actuator.torque_margin.filter(|&t| t < 1.0) {
        reasons.push(format!("servo torque short (margin {t:.2})"));
    }
    if let Some(s) = actuator.speed_margin.filter(|&s| s < 1.0) {
        reasons.push(format!("servo speed short (margin {s:.2})"));
    }
    let o = &power.options;
    if power.runtime_h < o.runtime_target_h {
        reasons.push(format!(
            "runtime {:.2} h below {} h",
            power.runtime_h, o.runtime_target_h
        ));
    }
    if power.range_m < o.range_target_m {
        reasons.push(format!(
            "range {:.0} m below {} m",
            power.range_m, o.range_target_m
        ));
    }
    if power.peak_current_a > power.battery_max_current_a {
        reasons.push(format!(
            "peak current {:.2} A above the pack's {:.2} A",
            power.peak_current_a, power.battery_max_current_a
        ));
    }
    Verdict {
        torque_margin: actuator.torque_margin,
        speed_margin: actuator.speed_margin,
        runtime_h: power.runtime_h,
        range_m: power.range_m,
        gait_feasible: gait.feasible,
        pass: gait.feasible && actuator.pass && power.pass,
        reasons,
        actuator,
        power,
    }
}
