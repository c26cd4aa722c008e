//! The constraints of a step and how a result is judged feasible
//! (gait-model.md, "Kinematics" and "Effort and optimisation").
//!
//! Each sampled constraint is kept as c ≤ 0 in scaled units for the
//! optimiser: joint range |θ_j| − θ_max (rad), ground clearance
//! −(y − h_min ramp(u)) / l, normal force −F_R / (m g), and the stability
//! margins of [`super::stability`] (moments over m g l, forces over m g). A result is reported feasible when no
//! constraint is violated beyond the report tolerances below, and the asin
//! argument of every closed-chain sample lies inside (−1, 1).

use serde::Serialize;

/// Joint angles may exceed the range by at most this (rad): round-off of
/// the passive joints at the boundary samples.
pub const JOINT_RANGE_TOL_RAD: f64 = 1e-6;
/// Joints may dip below the ground by at most this (m), the spec's "about
/// 0.1 mm".
pub const GROUND_TOL_M: f64 = 1e-4;
/// The normal force may be negative by at most this (N).
pub const NORMAL_FORCE_TOL_N: f64 = 1e-6;

/// A named constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ConstraintKind {
    /// A joint angle inside ±θ_max.
    JointRange,
    /// A joint at or above y = 0.
    GroundClearance,
    /// The normal force at the sliding contact positive.
    NormalForce,
    /// The asin argument of the passive joint inside [−1, 1] (the tip can
    /// reach the ground).
    AsinDomain,
    /// The per-sample linear system solvable (not singular).
    RegularSystem,
    /// The base's far end stays down: the torque at the base joint within
    /// the moment of the base's weight about that joint (the base would
    /// pivot about the base joint).
    BaseTipFarEnd,
    /// The base's near end stays down: the base would pivot about its far
    /// end (the torque at the base joint the other way, against the weight
    /// and the moving part's load at the base joint).
    BaseTipNearEnd,
    /// The base does not slide: its horizontal load within μ times its
    /// normal load.
    BaseSlide,
    /// The sliding tip does not wedge: its link stays at least
    /// [`WEDGE_MARGIN_RAD`] off the line where friction self-locks it.
    TipWedge,
    /// M3's flat sliding group keeps its near end down: the floor's
    /// reaction inside the group's length.
    GroupLift,
}

impl ConstraintKind {
    /// The snake_case name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            ConstraintKind::JointRange => "joint_range",
            ConstraintKind::GroundClearance => "ground_clearance",
            ConstraintKind::NormalForce => "normal_force",
            ConstraintKind::AsinDomain => "asin_domain",
            ConstraintKind::RegularSystem => "regular_system",
            ConstraintKind::BaseTipFarEnd => "base_tip_far_end",
            ConstraintKind::BaseTipNearEnd => "base_tip_near_end",
            ConstraintKind::BaseSlide => "base_slide",
            ConstraintKind::TipWedge => "tip_wedge",
            ConstraintKind::GroupLift => "group_lift",
        }
    }

    /// Whether this is one of the base- and contact-stability conditions
    /// (which the optimiser can be told to ignore; reports always judge
    /// them).
    pub fn is_stability(self) -> bool {
        matches!(
            self,
            ConstraintKind::BaseTipFarEnd
                | ConstraintKind::BaseTipNearEnd
                | ConstraintKind::BaseSlide
                | ConstraintKind::TipWedge
                | ConstraintKind::GroupLift
        )
    }
}

/// How far the sliding tip's link must stay off the self-locking line, rad
/// (5°). The tip's normal force grows as 1 / (cos φ_k + μ sign(v) sin φ_k)
/// and the tip wedges where that reaches zero, i.e. where the link lies
/// 90° off the friction cone's edge; 5° is what a 15–20 % error in μ moves
/// that edge by for μ from 0.4 to 1 (d atan μ = dμ / (1 + μ²)).
pub const WEDGE_MARGIN_RAD: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// The base must hold with this reserve: the torque at the base joint
/// within (1 − r) of what the base's weight holds (both ways), its
/// horizontal load within (1 − r) of μ times its normal load, and M3's
/// flat group's floor reaction at least (1 + r) times its minimum. A base
/// at exactly zero margin creeps and tips under the small tracking errors
/// of any real controller (the contact simulation's PD servos show it);
/// 10 % is a safety factor of 1.1 on friction and weight.
pub const STABILITY_RESERVE: f64 = 0.1;

/// Stability margins may be broken by at most this, in the optimiser's
/// scaled units (m g l for moments, m g for forces): round-off.
pub const STABILITY_TOL: f64 = 1e-6;

/// A joint the model lifts must clear the floor by this fraction of a link
/// length at mid-step, ramped as 16 u² (1 − u)² to zero at the step's ends
/// (u = t / t_s), where joints start or end on the floor: a joint parked
/// on the floor would be carried by the floor, not by the torques the
/// model computes.
pub const FLOOR_CLEARANCE_FRAC: f64 = 0.01;

/// The clearance ramp 16 u² (1 − u)² at normalised time u.
pub fn clearance_ramp(u: f64) -> f64 {
    16.0 * u * u * (1.0 - u) * (1.0 - u)
}

/// The first (worst) violation of one constraint kind at one joint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Violation {
    /// Which constraint.
    pub constraint: ConstraintKind,
    /// Local joint (1-based) for joint range and clearance, else `None`.
    pub joint: Option<usize>,
    /// Time of the worst sample, s.
    pub time_s: f64,
    /// The value found there: angle (rad), height (m), force (N) or asin
    /// argument.
    pub value: f64,
    /// The limit it breaks, same unit.
    pub limit: f64,
}

/// One sampled constraint c ≤ 0 as the optimiser sees it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sampled {
    pub kind: ConstraintKind,
    pub sample: usize,
    /// Local joint index (0-based) or 0.
    pub joint: usize,
    /// Scaled value, ≤ 0 when satisfied. The gradient runs backwards
    /// through the forward pass (see [`super::gradient`]).
    pub value: f64,
}
