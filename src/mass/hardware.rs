//! Purchased hardware as bodies in the mass model: push-rods between horn
//! and lever, ball links at the rod ends, screws and nuts at their drilled
//! holes, tie wraps at the battery. Each is tiny next to the servos, but the
//! module mass must include everything that is built into it.

use super::rigid_body::{RigidBody, M_PER_MM};
use crate::design::{HardwareUse, ResolvedDesign};
use crate::parts::{Carrier, ComponentKind, FeatureKind, ModuleParts, PartKind, SCREW_HOLE_PREFIX};
use nalgebra::{Matrix3, Point3};

/// A piece of hardware placed in the module: name, carrier, body, catalog name.
pub(super) struct PlacedHardware {
    pub name: String,
    pub carrier: Carrier,
    pub body: RigidBody,
    pub catalog_name: String,
}

fn point_mass(mass_kg: f64, at_mm: Point3<f64>) -> RigidBody {
    RigidBody {
        mass_kg,
        com_m: at_mm * M_PER_MM,
        inertia_kg_m2: Matrix3::zeros(),
    }
}

/// A thin uniform rod along x between two points, mm: I = m l² / 12 across.
fn thin_rod_x(mass_kg: f64, a: Point3<f64>, b: Point3<f64>) -> RigidBody {
    let l = (b - a).norm() * M_PER_MM;
    let across = mass_kg * l * l / 12.0;
    RigidBody {
        mass_kg,
        com_m: nalgebra::center(&a, &b) * M_PER_MM,
        inertia_kg_m2: Matrix3::from_diagonal(&nalgebra::Vector3::new(0.0, across, across)),
    }
}

fn uses<'a>(design: &'a ResolvedDesign, role: &str) -> Option<&'a HardwareUse> {
    design.hardware.iter().find(|h| h.role == role && h.qty > 0)
}

fn carrier_of(kind: PartKind) -> Option<Carrier> {
    match kind {
        PartKind::Casing1 => Some(Carrier::Casing1),
        PartKind::Casing2 => Some(Carrier::Casing2),
        PartKind::Cross => None,
    }
}

fn place(
    out: &mut Vec<PlacedHardware>,
    name: String,
    carrier: Carrier,
    body: RigidBody,
    item: &HardwareUse,
) {
    out.push(PlacedHardware {
        name,
        carrier,
        body,
        catalog_name: item.item.name.clone(),
    });
}

fn rods(design: &ResolvedDesign, parts: &ModuleParts, out: &mut Vec<PlacedHardware>) {
    let (rod, socket, stud) = (
        uses(design, "push_rod"),
        uses(design, "ball_link_socket"),
        uses(design, "ball_stud"),
    );
    let n = parts.rods.len().max(1) as f64;
    for r in &parts.rods {
        let axis = format!("{:?}", r.axis).to_lowercase();
        let (h, l) = (r.horn_point_mm(), r.lever_point_mm);
        if let Some(rod) = rod {
            // Rod stock is cut to length: mass in proportion to the stock length.
            let per_mm = if rod.item.length_mm > 0.0 {
                rod.item.mass_g / rod.item.length_mm
            } else {
                rod.item.mass_g / r.rod_length_mm
            };
            let half_kg = 0.5 * per_mm * r.rod_length_mm * 1e-3 * (rod.qty as f64 / n);
            let mid = nalgebra::center(&h, &l);
            place(
                out,
                format!("push_rod_{axis}_servo_end"),
                r.servo_carrier,
                thin_rod_x(half_kg, h, mid),
                rod,
            );
            place(
                out,
                format!("push_rod_{axis}_lever_end"),
                r.lever_carrier,
                thin_rod_x(half_kg, mid, l),
                rod,
            );
        }
        // One ball link (socket and stud) at each rod end.
        for item in [socket, stud].into_iter().flatten() {
            let each_kg = item.item.mass_g * 1e-3 * item.qty as f64 / (2.0 * n);
            place(
                out,
                format!("{}_{axis}_horn", item.role),
                r.servo_carrier,
                point_mass(each_kg, h),
                item,
            );
            place(
                out,
                format!("{}_{axis}_lever", item.role),
                r.lever_carrier,
                point_mass(each_kg, l),
                item,
            );
        }
    }
}

fn fasteners(design: &ResolvedDesign, parts: &ModuleParts, out: &mut Vec<PlacedHardware>) {
    let holes: Vec<(Carrier, Point3<f64>, &str)> = parts
        .parts()
        .iter()
        .filter_map(|p| carrier_of(p.kind).map(|c| (c, p)))
        .flat_map(|(c, p)| {
            p.features
                .iter()
                .filter(|f| f.kind == FeatureKind::Drilled && f.name.starts_with(SCREW_HOLE_PREFIX))
                .map(move |f| (c, f.region.center(), f.name.as_str()))
        })
        .collect();
    for role in ["mounting_screw", "mounting_nut"] {
        let Some(item) = uses(design, role) else {
            continue;
        };
        if holes.is_empty() {
            continue;
        }
        let each_kg = item.item.mass_g * 1e-3 * item.qty as f64 / holes.len() as f64;
        for (carrier, at, hole) in &holes {
            place(
                out,
                format!("{role}_{}_{hole}", carrier.part().file_stem()),
                *carrier,
                point_mass(each_kg, *at),
                item,
            );
        }
    }
}

fn ties(design: &ResolvedDesign, parts: &ModuleParts, out: &mut Vec<PlacedHardware>) {
    let (Some(item), Some(battery)) = (
        uses(design, "tie"),
        parts
            .components
            .iter()
            .find(|c| c.kind == ComponentKind::Battery),
    ) else {
        return;
    };
    let kg = item.item.mass_g * 1e-3 * item.qty as f64;
    place(
        out,
        "tie_wraps".to_string(),
        battery.carrier,
        point_mass(kg, battery.body.center()),
        item,
    );
}

/// Every hardware piece of the module with its carrier.
pub(super) fn place_hardware(design: &ResolvedDesign, parts: &ModuleParts) -> Vec<PlacedHardware> {
    let mut out = Vec::new();
    rods(design, parts, &mut out);
    fasteners(design, parts, &mut out);
    ties(design, parts, &mut out);
    out
}
