//! Frame benchmark: the same scene drawn with Bevy's `StandardMaterial` (one directional light,
//! the baseline a user would pick) and with BADFs of 1–16 layers, with and without shape
//! features (the curvature pass) and keys, at several resolutions; then, for both, a
//! shadow-casting sun, and that sun with 8 point lights (BADF layers bound to them); each BADF
//! row's ratio is to the StandardMaterial row above it, with the same lights. Prints a markdown table and
//! writes a CSV of median frame times, their spread and the ratio to the baseline; lists for
//! each variant the shader defs and passes that ran.
//!
//! ```text
//! cargo run --release --all-features --example bench_frame -- [--sizes 800x600,1600x1200,3200x2400]
//!     [--meshes 16] [--warmup 5] [--frames 20] [--csv docs/bench-frame.csv | --no-csv] [--smoke]
//!     [--only "BADF 4 layers,BADF 4 layers + keys,…"]
//! ```
//!
//! `--help` lists the options with their ranges and defaults.
//!
//! Frame time = wall time of one `App::update` plus waiting for the device to finish it, so on a
//! software renderer (lavapipe) it is the whole cost of the frame; only ratios within one run
//! mean anything there. GPU time per pass comes from timestamp queries (Bevy's
//! `RenderDiagnosticsPlugin`) where the adapter has them. `--smoke` (CI) runs one small size
//! for two frames (flags given with it override its values).

use std::fmt::Write as _;
use std::path::PathBuf;

#[path = "support/bench_scene.rs"]
mod bench_scene;

use bench_scene::{Variant, run, variants};
use clap::{ArgAction, Parser, value_parser};

/// A frame size in pixels, `WxH`.
#[derive(Clone, Copy, Debug)]
struct Size(u32, u32);

impl std::fmt::Display for Size {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}x{}", self.0, self.1)
    }
}

/// `WxH`, each a whole number of pixels.
fn parse_size(s: &str) -> Result<Size, String> {
    let (w, h) = s.split_once('x').ok_or(format!("`{s}` is not WxH"))?;
    let px = |v: &str| {
        v.parse()
            .map_err(|_| format!("`{v}` in `{s}` is not a whole number of pixels"))
    };
    Ok(Size(px(w)?, px(h)?))
}

/// Frame benchmark: `StandardMaterial` against BADFs of 1–16 layers (with and without shape
/// features and keys); prints a markdown table and writes a CSV of median frame times.
#[derive(Parser)]
#[command(name = "bench_frame", args_override_self = true)]
struct Args {
    /// Frame sizes to measure, width×height in pixels, comma-separated (--smoke: 320x240)
    #[arg(
        long,
        value_name = "WxH,…",
        value_parser = parse_size,
        value_delimiter = ',',
        action = ArgAction::Set,
        default_value = "800x600,1600x1200,3200x2400",
        default_value_if("smoke", "true", "320x240"),
    )]
    sizes: Vec<Size>,
    /// Spheres in the scene, on a square grid (1–4096; --smoke: 4)
    #[arg(
        long,
        value_name = "N",
        value_parser = value_parser!(u32).range(1..=4096),
        default_value_t = 16,
        default_value_if("smoke", "true", "4"),
    )]
    meshes: u32,
    /// Unmeasured frames before the measured ones (0 or more; --smoke: 1)
    #[arg(
        long,
        value_name = "N",
        default_value_t = 5,
        default_value_if("smoke", "true", "1")
    )]
    warmup: u32,
    /// Measured frames per variant and size (1 or more; --smoke: 2)
    #[arg(
        long,
        value_name = "N",
        value_parser = value_parser!(u32).range(1..),
        default_value_t = 20,
        default_value_if("smoke", "true", "2"),
    )]
    frames: u32,
    /// Where to write the CSV of the results (--smoke: none)
    #[arg(
        long,
        value_name = "FILE",
        default_value = "docs/bench-frame.csv",
        default_value_ifs([("smoke", "true", None), ("no_csv", "true", None)]),
        overrides_with = "no_csv",
    )]
    csv: Option<PathBuf>,
    /// Write no CSV
    #[arg(long, overrides_with = "csv")]
    no_csv: bool,
    /// Measure only the BADF rows named (comma-separated, as in the table's first column),
    /// and the StandardMaterial baselines (default: every row)
    #[arg(long, value_name = "TEXT,…", value_delimiter = ',')]
    only: Vec<String>,
    /// CI's quick run: one 320x240 size, 4 spheres, 1 warm-up and 2 measured frames, no CSV
    /// (flags given with it override these)
    #[arg(long)]
    smoke: bool,
}

fn main() -> Result<(), String> {
    let Args {
        sizes,
        meshes,
        warmup,
        frames,
        csv: csv_path,
        only,
        ..
    } = Args::parse();
    let wanted =
        |v: &Variant| only.is_empty() || v.is_baseline() || only.iter().any(|o| v.name() == *o);
    let mut csv = String::from(
        "width,height,variant,median_ms,p10_ms,p90_ms,ratio_to_standard,gpu_ms_per_pass,shader_defs,passes\n",
    );
    for &Size(w, h) in &sizes {
        println!("\n### {w}×{h}, {meshes} spheres, {warmup} warm-up + {frames} measured frames\n");
        println!(
            "| variant | median ms | p10–p90 ms | × StandardMaterial (same lights) | GPU ms per pass | shader defs | passes |"
        );
        println!("| --- | ---: | ---: | ---: | --- | --- | --- |");
        // Each StandardMaterial row is the baseline of the BADF rows after it (the same lights).
        let mut base = f64::NAN;
        for v in variants().into_iter().filter(wanted) {
            let m = run(v, (w, h), meshes, warmup, frames)?;
            if v.is_baseline() && v != Variant::StandardUnlit {
                base = m.median;
            }
            let ratio = m.median / base;
            let gpu = if m.gpu.is_empty() {
                "(no timestamps)".to_string()
            } else {
                m.gpu
                    .iter()
                    .map(|(p, ms)| format!("{p} {ms:.2}"))
                    .collect::<Vec<_>>()
                    .join("; ")
            };
            println!(
                "| {} | {:.2} | {:.2}–{:.2} | {ratio:.2} | {gpu} | {} | {} |",
                v.name(),
                m.median,
                m.p10,
                m.p90,
                m.defs,
                m.passes
            );
            writeln!(
                csv,
                "{w},{h},{},{:.3},{:.3},{:.3},{ratio:.4},{gpu},{},{}",
                v.name(),
                m.median,
                m.p10,
                m.p90,
                m.defs,
                m.passes
            )
            .expect("write to a String");
        }
    }
    if let Some(path) = csv_path {
        std::fs::write(&path, csv).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("\nwrote {}", path.display());
    }
    Ok(())
}
