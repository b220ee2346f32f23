//! Bad surface textures get a defined look, never a panic: a texture that fails to load, or
//! whose format or shape a colour texture cannot have (an integer, depth or non-filterable
//! format, an array, cube or 3D texture), is bound as Bevy's white fallback — the factor alone
//! is drawn — with one warning naming the asset; so is a texture on a mesh without UVs. A
//! texture that loads later (a fixed file, hot-reloaded) is used from then on.

use bevy::platform::collections::{HashMap, HashSet};
use bevy::prelude::*;
use bevy::render::extract_resource::ExtractResource;
use bevy::render::render_resource::{
    TextureDescriptor, TextureDimension, TextureSampleType, TextureViewDimension,
};

use super::BadfMaterial;
use super::reprepare::PrepareAgain;

/// The surface textures that failed to load: bound as the fallback (the factor alone). Kept in
/// the main world by [`check_surface_textures`] and extracted to the render world.
#[derive(Resource, Clone, Debug, Default, PartialEq, Eq, ExtractResource)]
pub struct FailedSurfaceTextures(pub HashSet<AssetId<Image>>);

/// Whether a texture of this description (and view dimension, if it has its own view) can be
/// a surface (colour) texture: 2D, one layer, a filterable float format, viewed as 2D. The main
/// world asks it of an `Image`, the bind group of a `GpuImage`: the same descriptors.
pub(crate) fn is_surface_texture(
    d: &TextureDescriptor<'static>,
    view: Option<TextureViewDimension>,
) -> bool {
    d.dimension == TextureDimension::D2
        && d.size.depth_or_array_layers == 1
        && matches!(
            d.format.sample_type(None, None),
            Some(TextureSampleType::Float { filterable: true })
        )
        && view.is_none_or(|dim| dim == TextureViewDimension::D2)
}

/// The surface and layer textures of `m`, with what each is.
fn textures(m: &BadfMaterial) -> impl Iterator<Item = (&'static str, AssetId<Image>)> + '_ {
    [
        ("base colour texture", &m.surface.base_color_texture),
        ("emissive texture", &m.surface.emissive_texture),
        ("normal map", &m.surface.normal_map_texture),
    ]
    .into_iter()
    .filter_map(|(what, h)| h.as_ref().map(|h| (what, h.id())))
    .chain(m.layer_images.values().map(|h| ("layer texture", h.id())))
}

/// One warning for each layer texture `m` names without an image in its
/// [`BadfMaterial::layer_images`] (drawn as absent).
fn warn_unnamed_layer_images(
    id: AssetId<BadfMaterial>,
    m: &BadfMaterial,
    checks: &mut TextureChecks,
) {
    for key in m.badf.texture_keys() {
        if !m.layer_images.contains_key(&key.image)
            && checks.unnamed.insert((id, key.image.clone()))
        {
            warn!(
                "BadfMaterial {id}: its BADF reads the layer texture \"{}\", which is not in its \
                 layer_images (BadfMaterial::load_layer_images loads it); drawing the layers \
                 without it",
                key.image
            );
        }
    }
}

/// The textures of `m` read at the mesh's UVs (the surface's and the parameter maps).
fn uv_textures(m: &BadfMaterial) -> impl Iterator<Item = (&'static str, ())> + '_ {
    let maps = m.badf.layers.iter().filter_map(|l| {
        (l.textures.shift_map.is_some() || l.textures.mask_map.is_some())
            .then_some(("parameter map", ()))
    });
    textures(m)
        .filter(|(what, _)| *what != "layer texture")
        .map(|(what, _)| (what, ()))
        .chain(maps)
}

/// An asset's name for a warning: its path, or its id for one made in code.
fn name<A: Asset>(server: &AssetServer, id: AssetId<A>) -> String {
    server
        .get_path(id)
        .map_or_else(|| format!("{id:?}"), |p| p.to_string())
}

/// An entity drawn with a BADF material: its mesh and material.
type DrawnMesh = (&'static Mesh3d, &'static MeshMaterial3d<BadfMaterial>);
/// Its mesh or material changed (or it was spawned).
type ChangedDrawnMesh = Or<(Changed<Mesh3d>, Changed<MeshMaterial3d<BadfMaterial>>)>;

/// What [`check_surface_textures`] remembers between frames.
#[derive(Default)]
pub struct TextureChecks {
    /// Textures not yet loaded (nor failed), with what they are.
    pending: HashMap<AssetId<Image>, &'static str>,
    /// Textures already warned about.
    warned: HashSet<AssetId<Image>>,
    /// Mesh–material pairs whose UVs were checked (or are waiting for the mesh to load).
    meshes_checked: HashSet<(AssetId<Mesh>, AssetId<BadfMaterial>)>,
    meshes_pending: Vec<(AssetId<Mesh>, AssetId<BadfMaterial>)>,
    /// Layer textures named without an image, already warned about.
    unnamed: HashSet<(AssetId<BadfMaterial>, String)>,
}

/// Finds the surface textures that failed to load or cannot be sampled as colour textures,
/// and meshes without UVs under a textured material; warns once for each. A
/// [`BadfMaterialPlugin`](super::BadfMaterialPlugin) system in `PostUpdate`.
#[allow(clippy::too_many_arguments)]
pub fn check_surface_textures(
    mut material_events: MessageReader<AssetEvent<BadfMaterial>>,
    mut image_events: MessageReader<AssetEvent<Image>>,
    materials: Res<Assets<BadfMaterial>>,
    mut again: ResMut<PrepareAgain>,
    images: Res<Assets<Image>>,
    meshes: Res<Assets<Mesh>>,
    server: Res<AssetServer>,
    mut failed: ResMut<FailedSurfaceTextures>,
    drawn: Query<DrawnMesh, ChangedDrawnMesh>,
    mut checks: Local<TextureChecks>,
) {
    for event in material_events.read() {
        if let AssetEvent::Added { id } | AssetEvent::Modified { id } = *event
            && let Some(m) = materials.get(id)
        {
            for (what, texture) in textures(m) {
                checks.pending.entry(texture).or_insert(what);
            }
            warn_unnamed_layer_images(id, m, &mut checks);
        }
    }
    // A texture that failed and has now loaded (a fixed file): the materials using it are
    // prepared again, with it.
    let recovered: HashSet<_> = image_events
        .read()
        .filter_map(|event| match *event {
            AssetEvent::Added { id } | AssetEvent::Modified { id } if failed.0.contains(&id) => {
                Some(id)
            }
            _ => None,
        })
        .collect();
    if !recovered.is_empty() {
        checks.recover(&recovered, &materials, &mut failed, &mut again);
    }
    checks.check_pending(&images, &server, &mut failed);
    for (mesh, material) in &drawn {
        let pair = (mesh.0.id(), material.0.id());
        if checks.meshes_checked.insert(pair) {
            checks.meshes_pending.push(pair);
        }
    }
    checks.check_meshes(&meshes, &materials, &server);
}

impl TextureChecks {
    /// Textures that failed and have now loaded: no longer failed, checked again, and the
    /// materials using them prepared again (the render world binds them now).
    fn recover(
        &mut self,
        recovered: &HashSet<AssetId<Image>>,
        materials: &Assets<BadfMaterial>,
        failed: &mut FailedSurfaceTextures,
        again: &mut PrepareAgain,
    ) {
        failed.0.retain(|id| !recovered.contains(id));
        for (id, m) in materials.iter() {
            if textures(m).any(|(_, t)| recovered.contains(&t)) {
                again.request(id);
            }
        }
        for id in recovered {
            self.warned.remove(id);
            self.pending.insert(*id, "surface texture");
        }
    }

    /// The pending textures that have loaded (checked for a usable format and shape) or failed
    /// (or were never added): no longer pending; one warning each that is not usable.
    fn check_pending(
        &mut self,
        images: &Assets<Image>,
        server: &AssetServer,
        failed: &mut FailedSurfaceTextures,
    ) {
        let pending: Vec<_> = self.pending.iter().map(|(id, what)| (*id, *what)).collect();
        for (id, what) in pending {
            let state = server.get_load_state(id);
            let problem = if let Some(image) = images.get(id) {
                let view = image.texture_view_descriptor.as_ref();
                let d = &image.texture_descriptor;
                (!is_surface_texture(d, view.and_then(|v| v.dimension))).then(|| {
                    format!(
                        "is a {:?} {:?} texture with {} layers, not a 2D colour texture of a \
                         filterable float format",
                        d.dimension, d.format, d.size.depth_or_array_layers,
                    )
                })
            } else if let Some(bevy::asset::LoadState::Failed(err)) = &state {
                failed.0.insert(id);
                Some(format!("failed to load ({err})"))
            } else if state.is_none() {
                // Neither loading nor loaded: a handle to an image that was never added.
                failed.0.insert(id);
                Some("is not an image asset".to_string())
            } else {
                // Still loading.
                continue;
            };
            self.pending.remove(&id);
            if let Some(problem) = problem
                && self.warned.insert(id)
            {
                let drawn = if what == "layer texture" {
                    "drawing its layers without it"
                } else {
                    "drawing the factor alone"
                };
                warn!(
                    "BadfMaterial: {what} {} {problem}; {drawn}",
                    name(server, id)
                );
            }
        }
    }

    /// The drawn mesh–material pairs waiting for their assets: once both are there, one
    /// warning for a textured material on a mesh without UVs, or a normal map on a mesh
    /// without tangents.
    fn check_meshes(
        &mut self,
        meshes: &Assets<Mesh>,
        materials: &Assets<BadfMaterial>,
        server: &AssetServer,
    ) {
        let waiting = core::mem::take(&mut self.meshes_pending);
        for (mesh_id, material_id) in waiting {
            let (Some(mesh), Some(m)) = (meshes.get(mesh_id), materials.get(material_id)) else {
                self.meshes_pending.push((mesh_id, material_id));
                continue;
            };
            if !mesh.contains_attribute(Mesh::ATTRIBUTE_UV_0)
                && let Some((what, _)) = uv_textures(m).next()
            {
                warn!(
                    "BadfMaterial: mesh {} has no UVs (ATTRIBUTE_UV_0) for its material's {what}; \
                     drawing without it (the factor alone for a colour texture, the geometric \
                     normal for a normal map, the unmapped layer for a parameter map)",
                    name(server, mesh_id)
                );
            } else if m.surface.normal_map_texture.is_some()
                && !mesh.contains_attribute(Mesh::ATTRIBUTE_TANGENT)
            {
                warn!(
                    "BadfMaterial: mesh {} has no tangents for its material's normal map (Bevy's \
                     glTF loader generates them; for other meshes call Mesh::generate_tangents); \
                     drawing the geometric normal",
                    name(server, mesh_id)
                );
            }
        }
    }
}
