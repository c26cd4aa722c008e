//! The molds stage of the reference module (a bench binary, release mode):
//! both stage-1 molds built alone, and with their checks, median of 7 runs
//! each. The target: all pieces well under a second.
//!
//! `cargo bench --bench molds`

use modgen::catalog::load_builtin;
use modgen::design::{resolve, DesignInput};
use modgen::molds::{build_molds, MoldOptions};
use std::time::Instant;

fn median_s(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[runs / 2]
}

fn main() {
    let design = resolve(&DesignInput::default(), &load_builtin().unwrap()).unwrap();
    let parts = modgen::parts::build_module(&design).unwrap();
    for run_checks in [false, true] {
        let opts = MoldOptions {
            run_checks,
            ..Default::default()
        };
        let mut pieces = 0;
        let s = median_s(7, || {
            let set = build_molds(&design, &parts, &opts).unwrap();
            pieces = set.pieces().count();
        });
        let what = if run_checks {
            "pieces and checks"
        } else {
            "pieces alone"
        };
        println!(
            "molds (reference, {pieces} pieces): {what}: {:.3} s median of 7",
            s
        );
    }
}
