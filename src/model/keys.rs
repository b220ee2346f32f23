//! Directional control in the model (Section 3.4): the values a BADF's layers take at key
//! directions, and the interpolated BADF p(ω) = Σ_k w_k(ω) p^k for given weights.
//!
//! Every layer parameter of Table 1 except blend and shading type may be keyed: light
//! direction, offset, fall-off, cut-off, colour, and the shape features' slope, shape offset
//! and convex/concave colours. A parameter a key leaves out
//! takes the layer's base value at that key, so unkeyed parameters keep their base value
//! everywhere.

use bevy::math::DVec3;
use bevy::reflect::Reflect;
use serde::{Deserialize, Serialize};

use super::axis::KeyAxis;
use super::badf::Badf;
use super::badf::angle_between;
use super::color::Rgba;
use super::error::{BadfError, ErrorKind, Range, Unit, check};
use super::layer::Layer;

/// The most key directions per BADF (the size of the GPU key table).
pub const MAX_KEYS: usize = 8;

/// The default level of the sphere the key weights are solved on: 10 242 vertices, edge
/// ≈ 2.2°; see `docs/keys.md` for the error-against-time table that motivates it.
pub const DEFAULT_KEY_LEVEL: u32 = 5;

/// The finest key sphere level: 10·4⁸ + 2 = 655 362 vertices.
pub const MAX_KEY_LEVEL: u32 = 8;

/// The resolution of the key sphere at each level (rad): the largest angle between two
/// vertices joined by an edge (`keys::KeySphere::max_edge_angle`, tabulated so that key
/// spacing is checked without building the sphere). Two keys closer than this cannot be told
/// apart.
pub const KEY_RESOLUTION: [f64; MAX_KEY_LEVEL as usize + 1] = [
    1.107_148_717_794_090_4,
    6.283_185_307_179_586e-1,
    3.263_662_218_066_085_7e-1,
    1.648_337_032_140_17e-1,
    8.262_746_962_887_21e-2,
    4.134_019_969_865_432e-2,
    2.067_341_228_850_838e-2,
    1.033_712_033_463_994_6e-2,
    5.168_611_945_353_929e-3,
];

/// Checks a key sphere level, `0 ..= MAX_KEY_LEVEL`; path `level`.
fn check_level(level: u32) -> Result<(), BadfError> {
    check(
        "level",
        f64::from(level),
        Range::new(0.0, f64::from(MAX_KEY_LEVEL), Unit::Count),
    )
}

/// Checks a key set's directions for solving their weights at `level`: the level
/// (`0 ..= MAX_KEY_LEVEL`), 1 ..= [`MAX_KEYS`] directions, each finite and non-zero, no two
/// closer than [`KEY_RESOLUTION`] at that level. Returns the unit directions. Paths: `level`,
/// `keys`, `keys[i].direction`.
pub fn key_directions(directions: &[DVec3], level: u32) -> Result<Vec<DVec3>, BadfError> {
    check_level(level)?;
    if directions.is_empty() {
        return Err(BadfError::new("keys", ErrorKind::NoKeys));
    }
    if directions.len() > MAX_KEYS {
        return Err(BadfError::new(
            "keys",
            ErrorKind::TooMany {
                what: "key directions",
                count: directions.len(),
                max: MAX_KEYS,
            },
        ));
    }
    let units = directions
        .iter()
        .enumerate()
        .map(|(k, d)| {
            let len2 = d.length_squared();
            if len2.is_finite() && len2 > 1e-24 {
                Ok(*d / len2.sqrt())
            } else {
                Err(BadfError::new(
                    format!("keys[{k}].direction"),
                    ErrorKind::ZeroVector {
                        value: d.to_array(),
                    },
                ))
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    let resolution = KEY_RESOLUTION[level as usize];
    for a in 0..units.len() {
        for b in a + 1..units.len() {
            let angle = angle_between(units[a], units[b]);
            if angle < resolution {
                return Err(BadfError::new(
                    format!("keys[{b}].direction"),
                    ErrorKind::KeysTooClose {
                        a,
                        b,
                        angle_deg: angle.to_degrees(),
                        resolution_deg: resolution.to_degrees(),
                        level,
                    },
                ));
            }
        }
    }
    Ok(units)
}

/// Which direction ω selects the key weights.
///
/// The first three are constant over a draw (one object seen by one camera), so the plugin
/// finds the weights once per draw (in the vertex stage) and every fragment only blends the
/// keyed layers (Eq. 9). The `…PerPixel` sources take the per-pixel view vector instead: under
/// a perspective camera the look varies across one object, at the cost of the weight lookup
/// in every fragment (`docs/performance.md`: about 3× a 4-layer BADF's main pass on a
/// software renderer). Under an orthographic camera the two readings agree.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Reflect, Serialize, Deserialize)]
#[repr(u32)]
pub enum KeySource {
    /// The illumination frame's main light (its +Z axis) in view space, per camera: the
    /// artistic use, e.g. a different look when lit from behind.
    #[default]
    LightInView = 0,
    /// The camera's direction in world space (its backward axis, towards the eye), per camera:
    /// the scientific use, the look depends on the side of the object the camera sees.
    ViewInWorld = 1,
    /// The camera's direction in the object's own space, per camera and object: a moving
    /// object keeps its look.
    ViewInObject = 2,
    /// The view vector (surface → eye) in world space, per pixel.
    ViewInWorldPerPixel = 3,
    /// The view vector in the object's own space, per pixel.
    ViewInObjectPerPixel = 4,
    /// The direction from the object's origin to its proximity target, in the object's own
    /// space, per draw (the report's "objects proximity relations"): its
    /// `BadfProximityTarget` if it names one, else the nearest entity marked `BadfProximity`
    /// (`crate::keys::proximity`). Without a target (none marked, a named one gone, or one at
    /// the object's origin) ω is the object's +Z, its front, with one warning: the look of an
    /// object whose target is in front of it.
    Proximity = 5,
}

impl KeySource {
    /// Every key source, in declaration order (the discriminant is the shader's code).
    pub const ALL: [KeySource; 6] = [
        Self::LightInView,
        Self::ViewInWorld,
        Self::ViewInObject,
        Self::ViewInWorldPerPixel,
        Self::ViewInObjectPerPixel,
        Self::Proximity,
    ];

    /// Whether ω varies per pixel (else it is constant per draw).
    pub fn per_pixel(self) -> bool {
        matches!(self, Self::ViewInWorldPerPixel | Self::ViewInObjectPerPixel)
    }
}

/// One layer's values at one key; `None` takes the layer's base value.
#[derive(Clone, Debug, Default, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LayerKey {
    /// Direction towards the light (any non-zero length).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub light: Option<DVec3>,
    /// Offset τ (rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub offset: Option<f64>,
    /// Fall-off f (rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fall_off: Option<f64>,
    /// Cut-off c (rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cut_off: Option<f64>,
    /// Colour.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub color: Option<Rgba>,
    /// Shape slope s (units of 1/κ); keying any shape value gives the layer shape features.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub slope: Option<f64>,
    /// Shape offset t (rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shape_offset: Option<f64>,
    /// Convex colour ĉ.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub convex: Option<Rgba>,
    /// Concave colour č.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub concave: Option<Rgba>,
}

impl LayerKey {
    /// Whether this key sets any shape value.
    pub fn keys_shape(&self) -> bool {
        self.slope.is_some()
            || self.shape_offset.is_some()
            || self.convex.is_some()
            || self.concave.is_some()
    }
}

/// A key direction ω_k and the layers' values there.
#[derive(Clone, Debug, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Key {
    /// The key direction ω_k (any non-zero length), in the space of the [`KeySource`].
    pub direction: DVec3,
    /// Values per layer, in layer order; missing trailing layers take their base values.
    #[serde(default)]
    pub layers: Vec<LayerKey>,
}

impl LayerKey {
    /// `under` with this key's values put in.
    pub fn apply(&self, under: &Layer) -> Layer {
        let (k, base) = (self, under);
        let mut layer = base.clone();
        layer.light = k.light.unwrap_or(base.light);
        layer.profile.offset = k.offset.unwrap_or(base.profile.offset);
        layer.profile.fall_off = k.fall_off.unwrap_or(base.profile.fall_off);
        layer.profile.cut_off = k.cut_off.unwrap_or(base.profile.cut_off);
        layer.color = k.color.unwrap_or(base.color);
        if base.shape.is_some() || k.keys_shape() {
            // A layer without shape features keys them from the flat shape of its colour
            // at this key.
            let s = base.shape.unwrap_or(super::Shape::flat(layer.color));
            layer.shape = Some(super::Shape {
                slope: k.slope.unwrap_or(s.slope),
                offset: k.shape_offset.unwrap_or(s.offset),
                convex: k.convex.unwrap_or(s.convex),
                concave: k.concave.unwrap_or(s.concave),
            });
        }
        layer
    }
}

impl Key {
    /// The layer at this key: `base` with this key's values for layer `index` put in.
    pub fn layer(&self, index: usize, base: &Layer) -> Layer {
        match self.layers.get(index) {
            Some(k) => k.apply(base),
            None => base.clone(),
        }
    }
}

/// Key directions of a BADF.
#[derive(Clone, Debug, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Keys {
    /// Which direction selects the weights.
    #[serde(default)]
    pub source: KeySource,
    /// The keys, 1 ..= [`MAX_KEYS`] (an empty list means no directional control).
    #[serde(default)]
    pub keys: Vec<Key>,
    /// Level of the sphere the weights are solved on ([`DEFAULT_KEY_LEVEL`] by default, at
    /// most [`MAX_KEY_LEVEL`]).
    #[serde(default = "default_level")]
    pub level: u32,
    /// Keys along a scalar axis (depth, time or a game value), combined with the key
    /// directions as a tensor product ([`Keys::blend`]); `None`: no axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis: Option<KeyAxis>,
}

fn default_level() -> u32 {
    DEFAULT_KEY_LEVEL
}

impl Default for Keys {
    fn default() -> Self {
        Self {
            source: KeySource::default(),
            keys: Vec::new(),
            level: DEFAULT_KEY_LEVEL,
            axis: None,
        }
    }
}

impl Keys {
    /// Checks everything the weights and the shader rely on: the level, the directions
    /// ([`key_directions`]: count, non-zero, spacing at the level; an empty set is valid and
    /// means no directional control), that no key names more layers than `badf` has, and that
    /// every layer at every key is valid (so any convex combination is valid too). Paths read
    /// `level`, `keys[1].direction`, `keys[0].layers[2].cut_off`, ….
    pub fn validate(&self, badf: &Badf) -> Result<(), BadfError> {
        check_level(self.level)?;
        if !self.keys.is_empty() {
            key_directions(&self.directions(), self.level)?;
        }
        if let Some(axis) = &self.axis {
            self.validate_axis(axis, badf)?;
        }
        for (k, key) in self.keys.iter().enumerate() {
            check_key_layers(&format!("keys[{k}]"), &key.layers, badf, |i, base| {
                key.layer(i, base)
            })?;
        }
        Ok(())
    }

    /// Every key's values per layer, the key directions' then the axis keys': what a layer
    /// added, removed or moved must keep in step.
    pub fn layer_values_mut(&mut self) -> impl Iterator<Item = &mut Vec<LayerKey>> {
        let axis = self.axis.iter_mut().flat_map(|a| a.keys.iter_mut());
        self.keys
            .iter_mut()
            .map(|k| &mut k.layers)
            .chain(axis.map(|k| &mut k.layers))
    }

    /// Whether no key is set: no key direction and no axis.
    pub fn is_empty(&self) -> bool {
        self.keys.is_empty() && self.axis.is_none()
    }

    /// The key directions whose weights are solved: the keys' own, or +Z alone for an axis
    /// without key directions (one key, weight 1 everywhere).
    pub fn directions(&self) -> Vec<DVec3> {
        if self.keys.is_empty() && self.axis.is_some() {
            return vec![DVec3::Z];
        }
        self.keys.iter().map(|k| k.direction).collect()
    }

    /// Whether the key directions' ω is constant over a draw (there are key directions, and
    /// their source is not a `…PerPixel` one): the weights w_k(ω) are then found once per view
    /// × draw.
    pub fn directions_per_draw(&self) -> bool {
        !self.keys.is_empty() && !self.source.per_pixel()
    }

    /// Whether something is blended once per view × draw into the draw's keyed entry: the
    /// whole look when nothing varies per pixel, else (a `Depth` axis with per-draw key
    /// directions) the directions' weights.
    pub fn per_draw_entry(&self) -> bool {
        !self.is_empty() && (!self.per_pixel() || self.directions_per_draw())
    }

    /// The axis, if it is a `Depth` one (blended per pixel).
    pub fn depth_axis(&self) -> Option<&KeyAxis> {
        self.axis.as_ref().filter(|a| a.source.per_pixel())
    }

    /// Whether the blend varies per pixel: a `…PerPixel` key source for key directions, or a
    /// `Depth` axis. Otherwise it is constant over a draw and blended once per view × draw.
    pub fn per_pixel(&self) -> bool {
        (!self.keys.is_empty() && self.source.per_pixel()) || self.depth_axis().is_some()
    }
}

/// Checks one key's values per layer (`values`, at `path`): no more entries than `badf` has
/// layers, and each layer `at(i, base)` (the key's values put in) valid; paths
/// `path.layers`, `path.layers[i].cut_off`.
pub(super) fn check_key_layers(
    path: &str,
    values: &[LayerKey],
    badf: &Badf,
    at: impl Fn(usize, &Layer) -> Layer,
) -> Result<(), BadfError> {
    if values.len() > badf.layers.len() {
        return Err(BadfError::new(
            format!("{path}.layers"),
            ErrorKind::TooMany {
                what: "entries (one per layer)",
                count: values.len(),
                max: badf.layers.len(),
            },
        ));
    }
    for (i, base) in badf.layers.iter().enumerate().take(values.len()) {
        at(i, base)
            .validate()
            .map_err(|e| key_field_error(path, i, e))?;
    }
    Ok(())
}

/// A layer's validation error at a key's layer `i` (`path.layers[i].field`), with the key's own
/// field names (`cut_off`, not `profile.cut_off`; `shape_offset`, not `shape.offset`).
fn key_field_error(path: &str, i: usize, e: BadfError) -> BadfError {
    let field = e.path.strip_prefix("profile.").unwrap_or(&e.path);
    let field = match field.strip_prefix("shape.") {
        Some("offset") => "shape_offset".to_string(),
        Some(f) => f.to_string(),
        None => field.to_string(),
    };
    BadfError::new(format!("{path}.layers[{i}].{field}"), e.kind)
}
