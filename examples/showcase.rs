//! A small scene with several objects and several BADFs at once (like the paper's Figure 7,
//! bottom right): the presets on generated meshes and on a glTF model brought in with
//! [`BadfScene`] (each part keeps its base colour), all lit by one animated `DirectionalLight`
//! that drives their illumination frames, an orbit camera and the frame time on screen.
//!
//! ```sh
//! cargo run --release --all-features --example showcase -- [--frames N] [--screenshot showcase.png]
//! ```
//!
//! Right-drag orbits, scroll zooms; Space pauses the sun. `--help` lists the options.

#[path = "support/windowed.rs"]
mod windowed;

use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::diagnostic::{DiagnosticsStore, FrameTimeDiagnosticsPlugin};
use bevy::prelude::*;
use bevy::window::WindowResolution;
use bevy::world_serialization::WorldAssetRoot;
use bevy_badf::BadfPlugin;
use bevy_badf::frame::IlluminationFrameSource;
use bevy_badf::material::BadfMaterial;
use bevy_badf::meshes;
use bevy_badf::preset::{Preset, parse_preset};
use bevy_badf::scene::BadfScene;
use bevy_egui::{EguiContexts, EguiPlugin, EguiPrimaryContextPass, egui};
use clap::Parser;

use windowed::{AutoExit, Orbit};

/// The sun: turns about +Y; `paused` stops it.
#[derive(Component)]
struct Sun {
    /// Turning speed (rad/s).
    speed: f32,
    /// Height above the horizon (rad).
    elevation: f32,
    /// Current angle about +Y (rad).
    azimuth: f32,
    paused: bool,
}

/// Several objects and BADFs at once, lit by one animated sun: presets on generated meshes
/// and on a glTF model, an orbit camera and the frame time on screen.
#[derive(Parser)]
#[command(name = "showcase", args_override_self = true)]
struct Cli {
    #[command(flatten)]
    auto: AutoExit,
}

fn main() -> AppExit {
    let auto = Cli::parse().auto;
    // Every preset is read (and validated) before the window opens: a broken one is reported
    // with its file, line:column and field.
    let names = [
        "figure1",
        "cartoon",
        "beetle_sheen",
        "gooch",
        "rim_light",
        "game_toon",
    ];
    let mut presets = Vec::new();
    for name in names {
        let path = format!(
            "{}/assets/presets/{name}.badf.ron",
            env!("CARGO_MANIFEST_DIR")
        );
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("{path}: {e}");
                return AppExit::error();
            }
        };
        match parse_preset(&text, &path) {
            Ok(p) => presets.push(p),
            Err(e) => {
                eprintln!("{e}");
                return AppExit::error();
            }
        }
    }
    App::new()
        .add_plugins(
            DefaultPlugins
                .set(WindowPlugin {
                    primary_window: Some(Window {
                        title: "bevy_badf showcase".into(),
                        resolution: WindowResolution::new(1280, 720),
                        ..default()
                    }),
                    ..default()
                })
                // The crate's assets wherever the binary is started from.
                .set(AssetPlugin {
                    file_path: concat!(env!("CARGO_MANIFEST_DIR"), "/assets").into(),
                    ..default()
                }),
        )
        .add_plugins((
            BadfPlugin,
            EguiPlugin::default(),
            FrameTimeDiagnosticsPlugin::default(),
        ))
        .insert_resource(auto)
        .insert_resource(Presets(presets))
        .insert_resource(ClearColor(Color::srgb(0.93, 0.92, 0.88)))
        .add_systems(Startup, setup)
        .add_systems(Update, (animate_sun, windowed::orbit, windowed::auto_exit))
        .add_systems(EguiPrimaryContextPass, overlay)
        .run()
}

#[derive(Resource)]
struct Presets(Vec<Preset>);

fn setup(
    mut commands: Commands,
    presets: Res<Presets>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<BadfMaterial>>,
    assets: Res<AssetServer>,
) {
    let sun = commands
        .spawn((
            DirectionalLight::default(),
            Sun {
                speed: 0.5,
                elevation: 0.6,
                azimuth: 0.8,
                paused: false,
            },
            Transform::default(),
        ))
        .id();
    let orbit = Orbit {
        focus: Vec3::new(0.0, 0.1, 0.0),
        distance: 6.2,
        yaw: 0.0,
        pitch: 0.35,
        spin: 0.08,
    };
    commands.spawn((
        Camera3d::default(),
        Tonemapping::None,
        orbit.transform(),
        orbit,
    ));

    let shapes = [
        meshes::sphere(96, 64),
        meshes::torus(),
        meshes::blob(96, 64),
        meshes::bowl(96, 48),
        meshes::cylinder(64),
    ];
    let n = shapes.len() + 1;
    let place = |i: usize| {
        let a = i as f32 / n as f32 * std::f32::consts::TAU;
        Vec3::new(2.3 * a.sin(), 0.0, 2.3 * a.cos())
    };
    for (i, (mesh, preset)) in shapes.into_iter().zip(&presets.0).enumerate() {
        let mut material = BadfMaterial::from(preset.badf.clone());
        material.keys = preset.keys.clone();
        material.double_sided = true;
        commands.spawn((
            Mesh3d(meshes.add(mesh)),
            MeshMaterial3d(materials.add(material)),
            Transform::from_translation(place(i)).with_scale(Vec3::splat(0.7)),
            // The sun drives every object's illumination frame.
            IlluminationFrameSource::light(sun),
        ));
    }
    // A glTF model: every part gets the last preset, with its own base colour.
    let toy = presets.0.last().expect("presets");
    commands.spawn((
        WorldAssetRoot(assets.load(GltfAssetLabel::Scene(0).from_asset("models/toy.gltf"))),
        BadfScene::from_preset(toy),
        IlluminationFrameSource::light(sun),
        Transform::from_translation(place(n - 1)).with_scale(Vec3::splat(1.1)),
    ));
}

fn animate_sun(
    time: Res<Time>,
    keys: Res<ButtonInput<KeyCode>>,
    mut suns: Query<(&mut Sun, &mut Transform)>,
) {
    for (mut sun, mut t) in &mut suns {
        if keys.just_pressed(KeyCode::Space) {
            sun.paused = !sun.paused;
        }
        if !sun.paused {
            sun.azimuth += sun.speed * time.delta_secs();
        }
        let dir = Quat::from_euler(EulerRot::YXZ, sun.azimuth, -sun.elevation, 0.0) * Vec3::Z;
        // A directional light shines along its −Z: look from the sun's direction at the origin.
        *t = Transform::from_translation(dir).looking_at(Vec3::ZERO, Vec3::Y);
    }
}

fn overlay(mut contexts: EguiContexts, diagnostics: Res<DiagnosticsStore>) -> Result {
    let ms = diagnostics
        .get(&FrameTimeDiagnosticsPlugin::FRAME_TIME)
        .and_then(|d| d.smoothed());
    let fps = diagnostics
        .get(&FrameTimeDiagnosticsPlugin::FPS)
        .and_then(|d| d.smoothed());
    egui::Area::new("frame time".into())
        .fixed_pos(egui::pos2(12.0, 12.0))
        .show(contexts.ctx_mut()?, |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.label(match (ms, fps) {
                    (Some(ms), Some(fps)) => format!("{ms:.1} ms  ({fps:.0} fps)"),
                    _ => "measuring…".into(),
                });
                ui.label("right-drag: orbit · scroll: zoom · space: pause the sun");
            });
        });
    Ok(())
}
