//! The mass report: parts, components, the module and the gait link.

use super::hardware::place_hardware;
use super::rigid_body::{RigidBody, M_PER_MM};
use crate::design::ResolvedDesign;
use crate::parts::{Carrier, ModuleParts, PartKind};
use nalgebra::Vector3;
use serde::Serialize;

/// The link mass the stock thin-rod gait model assumed, kg
/// (shared/spec/gait-model.md reference parameters).
pub const THIN_ROD_GUESS_KG: f64 = 0.015;

/// One body's mass properties as written to `mass.json` (SI, the inertia
/// about the body's own centre of mass in the STL frame's axes).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodyMass {
    /// Name; for parts, the STL file stem.
    pub name: String,
    /// The casing half that carries it, for components.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub carrier: Option<Carrier>,
    /// Material or catalog entry.
    pub source: String,
    /// Volume, m³ (parts only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub volume_m3: Option<f64>,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of mass in the module frame, m.
    pub com_m: [f64; 3],
    /// Inertia about the centre of mass, kg·m².
    pub inertia_kg_m2: [[f64; 3]; 3],
    #[serde(skip)]
    /// The body itself, for combining.
    pub body: RigidBody,
}

/// The whole module.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModuleMass {
    /// Total mass, kg.
    pub mass_kg: f64,
    /// Molded parts' mass, kg.
    pub parts_mass_kg: f64,
    /// Purchased components' mass, kg.
    pub components_mass_kg: f64,
    /// Purchased hardware's mass, kg.
    pub hardware_mass_kg: f64,
    /// Centre of mass in the module frame, m.
    pub com_m: [f64; 3],
    /// Inertia about the centre of mass, kg·m².
    pub inertia_kg_m2: [[f64; 3]; 3],
    /// What the stock thin-rod model guessed for a link, kg.
    pub thin_rod_guess_kg: f64,
    /// Module mass over the thin-rod guess.
    pub ratio_to_thin_rod_guess: f64,
}

/// The gait link: the rigid body between two consecutive pitch axes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinkMass {
    /// What the link is made of.
    pub members: Vec<String>,
    /// Pitch-axis spacing, m.
    pub length_m: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of mass, m, in a frame at the rear pitch axis with the module's axes.
    pub com_m: [f64; 3],
    /// Inertia about the centre of mass, kg·m², module axes.
    pub inertia_kg_m2: [[f64; 3]; 3],
    /// Inertia about the pitch-axis direction (module y, the planar gait
    /// model's z) through the centre of mass, kg·m²: what the gait model uses.
    pub izz_kg_m2: f64,
    /// Thin-rod value m l² / 12 for this link's own mass and length, kg·m².
    pub izz_thin_rod_kg_m2: f64,
    /// Thin-rod value of the stock guess (15 g over this length), kg·m².
    pub izz_thin_rod_guess_kg_m2: f64,
}

/// Everything `reports/mass.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MassReport {
    /// The three molded parts.
    pub parts: Vec<BodyMass>,
    /// The purchased components.
    pub components: Vec<BodyMass>,
    /// The purchased hardware (rods, ball links, screws, nuts, ties).
    pub hardware: Vec<BodyMass>,
    /// The whole module.
    pub module: ModuleMass,
    /// The gait link.
    pub link: LinkMass,
}

fn matrix_rows(m: &nalgebra::Matrix3<f64>) -> [[f64; 3]; 3] {
    [
        [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
        [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
        [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
    ]
}

fn body_mass(
    name: &str,
    carrier: Option<Carrier>,
    source: &str,
    volume_m3: Option<f64>,
    body: RigidBody,
) -> BodyMass {
    BodyMass {
        name: name.to_string(),
        carrier,
        source: source.to_string(),
        volume_m3,
        mass_kg: body.mass_kg,
        com_m: body.com_m.coords.into(),
        inertia_kg_m2: matrix_rows(&body.inertia_kg_m2),
        body,
    }
}

fn owner(b: &BodyMass) -> Option<PartKind> {
    match (b.carrier, b.name.as_str()) {
        (Some(c), _) => Some(c.part()),
        (None, "casing_1") => Some(PartKind::Casing1),
        (None, "casing_2") => Some(PartKind::Casing2),
        (None, _) => Some(PartKind::Cross),
    }
}

/// Computes every body's mass properties and combines them per module and
/// per gait link.
pub fn mass_report(design: &ResolvedDesign, parts: &ModuleParts) -> MassReport {
    let rho = design.material.density_kg_m3;
    let part_masses: Vec<BodyMass> = parts
        .parts()
        .iter()
        .map(|p| {
            let volume_m3 = p.mesh.signed_volume() * M_PER_MM.powi(3);
            body_mass(
                p.kind.file_stem(),
                None,
                &design.material.name,
                Some(volume_m3),
                RigidBody::from_mesh(&p.mesh, rho),
            )
        })
        .collect();
    let components: Vec<BodyMass> = parts
        .components
        .iter()
        .map(|c| {
            body_mass(
                &c.name,
                Some(c.carrier),
                &c.catalog_name,
                None,
                RigidBody::uniform_box(c.mass_kg, &c.body),
            )
        })
        .collect();
    let hardware: Vec<BodyMass> = place_hardware(design, parts)
        .into_iter()
        .map(|h| body_mass(&h.name, Some(h.carrier), &h.catalog_name, None, h.body))
        .collect();
    let all: Vec<&BodyMass> = part_masses
        .iter()
        .chain(components.iter())
        .chain(hardware.iter())
        .collect();
    let module = RigidBody::combine(all.iter().map(|b| &b.body).collect::<Vec<_>>());
    let parts_mass: f64 = part_masses.iter().map(|b| b.mass_kg).sum();
    let components_mass: f64 = components.iter().map(|b| b.mass_kg).sum();
    let hardware_mass: f64 = hardware.iter().map(|b| b.mass_kg).sum();
    // The link: cross and casing 2 (with what it carries) of this module, and
    // casing 1 (with what it carries) of the next module, one link further on.
    let length_m = parts.layout.link_length_mm * M_PER_MM;
    let next = Vector3::new(length_m, 0.0, 0.0);
    let mut members = Vec::new();
    let mut bodies = Vec::new();
    for b in &all {
        match owner(b) {
            Some(PartKind::Casing1) => {
                members.push(format!("{} (next module)", b.name));
                bodies.push(b.body.translated(next));
            }
            _ => {
                members.push(b.name.clone());
                bodies.push(b.body);
            }
        }
    }
    let link = RigidBody::combine(bodies.iter().collect::<Vec<_>>());
    let izz = link.inertia_kg_m2[(1, 1)];
    MassReport {
        parts: part_masses,
        components,
        hardware,
        module: ModuleMass {
            mass_kg: module.mass_kg,
            parts_mass_kg: parts_mass,
            components_mass_kg: components_mass,
            hardware_mass_kg: hardware_mass,
            com_m: module.com_m.coords.into(),
            inertia_kg_m2: matrix_rows(&module.inertia_kg_m2),
            thin_rod_guess_kg: THIN_ROD_GUESS_KG,
            ratio_to_thin_rod_guess: module.mass_kg / THIN_ROD_GUESS_KG,
        },
        link: LinkMass {
            members,
            length_m,
            mass_kg: link.mass_kg,
            com_m: link.com_m.coords.into(),
            inertia_kg_m2: matrix_rows(&link.inertia_kg_m2),
            izz_kg_m2: izz,
            izz_thin_rod_kg_m2: link.mass_kg * length_m * length_m / 12.0,
            izz_thin_rod_guess_kg_m2: THIN_ROD_GUESS_KG * length_m * length_m / 12.0,
        },
    }
}

impl MassReport {
    /// A molded part combined with the components it carries, module frame.
    pub fn carried_by(&self, kind: PartKind) -> RigidBody {
        let bodies: Vec<&RigidBody> = self
            .parts
            .iter()
            .chain(self.components.iter())
            .chain(self.hardware.iter())
            .filter(|b| owner(b) == Some(kind))
            .map(|b| &b.body)
            .collect();
        RigidBody::combine(bodies)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::load_builtin;
    use crate::design::{resolve, DesignInput};
    use crate::parts::build_module;
    use approx::assert_relative_eq;

    fn reference() -> (ResolvedDesign, MassReport) {
        let d = resolve(&DesignInput::default(), &load_builtin().unwrap()).unwrap();
        let parts = build_module(&d).unwrap();
        let m = mass_report(&d, &parts);
        (d, m)
    }

    #[test]
    fn module_mass_is_the_sum_of_everything_built_into_it() {
        let (d, m) = reference();
        let parts: f64 = m
            .parts
            .iter()
            .map(|p| p.volume_m3.unwrap() * d.material.density_kg_m3)
            .sum();
        let components = 2.0 * d.servo.mass_g + d.battery.mass_g + d.board.mass_g + d.switch.mass_g;
        assert_relative_eq!(m.module.parts_mass_kg, parts, max_relative = 1e-9);
        assert_relative_eq!(
            m.module.components_mass_kg,
            components * 1e-3,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            m.module.mass_kg,
            m.module.parts_mass_kg + m.module.components_mass_kg + m.module.hardware_mass_kg,
            max_relative = 1e-12
        );
    }

    #[test]
    fn hardware_mass_follows_the_bill_with_rods_cut_to_length() {
        let (d, m) = reference();
        let parts = build_module(&d).unwrap();
        let rod = d.hardware.iter().find(|h| h.role == "push_rod").unwrap();
        let rod_kg: f64 = parts
            .rods
            .iter()
            .map(|r| r.rod_length_mm * rod.item.mass_g / rod.item.length_mm * 1e-3)
            .sum();
        let others_kg: f64 = d
            .hardware
            .iter()
            .filter(|h| h.role != "push_rod")
            .map(|h| h.qty as f64 * h.item.mass_g * 1e-3)
            .sum();
        assert_relative_eq!(
            m.module.hardware_mass_kg,
            rod_kg + others_kg,
            max_relative = 1e-12
        );
    }

    #[test]
    fn the_three_carriers_partition_the_module() {
        let (_, m) = reference();
        let bodies =
            [PartKind::Casing1, PartKind::Casing2, PartKind::Cross].map(|k| m.carried_by(k));
        let whole = RigidBody::combine(bodies.iter());
        assert_relative_eq!(whole.mass_kg, m.module.mass_kg, max_relative = 1e-12);
        assert_relative_eq!(
            whole.com_m.coords,
            nalgebra::Vector3::from(m.module.com_m),
            epsilon = 1e-12
        );
    }

    #[test]
    fn the_link_has_the_module_mass_and_a_pitch_inertia_between_bounds() {
        let (_, m) = reference();
        // Every link is one module's worth of bodies, rearranged.
        assert_relative_eq!(m.link.mass_kg, m.module.mass_kg, max_relative = 1e-12);
        // Its pitch inertia is positive and below that of all its mass at
        // the ends (m l²/4), the loosest physical bound.
        let l = m.link.length_m;
        assert!(m.link.izz_kg_m2 > 0.0 && m.link.izz_kg_m2 < m.link.mass_kg * l * l / 4.0);
        assert!(
            m.link.com_m[0] > 0.0 && m.link.com_m[0] < l,
            "link centre of mass lies between its axes"
        );
    }
}
