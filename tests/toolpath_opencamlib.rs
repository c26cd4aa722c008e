//! Drop-cutter heights against opencamlib's on a reference mold piece (the
//! reference's `stage1_casing_1_bottom` in its machining frame), flat and
//! ball cutters, its whole stock on a 0.5 mm grid.

mod common;
use modgen::toolpath::drop_cutter::DropCutter;
use modgen::toolpath::CutterShape;
use std::fmt::Write;

#[test]
fn heights_match_opencamlib() {
    let piece = common::reference_mold_setups()
        .1
        .into_iter()
        .find(|p| p.name == "stage1_casing_1_bottom")
        .expect("the reference has a casing 1 bottom piece");
    // opencamlib's STL reader keeps single-precision coordinates: on the
    // piece as built, its ball heights differ from a brute-force exact
    // evaluation by up to 2.8e-5 mm where ours agree to 1e-8, and on the
    // single-precision piece it agrees with that evaluation. Both run on
    // the piece rounded to f32, so the comparison is of the algorithms.
    let mesh = modgen::geometry::Mesh::new(
        piece
            .mesh
            .vertices
            .iter()
            .map(|p| p.map(|v| v as f32 as f64))
            .collect(),
        piece.mesh.triangles.clone(),
    );
    let (lo, hi) = (piece.stock_min, piece.stock_max);
    let (nx, ny) = (
        ((hi[0] - lo[0]) / 0.5) as usize,
        ((hi[1] - lo[1]) / 0.5) as usize,
    );
    let dir = std::env::temp_dir().join(format!("modgen-ocl-{}", std::process::id()));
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
    for (shape, name) in [(CutterShape::Flat, "flat"), (CutterShape::Ball, "ball")] {
        let dc = DropCutter::new(&mesh, shape, 3.175);
        let mut pts = String::new();
        for j in 0..=ny {
            for i in 0..=nx {
                let (x, y) = (lo[0] + i as f64 * 0.5, lo[1] + j as f64 * 0.5);
                let _ = writeln!(pts, "{x} {y} {:.9}", dc.tip_z(x, y).unwrap());
            }
        }
        let ours = dir.join(format!("{name}.txt"));
        std::fs::write(&ours, pts).unwrap();
        let out = std::process::Command::new("python3")
            .arg(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/tests/validators/opencamlib_drop_cutter.py"
            ))
            .arg(&stl)
            .arg(name)
            .arg("6.35")
            .arg(&ours)
            .output()
            .expect("python3 runs");
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(out.status.success(), "{name}: {text}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
