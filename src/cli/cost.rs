//! `modgen cost`: the bill of materials and the cost per module and per
//! robot by quantity, from the module built in memory.

use super::{print_json, CliError, DesignFlags};
use crate::cost::{cost_json, cost_report, CostInputs, CostRates, CostReport};
use crate::pipeline::build;
use clap::Args;

/// Arguments of `modgen cost`.
#[derive(Debug, Args)]
pub struct CostArgs {
    /// The design.
    #[command(flatten)]
    pub design: DesignFlags,
    /// Production quantity in modules, added to 1, 10, 100, 1000; the BOM is
    /// priced at it (default: one robot's modules).
    #[arg(long, value_name = "N")]
    pub quantity: Option<u64>,
    /// Print one JSON document (cost.json and the BOM) instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// The rates of the catalog and the checked quantity: bad input here is exit
/// code 2 before anything is built or written.
pub(crate) fn cost_setup(
    catalog: &crate::catalog::Catalog,
    quantity: Option<u64>,
) -> Result<(CostRates, Option<u32>), CliError> {
    let rates = CostRates::from_catalog(catalog).map_err(|e| CliError::Input(e.to_string()))?;
    let q = quantity
        .map(crate::cost::check_quantity)
        .transpose()
        .map_err(|e| CliError::Input(e.to_string()))?;
    Ok((rates, q))
}

/// Runs `modgen cost`.
pub fn run(args: CostArgs) -> Result<(), CliError> {
    let (catalog, design) = args.design.resolve()?;
    let (rates, quantity) = cost_setup(&catalog, args.quantity)?;
    let output = build(&design).map_err(|e| CliError::Failed(format!("geometry: {e}")))?;
    let report = cost_report(&CostInputs {
        design: &design,
        parts: &output.parts,
        board_parts: &catalog.electronics,
        rates: &rates,
        molds: None,
        quantity,
    })
    .map_err(|e| CliError::Input(e.to_string()))?;
    if args.json {
        let mut doc = cost_json(&report);
        doc["bom"] = serde_json::to_value(&report.bom).unwrap_or_default();
        return print_json(&doc);
    }
    print_table(&report);
    Ok(())
}

fn money(v: f64) -> String {
    format!("{v:>9.2}")
}

/// The text table `modgen cost` prints.
pub fn print_table(r: &CostReport) {
    println!("modgen cost: USD per module and per robot by production quantity (modules)");
    println!(
        "  {:>8} {:>9} {:>10} | {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "quantity",
        "/module",
        "/robot",
        "srv+batt",
        "electr.",
        "hw+mat",
        "casting",
        "tooling",
        "post-mld",
        "assembly"
    );
    for q in &r.quantities {
        let b = &q.breakdown;
        println!(
            "  {:>8} {} {:>10.2} | {} {} {} {} {} {} {}",
            q.quantity,
            money(q.per_module_usd),
            q.per_robot_usd,
            money(b.servos_and_battery_usd),
            money(b.electronics_usd),
            money(b.hardware_usd + b.material_usd),
            money(b.casting_labour_usd + b.cure_usd),
            money(b.tooling_usd),
            money(b.post_molding_usd),
            money(b.assembly_usd),
        );
    }
    let c = r.chosen();
    println!(
        "  parts per module at {}: {:.2} (servos and battery {:.2}, electronics {:.2}, hardware and material {:.2}; the reference quotes about 70 = 50 + 10 + 10)",
        c.quantity,
        c.parts_per_module_usd,
        c.breakdown.servos_and_battery_usd,
        c.breakdown.electronics_usd,
        c.breakdown.hardware_usd + c.breakdown.material_usd
    );
    let sets: Vec<String> = c
        .mold_sets
        .iter()
        .map(|m| format!("{} x{} ({} shots)", m.mold, m.sets, m.shots))
        .collect();
    println!("  mold sets at {}: {}", c.quantity, sets.join(", "));
    let a = &r.assembly;
    println!(
        "  assembly: {:.0} s per module ({:.0} s board soldering); {} parts, theoretical minimum {}; DFA index {:.3}",
        a.module_assembly_s, a.board_soldering_s, a.part_count, a.theoretical_min_parts, a.dfa_index
    );
    println!("  molds: {}", r.sources.molds);
    println!("  machining: {}", r.sources.machining);
    println!(
        "  BOM at {} modules: {} lines per robot, {:.2} per module, {:.2} per robot",
        r.bom.quantity_modules,
        r.bom.robot.len(),
        r.bom.module_total_usd,
        r.bom.robot_total_usd
    );
    if let Some(caveat) = &r.bom.caveat {
        println!("  caveat: {caveat}");
    }
}
