//! Interactive editing of a BADF, UI-free: the document (a preset, its file, unsaved changes,
//! mute and solo), the [`EditorAction`] messages that change it, the isocurve widgets of
//! Figure 3 on a mesh, and the system that shows the document on [`EditorTarget`] entities.
//!
//! The `editor` example puts an egui UI on top; tests and tools drive the same state by writing
//! [`EditorAction`]s:
//!
//! ```no_run
//! use bevy::prelude::*;
//! use bevy_badf::editor::{BadfEditorPlugin, EditorAction, ProfileParam};
//! # let mut app = App::new();
//! app.add_plugins(BadfEditorPlugin);
//! app.world_mut().write_message(EditorAction::DragIsocurve {
//!     layer: 0,
//!     param: ProfileParam::Offset,
//!     value: 20f64.to_radians(),
//! });
//! ```

mod action;
mod axis_action;
mod document;
mod error;
mod file;
mod isocurve;
mod light;
mod param;
mod state;

pub use action::{EditorAction, current_key_direction};
pub use axis_action::current_axis_s;
pub use document::EditorDocument;
pub use error::EditError;
pub use isocurve::{SurfaceHit, SurfaceMesh, SurfaceMeshError, nearest_isocurve, parameter_at};
pub use light::{binding_name, fixed_light_equivalent, light_sources, source_name};
pub use param::ProfileParam;
pub use state::{BadfEditor, EditorCamera, EditorStatus, EditorTarget};

use bevy::prelude::*;
use bevy::window::WindowCloseRequested;

use crate::material::{BadfDebugView, BadfMaterial};

/// Adds the [`BadfEditor`] resource (a one-layer starting document unless one is inserted
/// first), the [`EditorAction`] message, and the systems that apply actions and show the
/// document on every [`EditorTarget`]. Needs [`crate::BadfPlugin`].
///
/// A window close request becomes [`EditorAction::Quit`] (which asks first when there are
/// unsaved changes) if the app turned off `WindowPlugin::close_when_requested`.
pub struct BadfEditorPlugin;

/// The editor's systems, in `Update`: actions are applied, then the document is shown.
#[derive(SystemSet, Clone, Debug, PartialEq, Eq, Hash)]
pub struct BadfEditorSystems;

impl Plugin for BadfEditorPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<BadfEditor>()
            .add_message::<EditorAction>()
            .add_systems(
                Update,
                (close_requests, action::apply_editor_actions, show_document)
                    .chain()
                    .in_set(BadfEditorSystems),
            );
    }
}

fn close_requests(
    mut requests: MessageReader<WindowCloseRequested>,
    mut actions: MessageWriter<EditorAction>,
) {
    if requests.read().count() > 0 {
        actions.write(EditorAction::Quit { discard: false });
    }
}

/// Writes the displayed preset (muted layers left out, or the soloed one alone) into the
/// materials of [`EditorTarget`]s when the editor changed or a target appeared, loading the
/// layer textures it names for the first time.
/// Gives them the editor's preview value ([`BadfEditor::axis_value`]) as their
/// [`BadfValue`](crate::keys::BadfValue), for a look keyed along a `Value` axis.
fn show_document(
    mut commands: Commands,
    editor: Res<BadfEditor>,
    targets: Query<(Entity, &MeshMaterial3d<BadfMaterial>), With<EditorTarget>>,
    added: Query<(), Added<EditorTarget>>,
    mut materials: ResMut<Assets<BadfMaterial>>,
    server: Res<AssetServer>,
) {
    if !editor.is_changed() && added.is_empty() {
        return;
    }
    for (entity, _) in &targets {
        commands
            .entity(entity)
            .insert(crate::keys::BadfValue(editor.axis_value));
    }
    let shown = editor.document.displayed();
    let debug_view = if editor.curvature_view {
        BadfDebugView::Curvature
    } else {
        BadfDebugView::Off
    };
    for (_, handle) in &targets {
        let Some(m) = materials.get(&handle.0) else {
            continue;
        };
        if m.badf == shown.badf
            && m.frame == shown.frame
            && m.keys == shown.keys
            && m.debug_view == debug_view
        {
            continue;
        }
        if let Some(mut m) = materials.get_mut(&handle.0) {
            m.badf = shown.badf.clone();
            // A texture the edit names for the first time loads from the asset folder.
            m.load_layer_images(|path, settings| {
                server.load_builder().with_settings(settings).load(path)
            });
            m.frame = shown.frame;
            m.keys = shown.keys.clone();
            m.debug_view = debug_view;
        }
    }
}
