//! Layer textures: what a layer reads from images besides its scalars (issue 27) — a **ramp**
//! (X-Toon, Barla et al. 2006: α(u) or the colour read from T(u/π, y)), a **MatCap** (a lit
//! sphere indexed by the view-space normal, in MToon 1.0's view frame), and the per-texel
//! **parameter maps** read at the mesh's UVs (a shift map that moves u, as the shape warp of
//! Eq. 8 does, and a mask map that scales ρ).
//!
//! Images are named by asset path; the material binds them (at most
//! [`MAX_LAYER_TEXTURES`] distinct ones per BADF), the reference reads them through a
//! [`TexelSource`]. Texels are taken as stored: a ramp or MatCap PNG holds display-referred
//! sRGB colours, the BADF's colour space, and is loaded without sRGB decoding.

use core::f64::consts::PI;

use bevy::math::{DVec2, DVec3};
use bevy::reflect::Reflect;
use serde::{Deserialize, Serialize};

use super::error::{BadfError, ErrorKind, Range, Unit, check};

/// The most distinct layer textures (image, filter, addressing) one BADF reads: the material's
/// texture slots (bindings 13–20).
pub const MAX_LAYER_TEXTURES: usize = 4;
/// The largest depth-axis distance, world units.
pub const MAX_RAMP_DISTANCE: f64 = 1e9;
/// The orientation axis's exponent range `[MIN_RAMP_EXPONENT, MAX_RAMP_EXPONENT]`.
pub const MIN_RAMP_EXPONENT: f64 = 0.01;
/// See [`MIN_RAMP_EXPONENT`].
pub const MAX_RAMP_EXPONENT: f64 = 100.0;

/// How a layer texture is filtered (its sampler's min and mag filters; no mipmaps: level 0 is
/// read).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Reflect, Serialize, Deserialize)]
pub enum TextureFilter {
    /// Bilinear between the four nearest texels (default).
    #[default]
    Linear,
    /// The nearest texel: hard ramp steps, pixel-art maps.
    Nearest,
}

/// How coordinates outside `[0, 1]` are read; fixed by the use: ramps and MatCaps clamp to
/// the edge, the UV-mapped parameter maps repeat.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Reflect)]
pub enum TextureAddress {
    /// The edge texel.
    ClampToEdge,
    /// Tiled.
    Repeat,
}

/// One texture as a layer reads it: which image, filtered and addressed how. Two uses with
/// the same key share a slot.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Reflect)]
pub struct TextureKey {
    /// The image's asset path (relative to the assets folder), as the preset names it.
    pub image: String,
    /// Its filter.
    pub filter: TextureFilter,
    /// Its addressing.
    pub address: TextureAddress,
}

/// Where the reference reads layer textures: the texel the GPU's sampler returns (level 0,
/// the key's filter and addressing, the image's format decoded as the GPU decodes it).
pub trait TexelSource {
    /// RGBA at `uv` (u right, v down, `[0, 1]` over the image); `None` where the image is
    /// missing or unusable, which the GPU draws as a layer without that texture.
    fn texel(&self, key: &TextureKey, uv: DVec2) -> Option<[f64; 4]>;
}

/// No textures: every layer is drawn without its textures.
pub struct NoTexels;

impl TexelSource for NoTexels {
    fn texel(&self, _: &TextureKey, _: DVec2) -> Option<[f64; 4]> {
        None
    }
}

/// What a ramp's texel replaces.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Reflect, Serialize, Deserialize)]
pub enum RampTarget {
    /// The colour is the layer's × the texel (RGBA, straight), ρ the profile's (default; with
    /// a fill profile this is X-Toon's tone map).
    #[default]
    Color,
    /// ρ is the texel's red channel; the colour is the layer's (a painted profile).
    Profile,
}

/// The ramp's second coordinate y (X-Toon's detail axis).
#[derive(Clone, Copy, Debug, Default, PartialEq, Reflect, Serialize, Deserialize)]
pub enum RampAxis {
    /// y = 0: a 1D ramp (default).
    #[default]
    Flat,
    /// y = log(d / near) / log(far / near) clamped to `[0, 1]`, d the distance to the camera
    /// (world units): X-Toon's depth axis, as the keys' `Depth` axis maps distance.
    Depth {
        /// Where y = 0, world units, `(0, 1e9]`.
        near: f64,
        /// Where y = 1, world units, `(near, 1e9]`.
        far: f64,
    },
    /// y = |n · v|^r: X-Toon's orientation axis (silhouettes at y = 0).
    Orientation {
        /// r, `[0.01, 100]`.
        exponent: f64,
    },
}

impl RampAxis {
    /// y ∈ [0, 1] at distance `distance` from the camera (world units) and `n_dot_v` = n · v.
    pub fn coordinate(&self, distance: f64, n_dot_v: f64) -> f64 {
        match *self {
            Self::Flat => 0.0,
            Self::Depth { near, far } => {
                ((distance.max(1e-30) / near).ln() / (far / near).ln()).clamp(0.0, 1.0)
            }
            Self::Orientation { exponent } => n_dot_v.abs().min(1.0).powf(exponent),
        }
    }
}

/// A ramp: α(u) or the colour read from T(x, y), x = u/π (u after the shape and shift
/// warps, clamped to `[0, π]`), y from [`RampAxis`].
#[derive(Clone, Debug, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ramp {
    /// The ramp image's asset path.
    pub image: String,
    /// Its filter (default linear).
    #[serde(default, skip_serializing_if = "is_default")]
    pub filter: TextureFilter,
    /// What the texel gives (default the colour).
    #[serde(default, skip_serializing_if = "is_default")]
    pub target: RampTarget,
    /// The second coordinate (default a 1D ramp).
    #[serde(default, skip_serializing_if = "is_default")]
    pub axis: RampAxis,
}

/// A MatCap: the layer's colour × T(m) with MToon 1.0's view frame: in view space, with v the
/// direction to the eye, x = normalize(v.z, 0, −v.x), y = v × x, and m = (½ + ½ x · n,
/// ½ − ½ y · n) (the image's top for normals facing up).
#[derive(Clone, Debug, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MatCap {
    /// The MatCap image's asset path.
    pub image: String,
    /// Its filter (default linear).
    #[serde(default, skip_serializing_if = "is_default")]
    pub filter: TextureFilter,
}

/// A shift map: u' = u − s · (2 m(uv) − 1) with m the texel's red channel, before the profile
/// (the mechanism of the shape warp, Eq. 8, painted): m = ½ leaves u, 1 grows the lit side by
/// s, 0 shrinks it.
#[derive(Clone, Debug, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShiftMap {
    /// The map's asset path.
    pub image: String,
    /// Its filter (default linear).
    #[serde(default, skip_serializing_if = "is_default")]
    pub filter: TextureFilter,
    /// s, rad, `[0, π]`.
    pub amount: f64,
}

/// A mask map: ρ × m(uv), m the texel's red channel.
#[derive(Clone, Debug, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaskMap {
    /// The map's asset path.
    pub image: String,
    /// Its filter (default linear).
    #[serde(default, skip_serializing_if = "is_default")]
    pub filter: TextureFilter,
}

/// An SDF face shadow (the face maps of anime characters): the layer's u becomes the light's
/// angle around the object's up axis, and the lit region ends where the map says.
///
/// With the mesh's +Y as up and +Z as forward (VRM's and glTF's front) in world space, l_h the
/// light direction in the object's horizontal plane and θ = angle(forward, l_h) ∈ [0, π] (0:
/// the light in front; π/2 for a light straight above or below), u' = θ − π m + τ, with m the
/// map's red channel at the UVs and τ the profile's offset: the texel is lit (u' ≤ τ) while
/// θ ≤ π m, so m is the light angle (÷ π) at which the painted shadow reaches it. The map is
/// painted for light from the object's right (forward × up, −X of a mesh facing +Z) and read
/// mirrored, at (1 − u, v), for light from its left. The shape warp and a shift map still
/// move u'. A diffuse or specular layer only (its d is not used).
#[derive(Clone, Debug, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaceShadow {
    /// The map's asset path.
    pub image: String,
    /// Its filter (default linear).
    #[serde(default, skip_serializing_if = "is_default")]
    pub filter: TextureFilter,
}

/// θ of [`FaceShadow`] for light direction `l` and the object's `up` and `forward` axes (all
/// in one space; any length), and whether the light is on the object's left (the map is read
/// mirrored).
pub fn face_angle(l: DVec3, up: DVec3, forward: DVec3) -> (f64, bool) {
    let up = up.normalize_or(DVec3::Y);
    let forward = (forward - forward.dot(up) * up).normalize_or(up.any_orthonormal_vector());
    let l = l.normalize_or(forward);
    let h = l - l.dot(up) * up;
    if h.length_squared() < 1e-24 {
        return (PI / 2.0, false);
    }
    let theta = forward.cross(h).length().atan2(forward.dot(h));
    (theta, h.dot(forward.cross(up)) < 0.0)
}

/// Everything a layer reads from textures; all optional (none by default).
#[derive(Clone, Debug, Default, PartialEq, Reflect, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayerTextures {
    /// A ramp ([`Ramp`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ramp: Option<Ramp>,
    /// A MatCap ([`MatCap`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub matcap: Option<MatCap>,
    /// A shift map ([`ShiftMap`]), read at the mesh's UVs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shift_map: Option<ShiftMap>,
    /// A mask map ([`MaskMap`]), read at the mesh's UVs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mask_map: Option<MaskMap>,
    /// An SDF face shadow ([`FaceShadow`]), read at the mesh's UVs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub face_shadow: Option<FaceShadow>,
}

fn is_default<T: Default + PartialEq>(x: &T) -> bool {
    *x == T::default()
}

fn key(image: &str, filter: TextureFilter, address: TextureAddress) -> TextureKey {
    TextureKey {
        image: image.to_string(),
        filter,
        address,
    }
}

impl LayerTextures {
    /// Whether the layer reads no texture.
    pub fn is_empty(&self) -> bool {
        self.ramp.is_none()
            && self.matcap.is_none()
            && self.shift_map.is_none()
            && self.mask_map.is_none()
            && self.face_shadow.is_none()
    }

    /// The ramp's texture key.
    pub fn ramp_key(&self) -> Option<TextureKey> {
        let r = self.ramp.as_ref()?;
        Some(key(&r.image, r.filter, TextureAddress::ClampToEdge))
    }

    /// The MatCap's texture key.
    pub fn matcap_key(&self) -> Option<TextureKey> {
        let m = self.matcap.as_ref()?;
        Some(key(&m.image, m.filter, TextureAddress::ClampToEdge))
    }

    /// The shift map's texture key.
    pub fn shift_key(&self) -> Option<TextureKey> {
        let m = self.shift_map.as_ref()?;
        Some(key(&m.image, m.filter, TextureAddress::Repeat))
    }

    /// The mask map's texture key.
    pub fn mask_key(&self) -> Option<TextureKey> {
        let m = self.mask_map.as_ref()?;
        Some(key(&m.image, m.filter, TextureAddress::Repeat))
    }

    /// The face shadow map's texture key.
    pub fn face_key(&self) -> Option<TextureKey> {
        let m = self.face_shadow.as_ref()?;
        Some(key(&m.image, m.filter, TextureAddress::ClampToEdge))
    }

    /// Every texture the layer reads, with its field's name.
    pub fn keys(&self) -> impl Iterator<Item = (&'static str, TextureKey)> {
        [
            ("ramp", self.ramp_key()),
            ("matcap", self.matcap_key()),
            ("shift_map", self.shift_key()),
            ("mask_map", self.mask_key()),
            ("face_shadow", self.face_key()),
        ]
        .into_iter()
        .filter_map(|(f, k)| k.map(|k| (f, k)))
    }

    /// Checks the images (named) and the ranges: the depth axis's `0 < near < far ≤ 1e9`, the
    /// orientation exponent in `[0.01, 100]`, the shift amount in `[0, π]`. Paths are
    /// relative to the layer (`ramp.axis.far`, `shift_map.amount`, …).
    pub fn validate(&self) -> Result<(), BadfError> {
        for (field, k) in self.keys() {
            if k.image.trim().is_empty() {
                return Err(BadfError::new(
                    format!("{field}.image"),
                    ErrorKind::Unsupported("the image's asset path is empty"),
                ));
            }
        }
        if let Some(r) = &self.ramp {
            match r.axis {
                RampAxis::Flat => {}
                RampAxis::Depth { near, far } => {
                    let unit = Unit::Number;
                    check(
                        "ramp.axis.near",
                        near,
                        Range::open_min(0.0, MAX_RAMP_DISTANCE, unit),
                    )?;
                    let after = Range {
                        min_open: true,
                        ..Range::after("near", near, MAX_RAMP_DISTANCE, unit)
                    };
                    check("ramp.axis.far", far, after)?;
                }
                RampAxis::Orientation { exponent } => {
                    let range = Range::new(MIN_RAMP_EXPONENT, MAX_RAMP_EXPONENT, Unit::Number);
                    check("ramp.axis.exponent", exponent, range)?;
                }
            }
        }
        if let Some(s) = &self.shift_map {
            check(
                "shift_map.amount",
                s.amount,
                Range::new(0.0, PI, Unit::Radian),
            )?;
        }
        Ok(())
    }
}

/// The ramp's coordinates for the parametrization `u` (rad, after the warps; clamped to
/// `[0, π]`) and the axis value `y`.
pub fn ramp_uv(u: f64, y: f64) -> DVec2 {
    let u = if u.is_nan() { 0.0 } else { u.clamp(0.0, PI) };
    DVec2::new(u / PI, y)
}

/// The MatCap's coordinates for the view-space normal `n` and direction to the eye `v` (MToon
/// 1.0's view frame; see [`MatCap`]). Where v has no horizontal part (x undefined) the view's
/// right axis is x.
pub fn matcap_uv(n: DVec3, v: DVec3) -> DVec2 {
    let v = v.normalize_or(DVec3::Z);
    let x = DVec3::new(v.z, 0.0, -v.x).normalize_or(DVec3::X);
    let y = v.cross(x);
    DVec2::new(0.5 + 0.5 * x.dot(n), 0.5 - 0.5 * y.dot(n))
}
