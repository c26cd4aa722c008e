//! The `modgen` binary: parses arguments and hands them to the library.
use clap::Parser;

fn main() {
    let cli = modgen::cli::Cli::parse();
    std::process::exit(modgen::cli::run(cli));
}
