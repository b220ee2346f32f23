//! The scene-lights table: which of Bevy's lights are the sun and the channels' lights — each
//! by its index in the view's light arrays (Bevy's directional lights, or its clustered point
//! and spot lights), found by the render world once a frame (`indices.rs`) — and the reference
//! illuminance.

use bevy::math::Vec4;
use bevy::platform::collections::HashSet;
use bevy::prelude::*;
use bevy::render::extract_resource::ExtractResource;

use super::{BadfLightChannel, BadfLightWarnings, BadfLighting, BadfSun};
use crate::model::MAX_CHANNELS;
use crate::scene_table::SceneLightTexels;

/// The kind of a light in [`SceneLightsUniform`] (`w` of its row).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u32)]
pub enum LightKindCode {
    /// No light.
    None = 0,
    /// A directional light: the row's xyz is its direction towards the light.
    Directional = 1,
    /// A point light: xyz is its position.
    Point = 2,
    /// A spot light: xyz is its position.
    Spot = 3,
}

impl LightKindCode {
    /// Every kind, in code order.
    pub const ALL: [LightKindCode; 4] = [Self::None, Self::Directional, Self::Point, Self::Spot];
}

/// Row 0 of the scene table at `@binding(4)` of every BADF material (read by
/// `scene_lights.wgsl`), as texels ([`SceneLightsUniform::texels`]; [`crate::scene_table`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SceneLightsUniform {
    /// xyz: the sun's unit direction towards it (world); w: [`LightKindCode`] (directional,
    /// or none without a sun).
    pub sun: Vec4,
    /// Per channel: the light's direction towards it (directional) or its position (point,
    /// spot); w: its [`LightKindCode`].
    pub channels: [Vec4; MAX_CHANNELS],
    /// E_ref, lux ([`BadfLighting::reference_illuminance`]).
    pub reference_illuminance: f32,
}

impl SceneLightsUniform {
    /// The row's texels: 0 the sun, 1 ..= 8 the channels, 9 (E_ref, 0, 0, 0), then
    /// [`LIGHT_INDEX_TEXELS`] texels of the lights' indices in the view's arrays (−1 here: the
    /// render world fills them each frame, [`super::indices`]).
    pub fn texels(&self) -> Vec<Vec4> {
        let mut out = vec![self.sun];
        out.extend(self.channels);
        out.push(Vec4::new(self.reference_illuminance, 0.0, 0.0, 0.0));
        out.extend([Vec4::splat(NO_LIGHT_INDEX); LIGHT_INDEX_TEXELS]);
        out
    }
}

/// The texel of row 0 where the channel lights' indices start (after the sun, the channels
/// and E_ref): channel k's light's index is component k % 4 of texel
/// `CHANNEL_INDEX_TEXEL + k / 4` — in Bevy's directional lights for a directional light, in its
/// clustered lights for a point or spot light ([`NO_LIGHT_INDEX`], [`BY_DIRECTION`]).
pub(crate) const CHANNEL_INDEX_TEXEL: usize = MAX_CHANNELS + 2;

/// Texels holding the channel lights' indices (four a texel).
pub(crate) const CHANNEL_INDEX_TEXELS: usize = MAX_CHANNELS.div_ceil(4);

/// The texel whose x is the sun's index in Bevy's directional lights ([`NO_LIGHT_INDEX`],
/// [`BY_DIRECTION`]); after the channels' indices.
pub(crate) const SUN_INDEX_TEXEL: usize = CHANNEL_INDEX_TEXEL + CHANNEL_INDEX_TEXELS;

/// Texels of row 0 holding light indices: the channels', then the sun's.
pub(crate) const LIGHT_INDEX_TEXELS: usize = CHANNEL_INDEX_TEXELS + 1;

/// A light index meaning: none (no such light, or Bevy has not prepared it this frame).
pub(crate) const NO_LIGHT_INDEX: f32 = -1.0;

/// A directional light's index meaning: the views order Bevy's directional lights differently
/// (their `RenderLayers` differ), so the shader finds the light by its direction in the view's
/// array, as the fallback for that rare case.
pub(crate) const BY_DIRECTION: f32 = -2.0;

/// The lights that are the sun and that carry each channel (main-world entities), for the
/// render world to find their indices in the view's light arrays once a frame
/// ([`super::indices`]). Published by [`update_scene_lights`] when it changes.
#[derive(Resource, ExtractResource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct SceneLightEntities {
    /// The sun's directional light.
    pub sun: Option<Entity>,
    /// Channel k's light (directional, point or spot).
    pub channels: [Option<Entity>; MAX_CHANNELS],
}

/// Which scene lights exist this frame (for the warnings about layers bound to absent ones).
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SceneLightsPresent {
    /// A sun.
    pub sun: bool,
    /// A light per channel.
    pub channels: [bool; MAX_CHANNELS],
}

/// What the scene-lights system warned about once.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Warning {
    NotFinite(Entity),
    SharedChannel(Entity),
    BadChannel(Entity),
    BadReference,
}

/// The causes [`update_scene_lights`] has warned about (each once).
#[derive(Default)]
pub(crate) struct Warned(HashSet<Warning>);

fn row(v: Vec3, kind: LightKindCode) -> Vec4 {
    v.extend(kind as u32 as f32)
}

/// A light of `update_scene_lights`'s query for directional lights.
type SunItem<'a> = (Entity, &'a DirectionalLight, &'a GlobalTransform, bool);
/// A light of `update_scene_lights`'s query for tagged lights.
type TaggedItem<'a> = (
    Entity,
    &'a BadfLightChannel,
    &'a GlobalTransform,
    bool,
    bool,
    bool,
);

/// The sun among `suns`: the marked light, else the brightest; the lowest entity on a tie;
/// its entity and direction towards it. A light whose transform is not finite is skipped
/// (`warn`).
fn find_sun<'a>(
    suns: impl Iterator<Item = SunItem<'a>>,
    warn: &mut impl FnMut(Warning, String),
) -> Option<(Entity, Vec3)> {
    let mut best: Option<(bool, f32, Entity, Vec3)> = None;
    for (entity, light, transform, marked) in suns {
        let back = transform.back();
        if !back.is_finite() {
            warn(
                Warning::NotFinite(entity),
                format!(
                    "{entity}: this directional light's transform is not finite; BADF layers bound to it are unlit"
                ),
            );
            continue;
        }
        let better = best.is_none_or(|(m, lux, e, _)| {
            (marked, light.illuminance, std::cmp::Reverse(entity.index()))
                > (m, lux, std::cmp::Reverse(e.index()))
        });
        if better {
            best = Some((marked, light.illuminance, entity, *back));
        }
    }
    best.map(|(_, _, entity, dir)| (entity, dir))
}

/// Each channel's light among `tagged` (the lowest entity where two carry one), into
/// `uniform`, `now` and `carriers`; a channel out of range, a light whose transform is not
/// finite and a second carrier are skipped (`warn`).
fn find_channels<'a>(
    tagged: impl Iterator<Item = TaggedItem<'a>>,
    uniform: &mut SceneLightsUniform,
    now: &mut SceneLightsPresent,
    carriers: &mut SceneLightEntities,
    warn: &mut impl FnMut(Warning, String),
) {
    let mut lights: Vec<_> = tagged.collect();
    lights.sort_by_key(|(e, ..)| *e);
    for (entity, channel, transform, directional, point, spot) in lights {
        let n = channel.0 as usize;
        if n >= MAX_CHANNELS {
            warn(
                Warning::BadChannel(entity),
                format!(
                    "{entity}: BadfLightChannel({n}) is out of range (allowed: 0 ..= {})",
                    MAX_CHANNELS - 1
                ),
            );
            continue;
        }
        let (v, kind) = match (directional, point, spot) {
            (true, ..) => (*transform.back(), LightKindCode::Directional),
            (_, true, _) => (transform.translation(), LightKindCode::Point),
            (.., true) => (transform.translation(), LightKindCode::Spot),
            _ => continue,
        };
        if !v.is_finite() {
            warn(
                Warning::NotFinite(entity),
                format!(
                    "{entity}: this light's transform is not finite; BADF layers bound to it are unlit"
                ),
            );
            continue;
        }
        if now.channels[n] {
            warn(
                Warning::SharedChannel(entity),
                format!(
                    "{entity}: BadfLightChannel({n}) is already carried by another light; the lower entity is used"
                ),
            );
            continue;
        }
        uniform.channels[n] = row(v, kind);
        now.channels[n] = true;
        carriers.channels[n] = Some(entity);
    }
}

/// Finds the sun and the channels' lights and publishes them ([`SceneLightTexels`], which the
/// render world writes into the scene table) when what they are changes; warns once per cause
/// (a light whose transform is not finite, a channel out of range or carried by two lights, an
/// invalid reference illuminance). The [`BadfLightsPlugin`](super::BadfLightsPlugin) system in
/// [`BadfLightSystems::Update`](super::BadfLightSystems) (`PostUpdate`).
#[allow(clippy::type_complexity, clippy::too_many_arguments)]
pub(crate) fn update_scene_lights(
    suns: Query<(Entity, &DirectionalLight, &GlobalTransform, Has<BadfSun>)>,
    tagged: Query<(
        Entity,
        &BadfLightChannel,
        &GlobalTransform,
        Has<DirectionalLight>,
        Has<PointLight>,
        Has<SpotLight>,
    )>,
    lighting: Res<BadfLighting>,
    mut present: ResMut<SceneLightsPresent>,
    mut table: ResMut<SceneLightTexels>,
    mut light_entities: ResMut<SceneLightEntities>,
    mut warnings: ResMut<BadfLightWarnings>,
    mut warned: Local<Warned>,
    mut last_reference: Local<Option<f32>>,
    mut written: Local<Option<SceneLightsUniform>>,
) {
    let mut warn_once = |w: Warning, message: String| {
        if warned.0.insert(w) {
            warnings.warn(message);
        }
    };
    let mut uniform = SceneLightsUniform::default();
    let mut now = SceneLightsPresent::default();
    let mut carriers = SceneLightEntities::default();
    if let Some((entity, dir)) = find_sun(suns.iter(), &mut warn_once) {
        uniform.sun = row(dir, LightKindCode::Directional);
        now.sun = true;
        carriers.sun = Some(entity);
    }
    find_channels(
        tagged.iter(),
        &mut uniform,
        &mut now,
        &mut carriers,
        &mut warn_once,
    );
    light_entities.set_if_neq(carriers);
    let e_ref = lighting.reference_illuminance;
    uniform.reference_illuminance = if e_ref.is_finite() && e_ref > 0.0 {
        *last_reference = Some(e_ref);
        e_ref
    } else {
        warn_once(
            Warning::BadReference,
            format!(
                "BadfLighting::reference_illuminance: {e_ref} is out of range (allowed: > 0 lux); keeping the last valid value"
            ),
        );
        last_reference.unwrap_or(crate::model::DEFAULT_REFERENCE_ILLUMINANCE as f32)
    };
    if *present != now {
        *present = now;
    }
    // The texels are published only when what they hold changed since the last time.
    if *written == Some(uniform) {
        return;
    }
    *written = Some(uniform);
    table.0 = uniform.texels();
}
