//! Bringing models in: [`BadfScene`] gives every mesh below an entity — a spawned glTF scene, or
//! any hierarchy — a [`BadfMaterial`] made from one BADF, keeping each mesh's own
//! `StandardMaterial` base colour as the colour of the layers where a base colour makes sense.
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
use crate::material::BadfMaterial;
use crate::model::{Badf, Blend, IlluminationFrame, Keys, Rgba, ShadingType};

/// Which layers of a [`BadfScene`]'s BADF take the mesh's base colour.
#[derive(Clone, Debug, Default, PartialEq, Reflect)]
pub enum BaseColorLayers {
    /// The layers that paint the object's own colour: diffuse layers without shape features
    /// that add or alpha-blend (not highlights, rims, multiplied shadows or subtracted tints).
    #[default]
    Diffuse,
    /// These layers (indices, bottom first).
    Only(Vec<usize>),
    /// None: every mesh gets the BADF as it is.
    None,
}

impl BaseColorLayers {
    /// Whether layer `index` of `badf` takes the base colour.
    pub fn applies(&self, badf: &Badf, index: usize) -> bool {
        match self {
            Self::Diffuse => badf.layers.get(index).is_some_and(|l| {
                l.shading == ShadingType::Diffuse
                    && l.shape.is_none()
                    && matches!(l.blend, Blend::Add | Blend::Alpha)
            }),
            Self::Only(list) => list.contains(&index),
            Self::None => false,
        }
    }
}

/// Gives every mesh with a `StandardMaterial` below this entity a [`BadfMaterial`] from
/// [`BadfScene::badf`]; see the [module docs](self).
#[derive(Component, Clone, Debug, Reflect)]
pub struct BadfScene {
    /// The BADF every mesh gets (before base colours are put in).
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

    /// The material for a mesh whose `StandardMaterial` has `base_color`: the chosen layers
    /// take its sRGB encoding (BADF colours are display-referred; glTF's base colour factors
    /// are linear), with their own alpha times the base colour's.
    pub fn material_for(&self, base_color: Color) -> BadfMaterial {
        let srgb = base_color.to_srgba();
        let mut badf = self.badf.clone();
        for i in 0..badf.layers.len() {
            if self.base_color_layers.applies(&self.badf, i) {
                let a = badf.layers[i].color.a;
                badf.layers[i].color = Rgba::new(
                    f64::from(srgb.red).clamp(0.0, 1.0),
                    f64::from(srgb.green).clamp(0.0, 1.0),
                    f64::from(srgb.blue).clamp(0.0, 1.0),
                    (a * f64::from(srgb.alpha)).clamp(0.0, 1.0),
                );
            }
        }
        let mut m = BadfMaterial::from(badf).with_frame(self.frame);
        m.keys = self.keys.clone();
        m
    }
}

/// Adds the conversion of [`BadfScene`] hierarchies; part of [`BadfPlugin`](crate::BadfPlugin).
pub struct BadfScenePlugin;

impl Plugin for BadfScenePlugin {
    fn build(&self, app: &mut App) {
        app.register_type::<BadfScene>()
            .add_observer(on_added)
            .add_systems(PostUpdate, convert_new_meshes);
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
            let base = standard
                .get(&std_handle.0)
                .map_or(Color::WHITE, |m| m.base_color);
            let handle = made
                .entry(std_handle.0.id())
                .or_insert_with(|| badf_materials.add(scene.material_for(base)))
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
