//! Gait benchmarks (issue 3): effort plus its full gradient for one
//! 21-sample M3 step (target ≤ 20 µs), optimising the reference cycle
//! (target < 50 ms), and how both scale with samples M and links N.
//!
//! Run: `cargo bench --bench gait -- --warm-up-time 1 --measurement-time 3`;
//! the issue-7 comparison alone: `cargo bench --bench gait -- stability_constraints`.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use modgen::gait::{
    gait_steps, optimise_gait, Bump, GaitParams, Mechanism, OptimiseOptions, Step1Choice, StepModel,
};

fn step_model(params: GaitParams, mechanism: Mechanism) -> StepModel {
    let plan = gait_steps(params.link_count, params.gait_angle_rad, params.bump)
        .into_iter()
        .find(|p| p.mechanism == mechanism)
        .unwrap();
    StepModel::new(plan, params)
}

fn effort_gradient(c: &mut Criterion) {
    let mut group = c.benchmark_group("effort_and_gradient");
    for mechanism in [Mechanism::M1, Mechanism::M2, Mechanism::M3] {
        let model = step_model(GaitParams::reference(), mechanism);
        let p = model.straight_line();
        group.bench_function(BenchmarkId::new(mechanism.name(), 21), |b| {
            b.iter(|| model.effort_and_gradient(black_box(&p)))
        });
    }
    for samples in [11, 41, 81] {
        let model = step_model(
            GaitParams {
                samples,
                ..GaitParams::reference()
            },
            Mechanism::M3,
        );
        let p = model.straight_line();
        group.bench_function(BenchmarkId::new("M3", samples), |b| {
            b.iter(|| model.effort_and_gradient(black_box(&p)))
        });
    }
    group.finish();
}

fn optimise_cycle(c: &mut Criterion) {
    let mut group = c.benchmark_group("optimise_cycle");
    group.sample_size(10);
    let opts = OptimiseOptions::default();
    for links in [5, 6, 7, 8] {
        let params = GaitParams {
            link_count: links,
            ..GaitParams::reference()
        };
        group.bench_function(BenchmarkId::new("links", links), |b| {
            b.iter(|| optimise_gait(black_box(&params), &[], Step1Choice::Closed, &opts).unwrap())
        });
    }
    let params = GaitParams::reference();
    let fast = OptimiseOptions {
        friction_homotopy: false,
        ..opts
    };
    group.bench_function("reference_without_friction_homotopy", |b| {
        b.iter(|| optimise_gait(black_box(&params), &[], Step1Choice::Closed, &fast).unwrap())
    });
    group.bench_function("reference_best_of_open_and_closed", |b| {
        b.iter(|| optimise_gait(black_box(&params), &[], Step1Choice::Best, &opts).unwrap())
    });
    for samples in [11, 41] {
        let params = GaitParams {
            samples,
            ..GaitParams::reference()
        };
        group.bench_function(BenchmarkId::new("samples", samples), |b| {
            b.iter(|| optimise_gait(black_box(&params), &[], Step1Choice::Closed, &opts).unwrap())
        });
    }
    group.finish();
}

/// Issue 7: the reference cycle (six links, closed step 1) optimised with
/// and without the base-stability constraints, in the same run (target:
/// with at most 1.5x without); also a stable cycle and the two-link tent.
fn stability_constraints(c: &mut Criterion) {
    let mut group = c.benchmark_group("stability_constraints");
    group.sample_size(10);
    let params = GaitParams::reference();
    for (name, base_stability) in [("without", false), ("with", true)] {
        let opts = OptimiseOptions {
            base_stability,
            ..OptimiseOptions::default()
        };
        group.bench_function(BenchmarkId::new("links6", name), |b| {
            b.iter(|| optimise_gait(black_box(&params), &[], Step1Choice::Closed, &opts).unwrap())
        });
    }
    // A cycle the constraints can satisfy: eleven links at 30°, range 60°.
    let stable = GaitParams {
        link_count: 11,
        gait_angle_rad: 30f64.to_radians(),
        joint_range_rad: 60f64.to_radians(),
        ..GaitParams::reference()
    };
    for (name, base_stability) in [("without", false), ("with", true)] {
        let opts = OptimiseOptions {
            base_stability,
            ..OptimiseOptions::default()
        };
        group.bench_function(BenchmarkId::new("links11_30deg", name), |b| {
            b.iter(|| optimise_gait(black_box(&stable), &[], Step1Choice::Closed, &opts).unwrap())
        });
    }
    // The two-link tent on the reference's six links (six steps), its
    // joint range its peak joint angle 2α (as the reference's is α).
    let reference = GaitParams::reference();
    let tent = GaitParams {
        bump: Bump::Tent,
        joint_range_rad: Bump::Tent.peak_joint_rad(reference.gait_angle_rad),
        ..reference
    };
    for (name, base_stability) in [("without", false), ("with", true)] {
        let opts = OptimiseOptions {
            base_stability,
            ..OptimiseOptions::default()
        };
        group.bench_function(BenchmarkId::new("tent_links6", name), |b| {
            b.iter(|| optimise_gait(black_box(&tent), &[], Step1Choice::Closed, &opts).unwrap())
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    effort_gradient,
    optimise_cycle,
    stability_constraints
);
criterion_main!(benches);
