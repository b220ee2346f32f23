//! Presets: the `*.badf.ron` format (angles in degrees, as artists think), parsed and
//! validated with errors that say file, line:column and field path, and written back. This
//! module is the format alone; [`crate::loader`] makes Bevy assets of it.

mod convert;
mod error;
pub mod locate;
pub mod schema;

pub use convert::{Preset, parse_preset};
pub use error::{FieldError, PresetError, PresetProblem};
pub use schema::{FORMAT_VERSION, PresetFile};
