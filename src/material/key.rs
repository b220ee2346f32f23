//! Specialization: the pipeline key of a [`BadfMaterial`](super::BadfMaterial) says which
//! shading types and blends its layers use, so the shader is compiled with only that code.

use bevy::shader::ShaderDefVal;

use crate::model::{Badf, Blend, FrameSpace, IlluminationFrame, MAX_LAYERS, ShadingType};

/// Which features a material's layers use; one pipeline (and shader permutation) per value.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct BadfKey {
    bits: u16,
    double_sided: bool,
}

/// One feature bit of a [`BadfKey`] and the WGSL shader def it turns on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Feature {
    /// Bit in [`BadfKey`].
    pub bit: u16,
    /// WGSL shader def.
    pub shader_def: &'static str,
}

const fn feature(bit: u16, shader_def: &'static str) -> Feature {
    Feature { bit, shader_def }
}

/// The BADF has at least one layer (else only the background is drawn).
pub const HAS_LAYERS: Feature = feature(1 << 0, "BADF_HAS_LAYERS");
/// A diffuse layer (d = n).
pub const DIFFUSE: Feature = feature(1 << 1, "BADF_DIFFUSE");
/// A specular layer (d = r).
pub const SPECULAR: Feature = feature(1 << 2, "BADF_SPECULAR");
/// A screen-aligned layer (d = n̄).
pub const SCREEN: Feature = feature(1 << 3, "BADF_SCREEN");
/// Some layer is evaluated in view space (a screen layer, or the frame follows the camera).
pub const VIEW_SPACE: Feature = feature(1 << 4, "BADF_VIEW_SPACE");
/// An additive layer.
pub const BLEND_ADD: Feature = feature(1 << 5, "BADF_BLEND_ADD");
/// A multiplicative layer.
pub const BLEND_MULTIPLY: Feature = feature(1 << 6, "BADF_BLEND_MULTIPLY");
/// A subtractive layer.
pub const BLEND_SUBTRACT: Feature = feature(1 << 7, "BADF_BLEND_SUBTRACT");
/// An alpha-blended layer.
pub const BLEND_ALPHA: Feature = feature(1 << 8, "BADF_BLEND_ALPHA");

/// Directional control: the material has keys and their weights are solved.
pub const KEYS: Feature = feature(1 << 9, "BADF_KEYS");
/// Shape features (Eqs. 7–8): the shader reads κ from the curvature pass.
pub const SHAPE: Feature = feature(1 << 10, "BADF_SHAPE");
/// Debug view: κ as a diverging colour map instead of the BADF (reads the curvature pass).
pub const DEBUG_CURVATURE: Feature = feature(1 << 11, "BADF_DEBUG_CURVATURE");

/// Every feature, in bit order.
pub const FEATURES: [Feature; 12] = [
    HAS_LAYERS,
    DIFFUSE,
    SPECULAR,
    SCREEN,
    VIEW_SPACE,
    BLEND_ADD,
    BLEND_MULTIPLY,
    BLEND_SUBTRACT,
    BLEND_ALPHA,
    KEYS,
    SHAPE,
    DEBUG_CURVATURE,
];

impl BadfKey {
    /// The same key with directional control on (when `keyed` and the key has layers).
    pub fn with_keys(mut self, keyed: bool) -> Self {
        if keyed && self.has(HAS_LAYERS) {
            self.set(KEYS);
        }
        self
    }

    /// The same key with shape features on (when `shaped` and the key has layers).
    pub fn with_shape(mut self, shaped: bool) -> Self {
        if shaped && self.has(HAS_LAYERS) {
            self.set(SHAPE);
        }
        self
    }

    /// The same key drawing the curvature debug view (when `debug`).
    pub fn with_debug_curvature(mut self, debug: bool) -> Self {
        if debug {
            self.set(DEBUG_CURVATURE);
        }
        self
    }

    /// Whether the material reads the curvature pass (shape features or the debug view).
    pub fn reads_curvature(&self) -> bool {
        self.has(SHAPE) || self.has(DEBUG_CURVATURE)
    }

    /// The key of `badf` under `frame` (without keys; see [`BadfKey::with_keys`]).
    pub fn new(badf: &Badf, frame: &IlluminationFrame) -> Self {
        let mut key = Self::default();
        for layer in badf.layers.iter().take(MAX_LAYERS) {
            key.set(HAS_LAYERS);
            key.set(match layer.shading {
                ShadingType::Diffuse => DIFFUSE,
                ShadingType::Specular => SPECULAR,
                ShadingType::Screen => SCREEN,
            });
            if layer.shading == ShadingType::Screen || frame.space == FrameSpace::View {
                key.set(VIEW_SPACE);
            }
            key.set(match layer.blend {
                Blend::Add => BLEND_ADD,
                Blend::Multiply => BLEND_MULTIPLY,
                Blend::Subtract => BLEND_SUBTRACT,
                Blend::Alpha => BLEND_ALPHA,
            });
        }
        key.with_shape(badf.uses_shape())
    }

    /// The same key for a double-sided material (no culling; not a shader def).
    pub fn with_double_sided(mut self, double_sided: bool) -> Self {
        self.double_sided = double_sided;
        self
    }

    /// Whether back faces are drawn.
    pub fn double_sided(&self) -> bool {
        self.double_sided
    }

    fn set(&mut self, f: Feature) {
        self.bits |= f.bit;
    }

    /// Whether the key has feature `f`.
    pub fn has(&self, f: Feature) -> bool {
        self.bits & f.bit != 0
    }

    /// The shader defs of this key, plus `BADF_READS_CURVATURE` (shape or curvature debug
    /// view) and `BADF_MAX_LAYERS`.
    pub fn shader_defs(&self) -> Vec<ShaderDefVal> {
        let mut defs: Vec<ShaderDefVal> = FEATURES
            .iter()
            .filter(|f| self.has(**f))
            .map(|f| f.shader_def.into())
            .collect();
        if self.reads_curvature() {
            defs.push("BADF_READS_CURVATURE".into());
        }
        defs.push(ShaderDefVal::UInt(
            "BADF_MAX_LAYERS".into(),
            MAX_LAYERS as u32,
        ));
        defs
    }

    /// Every key a BADF can produce: the background-only key, and for layered BADFs each
    /// non-empty set of shading types × each non-empty set of blends × (view space or not,
    /// where a screen layer does not force it) × (keys or not) × (shape features or not):
    /// 1 + (3·2 + 4)·15·2·2 = 601 permutations (the curvature debug view is not counted).
    pub fn all() -> Vec<BadfKey> {
        let mut keys = vec![BadfKey::default()];
        let shadings = [DIFFUSE, SPECULAR, SCREEN];
        let blends = [BLEND_ADD, BLEND_MULTIPLY, BLEND_SUBTRACT, BLEND_ALPHA];
        for s in 1u16..8 {
            for b in 1u16..16 {
                for view in [false, true] {
                    let screen = s & 4 != 0;
                    if screen && !view {
                        continue;
                    }
                    let mut key = BadfKey::default();
                    key.set(HAS_LAYERS);
                    (0..3)
                        .filter(|i| s >> i & 1 != 0)
                        .for_each(|i| key.set(shadings[i]));
                    (0..4)
                        .filter(|i| b >> i & 1 != 0)
                        .for_each(|i| key.set(blends[i]));
                    if view {
                        key.set(VIEW_SPACE);
                    }
                    for shaped in [false, true] {
                        let key = key.with_shape(shaped);
                        keys.push(key);
                        keys.push(key.with_keys(true));
                    }
                }
            }
        }
        keys
    }

    /// A BADF, frame and keys whose key is `self`: one layer per used shading type and blend,
    /// with [`SHAPE`] shape features on every layer, and with [`KEYS`] a front and a back key
    /// that change the first layer (and its shape features). Used to exercise every
    /// permutation.
    pub fn example(&self) -> (Badf, IlluminationFrame, crate::model::Keys) {
        use crate::model::{Layer, Profile, Rgba};
        use bevy::math::DVec3;
        let shadings: Vec<ShadingType> = [
            (DIFFUSE, ShadingType::Diffuse),
            (SPECULAR, ShadingType::Specular),
            (SCREEN, ShadingType::Screen),
        ]
        .into_iter()
        .filter(|(f, _)| self.has(*f))
        .map(|(_, s)| s)
        .collect();
        let blends: Vec<Blend> = [
            (BLEND_ADD, Blend::Add),
            (BLEND_MULTIPLY, Blend::Multiply),
            (BLEND_SUBTRACT, Blend::Subtract),
            (BLEND_ALPHA, Blend::Alpha),
        ]
        .into_iter()
        .filter(|(f, _)| self.has(*f))
        .map(|(_, b)| b)
        .collect();
        let n = if self.has(HAS_LAYERS) {
            shadings.len().max(blends.len())
        } else {
            0
        };
        let palette = [
            Rgba::rgb(0.9, 0.5, 0.2),
            Rgba::new(0.3, 0.8, 0.6, 0.8),
            Rgba::rgb(0.2, 0.3, 0.9),
            Rgba::new(1.0, 0.9, 0.7, 0.6),
        ];
        let lights = [
            DVec3::new(-0.5, 0.6, 0.6),
            DVec3::new(0.4, 0.3, 0.9),
            DVec3::new(0.0, -0.7, 0.7),
            DVec3::new(0.7, 0.0, 0.7),
        ];
        let profiles = [
            Profile::HALF_LAMBERT,
            Profile::new(0.1, 0.5, 1.0).expect("valid"),
            Profile::LAMBERT,
            Profile::new(0.3, 0.6, 1.4).expect("valid"),
        ];
        let layers = (0..n)
            .map(|i| Layer {
                light: lights[i % 4],
                shading: shadings[i % shadings.len()],
                profile: profiles[i % 4],
                color: palette[i % 4],
                blend: blends[i % blends.len()],
                shape: self.has(SHAPE).then(|| crate::model::Shape {
                    slope: [0.8, 2.0, 0.3, 5.0][i % 4],
                    offset: [0.5, -0.3, 0.8, 0.2][i % 4],
                    convex: palette[(i + 1) % 4],
                    concave: palette[(i + 3) % 4].map(|x| x * 0.5),
                }),
            })
            .collect();
        let badf = Badf {
            background: Rgba::rgb(0.25, 0.2, 0.3),
            layers,
        };
        let frame = if self.has(VIEW_SPACE) && !self.has(SCREEN) {
            IlluminationFrame::view(bevy::math::DQuat::from_rotation_y(0.3))
        } else {
            IlluminationFrame::world(bevy::math::DQuat::from_rotation_x(-0.2))
        };
        let mut keys = crate::model::Keys::default();
        if self.has(KEYS) {
            keys.level = 3;
            keys.keys = vec![
                crate::model::Key {
                    direction: DVec3::Z,
                    layers: vec![],
                },
                crate::model::Key {
                    direction: DVec3::new(0.3, 0.2, -1.0),
                    layers: vec![crate::model::LayerKey {
                        offset: Some(0.0),
                        fall_off: Some(0.8),
                        cut_off: Some(2.2),
                        color: Some(Rgba::rgb(0.2, 0.9, 0.4)),
                        slope: self.has(SHAPE).then_some(3.0),
                        shape_offset: self.has(SHAPE).then_some(-0.6),
                        concave: self.has(SHAPE).then_some(Rgba::rgb(0.1, 0.1, 0.4)),
                        ..Default::default()
                    }],
                },
            ];
        }
        (badf, frame, keys)
    }
}
