//! The paper's math, with no render types: profiles (Eq. 5, 10, 11), layers and blends
//! (Eq. 2, 4), shape features (Eqs. 7–8), the illumination frame, the f64 reference evaluator
//! [`Badf::eval_with_curvature`], and the f32 preparation the GPU consumes ([`prepare`]).

mod badf;
mod color;
mod error;
mod frame;
mod keys;
mod layer;
mod prepare;
mod profile;
mod serde_glam;
mod shape;

pub(crate) use serde_glam::{serde_quat, serde_vec3};

pub use badf::{Badf, angle_between};
pub use color::{Rgba, linear_to_srgb, srgb_to_linear};
pub use error::{BadfError, ErrorKind};
pub use frame::{EvalContext, FrameSpace, IlluminationFrame, normalize_or};
pub use keys::{Key, KeySource, Keys, LayerKey, MAX_KEYS};
pub use layer::{Blend, Layer, ShadingType};
pub use prepare::{
    MAX_EXPONENT, MAX_TRANSITION_ARGUMENT, PreparedBadf, PreparedKeyLayer, PreparedKeys,
    PreparedLayer, STEP_WIDTH, blend_code, eval_prepared, eval_prepared_with_curvature, prepare,
    prepare_keys, safe_normalize, shading_code,
};
pub use profile::{Profile, ProfileConstants, bias, exponent};
pub use shape::{MAX_SLOPE, Shape};

/// The most layers one BADF may have: the size of the GPU layer array.
pub const MAX_LAYERS: usize = 16;
