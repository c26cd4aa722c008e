//! Resolution of a [`DesignInput`] against defaults and the catalog.

use super::{DesignError, DesignInput, REFERENCE};
use crate::catalog::{Battery, Board, Catalog, CatalogError, Material, Servo, Switch};
use serde::Serialize;
use std::collections::BTreeMap;

/// A complete, validated design: catalog entries looked up, every parameter
/// set and checked. Lengths in mm, angles in degrees.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResolvedDesign {
    /// Purchased hardware per module, with quantities (shared/spec/module.md).
    pub hardware: Vec<HardwareUse>,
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
    /// Tooling board around the cavity on every side of a mold block, mm.
    pub mold_margin_mm: f64,
    /// Linear shrinkage the cavities are scaled for, percent.
    pub shrinkage_percent: f64,
    /// Pin-to-bore radial clearance held by a release sleeve during the
    /// second shot, mm (0: the cross is cast against the bores).
    pub pin_interface_clearance_mm: f64,
    /// Whether the casing halves are lightened (see `parts::layout`).
    pub lightening: bool,
    /// Rib and ledge width the lightening cuts leave, mm (at least the
    /// cutter diameter).
    pub lightening_margin_mm: f64,
}

/// One module's purchased hardware: role, catalog name, quantity. The
/// reference bill (shared/spec/module.md): 2 threaded rods, 4 ball-link
/// sockets, 4 ball studs, 6 0-80 screws (servo ears and board), 6 0-80 nuts,
/// and the tie wraps that hold the battery and tie modules together.
pub const MODULE_HARDWARE: &[(&str, &str, u32)] = &[
    ("push_rod", "rod-m1-6", 2),
    ("ball_link_socket", "ball-link-socket", 4),
    ("ball_stud", "ball-stud-m2", 4),
    ("mounting_screw", "screw-0-80", 6),
    ("mounting_nut", "nut-0-80", 6),
    ("tie", "tie-100", 2),
];

/// A hardware item used in a module.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HardwareUse {
    /// What it does in the module.
    pub role: String,
    /// The catalog entry.
    pub item: crate::catalog::Hardware,
    /// Pieces per module.
    pub qty: u32,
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
    if tooling_material.kind != "tooling" {
        return Err(DesignError::bad(
            "tooling_material",
            &tooling_material.name,
            "a mold tooling material (kind = \"tooling\")",
        ));
    }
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
    let hardware = MODULE_HARDWARE
        .iter()
        .map(|&(role, name, qty)| {
            Ok(HardwareUse {
                role: role.to_string(),
                item: lookup(&catalog.hardware, "hardware", "hardware", name)?,
                qty,
            })
        })
        .collect::<Result<Vec<_>, DesignError>>()?;
    let min_margin = crate::molds::min_mold_margin_mm(cutter);
    // The default margin grows with a large cutter so a design that does not
    // set one stays valid; a margin the user gives is taken as given.
    let mold_margin_mm = in_range(
        "mold_margin_mm",
        input
            .mold_margin_mm
            .unwrap_or(r.mold_margin_mm.max(min_margin)),
        0.0,
        200.0,
        "mm",
    )?;
    if mold_margin_mm < min_margin {
        return Err(DesignError::bad(
            "mold_margin_mm",
            mold_margin_mm,
            format!("must be at least {min_margin} mm for the {cutter} mm cutter: the block wall must hold a registration key (twice the cutter across) with a cutter-wide wall of board either side"),
        ));
    }
    let shrinkage_percent = input
        .shrinkage_percent
        .or(material.shrinkage_percent)
        .unwrap_or(0.0);
    if !(shrinkage_percent.is_finite() && (0.0..=5.0).contains(&shrinkage_percent)) {
        return Err(DesignError::bad(
            "shrinkage_percent",
            shrinkage_percent,
            "allowed: 0 to 5 percent (cast urethanes shrink well under 2 %)",
        ));
    }
    let bore_clearance_mm = in_range(
        "bore_clearance_mm",
        input.bore_clearance_mm.unwrap_or(r.bore_clearance_mm),
        0.0,
        1.0,
        "mm",
    )?;
    let pin_interface_clearance_mm = input
        .pin_interface_clearance_mm
        .unwrap_or(bore_clearance_mm);
    if !(pin_interface_clearance_mm.is_finite()
        && (0.0..=bore_clearance_mm).contains(&pin_interface_clearance_mm))
    {
        return Err(DesignError::bad(
            "pin_interface_clearance_mm",
            pin_interface_clearance_mm,
            format!("allowed: 0 (cast against the bores) to the bore clearance {bore_clearance_mm} mm (the cast pins then have the designed diameter)"),
        ));
    }
    let lightening_margin_mm = lightening_margin(input, wall, cutter)?;
    let design = ResolvedDesign {
        lightening: input.lightening.unwrap_or(true),
        lightening_margin_mm,
        mold_margin_mm,
        shrinkage_percent,
        pin_interface_clearance_mm,
        hardware,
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
        bore_clearance_mm,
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

/// The lightening margin: the design's, or the wall by default. Every rib
/// and ledge it leaves is a wall of the part, so it is at least the cutter
/// diameter (the mold mill cannot cut a thinner slot).
fn lightening_margin(input: &DesignInput, wall: f64, cutter: f64) -> Result<f64, DesignError> {
    let m = input.lightening_margin_mm.unwrap_or(wall);
    if !(m.is_finite() && m >= cutter && m <= 20.0) {
        return Err(DesignError::bad(
            "lightening_margin_mm",
            m,
            format!("allowed: at least the cutter diameter ({cutter} mm) and at most 20 mm"),
        ));
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::load_builtin;
    use crate::geometry::check_solid;

    fn cat() -> Catalog {
        load_builtin().unwrap()
    }

    fn err(input: DesignInput) -> String {
        let e = resolve(&input, &cat()).unwrap_err();
        let msg = e.to_string();
        assert!(!msg.contains('\n'), "one line: {msg}");
        msg
    }

    #[test]
    fn defaults_reproduce_the_reference_module() {
        let d = resolve(&DesignInput::default(), &cat()).unwrap();
        let r = &REFERENCE;
        assert_eq!(
            (
                d.servo.name.as_str(),
                d.battery.name.as_str(),
                d.board.name.as_str(),
                d.switch.name.as_str()
            ),
            (r.servo, r.battery, r.board, r.switch)
        );
        assert_eq!(
            (d.material.name.as_str(), d.tooling_material.name.as_str()),
            (r.material, r.tooling_material)
        );
        assert_eq!(d.modules, r.modules);
        assert_eq!(d.component_clearance_mm, r.component_clearance_mm);
        assert_eq!(
            (d.wall_mm, d.cutter_diameter_mm),
            (r.wall_mm, r.cutter_diameter_mm)
        );
        assert_eq!(
            (d.joint_gap_mm, d.pin_diameter_mm, d.bore_clearance_mm),
            (r.joint_gap_mm, r.pin_diameter_mm, r.bore_clearance_mm)
        );
        assert_eq!(
            (d.joint_range_deg, d.max_width_mm),
            (r.joint_range_deg, r.max_width_mm)
        );
    }

    /// A design design_space's random search drew: at 79.8 deg with a
    /// 1.47 mm gap the lug bars had a negative width (−0.43 mm) and the
    /// build failed on an inverted box; the range is now rejected.
    #[test]
    fn a_range_too_wide_for_the_lug_bars_is_rejected_naming_the_range() {
        let m = err(DesignInput {
            servo: Some("xl330-m288".into()),
            cutter_diameter_mm: Some(1.2139433834042272),
            joint_gap_mm: Some(1.4673100395881766),
            pin_diameter_mm: Some(3.5500095447801416),
            wall_mm: Some(2.337123281863299),
            component_clearance_mm: Some(1.518492123692528),
            joint_range_deg: Some(79.83346653139778),
            max_width_mm: Some(52.06316039966711),
            ..Default::default()
        });
        assert!(
            m.starts_with("joint_range_deg = 79.83") && m.contains("lugs' bars would be -0.43 mm"),
            "{m}"
        );
        assert!(!m.contains('\n'), "{m}");
    }

    #[test]
    fn unknown_names_are_rejected_naming_field_value_and_known_names() {
        let m = err(DesignInput {
            servo: Some("hs99".into()),
            ..Default::default()
        });
        assert!(
            m.starts_with("servo: unknown servo 'hs99'; known: ")
                && m.contains("hs55")
                && m.contains("sg90"),
            "{m}"
        );
        let m = err(DesignInput {
            battery: Some("aaa".into()),
            ..Default::default()
        });
        assert!(
            m.starts_with("battery: unknown battery 'aaa'; known: ") && m.contains("lipo-2s-145"),
            "{m}"
        );
        let m = err(DesignInput {
            material: Some("unobtainium".into()),
            ..Default::default()
        });
        assert!(
            m.starts_with("material: unknown material 'unobtainium'; known: ")
                && m.contains("ie-72dc"),
            "{m}"
        );
        let m = err(DesignInput {
            board: Some("arduino".into()),
            ..Default::default()
        });
        assert!(m.starts_with("board: unknown board 'arduino'"), "{m}");
        let m = err(DesignInput {
            switch: Some("reed".into()),
            ..Default::default()
        });
        assert!(m.starts_with("switch: unknown switch 'reed'"), "{m}");
        let m = err(DesignInput {
            tooling_material: Some("mdf".into()),
            ..Default::default()
        });
        assert!(
            m.starts_with("tooling_material: unknown material 'mdf'"),
            "{m}"
        );
    }

    #[test]
    fn materials_of_the_wrong_kind_are_rejected() {
        let m = err(DesignInput {
            material: Some("abs".into()),
            ..Default::default()
        });
        assert_eq!(m, "material = abs: a casting material (kind = \"casting\")");
        let m = err(DesignInput {
            material: Some("tooling-board-md".into()),
            ..Default::default()
        });
        assert!(m.starts_with("material = tooling-board-md: "), "{m}");
        let m = err(DesignInput {
            tooling_material: Some("ie-72dc".into()),
            ..Default::default()
        });
        assert!(
            m.starts_with("tooling_material = ie-72dc: ") && m.contains("tooling"),
            "{m}"
        );
        for alt in ["smooth-cast-310", "smooth-cast-325"] {
            let d = resolve(
                &DesignInput {
                    material: Some(alt.into()),
                    ..Default::default()
                },
                &cat(),
            )
            .unwrap();
            assert_eq!(d.material.name, alt);
        }
    }

    #[test]
    fn zero_or_negative_clearance_is_rejected() {
        for v in [0.0, -0.5] {
            let m = err(DesignInput {
                component_clearance_mm: Some(v),
                ..Default::default()
            });
            assert_eq!(
                m,
                format!("component_clearance_mm = {v}: allowed: more than 0 and at most 5 mm")
            );
        }
        let m = err(DesignInput {
            component_clearance_mm: Some(f64::NAN),
            ..Default::default()
        });
        assert!(m.starts_with("component_clearance_mm = NaN: "), "{m}");
    }

    #[test]
    fn zero_or_negative_dimensions_are_rejected_naming_the_field() {
        let cases: [(&str, DesignInput); 6] = [
            (
                "wall_mm",
                DesignInput {
                    wall_mm: Some(-3.2),
                    ..Default::default()
                },
            ),
            (
                "cutter_diameter_mm",
                DesignInput {
                    cutter_diameter_mm: Some(0.0),
                    ..Default::default()
                },
            ),
            (
                "joint_gap_mm",
                DesignInput {
                    joint_gap_mm: Some(0.0),
                    ..Default::default()
                },
            ),
            (
                "pin_diameter_mm",
                DesignInput {
                    pin_diameter_mm: Some(-1.0),
                    ..Default::default()
                },
            ),
            (
                "bore_clearance_mm",
                DesignInput {
                    bore_clearance_mm: Some(0.0),
                    ..Default::default()
                },
            ),
            (
                "joint_range_deg",
                DesignInput {
                    joint_range_deg: Some(-10.0),
                    ..Default::default()
                },
            ),
        ];
        for (field, input) in cases {
            let m = err(input);
            assert!(
                m.starts_with(&format!("{field} = ")) && m.contains("allowed: more than"),
                "{field}: {m}"
            );
        }
    }

    #[test]
    fn wall_thinner_than_the_cutter_is_rejected() {
        let m = err(DesignInput {
            wall_mm: Some(2.0),
            ..Default::default()
        });
        assert!(
            m.starts_with("wall_mm = 2: must be at least the cutter diameter (3.175 mm)"),
            "{m}"
        );
        let m = err(DesignInput {
            wall_mm: Some(3.5),
            cutter_diameter_mm: Some(4.0),
            ..Default::default()
        });
        assert!(
            m.starts_with("wall_mm = 3.5: must be at least the cutter diameter (4 mm)"),
            "{m}"
        );
        // A wall equal to the cutter is allowed.
        let d = resolve(
            &DesignInput {
                wall_mm: Some(3.175),
                ..Default::default()
            },
            &cat(),
        )
        .unwrap();
        assert_eq!(d.wall_mm, d.cutter_diameter_mm);
    }

    #[test]
    fn module_count_must_be_1_to_64() {
        assert_eq!(
            err(DesignInput {
                modules: Some(0),
                ..Default::default()
            }),
            "modules = 0: allowed: 1 to 64"
        );
        assert_eq!(
            err(DesignInput {
                modules: Some(65),
                ..Default::default()
            }),
            "modules = 65: allowed: 1 to 64"
        );
        for n in [1, 64] {
            assert_eq!(
                resolve(
                    &DesignInput {
                        modules: Some(n),
                        ..Default::default()
                    },
                    &cat()
                )
                .unwrap()
                .modules,
                n
            );
        }
    }

    #[test]
    fn a_servo_too_big_for_any_layout_is_rejected() {
        let mut cat = cat();
        let mut big = cat.servos["hs55"].clone();
        big.name = "giant".into();
        // Servos stand upright: the case width sets the module width.
        big.body_mm = [40.0, 60.0, 20.0];
        big.shaft_top_z_mm = 26.0;
        big.ear_span_mm = 54.0;
        big.ear_underside_z_mm = 12.0;
        cat.servos.insert(big.name.clone(), big);
        let e = resolve(
            &DesignInput {
                servo: Some("giant".into()),
                ..Default::default()
            },
            &cat,
        )
        .unwrap_err();
        let m = e.to_string();
        assert!(
            m.starts_with("servo = giant: too big for any layout")
                && m.contains("max_width_mm = 60 mm"),
            "{m}"
        );
        // The same servo fits when the width limit allows it.
        let d = resolve(
            &DesignInput {
                servo: Some("giant".into()),
                max_width_mm: Some(200.0),
                ..Default::default()
            },
            &cat,
        )
        .unwrap();
        assert_eq!(d.servo.name, "giant");
    }

    /// Builds the module for `design` and checks every part and component
    /// envelope is a closed, consistently oriented solid.
    fn assert_watertight(label: &str, design: &ResolvedDesign) {
        let m = crate::parts::build_module(design)
            .unwrap_or_else(|e| panic!("{label}: build_module failed: {e}"));
        let parts: Vec<_> = m.parts().into_iter().collect();
        assert_eq!(parts.len(), 3, "{label}");
        for p in parts {
            check_solid(p.kind.file_stem(), &p.mesh).unwrap_or_else(|e| panic!("{label}: {e}"));
        }
        assert!(
            m.components.len() >= 5,
            "{label}: two servos, battery, board, switch"
        );
        for c in &m.components {
            check_solid(&c.name, &c.envelope).unwrap_or_else(|e| panic!("{label}: {e}"));
        }
    }

    #[test]
    fn every_catalog_servo_builds_watertight_parts() {
        let cat = cat();
        for name in cat.servos.keys() {
            let input = DesignInput {
                servo: Some(name.clone()),
                ..Default::default()
            };
            match resolve(&input, &cat) {
                Ok(d) => {
                    let l = crate::parts::layout::layout(&d);
                    eprintln!(
                        "servo {name}: {:.1} mm over the rods, link {:.1} mm",
                        l.width_over_rods(),
                        l.link_length()
                    );
                    assert_watertight(&format!("servo {name}"), &d);
                }
                Err(e) => {
                    // Only acceptable when the module really exceeds the width limit.
                    let mut wide = input.clone();
                    wide.max_width_mm = Some(500.0);
                    let d = resolve(&wide, &cat).unwrap_or_else(|e2| panic!("servo {name}: {e2}"));
                    let w = crate::parts::layout::layout(&d).width_over_rods();
                    assert!(
                        w > REFERENCE.max_width_mm,
                        "servo {name} rejected although {w} mm fits: {e}"
                    );
                    assert!(
                        e.to_string()
                            .starts_with(&format!("servo = {name}: too big for any layout")),
                        "{e}"
                    );
                    assert_watertight(&format!("servo {name} (wide limit)"), &d);
                }
            }
        }
    }

    #[test]
    fn every_catalog_battery_builds_watertight_parts() {
        let cat = cat();
        for name in cat.batteries.keys() {
            let d = resolve(
                &DesignInput {
                    battery: Some(name.clone()),
                    ..Default::default()
                },
                &cat,
            )
            .unwrap_or_else(|e| panic!("battery {name}: {e}"));
            let l = crate::parts::layout::layout(&d);
            eprintln!(
                "battery {name}: {:.1} mm over the rods, z {:.1}..{:.1} mm",
                l.width_over_rods(),
                l.z[0],
                l.z[1]
            );
            assert_watertight(&format!("battery {name}"), &d);
        }
    }

    #[test]
    fn every_servo_battery_pair_builds_watertight_parts() {
        let cat = cat();
        for servo in cat.servos.keys() {
            for battery in cat.batteries.keys() {
                let input = DesignInput {
                    servo: Some(servo.clone()),
                    battery: Some(battery.clone()),
                    ..Default::default()
                };
                let d =
                    resolve(&input, &cat).unwrap_or_else(|e| panic!("{servo} + {battery}: {e}"));
                assert_watertight(&format!("{servo} + {battery}"), &d);
            }
        }
    }
}
