//! The firmware hand-off on the reference module: the servo table is the
//! optimised gait taken through the inverse linkage and the servo's pulse
//! map, it round-trips within the deadband, its header is C that a C
//! compiler accepts and holds exactly the CSV's numbers, and the memory
//! verdict follows the board's program memory.

mod common;

use common::{require_tool, scratch};
mod firmware_common;

use firmware_common::reference;
use modgen::firmware::{hand_off, joint_deg_for_servo, HandOff, SERVO_FRAME_S};
use modgen::parts::JointAxis;
use std::process::Command;

fn reference_hand_off(tick_s: f64) -> HandOff {
    let (out, gait) = reference();
    hand_off(out, gait, tick_s).unwrap()
}

#[test]
fn the_table_holds_the_optimised_trajectories_at_the_optimisers_own_samples() {
    let (_, gait) = reference();
    let h = reference_hand_off(SERVO_FRAME_S);
    // t_s = 1 s: 50 ticks of 20 ms per step, the optimiser's 21 samples
    // every 50 ms; every 0.1 s both grids meet.
    assert_eq!(h.cycle.ticks_per_step, 50);
    for (s, step) in gait.steps.iter().enumerate() {
        let r = &step.result;
        for sample in (0..r.time_s.len() - 1).step_by(2) {
            let tick = s * 50 + sample * 5 / 2;
            for (local, &g) in r.global_joints.iter().enumerate() {
                let got = h.cycle.theta_rad[g - 1][tick];
                let want = r.theta_rad[local][sample];
                assert!(
                    (got - want).abs() < 1e-9,
                    "step {} sample {sample} joint {g}: {got} vs {want}",
                    r.step
                );
            }
        }
    }
}

#[test]
fn pulses_back_through_the_servo_map_and_the_linkage_give_the_joint_angles_within_the_deadband() {
    let (out, _) = reference();
    let h = reference_hand_off(SERVO_FRAME_S);
    let checks = out.checks.as_ref().unwrap();
    let pitch = checks.linkage_map(JointAxis::Pitch).unwrap();
    let yaw = checks.linkage_map(JointAxis::Yaw).unwrap();
    let p = h.table.pulse;
    assert!(!p.assumed, "the HS-55's pulse data is in the catalog");
    assert_eq!(p.us_per_deg, 10.0, "±400 µs for ±40°");
    let search = out.usable_range_deg(JointAxis::Pitch) + 5.0;
    let mut worst = 0.0f64;
    for m in &h.table.modules {
        assert_eq!(m.clamped_ticks, 0, "module {}", m.module);
        assert_eq!(m.pitch_us.len(), h.table.ticks);
        for (tick, (&us, &want_deg)) in m.pitch_us.iter().zip(&m.pitch_joint_deg).enumerate() {
            // The commanded angle is the cycle's angle of this module's joint.
            let theta = h.cycle.theta_rad[m.gait_joint - 1][tick];
            assert_eq!(want_deg, theta.to_degrees());
            let back = joint_deg_for_servo(pitch, p.servo_deg(us as f64), search)
                .unwrap_or_else(|| panic!("module {} tick {tick}: {us} µs unreachable", m.module));
            // The joint angle one deadband of pulse spans at this pose.
            let ratio = pitch.ratio(want_deg).unwrap().abs();
            let deadband_deg = p.deadband_us / p.us_per_deg / ratio;
            let err = (back - want_deg).abs();
            worst = worst.max(err / deadband_deg);
            assert!(
                err <= deadband_deg,
                "module {} tick {tick}: {back} vs {want_deg} deg (deadband {deadband_deg} deg)",
                m.module
            );
        }
        // Yaw is held at zero: its pulse commands the joint's neutral.
        let back = joint_deg_for_servo(yaw, p.servo_deg(m.yaw_us as f64), 10.0).unwrap();
        let ratio = yaw.ratio(0.0).unwrap().abs();
        assert!(
            back.abs() <= p.deadband_us / p.us_per_deg / ratio,
            "yaw {back}"
        );
    }
    // Rounding to whole microseconds is far inside the deadband.
    assert!(worst < 0.1, "worst error {worst} deadbands");
    // The pitch servo really moves (not a table of neutral pulses): the
    // gait angle of 45° needs more than ±20° of servo at ratio > 0.6.
    let all: Vec<u16> = h
        .table
        .modules
        .iter()
        .flat_map(|m| m.pitch_us.clone())
        .collect();
    let span = all.iter().max().unwrap() - all.iter().min().unwrap();
    assert!(span > 300, "pulse span {span} µs");
}

#[test]
fn the_travelling_wave_reaches_the_tail_first_and_the_head_last() {
    let h = reference_hand_off(SERVO_FRAME_S);
    let arrivals: Vec<usize> = h
        .table
        .modules
        .iter()
        .map(|m| m.wave_arrival_tick)
        .collect();
    // Step 1 lifts the three tail links (modules 1-3 at once), then one
    // more module per step.
    assert_eq!(arrivals[..3], [0, 0, 0]);
    for (k, &arrival) in arrivals.iter().enumerate().skip(3) {
        assert_eq!(
            arrival,
            (k - 2) * h.cycle.ticks_per_step,
            "module {}",
            k + 1
        );
    }
}

#[test]
fn the_header_compiles_and_holds_the_csvs_numbers() {
    require_tool("cc");
    let h = reference_hand_off(SERVO_FRAME_S);
    let dir = scratch("firmware_header");
    let files = modgen::export::gait_files(&h).unwrap();
    let written = modgen::export::write_atomically(&dir, &files).unwrap();
    assert_eq!(written.len(), 5);
    let fw = dir.join("reports/firmware");
    let csv = std::fs::read_to_string(fw.join("servo_table.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), h.table.ticks);
    let main = fw.join("print_table.c");
    std::fs::write(
        &main,
        "#include <stdio.h>\n#include \"gait_table.h\"\nint main(void) {\n  unsigned i;\n  printf(\"%u %u\\n\", (unsigned)MODGEN_YAW_US, (unsigned)MODGEN_WAVE_ARRIVAL_TICK);\n  for (i = 0; i < MODGEN_TICKS; i++) printf(\"%u\\n\", (unsigned)modgen_pitch_us[i]);\n  return 0;\n}\n",
    )
    .unwrap();
    for m in &h.table.modules {
        let define = format!("-DMODGEN_MODULE={}", m.module);
        let syntax = Command::new("cc")
            .args([
                "-std=c99",
                "-pedantic",
                "-Wall",
                "-Wextra",
                "-Werror",
                "-fsyntax-only",
            ])
            .arg(&define)
            .arg(fw.join("gait_table.h"))
            .output()
            .unwrap();
        assert!(
            syntax.status.success(),
            "module {}: {}",
            m.module,
            String::from_utf8_lossy(&syntax.stderr)
        );
        let exe = fw.join(format!("print_{}", m.module));
        let built = Command::new("cc")
            .args(["-std=c99", "-Wall", "-Werror", "-o"])
            .arg(&exe)
            .arg(&define)
            .arg(&main)
            .output()
            .unwrap();
        assert!(
            built.status.success(),
            "{}",
            String::from_utf8_lossy(&built.stderr)
        );
        let printed = String::from_utf8(Command::new(&exe).output().unwrap().stdout).unwrap();
        let mut lines = printed.lines();
        assert_eq!(
            lines.next().unwrap(),
            format!("{} {}", m.yaw_us, m.wave_arrival_tick)
        );
        let col = 2 * m.module; // tick, time_s, then pitch_k, yaw_k pairs
        for (tick, line) in lines.enumerate() {
            assert_eq!(line, rows[tick][col], "module {} tick {tick}", m.module);
            assert_eq!(rows[tick][col + 1], m.yaw_us.to_string());
        }
    }
    // Without a module number the header refuses to compile.
    let bare = Command::new("cc")
        .args(["-std=c99", "-fsyntax-only"])
        .arg(fw.join("gait_table.h"))
        .output()
        .unwrap();
    assert!(!bare.status.success());
    assert!(String::from_utf8_lossy(&bare.stderr).contains("MODGEN_MODULE"));
}

#[test]
fn the_memory_verdict_follows_the_boards_program_memory() {
    let (out, _) = reference();
    let board = &out.design.board;
    assert_eq!(
        board.program_memory_words,
        Some(1024),
        "PIC12F629 data sheet"
    );
    let code = board.firmware_code_words.unwrap();
    // 20 ms ticks: 6 steps × 50 ticks, two RETLW words per 16-bit pulse.
    let at_20ms = reference_hand_off(0.02).table.memory;
    assert_eq!(at_20ms.table_words, 2 * 300);
    assert_eq!(at_20ms.available_words, Some(1024 - code));
    assert_eq!(at_20ms.fits, Some(600 <= 1024 - code));
    // Twice the tick rate doubles the table past what the PIC holds.
    let at_10ms = reference_hand_off(0.01).table.memory;
    assert_eq!(at_10ms.table_words, 2 * 600);
    assert_eq!(at_10ms.fits, Some(false));
}

#[test]
fn the_hand_off_files_are_byte_identical_run_to_run() {
    let a = modgen::export::gait_files(&reference_hand_off(SERVO_FRAME_S)).unwrap();
    let b = modgen::export::gait_files(&reference_hand_off(SERVO_FRAME_S)).unwrap();
    assert_eq!(a, b);
}

#[test]
fn a_gait_that_does_not_match_the_modules_is_refused_with_the_field_named() {
    let (out, gait) = reference();
    let mut fewer = out.clone();
    fewer.design.modules -= 1;
    let e = hand_off(&fewer, gait, SERVO_FRAME_S)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("links = 7") && e.contains("modules + 1 (6)"),
        "{e}"
    );
    let e = hand_off(out, gait, 0.9).unwrap_err().to_string();
    assert!(
        e.starts_with("tick = 0.9 s") && e.contains("half the step time"),
        "{e}"
    );
}
