//! The cost model by production quantity: purchased parts at their quantity
//! break; molded parts (urethane per shot, casting labour, cure, drilling and
//! flash removal); tooling (board stock, machining, set-up) amortised over
//! the quantity and the mold's life in shots; assembly time × labour.

use super::bom::{unit_price_at, BomItem, Category, ItemKind};
use super::inputs::{machining_min, MoldFigures, MoldedPart};
use super::{AssemblyPlan, CostRates};
use crate::catalog::Material;
use serde::Serialize;
use std::collections::BTreeMap;

/// The cost of one shot of one part, USD.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShotCost {
    /// Part cast (file stem).
    pub part: String,
    /// Mold it is cast in.
    pub mold: String,
    /// Urethane per shot including sprue and vents, m³.
    pub cast_volume_m3: f64,
    /// Urethane mixed per shot including waste, kg.
    pub mixed_mass_kg: f64,
    /// Urethane, USD.
    pub material_usd: f64,
    /// Casting labour, USD.
    pub casting_labour_usd: f64,
    /// Cure (mold bench time), USD.
    pub cure_usd: f64,
    /// Holes drilled after molding.
    pub drilled_holes: u32,
    /// Drilling and flash removal, USD.
    pub post_molding_usd: f64,
    /// Sum, USD.
    pub total_usd: f64,
}

/// One mold piece's tooling cost.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PieceCost {
    /// Piece name.
    pub name: String,
    /// Stock size, mm.
    pub stock_mm: [f64; 3],
    /// Stock mass, kg.
    pub stock_kg: f64,
    /// Stock, USD.
    pub stock_usd: f64,
    /// Machining time, min.
    pub machining_min: f64,
    /// Where the machining time comes from.
    pub machining_source: &'static str,
    /// Machining, USD.
    pub machining_usd: f64,
    /// Set-up, USD.
    pub setup_usd: f64,
}

/// One mold set's cost.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MoldCost {
    /// Mold name.
    pub name: String,
    /// Part it casts.
    pub part: String,
    /// Its pieces.
    pub pieces: Vec<PieceCost>,
    /// One set, USD.
    pub set_usd: f64,
    /// Where the stock and cast volume come from.
    pub source: String,
}

/// How many sets of one mold a run needs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MoldUse {
    /// Mold name.
    pub mold: String,
    /// Shots the run casts in it (modules, plus end pieces).
    pub shots: u32,
    /// Sets machined: shots over the mold life, rounded up.
    pub sets: u32,
}

/// Cost per module by category, USD.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Breakdown {
    /// Joint servos and battery.
    pub servos_and_battery_usd: f64,
    /// Board parts and switch.
    pub electronics_usd: f64,
    /// Screws, nuts, ball links, rods, ties.
    pub hardware_usd: f64,
    /// Urethane for the three parts.
    pub material_usd: f64,
    /// Casting labour.
    pub casting_labour_usd: f64,
    /// Cure time on the bench.
    pub cure_usd: f64,
    /// Drilling and flash removal.
    pub post_molding_usd: f64,
    /// Tooling amortised over the run.
    pub tooling_usd: f64,
    /// Module assembly and board soldering.
    pub assembly_usd: f64,
}

impl Breakdown {
    /// The reference's "parts" figure: servos, battery, electronics,
    /// hardware and material (shared/spec/module.md: about $70).
    pub fn parts_usd(&self) -> f64 {
        self.servos_and_battery_usd + self.electronics_usd + self.hardware_usd + self.material_usd
    }
    /// Everything, USD.
    pub fn total_usd(&self) -> f64 {
        self.parts_usd()
            + self.casting_labour_usd
            + self.cure_usd
            + self.post_molding_usd
            + self.tooling_usd
            + self.assembly_usd
    }
    /// Each category with its name, in a fixed order (tables and plots).
    pub fn categories(&self) -> [(&'static str, f64); 9] {
        [
            ("servos and battery", self.servos_and_battery_usd),
            ("electronics", self.electronics_usd),
            ("hardware", self.hardware_usd),
            ("material", self.material_usd),
            ("casting labour", self.casting_labour_usd),
            ("cure", self.cure_usd),
            ("post-molding", self.post_molding_usd),
            ("tooling", self.tooling_usd),
            ("assembly", self.assembly_usd),
        ]
    }
}

/// The cost at one production quantity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct QuantityCost {
    /// Modules produced.
    pub quantity: u32,
    /// Robots they make (at least 1).
    pub robots: u32,
    /// Cost per module, USD.
    pub per_module_usd: f64,
    /// Cost per robot: its modules plus the end pieces and end switch, USD.
    pub per_robot_usd: f64,
    /// Per module, by category.
    pub breakdown: Breakdown,
    /// Parts only (the reference's ~$70 figure), per module, USD.
    pub parts_per_module_usd: f64,
    /// The end pieces and end switch of one robot, USD.
    pub robot_end_items_usd: f64,
    /// Mold sets the run needs.
    pub mold_sets: Vec<MoldUse>,
    /// All tooling of the run, USD.
    pub tooling_total_usd: f64,
    /// Items with no price, left out of the figures.
    pub price_unknown: Vec<String>,
}

/// Cost of one shot of each part.
pub fn shot_costs(
    parts: &[MoldedPart],
    molds: &[MoldFigures],
    material: &Material,
    rates: &CostRates,
) -> Vec<ShotCost> {
    let labour_per_s = rates.labour_usd_per_h / 3600.0;
    parts
        .iter()
        .filter_map(|p| {
            let mold = molds.iter().find(|m| m.part == p.name)?;
            let mixed_kg =
                mold.cast_volume_m3 * material.density_kg_m3 / (1.0 - rates.casting_waste_fraction);
            let material_usd = mixed_kg * material.price_usd_per_kg;
            let casting_labour_usd = rates.casting_min_per_shot * 60.0 * labour_per_s;
            let cure_usd = rates.cure_h_per_shot * rates.cure_usd_per_h;
            let post_s = f64::from(p.drilled_holes) * rates.drill_s_per_hole
                + rates.flash_min_per_part * 60.0;
            let post_molding_usd = post_s * labour_per_s;
            Some(ShotCost {
                part: p.name.clone(),
                mold: mold.name.clone(),
                cast_volume_m3: mold.cast_volume_m3,
                mixed_mass_kg: mixed_kg,
                material_usd,
                casting_labour_usd,
                cure_usd,
                drilled_holes: p.drilled_holes,
                post_molding_usd,
                total_usd: material_usd + casting_labour_usd + cure_usd + post_molding_usd,
            })
        })
        .collect()
}

/// Cost of one set of each mold.
pub fn mold_costs(molds: &[MoldFigures], tooling: &Material, rates: &CostRates) -> Vec<MoldCost> {
    molds
        .iter()
        .map(|m| {
            let pieces: Vec<PieceCost> = m
                .pieces
                .iter()
                .map(|p| {
                    let stock_kg =
                        p.stock_mm.iter().product::<f64>() * 1e-9 * tooling.density_kg_m3;
                    let (minutes, source) = machining_min(p, rates);
                    PieceCost {
                        name: p.name.clone(),
                        stock_mm: p.stock_mm,
                        stock_kg,
                        stock_usd: stock_kg * tooling.price_usd_per_kg,
                        machining_min: minutes,
                        machining_source: source,
                        machining_usd: minutes / 60.0 * rates.machine_usd_per_h,
                        setup_usd: rates.machine_setup_h_per_piece * rates.machine_usd_per_h,
                    }
                })
                .collect();
            MoldCost {
                name: m.name.clone(),
                part: m.part.clone(),
                set_usd: pieces
                    .iter()
                    .map(|p| p.stock_usd + p.machining_usd + p.setup_usd)
                    .sum(),
                pieces,
                source: m.source.clone(),
            }
        })
        .collect()
}

/// Everything [`quantity_cost`] reads, computed once.
pub struct CostBasis<'a> {
    /// BOM items.
    pub items: &'a [BomItem],
    /// One shot of each part.
    pub shots: &'a [ShotCost],
    /// One set of each mold.
    pub molds: &'a [MoldCost],
    /// The module's assembly.
    pub assembly: &'a AssemblyPlan,
    /// Modules per robot.
    pub modules_per_robot: u32,
    /// The rates.
    pub rates: &'a CostRates,
}

/// The cost of a run of `quantity` modules.
pub fn quantity_cost(b: &CostBasis, quantity: u32) -> QuantityCost {
    let robots = super::bom::robots_for(quantity, b.modules_per_robot);
    let shot_usd: BTreeMap<String, f64> = b
        .shots
        .iter()
        .map(|s| (s.part.clone(), s.total_usd))
        .collect();
    let mut br = Breakdown::default();
    let mut price_unknown = Vec::new();
    let mut end_items = 0.0;
    for it in b.items {
        let unit = unit_price_at(it, quantity, robots, &shot_usd);
        let Some(unit) = unit else {
            price_unknown.push(it.key.clone());
            continue;
        };
        end_items += f64::from(it.robot_extra) * unit;
        if it.kind == ItemKind::Made {
            continue; // molded parts are costed by their shots below
        }
        let ext = f64::from(it.per_module) * unit;
        match it.category {
            Category::ServosAndBattery => br.servos_and_battery_usd += ext,
            Category::Electronics => br.electronics_usd += ext,
            Category::Hardware | Category::Molded => br.hardware_usd += ext,
        }
    }
    for s in b.shots {
        br.material_usd += s.material_usd;
        br.casting_labour_usd += s.casting_labour_usd;
        br.cure_usd += s.cure_usd;
        br.post_molding_usd += s.post_molding_usd;
    }
    let (mold_sets, tooling_total_usd) = tooling(b, quantity, robots);
    br.tooling_usd = tooling_total_usd / f64::from(quantity);
    br.assembly_usd = (b.assembly.module_assembly_s + b.assembly.board_soldering_s)
        * b.rates.labour_usd_per_h
        / 3600.0;
    let per_module = br.total_usd();
    QuantityCost {
        quantity,
        robots,
        per_module_usd: per_module,
        per_robot_usd: per_module * f64::from(b.modules_per_robot) + end_items,
        parts_per_module_usd: br.parts_usd(),
        breakdown: br,
        robot_end_items_usd: end_items,
        mold_sets,
        tooling_total_usd,
        price_unknown,
    }
}

/// Sets of each mold and the run's tooling, USD. A mold casts one shot per
/// module; the stage-1 molds also cast the robots' end pieces. A set lasts
/// `mold_life_shots`; past that another set is machined.
fn tooling(b: &CostBasis, quantity: u32, robots: u32) -> (Vec<MoldUse>, f64) {
    let end_shots = |part: &str| -> u32 {
        b.items
            .iter()
            .filter(|it| matches!(&it.pricing, super::bom::Pricing::Made(p) if p == part))
            .map(|it| it.robot_extra * robots)
            .sum()
    };
    let life = b.rates.mold_life_shots;
    let mut total = 0.0;
    let uses = b
        .molds
        .iter()
        .map(|m| {
            let shots = quantity + end_shots(&m.part);
            let sets = (f64::from(shots) / life).ceil().max(1.0) as u32;
            total += f64::from(sets) * m.set_usd;
            MoldUse {
                mold: m.name.clone(),
                shots,
                sets,
            }
        })
        .collect();
    (uses, total)
}
