//! The stage-1 molds of the reference and two other servos: every piece a
//! closed solid (our check and admesh), the block's volume equal to its
//! pieces plus the cavity, the sprue on the cavity's top, the cores the
//! moldability check declares formed by pieces, and the drilled holes
//! listed as post-operations instead of molded.

use modgen::catalog::load_builtin;
use modgen::design::{resolve, DesignInput};
use modgen::geometry::check_solid;
use modgen::molds::solids::DRILLED_FACET_MM;
use modgen::molds::{build_molds, MoldOptions, MoldStage, PieceKind};
use modgen::parts::build_module;
use std::process::Command;

/// The resolved design of the built-in catalog with `servo`.
fn design_for(servo: &str) -> modgen::design::ResolvedDesign {
    resolve(
        &DesignInput {
            servo: Some(servo.into()),
            ..Default::default()
        },
        &load_builtin().unwrap(),
    )
    .unwrap()
}

fn molds_for(servo: &str) -> (modgen::molds::MoldSet, modgen::parts::ModuleParts) {
    let design = design_for(servo);
    let parts = build_module(&design).unwrap();
    let set = build_molds(&design, &parts, &MoldOptions::default()).unwrap();
    (set, parts)
}

/// The molds of a design, without their checks.
fn unchecked_molds(input: DesignInput) -> modgen::molds::MoldSet {
    let d = resolve(&input, &load_builtin().unwrap()).unwrap();
    let parts = build_module(&d).unwrap();
    let o = MoldOptions {
        run_checks: false,
        ..Default::default()
    };
    build_molds(&d, &parts, &o).unwrap()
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
            3,
            "{servo}: one stage-1 mold per casing half and the overmold"
        );
        for m in &set.molds {
            let pieces: f64 = m.pieces.iter().map(|p| p.volume_m3).sum();
            let miss_mm3 =
                (m.block_volume_m3 - pieces - m.casting_volume_m3 - m.insert_volume_m3).abs() * 1e9;
            assert!(
                miss_mm3 < 1e-3,
                "{servo} {}: block - pieces - cavity - inserts = {miss_mm3:e} mm3",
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
            if m.stage == MoldStage::Stage1 {
                assert!(
                    !m.post_operations.is_empty(),
                    "{servo} {}: drilled holes listed",
                    m.name
                );
            } else {
                stage2_holds_the_casings_and_casts_the_cross(servo, m);
            }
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
            c.name.starts_with("mold_tiling")
                || c.name.starts_with("mold_overlap")
                || c.name.starts_with("mold_undercuts_formed")
        }) {
            assert!(c.pass, "{servo}: {} = {} ({})", c.name, c.value, c.detail);
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The overmold holds both casings as inserts (clipped to its block) and
/// its cavity is the cross plus the sprue and vents: the openings' volume
/// is the rest, no more than their cylinders (polygons inside the circle;
/// a drilled opening's polygon is round its drill's circle, its corners at
/// most `DRILLED_FACET_MM` out, so its area at most (1 + 2 t / r) times
/// the circle's) and not far under.
fn stage2_holds_the_casings_and_casts_the_cross(servo: &str, m: &modgen::molds::Mold) {
    assert_eq!(m.inserts.len(), 2, "{servo}: both casings are inserts");
    assert!(m.insert_volume_m3 > 0.0, "{servo}");
    let openings: Vec<_> = std::iter::once(&m.sprue).chain(&m.vents).collect();
    let circles_mm3: f64 = openings
        .iter()
        .map(|o| std::f64::consts::PI * 0.25 * o.diameter_mm.powi(2) * o.length_mm)
        .sum();
    let most_mm3: f64 = openings
        .iter()
        .map(|o| {
            let circle = std::f64::consts::PI * 0.25 * o.diameter_mm.powi(2) * o.length_mm;
            match o.drill {
                Some(_) => circle * (1.0 + 2.0 * DRILLED_FACET_MM / (0.5 * o.diameter_mm)),
                None => circle,
            }
        })
        .sum();
    let extra_mm3 = (m.casting_volume_m3 - m.part_volume_m3) * 1e9;
    assert!(
        extra_mm3 <= most_mm3 * 1.0001 && extra_mm3 >= 0.9 * circles_mm3,
        "{servo}: cavity - cross = {extra_mm3} mm3, openings' cylinders {circles_mm3} mm3"
    );
    // The sprue enters the cross at its top.
    let top = m.formed_part.aabb().unwrap().max.z;
    assert!(
        (m.sprue.at_mm[2] - top).abs() < 1e-6,
        "{servo}: sprue at {:?}",
        m.sprue.at_mm
    );
    let sleeves = m
        .pieces
        .iter()
        .filter(|p| p.kind == PieceKind::Sleeve)
        .count();
    assert_eq!(sleeves, 4, "{servo}: a release sleeve in each bore");
}

#[test]
fn a_wider_margin_grows_the_block_and_not_the_cavity() {
    let build = |margin: f64| {
        unchecked_molds(DesignInput {
            mold_margin_mm: Some(margin),
            ..Default::default()
        })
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

#[test]
fn molds_command_writes_only_the_molds_and_rejects_bad_options_writing_nothing() {
    let dir = std::env::temp_dir().join(format!("modgen_molds_cli_{}", std::process::id()));
    let run = |args: &[&str], out: &std::path::Path| {
        Command::new(env!("CARGO_BIN_EXE_modgen"))
            .arg("molds")
            .args(args)
            .arg("--out")
            .arg(out)
            .output()
            .unwrap()
    };
    let good = dir.join("good");
    let out = run(&["--json"], &good);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let molds = doc["manifest"]["molds"].as_array().unwrap();
    assert_eq!(molds.len(), 3, "two stage-1 molds and the overmold");
    let pieces: usize = molds
        .iter()
        .map(|m| m["pieces"].as_array().unwrap().len())
        .sum();
    let written: Vec<_> = std::fs::read_dir(good.join("molds")).unwrap().collect();
    assert_eq!(
        written.len(),
        pieces + 1,
        "one STL per piece and the manifest"
    );
    assert!(!good.join("parts").exists() && !good.join("reports").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_thicker_wall_gives_bigger_casings_bigger_blocks_and_heavier_inserts() {
    let build = |wall: f64| {
        unchecked_molds(DesignInput {
            wall_mm: Some(wall),
            ..Default::default()
        })
    };
    let (thin, thick) = (build(3.2), build(4.0));
    for (a, b) in thin.molds.iter().zip(&thick.molds) {
        assert_eq!(a.name, b.name);
        assert!(b.block_volume_m3 > a.block_volume_m3, "{}: block", a.name);
        assert_eq!(
            a.pieces.iter().map(|p| &p.name).collect::<Vec<_>>(),
            b.pieces.iter().map(|p| &p.name).collect::<Vec<_>>(),
            "{}: the same pieces",
            a.name
        );
        if a.stage == MoldStage::Stage1 {
            assert!(b.part_volume_m3 > a.part_volume_m3, "{}: the part", a.name);
        } else {
            assert!(
                b.insert_volume_m3 > a.insert_volume_m3,
                "{}: the inserts",
                a.name
            );
        }
    }
}

/// Every piece, moved along its pull until it has passed the cast part
/// (a shim: out of its gap), meets neither the part, nor in stage 2 the
/// inserts, nor any piece still in place when it moves (the demolding
/// order of `Mold::demold_step`): the reference and the mg90s variant,
/// every mold. The overmold's top once could not lift while side_left was
/// in the joint (it held board under side_left's run-outs: a tongue below
/// the plane over casing 1's yaw bracket, under the run-out over its lug,
/// and the step-back slab by casing 2's body edge, under the pitch
/// bracket's run-out): no exception is allowed now.
#[test]
fn every_piece_demolds_along_its_pull() {
    for servo in ["hs55", "mg90s"] {
        let (set, _) = molds_for(servo);
        let demold: Vec<_> = set
            .checks
            .iter()
            .filter(|c| c.name.starts_with("mold_demold_"))
            .collect();
        let pieces = set.pieces().count();
        assert_eq!(demold.len(), pieces, "{servo}: one demold check per piece");
        for c in demold {
            assert!(
                c.pass,
                "{servo}: {} = {} mm2 ({})",
                c.name, c.value, c.detail
            );
        }
    }
}

/// A piece must clear the pieces still in place, not only the cast part:
/// with the release shims as they were (half a gap past the cross block's
/// faces along x), the ends of the tail shims lie under the bottom half's
/// board beyond the cross, so the bottom cannot leave the joint while the
/// shims are in it; the demold row says so and names them. With the
/// plan's shims (ending at the cross faces) it passes.
#[test]
fn the_bottom_cannot_leave_shims_that_reach_into_its_board() {
    let design = design_for("hs55");
    let mut parts = build_module(&design).unwrap();
    let bottom = |parts: &modgen::parts::ModuleParts| {
        build_molds(&design, parts, &MoldOptions::default())
            .unwrap()
            .checks
            .into_iter()
            .find(|c| c.name == "mold_demold_stage2_bottom")
            .expect("a demold row for the overmold's bottom")
    };
    let flush = bottom(&parts);
    assert!(flush.pass, "{} mm2: {}", flush.value, flush.detail);
    let past = 0.5 * design.joint_gap_mm;
    for s in &mut parts.overmold.shims {
        for r in &mut s.regions {
            if s.pull.x > 0.0 {
                r.max.x += past;
            } else {
                r.min.x -= past;
            }
        }
    }
    let long = bottom(&parts);
    assert!(!long.pass, "{}", long.detail);
    assert!(long.detail.contains("meets shim_"), "{}", long.detail);
}

/// Where a step of the parting surface passes a core pin or a bracket
/// pad's end closer than the cutter (casing 1's top half: the pitch pin
/// 0.36 mm inside the yaw bracket's step, the pad's end 0.5 mm inside its
/// own), where a side piece's run-out passes casing 2's rounded body
/// edge (the overmold's top: 0.008 mm), and where the yoke's run-out meets
/// casing 1's lug disc edge-on (the overmold's bottom: 0.012 mm), the half
/// keeps a wall the cutter can leave: its thinnest wall across the mill's
/// axis is at least the cutter's diameter, and the piece still leaves the
/// cast part, the inserts and the pieces still in place.
#[test]
fn steps_and_run_outs_leave_the_halves_walls_a_cutter_thick() {
    let design = design_for("hs55");
    let (set, _) = molds_for("hs55");
    for piece in ["stage1_casing_1_top", "stage2_top", "stage2_bottom"] {
        let row = |kind: &str| {
            set.checks
                .iter()
                .find(|c| c.name == format!("mold_{kind}_{piece}"))
                .unwrap_or_else(|| panic!("no mold_{kind}_{piece} row"))
        };
        let wall = row("wall");
        assert!(
            wall.pass && wall.value >= design.cutter_diameter_mm,
            "{piece}: thinnest wall {} mm, cutter {} mm ({})",
            wall.value,
            design.cutter_diameter_mm,
            wall.detail
        );
        // The steps and run-outs leave the cast part, the inserts and the
        // pieces still in place free.
        let demold = row("demold");
        for solid in ["the cast part (", "casing_1 (", "casing_2 ("] {
            assert!(!demold.detail.contains(solid), "{piece}: {}", demold.detail);
        }
        assert!(demold.pass, "{piece}: {}", demold.detail);
    }
}
