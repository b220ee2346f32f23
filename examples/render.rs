//! Renders one BADF headless to a PNG.
//!
//! ```text
//! cargo run --release --all-features --example render -- --preset FILE --out FILE.png [--size N]
//!     [--mesh sphere|torus|blob|bowl|PATH.gltf|PATH.glb] [--swatch]
//!     [--aov curvature|normal] [--debug-view curvature] [--kappa-scale S] [--radius R]
//! ```
//!
//! `--aov curvature --out FILE.exr` writes the curvature pass's κ (one 32-bit float channel
//! `Y`, units of 1/viewport height, convex positive) instead of the colour; `--aov normal` the
//! view-space normals it used (32-bit float `R`, `G`, `B`; 0 on the background).
//! `--debug-view curvature` draws κ as a diverging colour map (white flat, red convex, blue
//! concave). `--kappa-scale` and `--radius` set the camera's `CurvatureSettings`.
//!
//! `--preset` reads a `*.badf.ron` preset (`assets/presets/`; angles in degrees) and draws it
//! with its illumination frame and keys. `--swatch` is the material-preview view: an orthographic camera looking down −Z at
//! a unit sphere whose silhouette fills the square image, illumination frame = world, so the
//! pixel centred at (x, y) ∈ [−1, 1]² (y up) shows the normal (x, y, √(1 − x² − y²)) seen from
//! +Z. Otherwise the mesh is seen in perspective from +Z; a glTF file's whole default scene is
//! drawn (every mesh, framed), its materials converted by `BadfScene` with the preset's BADF
//! (each mesh keeps its textures, emission, alpha mode and sidedness; the preset's base-colour
//! layers take its base colour).
//!
//! `--help` lists the options with their ranges and defaults.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use bevy::camera::RenderTarget;
use bevy::core_pipeline::tonemapping::{DebandDither, Tonemapping};
use bevy::math::bounding::BoundingSphere;
use bevy::mesh::VertexAttributeValues;
use bevy::prelude::*;
use bevy_badf::curvature::{CurvatureAov, CurvatureSettings, MAX_RADIUS};
use bevy_badf::headless::{Headless, SwatchSheet, target_image};
use bevy_badf::material::{BadfDebugView, BadfMaterial};
use bevy_badf::preset::{Preset, parse_preset};
use bevy_badf::scene::BadfScene;
use clap::builder::{PossibleValuesParser, TypedValueParser as _};
use clap::{Parser, ValueEnum, value_parser};

#[cfg(feature = "gltf")]
#[path = "support/gltf_scene.rs"]
#[allow(dead_code)] // each example uses part of it
mod gltf_scene;
#[cfg(feature = "gltf")]
use gltf_scene::spawn_gltf_scene;

/// Renders one BADF preset headless to a PNG (or one of the curvature pass's outputs to an
/// OpenEXR file).
#[derive(Parser)]
#[command(name = "render", args_override_self = true)]
struct Args {
    /// The `*.badf.ron` preset to draw (angles in degrees), with its illumination frame and keys
    #[arg(long, value_name = "FILE")]
    preset: PathBuf,
    /// Where to write the image: `.png` for the colour, `.exr` with --aov
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Side of the square image, pixels (16–8192)
    #[arg(
        long,
        value_name = "PIXELS",
        value_parser = value_parser!(u32).range(16..=8192),
        default_value_t = 512
    )]
    size: u32,
    /// The mesh: sphere, torus, blob, bowl (generated) or a PATH.gltf / .glb file (its whole
    /// default scene, converted by `BadfScene`)
    #[arg(long, value_name = "MESH", default_value = "sphere")]
    mesh: String,
    /// The material-preview view instead of --mesh: a unit sphere filling the image, seen
    /// orthographically from +Z
    #[arg(long)]
    swatch: bool,
    /// Write a curvature pass output as 32-bit float OpenEXR instead of the colour
    #[arg(long, value_name = "AOV")]
    aov: Option<Aov>,
    /// Draw a debug view instead of the BADF: curvature = κ as a diverging colour map
    #[arg(
        long,
        value_name = "VIEW",
        value_parser = PossibleValuesParser::new(["curvature"]).map(|_| BadfDebugView::Curvature),
    )]
    debug_view: Option<BadfDebugView>,
    /// Multiplies κ, the camera's `CurvatureSettings::scale` (a number in [−1e6, 1e6];
    /// negative flips convex and concave)
    #[arg(
        long,
        value_name = "S",
        value_parser = parse_kappa_scale,
        default_value_t = CurvatureSettings::default().scale,
        allow_negative_numbers = true
    )]
    kappa_scale: f32,
    /// Half-width of the curvature pass's fitting window, pixels (1–8)
    #[arg(
        long,
        value_name = "PIXELS",
        value_parser = value_parser!(u32).range(1..=i64::from(MAX_RADIUS)),
        default_value_t = CurvatureSettings::default().radius
    )]
    radius: u32,
}

/// What `--aov` writes.
#[derive(Clone, Copy, PartialEq, ValueEnum)]
enum Aov {
    /// κ, one channel `Y` (units of 1/viewport height, convex positive)
    Curvature,
    /// The view-space normals the pass used, channels `R`, `G`, `B` (0 on the background)
    Normal,
}

/// `--kappa-scale`'s value, within the range `CurvatureSettings::validate` allows.
fn parse_kappa_scale(s: &str) -> Result<f32, String> {
    let scale: f32 = s.parse().map_err(|_| format!("`{s}` is not a number"))?;
    CurvatureSettings { scale, ..default() }
        .validate()
        .map_err(|e| e.kind.to_string())?;
    Ok(scale)
}

/// Reads and validates a preset; errors say `FILE:line:column: field: …`.
fn read_preset(path: &Path) -> Result<Preset, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    parse_preset(&text, &path.display().to_string()).map_err(|e| e.to_string())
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
    if args.aov.is_some() != (args.out.extension().is_some_and(|e| e == "exr")) {
        return Err(format!(
            "--out {}: an AOV is written as .exr, a colour image as .png",
            args.out.display()
        ));
    }
    let preset = read_preset(&args.preset)?;
    let material = BadfMaterial::new(preset.badf)
        .and_then(|m| m.with_frame(preset.frame).with_keys(preset.keys))
        .map_err(|e| e.to_string())?
        .with_debug_view(args.debug_view.unwrap_or_default());
    // A glTF mesh loads through the asset server, rooted at the file's folder.
    let gltf = !args.swatch && !matches!(args.mesh.as_str(), "sphere" | "torus" | "blob" | "bowl");
    let mut app = if gltf {
        let dir = std::fs::canonicalize(&args.mesh)
            .map_err(|e| format!("--mesh: {}: {e}", args.mesh))?
            .parent()
            .map(|p| p.to_string_lossy().into_owned())
            .unwrap_or_else(|| ".".into());
        Headless::with_asset_root(dir)
    } else {
        Headless::new()
    };
    let (target, camera) = if args.swatch {
        let scene = SwatchSheet::single(args.size).spawn(app.world_mut(), vec![material]);
        (scene.target, scene.camera)
    } else {
        spawn_mesh_view(&mut app, &args, material)?
    };
    let world = app.world_mut();
    world.entity_mut(camera).insert(CurvatureSettings {
        scale: args.kappa_scale,
        radius: args.radius,
        ..default()
    });
    if let Some(aov) = args.aov {
        let images = CurvatureAov::new(
            &mut world.resource_mut::<Assets<Image>>(),
            args.size,
            args.size,
        );
        world.entity_mut(camera).insert(images.clone());
        app.settle(4).map_err(|e| e.to_string())?;
        return write_aov(&mut app, &images, aov, &args);
    }
    let image = app.capture(&target).map_err(|e| e.to_string())?;
    let image = image
        .try_into_dynamic()
        .map_err(|e| format!("converting the capture: {e}"))?
        .to_rgba8();
    image
        .save(&args.out)
        .map_err(|e| format!("{}: {e}", args.out.display()))?;
    println!("wrote {} ({}×{})", args.out.display(), args.size, args.size);
    Ok(())
}

/// Writes the curvature pass's κ or normals as a 32-bit float OpenEXR file.
fn write_aov(
    app: &mut Headless,
    images: &CurvatureAov,
    aov: Aov,
    args: &Args,
) -> Result<(), String> {
    use exr::prelude::*;
    let n = args.size as usize;
    let path = &args.out;
    let result = match aov {
        Aov::Curvature => {
            let kappa = app.read_f32(&images.curvature).map_err(|e| e.to_string())?;
            let (lo, hi) = kappa
                .iter()
                .fold((f32::MAX, f32::MIN), |(a, b), &k| (a.min(k), b.max(k)));
            println!("κ ∈ [{lo}, {hi}] (1/viewport height)");
            let channel = AnyChannel::new("Y", FlatSamples::F32(kappa));
            let layer = Layer::new(
                (n, n),
                LayerAttributes::named("curvature"),
                Encoding::FAST_LOSSLESS,
                AnyChannels::sort(vec![channel].into()),
            );
            Image::from_layer(layer).write().to_file(path)
        }
        Aov::Normal => {
            let normal = app.read_f32(&images.normal).map_err(|e| e.to_string())?;
            write_rgb_file(path, n, n, |x, y| {
                let i = 4 * (y * n + x);
                (normal[i], normal[i + 1], normal[i + 2])
            })
        }
    };
    result.map_err(|e| format!("{}: {e}", path.display()))?;
    println!("wrote {} ({n}×{n}, 32-bit float)", path.display());
    Ok(())
}

/// The mesh (or the glTF file's whole scene) seen in perspective from +Z, framed by its
/// bounding sphere; returns the target and the camera.
fn spawn_mesh_view(
    app: &mut Headless,
    args: &Args,
    material: BadfMaterial,
) -> Result<(Handle<Image>, Entity), String> {
    let (center, radius) = match generated_mesh(&args.mesh) {
        Some(mesh) => {
            let world = app.world_mut();
            let bounds = bounding_sphere(Some(&mesh));
            let mesh = world.resource_mut::<Assets<Mesh>>().add(mesh);
            let material = world.resource_mut::<Assets<BadfMaterial>>().add(material);
            world.spawn((
                Mesh3d(mesh),
                MeshMaterial3d(material),
                Transform::from_rotation(if args.mesh == "torus" {
                    Quat::from_rotation_x(0.9)
                } else {
                    Quat::IDENTITY
                }),
            ));
            bounds
        }
        None => spawn_gltf(app, &args.mesh, material)?,
    };
    let world = app.world_mut();
    let target = world
        .resource_mut::<Assets<Image>>()
        .add(target_image(args.size, args.size));
    let fov = 30f32.to_radians();
    let distance = radius / (fov * 0.5).sin() * 1.05;
    let camera = world
        .spawn((
            Camera3d::default(),
            Camera {
                clear_color: ClearColorConfig::Custom(Color::srgb(0.08, 0.08, 0.1)),
                ..default()
            },
            RenderTarget::Image(target.clone().into()),
            Projection::from(PerspectiveProjection { fov, ..default() }),
            Transform::from_translation(center + Vec3::Z * distance).looking_at(center, Vec3::Y),
            Tonemapping::None,
            DebandDither::Disabled,
            Msaa::Sample4,
        ))
        .id();
    Ok((target, camera))
}

/// Centre and radius of a bounding sphere of a mesh's vertices (Bevy's `from_point_cloud`).
fn bounding_sphere(mesh: Option<&Mesh>) -> (Vec3, f32) {
    match mesh.and_then(|m| m.attribute(Mesh::ATTRIBUTE_POSITION)) {
        Some(VertexAttributeValues::Float32x3(points)) => {
            let points: Vec<Vec3> = points.iter().map(|p| Vec3::from(*p)).collect();
            let sphere = BoundingSphere::from_point_cloud(Isometry3d::IDENTITY, &points);
            (sphere.center.into(), sphere.radius().max(1e-3))
        }
        _ => (Vec3::ZERO, 1.0),
    }
}

/// A generated mesh by name; `None` for a file.
fn generated_mesh(name: &str) -> Option<Mesh> {
    Some(match name {
        "sphere" => bevy_badf::meshes::sphere(256, 128),
        "torus" => bevy_badf::meshes::torus(),
        "blob" => bevy_badf::meshes::blob(256, 128),
        "bowl" => bevy_badf::meshes::bowl(256, 128),
        _ => return None,
    })
}

/// The glTF file's default scene, every mesh converted by `BadfScene` with the preset's BADF
/// (as `material` has it: frame, keys, debug view); returns its bounding sphere.
#[cfg(feature = "gltf")]
fn spawn_gltf(
    app: &mut Headless,
    path: &str,
    material: BadfMaterial,
) -> Result<(Vec3, f32), String> {
    // The app's asset root is the file's folder (see `run`).
    let file = std::path::Path::new(path)
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .ok_or(format!("--mesh: `{path}` has no file name"))?;
    let look = BadfScene {
        frame: material.frame,
        keys: material.keys.clone(),
        ..BadfScene::new(material.badf.clone())
    };
    let scene = spawn_gltf_scene(app, &file, look, Transform::IDENTITY)
        .map_err(|e| format!("--mesh: {e}"))?;
    if material.debug_view != BadfDebugView::Off {
        let world = app.world_mut();
        let handles: Vec<_> = world
            .query::<&MeshMaterial3d<BadfMaterial>>()
            .iter(world)
            .map(|m| m.0.clone())
            .collect();
        let mut materials = world.resource_mut::<Assets<BadfMaterial>>();
        for h in handles {
            if let Some(mut m) = materials.get_mut(&h) {
                *m = m.clone().with_debug_view(material.debug_view);
            }
        }
    }
    println!("{path}: {} meshes", scene.meshes);
    Ok(scene.bounds)
}

#[cfg(not(feature = "gltf"))]
fn spawn_gltf(
    _app: &mut Headless,
    path: &str,
    _material: BadfMaterial,
) -> Result<(Vec3, f32), String> {
    Err(format!(
        "--mesh: `{path}`: glTF needs the crate's `gltf` feature (on by default)"
    ))
}
