//! The design flags shared by `build` and `check`.

use crate::catalog::{load_with_user_file, Catalog};
use crate::design::{resolve, DesignError, DesignInput, ResolvedDesign};
use clap::Args;
use std::path::PathBuf;

/// Design inputs from the command line; each overrides the design file.
#[derive(Debug, Clone, Args, Default)]
pub struct DesignFlags {
    /// Design file (TOML) with any of the design keys.
    #[arg(long, value_name = "FILE")]
    pub design: Option<PathBuf>,
    /// Extra catalog file (TOML) whose entries add to or replace the built-in ones.
    #[arg(long, value_name = "FILE")]
    pub catalog: Option<PathBuf>,
    /// Servo catalog name.
    #[arg(long)]
    pub servo: Option<String>,
    /// Battery catalog name.
    #[arg(long)]
    pub battery: Option<String>,
    /// Control board catalog name.
    #[arg(long)]
    pub board: Option<String>,
    /// Switch catalog name.
    #[arg(long)]
    pub switch: Option<String>,
    /// Casting material catalog name.
    #[arg(long)]
    pub material: Option<String>,
    /// Number of modules in the robot.
    #[arg(long, allow_negative_numbers = true)]
    pub modules: Option<u32>,
    /// Component-to-pocket clearance per side, mm.
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub clearance: Option<f64>,
    /// Casing wall thickness, mm (at least the cutter diameter).
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub wall: Option<f64>,
    /// Mold cutter diameter, mm.
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub cutter: Option<f64>,
    /// Gap between the U-joint cross and the yoke lugs, mm.
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub joint_gap: Option<f64>,
    /// U-joint pin diameter, mm.
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub pin_diameter: Option<f64>,
    /// Joint range required either way on each axis, degrees.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub joint_range: Option<f64>,
    /// Largest module width over the push-rods a layout may have, mm.
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub max_width: Option<f64>,
    /// Tooling board around the cavity on every side of a mold block, mm.
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub margin: Option<f64>,
    /// Casting shrinkage the mold cavities are scaled for, percent
    /// (default: the material's catalog entry, else 0).
    #[arg(long, value_name = "PERCENT", allow_negative_numbers = true)]
    pub shrinkage: Option<f64>,
    /// Pin-to-bore clearance held by a release sleeve in the second shot,
    /// mm (default: the bore clearance; 0 casts the cross against the bores).
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub pin_clearance: Option<f64>,
}

impl DesignFlags {
    fn as_input(&self) -> DesignInput {
        DesignInput {
            servo: self.servo.clone(),
            battery: self.battery.clone(),
            board: self.board.clone(),
            switch: self.switch.clone(),
            material: self.material.clone(),
            modules: self.modules,
            component_clearance_mm: self.clearance,
            wall_mm: self.wall,
            cutter_diameter_mm: self.cutter,
            joint_gap_mm: self.joint_gap,
            pin_diameter_mm: self.pin_diameter,
            joint_range_deg: self.joint_range,
            max_width_mm: self.max_width,
            mold_margin_mm: self.margin,
            shrinkage_percent: self.shrinkage,
            pin_interface_clearance_mm: self.pin_clearance,
            ..DesignInput::default()
        }
    }

    /// Loads the catalog and resolves the design: defaults, then the design
    /// file, then the flags.
    pub fn resolve(&self) -> Result<(Catalog, ResolvedDesign), DesignError> {
        let (catalog, input) = self.input()?;
        let design = resolve(&input, &catalog)?;
        Ok((catalog, design))
    }

    /// Loads the catalog and layers the design input (defaults, the design
    /// file, the flags) without resolving it: a sweep resolves it once per
    /// design with the grid's servo, battery and material.
    pub fn input(&self) -> Result<(Catalog, DesignInput), DesignError> {
        let catalog = load_with_user_file(self.catalog.as_deref())?;
        let mut input = DesignInput::default();
        if let Some(path) = &self.design {
            let shown = path.display().to_string();
            let text = std::fs::read_to_string(path).map_err(|e| DesignError::File {
                path: shown.clone(),
                reason: e.to_string(),
            })?;
            input = DesignInput::from_toml(&text, &shown)?;
        }
        Ok((catalog, input.overridden_by(&self.as_input())))
    }
}
