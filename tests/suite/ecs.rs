//! The fast tier: the plugin's main-world systems on a bare app (`MinimalPlugins`, assets and
//! transforms, no renderer or GPU) — per-entity frame sources, key components and weights, last-good
//! validation, which entities read κ and which cameras run the curvature pass.

use crate::common;

use bevy::asset::AssetEventSystems;
use bevy::camera::visibility::VisibleEntities;
use bevy::core_pipeline::prepass::{DepthPrepass, NormalPrepass};
use bevy::math::{DQuat, DVec3};
use bevy::mesh::MeshTag;
use bevy::prelude::*;
use bevy_badf::curvature::{CurvaturePass, CurvatureSettings, ReadsCurvature};
use bevy_badf::frame::{FrameSlots, IlluminationFrameSource, entity_frame_row};
use bevy_badf::material::{
    BadfMaterial, BadfSurface, KeyWeightCache, KeyWeightImages, LastGoodBadfs, PrepareAgain,
    keep_last_good_badf, mark_curvature_readers, send_prepare_again, update_key_weights,
};
use bevy_badf::model::*;
use bevy_badf::scene_table::{ENTITY_FRAME_TEXELS, EntityFrameTexels};

/// Minimal plugins, assets (materials, images, buffers) and transforms, and a count of the
/// material `Modified` events of each update.
fn bare_app() -> App {
    let mut app = common::bare_app();
    app.init_resource::<Modified>()
        .add_systems(Last, count_modified);
    app
}

/// The material `Modified` events of the last update.
#[derive(Resource, Default)]
struct Modified(Vec<AssetId<BadfMaterial>>);

fn count_modified(mut events: MessageReader<AssetEvent<BadfMaterial>>, mut seen: ResMut<Modified>) {
    seen.0 = events
        .read()
        .filter_map(|e| match e {
            AssetEvent::Modified { id } => Some(*id),
            _ => None,
        })
        .collect();
}

fn material(app: &App, handle: &Handle<BadfMaterial>) -> BadfMaterial {
    app.world()
        .resource::<Assets<BadfMaterial>>()
        .get(handle)
        .expect("the material exists")
        .clone()
}

fn add(app: &mut App, m: BadfMaterial) -> Handle<BadfMaterial> {
    app.world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .add(m)
}

/// `Modified` events of `handle` in the last update.
fn modified(app: &App, handle: &Handle<BadfMaterial>) -> usize {
    let seen = &app.world().resource::<Modified>().0;
    seen.iter().filter(|id| **id == handle.id()).count()
}

/// Whether the entity frames' texels changed in the last update.
#[derive(Resource, Default)]
struct FramesChanged(bool);

fn record_frames_changed(texels: Res<EntityFrameTexels>, mut changed: ResMut<FramesChanged>) {
    changed.0 = texels.is_changed();
}

/// The published texels of `slot`.
fn frame_row(app: &App, slot: u32) -> [Vec4; ENTITY_FRAME_TEXELS] {
    let texels = &app.world().resource::<EntityFrameTexels>().0;
    let at = slot as usize * ENTITY_FRAME_TEXELS;
    core::array::from_fn(|k| texels[at + k])
}

/// `got` is `want` to f32 rounding (a light's rotation comes back from its `GlobalTransform`).
#[track_caller]
fn assert_row(got: [Vec4; ENTITY_FRAME_TEXELS], want: [Vec4; ENTITY_FRAME_TEXELS]) {
    let close = got.iter().zip(&want).all(|(a, b)| a.distance(*b) < 1e-5);
    assert!(close, "{got:?} vs {want:?}");
}

#[test]
fn frame_sources_give_each_entity_its_own_frame_and_write_no_material() {
    let mut app = bare_app();
    app.init_asset::<Shader>()
        .add_plugins(bevy_badf::frame::IlluminationFramePlugin)
        .init_resource::<FramesChanged>()
        .add_systems(Last, record_frames_changed);
    // The material's own frame (not the identity) is not in the slot: the vertex stage composes
    // it (frame::compose_to_material), so the material is not written.
    let own = IlluminationFrame::world(DQuat::from_rotation_z(0.4));
    let handle = add(
        &mut app,
        BadfMaterial::new(common::base()).unwrap().with_frame(own),
    );
    let q1 = Quat::from_euler(EulerRot::YXZ, -0.6, 0.5, 0.0);
    let sun = app.world_mut().spawn(Transform::from_rotation(q1)).id();
    let first = app
        .world_mut()
        .spawn((
            MeshMaterial3d(handle.clone()),
            IlluminationFrameSource::light(sun),
        ))
        .id();
    // A second entity on the same material with another frame: each keeps its own.
    let q_second = Quat::from_rotation_x(1.0);
    let second = app
        .world_mut()
        .spawn((
            MeshMaterial3d(handle.clone()),
            IlluminationFrameSource::Camera(q_second),
        ))
        .id();
    // An entity with a MeshTag of the app's own keeps it (and its material's frame).
    let tagged = app
        .world_mut()
        .spawn((
            MeshMaterial3d(handle.clone()),
            IlluminationFrameSource::World(Quat::IDENTITY),
            MeshTag(7),
        ))
        .id();
    // A second material, and an entity on it following the same sun: it shares the first
    // entity's slot (one source, one slot, whatever the material).
    let other = add(&mut app, BadfMaterial::new(common::base()).unwrap());
    let follower = app
        .world_mut()
        .spawn((MeshMaterial3d(other), IlluminationFrameSource::light(sun)))
        .id();
    app.update();
    let slots = app.world().resource::<FrameSlots>();
    let (s1, s2) = (slots.slot(first).unwrap(), slots.slot(second).unwrap());
    assert_ne!(s1, s2);
    assert_eq!(slots.slot(follower), Some(s1));
    assert_eq!(slots.slot(tagged), None);
    assert_eq!(slots.len(), 2);
    assert_eq!(slots.entity_count(), 3);
    assert_eq!(common::drawn(&app, first), Some((Some(s1), None)));
    assert_eq!(common::drawn(&app, second), Some((Some(s2), None)));
    assert_eq!(common::drawn(&app, follower), Some((Some(s1), None)));
    assert_eq!(
        app.world().get::<MeshTag>(first),
        app.world().get::<MeshTag>(follower),
        "entities with the same slots share a draw row"
    );
    assert_eq!(app.world().get::<MeshTag>(tagged), Some(&MeshTag(7)));
    let world = |q: Quat| IlluminationFrame::world(q.as_dquat());
    assert_row(frame_row(&app, s1), entity_frame_row(&world(q1)));
    assert_row(
        frame_row(&app, s2),
        entity_frame_row(&IlluminationFrame::view(q_second.as_dquat())),
    );
    assert_eq!(frame_row(&app, s2)[1].x, FrameSpace::View as u32 as f32);
    assert_eq!(
        material(&app, &handle).frame,
        own,
        "the material is not written"
    );
    assert_eq!(modified(&app, &handle), 0);
    // The sun turns: the first entity's row follows in the same update, the second's stays,
    // and still no material is written.
    let q2 = Quat::from_rotation_y(1.2);
    app.world_mut()
        .entity_mut(sun)
        .insert(Transform::from_rotation(q2));
    app.update();
    assert_row(frame_row(&app, s1), entity_frame_row(&world(q2)));
    assert_row(
        frame_row(&app, s2),
        entity_frame_row(&IlluminationFrame::view(q_second.as_dquat())),
    );
    assert!(app.world().resource::<FramesChanged>().0);
    assert_eq!(modified(&app, &handle), 0);
    // Nothing moves: nothing is published.
    app.update();
    assert!(!app.world().resource::<FramesChanged>().0);
    // The light goes away: no panic, the last frame stays.
    app.world_mut().despawn(sun);
    app.update();
    assert_row(frame_row(&app, s1), entity_frame_row(&world(q2)));
    // The source goes away: the entity's tag goes with it; the slot, when its last entity
    // left, and is then reused.
    app.world_mut()
        .entity_mut(first)
        .remove::<IlluminationFrameSource>();
    app.update();
    assert_eq!(app.world().resource::<FrameSlots>().slot(first), None);
    assert_eq!(app.world().get::<MeshTag>(first), None);
    assert_eq!(
        app.world().resource::<FrameSlots>().slot(follower),
        Some(s1)
    );
    app.world_mut().despawn(follower);
    app.update();
    assert_eq!(app.world().resource::<FrameSlots>().len(), 1);
    let third = app
        .world_mut()
        .spawn((
            MeshMaterial3d(handle.clone()),
            IlluminationFrameSource::World(Quat::from_rotation_y(0.3)),
        ))
        .id();
    app.update();
    assert_eq!(app.world().resource::<FrameSlots>().slot(third), Some(s1));
    assert_row(
        frame_row(&app, s1),
        entity_frame_row(&world(Quat::from_rotation_y(0.3))),
    );
    // A rotation that is not finite keeps the last frame.
    app.world_mut()
        .entity_mut(third)
        .insert(IlluminationFrameSource::World(Quat::from_xyzw(
            f32::NAN,
            0.0,
            0.0,
            1.0,
        )));
    app.update();
    assert_row(
        frame_row(&app, s1),
        entity_frame_row(&world(Quat::from_rotation_y(0.3))),
    );
    assert_eq!(app.world().resource::<FrameSlots>().len(), 2);
}

#[test]
fn an_invalid_edit_is_undone_and_the_last_good_badf_kept() {
    let mut app = bare_app();
    app.init_resource::<LastGoodBadfs>()
        .add_systems(PostUpdate, keep_last_good_badf.after(AssetEventSystems));
    let good = common::base();
    let handle = add(&mut app, BadfMaterial::new(good.clone()).unwrap());
    app.update();
    let last = app.world().resource::<LastGoodBadfs>();
    assert_eq!(last.get(handle.id()).map(|s| &s.badf), Some(&good));
    let edits: [fn(&mut BadfMaterial); 8] = [
        |m| m.badf.layers[0].profile.cut_off = f64::NAN,
        |m| m.badf.layers[1].profile.fall_off = 3.0,
        |m| m.badf.layers[0].light = DVec3::ZERO,
        |m| {
            m.keys.keys = vec![Key {
                direction: DVec3::ZERO,
                layers: vec![],
            }]
        },
        |m| m.surface.emissive = LinearRgba::rgb(f32::NAN, 0.0, 0.0),
        |m| m.surface.base_color = Color::linear_rgba(0.5, 0.5, 0.5, 2.0),
        |m| m.surface.uv_transform.translation.x = f32::INFINITY,
        |m| m.alpha_mode = AlphaMode::Mask(-0.5),
    ];
    for (i, edit) in edits.into_iter().enumerate() {
        edit(
            &mut app
                .world_mut()
                .resource_mut::<Assets<BadfMaterial>>()
                .get_mut(&handle)
                .unwrap(),
        );
        app.update();
        let m = material(&app, &handle);
        assert_eq!(m.badf, good, "edit {i} was kept");
        assert!(m.keys.is_empty(), "edit {i} was kept");
        assert_eq!(m.surface, BadfSurface::default(), "edit {i} was kept");
        assert_eq!(m.alpha_mode, AlphaMode::Opaque, "edit {i} was kept");
    }
    // A valid edit is kept and becomes the last good state.
    let mut recolored = good.clone();
    recolored.layers[0].color = Rgba::rgb(0.2, 0.9, 0.4);
    app.world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .get_mut(&handle)
        .unwrap()
        .badf = recolored.clone();
    app.update();
    assert_eq!(material(&app, &handle).badf, recolored);
    let last = app.world().resource::<LastGoodBadfs>();
    assert_eq!(last.get(handle.id()).map(|s| &s.badf), Some(&recolored));
}

#[test]
fn a_finished_solve_prepares_its_materials_again_and_writes_none() {
    let mut app = bare_app();
    app.init_resource::<KeyWeightCache>()
        .init_resource::<KeyWeightImages>()
        .init_resource::<bevy_badf::material::SolvedKeyWeights>()
        .init_resource::<bevy_badf::material::PerDrawKeyedMaterials>()
        .init_resource::<bevy_badf::material::EntityKeySets>()
        .init_resource::<PrepareAgain>()
        .add_systems(
            PostUpdate,
            (update_key_weights, send_prepare_again)
                .chain()
                .after(AssetEventSystems),
        );
    let plain = add(&mut app, BadfMaterial::new(common::base()).unwrap());
    let mut keys = common::front_back(KeySource::LightInView);
    keys.level = 2;
    let keyed = add(
        &mut app,
        BadfMaterial::new(common::base())
            .unwrap()
            .with_keys(keys.clone())
            .unwrap(),
    );
    let authored = (material(&app, &plain), material(&app, &keyed));
    // Wait for the solve (progress, not time): the frame it finishes asks for the keyed
    // material to be prepared again, and only that one.
    app.update();
    let mut requests = app.world().resource::<Modified>().0.clone();
    let mut frames = 0;
    while app.world().resource::<KeyWeightCache>().is_solving() {
        app.update();
        requests.extend(app.world().resource::<Modified>().0.iter().copied());
        frames += 1;
        assert!(frames < 1_000_000, "the solve never finished");
        std::thread::yield_now();
    }
    app.update();
    requests.extend(app.world().resource::<Modified>().0.iter().copied());
    assert_eq!(
        requests,
        vec![keyed.id()],
        "one request, for the keyed material"
    );
    let solved = app.world().resource::<KeyWeightImages>();
    assert!(solved.get(&keys).is_some(), "the solved set is published");
    assert_eq!(solved.0.len(), 1);
    // The assets are as authored: no system wrote them.
    assert_eq!((material(&app, &plain), material(&app, &keyed)), authored);
    // A steady frame asks for nothing.
    app.update();
    assert!(app.world().resource::<Modified>().0.is_empty());
    // A second material with the same key set binds the solved weights at once: no new solve.
    add(
        &mut app,
        BadfMaterial::new(common::base())
            .unwrap()
            .with_keys(keys)
            .unwrap(),
    );
    app.update();
    assert!(!app.world().resource::<KeyWeightCache>().is_solving());
}

/// A BADF with shape features (it reads κ).
fn shaped() -> Badf {
    let mut b = common::base();
    b.layers[0].shape = Some(Shape {
        slope: 1.0,
        offset: 0.3,
        convex: Rgba::WHITE,
        concave: Rgba::BLACK,
    });
    b
}

#[test]
fn exactly_the_entities_whose_material_reads_kappa_are_marked() {
    let mut app = bare_app();
    app.add_systems(PostUpdate, mark_curvature_readers.after(AssetEventSystems));
    let plain = add(&mut app, BadfMaterial::new(common::base()).unwrap());
    let shape = add(&mut app, BadfMaterial::new(shaped()).unwrap());
    let a = app.world_mut().spawn(MeshMaterial3d(plain.clone())).id();
    let b = app.world_mut().spawn(MeshMaterial3d(shape.clone())).id();
    app.update();
    let reads = |app: &App, e: Entity| app.world().entity(e).contains::<ReadsCurvature>();
    assert!(!reads(&app, a) && reads(&app, b));
    // The plain material gains shape features: every entity using it is marked.
    app.world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .get_mut(&plain)
        .unwrap()
        .badf = shaped();
    app.update();
    assert!(reads(&app, a));
    // An entity switches to a material without them; another loses its material.
    app.world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .get_mut(&plain)
        .unwrap()
        .badf = common::base();
    app.world_mut()
        .entity_mut(b)
        .remove::<MeshMaterial3d<BadfMaterial>>();
    app.update();
    assert!(!reads(&app, a) && !reads(&app, b));
}

#[test]
fn cameras_that_see_a_kappa_reader_run_the_pass_with_valid_settings() {
    let mut app = bare_app();
    app.init_resource::<bevy_badf::curvature::CurvatureTexture>()
        .add_systems(PostUpdate, bevy_badf::curvature::update_curvature_passes);
    let mesh = app.world_mut().spawn(ReadsCurvature).id();
    let sees = |app: &mut App, visible: &[Entity]| {
        let mut v = VisibleEntities::default();
        for e in visible {
            v.push(*e, core::any::TypeId::of::<Mesh3d>());
        }
        app.world_mut().spawn((Camera3d::default(), v)).id()
    };
    let seeing = sees(&mut app, &[mesh]);
    let blind = sees(&mut app, &[]);
    // A camera with a normal prepass of its own keeps it when the pass stops.
    let own = sees(&mut app, &[mesh]);
    app.world_mut().entity_mut(own).insert(NormalPrepass);
    app.update();
    let has = |app: &App, e: Entity| {
        let e = app.world().entity(e);
        (
            e.contains::<CurvaturePass>(),
            e.contains::<NormalPrepass>(),
            e.contains::<DepthPrepass>(),
        )
    };
    assert_eq!(has(&app, seeing), (true, true, true));
    assert_eq!(has(&app, blind), (false, false, false));
    assert_eq!(has(&app, own), (true, true, true));
    // An invalid setting keeps the last valid one.
    let good = CurvatureSettings {
        radius: 2,
        ..default()
    };
    app.world_mut().entity_mut(seeing).insert(good);
    app.update();
    app.world_mut()
        .entity_mut(seeing)
        .insert(CurvatureSettings {
            radius: 99,
            ..default()
        });
    app.update();
    let pass = *app.world().get::<CurvaturePass>(seeing).unwrap();
    assert_eq!(pass.settings, good);
    // Nothing reads κ any more: the pass and the prepasses the plugin added go.
    app.world_mut().entity_mut(mesh).remove::<ReadsCurvature>();
    app.update();
    assert_eq!(has(&app, seeing), (false, false, false));
    assert_eq!(has(&app, own), (false, true, false));
}

/// A bare app running the texture checks, and a handle to an image that is not there (yet).
fn texture_check_app() -> (App, Handle<Image>) {
    use bevy_badf::material::{FailedSurfaceTextures, check_surface_textures};
    let mut app = bare_app();
    app.init_asset::<Mesh>()
        .init_resource::<FailedSurfaceTextures>()
        .init_resource::<PrepareAgain>()
        .add_systems(
            PostUpdate,
            (check_surface_textures, send_prepare_again)
                .chain()
                .after(AssetEventSystems),
        );
    let texture = app
        .world_mut()
        .resource_mut::<Assets<Image>>()
        .reserve_handle();
    (app, texture)
}

/// Whether `texture` is known as failed.
fn failed_texture(app: &App, texture: &Handle<Image>) -> bool {
    app.world()
        .resource::<bevy_badf::material::FailedSurfaceTextures>()
        .0
        .contains(&texture.id())
}

/// A surface texture that is not there is known as failed (the factor alone is drawn); when
/// the image arrives the failure is forgotten and the material is asked to be prepared again
/// (one `Modified` event, no write), so it binds the texture.
#[test]
fn a_failed_surface_texture_recovers_when_its_image_arrives() {
    let (mut app, texture) = texture_check_app();
    let m = BadfMaterial::new(common::base())
        .unwrap()
        .with_surface(BadfSurface {
            base_color_texture: Some(texture.clone()),
            ..default()
        });
    let handle = add(&mut app, m);
    app.update();
    app.update();
    let failed = |app: &App| failed_texture(app, &texture);
    assert!(failed(&app), "a handle to no image is a failed texture");
    app.world_mut()
        .resource_mut::<Assets<Image>>()
        .insert(&texture, Image::default())
        .unwrap();
    // The update that sees the image asks for the material to be prepared again (its
    // `Modified` event), without writing it.
    let before = material(&app, &handle);
    app.update();
    assert!(
        !failed(&app),
        "the failure is forgotten once the image is there"
    );
    assert_eq!(
        modified(&app, &handle),
        1,
        "the material is prepared again, once"
    );
    assert_eq!(material(&app, &handle), before);
    app.update();
    assert_eq!(modified(&app, &handle), 0, "and only once");
}

/// The output's system on a bare app: the HDR cameras' tonemapper goes into the table (the
/// first HDR camera's, by entity order), and each cause is warned about once however many frames
/// run — HDR cameras that disagree, a LUT tonemapper without its LUT, sectional grading, a
/// The generated `bevy_badf::hdr_refines` library follows the HDR cameras' tonemapper: the
/// refinement is compiled in for a table tonemapper's (SomewhatBoringDisplayTransform, which
/// needs no LUT) and out again for a closed form's (Reinhard), and the library is not
/// rewritten while that does not change.
#[test]
fn the_hdr_refinement_is_compiled_in_only_for_a_table_tonemapper() {
    use bevy::camera::Hdr;
    use bevy::core_pipeline::tonemapping::Tonemapping;
    use bevy::shader::{Shader, Source};
    use bevy_badf::output::BadfOutputPlugin;
    let mut app = common::bare_app();
    app.init_asset::<Shader>()
        .add_plugins(BadfOutputPlugin)
        .add_systems(
            PostUpdate,
            bevy_badf::material::track_authored_output
                .in_set(bevy_badf::output::BadfOutputSystems::Inputs),
        );
    let _material = app
        .world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .add(BadfMaterial::new(common::base()).unwrap());
    // The library's constant, and how often it was written since the last look.
    let refines = |app: &mut App| {
        let shaders = app.world().resource::<Assets<Shader>>();
        let (_, shader) = shaders
            .iter()
            .find(|(_, s)| s.path == "bevy_badf/hdr_refines.wgsl")
            .expect("the library is added with the plugin");
        let Source::Wgsl(text) = &shader.source else {
            panic!("a WGSL library");
        };
        let value = if text.contains("const HDR_REFINES: bool = true;") {
            true
        } else {
            assert!(text.contains("const HDR_REFINES: bool = false;"), "{text}");
            false
        };
        let modified = app
            .world_mut()
            .resource_mut::<Messages<AssetEvent<Shader>>>()
            .drain()
            .filter(|e| matches!(e, AssetEvent::Modified { .. }))
            .count();
        (value, modified)
    };
    app.update();
    assert_eq!(refines(&mut app), (false, 0), "no camera: nothing refined");
    let camera = app
        .world_mut()
        .spawn((
            Camera::default(),
            Tonemapping::SomewhatBoringDisplayTransform,
            Hdr,
        ))
        .id();
    app.update();
    assert_eq!(refines(&mut app), (true, 1));
    app.update();
    app.update();
    assert_eq!(refines(&mut app).1, 0, "rewritten only on a change");
    app.world_mut()
        .entity_mut(camera)
        .insert(Tonemapping::Reinhard);
    app.update();
    assert_eq!(refines(&mut app), (false, 1));
}

/// tonemapper that cannot show every colour (AcesFitted) — and nothing for one that can
/// (Reinhard).
#[test]
fn the_output_system_writes_the_hdr_tonemapper_and_warns_once_per_cause() {
    use bevy::camera::Hdr;
    use bevy::core_pipeline::tonemapping::Tonemapping;
    use bevy::render::view::{ColorGrading, ColorGradingSection};
    use bevy_badf::output::{
        BadfOutputPlugin, BadfOutputState, BadfOutputWarnings, INVERSE_TONEMAPPING, TABLE_SIZE,
        TABLE_TONEMAPPERS, tonemapper_code,
    };
    let mut app = common::bare_app();
    app.init_asset::<bevy::shader::Shader>()
        .add_plugins(BadfOutputPlugin)
        .add_systems(
            PostUpdate,
            bevy_badf::material::track_authored_output
                .in_set(bevy_badf::output::BadfOutputSystems::Inputs),
        );
    let badf = common::base();
    // An authored material (kept alive: the system does nothing without one).
    let _material = app
        .world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .add(BadfMaterial::new(badf).unwrap());
    let grading = ColorGrading {
        shadows: ColorGradingSection {
            saturation: 0.5,
            ..default()
        },
        ..default()
    };
    let world = app.world_mut();
    let reinhard = world
        .spawn((Camera::default(), Tonemapping::Reinhard, Hdr))
        .id();
    let aces = world
        .spawn((Camera::default(), Tonemapping::AcesFitted, Hdr))
        .id();
    // The first HDR camera by entity order (`Ord for Entity`).
    let first = if reinhard < aces {
        Tonemapping::Reinhard
    } else {
        Tonemapping::AcesFitted
    };
    world.spawn((Camera::default(), Tonemapping::TonyMcMapface));
    world.spawn((Camera::default(), Tonemapping::None, grading));
    for _ in 0..3 {
        app.update();
    }
    let world = app.world();
    let state = world.resource::<BadfOutputState>();
    assert_eq!(state.hdr, first);
    let image = world
        .resource::<Assets<Image>>()
        .get(&INVERSE_TONEMAPPING)
        .unwrap();
    let texels: &[f32] = bytemuck::cast_slice(image.data.as_ref().unwrap());
    let n = TABLE_SIZE;
    let code = texels[TABLE_TONEMAPPERS.len() * n * n * n * 4];
    assert_eq!(code, tonemapper_code(first) as f32);
    let warnings = &world.resource::<BadfOutputWarnings>().0;
    let count = |needle: &str| warnings.iter().filter(|w| w.contains(needle)).count();
    assert_eq!(count("use different tonemappers"), 1, "{warnings:#?}");
    assert_eq!(count("needs bevy's `tonemapping_luts`"), 1, "{warnings:#?}");
    assert_eq!(count("sectional grading"), 1, "{warnings:#?}");
    assert_eq!(count("Tonemapping::AcesFitted cannot"), 1, "{warnings:#?}");
    assert_eq!(count("Tonemapping::Reinhard cannot"), 0, "{warnings:#?}");
    assert_eq!(warnings.len(), 4, "{warnings:#?}");
}

/// A layer texture (a ramp's image) that is not there is known as failed — its layer is drawn
/// without it — and recovers as a surface texture does: forgotten once the image arrives, the
/// material prepared again without a write.
#[test]
fn a_failed_layer_texture_recovers_when_its_image_arrives() {
    let (mut app, texture) = texture_check_app();
    let mut badf = common::base();
    badf.layers[0].textures.ramp = Some(Ramp {
        image: "ramps/r.png".into(),
        filter: TextureFilter::Linear,
        target: RampTarget::Profile,
        axis: RampAxis::Flat,
    });
    let m = BadfMaterial::new(badf)
        .unwrap()
        .with_layer_image("ramps/r.png", texture.clone());
    let handle = add(&mut app, m);
    app.update();
    app.update();
    let failed = |app: &App| failed_texture(app, &texture);
    assert!(
        failed(&app),
        "a handle to no image is a failed layer texture"
    );
    app.world_mut()
        .resource_mut::<Assets<Image>>()
        .insert(&texture, Image::default())
        .unwrap();
    let before = material(&app, &handle);
    app.update();
    assert!(!failed(&app), "forgotten once the image is there");
    assert_eq!(modified(&app, &handle), 1, "prepared again, once");
    assert_eq!(material(&app, &handle), before);
}
