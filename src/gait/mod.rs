//! Stage: gait. The planar rectilinear-gait model of `shared/spec/gait-model.md`
//! and its minimum-effort optimiser.
//!
//! ## Purpose and design
//! Given a link's mass, length and inertia ([`LinkParams`]), the joint range
//! and the gait parameters ([`GaitParams`]), this stage computes the joint
//! torques of every step of the gait and finds the trajectories that
//! minimise effort. Plain data in, plain data out; no global state.
//!
//! | file | computes |
//! |---|---|
//! | [`bspline`] | clamped cubic B-spline trajectories and their basis derivatives |
//! | [`steps`] | the N − b + 2 steps of an N-link gait with a bump of b links (3, the reference; 2, the tent): mechanisms, joint maps, boundary angles |
//! | [`kinematics`] | link angles, passive joints, joint and centroid motion |
//! | [`newton_euler`] | open-chain torques by recursive Newton–Euler |
//! | [`closed_chain`] | the M1/M2/M3 (and tent T1/T2/T3) per-sample linear systems |
//! | [`effort`] | the spec's discrete effort and its torque derivative |
//! | [`step_model`] | one step as a function of its control points |
//! | [`gradient`] | the exact gradient through the linear solves |
//! | [`lbfgs`], [`optimise`] | projected L-BFGS and the augmented Lagrangian |
//! | [`gait_run`] | the whole gait: optimise or evaluate, totals |
//! | [`stability`] | base tipping, base sliding, tip wedging, flat-group lift; the smallest stable link count and largest stable angle |
//!
//! ## Units
//! SI throughout: kg, m, kg·m², rad, s, N, N·m; effort in N²·m²·s. Angles
//! are radians inside the library; the CLI takes degrees.
//!
//! ## Sources
//! Equations: gait-model.md; recursive Newton–Euler after Craig,
//! *Introduction to Robotics* (3rd ed., §6.5); B-splines after Piegl &
//! Tiller, *The NURBS Book* (ch. 2); optimisation after Nocedal & Wright,
//! *Numerical Optimization* (2nd ed.: L-BFGS §7.2, backtracking §3.1,
//! augmented Lagrangian §17.3–17.4).

pub mod bspline;
pub mod closed_chain;
pub mod constraints;
pub mod dual;
pub mod effort;
pub mod error;
pub mod gait_run;
pub mod gradient;
pub mod kinematics;
pub mod lbfgs;
pub mod lu;
pub mod newton_euler;
pub mod optimise;
pub mod stability;
pub mod step_model;
pub mod steps;

pub use constraints::{ConstraintKind, Violation};
pub use error::GaitError;
pub use gait_run::{evaluate_gait, optimise_gait, GaitResult, Step1Choice, StepOutcome};
pub use optimise::{optimise_step, optimise_step_from, OptimiseOptions, Optimised, StartKind};
pub use stability::{
    largest_stable_angle, smallest_stable_links, StabilityMargins, SMALLEST_ANGLE_RAD,
};
pub use step_model::{Friction, StepModel, StepResult};
pub use steps::{gait_steps, Bump, Mechanism, Role, StepPlan};

use serde::Serialize;

/// Gravitational acceleration, m/s² (the spec's g).
pub const GRAVITY_M_S2: f64 = 9.81;

/// Mass properties of one link (the rigid body between two joint axes).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinkParams {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Joint-to-joint length, m.
    pub length_m: f64,
    /// Centroidal moment of inertia about the pitch axis, kg·m².
    pub izz_kg_m2: f64,
    /// Distance of the centre of mass from the link's rear (tail-side)
    /// joint along the link, m (the mass feed's `link.com_m[0]`; l/2 for a
    /// uniform link). The base-stability margins use it (where the mass
    /// sits decides how much moment a lying base holds); the moving links'
    /// dynamics keep the spec's centroid at mid-link.
    pub com_from_rear_m: f64,
}

impl LinkParams {
    /// A thin rod: I = m l² / 12, centre of mass at mid-link.
    pub fn thin_rod(mass_kg: f64, length_m: f64) -> Self {
        LinkParams {
            mass_kg,
            length_m,
            izz_kg_m2: mass_kg * length_m * length_m / 12.0,
            com_from_rear_m: 0.5 * length_m,
        }
    }
}

/// Parameters of the whole gait.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GaitParams {
    /// Every link (all identical).
    pub link: LinkParams,
    /// Number of links N (N − b + 2 steps; N − 1 for the reference bump).
    pub link_count: usize,
    /// Gait angle α, rad.
    pub gait_angle_rad: f64,
    /// Step time t_s, s.
    pub step_time_s: f64,
    /// Coulomb coefficient at the sliding contact.
    pub mu: f64,
    /// Mechanical joint range ±θ_max, rad.
    pub joint_range_rad: f64,
    /// Samples per step M (M − 1 intervals).
    pub samples: usize,
    /// The bump's length (the reference three-link bump or the two-link
    /// tent). Serialised only when it is not the reference, so that
    /// documents of the reference gait keep their form.
    #[serde(rename = "bump_links", skip_serializing_if = "Bump::is_reference")]
    pub bump: Bump,
}

/// Allowed link counts of the reference bump (the tent allows one fewer,
/// [`GaitParams::link_count_range`]).
pub const LINK_COUNT_RANGE: std::ops::RangeInclusive<usize> = 5..=20;
/// Allowed samples per step.
pub const SAMPLES_RANGE: std::ops::RangeInclusive<usize> = 3..=2001;

impl GaitParams {
    /// The spec's reference case: l = 0.14 m, m = 0.015 kg, thin rod, μ = 0.4,
    /// α = 45°, t_s = 1 s, 21 samples, 6 links, joint range 45°.
    pub fn reference() -> Self {
        GaitParams {
            link: LinkParams::thin_rod(0.015, 0.14),
            link_count: 6,
            gait_angle_rad: 45f64.to_radians(),
            step_time_s: 1.0,
            mu: 0.4,
            joint_range_rad: 45f64.to_radians(),
            samples: 21,
            bump: Bump::Reference,
        }
    }

    /// Allowed link counts for this bump: from [`Bump::min_links`] to 20.
    pub fn link_count_range(&self) -> std::ops::RangeInclusive<usize> {
        self.bump.min_links()..=*LINK_COUNT_RANGE.end()
    }

    /// Checks every parameter; the error names the field, value and what is
    /// allowed (field names as the CLI flags, angles in degrees).
    pub fn validate(&self) -> Result<(), GaitError> {
        // Upper limits keep every product of the model finite in f64; they
        // are far outside any snake robot.
        let within = |field: &str, v: f64, max: f64, unit: &str| {
            if v.is_finite() && v > 0.0 && v <= max {
                Ok(())
            } else {
                Err(GaitError::bad(
                    field,
                    format!("{v:?}"),
                    &format!("a number above 0 and at most {max} {unit}"),
                ))
            }
        };
        within("link-mass", self.link.mass_kg, 1e3, "kg")?;
        within("link-length", self.link.length_m, 1e2, "m")?;
        within("link-inertia", self.link.izz_kg_m2, 1e3, "kg·m²")?;
        within("step-time", self.step_time_s, 1e4, "s")?;
        let com = self.link.com_from_rear_m;
        if !(com.is_finite() && (0.0..=self.link.length_m).contains(&com)) {
            return Err(GaitError::bad(
                "link-com",
                format!("{com:?}"),
                &format!(
                    "the centre of mass's distance from the rear joint, from 0 to the link length {} m",
                    self.link.length_m
                ),
            ));
        }
        let links = self.link_count_range();
        if !links.contains(&self.link_count) {
            return Err(GaitError::bad(
                "links",
                self.link_count,
                &format!(
                    "an integer from {} to {} for bump = {} (a bump of b links needs at least b + 2)",
                    links.start(),
                    links.end(),
                    self.bump.links()
                ),
            ));
        }
        let alpha_deg = self.gait_angle_rad.to_degrees();
        if !(alpha_deg.is_finite() && alpha_deg > 0.0 && alpha_deg < 90.0) {
            return Err(GaitError::bad(
                "gait-angle",
                fmt_deg(alpha_deg),
                "degrees strictly between 0 and 90",
            ));
        }
        if !(self.mu.is_finite() && (0.0..=10.0).contains(&self.mu)) {
            return Err(GaitError::bad(
                "mu",
                format!("{:?}", self.mu),
                "a number from 0 to 10",
            ));
        }
        let range_deg = self.joint_range_rad.to_degrees();
        let peak_rad = self.bump.peak_joint_rad(self.gait_angle_rad);
        if !(range_deg.is_finite() && self.joint_range_rad >= peak_rad && range_deg < 180.0) {
            let least = if self.bump.is_reference() {
                format!("the gait angle ({})", fmt_deg(alpha_deg))
            } else {
                format!(
                    "the bump's peak joint angle ({}, for bump = {})",
                    fmt_deg(peak_rad.to_degrees()),
                    self.bump.links()
                )
            };
            return Err(GaitError::bad(
                "joint-range",
                fmt_deg(range_deg),
                &format!("degrees at or above {least} and below 180"),
            ));
        }
        if !SAMPLES_RANGE.contains(&self.samples) {
            return Err(GaitError::bad(
                "samples",
                self.samples,
                "an integer from 3 to 2001",
            ));
        }
        Ok(())
    }

    /// Advance per cycle Δx = 2 l (1 − cos α), m: the bump's two sloped
    /// links (either bump) each shorten the body's footprint by
    /// l (1 − cos α).
    pub fn advance_m(&self) -> f64 {
        2.0 * self.link.length_m * (1.0 - self.gait_angle_rad.cos())
    }

    /// Cycle time: (N − b + 2) steps of t_s ((N − 1) t_s for the
    /// reference bump), s.
    pub fn cycle_time_s(&self) -> f64 {
        self.bump.steps(self.link_count) as f64 * self.step_time_s
    }

    /// Mean gait speed v = Δx / ((N − b + 2) t_s), m/s.
    pub fn speed_m_s(&self) -> f64 {
        self.advance_m() / self.cycle_time_s()
    }
}

fn fmt_deg(v: f64) -> String {
    format!("{v}°")
}

#[cfg(test)]
mod tests;
