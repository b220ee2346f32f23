//! Scalar key axes in the model: the weights along the axis (C¹, a partition of unity, exact
//! at keys, held past the ends, no overshoot), the Depth and Time mappings, the tensor product
//! with key directions, what validation refuses, and presets that read and write them.

use bevy::math::DVec3;
use bevy_badf::keys::KeyedBadf;
use bevy_badf::model::*;
use bevy_badf::preset::{PresetFile, parse_preset};

#[test]
fn axis_weights_are_c1_exact_at_keys_and_never_overshoot() {
    let at = [-1.0, 0.0, 0.5, 4.0];
    let mut checked = 0;
    for (m, &p) in at.iter().enumerate() {
        let w = axis_weights(&at, p);
        assert_eq!(w.iter().filter(|&&x| x == 1.0).count(), 1, "{w:?}");
        assert_eq!(w[m], 1.0, "key {m}: {w:?}");
        checked += 1;
    }
    assert_eq!(axis_weights(&at, -7.0), vec![1.0, 0.0, 0.0, 0.0]);
    assert_eq!(axis_weights(&at, 9.0), vec![0.0, 0.0, 0.0, 1.0]);
    assert_eq!(axis_weights(&at, f64::NAN), vec![1.0, 0.0, 0.0, 0.0]);
    // Sampled finely: sums to 1, in [0, 1], at most two non-zero, and the weights' slope
    // (a finite difference) goes to 0 at every key from both sides.
    let h = 1e-6;
    let mut s = -1.5;
    while s < 4.5 {
        let w = axis_weights(&at, s);
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12, "{s}: {w:?}");
        assert!(w.iter().all(|&x| (0.0..=1.0).contains(&x)), "{s}: {w:?}");
        assert!(w.iter().filter(|&&x| x > 0.0).count() <= 2, "{s}: {w:?}");
        checked += 1;
        s += 0.01;
    }
    for &p in &at {
        for side in [-1.0, 1.0] {
            let (a, b) = (axis_weights(&at, p + side * h), axis_weights(&at, p));
            let slope = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (x - y).abs() / h)
                .fold(0.0, f64::max);
            assert!(slope < 1e-4, "slope {slope} at key {p} from side {side}");
        }
    }
    assert!(checked > 600);
}

#[test]
fn depth_and_time_map_their_inputs_to_s() {
    let depth = AxisSource::Depth {
        near: 2.0,
        far: 32.0,
    };
    assert_eq!(depth.s(1.0), Some(0.0));
    assert_eq!(depth.s(2.0), Some(0.0));
    assert!((depth.s(8.0).unwrap() - 0.5).abs() < 1e-15);
    assert_eq!(depth.s(32.0), Some(1.0));
    assert_eq!(depth.s(1e6), Some(1.0));
    assert_eq!(depth.s(0.0), Some(0.0));
    assert_eq!(depth.s(f64::NAN), None);
    let looped = AxisSource::Time { period: Some(2.0) };
    assert!((looped.s(5.25).unwrap() - 1.25).abs() < 1e-15);
    assert_eq!(looped.s(-0.5), Some(1.5));
    assert_eq!(AxisSource::Time { period: None }.s(5.25), Some(5.25));
    assert_eq!(AxisSource::Value.s(-3.0), Some(-3.0));
    assert_eq!(AxisSource::Value.s(f64::INFINITY), None);
}

fn two_keys_two_stops() -> (Badf, Keys) {
    let badf = Badf::new(
        Rgba::BLACK,
        vec![
            Layer::new(
                DVec3::Z,
                ShadingType::Diffuse,
                Profile::LAMBERT,
                Rgba::rgb(1.0, 0.0, 0.0),
                Blend::Alpha,
            )
            .unwrap(),
        ],
    )
    .unwrap();
    let keys = Keys {
        source: KeySource::ViewInWorld,
        level: 3,
        keys: vec![
            Key {
                direction: DVec3::Z,
                layers: vec![],
            },
            Key {
                direction: DVec3::X,
                layers: vec![LayerKey {
                    color: Some(Rgba::rgb(0.0, 1.0, 0.0)),
                    offset: Some(0.4),
                    ..Default::default()
                }],
            },
        ],
        axis: Some(KeyAxis {
            source: AxisSource::Value,
            keys: vec![
                AxisKey {
                    at: 0.0,
                    layers: vec![],
                },
                AxisKey {
                    at: 1.0,
                    layers: vec![LayerKey {
                        cut_off: Some(2.5),
                        color: Some(Rgba::rgb(0.0, 0.0, 1.0)),
                        ..Default::default()
                    }],
                },
            ],
        }),
    };
    (badf, keys)
}

/// p(ω, s) = Σ_k Σ_m w_k(ω) w_m(s) p^{k,m}: an axis key's value replaces the key directions'
/// at every direction; what it leaves out keeps the directional blend.
#[test]
fn the_axis_and_the_key_directions_combine_as_a_tensor_product() {
    let (badf, keys) = two_keys_two_stops();
    let (w, a) = ([0.3, 0.7], [0.6, 0.4]);
    let got = &keys.blend(&badf, &w, &a).layers[0];
    // Colour: key 0 red, key 1 green at stop 0; blue at stop 1 (either direction).
    let want_color = [0.6 * 0.3, 0.6 * 0.7, 0.4];
    for (g, e) in got.color.to_array().iter().zip(want_color) {
        assert!((g - e).abs() < 1e-12, "{:?}", got.color);
    }
    // Offset: keyed by direction only, so the directional blend at every s.
    assert!((got.profile.offset - 0.7 * 0.4).abs() < 1e-12);
    // Cut-off: base π/2 at stop 0, 2.5 at stop 1.
    let want = 0.6 * core::f64::consts::FRAC_PI_2 + 0.4 * 2.5;
    assert!((got.profile.cut_off - want).abs() < 1e-12);
    // The keyed reference: at the first key without an input, at the last one past it.
    let keyed = KeyedBadf::new(badf.clone(), keys.clone()).unwrap();
    assert_eq!(keyed.at_axis(DVec3::Z, None), keyed.at(DVec3::Z));
    let far = keyed.at_axis(DVec3::Z, Some(5.0));
    assert_eq!(far.layers[0].color, Rgba::rgb(0.0, 0.0, 1.0));
    // interpolate() ignores the axis.
    assert_eq!(keys.interpolate(&badf, &w), keys.blend(&badf, &w, &[]));
    assert_eq!(keys.grid_len(), 4);
}

#[test]
fn validation_refuses_axes_that_cannot_be_drawn() {
    let (badf, keys) = two_keys_two_stops();
    validate(&badf, &keys).unwrap();
    let with = |f: &dyn Fn(&mut Keys)| {
        let mut k = keys.clone();
        f(&mut k);
        validate(&badf, &k).unwrap_err().to_string()
    };
    let cases = [
        (
            with(&|k| k.axis.as_mut().unwrap().keys[1].at = 0.0),
            "keys.axis.keys[1].at: 0 is out of range (allowed: the previous key's at (0) < value",
        ),
        (
            with(&|k| k.axis.as_mut().unwrap().keys[0].at = f64::NAN),
            "keys.axis.keys[0].at: NaN is not a finite number",
        ),
        (
            with(&|k| k.axis.as_mut().unwrap().keys.clear()),
            "keys.axis.keys: a key axis needs at least one key",
        ),
        (
            with(&|k| {
                k.axis.as_mut().unwrap().source = AxisSource::Depth {
                    near: 4.0,
                    far: 4.0,
                }
            }),
            "keys.axis.source.far: 4 is out of range (allowed: near (4) < value",
        ),
        (
            with(&|k| k.source = KeySource::ViewInObjectPerPixel),
            "a Time or Value axis combines with per-draw key directions or none",
        ),
        (
            with(&|k| {
                k.source = KeySource::ViewInWorldPerPixel;
                let a = k.axis.as_mut().unwrap();
                a.source = AxisSource::Depth {
                    near: 1.0,
                    far: 4.0,
                };
                a.keys = (0..5)
                    .map(|m| AxisKey {
                        at: f64::from(m) / 4.0,
                        layers: vec![],
                    })
                    .collect();
            }),
            "keys.axis.keys: 10 key directions × Depth axis keys, at most 8 are supported",
        ),
        (
            with(&|k| k.axis.as_mut().unwrap().keys[1].layers[0].cut_off = Some(0.1)),
            "keys.axis.keys[1].layers[0].cut_off",
        ),
        (
            with(&|k| k.axis.as_mut().unwrap().source = AxisSource::Time { period: Some(0.5) }),
            "keys.axis.keys[1].at: 1 is out of range (allowed: [0, 0.5])",
        ),
    ];
    for (got, want) in &cases {
        assert!(got.contains(want), "{got}\n  wants {want}");
    }
    assert_eq!(cases.len(), 8);
    // A Depth axis takes per-draw key directions too (their weights found per draw).
    let mut depth = keys.clone();
    depth.axis.as_mut().unwrap().source = AxisSource::Depth {
        near: 1.0,
        far: 4.0,
    };
    validate(&badf, &depth).unwrap();
    assert!(depth.per_pixel() && depth.directions_per_draw() && depth.per_draw_entry());
}

/// A preset with an axis reads, converts to the model and writes back exactly.
#[test]
fn presets_read_and_write_axes() {
    let text = r#"(
    version: 1,
    layers: [(), (shading: Specular, color: (1.0, 1.0, 1.0, 0.5))],
    keys: (
        axis: (
            source: Depth(near: 2.0, far: 40.0),
            keys: [
                (at: 0.0),
                (at: 1.0, layers: [(color: (0.2, 0.3, 0.9, 1.0)), (cut_off: 130.0)]),
            ],
        ),
    ),
)"#;
    let p = parse_preset(text, "depth.badf.ron").unwrap();
    let axis = p.keys.axis.as_ref().unwrap();
    assert_eq!(
        axis.source,
        AxisSource::Depth {
            near: 2.0,
            far: 40.0
        }
    );
    assert_eq!(axis.keys.len(), 2);
    assert!((axis.keys[1].layers[1].cut_off.unwrap() - 130f64.to_radians()).abs() < 1e-15);
    assert!(p.keys.per_pixel());
    assert_eq!(p.keys.directions(), vec![DVec3::Z]);
    let again = parse_preset(&PresetFile::from_preset(&p).to_ron(), "depth.badf.ron").unwrap();
    assert_eq!(again.keys, p.keys);
    for source in ["Time()", "Time(period: 3.0)", "Value"] {
        let t = text
            .replace("Depth(near: 2.0, far: 40.0)", source)
            .replace("at: 1.0", "at: 2.5");
        let p = parse_preset(&t, "t.badf.ron").unwrap();
        assert!(!p.keys.per_pixel(), "{source}");
        let again = parse_preset(&PresetFile::from_preset(&p).to_ron(), "t.badf.ron").unwrap();
        assert_eq!(again.keys, p.keys, "{source}");
    }
}
