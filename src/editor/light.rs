//! A layer's light binding as the editor shows it: the names of the sources, and a bound
//! layer's fixed-direction stand-in under one directional light (what the isocurves of a layer
//! bound to the sun are drawn and dragged with).

use bevy::math::DVec3;

use crate::model::{
    EvalContext, FrameSpace, Layer, LightCombine, LightSource, MAX_CHANNELS, SceneLight,
    ShadingType,
};

/// Every source a layer can be bound to, in the order an editor lists them: the frame, the
/// sun, each channel `0 ..= MAX_CHANNELS − 1`, point, spot and all lights.
pub fn light_sources() -> Vec<LightSource> {
    let channels = (0..MAX_CHANNELS as u8).map(LightSource::Channel);
    [LightSource::Frame, LightSource::Sun]
        .into_iter()
        .chain(channels)
        .chain([
            LightSource::PointLights,
            LightSource::SpotLights,
            LightSource::AllLights,
        ])
        .collect()
}

/// The source in words, as the editor's panels and status line name it: `Frame`, `Sun`,
/// `Channel 3`, `Point lights`, `Spot lights`, `All lights`.
pub fn source_name(source: LightSource) -> String {
    match source {
        LightSource::Frame => "Frame".into(),
        LightSource::Sun => "Sun".into(),
        LightSource::Channel(n) => format!("Channel {n}"),
        LightSource::PointLights => "Point lights".into(),
        LightSource::SpotLights => "Spot lights".into(),
        LightSource::AllLights => "All lights".into(),
    }
}

/// A binding in words: its source and, for a scene light, which of tint, intensity and
/// shadows it leaves off, a per-light layer's combination other than `Sum` and the
/// illuminance limit (`Sun`, `Channel 2 (no tint, no shadows)`,
/// `Point lights (Max, ≤ 5000 lux)`).
pub fn binding_name(binding: &SceneLight) -> String {
    let name = source_name(binding.source);
    if !binding.source.is_scene() {
        return name;
    }
    let mut notes: Vec<String> = [
        (binding.tint, "no tint"),
        (binding.intensity, "no intensity"),
        (binding.shadows, "no shadows"),
    ]
    .into_iter()
    .filter(|(on, _)| !on)
    .map(|(_, what)| what.to_string())
    .collect();
    if binding.source.per_light() && binding.combine != LightCombine::Sum {
        notes.push(binding.combine.name().to_string());
    }
    if let (true, Some(e)) = (binding.intensity, binding.max_intensity) {
        notes.push(format!("≤ {e} lux"));
    }
    if notes.is_empty() {
        name
    } else {
        format!("{name} ({})", notes.join(", "))
    }
}

/// `layer` with a fixed direction (source [`LightSource::Frame`]) whose parametrization u is
/// the bound layer's under a directional light towards `to_light` (world space, any length):
/// the light expressed in the illumination frame of `ctx` (in view space for a screen layer).
/// Shadows, intensity and tint are left out, so its isocurves are those of the unshadowed u:
/// an editor draws and drags the isocurves of a layer bound to the sun with it.
pub fn fixed_light_equivalent(layer: &Layer, to_light: DVec3, ctx: &EvalContext) -> Layer {
    let l = to_light.normalize_or(DVec3::Z);
    let view_from_world = ctx.world_from_view.normalize().inverse();
    let light = match (layer.shading, ctx.frame.space) {
        (ShadingType::Screen, _) => view_from_world * l,
        (_, FrameSpace::World) => ctx.frame.rotation.normalize().inverse() * l,
        (_, FrameSpace::View) => ctx.frame.rotation.normalize().inverse() * view_from_world * l,
    };
    Layer {
        light,
        scene: SceneLight::default(),
        ..layer.clone()
    }
}
