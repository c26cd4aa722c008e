//! Resolution of a [`DesignInput`] against defaults and the catalog.

use super::{DesignError, DesignInput, REFERENCE};
use crate::catalog::{Battery, Board, Catalog, CatalogError, Material, Servo, Switch};
use serde::Serialize;
use std::collections::BTreeMap;

/// A complete, validated design: catalog entries looked up, every parameter
/// set and checked. Lengths in mm, angles in degrees.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResolvedDesign {
    /// Joint servo (both axes).
    pub servo: Servo,
    /// Battery.
    pub battery: Battery,
    /// Control board.
    pub board: Board,
    /// Power switch.
    pub switch: Switch,
    /// Casting material of the parts.
    pub material: Material,
    /// Tooling board for the molds.
    pub tooling_material: Material,
    /// Modules in the robot.
    pub modules: u32,
    /// Component-to-pocket clearance per side, mm.
    pub component_clearance_mm: f64,
    /// Casing wall, mm.
    pub wall_mm: f64,
    /// Smallest mold cutter diameter, mm.
    pub cutter_diameter_mm: f64,
    /// Cross-to-lug gap, mm.
    pub joint_gap_mm: f64,
    /// U-joint pin diameter, mm.
    pub pin_diameter_mm: f64,
    /// Pin-in-bore radial clearance, mm.
    pub bore_clearance_mm: f64,
    /// Required joint range either way on each axis, degrees.
    pub joint_range_deg: f64,
    /// Largest module width a layout may have, mm.
    pub max_width_mm: f64,
}

fn lookup<T: Clone>(
    map: &BTreeMap<String, T>,
    field: &'static str,
    kind: &'static str,
    name: &str,
) -> Result<T, DesignError> {
    map.get(name).cloned().ok_or_else(|| {
        DesignError::Catalog(CatalogError::Unknown {
            field,
            kind,
            name: name.to_string(),
            known: map.keys().cloned().collect::<Vec<_>>().join(", "),
        })
    })
}

fn in_range(field: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<f64, DesignError> {
    if v.is_finite() && v > lo && v <= hi {
        Ok(v)
    } else {
        Err(DesignError::bad(
            field,
            v,
            format!("allowed: more than {lo} and at most {hi} {unit}"),
        ))
    }
}

/// Resolves `input` (already layered: file then flags) over the reference
/// defaults and checks every value.
pub fn resolve(input: &DesignInput, catalog: &Catalog) -> Result<ResolvedDesign, DesignError> {
    let r = &REFERENCE;
    let name = |v: &Option<String>, d: &str| v.clone().unwrap_or_else(|| d.to_string());
    let servo = lookup(
        &catalog.servos,
        "servo",
        "servo",
        &name(&input.servo, r.servo),
    )?;
    let battery = lookup(
        &catalog.batteries,
        "battery",
        "battery",
        &name(&input.battery, r.battery),
    )?;
    let board = lookup(
        &catalog.boards,
        "board",
        "board",
        &name(&input.board, r.board),
    )?;
    let switch = lookup(
        &catalog.switches,
        "switch",
        "switch",
        &name(&input.switch, r.switch),
    )?;
    let material = lookup(
        &catalog.materials,
        "material",
        "material",
        &name(&input.material, r.material),
    )?;
    if material.kind != "casting" {
        return Err(DesignError::bad(
            "material",
            &material.name,
            "a casting material (kind = \"casting\")",
        ));
    }
    let tooling_material = lookup(
        &catalog.materials,
        "tooling_material",
        "material",
        &name(&input.tooling_material, r.tooling_material),
    )?;
    let modules = input.modules.unwrap_or(r.modules);
    if !(1..=64).contains(&modules) {
        return Err(DesignError::bad("modules", modules, "allowed: 1 to 64"));
    }
    let cutter = in_range(
        "cutter_diameter_mm",
        input.cutter_diameter_mm.unwrap_or(r.cutter_diameter_mm),
        0.0,
        25.4,
        "mm",
    )?;
    let wall = in_range(
        "wall_mm",
        input.wall_mm.unwrap_or(r.wall_mm),
        0.0,
        20.0,
        "mm",
    )?;
    if wall < cutter {
        return Err(DesignError::bad(
            "wall_mm",
            wall,
            format!("must be at least the cutter diameter ({cutter} mm): the mold mill cannot cut a thinner wall"),
        ));
    }
    let design = ResolvedDesign {
        component_clearance_mm: in_range(
            "component_clearance_mm",
            input
                .component_clearance_mm
                .unwrap_or(r.component_clearance_mm),
            0.0,
            5.0,
            "mm",
        )?,
        joint_gap_mm: in_range(
            "joint_gap_mm",
            input.joint_gap_mm.unwrap_or(r.joint_gap_mm),
            0.0,
            10.0,
            "mm",
        )?,
        pin_diameter_mm: in_range(
            "pin_diameter_mm",
            input.pin_diameter_mm.unwrap_or(r.pin_diameter_mm),
            1.0,
            12.0,
            "mm",
        )?,
        bore_clearance_mm: in_range(
            "bore_clearance_mm",
            input.bore_clearance_mm.unwrap_or(r.bore_clearance_mm),
            0.0,
            1.0,
            "mm",
        )?,
        joint_range_deg: in_range(
            "joint_range_deg",
            input.joint_range_deg.unwrap_or(r.joint_range_deg),
            0.0,
            90.0,
            "degrees",
        )?,
        max_width_mm: in_range(
            "max_width_mm",
            input.max_width_mm.unwrap_or(r.max_width_mm),
            10.0,
            500.0,
            "mm",
        )?,
        servo,
        battery,
        board,
        switch,
        material,
        tooling_material,
        modules,
        wall_mm: wall,
        cutter_diameter_mm: cutter,
    };
    crate::parts::check_layout_fits(&design)?;
    Ok(design)
}
