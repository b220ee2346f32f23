//! The layered composite (Eq. 2), the parametrizations (Eq. 4), the illumination frame, and
//! the f32 preparation against the f64 reference.

use core::f64::consts::PI;

use bevy::math::{DQuat, DVec3, Quat};
use bevy_badf::headless::random::EdgeBiased;
use bevy_badf::material::{eval_prepared, eval_prepared_with_curvature, prepare};
use bevy_badf::model::*;

/// Random BADFs for the f32-against-f64 tests: 1 to 6 edge-biased layers, about half with
/// shape features, about one in four bound to a scene light (without a scene: a sun or
/// channel layer unlit, a per-light layer applied for no light).
fn random_badf(rng: &mut EdgeBiased) -> Badf {
    let layers = 1 + rng.pick(6);
    let mut badf = rng.shaped_badf(layers);
    for layer in &mut badf.layers {
        if rng.unit() < 0.25 {
            let source = LightSource::ALL[1 + rng.pick(LightSource::ALL.len() - 1)];
            *layer = layer.clone().lit_by(source);
        }
    }
    badf.validate().expect("generated BADFs are valid");
    badf
}

fn one_layer(shading: ShadingType, light: DVec3, profile: Profile, blend: Blend) -> Badf {
    Badf::new(
        Rgba::new(0.2, 0.4, 0.6, 0.5),
        vec![Layer::new(light, shading, profile, Rgba::rgb(0.5, 0.25, 1.0), blend).unwrap()],
    )
    .unwrap()
}

#[test]
fn empty_badf_is_its_background() {
    let badf = Badf::new(Rgba::new(0.1, 0.2, 0.3, 0.4), vec![]).unwrap();
    let c = badf.eval(DVec3::Z, DVec3::Z, &EvalContext::default());
    assert_eq!(c, [0.1, 0.2, 0.3, 0.4]);
}

#[test]
fn blends_follow_eq_2() {
    // n = l: ρ = 1 for Lambert.
    let ctx = EvalContext::default();
    let c = |b| {
        one_layer(ShadingType::Diffuse, DVec3::Z, Profile::LAMBERT, b).eval(
            DVec3::Z,
            DVec3::Z,
            &ctx,
        )
    };
    let close = |a: [f64; 4], b: [f64; 4]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
    assert!(close(c(Blend::Add), [0.7, 0.65, 1.0, 0.5]));
    assert!(close(c(Blend::Subtract), [0.0, 0.15, 0.0, 0.5]));
    assert!(close(c(Blend::Multiply), [0.1, 0.1, 0.6, 0.5]));
    assert!(close(c(Blend::Alpha), [0.5, 0.25, 1.0, 1.0]));
    // Where ρ = 0 (n = −l) add/subtract/alpha leave the background; multiply gives ρc·C = 0.
    let d = |b| {
        one_layer(ShadingType::Diffuse, DVec3::Z, Profile::LAMBERT, b).eval(
            -DVec3::Z,
            DVec3::Z,
            &ctx,
        )
    };
    assert!(close(d(Blend::Add), [0.2, 0.4, 0.6, 0.5]));
    assert!(close(d(Blend::Alpha), [0.2, 0.4, 0.6, 0.5]));
    assert!(close(d(Blend::Multiply), [0.0, 0.0, 0.0, 0.5]));
}

#[test]
fn lambert_layer_matches_n_dot_l() {
    let l = DVec3::new(1.0, 2.0, 2.0).normalize();
    let badf = Badf::new(
        Rgba::BLACK,
        vec![
            Layer::new(
                l,
                ShadingType::Diffuse,
                Profile::LAMBERT,
                Rgba::WHITE,
                Blend::Add,
            )
            .unwrap(),
        ],
    )
    .unwrap();
    let mut rng = EdgeBiased::new(1);
    for _ in 0..1000 {
        let n = rng.unit_vector();
        let c = badf.eval(n, DVec3::Z, &EvalContext::default());
        assert!((c[0] - n.dot(l).max(0.0)).abs() < 1e-9);
    }
}

#[test]
fn specular_uses_the_mirrored_view() {
    let l = DVec3::new(0.0, 0.6, 0.8);
    let badf = one_layer(
        ShadingType::Specular,
        l,
        Profile::phong(0.3).unwrap(),
        Blend::Alpha,
    );
    let ctx = EvalContext::default();
    // n halfway between v and l: r = l, so ρ = 1.
    let v = DVec3::Z;
    let n = (v + l).normalize();
    let c = badf.eval(n, v, &ctx);
    assert!(
        (c[0] - 0.5).abs() < 1e-9 && (c[2] - 1.0).abs() < 1e-9,
        "{c:?}"
    );
    // Moving the view moves the highlight; a diffuse layer would not change.
    let c2 = badf.eval(n, DVec3::new(0.6, 0.0, 0.8), &ctx);
    assert!((c2[0] - 0.5).abs() > 0.05);
}

#[test]
fn screen_layers_ignore_the_frame_and_follow_the_camera() {
    let badf = one_layer(ShadingType::Screen, DVec3::Z, Profile::LAMBERT, Blend::Add);
    let n = DVec3::new(0.3, 0.4, 0.866).normalize();
    let a = badf.eval(n, DVec3::Z, &EvalContext::default());
    let spun = EvalContext {
        frame: IlluminationFrame::world(DQuat::from_rotation_y(1.0)),
        ..Default::default()
    };
    assert_eq!(a, badf.eval(n, DVec3::Z, &spun));
    // Rotating camera and geometry together leaves a screen layer unchanged.
    let cam = DQuat::from_rotation_y(0.7);
    let moved = EvalContext {
        world_from_view: cam,
        ..Default::default()
    };
    let b = badf.eval(cam * n, cam * DVec3::Z, &moved);
    assert!(a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12));
}

#[test]
fn the_frame_rotates_every_non_screen_light() {
    let badf = one_layer(ShadingType::Diffuse, DVec3::Z, Profile::LAMBERT, Blend::Add);
    let q = DQuat::from_rotation_x(-0.9);
    let world = EvalContext {
        frame: IlluminationFrame::world(q),
        ..Default::default()
    };
    let n = DVec3::new(0.1, -0.5, 0.8).normalize();
    let rotated = badf.eval(n, DVec3::Z, &world);
    let base = badf.eval(
        q.inverse() * n,
        q.inverse() * DVec3::Z,
        &EvalContext::default(),
    );
    assert!(rotated.iter().zip(base).all(|(x, y)| (x - y).abs() < 1e-12));
    // A camera-attached frame: light follows the camera.
    let cam = DQuat::from_rotation_y(1.2);
    let follow = EvalContext {
        frame: IlluminationFrame::view(DQuat::IDENTITY),
        world_from_view: cam,
    };
    let a = badf.eval(cam * n, cam * DVec3::Z, &follow);
    let b = badf.eval(n, DVec3::Z, &EvalContext::default());
    assert!(a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12));
}

#[test]
fn degenerate_geometry_is_defined() {
    let mut rng = EdgeBiased::new(7);
    let ctx = EvalContext::default();
    for _ in 0..200 {
        let badf = random_badf(&mut rng);
        let l = badf.layers[0].light_dir();
        for (n, v) in [
            (l, DVec3::Z),                      // d·l = 1
            (-l, DVec3::Z),                     // d·l = −1
            (DVec3::X, DVec3::Z),               // grazing n ⟂ v
            (-DVec3::Z, DVec3::Z),              // back-facing
            (DVec3::ZERO, DVec3::Z),            // zero normal
            (DVec3::Y, DVec3::ZERO),            // zero view
            (DVec3::splat(f64::NAN), DVec3::Z), // NaN normal
            (DVec3::new(1e-300, 0.0, 0.0), DVec3::new(0.0, 1e300, 0.0)),
        ] {
            let c = badf.eval(n, v, &ctx);
            assert!(
                c.iter().all(|x| x.is_finite() && (0.0..=1.0).contains(x)),
                "{c:?}"
            );
            let p = prepare(&badf, &ctx.frame);
            let c = eval_prepared(&p, n.as_vec3(), v.as_vec3(), Quat::IDENTITY);
            assert!(
                c.iter().all(|x| x.is_finite() && (0.0..=1.0).contains(x)),
                "{c:?}"
            );
        }
    }
}

/// The f32 preparation and evaluation (the GPU's arithmetic) against the f64 reference, on
/// random valid BADFs, frames, cameras and geometry. Points within 1e-3 rad of a hard step
/// (where the reference itself jumps) are compared against the reference's range there.
#[test]
fn f32_preparation_matches_the_f64_reference() {
    let mut rng = EdgeBiased::new(42);
    let mut max_err = 0.0f64;
    let mut samples = 0;
    for _ in 0..400 {
        let badf = random_badf(&mut rng);
        let frame = if rng.unit() < 0.5 {
            IlluminationFrame::world(DQuat::from_axis_angle(rng.unit_vector(), rng.unit() * PI))
        } else {
            IlluminationFrame::view(DQuat::from_axis_angle(rng.unit_vector(), rng.unit() * PI))
        };
        let cam = DQuat::from_axis_angle(rng.unit_vector(), rng.unit() * PI);
        let ctx = EvalContext {
            frame,
            world_from_view: cam,
        };
        let prepared = prepare(&badf, &frame);
        for _ in 0..100 {
            let n = rng.unit_vector();
            let v = rng.unit_vector();
            let kappa = rng.kappa();
            let want = badf.eval_with_curvature(n, v, kappa, &ctx);
            let got = eval_prepared_with_curvature(
                &prepared,
                n.as_vec3(),
                v.as_vec3(),
                kappa as f32,
                cam.as_quat(),
            );
            let (lo, hi) = reference_range(&badf, n, v, kappa, &ctx, 1e-3);
            for k in 0..4 {
                let g = got[k] as f64;
                let err = (g - want[k]).abs();
                if hi[k] - lo[k] < 1e-4 {
                    max_err = max_err.max(err);
                    samples += 1;
                } else {
                    assert!(
                        g >= lo[k] - 1e-4 && g <= hi[k] + 1e-4,
                        "{g} ∉ [{}, {}]",
                        lo[k],
                        hi[k]
                    );
                }
            }
        }
    }
    assert!(samples > 100_000);
    assert!(max_err < 2e-5, "max |f32 − f64| = {max_err}");
}

/// Range of the reference over normals and views within `delta` rad of (n, v).
fn reference_range(
    badf: &Badf,
    n: DVec3,
    v: DVec3,
    kappa: f64,
    ctx: &EvalContext,
    delta: f64,
) -> ([f64; 4], [f64; 4]) {
    let mut lo = [f64::MAX; 4];
    let mut hi = [f64::MIN; 4];
    let offsets = [
        DVec3::ZERO,
        DVec3::X,
        -DVec3::X,
        DVec3::Y,
        -DVec3::Y,
        DVec3::Z,
        -DVec3::Z,
    ];
    for dn in offsets {
        for dv in offsets {
            let c = badf.eval_with_curvature(n + dn * delta, v + dv * delta, kappa, ctx);
            for k in 0..4 {
                lo[k] = lo[k].min(c[k]);
                hi[k] = hi[k].max(c[k]);
            }
        }
    }
    (lo, hi)
}

use crate::common::permutations;

#[test]
fn key_of_every_permutation_example_is_that_permutation() {
    use bevy_badf::material::BadfPipelineKey;
    let keys = BadfPipelineKey::permutations();
    assert_eq!(keys.len(), 827);
    let distinct: std::collections::HashSet<_> = keys.iter().collect();
    assert_eq!(distinct.len(), keys.len(), "permutations repeat");
    for key in &keys {
        let (badf, frame, k) = permutations::example(*key);
        validate(&badf, &k).unwrap();
        let shaped = badf.uses_shape()
            || k.keys
                .iter()
                .any(|k| k.layers.iter().any(|l| l.keys_shape()));
        let m = permutations::placeholder_surface(
            *key,
            bevy_badf::material::BadfMaterial::from(badf.clone()),
        );
        let s = &m.surface;
        assert_eq!(
            BadfPipelineKey::new(&badf, &frame)
                .with_shape(shaped)
                .with_keys(!k.is_empty())
                .with_keys_per_pixel(k.per_pixel())
                .with_keys_depth(k.depth_axis().is_some())
                .with_surface(
                    m.reads_base_color(),
                    s.base_color_texture.is_some(),
                    s.is_emissive(),
                    s.emissive_texture.is_some(),
                    matches!(m.alpha_mode, bevy::prelude::AlphaMode::Mask(_)),
                )
                .with_normal_map(s.normal_map_texture.is_some())
                .with_layer_textures(&badf),
            *key
        );
    }
}

/// The shader codes are the enums' discriminants, and `ALL` lists each enum in discriminant
/// order (the f32 mirror and the generated WGSL constants rely on both).
#[test]
fn enum_codes_are_the_discriminants_in_order() {
    for (i, s) in ShadingType::ALL.iter().enumerate() {
        assert_eq!(*s as usize, i, "{s:?}");
    }
    for (i, b) in Blend::ALL.iter().enumerate() {
        assert_eq!(*b as usize, i, "{b:?}");
    }
    for (i, k) in KeySource::ALL.iter().enumerate() {
        assert_eq!(*k as usize, i, "{k:?}");
    }
    for (i, f) in FrameSpace::ALL.iter().enumerate() {
        assert_eq!(*f as usize, i, "{f:?}");
    }
    for (i, m) in LightCombine::ALL.iter().enumerate() {
        assert_eq!(m.code() as usize, i, "{m:?}");
    }
    let wgsl = bevy_badf::material::codes::wgsl();
    assert!(wgsl.contains("const BLEND_ALPHA: u32 = 3u;"), "{wgsl}");
    assert!(
        wgsl.contains("const KEY_SOURCE_VIEW_IN_OBJECT: u32 = 2u;"),
        "{wgsl}"
    );
    assert!(wgsl.contains("const MAX_LAYERS: u32 = 16u;"), "{wgsl}");
    assert!(wgsl.contains("const COMBINE_DOMINANT: u32 = 2u;"), "{wgsl}");
    assert!(
        wgsl.contains("const SCENE_COMBINE_SHIFT: u32 = 8u;"),
        "{wgsl}"
    );
}
