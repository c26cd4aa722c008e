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
];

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
}

/// Parses one catalog file's text and merges it over `into`.
pub fn parse_catalog(text: &str, path: &str, into: &mut Catalog) -> Result<(), CatalogError> {
    let file: CatalogFile = toml::from_str(text).map_err(|e| CatalogError::Malformed {
        path: path.to_string(),
        reason: e.message().replace('\n', " "),
    })?;
    for s in file.servo {
        validate_servo(&s)?;
        into.servos.insert(s.name.clone(), s);
    }
    for b in file.battery {
        validate_common(
            "battery",
            &b.name,
            &b.provenance,
            &b.price_usd,
            &b.body_mm,
            b.mass_g,
        )?;
        positive("battery", &b.name, "capacity_mah", b.capacity_mah)?;
        positive("battery", &b.name, "nominal_v", b.nominal_v)?;
        into.batteries.insert(b.name.clone(), b);
    }
    for b in file.board {
        validate_common(
            "board",
            &b.name,
            &b.provenance,
            &b.price_usd,
            &b.body_mm,
            b.mass_g,
        )?;
        into.boards.insert(b.name.clone(), b);
    }
    for s in file.switch {
        validate_common(
            "switch",
            &s.name,
            &s.provenance,
            &s.price_usd,
            &s.body_mm,
            s.mass_g,
        )?;
        into.switches.insert(s.name.clone(), s);
    }
    for h in file.hardware {
        let dims = [h.diameter_mm, h.length_mm.max(h.diameter_mm), h.diameter_mm];
        validate_common(
            "hardware",
            &h.name,
            &h.provenance,
            &h.price_usd,
            &dims,
            h.mass_g,
        )?;
        into.hardware.insert(h.name.clone(), h);
    }
    for m in file.material {
        validate_provenance("material", &m.name, &m.provenance)?;
        positive("material", &m.name, "density_kg_m3", m.density_kg_m3)?;
        if m.kind != "casting" && m.kind != "tooling" {
            return Err(bad(
                "material",
                &m.name,
                "kind",
                &m.kind,
                "casting or tooling",
            ));
        }
        into.materials.insert(m.name.clone(), m);
    }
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

fn validate_common(
    kind: &'static str,
    name: &str,
    p: &Provenance,
    price: &[PriceBreak],
    dims: &[f64; 3],
    mass_g: f64,
) -> Result<(), CatalogError> {
    validate_provenance(kind, name, p)?;
    for (i, d) in dims.iter().enumerate() {
        positive(kind, name, &format!("dimension {}", i + 1), *d)?;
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
    if price.windows(2).any(|w| w[1].qty <= w[0].qty) || price.iter().any(|b| !(b.usd >= 0.0)) {
        return Err(bad(
            kind,
            name,
            "price_usd",
            "(breaks)",
            "ascending qty and non-negative usd",
        ));
    }
    Ok(())
}

fn validate_servo(s: &Servo) -> Result<(), CatalogError> {
    validate_common(
        "servo",
        &s.name,
        &s.provenance,
        &s.price_usd,
        &s.body_mm,
        s.mass_g,
    )?;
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
    }
    Ok(())
}
