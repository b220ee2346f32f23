//! Error against run time of the biharmonic key weights, per sphere level: prints a markdown
//! table and writes an SVG plot (part (b) of `docs/error-vs-runtime.md`, which the
//! `error_report` example regenerates whole).
//!
//! ```text
//! cargo run --release --all-features --example key_levels -- [--max-level 7]
//!     [--svg docs/images/key-levels.svg | --no-svg]
//! ```
//!
//! `--help` lists the options with their ranges and defaults.

#[path = "support/plot.rs"]
mod plot;
#[path = "support/key_levels.rs"]
mod report;

use std::path::PathBuf;

use bevy_badf::model::MAX_KEY_LEVEL as MAX_LEVEL;
use clap::{Parser, value_parser};

/// Error against run time of the biharmonic key weights per sphere level: prints a markdown
/// table and writes an SVG plot.
#[derive(Parser)]
#[command(name = "key_levels", args_override_self = true)]
struct Args {
    /// Finest key sphere level measured, from level 2 up (2–8)
    #[arg(
        long,
        value_name = "LEVEL",
        value_parser = value_parser!(u32).range(2..=i64::from(MAX_LEVEL)),
        default_value_t = 7,
    )]
    max_level: u32,
    /// Where to write the SVG plot
    #[arg(
        long,
        value_name = "FILE",
        default_value = "docs/images/key-levels.svg",
        default_value_if("no_svg", "true", None),
        overrides_with = "no_svg"
    )]
    svg: Option<PathBuf>,
    /// Write no plot
    #[arg(long, overrides_with = "svg")]
    no_svg: bool,
}

fn main() -> Result<(), String> {
    let Args { max_level, svg, .. } = Args::parse();
    let rows = report::measure(max_level)?;
    print!("{}", report::table(&rows));
    if let Some(path) = svg {
        std::fs::write(&path, report::figure(&rows))
            .map_err(|e| format!("{}: {e}", path.display()))?;
        println!("\nwrote {}", path.display());
    }
    Ok(())
}
