//! Verification of a program by simulation: cut a level stock with the
//! program's moves and compare the result with the piece's target surface.
//!
//! Differences are first taken vertically, cell by cell; where one exceeds
//! its limit the exact distance from the simulated surface point (and two
//! points lower in the same column of leftover) to the piece's mesh is
//! taken instead, so a wall left a few micrometres thick is not reported
//! as the wall's height.

use super::cutter::Tool;
use super::gcode::{read_program_from, ReadFrom};
use super::height_grid::HeightGrid;
use super::simulate::{cut, Segment, SimulationLog};
use super::ToolpathError;
use crate::geometry::Mesh;
use nalgebra::{Isometry3, Point3};
use parry3d_f64::query::PointQuery;
use serde::Serialize;

/// A program's simulated result against its target.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verification {
    /// Simulation grid cell, mm.
    pub grid_mm: f64,
    /// Deepest cut below the target, mm (0 when none).
    pub max_gouge_mm: f64,
    /// Where it is (work frame x, y), mm.
    pub max_gouge_at_mm: [f64; 2],
    /// Most material left above the target where the cutters can reach, mm.
    pub max_leftover_mm: f64,
    /// Where it is, mm.
    pub max_leftover_at_mm: [f64; 2],
    /// The allowed leftover: scallop plus stock to leave plus the mill's
    /// repeatability, mm.
    pub leftover_limit_mm: f64,
    /// Area no cutter of the program can reach (left out of the leftover
    /// figure), mm².
    pub unreachable_area_mm2: f64,
    /// Material removed, mm³.
    pub removed_mm3: f64,
    /// Rapid moves that touched the stock.
    pub rapid_collisions: usize,
}

/// Simulates `program` on a level stock shaped like `target` at `top_z`.
/// The log's `removed_mm3` holds the material each operation removed.
pub fn simulate_program(
    program: &str,
    tools: &[Tool],
    target: &HeightGrid,
    top_z: f64,
    start: [f64; 3],
) -> Result<(HeightGrid, SimulationLog), ToolpathError> {
    let mut stock = target.clone();
    stock.z.iter_mut().for_each(|z| *z = top_z);
    let mut log = SimulationLog::default();
    let from = ReadFrom {
        position: start,
        tool: 0,
        line: 0,
    };
    simulate_text(&mut stock, &mut log, program, tools, from)?;
    Ok((stock, log))
}

/// Simulates the program text `text` (a whole program, or the part of
/// one from an operation on, read from the state `from`) onto `stock`,
/// appending to `log`: with `stock` and `log` what the text before it
/// left, the result is the whole program's.
pub fn simulate_text(
    stock: &mut HeightGrid,
    log: &mut SimulationLog,
    text: &str,
    tools: &[Tool],
    from: ReadFrom,
) -> Result<(), ToolpathError> {
    let groups = read_program_from(text, from)?
        .into_iter()
        // Rapids before the first tool change cut nothing.
        .filter(|(number, moves)| !(*number == 0 && moves.iter().all(|(s, _)| s.rapid)));
    for (number, moves) in groups {
        let tool = tools
            .iter()
            .find(|t| t.number == number)
            .ok_or(ToolpathError::GCode {
                line: 0,
                reason: format!("tool T{number} is not in the tool table"),
            })?;
        let segs: Vec<Segment> = moves.iter().map(|(s, _)| *s).collect();
        let before: f64 = stock.z.iter().sum();
        cut(stock, tool, &segs, log);
        let after: f64 = stock.z.iter().sum();
        log.removed_mm3
            .push((before - after) * stock.cell_mm * stock.cell_mm);
    }
    Ok(())
}

/// Compares the simulated stock with the target: gouges against `target`,
/// leftover against `leftover_target` (the target, or in a further setup
/// its zone no deeper than its lowest face and +inf elsewhere, which that
/// setup does not cut). `unreachable` marks the cells the program's
/// cutters cannot reach; `mesh` is the piece in the work frame.
// The simulated stock, the two surfaces it is measured against, the piece,
// the unreachable cells and the limits of one comparison; a struct would
// only rename them.
#[allow(clippy::too_many_arguments)]
pub fn compare(
    sim: &HeightGrid,
    target: &HeightGrid,
    leftover_target: &HeightGrid,
    mesh: &Mesh,
    unreachable: &[bool],
    limit_mm: f64,
    top_z: f64,
    log: &SimulationLog,
) -> Verification {
    let tri = mesh.to_trimesh();
    let dist = |x: f64, y: f64, z: f64| -> f64 {
        tri.as_ref().map_or(f64::INFINITY, |t| {
            let p = Point3::new(x, y, z);
            let q = t.project_point(&Isometry3::identity(), &p, false);
            (q.point - p).norm()
        })
    };
    let mut v = Verification {
        grid_mm: sim.cell_mm,
        max_gouge_mm: 0.0,
        max_gouge_at_mm: [0.0; 2],
        max_leftover_mm: 0.0,
        max_leftover_at_mm: [0.0; 2],
        leftover_limit_mm: limit_mm,
        unreachable_area_mm2: 0.0,
        removed_mm3: 0.0,
        rapid_collisions: log.rapid_collisions,
    };
    let area = sim.cell_mm * sim.cell_mm;
    for j in 0..sim.ny {
        for i in 0..sim.nx {
            let k = j * sim.nx + i;
            let (x, y) = sim.xy(i, j);
            let (s, t) = (sim.z[k], target.z[k]);
            v.removed_mm3 += (top_z - s) * area;
            if unreachable[k] {
                v.unreachable_area_mm2 += area;
            }
            let mut gouge = t - s;
            if gouge > 1e-3 {
                gouge = gouge.min(dist(x, y, s));
            }
            if gouge > v.max_gouge_mm {
                v.max_gouge_mm = gouge;
                v.max_gouge_at_mm = [x, y];
            }
            if unreachable[k] {
                continue;
            }
            let t = leftover_target.z[k];
            let mut left = s - t;
            if left > limit_mm {
                // The column of leftover from t up to s: its top and two
                // points lower down, by distance to the surface.
                left = left.min(
                    [1.0, 0.75, 0.5]
                        .iter()
                        .map(|f| dist(x, y, t + f * (s - t)))
                        .fold(0.0, f64::max),
                );
            }
            if left > v.max_leftover_mm {
                v.max_leftover_mm = left;
                v.max_leftover_at_mm = [x, y];
            }
        }
    }
    v
}

/// The deepest gouge a verified program may leave, mm: a few micrometres,
/// the drop-cutter's and the simulation grid's numerical noise, far under
/// the mill's 0.05 mm repeatability.
pub const GOUGE_LIMIT_MM: f64 = 0.003;

/// The design-check rows of each verified program: its deepest gouge
/// against [`GOUGE_LIMIT_MM`] and its largest leftover (where its cutters
/// reach) against scallop plus stock to leave plus repeatability.
pub fn check_rows(pieces: &[super::PieceToolpaths]) -> Vec<crate::checks::CheckResult> {
    use crate::checks::{Bound, CheckResult};
    let mut rows = Vec::new();
    for p in pieces {
        let v = &p.verification;
        rows.push(CheckResult::new(
            format!("toolpath_gouge_{}", p.piece),
            v.max_gouge_mm,
            GOUGE_LIMIT_MM,
            "mm",
            Bound::AtMost,
            format!(
                "deepest simulated cut below the piece at ({:.1}, {:.1}) mm on a {} mm grid",
                v.max_gouge_at_mm[0], v.max_gouge_at_mm[1], v.grid_mm
            ),
        ));
        rows.push(CheckResult::new(
            format!("toolpath_leftover_{}", p.piece),
            v.max_leftover_mm,
            v.leftover_limit_mm,
            "mm",
            Bound::AtMost,
            format!(
                "most material left where the program's cutters reach, at ({:.1}, {:.1}) mm; {:.1} mm2 no cutter of the program reaches is left out",
                v.max_leftover_at_mm[0], v.max_leftover_at_mm[1], v.unreachable_area_mm2
            ),
        ));
    }
    rows
}
