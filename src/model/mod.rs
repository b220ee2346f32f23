//! The paper's math, with no render types: profiles (Eq. 5, 10, 11), layers and blends
//! (Eq. 2, 4), shape features (Eqs. 7–8), key directions (Eq. 9) and scalar key axes (depth,
//! time, a game value; their tensor product with the directions), the illumination frame, the
//! f64 reference evaluator [`Badf::eval_with_curvature`], and validation ([`validate`], the
//! one entry point every consumer uses; errors are typed values, [`BadfError`]). The f32
//! preparation the GPU consumes is `material::prepare`.

mod axis;
mod badf;
mod color;
mod combine;
mod error;
mod frame;
mod key_blend;
mod keys;
mod layer;
mod light;
mod overrides;
mod point;
mod profile;
mod shape;
mod texture;
mod warp;

pub use axis::{
    AxisKey, AxisSource, KeyAxis, MAX_AXIS_EXTENT, MAX_AXIS_KEYS, MAX_AXIS_VALUE, axis_weights,
};
pub use badf::{Badf, angle_between, validate};
pub use color::{Rgba, linear_to_srgb, srgb_to_linear};
pub use combine::LightCombine;
pub use error::{BadfError, ErrorKind, Range, Unit, check};
pub use frame::{EvalContext, FrameSpace, IlluminationFrame};
pub use keys::{
    DEFAULT_KEY_LEVEL, KEY_RESOLUTION, Key, KeySource, Keys, LayerKey, MAX_KEY_LEVEL, MAX_KEYS,
    key_directions,
};
pub use layer::{Blend, Channel, ColorSource, Layer, ShadingType};
pub use light::{
    DEFAULT_REFERENCE_ILLUMINANCE, LightKind, LightSample, LightSource, LitPoint, MAX_CHANNELS,
    MAX_ILLUMINANCE, ModelLight, SceneLight, distance_attenuation, spot_attenuation,
};
pub use overrides::{LayerOverride, MAX_COLOR_SCALE, validate_overrides};
pub use point::SurfacePoint;
pub use profile::{Profile, ProfileConstants, bias, exponent};
pub use shape::{MAX_SLOPE, Shape};
pub use texture::{
    FaceShadow, LayerTextures, MAX_LAYER_TEXTURES, MAX_RAMP_DISTANCE, MAX_RAMP_EXPONENT,
    MIN_RAMP_EXPONENT, MaskMap, MatCap, NoTexels, Ramp, RampAxis, RampTarget, ShiftMap,
    TexelSource, TextureAddress, TextureFilter, TextureKey, face_angle, matcap_uv, ramp_uv,
};
pub use warp::{MAX_WARP_SCALE, MIN_TANGENT_SQUARED, Warp, carry, tangent_frame};

/// The most layers one BADF may have: the size of the GPU layer array.
pub const MAX_LAYERS: usize = 16;
