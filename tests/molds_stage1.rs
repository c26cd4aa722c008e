//! The stage-1 molds of the reference and two other servos: every piece a
//! closed solid (our check and admesh), the block's volume equal to its
//! pieces plus the cavity, the sprue on the cavity's top, the cores the
//! moldability check declares formed by pieces, and the drilled holes
//! listed as post-operations instead of molded.

use modgen::catalog::load_builtin;
use modgen::design::{resolve, DesignInput};
use modgen::geometry::check_solid;
use modgen::molds::{build_molds, MoldOptions, PieceKind};
use modgen::parts::build_module;
use std::process::Command;

fn molds_for(servo: &str) -> (modgen::molds::MoldSet, modgen::parts::ModuleParts) {
    let design = resolve(
        &DesignInput {
            servo: Some(servo.into()),
            ..Default::default()
        },
        &load_builtin().unwrap(),
    )
    .unwrap();
    let parts = build_module(&design).unwrap();
    let set = build_molds(&design, &parts, &MoldOptions::default()).unwrap();
    (set, parts)
}

fn admesh_accepts(path: &std::path::Path) -> bool {
    let Ok(out) = Command::new("admesh").arg(path).output() else {
        panic!("admesh is not installed (bash .ci/setup installs it)");
    };
    let text = String::from_utf8_lossy(&out.stdout);
    let number = |key: &str| -> i64 {
        text.lines()
            .find(|l| l.trim_start().starts_with(key))
            .and_then(|l| l.split(':').nth(1))
            .and_then(|v| v.split_whitespace().next().map(str::to_string))
            .and_then(|v| v.parse().ok())
            .unwrap_or(-1)
    };
    out.status.success()
        && number("Number of parts") == 1
        && number("Edges fixed") == 0
        && number("Facets removed") == 0
        && number("Backwards edges") == 0
}

#[test]
fn every_piece_is_closed_and_the_pieces_and_cavity_tile_the_block() {
    let dir = std::env::temp_dir().join(format!("modgen_molds_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for servo in ["hs55", "sg90", "mg90s"] {
        let (set, _) = molds_for(servo);
        assert_eq!(
            set.molds.len(),
            2,
            "{servo}: one stage-1 mold per casing half"
        );
        for m in &set.molds {
            let pieces: f64 = m.pieces.iter().map(|p| p.volume_m3).sum();
            let miss_mm3 = (m.block_volume_m3 - pieces - m.casting_volume_m3).abs() * 1e9;
            assert!(
                miss_mm3 < 1e-3,
                "{servo} {}: block - pieces - cavity = {miss_mm3:e} mm3",
                m.name
            );
            // The cavity holds the part plus its openings, nothing else.
            assert!(m.casting_volume_m3 > m.part_volume_m3, "{servo} {}", m.name);
            let sprue_top = m.sprue.at_mm[2] + m.sprue.length_mm;
            assert!(
                (sprue_top - m.block_max_mm[2]).abs() < 1e-6,
                "{servo} {}: sprue reaches the block top",
                m.name
            );
            assert!(
                m.pieces.iter().any(|p| p.kind == PieceKind::Core),
                "{servo} {}",
                m.name
            );
            assert!(
                !m.post_operations.is_empty(),
                "{servo} {}: drilled holes listed",
                m.name
            );
            for p in &m.pieces {
                check_solid(&p.file_stem, &p.mesh).unwrap_or_else(|e| panic!("{servo}: {e}"));
                let path = dir.join(format!("{servo}_{}.stl", p.file_stem));
                std::fs::write(&path, modgen::export::stl_bytes(&p.mesh)).unwrap();
                assert!(
                    admesh_accepts(&path),
                    "{servo}: admesh rejects {}",
                    p.file_stem
                );
            }
        }
        for c in set.checks.iter().filter(|c| {
            c.name.starts_with("mold_tiling") || c.name.starts_with("mold_undercuts_formed")
        }) {
            assert!(c.pass, "{servo}: {} = {} ({})", c.name, c.value, c.detail);
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_wider_margin_grows_the_block_and_not_the_cavity() {
    let catalog = load_builtin().unwrap();
    let build = |margin: f64| {
        let d = resolve(
            &DesignInput {
                mold_margin_mm: Some(margin),
                ..Default::default()
            },
            &catalog,
        )
        .unwrap();
        let parts = build_module(&d).unwrap();
        let o = MoldOptions {
            run_checks: false,
            ..Default::default()
        };
        build_molds(&d, &parts, &o).unwrap()
    };
    let (a, b) = (build(15.0), build(20.0));
    for (ma, mb) in a.molds.iter().zip(&b.molds) {
        for i in 0..3 {
            let (wa, wb) = (
                ma.block_max_mm[i] - ma.block_min_mm[i],
                mb.block_max_mm[i] - mb.block_min_mm[i],
            );
            // The margin is stated as cast, both sides: 2 x 5 mm more.
            assert!(
                (wb - wa - 10.0).abs() < 1e-6,
                "{} axis {i}: {wa} -> {wb}",
                ma.name
            );
        }
        assert!(
            (ma.part_volume_m3 - mb.part_volume_m3).abs() < 1e-15,
            "{}",
            ma.name
        );
    }
}
