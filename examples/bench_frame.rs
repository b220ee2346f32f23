//! Frame benchmark: the same scene drawn with Bevy's `StandardMaterial` (one directional light,
//! the baseline a user would pick) and with BADFs of 1–16 layers, with and without shape
//! features (the curvature pass) and keys, at several resolutions. Prints a markdown table and
//! writes a CSV of median frame times, their spread and the ratio to the baseline; lists for
//! each variant the shader defs and passes that ran.
//!
//! ```text
//! cargo run --release --all-features --example bench_frame -- [--sizes 800x600,1600x1200,3200x2400]
//!     [--meshes 16] [--warmup 5] [--frames 20] [--csv docs/bench-frame.csv | --no-csv] [--smoke]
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

use bevy::camera::RenderTarget;
use bevy::core_pipeline::prepass::NormalPrepass;
use bevy::core_pipeline::tonemapping::{DebandDither, Tonemapping};
use bevy::prelude::*;
use bevy_badf::curvature::CurvaturePass;
use bevy_badf::headless::{Headless, target_image};
use bevy_badf::material::{BadfMaterial, BadfPipelineKey};
use bevy_badf::model::*;
use clap::{ArgAction, Parser, value_parser};

#[derive(Clone, Copy, Debug)]
enum Variant {
    Standard,
    Badf {
        layers: usize,
        shape: bool,
        keys: bool,
    },
}

impl Variant {
    fn name(&self) -> String {
        match self {
            Variant::Standard => "StandardMaterial + 1 directional light".into(),
            Variant::Badf {
                layers,
                shape,
                keys,
            } => format!(
                "BADF {layers} layer{}{}{}",
                if *layers == 1 { "" } else { "s" },
                if *shape { " + shape" } else { "" },
                if *keys { " + keys" } else { "" }
            ),
        }
    }
}

fn variants() -> Vec<Variant> {
    let mut v = vec![Variant::Standard];
    for layers in [1, 2, 4, 8, 16] {
        v.push(Variant::Badf {
            layers,
            shape: false,
            keys: false,
        });
    }
    v.push(Variant::Badf {
        layers: 4,
        shape: true,
        keys: false,
    });
    v.push(Variant::Badf {
        layers: 4,
        shape: false,
        keys: true,
    });
    v.push(Variant::Badf {
        layers: 4,
        shape: true,
        keys: true,
    });
    v
}

/// `n` layers cycling through the shading types and blends (a realistic mix).
fn badf(n: usize, shape: bool) -> Badf {
    let layers = (0..n)
        .map(|i| {
            let k = i as f64;
            let layer = Layer::new(
                bevy::math::DVec3::new(k.sin(), 0.6, k.cos()),
                ShadingType::ALL[i % 3],
                Profile::new(0.05 * (i % 4) as f64, 0.6, 1.2 + 0.1 * (i % 5) as f64)
                    .expect("valid profile"),
                Rgba::new(0.2 + 0.05 * (i % 10) as f64, 0.5, 0.8, 0.6),
                Blend::ALL[i % 4],
            )
            .expect("valid layer");
            if shape {
                layer.with_shape(Shape {
                    slope: 1.0,
                    offset: 0.3,
                    convex: Rgba::rgb(1.0, 0.9, 0.7),
                    concave: Rgba::rgb(0.2, 0.2, 0.5),
                })
            } else {
                layer
            }
        })
        .collect();
    Badf::new(Rgba::rgb(0.1, 0.1, 0.12), layers).expect("valid BADF")
}

fn keys() -> Keys {
    Keys {
        keys: vec![
            Key {
                direction: bevy::math::DVec3::Z,
                layers: vec![],
            },
            Key {
                direction: -bevy::math::DVec3::Z,
                layers: vec![LayerKey {
                    cut_off: Some(2.0),
                    color: Some(Rgba::rgb(0.3, 0.3, 0.3)),
                    ..default()
                }],
            },
        ],
        ..default()
    }
}

struct Measured {
    /// Median GPU ms per render pass (timestamp queries), if the adapter has them.
    gpu: Vec<(String, f64)>,
    median: f64,
    p10: f64,
    p90: f64,
    defs: String,
    passes: String,
}

fn run(
    variant: Variant,
    (w, h): (u32, u32),
    meshes: u32,
    warmup: u32,
    frames: u32,
) -> Result<Measured, String> {
    let mut app = Headless::quiet_with(|app| {
        app.add_plugins(bevy::render::diagnostic::RenderDiagnosticsPlugin);
    });
    let world = app.world_mut();
    let target = world
        .resource_mut::<Assets<Image>>()
        .add(target_image(w, h));
    let mesh = world
        .resource_mut::<Assets<Mesh>>()
        .add(Sphere::new(0.45).mesh().uv(64, 32));
    let cols = (meshes as f32).sqrt().ceil() as u32;
    let mut defs = String::from("PBR (bevy_pbr::pbr)");
    let spawn_at = |i: u32| {
        let (c, r) = (i % cols, i / cols);
        Transform::from_xyz(
            c as f32 - (cols - 1) as f32 / 2.0,
            (cols - 1) as f32 / 2.0 - r as f32,
            0.0,
        )
    };
    match variant {
        Variant::Standard => {
            let material = world
                .resource_mut::<Assets<StandardMaterial>>()
                .add(StandardMaterial {
                    base_color: Color::srgb(0.8, 0.5, 0.3),
                    perceptual_roughness: 0.5,
                    ..default()
                });
            for i in 0..meshes {
                world.spawn((
                    Mesh3d(mesh.clone()),
                    MeshMaterial3d(material.clone()),
                    spawn_at(i),
                ));
            }
        }
        Variant::Badf {
            layers,
            shape,
            keys: keyed,
        } => {
            let mut m = BadfMaterial::new(badf(layers, shape)).map_err(|e| e.to_string())?;
            if keyed {
                m = m.with_keys(keys()).map_err(|e| e.to_string())?;
            }
            let material = world.resource_mut::<Assets<BadfMaterial>>().add(m);
            for i in 0..meshes {
                world.spawn((
                    Mesh3d(mesh.clone()),
                    MeshMaterial3d(material.clone()),
                    spawn_at(i),
                ));
            }
            defs.clear();
        }
    }
    world.spawn((
        DirectionalLight::default(),
        Transform::from_xyz(-1.0, 2.0, 3.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    let camera = world
        .spawn((
            Camera3d::default(),
            RenderTarget::Image(target.into()),
            Transform::from_xyz(0.0, 0.0, cols as f32 * 1.4 + 1.0).looking_at(Vec3::ZERO, Vec3::Y),
            Tonemapping::None,
            DebandDither::Disabled,
        ))
        .id();
    app.settle(4).map_err(|e| e.to_string())?;
    for _ in 0..warmup {
        app.update();
        app.finish_gpu();
    }
    let mut gpu_samples: std::collections::BTreeMap<String, Vec<f64>> = Default::default();
    let mut times: Vec<f64> = (0..frames)
        .map(|_| {
            let ms = app.timed_frame();
            let store = app
                .world_mut()
                .resource::<bevy::diagnostic::DiagnosticsStore>();
            for d in store.iter() {
                let path = d.path().as_str();
                let pass = path
                    .strip_prefix("render/")
                    .and_then(|p| p.strip_suffix("/elapsed_gpu"));
                if let (Some(pass), Some(v)) = (pass, d.value()) {
                    gpu_samples.entry(pass.to_string()).or_default().push(v);
                }
            }
            ms
        })
        .collect();
    let gpu = gpu_samples
        .into_iter()
        .map(|(pass, mut v)| {
            v.sort_by(f64::total_cmp);
            (pass, v[v.len() / 2])
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let q = |f: f64| times[((times.len() - 1) as f64 * f).round() as usize];
    let world = app.world_mut();
    if defs.is_empty() {
        let m = world
            .resource::<Assets<BadfMaterial>>()
            .iter()
            .next()
            .map(|(_, m)| m.clone());
        if let Some(m) = m {
            let key = BadfPipelineKey::from(&m);
            defs = key
                .shader_defs()
                .iter()
                .filter_map(|d| match d {
                    bevy::shader::ShaderDefVal::Bool(name, true) => {
                        Some(name.trim_start_matches("BADF_").to_string())
                    }
                    _ => None,
                })
                .collect::<Vec<_>>()
                .join(" ");
        }
    }
    let e = world.entity(camera);
    let mut passes = vec!["main"];
    if e.contains::<NormalPrepass>() {
        passes.insert(0, "prepass");
    }
    if e.contains::<CurvaturePass>() {
        passes.insert(1, "curvature");
    }
    Ok(Measured {
        gpu,
        median: q(0.5),
        p10: q(0.1),
        p90: q(0.9),
        defs,
        passes: passes.join(" → "),
    })
}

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
        ..
    } = Args::parse();
    let mut csv = String::from(
        "width,height,variant,median_ms,p10_ms,p90_ms,ratio_to_standard,gpu_ms_per_pass,shader_defs,passes\n",
    );
    for &Size(w, h) in &sizes {
        println!("\n### {w}×{h}, {meshes} spheres, {warmup} warm-up + {frames} measured frames\n");
        println!(
            "| variant | median ms | p10–p90 ms | × StandardMaterial | GPU ms per pass | shader defs | passes |"
        );
        println!("| --- | ---: | ---: | ---: | --- | --- | --- |");
        let mut base = None;
        for v in variants() {
            let m = run(v, (w, h), meshes, warmup, frames)?;
            let b = *base.get_or_insert(m.median);
            let ratio = m.median / b;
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
