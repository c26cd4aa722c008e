//! Runs the stages of `modgen build` in order. Each stage takes the plain
//! data of earlier stages and returns its own; nothing reaches back.
//!
//! The whole loop for one resolved design is [`run_loop`]: design → parts →
//! mass → checks → gait (optimised with the computed link, bounded by the
//! usable pitch range) → servo and battery verdict (→ fixes, optional).
//! It does no I/O, holds no global state and is safe to call from many
//! threads at once (design sweeps do). A new stage is one call in
//! [`run_loop`] (or [`BuildOutput::checked`]-style method) and one optional
//! field of [`BuildOutput`].

use crate::checks::{run_all, CheckError, CheckOptions, CheckReport};
use crate::design::ResolvedDesign;
use crate::gait::{
    optimise_gait, Bump, GaitError, GaitParams, GaitResult, LinkParams, OptimiseOptions,
    Step1Choice,
};
use crate::geometry::{check_solid, GeometryError};
use crate::mass::{mass_report, MassReport};
use crate::parts::JointAxis;
use crate::parts::{build_module, ModuleParts};
use crate::verdict::{judge, Drive, FixOptions, Fixes, Verdict, VerdictError, VerdictOptions};
use serde::Serialize;
use serde_json::{json, Value};

/// Everything a build produced, before it is written.
#[derive(Debug, Clone)]
pub struct BuildOutput {
    /// The resolved design.
    pub design: ResolvedDesign,
    /// The parts, components and linkages.
    pub parts: ModuleParts,
    /// Mass properties.
    pub mass: MassReport,
    /// The design checks, once run ([`BuildOutput::checked`]).
    pub checks: Option<CheckReport>,
    /// BOM and cost, once run ([`BuildOutput::costed`]).
    pub cost: Option<crate::cost::CostReport>,
    /// The gait and its verdict, once run ([`BuildOutput::with_gait`]).
    pub gait: Option<GaitStage>,
    /// The mold tooling, once built ([`BuildOutput::with_mold_set`]).
    pub molds: Option<crate::molds::MoldSet>,
    /// The CNC programs of the mold pieces, once planned
    /// ([`BuildOutput::with_toolpath_set`]).
    pub toolpaths: Option<crate::toolpath::ToolpathSet>,
    /// The firmware hand-off of the optimised gait: the cycle at the servo
    /// tick and each module's servo command table, once made
    /// ([`BuildOutput::with_firmware`]).
    pub firmware: Option<crate::firmware::HandOff>,
}

/// The gait settings of the loop (the gait angle is the checks' one,
/// [`CheckOptions::gait_angle_deg`], so the checks and the gait agree).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GaitSettings {
    /// Step time t_s, s.
    pub step_time_s: f64,
    /// Coulomb coefficient at the sliding contact.
    pub mu: f64,
    /// Samples per step.
    pub samples: usize,
    /// Step 1 actuation.
    pub step1: Step1Choice,
    /// Optimiser settings.
    #[serde(skip)]
    pub optimise: OptimiseOptions,
}

impl Default for GaitSettings {
    fn default() -> Self {
        let r = GaitParams::reference();
        GaitSettings {
            step_time_s: r.step_time_s,
            mu: r.mu,
            samples: r.samples,
            step1: Step1Choice::Best,
            optimise: OptimiseOptions::default(),
        }
    }
}

/// Options of the whole loop ([`run_loop`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LoopOptions {
    /// Check limits; `gait_angle_deg` is also the gait's angle.
    pub checks: CheckOptions,
    /// Gait settings; `None` skips the gait and the verdict (`--no-gait`).
    pub gait: Option<GaitSettings>,
    /// Derating, runtime and range targets.
    pub verdict: VerdictOptions,
    /// Search the fixes when the verdict fails, with these candidates
    /// (re-runs the loop per servo and per gait setting: seconds, not
    /// milliseconds); `None` skips the search.
    pub fixes: Option<FixOptions>,
}

impl LoopOptions {
    /// The loop of `modgen build`: default checks, the reference gait
    /// settings, default verdict options, no fixes search.
    pub fn with_gait() -> Self {
        LoopOptions {
            gait: Some(GaitSettings::default()),
            ..LoopOptions::default()
        }
    }
}

/// The gait stage of a build: the link it used, the optimised gait and its
/// verdict (or why the gait could not run), and the fixes if searched.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GaitStage {
    /// The link the gait used: the mass stage's, never a default.
    pub link: LinkParams,
    /// The gait's parameters.
    pub params: GaitParams,
    /// The optimised gait (`None` when it could not run).
    pub result: Option<GaitResult>,
    /// The verdict on it (`None` when the gait could not run).
    pub verdict: Option<Verdict>,
    /// Why the gait could not run (e.g. the usable pitch range is below
    /// the gait angle).
    pub not_run: Option<String>,
    /// The fixes, when searched and the verdict failed.
    pub fixes: Option<Fixes>,
}

impl GaitStage {
    /// Whether the verdict passed.
    pub fn pass(&self) -> bool {
        self.verdict.as_ref().is_some_and(|v| v.pass)
    }

    /// The `gait` document of `modgen build --json` and `reports/gait.json`:
    /// the link the gait used, its parameters, each step's summary, the
    /// verdict and the suggestions (the fixes, when searched).
    pub fn document(&self) -> Value {
        let p = &self.params;
        let steps: Vec<Value> = self.result.as_ref().map_or(Vec::new(), |g| {
            g.steps
                .iter()
                .map(|s| {
                    let r = &s.result;
                    json!({
                        "step": r.step,
                        "mechanism": r.mechanism.name(),
                        "mirrored": r.mirrored,
                        "global_joints": r.global_joints,
                        "effort_n2m2s": r.effort_n2m2s,
                        "peak_torque_nm": r.peak_torque_nm(),
                        "rms_torque_nm": r.rms_torque_nm(),
                        "peak_joint_speed_rad_s": r.peak_joint_speed_rad_s(),
                        "feasible": r.feasible(),
                        "violations": r.violations,
                    })
                })
                .collect()
        });
        let suggestions = self.fixes.as_ref().map(|f| {
            json!({
                "servos": f.passing_servos,
                "gait_settings": f.passing_gait_settings.iter().map(|g| json!({
                    "gait_angle_deg": g.gait_angle_deg,
                    "step_time_s": g.step_time_s,
                    "torque_margin": g.torque_margin,
                    "speed_margin": g.speed_margin,
                    "runtime_h": g.runtime_h,
                    "range_m": g.range_m,
                })).collect::<Vec<_>>(),
                "largest_envelope_angle_deg": f.largest_envelope_angle_deg,
                "required_servo": f.required_servo,
                "stable_gait": f.stable_gait,
            })
        });
        json!({
            "link": self.link,
            "params": {
                "links": p.link_count,
                "gait_angle_deg": p.gait_angle_rad.to_degrees(),
                "step_time_s": p.step_time_s,
                "mu": p.mu,
                "joint_range_deg": p.joint_range_rad.to_degrees(),
                "samples": p.samples,
            },
            "not_run": self.not_run,
            "feasible": self.result.as_ref().map(|g| g.feasible),
            "total_effort_n2m2s": self.result.as_ref().and_then(|g| g.total_effort_n2m2s),
            "advance_m": self.result.as_ref().map(|g| g.advance_m),
            "cycle_time_s": self.result.as_ref().map(|g| g.cycle_time_s),
            "speed_m_s": self.result.as_ref().map(|g| g.speed_m_s),
            "steps": steps,
            "verdict": self.verdict,
            "suggestions": suggestions,
            "fixes": self.fixes,
        })
    }
}

/// The programs of every piece of `molds` with a machining side (`None`
/// when no piece has one).
pub fn plan_toolpaths(
    molds: &crate::molds::MoldSet,
    design: &ResolvedDesign,
    catalog: &crate::catalog::Catalog,
    opts: &crate::toolpath::ToolpathOptions,
) -> Result<Option<crate::toolpath::ToolpathSet>, crate::toolpath::ToolpathError> {
    let pieces = crate::toolpath::pieces_from_molds(molds, &design.tooling_material.name);
    if pieces.is_empty() {
        return Ok(None);
    }
    crate::toolpath::plan_pieces(&pieces, catalog, opts).map(Some)
}

/// Why the loop stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LoopError {
    /// A part is not a valid solid.
    #[error("geometry: {0}")]
    Geometry(#[from] GeometryError),
    /// The checks could not run (a bad option or a broken mesh).
    #[error(transparent)]
    Checks(#[from] CheckError),
    /// A gait parameter out of range (names the flag).
    #[error(transparent)]
    Gait(#[from] GaitError),
    /// A verdict option out of range (names the flag).
    #[error(transparent)]
    Verdict(#[from] VerdictError),
}

/// The whole loop for one resolved design: parts, mass, checks, then (with
/// `opts.gait`) the gait optimised with the computed link and bounded by
/// the usable pitch range, its verdict, and (with `opts.fixes`, when the
/// verdict fails) the fixes. Plain data out, no I/O; thread-safe.
pub fn run_loop(design: &ResolvedDesign, opts: &LoopOptions) -> Result<BuildOutput, LoopError> {
    build(design)?.checked(&opts.checks)?.with_gait(opts)
}

/// The summary `modgen build` prints (and, with `--json`, its document).
#[derive(Debug, Clone, Serialize)]
pub struct BuildSummary {
    /// Servo, battery, material names.
    pub servo: String,
    /// Battery.
    pub battery: String,
    /// Casting material.
    pub material: String,
    /// Part name, volume (m³) and mass (kg).
    pub parts: Vec<Value>,
    /// Module mass, kg.
    pub module_mass_kg: f64,
    /// Link mass, kg.
    pub link_mass_kg: f64,
    /// Link length, m.
    pub link_length_m: f64,
    /// Link I_zz about its centre of mass (gait frame), kg·m².
    pub link_izz_kg_m2: f64,
    /// Thin-rod I_zz for the same mass and length, kg·m².
    pub link_izz_thin_rod_kg_m2: f64,
    /// Width over the push-rods, m.
    pub width_over_rods_m: f64,
    /// Module height, m.
    pub height_m: f64,
    /// Frontal cross-section of the module's bounding envelope (width over
    /// the rods × height), m².
    pub frontal_section_bbox_m2: f64,
    /// True area of the module's frontal silhouette with its protrusions
    /// (rods, switch lever), m²; from the checks.
    pub frontal_section_m2: Option<f64>,
    /// The same without protrusions, m².
    pub frontal_section_body_m2: Option<f64>,
    /// Design checks run and failed.
    pub checks_run: usize,
    /// Names of the failed checks.
    pub checks_failed: Vec<String>,
    /// Warnings about the chosen components (e.g. a 1S pack with a 4.8 V servo).
    pub warnings: Vec<String>,
    /// Cost per module at the chosen quantity, USD, once costed.
    pub cost_per_module_usd: Option<f64>,
    /// The quantity (modules) that cost is for.
    pub cost_quantity: Option<u32>,
}

impl BuildOutput {
    /// The joint range the gait may use on `axis`, degrees either way: the
    /// smaller side of what the range-of-motion sweep and the linkage's servo
    /// travel both allow, or the design requirement before the checks ran.
    pub fn usable_range_deg(&self, axis: crate::parts::JointAxis) -> f64 {
        let Some(c) = &self.checks else {
            return self.design.joint_range_deg;
        };
        let rom = match axis {
            crate::parts::JointAxis::Pitch => c.range_of_motion.pitch_range_deg,
            crate::parts::JointAxis::Yaw => c.range_of_motion.yaw_range_deg,
        };
        let mut usable = rom[0].abs().min(rom[1].abs());
        if let Some(l) = c.linkages.iter().find(|l| l.map.axis == axis) {
            usable = usable
                .min(l.covered_range_deg[0].abs())
                .min(l.covered_range_deg[1].abs());
        }
        usable
    }

    /// The joint range the URDF limits give, degrees (pitch).
    pub fn joint_range_deg(&self) -> f64 {
        self.usable_range_deg(crate::parts::JointAxis::Pitch)
    }

    /// Runs the design checks on this build.
    pub fn checked(mut self, opts: &CheckOptions) -> Result<Self, CheckError> {
        self.checks = Some(run_all(&self.design, &self.parts, opts)?);
        Ok(self)
    }

    /// Runs the cost stage (BOM, cost by quantity, DFA index) on this build.
    pub fn costed(
        mut self,
        board_parts: &std::collections::BTreeMap<String, crate::catalog::Electronic>,
        rates: &crate::cost::CostRates,
        quantity: Option<u32>,
    ) -> Result<Self, crate::cost::CostError> {
        // The molds stage's figures when it has run, else the cost stage's
        // documented fallback.
        let mut molds = self.molds.as_ref().and_then(crate::cost::molds_from_set);
        // The toolpaths' machining time per piece, where they were planned
        // (else the removal-rate estimate stays).
        if let (Some(figures), Some(tp)) = (&mut molds, &self.toolpaths) {
            let times: Vec<(String, f64)> = tp
                .pieces
                .iter()
                .map(|t| (t.mold_piece.clone(), t.machining_time_s))
                .collect();
            crate::cost::apply_machining_times(figures, &times);
        }
        self.cost = Some(crate::cost::cost_report(&crate::cost::CostInputs {
            design: &self.design,
            parts: &self.parts,
            board_parts,
            rates,
            molds: molds.as_deref(),
            quantity,
        })?);
        Ok(self)
    }

    /// Makes the firmware hand-off (cycle trajectory and servo command
    /// table at the 20 ms servo frame) of the gait this build ran; nothing
    /// when the gait did not run.
    pub fn with_firmware(mut self) -> Result<Self, crate::firmware::FirmwareError> {
        let gait = self.gait.as_ref().and_then(|g| g.result.as_ref());
        self.firmware = match gait {
            Some(g) => Some(crate::firmware::hand_off(
                &self,
                g,
                crate::firmware::SERVO_FRAME_S,
            )?),
            None => None,
        };
        Ok(self)
    }

    /// Runs the gait stage (see [`BuildOutput::gait_stage`]) and keeps it.
    pub fn with_gait(mut self, opts: &LoopOptions) -> Result<Self, LoopError> {
        self.gait = self.gait_stage(opts)?;
        Ok(self)
    }

    /// The gait's parameters for this build: the computed link (its centre
    /// of mass from the rear pitch axis included), N + 1 links for N modules
    /// (one pitch joint per module, an end link with a dummy half at each
    /// end, as in the URDF and the firmware table), the usable pitch range
    /// as the joint range.
    pub fn gait_params(&self, settings: &GaitSettings, gait_angle_deg: f64) -> GaitParams {
        let l = &self.mass.link;
        GaitParams {
            link: LinkParams {
                mass_kg: l.mass_kg,
                length_m: l.length_m,
                izz_kg_m2: l.izz_kg_m2,
                // The link frame sits at the rear pitch axis, x to the head.
                com_from_rear_m: l.com_m[0],
            },
            link_count: self.design.modules as usize + 1,
            gait_angle_rad: gait_angle_deg.to_radians(),
            step_time_s: settings.step_time_s,
            mu: settings.mu,
            joint_range_rad: self.usable_range_deg(JointAxis::Pitch).to_radians(),
            samples: settings.samples,
            // `modgen build` runs the reference three-link bump.
            bump: Bump::Reference,
        }
    }

    /// The gait and its verdict on this (checked) build, without keeping
    /// it: a sweep over gait settings calls this on one build many times.
    /// `None` when `opts.gait` is `None`.
    pub fn gait_stage(&self, opts: &LoopOptions) -> Result<Option<GaitStage>, LoopError> {
        let Some(settings) = &opts.gait else {
            return Ok(None);
        };
        opts.verdict.validate()?;
        let map = self
            .checks
            .as_ref()
            .and_then(|c| c.linkage_map(JointAxis::Pitch))
            .ok_or(VerdictError::NoLinkage)?;
        let params = self.gait_params(settings, opts.checks.gait_angle_deg);
        let mut stage = GaitStage {
            link: params.link,
            params,
            result: None,
            verdict: None,
            not_run: None,
            fixes: None,
        };
        if params.joint_range_rad < params.gait_angle_rad {
            // Validate the rest first, so a bad flag is still named.
            GaitParams {
                joint_range_rad: params.gait_angle_rad,
                ..params
            }
            .validate()
            .map_err(modules_named)?;
            stage.not_run = Some(format!(
                "the usable pitch range ±{:.1} deg is below the gait angle {:.1} deg",
                params.joint_range_rad.to_degrees(),
                params.gait_angle_rad.to_degrees()
            ));
        } else {
            let gait = optimise_gait(&params, &[], settings.step1, &settings.optimise)
                .map_err(modules_named)?;
            stage.verdict = Some(judge(&gait, Drive::of(&self.design, map), &opts.verdict));
            stage.result = Some(gait);
        }
        if opts.fixes.is_some() && !stage.pass() {
            stage.fixes = Some(crate::verdict::fixes::search(self, &stage, opts));
        }
        Ok(Some(stage))
    }

    /// Keeps a molds stage's result built for this build; its checks go into
    /// the design checks' report, as their own rows.
    pub fn with_mold_set(mut self, set: crate::molds::MoldSet) -> Self {
        if let Some(checks) = &mut self.checks {
            checks.checks.extend(set.checks.iter().cloned());
            checks.all_pass = checks.checks.iter().all(|c| c.pass);
        }
        self.molds = Some(set);
        self
    }

    /// Keeps the toolpaths planned for this build's molds; each program's
    /// simulated gouge and leftover join the checks.
    pub fn with_toolpath_set(mut self, set: crate::toolpath::ToolpathSet) -> Self {
        if let Some(checks) = &mut self.checks {
            checks
                .checks
                .extend(crate::toolpath::verify::check_rows(&set.pieces));
            checks.all_pass = checks.checks.iter().all(|c| c.pass);
        }
        self.toolpaths = Some(set);
        self
    }

    /// Keeps a gait stage run for this build (see [`BuildOutput::gait_stage`]).
    pub fn with_gait_stage(mut self, stage: Option<GaitStage>) -> Self {
        self.gait = stage;
        self
    }

    /// The `reports/mass.json` document: the mass report plus the units and
    /// the joint range the gait model reads.
    pub fn mass_feed(&self) -> Value {
        let mut v = serde_json::to_value(&self.mass).unwrap_or(Value::Null);
        if let Value::Object(map) = &mut v {
            map.insert(
                "frame".into(),
                json!("module frame: x along the body towards the head, y to the side (pitch axis), z up (yaw axis), origin at the U-joint centre; the link frame is the same axes at its rear pitch axis; izz_kg_m2 is about the pitch axis direction, the planar gait model's z"),
            );
            use crate::parts::JointAxis;
            let source = if self.checks.is_some() {
                "range-of-motion sweep and push-rod servo travel (checks), the smaller side"
            } else {
                "design requirement (checks not run)"
            };
            map.insert(
                "joint_range_deg".into(),
                json!({
                    "pitch": self.usable_range_deg(JointAxis::Pitch),
                    "yaw": self.usable_range_deg(JointAxis::Yaw),
                    "required": self.design.joint_range_deg,
                    "source": source,
                }),
            );
            map.insert("modules".into(), json!(self.design.modules));
        }
        v
    }

    /// The printed summary.
    pub fn summary(&self) -> BuildSummary {
        let l = &self.parts.layout;
        let height_mm = l.body_z_mm[1] - l.body_z_mm[0];
        BuildSummary {
            servo: self.design.servo.name.clone(),
            battery: self.design.battery.name.clone(),
            material: self.design.material.name.clone(),
            parts: self
                .mass
                .parts
                .iter()
                .map(|p| json!({ "name": p.name, "volume_m3": p.volume_m3, "mass_kg": p.mass_kg }))
                .collect(),
            module_mass_kg: self.mass.module.mass_kg,
            link_mass_kg: self.mass.link.mass_kg,
            link_length_m: self.mass.link.length_m,
            link_izz_kg_m2: self.mass.link.izz_kg_m2,
            link_izz_thin_rod_kg_m2: self.mass.link.izz_thin_rod_kg_m2,
            width_over_rods_m: l.width_over_rods_mm * 1e-3,
            height_m: height_mm * 1e-3,
            frontal_section_bbox_m2: l.width_over_rods_mm * height_mm * 1e-6,
            frontal_section_m2: self
                .checks
                .as_ref()
                .map(|c| c.cross_section.with_protrusions.area_mm2 * 1e-6),
            frontal_section_body_m2: self
                .checks
                .as_ref()
                .map(|c| c.cross_section.body.area_mm2 * 1e-6),
            checks_run: self.checks.as_ref().map_or(0, |c| c.checks.len()),
            checks_failed: self
                .checks
                .as_ref()
                .map_or(Vec::new(), |c| c.failed().map(|r| r.name.clone()).collect()),
            warnings: crate::catalog::pairing_warnings(&self.design.servo, &self.design.battery),
            cost_per_module_usd: self.cost.as_ref().map(|c| c.chosen().per_module_usd),
            cost_quantity: self.cost.as_ref().map(|c| c.chosen_quantity),
        }
    }
}

/// The gait's link count is the design's module count: say so in its error.
fn modules_named(e: GaitError) -> GaitError {
    match e {
        GaitError::BadValue { field, value, .. } if field == "links" => GaitError::bad(
            "modules",
            // The gait has one link more than the robot has modules.
            value
                .parse::<u64>()
                .map(|links| links.saturating_sub(1).to_string())
                .unwrap_or(value),
            "4 to 19 modules for the gait (modules + 1 links, 5 to 20; or --no-gait)",
        ),
        other => other,
    }
}

/// Builds the parts, checks every solid is watertight, computes the mass
/// properties.
pub fn build(design: &ResolvedDesign) -> Result<BuildOutput, GeometryError> {
    let parts = build_module(design)?;
    for p in parts.parts() {
        check_solid(p.kind.file_stem(), &p.mesh)?;
    }
    for c in &parts.components {
        check_solid(&c.name, &c.envelope)?;
    }
    let mass = mass_report(design, &parts);
    Ok(BuildOutput {
        design: design.clone(),
        parts,
        mass,
        checks: None,
        cost: None,
        gait: None,
        molds: None,
        toolpaths: None,
        firmware: None,
    })
}
