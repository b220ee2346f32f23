//! Property test: random valid preset files serialise to RON and load back equal, bit for bit,
//! and load into the model.

use bevy_badf::model::{
    Blend, ColorSource, FaceShadow, FrameSpace, KeySource, LightCombine, LightSource, MaskMap,
    MatCap, Ramp, RampAxis, RampTarget, ShadingType, TextureFilter,
};
use bevy_badf::preset::*;
use bevy_badf::preset::{PresetFile, parse_preset};
use proptest::prelude::*;

fn color() -> impl Strategy<Value = FileColor> {
    (
        0.0..=1.0f64,
        0.0..=1.0f64,
        0.0..=1.0f64,
        prop_oneof![Just(1.0), 0.0..=1.0f64],
    )
        .prop_map(|(r, g, b, a)| FileColor([r, g, b, a]))
}

fn direction() -> impl Strategy<Value = (f64, f64, f64)> {
    (-10.0..10.0f64, -10.0..10.0f64, 0.5..10.0f64)
        .prop_flat_map(|(x, y, z)| prop_oneof![Just((x, y, z)), Just((x, y, -z))])
}

/// 0 ≤ offset ≤ fall-off ≤ cut-off ≤ 180, with ties and the ends on purpose.
fn angles() -> impl Strategy<Value = (f64, f64, f64)> {
    let a = prop_oneof![Just(0.0), Just(180.0), 0.0..=180.0f64];
    (a.clone(), a.clone(), a).prop_map(|(x, y, z)| {
        let mut v = [x, y, z];
        v.sort_by(f64::total_cmp);
        (v[0], v[1], v[2])
    })
}

/// Shape features: slopes and offsets at their ends on purpose, colours given or defaulted.
fn shape() -> impl Strategy<Value = Option<ShapeDef>> {
    proptest::option::of((
        prop_oneof![Just(0.0), Just(1e6), 0.0..=50.0f64],
        prop_oneof![Just(-180.0), Just(180.0), -180.0..=180.0f64],
        proptest::option::of(color()),
        proptest::option::of(color()),
    ))
    .prop_map(|s| {
        s.map(|(slope, offset, convex, concave)| ShapeDef {
            slope,
            offset,
            convex,
            concave,
        })
    })
}

fn warp() -> impl Strategy<Value = Option<WarpDef>> {
    let angle = || prop_oneof![Just(-180.0), Just(180.0), -180.0..=180.0f64];
    let split = || prop_oneof![Just(0.0), Just(180.0), 0.0..=180.0f64];
    let scale = || prop_oneof![Just(0.0), Just(100.0), 0.0..=100.0f64];
    proptest::option::of((
        (angle(), angle(), angle()),
        (split(), split(), scale(), scale()),
        prop_oneof![Just(0.0), Just(1.0), 0.0..=1.0f64],
    ))
    .prop_map(|w| {
        w.map(
            |((tx, ty, rotation), (sx, sy, mx, my), squareness)| WarpDef {
                translation: (tx, ty),
                rotation,
                split: (sx, sy),
                scale: (mx, my),
                squareness,
            },
        )
    })
}

fn filter() -> impl Strategy<Value = TextureFilter> {
    prop_oneof![Just(TextureFilter::Linear), Just(TextureFilter::Nearest)]
}

/// Layer textures from two images (at most four distinct keys in any BADF: "r.png" clamped
/// under two filters, "m.png" repeated under two), their ranges' ends on purpose.
type Textures = (
    Option<Ramp>,
    Option<MatCap>,
    Option<ShiftMapDef>,
    Option<MaskMap>,
    Option<FaceShadow>,
);

fn textures() -> impl Strategy<Value = Textures> {
    let axis = prop_oneof![
        Just(RampAxis::Flat),
        (prop_oneof![Just(1e-3), 0.01..100.0f64], 1.5..4.0f64).prop_map(|(near, k)| {
            RampAxis::Depth {
                near,
                far: near * k,
            }
        }),
        prop_oneof![Just(0.01), Just(100.0), 0.01..=100.0f64]
            .prop_map(|exponent| RampAxis::Orientation { exponent }),
    ];
    let target = prop_oneof![Just(RampTarget::Color), Just(RampTarget::Profile)];
    (
        proptest::option::of((filter(), target, axis)).prop_map(|r| {
            r.map(|(filter, target, axis)| Ramp {
                image: "r.png".into(),
                filter,
                target,
                axis,
            })
        }),
        proptest::option::of(filter()).prop_map(|f| {
            f.map(|filter| MatCap {
                image: "r.png".into(),
                filter,
            })
        }),
        proptest::option::of((
            filter(),
            prop_oneof![Just(0.0), Just(180.0), 0.0..=180.0f64],
        ))
        .prop_map(|m| {
            m.map(|(filter, amount)| ShiftMapDef {
                image: "m.png".into(),
                filter,
                amount,
            })
        }),
        proptest::option::of(filter()).prop_map(|f| {
            f.map(|filter| MaskMap {
                image: "m.png".into(),
                filter,
            })
        }),
        // Clamped, as a ramp: "r.png" under either filter keeps the keys at four.
        proptest::option::of(filter()).prop_map(|f| {
            f.map(|filter| FaceShadow {
                image: "r.png".into(),
                filter,
            })
        }),
    )
}

fn source() -> impl Strategy<Value = LightSource> {
    prop_oneof![
        Just(LightSource::Frame),
        Just(LightSource::Sun),
        (0..8u8).prop_map(LightSource::Channel),
        Just(LightSource::PointLights),
        Just(LightSource::SpotLights),
        Just(LightSource::AllLights),
    ]
}

fn layer() -> impl Strategy<Value = LayerDef> {
    (
        (
            0..3usize,
            direction(),
            angles(),
            color(),
            0..4usize,
            shape(),
            warp(),
        ),
        (
            source(),
            any::<[bool; 3]>(),
            0..2usize,
            0..3usize,
            prop::option::of(1e-3..1e12f64),
        ),
        textures(),
    )
        .prop_map(
            |(
                (s, light, (offset, fall_off, cut_off), color, b, shape, warp),
                (source, [tint, intensity, shadows], color_source, combine, max_intensity),
                (ramp, matcap, shift_map, mask_map, face_shadow),
            )| {
                LayerDef {
                    shading: ShadingType::ALL[s],
                    light,
                    offset,
                    fall_off,
                    cut_off,
                    color,
                    blend: Blend::ALL[b],
                    shape,
                    source,
                    tint,
                    intensity,
                    shadows,
                    combine: LightCombine::ALL[combine],
                    max_intensity,
                    color_source: ColorSource::ALL[color_source],
                    warp,
                    ramp,
                    matcap,
                    shift_map,
                    mask_map,
                    // A face shadow on a diffuse or specular layer only.
                    face_shadow: face_shadow.filter(|_| s != 2),
                }
            },
        )
}

fn keys(layers: usize) -> impl Strategy<Value = Option<KeysDef>> {
    // Well-separated directions, so every generated key set is valid.
    let dirs = [
        (0.0, 0.0, 1.0),
        (0.0, 0.0, -1.0),
        (1.0, 0.0, 0.0),
        (-1.0, 0.0, 0.0),
        (0.0, 1.0, 0.0),
        (0.0, -1.0, 0.0),
    ];
    let key_layer = (
        proptest::option::of(0.0..=1.0f64),
        proptest::option::of(color()),
        proptest::option::of(0.0..=10.0f64),
        proptest::option::of(-180.0..=180.0f64),
        proptest::option::of(color()),
    )
        .prop_map(|(c, color, slope, shape_offset, concave)| LayerKeyDef {
            cut_off: c.map(|_| 180.0),
            color,
            slope,
            shape_offset,
            concave,
            ..Default::default()
        });
    proptest::option::of((
        1..=dirs.len(),
        proptest::collection::vec(key_layer, 0..=layers),
        0..KeySource::ALL.len(),
        0..=5u32,
    ))
    .prop_map(move |opt| {
        opt.map(|(k, layer_keys, source, level)| KeysDef {
            source: KeySource::ALL[source],
            level: level.max(1),
            keys: dirs[..k]
                .iter()
                .map(|d| KeyDef {
                    direction: *d,
                    layers: layer_keys.clone(),
                })
                .collect(),
            axis: None,
        })
    })
}

fn preset() -> impl Strategy<Value = PresetFile> {
    (
        proptest::option::of("[a-zA-Z0-9 ()\\-:\"\\\\]{0,24}"),
        color(),
        (
            prop_oneof![Just(FrameSpace::World), Just(FrameSpace::View)],
            -180.0..180.0f64,
            -89.0..89.0f64,
            -180.0..180.0f64,
        ),
        proptest::collection::vec(layer(), 0..=16),
    )
        .prop_flat_map(|(name, background, (space, yaw, pitch, roll), layers)| {
            let n = layers.len();
            keys(n).prop_map(move |keys| PresetFile {
                version: FORMAT_VERSION,
                name: name.clone(),
                background,
                frame: FrameDef {
                    space,
                    rotation: (yaw, pitch, roll),
                },
                layers: layers.clone(),
                keys,
            })
        })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        failure_persistence: Some(Box::new(proptest::test_runner::FileFailurePersistence::Direct(
            "tests/preset_roundtrip.proptest-regressions",
        ))),
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_valid_presets_round_trip_exactly(file in preset()) {
        let text = file.to_ron();
        let again = PresetFile::from_ron(&text).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(&again, &file);
        let loaded = parse_preset(&text, "random.badf.ron").map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(loaded, file.to_preset("random").map_err(|e| TestCaseError::fail(format!("{e:?}")))?);
    }
}
