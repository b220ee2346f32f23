//! The editor's state: the [`BadfEditor`] resource (the document, the last action's outcome,
//! an action waiting for confirmation, the view toggles) and the marker components of the
//! entities it works with.

use bevy::prelude::*;

use super::action::EditorAction;
use super::document::EditorDocument;

/// The outcome of the last action.
#[derive(Clone, Debug, PartialEq)]
pub enum EditorStatus {
    /// Done, with what to tell the user.
    Done(String),
    /// Refused or failed; the document is unchanged. What and where.
    Failed(String),
}

/// The editor's state: the document, the last action's outcome, an action waiting for the user
/// to confirm that unsaved changes may go, and the view toggles.
#[derive(Resource, Clone, Debug)]
pub struct BadfEditor {
    /// The preset being edited.
    pub document: EditorDocument,
    /// How the last action went (`None` before the first).
    pub status: Option<EditorStatus>,
    /// `Load`, `New` or `Quit` asked for with unsaved changes: carried out on
    /// [`EditorAction::Confirm`], dropped on [`EditorAction::Cancel`].
    pub pending: Option<EditorAction>,
    /// Draw the measured curvature ([`crate::material::BadfDebugView::Curvature`]) instead of
    /// the shading.
    pub curvature_view: bool,
    /// The value the previewed objects take for a look keyed along a `Value` axis (their
    /// [`BadfValue`](crate::keys::BadfValue)), and where
    /// [`EditorAction::AddAxisKeyHere`] puts a key on such an axis.
    pub axis_value: f32,
}

impl BadfEditor {
    /// An editor on `document`.
    pub fn new(document: EditorDocument) -> Self {
        Self {
            document,
            status: None,
            pending: None,
            curvature_view: false,
            axis_value: 0.0,
        }
    }
}

impl Default for BadfEditor {
    fn default() -> Self {
        Self::new(EditorDocument::starter())
    }
}

/// Marks the mesh entities whose [`BadfMaterial`](crate::material::BadfMaterial) shows the
/// document; the first one is also the object keys are measured against.
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct EditorTarget;

/// Marks the camera the editor works with (key directions, isocurves). Without one, the first
/// 3D camera.
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct EditorCamera;
