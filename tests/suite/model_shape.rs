//! Shape features (Section 3.3, Eqs. 7–8) in the f64 model and the f32 preparation: the
//! transition λ, the colour mix, the warp, and their limits.

use core::f64::consts::PI;

use bevy::math::{DVec3, Quat, Vec3};
use bevy_badf::material::{eval_prepared_with_curvature, prepare};
use bevy_badf::model::*;

fn shaped(slope: f64, offset: f64) -> Badf {
    Badf::new(
        Rgba::BLACK,
        vec![
            Layer::new(
                DVec3::Z,
                ShadingType::Diffuse,
                Profile::new(0.6, 0.6, 0.6).unwrap(),
                Rgba::WHITE,
                Blend::Add,
            )
            .unwrap()
            .with_shape(Shape {
                slope,
                offset,
                convex: Rgba::rgb(1.0, 0.5, 0.0),
                concave: Rgba::rgb(0.0, 0.25, 1.0),
            }),
        ],
    )
    .unwrap()
}

#[test]
fn lambda_follows_eq_7() {
    let s = shaped(2.0, 0.3).layers[0].shape.unwrap();
    for kappa in [-3.0, -0.5, 0.0, 0.1, 1.0, 4.0] {
        let want = 0.5 + 0.5 * (kappa * 2.0f64).tanh();
        assert!((s.lambda(kappa) - want).abs() < 1e-15);
        assert!((s.warp(kappa) - (2.0 * want - 1.0) * 0.3).abs() < 1e-15);
        let c = s.color(kappa).to_array();
        assert!((c[0] - want).abs() < 1e-15, "convex weight λ on red");
        assert!(
            (c[2] - (1.0 - want)).abs() < 1e-15,
            "concave weight 1 − λ on blue"
        );
    }
    assert_eq!(s.lambda(0.0), 0.5);
}

#[test]
fn extreme_curvature_and_slope_reach_the_limits_without_nan() {
    for slope in [0.0, 1e-9, 1.0, 1e3, MAX_SLOPE] {
        let s = shaped(slope, PI).layers[0].shape.unwrap();
        for kappa in [
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            1e300,
            -1e300,
            0.0,
        ] {
            let l = s.lambda(kappa);
            assert!(
                l.is_finite() && (0.0..=1.0).contains(&l),
                "λ({kappa}) = {l}"
            );
            assert!(s.warp(kappa).is_finite());
        }
        if slope > 0.0 {
            assert_eq!(s.lambda(f64::INFINITY), 1.0);
            assert_eq!(s.lambda(f64::NEG_INFINITY), 0.0);
        } else {
            assert_eq!(s.lambda(f64::INFINITY), 0.5, "s = 0: no shape dependence");
        }
    }
    // The f32 mirror: the same limits, never NaN.
    for slope in [0.0, 1.0, MAX_SLOPE] {
        let badf = shaped(slope, 0.5);
        let p = prepare(&badf, &IlluminationFrame::WORLD);
        for kappa in [
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::MAX,
            -f32::MAX,
            1e6,
            0.0,
        ] {
            let c = eval_prepared_with_curvature(&p, Vec3::Z, Vec3::Z, kappa, Quat::IDENTITY);
            assert!(c.iter().all(|x| x.is_finite()), "κ = {kappa}: {c:?}");
            let want =
                badf.eval_with_curvature(DVec3::Z, DVec3::Z, kappa as f64, &EvalContext::default());
            for k in 0..4 {
                assert!(
                    (c[k] as f64 - want[k]).abs() < 1e-6,
                    "κ = {kappa}, s = {slope}: {c:?} vs {want:?}"
                );
            }
        }
    }
}

#[test]
fn the_warp_moves_the_lit_region_into_convexities() {
    // Step at 0.6 rad; t = 0.3 rad: convex (λ → 1) lights up to 0.9, concave only to 0.3.
    let badf = shaped(1e3, 0.3);
    let ctx = EvalContext::default();
    let at = |u: f64, kappa: f64| {
        let n = DVec3::new(u.sin(), 0.0, u.cos());
        badf.eval_with_curvature(n, DVec3::Z, kappa, &ctx)[0]
    };
    assert!(at(0.8, 1.0) > 0.99, "convex: lit at u = 0.8");
    assert!(at(0.8, 0.0) < 0.01, "flat: unlit at u = 0.8 (T = 0)");
    assert!(at(0.5, 0.0) > 0.49, "flat: lit at u = 0.5 (colour ½ red)");
    assert!(at(0.5, -1.0) < 0.01, "concave: unlit at u = 0.5");
}

#[test]
fn flat_shape_features_change_nothing() {
    let mut badf = shaped(0.0, 0.0);
    badf.layers[0].shape = Some(Shape::flat(Rgba::rgb(0.3, 0.6, 0.9)));
    let mut plain = badf.clone();
    plain.layers[0].shape = None;
    plain.layers[0].color = Rgba::rgb(0.3, 0.6, 0.9);
    let ctx = EvalContext::default();
    for u in [0.0f64, 0.3, 0.59, 0.61, 1.5, 3.0] {
        let n = DVec3::new(u.sin(), 0.0, u.cos());
        for kappa in [-5.0, 0.0, 5.0] {
            assert_eq!(
                badf.eval_with_curvature(n, DVec3::Z, kappa, &ctx),
                plain.eval_with_curvature(n, DVec3::Z, kappa, &ctx)
            );
        }
    }
}

#[test]
fn invalid_shape_features_name_their_field() {
    let check = |slope: f64, offset: f64, want: &str| {
        let err = shaped(1.0, 0.0)
            .layers
            .into_iter()
            .map(|l| {
                let mut l = l;
                l.shape.as_mut().unwrap().slope = slope;
                l.shape.as_mut().unwrap().offset = offset;
                l
            })
            .collect::<Vec<_>>();
        let e = Badf::new(Rgba::BLACK, err).unwrap_err();
        assert_eq!(e.path, want, "{e}");
    };
    check(-1.0, 0.0, "layers[0].shape.slope");
    check(f64::NAN, 0.0, "layers[0].shape.slope");
    check(2e6, 0.0, "layers[0].shape.slope");
    check(1.0, 4.0, "layers[0].shape.offset");
    check(1.0, f64::INFINITY, "layers[0].shape.offset");
}

#[test]
fn keyed_shape_features_interpolate() {
    let badf = shaped(1.0, 0.0);
    let keys = Keys {
        keys: vec![
            Key {
                direction: DVec3::Z,
                layers: vec![],
            },
            Key {
                direction: -DVec3::Z,
                layers: vec![LayerKey {
                    slope: Some(3.0),
                    shape_offset: Some(-0.4),
                    concave: Some(Rgba::WHITE),
                    ..Default::default()
                }],
            },
        ],
        ..Default::default()
    };
    keys.validate(&badf).unwrap();
    let mid = keys.interpolate(&badf, &[0.5, 0.5]);
    let s = mid.layers[0].shape.unwrap();
    assert!((s.slope - 2.0).abs() < 1e-12);
    assert!((s.offset + 0.2).abs() < 1e-12);
    assert!((s.concave.r - 0.5).abs() < 1e-12);
    assert_eq!(s.convex, Rgba::rgb(1.0, 0.5, 0.0));
    // A keyed shape value out of range names the key's field.
    let mut bad = keys.clone();
    bad.keys[1].layers[0].shape_offset = Some(7.0);
    let e = bad.validate(&badf).unwrap_err();
    assert_eq!(e.path, "keys[1].layers[0].shape_offset", "{e}");
    // A layer without shape features gains them from a key, starting flat at the others.
    let mut plain = badf.clone();
    plain.layers[0].shape = None;
    let k = keys.interpolate(&plain, &[1.0, 0.0]);
    assert_eq!(k.layers[0].shape, Some(Shape::flat(Rgba::WHITE)));
}
