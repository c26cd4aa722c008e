//! Runs the stages of `modgen build` in order. Each stage takes the plain
//! data of earlier stages and returns its own; nothing reaches back.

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
    /// Warnings about the chosen components (e.g. a 1S pack with a 4.8 V servo).
    pub warnings: Vec<String>,
}

impl BuildOutput {
    /// The joint range the gait may use, degrees.
    pub fn joint_range_deg(&self) -> f64 {
        self.design.joint_range_deg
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
            map.insert("joint_range_deg".into(), json!({ "pitch": self.joint_range_deg(), "yaw": self.joint_range_deg(), "source": "design requirement" }));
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
            warnings: crate::catalog::pairing_warnings(&self.design.servo, &self.design.battery),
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
    })
}
