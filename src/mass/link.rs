//! The mass report: parts, components, the module and the gait link.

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
    let all: Vec<&BodyMass> = part_masses.iter().chain(components.iter()).collect();
    let module = RigidBody::combine(all.iter().map(|b| &b.body).collect::<Vec<_>>());
    let parts_mass: f64 = part_masses.iter().map(|b| b.mass_kg).sum();
    let components_mass: f64 = components.iter().map(|b| b.mass_kg).sum();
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
        module: ModuleMass {
            mass_kg: module.mass_kg,
            parts_mass_kg: parts_mass,
            components_mass_kg: components_mass,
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
            .filter(|b| owner(b) == Some(kind))
            .map(|b| &b.body)
            .collect();
        RigidBody::combine(bodies)
    }
}
