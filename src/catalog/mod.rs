//! Component catalog: servos, batteries, boards, switches, hardware and
//! materials, built in as TOML and extensible by a user's own TOML file.
//!
//! # Purpose and design
//! Every number in the catalog carries its trust: an entry names its
//! `source`, or says `estimate = true`; a field that the source did not give
//! is listed by name in the entry's `estimated` list. The built-in data live
//! in `src/catalog/data/*.toml` (one file per kind) and are compiled into the
//! binary, so a fresh clone needs no data files at run time.

mod error;
mod load;
mod pairing;
mod types;

pub use error::{one_line, CatalogError};
pub use load::{
    estimable_fields, load_builtin, load_with_user_file, parse_catalog, MATERIAL_KINDS,
};
pub use pairing::pairing_warnings;
pub use types::*;
