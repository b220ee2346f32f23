//! Error against run time of the curvature pass, per kernel radius: κ measured on analytic
//! shapes (see `bevy_badf::curvature` for the formula) and the frame time the pass (with the
//! normal prepass it needs) adds to a frame without it. Prints a markdown table and writes an
//! SVG plot.
//!
//! ```text
//! cargo run --release --all-features --example curvature_accuracy -- [--size 480] [--frames 30]
//!     [--svg docs/images/curvature-accuracy.svg | --no-svg] [--smoke]
//! ```
//!
//! `--smoke` (CI) measures radii 1 and 2 on a 96² view for two frames and writes no plot (flags
//! given with it override its values). `--help` lists the options with their ranges and
//! defaults.
//!
//! Shapes (orthographic, the viewport is [−1, 1]², so r = ½ is a radius of half the viewport
//! height): a sphere of r = ½ (κ = 2) and of r = ¼ (κ = 4), a concave bowl of r = ½ (κ = −2),
//! a cylinder of r = ½ (κ = 1) and a plane (κ = 0). Errors are relative (absolute for the
//! plane), over the disc of 90 % of the shape's radius (the cylinder: |x|, |y| ≤ 0.8).
//! Times: wall time per frame (update + waiting for the GPU), median of `--frames` frames after
//! the pipelines are ready, for the r = ½ sphere at `--size`², against the same frame drawn by
//! a material without shape features (no prepass, no pass) and by that material with the depth
//! and normal prepasses forced on (so "pass alone" is the curvature pass's own cost), all in
//! the same run. On a software renderer (lavapipe) only the ratios mean anything.

#[path = "support/plot.rs"]
mod plot;
#[path = "support/curvature_accuracy.rs"]
mod report;

use std::path::PathBuf;

use bevy_badf::curvature::MAX_RADIUS;
use clap::{Parser, value_parser};

/// Error against run time of the curvature pass per kernel radius: prints a markdown table and
/// writes an SVG plot.
#[derive(Parser)]
#[command(name = "curvature_accuracy", args_override_self = true)]
struct Args {
    /// Side of the square view, pixels (64–4096; --smoke: 96)
    #[arg(
        long,
        value_name = "PIXELS",
        value_parser = value_parser!(u32).range(64..=4096),
        default_value_t = 480,
        default_value_if("smoke", "true", "96"),
    )]
    size: u32,
    /// Measured frames per timing, after the pipelines are ready (1 or more; --smoke: 2)
    #[arg(
        long,
        value_name = "N",
        value_parser = value_parser!(u32).range(1..),
        default_value_t = 30,
        default_value_if("smoke", "true", "2"),
    )]
    frames: u32,
    /// Where to write the SVG plot (--smoke: none)
    #[arg(
        long,
        value_name = "FILE",
        default_value = "docs/images/curvature-accuracy.svg",
        default_value_ifs([("smoke", "true", None), ("no_svg", "true", None)]),
        overrides_with = "no_svg",
    )]
    svg: Option<PathBuf>,
    /// Write no plot
    #[arg(long, overrides_with = "svg")]
    no_svg: bool,
    /// CI's quick run: radii 1 and 2 only, a 96² view, 2 frames, no plot (flags given with it
    /// override these)
    #[arg(long)]
    smoke: bool,
}

fn main() -> Result<(), String> {
    let Args {
        size,
        frames,
        svg,
        smoke,
        ..
    } = Args::parse();
    let max_radius = if smoke { 2 } else { MAX_RADIUS };
    let r = report::run(&report::Options {
        size,
        frames,
        max_radius,
    })?;
    print!("{}", report::table(&r));
    if let Some(path) = svg {
        std::fs::write(&path, report::figure(&r))
            .map_err(|e| format!("{}: {e}", path.display()))?;
        println!("\nwrote {}", path.display());
    }
    Ok(())
}
