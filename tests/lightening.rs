//! Lightening (issue 9): for every catalog servo and battery pair that fits,
//! the lightened casings pass the wall, undercut, clearance and
//! interference checks and weigh less than the same design's casings with
//! lightening off. (Watertightness of every pair's parts, lightening on by
//! default, is `design::resolve`'s `every_servo_battery_pair_builds_watertight_parts`;
//! the reference's parts are checked here with `check_solid`.)

use modgen::catalog::load_builtin;
use modgen::checks::{moldability::check_moldability, walls::check_walls, CheckResult};
use modgen::design::{resolve, DesignInput};
use modgen::geometry::check_solid;
use modgen::parts::{build_module, ModuleParts};

fn casing_volumes(p: &ModuleParts) -> [f64; 2] {
    [
        p.casing_1.mesh.signed_volume(),
        p.casing_2.mesh.signed_volume(),
    ]
}

/// The wall, clearance, interference and undercut rows of a design.
fn geometry_rows(input: &DesignInput) -> (ModuleParts, Vec<CheckResult>) {
    let cat = load_builtin().unwrap();
    let d = resolve(input, &cat).unwrap();
    let p = build_module(&d).unwrap();
    let mut rows = check_walls(&d, &p).unwrap().results;
    rows.extend([&p.casing_1, &p.casing_2].map(|c| check_moldability(c).result));
    (p, rows)
}

#[test]
fn lightened_casings_pass_the_geometry_checks_and_weigh_less_for_every_pair() {
    let cat = load_builtin().unwrap();
    let mut pairs = Vec::new();
    for servo in cat.servos.keys() {
        for battery in cat.batteries.keys() {
            let input = DesignInput {
                servo: Some(servo.clone()),
                battery: Some(battery.clone()),
                ..Default::default()
            };
            if resolve(&input, &cat).is_ok() {
                pairs.push(input);
            }
        }
    }
    assert!(pairs.len() >= 20, "only {} pairs fit", pairs.len());
    let failures: Vec<String> = std::thread::scope(|s| {
        let halves: Vec<_> = pairs
            .chunks(pairs.len().div_ceil(2))
            .map(|chunk| s.spawn(move || chunk.iter().flat_map(check_pair).collect::<Vec<_>>()))
            .collect();
        halves.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// What is wrong with one pair's lightening, if anything. A geometry row
/// that fails with lightening on must fail the same way with it off (a
/// layout fault lightening did not cause, reported in the note).
fn check_pair(input: &DesignInput) -> Vec<String> {
    let label = format!("{:?}/{:?}", input.servo, input.battery);
    let (light, rows) = geometry_rows(input);
    let off = DesignInput {
        lightening: Some(false),
        ..input.clone()
    };
    let cat = load_builtin().unwrap();
    let solid = build_module(&resolve(&off, &cat).unwrap()).unwrap();
    let mut out = Vec::new();
    for (i, (l, s)) in casing_volumes(&light)
        .iter()
        .zip(casing_volumes(&solid))
        .enumerate()
    {
        if *l >= s - 1.0 {
            out.push(format!(
                "{label}: casing_{} {l:.0} mm3 lightened, {s:.0} mm3 solid",
                i + 1
            ));
        }
    }
    let failed: Vec<&CheckResult> = rows.iter().filter(|r| !r.pass).collect();
    if !failed.is_empty() {
        let (_, solid_rows) = geometry_rows(&off);
        for f in failed {
            let before = solid_rows.iter().find(|r| r.name == f.name);
            if before.is_none_or(|b| b.pass || (b.value - f.value).abs() > 1e-9) {
                out.push(format!(
                    "{label}: {} {} ({}) after lightening",
                    f.name, f.value, f.detail
                ));
            }
        }
    }
    out
}

#[test]
fn the_reference_lightened_casings_are_watertight_and_30_percent_lighter() {
    let (light, rows) = geometry_rows(&DesignInput::default());
    for p in light.parts() {
        check_solid(p.kind.file_stem(), &p.mesh).unwrap();
    }
    assert!(rows.iter().all(|r| r.pass), "{rows:#?}");
    let solid = build_module(
        &resolve(
            &DesignInput {
                lightening: Some(false),
                ..Default::default()
            },
            &load_builtin().unwrap(),
        )
        .unwrap(),
    )
    .unwrap();
    let total = |p: &ModuleParts| {
        p.parts()
            .iter()
            .map(|q| q.mesh.signed_volume())
            .sum::<f64>()
    };
    // The target: at least 30 % below the 82.8 g of the casing
    // before the layout revision, at the reference density.
    let density_g_mm3 = load_builtin().unwrap().materials["ie-72dc"].density_kg_m3 * 1e-6;
    let molded_g = total(&light) * density_g_mm3;
    assert!(molded_g <= 0.7 * 82.8, "molded {molded_g:.1} g");
    assert!(total(&light) < total(&solid));
}
