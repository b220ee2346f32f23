//! The viewport's preview lights: a sun (`BadfSun`, casting shadows) and one point light
//! circling the model, so that layers bound to the scene's lights show something. Layers with
//! a fixed direction in the illumination frame ignore both. The sun also carries channel 1 and
//! the point light channel 0, for layers bound to a channel.

use bevy::light::CascadeShadowConfigBuilder;
use bevy::prelude::*;
use bevy_badf::lights::{BadfLightChannel, BadfSun};
use bevy_egui::egui;

/// The channel the preview's point light carries.
pub const POINT_CHANNEL: u8 = 0;
/// The channel the preview's sun carries (besides being the sun).
pub const SUN_CHANNEL: u8 = 1;

/// What the preview lights are: set in the left panel, applied by [`update_lights`].
#[derive(Resource, Clone, Debug, PartialEq)]
pub struct PreviewLights {
    /// The sun is on.
    pub sun: bool,
    /// The sun's azimuth about +Y (degrees; 0: from +Z, towards the default camera).
    pub sun_azimuth: f32,
    /// The sun's elevation above the horizon (degrees).
    pub sun_elevation: f32,
    /// The sun's illuminance (lux).
    pub sun_lux: f32,
    /// The point light is on.
    pub point: bool,
    /// The point light circles the model by itself.
    pub orbit: bool,
    /// The point light's angle about +Y (degrees).
    pub point_angle: f32,
    /// The point light's height above the model's centre.
    pub point_height: f32,
    /// The point light's distance from the +Y axis.
    pub point_radius: f32,
    /// The point light's luminous power (lumens).
    pub point_lumens: f32,
    /// The point light casts shadows (six more shadow passes a frame).
    pub point_shadows: bool,
    /// Draw where the lights are (an arrow from the sun, a ball at the point light).
    pub gizmos: bool,
}

impl Default for PreviewLights {
    fn default() -> Self {
        Self {
            sun: true,
            sun_azimuth: -40.0,
            sun_elevation: 40.0,
            sun_lux: 10_000.0,
            point: true,
            orbit: true,
            point_angle: 60.0,
            point_height: 0.8,
            point_radius: 2.0,
            point_lumens: 600_000.0,
            point_shadows: false,
            gizmos: true,
        }
    }
}

impl PreviewLights {
    /// The unit direction from the model towards the sun (world space).
    pub fn to_sun(&self) -> Vec3 {
        let (a, e) = (
            self.sun_azimuth.to_radians(),
            self.sun_elevation.to_radians(),
        );
        Vec3::new(a.sin() * e.cos(), e.sin(), a.cos() * e.cos())
    }

    /// Where the point light is.
    pub fn point_position(&self) -> Vec3 {
        let a = self.point_angle.to_radians();
        Vec3::new(
            self.point_radius * a.sin(),
            self.point_height,
            self.point_radius * a.cos(),
        )
    }
}

/// Marks the preview's sun.
#[derive(Component)]
pub struct PreviewSun;

/// Marks the preview's point light.
#[derive(Component)]
pub struct PreviewPoint;

/// The preview's point light, apart from its sun.
type PointQuery<'w, 's> = Query<
    'w,
    's,
    (Entity, &'static mut PointLight, &'static mut Transform),
    (With<PreviewPoint>, Without<PreviewSun>),
>;

/// Spawns (at start-up too, so the first frames have them), moves and removes the preview
/// lights as [`PreviewLights`] says (a light that is off is despawned, so that no layer sees
/// it); the point light's orbit turns 20° a second.
pub fn update_lights(
    mut commands: Commands,
    time: Res<Time>,
    mut lights: ResMut<PreviewLights>,
    mut suns: Query<(Entity, &mut DirectionalLight, &mut Transform), With<PreviewSun>>,
    mut points: PointQuery,
) {
    if lights.orbit && lights.point {
        let a = lights.point_angle + 20.0 * time.delta_secs();
        lights.point_angle = a.rem_euclid(360.0);
    }
    let sun_transform =
        Transform::from_translation(lights.to_sun() * 5.0).looking_at(Vec3::ZERO, Vec3::Y);
    match (lights.sun, suns.single_mut()) {
        (true, Ok((_, mut light, mut t))) => {
            set_if_changed(&mut *t, sun_transform);
            if light.illuminance != lights.sun_lux {
                light.illuminance = lights.sun_lux;
            }
        }
        (true, Err(_)) => {
            commands.spawn((
                DirectionalLight {
                    illuminance: lights.sun_lux,
                    shadow_maps_enabled: true,
                    ..default()
                },
                // One cascade over the model's few metres: sharp shadows.
                CascadeShadowConfigBuilder {
                    num_cascades: 1,
                    maximum_distance: 12.0,
                    first_cascade_far_bound: 12.0,
                    ..default()
                }
                .build(),
                sun_transform,
                BadfSun,
                BadfLightChannel(SUN_CHANNEL),
                PreviewSun,
                Name::new("preview sun"),
            ));
        }
        (false, Ok((e, ..))) => commands.entity(e).despawn(),
        (false, Err(_)) => {}
    }
    let point_transform = Transform::from_translation(lights.point_position());
    match (lights.point, points.single_mut()) {
        (true, Ok((_, mut light, mut t))) => {
            set_if_changed(&mut *t, point_transform);
            if light.intensity != lights.point_lumens
                || light.shadow_maps_enabled != lights.point_shadows
            {
                light.intensity = lights.point_lumens;
                light.shadow_maps_enabled = lights.point_shadows;
            }
        }
        (true, Err(_)) => {
            commands.spawn((
                PointLight {
                    intensity: lights.point_lumens,
                    range: 20.0,
                    shadow_maps_enabled: lights.point_shadows,
                    color: Color::srgb(1.0, 0.8, 0.55),
                    ..default()
                },
                point_transform,
                BadfLightChannel(POINT_CHANNEL),
                PreviewPoint,
                Name::new("preview point light"),
            ));
        }
        (false, Ok((e, ..))) => commands.entity(e).despawn(),
        (false, Err(_)) => {}
    }
}

fn set_if_changed<T: PartialEq>(slot: &mut T, value: T) {
    if *slot != value {
        *slot = value;
    }
}

/// Draws an arrow from the sun's side towards the model and a small ball where the point
/// light is.
pub fn draw_lights(mut gizmos: Gizmos, lights: Res<PreviewLights>) {
    if !lights.gizmos {
        return;
    }
    if lights.sun {
        let d = lights.to_sun();
        gizmos.arrow(d * 2.2, d * 1.3, Color::srgb(1.0, 0.95, 0.6));
    }
    if lights.point {
        let p = lights.point_position();
        let color = Color::srgb(1.0, 0.8, 0.55);
        gizmos.sphere(Isometry3d::from_translation(p), 0.08, color);
    }
}

/// The left panel's section for the preview lights.
pub fn lights_panel(ui: &mut egui::Ui, lights: &mut PreviewLights) {
    ui.heading("Preview lights");
    ui.label(format!(
        "For layers bound to the scene: the sun (also channel {SUN_CHANNEL}) and a point light \
         (channel {POINT_CHANNEL}). Layers fixed in the frame ignore them."
    ));
    let mut next = lights.clone();
    ui.checkbox(&mut next.sun, "sun (casts shadows)");
    ui.add_enabled_ui(next.sun, |ui| {
        ui.add(
            egui::Slider::new(&mut next.sun_azimuth, -180.0..=180.0)
                .suffix("°")
                .text("azimuth"),
        );
        ui.add(
            egui::Slider::new(&mut next.sun_elevation, -10.0..=90.0)
                .suffix("°")
                .text("elevation"),
        );
        ui.add(
            egui::Slider::new(&mut next.sun_lux, 0.0..=20_000.0)
                .suffix(" lx")
                .text("illuminance"),
        );
    });
    ui.checkbox(&mut next.point, "point light");
    ui.add_enabled_ui(next.point, |ui| {
        ui.checkbox(&mut next.orbit, "circle the model");
        ui.add(
            egui::Slider::new(&mut next.point_angle, 0.0..=360.0)
                .suffix("°")
                .text("angle"),
        );
        ui.add(egui::Slider::new(&mut next.point_height, -2.0..=3.0).text("height"));
        ui.add(egui::Slider::new(&mut next.point_radius, 1.1..=5.0).text("distance"));
        ui.add(
            egui::Slider::new(&mut next.point_lumens, 1_000.0..=5_000_000.0)
                .logarithmic(true)
                .suffix(" lm")
                .text("power"),
        );
        ui.checkbox(&mut next.point_shadows, "casts shadows");
    });
    ui.checkbox(&mut next.gizmos, "show where they are");
    if next != *lights {
        *lights = next;
    }
}
