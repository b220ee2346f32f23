//! The render world's part of the scene lights: each point or spot channel light's index among
//! Bevy's clustered lights (`GlobalClusterableObjectMeta::entity_to_index`, rebuilt by Bevy's
//! `prepare_lights` every frame), written into row 0 of the scene table once a frame, so the
//! shader reads that light directly instead of searching a cluster for its position: two lights
//! at the same place are told apart, and the lookup does not depend on the clusters.

use bevy::math::Vec4;
use bevy::pbr::{ExtractedPointLight, GlobalClusterableObjectMeta};
use bevy::prelude::*;
use bevy::render::sync_world::MainEntity;

use super::scene::{CHANNEL_INDEX_TEXEL, CHANNEL_INDEX_TEXELS, ChannelLights};
use crate::model::MAX_CHANNELS;
use crate::scene_table::SceneLightTexels;

/// The index texels for `carriers`: channel k's light's index in Bevy's clustered lights, or
/// −1 (no point or spot light carries it, or Bevy has not prepared that light).
pub(crate) fn channel_index_texels(
    carriers: &ChannelLights,
    index_of: impl Fn(Entity) -> Option<usize>,
) -> [Vec4; CHANNEL_INDEX_TEXELS] {
    let mut out = [Vec4::splat(-1.0); CHANNEL_INDEX_TEXELS];
    for k in 0..MAX_CHANNELS {
        if let Some(i) = carriers.0[k].and_then(&index_of) {
            out[k / 4][k % 4] = i as f32;
        }
    }
    out
}

/// Writes the channel lights' indices into the render world's [`SceneLightTexels`] (marked
/// changed only when they changed, so the scene table's writer uploads them), in
/// `RenderSystems::PrepareResources`, after Bevy's light preparation and before the table is
/// written.
pub(super) fn resolve_channel_indices(
    carriers: Option<Res<ChannelLights>>,
    lights: Query<(Entity, &MainEntity), With<ExtractedPointLight>>,
    meta: Option<Res<GlobalClusterableObjectMeta>>,
    texels: Option<ResMut<SceneLightTexels>>,
) {
    let (Some(carriers), Some(meta), Some(mut texels)) = (carriers, meta, texels) else {
        return;
    };
    let want = channel_index_texels(&carriers, |main| {
        let (render, _) = lights.iter().find(|(_, m)| m.id() == main)?;
        meta.entity_to_index.get(&render).copied()
    });
    let end = CHANNEL_INDEX_TEXEL + CHANNEL_INDEX_TEXELS;
    let have = texels.0.get(CHANNEL_INDEX_TEXEL..end);
    if have == Some(&want[..]) {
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

    #[test]
    fn each_channel_gets_its_lights_index_four_a_texel() {
        let a = Entity::from_raw_u32(7).unwrap();
        let b = Entity::from_raw_u32(9).unwrap();
        let mut carriers = ChannelLights::default();
        carriers.0[1] = Some(a);
        carriers.0[6] = Some(b);
        carriers.0[7] = Some(Entity::from_raw_u32(11).unwrap());
        let texels = channel_index_texels(&carriers, |e| match e.index_u32() {
            7 => Some(3),
            9 => Some(0),
            _ => None,
        });
        assert_eq!(texels[0], Vec4::new(-1.0, 3.0, -1.0, -1.0));
        assert_eq!(texels[1], Vec4::new(-1.0, -1.0, 0.0, -1.0));
    }
}
