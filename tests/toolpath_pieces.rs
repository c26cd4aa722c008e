//! Toolpaths of the reference's mold pieces (every setup of every milled
//! piece) and of the closed-form pocket block: each program simulated on a
//! height-field stock cuts no deeper than the target and leaves no more
//! than the scallop where the cutters reach; a shifted program gouges.

mod common;
use common::{reference_mold_setups, rs274};
use modgen::catalog::load_builtin;
use modgen::toolpath::height_grid::HeightGrid;
use modgen::toolpath::reference::pocket_block;
use modgen::toolpath::verify::{compare, simulate_program};
use modgen::toolpath::{plan_pieces, PieceToMachine, ToolpathOptions};

fn reference_pieces() -> Vec<PieceToMachine> {
    let mut pieces = vec![pocket_block().unwrap()];
    pieces.extend(reference_mold_setups().1);
    pieces
}

#[test]
fn every_milled_piece_gets_a_program_for_each_setup() {
    let (set, setups) = reference_mold_setups();
    for (_, p) in set.pieces() {
        let programs: Vec<&PieceToMachine> = setups
            .iter()
            .filter(|s| s.mold_piece == p.file_stem)
            .collect();
        let want = p.machining_side.iter().count() + p.further_setups.len();
        assert_eq!(programs.len(), want, "{}", p.file_stem);
        // A further setup forms only what no earlier setup sees, and each
        // forms something.
        for s in programs.iter().skip(1) {
            let faces = s
                .cut_faces
                .as_ref()
                .expect("a further setup names its faces");
            assert!(faces.iter().any(|&f| f), "{}", s.name);
        }
    }
    // The halves whose pin seats and slots run under the parting face
    // are cut again from a side.
    let halves_with_two = set
        .pieces()
        .filter(|(_, p)| !p.further_setups.is_empty())
        .count();
    assert!(halves_with_two >= 1, "no piece needed a second setup");
}

#[test]
fn reference_programs_neither_gouge_nor_leave_more_than_the_scallop() {
    let cat = load_builtin().unwrap();
    let set = plan_pieces(&reference_pieces(), &cat, &ToolpathOptions::default()).unwrap();
    for p in &set.pieces {
        let v = &p.verification;
        eprintln!(
            "{}: depth {:.2} time {:.0} s ops {:?}\n  {v:?}",
            p.piece,
            p.cavity_depth_mm,
            p.machining_time_s,
            p.operations
                .iter()
                .map(|o| (
                    o.operation,
                    o.cutter.clone(),
                    o.path_length_mm.round(),
                    o.time_s.round()
                ))
                .collect::<Vec<_>>()
        );
        assert!(v.max_gouge_mm < 0.003, "{}: gouge {v:?}", p.piece);
        assert!(
            v.max_leftover_mm <= v.leftover_limit_mm,
            "{}: leftover {v:?}",
            p.piece
        );
        assert!(v.removed_mm3 > 0.0);
        // LinuxCNC's interpreter accepts the program, and the time from its
        // canonical moves (feeds it sets, rapids at the table's rate, its
        // tool changes) is the estimate.
        let canon = rs274(&p.program, &p.tool_table)
            .unwrap_or_else(|e| panic!("{}: rs274 rejected the program: {e}", p.piece));
        let m = &cat.machining["tooling-board-md"];
        let t = canonical_time_s(&canon, m.rapid_mm_per_min, m.tool_change_s);
        assert!(
            (t - p.machining_time_s).abs() < 0.2 + 1e-4 * t,
            "{}: rs274 {t} s vs estimate {} s",
            p.piece,
            p.machining_time_s
        );
        assert_eq!(v.rapid_collisions, 0, "{}", p.piece);
    }
}

#[test]
fn a_shifted_program_is_caught_as_a_gouge() {
    let cat = load_builtin().unwrap();
    let piece = pocket_block().unwrap();
    let set = plan_pieces(
        std::slice::from_ref(&piece),
        &cat,
        &ToolpathOptions::default(),
    )
    .unwrap();
    let p = &set.pieces[0];
    // Shift every X word by 0.1 mm: the finishing passes run into the
    // pocket's x walls.
    let shifted: String = p
        .program
        .lines()
        .map(|l| {
            l.split_whitespace()
                .map(|w| match w.strip_prefix('X') {
                    Some(v) if !l.starts_with('(') => {
                        format!("X{:.4}", v.parse::<f64>().unwrap() + 0.1)
                    }
                    _ => w.to_string(),
                })
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect::<Vec<_>>()
        .join("\n");
    let mesh = piece
        .mesh
        .translated(nalgebra::Vector3::new(0.0, 0.0, -20.0));
    let grid = HeightGrid::level([0.0, 0.0], [60.0, 40.0], 0.2, 0.0);
    let target = grid.top_of(&mesh, -20.0);
    let none = vec![false; target.z.len()];
    let start = [0.0, 0.0, 5.0];
    let (sim, log) = simulate_program(&p.program, &p.tools, &target, 0.0, start).unwrap();
    let ok = compare(&sim, &target, &target, &mesh, &none, 1.0, 0.0, &log);
    let (sim, log) = simulate_program(&shifted, &p.tools, &target, 0.0, start).unwrap();
    let bad = compare(&sim, &target, &target, &mesh, &none, 1.0, 0.0, &log);
    assert!(ok.max_gouge_mm < 0.003, "{ok:?}");
    assert!(bad.max_gouge_mm > 0.05, "{bad:?}");
}

/// Machining time from rs274's canonical moves, s.
fn canonical_time_s(canon: &str, rapid_mm_per_min: f64, tool_change_s: f64) -> f64 {
    let (mut pos, mut feed, mut t) = ([0.0f64; 3], 0.0f64, 0.0f64);
    for line in canon.lines() {
        let Some(call) = line.split_whitespace().nth(2) else {
            continue;
        };
        let args = |c: &str| -> Vec<f64> {
            let inner = &line[line.find(c).unwrap() + c.len() + 1..line.rfind(')').unwrap()];
            inner
                .split(',')
                .filter_map(|a| a.trim().parse().ok())
                .collect()
        };
        if call.starts_with("SET_FEED_RATE(") {
            feed = args("SET_FEED_RATE")[0];
        } else if call.starts_with("CHANGE_TOOL(") {
            t += tool_change_s;
        } else if call.starts_with("STRAIGHT_FEED(") || call.starts_with("STRAIGHT_TRAVERSE(") {
            let rapid = call.starts_with("STRAIGHT_TRAVERSE(");
            let a = args(if rapid {
                "STRAIGHT_TRAVERSE"
            } else {
                "STRAIGHT_FEED"
            });
            let d = ((a[0] - pos[0]).powi(2) + (a[1] - pos[1]).powi(2) + (a[2] - pos[2]).powi(2))
                .sqrt();
            t += 60.0 * d / if rapid { rapid_mm_per_min } else { feed };
            pos = [a[0], a[1], a[2]];
        }
    }
    t
}

#[test]
fn rs274_rejects_a_broken_program() {
    let cat = load_builtin().unwrap();
    let piece = pocket_block().unwrap();
    let set = plan_pieces(
        std::slice::from_ref(&piece),
        &cat,
        &ToolpathOptions::default(),
    )
    .unwrap();
    let p = &set.pieces[0];
    if let Err(e) = rs274(&p.program, &p.tool_table) {
        panic!("rs274 refused the planned program: {e}");
    }
    // The first feed move without its feed rate, and no program end.
    let broken = p
        .program
        .replacen(" F", " (no feed) X", 1)
        .replace("M2", "");
    assert!(
        rs274(&broken, &p.tool_table).is_err(),
        "rs274 accepted a program with no feed rate"
    );
}
