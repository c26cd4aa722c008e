//! The raw design input: what a design file or the flags may say.

use serde::{Deserialize, Serialize};

/// Every design parameter, optional. Field names are the design-file keys;
/// lengths in millimetres, angles in degrees.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignInput {
    /// Servo catalog name (both joint servos).
    pub servo: Option<String>,
    /// Battery catalog name.
    pub battery: Option<String>,
    /// Control board catalog name.
    pub board: Option<String>,
    /// Switch catalog name.
    pub switch: Option<String>,
    /// Casting material catalog name.
    pub material: Option<String>,
    /// Mold tooling-board material catalog name.
    pub tooling_material: Option<String>,
    /// Modules in the robot.
    pub modules: Option<u32>,
    /// Clearance between a component and its pocket, each side, mm.
    pub component_clearance_mm: Option<f64>,
    /// Casing wall thickness, mm; at least the cutter diameter.
    pub wall_mm: Option<f64>,
    /// Smallest mold cutter diameter, mm (1/8 in end mill by default).
    pub cutter_diameter_mm: Option<f64>,
    /// Gap between the U-joint cross and the yoke lugs, mm.
    pub joint_gap_mm: Option<f64>,
    /// U-joint pin diameter, mm.
    pub pin_diameter_mm: Option<f64>,
    /// Radial clearance of a pin in its bore, mm.
    pub bore_clearance_mm: Option<f64>,
    /// Joint range the design must reach on each axis, either way, degrees.
    pub joint_range_deg: Option<f64>,
    /// Largest module width allowed for a layout, mm.
    pub max_width_mm: Option<f64>,
}

/// The reference module's inputs (shared/spec/module.md).
pub const REFERENCE: ReferenceValues = ReferenceValues {
    servo: "hs55",
    battery: "lipo-2s-145",
    board: "pic12-board",
    switch: "toggle-3way",
    material: "ie-72dc",
    tooling_material: "tooling-board-md",
    modules: 6,
    component_clearance_mm: 0.5,
    // 1/8 in end mill: the smallest long-reach cutter of the reference shop.
    cutter_diameter_mm: 3.175,
    wall_mm: 3.2,
    joint_gap_mm: 0.8,
    pin_diameter_mm: 3.0,
    bore_clearance_mm: 0.15,
    joint_range_deg: 45.0,
    max_width_mm: 60.0,
};

/// Default values, one per [`DesignInput`] field.
#[derive(Debug, Clone, Copy)]
#[allow(missing_docs)]
pub struct ReferenceValues {
    pub servo: &'static str,
    pub battery: &'static str,
    pub board: &'static str,
    pub switch: &'static str,
    pub material: &'static str,
    pub tooling_material: &'static str,
    pub modules: u32,
    pub component_clearance_mm: f64,
    pub cutter_diameter_mm: f64,
    pub wall_mm: f64,
    pub joint_gap_mm: f64,
    pub pin_diameter_mm: f64,
    pub bore_clearance_mm: f64,
    pub joint_range_deg: f64,
    pub max_width_mm: f64,
}

impl DesignInput {
    /// Parses a design file's text.
    pub fn from_toml(text: &str, path: &str) -> Result<Self, super::DesignError> {
        toml::from_str(text).map_err(|e| super::DesignError::File {
            path: path.to_string(),
            reason: e.message().replace('\n', " "),
        })
    }

    /// `self` with every field that `over` sets replaced by `over`'s value.
    pub fn overridden_by(self, over: &DesignInput) -> DesignInput {
        macro_rules! pick {
            ($($f:ident),*) => { DesignInput { $($f: over.$f.clone().or(self.$f)),* } };
        }
        pick!(
            servo,
            battery,
            board,
            switch,
            material,
            tooling_material,
            modules,
            component_clearance_mm,
            wall_mm,
            cutter_diameter_mm,
            joint_gap_mm,
            pin_diameter_mm,
            bore_clearance_mm,
            joint_range_deg,
            max_width_mm
        )
    }
}
