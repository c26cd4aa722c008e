//! `molds/manifest.json`: every piece with its file, stage, part, pull,
//! volume, box and machining side, and per mold the casting volume, the
//! stock size, the openings and the post-operations. The cost and toolpath
//! stages read the same data from [`MoldSet`] in memory.

use super::MoldSet;
use serde_json::{json, Value};

/// The manifest document.
pub fn manifest(set: &MoldSet) -> Value {
    let molds: Vec<Value> = set
        .molds
        .iter()
        .map(|m| {
            let pieces: Vec<Value> = m
                .pieces
                .iter()
                .map(|p| {
                    let mut v = serde_json::to_value(p).unwrap_or(Value::Null);
                    v["file"] = json!(format!("{}.stl", p.file_stem));
                    v["stage"] = json!(m.stage);
                    v["part"] = json!(m.part.file_stem());
                    v
                })
                .collect();
            let mut v = serde_json::to_value(m).unwrap_or(Value::Null);
            v["pieces"] = Value::Array(pieces);
            v["part"] = json!(m.part.file_stem());
            v
        })
        .collect();
    json!({
        "units": {
            "length": "mm",
            "volume": "m3",
            "frame": "module frame: x towards the head, z up, the U-joint centre at the origin; pieces in their closed-mold position"
        },
        "molds": molds,
    })
}
