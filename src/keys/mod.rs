//! Directional control (Section 3.4, Appendix B): key directions ω_k and the biharmonic
//! weights w_k(ω) that interpolate layer parameters between them, p(ω) = Σ_k w_k(ω) p^k.
//!
//! [`KeySphere`]: the tessellated sphere and O(1) point location; [`solve`]: the
//! least-squares biharmonic solve; [`KeyWeights`]: clamping, renormalisation and evaluation;
//! [`proximity`]: the targets of [`KeySource::Proximity`](crate::model::KeySource::Proximity);
//! [`BadfValue`]: the game's number for a `Value` key axis.

mod biharmonic;
mod error;
mod gpu;
mod keyed;
pub mod proximity;
mod sphere;
mod value;
mod weights;

pub use biharmonic::{BiharmonicWeights, solve};
pub use error::KeyError;
pub(crate) use gpu::pack_weights;
pub(crate) use gpu::register_shader;
pub use keyed::{KeyObject, KeyedBadf, key_direction};
pub use proximity::{BadfProximity, BadfProximityTarget};
pub use sphere::{KeySphere, Location};
pub use value::BadfValue;
pub use weights::{KeyWeights, smooth_step};
