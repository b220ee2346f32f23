//! Scene lights: a layer's light l can be one of the scene's lights — the sun, a light the app
//! tags with a channel, or every point or spot light at the shading point — instead of a fixed
//! direction in the illumination frame. The paper gives each layer "a directional light
//! source" placed in the frame; in a game those sources are the scene's lights.
//!
//! How a bound light enters Eqs. 2–5: see [`SceneLight`] and `docs/lights.md`.

use core::f64::consts::PI;

use bevy::math::DVec3;
use bevy::reflect::Reflect;
use serde::{Deserialize, Serialize};

use super::color::linear_to_srgb;
use super::combine::LightCombine;
use super::error::{BadfError, Range, Unit, check};

/// How many light channels an app can tag lights with (`BadfLightChannel(0 ..= 7)`).
pub const MAX_CHANNELS: usize = 8;

/// `DirectionalLight::default()`'s illuminance in Bevy 0.19 (lux): the default
/// [`LitPoint::reference_illuminance`], so the default lights give the authored look.
pub const DEFAULT_REFERENCE_ILLUMINANCE: f64 = 10_000.0;

/// Where a layer's light direction l comes from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Reflect, Serialize, Deserialize)]
pub enum LightSource {
    /// A fixed direction in the illumination frame, [`Layer::light`](super::Layer::light)
    /// (the paper's layers; the default).
    #[default]
    Frame,
    /// The scene's main directional light: the one marked `BadfSun`, else the brightest.
    Sun,
    /// The light (directional, point or spot) tagged `BadfLightChannel(n)`, n < [`MAX_CHANNELS`].
    Channel(u8),
    /// Every point light at the shading point, one application each.
    PointLights,
    /// Every spot light at the shading point, one application each.
    SpotLights,
    /// Every point and spot light at the shading point, one application each.
    AllLights,
}

impl LightSource {
    /// One of each kind, in code order (`Channel(0)` stands for every channel).
    pub const ALL: [LightSource; 6] = [
        Self::Frame,
        Self::Sun,
        Self::Channel(0),
        Self::PointLights,
        Self::SpotLights,
        Self::AllLights,
    ];

    /// The shader's code of the kind (the channel travels separately).
    pub const fn code(self) -> u32 {
        match self {
            Self::Frame => 0,
            Self::Sun => 1,
            Self::Channel(_) => 2,
            Self::PointLights => 3,
            Self::SpotLights => 4,
            Self::AllLights => 5,
        }
    }

    /// Whether the layer is applied once per point or spot light.
    pub fn per_light(self) -> bool {
        matches!(self, Self::PointLights | Self::SpotLights | Self::AllLights)
    }

    /// Whether the light comes from the scene (not the illumination frame).
    pub fn is_scene(self) -> bool {
        self != Self::Frame
    }
}

/// A layer's light: where it comes from and how the layer responds to a scene light. For
/// [`LightSource::Frame`] only `source` matters.
///
/// How a bound light enters Eqs. 2–5 at a shading point (see `docs/lights.md`):
/// * **Direction.** l is the unit direction from the point towards the light (the light's
///   direction for a directional light), in world space; u = angle(d, l) as in Eq. 4.
/// * **Shadow.** A shadowed point faces away from that light: u is moved towards π by
///   1 − V, `u' = u + (1 − V)(π − u)`, before the shape warp; a cartoon band stays a hard step
///   in shadow, and a penumbra moves it smoothly.
/// * **Intensity.** α is scaled by `k = clamp(min(E, E_max) / E_ref, 0, 1)`, E the
///   illuminance the light gives the point (lux: Bevy's intensity with its own distance and
///   cone falloff), E_max the layer's [`SceneLight::max_intensity`] (none by default), E_ref
///   the [`LitPoint::reference_illuminance`] (by default `DirectionalLight::default()`'s
///   10 000 lux). Without intensity, k is 1 where the light holds the point and 0 elsewhere.
/// * **Tint.** The layer's colour (display-referred) is multiplied by the light's colour
///   (linear, its brightest channel 1) encoded as sRGB.
///
/// Per-light layers ([`LightSource::PointLights`], …) are repeated for every light of their
/// kind that holds the point, and the results combined as [`SceneLight::combine`] says; with
/// C the colour below the layer and C_j what the layer gives over C lit by light j alone, the
/// default [`LightCombine::Sum`] gives `C' = clamp(C + Σ_j (C_j − C), 0, 1)` — one light gives
/// the layer as usual, no light leaves C as it is, and the order of the lights (Bevy's
/// clusters do not fix one) does not matter.
#[derive(Clone, Copy, Debug, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SceneLight {
    /// Where l comes from.
    pub source: LightSource,
    /// Multiply the layer's colour by the light's colour.
    pub tint: bool,
    /// Scale α by the light's illuminance over the reference (and its falloff).
    pub intensity: bool,
    /// Receive the light's shadows (if it casts them).
    pub shadows: bool,
    /// How the lights of a per-light layer combine (ignored for the frame, the sun and a
    /// channel, which are one light).
    pub combine: LightCombine,
    /// With `intensity`: the largest illuminance E the layer takes from one light (lux,
    /// `(0, 1e12]`), so `k = clamp(min(E, max) / E_ref, 0, 1)`: a light close to the surface
    /// gives at most `max / E_ref` of the band. `None` (the default): no limit, k reaches 1 at
    /// E_ref.
    pub max_intensity: Option<f64>,
}

/// The largest [`SceneLight::max_intensity`] (lux): far above any light Bevy's examples use
/// (direct sunlight is about 1e5 lux), and finite in f32.
pub const MAX_ILLUMINANCE: f64 = 1e12;

impl Default for SceneLight {
    fn default() -> Self {
        Self::from(LightSource::Frame)
    }
}

impl From<LightSource> for SceneLight {
    /// `source` with tint, intensity and shadows on.
    fn from(source: LightSource) -> Self {
        Self {
            source,
            tint: true,
            intensity: true,
            shadows: true,
            combine: LightCombine::Sum,
            max_intensity: None,
        }
    }
}

impl SceneLight {
    /// Checks the channel (`0 ..= MAX_CHANNELS − 1`; path `source`) and the largest
    /// illuminance (`(0, MAX_ILLUMINANCE]` lux; path `max_intensity`).
    pub fn validate(&self) -> Result<(), BadfError> {
        if let LightSource::Channel(n) = self.source {
            let max = (MAX_CHANNELS - 1) as f64;
            check("source", f64::from(n), Range::new(0.0, max, Unit::Count))?;
        }
        if let Some(e) = self.max_intensity {
            let range = Range::open_min(0.0, MAX_ILLUMINANCE, Unit::Lux);
            check("max_intensity", e, range)?;
        }
        Ok(())
    }

    /// The illuminance the layer takes from a light giving `e` lux: `e`, at most
    /// [`SceneLight::max_intensity`].
    pub fn limited(&self, e: f64) -> f64 {
        self.max_intensity.map_or(e, |m| e.min(m))
    }
}

/// One light as one shading point receives it: what the reference evaluates a bound layer
/// with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSample {
    /// Unit direction from the point towards the light, world space.
    pub direction: DVec3,
    /// The light's colour, linear RGB scaled so its brightest channel is 1.
    pub color: [f64; 3],
    /// The illuminance the light gives the point, lux (0 outside its range or cone).
    pub illuminance: f64,
    /// Whether the light holds the point: inside its range, and for a spot light inside its
    /// outer cone too (always, for a directional light).
    pub in_range: bool,
    /// Shadow visibility V ∈ [0, 1] (1: lit).
    pub visibility: f64,
}

/// The scene lights one shading point receives, for [`Badf::eval_lit`](super::Badf::eval_lit).
#[derive(Clone, Debug, PartialEq)]
pub struct LitPoint {
    /// The sun, if the scene has one.
    pub sun: Option<LightSample>,
    /// The light of each channel, if one is tagged with it.
    pub channels: [Option<LightSample>; MAX_CHANNELS],
    /// The point lights at the point, in cluster order.
    pub points: Vec<LightSample>,
    /// The spot lights at the point, in cluster order.
    pub spots: Vec<LightSample>,
    /// E_ref (lux): the illuminance that gives α its full value.
    pub reference_illuminance: f64,
}

impl Default for LitPoint {
    fn default() -> Self {
        Self {
            sun: None,
            channels: [None; MAX_CHANNELS],
            points: Vec::new(),
            spots: Vec::new(),
            reference_illuminance: DEFAULT_REFERENCE_ILLUMINANCE,
        }
    }
}

/// A light of the scene as the reference describes it (Bevy's units): what it gives a
/// point is [`ModelLight::sample`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelLight {
    /// The light's kind and placement.
    pub kind: LightKind,
    /// Linear RGB colour (any scale: it is normalised to its brightest channel).
    pub color: [f64; 3],
    /// Illuminance (lux) for a directional light; luminous power (lumens) otherwise.
    pub intensity: f64,
}

/// A light's kind and placement, world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// A directional light; `direction_to_light` points from the scene towards it.
    Directional {
        /// Unit direction towards the light.
        direction_to_light: DVec3,
    },
    /// A point light.
    Point {
        /// Position.
        position: DVec3,
        /// Range (m): the falloff window reaches 0 there.
        range: f64,
    },
    /// A spot light.
    Spot {
        /// Position.
        position: DVec3,
        /// Unit direction the light shines along.
        direction: DVec3,
        /// Range (m).
        range: f64,
        /// Angle (rad) inside which the cone is at full strength.
        inner_angle: f64,
        /// Angle (rad) outside which the cone gives nothing.
        outer_angle: f64,
    },
}

/// Bevy's distance attenuation of a point light: `1/d²` windowed to 0 at the range,
/// `(clamp(1 − (d²/r²)², 0, 1))² / max(d², 1e-4)` (`getDistanceAttenuation` in bevy_pbr).
pub fn distance_attenuation(distance_squared: f64, range: f64) -> f64 {
    let factor = distance_squared / (range * range);
    let smooth = (1.0 - factor * factor).clamp(0.0, 1.0);
    smooth * smooth / distance_squared.max(1e-4)
}

/// Bevy's spot cone falloff for the cosine `cos_angle` between the axis and the direction to
/// the point: `clamp((cos − cos outer) / max(cos inner − cos outer, 1e-4), 0, 1)²`, with the
/// angles clamped as Bevy extracts them (outer below π/2 − 1e-4, inner ≤ outer).
pub fn spot_attenuation(cos_angle: f64, inner_angle: f64, outer_angle: f64) -> f64 {
    let outer = outer_angle.clamp(0.0, PI / 2.0 - 1e-4);
    let inner = inner_angle.clamp(0.0, outer);
    let (cos_outer, cos_inner) = (outer.cos(), inner.cos());
    let scale = 1.0 / (cos_inner - cos_outer).max(1e-4);
    let s = ((cos_angle - cos_outer) * scale).clamp(0.0, 1.0);
    s * s
}

impl ModelLight {
    /// What the light gives the point `at` with shadow visibility `visibility`; `None` when
    /// the light has no direction there (the point is at the light, or a direction is not
    /// finite) or gives nothing (black, or zero intensity).
    pub fn sample(&self, at: DVec3, visibility: f64) -> Option<LightSample> {
        // Bevy multiplies the colour by the intensity before the shader sees either: a black
        // light and a light of zero intensity are the same, no light.
        let brightest = self.color.iter().copied().fold(0.0, f64::max);
        let power = self.intensity * brightest;
        if !(power > 0.0 && power.is_finite()) {
            return None;
        }
        let (direction, illuminance, in_range) = match self.kind {
            LightKind::Directional { direction_to_light } => {
                (direction_to_light.try_normalize()?, power, true)
            }
            LightKind::Point { position, range } => {
                let to_light = position - at;
                let d2 = to_light.length_squared();
                let e = power / (4.0 * PI) * distance_attenuation(d2, range);
                (to_light.try_normalize()?, e, d2 < range * range)
            }
            LightKind::Spot {
                position,
                direction,
                range,
                inner_angle,
                outer_angle,
            } => {
                let to_light = position - at;
                let d2 = to_light.length_squared();
                let l = to_light.try_normalize()?;
                let cone =
                    spot_attenuation(-direction.try_normalize()?.dot(l), inner_angle, outer_angle);
                let e = power / (4.0 * PI) * distance_attenuation(d2, range) * cone;
                // A spot light holds the points inside its range and its outer cone.
                (l, e, d2 < range * range && cone > 0.0)
            }
        };
        Some(LightSample {
            direction,
            color: self.color.map(|c| c / brightest),
            illuminance,
            in_range,
            visibility: visibility.clamp(0.0, 1.0),
        })
    }
}

impl LightSample {
    /// The shadowed parametrization `u + (1 − V)(π − u)` of `u` (rad), or `u` when the layer
    /// ignores shadows.
    pub fn shadowed(&self, u: f64, shadows: bool) -> f64 {
        if shadows {
            u + (1.0 - self.visibility) * (PI - u)
        } else {
            u
        }
    }

    /// The factor k on α for a layer bound as `scene`: `clamp(min(E, max) / E_ref, 0, 1)`
    /// with intensity ([`SceneLight::limited`]), else 1 inside the range; 0 outside it.
    pub fn factor(&self, scene: &SceneLight, reference_illuminance: f64) -> f64 {
        match (scene.intensity, self.in_range) {
            (_, false) => 0.0,
            (true, true) => {
                (scene.limited(self.illuminance) / reference_illuminance.max(1e-30)).clamp(0.0, 1.0)
            }
            (false, true) => 1.0,
        }
    }

    /// The light's colour as the multiplier of a display-referred colour (sRGB-encoded).
    pub fn tint(&self) -> [f64; 3] {
        self.color.map(|c| linear_to_srgb(c.clamp(0.0, 1.0)))
    }
}
