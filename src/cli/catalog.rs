//! `modgen catalog list|show`.

use super::{print_json, CliError};
use crate::catalog::{load_with_user_file, Catalog};
use clap::{Args, Subcommand};
use serde_json::{json, Map, Value};
use std::path::PathBuf;

/// Arguments of `modgen catalog`.
#[derive(Debug, Args)]
pub struct CatalogArgs {
    /// What to do.
    #[command(subcommand)]
    pub action: CatalogAction,
    /// Extra catalog file (TOML) merged over the built-in one.
    #[arg(long, value_name = "FILE", global = true)]
    pub catalog: Option<PathBuf>,
    /// Print one JSON document instead of text.
    #[arg(long, global = true)]
    pub json: bool,
}

/// `list` or `show NAME`.
#[derive(Debug, Subcommand)]
pub enum CatalogAction {
    /// List every entry, by kind.
    List,
    /// Show one entry in full.
    Show {
        /// Entry name (any kind).
        name: String,
    },
}

fn kinds(cat: &Catalog) -> Result<Vec<(&'static str, Vec<Value>)>, CliError> {
    fn values<T: serde::Serialize>(
        m: &std::collections::BTreeMap<String, T>,
    ) -> Result<Vec<Value>, CliError> {
        m.values()
            .map(|v| serde_json::to_value(v).map_err(|e| CliError::Failed(e.to_string())))
            .collect()
    }
    Ok(vec![
        ("servos", values(&cat.servos)?),
        ("batteries", values(&cat.batteries)?),
        ("boards", values(&cat.boards)?),
        ("switches", values(&cat.switches)?),
        ("hardware", values(&cat.hardware)?),
        ("materials", values(&cat.materials)?),
    ])
}

/// The catalog-file table name of a listing kind (`servos` → `servo`).
fn singular(kind: &str) -> &'static str {
    match kind {
        "servos" => "servo",
        "batteries" => "battery",
        "boards" => "board",
        "switches" => "switch",
        "hardware" => "hardware",
        _ => "material",
    }
}

/// One entry as a `[[kind]]` table of a catalog file, fields in schema
/// order, so that it can be copied into a `--catalog` file and edited.
fn entry_toml(cat: &Catalog, kind: &str, name: &str) -> Result<String, CliError> {
    fn one<T: serde::Serialize>(
        table: &str,
        m: &std::collections::BTreeMap<String, T>,
        name: &str,
    ) -> Result<String, CliError> {
        let entry = m
            .get(name)
            .ok_or_else(|| CliError::Failed(format!("no {table} '{name}'")))?;
        let doc = std::collections::BTreeMap::from([(table, [entry])]);
        toml::to_string(&doc).map_err(|e| CliError::Failed(e.to_string()))
    }
    let table = singular(kind);
    match table {
        "servo" => one(table, &cat.servos, name),
        "battery" => one(table, &cat.batteries, name),
        "board" => one(table, &cat.boards, name),
        "switch" => one(table, &cat.switches, name),
        "hardware" => one(table, &cat.hardware, name),
        _ => one(table, &cat.materials, name),
    }
}

fn trust(v: &Value) -> String {
    if v.get("estimate").and_then(Value::as_bool) == Some(true) {
        "estimate".to_string()
    } else {
        let n = v
            .get("estimated")
            .and_then(Value::as_array)
            .map_or(0, Vec::len);
        match n {
            0 => "sourced".to_string(),
            1 => "sourced, 1 field estimated".to_string(),
            _ => format!("sourced, {n} fields estimated"),
        }
    }
}

/// Runs `modgen catalog`.
pub fn run(args: CatalogArgs) -> Result<(), CliError> {
    let cat = load_with_user_file(args.catalog.as_deref())?;
    let kinds = kinds(&cat)?;
    match args.action {
        CatalogAction::List => {
            if args.json {
                let mut doc = Map::new();
                for (kind, entries) in kinds {
                    doc.insert(kind.to_string(), Value::Array(entries));
                }
                return print_json(&Value::Object(doc));
            }
            for (kind, entries) in kinds {
                println!("{kind}:");
                for e in entries {
                    println!(
                        "  {:<18} {}  [{}]",
                        e["name"].as_str().unwrap_or(""),
                        e["model"].as_str().unwrap_or(""),
                        trust(&e)
                    );
                }
            }
            Ok(())
        }
        CatalogAction::Show { name } => {
            let found = kinds.iter().find_map(|(kind, entries)| {
                entries
                    .iter()
                    .find(|e| e["name"] == name.as_str())
                    .map(|e| (*kind, e))
            });
            let Some((kind, entry)) = found else {
                let known: Vec<&str> = kinds
                    .iter()
                    .flat_map(|(_, es)| es.iter().filter_map(|e| e["name"].as_str()))
                    .collect();
                return Err(CliError::Input(format!(
                    "name: unknown catalog entry '{name}'; known: {}",
                    known.join(", ")
                )));
            };
            if args.json {
                return print_json(&json!({ "kind": kind, "entry": entry }));
            }
            println!(
                "# {} '{name}' ({}); as a catalog file entry:",
                singular(kind),
                trust(entry)
            );
            print!("{}", entry_toml(&cat, kind, &name)?);
            Ok(())
        }
    }
}
