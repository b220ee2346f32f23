//! The scenes and the timing of the `bench_frame` example: the variants (Bevy's
//! `StandardMaterial` baseline and BADFs of 1–16 layers, with and without shape features and
//! keys), each drawn on a grid of spheres under one directional light — and, with the same
//! lights for both, under a shadow-casting sun and under that sun with 8 point lights, where
//! the BADF's layers are bound to the scene's lights; and both with the same base colour
//! texture, and with it and the same normal map (and on the BADF a ramp or a MatCap layer).

use bevy::camera::{Hdr, RenderTarget};
use bevy::core_pipeline::prepass::NormalPrepass;
use bevy::core_pipeline::tonemapping::DebandDither;
use bevy::prelude::*;
use bevy_badf::curvature::{CurvaturePass, CurvatureSettings};
use bevy_badf::headless::{Headless, target_image};
use bevy_badf::material::{BadfMaterial, BadfPipelineKey, BadfSurface};
use bevy_badf::model::*;
use bevy_badf::output::BadfOutputState;
use bevy_badf::overrides::BadfLayerOverrides;

#[path = "bench_variant.rs"]
mod variant;

pub use variant::*;

/// A 256×256 sRGB checker of two colours in 8×8-texel squares, sampled with Bevy's default
/// (linear) sampler.
fn checker_texture() -> Image {
    let n = 256u32;
    let data = (0..n * n)
        .flat_map(|i| {
            let (x, y) = (i % n / 8, i / n / 8);
            if (x + y) % 2 == 0 {
                [230, 190, 120, 255]
            } else {
                [70, 110, 170, 255]
            }
        })
        .collect();
    square_image(
        n,
        data,
        bevy::render::render_resource::TextureFormat::Rgba8UnormSrgb,
    )
}

/// The layer texture of a `BaseColorRamp` or `BaseColorMatCap` row, put on `badf`'s first
/// diffuse layer: its name and image (`None` for the other rows).
fn layer_texture(badf: &mut Badf, textures: Textures) -> Option<(&'static str, Image)> {
    let layer = badf
        .layers
        .iter_mut()
        .find(|l| l.shading == ShadingType::Diffuse)?;
    let (name, image) = match textures {
        Textures::BaseColorRamp => {
            layer.textures.ramp = Some(Ramp {
                image: "bench/ramp.png".into(),
                filter: TextureFilter::Linear,
                target: RampTarget::Color,
                axis: RampAxis::Orientation { exponent: 1.5 },
            });
            let (w, h) = (256u32, 4u32);
            let data = (0..w * h)
                .flat_map(|i| {
                    let (x, y) = (i % w, i / w);
                    [
                        255 - (x as u8 / 2),
                        200 - (x as u8 / 3),
                        120 + 30 * y as u8,
                        255,
                    ]
                })
                .collect();
            ("bench/ramp.png", image_of(w, h, data))
        }
        Textures::BaseColorMatCap => {
            layer.textures.matcap = Some(MatCap {
                image: "bench/matcap.png".into(),
                filter: TextureFilter::Linear,
            });
            let n = 128u32;
            let data = (0..n * n)
                .flat_map(|i| {
                    let (x, y) = (i % n, i / n);
                    [(x * 2) as u8, (y * 2) as u8, 180, 255]
                })
                .collect();
            ("bench/matcap.png", image_of(n, n, data))
        }
        _ => return None,
    };
    Some((name, image))
}

/// A `w` × `h` RGBA8 image, texels as stored (a layer texture).
fn image_of(w: u32, h: u32, data: Vec<u8>) -> Image {
    Image::new(
        bevy::render::render_resource::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        bevy::render::render_resource::TextureDimension::D2,
        data,
        bevy::render::render_resource::TextureFormat::Rgba8Unorm,
        bevy::asset::RenderAssetUsages::RENDER_WORLD,
    )
}

/// A 256×256 tangent-space normal map (glTF convention, linear): a grid of round bumps,
/// 16×16 texels each.
fn bump_normal_map() -> Image {
    let n = 256u32;
    let data = (0..n * n)
        .flat_map(|i| {
            let (x, y) = ((i % n) as f32, (i / n) as f32);
            let (u, v) = ((x % 16.0) / 8.0 - 1.0, (y % 16.0) / 8.0 - 1.0);
            let slope = 0.6 * (1.0 - (u * u + v * v).min(1.0));
            let normal = Vec3::new(-slope * u, -slope * v, 1.0).normalize();
            let enc = |c: f32| ((c * 0.5 + 0.5) * 255.0).round() as u8;
            [enc(normal.x), enc(normal.y), enc(normal.z), 255]
        })
        .collect();
    square_image(
        n,
        data,
        bevy::render::render_resource::TextureFormat::Rgba8Unorm,
    )
}

/// An `n`×`n` RGBA8 texture of `data` in `format`.
fn square_image(
    n: u32,
    data: Vec<u8>,
    format: bevy::render::render_resource::TextureFormat,
) -> Image {
    Image::new(
        bevy::render::render_resource::Extent3d {
            width: n,
            height: n,
            depth_or_array_layers: 1,
        },
        bevy::render::render_resource::TextureDimension::D2,
        data,
        format,
        bevy::asset::RenderAssetUsages::default(),
    )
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
    if let Variant::Hdr {
        badf: true,
        tonemapping,
    } = variant
    {
        // A table tonemapper's inverse is built off the frame: time it once it is in place.
        app.run_until(&format!("{tonemapping:?}'s inverse table"), |w| {
            w.resource::<BadfOutputState>().ready(tonemapping)
        })
        .map_err(|e| e.to_string())?;
    }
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
    let (tonemapping, hdr) = camera_of(variant);
    let crowd = matches!(variant, Variant::Crowd(_));
    let meshes = if crowd { CROWD } else { meshes };
    let world = app.world_mut();
    let target = world
        .resource_mut::<Assets<Image>>()
        .add(target_image(w, h));
    let textures = match variant {
        Variant::StandardTextured(t) | Variant::Badf { textured: t, .. } => t,
        Variant::Standard(_) | Variant::StandardUnlit | Variant::Hdr { .. } | Variant::Crowd(_) => {
            Textures::Off
        }
    };
    // A crowd's spheres are low-poly (a thousand of them).
    let mut sphere = if crowd {
        Sphere::new(0.45).mesh().uv(12, 6)
    } else {
        Sphere::new(0.45).mesh().uv(64, 32)
    };
    let warp = match variant {
        Variant::Badf { warp, .. } => warp,
        _ => WarpMode::Off,
    };
    if textures == Textures::BaseColorNormalMap || warp != WarpMode::Off {
        sphere.generate_tangents().map_err(|e| e.to_string())?;
    }
    let mesh = world.resource_mut::<Assets<Mesh>>().add(sphere);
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
    let lights = match variant {
        Variant::Standard(lights) | Variant::Badf { lights, .. } => lights,
        Variant::StandardTextured(_)
        | Variant::StandardUnlit
        | Variant::Hdr { .. }
        | Variant::Crowd(_) => Lights::Sun,
    };
    let texture = (textures != Textures::Off)
        .then(|| world.resource_mut::<Assets<Image>>().add(checker_texture()));
    let normal_map = (textures == Textures::BaseColorNormalMap)
        .then(|| world.resource_mut::<Assets<Image>>().add(bump_normal_map()));
    let variant = match variant {
        // The BADF of the 4-layer row, on its HDR camera.
        Variant::Hdr { badf: true, .. } => Variant::Badf {
            layers: 4,
            shape: false,
            radius: None,
            keys: KeyMode::Off,
            lights: Lights::Sun,
            textured: Textures::Off,
            warp: WarpMode::Off,
        },
        Variant::Hdr { badf: false, .. } | Variant::Crowd(Crowd::Standard) => {
            Variant::Standard(Lights::Sun)
        }
        other => other,
    };
    match variant {
        Variant::Hdr { .. } | Variant::Crowd(Crowd::Standard) => {
            unreachable!("replaced by its material's variant")
        }
        Variant::Crowd(crowd) => {
            spawn_crowd(world, crowd, &mesh, meshes, spawn_at)?;
            defs = None;
        }
        Variant::Standard(_) | Variant::StandardTextured(_) | Variant::StandardUnlit => {
            let material = world
                .resource_mut::<Assets<StandardMaterial>>()
                .add(StandardMaterial {
                    base_color: Color::srgb(0.8, 0.5, 0.3),
                    base_color_texture: texture,
                    normal_map_texture: normal_map.clone(),
                    perceptual_roughness: 0.5,
                    unlit: variant == Variant::StandardUnlit,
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
            lights,
            warp,
            ..
        } => {
            let mut b = badf(layers, shape, lights);
            if warp == WarpMode::Warped {
                for l in &mut b.layers {
                    if l.shading == ShadingType::Specular {
                        l.warp = Some(bench_warp());
                    }
                }
            }
            if texture.is_some() {
                // The diffuse layers take the base colour.
                for l in &mut b.layers {
                    if l.shading == ShadingType::Diffuse {
                        l.color_source = ColorSource::TimesBase;
                    }
                }
            }
            let layer_image = layer_texture(&mut b, textures)
                .map(|(name, image)| (name, world.resource_mut::<Assets<Image>>().add(image)));
            let mut m = BadfMaterial::new(b)
                .map_err(|e| e.to_string())?
                .with_surface(BadfSurface {
                    base_color_texture: texture,
                    normal_map_texture: normal_map,
                    ..default()
                });
            if let Some((name, image)) = layer_image {
                m = m.with_layer_image(name, image);
            }
            if let Some(keys) = keyed.keys() {
                m = m.with_keys(keys).map_err(|e| e.to_string())?;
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
        DirectionalLight {
            shadow_maps_enabled: lights != Lights::Sun,
            ..default()
        },
        Transform::from_xyz(-1.0, 2.0, 3.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    if lights.has_points() {
        // 8 coloured point lights on a ring in front of the grid, each reaching all of it.
        let radius = cols as f32 * 0.6;
        for k in 0..8 {
            let a = k as f32 * core::f32::consts::TAU / 8.0;
            world.spawn((
                PointLight {
                    color: Color::hsl(k as f32 * 45.0, 0.8, 0.6),
                    intensity: 400_000.0,
                    range: cols as f32 * 3.0,
                    ..default()
                },
                Transform::from_xyz(radius * a.cos(), radius * a.sin(), 1.5),
            ));
        }
    }
    let camera = world
        .spawn((
            Camera3d::default(),
            RenderTarget::Image(target.into()),
            Transform::from_xyz(0.0, 0.0, cols as f32 * 1.4 + 1.0).looking_at(Vec3::ZERO, Vec3::Y),
            tonemapping,
            DebandDither::Disabled,
        ))
        .id();
    if hdr {
        world.entity_mut(camera).insert(Hdr);
    }
    if let Variant::Badf {
        radius: Some(radius),
        ..
    } = variant
    {
        world.entity_mut(camera).insert(CurvatureSettings {
            radius,
            ..default()
        });
    }
    Ok((camera, defs))
}

/// A crowd of `count` entities on `mesh`, each with its own look ([`crowd_override`]): the
/// overrides of one material, or baked into a material each.
fn spawn_crowd(
    world: &mut World,
    crowd: Crowd,
    mesh: &Handle<Mesh>,
    count: u32,
    at: impl Fn(u32) -> Transform,
) -> Result<(), String> {
    let look = badf(4, false, Lights::Sun);
    let shared = world
        .resource_mut::<Assets<BadfMaterial>>()
        .add(BadfMaterial::new(look.clone()).map_err(|e| e.to_string())?);
    for i in 0..count {
        let layers = vec![crowd_override(i); look.layers.len()];
        let entity = world.spawn((Mesh3d(mesh.clone()), at(i))).id();
        if crowd == Crowd::Overrides {
            world.entity_mut(entity).insert((
                MeshMaterial3d(shared.clone()),
                BadfLayerOverrides::new(layers),
            ));
        } else {
            let own = BadfMaterial::new(look.with_overrides(&layers)).map_err(|e| e.to_string())?;
            let own = world.resource_mut::<Assets<BadfMaterial>>().add(own);
            world.entity_mut(entity).insert(MeshMaterial3d(own));
        }
    }
    Ok(())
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
