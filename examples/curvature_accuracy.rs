//! Error against run time of the curvature pass, per kernel radius: κ measured on analytic
//! shapes (see `bevy_badf::curvature` for the formula) and the frame time the pass (with the
//! normal prepass it needs) adds to a frame without it. Prints a markdown table and writes an
//! SVG plot.
//!
//! ```text
//! cargo run --release --all-features --example curvature_accuracy -- [--size 480] [--frames 30]
//!     [--svg docs/images/curvature-accuracy.svg] [--smoke]
//! ```
//!
//! `--smoke` (CI) measures radii 1 and 2 on a 96² view for two frames and writes no plot.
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

use bevy_badf::curvature::MAX_RADIUS;

fn main() -> Result<(), String> {
    let mut size = 480;
    let mut frames = 30;
    let mut max_radius = MAX_RADIUS;
    let mut svg = Some("docs/images/curvature-accuracy.svg".to_string());
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut num = |name: &str| {
            it.next()
                .and_then(|v| v.parse::<u32>().ok())
                .filter(|v| *v >= 1)
                .ok_or(format!("{name} needs a positive whole number"))
        };
        match a.as_str() {
            "--size" => size = num("--size")?.clamp(64, 4096),
            "--frames" => frames = num("--frames")?,
            "--svg" => svg = it.next(),
            "--no-svg" => svg = None,
            "--smoke" => {
                (size, frames, max_radius) = (96, 2, 2);
                svg = None;
            }
            other => return Err(format!("unknown argument `{other}`")),
        }
    }
    let r = report::run(&report::Options {
        size,
        frames,
        max_radius,
    })?;
    print!("{}", report::table(&r));
    if let Some(path) = svg {
        std::fs::write(&path, report::figure(&r)).map_err(|e| format!("{path}: {e}"))?;
        println!("\nwrote {path}");
    }
    Ok(())
}
