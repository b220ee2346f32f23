//! Presets: the `*.badf.ron` asset format (angles in degrees, as artists think), its loader
//! with errors that say file, line:column and field path, and saving.

mod convert;
mod error;
mod loader;
pub mod locate;
pub mod schema;

pub use convert::{Preset, parse_preset};
pub use error::PresetError;
pub use loader::{BadfPreset, BadfPresetLoader};
pub use schema::{FORMAT_VERSION, PresetFile};
