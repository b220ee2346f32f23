//! What an editor UI (or a test, or a script) asks for: [`EditorAction`] messages, applied to
//! the [`BadfEditor`] resource once per frame, with unsaved-change protection for the actions
//! that would lose edits.

use std::path::PathBuf;

use bevy::ecs::system::SystemParam;
use bevy::math::{DQuat, DVec3};
use bevy::prelude::*;

use super::document::EditorDocument;
use super::error::EditError;
use super::param::ProfileParam;
use super::state::{BadfEditor, EditorCamera, EditorStatus, EditorTarget};
use crate::keys::key_direction;
use crate::model::{AxisSource, EvalContext, FrameSpace, KeySource, Layer, Rgba, SceneLight};

/// One change to the edited preset or to the editor's view of it. Send it as a Bevy message;
/// [`BadfEditor::status`] says how it went.
#[derive(Message, Clone, Debug, PartialEq)]
pub enum EditorAction {
    /// Inserts a layer at `index` (bottom first; `None`: on top) and selects it.
    AddLayer {
        /// Where (`None`: on top).
        index: Option<usize>,
        /// The new layer.
        layer: Layer,
    },
    /// Removes a layer.
    RemoveLayer(usize),
    /// Moves a layer from one position to another.
    MoveLayer {
        /// Its index now.
        from: usize,
        /// Its index after the move.
        to: usize,
    },
    /// Mutes or unmutes a layer (view only; still saved).
    SetMuted {
        /// The layer.
        layer: usize,
        /// Muted or not.
        muted: bool,
    },
    /// Solos a layer, or ends solo with `None` (view only).
    SetSolo(Option<usize>),
    /// Selects the layer the panels and isocurves show.
    SelectLayer(Option<usize>),
    /// Selects the key that layer edits write to (`None`: the base values). With keys on the
    /// light (`KeySource::LightInView`) the illumination frame is also turned so that the key
    /// direction is the current one: the key is edited where it applies in full. (With keys on
    /// the view, orbit the camera there.)
    SelectKey(Option<usize>),
    /// Replaces a layer as the editor shows it (the base values, or the selected key's).
    SetLayer {
        /// The layer.
        index: usize,
        /// Its new values.
        layer: Layer,
    },
    /// Binds a layer to a light: the illumination frame's fixed direction or one of the
    /// scene's lights, with tint, intensity and shadows (see
    /// [`EditorDocument::set_light_binding`]; a channel out of range is refused).
    SetLightBinding {
        /// The layer.
        layer: usize,
        /// Its new binding.
        binding: SceneLight,
    },
    /// Sets one profile parameter (rad), pushing the others along: an isocurve dragged to the
    /// surface point where u = `value`.
    DragIsocurve {
        /// The layer.
        layer: usize,
        /// Which isocurve.
        param: ProfileParam,
        /// The new value of u there (rad, clamped to [0, π]).
        value: f64,
    },
    /// Turns the illumination frame by a rotation (applied after the current one).
    RotateFrame(DQuat),
    /// Adds a key at the current key direction ω (the illumination frame's main light in view
    /// space, or the view direction, as the keys' source says) seen by the editor's camera.
    AddKeyHere,
    /// Adds a key at a given direction (in the source's space).
    AddKey(DVec3),
    /// Removes a key.
    RemoveKey(usize),
    /// Chooses what selects the key weights.
    SetKeySource(KeySource),
    /// Gives the keys a scalar axis of this source (`None`: removes the axis and its keys);
    /// see [`EditorDocument::set_axis_source`].
    SetAxisSource(Option<AxisSource>),
    /// Adds an axis key at the current s: the editor camera's distance to the object for
    /// `Depth`, Bevy's clock for `Time`, [`BadfEditor::axis_value`] for `Value`.
    AddAxisKeyHere,
    /// Adds an axis key at a given s (in the axis' unit).
    AddAxisKey(f64),
    /// Removes an axis key.
    RemoveAxisKey(usize),
    /// Selects the axis key that layer edits write to (`None`: none).
    SelectAxisKey(Option<usize>),
    /// Sets the preview value of a `Value` axis ([`BadfEditor::axis_value`]; finite).
    SetAxisValue(f32),
    /// Shows the measured curvature instead of the shading.
    SetCurvatureView(bool),
    /// Renames the preset.
    Rename(String),
    /// Sets the background colour C₀ (sRGB, straight alpha, each channel in [0, 1]).
    SetBackground(Rgba),
    /// Saves to `path`, or to the document's own file with `None`.
    Save(Option<PathBuf>),
    /// Opens a preset file. With unsaved changes and `discard: false` this waits for
    /// [`EditorAction::Confirm`] (see [`BadfEditor::pending`]).
    Load {
        /// The file.
        path: PathBuf,
        /// Drop unsaved changes without asking.
        discard: bool,
    },
    /// Starts a new document from the one-layer starting point (asks first, as `Load`).
    New {
        /// Drop unsaved changes without asking.
        discard: bool,
    },
    /// Exits the app (asks first, as `Load`).
    Quit {
        /// Drop unsaved changes without asking.
        discard: bool,
    },
    /// Carries out the pending action, dropping the unsaved changes.
    Confirm,
    /// Forgets the pending action; the changes stay.
    Cancel,
}

/// The current key direction ω for the document's key source, seen from `camera` looking at an
/// object with `object` transform.
pub fn current_key_direction(
    editor: &BadfEditor,
    camera: &GlobalTransform,
    object: &GlobalTransform,
) -> DVec3 {
    let preset = editor.document.preset();
    let (_, cam_rot, cam_pos) = camera.to_scale_rotation_translation();
    let (_, obj_rot, obj_pos) = object.to_scale_rotation_translation();
    let ctx = EvalContext {
        frame: preset.frame,
        world_from_view: cam_rot.as_dquat(),
    };
    let v = (cam_pos - obj_pos).as_dvec3();
    key_direction(preset.keys.source, v, &ctx, obj_rot.as_dquat())
}

/// The [`EditorCamera`], else the first 3D camera, else the identity.
fn editor_camera(
    cameras: &Query<(&GlobalTransform, Has<EditorCamera>), With<Camera3d>>,
) -> GlobalTransform {
    cameras
        .iter()
        .max_by_key(|(_, marked)| *marked)
        .map(|(t, _)| *t)
        .unwrap_or_default()
}

fn needs_confirmation(editor: &BadfEditor, discard: bool) -> bool {
    !discard && editor.document.is_dirty()
}

/// What actions read and write besides the document: the editor's camera and target, and the
/// app's exit.
#[derive(SystemParam)]
pub(crate) struct Scene<'w, 's> {
    cameras: Query<'w, 's, (&'static GlobalTransform, Has<EditorCamera>), With<Camera3d>>,
    targets: Query<'w, 's, &'static GlobalTransform, With<EditorTarget>>,
    exit: MessageWriter<'w, AppExit>,
    time: Option<Res<'w, Time>>,
}

/// Applies this frame's [`EditorAction`]s in order.
pub(crate) fn apply_editor_actions(
    mut actions: MessageReader<EditorAction>,
    mut editor: ResMut<BadfEditor>,
    mut scene: Scene,
) {
    for action in actions.read() {
        let result = apply(action.clone(), &mut editor, &mut scene);
        editor.status = Some(match result {
            Ok(message) => EditorStatus::Done(message),
            Err(e) => {
                warn!("badf editor: {e}");
                EditorStatus::Failed(e.to_string())
            }
        });
    }
}

fn apply(
    action: EditorAction,
    editor: &mut BadfEditor,
    scene: &mut Scene,
) -> Result<String, EditError> {
    match action {
        EditorAction::SelectKey(k) => select_key(editor, k, &scene.cameras),
        EditorAction::AddKeyHere => {
            let camera = editor_camera(&scene.cameras);
            let object = scene.targets.iter().next().copied().unwrap_or_default();
            let omega = current_key_direction(editor, &camera, &object);
            let k = editor.document.add_key(omega)?;
            Ok(format!(
                "added key {k} at ({:.2}, {:.2}, {:.2})",
                omega.x, omega.y, omega.z
            ))
        }
        EditorAction::AddAxisKeyHere | EditorAction::SetAxisValue(_) => {
            let camera = editor_camera(&scene.cameras);
            let object = scene.targets.iter().next().copied().unwrap_or_default();
            let seconds = scene.time.as_ref().map_or(0.0, |t| t.elapsed_secs_f64());
            super::axis_action::apply_axis_view(action, editor, (&camera, &object, seconds))
        }
        EditorAction::SetCurvatureView(on) => {
            editor.curvature_view = on;
            Ok(String::new())
        }
        EditorAction::Save(_)
        | EditorAction::Load { .. }
        | EditorAction::New { .. }
        | EditorAction::Quit { .. }
        | EditorAction::Confirm
        | EditorAction::Cancel => apply_session(action, editor, scene),
        edit => edit_document(&mut editor.document, edit),
    }
}

/// Selects key `k` (or the base values); selecting a light-keyed key turns the illumination
/// frame so its main light points along the key, where the key applies in full.
fn select_key(
    editor: &mut BadfEditor,
    k: Option<usize>,
    cameras: &Query<(&GlobalTransform, Has<EditorCamera>), With<Camera3d>>,
) -> Result<String, EditError> {
    let doc = &mut editor.document;
    doc.select_key(k)?;
    let Some(k) = k else {
        return Ok("editing the base values".into());
    };
    if doc.preset().keys.source == KeySource::LightInView {
        let world_from_view = editor_camera(cameras).rotation().as_dquat();
        let target = doc.preset().keys.keys[k].direction.normalize_or(DVec3::Z);
        doc.edit(|p| {
            let main = p.frame.rotation * DVec3::Z;
            let want = match p.frame.space {
                FrameSpace::World => world_from_view * target,
                FrameSpace::View => target,
            };
            p.frame.rotation =
                (DQuat::from_rotation_arc(main.normalize(), want) * p.frame.rotation).normalize();
        })?;
    }
    Ok(format!("editing key {k}"))
}

/// The edits of the document itself: layers, keys, parameters, the frame, name, background.
fn edit_document(doc: &mut EditorDocument, action: EditorAction) -> Result<String, EditError> {
    Ok(match action {
        EditorAction::AddLayer { index, layer } => {
            let i = doc.add_layer(index.unwrap_or(usize::MAX), layer)?;
            format!("added layer {i}")
        }
        EditorAction::RemoveLayer(i) => {
            doc.remove_layer(i)?;
            format!("removed layer {i}")
        }
        EditorAction::MoveLayer { from, to } => {
            doc.move_layer(from, to)?;
            format!("moved layer {from} to {to}")
        }
        EditorAction::SetMuted { layer, muted } => {
            doc.set_muted(layer, muted)?;
            format!("layer {layer} {}", if muted { "muted" } else { "unmuted" })
        }
        EditorAction::SetSolo(solo) => {
            doc.set_solo(solo)?;
            solo.map_or("solo off".into(), |i| format!("layer {i} soloed"))
        }
        EditorAction::SelectLayer(i) => {
            doc.select_layer(i)?;
            String::new()
        }
        EditorAction::SetLayer { index, layer } => {
            doc.set_layer(index, layer)?;
            String::new()
        }
        EditorAction::SetLightBinding { layer, binding } => {
            doc.set_light_binding(layer, binding)?;
            if binding.source.is_scene() {
                format!("layer {layer} lit by {}", super::binding_name(&binding))
            } else {
                format!("layer {layer} lit from its direction in the frame")
            }
        }
        EditorAction::DragIsocurve {
            layer,
            param,
            value,
        } => {
            doc.set_profile_param(layer, param, value)?;
            format!("{} = {:.1}°", param.name(), value.to_degrees())
        }
        EditorAction::RotateFrame(q) => {
            doc.rotate_frame(q)?;
            String::new()
        }
        EditorAction::AddKey(dir) => {
            let k = doc.add_key(dir)?;
            format!("added key {k}")
        }
        EditorAction::RemoveKey(k) => {
            doc.remove_key(k)?;
            format!("removed key {k}")
        }
        EditorAction::SetKeySource(source) => {
            doc.edit(|p| p.keys.source = source)?;
            format!("keys follow {source:?}")
        }
        EditorAction::SetAxisSource(_)
        | EditorAction::AddAxisKey(_)
        | EditorAction::RemoveAxisKey(_)
        | EditorAction::SelectAxisKey(_) => super::axis_action::edit_axis(doc, action)?,
        EditorAction::Rename(name) => {
            doc.rename(name)?;
            String::new()
        }
        EditorAction::SetBackground(c) => {
            doc.edit(|p| p.badf.background = c)?;
            String::new()
        }
        // The session's and the scene's actions are handled by `apply`.
        _ => String::new(),
    })
}

/// Save, load, new, quit, and the confirmation of the ones that would lose unsaved changes.
fn apply_session(
    action: EditorAction,
    editor: &mut BadfEditor,
    scene: &mut Scene,
) -> Result<String, EditError> {
    const ASK: &str = "unsaved changes: confirm to discard them";
    Ok(match action {
        EditorAction::Save(path) => {
            let path = editor.document.save(path.as_deref())?;
            format!("saved {}", path.display())
        }
        EditorAction::Load { path, discard } => {
            if needs_confirmation(editor, discard) {
                editor.pending = Some(EditorAction::Load {
                    path,
                    discard: true,
                });
                return Ok(ASK.into());
            }
            editor.document = EditorDocument::open(&path)?;
            format!("opened {}", path.display())
        }
        EditorAction::New { discard } => {
            if needs_confirmation(editor, discard) {
                editor.pending = Some(EditorAction::New { discard: true });
                return Ok(ASK.into());
            }
            editor.document = EditorDocument::starter();
            "new document".into()
        }
        EditorAction::Quit { discard } => {
            if needs_confirmation(editor, discard) {
                editor.pending = Some(EditorAction::Quit { discard: true });
                return Ok(ASK.into());
            }
            scene.exit.write(AppExit::Success);
            "quitting".into()
        }
        EditorAction::Confirm => match editor.pending.take() {
            Some(pending) => apply(pending, editor, scene)?,
            None => String::new(),
        },
        EditorAction::Cancel => {
            editor.pending = None;
            "kept the changes".into()
        }
        _ => String::new(),
    })
}
