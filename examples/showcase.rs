//! A small game scene shaded with BADFs and lit by the scene's own Bevy lights: a village
//! square on a meadow — a ground that receives shadows, crates, trees, rocks, a stone pedestal
//! with the glTF toy brought in with [`BadfScene`] (each part keeps its base colour), two
//! flickering torches (`PointLight`, the first casting shadows), a street lamp (`SpotLight`,
//! shadows on) and a sky light — under a sun (`DirectionalLight` with `BadfSun`, shadows on)
//! that runs a day/night cycle: it turns, warms at dawn and dusk, whitens at noon and dims to a
//! few blue lux at night, and the sky's colour follows.
//!
//! Every object but the statues uses `assets/presets/game_scene.badf.ron`, whose layers are
//! bound to the scene lights: a sky layer (the light tagged `BadfLightChannel(0)`), a toon band
//! and highlight from the sun (tinted by its colour, faded by its illuminance, cut by its
//! shadows) and a band from the point and spot lights, so the torches light the square at
//! night (`combine: Max`: where the two torches' pools overlap, the brighter one's band, not
//! two stacked). Five statues on plinths keep the paper's looks (Figure 1, cartoon, beetle sheen,
//! a hair sheen — warped, anisotropic highlights on a head-like sphere —, rim light) in an
//! illumination frame that follows the sun, each with the per-light layer added on top. A pickup gem by the pedestal pulses (`pickup_pulse`, a `Time` key axis).
//! The statues and the toy have ink outlines (`bevy_mod_outline`). An orbit
//! camera, the time of day and the frame time are on screen.
//!
//! ```sh
//! cargo run --release --all-features --example showcase -- [--time HOURS] [--day-length SECONDS] [--paused] [--frames N] [--screenshot showcase.png]
//! ```
//!
//! Right-drag orbits, scroll zooms; Space pauses the cycle and the camera's spin; T jumps three
//! hours ahead (Shift+T back). `--help` lists the options.

#[path = "support/windowed.rs"]
mod windowed;

use std::f32::consts::{FRAC_PI_2, TAU};

use bevy::diagnostic::{DiagnosticsStore, FrameTimeDiagnosticsPlugin};
use bevy::light::{CascadeShadowConfigBuilder, NotShadowCaster};
use bevy::math::DVec3;
use bevy::prelude::*;
use bevy::window::WindowResolution;
use bevy::world_serialization::WorldAssetRoot;
use bevy_badf::BadfPlugin;
use bevy_badf::frame::IlluminationFrameSource;
use bevy_badf::lights::{BadfLightChannel, BadfSun};
use bevy_badf::material::BadfMaterial;
use bevy_badf::meshes;
use bevy_badf::model::{Badf, Blend, Layer, LightSource, Profile, Rgba, ShadingType};
use bevy_badf::preset::{Preset, parse_preset};
use bevy_badf::scene::BadfScene;
use bevy_egui::{EguiContexts, EguiPlugin, EguiPrimaryContextPass, egui};
use bevy_mod_outline::{OutlinePlugin, OutlineVolume, PropagateOutline};
use clap::Parser;

use windowed::{AutoExit, Orbit};

/// A small game scene lit by the scene's lights: BADF objects and a glTF model under a sun
/// with a day/night cycle, two torches and a street lamp.
#[derive(Parser)]
#[command(name = "showcase", args_override_self = true)]
struct Cli {
    /// Time of day to start at, in hours (0 ≤ HOURS < 24; 12 is noon, 18 sunset)
    #[arg(long, value_name = "HOURS", default_value_t = 16.5, value_parser = hours)]
    time: f32,
    /// Real seconds a whole day takes
    #[arg(long, value_name = "SECONDS", default_value_t = 120.0, value_parser = positive)]
    day_length: f32,
    /// Start with the cycle and the camera's spin paused (Space resumes them)
    #[arg(long)]
    paused: bool,
    #[command(flatten)]
    auto: AutoExit,
}

/// Parses a time of day in hours, `0 ≤ h < 24`.
fn hours(s: &str) -> Result<f32, String> {
    let h: f32 = s.parse().map_err(|e| format!("{e}"))?;
    if (0.0..24.0).contains(&h) {
        Ok(h)
    } else {
        Err(format!("{h} is out of range (allowed: 0 ≤ HOURS < 24)"))
    }
}

/// Parses a finite positive number.
fn positive(s: &str) -> Result<f32, String> {
    let x: f32 = s.parse().map_err(|e| format!("{e}"))?;
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(format!("{x} is out of range (allowed: > 0)"))
    }
}

/// The presets the scene uses, read and validated before the window opens.
#[derive(Resource)]
struct Presets {
    /// `game_scene`: the look bound to the scene lights.
    game: Preset,
    /// The statues' looks, in the illumination frame.
    statues: Vec<Preset>,
    /// `pickup_pulse`: the gem by the pedestal, whose rim pulses with the clock (a `Time`
    /// key axis).
    pickup: Preset,
}

/// The day/night cycle: the time of day and how fast it runs.
#[derive(Resource, Clone, Copy, Debug)]
struct DayNight {
    /// Time of day, hours in `[0, 24)`.
    hour: f32,
    /// Hours per (virtual) second.
    speed: f32,
    /// Stops the clock and the camera's spin.
    paused: bool,
}

/// The sky light: a directional light from straight above on `BadfLightChannel(0)`, what the
/// preset's sky layer is lit by.
#[derive(Component)]
struct Sky;

/// A flickering torch light: its steady luminous power and its phase.
#[derive(Component)]
struct Torch {
    /// Luminous power without flicker (lm).
    power: f32,
    /// Phase of the flicker (rad), so two torches do not flicker together.
    phase: f32,
}

/// A torch's flame mesh: scaled with its torch's flicker.
#[derive(Component)]
struct Flame {
    /// The flame's size without flicker.
    size: Vec3,
    /// The phase of its torch.
    phase: f32,
}

/// The camera's spin (rad/s) while the cycle runs.
const SPIN: f32 = 0.05;

/// The sun's height at noon (rad).
const NOON_ELEVATION: f32 = 1.05;

/// E_ref: the sun's illuminance at noon (lux), the default `BadfLighting` reference.
const NOON_LUX: f32 = 10_000.0;

/// Reads the options and the presets, then runs the scene.
fn main() -> AppExit {
    let cli = Cli::parse();
    // Every preset is read (and validated) before the window opens: a broken one is reported
    // with its file, line:column and field.
    let read = |name: &str| -> Result<Preset, String> {
        let path = format!(
            "{}/assets/presets/{name}.badf.ron",
            env!("CARGO_MANIFEST_DIR")
        );
        let text = std::fs::read_to_string(&path).map_err(|e| format!("{path}: {e}"))?;
        parse_preset(&text, &path).map_err(|e| e.to_string())
    };
    let presets = [
        "figure1",
        "cartoon",
        "beetle_sheen",
        "hair_sheen",
        "rim_light",
    ]
    .into_iter()
    .map(read)
    .collect::<Result<Vec<_>, _>>()
    .and_then(|statues| {
        Ok(Presets {
            game: read("game_scene")?,
            statues,
            pickup: read("pickup_pulse")?,
        })
    });
    let presets = match presets {
        Ok(p) => p,
        Err(e) => {
            eprintln!("{e}");
            return AppExit::error();
        }
    };
    let day = DayNight {
        hour: cli.time,
        speed: 24.0 / cli.day_length,
        paused: cli.paused,
    };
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
            // Ink outlines on the characters (bevy_mod_outline; BADF meshes need nothing more).
            OutlinePlugin::EXTRUDE_VERTEX,
        ))
        .add_plugins(windowed::AutoExitPlugin(cli.auto))
        .insert_resource(presets)
        .insert_resource(day)
        .insert_resource(ClearColor(sky_color(elevation(day.hour))))
        .add_systems(Startup, setup)
        .add_systems(
            Update,
            ((time_keys, day_night, flicker).chain(), windowed::orbit),
        )
        .add_systems(EguiPrimaryContextPass, overlay)
        .run()
}

/// `game_scene` for the ground: its diffuse layers only (no highlight, no contour), the sun's
/// band moved towards the horizon (u from 82° to 90°) so that flat ground stays sunlit, and
/// shows its shadows, until the sun is a few degrees high.
fn ground(preset: &Preset) -> BadfScene {
    let mut scene = BadfScene::from_preset(preset);
    scene
        .badf
        .layers
        .retain(|l| l.shading == ShadingType::Diffuse);
    for layer in &mut scene.badf.layers {
        if layer.scene.source == LightSource::Sun {
            layer.profile =
                Profile::new(82f64.to_radians(), 85f64.to_radians(), 90f64.to_radians())
                    .expect("a valid profile");
        }
    }
    scene
}

/// A flat, glowing BADF (a flame, a lamp): `core` facing the viewer, `rim` at the silhouette.
fn glow(core: Rgba, rim: Rgba) -> BadfMaterial {
    let edge = Layer::new(
        DVec3::new(0.0, 0.0, -1.0),
        ShadingType::Screen,
        Profile::new(
            100f64.to_radians(),
            125f64.to_radians(),
            150f64.to_radians(),
        )
        .expect("a valid profile"),
        rim,
        Blend::Alpha,
    )
    .expect("a valid layer");
    BadfMaterial::from(Badf::new(core, vec![edge]).expect("a valid BADF"))
}

/// Spawns the lights, the camera and the scene.
fn setup(
    mut commands: Commands,
    presets: Res<Presets>,
    day: Res<DayNight>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<BadfMaterial>>,
    assets: Res<AssetServer>,
) {
    // The sun: its direction, colour and illuminance are set by `day_night` every frame.
    let sun = commands
        .spawn((
            DirectionalLight {
                shadow_maps_enabled: true,
                ..default()
            },
            CascadeShadowConfigBuilder {
                num_cascades: 2,
                first_cascade_far_bound: 9.0,
                maximum_distance: 30.0,
                ..default()
            }
            .build(),
            BadfSun,
            sun_transform(day.hour),
        ))
        .id();
    // The sky: straight above, no shadows.
    commands.spawn((
        DirectionalLight::default(),
        Sky,
        BadfLightChannel(0),
        Transform::from_rotation(Quat::from_rotation_x(-FRAC_PI_2)),
    ));
    let orbit = Orbit {
        focus: Vec3::new(0.0, 1.0, -0.3),
        distance: 11.5,
        yaw: -0.25,
        pitch: 0.3,
        spin: if day.paused { 0.0 } else { SPIN },
    };
    // Bevy's default camera (LDR, TonyMcMapface): the authored output shows the looks as
    // authored (docs/output.md).
    commands.spawn((Camera3d::default(), orbit.transform(), orbit));

    let game = &presets.game;
    let lit = BadfScene::from_preset(game);
    let ground_look = ground(game);
    // One mesh with its material and place, to spawn.
    let mut part = |mesh: Mesh, material: BadfMaterial, transform: Transform| {
        (
            Mesh3d(meshes.add(mesh)),
            MeshMaterial3d(materials.add(material)),
            transform,
        )
    };
    let srgb = Color::srgb;

    // The meadow and the square's paving.
    commands.spawn(part(
        Plane3d::default().mesh().size(200.0, 200.0).into(),
        ground_look.material_for_color(srgb(0.36, 0.55, 0.24)),
        Transform::default(),
    ));
    commands.spawn(part(
        Cylinder::new(3.4, 0.06).mesh().resolution(96).into(),
        ground_look.material_for_color(srgb(0.62, 0.58, 0.52)),
        Transform::from_xyz(0.0, 0.03, 0.0),
    ));
    // The pedestal; the toy stands on it (spawned below).
    commands.spawn(part(
        Cylinder::new(0.75, 0.35).mesh().resolution(64).into(),
        lit.material_for_color(srgb(0.7, 0.68, 0.64)),
        Transform::from_xyz(0.0, 0.175, 0.0),
    ));
    // Crates by the first torch.
    let wood = lit.material_for_color(srgb(0.62, 0.42, 0.24));
    for (pos, yaw, size) in [
        (Vec3::new(-3.0, 0.3, 1.0), 0.3, 0.6),
        (Vec3::new(-2.35, 0.25, 0.35), -0.2, 0.5),
        (Vec3::new(-3.0, 0.85, 1.0), 0.9, 0.5),
    ] {
        commands.spawn(part(
            Cuboid::from_length(size).into(),
            wood.clone(),
            Transform::from_translation(pos).with_rotation(Quat::from_rotation_y(yaw)),
        ));
    }
    // Trees: a trunk and a blobby canopy.
    for (x, z, s) in [(-5.4, -2.6, 1.0), (5.8, -1.4, 1.15), (-7.2, -0.6, 0.9)] {
        commands.spawn(part(
            meshes::cylinder(32),
            lit.material_for_color(srgb(0.45, 0.3, 0.18)),
            Transform::from_xyz(x, 0.9 * s, z).with_scale(Vec3::new(0.18, 0.9, 0.18) * s),
        ));
        commands.spawn(part(
            meshes::blob(64, 32),
            lit.material_for_color(srgb(0.25, 0.55, 0.2)),
            Transform::from_xyz(x, 2.4 * s, z).with_scale(Vec3::splat(1.0 * s)),
        ));
    }
    // Rocks.
    for (pos, scale) in [
        (Vec3::new(1.9, 0.18, 2.6), Vec3::new(0.5, 0.3, 0.45)),
        (Vec3::new(-1.1, 0.14, 3.3), Vec3::new(0.35, 0.24, 0.4)),
        (Vec3::new(3.9, 0.2, -3.2), Vec3::new(0.6, 0.35, 0.5)),
    ] {
        commands.spawn(part(
            meshes::blob(48, 24),
            lit.material_for_color(srgb(0.55, 0.55, 0.58)),
            Transform::from_translation(pos).with_scale(scale),
        ));
    }
    // Bushes along a dirt path that leads to the square, and barrels by the second torch.
    commands.spawn(part(
        Cuboid::new(1.3, 0.04, 8.0).into(),
        ground_look.material_for_color(srgb(0.55, 0.43, 0.3)),
        Transform::from_xyz(0.0, 0.02, 7.2),
    ));
    for (x, z, s) in [
        (-1.5, 4.2, 0.36),
        (1.5, 4.5, 0.42),
        (-3.8, 3.6, 0.48),
        (4.2, 3.7, 0.4),
    ] {
        commands.spawn(part(
            meshes::blob(48, 24),
            lit.material_for_color(srgb(0.2, 0.46, 0.17)),
            Transform::from_xyz(x, 0.3 * s, z).with_scale(Vec3::new(1.0, 0.75, 0.9) * s),
        ));
    }
    for (x, z) in [(3.3, -0.4), (3.7, -1.05)] {
        commands.spawn(part(
            meshes::cylinder(32),
            wood.clone(),
            Transform::from_xyz(x, 0.38, z).with_scale(Vec3::new(0.28, 0.38, 0.28)),
        ));
    }

    // Statues in the paper's looks, on plinths behind the pedestal: their frame follows the
    // sun; the per-light layer of `game_scene` is added so the torches light them too.
    let torchlight = game
        .badf
        .layers
        .iter()
        .find(|l| l.scene.source == LightSource::AllLights)
        .cloned()
        .map(|mut l| {
            l.color = Rgba::rgb(0.7, 0.68, 0.66);
            l
        });
    let shapes = [
        (meshes::sphere(96, 64), Quat::IDENTITY, Vec3::splat(0.55)),
        (
            meshes::torus(),
            Quat::from_rotation_x(1.1),
            Vec3::splat(0.6),
        ),
        (meshes::blob(96, 64), Quat::IDENTITY, Vec3::splat(0.5)),
        // The hair sheen's: poles on ±Y and tangents, its strands from the crown down.
        (meshes::sphere_y(96, 64), Quat::IDENTITY, Vec3::splat(0.55)),
        (
            meshes::cylinder(64),
            Quat::IDENTITY,
            Vec3::new(0.4, 0.55, 0.4),
        ),
    ];
    let plinth = lit.material_for_color(srgb(0.6, 0.58, 0.56));
    let n = shapes.len();
    for (i, ((mesh, rotation, scale), preset)) in
        shapes.into_iter().zip(&presets.statues).enumerate()
    {
        let a = (i as f32 / (n - 1) as f32 - 0.5) * 2.3;
        let base = Vec3::new(4.3 * a.sin(), 0.0, -4.3 * a.cos());
        commands.spawn(part(
            Cuboid::new(0.95, 0.5, 0.95).into(),
            plinth.clone(),
            Transform::from_translation(base + 0.25 * Vec3::Y)
                .with_rotation(Quat::from_rotation_y(-a)),
        ));
        let mut badf = preset.badf.clone();
        badf.layers.extend(torchlight.clone());
        let mut material = BadfMaterial::from(badf);
        material.keys = preset.keys.clone();
        material.double_sided = true;
        commands.spawn((
            part(
                mesh,
                material,
                Transform::from_translation(base + Vec3::Y * (0.5 + scale.y + 0.02))
                    .with_rotation(rotation)
                    .with_scale(scale),
            ),
            IlluminationFrameSource::light(sun),
            ink_outline(),
        ));
    }

    // A pickup gem floating by the pedestal: its rim glow pulses in a 1.2 s loop of Bevy's
    // clock (the preset's Time axis; blended once per frame on the CPU, keys.md).
    let mut gem = BadfMaterial::from(presets.pickup.badf.clone());
    gem.keys = presets.pickup.keys.clone();
    commands.spawn((
        part(
            meshes::sphere(48, 24),
            gem,
            Transform::from_xyz(-1.3, 0.75, 2.4).with_scale(Vec3::splat(0.22)),
        ),
        NotShadowCaster,
    ));

    // Two torches: a pole, a flame and a warm point light in it (the first casts shadows).
    let pole = lit.material_for_color(srgb(0.3, 0.2, 0.12));
    for (i, (x, z, color)) in [
        (-2.2, 1.7, srgb(1.0, 0.52, 0.18)),
        (2.5, -1.3, srgb(1.0, 0.4, 0.1)),
    ]
    .into_iter()
    .enumerate()
    {
        // The pole casts no shadow: its torch's shadow would be a disc around its foot.
        commands.spawn((
            part(
                meshes::cylinder(24),
                pole.clone(),
                Transform::from_xyz(x, 0.8, z).with_scale(Vec3::new(0.06, 0.8, 0.06)),
            ),
            NotShadowCaster,
        ));
        let phase = 2.1 * i as f32;
        let flame = glow(Rgba::rgb(1.0, 0.86, 0.45), Rgba::rgb(1.0, 0.42, 0.08));
        let size = Vec3::new(0.13, 0.2, 0.13);
        commands.spawn((
            part(
                meshes::sphere(24, 12),
                flame,
                Transform::from_xyz(x, 1.76, z).with_scale(size),
            ),
            NotShadowCaster,
            Flame { size, phase },
        ));
        let power = 700_000.0;
        commands.spawn((
            PointLight {
                color,
                intensity: power,
                range: 9.0,
                radius: 0.05,
                shadow_maps_enabled: i == 0,
                ..default()
            },
            Torch { power, phase },
            Transform::from_xyz(x, 1.78, z),
        ));
    }

    // A street lamp: a post with an arm and a cool spot light aimed at the pedestal.
    let (post, head) = (Vec3::new(3.0, 0.0, 2.4), Vec3::new(2.45, 3.6, 1.95));
    commands.spawn(part(
        meshes::cylinder(24),
        pole.clone(),
        Transform::from_translation(post + 1.85 * Vec3::Y).with_scale(Vec3::new(0.07, 1.85, 0.07)),
    ));
    commands.spawn(part(
        Cuboid::new(0.06, 0.06, 0.9).into(),
        pole,
        Transform::from_translation((post + head) * Vec3::new(0.5, 0.0, 0.5) + 3.68 * Vec3::Y)
            .looking_at(head.with_y(3.68), Vec3::Y),
    ));
    commands.spawn((
        part(
            meshes::sphere(24, 12),
            glow(Rgba::rgb(0.92, 0.97, 1.0), Rgba::rgb(0.55, 0.75, 1.0)),
            Transform::from_translation(head + 0.05 * Vec3::Y).with_scale(Vec3::splat(0.13)),
        ),
        NotShadowCaster,
    ));
    commands.spawn((
        SpotLight {
            color: srgb(0.72, 0.85, 1.0),
            intensity: 1_500_000.0,
            range: 14.0,
            radius: 0.05,
            inner_angle: 0.25,
            outer_angle: 0.42,
            shadow_maps_enabled: true,
            ..default()
        },
        Transform::from_translation(head - 0.1 * Vec3::Y)
            .looking_at(Vec3::new(0.0, 0.6, 0.0), Vec3::Y),
    ));

    // The glTF toy on the pedestal: every part gets `game_scene` with its own base colour.
    commands.spawn((
        WorldAssetRoot(assets.load(GltfAssetLabel::Scene(0).from_asset("models/toy.gltf"))),
        lit,
        Transform::from_xyz(0.0, 0.35 + 0.7 * 1.1, 0.0)
            .with_rotation(Quat::from_rotation_y(0.5))
            .with_scale(Vec3::splat(1.1)),
        // Every part of the model inherits the root's outline.
        ink_outline(),
        PropagateOutline,
    ));
}

/// The characters' outline: dark ink, 2.5 logical pixels.
fn ink_outline() -> OutlineVolume {
    OutlineVolume {
        visible: true,
        width: 2.5,
        colour: Color::srgb(0.06, 0.05, 0.08),
    }
}

/// The sun's elevation above the horizon (rad) at `hour`: it rises in the east (+X) at 6,
/// culminates in the north (−Z) at noon at [`NOON_ELEVATION`] and sets in the west at 18.
fn elevation(hour: f32) -> f32 {
    sun_direction(hour).y.asin()
}

/// The unit direction towards the sun at `hour`.
fn sun_direction(hour: f32) -> Vec3 {
    let theta = (hour - 12.0) / 24.0 * TAU;
    let (sin, cos) = theta.sin_cos();
    Vec3::new(
        -sin,
        cos * NOON_ELEVATION.sin(),
        -cos * NOON_ELEVATION.cos(),
    )
}

/// The sun's transform at `hour`: a directional light shines along its −Z.
fn sun_transform(hour: f32) -> Transform {
    Transform::from_translation(sun_direction(hour)).looking_at(Vec3::ZERO, Vec3::Y)
}

/// Piecewise-linear interpolation of `keys` (sorted by their first value) at `x`.
fn ramp<const N: usize>(x: f32, keys: &[(f32, [f32; N])]) -> [f32; N] {
    let first = keys.first().expect("keys");
    let last = keys.last().expect("keys");
    if x <= first.0 {
        return first.1;
    }
    if x >= last.0 {
        return last.1;
    }
    let i = keys.windows(2).position(|w| x < w[1].0).unwrap_or(0);
    let ((x0, a), (x1, b)) = (keys[i], keys[i + 1]);
    let t = (x - x0) / (x1 - x0);
    std::array::from_fn(|k| a[k] + (b[k] - a[k]) * t)
}

/// The sun's colour at `elevation` (rad): dim blue at night, warm at dawn and dusk, white at
/// noon.
fn sun_color(elevation: f32) -> Color {
    let [r, g, b] = ramp(
        elevation.to_degrees(),
        &[
            (-8.0, [0.35, 0.45, 1.0]),
            (-1.0, [1.0, 0.45, 0.25]),
            (6.0, [1.0, 0.6, 0.3]),
            (25.0, [1.0, 0.95, 0.88]),
            (45.0, [1.0, 1.0, 1.0]),
        ],
    );
    Color::srgb(r, g, b)
}

/// The sun's illuminance at `elevation` (rad), lux: a few at night, [`NOON_LUX`] at noon.
fn sun_lux(elevation: f32) -> f32 {
    let day = (elevation.sin() / NOON_ELEVATION.sin()).clamp(0.0, 1.0);
    (NOON_LUX * day.powf(0.3)).max(3.0)
}

/// The sky light's colour and illuminance (lux) at `elevation` (rad): bright and pale by day,
/// dim and blue at night.
fn sky_light(elevation: f32) -> (Color, f32) {
    let [r, g, b, lux] = ramp(
        elevation.to_degrees(),
        &[
            (-10.0, [0.3, 0.4, 1.0, 2_600.0]),
            (0.0, [0.75, 0.6, 0.85, 3_500.0]),
            (25.0, [0.85, 0.92, 1.0, 8_000.0]),
        ],
    );
    (Color::srgb(r, g, b), lux)
}

/// The sky's colour (the clear colour) at `elevation` (rad).
fn sky_color(elevation: f32) -> Color {
    let [r, g, b] = ramp(
        elevation.to_degrees(),
        &[
            (-12.0, [0.02, 0.03, 0.08]),
            (-4.0, [0.2, 0.13, 0.3]),
            (2.0, [0.92, 0.5, 0.34]),
            (9.0, [0.96, 0.68, 0.48]),
            (20.0, [0.62, 0.74, 0.9]),
            (35.0, [0.45, 0.66, 0.93]),
        ],
    );
    Color::srgb(r, g, b)
}

/// The name of the time of day at `hour`, where the sun stands at `elevation` (rad), for the
/// overlay.
fn period(hour: f32, elevation: f32) -> &'static str {
    match elevation.to_degrees() {
        e if e < -6.0 => "night",
        e if e < 12.0 && hour < 12.0 => "dawn",
        e if e < 12.0 => "dusk",
        _ if (11.0..13.0).contains(&hour) => "noon",
        _ => "day",
    }
}

/// Space pauses the cycle and the camera's spin; T jumps three hours ahead, Shift+T three
/// back. Each key acts once per press (`just_pressed`), whatever the frame rate.
fn time_keys(
    keys: Res<ButtonInput<KeyCode>>,
    mut day: ResMut<DayNight>,
    mut cameras: Query<&mut Orbit>,
) {
    if keys.just_pressed(KeyCode::Space) {
        day.paused = !day.paused;
        for mut orbit in &mut cameras {
            orbit.spin = if day.paused { 0.0 } else { SPIN };
        }
    }
    if keys.just_pressed(KeyCode::KeyT) {
        let back = keys.any_pressed([KeyCode::ShiftLeft, KeyCode::ShiftRight]);
        day.hour = (day.hour + if back { -3.0 } else { 3.0 }).rem_euclid(24.0);
    }
}

/// The sun and not the sky light (so the two queries of [`day_night`] are disjoint).
type SunOnly = (With<BadfSun>, Without<Sky>);

/// Runs the clock and sets the sun (direction, colour, illuminance), the sky light and the
/// clear colour for the time of day.
fn day_night(
    time: Res<Time>,
    mut day: ResMut<DayNight>,
    mut clear: ResMut<ClearColor>,
    mut suns: Query<(&mut DirectionalLight, &mut Transform), SunOnly>,
    mut skies: Query<&mut DirectionalLight, With<Sky>>,
) {
    if !day.paused {
        day.hour = (day.hour + day.speed * time.delta_secs()).rem_euclid(24.0);
    }
    let e = elevation(day.hour);
    for (mut light, mut transform) in &mut suns {
        light.color = sun_color(e);
        light.illuminance = sun_lux(e);
        *transform = sun_transform(day.hour);
    }
    let (color, lux) = sky_light(e);
    for mut light in &mut skies {
        light.color = color;
        light.illuminance = lux;
    }
    clear.0 = sky_color(e);
}

/// Torches flicker: their power and their flames' size wobble a little.
fn flicker(
    time: Res<Time>,
    mut torches: Query<(&Torch, &mut PointLight)>,
    mut flames: Query<(&Flame, &mut Transform)>,
) {
    let wobble = |phase: f32| {
        let t = time.elapsed_secs();
        1.0 + 0.07 * (11.0 * t + phase).sin() + 0.05 * (23.0 * t + 2.0 * phase).sin()
    };
    for (torch, mut light) in &mut torches {
        light.intensity = torch.power * wobble(torch.phase);
    }
    for (flame, mut transform) in &mut flames {
        transform.scale = flame.size * wobble(flame.phase);
    }
}

/// The frame time, the time of day and the keys, on screen.
fn overlay(
    mut contexts: EguiContexts,
    diagnostics: Res<DiagnosticsStore>,
    day: Res<DayNight>,
    suns: Query<&DirectionalLight, With<BadfSun>>,
) -> Result {
    let ms = diagnostics
        .get(&FrameTimeDiagnosticsPlugin::FRAME_TIME)
        .and_then(|d| d.smoothed());
    let fps = diagnostics
        .get(&FrameTimeDiagnosticsPlugin::FPS)
        .and_then(|d| d.smoothed());
    let minutes = (day.hour * 60.0) as u32;
    let lux = suns.iter().next().map_or(0.0, |l| l.illuminance);
    egui::Area::new("frame time".into())
        .fixed_pos(egui::pos2(12.0, 12.0))
        .show(contexts.ctx_mut()?, |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.label(match (ms, fps) {
                    (Some(ms), Some(fps)) => format!("{ms:.1} ms  ({fps:.1} fps)"),
                    _ => "measuring…".into(),
                });
                ui.label(format!(
                    "{:02}:{:02} {}, sun {lux:.0} lx{}",
                    minutes / 60,
                    minutes % 60,
                    period(day.hour, elevation(day.hour)),
                    if day.paused { " (paused)" } else { "" },
                ));
                ui.label("right-drag: orbit · scroll: zoom · space: pause · T / Shift+T: ±3 hours");
            });
        });
    Ok(())
}
