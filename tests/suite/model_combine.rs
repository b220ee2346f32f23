//! How a per-light layer's lights combine (`LightCombine`) and the illuminance limit
//! (`SceneLight::max_intensity`) in the f64 reference and the f32 preparation.

use bevy::math::DVec3;
use bevy_badf::material::prepare;
use bevy_badf::model::*;

/// `LightCombine` on hand-made lights: no light leaves C, one light gives C_j in every mode;
/// Sum adds the changes (clamped), Max takes per channel the change of largest magnitude (the
/// larger of two equal ones, in any order), Dominant the C_j of largest E (the first of equal
/// ones); and the order of the lights does not matter except for Dominant's exact ties.
#[test]
fn lights_combine_by_sum_max_or_the_dominant_one() {
    let c = [0.5, 0.5, 0.5, 1.0];
    let a = ([0.7, 0.4, 0.5, 1.0], 100.0);
    let b = ([0.6, 0.2, 0.9, 0.8], 300.0);
    for mode in LightCombine::ALL {
        assert_eq!(mode.combine(c, []), c, "{mode:?}: no light");
        assert_eq!(mode.combine(c, [a]), a.0, "{mode:?}: one light");
        let ab = mode.combine(c, [a, b]);
        let ba = mode.combine(c, [b, a]);
        for k in 0..4 {
            assert!((ab[k] - ba[k]).abs() < 1e-15, "{mode:?}: order");
        }
    }
    let sum = LightCombine::Sum.combine(c, [a, b]);
    let want = [0.8, 0.1, 0.9, 0.8];
    for k in 0..4 {
        assert!((sum[k] - want[k]).abs() < 1e-12, "Sum {sum:?}");
    }
    assert_eq!(
        LightCombine::Sum.combine(c, [([1.0; 4], 1.0), ([1.0; 4], 1.0)]),
        [1.0; 4],
        "Sum clamps"
    );
    // Max: R +0.2 (a) over +0.1 (b); G −0.3 (b) over −0.1 (a); B +0.4 (b); A −0.2 (b).
    assert_eq!(LightCombine::Max.combine(c, [a, b]), [0.7, 0.2, 0.9, 0.8]);
    // Equal magnitudes of opposite sign: the brightening one, whatever the order.
    let up = ([0.6, 0.5, 0.5, 1.0], 1.0);
    let down = ([0.4, 0.5, 0.5, 1.0], 1.0);
    assert_eq!(LightCombine::Max.combine(c, [up, down])[0], 0.6);
    assert_eq!(LightCombine::Max.combine(c, [down, up])[0], 0.6);
    assert_eq!(LightCombine::Dominant.combine(c, [a, b]), b.0);
    assert_eq!(LightCombine::Dominant.combine(c, [b, a]), b.0);
    let tie = (b.0, a.1);
    assert_eq!(
        LightCombine::Dominant.combine(c, [a, tie]),
        a.0,
        "first of equals"
    );
}

/// `max_intensity` caps the illuminance a layer takes from a light before k = E / E_ref: the
/// sun at 10 000 lux gives k = 1 without a cap and 0.25 with 2 500 lux; a cap above the light's
/// E changes nothing; without `intensity` the cap is not used (k = 1 in range). The f32
/// preparation carries it (`shape.z`, f32::MAX without a cap).
#[test]
fn the_illuminance_limit_caps_k_before_the_reference() {
    let sun = ModelLight {
        kind: LightKind::Directional {
            direction_to_light: DVec3::Z,
        },
        color: [1.0; 3],
        intensity: 10_000.0,
    };
    let s = sun.sample(DVec3::ZERO, 1.0).unwrap();
    let mut scene = SceneLight::from(LightSource::Sun);
    assert_eq!(s.factor(&scene, 10_000.0), 1.0);
    scene.max_intensity = Some(2_500.0);
    assert_eq!(s.factor(&scene, 10_000.0), 0.25);
    scene.max_intensity = Some(50_000.0);
    assert_eq!(s.factor(&scene, 10_000.0), 1.0);
    scene.max_intensity = Some(2_500.0);
    scene.intensity = false;
    assert_eq!(s.factor(&scene, 10_000.0), 1.0);

    let mut layer = Layer::new(
        DVec3::Z,
        ShadingType::Diffuse,
        Profile::LAMBERT,
        Rgba::WHITE,
        Blend::Alpha,
    )
    .unwrap()
    .lit_by(LightSource::PointLights);
    let prepared = |l: &Layer| {
        let badf = Badf::new(Rgba::BLACK, vec![l.clone()]).unwrap();
        prepare(&badf, &IlluminationFrame::default()).layers[0]
    };
    assert_eq!(prepared(&layer).shape.z, f32::MAX);
    assert_eq!(prepared(&layer).scene.z >> 8, 0, "Sum");
    layer.scene.max_intensity = Some(1_234.5);
    layer.scene.combine = LightCombine::Dominant;
    assert_eq!(prepared(&layer).shape.z, 1_234.5);
    assert_eq!(prepared(&layer).scene.z >> 8, LightCombine::Dominant as u32);
    // Invalid limits are refused with their path and range.
    for bad in [0.0, -1.0, f64::NAN, 1e13] {
        layer.scene.max_intensity = Some(bad);
        let err = Badf::new(Rgba::BLACK, vec![layer.clone()]).unwrap_err();
        assert_eq!(err.path, "layers[0].scene.max_intensity", "{bad}: {err}");
    }
}
