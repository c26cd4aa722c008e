//! Bill of materials, manufacturing cost by quantity, and the
//! Boothroyd-Dewhurst design-efficiency index.
//!
//! # Purpose and design
//! The molded design's point is low cost and few assembly operations; this
//! stage makes both numbers visible and comparable across designs and
//! quantities. It reads plain data only: the resolved design (components,
//! hardware, materials), the parts (volumes, surfaces, drilled holes), the
//! catalog's board parts and rates ([`CostRates`], every one with its
//! source), and, when those stages have run, the molds (cast volume per
//! shot, tooling-board stock per piece) and the toolpaths (machining time
//! per piece). Without them it says so and uses documented fallbacks
//! ([`fallback_molds`], [`machining_min`]); every figure in the outputs
//! names its source.
//!
//! Quantities count modules produced; a robot is `design.modules` modules
//! plus two end pieces and an extra end switch, bought per robot.

mod assembly;
mod bom;
mod error;
mod inputs;
mod model;
mod rates;

pub use assembly::{assembly_plan, AssemblyOp, AssemblyPlan, DfaPart};
pub use bom::{
    bom_csv, bom_items, price_bom, robots_for, unit_price_at, Bom, BomItem, BomLine, Category,
    ItemKind, Pricing,
};
pub use error::CostError;
pub use inputs::{
    apply_machining_times, fallback_molds, machining_min, molded_parts, molds_from_set,
    MoldFigures, MoldPiece, MoldedPart,
};
pub use model::{
    mold_costs, quantity_cost, shot_costs, Breakdown, CostBasis, MoldCost, MoldUse, PieceCost,
    QuantityCost, ShotCost,
};
pub use rates::{CostRates, RATE_NAMES};

use crate::catalog::Electronic;
use crate::design::ResolvedDesign;
use crate::parts::{ComponentKind, ModuleParts};
use serde::Serialize;
use std::collections::BTreeMap;

/// The quantities every cost report holds, modules.
pub const STANDARD_QUANTITIES: [u32; 4] = [1, 10, 100, 1000];

/// What the cost stage reads.
#[derive(Debug, Clone, Copy)]
pub struct CostInputs<'a> {
    /// The resolved design.
    pub design: &'a ResolvedDesign,
    /// The parts.
    pub parts: &'a ModuleParts,
    /// The catalog's board parts (`[[electronic]]`), by name.
    pub board_parts: &'a BTreeMap<String, Electronic>,
    /// The rates.
    pub rates: &'a CostRates,
    /// The molds, when the molds stage has run; `None` uses [`fallback_molds`].
    pub molds: Option<&'a [MoldFigures]>,
    /// The quantity the BOM is priced at and the summary quotes, modules;
    /// `None`: one robot's modules. Added to [`STANDARD_QUANTITIES`].
    pub quantity: Option<u32>,
}

/// Where each kind of figure came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FigureSources {
    /// Cast volume per shot and the tooling-board stock.
    pub molds: String,
    /// Machining time per mold piece.
    pub machining: String,
    /// Purchased prices.
    pub prices: &'static str,
    /// Rates.
    pub rates: &'static str,
}

/// The cost stage's output.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CostReport {
    /// The quantity the BOM and the headline use, modules.
    pub chosen_quantity: u32,
    /// Cost at each quantity, ascending.
    pub quantities: Vec<QuantityCost>,
    /// The BOM priced at the chosen quantity.
    pub bom: Bom,
    /// One shot of each part.
    pub shots: Vec<ShotCost>,
    /// One set of each mold.
    pub molds: Vec<MoldCost>,
    /// Assembly operations and the design-efficiency index.
    pub assembly: AssemblyPlan,
    /// Where the figures come from.
    pub sources: FigureSources,
    /// The rates used, with their sources.
    pub rates: CostRates,
}

impl CostReport {
    /// The cost at the chosen quantity.
    pub fn chosen(&self) -> &QuantityCost {
        self.quantities
            .iter()
            .find(|q| q.quantity == self.chosen_quantity)
            .unwrap_or(&self.quantities[0])
    }
}

/// Checks a user's production quantity.
pub fn check_quantity(q: u64) -> Result<u32, CostError> {
    match u32::try_from(q) {
        Ok(v) if v >= 1 => Ok(v),
        _ => Err(CostError::BadQuantity { value: q }),
    }
}

/// Runs the cost stage.
pub fn cost_report(inp: &CostInputs) -> Result<CostReport, CostError> {
    let d = inp.design;
    let modules = d.modules.max(1);
    let chosen = check_quantity(u64::from(inp.quantity.unwrap_or(modules)))?;
    let parts = molded_parts(inp.parts);
    // The molds stage's figures where it built a mold; the fallback
    // estimate for a part it has none for (the stage-2 cross mold).
    let mut molds: Vec<MoldFigures> = inp.molds.map(<[MoldFigures]>::to_vec).unwrap_or_default();
    for f in fallback_molds(&parts, inp.rates) {
        if !molds.iter().any(|m| m.part == f.part) {
            molds.push(f);
        }
    }
    let molds: &[MoldFigures] = &molds;
    let items = bom_items(d, inp.parts, inp.board_parts);
    let shots = shot_costs(&parts, molds, &d.material, inp.rates);
    let mold_sets = mold_costs(molds, &d.tooling_material, inp.rates);
    let servos = inp
        .parts
        .components
        .iter()
        .filter(|c| c.kind == ComponentKind::Servo)
        .count() as u32;
    let assembly = assembly_plan(d, servos, inp.board_parts, inp.rates);
    let basis = CostBasis {
        items: &items,
        shots: &shots,
        molds: &mold_sets,
        assembly: &assembly,
        modules_per_robot: modules,
        rates: inp.rates,
    };
    let mut qs: Vec<u32> = STANDARD_QUANTITIES.to_vec();
    qs.push(chosen);
    qs.sort_unstable();
    qs.dedup();
    let quantities = qs.iter().map(|&q| quantity_cost(&basis, q)).collect();
    let shot_usd = shots
        .iter()
        .map(|s| (s.part.clone(), s.total_usd))
        .collect();
    let machining = if mold_sets
        .iter()
        .flat_map(|m| &m.pieces)
        .all(|p| p.machining_source == "toolpaths")
    {
        "toolpaths (machining time per piece)".to_string()
    } else {
        format!(
            "fallback until the toolpaths run: roughing the removed volume at {} cm3/min plus finishing the cavity surface at {} cm2/min",
            inp.rates.roughing_cm3_per_min, inp.rates.finishing_cm2_per_min
        )
    };
    Ok(CostReport {
        chosen_quantity: chosen,
        quantities,
        bom: price_bom(&items, chosen, modules, &shot_usd),
        sources: FigureSources {
            molds: molds
                .first()
                .map_or_else(String::new, |m| m.source.clone()),
            machining,
            prices: "catalog price breaks at the run's purchase quantity (modules × per-module count + robots × end items)",
            rates: "catalog [[rate]] entries (src/catalog/data/rates.toml, or the user's --catalog file)",
        },
        shots,
        molds: mold_sets,
        assembly,
        rates: inp.rates.clone(),
    })
}

/// The `reports/cost.json` document.
pub fn cost_json(r: &CostReport) -> serde_json::Value {
    let quantities: Vec<serde_json::Value> = r
        .quantities
        .iter()
        .map(|q| {
            let b = &q.breakdown;
            serde_json::json!({
                "quantity": q.quantity,
                "robots": q.robots,
                "per_module_usd": q.per_module_usd,
                "per_robot_usd": q.per_robot_usd,
                "parts_per_module_usd": q.parts_per_module_usd,
                "breakdown": b,
                "reference_split_usd": {
                    "servos_and_battery": b.servos_and_battery_usd,
                    "electronics": b.electronics_usd,
                    "hardware_and_material": b.hardware_usd + b.material_usd,
                },
                "robot_end_items_usd": q.robot_end_items_usd,
                "mold_sets": q.mold_sets,
                "tooling_total_usd": q.tooling_total_usd,
                "price_unknown": q.price_unknown,
            })
        })
        .collect();
    serde_json::json!({
        "unit": "USD; quantity counts modules produced",
        "chosen_quantity": r.chosen_quantity,
        "quantities": quantities,
        "caveat": r.bom.caveat,
        "shots": r.shots,
        "molds": r.molds,
        "assembly": r.assembly,
        "sources": r.sources,
        "rates": r.rates,
    })
}
