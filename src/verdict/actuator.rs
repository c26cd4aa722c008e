//! Actuator verdict: the gait's joint torques and speeds carried through the
//! push-rod linkage to the servo shaft and set against the servo's
//! torque-speed line.
//!
//! ## The mapping
//! The linkage map gives `r(θ) = dφ_servo/dθ_joint` at each joint angle.
//! By virtual work (τ_servo dφ = τ_joint dθ) the servo must supply
//! `τ_servo = τ_joint / r(θ)` and turns at `ω_servo = r(θ) θ̇`.
//!
//! Sign of θ: the gait's θ_j > 0 bends joint j into a valley (the link
//! farther from the base tilts up, and mirrored steps, which reverse and
//! reflect the chain, keep that sense). The module's pitch joint turns its
//! moving part, casing 1 (the tail half), by +θ about +y (y = z × x, x to
//! the head, z up), which lifts the tail: also a valley. So the linkage's
//! joint angle is the gait's θ, in degrees.
//!
//! ## The servo line
//! A DC-motor servo can deliver, at shaft speed ω, `τ_a(ω) = d τ_stall
//! (1 − |ω| / ω_0)` (zero beyond the no-load speed ω_0), d the derating
//! factor, at the voltage the board supplies (the rating at the highest
//! voltage not above it; below every rating the lowest one scaled by
//! V / V_rating, since stall torque and no-load speed of a DC motor are
//! both proportional to the voltage). The line is applied to |ω| in both
//! directions of power flow (braking loads are held to the same line, a
//! conservative choice). Torque margin at a sample is τ_a(ω) / |τ|, speed
//! margin `ω_a(τ) / |ω|` with `ω_a(τ) = ω_0 (1 − |τ| / (d τ_stall))`: the
//! two fall below 1 at the same samples, where the demand point lies above
//! the line.

use crate::catalog::{Servo, ServoRating};
use crate::checks::linkage::LinkageMap;
use crate::gait::{GaitResult, StepResult};
use serde::Serialize;

/// 1 kg·cm in N·m.
pub const KG_CM_TO_NM: f64 = 0.0980665;
/// Demands below these are treated as zero (no margin to compute), N·m and rad/s.
const TINY_TORQUE_NM: f64 = 1e-12;
const TINY_SPEED_RAD_S: f64 = 1e-12;

/// The servo's torque-speed line at the voltage it gets.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ServoLine {
    /// Catalog name.
    pub servo: String,
    /// Voltage the servo is supplied with, V.
    pub supply_v: f64,
    /// Voltage of the catalog rating used, V.
    pub rating_v: f64,
    /// Whether the rating was scaled down to the supply (every rating is
    /// above it).
    pub scaled_to_supply: bool,
    /// Whether the supply is within the servo's operating range.
    pub supply_in_range: bool,
    /// The servo's operating range, V.
    pub supply_range_v: [f64; 2],
    /// Stall torque at the supply, not derated, N·m.
    pub stall_torque_nm: f64,
    /// No-load speed at the supply, rad/s.
    pub no_load_speed_rad_s: f64,
    /// Derating factor on torque.
    pub derate: f64,
    /// Stall current, A.
    pub stall_current_a: f64,
    /// Current when still and unloaded, A.
    pub idle_current_a: f64,
    /// Current when turning unloaded, A.
    pub running_current_a: f64,
}

impl ServoLine {
    /// The line of `servo` supplied at `supply_v`, derated by `derate`.
    pub fn new(servo: &Servo, supply_v: f64, derate: f64) -> ServoLine {
        let below_all = servo.ratings.iter().all(|r| r.volts > supply_v + 1e-9);
        let rating: &ServoRating = servo.rating_at(supply_v);
        let scale = if below_all {
            supply_v / rating.volts
        } else {
            1.0
        };
        let range = servo.supply_range_v();
        let idle_a = rating.idle_current_ma.unwrap_or(DEFAULT_IDLE_CURRENT_MA) * 1e-3;
        ServoLine {
            servo: servo.name.clone(),
            supply_v,
            rating_v: rating.volts,
            scaled_to_supply: below_all,
            supply_in_range: supply_v >= range[0] - 1e-9 && supply_v <= range[1] + 1e-9,
            supply_range_v: range,
            stall_torque_nm: rating.stall_torque_kg_cm * KG_CM_TO_NM * scale,
            no_load_speed_rad_s: std::f64::consts::FRAC_PI_3 / rating.speed_s_per_60deg * scale,
            derate,
            stall_current_a: servo.stall_current_at(rating) * scale,
            idle_current_a: idle_a,
            running_current_a: rating.running_current_ma.map_or(idle_a, |ma| ma * 1e-3),
        }
    }

    /// Torque available at shaft speed `speed_rad_s`, derated, N·m.
    pub fn available_torque_nm(&self, speed_rad_s: f64) -> f64 {
        self.derate
            * self.stall_torque_nm
            * (1.0 - speed_rad_s.abs() / self.no_load_speed_rad_s).max(0.0)
    }

    /// Speed available at shaft torque `torque_nm` (derated line), rad/s.
    pub fn available_speed_rad_s(&self, torque_nm: f64) -> f64 {
        self.no_load_speed_rad_s
            * (1.0 - torque_nm.abs() / (self.derate * self.stall_torque_nm)).max(0.0)
    }
}

/// Idle current assumed where the catalog gives none, mA: the HS-55's
/// measured 5.4 mA (module.md), the only micro-servo figure we have
/// [estimate for every other servo].
pub const DEFAULT_IDLE_CURRENT_MA: f64 = 5.4;

/// One joint's state at one sample, at the servo shaft.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoSample {
    /// Time in the step, s.
    pub time_s: f64,
    /// Servo torque, N·m (`None` where the rod cannot reach: past a toggle).
    pub torque_nm: Option<f64>,
    /// Servo speed, rad/s (`None` past a toggle).
    pub speed_rad_s: Option<f64>,
}

/// The servo-shaft samples of local joint `j` of a step (zero torque for a
/// passive joint).
pub fn servo_samples(r: &StepResult, j: usize, map: &LinkageMap) -> Vec<ServoSample> {
    (0..r.time_s.len())
        .map(|m| {
            let theta = r.theta_rad[j][m];
            let ratio = map.ratio(theta.to_degrees()).filter(|x| x.abs() > 1e-12);
            let tau = r.torque_nm.get(j).map_or(0.0, |t| t[m]);
            ServoSample {
                time_s: r.time_s[m],
                torque_nm: ratio.map(|k| (tau / k).abs()),
                speed_rad_s: ratio.map(|k| (r.theta_dot_rad_s[j][m] * k).abs()),
            }
        })
        .collect()
}

/// The joint torque the servo line allows at each sample of local joint `j`
/// of a step, N·m: the derated line at the sample's shaft speed, carried
/// back through the push-rod ratio (τ_joint = τ_servo · r(θ)). Zero where
/// the rod does not reach. The report draws it beside the joint's torque.
pub fn available_joint_torque_nm(
    r: &StepResult,
    j: usize,
    map: &LinkageMap,
    line: &ServoLine,
) -> Vec<f64> {
    (0..r.time_s.len())
        .map(|m| {
            let theta = r.theta_rad[j][m];
            match map.ratio(theta.to_degrees()).filter(|x| x.abs() > 1e-12) {
                Some(k) => line.available_torque_nm(r.theta_dot_rad_s[j][m] * k) * k.abs(),
                None => 0.0,
            }
        })
        .collect()
}

/// The sample where a margin is smallest: demand, available, their ratio.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Binding {
    /// Time in the step, s.
    pub time_s: f64,
    /// Demand there (N·m or rad/s).
    pub demand: f64,
    /// What the servo line allows there (N·m or rad/s).
    pub available: f64,
    /// The other coordinate of the demand point there: the speed (rad/s)
    /// for a torque binding, the torque (N·m) for a speed binding.
    pub at: f64,
    /// available / demand.
    pub margin: f64,
}

/// One driven joint in one step, at the servo shaft.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointDemand {
    /// 1-based step.
    pub step: usize,
    /// Global pitch joint (1-based).
    pub joint: usize,
    /// Largest servo torque demanded, N·m.
    pub peak_torque_nm: f64,
    /// Largest servo speed demanded, rad/s.
    pub peak_speed_rad_s: f64,
    /// The binding torque sample (`None` if no torque is asked).
    pub torque: Option<Binding>,
    /// The binding speed sample (`None` if the joint does not move).
    pub speed: Option<Binding>,
    /// First time the demand lies above the line, s (`None`: never).
    pub first_crossing_s: Option<f64>,
    /// Whether the rod reaches at every sample (no toggle).
    pub reachable: bool,
}

fn smaller(a: Option<Binding>, b: Binding) -> Option<Binding> {
    match a {
        Some(a) if a.margin <= b.margin => Some(a),
        _ => Some(b),
    }
}

/// The demands of one driven joint of a step against `line`.
pub fn joint_demand(r: &StepResult, j: usize, map: &LinkageMap, line: &ServoLine) -> JointDemand {
    let samples = servo_samples(r, j, map);
    let mut d = JointDemand {
        step: r.step,
        joint: r.global_joints[j],
        peak_torque_nm: 0.0,
        peak_speed_rad_s: 0.0,
        torque: None,
        speed: None,
        first_crossing_s: None,
        reachable: true,
    };
    for s in &samples {
        let (Some(tau), Some(omega)) = (s.torque_nm, s.speed_rad_s) else {
            d.reachable = false;
            d.first_crossing_s.get_or_insert(s.time_s);
            continue;
        };
        d.peak_torque_nm = d.peak_torque_nm.max(tau);
        d.peak_speed_rad_s = d.peak_speed_rad_s.max(omega);
        let mut above = false;
        if tau > TINY_TORQUE_NM {
            let available = line.available_torque_nm(omega);
            let b = Binding {
                time_s: s.time_s,
                demand: tau,
                available,
                at: omega,
                margin: available / tau,
            };
            above |= b.margin < 1.0;
            d.torque = smaller(d.torque, b);
        }
        if omega > TINY_SPEED_RAD_S {
            let available = line.available_speed_rad_s(tau);
            let b = Binding {
                time_s: s.time_s,
                demand: omega,
                available,
                at: tau,
                margin: available / omega,
            };
            above |= b.margin < 1.0;
            d.speed = smaller(d.speed, b);
        }
        if above {
            d.first_crossing_s.get_or_insert(s.time_s);
        }
    }
    d
}

/// Every driven joint of every step of `gait`.
pub fn gait_demands(gait: &GaitResult, map: &LinkageMap, line: &ServoLine) -> Vec<JointDemand> {
    gait.steps
        .iter()
        .flat_map(|s| {
            let r = &s.result;
            (0..r.torque_nm.len()).map(move |j| joint_demand(r, j, map, line))
        })
        .collect()
}

/// The smallest torque and speed margins over `demands` (`None` where
/// nothing is asked); an unreachable sample is margin 0.
pub fn min_margins(demands: &[JointDemand]) -> (Option<f64>, Option<f64>) {
    let fold = |pick: fn(&JointDemand) -> Option<f64>| {
        demands.iter().fold(None, |m: Option<f64>, d| {
            let v = if d.reachable { pick(d) } else { Some(0.0) };
            match (m, v) {
                (Some(a), Some(b)) => Some(a.min(b)),
                (a, b) => a.or(b),
            }
        })
    };
    (
        fold(|d| d.torque.map(|b| b.margin)),
        fold(|d| d.speed.map(|b| b.margin)),
    )
}

/// The actuator verdict of a gait and of its straight-line start.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ActuatorVerdict {
    /// The servo line used.
    pub line: ServoLine,
    /// Per step and driven joint, optimised gait.
    pub optimised: Vec<JointDemand>,
    /// Per step and driven joint, straight-line start.
    pub straight_line: Vec<JointDemand>,
    /// Smallest torque margin, optimised gait.
    pub torque_margin: Option<f64>,
    /// Smallest speed margin, optimised gait.
    pub speed_margin: Option<f64>,
    /// Smallest torque margin, straight-line start.
    pub straight_line_torque_margin: Option<f64>,
    /// Smallest speed margin, straight-line start.
    pub straight_line_speed_margin: Option<f64>,
    /// Margins at least 1 and the supply within the servo's range.
    pub pass: bool,
}

/// Judges `optimised` (and, for comparison, `straight`) against `line`.
pub fn actuator_verdict(
    optimised: &GaitResult,
    straight: &GaitResult,
    map: &LinkageMap,
    line: ServoLine,
) -> ActuatorVerdict {
    let opt = gait_demands(optimised, map, &line);
    let st = gait_demands(straight, map, &line);
    let (torque_margin, speed_margin) = min_margins(&opt);
    let (st_t, st_s) = min_margins(&st);
    let ok = |m: Option<f64>| m.is_none_or(|m| m >= 1.0);
    let pass = line.supply_in_range && ok(torque_margin) && ok(speed_margin);
    ActuatorVerdict {
        line,
        optimised: opt,
        straight_line: st,
        torque_margin,
        speed_margin,
        straight_line_torque_margin: st_t,
        straight_line_speed_margin: st_s,
        pass,
    }
}
