//! Renders one BADF headless to a PNG.
//!
//! ```text
//! cargo run --release --all-features --example render -- --preset FILE --out FILE.png [--size N]
//!     [--mesh sphere|torus|blob|bowl|PATH.gltf] [--swatch]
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
//! +Z. Otherwise the mesh is seen in perspective from +Z.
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
use clap::builder::{PossibleValuesParser, TypedValueParser as _};
use clap::{Parser, ValueEnum, value_parser};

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
    /// The mesh: sphere, torus, blob, bowl (generated) or a PATH.gltf / .glb file (its first
    /// primitive)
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

/// The mesh seen in perspective from +Z, framed by its bounding sphere; returns the target
/// and the camera.
fn spawn_mesh_view(
    app: &mut Headless,
    args: &Args,
    material: BadfMaterial,
) -> Result<(Handle<Image>, Entity), String> {
    let mesh = load_mesh(app, &args.mesh)?;
    let world = app.world_mut();
    let (center, radius) = bounding_sphere(world.resource::<Assets<Mesh>>().get(&mesh));
    let target = world
        .resource_mut::<Assets<Image>>()
        .add(target_image(args.size, args.size));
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

fn load_mesh(app: &mut Headless, name: &str) -> Result<Handle<Mesh>, String> {
    let mesh = match name {
        "sphere" => bevy_badf::meshes::sphere(256, 128),
        "torus" => bevy_badf::meshes::torus(),
        "blob" => bevy_badf::meshes::blob(256, 128),
        "bowl" => bevy_badf::meshes::bowl(256, 128),
        path => return load_gltf(app, path),
    };
    Ok(app.world_mut().resource_mut::<Assets<Mesh>>().add(mesh))
}

#[cfg(feature = "gltf")]
fn load_gltf(app: &mut Headless, path: &str) -> Result<Handle<Mesh>, String> {
    use bevy::asset::LoadState;
    use bevy::gltf::GltfAssetLabel;
    if !(path.ends_with(".gltf") || path.ends_with(".glb")) {
        return Err(format!(
            "--mesh: `{path}` is not sphere, torus, blob, bowl or a .gltf/.glb file"
        ));
    }
    // The app's asset root is the file's folder (see `run`).
    let file = std::path::Path::new(path)
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .ok_or(format!("--mesh: `{path}` has no file name"))?;
    let handle: Handle<Mesh> = app.world_mut().resource::<AssetServer>().load(
        GltfAssetLabel::Primitive {
            mesh: 0,
            primitive: 0,
        }
        .from_asset(file),
    );
    for _ in 0..2000 {
        app.update();
        match app
            .world_mut()
            .resource::<AssetServer>()
            .load_state(&handle)
        {
            LoadState::Loaded => return Ok(handle),
            LoadState::Failed(e) => return Err(format!("{path}: {e}")),
            _ => std::thread::sleep(std::time::Duration::from_millis(5)),
        }
    }
    Err(format!(
        "{path}: not loaded after 2000 frames (see the log above)"
    ))
}

#[cfg(not(feature = "gltf"))]
fn load_gltf(_app: &mut Headless, path: &str) -> Result<Handle<Mesh>, String> {
    Err(format!(
        "--mesh: `{path}`: glTF needs the crate's `gltf` feature (on by default)"
    ))
}
