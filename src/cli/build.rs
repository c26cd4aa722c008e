//! `modgen build`.

use super::{CliError, DesignFlags};
use clap::Args;
use std::path::PathBuf;

/// Arguments of `modgen build`.
#[derive(Debug, Args)]
pub struct BuildArgs {
    /// The design.
    #[command(flatten)]
    pub design: DesignFlags,
    /// Output folder; parts/, molds/ and reports/ go below it.
    #[arg(long, value_name = "DIR", default_value = ".")]
    pub out: PathBuf,
    /// Print one JSON document instead of the text summary.
    #[arg(long)]
    pub json: bool,
}

/// Runs `modgen build`.
pub fn run(args: BuildArgs) -> Result<(), CliError> {
    let (_catalog, design) = args.design.resolve()?;
    let _ = (design, args.out, args.json);
    Err(CliError::Failed("build pipeline is being written".into()))
}
