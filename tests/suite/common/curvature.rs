//! Shared by the curvature GPU tests: scenes of analytic shapes under a camera that reads κ
//! back, and the error measures.

use bevy::camera::RenderTarget;
use bevy::core_pipeline::tonemapping::{DebandDither, Tonemapping};
use bevy::prelude::*;
use bevy_badf::curvature::CurvatureAov;
use bevy_badf::headless::{Headless, SwatchSheet, target_image};
use bevy_badf::material::BadfMaterial;
use bevy_badf::meshes;
use bevy_badf::model::*;

/// Image side, pixels. (Not 256: a unit sphere of exactly 128 px radius puts its normals on
/// half-steps of the 10-bit normal prepass near the centre, a worst case that is measured by
/// the `curvature_accuracy` example instead.)
pub const SIZE: u32 = 240;

/// One shape layer, so the pass runs.
pub fn shaped() -> Badf {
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

/// The swatch camera: orthographic, seeing [−1, 1]² (a unit sphere fills it: r = ½ viewport
/// height), no tonemapping or MSAA.
pub fn ortho_camera(target: Handle<Image>) -> impl Bundle {
    SwatchSheet::single(SIZE).camera(target)
}

/// A headless app with a camera asking for κ.
pub struct Scene {
    pub h: Headless,
    pub aov: CurvatureAov,
    pub camera: Entity,
}

/// `meshes` with `material` seen by `camera(target)`, with a κ readback.
pub fn scene<B: Bundle>(
    meshes: Vec<(Mesh, Transform)>,
    material: BadfMaterial,
    camera: impl FnOnce(Handle<Image>) -> B,
) -> Scene {
    let mut h = Headless::quiet();
    let world = h.world_mut();
    let target = world
        .resource_mut::<Assets<Image>>()
        .add(target_image(SIZE, SIZE));
    let aov = sentinel_aov(&mut world.resource_mut::<Assets<Image>>(), SIZE, SIZE);
    let material = world.resource_mut::<Assets<BadfMaterial>>().add(material);
    for (mesh, transform) in meshes {
        let mesh = world.resource_mut::<Assets<Mesh>>().add(mesh);
        world.spawn((Mesh3d(mesh), MeshMaterial3d(material.clone()), transform));
    }
    let camera = world.spawn((camera(target.clone()), aov.clone())).id();
    Scene { h, aov, camera }
}

/// A [`CurvatureAov`] whose images start as NaN everywhere: a pixel the pass did not write
/// reads NaN, which every check below rejects (a zero-filled image would read as flat).
pub fn sentinel_aov(images: &mut Assets<Image>, width: u32, height: u32) -> CurvatureAov {
    let aov = CurvatureAov::new(images, width, height);
    for handle in [&aov.curvature, &aov.normal] {
        let mut image = images.get_mut(handle).expect("just added");
        let data = image.data.as_mut().expect("zeroed data");
        for texel in data.chunks_exact_mut(4) {
            texel.copy_from_slice(&f32::NAN.to_le_bytes());
        }
    }
    aov
}

pub fn shaped_material() -> BadfMaterial {
    BadfMaterial::new(shaped()).unwrap()
}

/// κ of every pixel after the scene settled.
pub fn kappa(s: &mut Scene) -> Vec<f32> {
    s.h.settle(4).unwrap();
    s.h.read_f32(&s.aov.curvature.clone()).unwrap()
}

/// Pixels whose centre is within `r` (fraction of the half-size) of the image centre.
pub fn disc(r: f64) -> impl Iterator<Item = usize> {
    (0..SIZE * SIZE).filter_map(move |i| {
        let (x, y) = ((i % SIZE) as f64 + 0.5, (i / SIZE) as f64 + 0.5);
        let c = SIZE as f64 / 2.0;
        let d = ((x - c).powi(2) + (y - c).powi(2)).sqrt() / c;
        (d <= r).then_some(i as usize)
    })
}

/// Largest relative error of κ against `want` over the disc of radius `r`, and the mean κ.
/// Panics on a pixel the pass did not write (NaN from [`sentinel_aov`]) and on an empty disc.
pub fn error(k: &[f32], want: f64, r: f64) -> (f64, f64) {
    let mut max = 0.0f64;
    let mut sum = 0.0;
    let mut n = 0;
    for i in disc(r) {
        assert!(k[i].is_finite(), "κ of pixel {i} is {} (not written)", k[i]);
        let e = (k[i] as f64 - want).abs() / want.abs().max(1e-9);
        max = max.max(e);
        sum += k[i] as f64;
        n += 1;
    }
    assert!(n > 0, "no pixel within r = {r}");
    (max, sum / n as f64)
}

pub fn sphere_mesh() -> Mesh {
    meshes::sphere(512, 256)
}

/// `meshes` under the orthographic camera seeing [−1, 1]².
pub fn make(meshes: Vec<(Mesh, Transform)>) -> Scene {
    scene(meshes, shaped_material(), ortho_camera)
}

pub fn perspective_camera(target: Handle<Image>, distance: f32, fov: f32) -> impl Bundle {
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

pub fn assert_close(what: &str, k: &[f32], want: f64, r: f64, tol: f64) {
    let (max, mean) = error(k, want, r);
    println!(
        "{what}: κ mean {mean:.4} (want {want:.4}), max relative error {max:.4} within r ≤ {r}"
    );
    assert!(max <= tol, "{what}: max relative error {max} > {tol}");
}
