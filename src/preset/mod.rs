//! Presets: the `*.badf.ron` format (angles in degrees, as artists think), parsed and
//! validated with errors that say file, line:column and field path, and written back (over the
//! file it came from with [`rewrite`], which keeps its comments and layout). This module is the
//! format alone; [`crate::loader`] makes Bevy assets of it.

mod convert;
mod edit;
mod error;
mod locate;
mod ron_tree;
mod schema;

pub use convert::{FRAME_ANGLE_STEP_DEGREES, Preset, parse_preset, round_frame_rotation};
pub use edit::rewrite;
pub use error::{FieldError, PresetError, PresetProblem};
pub use locate::{Position, locate, offset_of, path_at, position};
pub use schema::{
    FORMAT_VERSION, FileColor, FrameDef, KeyDef, KeysDef, LayerDef, LayerKeyDef, PresetFile,
    ShapeDef, ShiftMapDef, WarpDef,
};
