//! The render world's part of the scene lights: the sun's and each channel light's index in
//! the view's light arrays — Bevy's directional lights (`GpuLights::directional_lights`), or its
//! clustered lights for a point or spot light (`GlobalClusterableObjectMeta::entity_to_index`,
//! rebuilt by Bevy's `prepare_lights` every frame) — written into row 0 of the scene table once
//! a frame, so the shader reads that light directly instead of searching Bevy's arrays for a
//! direction or a position: two lights pointing the same way, or at the same place, are told
//! apart, and the lookup does not depend on the clusters.

use bevy::camera::visibility::RenderLayers;
use bevy::math::Vec4;
use bevy::pbr::{
    ExtractedClusterConfig, ExtractedDirectionalLight, ExtractedPointLight,
    GlobalClusterableObjectMeta, MAX_DIRECTIONAL_LIGHTS,
};
use bevy::prelude::*;
use bevy::render::sync_world::MainEntity;
use bevy::render::view::ExtractedView;

use super::scene::{
    BY_DIRECTION, CHANNEL_INDEX_TEXEL, LIGHT_INDEX_TEXELS, NO_LIGHT_INDEX, SUN_INDEX_TEXEL,
    SceneLightEntities,
};
use crate::model::MAX_CHANNELS;
use crate::scene_table::SceneLightTexels;

/// A directional light as Bevy's `prepare_lights` orders them: its sort key (volumetric,
/// shadow maps enabled, render-world entity) and its render layers.
pub(crate) struct DirectionalOrder<'a> {
    /// The main-world entity.
    pub main: Entity,
    /// Bevy's sort key.
    pub key: (bool, bool, Entity),
    /// The light's render layers.
    pub layers: &'a RenderLayers,
}

/// Light `main`'s index in Bevy's directional-light array, the same in every view of `views`
/// (their render layers): Bevy sorts the lights by `key` and gives each view those whose layers
/// intersect the view's, the first [`MAX_DIRECTIONAL_LIGHTS`] of them (bevy_pbr 0.19.1
/// `prepare_lights`, held by `tests/suite/bevy_copies.rs`). [`NO_LIGHT_INDEX`] where no view
/// has it; [`BY_DIRECTION`] where views disagree (the shader then finds it by its direction).
/// `lights` is sorted by `key`.
pub(crate) fn directional_index(
    lights: &[DirectionalOrder],
    views: &[&RenderLayers],
    main: Entity,
) -> f32 {
    let in_view = |view: &RenderLayers| {
        lights
            .iter()
            .filter(|l| l.layers.intersects(view))
            .take(MAX_DIRECTIONAL_LIGHTS)
            .position(|l| l.main == main)
    };
    let mut found = views.iter().map(|v| in_view(v));
    let Some(first) = found.next() else {
        return BY_DIRECTION;
    };
    if found.any(|i| i != first) {
        return BY_DIRECTION;
    }
    first.map_or(NO_LIGHT_INDEX, |i| i as f32)
}

/// The index texels for `lights`: channel k's light's index (component k % 4 of texel k / 4),
/// then the sun's (x of the last texel), each from `directional` for a directional light or
/// `clustered` for a point or spot light ([`NO_LIGHT_INDEX`]: no light, or Bevy has not
/// prepared it).
pub(crate) fn light_index_texels(
    lights: &SceneLightEntities,
    directional: impl Fn(Entity) -> Option<f32>,
    clustered: impl Fn(Entity) -> Option<usize>,
) -> [Vec4; LIGHT_INDEX_TEXELS] {
    let index = |e: Entity| {
        directional(e)
            .or_else(|| clustered(e).map(|i| i as f32))
            .unwrap_or(NO_LIGHT_INDEX)
    };
    let mut out = [Vec4::splat(NO_LIGHT_INDEX); LIGHT_INDEX_TEXELS];
    for k in 0..MAX_CHANNELS {
        if let Some(e) = lights.channels[k] {
            out[k / 4][k % 4] = index(e);
        }
    }
    if let Some(e) = lights.sun {
        out[SUN_INDEX_TEXEL - CHANNEL_INDEX_TEXEL].x = index(e);
    }
    out
}

/// Writes the sun's and the channel lights' indices into the render world's
/// [`SceneLightTexels`] (marked changed only when they changed, so the scene table's writer
/// uploads them), in `RenderSystems::PrepareResources`, after Bevy's light preparation and
/// before the table is written.
#[allow(clippy::type_complexity)]
pub(super) fn resolve_light_indices(
    entities: Option<Res<SceneLightEntities>>,
    directional: Query<(
        Entity,
        &MainEntity,
        &ExtractedDirectionalLight,
        &RenderLayers,
    )>,
    clustered: Query<(Entity, &MainEntity), With<ExtractedPointLight>>,
    views: Query<
        Option<&RenderLayers>,
        (
            With<ExtractedView>,
            With<ExtractedClusterConfig>,
            With<Camera3d>,
        ),
    >,
    meta: Option<Res<GlobalClusterableObjectMeta>>,
    texels: Option<ResMut<SceneLightTexels>>,
) {
    let (Some(entities), Some(meta), Some(mut texels)) = (entities, meta, texels) else {
        return;
    };
    let mut order: Vec<_> = directional
        .iter()
        .map(|(render, main, light, layers)| DirectionalOrder {
            main: main.id(),
            key: (light.volumetric, light.shadow_maps_enabled, render),
            layers,
        })
        .collect();
    order.sort_by_key(|l| l.key);
    let default_layers = RenderLayers::default();
    let view_layers: Vec<&RenderLayers> =
        views.iter().map(|l| l.unwrap_or(&default_layers)).collect();
    let want = light_index_texels(
        &entities,
        |main| {
            order
                .iter()
                .any(|l| l.main == main)
                .then(|| directional_index(&order, &view_layers, main))
        },
        |main| {
            let (render, _) = clustered.iter().find(|(_, m)| m.id() == main)?;
            meta.entity_to_index.get(&render).copied()
        },
    );
    let end = CHANNEL_INDEX_TEXEL + LIGHT_INDEX_TEXELS;
    if texels.0.get(CHANNEL_INDEX_TEXEL..end) == Some(&want[..]) {
        return;
    }
    if texels.0.len() < end {
        texels.0.resize(end, Vec4::ZERO);
    }
    texels.0[CHANNEL_INDEX_TEXEL..end].copy_from_slice(&want);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entity(i: u32) -> Entity {
        Entity::from_raw_u32(i).unwrap()
    }

    #[test]
    fn each_light_gets_its_index_four_a_texel_then_the_sun() {
        let mut lights = SceneLightEntities::default();
        lights.channels[1] = Some(entity(7));
        lights.channels[6] = Some(entity(9));
        lights.channels[7] = Some(entity(11));
        lights.sun = Some(entity(5));
        let texels = light_index_texels(
            &lights,
            |e| match e.index_u32() {
                5 => Some(1.0),
                9 => Some(BY_DIRECTION),
                _ => None,
            },
            |e| (e.index_u32() == 7).then_some(3),
        );
        assert_eq!(texels[0], Vec4::new(-1.0, 3.0, -1.0, -1.0));
        assert_eq!(texels[1], Vec4::new(-1.0, -1.0, BY_DIRECTION, -1.0));
        assert_eq!(texels[2], Vec4::new(1.0, -1.0, -1.0, -1.0));
    }

    #[test]
    fn a_directional_index_is_its_place_among_the_lights_a_view_sees() {
        let all = RenderLayers::default();
        let one = RenderLayers::layer(1);
        let both = RenderLayers::from_layers(&[0, 1]);
        let light = |main, layers| DirectionalOrder {
            main: entity(main),
            key: (false, false, entity(main)),
            layers,
        };
        let lights = [light(1, &all), light(2, &one), light(3, &both)];
        // Every view sees the same lights: their sorted place.
        assert_eq!(directional_index(&lights, &[&all, &all], entity(3)), 1.0);
        assert_eq!(directional_index(&lights, &[&one], entity(3)), 1.0);
        assert_eq!(directional_index(&lights, &[&both], entity(3)), 2.0);
        // A light no view sees.
        assert_eq!(
            directional_index(&lights, &[&all], entity(2)),
            NO_LIGHT_INDEX
        );
        // Views that see it at different places, or one that does not see it.
        assert_eq!(
            directional_index(&lights, &[&all, &both], entity(3)),
            BY_DIRECTION
        );
        assert_eq!(
            directional_index(&lights, &[&all, &one], entity(1)),
            BY_DIRECTION
        );
        // No view: by direction (harmless: nothing draws).
        assert_eq!(directional_index(&lights, &[], entity(1)), BY_DIRECTION);
    }

    #[test]
    fn beyond_bevys_directional_limit_a_light_has_no_index() {
        let all = RenderLayers::default();
        let lights: Vec<_> = (0..MAX_DIRECTIONAL_LIGHTS as u32 + 1)
            .map(|i| DirectionalOrder {
                main: entity(i + 1),
                key: (false, false, entity(i + 1)),
                layers: &all,
            })
            .collect();
        let last = entity(MAX_DIRECTIONAL_LIGHTS as u32 + 1);
        assert_eq!(directional_index(&lights, &[&all], last), NO_LIGHT_INDEX);
        let before = entity(MAX_DIRECTIONAL_LIGHTS as u32);
        assert_eq!(
            directional_index(&lights, &[&all], before),
            (MAX_DIRECTIONAL_LIGHTS - 1) as f32
        );
    }
}
