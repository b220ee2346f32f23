//! The editor's viewport: the model, its isocurves (Figure 3) drawn with gizmos, and the
//! pointer: drag an isocurve to move it, drag elsewhere to turn the illumination frame.

use std::path::Path;

use bevy::input::mouse::AccumulatedMouseMotion;
use bevy::prelude::*;
use bevy::window::PrimaryWindow;
use bevy_badf::editor::{
    BadfEditor, EditorAction, EditorCamera, EditorTarget, ProfileParam, SurfaceMesh,
    fixed_light_equivalent, nearest_isocurve, parameter_at,
};
use bevy_badf::meshes;
use bevy_badf::model::{Badf, EvalContext, FrameSpace, LightSource};
use bevy_egui::input::EguiWantsInput;

use super::lights::{PreviewLights, SUN_CHANNEL};

/// The model to edit on.
#[derive(Resource, Clone, Debug)]
pub enum MeshSource {
    /// One of the generated meshes.
    Builtin(String),
    /// The first primitive of a glTF file's first mesh (path relative to the asset root).
    Gltf(String),
}

impl MeshSource {
    /// `--mesh`'s value: the asset root to use and the mesh.
    pub fn parse(arg: &str) -> Result<(String, Self), String> {
        match arg {
            "sphere" | "torus" | "blob" => Ok((
                concat!(env!("CARGO_MANIFEST_DIR"), "/assets").into(),
                Self::Builtin(arg.into()),
            )),
            path if path.ends_with(".gltf") || path.ends_with(".glb") => {
                // The asset server is rooted at the file's folder (absolute, so the binary
                // may start anywhere).
                let p = Path::new(path)
                    .canonicalize()
                    .map_err(|e| format!("--mesh: `{path}`: {e}"))?;
                let dir = p.parent().unwrap_or(Path::new("/")).display().to_string();
                let name = p
                    .file_name()
                    .expect("a file")
                    .to_string_lossy()
                    .into_owned();
                Ok((dir, Self::Gltf(name)))
            }
            other => Err(format!(
                "--mesh: `{other}` is not sphere, torus, blob or a .gltf/.glb file"
            )),
        }
    }

    /// A handle to the mesh.
    pub fn load(&self, meshes: &mut Assets<Mesh>, assets: &AssetServer) -> Handle<Mesh> {
        match self {
            // With tangents, so warped layers are warped (and their isocurves follow).
            Self::Builtin(name) => meshes.add(match name.as_str() {
                "torus" => meshes::torus()
                    .with_generated_tangents()
                    .expect("the torus has UVs"),
                "blob" => meshes::blob(96, 64)
                    .with_generated_tangents()
                    .expect("the blob has UVs"),
                _ => meshes::sphere_y(96, 64),
            }),
            Self::Gltf(file) => assets.load(
                GltfAssetLabel::Primitive {
                    mesh: 0,
                    primitive: 0,
                }
                .from_asset(file.clone()),
            ),
        }
    }
}

/// What the left mouse button is doing in the viewport.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drag {
    /// Moving an isocurve of the selected layer.
    Isocurve(ProfileParam),
    /// Turning the illumination frame.
    Frame,
}

/// The viewport's state: the model's triangles, the isocurves drawn last, the drag under way.
#[derive(Resource, Default)]
pub struct ViewportState {
    surface: Option<(AssetId<Mesh>, GlobalTransform, SurfaceMesh)>,
    /// The selected layer's isocurves; recomputed only when the document, the camera or the
    /// surface changes (`stale`), drawn every frame.
    curves: Vec<(ProfileParam, Vec<[Vec3; 2]>)>,
    stale: bool,
    /// The sun direction the curves were computed with (for a layer bound to the sun).
    sun: Option<Vec3>,
    /// The drag under way.
    pub drag: Option<Drag>,
    /// The isocurve under the pointer.
    pub hover: Option<ProfileParam>,
}

/// The selected layer alone as a BADF (u does not depend on the others), with a fixed light:
/// a layer bound to the preview's sun (as the sun or by its channel) gets the sun's direction
/// in the frame; one bound to the point light or to every light has no single direction, and
/// no isocurves (`None`).
fn selected(editor: &BadfEditor, sun: Option<Vec3>, ctx: &EvalContext) -> Option<Badf> {
    let doc = &editor.document;
    let layer = doc.layer_view(doc.selected_layer?)?;
    let layer = match layer.scene.source {
        LightSource::Frame => layer,
        LightSource::Sun => fixed_light_equivalent(&layer, sun?.as_dvec3(), ctx),
        LightSource::Channel(n) if n == SUN_CHANNEL => {
            fixed_light_equivalent(&layer, sun?.as_dvec3(), ctx)
        }
        _ => return None,
    };
    Some(Badf {
        background: doc.preset().badf.background,
        layers: vec![layer],
    })
}

/// The direction towards the preview's sun, if it is on.
fn sun_direction(lights: &PreviewLights) -> Option<Vec3> {
    lights.sun.then(|| lights.to_sun())
}

/// Rebuilds the model's world-space triangles when its mesh loads or changes.
pub fn rebuild_surface(
    mut state: ResMut<ViewportState>,
    target: Query<(&Mesh3d, &GlobalTransform), With<EditorTarget>>,
    meshes: Res<Assets<Mesh>>,
) {
    let Ok((mesh, transform)) = target.single() else {
        return;
    };
    if state
        .surface
        .as_ref()
        .is_some_and(|(id, t, _)| *id == mesh.id() && t == transform)
    {
        return;
    }
    let Some(m) = meshes.get(&mesh.0) else {
        return;
    };
    state.stale = true;
    match SurfaceMesh::new(m, transform) {
        Ok(surface) => state.surface = Some((mesh.id(), *transform, surface)),
        Err(e) => {
            warn!("no isocurves on this mesh: {e}");
            state.surface = Some((mesh.id(), *transform, SurfaceMesh::default()));
        }
    }
}

/// Left drag in the viewport: an isocurve within 10 px is grabbed and follows the pointer over
/// the surface (its value becomes u at the surface point under the pointer); elsewhere the drag
/// turns the illumination frame.
#[allow(clippy::too_many_arguments)]
pub fn pointer(
    window: Single<&Window, With<PrimaryWindow>>,
    buttons: Res<ButtonInput<MouseButton>>,
    motion: Res<AccumulatedMouseMotion>,
    egui: Res<EguiWantsInput>,
    camera: Single<(&Camera, &GlobalTransform), With<EditorCamera>>,
    editor: Res<BadfEditor>,
    lights: Res<PreviewLights>,
    mut state: ResMut<ViewportState>,
    mut actions: MessageWriter<EditorAction>,
) {
    let (camera, cam_t) = *camera;
    let cursor = window.cursor_position();
    let project = |p: Vec3| camera.world_to_viewport(cam_t, p).ok();
    state.hover = match (cursor, state.drag) {
        (_, Some(Drag::Isocurve(p))) => Some(p),
        (Some(c), None) if !egui.wants_any_pointer_input() => {
            nearest_isocurve(&state.curves, c, project)
                .filter(|(_, d)| *d < 10.0)
                .map(|(p, _)| p)
        }
        _ => None,
    };
    if buttons.just_pressed(MouseButton::Left) && !egui.wants_any_pointer_input() {
        state.drag = Some(state.hover.map_or(Drag::Frame, Drag::Isocurve));
    }
    if !buttons.pressed(MouseButton::Left) {
        state.drag = None;
        return;
    }
    match state.drag {
        Some(Drag::Isocurve(param)) => {
            let ctx = context(&editor, cam_t);
            let badf = selected(&editor, sun_direction(&lights), &ctx);
            let (Some(c), Some(layer), Some(badf)) = (cursor, editor.document.selected_layer, badf)
            else {
                return;
            };
            let Ok(ray) = camera.viewport_to_world(cam_t, c) else {
                return;
            };
            let Some((_, _, surface)) = &state.surface else {
                return;
            };
            let Some(hit) = surface.ray_hit_point(ray.origin, *ray.direction) else {
                return;
            };
            if let Some(value) = parameter_at(&badf, 0, &hit, cam_t.translation(), &ctx) {
                actions.write(EditorAction::DragIsocurve {
                    layer,
                    param,
                    value,
                });
            }
        }
        Some(Drag::Frame) if motion.delta != Vec2::ZERO => {
            let d = motion.delta * 0.008;
            let (up, right) = match editor.document.preset().frame.space {
                FrameSpace::World => (cam_t.up().as_vec3(), cam_t.right().as_vec3()),
                FrameSpace::View => (Vec3::Y, Vec3::X),
            };
            let q = Quat::from_axis_angle(up, d.x) * Quat::from_axis_angle(right, d.y);
            actions.write(EditorAction::RotateFrame(q.as_dquat()));
        }
        _ => {}
    }
}

fn context(editor: &BadfEditor, cam_t: &GlobalTransform) -> EvalContext {
    EvalContext {
        frame: editor.document.preset().frame,
        world_from_view: cam_t.rotation().as_dquat(),
    }
}

/// Draws the selected layer's isocurves u = τ, f, c on the model, recomputing them (u at every
/// vertex, marching triangles) only when the document, the camera, the surface or the sun
/// changed. A layer bound to the sun has the sun's isocurves; one bound to the point light
/// (or to every light) none.
pub fn draw_isocurves(
    mut gizmos: Gizmos,
    editor: Res<BadfEditor>,
    lights: Res<PreviewLights>,
    camera: Single<Ref<GlobalTransform>, With<EditorCamera>>,
    mut state: ResMut<ViewportState>,
) {
    let sun = sun_direction(&lights);
    if state.stale || editor.is_changed() || camera.is_changed() || state.sun != sun {
        let ctx = context(&editor, &camera);
        state.curves = match (selected(&editor, sun, &ctx), &state.surface) {
            (Some(badf), Some((_, _, surface))) if !editor.curvature_view => {
                surface.isocurves(&badf, 0, camera.translation(), &ctx, 0.004)
            }
            _ => Vec::new(),
        };
        state.stale = false;
        state.sun = sun;
    }
    for (param, segments) in &state.curves {
        let base = match param {
            ProfileParam::Offset => Color::srgb(1.0, 0.9, 0.2),
            ProfileParam::FallOff => Color::srgb(1.0, 0.55, 0.1),
            ProfileParam::CutOff => Color::srgb(0.95, 0.15, 0.15),
        };
        let color = if state.hover == Some(*param) {
            Color::WHITE
        } else {
            base
        };
        for [a, b] in segments {
            gizmos.line(*a, *b, color);
        }
    }
}

/// Ctrl+S saves to the document's file.
pub fn shortcuts(
    keys: Res<ButtonInput<KeyCode>>,
    egui: Res<EguiWantsInput>,
    mut actions: MessageWriter<EditorAction>,
) {
    let ctrl = keys.any_pressed([KeyCode::ControlLeft, KeyCode::ControlRight]);
    if ctrl && keys.just_pressed(KeyCode::KeyS) && !egui.wants_any_keyboard_input() {
        actions.write(EditorAction::Save(None));
    }
}
