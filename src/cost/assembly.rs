//! Assembly operations with their times, and the Boothroyd-Dewhurst
//! design-efficiency index: theoretical minimum part count (a part is
//! needed only if it moves relative to the others, must be of another
//! material, or must be separate for assembly or service) × the ideal time
//! per part / the total assembly time.

use super::CostRates;
use crate::catalog::Electronic;
use crate::design::ResolvedDesign;
use serde::Serialize;
use std::collections::BTreeMap;

/// Leads soldered per servo: signal, supply, ground.
const SERVO_LEADS: u32 = 3;
/// Leads soldered per battery pack: plus and minus.
const BATTERY_LEADS: u32 = 2;
/// Terminals soldered on the 3-way switch: common and two throws.
const SWITCH_TERMINALS: u32 = 3;
/// Bus-wire joints per module (supply in and out along the robot).
const BUS_JOINTS: u32 = 2;

/// One assembly operation of a module.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AssemblyOp {
    /// What is done.
    pub name: String,
    /// How many times per module.
    pub count: u32,
    /// Time per operation, s.
    pub seconds_each: f64,
    /// The catalog rate the time comes from.
    pub rate: &'static str,
    /// True for module assembly (counted in the DFA index); false for the
    /// board's own soldering, a sub-assembly.
    pub module_assembly: bool,
}

impl AssemblyOp {
    /// Total time, s.
    pub fn seconds(&self) -> f64 {
        f64::from(self.count) * self.seconds_each
    }
}

/// A part in the design-efficiency count.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DfaPart {
    /// The part.
    pub name: String,
    /// Pieces per module.
    pub count: u32,
    /// How many of them are theoretically necessary.
    pub essential: u32,
    /// Which criterion makes it necessary, or why it is not.
    pub reason: &'static str,
}

/// The module's assembly and its design efficiency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AssemblyPlan {
    /// Every operation.
    pub ops: Vec<AssemblyOp>,
    /// Module assembly time, s (the DFA total).
    pub module_assembly_s: f64,
    /// Board soldering time, s.
    pub board_soldering_s: f64,
    /// The parts counted.
    pub dfa_parts: Vec<DfaPart>,
    /// Parts per module (the board counts once, as a sub-assembly).
    pub part_count: u32,
    /// Theoretical minimum part count.
    pub theoretical_min_parts: u32,
    /// Ideal time per necessary part, s.
    pub ideal_s_per_part: f64,
    /// Design-efficiency index: N_min × ideal time / module assembly time.
    pub dfa_index: f64,
}

fn hardware_count(design: &ResolvedDesign, kind: &str) -> u32 {
    design
        .hardware
        .iter()
        .filter(|h| h.item.kind == kind)
        .map(|h| h.qty)
        .sum()
}

/// The module's operations, from its components and hardware.
pub fn assembly_plan(
    design: &ResolvedDesign,
    servos: u32,
    board_parts: &BTreeMap<String, Electronic>,
    rates: &CostRates,
) -> AssemblyPlan {
    let op = |name: &str, count, seconds_each, rate, module_assembly| AssemblyOp {
        name: name.to_string(),
        count,
        seconds_each,
        rate,
        module_assembly,
    };
    let r = rates;
    let hw = |k| hardware_count(design, k);
    let wiring = servos * SERVO_LEADS + BATTERY_LEADS + SWITCH_TERMINALS + BUS_JOINTS;
    let board_joints: u32 = design
        .board
        .parts
        .iter()
        .filter_map(|(k, n)| board_parts.get(k).map(|e| e.pins * n))
        .sum();
    let ops = vec![
        op(
            "flex the U-joint free",
            1,
            r.joint_flex_s,
            "joint_flex_s",
            true,
        ),
        op("place a servo", servos, r.place_s, "place_s", true),
        op("place the battery", 1, r.place_s, "place_s", true),
        op("place the board", 1, r.place_s, "place_s", true),
        op("place the switch", 1, r.place_s, "place_s", true),
        op(
            "drive a screw into its nut",
            hw("screw"),
            r.screw_s,
            "screw_s",
            true,
        ),
        op(
            "screw in a ball stud",
            hw("ball_stud"),
            r.ball_stud_s,
            "ball_stud_s",
            true,
        ),
        op(
            "fit a push-rod with its ball links",
            hw("rod"),
            r.push_rod_s,
            "push_rod_s",
            true,
        ),
        op("pull a cable tie", hw("tie"), r.tie_s, "tie_s", true),
        op(
            "solder a wiring joint (servo, battery, switch, bus)",
            wiring,
            r.solder_s_per_joint,
            "solder_s_per_joint",
            true,
        ),
        op(
            "solder a board-part lead",
            board_joints,
            r.solder_s_per_joint,
            "solder_s_per_joint",
            false,
        ),
    ];
    let sum = |module: bool| -> f64 {
        ops.iter()
            .filter(|o| o.module_assembly == module)
            .map(AssemblyOp::seconds)
            .sum()
    };
    let (module_s, board_s) = (sum(true), sum(false));
    let dfa_parts = dfa_parts(design, servos);
    let part_count = dfa_parts.iter().map(|p| p.count).sum();
    let n_min = dfa_parts.iter().map(|p| p.essential).sum::<u32>();
    AssemblyPlan {
        dfa_index: if module_s > 0.0 {
            f64::from(n_min) * r.dfa_ideal_s_per_part / module_s
        } else {
            0.0
        },
        ops,
        module_assembly_s: module_s,
        board_soldering_s: board_s,
        dfa_parts,
        part_count,
        theoretical_min_parts: n_min,
        ideal_s_per_part: r.dfa_ideal_s_per_part,
    }
}

/// Each part with the three Boothroyd-Dewhurst questions answered.
fn dfa_parts(design: &ResolvedDesign, servos: u32) -> Vec<DfaPart> {
    let part = |name: &str, count, essential, reason| DfaPart {
        name: name.to_string(),
        count,
        essential,
        reason,
    };
    let hw = |k| hardware_count(design, k);
    vec![
        part(
            "casing half 1",
            1,
            1,
            "moves relative to the cross (pitch joint)",
        ),
        part("U-joint cross", 1, 1, "moves relative to both halves"),
        part(
            "casing half 2",
            1,
            1,
            "moves relative to the cross (yaw joint)",
        ),
        part(
            "servo",
            servos,
            servos,
            "separate for service: a purchased actuator",
        ),
        part(
            "battery",
            1,
            1,
            "separate for service (charging, replacement)",
        ),
        part("board", 1, 1, "another material (electronics)"),
        part("switch", 1, 1, "separate for service; its lever moves"),
        part(
            "push-rod",
            hw("rod"),
            hw("rod"),
            "moves relative to both halves",
        ),
        part(
            "ball-link socket",
            hw("ball_link"),
            0,
            "could be integral with the rod end",
        ),
        part(
            "ball stud",
            hw("ball_stud"),
            0,
            "could be molded into the horn and the lever",
        ),
        part("screw", hw("screw"), 0, "fastener only"),
        part("nut", hw("nut"), 0, "fastener only"),
        part("cable tie", hw("tie"), 0, "fastener only"),
    ]
}
