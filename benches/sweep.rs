//! Sweep throughput in designs per second at 1 and 2 threads (release,
//! `cargo bench --bench sweep`).
//!
//! Each thread count runs in a child process pinned to that many cores with
//! `taskset`, so the checks' and the gait optimiser's own threads (sized
//! from the cores a process may use) cannot borrow the second core at one
//! thread. Baseline in the same run: the same designs one at a time through
//! the whole loop, each built alone (no geometry shared between designs).
//!
//! Grid: 3 servos × 2 batteries × 2 materials × 2 gait angles × 3 step
//! times = 72 designs (12 geometries).

use modgen::catalog::load_builtin;
use modgen::design::{resolve, DesignInput};
use modgen::sweep::{loop_options, run_sweep, Shard, Silent, SweepGrid, SweepOptions};
use std::process::Command;
use std::time::Instant;

const ENV: &str = "MODGEN_SWEEP_BENCH";

fn grid() -> SweepGrid {
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect();
    SweepGrid {
        servos: s(&["hs55", "sg90", "mg90s"]),
        batteries: s(&["lipo-2s-145", "lipo-2s-300"]),
        materials: s(&["ie-72dc", "smooth-cast-310"]),
        gait_angles_deg: vec![35.0, 45.0],
        step_times_s: vec![0.8, 1.0, 1.5],
    }
}

fn sweep(threads: usize) {
    let catalog = load_builtin().unwrap();
    let grid = grid();
    let opts = SweepOptions::default();
    let t = Instant::now();
    let rows = run_sweep(
        &DesignInput::default(),
        &catalog,
        &grid,
        Shard::ALL,
        &opts,
        threads,
        &Silent,
    )
    .unwrap();
    let s = t.elapsed().as_secs_f64();
    let built = rows.iter().filter(|r| r.built).count();
    println!(
        "sweep, {threads} thread(s): {} designs ({built} built) in {s:.2} s = {:.2} designs/s = {:.0} designs/min",
        rows.len(),
        rows.len() as f64 / s,
        60.0 * rows.len() as f64 / s
    );
}

/// The baseline: the first `n` designs, each through build, checks and gait
/// on its own, one after the other (the gait on both cores as usual).
fn one_by_one(n: usize) {
    let catalog = load_builtin().unwrap();
    let grid = grid();
    let opts = SweepOptions::default();
    let t = Instant::now();
    for i in 0..n {
        let p = grid.point(i);
        let input = DesignInput {
            servo: Some(p.servo.clone()),
            battery: Some(p.battery.clone()),
            material: Some(p.material.clone()),
            ..DesignInput::default()
        };
        let d = resolve(&input, &catalog).unwrap();
        // The loop `modgen build` runs (build, checks, gait, verdict),
        // with the sweep's own options, without the fixes search.
        let opts = loop_options(p.gait_angle_deg, p.step_time_s, &opts);
        let _ = modgen::pipeline::run_loop(&d, &opts).unwrap();
    }
    let s = t.elapsed().as_secs_f64();
    println!(
        "baseline, each design alone, 2 cores: {n} designs in {s:.2} s = {:.2} designs/s",
        n as f64 / s
    );
}

fn main() {
    match std::env::var(ENV).as_deref() {
        Ok("1") => return sweep(1),
        Ok("2") => return sweep(2),
        Ok("baseline") => return one_by_one(12),
        _ => {}
    }
    let me = std::env::current_exe().unwrap();
    for (mode, cpus) in [("1", "0"), ("2", "0,1"), ("baseline", "0,1")] {
        let status = Command::new("taskset")
            .args(["-c", cpus])
            .arg(&me)
            .env(ENV, mode)
            .status()
            .expect("taskset (util-linux) runs the pinned child");
        assert!(status.success());
    }
}
