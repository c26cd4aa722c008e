//! The bill of materials: every purchased item (servos, battery, board
//! parts, switch, hardware) and every made item (casing halves, cross) per
//! module and per robot (the modules plus the end pieces and the extra end
//! switch), priced at a production quantity.

use crate::catalog::{unit_price, Electronic, PriceBreak, Provenance};
use crate::design::ResolvedDesign;
use crate::parts::{ComponentKind, ModuleParts};
use serde::Serialize;
use std::collections::BTreeMap;

/// Bought or made.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ItemKind {
    /// Bought ready-made.
    Purchased,
    /// Cast in our molds.
    Made,
}

/// The reference's cost categories (shared/spec/module.md: servos plus
/// battery, electronics, hardware plus material).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Category {
    /// Joint servos and the battery pack.
    ServosAndBattery,
    /// Board parts and the switch.
    Electronics,
    /// Screws, nuts, ball links, rods, ties.
    Hardware,
    /// Molded parts (material and casting).
    Molded,
}

/// How an item's unit price is found.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Pricing {
    /// Catalog price breaks.
    Breaks(Vec<PriceBreak>),
    /// A made part: the cost of one shot of the named part.
    Made(String),
    /// No price known: shown as "price unknown", never as zero.
    Unknown,
}

/// One item before pricing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BomItem {
    /// Catalog key or part name.
    pub key: String,
    /// Bought or made.
    pub kind: ItemKind,
    /// Cost category.
    pub category: Category,
    /// Where it goes in the module (roles or designators).
    pub reference: String,
    /// What it is.
    pub description: String,
    /// Pieces per module.
    pub per_module: u32,
    /// Pieces per robot beyond its modules (end pieces, the end switch).
    pub robot_extra: u32,
    /// Manufacturer, where the catalog has one.
    pub manufacturer: Option<String>,
    /// Manufacturer part number, where the catalog has one.
    pub mpn: Option<String>,
    /// How it is priced.
    pub pricing: Pricing,
    /// Where the item and its price come from.
    pub source: String,
}

/// One priced line.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BomLine {
    /// Item number (the same item has the same number in both lists).
    pub item: u32,
    /// Bought or made.
    pub kind: ItemKind,
    /// Cost category.
    pub category: Category,
    /// Catalog key or part name.
    pub key: String,
    /// Quantity in this list.
    pub qty: u32,
    /// Unit of the quantity.
    pub unit: &'static str,
    /// Roles or designators.
    pub reference: String,
    /// Description.
    pub description: String,
    /// Manufacturer.
    pub manufacturer: Option<String>,
    /// Manufacturer part number.
    pub mpn: Option<String>,
    /// Unit price at the production quantity, USD; `None`: price unknown.
    pub unit_price_usd: Option<f64>,
    /// `qty × unit price`, USD; `None`: price unknown.
    pub extended_usd: Option<f64>,
    /// Source.
    pub source: String,
}

/// The priced bill of materials at one production quantity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bom {
    /// Modules produced (the quantity prices are taken at).
    pub quantity_modules: u32,
    /// Robots those modules make, at least 1 (end items are bought per robot).
    pub robots: u32,
    /// Modules per robot.
    pub modules_per_robot: u32,
    /// One module's items.
    pub module: Vec<BomLine>,
    /// One robot's items.
    pub robot: Vec<BomLine>,
    /// Sum of the module's known extended prices, USD.
    pub module_total_usd: f64,
    /// Sum of the robot's known extended prices, USD.
    pub robot_total_usd: f64,
    /// Items with no price (excluded from the totals).
    pub price_unknown: Vec<String>,
    /// What the totals leave out, when anything.
    pub caveat: Option<String>,
}

fn source_of(kind: &str, name: &str, p: &Provenance) -> String {
    let base = match &p.source {
        Some(s) if !s.is_empty() => s.clone(),
        _ => "estimate".to_string(),
    };
    let price_est = p.estimate || p.estimated.iter().any(|f| f == "price_usd");
    format!(
        "catalog {kind} '{name}': {base}{}",
        if price_est { "; price estimated" } else { "" }
    )
}

fn roles(parts: &ModuleParts, kind: ComponentKind) -> (u32, String) {
    let names: Vec<&str> = parts
        .components
        .iter()
        .filter(|c| c.kind == kind)
        .map(|c| c.name.as_str())
        .collect();
    (names.len() as u32, names.join(", "))
}

/// The module's and robot's items, unpriced, in a fixed order: servos and
/// battery, electronics, hardware, molded parts, end items.
pub fn bom_items(
    design: &ResolvedDesign,
    parts: &ModuleParts,
    board_parts: &BTreeMap<String, Electronic>,
) -> Vec<BomItem> {
    let mut items = Vec::new();
    let purchased = |key: &str, category, reference: String, description: &str, n: u32| BomItem {
        key: key.to_string(),
        kind: ItemKind::Purchased,
        category,
        reference,
        description: description.to_string(),
        per_module: n,
        robot_extra: 0,
        manufacturer: None,
        mpn: None,
        pricing: Pricing::Unknown,
        source: String::new(),
    };
    let s = &design.servo;
    let (n, r) = roles(parts, ComponentKind::Servo);
    items.push(BomItem {
        manufacturer: s.manufacturer.clone(),
        mpn: s.mpn.clone(),
        pricing: Pricing::Breaks(s.price_usd.clone()),
        source: source_of("servo", &s.name, &s.provenance),
        ..purchased(&s.name, Category::ServosAndBattery, r, &s.model, n)
    });
    let b = &design.battery;
    let (n, r) = roles(parts, ComponentKind::Battery);
    items.push(BomItem {
        manufacturer: b.manufacturer.clone(),
        mpn: b.mpn.clone(),
        pricing: Pricing::Breaks(b.price_usd.clone()),
        source: source_of("battery", &b.name, &b.provenance),
        ..purchased(&b.name, Category::ServosAndBattery, r, &b.model, n)
    });
    board_items(design, parts, board_parts, &mut items, &purchased);
    let sw = &design.switch;
    let (n, r) = roles(parts, ComponentKind::Switch);
    items.push(BomItem {
        manufacturer: sw.manufacturer.clone(),
        mpn: sw.mpn.clone(),
        pricing: Pricing::Breaks(sw.price_usd.clone()),
        source: source_of("switch", &sw.name, &sw.provenance),
        robot_extra: 1,
        ..purchased(&sw.name, Category::Electronics, r, &sw.model, n)
    });
    for h in &design.hardware {
        let it = &h.item;
        items.push(BomItem {
            manufacturer: it.manufacturer.clone(),
            mpn: it.mpn.clone(),
            pricing: Pricing::Breaks(it.price_usd.clone()),
            source: source_of("hardware", &it.name, &it.provenance),
            ..purchased(
                &it.name,
                Category::Hardware,
                h.role.clone(),
                &it.model,
                h.qty,
            )
        });
    }
    made_items(design, parts, &mut items);
    items
}

/// The board as its parts (each a catalog `[[electronic]]` entry, or "price
/// unknown" when the catalog has none), or as one populated board when its
/// entry lists no parts.
fn board_items(
    design: &ResolvedDesign,
    parts: &ModuleParts,
    board_parts: &BTreeMap<String, Electronic>,
    items: &mut Vec<BomItem>,
    purchased: &dyn Fn(&str, Category, String, &str, u32) -> BomItem,
) {
    let board = &design.board;
    let (boards, r) = roles(parts, ComponentKind::Board);
    if board.parts.is_empty() {
        items.push(BomItem {
            manufacturer: board.manufacturer.clone(),
            mpn: board.mpn.clone(),
            pricing: Pricing::Breaks(board.price_usd.clone()),
            source: source_of("board", &board.name, &board.provenance),
            ..purchased(&board.name, Category::Electronics, r, &board.model, boards)
        });
        return;
    }
    for (key, count) in &board.parts {
        let reference = format!("{r}: {key}");
        let item = match board_parts.get(key) {
            Some(e) => BomItem {
                manufacturer: e.manufacturer.clone(),
                mpn: e.mpn.clone(),
                pricing: if e.price_usd.is_empty() {
                    Pricing::Unknown
                } else {
                    Pricing::Breaks(e.price_usd.clone())
                },
                source: source_of("electronic", &e.name, &e.provenance),
                ..purchased(
                    key,
                    Category::Electronics,
                    reference,
                    &e.model,
                    count * boards,
                )
            },
            None => BomItem {
                source: format!(
                    "board '{}' lists it; no [[electronic]] entry in the catalog",
                    board.name
                ),
                ..purchased(key, Category::Electronics, reference, key, count * boards)
            },
        };
        items.push(item);
    }
}

fn made_items(design: &ResolvedDesign, parts: &ModuleParts, items: &mut Vec<BomItem>) {
    let made = |key: &str, description: String, per_module, robot_extra, shot: &str| {
        BomItem {
        key: key.to_string(),
        kind: ItemKind::Made,
        category: Category::Molded,
        reference: key.to_string(),
        description,
        per_module,
        robot_extra,
        manufacturer: None,
        mpn: None,
        pricing: Pricing::Made(shot.to_string()),
        source: format!(
            "made: one shot of {} ({}) in the {} mold: urethane, casting labour, cure, post-molding (cost.json)",
            shot, design.material.name, shot
        ),
    }
    };
    for p in parts.parts() {
        let stem = p.kind.file_stem();
        items.push(made(
            stem,
            format!("{stem}, cast {}", design.material.model),
            1,
            0,
            stem,
        ));
    }
    // The dummy end pieces (shared/spec/module.md) keep every link the same:
    // they stand in for the half they replace (export/urdf.rs), so each is one
    // shot of that half's stage-1 mold.
    items.push(made(
        "end_piece_tail",
        "tail end piece: a casing half 2 shot, no components".into(),
        0,
        1,
        "casing_2",
    ));
    items.push(made(
        "end_piece_head",
        "head end piece: a casing half 1 shot, no components".into(),
        0,
        1,
        "casing_1",
    ));
}

/// Robots that `quantity` modules make, at least one.
pub fn robots_for(quantity: u32, modules_per_robot: u32) -> u32 {
    quantity.div_ceil(modules_per_robot.max(1)).max(1)
}

/// The unit price of `item` when `quantity` modules (and the robots they
/// make) are produced: the break for the whole purchase; a made item's
/// price is its shot cost from `shot_usd` (by part name).
pub fn unit_price_at(
    item: &BomItem,
    quantity: u32,
    robots: u32,
    shot_usd: &BTreeMap<String, f64>,
) -> Option<f64> {
    match &item.pricing {
        Pricing::Breaks(b) if !b.is_empty() => {
            let bought = item.per_module * quantity + item.robot_extra * robots;
            Some(unit_price(b, bought))
        }
        Pricing::Made(part) => shot_usd.get(part).copied(),
        _ => None,
    }
}

/// Prices `items` for a run of `quantity` modules.
pub fn price_bom(
    items: &[BomItem],
    quantity: u32,
    modules_per_robot: u32,
    shot_usd: &BTreeMap<String, f64>,
) -> Bom {
    let robots = robots_for(quantity, modules_per_robot);
    let line = |i: usize, it: &BomItem, qty: u32| {
        let unit = unit_price_at(it, quantity, robots, shot_usd);
        BomLine {
            item: i as u32 + 1,
            kind: it.kind,
            category: it.category,
            key: it.key.clone(),
            qty,
            unit: "pcs",
            reference: it.reference.clone(),
            description: it.description.clone(),
            manufacturer: it.manufacturer.clone(),
            mpn: it.mpn.clone(),
            unit_price_usd: unit,
            extended_usd: unit.map(|u| u * f64::from(qty)),
            source: it.source.clone(),
        }
    };
    let module: Vec<BomLine> = items
        .iter()
        .enumerate()
        .filter(|(_, it)| it.per_module > 0)
        .map(|(i, it)| line(i, it, it.per_module))
        .collect();
    let robot: Vec<BomLine> = items
        .iter()
        .enumerate()
        .map(|(i, it)| line(i, it, it.per_module * modules_per_robot + it.robot_extra))
        .filter(|l| l.qty > 0)
        .collect();
    let total = |lines: &[BomLine]| lines.iter().filter_map(|l| l.extended_usd).sum::<f64>();
    let price_unknown: Vec<String> = robot
        .iter()
        .filter(|l| l.unit_price_usd.is_none())
        .map(|l| l.key.clone())
        .collect();
    let caveat = (!price_unknown.is_empty()).then(|| {
        format!(
            "totals exclude {} item(s) with price unknown: {}",
            price_unknown.len(),
            price_unknown.join(", ")
        )
    });
    Bom {
        quantity_modules: quantity,
        robots,
        modules_per_robot,
        module_total_usd: total(&module),
        robot_total_usd: total(&robot),
        module,
        robot,
        price_unknown,
        caveat,
    }
}

/// The CSV a spreadsheet or an inventory tool imports: one header row, then
/// the robot's lines (RFC 4180 quoting).
pub fn bom_csv(bom: &Bom) -> String {
    let mut s = String::from(
        "Item,Qty,Reference,Description,Manufacturer,MPN,Unit price,Extended price,Source\n",
    );
    let money = |v: Option<f64>| v.map_or("price unknown".to_string(), |u| format!("{u:.2}"));
    for l in &bom.robot {
        let fields = [
            l.item.to_string(),
            l.qty.to_string(),
            l.reference.clone(),
            l.description.clone(),
            l.manufacturer.clone().unwrap_or_default(),
            l.mpn.clone().unwrap_or_default(),
            money(l.unit_price_usd),
            money(l.extended_usd),
            l.source.clone(),
        ];
        let quoted: Vec<String> = fields.iter().map(|f| csv_field(f)).collect();
        s.push_str(&quoted.join(","));
        s.push('\n');
    }
    s
}

fn csv_field(f: &str) -> String {
    if f.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", f.replace('"', "\"\""))
    } else {
        f.to_string()
    }
}
