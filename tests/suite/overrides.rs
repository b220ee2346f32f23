//! Per-entity layer overrides (`BadfLayerOverrides`): the f64 reference's meaning
//! (`LayerOverride::apply`), validation, and the slots, tags and generated library on a bare
//! app. The GPU tests are in `gpu_overrides.rs`.

use core::f64::consts::PI;

use bevy::math::DVec3;
use bevy::mesh::MeshTag;
use bevy::prelude::*;
use bevy_badf::frame::{FrameSlots, IlluminationFrameSource};
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;
use bevy_badf::overrides::{BadfLayerOverrides, OverrideSlots};
use bevy_badf::scene_table::{LayerOverrideTexels, OVERRIDE_TEXELS};

pub(crate) fn toon() -> Badf {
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

pub(crate) fn over(color: [f64; 3], alpha: f64, offset: f64) -> LayerOverride {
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

use crate::common::drawn;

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
    assert_eq!(drawn(&app, a), Some((None, Some(sa))));
    assert_eq!(tag(&app, b), tag(&app, a));
    assert_eq!(drawn(&app, c), Some((Some(frame), Some(sc))));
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
    assert_eq!(drawn(&app, c), Some((Some(frame), None)));
    assert_eq!(tag(&app, b), None);
    assert_eq!(app.world().resource::<OverrideSlots>().len(), 1);
    // The app removes the plugin's tag: it comes back.
    app.world_mut().entity_mut(a).remove::<MeshTag>();
    app.update();
    assert_eq!(drawn(&app, a), Some((None, Some(sc))));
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
