//! The `*.badf.ron` document: what artists write and version. Angles are in degrees, colours
//! are display-referred sRGB as `(r, g, b)`, `(r, g, b, a)` or `"#rrggbb[aa]"`, and everything
//! but `version` is optional.

use core::fmt;

use bevy::color::{ColorToPacked, Srgba};
use serde::de::{self, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::model::{
    AxisSource, Blend, ColorSource, FaceShadow, FrameSpace, KeySource, LightCombine, LightSource,
    MaskMap, MatCap, Ramp, ShadingType, ShiftMap, TextureFilter,
};

/// The format version this build reads and writes.
pub const FORMAT_VERSION: u32 = 1;

/// A preset file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PresetFile {
    /// Format version; must be [`FORMAT_VERSION`].
    pub version: u32,
    /// Display name (the gallery's label); defaults to the file name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Background colour C0; black by default.
    #[serde(default = "black", skip_serializing_if = "is_black")]
    pub background: FileColor,
    /// The illumination frame's defaults.
    #[serde(default, skip_serializing_if = "is_default")]
    pub frame: FrameDef,
    /// Layers, bottom first (at most 16).
    #[serde(default)]
    pub layers: Vec<LayerDef>,
    /// Directional control.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub keys: Option<KeysDef>,
}

/// The illumination frame: `rotation` = (yaw about +Y, pitch about +X, roll about +Z),
/// degrees, applied yaw first.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameDef {
    /// World (default) or View (lights follow the camera).
    #[serde(default)]
    pub space: FrameSpace,
    /// (yaw, pitch, roll) in degrees.
    #[serde(default)]
    pub rotation: (f64, f64, f64),
}

/// One layer; defaults make a Lambert layer lit from the viewer, white, alpha-blended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayerDef {
    /// Shading type (default Diffuse).
    #[serde(default)]
    pub shading: ShadingType,
    /// Direction towards the light (default (0, 0, 1)).
    #[serde(default = "towards_viewer")]
    pub light: (f64, f64, f64),
    /// Offset τ, degrees (default 0).
    #[serde(default)]
    pub offset: f64,
    /// Fall-off f, degrees (default 90).
    #[serde(default = "right_angle")]
    pub fall_off: f64,
    /// Cut-off c, degrees (default 90).
    #[serde(default = "right_angle")]
    pub cut_off: f64,
    /// Colour (default white).
    #[serde(default = "white")]
    pub color: FileColor,
    /// Blend (default Alpha, an image editor's "normal" layer).
    #[serde(default = "alpha")]
    pub blend: Blend,
    /// Shape features (Section 3.3); none by default.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<ShapeDef>,
    /// Where the light comes from: `Frame` (default: `light`, fixed in the illumination
    /// frame), `Sun`, `Channel(n)` (n in 0..=7), `PointLights`, `SpotLights` or `AllLights`
    /// (the scene's lights; `light` is not used).
    #[serde(default, skip_serializing_if = "is_default")]
    pub source: LightSource,
    /// With a scene light: multiply the colour by the light's (default true).
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub tint: bool,
    /// With a scene light: scale the shading by the light's illuminance over the reference
    /// (default true).
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub intensity: bool,
    /// With a scene light: receive its shadows (default true).
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub shadows: bool,
    /// With `PointLights`, `SpotLights` or `AllLights`: how the lights combine — `Sum`
    /// (default: each light adds its band), `Max` (per channel the largest change one light
    /// makes: overlapping lights give one band) or `Dominant` (the layer once, for the light
    /// giving the most illuminance).
    #[serde(default, skip_serializing_if = "is_default")]
    pub combine: LightCombine,
    /// With a scene light and `intensity`: the most illuminance the layer takes from one light,
    /// lux (`(0, 1e12]`; default: no limit), so a light close to the surface gives at most
    /// this over the reference illuminance of the band.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_intensity: Option<f64>,
    /// Where the colour comes from: `Own` (default: `color`) or `TimesBase` (`color` × the
    /// surface's base colour: a textured model's factor × texture × vertex colour).
    #[serde(default, skip_serializing_if = "is_default")]
    pub color_source: ColorSource,
    /// A warp of the layer's parametrization in the surface's tangent frame (a square or split
    /// highlight, a hair sheen); none by default. Needs the mesh's tangents.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub warp: Option<WarpDef>,
    /// A ramp: α(u) or the colour read from a texture at (u/π, y), e.g.
    /// `ramp: (image: "ramps/toon.png", filter: Nearest, target: Profile, axis:
    /// Depth(near: 2, far: 40))`; `target` is `Color` (default) or `Profile`, `axis` `Flat`
    /// (default), `Depth(near, far)` (world units) or `Orientation(exponent)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ramp: Option<Ramp>,
    /// A MatCap: the colour × a texture indexed by the view-space normal, e.g.
    /// `matcap: (image: "matcaps/clay.png")`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub matcap: Option<MatCap>,
    /// A shift map read at the mesh's UVs: u − amount · (2m − 1), amount in degrees
    /// (`[0, 180]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shift_map: Option<ShiftMapDef>,
    /// A mask map read at the mesh's UVs: ρ × m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mask_map: Option<MaskMap>,
    /// An SDF face shadow: u becomes the light's angle around the mesh's up axis and the lit
    /// region ends where the map (at the UVs, mirrored for light from the left) says, e.g.
    /// `face_shadow: (image: "maps/face_sdf.png")`. Diffuse or specular layers.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub face_shadow: Option<FaceShadow>,
}

/// A layer's shift map (`model::ShiftMap`), its amount in degrees.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShiftMapDef {
    /// The map's asset path.
    pub image: String,
    /// Its filter (default `Linear`).
    #[serde(default, skip_serializing_if = "is_default")]
    pub filter: TextureFilter,
    /// The most the map moves u, degrees (`[0, 180]`).
    pub amount: f64,
}

impl ShiftMapDef {
    /// The model's shift map (the amount in radians).
    pub(crate) fn to_model(&self) -> ShiftMap {
        ShiftMap {
            image: self.image.clone(),
            filter: self.filter,
            amount: self.amount.to_radians(),
        }
    }

    /// The file's shift map of the model's (the amount in degrees).
    pub(crate) fn of(m: &ShiftMap) -> Self {
        Self {
            image: m.image.clone(),
            filter: m.filter,
            amount: m.amount.to_degrees(),
        }
    }
}

/// A layer's warp (`model::Warp`), angles in degrees; every field's default changes nothing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WarpDef {
    /// Moves the shape's centre along the tangent and bitangent, degrees (each `[−180, 180]`).
    pub translation: (f64, f64),
    /// Turns the shape about its centre, from the tangent towards the bitangent, degrees
    /// (`[−180, 180]`).
    pub rotation: f64,
    /// Splits the shape in two along each axis: the halves' centres this far either side,
    /// degrees (each `[0, 180]`).
    pub split: (f64, f64),
    /// Multiplies the distance from the centre along each axis (each `[0, 100]`): 2 halves the
    /// shape, 0 stretches it into a band along that axis.
    pub scale: (f64, f64),
    /// 0 round (default) … 1 square isocurves.
    pub squareness: f64,
}

impl Default for WarpDef {
    fn default() -> Self {
        Self {
            translation: (0.0, 0.0),
            rotation: 0.0,
            split: (0.0, 0.0),
            scale: (1.0, 1.0),
            squareness: 0.0,
        }
    }
}

/// A layer's shape features (Eqs. 7–8): colour and shading extent follow the curvature κ.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShapeDef {
    /// Slope s of the concave-to-convex transition, units of 1/κ (`[0, 1e6]`, default 1).
    #[serde(default = "one")]
    pub slope: f64,
    /// Shape offset t, degrees (`[−180, 180]`, default 0): how far the lit region moves into
    /// convexities (and out of concavities).
    #[serde(default)]
    pub offset: f64,
    /// Convex colour (default: the layer's colour).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub convex: Option<FileColor>,
    /// Concave colour (default: the layer's colour).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub concave: Option<FileColor>,
}

/// Key directions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KeysDef {
    /// What selects the weights (default LightInView).
    #[serde(default)]
    pub source: KeySource,
    /// Sphere level of the weights (default 5).
    #[serde(default = "default_level")]
    pub level: u32,
    /// The keys.
    #[serde(default)]
    pub keys: Vec<KeyDef>,
    /// Keys along a scalar axis (depth, time or a game value), combined with the key
    /// directions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis: Option<AxisDef>,
}

/// Keys along a scalar axis: `axis: (source: Depth(near: 2.0, far: 40.0), keys: [...])`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisDef {
    /// Where s comes from: `Depth(near, far)` (world units), `Time(period)` (seconds, the
    /// period optional) or `Value` (the entity's `BadfValue`).
    pub source: AxisSource,
    /// The keys, in increasing order of `at`.
    #[serde(default)]
    pub keys: Vec<AxisKeyDef>,
}

/// One key on a scalar axis and the layers' values there.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisKeyDef {
    /// The key's position: s ∈ [0, 1] (Depth), seconds (Time), a value (Value).
    pub at: f64,
    /// Values per layer, in layer order; `()` keeps the values of the key direction.
    #[serde(default)]
    pub layers: Vec<LayerKeyDef>,
}

/// One key direction and the layers' values there.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KeyDef {
    /// The key direction.
    pub direction: (f64, f64, f64),
    /// Values per layer, in layer order; `()` keeps a layer's base values.
    #[serde(default)]
    pub layers: Vec<LayerKeyDef>,
}

/// A layer's values at a key; omitted fields keep the layer's base value.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayerKeyDef {
    /// Direction towards the light.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub light: Option<(f64, f64, f64)>,
    /// Offset, degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub offset: Option<f64>,
    /// Fall-off, degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fall_off: Option<f64>,
    /// Cut-off, degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cut_off: Option<f64>,
    /// Colour.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color: Option<FileColor>,
    /// Shape slope s (units of 1/κ).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slope: Option<f64>,
    /// Shape offset t, degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape_offset: Option<f64>,
    /// Convex colour.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub convex: Option<FileColor>,
    /// Concave colour.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub concave: Option<FileColor>,
}

/// An sRGB colour with alpha, channels in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FileColor(pub [f64; 4]);

fn black() -> FileColor {
    FileColor([0.0, 0.0, 0.0, 1.0])
}
fn white() -> FileColor {
    FileColor([1.0; 4])
}
fn is_black(c: &FileColor) -> bool {
    *c == black()
}
fn yes() -> bool {
    true
}
fn is_true(b: &bool) -> bool {
    *b
}
fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
}
fn towards_viewer() -> (f64, f64, f64) {
    (0.0, 0.0, 1.0)
}
fn one() -> f64 {
    1.0
}
fn right_angle() -> f64 {
    90.0
}
fn alpha() -> Blend {
    Blend::Alpha
}
fn default_level() -> u32 {
    crate::model::DEFAULT_KEY_LEVEL
}

impl Serialize for FileColor {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let [r, g, b, a] = self.0;
        if a == 1.0 {
            (r, g, b).serialize(s)
        } else {
            (r, g, b, a).serialize(s)
        }
    }
}

impl<'de> Deserialize<'de> for FileColor {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(ColorVisitor)
    }
}

struct ColorVisitor;

impl<'de> Visitor<'de> for ColorVisitor {
    type Value = FileColor;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a colour: (r, g, b), (r, g, b, a) with channels in [0, 1], or \"#rrggbb[aa]\" (also \"#rgb[a]\")")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<FileColor, A::Error> {
        let mut c = [1.0; 4];
        let mut n = 0;
        while let Some(x) = seq.next_element::<f64>()? {
            if n == 4 {
                return Err(de::Error::invalid_length(5, &self));
            }
            c[n] = x;
            n += 1;
        }
        if n < 3 {
            return Err(de::Error::invalid_length(n, &self));
        }
        Ok(FileColor(c))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<FileColor, E> {
        // Bevy's parser (`#rgb`, `#rgba`, `#rrggbb`, `#rrggbbaa`); the bytes it read are
        // recovered exactly and divided by 255 in f64.
        let srgba = v
            .strip_prefix('#')
            .and_then(|hex| Srgba::hex(hex).ok())
            .ok_or_else(|| E::invalid_value(de::Unexpected::Str(v), &self))?;
        Ok(FileColor(srgba.to_u8_array().map(|b| f64::from(b) / 255.0)))
    }
}
