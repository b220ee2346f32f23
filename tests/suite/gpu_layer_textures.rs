//! Layer textures on lavapipe (model::LayerTextures): a hard-edged 1D ramp (nearest, X-Toon's
//! tone), a painted profile ramp on the orientation axis, a colour ramp on the depth axis, a
//! MatCap out to the silhouette, a MatCap under a Lambert profile, a shift map that moves a
//! cartoon band, a mask map, and a layer naming an image its material lacks (drawn without
//! it), a face shadow and a profile ramp bound to the sun — spheres under an orthographic camera, each pixel against the f64 reference on the
//! CPU rasterizer's fragments (`headless::raster`) with the same texels read on the CPU
//! (`headless::layer_texels`).

use bevy::math::{DQuat, DVec2, DVec3};
use bevy::prelude::*;
use bevy_badf::headless::layer_texels::ImageTexels;
use bevy_badf::headless::raster::{OrthoView, RasterMesh, rasterize};
use bevy_badf::headless::{Headless, SheetLights, target_image};
use bevy_badf::lights::BadfSun;
use bevy_badf::loader::BadfPreset;
use bevy_badf::material::BadfMaterial;
use bevy_badf::meshes::sphere_y;
use bevy_badf::model::*;

/// Four spheres a row, four rows; 100 pixels per unit.
const VIEW: OrthoView = OrthoView {
    width: 400,
    height: 400,
    center: DVec2::new(1.5, -0.5),
    pixels_per_unit: 100.0,
};
/// The scene's sun (Bevy's default directional light, E = E_ref, white, no shadow maps):
/// direction towards it.
const SUN: DVec3 = DVec3::new(0.6, 0.5, 0.62);
const CAMERA_Z: f64 = 5.0;
/// Pixels nearer than this to a silhouette are not compared.
const EDGE_PIXELS: f64 = 1.5;
/// Nearest-filtered reads nearer than this to a texel edge (texels) are not compared.
const EDGE_TEXELS: f64 = 0.05;
const TOL: f64 = 2.0 / 255.0;
/// How far (rad) the GPU's interpolated normal may be from the f64 one.
const NORMAL_DELTA: f64 = 2e-4;
/// How far the GPU's filtering may be from the f64 one, in UV units (1/256 of a texel of a
/// 64-texel map, with a margin).
const UV_DELTA: f64 = 1e-4;

use crate::common::rgba8_image as image;

/// The test's images, by the names the layers use.
fn images() -> Vec<(&'static str, Image)> {
    let bands = [
        [30, 40, 90],
        [80, 100, 170],
        [150, 170, 220],
        [250, 240, 200],
    ];
    vec![
        // Four hard bands over u ∈ [0, π], dark past 90°.
        (
            "ramp/bands.png",
            image(8, 1, |x, _| {
                let b = bands[3 - (x as usize / 2).min(3)];
                [b[0], b[1], b[2], 255]
            }),
        ),
        // α falling along x, faster at y = 1 (the silhouette's row is y = 0).
        (
            "ramp/orientation.png",
            image(16, 8, |x, y| {
                let a = 255.0 * (1.0 - x as f64 / 15.0).powf(1.0 + y as f64 / 3.0);
                [a as u8, 0, 0, 255]
            }),
        ),
        // Warm near, cool far.
        (
            "ramp/depth.png",
            image(16, 4, |x, y| {
                let l = 255 - 12 * x;
                [
                    (l as f64 * (1.0 - y as f64 / 4.0)) as u8,
                    l as u8 / 2,
                    60 + 50 * y as u8,
                    255,
                ]
            }),
        ),
        // A MatCap: a light from the top left, a rim, a colour gradient.
        (
            "matcap/lit.png",
            image(32, 32, |x, y| {
                let p = DVec2::new(x as f64 + 0.5, y as f64 + 0.5) / 16.0 - DVec2::ONE;
                let r = p.length().min(1.0);
                let lit = (1.0 - (p - DVec2::new(-0.4, -0.4)).length()).max(0.0);
                [
                    (60.0 + 190.0 * lit) as u8,
                    (40.0 + 120.0 * r) as u8,
                    (200.0 - 90.0 * lit) as u8,
                    255,
                ]
            }),
        ),
        // Stripes across the sphere (u of the UVs): m = 1 or 0.
        (
            "maps/stripes.png",
            image(16, 4, |x, _| {
                if (x / 2) % 2 == 0 {
                    [255; 4]
                } else {
                    [0, 0, 0, 255]
                }
            }),
        ),
        // A face shadow's thresholds: the painted shadow reaches a texel when the light is
        // π m from the front, m growing across the face with a wavy edge.
        (
            "maps/face.png",
            image(64, 64, |x, y| {
                let m = 0.15 + 0.7 * x as f64 / 63.0 + 0.1 * (y as f64 * 0.3).sin();
                let v = (255.0 * m.clamp(0.0, 1.0)) as u8;
                [v, v, v, 255]
            }),
        ),
        // A soft checker.
        (
            "maps/checker.png",
            image(8, 8, |x, y| {
                let v = if (x + y) % 2 == 0 { 230 } else { 40 };
                [v, v, v, 255]
            }),
        ),
    ]
}

fn layer(light: DVec3, profile: Profile, color: Rgba, blend: Blend, t: LayerTextures) -> Layer {
    Layer::new(light, ShadingType::Diffuse, profile, color, blend)
        .unwrap()
        .with_textures(t)
}

fn ramp(image: &str, filter: TextureFilter, target: RampTarget, axis: RampAxis) -> LayerTextures {
    LayerTextures {
        ramp: Some(Ramp {
            image: image.into(),
            filter,
            target,
            axis,
        }),
        ..default()
    }
}

/// The case whose sphere is turned 40° about +Y (its face axes follow).
const TURNED: &str = "face shadow, object turned";

/// A face-shadow case lit by the frame from `light`: the lit colour over the shade.
fn face(name: &'static str, light: DVec3) -> (&'static str, Badf) {
    let shade = Layer::fill(Rgba::rgb(0.55, 0.38, 0.45));
    let t = LayerTextures {
        face_shadow: Some(FaceShadow {
            image: "maps/face.png".into(),
            filter: TextureFilter::Linear,
        }),
        ..default()
    };
    let profile = Profile::new(1.0, 1.05, 1.15).unwrap();
    let lit = layer(light, profile, Rgba::rgb(1.0, 0.86, 0.76), Blend::Alpha, t);
    (name, Badf::new(Rgba::BLACK, vec![shade, lit]).unwrap())
}

/// The case whose layers are lit by the sun.
const SUN_LIT: &str = "sun: face shadow and profile ramp";

/// A face shadow and a profile ramp on the orientation axis, both bound to the sun.
fn sun_lit() -> Badf {
    let (_, mut badf) = face("", DVec3::Z);
    badf.layers[1] = badf.layers[1].clone().lit_by(LightSource::Sun);
    let ramp = layer(
        DVec3::Z,
        Profile::HALF_LAMBERT,
        Rgba::new(0.3, 0.5, 1.0, 0.7),
        Blend::Add,
        ramp(
            "ramp/orientation.png",
            TextureFilter::Linear,
            RampTarget::Profile,
            RampAxis::Orientation { exponent: 0.7 },
        ),
    )
    .lit_by(LightSource::Sun);
    badf.layers.push(ramp);
    badf
}

/// (name, BADF): one per sphere.
fn cases() -> Vec<(&'static str, Badf)> {
    let key = DVec3::new(-0.4, 0.5, 1.0);
    let white = Rgba::WHITE;
    let bg = Rgba::rgb(0.1, 0.08, 0.15);
    let matcap = |filter| LayerTextures {
        matcap: Some(MatCap {
            image: "matcap/lit.png".into(),
            filter,
        }),
        ..default()
    };
    let one = |l: Layer| Badf::new(bg, vec![l]).unwrap();
    let over_fill =
        |l: Layer| Badf::new(bg, vec![Layer::fill(Rgba::rgb(0.25, 0.2, 0.3)), l]).unwrap();
    vec![
        (
            "1D ramp, nearest",
            one(layer(
                key,
                Profile::FILL,
                white,
                Blend::Alpha,
                ramp(
                    "ramp/bands.png",
                    TextureFilter::Nearest,
                    RampTarget::Color,
                    RampAxis::Flat,
                ),
            )),
        ),
        (
            "profile ramp, orientation axis",
            over_fill(layer(
                key,
                Profile::HALF_LAMBERT,
                Rgba::rgb(1.0, 0.6, 0.2),
                Blend::Add,
                ramp(
                    "ramp/orientation.png",
                    TextureFilter::Linear,
                    RampTarget::Profile,
                    RampAxis::Orientation { exponent: 1.5 },
                ),
            )),
        ),
        (
            "colour ramp, depth axis",
            one(layer(
                key,
                Profile::FILL,
                white,
                Blend::Alpha,
                ramp(
                    "ramp/depth.png",
                    TextureFilter::Linear,
                    RampTarget::Color,
                    RampAxis::Depth {
                        near: 4.55,
                        far: 5.0,
                    },
                ),
            )),
        ),
        (
            "MatCap",
            one(layer(
                key,
                Profile::FILL,
                white,
                Blend::Alpha,
                matcap(TextureFilter::Linear),
            )),
        ),
        (
            "MatCap under Lambert",
            over_fill(layer(
                key,
                Profile::LAMBERT,
                Rgba::new(1.0, 1.0, 1.0, 0.8),
                Blend::Add,
                matcap(TextureFilter::Nearest),
            )),
        ),
        (
            "shift map",
            over_fill(layer(
                key,
                Profile::cartoon(1.0).unwrap(),
                Rgba::rgb(0.9, 0.8, 0.5),
                Blend::Alpha,
                LayerTextures {
                    shift_map: Some(ShiftMap {
                        image: "maps/stripes.png".into(),
                        filter: TextureFilter::Nearest,
                        amount: 0.35,
                    }),
                    ..default()
                },
            )),
        ),
        (
            "mask map",
            over_fill(layer(
                key,
                Profile::HALF_LAMBERT,
                Rgba::rgb(0.3, 0.8, 0.9),
                Blend::Alpha,
                LayerTextures {
                    mask_map: Some(MaskMap {
                        image: "maps/checker.png".into(),
                        filter: TextureFilter::Linear,
                    }),
                    ..default()
                },
            )),
        ),
        face(
            "face shadow, light from the right",
            DVec3::new(-0.8, 0.3, 0.5),
        ),
        face(
            "face shadow, from the left (mirrored)",
            DVec3::new(0.8, 0.3, 0.5),
        ),
        face(TURNED, DVec3::new(-0.8, 0.3, 0.5)),
        (SUN_LIT, sun_lit()),
        (
            "missing image",
            over_fill(layer(
                key,
                Profile::HALF_LAMBERT,
                Rgba::rgb(0.9, 0.4, 0.4),
                Blend::Alpha,
                ramp(
                    "ramp/not-there.png",
                    TextureFilter::Linear,
                    RampTarget::Profile,
                    RampAxis::Flat,
                ),
            )),
        ),
    ]
}

/// The sphere of case `i`: its centre (world x, y; z = 0) and radius.
fn place(i: usize) -> (Vec2, f32) {
    (Vec2::new((i % 4) as f32, 1.0 - (i / 4) as f32), 0.45)
}

/// The sphere of case `i`'s rotation.
fn turn(i: usize) -> Quat {
    if cases().get(i).is_some_and(|(n, _)| *n == TURNED) {
        Quat::from_rotation_y(40f32.to_radians())
    } else {
        Quat::IDENTITY
    }
}

struct Scene {
    app: Headless,
    target: Handle<Image>,
    meshes: Vec<RasterMesh>,
    materials: Vec<BadfMaterial>,
}

fn scene() -> Scene {
    let mut app = Headless::quiet();
    let world = app.world_mut();
    let handles: Vec<(String, Handle<Image>)> = images()
        .into_iter()
        .map(|(name, im)| {
            (
                name.to_string(),
                world.resource_mut::<Assets<Image>>().add(im),
            )
        })
        .collect();
    let materials = cases()
        .into_iter()
        .map(|(_, badf)| {
            let mut m = BadfMaterial::new(badf).unwrap();
            for (name, h) in &handles {
                m = m.with_layer_image(name.clone(), h.clone());
            }
            m
        })
        .collect();
    render(app, materials)
}

/// `materials` on one sphere each (with UVs and tangents), under the orthographic camera.
fn render(mut app: Headless, materials: Vec<BadfMaterial>) -> Scene {
    let world = app.world_mut();
    let mesh = world.resource_mut::<Assets<Mesh>>().add(sphere_y(128, 64));
    for (i, m) in materials.iter().enumerate() {
        let handle = world.resource_mut::<Assets<BadfMaterial>>().add(m.clone());
        let (at, r) = place(i);
        world.spawn((
            Mesh3d(mesh.clone()),
            MeshMaterial3d(handle),
            Transform::from_translation(at.extend(0.0))
                .with_rotation(turn(i))
                .with_scale(Vec3::splat(r)),
        ));
    }
    world.spawn((
        DirectionalLight::default(),
        BadfSun,
        Transform::default().looking_to(-SUN.as_vec3(), Vec3::Y),
    ));
    let target = world
        .resource_mut::<Assets<Image>>()
        .add(target_image(VIEW.width, VIEW.height));
    world.spawn(VIEW.camera(target.clone(), CAMERA_Z as f32));
    app.update();
    let world = app.world_mut();
    let mut q = world.query::<(&Mesh3d, &GlobalTransform)>();
    let placed: Vec<_> = q.iter(world).map(|(m, t)| (m.0.clone(), *t)).collect();
    let meshes = (0..materials.len())
        .map(|i| {
            let (at, _) = place(i);
            let (mesh, t) = placed
                .iter()
                .find(|(_, t)| t.translation().truncate().distance(at) < 1e-4)
                .expect("each sphere spawned");
            let mesh = world.resource::<Assets<Mesh>>().get(mesh).unwrap();
            RasterMesh::from_mesh(i, mesh, t).expect("positions and normals")
        })
        .collect();
    Scene {
        app,
        target,
        meshes,
        materials,
    }
}

/// Per case: pixels compared, the largest error (/255), pixels where the texture changes the
/// look by more than 3/255, and the failures.
#[derive(Default, Debug)]
struct Tally {
    compared: usize,
    max_err: f64,
    changed: usize,
    failures: Vec<String>,
}

/// Texels `off` brighter (RGB; each clamped by the model).
struct Offset<'a>(&'a ImageTexels<'a>, f64);

impl TexelSource for Offset<'_> {
    fn texel(&self, key: &TextureKey, uv: DVec2) -> Option<[f64; 4]> {
        let mut t = self.0.texel(key, uv)?;
        (0..3).for_each(|k| t[k] += self.1);
        Some(t)
    }
}

/// Whether the reference jumps by more than the tolerance within `NORMAL_DELTA` of the
/// point's normal, `UV_DELTA` of its UVs or 1/255 of its texels (a hard profile step, a
/// cartoon band's edge moved by a map): there the GPU's f32 normal, its bilinear weights
/// (fixed point: 1/256 of a texel on lavapipe) or its 8-bit filtered result (lavapipe filters
/// unorm8 texels in 8 bits) may put it on either side.
fn on_a_step(
    badf: &Badf,
    p: &SurfacePoint,
    ctx: &EvalContext,
    lit: &LitPoint,
    texels: &ImageTexels,
    want: [f64; 4],
) -> bool {
    let n = p.n.normalize();
    let (t1, t2) = n.any_orthonormal_pair();
    let normals = [t1, -t1, t2, -t2].map(|t| SurfacePoint {
        n: n + NORMAL_DELTA * t,
        ..*p
    });
    let uvs = [DVec2::X, -DVec2::X, DVec2::Y, -DVec2::Y].map(|d| SurfacePoint {
        uv: p.uv.map(|uv| uv + UV_DELTA * d),
        ..*p
    });
    let differs = |c: [f64; 4]| (0..3).any(|k| (c[k] - want[k]).abs() > TOL);
    normals
        .iter()
        .chain(&uvs)
        .any(|q| differs(badf.eval_textured(q, ctx, lit, texels)))
        || [-1.0, 1.0].into_iter().any(|sign| {
            let off = Offset(texels, sign / 255.0);
            differs(badf.eval_textured(p, ctx, lit, &off))
        })
}

/// Renders `scene` and compares each of its spheres with the reference, which reads every
/// material's layer images on the CPU.
fn compare(scene: Scene) -> Vec<Tally> {
    let Scene {
        mut app,
        target,
        meshes,
        materials,
    } = scene;
    let image = app.capture(&target).unwrap();
    let data = image.data.as_ref().unwrap();
    if let Ok(path) = std::env::var("BADF_DUMP") {
        image::save_buffer(
            &path,
            data,
            VIEW.width,
            VIEW.height,
            image::ColorType::Rgba8,
        )
        .unwrap();
    }
    let images = app.world().resource::<Assets<Image>>();
    let named: Vec<(String, &Image)> = materials
        .iter()
        .flat_map(|m| m.layer_images.iter())
        .filter_map(|(n, h)| Some((n.clone(), images.get(h)?)))
        .collect();
    let texels = ImageTexels::new(named);
    let ctx = EvalContext {
        frame: IlluminationFrame::WORLD,
        world_from_view: DQuat::IDENTITY,
    };
    let camera = DVec3::new(VIEW.center.x, VIEW.center.y, CAMERA_Z);
    let lights = SheetLights {
        sun: Some(ModelLight {
            kind: LightKind::Directional {
                direction_to_light: SUN.normalize(),
            },
            color: [1.0; 3],
            intensity: f64::from(DirectionalLight::default().illuminance),
        }),
        ..SheetLights::default()
    };
    let mut tallies: Vec<Tally> = (0..materials.len()).map(|_| Tally::default()).collect();
    for (i, frags) in rasterize(&meshes, &VIEW).iter().enumerate() {
        let Some(f) = frags.first().filter(|f| f.front) else {
            continue;
        };
        if f.edge_distance < EDGE_PIXELS {
            continue;
        }
        let badf = &materials[f.mesh].badf;
        let mut p = SurfacePoint::new(f.normal, DVec3::Z);
        p.uv = f.uv;
        p.distance = f.position.distance(camera);
        p.object = meshes[f.mesh].transform.matrix3;
        let lit = lights.at(f.position);
        texels.take_nearest_edge();
        let want = badf.eval_textured(&p, &ctx, &lit, &texels);
        if texels.take_nearest_edge() < EDGE_TEXELS
            || on_a_step(badf, &p, &ctx, &lit, &texels, want)
        {
            continue;
        }
        let plain = badf.eval_point(&p, &ctx, &lit);
        let t = &mut tallies[f.mesh];
        t.compared += 1;
        let got = &data[4 * i..4 * i + 3];
        let err = (0..3)
            .map(|k| (f64::from(got[k]) / 255.0 - want[k]).abs())
            .fold(0.0, f64::max);
        t.max_err = t.max_err.max(err * 255.0);
        if (0..3).any(|k| (want[k] - plain[k]).abs() > 3.0 / 255.0) {
            t.changed += 1;
        }
        if err > TOL && t.failures.len() < 8 {
            let (x, y) = (i as u32 % VIEW.width, i as u32 / VIEW.width);
            t.failures.push(format!(
                "({x}, {y}): GPU {got:?}, reference {:?}",
                want.map(|w| w * 255.0)
            ));
        }
    }
    tallies
}

/// The problems of case `name`'s tally: fewer than `min_compared` pixels, the texture changing
/// fewer than 500 pixels (or any, for a `missing` one), and each failure.
fn problems(name: &str, t: &Tally, min_compared: usize, missing: bool) -> Vec<String> {
    println!(
        "{name}: {} pixels, max error {:.3}/255, {} changed by the texture",
        t.compared, t.max_err, t.changed
    );
    let mut out = Vec::new();
    if t.compared < min_compared {
        out.push(format!("{name}: only {} pixels compared", t.compared));
    }
    if missing && t.changed != 0 || !missing && t.changed < 500 {
        out.push(format!("{name}: the texture changed {} pixels", t.changed));
    }
    out.extend(t.failures.iter().map(|f| format!("{name}: {f}")));
    out
}

#[test]
fn layer_textures_match_the_reference() {
    let tallies = compare(scene());
    let mut all = Vec::new();
    for ((name, _), t) in cases().iter().zip(&tallies) {
        let min = if name.contains("nearest") || name.contains("shift") {
            2500
        } else {
            5000
        };
        all.extend(problems(name, t, min, *name == "missing image"));
    }
    assert!(all.is_empty(), "{}", all.join("\n"));
}

/// The shipped presets that read layer textures, loaded by the preset loader (their PNGs from
/// `assets/textures`, loaded as stored), against the reference reading the same files.
#[test]
fn the_shipped_textured_presets_match_the_reference() {
    let names = [
        "ramp_bands",
        "xtoon_orientation",
        "matcap_clay",
        "painted_shift",
        "face_shadow",
    ];
    let mut app = Headless::quiet_with_asset_root("assets");
    let server = app.world().resource::<AssetServer>().clone();
    let presets: Vec<Handle<BadfPreset>> = names
        .iter()
        .map(|n| server.load(format!("presets/{n}.badf.ron")))
        .collect();
    app.run_until("the textured presets and their images", |world| {
        let server = world.resource::<AssetServer>();
        presets
            .iter()
            .all(|p| server.is_loaded_with_dependencies(p))
    })
    .unwrap();
    let world = app.world();
    let materials: Vec<BadfMaterial> = presets
        .iter()
        .map(|p| {
            let preset = world.resource::<Assets<BadfPreset>>().get(p).unwrap();
            let m = world.resource::<Assets<BadfMaterial>>();
            m.get(&preset.material).unwrap().clone()
        })
        .collect();
    for (name, m) in names.iter().zip(&materials) {
        assert_eq!(m.layer_images.len(), 1, "{name}: its image is loaded");
    }
    let tallies = compare(render(app, materials));
    let mut all = Vec::new();
    for (name, t) in names.iter().zip(&tallies) {
        let min = if *name == "ramp_bands" { 2500 } else { 5000 };
        all.extend(problems(name, t, min, false));
    }
    assert!(all.is_empty(), "{}", all.join("\n"));
}
