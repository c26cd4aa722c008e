//! One row of `reports/sweep.csv`: a design of the grid and what the loop
//! made of it, or why it could not be built.

use serde::{Deserialize, Serialize};

/// A design's result. Numbers are `None` (an empty CSV field) where the
/// stage that gives them did not run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepRow {
    /// Grid position (0-based), the same in every shard.
    pub index: usize,
    /// Servo catalog name.
    pub servo: String,
    /// Battery catalog name.
    pub battery: String,
    /// Casting material catalog name.
    pub material: String,
    /// Gait angle, degrees.
    pub gait_angle_deg: f64,
    /// Step time, s.
    pub step_time_s: f64,
    /// Whether the module was built (parts, mass and checks ran).
    pub built: bool,
    /// Module mass, kg.
    pub module_mass_kg: Option<f64>,
    /// Link mass, kg.
    pub link_mass_kg: Option<f64>,
    /// Link length (pitch axis to pitch axis), m.
    pub link_length_m: Option<f64>,
    /// Frontal cross-section with protrusions, cm².
    pub section_cm2: Option<f64>,
    /// Total effort of the optimised cycle, N²·m²·s.
    pub effort_n2m2s: Option<f64>,
    /// Mean gait speed, m/s.
    pub speed_m_s: Option<f64>,
    /// Smallest servo torque margin (available over required).
    pub torque_margin: Option<f64>,
    /// Smallest servo speed margin.
    pub speed_margin: Option<f64>,
    /// Runtime on the packs, h.
    pub runtime_h: Option<f64>,
    /// Range at the gait speed in that runtime, m.
    pub range_m: Option<f64>,
    /// Cost per module, USD.
    pub cost_per_module_usd: Option<f64>,
    /// Whether every step of the optimised gait meets its constraints.
    pub gait_feasible: Option<bool>,
    /// Number of failed design checks.
    pub checks_failed: Option<usize>,
    /// The first failed design check.
    pub first_failed_check: Option<String>,
    /// The servo and battery verdict: `pass` or `fail`.
    pub verdict: Option<String>,
    /// Built, every check passed, gait feasible and the verdict passed.
    pub feasible: bool,
    /// What makes the design infeasible first (a check, a gait constraint,
    /// a verdict reason, or the build failure).
    pub binding: Option<String>,
    /// Feasible and within the sweep's filters.
    pub passes_filters: bool,
    /// On the Pareto front (speed up, cost down, cross-section down) of the
    /// designs that pass the filters.
    pub pareto: bool,
    /// Why the design could not be built or its gait not run.
    pub reason: Option<String>,
}

impl SweepRow {
    /// A row for a design that never got past `stage`.
    pub fn failed(p: &super::DesignPoint, reason: String) -> SweepRow {
        SweepRow {
            index: p.index,
            servo: p.servo.clone(),
            battery: p.battery.clone(),
            material: p.material.clone(),
            gait_angle_deg: p.gait_angle_deg,
            step_time_s: p.step_time_s,
            built: false,
            module_mass_kg: None,
            link_mass_kg: None,
            link_length_m: None,
            section_cm2: None,
            effort_n2m2s: None,
            speed_m_s: None,
            torque_margin: None,
            speed_margin: None,
            runtime_h: None,
            range_m: None,
            cost_per_module_usd: None,
            gait_feasible: None,
            checks_failed: None,
            first_failed_check: None,
            verdict: None,
            feasible: false,
            binding: Some(reason.split(':').next().unwrap_or("build").to_string()),
            passes_filters: false,
            pareto: false,
            reason: Some(reason),
        }
    }
}
