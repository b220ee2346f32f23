//! The scenes and the timing of the `bench_frame` example: the variants (Bevy's
//! `StandardMaterial` baseline and BADFs of 1–16 layers, with and without shape features and
//! keys), each drawn on a grid of spheres under one directional light.

use bevy::camera::RenderTarget;
use bevy::core_pipeline::prepass::NormalPrepass;
use bevy::core_pipeline::tonemapping::{DebandDither, Tonemapping};
use bevy::prelude::*;
use bevy_badf::curvature::CurvaturePass;
use bevy_badf::headless::{Headless, target_image};
use bevy_badf::material::{BadfMaterial, BadfPipelineKey};
use bevy_badf::model::*;

/// What the spheres are drawn with.
#[derive(Clone, Copy, Debug)]
pub enum Variant {
    /// Bevy's `StandardMaterial`: the baseline.
    Standard,
    /// A BADF of `layers` layers (a mix of shading types and blends).
    Badf {
        /// Number of layers, 1..=16.
        layers: usize,
        /// With shape features (runs the curvature pass).
        shape: bool,
        /// With key directions.
        keys: bool,
    },
}

impl Variant {
    /// The variant's row label.
    pub fn name(&self) -> String {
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

/// Every variant, in table order.
pub fn variants() -> Vec<Variant> {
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

/// One variant's timings and what ran.
pub struct Measured {
    /// Median GPU ms per render pass (timestamp queries), if the adapter has them.
    pub gpu: Vec<(String, f64)>,
    /// Median frame time, ms.
    pub median: f64,
    /// 10th percentile frame time, ms.
    pub p10: f64,
    /// 90th percentile frame time, ms.
    pub p90: f64,
    /// The shader's defs (BADF) or name (baseline).
    pub defs: String,
    /// The passes that ran, in order.
    pub passes: String,
}

/// Renders `variant` at `w`×`h` with `meshes` spheres: `warmup` frames, then `frames` timed.
pub fn run(
    variant: Variant,
    (w, h): (u32, u32),
    meshes: u32,
    warmup: u32,
    frames: u32,
) -> Result<Measured, String> {
    let mut app = Headless::quiet_with(|app| {
        app.add_plugins(bevy::render::diagnostic::RenderDiagnosticsPlugin);
    });
    let (camera, defs) = spawn(&mut app, variant, (w, h), meshes)?;
    app.settle(4).map_err(|e| e.to_string())?;
    for _ in 0..warmup {
        app.update();
        app.finish_gpu();
    }
    let (mut times, gpu) = time_frames(&mut app, frames);
    times.sort_by(f64::total_cmp);
    let q = |f: f64| times[((times.len() - 1) as f64 * f).round() as usize];
    let e = app.world().entity(camera);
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
        defs: defs.unwrap_or_else(|| shader_defs(app.world())),
        passes: passes.join(" → "),
    })
}

/// Spawns the scene of `variant`: the spheres, one directional light and the camera. Returns
/// the camera and, for the baseline, its shader's name (`None`: read the BADF's defs).
fn spawn(
    app: &mut Headless,
    variant: Variant,
    (w, h): (u32, u32),
    meshes: u32,
) -> Result<(Entity, Option<String>), String> {
    let world = app.world_mut();
    let target = world
        .resource_mut::<Assets<Image>>()
        .add(target_image(w, h));
    let mesh = world
        .resource_mut::<Assets<Mesh>>()
        .add(Sphere::new(0.45).mesh().uv(64, 32));
    let cols = (meshes as f32).sqrt().ceil() as u32;
    let mut defs = Some(String::from("PBR (bevy_pbr::pbr)"));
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
            defs = None;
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
    Ok((camera, defs))
}

/// Times `frames` frames: wall milliseconds each, and the median GPU milliseconds per pass
/// (timestamp queries, where the adapter has them).
fn time_frames(app: &mut Headless, frames: u32) -> (Vec<f64>, Vec<(String, f64)>) {
    let mut gpu_samples: std::collections::BTreeMap<String, Vec<f64>> = Default::default();
    let times: Vec<f64> = (0..frames)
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
    (times, gpu)
}

/// The shader defs of the scene's BADF material (without the `BADF_` prefix).
fn shader_defs(world: &World) -> String {
    let Some((_, m)) = world.resource::<Assets<BadfMaterial>>().iter().next() else {
        return String::new();
    };
    BadfPipelineKey::from(m)
        .shader_defs()
        .iter()
        .filter_map(|d| match d {
            bevy::shader::ShaderDefVal::Bool(name, true) => {
                Some(name.trim_start_matches("BADF_").to_string())
            }
            _ => None,
        })
        .collect::<Vec<_>>()
        .join(" ")
}
