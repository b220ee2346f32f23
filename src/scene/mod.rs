//! Bringing models in: [`BadfScene`] gives every mesh below an entity — a spawned glTF scene, or
//! any hierarchy — a [`BadfMaterial`] made from one BADF on each mesh's own surface: its
//! `StandardMaterial`'s base colour (factor and texture), emissive (factor and texture), normal
//! map, UV transform, alpha mode, sidedness and fog flag. The layers where a base colour makes
//! sense take it ([`BaseColorLayers`]: their colour × the base colour).
//!
//! ```no_run
//! use bevy::prelude::*;
//! use bevy::world_serialization::WorldAssetRoot;
//! use bevy_badf::prelude::*;
//! use bevy_badf::scene::BadfScene;
//!
//! fn spawn(mut commands: Commands, assets: Res<AssetServer>, presets: Res<Assets<BadfPreset>>) {
//!     # let toon: Badf = Badf::default();
//!     commands.spawn((
//!         WorldAssetRoot(assets.load("models/robot.glb#Scene0")),
//!         BadfScene::new(toon),
//!     ));
//! }
//! ```
//!
//! The meshes are converted when the scene instance is ready (and, for a hierarchy that is
//! already there, when the component is added). Meshes that share a `StandardMaterial` share
//! the BADF material made from it. An [`IlluminationFrameSource`] on the root is copied to each
//! converted mesh, so a scene can follow the game's sun.
//!
//! Spawning glTF scenes needs Bevy's reflection auto-registration (`reflect_auto_register`, on
//! in Bevy's default features): an app built with `default-features = false` must enable it.

use bevy::platform::collections::HashMap;
use bevy::prelude::*;

use crate::frame::IlluminationFrameSource;
use crate::material::{BadfMaterial, BadfSurface};
use crate::model::{Badf, Blend, ColorSource, IlluminationFrame, Keys, ShadingType};

/// Which layers of a [`BadfScene`]'s BADF take the mesh's base colour (their
/// [`ColorSource`] becomes [`ColorSource::TimesBase`]: the layer's colour × the base colour).
#[derive(Clone, Debug, Default, PartialEq, Reflect)]
pub enum BaseColorLayers {
    /// The layers the BADF itself marks `TimesBase` (a preset made for textured models says
    /// which); if it marks none, the layers that paint the object's own colour: diffuse layers
    /// without shape features that add or alpha-blend (not highlights, rims, multiplied
    /// shadows or subtracted tints).
    #[default]
    Diffuse,
    /// These layers (indices, bottom first), and those the BADF marks.
    Only(Vec<usize>),
    /// Only those the BADF marks.
    None,
}

impl BaseColorLayers {
    /// Whether layer `index` of `badf` takes the base colour.
    pub fn applies(&self, badf: &Badf, index: usize) -> bool {
        let Some(layer) = badf.layers.get(index) else {
            return false;
        };
        let marked = |l: &crate::model::Layer| l.color_source == ColorSource::TimesBase;
        if marked(layer) {
            return true;
        }
        match self {
            Self::Diffuse => {
                !badf.layers.iter().any(marked)
                    && layer.shading == ShadingType::Diffuse
                    && layer.shape.is_none()
                    && matches!(layer.blend, Blend::Add | Blend::Alpha)
            }
            Self::Only(list) => list.contains(&index),
            Self::None => false,
        }
    }
}

/// Gives every mesh with a `StandardMaterial` below this entity a [`BadfMaterial`] from
/// [`BadfScene::badf`]; see the [module docs](self).
#[derive(Component, Clone, Debug, Reflect)]
pub struct BadfScene {
    /// The BADF every mesh gets (its base-colour layers marked, see
    /// [`BadfScene::base_color_layers`]).
    pub badf: Badf,
    /// The illumination frame of the new materials.
    pub frame: IlluminationFrame,
    /// Key directions of the new materials.
    pub keys: Keys,
    /// Which layers take the mesh's base colour.
    pub base_color_layers: BaseColorLayers,
}

impl BadfScene {
    /// `badf` on every mesh, the base colour in its diffuse layers, world frame, no keys.
    pub fn new(badf: Badf) -> Self {
        Self {
            badf,
            frame: IlluminationFrame::WORLD,
            keys: Keys::default(),
            base_color_layers: BaseColorLayers::Diffuse,
        }
    }

    /// A scene from a loaded preset's BADF, frame and keys.
    pub fn from_preset(preset: &crate::preset::Preset) -> Self {
        Self {
            badf: preset.badf.clone(),
            frame: preset.frame,
            keys: preset.keys.clone(),
            base_color_layers: BaseColorLayers::Diffuse,
        }
    }

    /// The BADF with the base-colour layers marked [`ColorSource::TimesBase`] (their colours
    /// kept, so one BADF serves every mesh of a model).
    pub fn marked_badf(&self) -> Badf {
        let mut badf = self.badf.clone();
        for i in 0..badf.layers.len() {
            if self.base_color_layers.applies(&self.badf, i) {
                badf.layers[i].color_source = ColorSource::TimesBase;
            }
        }
        badf
    }

    /// The material for a mesh whose material is `standard` (what Bevy's glTF loader made of
    /// a glTF material): [`BadfScene::marked_badf`] on its surface (base colour factor and
    /// texture, emissive factor and texture, normal map, UV transform:
    /// [`BadfSurface::from_standard`]), with its alpha mode, sidedness and fog flag. What a BADF does not take — occlusion,
    /// metallic-roughness, transmission, clearcoat and other PBR maps — is listed by
    /// [`unused_inputs`].
    pub fn material_for(&self, standard: &StandardMaterial) -> BadfMaterial {
        let mut m = BadfMaterial::from(self.marked_badf())
            .with_frame(self.frame)
            .with_surface(BadfSurface::from_standard(standard));
        m.alpha_mode = standard.alpha_mode;
        m.double_sided = standard.double_sided || standard.cull_mode.is_none();
        m.fog_enabled = standard.fog_enabled;
        m.keys = self.keys.clone();
        m
    }

    /// The material for an untextured mesh of base colour `base_color` (linear, as
    /// `StandardMaterial::base_color`): [`BadfScene::material_for`] a default
    /// `StandardMaterial` of that colour.
    pub fn material_for_color(&self, base_color: Color) -> BadfMaterial {
        self.material_for(&StandardMaterial {
            base_color,
            ..default()
        })
    }
}

/// The inputs of `standard` a [`BadfMaterial`] does not take (empty when it takes them all):
/// what [`BadfScene`] warns about, once per material.
pub fn unused_inputs(standard: &StandardMaterial) -> Vec<&'static str> {
    let mut unused = Vec::new();
    let mut note = |on: bool, what| {
        if on {
            unused.push(what);
        }
    };
    note(standard.occlusion_texture.is_some(), "occlusion texture");
    note(
        standard.specular_transmission > 0.0 || standard.diffuse_transmission > 0.0,
        "transmission (KHR_materials_transmission)",
    );
    note(
        standard.clearcoat > 0.0,
        "clearcoat (KHR_materials_clearcoat)",
    );
    note(
        standard.anisotropy_strength > 0.0,
        "anisotropy (KHR_materials_anisotropy)",
    );
    note(standard.depth_map.is_some(), "depth (parallax) map");
    note(
        !matches!(
            standard.alpha_mode,
            AlphaMode::Opaque | AlphaMode::Mask(_) | AlphaMode::Blend
        ),
        "an alpha mode other than glTF's OPAQUE, MASK and BLEND",
    );
    unused
}

/// Adds the conversion of [`BadfScene`] hierarchies; part of [`BadfPlugin`](crate::BadfPlugin).
pub struct BadfScenePlugin;

impl Plugin for BadfScenePlugin {
    fn build(&self, app: &mut App) {
        app.register_type::<BadfScene>()
            .add_observer(on_added)
            .add_systems(
                PostUpdate,
                convert_new_meshes.run_if(any_with_component::<Unconverted>),
            );
        #[cfg(feature = "gltf")]
        app.add_observer(on_instance_ready);
    }
}

/// Roots whose hierarchy may have unconverted meshes: checked once (the frame after the
/// component is added, when the hierarchy is built; and when a scene instance is ready).
#[derive(Component)]
struct Unconverted;

fn on_added(added: On<Add, BadfScene>, mut commands: Commands) {
    commands.entity(added.entity).insert(Unconverted);
}

#[cfg(feature = "gltf")]
fn on_instance_ready(
    ready: On<bevy::world_serialization::WorldInstanceReady>,
    roots: Query<(), With<BadfScene>>,
    mut commands: Commands,
) {
    if roots.contains(ready.entity) {
        commands.entity(ready.entity).insert(Unconverted);
    }
}

#[allow(clippy::type_complexity)]
fn convert_new_meshes(
    roots: Query<(Entity, &BadfScene, Option<&IlluminationFrameSource>), With<Unconverted>>,
    children: Query<&Children>,
    meshes: Query<&MeshMaterial3d<StandardMaterial>>,
    standard: Res<Assets<StandardMaterial>>,
    mut badf_materials: ResMut<Assets<BadfMaterial>>,
    mut commands: Commands,
) {
    for (root, scene, source) in &roots {
        commands.entity(root).remove::<Unconverted>();
        let mut made: HashMap<AssetId<StandardMaterial>, Handle<BadfMaterial>> = HashMap::default();
        for entity in std::iter::once(root).chain(children.iter_descendants(root)) {
            let Ok(std_handle) = meshes.get(entity) else {
                continue;
            };
            let handle = made
                .entry(std_handle.0.id())
                .or_insert_with(|| {
                    let fallback = StandardMaterial::default();
                    let m = standard.get(&std_handle.0).unwrap_or(&fallback);
                    let unused = unused_inputs(m);
                    if !unused.is_empty() {
                        let name = std_handle
                            .0
                            .path()
                            .map_or_else(|| format!("{:?}", std_handle.0.id()), |p| p.to_string());
                        warn!(
                            "BadfScene: material {name} has inputs a BADF does not use: {}; \
                             drawn without them",
                            unused.join(", ")
                        );
                    }
                    badf_materials.add(scene.material_for(m))
                })
                .clone();
            let mut e = commands.entity(entity);
            e.remove::<MeshMaterial3d<StandardMaterial>>()
                .insert(MeshMaterial3d(handle));
            if let Some(source) = source {
                e.insert(*source);
            }
        }
    }
}
