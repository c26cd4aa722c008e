//! Parsing, validating and merging catalog TOML.
//!
//! A catalog file holds arrays of tables, one per kind: `[[servo]]`,
//! `[[battery]]`, `[[board]]`, `[[switch]]`, `[[hardware]]`, `[[material]]`.
//! A user file's entry replaces a built-in entry of the same name.

use super::types::*;
use super::CatalogError;
use serde::Deserialize;

const BUILTIN: &[(&str, &str)] = &[
    ("servos.toml", include_str!("data/servos.toml")),
    ("batteries.toml", include_str!("data/batteries.toml")),
    ("electronics.toml", include_str!("data/electronics.toml")),
    ("hardware.toml", include_str!("data/hardware.toml")),
    ("materials.toml", include_str!("data/materials.toml")),
    ("cutters.toml", include_str!("data/cutters.toml")),
    ("rates.toml", include_str!("data/rates.toml")),
];

/// The allowed values of [`Material::kind`]: `casting` (part material),
/// `tooling` (mold blocks) and `injection` (production resins, for costing).
pub const MATERIAL_KINDS: &[&str] = &["casting", "tooling", "injection"];

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct CatalogFile {
    #[serde(default)]
    servo: Vec<Servo>,
    #[serde(default)]
    battery: Vec<Battery>,
    #[serde(default)]
    board: Vec<Board>,
    #[serde(default)]
    switch: Vec<Switch>,
    #[serde(default)]
    hardware: Vec<Hardware>,
    #[serde(default)]
    material: Vec<Material>,
    #[serde(default)]
    cutter: Vec<Cutter>,
    #[serde(default)]
    machining: Vec<Machining>,
    #[serde(default)]
    electronic: Vec<Electronic>,
    #[serde(default)]
    rate: Vec<Rate>,
}

/// Parses one catalog file's text and merges it over `into`.
pub fn parse_catalog(text: &str, path: &str, into: &mut Catalog) -> Result<(), CatalogError> {
    let file: CatalogFile = toml::from_str(text).map_err(|e| {
        let line = e
            .span()
            .map(|r| text[..r.start.min(text.len())].matches('\n').count() + 1);
        let msg = e.message().trim().replace('\n', " ");
        CatalogError::Malformed {
            path: path.to_string(),
            reason: match line {
                Some(l) => format!("line {l}: {msg}"),
                None => msg,
            },
        }
    })?;
    merge(file.servo, &mut into.servos)?;
    merge(file.battery, &mut into.batteries)?;
    merge(file.board, &mut into.boards)?;
    merge(file.switch, &mut into.switches)?;
    merge(file.hardware, &mut into.hardware)?;
    merge(file.material, &mut into.materials)?;
    merge(file.cutter, &mut into.cutters)?;
    merge(file.machining, &mut into.machining)?;
    merge(file.electronic, &mut into.electronics)?;
    merge(file.rate, &mut into.rates)?;
    Ok(())
}

/// The built-in catalog.
pub fn load_builtin() -> Result<Catalog, CatalogError> {
    let mut cat = Catalog::default();
    for (name, text) in BUILTIN {
        parse_catalog(text, &format!("built-in {name}"), &mut cat)?;
    }
    Ok(cat)
}

/// The built-in catalog with a user's file merged over it.
pub fn load_with_user_file(path: Option<&std::path::Path>) -> Result<Catalog, CatalogError> {
    let mut cat = load_builtin()?;
    if let Some(p) = path {
        let shown = p.display().to_string();
        let text = std::fs::read_to_string(p).map_err(|e| CatalogError::Read {
            path: shown.clone(),
            reason: e.to_string(),
        })?;
        parse_catalog(&text, &shown, &mut cat)?;
    }
    Ok(cat)
}

/// What loading needs to know of a catalog entry of one kind.
trait Entry: serde::Serialize {
    /// The kind's name in messages (`servo`, `battery`, ...).
    const KIND: &'static str;
    fn name(&self) -> &str;
    fn provenance(&self) -> &Provenance;
    /// Body dimensions (mm), mass (g) and price breaks of a purchased item;
    /// `None` for materials.
    fn purchased(&self) -> Option<([f64; 3], f64, &[PriceBreak])>;
    /// The checks particular to the kind.
    fn validate_own(&self) -> Result<(), CatalogError>;
}

/// Validates each entry and inserts it, replacing one of the same name.
fn merge<T: Entry>(
    entries: Vec<T>,
    into: &mut std::collections::BTreeMap<String, T>,
) -> Result<(), CatalogError> {
    for e in entries {
        validate_provenance(T::KIND, e.name(), e.provenance())?;
        if let Some((dims, mass_g, price)) = e.purchased() {
            validate_purchased(T::KIND, e.name(), &dims, mass_g, price)?;
        }
        e.validate_own()?;
        validate_estimated(T::KIND, e.name(), &e, e.provenance())?;
        into.insert(e.name().to_string(), e);
    }
    Ok(())
}

macro_rules! entry_basics {
    ($kind:literal) => {
        const KIND: &'static str = $kind;
        fn name(&self) -> &str {
            &self.name
        }
        fn provenance(&self) -> &Provenance {
            &self.provenance
        }
    };
}

impl Entry for Servo {
    entry_basics!("servo");
    fn purchased(&self) -> Option<([f64; 3], f64, &[PriceBreak])> {
        Some((self.body_mm, self.mass_g, &self.price_usd))
    }
    fn validate_own(&self) -> Result<(), CatalogError> {
        validate_servo(self)
    }
}

impl Entry for Battery {
    entry_basics!("battery");
    fn purchased(&self) -> Option<([f64; 3], f64, &[PriceBreak])> {
        Some((self.body_mm, self.mass_g, &self.price_usd))
    }
    fn validate_own(&self) -> Result<(), CatalogError> {
        positive("battery", &self.name, "capacity_mah", self.capacity_mah)?;
        positive("battery", &self.name, "nominal_v", self.nominal_v)?;
        positive("battery", &self.name, "c_rating", self.c_rating)?;
        if self.cells == 0 {
            return Err(bad("battery", &self.name, "cells", "0", "at least 1"));
        }
        Ok(())
    }
}

impl Entry for Board {
    entry_basics!("board");
    fn purchased(&self) -> Option<([f64; 3], f64, &[PriceBreak])> {
        Some((self.body_mm, self.mass_g, &self.price_usd))
    }
    fn validate_own(&self) -> Result<(), CatalogError> {
        positive("board", &self.name, "output_v", self.output_v)?;
        if !(self.supply_current_ma.is_finite() && self.supply_current_ma >= 0.0) {
            let shown = self.supply_current_ma.to_string();
            return Err(bad(
                "board",
                &self.name,
                "supply_current_ma",
                &shown,
                "a current in mA, 0 or more",
            ));
        }
        if !(self.input_v[0] > 0.0 && self.input_v[1] >= self.input_v[0]) {
            let shown = format!("{:?}", self.input_v);
            return Err(bad(
                "board",
                &self.name,
                "input_v",
                &shown,
                "[low, high] with 0 < low <= high",
            ));
        }
        Ok(())
    }
}

impl Entry for Switch {
    entry_basics!("switch");
    fn purchased(&self) -> Option<([f64; 3], f64, &[PriceBreak])> {
        Some((self.body_mm, self.mass_g, &self.price_usd))
    }
    fn validate_own(&self) -> Result<(), CatalogError> {
        positive(
            "switch",
            &self.name,
            "lever_length_mm",
            self.lever_length_mm,
        )?;
        positive(
            "switch",
            &self.name,
            "lever_diameter_mm",
            self.lever_diameter_mm,
        )
    }
}

impl Entry for Hardware {
    entry_basics!("hardware");
    fn purchased(&self) -> Option<([f64; 3], f64, &[PriceBreak])> {
        // A round part's envelope: diameter × length × diameter.
        let d = self.diameter_mm;
        Some(([d, self.length_mm.max(d), d], self.mass_g, &self.price_usd))
    }
    fn validate_own(&self) -> Result<(), CatalogError> {
        positive("hardware", &self.name, "diameter_mm", self.diameter_mm)?;
        if !(self.length_mm.is_finite() && self.length_mm >= 0.0) {
            let shown = self.length_mm.to_string();
            return Err(bad(
                "hardware",
                &self.name,
                "length_mm",
                &shown,
                "zero (does not apply) or a positive number",
            ));
        }
        Ok(())
    }
}

impl Entry for Material {
    entry_basics!("material");
    fn purchased(&self) -> Option<([f64; 3], f64, &[PriceBreak])> {
        None
    }
    fn validate_own(&self) -> Result<(), CatalogError> {
        positive("material", &self.name, "density_kg_m3", self.density_kg_m3)?;
        if !MATERIAL_KINDS.contains(&self.kind.as_str()) {
            return Err(bad(
                "material",
                &self.name,
                "kind",
                &self.kind,
                "casting, tooling or injection",
            ));
        }
        if let Some(t) = self.tensile_mpa {
            positive("material", &self.name, "tensile_mpa", t)?;
        }
        if let Some(c) = self.compressive_mpa {
            positive("material", &self.name, "compressive_mpa", c)?;
        }
        if !(self.price_usd_per_kg.is_finite() && self.price_usd_per_kg >= 0.0) {
            let shown = self.price_usd_per_kg.to_string();
            return Err(bad(
                "material",
                &self.name,
                "price_usd_per_kg",
                &shown,
                "a non-negative number",
            ));
        }
        Ok(())
    }
}

impl Entry for Cutter {
    entry_basics!("cutter");
    fn purchased(&self) -> Option<([f64; 3], f64, &[PriceBreak])> {
        None
    }
    fn validate_own(&self) -> Result<(), CatalogError> {
        if !CUTTER_SHAPES.contains(&self.shape.as_str()) {
            return Err(bad(
                "cutter",
                &self.name,
                "shape",
                &self.shape,
                "flat, ball or drill",
            ));
        }
        for (field, v) in [
            ("diameter_mm", self.diameter_mm),
            ("flute_length_mm", self.flute_length_mm),
            ("reach_mm", self.reach_mm),
            ("shank_diameter_mm", self.shank_diameter_mm),
        ] {
            positive("cutter", &self.name, field, v)?;
        }
        if self.flutes == 0 {
            return Err(bad(
                "cutter",
                &self.name,
                "flutes",
                "0",
                "a whole number of at least 1",
            ));
        }
        Ok(())
    }
}

impl Entry for Machining {
    entry_basics!("machining");
    fn purchased(&self) -> Option<([f64; 3], f64, &[PriceBreak])> {
        None
    }
    fn validate_own(&self) -> Result<(), CatalogError> {
        let n = &self.name;
        for (field, v) in [
            ("spindle_rpm", self.spindle_rpm),
            (
                "roughing_axial_depth_fraction",
                self.roughing_axial_depth_fraction,
            ),
            (
                "roughing_radial_depth_fraction",
                self.roughing_radial_depth_fraction,
            ),
            ("plunge_fraction_of_feed", self.plunge_fraction_of_feed),
            ("scallop_mm", self.scallop_mm),
            ("rapid_mm_per_min", self.rapid_mm_per_min),
        ] {
            positive("machining", n, field, v)?;
        }
        for (field, v, allowed) in [
            (
                "roughing_radial_depth_fraction",
                self.roughing_radial_depth_fraction,
                "above 0 and at most 1",
            ),
            (
                "plunge_fraction_of_feed",
                self.plunge_fraction_of_feed,
                "above 0 and at most 1",
            ),
        ] {
            if v > 1.0 {
                return Err(bad("machining", n, field, &v.to_string(), allowed));
            }
        }
        for (field, v) in [
            ("stock_to_leave_mm", self.stock_to_leave_mm),
            ("tool_change_s", self.tool_change_s),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(
                    "machining",
                    n,
                    field,
                    &v.to_string(),
                    "a non-negative number",
                ));
            }
        }
        let t = &self.chip_load_mm_per_tooth;
        let ascending = t.windows(2).all(|w| w[1][0] > w[0][0]);
        if t.is_empty()
            || !ascending
            || t.iter()
                .any(|p| !(p[0] > 0.0 && p[1] > 0.0 && p[0].is_finite() && p[1].is_finite()))
        {
            return Err(bad(
                "machining",
                n,
                "chip_load_mm_per_tooth",
                &format!("{t:?}"),
                "[diameter_mm, mm_per_tooth] pairs, both positive, diameters ascending",
            ));
        }
        Ok(())
    }
}

impl Entry for Electronic {
    entry_basics!("electronic");
    fn purchased(&self) -> Option<([f64; 3], f64, &[PriceBreak])> {
        None
    }
    fn validate_own(&self) -> Result<(), CatalogError> {
        // An empty list is allowed and means "price unknown".
        if self.price_usd.is_empty() {
            Ok(())
        } else {
            validate_price_breaks("electronic", &self.name, &self.price_usd)
        }
    }
}

impl Entry for Rate {
    entry_basics!("rate");
    fn purchased(&self) -> Option<([f64; 3], f64, &[PriceBreak])> {
        None
    }
    fn validate_own(&self) -> Result<(), CatalogError> {
        if self.value.is_finite() && self.value >= 0.0 {
            Ok(())
        } else {
            let shown = self.value.to_string();
            Err(bad(
                "rate",
                &self.name,
                "value",
                &shown,
                "a non-negative number",
            ))
        }
    }
}

fn bad(kind: &'static str, name: &str, field: &str, value: &str, allowed: &str) -> CatalogError {
    CatalogError::BadValue {
        kind,
        name: name.to_string(),
        field: field.to_string(),
        value: value.to_string(),
        allowed: allowed.to_string(),
    }
}

fn positive(kind: &'static str, name: &str, field: &str, v: f64) -> Result<(), CatalogError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(bad(kind, name, field, &v.to_string(), "a positive number"))
    }
}

fn validate_provenance(kind: &'static str, name: &str, p: &Provenance) -> Result<(), CatalogError> {
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
    {
        return Err(bad(
            kind,
            name,
            "name",
            name,
            "letters, digits, '-' and '_'",
        ));
    }
    if p.source.as_deref().is_none_or(str::is_empty) && !p.estimate {
        return Err(bad(
            kind,
            name,
            "source",
            "(missing)",
            "a source, or estimate = true",
        ));
    }
    Ok(())
}

fn validate_purchased(
    kind: &'static str,
    name: &str,
    dims: &[f64; 3],
    mass_g: f64,
    price: &[PriceBreak],
) -> Result<(), CatalogError> {
    for (i, d) in dims.iter().enumerate() {
        positive(kind, name, &format!("body_mm[{i}]"), *d)?;
    }
    positive(kind, name, "mass_g", mass_g)?;
    if price.is_empty() {
        return Err(bad(
            kind,
            name,
            "price_usd",
            "[]",
            "at least one {qty, usd} break",
        ));
    }
    validate_price_breaks(kind, name, price)
}

/// Breaks in ascending quantity whose price does not rise.
fn validate_price_breaks(
    kind: &'static str,
    name: &str,
    price: &[PriceBreak],
) -> Result<(), CatalogError> {
    if price
        .windows(2)
        .any(|w| w[1].qty <= w[0].qty || w[1].usd > w[0].usd)
        || price.iter().any(|b| !(b.usd.is_finite() && b.usd >= 0.0))
    {
        let shown: Vec<String> = price
            .iter()
            .map(|b| format!("{}@{}", b.usd, b.qty))
            .collect();
        return Err(bad(
            kind,
            name,
            "price_usd",
            &shown.join(", "),
            "breaks with ascending qty and a non-negative usd that does not rise with qty",
        ));
    }
    Ok(())
}

fn validate_servo(s: &Servo) -> Result<(), CatalogError> {
    for (field, v) in [
        ("ear_span_mm", s.ear_span_mm),
        ("ear_thickness_mm", s.ear_thickness_mm),
        ("ear_underside_z_mm", s.ear_underside_z_mm),
        ("mount_hole_diameter_mm", s.mount_hole_diameter_mm),
        ("shaft_from_near_end_mm", s.shaft_from_near_end_mm),
        ("shaft_top_z_mm", s.shaft_top_z_mm),
        ("horn_radius_mm", s.horn_radius_mm),
        ("travel_deg", s.travel_deg),
        ("stall_current_a", s.stall_current_a),
    ] {
        positive("servo", &s.name, field, v)?;
    }
    if s.ear_span_mm < s.body_mm[0] {
        return Err(bad(
            "servo",
            &s.name,
            "ear_span_mm",
            &s.ear_span_mm.to_string(),
            "at least the body length",
        ));
    }
    if s.shaft_top_z_mm <= s.body_mm[2] {
        return Err(bad(
            "servo",
            &s.name,
            "shaft_top_z_mm",
            &s.shaft_top_z_mm.to_string(),
            "above the body height",
        ));
    }
    if s.ear_underside_z_mm + s.ear_thickness_mm > s.body_mm[2] {
        return Err(bad(
            "servo",
            &s.name,
            "ear_underside_z_mm",
            &s.ear_underside_z_mm.to_string(),
            "ears within the body height",
        ));
    }
    if s.ratings.is_empty() {
        return Err(bad(
            "servo",
            &s.name,
            "ratings",
            "[]",
            "at least one voltage rating",
        ));
    }
    for r in &s.ratings {
        positive(
            "servo",
            &s.name,
            "ratings.stall_torque_kg_cm",
            r.stall_torque_kg_cm,
        )?;
        positive(
            "servo",
            &s.name,
            "ratings.speed_s_per_60deg",
            r.speed_s_per_60deg,
        )?;
        positive("servo", &s.name, "ratings.volts", r.volts)?;
        for (field, v) in [
            ("ratings.idle_current_ma", r.idle_current_ma),
            ("ratings.running_current_ma", r.running_current_ma),
            ("ratings.stall_current_a", r.stall_current_a),
        ] {
            if let Some(v) = v {
                positive("servo", &s.name, field, v)?;
            }
        }
    }
    validate_servo_electrics(s)
}

/// The optional supply range and control kind.
fn validate_servo_electrics(s: &Servo) -> Result<(), CatalogError> {
    let ordered = |field: &str, pair: Option<[f64; 2]>| match pair {
        Some([lo, hi]) if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi >= lo) => Err(bad(
            "servo",
            &s.name,
            field,
            &format!("[{lo}, {hi}]"),
            "[low, high] with 0 < low <= high",
        )),
        _ => Ok(()),
    };
    ordered("supply_v", s.supply_v)?;
    match s.control.as_deref() {
        None | Some("pwm") | Some("serial") => Ok(()),
        Some(other) => Err(bad("servo", &s.name, "control", other, "pwm or serial")),
    }
}

/// The field names an `estimated` list may hold for `entry`: its top-level
/// keys (except the provenance keys) and `key.sub` for a key whose value is
/// a table or a list of tables with that sub-key (e.g. `ratings.volts`).
pub fn estimable_fields<T: serde::Serialize>(entry: &T) -> Vec<String> {
    let Ok(serde_json::Value::Object(map)) = serde_json::to_value(entry) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for (k, v) in &map {
        if matches!(k.as_str(), "name" | "source" | "estimate" | "estimated") {
            continue;
        }
        out.push(k.clone());
        let tables: Vec<&serde_json::Map<String, serde_json::Value>> = match v {
            serde_json::Value::Object(m) => vec![m],
            serde_json::Value::Array(a) => {
                a.iter().filter_map(serde_json::Value::as_object).collect()
            }
            _ => Vec::new(),
        };
        for t in tables {
            for sub in t.keys() {
                let dotted = format!("{k}.{sub}");
                if !out.contains(&dotted) {
                    out.push(dotted);
                }
            }
        }
    }
    out
}

fn validate_estimated<T: serde::Serialize>(
    kind: &'static str,
    name: &str,
    entry: &T,
    p: &Provenance,
) -> Result<(), CatalogError> {
    let known = estimable_fields(entry);
    if let Some(f) = p.estimated.iter().find(|f| !known.contains(f)) {
        return Err(bad(
            kind,
            name,
            "estimated",
            f,
            &format!("field names of a {kind}: {}", known.join(", ")),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Value;

    fn entries(cat: &Catalog) -> Vec<(&'static str, String, Value, Provenance)> {
        fn each<T: serde::Serialize>(
            kind: &'static str,
            m: &std::collections::BTreeMap<String, T>,
            prov: impl Fn(&T) -> &Provenance,
            out: &mut Vec<(&'static str, String, Value, Provenance)>,
        ) {
            for (k, v) in m {
                out.push((
                    kind,
                    k.clone(),
                    serde_json::to_value(v).unwrap(),
                    prov(v).clone(),
                ));
            }
        }
        let mut out = Vec::new();
        each("servo", &cat.servos, |e| &e.provenance, &mut out);
        each("battery", &cat.batteries, |e| &e.provenance, &mut out);
        each("board", &cat.boards, |e| &e.provenance, &mut out);
        each("switch", &cat.switches, |e| &e.provenance, &mut out);
        each("hardware", &cat.hardware, |e| &e.provenance, &mut out);
        each("material", &cat.materials, |e| &e.provenance, &mut out);
        out
    }

    fn with_user(text: &str) -> Result<Catalog, CatalogError> {
        let mut cat = load_builtin().unwrap();
        parse_catalog(text, "user.toml", &mut cat).map(|()| cat)
    }

    const NEW_SERVO: &str = r#"
[[servo]]
name = "my-servo"
model = "test servo"
body_mm = [20.0, 10.0, 22.0]
mass_g = 7.0
ear_span_mm = 30.0
ear_thickness_mm = 2.0
ear_underside_z_mm = 14.0
mount_hole_diameter_mm = 2.0
shaft_from_near_end_mm = 5.0
shaft_top_z_mm = 26.0
horn_radius_mm = 8.9
travel_deg = 40.0
stall_current_a = 0.6
gears = "nylon"
ratings = [{ volts = 4.8, stall_torque_kg_cm = 1.0, speed_s_per_60deg = 0.12 }]
price_usd = [{ qty = 1, usd = 5.0 }, { qty = 10, usd = 4.0 }]
source = "test"
"#;

    #[test]
    fn builtin_catalog_loads_with_the_promised_counts() {
        let cat = load_builtin().unwrap();
        assert!(
            cat.servos.len() >= 7 && cat.servos.contains_key("hs55"),
            "{:?}",
            cat.servos.keys()
        );
        assert!(cat.batteries.len() >= 4 && cat.batteries.contains_key("lipo-2s-145"));
        assert!(!cat.boards.is_empty() && !cat.switches.is_empty());
        let hw_kinds: Vec<&str> = cat.hardware.values().map(|h| h.kind.as_str()).collect();
        for k in ["screw", "nut", "ball_link", "ball_stud", "rod", "tie"] {
            assert!(
                hw_kinds.contains(&k),
                "no hardware of kind {k}: {hw_kinds:?}"
            );
        }
        let castings = cat
            .materials
            .values()
            .filter(|m| m.kind == "casting")
            .count();
        assert!(
            castings >= 3,
            "casting urethane plus at least two alternatives"
        );
        assert!(cat.materials.values().any(|m| m.kind == "tooling"));
    }

    #[test]
    fn every_builtin_entry_has_a_source_or_is_an_estimate() {
        for (kind, name, _, p) in entries(&load_builtin().unwrap()) {
            let sourced = p.source.as_deref().is_some_and(|s| !s.trim().is_empty());
            assert!(
                sourced || p.estimate,
                "{kind} {name}: no source and not an estimate"
            );
        }
    }

    #[test]
    fn every_estimated_name_is_a_field_of_its_entry() {
        for (kind, name, v, p) in entries(&load_builtin().unwrap()) {
            let obj = v.as_object().unwrap();
            for f in &p.estimated {
                let (head, sub) = match f.split_once('.') {
                    Some((h, s)) => (h, Some(s)),
                    None => (f.as_str(), None),
                };
                assert!(
                    !matches!(head, "name" | "source" | "estimate" | "estimated"),
                    "{kind} {name}: {f}"
                );
                let field = obj
                    .get(head)
                    .unwrap_or_else(|| panic!("{kind} {name}: estimated '{f}' is not a field"));
                if let Some(sub) = sub {
                    let tables: Vec<&Value> = match field {
                        Value::Array(a) => a.iter().collect(),
                        other => vec![other],
                    };
                    assert!(
                        tables.iter().any(|t| t.get(sub).is_some()),
                        "{kind} {name}: estimated '{f}': no '{sub}' in '{head}'"
                    );
                }
            }
        }
    }

    #[test]
    fn every_price_list_falls_or_holds_with_quantity() {
        let cat = load_builtin().unwrap();
        for (kind, name, v, _) in entries(&cat) {
            let Some(breaks) = v.get("price_usd").and_then(Value::as_array) else {
                assert_eq!(kind, "material", "{kind} {name} has no price list");
                continue;
            };
            assert!(!breaks.is_empty(), "{kind} {name}");
            for w in breaks.windows(2) {
                let (q0, q1) = (w[0]["qty"].as_u64().unwrap(), w[1]["qty"].as_u64().unwrap());
                let (u0, u1) = (w[0]["usd"].as_f64().unwrap(), w[1]["usd"].as_f64().unwrap());
                assert!(
                    q1 > q0 && u1 <= u0,
                    "{kind} {name}: {u0}@{q0} then {u1}@{q1}"
                );
            }
        }
        for m in cat.materials.values() {
            assert!(m.price_usd_per_kg > 0.0, "{}", m.name);
        }
    }

    #[test]
    fn builtin_servos_are_physically_plausible() {
        for s in load_builtin().unwrap().servos.values() {
            let [l, w, h] = s.body_mm;
            assert!(l > w, "{}: length is the long side", s.name);
            let serial = s.control.as_deref() == Some("serial");
            if s.mass_g <= 20.0 {
                // Micro and sub-micro servos; a serial-bus one (the
                // XL-320, 24 x 36 mm in section) has a wider, deeper case.
                let (w_max, h_max) = if serial { (25.0, 40.0) } else { (15.0, 32.0) };
                assert!(
                    (15.0..=30.0).contains(&l)
                        && (6.0..=w_max).contains(&w)
                        && (12.0..=h_max).contains(&h),
                    "{}",
                    s.name
                );
                assert!(s.mass_g >= 3.0, "{}", s.name);
            } else {
                // Mini, standard-size and serial-bus servos.
                assert!(
                    (25.0..=50.0).contains(&l)
                        && (12.0..=30.0).contains(&w)
                        && (25.0..=50.0).contains(&h),
                    "{}",
                    s.name
                );
                assert!(s.mass_g <= 80.0, "{}", s.name);
            }
            assert!(
                s.ear_span_mm >= l
                    && s.shaft_top_z_mm > h
                    && s.ear_underside_z_mm + s.ear_thickness_mm <= h,
                "{}",
                s.name
            );
            assert!(
                s.shaft_from_near_end_mm < 0.5 * l,
                "{}: the shaft sits nearer one end",
                s.name
            );
            assert!(
                s.ratings.windows(2).all(|r| r[1].volts > r[0].volts),
                "{}: ratings lowest voltage first",
                s.name
            );
        }
    }

    #[test]
    fn battery_nominal_voltage_is_3_7_per_cell() {
        for b in load_builtin().unwrap().batteries.values() {
            assert!(
                (b.nominal_v - 3.7 * f64::from(b.cells)).abs() < 1e-9,
                "{}: {} V for {} cells",
                b.name,
                b.nominal_v,
                b.cells
            );
        }
    }

    #[test]
    fn user_entry_adds_and_overrides() {
        let over = NEW_SERVO.to_string()
            + &NEW_SERVO
                .replace("\"my-servo\"", "\"sg90\"")
                .replace("mass_g = 7.0", "mass_g = 99.0");
        let cat = with_user(&over).unwrap();
        assert_eq!(cat.servos["my-servo"].mass_g, 7.0);
        assert_eq!(cat.servos["sg90"].mass_g, 99.0);
        assert_eq!(cat.servos["sg90"].model, "test servo");
        assert_eq!(cat.servos.len(), load_builtin().unwrap().servos.len() + 1);
    }

    #[test]
    fn malformed_toml_names_the_file_and_line() {
        let e = with_user("[[servo]]\nname = \"x\"\nmass_g = = 3\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("'user.toml'") && e.contains("line 3"), "{e}");
        assert!(!e.contains('\n'), "one line: {e}");
    }

    #[test]
    fn unknown_field_is_named() {
        let e = with_user(
            &NEW_SERVO.replace("gears = \"nylon\"", "gears = \"nylon\"\ncolour = \"blue\""),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("user.toml") && e.contains("colour"), "{e}");
        assert!(!e.contains('\n'), "{e}");
    }

    #[test]
    fn missing_field_is_named() {
        let e = with_user(&NEW_SERVO.replace("mass_g = 7.0\n", ""))
            .unwrap_err()
            .to_string();
        assert!(e.contains("user.toml") && e.contains("mass_g"), "{e}");
    }

    #[test]
    fn negative_mass_is_rejected_naming_field_value_and_allowed() {
        let e = with_user(&NEW_SERVO.replace("mass_g = 7.0", "mass_g = -7.0")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "catalog: servo 'my-servo': field 'mass_g' = -7: a positive number"
        );
    }

    #[test]
    fn missing_source_is_rejected() {
        let e = with_user(&NEW_SERVO.replace("source = \"test\"", ""))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("my-servo") && e.contains("source") && e.contains("estimate = true"),
            "{e}"
        );
        assert!(with_user(&NEW_SERVO.replace("source = \"test\"", "estimate = true")).is_ok());
    }

    #[test]
    fn rising_price_is_rejected() {
        let e = with_user(&NEW_SERVO.replace("usd = 4.0", "usd = 6.0"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("price_usd") && e.contains("does not rise"),
            "{e}"
        );
    }

    #[test]
    fn estimated_name_must_be_a_field() {
        let e = with_user(&NEW_SERVO.replace(
            "source = \"test\"",
            "source = \"test\"\nestimated = [\"mass_kg\"]",
        ))
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("estimated") && e.contains("mass_kg") && e.contains("mass_g"),
            "{e}"
        );
        assert!(with_user(&NEW_SERVO.replace(
            "source = \"test\"",
            "source = \"t\"\nestimated = [\"ratings.volts\"]"
        ))
        .is_ok());
    }

    #[test]
    fn implausible_servo_outline_is_rejected() {
        let e = with_user(&NEW_SERVO.replace("ear_span_mm = 30.0", "ear_span_mm = 15.0"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("ear_span_mm") && e.contains("at least the body length"),
            "{e}"
        );
        let e = with_user(&NEW_SERVO.replace("shaft_top_z_mm = 26.0", "shaft_top_z_mm = 21.0"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("shaft_top_z_mm"), "{e}");
        let e =
            with_user(&NEW_SERVO.replace("ear_underside_z_mm = 14.0", "ear_underside_z_mm = 21.0"))
                .unwrap_err()
                .to_string();
        assert!(e.contains("ear_underside_z_mm"), "{e}");
    }

    #[test]
    fn material_kinds_are_checked() {
        let m = |kind: &str| {
            format!("[[material]]\nname = \"m\"\nmodel = \"m\"\nkind = \"{kind}\"\ndensity_kg_m3 = 1000.0\nprice_usd_per_kg = 2.0\nestimate = true\n")
        };
        for k in MATERIAL_KINDS {
            assert!(with_user(&m(k)).is_ok(), "{k}");
        }
        let e = with_user(&m("sintered")).unwrap_err().to_string();
        assert!(
            e.contains("kind") && e.contains("sintered") && e.contains("injection"),
            "{e}"
        );
    }

    #[test]
    fn negative_hardware_length_is_rejected() {
        let h = "[[hardware]]\nname = \"h\"\nmodel = \"h\"\nkind = \"rod\"\ndiameter_mm = 1.6\nlength_mm = -5.0\nmass_g = 0.5\nprice_usd = [{ qty = 1, usd = 0.5 }]\nestimate = true\n";
        let e = with_user(h).unwrap_err().to_string();
        assert!(e.contains("length_mm") && e.contains("-5"), "{e}");
        assert!(with_user(&h.replace("-5.0", "0.0")).is_ok());
    }
}
