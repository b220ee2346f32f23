//! Writes the biharmonic weights of a key set on a 128 × 64 equirectangular grid, and a
//! picture of which key dominates where.
//!
//! ```text
//! cargo run --release --all-features --example key_weights -- --keys "x,y,z;x,y,z;…" --level N [--raw]
//!     --csv FILE --png FILE
//! ```
//!
//! `--help` lists the options with their ranges.
//!
//! Directions: longitude λ, latitude φ (degrees) ↦ (cos φ sin λ, sin φ, cos φ cos λ): +Y up,
//! λ = 0 towards +Z. CSV rows: longitude, latitude, x, y, z, w_1 … w_K (`--raw`: before the
//! smooth step and renormalisation). The PNG (512 × 256, same projection) colours each
//! direction by the weighted mix of the keys' colours, darkens where the dominant key changes,
//! and marks each key with a white dot.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use bevy::math::DVec3;
use bevy_badf::keys::KeyWeights;
use bevy_badf::model::MAX_KEY_LEVEL as MAX_LEVEL;
use clap::{Parser, value_parser};

/// Writes the biharmonic weights of a key set on a 128 × 64 equirectangular grid (CSV) and a
/// picture of which key dominates where (PNG).
#[derive(Parser)]
#[command(name = "key_weights", args_override_self = true)]
struct Args {
    /// Key directions, `x,y,z` each (any non-zero length), separated by `;`
    #[arg(long, value_name = "x,y,z;x,y,z;…", value_parser = parse_keys)]
    keys: ::std::vec::Vec<DVec3>,
    /// Key sphere level: 10·4^N + 2 vertices (0–8)
    #[arg(long, value_name = "N", value_parser = value_parser!(u32).range(0..=i64::from(MAX_LEVEL)))]
    level: u32,
    /// Write the weights before the smooth step and renormalisation
    #[arg(long)]
    raw: bool,
    /// Where to write the weights (CSV: longitude, latitude, x, y, z, w_1 … w_K; degrees)
    #[arg(long, value_name = "FILE")]
    csv: PathBuf,
    /// Where to write the picture of the dominant keys (PNG, 512 × 256)
    #[arg(long, value_name = "FILE")]
    png: PathBuf,
}

/// `--keys`' value: `x,y,z` per key, separated by `;` (empty entries skipped).
fn parse_keys(s: &str) -> Result<Vec<DVec3>, String> {
    s.split(';')
        .filter(|k| !k.trim().is_empty())
        .enumerate()
        .map(|(i, k)| {
            let c: Vec<f64> = k
                .split(',')
                .map(|x| x.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|e| format!("key {i} `{k}`: {e}"))?;
            match c[..] {
                [x, y, z] => Ok(DVec3::new(x, y, z)),
                _ => Err(format!("key {i} `{k}` needs three numbers x,y,z")),
            }
        })
        .collect()
}

fn direction(lon: f64, lat: f64) -> DVec3 {
    let (lon, lat) = (lon.to_radians(), lat.to_radians());
    DVec3::new(lat.cos() * lon.sin(), lat.sin(), lat.cos() * lon.cos())
}

/// A colour per key, well apart in hue.
fn key_color(k: usize) -> [f64; 3] {
    const PALETTE: [[f64; 3]; 8] = [
        [0.90, 0.30, 0.25],
        [0.25, 0.55, 0.90],
        [0.30, 0.75, 0.35],
        [0.95, 0.75, 0.20],
        [0.65, 0.35, 0.80],
        [0.20, 0.80, 0.80],
        [0.95, 0.50, 0.70],
        [0.55, 0.45, 0.30],
    ];
    PALETTE[k % PALETTE.len()]
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), String> {
    let args = Args::parse();
    let weights = KeyWeights::new(&args.keys, args.level).map_err(|e| e.to_string())?;
    let k = args.keys.len();
    let eval = |d: DVec3| {
        if args.raw {
            weights.eval_raw(d)
        } else {
            weights.eval(d)
        }
    };
    let mut csv = String::from("longitude,latitude,x,y,z");
    (1..=k).for_each(|i| write!(csv, ",w_{i}").unwrap());
    csv.push('\n');
    let (w, h) = (128, 64);
    for j in 0..h {
        for i in 0..w {
            let lon = -180.0 + (i as f64 + 0.5) * 360.0 / w as f64;
            let lat = 90.0 - (j as f64 + 0.5) * 180.0 / h as f64;
            let d = direction(lon, lat);
            write!(csv, "{lon},{lat},{},{},{}", d.x, d.y, d.z).unwrap();
            for x in eval(d) {
                write!(csv, ",{x}").unwrap();
            }
            csv.push('\n');
        }
    }
    std::fs::write(&args.csv, csv).map_err(|e| format!("{}: {e}", args.csv.display()))?;

    let (pw, ph) = (512u32, 256u32);
    let dominant = |lon: f64, lat: f64| {
        let ws = weights.eval(direction(lon, lat));
        let best = (0..k).max_by(|a, b| ws[*a].total_cmp(&ws[*b])).unwrap_or(0);
        (ws, best)
    };
    let mut img = image::RgbImage::new(pw, ph);
    for y in 0..ph {
        for x in 0..pw {
            let lon = -180.0 + (x as f64 + 0.5) * 360.0 / pw as f64;
            let lat = 90.0 - (y as f64 + 0.5) * 180.0 / ph as f64;
            let (ws, best) = dominant(lon, lat);
            let mut c = [0.0; 3];
            for (kk, wk) in ws.iter().enumerate() {
                let kc = key_color(kk);
                (0..3).for_each(|i| c[i] += wk * kc[i]);
            }
            let step = 360.0 / pw as f64;
            let border = dominant(lon + step, lat).1 != best || dominant(lon, lat - step).1 != best;
            let shade = if border { 0.35 } else { 1.0 };
            img.put_pixel(
                x,
                y,
                image::Rgb(c.map(|v| (v * shade * 255.0).round() as u8)),
            );
        }
    }
    for key in weights.keys() {
        let lon = key.x.atan2(key.z).to_degrees();
        let lat = key.y.clamp(-1.0, 1.0).asin().to_degrees();
        let cx = ((lon + 180.0) / 360.0 * pw as f64) as i64;
        let cy = ((90.0 - lat) / 180.0 * ph as f64) as i64;
        for dy in -3i64..=3 {
            for dx in -3i64..=3 {
                if dx * dx + dy * dy <= 9 {
                    let (x, y) = (
                        (cx + dx).rem_euclid(pw as i64),
                        (cy + dy).clamp(0, ph as i64 - 1),
                    );
                    img.put_pixel(x as u32, y as u32, image::Rgb([255, 255, 255]));
                }
            }
        }
    }
    img.save(&args.png)
        .map_err(|e| format!("{}: {e}", args.png.display()))?;
    let raw = weights.raw();
    println!(
        "{k} keys, level {} ({} vertices): factor {:.1} ms, solve {:.1} ms; wrote {} and {}",
        args.level,
        weights.sphere().vertices.len(),
        raw.factor_seconds * 1e3,
        raw.solve_seconds * 1e3,
        args.csv.display(),
        args.png.display()
    );
    Ok(())
}
