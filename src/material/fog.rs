//! Distance fog on BADF surfaces, as on `StandardMaterial` ones: Bevy's `DistanceFog` of the
//! camera is applied to the material's output in linear light (`shaders/fog.wgsl`, a mirror of
//! `bevy_pbr::pbr_functions::apply_fog` through Bevy's own `bevy_pbr::fog` formulas), unless
//! the material turns it off ([`BadfMaterial::fog_enabled`](super::BadfMaterial::fog_enabled)).
//! [`fog_reference`] is the same in f64, for the tests.

use bevy::pbr::{DistanceFog, FogFalloff};

/// `color` (linear RGB) seen through `fog` at `distance` (world units, from the camera's
/// position to the shading point), with the directional lights' in-scattering `scattering`
/// (linear RGB; zero when the fog's `directional_light_color` has no alpha): Bevy's four fall-offs
/// in f64, as `bevy_pbr::fog` computes them.
pub fn fog_reference(
    fog: &DistanceFog,
    color: [f64; 3],
    distance: f64,
    scattering: [f64; 3],
) -> [f64; 3] {
    let base = fog.color.to_linear();
    let light = fog.directional_light_color.to_linear();
    let mut fog_rgb = [base.red, base.green, base.blue].map(f64::from);
    if light.alpha > 0.0 {
        let l = [light.red, light.green, light.blue].map(f64::from);
        (0..3).for_each(|k| fog_rgb[k] += scattering[k] * l[k] * f64::from(light.alpha));
    }
    let a = f64::from(base.alpha);
    let mix = |t: f64| core::array::from_fn(|k| color[k] + (fog_rgb[k] - color[k]) * t);
    match fog.falloff {
        FogFalloff::Linear { start, end } => {
            let (start, end) = (f64::from(start), f64::from(end));
            mix(a * (1.0 - ((end - distance) / (end - start)).clamp(0.0, 1.0)))
        }
        FogFalloff::Exponential { density } => {
            mix(a * (1.0 - 1.0 / (distance * f64::from(density)).exp()))
        }
        FogFalloff::ExponentialSquared { density } => {
            let d = distance * f64::from(density);
            mix(a * (1.0 - 1.0 / (d * d).exp()))
        }
        FogFalloff::Atmospheric {
            extinction,
            inscattering,
        } => {
            let (be, bi) = (extinction.to_array(), inscattering.to_array());
            core::array::from_fn(|k| {
                let ext = 1.0 - 1.0 / (distance * f64::from(be[k])).exp();
                let ins = 1.0 - 1.0 / (distance * f64::from(bi[k])).exp();
                color[k] * (1.0 - ext * a) + fog_rgb[k] * ins * a
            })
        }
    }
}
