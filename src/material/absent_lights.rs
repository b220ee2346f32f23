//! One warning when layers are bound to a scene light the scene does not have: the sun (no
//! `DirectionalLight`) or a channel no light carries. Such layers are unlit (ρ = 0), which is
//! a defined look, but usually a mistake (a despawned torch, a channel typed wrong). A light
//! may appear a little after the materials (a glTF scene still loading), so an absence is
//! reported once it has lasted [`ABSENCE_GRACE_SECONDS`] and a few updates; a light that
//! comes back and goes again is reported again.

use bevy::prelude::*;

use super::BadfMaterial;
use crate::lights::{BadfLightWarnings, SceneLightsPresent};
use crate::model::{LightSource, MAX_CHANNELS};

/// How long a bound light must be missing before the warning (s, real time).
pub const ABSENCE_GRACE_SECONDS: f64 = 1.0;

/// How many updates a bound light must be missing before the warning (at least).
const ABSENCE_GRACE_UPDATES: u32 = 3;

/// The sun's slot in [`AbsentLights`]; channel n is `1 + n`.
const SUN: usize = 0;

/// Per bound light (the sun, each channel): since when it has been missing (s, updates) and
/// whether that absence was reported.
#[derive(Default)]
pub struct AbsentLights {
    since: [Option<(f64, u32)>; 1 + MAX_CHANNELS],
    warned: [bool; 1 + MAX_CHANNELS],
}

/// The slot of a bound light's source, `None` for per-light and frame layers (having no point
/// light nearby is normal).
fn slot(source: LightSource) -> Option<usize> {
    match source {
        LightSource::Sun => Some(SUN),
        LightSource::Channel(k) if (k as usize) < MAX_CHANNELS => Some(1 + k as usize),
        _ => None,
    }
}

/// Warns once per absence of a light that some material's layer is bound to (see the module
/// docs), into [`BadfLightWarnings`]. A [`BadfMaterialPlugin`](super::BadfMaterialPlugin) system in `PostUpdate`, after
/// the scene lights are found.
pub fn warn_absent_lights(
    materials: Res<Assets<BadfMaterial>>,
    present: Res<SceneLightsPresent>,
    time: Res<Time<Real>>,
    mut warnings: ResMut<BadfLightWarnings>,
    mut state: Local<AbsentLights>,
) {
    let waiting = state.since.iter().any(Option::is_some);
    if !(waiting || materials.is_changed() || present.is_changed()) {
        return;
    }
    // The first material and layer bound to each light.
    let mut first: [Option<(AssetId<BadfMaterial>, usize)>; 1 + MAX_CHANNELS] = Default::default();
    for (id, material) in materials.iter() {
        for (i, layer) in material.badf.layers.iter().enumerate() {
            if let Some(s) = slot(layer.scene.source) {
                first[s].get_or_insert((id, i));
            }
        }
    }
    let now = time.elapsed_secs_f64();
    for (s, bound) in first.iter().enumerate() {
        let here = if s == SUN {
            present.sun
        } else {
            present.channels[s - 1]
        };
        let Some((id, layer)) = bound.filter(|_| !here) else {
            state.since[s] = None;
            state.warned[s] = false;
            continue;
        };
        let (t0, updates) = state.since[s].get_or_insert((now, 0));
        *updates += 1;
        let (t0, updates) = (*t0, *updates);
        if state.warned[s] || now - t0 < ABSENCE_GRACE_SECONDS || updates < ABSENCE_GRACE_UPDATES {
            continue;
        }
        state.warned[s] = true;
        let (what, source) = if s == SUN {
            ("no DirectionalLight".to_string(), "Sun".to_string())
        } else {
            (
                format!("no light with BadfLightChannel({})", s - 1),
                format!("Channel({})", s - 1),
            )
        };
        warnings.warn(format!(
            "BADF layers are bound to `source: {source}` (first: layer {layer} of material {id}), but the scene has {what}: those layers are unlit until it has one"
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_sun_and_valid_channels_have_slots() {
        assert_eq!(slot(LightSource::Sun), Some(SUN));
        assert_eq!(slot(LightSource::Channel(7)), Some(8));
        assert_eq!(slot(LightSource::Channel(8)), None);
        assert_eq!(slot(LightSource::AllLights), None);
        assert_eq!(slot(LightSource::Frame), None);
    }
}
