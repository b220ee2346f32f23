//! Error against run time of the biharmonic key weights, per sphere level: prints a markdown
//! table and writes an SVG plot (part (b) of `docs/error-vs-runtime.md`, which the
//! `error_report` example regenerates whole).
//!
//! ```text
//! cargo run --release --all-features --example key_levels -- [--max-level 7] [--svg docs/images/key-levels.svg]
//! ```

#[path = "support/plot.rs"]
mod plot;
#[path = "support/key_levels.rs"]
mod report;

use bevy_badf::model::MAX_KEY_LEVEL as MAX_LEVEL;

fn main() -> Result<(), String> {
    let mut max_level = 7;
    let mut svg = Some("docs/images/key-levels.svg".to_string());
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        match a.as_str() {
            "--max-level" => {
                max_level = it
                    .next()
                    .and_then(|v| v.parse().ok())
                    .filter(|l| (2..=MAX_LEVEL).contains(l))
                    .ok_or(format!("--max-level needs a level in 2..={MAX_LEVEL}"))?
            }
            "--svg" => svg = it.next(),
            "--no-svg" => svg = None,
            other => return Err(format!("unknown argument `{other}`")),
        }
    }
    let rows = report::measure(max_level)?;
    print!("{}", report::table(&rows));
    if let Some(path) = svg {
        std::fs::write(&path, report::figure(&rows)).map_err(|e| format!("{path}: {e}"))?;
        println!("\nwrote {path}");
    }
    Ok(())
}
