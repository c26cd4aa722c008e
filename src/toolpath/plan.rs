//! Plans the operations of one piece: cutter choice, roughing, finishing
//! raster and waterline, rest machining; writes the program and verifies it.

use super::cutter::{CutterShape, Tool};
use super::drilling::{drilled_floor, drilling, DrillHole};
use super::drop_cutter::DropCutter;
use super::gcode::{
    tool_table, write_footer, write_header, write_operations, ProgramHeader, ReadFrom,
};
use super::height_grid::HeightGrid;
use super::path::{CellMask, ClSurface, Clearance, Operation, OperationKind};
use super::raster::{passes_operation, raster_rows};
use super::reach::{dilate, left_mask, reachable_surface, Reach};
use super::roughing::{roughing, RoughingPlan};
use super::simulate::{cut, Segment, SimulationLog};
use super::time_estimate::path_time;
use super::verify::{compare, simulate_text, Verification};
use super::waterline::{waterlines, ClGrid};
use super::{PieceToMachine, ToolpathError, ToolpathOptions};
use crate::catalog::{Cutter, Machining};
use crate::geometry::Mesh;
use nalgebra::Vector3;
use serde::Serialize;

/// One operation's figures, for `toolpaths.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OperationSummary {
    /// What it does.
    pub operation: OperationKind,
    /// Tool number.
    pub tool_number: u32,
    /// Catalog cutter.
    pub cutter: String,
    /// Cutting feed, mm/min.
    pub feed_mm_per_min: f64,
    /// Spindle speed, rev/min.
    pub spindle_rpm: f64,
    /// Feed plus rapid length, mm.
    pub path_length_mm: f64,
    /// G1 length, mm.
    pub feed_length_mm: f64,
    /// G0 length, mm.
    pub rapid_length_mm: f64,
    /// Time: feed moves at their feed, rapids at the rapid rate, plus the
    /// tool change into this operation when there is one, s.
    pub time_s: f64,
    /// Material this operation removed in the simulation, mm³.
    pub removed_mm3: f64,
}

/// The toolpaths of one piece in one setup.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PieceToolpaths {
    /// Program name (the program is `<name>.nc`).
    pub piece: String,
    /// The mold piece's file stem.
    pub mold_piece: String,
    /// Setup number, 1 for the first.
    pub setup: usize,
    /// The piece's face towards the spindle, e.g. `+y`.
    pub side: String,
    /// Stock size, mm.
    pub stock_mm: [f64; 3],
    /// Deepest point the setup cuts below the stock top, mm.
    pub cavity_depth_mm: f64,
    /// The tools in the order used.
    pub tools: Vec<Tool>,
    /// Per operation.
    pub operations: Vec<OperationSummary>,
    /// Whole-program machining time, s (what the cost stage prices).
    pub machining_time_s: f64,
    /// The simulation's verdict.
    pub verification: Verification,
    /// The RS-274 program.
    #[serde(skip)]
    pub program: String,
    /// Its tool table.
    #[serde(skip)]
    pub tool_table: String,
}

/// Ball-end stepover leaving a scallop of h on a flat, mm: 2 √(2Rh − h²).
pub fn flat_stepover_mm(radius_mm: f64, scallop_mm: f64) -> f64 {
    2.0 * (2.0 * radius_mm * scallop_mm - scallop_mm * scallop_mm)
        .max(0.0)
        .sqrt()
}

/// Picks the cutter of `shape` reaching `depth`: the largest diameter (or
/// smallest with `smallest`), the shortest reach among equals; failing
/// that, the longest reach.
fn pick<'a>(
    cutters: &'a [(u32, &'a Cutter)],
    shape: &str,
    depth: f64,
    smallest: bool,
) -> Option<&'a (u32, &'a Cutter)> {
    let mut c: Vec<&(u32, &Cutter)> = cutters.iter().filter(|(_, c)| c.shape == shape).collect();
    c.sort_by(|a, b| {
        let d = a.1.diameter_mm.total_cmp(&b.1.diameter_mm);
        (if smallest { d } else { d.reverse() })
            .then(a.1.reach_mm.total_cmp(&b.1.reach_mm))
            .then(a.1.name.cmp(&b.1.name))
    });
    c.iter()
        .find(|(_, x)| x.reach_mm >= depth)
        .or_else(|| {
            c.iter()
                .max_by(|a, b| a.1.reach_mm.total_cmp(&b.1.reach_mm))
        })
        .copied()
}

/// How far past the lowest face a further setup must form its cutters go,
/// mm: a seat bored through a wall is cut on into the opening the first
/// setup made (air there), so its wall is formed to its end.
const BREAKTHROUGH_MM: f64 = 0.5;

/// Where a further setup works: the cells over the faces it must form,
/// grown by a cutter and two cells, and the depth of the lowest of them
/// (below it lies what the first setup cut).
struct SetupZone {
    mask: CellMask,
    floor_z: f64,
    /// Per cell, the lowest of the faces whose grown footprint covers it
    /// (+∞ off the zone): how deep this setup must cut there. A sprue
    /// 15 mm deep and a vent 37 mm deep in one setup are each judged to
    /// their own ends.
    cell_floor_z: Vec<f64>,
}

/// The zone of the triangles `faces` of `mesh` (work frame) on `grid`, the
/// cells grown by `grow_mm`; `None` when no triangle is marked.
fn setup_zone(mesh: &Mesh, faces: &[bool], grid: &HeightGrid, grow_mm: f64) -> Option<SetupZone> {
    let mut cells = vec![false; grid.nx * grid.ny];
    let mut cell_floor_z = vec![f64::INFINITY; grid.nx * grid.ny];
    let mut floor_z = f64::INFINITY;
    for t in (0..mesh.triangles.len()).filter(|&t| faces.get(t) == Some(&true)) {
        let pts = mesh.triangle_points(t);
        let lo = |k: usize| pts.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min);
        let hi = |k: usize| pts.iter().map(|p| p[k]).fold(f64::NEG_INFINITY, f64::max);
        floor_z = floor_z.min(lo(2));
        let (Some((i0, i1)), Some((j0, j1))) = (
            grid.span(0, lo(0) - grow_mm, hi(0) + grow_mm),
            grid.span(1, lo(1) - grow_mm, hi(1) + grow_mm),
        ) else {
            continue;
        };
        for j in j0..=j1 {
            for i in i0..=i1 {
                cells[j * grid.nx + i] = true;
                let f = &mut cell_floor_z[j * grid.nx + i];
                *f = f.min(lo(2));
            }
        }
    }
    floor_z.is_finite().then(|| SetupZone {
        mask: CellMask {
            grid: grid.clone_shape(),
            cells,
        },
        floor_z,
        cell_floor_z,
    })
}

/// The cutters of one setup: roughing, finishing and (when the catalog has
/// a smaller ball) rest. A first setup roughs with the largest flat that
/// reaches `depth`; a further one cuts bores and slots, so it roughs with
/// the smallest.
fn setup_tools(
    piece: &PieceToMachine,
    cutters: &[(u32, &Cutter)],
    m: &Machining,
    depth: f64,
    further: bool,
) -> Result<(Tool, Tool, Option<Tool>), ToolpathError> {
    let none = |what: &str| ToolpathError::NoCutter {
        piece: piece.name.clone(),
        reason: format!("the catalog has no {what} cutter"),
    };
    let rough_c = pick(cutters, "flat", depth, further).ok_or_else(|| none("flat"))?;
    let finish_c = pick(cutters, "ball", depth, false).ok_or_else(|| none("ball"))?;
    let smaller: Vec<(u32, &Cutter)> = cutters
        .iter()
        .filter(|(_, c)| c.diameter_mm < finish_c.1.diameter_mm)
        .copied()
        .collect();
    let rest_c = pick(&smaller, "ball", depth, true);
    Ok((
        Tool::from_catalog(rough_c.0, rough_c.1, m),
        Tool::from_catalog(finish_c.0, finish_c.1, m),
        rest_c.map(|c| Tool::from_catalog(c.0, c.1, m)),
    ))
}

/// A piece in its work frame (origin at the stock's (x, y) minimum on its
/// top face), with the surfaces its setup is measured against.
struct Frame {
    mesh: Mesh,
    /// Stock size, mm.
    size: [f64; 3],
    /// The stock's (x, y) box in the work frame, mm.
    lo: [f64; 2],
    hi: [f64; 2],
    /// The stock bottom, mm.
    bottom: f64,
    grid: HeightGrid,
    target: HeightGrid,
    /// A further setup's zone.
    zone: Option<SetupZone>,
    /// The surface each leftover is measured against: the target, in a
    /// further setup only its zone, no deeper there than the lowest face
    /// over the cell (+∞ off the zone), and a drilled bore to its end.
    leftover_target: HeightGrid,
    /// The holes the setup drills (no end mill fits them), work frame.
    holes: Vec<DrillHole>,
    /// Per cell, the end of the drilled bore holding it (−∞: none).
    drilled: Vec<f64>,
    /// Deepest point the setup cuts below the stock top, mm.
    depth: f64,
}

impl Frame {
    /// The work frame of `piece`, its target and its setup's zone.
    fn new(
        piece: &PieceToMachine,
        cutters: &[(u32, &Cutter)],
        opts: &ToolpathOptions,
    ) -> Result<Frame, ToolpathError> {
        let lo = piece.stock_min;
        let hi = piece.stock_max;
        let size = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
        if piece.mesh.is_empty() {
            return Err(ToolpathError::EmptyPiece(piece.name.clone()));
        }
        let mesh: Mesh = piece.mesh.translated(Vector3::new(-lo[0], -lo[1], -hi[2]));
        let (wlo, whi) = ([0.0, 0.0], [size[0], size[1]]);
        let bottom = -size[2];
        let grid = HeightGrid::level(wlo, whi, opts.grid_mm, 0.0);
        let target = grid.top_of(&mesh, bottom);
        // A further setup works only over the faces it must form, down to
        // a little past the lowest of them; the largest catalog cutter
        // bounds how far round them its cutters stand.
        let widest = cutters
            .iter()
            .map(|(_, c)| 0.5 * c.diameter_mm)
            .fold(0.0, f64::max);
        let zone = match &piece.cut_faces {
            None => None,
            Some(f) => Some(
                setup_zone(&mesh, f, &grid, widest + 2.0 * grid.cell_mm).ok_or_else(|| {
                    ToolpathError::EmptyPiece(format!("{} (its setup forms no face)", piece.name))
                })?,
            ),
        };
        let mut leftover_target = target.clone();
        if let Some(z) = &zone {
            for (t, &f) in leftover_target.z.iter_mut().zip(&z.cell_floor_z) {
                *t = t.max(f);
            }
        }
        // Holes no end mill fits are drilled: their bores are judged down
        // to their ends (below lies the cavity they break into).
        let holes: Vec<DrillHole> = piece
            .drill_holes
            .iter()
            .map(|h| h.in_work_frame([lo[0], lo[1]], hi[2]))
            .collect();
        let drilled = drilled_floor(&grid, &mesh, &holes);
        for (t, &d) in leftover_target.z.iter_mut().zip(&drilled) {
            *t = t.max(d);
        }
        let depth = -leftover_target
            .z
            .iter()
            .copied()
            .filter(|z| z.is_finite())
            .fold(0.0, f64::min);
        Ok(Frame {
            mesh,
            size,
            lo: wlo,
            hi: whi,
            bottom,
            grid,
            target,
            zone,
            leftover_target,
            holes,
            drilled,
            depth,
        })
    }

    /// The cells a further setup works in.
    fn within(&self) -> Option<&CellMask> {
        self.zone.as_ref().map(|z| &z.mask)
    }

    /// Lowest tip height of `t`: its reach, the stock bottom, and in a
    /// further setup a little past the zone's lowest face.
    fn floor(&self, t: &Tool) -> f64 {
        let f = self.bottom.max(-t.reach_mm);
        self.zone
            .as_ref()
            .map_or(f, |z| f.max(z.floor_z - t.radius_mm - BREAKTHROUGH_MM))
    }
}

/// A ball cutter of a setup, its drop-cutter built once for its passes,
/// its reach and its rest plunges.
struct Ball<'a> {
    tool: &'a Tool,
    dc: DropCutter,
    floor_z: f64,
}

impl<'a> Ball<'a> {
    fn new(f: &Frame, tool: &'a Tool) -> Self {
        Ball {
            tool,
            dc: DropCutter::new(&f.mesh, CutterShape::Ball, tool.radius_mm),
            floor_z: f.floor(tool),
        }
    }

    /// Its cutter-location surface in the setup's zone.
    fn cl<'b>(&'b self, f: &'b Frame) -> ClSurface<'b> {
        ClSurface {
            dc: &self.dc,
            floor_z: self.floor_z,
            offset_z: 0.0,
            within: f.within(),
        }
    }

    /// What it reaches over the setup's zone.
    fn reach(&self, f: &Frame) -> Reach {
        let only = f.within().map(|z| z.cells.as_slice());
        reachable_surface(&f.grid, self.tool, &self.cl(f), only)
    }
}

/// Z-level roughing with the stock to leave (a flat of radius R + s,
/// raised by s).
fn roughing_op(f: &Frame, rough: &Tool, m: &Machining, clear: Clearance) -> Operation {
    let s = m.stock_to_leave_mm;
    let dc = DropCutter::new(&f.mesh, CutterShape::Flat, rough.radius_mm + s);
    let cl = ClSurface {
        dc: &dc,
        floor_z: f.floor(rough),
        offset_z: s,
        within: f.within(),
    };
    let plan = RoughingPlan {
        lo: f.lo,
        hi: f.hi,
        top_z: 0.0,
        axial_mm: m.roughing_axial_depth_fraction * 2.0 * rough.radius_mm,
        stepover_mm: m.roughing_radial_depth_fraction * 2.0 * rough.radius_mm,
        sample_mm: (0.25 * rough.radius_mm).min(0.5),
    };
    roughing(rough, &cl, &plan, clear)
}

/// The raster and (where there are steep walls) waterline passes of a
/// ball, kept to `only`'s cells when given, and what the ball reaches.
fn ball_passes(
    f: &Frame,
    ball: &Ball,
    only: Option<&[bool]>,
    kind: [OperationKind; 2],
    m: &Machining,
    clear: Clearance,
) -> (Vec<Operation>, Reach) {
    let tool = ball.tool;
    let cl = ball.cl(f);
    let step = flat_stepover_mm(tool.radius_mm, m.scallop_mm);
    let half = std::f64::consts::FRAC_1_SQRT_2;
    let sample = (0.25 * tool.radius_mm).min(0.25);
    let keep = |passes: Vec<Vec<[f64; 3]>>| match only {
        None => passes,
        Some(mask) => split_to_mask(passes, mask, &f.grid),
    };
    let rows = keep(raster_rows(&cl, f.lo, f.hi, step * half, sample));
    // The waterlines' grid is the reach's: its cutter-location heights at
    // the frame's cell centres, each found once.
    let reach = ball.reach(f);
    let wl_grid = ClGrid::from_cell_centres(&reach.cl);
    let kept = only.map(|mask| (&f.grid, mask));
    let walls = keep(waterlines(&cl, &wl_grid, step * half, kept));
    let mut v = vec![passes_operation(kind[0], tool, &cl, &rows, clear)];
    if !walls.is_empty() {
        v.push(passes_operation(kind[1], tool, &cl, &walls, clear));
    }
    (v, reach)
}

/// The passes of one setup: roughing, finishing, and rest with the
/// smaller ball where finishing cannot reach; operations that found
/// nothing to cut are left out.
struct Passes<'a> {
    ops: Vec<Operation>,
    /// The balls, finishing first, each with its reach when worked out.
    balls: Vec<(Ball<'a>, Option<Reach>)>,
    /// Cells no cutter of the setup reaches within the limit.
    unreachable: Vec<bool>,
}

// The frame, the three cutters and the settings of one setup's passes.
fn setup_passes<'a>(
    f: &Frame,
    (rough, finish, rest): (&Tool, &'a Tool, Option<&'a Tool>),
    m: &Machining,
    clear: Clearance,
    limit: f64,
) -> Passes<'a> {
    let within = f.within();
    let mut ops = vec![roughing_op(f, rough, m, clear)];
    let finishing = [
        OperationKind::FinishingRaster,
        OperationKind::FinishingWaterline,
    ];
    let finish_ball = Ball::new(f, finish);
    let (finish_ops, finish_reach) = ball_passes(
        f,
        &finish_ball,
        within.map(|z| z.cells.as_slice()),
        finishing,
        m,
        clear,
    );
    ops.extend(finish_ops);
    let mut reached = finish_reach.reached.clone();
    let mut balls = vec![(finish_ball, Some(finish_reach))];
    if let Some(rest) = rest {
        let rest_ball = Ball::new(f, rest);
        let mut rest_reach = None;
        let left = left_mask(&reached, &f.leftover_target, limit);
        if left.iter().any(|&l| l) {
            let k = (rest.radius_mm / f.grid.cell_mm).ceil() as usize + 2;
            let mut zone_rest = dilate(&left, f.grid.nx, f.grid.ny, k);
            if let Some(z) = within {
                for (r, &inside) in zone_rest.iter_mut().zip(&z.cells) {
                    *r &= inside;
                }
            }
            let rest_kind = [OperationKind::Rest, OperationKind::Rest];
            let (rest_ops, reach) =
                ball_passes(f, &rest_ball, Some(&zone_rest), rest_kind, m, clear);
            ops.extend(rest_ops);
            for (a, b) in reached.z.iter_mut().zip(&reach.reached.z) {
                *a = a.min(*b);
            }
            rest_reach = Some(reach);
        }
        balls.push((rest_ball, rest_reach));
    }
    ops.retain(|o| o.moves.len() > 1);
    // What the end mills cannot reach and no drill bores is left out of
    // the leftover verdict; a drilled bore is judged like any cut cell.
    let unreachable = left_mask(&reached, &f.leftover_target, limit)
        .iter()
        .zip(&f.drilled)
        .map(|(&u, &d)| u && d == f64::NEG_INFINITY)
        .collect();
    Passes {
        ops,
        balls,
        unreachable,
    }
}

/// Plans, writes and verifies the program of one piece in one setup.
/// `cutters` are the catalog's, numbered as in the shop's tool table.
pub fn plan_piece(
    piece: &PieceToMachine,
    cutters: &[(u32, &Cutter)],
    m: &Machining,
    opts: &ToolpathOptions,
) -> Result<PieceToolpaths, ToolpathError> {
    let f = Frame::new(piece, cutters, opts)?;
    let (rough, finish, rest) = setup_tools(piece, cutters, m, f.depth, f.zone.is_some())?;
    let clear = Clearance {
        safe_z: opts.clearance_mm,
        approach_z: 1.0_f64.min(0.5 * opts.clearance_mm),
    };
    let limit = m.scallop_mm + opts.repeatability_mm;
    let Passes {
        mut ops,
        balls,
        unreachable,
    } = setup_passes(&f, (&rough, &finish, rest.as_ref()), m, clear, limit);
    let drill_ops = drilling_operations(piece, &f.holes, cutters, m, clear)?;

    // Program, tool table, simulation, times.
    let mut tools: Vec<Tool> = Vec::new();
    for o in ops.iter().chain(&drill_ops) {
        if !tools.iter().any(|t| t.number == o.tool.number) {
            tools.push(o.tool.clone());
        }
    }
    let setup = format!(
        "setup {} of {}, its {} face towards the spindle",
        piece.setup, piece.mold_piece, piece.side
    );
    let header = ProgramHeader {
        piece: &piece.name,
        setup: &setup,
        stock_mm: f.size,
        safe_z: clear.safe_z,
    };
    let start = [0.0, 0.0, clear.safe_z];
    // The header lists the passes' and the drills' tools: the plunges'
    // balls are among the passes' (their simulation finds them in `tools`).
    let mut program = write_header(&header, ops.iter().chain(&drill_ops));
    let from = ReadFrom {
        position: start,
        tool: 0,
        line: program.lines().count(),
    };
    let mut body = String::new();
    let spindle = write_operations(&mut body, &ops, 1, None, clear.safe_z);
    let written = Written {
        text: body,
        from,
        spindle,
    };
    let (body, sim, log) = add_rest_plunges(
        &f, &mut ops, drill_ops, written, &tools, &balls, clear, limit,
    )?;
    program.push_str(&body);
    write_footer(&mut program, &header);
    let verification = compare(
        &sim,
        &f.target,
        &f.leftover_target,
        &f.mesh,
        &unreachable,
        limit,
        0.0,
        &log,
    );
    let operations = summarise(&ops, &log.removed_mm3, m, start);
    let machining_time_s = operations.iter().map(|o| o.time_s).sum();
    Ok(PieceToolpaths {
        piece: piece.name.clone(),
        mold_piece: piece.mold_piece.clone(),
        setup: piece.setup,
        side: piece.side.clone(),
        stock_mm: f.size,
        cavity_depth_mm: f.depth,
        tool_table: tool_table(&tools),
        tools,
        operations,
        machining_time_s,
        verification,
        program,
    })
}

/// The text of a program's operations so far: where its reading starts
/// and the tool loaded at its end.
struct Written {
    text: String,
    from: ReadFrom,
    spindle: Option<u32>,
}

/// Simulates the passes' text `written` (of `ops`), adds rest plunges
/// where the passes still left material a ball reaches (the smallest ball
/// first) and then the drilling, and returns the operations' whole text
/// with its simulated stock and log: the program's own text is what is
/// verified, each part read back once, the plunges and drilling from the
/// state the passes left.
// The frame, the operations, their text and tools, the balls, and the
// settings of one setup's verification.
#[allow(clippy::too_many_arguments)]
fn add_rest_plunges(
    f: &Frame,
    ops: &mut Vec<Operation>,
    drill_ops: Vec<Operation>,
    written: Written,
    tools: &[Tool],
    balls: &[(Ball, Option<Reach>)],
    clear: Clearance,
    limit: f64,
) -> Result<(String, HeightGrid, SimulationLog), ToolpathError> {
    let Written {
        mut text,
        from,
        spindle,
    } = written;
    // A level stock at the top (work z = 0).
    let mut sim = f.target.clone();
    sim.z.iter_mut().for_each(|z| *z = 0.0);
    let mut log = SimulationLog::default();
    simulate_text(&mut sim, &mut log, &text, tools, from)?;
    let mut scratch = sim.clone();
    let mut scratch_log = log.clone();
    let mut extra = Vec::new();
    for (ball, reach) in balls.iter().rev() {
        let cl = ball.cl(f);
        let computed;
        let reach = match reach {
            Some(r) => r,
            None => {
                computed = ball.reach(f);
                &computed
            }
        };
        let pts = plunge_points(&scratch, &f.leftover_target, limit, ball.tool, reach);
        if !pts.is_empty() {
            let passes: Vec<Vec<[f64; 3]>> = pts.into_iter().map(|p| vec![p]).collect();
            let op = passes_operation(OperationKind::RestPlunge, ball.tool, &cl, &passes, clear);
            // What this tool's plunges leave is what the next tool sees
            // (cut in memory here; their text is simulated below).
            cut(
                &mut scratch,
                ball.tool,
                &segments(&op.moves, clear.safe_z),
                &mut scratch_log,
            );
            extra.push(op);
        }
    }
    extra.extend(drill_ops);
    if extra.is_empty() {
        return Ok((text, sim, log));
    }
    let tail_from = ReadFrom {
        position: ops
            .last()
            .and_then(|o| o.moves.last())
            .map_or(from.position, |m| m.to),
        tool: spindle.unwrap_or(0),
        line: from.line + text.lines().count(),
    };
    let mut tail = String::new();
    write_operations(&mut tail, &extra, ops.len() + 1, spindle, clear.safe_z);
    simulate_text(&mut sim, &mut log, &tail, tools, tail_from)?;
    text.push_str(&tail);
    ops.extend(extra);
    Ok((text, sim, log))
}

/// The drilling operations of `holes` (work frame): one per catalog drill,
/// its holes in the order given.
fn drilling_operations(
    piece: &PieceToMachine,
    holes: &[DrillHole],
    cutters: &[(u32, &Cutter)],
    m: &Machining,
    clear: Clearance,
) -> Result<Vec<Operation>, ToolpathError> {
    let mut names: Vec<&str> = Vec::new();
    for h in holes {
        if !names.contains(&h.drill.as_str()) {
            names.push(&h.drill);
        }
    }
    names
        .iter()
        .map(|name| {
            let (number, c) = cutters
                .iter()
                .find(|(_, c)| c.name == *name)
                .ok_or_else(|| ToolpathError::NoCutter {
                    piece: piece.name.clone(),
                    reason: format!("the catalog has no drill {name} for its holes"),
                })?;
            let tool = Tool::from_catalog(*number, c, m);
            let mine: Vec<&DrillHole> = holes.iter().filter(|h| h.drill == *name).collect();
            Ok(drilling(&tool, &mine, clear))
        })
        .collect()
}

/// Where `tool` must plunge so that no cell the program left above
/// `leftover_target` + `limit` stays there when the tool can reach it: for
/// each such cell p, the cutter position q within a radius that the reach
/// model takes (the least cl(q) + profile(|p − q|)), when that is within
/// the limit. Positions on the grid's cell centres, in row order, each once.
///
/// `reach` is the tool's on the same grid: its cutter-location heights are
/// the cl(q), and where its surface (that least value) is above the limit
/// the cell needs no search.
fn plunge_points(
    sim: &HeightGrid,
    leftover_target: &HeightGrid,
    limit: f64,
    tool: &Tool,
    reach: &Reach,
) -> Vec<[f64; 3]> {
    use std::collections::BTreeMap;
    let k = (tool.radius_mm / sim.cell_mm).floor() as i64;
    let (nx, ny) = (sim.nx as i64, sim.ny as i64);
    let cl_at = &reach.cl.z;
    let mut chosen: BTreeMap<usize, f64> = BTreeMap::new();
    for j in 0..ny {
        for i in 0..nx {
            let c = (j * nx + i) as usize;
            let t = leftover_target.z[c];
            if !(t.is_finite() && sim.z[c] - t > limit) {
                continue;
            }
            if reach.is_minimum_at(c) && reach.reached.z[c] > t + limit {
                continue; // the least value below is the reach surface's
            }
            let mut best: Option<(f64, usize)> = None;
            for dj in -k..=k {
                for di in -k..=k {
                    let (ii, jj) = (i + di, j + dj);
                    let d = ((di * di + dj * dj) as f64).sqrt() * sim.cell_mm;
                    if ii < 0 || jj < 0 || ii >= nx || jj >= ny || d > tool.radius_mm {
                        continue;
                    }
                    let q = (jj * nx + ii) as usize;
                    let v = cl_at[q] + tool.profile_mm(d);
                    if best.is_none_or(|(b, _)| v < b) {
                        best = Some((v, q));
                    }
                }
            }
            if let Some((_, q)) = best.filter(|(v, _)| *v <= t + limit) {
                chosen.insert(q, cl_at[q]);
            }
        }
    }
    chosen
        .into_iter()
        .map(|(q, z)| {
            let (x, y) = sim.xy(q % sim.nx, q / sim.nx);
            [x, y, z]
        })
        .collect()
}

/// The straight moves of an operation, from above its first point at the
/// safe height (where the previous operation retracted to).
fn segments(moves: &[super::path::Move], safe_z: f64) -> Vec<Segment> {
    let mut out = Vec::with_capacity(moves.len());
    let Some(first) = moves.first() else {
        return out;
    };
    let mut pos = [first.to[0], first.to[1], safe_z];
    for m in moves {
        out.push(Segment {
            from: pos,
            to: m.to,
            rapid: m.rapid,
        });
        pos = m.to;
    }
    out
}

/// Per-operation figures, with the material each removed in the
/// program's simulation.
fn summarise(
    ops: &[Operation],
    removed_mm3: &[f64],
    m: &Machining,
    start: [f64; 3],
) -> Vec<OperationSummary> {
    let mut pos = start;
    let mut prev_tool = None;
    let mut out = Vec::new();
    for (k, o) in ops.iter().enumerate() {
        let t = path_time(pos, &o.moves, m.rapid_mm_per_min);
        let change = if prev_tool != Some(o.tool.number) {
            m.tool_change_s
        } else {
            0.0
        };
        prev_tool = Some(o.tool.number);
        out.push(OperationSummary {
            operation: o.kind,
            tool_number: o.tool.number,
            cutter: o.tool.name.clone(),
            feed_mm_per_min: o.tool.feed_mm_per_min,
            spindle_rpm: o.tool.spindle_rpm,
            path_length_mm: t.feed_length_mm + t.rapid_length_mm,
            feed_length_mm: t.feed_length_mm,
            rapid_length_mm: t.rapid_length_mm,
            time_s: t.feed_time_s + t.rapid_time_s + change,
            removed_mm3: removed_mm3.get(k).copied().unwrap_or(0.0),
        });
        if let Some(last) = o.moves.last() {
            pos = last.to;
        }
    }
    out
}

/// `p` with points inserted along each straight move at most `step`
/// apart. The path is the same (each move is straight already); the
/// points only let a mask cut it at a cell's resolution: a simplified
/// path has its points only where it bends, and one long move on a flat
/// floor that starts outside the mask would otherwise be dropped whole,
/// leaving the floor inside the mask uncut.
fn densified(p: &[[f64; 3]], step: f64) -> Vec<[f64; 3]> {
    let mut out = Vec::with_capacity(p.len());
    for (k, &b) in p.iter().enumerate() {
        if let Some(&a) = k.checked_sub(1).and_then(|j| p.get(j)) {
            let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            let n = (len / step).ceil() as usize;
            for i in 1..n {
                let t = i as f64 / n as f64;
                out.push([
                    a[0] + t * (b[0] - a[0]),
                    a[1] + t * (b[1] - a[1]),
                    a[2] + t * (b[2] - a[2]),
                ]);
            }
        }
        out.push(b);
    }
    out
}

/// The parts of each polyline whose points lie in `mask`'s cells (each
/// move first cut into pieces no longer than a cell).
fn split_to_mask(
    passes: Vec<Vec<[f64; 3]>>,
    mask: &[bool],
    grid: &HeightGrid,
) -> Vec<Vec<[f64; 3]>> {
    let inside = |p: &[f64; 3]| {
        let i = ((p[0] - grid.x0) / grid.cell_mm)
            .round()
            .clamp(0.0, grid.nx as f64 - 1.0) as usize;
        let j = ((p[1] - grid.y0) / grid.cell_mm)
            .round()
            .clamp(0.0, grid.ny as f64 - 1.0) as usize;
        mask[j * grid.nx + i]
    };
    let mut out = Vec::new();
    for p in passes {
        let mut cur: Vec<[f64; 3]> = Vec::new();
        for q in densified(&p, grid.cell_mm) {
            if inside(&q) {
                cur.push(q);
            } else if !cur.is_empty() {
                out.push(std::mem::take(&mut cur));
            }
        }
        if !cur.is_empty() {
            out.push(cur);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_masked_pass_keeps_the_part_of_a_long_move_inside_the_mask() {
        // One straight 10 mm move on a flat floor, the mask the cells with
        // x >= 5: the rest pass must still cut from the mask's edge to the
        // end (a simplified path has no points in between to keep).
        let grid = HeightGrid::level([0.0, 0.0], [10.0, 1.0], 0.2, 0.0);
        let mask: Vec<bool> = (0..grid.nx * grid.ny)
            .map(|k| grid.xy(k % grid.nx, k / grid.nx).0 >= 5.0)
            .collect();
        let pass = vec![[0.0, 0.5, -9.0], [10.0, 0.5, -9.0]];
        let kept = split_to_mask(vec![pass], &mask, &grid);
        assert_eq!(kept.len(), 1, "{kept:?}");
        let (first, last) = (kept[0][0], *kept[0].last().unwrap());
        assert!(
            first[0] <= 5.0 + grid.cell_mm && last[0] == 10.0,
            "{kept:?}"
        );
        assert!(kept[0].iter().all(|p| p[2] == -9.0 && p[0] >= 4.8));
    }
}
