//! Out-of-range input is rejected by the validating constructors with an error that names the
//! field, the value and the allowed range; nothing panics.

use bevy::math::DVec3;
use bevy_badf::material::{eval_prepared, prepare};
use bevy_badf::model::*;

fn layer(profile: Profile) -> Layer {
    Layer {
        light: DVec3::Z,
        shading: ShadingType::Diffuse,
        profile,
        color: Rgba::WHITE,
        blend: Blend::Add,
        shape: None,
        scene: Default::default(),
        color_source: Default::default(),
        warp: None,
        textures: Default::default(),
    }
}

#[test]
fn fall_off_beyond_cut_off_is_rejected() {
    let err = Profile::new(0.0, 1.2, 1.0).unwrap_err();
    assert_eq!(err.path, "cut_off");
    let msg = err.to_string();
    assert!(msg.contains("cut_off: 1 is out of range"), "{msg}");
    assert!(
        msg.contains("(allowed: fall_off (1.2) ≤ value ≤ π rad)"),
        "{msg}"
    );
}

#[test]
fn negative_and_too_large_angles_are_rejected() {
    assert_eq!(Profile::new(-0.1, 0.5, 1.0).unwrap_err().path, "offset");
    assert_eq!(Profile::new(0.0, 0.5, 3.5).unwrap_err().path, "cut_off");
    assert_eq!(Profile::new(0.6, 0.5, 1.0).unwrap_err().path, "fall_off");
    assert!(Profile::phong(2.0).is_err());
}

#[test]
fn nan_is_rejected_with_its_path() {
    let err = Profile::new(0.0, f64::NAN, 1.0).unwrap_err();
    assert_eq!(err.path, "fall_off");
    assert!(matches!(err.kind, ErrorKind::NotFinite { .. }));
    let badf = Badf {
        background: Rgba::rgb(0.0, f64::NAN, 0.0),
        layers: vec![],
    };
    assert_eq!(badf.validate().unwrap_err().path, "background.g");
}

#[test]
fn zero_and_non_finite_lights_are_rejected() {
    let mut l = layer(Profile::LAMBERT);
    l.light = DVec3::ZERO;
    let err = Badf::new(Rgba::BLACK, vec![layer(Profile::LAMBERT), l]).unwrap_err();
    assert_eq!(err.path, "layers[1].light");
    assert!(err.to_string().contains("zero length"), "{err}");
    let mut l = layer(Profile::LAMBERT);
    l.light = DVec3::new(1.0, f64::INFINITY, 0.0);
    assert_eq!(l.validate().unwrap_err().path, "light.y");
    // Non-unit lights are fine and normalized.
    let mut l = layer(Profile::LAMBERT);
    l.light = DVec3::new(0.0, 0.0, 7.0);
    assert!(l.validate().is_ok());
}

#[test]
fn nested_paths_name_the_layer_and_field() {
    let mut bad = layer(Profile::LAMBERT);
    bad.profile.cut_off = 4.0;
    let err = Badf::new(
        Rgba::BLACK,
        vec![layer(Profile::LAMBERT), layer(Profile::FILL), bad],
    )
    .unwrap_err();
    assert_eq!(err.path, "layers[2].profile.cut_off");
    let mut bad = layer(Profile::LAMBERT);
    bad.color.a = 1.5;
    assert_eq!(
        Badf::new(Rgba::BLACK, vec![bad]).unwrap_err().path,
        "layers[0].color.a"
    );
}

#[test]
fn too_many_layers_is_rejected() {
    let layers = vec![layer(Profile::LAMBERT); MAX_LAYERS + 1];
    let err = Badf::new(Rgba::BLACK, layers).unwrap_err();
    assert_eq!(err.path, "layers");
    assert!(err.to_string().contains("17 layers, at most 16"), "{err}");
    assert!(Badf::new(Rgba::BLACK, vec![layer(Profile::LAMBERT); MAX_LAYERS]).is_ok());
}

#[test]
fn preparing_an_invalid_badf_never_makes_nan() {
    let mut bad = layer(Profile {
        offset: f64::NAN,
        fall_off: -3.0,
        cut_off: 9.0,
    });
    bad.light = DVec3::ZERO;
    bad.color = Rgba::new(f64::NAN, 2.0, -1.0, f64::INFINITY);
    let badf = Badf {
        background: Rgba::new(f64::NAN, 0.5, 0.5, 1.0),
        layers: vec![bad; MAX_LAYERS + 3],
    };
    let p = prepare(&badf, &IlluminationFrame::WORLD);
    assert_eq!(p.layer_count as usize, MAX_LAYERS);
    for l in &p.layers {
        for row in [l.light, l.profile, l.color, l.concave, l.shape] {
            assert!(row.is_finite(), "{l:?}");
        }
    }
    assert!(p.background.is_finite());
    let c = eval_prepared(
        &p,
        bevy::math::Vec3::Z,
        bevy::math::Vec3::Z,
        Default::default(),
    );
    assert!(c.iter().all(|x| x.is_finite()));
}
