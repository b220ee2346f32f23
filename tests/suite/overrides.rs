//! Per-entity layer overrides (`BadfLayerOverrides`): the f64 reference's meaning
//! (`LayerOverride::apply`), validation, the slots and tags on a bare app, and on the GPU
//! entities sharing one material (keyed too), each against the reference with its overrides.

use core::f64::consts::PI;

use bevy::math::DVec3;
use bevy::mesh::MeshTag;
use bevy::prelude::*;
use bevy_badf::frame::{FrameSlots, IlluminationFrameSource};
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;
use bevy_badf::overrides::{BadfLayerOverrides, OverrideSlots};
use bevy_badf::scene_table::{LayerOverrideTexels, OVERRIDE_TEXELS, draw_tag};

fn toon() -> Badf {
    Badf::new(
        Rgba::rgb(0.1, 0.1, 0.2),
        vec![
            Layer::new(
                DVec3::Z,
                ShadingType::Diffuse,
                Profile::new(0.2, 0.7, 1.4).unwrap(),
                Rgba::rgb(0.9, 0.6, 0.3),
                Blend::Add,
            )
            .unwrap(),
            Layer::new(
                DVec3::new(0.3, 0.3, 1.0),
                ShadingType::Specular,
                Profile::new(0.0, 0.2, 0.4).unwrap(),
                Rgba::new(1.0, 1.0, 0.9, 0.8),
                Blend::Alpha,
            )
            .unwrap(),
        ],
    )
    .unwrap()
}

fn over(color: [f64; 3], alpha: f64, offset: f64) -> LayerOverride {
    LayerOverride {
        color: DVec3::from_array(color),
        alpha,
        offset,
    }
}

/// The override's meaning in the reference: the identity changes nothing; a shift moves the
/// profile along u (α'(u) = α(u − s), with u clamped to [0, π] first), keeping its widths; the
/// colour is multiplied and clamped to 1, alpha scaled; the concave colour of a shaped layer too.
#[test]
fn an_override_tints_scales_and_shifts_a_layer_in_the_reference() {
    let badf = toon();
    assert_eq!(badf.with_overrides(&[LayerOverride::IDENTITY; 2]), badf);
    let layer = &badf.layers[0];
    for s in [-0.5, 0.0, 0.3, 1.0] {
        let shifted = over([1.0; 3], 1.0, s).apply(layer);
        let mut compared = 0;
        for k in 0..=200 {
            let u = PI * k as f64 / 200.0;
            // α(u − s) wherever u − s stays in the profile's domain.
            if (0.0..=PI).contains(&(u - s)) {
                let want = layer.profile.eval(u - s);
                assert!(
                    (shifted.profile.eval(u) - want).abs() < 1e-12,
                    "s {s}, u {u}"
                );
                compared += 1;
            }
        }
        assert!(compared > 60, "{compared} angles compared at s = {s}");
    }
    // The limits: +π lights everything (α ≡ 1), −π nothing past the cut-off width.
    let (lit, dark) = (
        over([1.0; 3], 1.0, PI).apply(layer),
        over([1.0; 3], 1.0, -PI).apply(layer),
    );
    for k in 0..=20 {
        let u = PI * k as f64 / 20.0;
        assert_eq!(lit.profile.eval(u), 1.0);
        assert_eq!(dark.profile.eval(u), 0.0);
    }
    // Past u = 0: a shift below −τ makes even u = 0 partly fallen off.
    let darker = over([1.0; 3], 1.0, -0.6).apply(layer);
    let at0 = darker.profile.eval(0.0);
    assert!(
        at0 < 1.0 && (at0 - layer.profile.eval(0.6)).abs() < 1e-12,
        "{at0}"
    );
    let tinted = over([2.0, 0.5, 0.0], 0.25, 0.0).apply(layer);
    assert_eq!(tinted.color, Rgba::new(1.0, 0.3, 0.0, 0.25));
    let shaped = layer.clone().with_shape(Shape {
        slope: 2.0,
        offset: 0.3,
        convex: Rgba::rgb(0.4, 0.4, 0.4),
        concave: Rgba::new(0.2, 0.8, 0.6, 0.5),
    });
    let s = over([2.0, 0.5, 1.0], 0.5, 0.0)
        .apply(&shaped)
        .shape
        .unwrap();
    assert_eq!(s.convex, Rgba::new(0.8, 0.2, 0.4, 0.5));
    assert_eq!(s.concave, Rgba::new(0.4, 0.4, 0.6, 0.25));
    // Overrides past the layers are ignored.
    assert_eq!(
        badf.with_overrides(&[LayerOverride::IDENTITY; 5])
            .layers
            .len(),
        2
    );
}

/// Every bad value names its field and range.
#[test]
fn bad_overrides_name_the_field_and_its_range() {
    let cases = [
        (over([1.0, f64::NAN, 1.0], 1.0, 0.0), "layers[1].color.y"),
        (over([-0.1, 1.0, 1.0], 1.0, 0.0), "layers[1].color.x"),
        (over([1.0, 1.0, 300.0], 1.0, 0.0), "layers[1].color.z"),
        (over([1.0; 3], 1.5, 0.0), "layers[1].alpha"),
        (over([1.0; 3], 1.0, 3.5), "layers[1].offset"),
        (over([1.0; 3], 1.0, f64::INFINITY), "layers[1].offset"),
    ];
    for (o, path) in cases {
        let err = BadfLayerOverrides::new(vec![LayerOverride::IDENTITY, o])
            .validate()
            .unwrap_err();
        assert_eq!(err.path, path);
        let text = err.to_string();
        assert!(text.starts_with(path), "{text}");
        if !matches!(err.kind, ErrorKind::NotFinite { .. }) {
            assert!(text.contains("allowed"), "{text}");
        }
    }
    let err = BadfLayerOverrides::new(vec![LayerOverride::IDENTITY; MAX_LAYERS + 1])
        .validate()
        .unwrap_err();
    assert_eq!(err.path, "layers");
    assert!(err.to_string().contains(&MAX_LAYERS.to_string()), "{err}");
}

fn bare_app() -> App {
    let mut app = crate::common::bare_app();
    app.init_asset::<Shader>().add_plugins((
        bevy_badf::frame::IlluminationFramePlugin,
        bevy_badf::overrides::LayerOverridesPlugin,
    ));
    app
}

fn tag(app: &App, e: Entity) -> Option<u32> {
    app.world().get::<MeshTag>(e).map(|t| t.0)
}

/// The texels of override slot `slot`.
fn slot_texels(app: &App, slot: u32) -> Vec<Vec4> {
    let texels = &app.world().resource::<LayerOverrideTexels>().0;
    let at = slot as usize * OVERRIDE_TEXELS;
    texels[at..at + OVERRIDE_TEXELS].to_vec()
}

/// Slots on a bare app: equal overrides share a slot, the tag composes the frame and override
/// slots, the identity takes none, an app's own tag and an invalid edit are kept, a removed
/// component or tag is followed.
#[test]
fn overrides_take_shared_slots_and_compose_with_frames_in_one_tag() {
    let mut app = bare_app();
    let material = app
        .world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .add(BadfMaterial::new(toon()).unwrap());
    let red = BadfLayerOverrides::layer(1, over([1.0, 0.2, 0.2], 0.5, -0.3));
    let blue = BadfLayerOverrides::new(vec![over([0.2, 0.2, 1.0], 1.0, 0.4)]);
    let spawn = |app: &mut App, o: BadfLayerOverrides| {
        app.world_mut()
            .spawn((MeshMaterial3d(material.clone()), o))
            .id()
    };
    let a = spawn(&mut app, red.clone());
    let b = spawn(&mut app, red.clone());
    let c = spawn(&mut app, blue.clone());
    let identity = spawn(
        &mut app,
        BadfLayerOverrides::new(vec![LayerOverride::IDENTITY]),
    );
    let own = spawn(&mut app, blue.clone());
    app.world_mut().entity_mut(own).insert(MeshTag(7));
    let bad = spawn(
        &mut app,
        BadfLayerOverrides::layer(0, over([1.0; 3], 2.0, 0.0)),
    );
    app.world_mut()
        .entity_mut(c)
        .insert(IlluminationFrameSource::World(Quat::from_rotation_y(0.5)));
    app.update();
    let slots = app.world().resource::<OverrideSlots>();
    let (sa, sc) = (slots.slot(a).unwrap(), slots.slot(c).unwrap());
    assert_eq!(slots.slot(b), Some(sa));
    assert_ne!(sa, sc);
    assert_eq!(slots.slot(identity), None);
    assert_eq!(slots.slot(own), None);
    assert_eq!(slots.slot(bad), None);
    assert_eq!(slots.len(), 2);
    let frame = app.world().resource::<FrameSlots>().slot(c).unwrap();
    assert_eq!(tag(&app, a), draw_tag(None, Some(sa)).map(|t| t.0));
    assert_eq!(tag(&app, b), tag(&app, a));
    assert_eq!(tag(&app, c), draw_tag(Some(frame), Some(sc)).map(|t| t.0));
    assert_eq!(tag(&app, identity), None);
    assert_eq!(tag(&app, own), Some(7));
    assert_eq!(tag(&app, bad), None);
    // The texels: per layer (rgb multiplier, alpha scale), then the shifts four to a texel.
    let t = slot_texels(&app, sa);
    assert_eq!(t[0], Vec4::ONE);
    assert_eq!(t[1], Vec4::new(1.0, 0.2, 0.2, 0.5));
    assert_eq!(t[2..MAX_LAYERS], vec![Vec4::ONE; MAX_LAYERS - 2]);
    assert_eq!(t[MAX_LAYERS], Vec4::new(0.0, -0.3, 0.0, 0.0));
    assert_eq!(slot_texels(&app, sc)[MAX_LAYERS].x, 0.4);
    // An invalid edit keeps the last good overrides.
    app.world_mut()
        .entity_mut(a)
        .insert(BadfLayerOverrides::layer(0, over([1.0; 3], 1.0, f64::NAN)));
    app.update();
    assert_eq!(app.world().resource::<OverrideSlots>().slot(a), Some(sa));
    // Another valid set: a new slot, and the old one still holds b.
    app.world_mut().entity_mut(a).insert(blue.clone());
    app.update();
    assert_eq!(app.world().resource::<OverrideSlots>().slot(a), Some(sc));
    assert_eq!(app.world().resource::<OverrideSlots>().slot(b), Some(sa));
    // The overrides go away: c keeps its frame's tag, b's slot is freed with its last user.
    app.world_mut().entity_mut(c).remove::<BadfLayerOverrides>();
    app.world_mut()
        .entity_mut(b)
        .insert(BadfLayerOverrides::default());
    app.update();
    assert_eq!(tag(&app, c), draw_tag(Some(frame), None).map(|t| t.0));
    assert_eq!(tag(&app, b), None);
    assert_eq!(app.world().resource::<OverrideSlots>().len(), 1);
    // The app removes the plugin's tag: it comes back.
    app.world_mut().entity_mut(a).remove::<MeshTag>();
    app.update();
    assert_eq!(tag(&app, a), draw_tag(None, Some(sc)).map(|t| t.0));
    // A despawned entity frees its slot.
    app.world_mut().despawn(a);
    app.world_mut().despawn(c);
    app.update();
    assert!(app.world().resource::<OverrideSlots>().is_empty());
}

/// The override reads are compiled in only once some entity has overrides, and then stay in
/// (the generated library says so).
#[test]
fn the_override_reads_are_compiled_in_once_overrides_are_used() {
    use bevy_badf::overrides::BadfOverridesCompiled;
    let mut app = bare_app();
    let library = |app: &App| {
        let shaders = app.world().resource::<Assets<Shader>>();
        let (_, shader) = shaders
            .iter()
            .find(|(_, s)| s.path == "bevy_badf/overrides_compiled.wgsl")
            .expect("the generated library");
        let text = shader.source.as_str();
        let on = text.contains("const OVERRIDES_COMPILED: bool = true;");
        assert!(
            on || text.contains("const OVERRIDES_COMPILED: bool = false;"),
            "{text}"
        );
        on
    };
    let e = app.world_mut().spawn(BadfLayerOverrides::default()).id();
    app.update();
    assert!(!app.world().resource::<BadfOverridesCompiled>().0);
    assert!(!library(&app), "identity overrides compile nothing in");
    app.world_mut()
        .entity_mut(e)
        .insert(BadfLayerOverrides::layer(0, over([0.5; 3], 1.0, 0.0)));
    app.update();
    assert!(app.world().resource::<BadfOverridesCompiled>().0);
    assert!(library(&app));
    // The last override goes: the reads stay compiled in (no second recompile).
    app.world_mut().despawn(e);
    app.update();
    assert!(app.world().resource::<OverrideSlots>().is_empty());
    assert!(library(&app));
}

#[cfg(feature = "headless")]
mod gpu {
    use super::*;
    use crate::common;
    use bevy_badf::headless::{Headless, SwatchSheet};
    use bevy_badf::keys::KeyedBadf;

    const TOL: f64 = 2.0 / 255.0;

    fn check(image: &Image, sheet: &SwatchSheet, refs: &[(Badf, EvalContext)]) -> f64 {
        let cmp = common::compare_sheet(image, sheet, 0.95, 3e-3, TOL, |i| {
            refs.get(i as usize).cloned()
        })
        .unwrap();
        println!(
            "overrides: {} pixels, max error {:.3}/255",
            cmp.pixels, cmp.max_err
        );
        cmp.assert_clean(refs.len() * sheet.interior_pixels(0.95));
        cmp.max_err
    }

    /// The overrides of each swatch in the GPU tests: none, a tint with alpha, shifts both
    /// ways, everything at its limits.
    fn sets() -> Vec<BadfLayerOverrides> {
        vec![
            BadfLayerOverrides::default(),
            BadfLayerOverrides::new(vec![
                over([0.3, 1.0, 2.0], 1.0, 0.0),
                over([1.0, 0.4, 0.4], 0.5, 0.0),
            ]),
            BadfLayerOverrides::new(vec![over([1.0; 3], 1.0, 0.6), over([1.0; 3], 1.0, -0.3)]),
            BadfLayerOverrides::new(vec![
                over([MAX_COLOR_SCALE, 0.0, 1.0], 0.0, -PI),
                over([1.0; 3], 1.0, PI),
            ]),
        ]
    }

    /// One material, four entities, four sets of overrides, one of them with its own frame:
    /// each against the reference with its overrides; then an edit shows on the next frame.
    #[test]
    fn entities_sharing_a_material_draw_their_own_overrides() {
        let sets = sets();
        let sheet = SwatchSheet::for_count(sets.len(), 64);
        let mut app = Headless::quiet();
        let shared = app
            .world_mut()
            .resource_mut::<Assets<BadfMaterial>>()
            .add(BadfMaterial::new(toon()).unwrap());
        let scene = sheet.spawn_handles(app.world_mut(), vec![shared; sets.len()]);
        for (entity, o) in scene.swatches.iter().zip(&sets) {
            app.world_mut().entity_mut(*entity).insert(o.clone());
        }
        let q = Quat::from_euler(EulerRot::YXZ, 0.7, -0.4, 0.0);
        app.world_mut()
            .entity_mut(scene.swatches[2])
            .insert(IlluminationFrameSource::World(q));
        let refs = |sets: &[BadfLayerOverrides]| -> Vec<(Badf, EvalContext)> {
            sets.iter()
                .enumerate()
                .map(|(i, o)| {
                    let frame = if i == 2 {
                        IlluminationFrame::world(q.as_dquat())
                    } else {
                        IlluminationFrame::default()
                    };
                    let ctx = EvalContext {
                        frame,
                        ..Default::default()
                    };
                    (toon().with_overrides(&o.layers), ctx)
                })
                .collect()
        };
        let image = app.capture(&scene.target).unwrap();
        check(&image, &sheet, &refs(&sets));
        // The overrides change the picture (the test can tell them apart).
        let plain = toon();
        let tinted = toon().with_overrides(&sets[1].layers);
        let n = DVec3::new(0.2, 0.3, 1.0);
        let ctx = EvalContext::default();
        assert!(plain.eval(n, DVec3::Z, &ctx) != tinted.eval(n, DVec3::Z, &ctx));
        // Swap two entities' overrides: the next frame shows it.
        let mut swapped = sets.clone();
        swapped.swap(0, 1);
        app.world_mut()
            .entity_mut(scene.swatches[0])
            .insert(swapped[0].clone());
        app.world_mut()
            .entity_mut(scene.swatches[1])
            .insert(swapped[1].clone());
        let image = app.capture(&scene.target).unwrap();
        check(&image, &sheet, &refs(&swapped));
    }

    /// Draw batches in the render world's opaque phases (batch sets, bins and unbatchable
    /// entities, over every view) after the last frame.
    fn batches(app: &mut Headless) -> usize {
        use bevy::core_pipeline::core_3d::Opaque3d;
        use bevy::render::render_phase::ViewBinnedRenderPhases;
        let world = app.app_mut().sub_app(bevy::render::RenderApp).world();
        world
            .resource::<ViewBinnedRenderPhases<Opaque3d>>()
            .values()
            .map(|p| {
                p.multidrawable_meshes.len()
                    + p.batchable_meshes.len()
                    + p.unbatchable_meshes
                        .values()
                        .map(|u| u.entities.len())
                        .sum::<usize>()
            })
            .sum()
    }

    /// Entities sharing one material with different overrides draw in the batches of the same
    /// entities without overrides; a material each takes a batch each.
    #[test]
    fn different_overrides_on_one_material_stay_one_batch() {
        const N: usize = 12;
        let sheet = SwatchSheet::for_count(N, 32);
        let count = |overrides: bool, own_materials: bool| {
            let mut app = Headless::quiet();
            let materials: Vec<Handle<BadfMaterial>> = {
                let mut assets = app.world_mut().resource_mut::<Assets<BadfMaterial>>();
                if own_materials {
                    (0..N)
                        .map(|_| assets.add(BadfMaterial::new(toon()).unwrap()))
                        .collect()
                } else {
                    vec![assets.add(BadfMaterial::new(toon()).unwrap()); N]
                }
            };
            let scene = sheet.spawn_handles(app.world_mut(), materials);
            if overrides {
                for (i, e) in scene.swatches.iter().enumerate() {
                    let o = over([1.0, 0.05 * i as f64, 1.0], 1.0, 0.02 * i as f64);
                    app.world_mut()
                        .entity_mut(*e)
                        .insert(BadfLayerOverrides::layer(0, o));
                }
            }
            app.capture(&scene.target).unwrap();
            let slots = app.world().resource::<OverrideSlots>().len();
            (batches(&mut app), slots)
        };
        let (plain, no_slots) = count(false, false);
        let (overridden, slots) = count(true, false);
        let (separate, _) = count(false, true);
        println!(
            "batches: {plain} plain, {overridden} with {slots} override sets, {separate} with {N} materials"
        );
        assert_eq!((no_slots, slots), (0, N));
        assert!(plain >= 1);
        assert_eq!(overridden, plain, "overrides add no batch");
        assert!(separate >= N, "a material each: {separate} batches");
    }

    /// A look of screen layers only keeps Bevy's vertex stage: the fragment reads the draw's
    /// tag itself.
    #[test]
    fn a_screen_only_look_reads_its_overrides_in_the_fragment() {
        let rim = Badf::new(
            Rgba::rgb(0.2, 0.1, 0.1),
            vec![
                Layer::new(
                    DVec3::new(0.0, 0.0, 1.0),
                    ShadingType::Screen,
                    Profile::new(0.3, 0.9, 1.6).unwrap(),
                    Rgba::rgb(0.8, 0.7, 0.4),
                    Blend::Add,
                )
                .unwrap(),
                Layer::new(
                    DVec3::new(0.5, 0.6, 0.4),
                    ShadingType::Screen,
                    Profile::new(0.0, 0.3, 0.5).unwrap(),
                    Rgba::new(0.3, 0.6, 1.0, 0.9),
                    Blend::Alpha,
                )
                .unwrap(),
            ],
        )
        .unwrap();
        let key =
            bevy_badf::material::BadfPipelineKey::from(&BadfMaterial::new(rim.clone()).unwrap());
        assert!(!key.custom_vertex(), "the test needs Bevy's vertex stage");
        let sets = [
            BadfLayerOverrides::default(),
            BadfLayerOverrides::new(vec![
                over([0.5, 1.0, 1.5], 0.7, -0.4),
                over([1.0; 3], 0.5, 0.6),
            ]),
        ];
        let sheet = SwatchSheet::for_count(sets.len(), 64);
        let mut app = Headless::quiet();
        let shared = app
            .world_mut()
            .resource_mut::<Assets<BadfMaterial>>()
            .add(BadfMaterial::new(rim.clone()).unwrap());
        let scene = sheet.spawn_handles(app.world_mut(), vec![shared; sets.len()]);
        for (e, o) in scene.swatches.iter().zip(&sets) {
            app.world_mut().entity_mut(*e).insert(o.clone());
        }
        let image = app.capture(&scene.target).unwrap();
        let refs: Vec<(Badf, EvalContext)> = sets
            .iter()
            .map(|o| (rim.with_overrides(&o.layers), EvalContext::default()))
            .collect();
        check(&image, &sheet, &refs);
    }

    /// A keyed material shared by entities with their own frames and overrides: the overrides
    /// apply to the layer the keys give.
    #[test]
    fn overrides_apply_after_keys() {
        let keys = common::front_back(KeySource::LightInView);
        let keyed = KeyedBadf::new(common::base(), keys.clone()).unwrap();
        let sets = sets();
        let angles = [0.0, PI, PI / 2.0, 2.2];
        let sheet = SwatchSheet::for_count(angles.len(), 64);
        let mut app = Headless::quiet();
        let shared = app.world_mut().resource_mut::<Assets<BadfMaterial>>().add(
            BadfMaterial::new(common::base())
                .unwrap()
                .with_keys(keys)
                .unwrap(),
        );
        let scene = sheet.spawn_handles(app.world_mut(), vec![shared; angles.len()]);
        for ((entity, a), o) in scene.swatches.iter().zip(angles).zip(&sets) {
            app.world_mut().entity_mut(*entity).insert((
                IlluminationFrameSource::World(Quat::from_rotation_y(a as f32)),
                o.clone(),
            ));
        }
        let image = app.capture(&scene.target).unwrap();
        let refs: Vec<(Badf, EvalContext)> = angles
            .iter()
            .zip(&sets)
            .map(|(a, o)| {
                let ctx = EvalContext {
                    frame: IlluminationFrame::world(Quat::from_rotation_y(*a as f32).as_dquat()),
                    ..Default::default()
                };
                let omega = bevy_badf::keys::key_direction(
                    KeySource::LightInView,
                    DVec3::Z,
                    &ctx,
                    bevy::math::DQuat::IDENTITY,
                );
                (keyed.at(omega).with_overrides(&o.layers), ctx)
            })
            .collect();
        check(&image, &sheet, &refs);
    }
}
