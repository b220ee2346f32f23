//! The BADF editor: build a look from a simple shading in a few minutes, as the paper's artists
//! did (Section 4), and save it as a `*.badf.ron` preset.
//!
//! ```sh
//! cargo run --release --all-features --example editor -- \
//!     [--preset assets/presets/figure1.badf.ron] [--mesh sphere|torus|blob|PATH.gltf] \
//!     [--frames N] [--screenshot editor.png]
//! ```
//!
//! `--help` lists the options.
//!
//! * Left panel: file (new, open, save, save as), the layer list (add, remove, move up/down,
//!   mute, solo), key directions (add one at the current light/view direction, select it to
//!   edit the layers there), the curvature view.
//!   The preview lights: a sun (shadows on; also channel 1) and a point light circling the
//!   model (channel 0), each with its position and strength; only layers bound to the scene's
//!   lights see them.
//! * Right panel: the selected layer, every parameter with its unit, and a live plot of the
//!   profile α(u) with offset τ, fall-off f and cut-off c marked (drag them in the plot). Its
//!   light comes from the frame (a fixed direction l) or from the scene (the sun, a channel,
//!   the point, spot or all lights, with tint, intensity and shadows); a bound layer's l is
//!   unused and greyed out. Its warp, and its textures: a ramp, a MatCap, a shift or mask map
//!   picked from `assets/textures` with a thumbnail of each.
//! * Viewport: the isocurves u = τ (yellow), u = f (orange), u = c (red) of the selected layer
//!   are drawn on the surface (a layer bound to the sun: the sun's; bound to point lights:
//!   none); drag one to move it; drag anywhere else to turn the illumination frame;
//!   right-drag to orbit, scroll to zoom. Ctrl+S saves.
//! * Closing the window, opening or starting a new document with unsaved changes asks first.
//!
//! Every change goes through `bevy_badf::editor` (the `EditorAction` messages), which the tests
//! drive directly.

#[path = "../support/windowed.rs"]
mod windowed;

mod layer_panel;
mod lights;
mod panels;
mod texture_panel;
mod viewport;
mod warp_panel;

use std::path::PathBuf;

use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::prelude::*;
use bevy::window::WindowResolution;
use bevy_badf::BadfPlugin;
use bevy_badf::editor::{BadfEditor, BadfEditorPlugin, EditorCamera, EditorDocument, EditorTarget};
use bevy_badf::material::BadfMaterial;
use bevy_egui::{EguiPlugin, EguiPrimaryContextPass};
use clap::Parser;

use windowed::{AutoExit, Orbit};

/// The BADF editor: build a look layer by layer on a mesh and save it as a `*.badf.ron`
/// preset.
#[derive(Parser)]
#[command(name = "editor", args_override_self = true)]
struct Args {
    /// The `*.badf.ron` preset to open [default: a new document with a starter look]
    #[arg(long, value_name = "FILE.badf.ron")]
    preset: Option<PathBuf>,
    /// The mesh to edit on: sphere, torus, blob (generated) or a PATH.gltf / .glb file
    #[arg(long, value_name = "MESH", default_value = "sphere")]
    mesh: String,
    #[command(flatten)]
    auto: AutoExit,
}

fn main() -> AppExit {
    let args = Args::parse();
    let document = match &args.preset {
        Some(path) => match EditorDocument::open(path) {
            Ok(doc) => doc,
            Err(e) => {
                eprintln!("{e}");
                return AppExit::error();
            }
        },
        None => EditorDocument::starter(),
    };
    let (asset_root, mesh_source) = match viewport::MeshSource::parse(&args.mesh) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("{e}");
            return AppExit::error();
        }
    };

    App::new()
        .add_plugins(
            DefaultPlugins
                .set(WindowPlugin {
                    primary_window: Some(Window {
                        title: "bevy_badf editor".into(),
                        resolution: WindowResolution::new(1440, 900),
                        ..default()
                    }),
                    // The editor asks before closing with unsaved changes.
                    close_when_requested: false,
                    ..default()
                })
                .set(AssetPlugin {
                    file_path: asset_root,
                    ..default()
                }),
        )
        .add_plugins((BadfPlugin, BadfEditorPlugin, EguiPlugin::default()))
        .insert_resource(BadfEditor::new(document))
        .add_plugins(windowed::AutoExitPlugin(args.auto))
        .insert_resource(mesh_source)
        .insert_resource(panels::UiState::new(args.preset.as_deref()))
        .init_resource::<viewport::ViewportState>()
        .init_resource::<lights::PreviewLights>()
        .add_systems(
            Startup,
            (setup, lights::update_lights, texture_panel::load_library),
        )
        .add_systems(EguiPrimaryContextPass, panels::panels)
        .add_systems(
            Update,
            (
                lights::update_lights,
                viewport::rebuild_surface,
                viewport::pointer,
                viewport::draw_isocurves,
                lights::draw_lights,
                viewport::shortcuts,
                windowed::orbit,
            )
                .chain(),
        )
        .run()
}

fn setup(
    mut commands: Commands,
    mut materials: ResMut<Assets<BadfMaterial>>,
    source: Res<viewport::MeshSource>,
    mut meshes: ResMut<Assets<Mesh>>,
    assets: Res<AssetServer>,
    editor: Res<BadfEditor>,
) {
    let orbit = Orbit {
        focus: Vec3::ZERO,
        distance: 4.2,
        yaw: 0.0,
        pitch: 0.15,
        spin: 0.0,
    };
    commands.spawn((
        Camera3d::default(),
        // The BADF's colours are display-referred: no tone mapping, so a pixel is the composite.
        Tonemapping::None,
        orbit.transform(),
        orbit,
        EditorCamera,
    ));
    commands.insert_resource(ClearColor(Color::srgb(0.16, 0.16, 0.18)));
    let material = materials.add(BadfMaterial::from(editor.document.preset().badf.clone()));
    commands.spawn((
        Mesh3d(source.load(&mut meshes, &assets)),
        MeshMaterial3d(material),
        Transform::IDENTITY,
        EditorTarget,
    ));
}
