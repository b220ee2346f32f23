//! The scenes and the timing of the `bench_frame` example: the variants (Bevy's
//! `StandardMaterial` baseline and BADFs of 1–16 layers, with and without shape features and
//! keys), each drawn on a grid of spheres under one directional light — and, with the same
//! lights for both, under a shadow-casting sun and under that sun with 8 point lights, where
//! the BADF's layers are bound to the scene's lights; and both with the same base colour
//! texture, and with it and the same normal map.

use bevy::camera::{Hdr, RenderTarget};
use bevy::core_pipeline::prepass::NormalPrepass;
use bevy::core_pipeline::tonemapping::{DebandDither, Tonemapping};
use bevy::prelude::*;
use bevy_badf::curvature::{CurvaturePass, CurvatureSettings};
use bevy_badf::headless::{Headless, target_image};
use bevy_badf::material::{BadfMaterial, BadfPipelineKey, BadfSurface};
use bevy_badf::model::*;
use bevy_badf::output::BadfOutputState;

/// The scene's lights.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lights {
    /// One directional light without shadows; BADF layers keep their fixed directions.
    Sun,
    /// One directional light casting shadows; two BADF layers are bound to it (`source: Sun`,
    /// receiving shadows).
    SunShadows,
    /// That sun and 8 point lights (no shadows) over the grid; the BADF's last layer is
    /// applied per light (`source: AllLights`).
    SunShadowsPoints,
}

impl Lights {
    fn label(self) -> &'static str {
        match self {
            Lights::Sun => "",
            Lights::SunShadows => " + sun with shadows",
            Lights::SunShadowsPoints => " + sun with shadows + 8 point lights",
        }
    }
}

/// Whether and how a BADF variant is keyed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KeyMode {
    /// No keys.
    Off,
    /// Keys on the light in view (`LightInView`): weights once per draw, in the vertex stage.
    PerDraw,
    /// The same keys on the per-pixel view vector (`ViewInWorldPerPixel`): weights looked up
    /// in every fragment.
    PerPixel,
}

/// The textures both materials of a textured comparison get.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Textures {
    /// None.
    Off,
    /// A base colour texture (256×256 sRGB checker, linear filtering).
    BaseColor,
    /// That and a tangent-space normal map (256×256, bumps; the spheres get tangents).
    BaseColorNormalMap,
}

impl Textures {
    fn label(self) -> &'static str {
        match self {
            Textures::Off => "",
            Textures::BaseColor => " + base colour texture",
            Textures::BaseColorNormalMap => " + base colour texture + normal map",
        }
    }
}

/// What the spheres are drawn with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Variant {
    /// Bevy's `StandardMaterial`: the baseline, under `lights`.
    Standard(Lights),
    /// The same with textures ([`Textures`], not `Off`), the baseline of the textured BADF.
    StandardTextured(Textures),
    /// `StandardMaterial { unlit: true }` on the same meshes under the sun: the floor of what
    /// a material's main pass can cost (its colour alone).
    StandardUnlit,
    /// A BADF of `layers` layers (a mix of shading types and blends).
    Badf {
        /// Number of layers, 1..=16.
        layers: usize,
        /// With shape features (runs the curvature pass).
        shape: bool,
        /// The curvature pass's kernel radius, pixels (`None`: the default, 3).
        radius: Option<u32>,
        /// With key directions, per draw or per pixel.
        keys: KeyMode,
        /// The lights, and the layers bound to them.
        lights: Lights,
        /// With the textures of `StandardTextured` (its diffuse layers × the base colour).
        textured: Textures,
    },
    /// On an HDR camera with this tonemapper (applied in Bevy's tonemapping pass): the
    /// 4-layer BADF under the sun in the authored output, whose fragment inverts the
    /// tonemapper (`badf: true`), or `StandardMaterial` (`false`), the baseline.
    Hdr {
        /// The BADF, or `StandardMaterial`.
        badf: bool,
        /// The camera's tonemapper.
        tonemapping: Tonemapping,
    },
}

/// How the authored output inverts `t` on an HDR camera, for a row's label.
fn inverse_family(t: Tonemapping) -> &'static str {
    match t {
        Tonemapping::None => "nothing to invert",
        Tonemapping::Reinhard | Tonemapping::ReinhardLuminance => "closed form",
        Tonemapping::AcesFitted | Tonemapping::KhronosPbrNeutral => "closed form + clip",
        Tonemapping::SomewhatBoringDisplayTransform => "table + refinement against the closed form",
        _ => "table + refinement against the LUT",
    }
}

impl Variant {
    /// The variant's row label.
    pub fn name(&self) -> String {
        match self {
            Variant::Standard(Lights::Sun) => "StandardMaterial + 1 directional light".into(),
            Variant::Standard(lights) => format!("StandardMaterial{}", lights.label()),
            Variant::StandardTextured(t) => format!("StandardMaterial{}", t.label()),
            Variant::StandardUnlit => "StandardMaterial unlit (floor)".into(),
            Variant::Hdr {
                badf: false,
                tonemapping,
            } => format!("StandardMaterial on an HDR camera: {tonemapping:?}"),
            Variant::Hdr {
                badf: true,
                tonemapping,
            } => format!(
                "BADF 4 layers on an HDR camera: {tonemapping:?} ({})",
                inverse_family(*tonemapping)
            ),
            Variant::Badf {
                layers,
                shape,
                radius,
                keys,
                lights,
                textured,
            } => format!(
                "BADF {layers} layer{}{}{}{}{}{}",
                if *layers == 1 { "" } else { "s" },
                if *shape { " + shape" } else { "" },
                radius.map_or(String::new(), |r| format!(" (radius {r})")),
                match keys {
                    KeyMode::Off => "",
                    KeyMode::PerDraw => " + keys",
                    KeyMode::PerPixel => " + keys per pixel",
                },
                lights.label(),
                textured.label()
            ),
        }
    }
}

/// Every variant, in table order.
pub fn variants() -> Vec<Variant> {
    let badf = |layers, shape, keys, lights| Variant::Badf {
        layers,
        shape,
        radius: None,
        keys,
        lights,
        textured: Textures::Off,
    };
    let mut v = vec![Variant::Standard(Lights::Sun), Variant::StandardUnlit];
    for layers in [1, 2, 4, 8, 16] {
        v.push(badf(layers, false, KeyMode::Off, Lights::Sun));
    }
    v.push(badf(4, true, KeyMode::Off, Lights::Sun));
    v.push(badf(4, false, KeyMode::PerDraw, Lights::Sun));
    v.push(badf(4, false, KeyMode::PerPixel, Lights::Sun));
    v.push(badf(4, true, KeyMode::PerDraw, Lights::Sun));
    // The curvature pass's cost against its kernel: radii 1–4 (the GPU ms column has the pass
    // alone where the adapter has timestamps).
    for radius in 1..=4 {
        v.push(Variant::Badf {
            layers: 4,
            shape: true,
            radius: Some(radius),
            keys: KeyMode::Off,
            lights: Lights::Sun,
            textured: Textures::Off,
        });
    }
    // Textures: the same textures for both.
    for textured in [Textures::BaseColor, Textures::BaseColorNormalMap] {
        v.push(Variant::StandardTextured(textured));
        v.push(Variant::Badf {
            layers: 4,
            shape: false,
            radius: None,
            keys: KeyMode::Off,
            lights: Lights::Sun,
            textured,
        });
    }
    for lights in [Lights::SunShadows, Lights::SunShadowsPoints] {
        v.push(Variant::Standard(lights));
        v.push(badf(4, false, KeyMode::Off, lights));
    }
    // HDR cameras: the authored output's inverse per tonemapper family, against
    // StandardMaterial on the same camera (the tonemapping pass is the same for both).
    v.push(Variant::Hdr {
        badf: false,
        tonemapping: Tonemapping::TonyMcMapface,
    });
    for tonemapping in [
        Tonemapping::None,
        Tonemapping::Reinhard,
        Tonemapping::AcesFitted,
        Tonemapping::TonyMcMapface,
        Tonemapping::SomewhatBoringDisplayTransform,
    ] {
        v.push(Variant::Hdr {
            badf: true,
            tonemapping,
        });
    }
    v
}

/// The camera's tonemapper and whether it is HDR.
fn camera_of(variant: Variant) -> (Tonemapping, bool) {
    match variant {
        Variant::Hdr { tonemapping, .. } => (tonemapping, true),
        _ => (Tonemapping::None, false),
    }
}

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

/// `n` layers cycling through the shading types and blends (a realistic mix); with scene
/// lights the first two are bound to the sun and, with point lights, the last is applied per
/// light.
fn badf(n: usize, shape: bool, lights: Lights) -> Badf {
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
            let layer = match lights {
                Lights::Sun => layer,
                _ if i < 2 => layer.lit_by(LightSource::Sun),
                // The point lights cast no shadows: the layer does not ask for them
                // (`LIGHT_SHADOWS` would compile Bevy's point and spot lookups into the loop).
                Lights::SunShadowsPoints if i + 1 == n => {
                    let mut layer = layer.lit_by(LightSource::AllLights);
                    layer.scene.shadows = false;
                    layer
                }
                _ => layer,
            };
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
    let world = app.world_mut();
    let target = world
        .resource_mut::<Assets<Image>>()
        .add(target_image(w, h));
    let textures = match variant {
        Variant::StandardTextured(t) | Variant::Badf { textured: t, .. } => t,
        Variant::Standard(_) | Variant::StandardUnlit | Variant::Hdr { .. } => Textures::Off,
    };
    let mut sphere = Sphere::new(0.45).mesh().uv(64, 32);
    if textures == Textures::BaseColorNormalMap {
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
        Variant::StandardTextured(_) | Variant::StandardUnlit | Variant::Hdr { .. } => Lights::Sun,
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
        },
        Variant::Hdr { badf: false, .. } => Variant::Standard(Lights::Sun),
        other => other,
    };
    match variant {
        Variant::Hdr { .. } => unreachable!("replaced by its material's variant"),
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
            ..
        } => {
            let mut b = badf(layers, shape, lights);
            if texture.is_some() {
                // The diffuse layers take the base colour.
                for l in &mut b.layers {
                    if l.shading == ShadingType::Diffuse {
                        l.color_source = ColorSource::TimesBase;
                    }
                }
            }
            let mut m = BadfMaterial::new(b)
                .map_err(|e| e.to_string())?
                .with_surface(BadfSurface {
                    base_color_texture: texture,
                    normal_map_texture: normal_map,
                    ..default()
                });
            let source = match keyed {
                KeyMode::Off => None,
                KeyMode::PerDraw => Some(KeySource::LightInView),
                KeyMode::PerPixel => Some(KeySource::ViewInWorldPerPixel),
            };
            if let Some(source) = source {
                let keys = Keys { source, ..keys() };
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
    if lights == Lights::SunShadowsPoints {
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
