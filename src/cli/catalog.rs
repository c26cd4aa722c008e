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

fn trust(v: &Value) -> String {
    if v.get("estimate").and_then(Value::as_bool) == Some(true) {
        "estimate".to_string()
    } else {
        let n = v
            .get("estimated")
            .and_then(Value::as_array)
            .map_or(0, Vec::len);
        if n == 0 {
            "sourced".to_string()
        } else {
            format!("sourced, {n} fields estimated")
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
            println!("{kind} {name}");
            let text =
                toml::to_string_pretty(entry).map_err(|e| CliError::Failed(e.to_string()))?;
            print!("{text}");
            Ok(())
        }
    }
}
