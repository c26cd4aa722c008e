//! The bill of materials and the cost model on the reference module:
//! quantities, price breaks, totals, and how cost moves with quantity.

use modgen::catalog::{load_builtin, Catalog, PriceBreak};
use modgen::cost::{cost_report, CostInputs, CostRates, CostReport, ItemKind};
use modgen::design::{resolve, DesignInput, ResolvedDesign};
use modgen::parts::{build_module, ModuleParts};

fn reference() -> (Catalog, ResolvedDesign, ModuleParts) {
    let cat = load_builtin().unwrap();
    let design = resolve(&DesignInput::default(), &cat).unwrap();
    let parts = build_module(&design).unwrap();
    (cat, design, parts)
}

fn report(cat: &Catalog, d: &ResolvedDesign, p: &ModuleParts, q: Option<u32>) -> CostReport {
    let rates = CostRates::from_catalog(cat).unwrap();
    cost_report(&CostInputs {
        design: d,
        parts: p,
        board_parts: &cat.electronics,
        rates: &rates,
        molds: None,
        quantity: q,
    })
    .unwrap()
}

/// The break a distributor applies, read straight off the list: the largest
/// break quantity not above the order.
fn break_for(breaks: &[PriceBreak], ordered: u32) -> f64 {
    let mut best = &breaks[0];
    for b in breaks {
        if b.qty <= ordered && b.qty >= best.qty {
            best = b;
        }
    }
    best.usd
}

#[test]
fn robot_quantities_are_module_quantities_times_modules_plus_end_items() {
    let (cat, d, p) = reference();
    let r = report(&cat, &d, &p, None);
    let bom = &r.bom;
    assert_eq!(bom.modules_per_robot, 6);
    for line in &bom.robot {
        let per_module = bom
            .module
            .iter()
            .find(|m| m.item == line.item)
            .map_or(0, |m| m.qty);
        let extra = match line.key.as_str() {
            "end_piece_tail" | "end_piece_head" => 1,
            k if k == d.switch.name => 1,
            _ => 0,
        };
        assert_eq!(line.qty, per_module * 6 + extra, "{}", line.key);
    }
    // Every purchased item of the reference bill is there (module.md).
    let qty = |key: &str| bom.module.iter().find(|l| l.key == key).map(|l| l.qty);
    assert_eq!(qty("hs55"), Some(2));
    assert_eq!(qty("lipo-2s-145"), Some(1));
    assert_eq!(qty("toggle-3way"), Some(1));
    assert_eq!(qty("screw-0-80"), Some(6));
    assert_eq!(qty("nut-0-80"), Some(6));
    assert_eq!(qty("ball-link-socket"), Some(4));
    assert_eq!(qty("rod-m1-6"), Some(2));
    assert_eq!(qty("cap-0u1"), Some(2));
    for made in ["casing_1", "casing_2", "ujoint_cross"] {
        let l = bom.module.iter().find(|l| l.key == made).unwrap();
        assert_eq!((l.kind, l.qty), (ItemKind::Made, 1), "{made}");
    }
    assert!(bom.robot.iter().any(|l| l.key == "end_piece_tail"));
    assert!(bom.module.iter().all(|l| !l.key.starts_with("end_piece")));
}

#[test]
fn extended_prices_sum_to_the_totals() {
    let (cat, d, p) = reference();
    for q in [1, 6, 37, 1000] {
        let bom = report(&cat, &d, &p, Some(q)).bom;
        for l in bom.module.iter().chain(&bom.robot) {
            let (u, e) = (l.unit_price_usd.unwrap(), l.extended_usd.unwrap());
            assert!((e - u * f64::from(l.qty)).abs() < 1e-9, "{}", l.key);
        }
        let sum = |ls: &[modgen::cost::BomLine]| -> f64 {
            ls.iter().map(|l| l.extended_usd.unwrap()).sum()
        };
        assert!((sum(&bom.module) - bom.module_total_usd).abs() < 1e-9);
        assert!((sum(&bom.robot) - bom.robot_total_usd).abs() < 1e-9);
        assert!(bom.caveat.is_none() && bom.price_unknown.is_empty());
    }
}

#[test]
fn a_quantity_between_two_breaks_uses_the_lower_break() {
    let (cat, d, p) = reference();
    let servo = &cat.servos["hs55"].price_usd; // breaks at 1, 10, 100
    for (modules, ordered) in [(4, 8), (5, 10), (49, 98), (50, 100), (7, 14)] {
        let bom = report(&cat, &d, &p, Some(modules)).bom;
        let line = bom.module.iter().find(|l| l.key == "hs55").unwrap();
        assert_eq!(
            line.unit_price_usd.unwrap(),
            break_for(servo, ordered),
            "{modules} modules order {ordered} servos"
        );
    }
    // The end switch is bought with the modules' switches: 99 modules make
    // 17 robots, so 99 + 17 = 116 switches, past the 100 break.
    let bom = report(&cat, &d, &p, Some(99)).bom;
    let sw = bom.module.iter().find(|l| l.key == "toggle-3way").unwrap();
    assert_eq!(
        sw.unit_price_usd.unwrap(),
        break_for(&cat.switches["toggle-3way"].price_usd, 116)
    );
}

#[test]
fn cost_per_module_falls_or_holds_with_quantity() {
    let (cat, d, p) = reference();
    let qs: Vec<u32> = (0..40).map(|i| (1.25f64.powi(i)).round() as u32).collect();
    let mut last = f64::INFINITY;
    let mut parts_last = f64::INFINITY;
    for q in qs {
        let r = report(&cat, &d, &p, Some(q));
        let c = r.chosen();
        // Mold life can add a set part-way, so the amortised tooling share
        // may step up by one set's share; the purchased parts never rise.
        assert!(c.parts_per_module_usd <= parts_last + 1e-9, "parts at {q}");
        parts_last = c.parts_per_module_usd;
        let one_set: f64 = r.molds.iter().map(|m| m.set_usd).sum::<f64>() / f64::from(q);
        assert!(
            c.per_module_usd <= last + one_set + 1e-9,
            "{q}: {} after {last}",
            c.per_module_usd
        );
        last = c.per_module_usd;
    }
    // And across the standard quantities strictly.
    let r = report(&cat, &d, &p, None);
    for w in r.quantities.windows(2) {
        assert!(
            w[1].per_module_usd < w[0].per_module_usd,
            "{} -> {}",
            w[0].quantity,
            w[1].quantity
        );
    }
}

#[test]
fn tooling_share_falls_as_one_over_quantity_until_mold_life_forces_a_second_set() {
    let (cat, d, p) = reference();
    let life = CostRates::from_catalog(&cat).unwrap().mold_life_shots as u32;
    let r1 = report(&cat, &d, &p, Some(1));
    let set_total: f64 = r1.molds.iter().map(|m| m.set_usd).sum();
    assert!(set_total > 0.0);
    // Within one mold life: tooling per module x quantity is one set of each mold.
    for q in [1, 2, 5, 10, 20, 30] {
        let c = report(&cat, &d, &p, Some(q)).chosen().clone();
        assert!(
            c.mold_sets.iter().all(|m| m.sets == 1),
            "{q}: {:?}",
            c.mold_sets
        );
        let share = c.breakdown.tooling_usd;
        assert!(
            (share * f64::from(q) - set_total).abs() < 1e-6 * set_total,
            "{q}"
        );
    }
    // Past it: a stage-1 mold also casts the end pieces, so its shots are
    // modules + robots; the first quantity whose shots exceed the life
    // machines a second set.
    let second = (1u32..200).find(|&q| q + q.div_ceil(6) > life).unwrap();
    let before = report(&cat, &d, &p, Some(second - 1)).chosen().clone();
    let after = report(&cat, &d, &p, Some(second)).chosen().clone();
    let sets = |c: &modgen::cost::QuantityCost, mold: &str| {
        c.mold_sets.iter().find(|m| m.mold == mold).unwrap().sets
    };
    assert_eq!(sets(&before, "stage1_casing_1"), 1);
    assert_eq!(sets(&after, "stage1_casing_1"), 2);
    assert_eq!(
        sets(&after, "stage2_ujoint_cross"),
        1,
        "the cross mold casts modules only"
    );
    assert!(after.tooling_total_usd > before.tooling_total_usd);
}

#[test]
fn the_reference_parts_cost_is_near_the_reference_figure() {
    // shared/spec/module.md: about $70 per module at prototype quantity, of
    // which servos plus battery about $50, electronics about $10, hardware
    // plus material about $10.
    let (cat, d, p) = reference();
    let c = report(&cat, &d, &p, Some(1)).chosen().clone();
    let b = &c.breakdown;
    assert!(
        (55.0..=85.0).contains(&c.parts_per_module_usd),
        "{}",
        c.parts_per_module_usd
    );
    assert!((40.0..=60.0).contains(&b.servos_and_battery_usd));
    assert!((5.0..=15.0).contains(&b.electronics_usd));
    assert!((5.0..=15.0).contains(&(b.hardware_usd + b.material_usd)));
    // The urethane is the parts' volume times density times price, plus the
    // sprue, vents and waste: between the bare parts and twice that.
    let bare: f64 = p
        .parts()
        .iter()
        .map(|x| {
            x.mesh.signed_volume() * 1e-9 * d.material.density_kg_m3 * d.material.price_usd_per_kg
        })
        .sum();
    assert!(
        b.material_usd > bare && b.material_usd < 2.0 * bare,
        "{} vs {bare}",
        b.material_usd
    );
}

#[test]
fn an_item_with_no_price_says_so_and_is_left_out_of_the_totals() {
    let (mut cat, _, _) = reference();
    let mut board = cat.boards["pic12-board"].clone();
    board.parts.insert("crystal-4mhz".into(), 1);
    cat.boards.insert(board.name.clone(), board);
    let d = resolve(&DesignInput::default(), &cat).unwrap();
    let p = build_module(&d).unwrap();
    let r = report(&cat, &d, &p, None);
    let line = r
        .bom
        .module
        .iter()
        .find(|l| l.key == "crystal-4mhz")
        .unwrap();
    assert_eq!((line.unit_price_usd, line.extended_usd), (None, None));
    assert_eq!(r.bom.price_unknown, vec!["crystal-4mhz".to_string()]);
    assert!(r.bom.caveat.as_deref().unwrap().contains("crystal-4mhz"));
    assert!(r
        .chosen()
        .price_unknown
        .contains(&"crystal-4mhz".to_string()));
    let csv = modgen::cost::bom_csv(&r.bom);
    let row = csv.lines().find(|l| l.contains("crystal-4mhz")).unwrap();
    assert!(row.contains("price unknown"), "{row}");
    let known: f64 = r.bom.module.iter().filter_map(|l| l.extended_usd).sum();
    assert!((known - r.bom.module_total_usd).abs() < 1e-9);
}

#[test]
fn the_dfa_index_counts_the_necessary_parts_over_the_assembly_time() {
    let (cat, d, p) = reference();
    let a = report(&cat, &d, &p, None).assembly;
    let module_s: f64 = a
        .ops
        .iter()
        .filter(|o| o.module_assembly)
        .map(|o| o.seconds())
        .sum();
    assert!((a.module_assembly_s - module_s).abs() < 1e-9);
    // Three molded parts that move relative to each other, two servos, the
    // battery, the board, the switch and two push-rods.
    assert_eq!(a.theoretical_min_parts, 10);
    assert_eq!(a.part_count, 32);
    assert!((a.dfa_index - 10.0 * 3.0 / module_s).abs() < 1e-12);
    assert!(a.dfa_index > 0.0 && a.dfa_index < 1.0);
}
