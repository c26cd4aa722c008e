//! The design checks on the reference module: the full set (target well
//! under 1 s) and each check alone; prints the range-of-motion sweep's
//! collision-query count.

use criterion::{criterion_group, criterion_main, Criterion};
use modgen::catalog::load_builtin;
use modgen::checks::{
    cross_section, machinability, moldability, range_of_motion, run_all, walls, CheckOptions,
};
use modgen::design::{resolve, DesignInput};
use modgen::parts::build_module;
use std::hint::black_box;

fn checks(c: &mut Criterion) {
    let design = resolve(&DesignInput::default(), &load_builtin().unwrap()).unwrap();
    let parts = build_module(&design).unwrap();
    let opts = CheckOptions::default();
    let rom = range_of_motion::check_range_of_motion(&design, &parts, &opts).unwrap();
    println!(
        "range of motion: {} collision queries per sweep set",
        rom.collision_queries
    );
    let mut g = c.benchmark_group("checks");
    g.sample_size(10);
    g.bench_function("full_check_set", |b| {
        b.iter(|| black_box(run_all(&design, &parts, &opts).unwrap()))
    });
    g.bench_function("range_of_motion_sweep", |b| {
        b.iter(|| {
            black_box(range_of_motion::check_range_of_motion(&design, &parts, &opts).unwrap())
        })
    });
    g.bench_function("linkage", |b| {
        b.iter(|| {
            for rod in &parts.rods {
                black_box(modgen::checks::linkage::check_linkage(rod, 45.0, &opts));
            }
        })
    });
    g.bench_function("cross_section", |b| {
        b.iter(|| black_box(cross_section::check_cross_section(&parts, &opts).unwrap()))
    });
    g.bench_function("walls", |b| {
        b.iter(|| black_box(walls::check_walls(&design, &parts).unwrap()))
    });
    g.bench_function("moldability", |b| {
        b.iter(|| black_box(moldability::check_moldability(&parts.casing_2)))
    });
    g.bench_function("machinability", |b| {
        b.iter(|| {
            black_box(machinability::check_machinability(
                &parts.casing_2,
                design.cutter_diameter_mm,
                &opts,
            ))
        })
    });
    g.finish();
}

criterion_group!(benches, checks);
criterion_main!(benches);
