//! RS-274 programs: writing an operation list as G-code, the tool table it
//! ships with, and reading a program of this dialect back into moves (for
//! the stock simulation, which so checks the program actually written).
//!
//! Dialect: millimetres (G21), absolute (G90), XY plane (G17), no cutter
//! compensation (G40), feed per minute (G94), work offset G54 at the
//! stock's top corner (x, y minimum, z top: cutting heights are negative).
//! Every move line starts with its G0/G1; feed words appear when the feed
//! changes; coordinates have 4 decimals (0.1 µm).

use super::cutter::Tool;
use super::path::{Move, Operation};
use super::simulate::Segment;
use super::ToolpathError;
use std::fmt::Write;

/// Header facts of one program.
#[derive(Debug, Clone)]
pub struct ProgramHeader<'a> {
    /// Piece name.
    pub piece: &'a str,
    /// Which setup of which mold piece, and the face up, e.g. `setup 2 of
    /// stage1_casing_1_top, its +y face towards the spindle`.
    pub setup: &'a str,
    /// Stock size x, y, z, mm.
    pub stock_mm: [f64; 3],
    /// Rapid height above the stock top (work z = 0), mm.
    pub safe_z: f64,
}

/// `v` to 0.1 µm, as the program writes every number: rounded once to an
/// integer count of 1e-4 mm and printed from it (the exact decimal
/// formatter of `{:.4}` took a tenth of the toolpath stage), so "-0.0000"
/// cannot occur and equal inputs print equally.
fn num(v: f64) -> String {
    let mut s = String::new();
    put_num(&mut s, v);
    s
}

/// Appends [`num`]`(v)` to `out` (no string of its own: a program writes
/// millions).
fn put_num(out: &mut String, v: f64) {
    // 1e-4 mm steps fit an i64 far beyond any machine's travel.
    if !v.is_finite() || v.abs() > 1e12 {
        let _ = write!(out, "{v}");
        return;
    }
    let steps = (v * 1e4).round() as i64;
    if steps < 0 {
        out.push('-');
    }
    // The digits by hand: `write!` with its formatter machinery was a
    // twentieth of the toolpath stage.
    let a = steps.unsigned_abs();
    let mut digits = [0u8; 24];
    let mut rest = a;
    for d in &mut digits[..4] {
        *d = b'0' + (rest % 10) as u8;
        rest /= 10;
    }
    digits[4] = b'.';
    let mut n = 5;
    loop {
        digits[n] = b'0' + (rest % 10) as u8;
        rest /= 10;
        n += 1;
        if rest == 0 {
            break;
        }
    }
    out.extend(digits[..n].iter().rev().map(|&d| d as char));
}

/// The program text for `ops`, in the order given: [`write_header`],
/// [`write_operations`] and [`write_footer`].
pub fn write_program(h: &ProgramHeader, ops: &[Operation]) -> String {
    let mut g = write_header(h, ops);
    write_operations(&mut g, ops, 1, None, h.safe_z);
    write_footer(&mut g, h);
    g
}

/// The program's start: its name, setup and stock, the tools `ops` use
/// (each once, in the order first used), the modal settings and the
/// rapid to the safe height.
pub fn write_header<'a>(h: &ProgramHeader, ops: impl IntoIterator<Item = &'a Operation>) -> String {
    let mut g = String::new();
    let _ = writeln!(g, "%");
    let _ = writeln!(g, "(modgen mold toolpath: {})", h.piece);
    let _ = writeln!(g, "({})", h.setup);
    let _ = writeln!(
        g,
        "(stock {} x {} x {} mm; work zero G54 at the stock's x/y minimum corner, top face)",
        num(h.stock_mm[0]),
        num(h.stock_mm[1]),
        num(h.stock_mm[2])
    );
    let mut listed = Vec::new();
    for op in ops {
        let t = &op.tool;
        if listed.contains(&t.number) {
            continue;
        }
        listed.push(t.number);
        let kind = match t.shape {
            super::cutter::CutterShape::Drill => "twist drill, 118 deg point".to_string(),
            s => format!("{s:?} end"),
        };
        let _ = writeln!(
            g,
            "(T{} {}: {kind}, diameter {} mm, reach {} mm)",
            t.number,
            t.name,
            num(2.0 * t.radius_mm),
            num(t.reach_mm)
        );
    }
    let _ = writeln!(g, "G17 G21 G40 G49 G54 G80 G90 G94");
    let _ = writeln!(g, "G0 Z{}", num(h.safe_z));
    g
}

/// Appends the operations `ops`, numbered from `first_number`, with
/// `spindle` the tool loaded before them (`None`: none yet) and tool
/// changes at `safe_z`; returns the tool loaded after them. A program written in parts this way is the
/// same text as written whole.
pub fn write_operations(
    g: &mut String,
    ops: &[Operation],
    first_number: usize,
    spindle: Option<u32>,
    safe_z: f64,
) -> Option<u32> {
    let mut current_tool = spindle;
    for (k, op) in ops.iter().enumerate() {
        let t = &op.tool;
        let _ = writeln!(
            g,
            "(operation {}: {:?} with T{})",
            first_number + k,
            op.kind,
            t.number
        );
        if current_tool != Some(t.number) {
            if current_tool.is_some() {
                let _ = writeln!(g, "M5");
            }
            let _ = writeln!(g, "T{} M6", t.number);
            let _ = writeln!(g, "G43 H{}", t.number);
            let _ = writeln!(g, "S{:.0} M3", t.spindle_rpm);
            let _ = writeln!(g, "G0 Z{}", num(safe_z));
            current_tool = Some(t.number);
        }
        let mut feed: Option<f64> = None;
        for m in &op.moves {
            g.push_str(if m.rapid { "G0 X" } else { "G1 X" });
            put_num(g, m.to[0]);
            g.push_str(" Y");
            put_num(g, m.to[1]);
            g.push_str(" Z");
            put_num(g, m.to[2]);
            if !m.rapid && feed != Some(m.feed_mm_per_min) {
                feed = Some(m.feed_mm_per_min);
                let _ = write!(g, " F{:.1}", m.feed_mm_per_min);
            }
            g.push('\n');
        }
    }
    current_tool
}

/// Appends the program's end: spindle off, up to the safe height, end.
pub fn write_footer(g: &mut String, h: &ProgramHeader) {
    let _ = writeln!(g, "M5");
    let _ = writeln!(g, "G0 Z{}", num(h.safe_z));
    let _ = writeln!(g, "M2");
    let _ = writeln!(g, "%");
}

/// A LinuxCNC tool table for `tools`: pocket = tool number, D the diameter
/// in inches (the table is read in inches whatever the program's units),
/// Z = 0 (lengths are set on the machine).
pub fn tool_table(tools: &[Tool]) -> String {
    let mut out = String::new();
    for t in tools {
        let _ = writeln!(
            out,
            "T{} P{} D{:.5} Z0.0 ;{}",
            t.number,
            t.number,
            2.0 * t.radius_mm / 25.4,
            t.name
        );
    }
    out
}

/// One tool's moves read back from a program: (tool number, segments with
/// their feed in mm/min, 0 for rapids).
pub type ToolMoves = (u32, Vec<(Segment, f64)>);

/// Reads a program of this module's dialect back into straight moves per
/// operation (each starts at an `(operation N: ...)` comment; moves before
/// the first are a group of tool 0), starting from `start` (the position
/// before the first move).
pub fn read_program(text: &str, start: [f64; 3]) -> Result<Vec<ToolMoves>, ToolpathError> {
    read_program_from(
        text,
        ReadFrom {
            position: start,
            tool: 0,
            line: 0,
        },
    )
}

/// Where a reading starts: a program's text from an `(operation N: ...)`
/// line on is read on its own from the state the text before it left
/// (its moves all start with their G0/G1 and each operation's first feed
/// move carries its feed, so the position and the tool are that state).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReadFrom {
    /// The tool's position before the first move, mm.
    pub position: [f64; 3],
    /// The tool loaded (0: none).
    pub tool: u32,
    /// Lines of the program before the text (for the line numbers of errors).
    pub line: usize,
}

/// [`read_program`] of a part of a program, from the state `from`.
pub fn read_program_from(text: &str, from: ReadFrom) -> Result<Vec<ToolMoves>, ToolpathError> {
    let mut out: Vec<ToolMoves> = Vec::new();
    let mut pos = from.position;
    let (mut motion, mut feed, mut tool) = (None::<u8>, 0.0f64, from.tool);
    for (n, raw) in text.lines().enumerate() {
        let err = |reason: String| ToolpathError::GCode {
            line: from.line + n + 1,
            reason,
        };
        if raw.trim_start().starts_with("(operation ") {
            // A new operation, possibly with the tool already in the spindle.
            match out.last() {
                Some(g) if g.1.is_empty() => {}
                _ => out.push((tool, Vec::new())),
            }
        }
        let line = match raw.find('(') {
            Some(k) => &raw[..k],
            None => raw,
        };
        let line = line.trim();
        if line.is_empty() || line == "%" {
            continue;
        }
        let mut target = pos;
        let mut moved = false;
        for w in line.split_whitespace() {
            let (letter, value) = w.split_at(1);
            let v = word_value(value).ok_or_else(|| err(format!("bad word {w}")))?;
            match letter {
                "G" if v == 0.0 => motion = Some(0),
                "G" if v == 1.0 => motion = Some(1),
                "G" => {}
                "X" => (target[0], moved) = (v, true),
                "Y" => (target[1], moved) = (v, true),
                "Z" => (target[2], moved) = (v, true),
                "F" => feed = v,
                "T" => {
                    tool = v as u32;
                    match out.last_mut() {
                        Some(g) if g.1.is_empty() => g.0 = tool,
                        _ => out.push((tool, Vec::new())),
                    }
                }
                "M" | "S" | "H" | "P" | "D" => {}
                other => return Err(err(format!("unexpected word {other}{value}"))),
            }
        }
        if moved {
            let rapid = match motion {
                Some(0) => true,
                Some(1) => false,
                _ => return Err(err("a move with no G0/G1 in force".into())),
            };
            if !rapid && feed <= 0.0 {
                return Err(err("a feed move with no feed rate".into()));
            }
            if out.is_empty() {
                out.push((tool, Vec::new()));
            }
            let seg = Segment {
                from: pos,
                to: target,
                rapid,
            };
            out.last_mut()
                .expect("pushed above")
                .1
                .push((seg, if rapid { 0.0 } else { feed }));
            pos = target;
        }
    }
    Ok(out)
}

/// A word's number, as `str::parse::<f64>` reads it. The program's own
/// numbers (a sign, at most 15 digits, a point) take the exact fast path:
/// the digits as an integer over a power of ten, both exact in an f64, so
/// the one rounding of the division gives the correctly rounded value the
/// standard parser returns (Clinger's fast path); anything else goes to
/// that parser.
fn word_value(value: &str) -> Option<f64> {
    const POW10: [f64; 16] = [
        1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
    ];
    let bytes = value.as_bytes();
    let (negative, digits) = match bytes.first() {
        Some(b'-') => (true, &bytes[1..]),
        _ => (false, bytes),
    };
    let (mut mantissa, mut count, mut decimals, mut point) = (0u64, 0usize, 0usize, false);
    for &c in digits {
        match c {
            b'0'..=b'9' if count < 15 => {
                mantissa = mantissa * 10 + u64::from(c - b'0');
                count += 1;
                decimals += usize::from(point);
            }
            b'.' if !point => point = true,
            _ => return value.parse().ok(),
        }
    }
    if count == 0 {
        return value.parse().ok();
    }
    let v = mantissa as f64 / POW10[decimals];
    Some(if negative { -v } else { v })
}

/// The segments of `moves` from `from` (for simulating without a program).
pub fn segments(from: [f64; 3], moves: &[Move]) -> Vec<Segment> {
    let mut p = from;
    moves
        .iter()
        .map(|m| {
            let s = Segment {
                from: p,
                to: m.to,
                rapid: m.rapid,
            };
            p = m.to;
            s
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::{num, read_program, word_value};

    #[test]
    fn words_read_as_the_standard_parser_reads_them() {
        for w in [
            "0",
            "1",
            "-0",
            "12.5",
            "-2.9250",
            "106.8427",
            "0.0001",
            "-0.0000",
            "576.0",
            "12000",
            "123456789012.345",
            "1234567890123456",
            "1e3",
            ".5",
            "5.",
            "-",
            "",
            "1.2.3",
            "+4",
            "0.30000000000000004",
        ] {
            let want: Option<f64> = w.parse().ok();
            let got = word_value(w);
            assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{w}");
        }
        // Every 4-decimal number the writer prints reads back bit for bit.
        for k in -200_000i64..200_000 {
            let v = k as f64 * 0.000_37 + 0.5 * k.signum() as f64;
            let text = num(v);
            assert_eq!(word_value(&text), text.parse().ok(), "{text}");
        }
    }

    #[test]
    fn numbers_print_to_a_tenth_of_a_micrometre_with_no_negative_zero() {
        for (v, want) in [
            (0.0, "0.0000"),
            (-0.00004, "0.0000"),
            (0.00004, "0.0000"),
            (1.23456, "1.2346"),
            (-2.5, "-2.5000"),
            (-0.0123, "-0.0123"),
            (106.84270001, "106.8427"),
            (-17.4, "-17.4000"),
            (0.5, "0.5000"),
            (12345.06789, "12345.0679"),
            (-1e9, "-1000000000.0000"),
        ] {
            assert_eq!(num(v), want, "{v}");
        }
    }

    #[test]
    fn each_operation_is_its_own_group_even_on_the_same_tool() {
        // Two operations on T1, then one on T2: three groups, in order.
        let program = "%\nG0 Z10\n(operation 1: Roughing with T1)\nT1 M6\nG0 X1 Y0 Z10\nG1 Z0 F100.0\n\
                       (operation 2: Waterline with T1)\nG1 X2\n(operation 3: Rest with T2)\nM5\nT2 M6\n\
                       G0 Z10\nG1 X3 F50.0\nM2\n%\n";
        let groups = read_program(program, [0.0, 0.0, 10.0]).unwrap();
        let tools: Vec<u32> = groups.iter().map(|g| g.0).collect();
        let moves: Vec<usize> = groups.iter().map(|g| g.1.len()).collect();
        assert_eq!(tools, vec![0, 1, 1, 2]);
        assert_eq!(moves, vec![1, 2, 1, 2]);
    }
}
