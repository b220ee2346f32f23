//! The variants of the `bench_frame` example and the looks they draw: Bevy's
//! `StandardMaterial` baselines, BADFs of 1–16 layers (with and without shape features, keys,
//! textures and scene lights), HDR cameras, and a crowd of 1 000 entities with one look each.

use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::prelude::*;
use bevy_badf::model::*;

/// Entities in a crowd row.
pub const CROWD: u32 = 1000;

/// The scene's lights.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lights {
    /// One directional light without shadows; BADF layers keep their fixed directions.
    Sun,
    /// One directional light casting shadows; two BADF layers are bound to it (`source: Sun`,
    /// receiving shadows).
    SunShadows,
    /// That sun and 8 point lights (no shadows) over the grid; the BADF's last layer is
    /// applied per light (`source: AllLights`), the lights combined by `combine`.
    SunShadowsPoints(LightCombine),
}

impl Lights {
    pub fn label(self) -> String {
        match self {
            Lights::Sun => String::new(),
            Lights::SunShadows => " + sun with shadows".into(),
            Lights::SunShadowsPoints(LightCombine::Sum) => {
                " + sun with shadows + 8 point lights".into()
            }
            Lights::SunShadowsPoints(c) => {
                format!(" + sun with shadows + 8 point lights ({})", c.name())
            }
        }
    }

    /// Whether the scene has the point lights.
    pub fn has_points(self) -> bool {
        matches!(self, Lights::SunShadowsPoints(_))
    }
}

/// Whether and how a BADF variant is keyed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KeyMode {
    /// No keys.
    Off,
    /// Keys on the light in view (`LightInView`): blended once per view × draw, on the CPU.
    PerDraw,
    /// The same keys on the per-pixel view vector (`ViewInWorldPerPixel`): weights looked up
    /// in every fragment.
    PerPixel,
    /// A `Time` axis alone (two keys, a 2 s loop): blended once per view × draw each frame.
    Time,
    /// `PerDraw`'s key directions × that `Time` axis.
    PerDrawTime,
    /// A `Depth` axis alone (two keys, near 2, far 40): its weights in every fragment.
    Depth,
    /// `PerPixel`'s key directions × that `Depth` axis.
    PerPixelDepth,
}

impl KeyMode {
    /// The row label's suffix.
    pub fn label(self) -> &'static str {
        match self {
            KeyMode::Off => "",
            KeyMode::PerDraw => " + keys",
            KeyMode::PerPixel => " + keys per pixel",
            KeyMode::Time => " + time axis",
            KeyMode::PerDrawTime => " + keys × time axis",
            KeyMode::Depth => " + depth axis",
            KeyMode::PerPixelDepth => " + keys per pixel × depth axis",
        }
    }

    /// The keys of this mode (`None`: unkeyed).
    pub fn keys(self) -> Option<Keys> {
        let time = KeyAxis {
            source: AxisSource::Time { period: Some(2.0) },
            keys: axis_keys(&[0.0, 1.0]),
        };
        let depth = KeyAxis {
            source: AxisSource::Depth {
                near: 2.0,
                far: 40.0,
            },
            keys: axis_keys(&[0.0, 1.0]),
        };
        let directions = |source| Keys { source, ..keys() };
        Some(match self {
            KeyMode::Off => return None,
            KeyMode::PerDraw => directions(KeySource::LightInView),
            KeyMode::PerPixel => directions(KeySource::ViewInWorldPerPixel),
            KeyMode::Time => Keys {
                axis: Some(time),
                ..default()
            },
            KeyMode::PerDrawTime => Keys {
                axis: Some(time),
                ..directions(KeySource::LightInView)
            },
            KeyMode::Depth => Keys {
                axis: Some(depth),
                ..default()
            },
            KeyMode::PerPixelDepth => Keys {
                axis: Some(depth),
                ..directions(KeySource::ViewInWorldPerPixel)
            },
        })
    }
}

/// Axis keys at `at`, the second one changing the first layer's colour and cut-off.
fn axis_keys(at: &[f64]) -> Vec<AxisKey> {
    at.iter()
        .enumerate()
        .map(|(m, &at)| AxisKey {
            at,
            layers: if m == 0 {
                vec![]
            } else {
                vec![LayerKey {
                    cut_off: Some(2.4),
                    color: Some(Rgba::rgb(0.2, 0.5, 0.9)),
                    ..default()
                }]
            },
        })
        .collect()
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
    /// The base colour texture (StandardMaterial's), and on the BADF's first diffuse layer a
    /// colour ramp (256×4, linear, on X-Toon's orientation axis): a layer texture read per
    /// fragment at u.
    BaseColorRamp,
    /// The base colour texture, and on the BADF's first diffuse layer a MatCap (128×128,
    /// linear).
    BaseColorMatCap,
}

impl Textures {
    pub fn label(self) -> &'static str {
        match self {
            Textures::Off => "",
            Textures::BaseColor => " + base colour texture",
            Textures::BaseColorNormalMap => " + base colour texture + normal map",
            Textures::BaseColorRamp => " + base colour texture + ramp layer",
            Textures::BaseColorMatCap => " + base colour texture + MatCap layer",
        }
    }
}

/// Whether a BADF row's spheres have tangents and its layers are warped (`model::Warp`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WarpMode {
    /// No tangents, no warp.
    Off,
    /// The spheres have tangents (the vertex stream the warp needs), the layers no warp: the
    /// warped row's baseline.
    Tangents,
    /// Tangents, and the specular layers warped: a square, split, turned highlight, every
    /// step of the warp in use.
    Warped,
}

impl WarpMode {
    pub fn label(self) -> &'static str {
        match self {
            WarpMode::Off => "",
            WarpMode::Tangents => " + tangents",
            WarpMode::Warped => " + tangents + warped highlights",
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
        /// Tangents and warped layers.
        warp: WarpMode,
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
    /// [`CROWD`] low-poly spheres under the sun, each entity a look of its own.
    Crowd(Crowd),
}

/// How a crowd's entities get their own looks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Crowd {
    /// `StandardMaterial`, one material for all (the baseline: one batch).
    Standard,
    /// The 4-layer BADF with each entity's overrides baked into a material of its own
    /// ([`CROWD`] materials: a bind group and a draw each).
    Materials,
    /// One 4-layer BADF material and a `BadfLayerOverrides` per entity (one batch).
    Overrides,
}

/// Entity `i`'s overrides in a crowd: a tint and a shift of every layer, different for each.
pub fn crowd_override(i: u32) -> LayerOverride {
    let t = i as f64;
    LayerOverride {
        color: bevy::math::DVec3::new(0.5 + 0.5 * t.sin(), 0.5 + 0.5 * (0.7 * t).cos(), 1.0),
        alpha: 1.0,
        offset: 0.1 * (i % 5) as f64,
    }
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
            Variant::Crowd(Crowd::Standard) => format!("StandardMaterial x{CROWD} entities"),
            Variant::Crowd(Crowd::Materials) => {
                format!("BADF 4 layers x{CROWD} entities: {CROWD} materials")
            }
            Variant::Crowd(Crowd::Overrides) => {
                format!("BADF 4 layers x{CROWD} entities: one material + {CROWD} overrides")
            }
            Variant::Badf {
                layers,
                shape,
                radius,
                keys,
                lights,
                textured,
                warp,
            } => format!(
                "BADF {layers} layer{}{}{}{}{}{}{}",
                if *layers == 1 { "" } else { "s" },
                if *shape { " + shape" } else { "" },
                radius.map_or(String::new(), |r| format!(" (radius {r})")),
                keys.label(),
                lights.label(),
                textured.label(),
                warp.label()
            ),
        }
    }
}

impl Variant {
    /// Whether the row is a baseline (`StandardMaterial`), whose time the BADF rows after it
    /// are divided by; baselines are measured whatever `--only` names.
    pub fn is_baseline(&self) -> bool {
        matches!(
            self,
            Variant::Standard(_)
                | Variant::StandardTextured(_)
                | Variant::StandardUnlit
                | Variant::Hdr { badf: false, .. }
                | Variant::Crowd(Crowd::Standard)
        )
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
        warp: WarpMode::Off,
    };
    let mut v = vec![Variant::Standard(Lights::Sun), Variant::StandardUnlit];
    for layers in [1, 2, 4, 8, 16] {
        v.push(badf(layers, false, KeyMode::Off, Lights::Sun));
    }
    v.push(badf(4, true, KeyMode::Off, Lights::Sun));
    v.push(badf(4, false, KeyMode::PerDraw, Lights::Sun));
    v.push(badf(4, false, KeyMode::PerPixel, Lights::Sun));
    v.push(badf(4, true, KeyMode::PerDraw, Lights::Sun));
    // Scalar key axes, each after the same look without it: per draw (the target: ≤ 1.15×)
    // and per pixel.
    for keys in [
        KeyMode::Time,
        KeyMode::PerDrawTime,
        KeyMode::Depth,
        KeyMode::PerPixelDepth,
    ] {
        v.push(badf(4, false, keys, Lights::Sun));
    }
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
            warp: WarpMode::Off,
        });
    }
    // A warped highlight against the same look on the same spheres (with tangents).
    for warp in [WarpMode::Tangents, WarpMode::Warped] {
        v.push(Variant::Badf {
            layers: 4,
            shape: false,
            radius: None,
            keys: KeyMode::Off,
            lights: Lights::Sun,
            textured: Textures::Off,
            warp,
        });
    }
    // Textures: the same textures for both; a ramp and a MatCap layer on the base colour
    // texture's BADF, against the same baseline.
    let textured_badf = |textured| Variant::Badf {
        layers: 4,
        shape: false,
        radius: None,
        keys: KeyMode::Off,
        lights: Lights::Sun,
        textured,
        warp: WarpMode::Off,
    };
    v.push(Variant::StandardTextured(Textures::BaseColor));
    for textured in [
        Textures::BaseColor,
        Textures::BaseColorRamp,
        Textures::BaseColorMatCap,
    ] {
        v.push(textured_badf(textured));
    }
    v.push(Variant::StandardTextured(Textures::BaseColorNormalMap));
    v.push(textured_badf(Textures::BaseColorNormalMap));
    for lights in [
        Lights::SunShadows,
        Lights::SunShadowsPoints(LightCombine::Sum),
    ] {
        v.push(Variant::Standard(lights));
        v.push(badf(4, false, KeyMode::Off, lights));
    }
    // The per-light layer's other combinations, against the same baseline (the row above).
    for combine in [LightCombine::Max, LightCombine::Dominant] {
        v.push(badf(
            4,
            false,
            KeyMode::Off,
            Lights::SunShadowsPoints(combine),
        ));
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
    // A crowd: per-entity looks as overrides of one material, against a material each.
    for crowd in [Crowd::Standard, Crowd::Materials, Crowd::Overrides] {
        v.push(Variant::Crowd(crowd));
    }
    v
}

/// The camera's tonemapper and whether it is HDR.
pub fn camera_of(variant: Variant) -> (Tonemapping, bool) {
    match variant {
        Variant::Hdr { tonemapping, .. } => (tonemapping, true),
        _ => (Tonemapping::None, false),
    }
}

/// `n` layers cycling through the shading types and blends (a realistic mix); with scene
/// lights the first two are bound to the sun and, with point lights, the last is applied per
/// light.
pub fn badf(n: usize, shape: bool, lights: Lights) -> Badf {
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
                Lights::SunShadowsPoints(combine) if i + 1 == n => {
                    let mut layer = layer.lit_by(LightSource::AllLights);
                    layer.scene.shadows = false;
                    layer.scene.combine = combine;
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

pub fn keys() -> Keys {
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

/// The warp of the warped row's specular layers: every step in use (a turned, split, squared,
/// stretched highlight moved off centre).
pub fn bench_warp() -> Warp {
    Warp {
        translation: bevy::math::DVec2::new(0.1, -0.05),
        rotation: 0.4,
        split: bevy::math::DVec2::new(0.15, 0.0),
        scale: bevy::math::DVec2::new(1.5, 0.6),
        squareness: 0.7,
    }
}
