//! BOM, cost and the PDF report (with its gait torque pages) for the
//! reference module (target: under
//! 100 ms together), each alone, and a baseline in the same run (the three
//! part STLs rendered to bytes) so the figures can be compared across noisy
//! machines.

use criterion::{criterion_group, criterion_main, Criterion};
use modgen::catalog::load_builtin;
use modgen::checks::{run_all, CheckOptions};
use modgen::cost::{bom_csv, cost_json, cost_report, CostInputs, CostRates};
use modgen::design::{resolve, DesignInput};
use modgen::mass::mass_report;
use modgen::parts::build_module;
use modgen::report::{report_pdf, ReportInputs};
use std::hint::black_box;

fn cost(c: &mut Criterion) {
    let cat = load_builtin().unwrap();
    let design = resolve(&DesignInput::default(), &cat).unwrap();
    let parts = build_module(&design).unwrap();
    let mass = mass_report(&design, &parts);
    let checks = run_all(&design, &parts, &CheckOptions::default()).unwrap();
    // The loop's gait and verdict, for the report's torque pages (as
    // `modgen build` draws them).
    let looped =
        modgen::pipeline::run_loop(&design, &modgen::pipeline::LoopOptions::with_gait()).unwrap();
    let gait = modgen::export::report_gait(&looped);
    assert!(gait.is_some(), "the reference gait ran");
    let rates = CostRates::from_catalog(&cat).unwrap();
    let inputs = CostInputs {
        design: &design,
        parts: &parts,
        board_parts: &cat.electronics,
        rates: &rates,
        molds: None,
        quantity: None,
    };
    let report = cost_report(&inputs).unwrap();
    let rep = ReportInputs {
        design: &design,
        parts: &parts,
        mass: &mass,
        checks: Some(&checks),
        cost: Some(&report),
        gait: gait.as_ref(),
    };
    let mut g = c.benchmark_group("cost");
    g.sample_size(20);
    g.bench_function("bom_cost_and_pdf", |b| {
        b.iter(|| {
            let r = cost_report(&inputs).unwrap();
            let csv = bom_csv(&r.bom);
            let json = serde_json::to_string_pretty(&cost_json(&r)).unwrap();
            let pdf = report_pdf(&ReportInputs {
                cost: Some(&r),
                ..rep
            })
            .unwrap();
            black_box((csv, json, pdf))
        })
    });
    g.bench_function("bom_and_cost", |b| {
        b.iter(|| black_box(cost_report(&inputs).unwrap()))
    });
    g.bench_function("pdf", |b| b.iter(|| black_box(report_pdf(&rep).unwrap())));
    g.bench_function("baseline_part_stls", |b| {
        b.iter(|| {
            for p in parts.parts() {
                black_box(modgen::export::stl_bytes(&p.mesh));
            }
        })
    });
    g.finish();
}

criterion_group!(benches, cost);
criterion_main!(benches);
