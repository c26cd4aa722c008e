//! The toolpath stage: planning, writing and verifying the programs of
//! every setup of the reference's milled mold pieces at the default grid,
//! and drop-cutter throughput beside opencamlib's BatchDropCutter on the
//! same mesh, cutter and grid (the reference's `stage1_casing_1_bottom`
//! piece in its machining frame, a 6.35 mm ball, its stock at 0.5 mm),
//! opencamlib measured in the same run by `benches/opencamlib_drop_cutter.py`
//! (skipped with a note when python3 or opencamlib is missing). A boolean
//! is the same-run baseline for noisy machines.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use modgen::catalog::load_builtin;
use modgen::geometry::{cuboid, cylinder_between, difference, Axis, Mesh};
use modgen::toolpath::drop_cutter::DropCutter;
use modgen::toolpath::{plan_pieces, CutterShape, PieceToMachine, ToolpathOptions};
use nalgebra::Point3;
use rayon::prelude::*;
use std::fmt::Write;
use std::hint::black_box;
use std::time::Duration;

/// Grid step of the throughput comparison, mm.
const STEP_MM: f64 = 0.5;
const BALL_DIAMETER_MM: f64 = 6.35;

/// Every setup of every milled mold piece of the reference design.
fn reference_pieces() -> Vec<PieceToMachine> {
    modgen::toolpath::reference::reference_mold_setups()
        .unwrap()
        .1
}

/// The throughput piece in its work frame (stock corner at the origin,
/// top at z = 0) and its grid's size.
fn throughput_piece() -> (Mesh, usize, usize) {
    let p = reference_pieces()
        .into_iter()
        .find(|p| p.name == "stage1_casing_1_bottom")
        .expect("the reference has a casing 1 bottom piece");
    let (lo, hi) = (p.stock_min, p.stock_max);
    let mesh = p
        .mesh
        .translated(nalgebra::Vector3::new(-lo[0], -lo[1], -hi[2]));
    let nx = ((hi[0] - lo[0]) / STEP_MM) as usize + 1;
    let ny = ((hi[1] - lo[1]) / STEP_MM) as usize + 1;
    (mesh, nx, ny)
}

fn grid_points(nx: usize, ny: usize) -> Vec<(f64, f64)> {
    (0..ny)
        .flat_map(|j| (0..nx).map(move |i| (i as f64 * STEP_MM, j as f64 * STEP_MM)))
        .collect()
}

fn planning(c: &mut Criterion) {
    let cat = load_builtin().unwrap();
    let pieces = reference_pieces();
    let opts = ToolpathOptions::default();
    let plate = cuboid(Point3::new(0.0, 0.0, 0.0), Point3::new(40.0, 30.0, 8.0)).unwrap();
    let hole = cylinder_between(Axis::Z, Point3::new(12.0, 15.0, 0.0), 5.0, -1.0, 9.0).unwrap();
    let mut g = c.benchmark_group("toolpath");
    g.sample_size(10).warm_up_time(Duration::from_millis(500));
    g.bench_function("baseline: box minus cylinder", |b| {
        b.iter(|| difference(black_box(&plate), black_box(&hole)).unwrap())
    });
    g.bench_function(
        format!("plan + verify all {} reference setups", pieces.len()),
        |b| b.iter(|| plan_pieces(black_box(&pieces), &cat, &opts).unwrap()),
    );
    g.finish();
}

fn drop_cutter(c: &mut Criterion) {
    let (mesh, nx, ny) = throughput_piece();
    let dc = DropCutter::new(&mesh, CutterShape::Ball, 0.5 * BALL_DIAMETER_MM);
    let pts = grid_points(nx, ny);
    let n = pts.len();
    let mut g = c.benchmark_group("drop-cutter");
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function(
        format!("ball 6.35 mm, casing 1 bottom, {n} points, one thread"),
        |b| {
            b.iter(|| {
                pts.iter()
                    .map(|&(x, y)| dc.tip_z(x, y).unwrap_or(f64::NAN))
                    .sum::<f64>()
            })
        },
    );
    g.bench_function(
        format!("ball 6.35 mm, casing 1 bottom, {n} points, all cores"),
        |b| {
            b.iter(|| {
                pts.par_iter()
                    .map(|&(x, y)| dc.tip_z(x, y).unwrap_or(f64::NAN))
                    .collect::<Vec<f64>>()
            })
        },
    );
    g.finish();
    c.bench_function("drop-cutter: prepare the mesh (bucket index)", |b| {
        b.iter(|| DropCutter::new(black_box(&mesh), CutterShape::Ball, 3.175))
    });
    opencamlib_peer(&mesh, nx, ny);
}

/// Runs opencamlib on the same mesh, cutter and grid and prints its rate.
fn opencamlib_peer(mesh: &Mesh, nx: usize, ny: usize) {
    let dir = std::env::temp_dir().join(format!("modgen-bench-ocl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let stl = dir.join("piece.stl");
    let mut s = String::from("solid piece\n");
    for [a, b, c] in mesh.triangles_points() {
        let _ = writeln!(s, "facet normal 0 0 0\nouter loop");
        for p in [a, b, c] {
            let _ = writeln!(s, "vertex {:.9} {:.9} {:.9}", p.x, p.y, p.z);
        }
        let _ = writeln!(s, "endloop\nendfacet");
    }
    s.push_str("endsolid piece\n");
    std::fs::write(&stl, s).unwrap();
    let step = STEP_MM;
    let out = std::process::Command::new("python3")
        .arg(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/benches/opencamlib_drop_cutter.py"
        ))
        .arg(&stl)
        .arg(BALL_DIAMETER_MM.to_string())
        .args([nx.to_string(), ny.to_string(), step.to_string()])
        .arg("20")
        .output();
    match out {
        Ok(o) if o.status.success() => print!("{}", String::from_utf8_lossy(&o.stdout)),
        Ok(o) => println!(
            "opencamlib peer not measured: {}",
            String::from_utf8_lossy(&o.stderr).trim()
        ),
        Err(e) => println!("opencamlib peer not measured: python3: {e}"),
    }
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, drop_cutter, planning);
criterion_main!(benches);
