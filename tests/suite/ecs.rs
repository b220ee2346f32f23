//! The fast tier: the plugin's main-world systems on a bare app (`MinimalPlugins`, assets and
//! transforms, no renderer or GPU) — frame sources, key components and tables, last-good
//! validation, which entities read κ and which cameras run the curvature pass.

use crate::common;

use bevy::asset::AssetEventSystems;
use bevy::camera::visibility::VisibleEntities;
use bevy::core_pipeline::prepass::{DepthPrepass, NormalPrepass};
use bevy::math::{DQuat, DVec3};
use bevy::prelude::*;
use bevy::render::storage::ShaderBuffer;
use bevy_badf::curvature::{CurvaturePass, CurvatureSettings, ReadsCurvature};
use bevy_badf::frame::IlluminationFrameSource;
use bevy_badf::material::{
    BadfKeys, BadfMaterial, BadfSurface, LastGoodBadfs, apply_key_components, keep_last_good_badf,
    mark_curvature_readers, update_key_tables,
};
use bevy_badf::model::*;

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

fn close(a: DQuat, b: Quat) -> bool {
    a.dot(b.as_dquat()).abs() > 1.0 - 1e-9
}

#[test]
fn a_light_source_writes_the_lights_rotation_into_the_material_and_follows_it() {
    let mut app = bare_app();
    app.add_plugins(bevy_badf::frame::IlluminationFramePlugin);
    let handle = add(&mut app, BadfMaterial::new(common::base()).unwrap());
    let q1 = Quat::from_euler(EulerRot::YXZ, -0.6, 0.5, 0.0);
    let sun = app.world_mut().spawn(Transform::from_rotation(q1)).id();
    let first = app
        .world_mut()
        .spawn((
            MeshMaterial3d(handle.clone()),
            IlluminationFrameSource::light(sun),
        ))
        .id();
    // A second entity on the same material names another frame: the first one's wins.
    let second = app
        .world_mut()
        .spawn((
            MeshMaterial3d(handle.clone()),
            IlluminationFrameSource::World(Quat::from_rotation_x(1.0)),
        ))
        .id();
    app.update();
    let m = material(&app, &handle);
    assert_eq!(m.frame.space, FrameSpace::World);
    assert!(close(m.frame.rotation, q1), "{:?}", m.frame);
    // The sun turns: the material follows in the same update.
    let q2 = Quat::from_rotation_y(1.2);
    app.world_mut()
        .entity_mut(sun)
        .insert(Transform::from_rotation(q2));
    app.update();
    assert!(close(material(&app, &handle).frame.rotation, q2));
    // Nothing moves: the material is not written.
    app.update();
    assert_eq!(modified(&app, &handle), 0);
    // The light goes away: no panic, the last frame stays (once the second entity, which
    // would now win the material, is gone too).
    app.world_mut().despawn(second);
    app.world_mut().despawn(sun);
    app.update();
    assert!(close(material(&app, &handle).frame.rotation, q2));
    assert!(app.world().get_entity(first).is_ok());
}

#[test]
fn key_components_are_written_into_the_material_once() {
    let mut app = bare_app();
    app.add_systems(PostUpdate, apply_key_components.before(AssetEventSystems));
    let handle = add(&mut app, BadfMaterial::new(common::base()).unwrap());
    let keys = common::front_back(KeySource::ViewInObject);
    app.world_mut()
        .spawn((MeshMaterial3d(handle.clone()), BadfKeys(keys.clone())));
    app.update();
    assert_eq!(material(&app, &handle).keys, keys);
    assert_eq!(modified(&app, &handle), 1);
    app.update();
    assert_eq!(
        modified(&app, &handle),
        0,
        "unchanged keys wrote the material"
    );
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
fn key_tables_only_for_keyed_materials_rewritten_in_place() {
    let mut app = bare_app();
    app.add_systems(PostUpdate, update_key_tables.after(AssetEventSystems));
    let plain = add(&mut app, BadfMaterial::new(common::base()).unwrap());
    let keyed = add(
        &mut app,
        BadfMaterial::new(common::base())
            .unwrap()
            .with_keys(common::front_back(KeySource::LightInView))
            .unwrap(),
    );
    app.update();
    app.update();
    assert_eq!(material(&app, &plain).key_table, None);
    let table = material(&app, &keyed)
        .key_table
        .expect("a keyed material has a table");
    let bytes = |app: &App, h: &Handle<ShaderBuffer>| {
        app.world()
            .resource::<Assets<ShaderBuffer>>()
            .get(h)
            .and_then(|b| b.data.clone())
            .expect("the table has data")
    };
    let before = bytes(&app, &table);
    // The frame turns: the same buffer holds the new table.
    app.world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .get_mut(&keyed)
        .unwrap()
        .frame = IlluminationFrame::world(DQuat::from_rotation_y(0.7));
    app.update();
    assert_eq!(material(&app, &keyed).key_table, Some(table.clone()));
    assert_ne!(bytes(&app, &table), before);
    // Keys removed: no table.
    app.world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .get_mut(&keyed)
        .unwrap()
        .keys = Keys::default();
    app.update();
    assert_eq!(material(&app, &keyed).key_table, None);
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

/// A surface texture that is not there is known as failed (the factor alone is drawn); when
/// the image arrives the failure is forgotten and the material is touched, so it is prepared
/// again with the texture.
#[test]
fn a_failed_surface_texture_recovers_when_its_image_arrives() {
    use bevy_badf::material::{FailedSurfaceTextures, check_surface_textures};
    let mut app = bare_app();
    app.init_asset::<Mesh>()
        .init_resource::<FailedSurfaceTextures>()
        .add_systems(PostUpdate, check_surface_textures.after(AssetEventSystems));
    let texture = app
        .world_mut()
        .resource_mut::<Assets<Image>>()
        .reserve_handle();
    let m = BadfMaterial::new(common::base())
        .unwrap()
        .with_surface(BadfSurface {
            base_color_texture: Some(texture.clone()),
            ..default()
        });
    let handle = add(&mut app, m);
    app.update();
    app.update();
    let failed = |app: &App| {
        app.world()
            .resource::<FailedSurfaceTextures>()
            .0
            .contains(&texture.id())
    };
    assert!(failed(&app), "a handle to no image is a failed texture");
    app.world_mut()
        .resource_mut::<Assets<Image>>()
        .insert(&texture, Image::default())
        .unwrap();
    // The update that sees the image touches the material; the next one delivers the event.
    app.update();
    assert!(
        !failed(&app),
        "the failure is forgotten once the image is there"
    );
    app.update();
    assert_eq!(
        modified(&app, &handle),
        1,
        "the material is touched once, to be prepared again"
    );
}

/// The output's system on a bare app: the HDR cameras' tonemapper goes into the table (the
/// first HDR camera's, by entity order), and each cause is warned about once however many frames
/// run — HDR cameras that disagree, a LUT tonemapper without its LUT, sectional grading, a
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
        .add_plugins(BadfOutputPlugin);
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
