//! The editor's actions on the scalar key axis: its source and keys (document edits), a key
//! added at the current depth, time or value, and the preview value of a `Value` axis.

use bevy::prelude::*;

use super::action::EditorAction;
use super::document::EditorDocument;
use super::error::EditError;
use super::state::BadfEditor;
use crate::model::AxisSource;

/// The current s on the document's axis (`None` without one): for `Depth` from the distance
/// between `camera` and `object`, for `Time` from `seconds`, for `Value` the editor's
/// [`BadfEditor::axis_value`].
pub fn current_axis_s(
    editor: &BadfEditor,
    camera: &GlobalTransform,
    object: &GlobalTransform,
    seconds: f64,
) -> Option<f64> {
    let source = editor.document.axis_source()?;
    let input = match source {
        AxisSource::Depth { .. } => camera.translation().distance(object.translation()).into(),
        AxisSource::Time { .. } => seconds,
        AxisSource::Value => f64::from(editor.axis_value),
    };
    source.s(input)
}

/// [`EditorAction::AddAxisKeyHere`] and [`EditorAction::SetAxisValue`], with the editor's
/// camera, the object it looks at and Bevy's clock.
pub(super) fn apply_axis_view(
    action: EditorAction,
    editor: &mut BadfEditor,
    (camera, object, seconds): (&GlobalTransform, &GlobalTransform, f64),
) -> Result<String, EditError> {
    match action {
        EditorAction::AddAxisKeyHere => {
            let Some(s) = current_axis_s(editor, camera, object, seconds) else {
                return Err(EditError::NoSuch {
                    what: "key axis",
                    index: 0,
                    count: 0,
                });
            };
            let m = editor.document.add_axis_key(s)?;
            Ok(format!("added axis key {m} at {s:.3}"))
        }
        EditorAction::SetAxisValue(v) => {
            if !v.is_finite() {
                return Err(EditError::Invalid(crate::preset::FieldError {
                    path: "axis value".into(),
                    problem: crate::preset::PresetProblem::Invalid(
                        crate::model::ErrorKind::NotFinite { value: v.into() },
                    ),
                }));
            }
            editor.axis_value = v;
            Ok(format!("previewing value {v}"))
        }
        other => unreachable!("not an axis view action: {other:?}"),
    }
}

/// The document edits of the axis: its source, keys added and removed, the selected key.
pub(super) fn edit_axis(
    doc: &mut EditorDocument,
    action: EditorAction,
) -> Result<String, EditError> {
    Ok(match action {
        EditorAction::SetAxisSource(source) => {
            doc.set_axis_source(source)?;
            match source {
                Some(s) => format!("keys along a {} axis", s.name()),
                None => "no key axis".into(),
            }
        }
        EditorAction::AddAxisKey(at) => {
            let m = doc.add_axis_key(at)?;
            format!("added axis key {m} at {at}")
        }
        EditorAction::RemoveAxisKey(m) => {
            doc.remove_axis_key(m)?;
            format!("removed axis key {m}")
        }
        EditorAction::SelectAxisKey(m) => {
            doc.select_axis_key(m)?;
            match m {
                Some(m) => format!("editing axis key {m}"),
                None => "editing the base values".into(),
            }
        }
        other => unreachable!("not an axis edit: {other:?}"),
    })
}
