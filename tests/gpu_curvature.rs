//! The curvature pass on lavapipe against analytic curvatures (see `bevy_badf::curvature` for
//! the formula): spheres, a bowl, a cylinder and a plane, orthographic and perspective; and its
//! behaviour in real scenes (only when needed, MSAA, several cameras, HDR, render layers,
//! resizing).

mod common;

use bevy::camera::{RenderTarget, ScalingMode};
use bevy::core_pipeline::prepass::NormalPrepass;
use bevy::core_pipeline::tonemapping::{DebandDither, Tonemapping};
use bevy::prelude::*;
use bevy_badf::curvature::{CURVATURE_TEXTURE, CurvatureAov, CurvaturePass, CurvatureSettings};
use bevy_badf::headless::{Headless, target_image};
use bevy_badf::material::BadfMaterial;
use bevy_badf::meshes;
use bevy_badf::model::*;

/// Image side, pixels. (Not 256: a unit sphere of exactly 128 px radius puts its normals on
/// half-steps of the 10-bit normal prepass near the centre, a worst case that is measured by
/// the `curvature_accuracy` example instead.)
const SIZE: u32 = 240;

/// One shape layer, so the pass runs.
fn shaped() -> Badf {
    Badf::new(
        Rgba::rgb(0.1, 0.1, 0.1),
        vec![
            Layer::new(
                bevy::math::DVec3::new(-0.4, 0.5, 0.8),
                ShadingType::Diffuse,
                Profile::HALF_LAMBERT,
                Rgba::WHITE,
                Blend::Add,
            )
            .unwrap()
            .with_shape(Shape {
                slope: 0.8,
                offset: 0.4,
                convex: Rgba::rgb(1.0, 0.8, 0.6),
                concave: Rgba::rgb(0.2, 0.3, 0.6),
            }),
        ],
    )
    .unwrap()
}

/// An orthographic camera seeing [−1, 1]² (a unit sphere fills it: r = ½ viewport height).
fn ortho_camera(target: Handle<Image>, size: f32) -> impl Bundle {
    (
        Camera3d::default(),
        Camera {
            clear_color: ClearColorConfig::Custom(Color::BLACK),
            ..default()
        },
        RenderTarget::Image(target.into()),
        Projection::from(OrthographicProjection {
            scaling_mode: ScalingMode::Fixed {
                width: size,
                height: size,
            },
            near: -10.0,
            far: 10.0,
            ..OrthographicProjection::default_3d()
        }),
        Transform::from_xyz(0.0, 0.0, 5.0),
        Tonemapping::None,
        DebandDither::Disabled,
        Msaa::Off,
    )
}

struct Scene {
    h: Headless,
    aov: CurvatureAov,
    camera: Entity,
}

/// `meshes` with `material` seen by `camera(target)`, with a κ readback.
fn scene<B: Bundle>(
    meshes: Vec<(Mesh, Transform)>,
    material: BadfMaterial,
    camera: impl FnOnce(Handle<Image>) -> B,
) -> Scene {
    let mut h = Headless::quiet();
    let world = h.world_mut();
    let target = world
        .resource_mut::<Assets<Image>>()
        .add(target_image(SIZE, SIZE));
    let aov = CurvatureAov::new(&mut world.resource_mut::<Assets<Image>>(), SIZE, SIZE);
    let material = world.resource_mut::<Assets<BadfMaterial>>().add(material);
    for (mesh, transform) in meshes {
        let mesh = world.resource_mut::<Assets<Mesh>>().add(mesh);
        world.spawn((Mesh3d(mesh), MeshMaterial3d(material.clone()), transform));
    }
    let camera = world.spawn((camera(target.clone()), aov.clone())).id();
    Scene { h, aov, camera }
}

fn shaped_material() -> BadfMaterial {
    BadfMaterial::new(shaped()).unwrap()
}

/// κ of every pixel after the scene settled.
fn kappa(s: &mut Scene) -> Vec<f32> {
    s.h.settle(4).unwrap();
    s.h.read_f32(&s.aov.curvature.clone()).unwrap()
}

/// Pixels whose centre is within `r` (fraction of the half-size) of the image centre.
fn disc(r: f64) -> impl Iterator<Item = usize> {
    (0..SIZE * SIZE).filter_map(move |i| {
        let (x, y) = ((i % SIZE) as f64 + 0.5, (i / SIZE) as f64 + 0.5);
        let c = SIZE as f64 / 2.0;
        let d = ((x - c).powi(2) + (y - c).powi(2)).sqrt() / c;
        (d <= r).then_some(i as usize)
    })
}

/// Largest relative error of κ against `want` over the disc of radius `r`, and the mean κ.
fn error(k: &[f32], want: f64, r: f64) -> (f64, f64) {
    let mut max = 0.0f64;
    let mut sum = 0.0;
    let mut n = 0;
    for i in disc(r) {
        let e = (k[i] as f64 - want).abs() / want.abs().max(1e-9);
        max = max.max(e);
        sum += k[i] as f64;
        n += 1;
    }
    (max, sum / n as f64)
}

fn sphere_mesh() -> Mesh {
    meshes::sphere(512, 256)
}

/// `meshes` under the orthographic camera seeing [−1, 1]².
fn make(meshes: Vec<(Mesh, Transform)>) -> Scene {
    scene(meshes, shaped_material(), |t| ortho_camera(t, 2.0))
}

fn perspective_camera(target: Handle<Image>, distance: f32, fov: f32) -> impl Bundle {
    (
        Camera3d::default(),
        Camera {
            clear_color: ClearColorConfig::Custom(Color::BLACK),
            ..default()
        },
        RenderTarget::Image(target.into()),
        Projection::from(PerspectiveProjection { fov, ..default() }),
        Transform::from_xyz(0.0, 0.0, distance).looking_at(Vec3::ZERO, Vec3::Y),
        Tonemapping::None,
        DebandDither::Disabled,
        Msaa::Off,
    )
}

fn assert_close(what: &str, k: &[f32], want: f64, r: f64, tol: f64) {
    let (max, mean) = error(k, want, r);
    println!(
        "{what}: κ mean {mean:.4} (want {want:.4}), max relative error {max:.4} within r ≤ {r}"
    );
    assert!(max <= tol, "{what}: max relative error {max} > {tol}");
}

#[test]
fn a_frontal_sphere_has_constant_kappa_one_over_its_screen_radius() {
    // r = ½ viewport height: κ = 2 over the whole disc.
    let mut s = make(vec![(sphere_mesh(), Transform::default())]);
    let k = kappa(&mut s);
    assert_close("sphere r = 1/2, centre", &k, 2.0, 0.05, 0.05);
    assert_close("sphere r = 1/2, disc", &k, 2.0, 0.9, 0.05);
    // Half the size on screen: twice the curvature.
    let mut s = make(vec![(
        sphere_mesh(),
        Transform::from_scale(Vec3::splat(0.5)),
    )]);
    let k = kappa(&mut s);
    assert_close("sphere r = 1/4, centre", &k, 4.0, 0.025, 0.05);
    assert_close("sphere r = 1/4, disc", &k, 4.0, 0.45, 0.05);
}

#[test]
fn settings_scale_kappa() {
    let mut s = make(vec![(sphere_mesh(), Transform::default())]);
    s.h.world_mut()
        .entity_mut(s.camera)
        .insert(CurvatureSettings {
            scale: -0.25,
            radius: 4,
            ..default()
        });
    let k = kappa(&mut s);
    assert_close("sphere, scale −¼, radius 4", &k, -0.5, 0.5, 0.02);
}

#[test]
fn a_perspective_sphere_matches_at_its_centre() {
    // κ = 2 tan(fov/2) (D − R)/R at the centre.
    let (d, fov) = (4.0f32, 0.8f32);
    let want = 2.0 * (fov as f64 / 2.0).tan() * (d as f64 - 1.0);
    let mut s = scene(
        vec![(sphere_mesh(), Transform::default())],
        shaped_material(),
        |t| perspective_camera(t, d, fov),
    );
    let k = kappa(&mut s);
    assert_close("perspective sphere, centre", &k, want, 0.03, 0.05);
}

#[test]
fn a_bowl_is_concave() {
    let mut s = make(vec![(meshes::bowl(512, 256), Transform::default())]);
    let k = kappa(&mut s);
    assert_close("bowl r = 1/2, centre", &k, -2.0, 0.05, 0.05);
    assert_close("bowl r = 1/2, disc", &k, -2.0, 0.9, 0.05);
}

#[test]
fn a_cylinder_has_the_mean_of_its_principal_curvatures() {
    // Principal curvatures 1/r and 0, r = ½ viewport height: κ = ½ · 2 = 1.
    let mut s = make(vec![(meshes::cylinder(1024), Transform::default())]);
    let k = kappa(&mut s);
    let strip: Vec<usize> = (0..SIZE * SIZE)
        .filter(|i| {
            let (x, y) = ((i % SIZE) as f64 + 0.5, (i / SIZE) as f64 + 0.5);
            let c = SIZE as f64 / 2.0;
            ((x - c) / c).abs() <= 0.8 && ((y - c) / c).abs() <= 0.8
        })
        .map(|i| i as usize)
        .collect();
    let max = strip
        .iter()
        .map(|&i| (k[i] as f64 - 1.0).abs())
        .fold(0.0, f64::max);
    println!("cylinder: max relative error {max:.4} over |x|, |y| ≤ 0.8");
    assert!(max <= 0.05, "cylinder: {max}");
}

#[test]
fn a_plane_is_flat() {
    let plane = Plane3d::new(Vec3::Z, Vec2::ONE).mesh().build();
    let mut s = make(vec![(plane, Transform::default())]);
    let k = kappa(&mut s);
    let max = k.iter().map(|x| x.abs()).fold(0.0, f32::max);
    println!("plane: max |κ| {max:.2e}");
    assert!(max < 1e-3, "plane: {max}");
}

#[test]
fn silhouettes_have_no_false_curvature() {
    // A sphere of r = 1/4 in front of a plane: across the sphere's silhouette the depth jumps,
    // so the plane stays flat and the sphere keeps its own κ up to its rim.
    let plane = Plane3d::new(Vec3::Z, Vec2::ONE).mesh().build();
    let mut s = make(vec![
        (sphere_mesh(), Transform::from_scale(Vec3::splat(0.5))),
        (plane, Transform::from_xyz(0.0, 0.0, -1.0)),
    ]);
    let k = kappa(&mut s);
    assert!(k.iter().all(|x| x.is_finite()), "NaN or ∞ in κ");
    let c = SIZE as f64 / 2.0;
    let (mut plane_max, mut rim_min, mut rim_max) = (0.0f64, f64::MAX, 0.0f64);
    for (i, &x) in k.iter().enumerate() {
        let (px, py) = (
            (i as u32 % SIZE) as f64 + 0.5,
            (i as u32 / SIZE) as f64 + 0.5,
        );
        let r = ((px - c).powi(2) + (py - c).powi(2)).sqrt() / c;
        if r > 0.5 {
            plane_max = plane_max.max((x as f64).abs());
        } else if r > 0.4 && r < 0.48 {
            rim_min = rim_min.min(x as f64);
            rim_max = rim_max.max(x as f64);
        }
    }
    println!(
        "plane beside the silhouette: max |κ| {plane_max:.3}; sphere rim κ ∈ [{rim_min:.3}, {rim_max:.3}] (want 4)"
    );
    assert!(
        plane_max < 0.05,
        "false curvature on the plane: {plane_max}"
    );
    assert!(
        rim_min > 3.0 && rim_max < 5.0,
        "sphere rim κ ∈ [{rim_min}, {rim_max}]"
    );
}

#[test]
fn only_cameras_that_see_shape_features_run_the_pass() {
    let plain = BadfMaterial::new(common::base()).unwrap();
    let mut s = scene(vec![(sphere_mesh(), Transform::default())], plain, |t| {
        ortho_camera(t, 2.0)
    });
    // Asking for the pass's output would run it regardless: not here.
    s.h.world_mut()
        .entity_mut(s.camera)
        .remove::<CurvatureAov>();
    s.h.settle(4).unwrap();
    let has = |s: &mut Scene| {
        let w = s.h.world_mut();
        let e = w.entity(s.camera);
        (
            e.contains::<CurvaturePass>(),
            e.contains::<NormalPrepass>(),
            w.resource::<Assets<Image>>().contains(&CURVATURE_TEXTURE),
        )
    };
    assert_eq!(
        has(&mut s),
        (false, false, false),
        "no shape: no pass, prepass or texture"
    );
    // Give the material shape features: the pass, its prepass and the texture appear.
    let id =
        s.h.world_mut()
            .query::<&MeshMaterial3d<BadfMaterial>>()
            .single(s.h.world_mut())
            .unwrap()
            .0
            .clone();
    s.h.world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .get_mut(&id)
        .unwrap()
        .badf = shaped();
    s.h.settle(4).unwrap();
    assert_eq!(has(&mut s), (true, true, true));
    s.h.world_mut().entity_mut(s.camera).insert(s.aov.clone());
    s.h.settle(4).unwrap();
    let k = s.h.read_f32(&s.aov.curvature.clone()).unwrap();
    assert_close("after enabling", &k, 2.0, 0.5, 0.05);
    s.h.world_mut()
        .entity_mut(s.camera)
        .remove::<CurvatureAov>();
    // And back.
    s.h.world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .get_mut(&id)
        .unwrap()
        .badf = common::base();
    s.h.settle(4).unwrap();
    assert_eq!(
        has(&mut s),
        (false, false, false),
        "the plugin removes what it added"
    );
    // A camera that has its own normal prepass keeps it.
    s.h.world_mut().entity_mut(s.camera).insert(NormalPrepass);
    s.h.world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .get_mut(&id)
        .unwrap()
        .badf = shaped();
    s.h.settle(4).unwrap();
    s.h.world_mut()
        .resource_mut::<Assets<BadfMaterial>>()
        .get_mut(&id)
        .unwrap()
        .badf = common::base();
    s.h.settle(4).unwrap();
    assert_eq!(has(&mut s), (false, true, false));
}

#[test]
fn msaa_and_hdr_cameras_measure_the_same_kappa() {
    for (name, msaa, hdr) in [
        ("msaa 4", Msaa::Sample4, false),
        ("hdr", Msaa::Off, true),
        ("msaa 4 + hdr", Msaa::Sample4, true),
    ] {
        let mut s = make(vec![(sphere_mesh(), Transform::default())]);
        let mut e = s.h.world_mut().entity_mut(s.camera);
        e.insert(msaa);
        if hdr {
            e.insert(bevy::camera::Hdr);
        }
        let k = kappa(&mut s);
        assert_close(name, &k, 2.0, 0.9, 0.05);
    }
}

#[test]
fn asking_for_the_output_runs_the_pass() {
    let plain = BadfMaterial::new(common::base()).unwrap();
    let mut s = scene(vec![(sphere_mesh(), Transform::default())], plain, |t| {
        ortho_camera(t, 2.0)
    });
    let k = kappa(&mut s);
    assert!(s.h.world_mut().entity(s.camera).contains::<CurvaturePass>());
    assert_close("plain material, κ requested", &k, 2.0, 0.9, 0.05);
}

#[test]
fn the_debug_view_shows_kappa_as_a_diverging_colour_map() {
    let material = BadfMaterial::new(common::base())
        .unwrap()
        .with_debug_view(bevy_badf::material::BadfDebugView::Curvature);
    let mut s = scene(
        vec![
            (
                sphere_mesh(),
                Transform::from_xyz(-0.5, 0.0, 0.0).with_scale(Vec3::splat(0.45)),
            ),
            (
                meshes::bowl(512, 256),
                Transform::from_xyz(0.5, 0.0, 0.0).with_scale(Vec3::splat(0.45)),
            ),
        ],
        material,
        |t| ortho_camera(t, 2.0),
    );
    s.h.settle(4).unwrap();
    let target =
        s.h.world_mut()
            .query::<&RenderTarget>()
            .single(s.h.world_mut())
            .unwrap()
            .as_image()
            .unwrap()
            .clone();
    let image = s.h.capture(&target).unwrap();
    let k = s.h.read_f32(&s.aov.curvature.clone()).unwrap();
    let data = image.data.as_ref().unwrap();
    let (mut checked, mut max_err, mut convex, mut concave) = (0, 0.0f64, 0, 0);
    for (i, &kappa) in k.iter().enumerate() {
        if kappa == 0.0 {
            continue; // background
        }
        let want = bevy_badf::curvature::debug_color(kappa as f64);
        for c in 0..3 {
            let got = data[4 * i + c] as f64 / 255.0;
            max_err = max_err.max((got - want[c]).abs() * 255.0);
        }
        checked += 1;
        convex += (kappa > 3.0) as usize;
        concave += (kappa < -3.0) as usize;
    }
    println!("debug view: {checked} pixels, max error {max_err:.3}/255");
    assert!(checked > 10_000 && convex > 5_000 && concave > 5_000);
    assert!(max_err <= 2.0, "{max_err}/255");
}

#[test]
fn invalid_settings_keep_the_last_valid_ones() {
    let mut s = make(vec![(sphere_mesh(), Transform::default())]);
    let good = CurvatureSettings {
        scale: 0.5,
        ..default()
    };
    s.h.world_mut().entity_mut(s.camera).insert(good);
    s.h.settle(4).unwrap();
    for bad in [
        CurvatureSettings { radius: 0, ..good },
        CurvatureSettings { radius: 9, ..good },
        CurvatureSettings {
            scale: f32::NAN,
            ..good
        },
        CurvatureSettings {
            depth_threshold: 0.0,
            ..good
        },
    ] {
        assert!(bad.validate().is_err());
        s.h.world_mut().entity_mut(s.camera).insert(bad);
        s.h.settle(4).unwrap();
        let pass =
            *s.h.world_mut()
                .entity(s.camera)
                .get::<CurvaturePass>()
                .unwrap();
        assert_eq!(pass.settings, good, "{bad:?} was applied");
    }
    let k = kappa(&mut s);
    assert_close("after invalid edits", &k, 1.0, 0.9, 0.05);
    let e = CurvatureSettings { radius: 0, ..good }
        .validate()
        .unwrap_err();
    assert_eq!(e.path, "radius");
    assert!(e.to_string().contains("1 ..= 8"), "{e}");
}
