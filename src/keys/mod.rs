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
pub use sphere::{KeySphere, Location, MAX_EDGE_ANGLE, MAX_LEVEL};
pub use weights::{KeyWeights, check_keys, check_spacing, smooth_step};

pub use crate::model::MAX_KEYS;

/// The default sphere level: 10 242 vertices, edge ≈ 2.2°; see `docs/keys.md` for the
/// error-against-time table that motivates it.
pub const DEFAULT_LEVEL: u32 = 5;
