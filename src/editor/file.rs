//! The document's file: open, save (atomically, keeping the file's comments and layout), and
//! whether there are unsaved changes.

use std::path::{Path, PathBuf};

use super::document::EditorDocument;
use super::error::EditError;
use crate::preset::{PresetFile, parse_preset, rewrite};

impl EditorDocument {
    /// Reads and validates the preset file at `path`; its errors carry file, line:column and
    /// field.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, EditError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| EditError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let preset = parse_preset(&text, &path.display().to_string()).map_err(EditError::Preset)?;
        let mut doc = Self::new(preset.clone());
        doc.saved = Some(preset.clone());
        doc.path = Some(path.to_path_buf());
        doc.set_source(text, preset);
        Ok(doc)
    }

    /// The file the document was loaded from or last saved to.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// Whether the preset differs from the file (or, for [`EditorDocument::starter`], from
    /// how it started). A document made with [`EditorDocument::new`] counts as changed until
    /// saved.
    pub fn is_dirty(&self) -> bool {
        self.saved.as_ref() != Some(&self.preset)
    }

    /// The preset file's text for the document. For a document opened from a file (or saved
    /// once) it is that file's text with the edits made since written in
    /// ([`crate::preset::rewrite`]): its comments, layout, field order, hex colours and
    /// omitted defaults stay wherever they still apply, the comments of a moved layer move
    /// with it and those of a removed one go, and an unchanged document gives the text back
    /// byte for byte. Otherwise it is [`PresetFile::to_ron`]'s text.
    pub fn to_ron(&self) -> String {
        match &self.source {
            Some(s) => rewrite(
                &s.text,
                &s.preset,
                &self.preset,
                &self.layer_origin,
                &self.key_origin,
            ),
            None => PresetFile::from_preset(&self.preset).to_ron(),
        }
    }

    /// Writes the document ([`EditorDocument::to_ron`]) to `path` (or to its own file with
    /// `None`) and remembers it as saved; the text written is what later saves write over.
    /// The text is written to a temporary file beside the target and renamed over it, so a
    /// failed save never leaves a half-written preset.
    pub fn save(&mut self, path: Option<&Path>) -> Result<PathBuf, EditError> {
        let path = path
            .map(Path::to_path_buf)
            .or_else(|| self.path.clone())
            .ok_or(EditError::NoPath)?;
        let io = |e: std::io::Error| EditError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        };
        let tmp = path.with_extension("ron.tmp");
        let text = self.to_ron();
        std::fs::write(&tmp, &text).map_err(io)?;
        std::fs::rename(&tmp, &path).map_err(io)?;
        self.saved = Some(self.preset.clone());
        self.path = Some(path.clone());
        // The text loads back as the preset (to the last bit of the degree ↔ radian
        // conversion), and comparing with the preset it was written for keeps what stays
        // unchanged byte for byte next time.
        self.set_source(text, self.preset.clone());
        Ok(path)
    }
}
