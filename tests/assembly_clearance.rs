//! Component envelopes do not intersect each other or the casings, and the
//! clearance to the casing is at least the configured value. Checked with
//! parry3d's distance queries (not our own code) plus a ray-parity test that
//! no component sits inside solid material.

use modgen::catalog::load_builtin;
use modgen::design::{resolve, DesignInput};
use modgen::geometry::Mesh;
use modgen::parts::build_module;
use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::query;

fn distance(a: &Mesh, b: &Mesh) -> f64 {
    let (ta, tb) = (a.to_trimesh().unwrap(), b.to_trimesh().unwrap());
    query::distance(&Isometry3::identity(), &ta, &Isometry3::identity(), &tb).unwrap()
}

/// Ray parity along a slightly skewed direction (avoids hitting edges).
fn inside(mesh: &Mesh, p: &Point3<f64>) -> bool {
    let d = Vector3::new(0.5773, 0.5774, 0.5775).normalize();
    let mut hits = 0;
    for [a, b, c] in mesh.triangles_points() {
        // Möller–Trumbore.
        let (e1, e2) = (b - a, c - a);
        let h = d.cross(&e2);
        let det = e1.dot(&h);
        if det.abs() < 1e-12 {
            continue;
        }
        let s = p - a;
        let u = s.dot(&h) / det;
        let q = s.cross(&e1);
        let v = d.dot(&q) / det;
        let t = e2.dot(&q) / det;
        if u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0 {
            hits += 1;
        }
    }
    hits % 2 == 1
}

fn check(input: DesignInput) {
    let design = resolve(&input, &load_builtin().unwrap()).unwrap();
    let parts = build_module(&design).unwrap();
    let c = design.component_clearance_mm;
    for comp in &parts.components {
        let carrier = parts.part(comp.carrier.part());
        let d = distance(&comp.envelope, &carrier.mesh);
        assert!(
            d >= c - 1e-6,
            "{} is {d} mm from its casing, clearance {c}",
            comp.name
        );
        assert!(
            !inside(&carrier.mesh, &comp.body.center()),
            "{} is inside its casing's material",
            comp.name
        );
        for other in parts
            .parts()
            .iter()
            .filter(|p| p.kind != comp.carrier.part())
        {
            assert!(
                distance(&comp.envelope, &other.mesh) > 0.0,
                "{} touches {:?}",
                comp.name,
                other.kind
            );
        }
    }
    for (i, a) in parts.components.iter().enumerate() {
        for b in &parts.components[i + 1..] {
            assert!(
                distance(&a.envelope, &b.envelope) > 0.0,
                "{} touches {}",
                a.name,
                b.name
            );
        }
    }
    // The three molded parts do not interfere at the neutral pose.
    let p = parts.parts();
    for i in 0..3 {
        for j in i + 1..3 {
            assert!(
                distance(&p[i].mesh, &p[j].mesh) > 0.0,
                "{:?} touches {:?}",
                p[i].kind,
                p[j].kind
            );
        }
    }
}

#[test]
fn reference_assembly_has_its_clearances() {
    check(DesignInput::default());
}

#[test]
fn tight_and_loose_clearances_hold() {
    check(DesignInput {
        component_clearance_mm: Some(0.15),
        ..DesignInput::default()
    });
    check(DesignInput {
        component_clearance_mm: Some(1.5),
        wall_mm: Some(4.0),
        ..DesignInput::default()
    });
}

#[test]
fn the_parity_test_sees_a_point_inside_a_solid() {
    // Guards the helper above: a casing's wall centre is inside its material.
    let design = resolve(&DesignInput::default(), &load_builtin().unwrap()).unwrap();
    let parts = build_module(&design).unwrap();
    let l = &parts.layout;
    let wall_mid = Point3::new(
        0.5 * (l.casing_2_x_mm[0] + l.casing_2_x_mm[1]),
        0.5 * l.body_width_mm - 1.0,
        l.body_z_mm[0] + 1.0,
    );
    assert!(inside(&parts.casing_2.mesh, &wall_mid));
}
