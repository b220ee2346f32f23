//! Directional control (Section 3.4, Appendix B): key directions ω_k and the biharmonic
//! weights w_k(ω) that interpolate layer parameters between them, p(ω) = Σ_k w_k(ω) p^k.
//!
//! [`sphere`]: the tessellated sphere and O(1) point location; [`biharmonic`]: the
//! least-squares solve; [`weights`]: clamping, renormalisation and evaluation.

pub mod biharmonic;
mod error;
mod gpu;
mod keyed;
pub mod sphere;
pub mod weights;

pub use error::KeyError;
pub use gpu::pack_weights;
pub use keyed::{KeyedBadf, key_direction};
pub use sphere::{KeySphere, Location};
pub use weights::{KeyWeights, smooth_step};
