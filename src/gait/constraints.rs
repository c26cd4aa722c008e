//! The constraints of a step and how a result is judged feasible
//! (gait-model.md, "Kinematics" and "Effort and optimisation").
//!
//! Each sampled constraint is kept as c ≤ 0 in scaled units for the
//! optimiser: joint range |θ_j| − θ_max (rad), ground clearance −y / l,
//! normal force −F_R / (m g). A result is reported feasible when no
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
        }
    }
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
