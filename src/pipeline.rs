//! Runs the stages of `modgen build` in order. Each stage takes the plain
//! data of earlier stages and returns its own; nothing reaches back.

use crate::checks::{run_all, CheckError, CheckOptions, CheckReport};
use crate::design::ResolvedDesign;
use crate::geometry::{check_solid, GeometryError};
use crate::mass::{mass_report, MassReport};
use crate::parts::{build_module, ModuleParts};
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
    /// The mold tooling, once built ([`BuildOutput::with_molds`]).
    pub molds: Option<crate::molds::MoldSet>,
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
        let molds = self.molds.as_ref().and_then(crate::cost::molds_from_set);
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

    /// Builds the stage-1 and stage-2 molds of this build.
    pub fn with_molds(
        mut self,
        opts: &crate::molds::MoldOptions,
    ) -> Result<Self, crate::molds::MoldError> {
        self.molds = Some(crate::molds::build_molds(&self.design, &self.parts, opts)?);
        Ok(self)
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
        molds: None,
    })
}
