//! A textured glTF model against the f64 reference: `assets/models/textured_toy.glb`
//! (`make_textured_toy.py`: a PNG base colour with an alpha mask on a double-sided body; a
//! JPEG base colour × vertex colours with an emissive texture and a normal map under a UV
//! transform; a blended card) converted by `BadfScene` with the `game_toon` preset, rendered,
//! and compared per pixel with the reference, which rasterizes the same meshes and samples the
//! same textures on the CPU (`bevy_badf::headless::{raster, texture}`); and bad textures,
//! which draw the factor alone.

use bevy::asset::RenderAssetUsages;
use bevy::image::ImageSampler;
use bevy::math::{DQuat, DVec2, DVec3};
use bevy::prelude::*;
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat};
use bevy::world_serialization::WorldAssetRoot;
use bevy_badf::headless::raster::{Fragment, OrthoView, RasterMesh, rasterize};
use bevy_badf::headless::texture::{sample_nearest, sample_nearest_raw};
use bevy_badf::headless::{Headless, SwatchSheet, Tolerance, compare_surfaces, target_image};
use bevy_badf::material::{BadfMaterial, BadfSurface, FailedSurfaceTextures, mapped_normal};
use bevy_badf::model::{
    Badf, ColorSource, EvalContext, IlluminationFrame, Layer, LitPoint, Rgba, linear_to_srgb,
};
use bevy_badf::preset::parse_preset;
use bevy_badf::scene::BadfScene;

/// The view of the whole model: 100 pixels per unit.
const VIEW: OrthoView = OrthoView {
    width: 360,
    height: 220,
    center: DVec2::new(0.45, 0.1),
    pixels_per_unit: 100.0,
};

/// Pixels nearer than this to a triangle edge of a silhouette, or to a texel edge (in texels),
/// are not compared: there coverage or the texel picked depends on rasterization rules.
const EDGE_PIXELS: f64 = 1.5;
const EDGE_TEXELS: f64 = 0.05;
/// Fragments of two meshes nearer than this in depth (world units) are not compared.
const DEPTH_MARGIN: f64 = 0.02;

/// What the reference found at one pixel.
enum Expected {
    /// Compare with this sRGB value (0–1).
    Value([f64; 3], Kind),
    /// Too near an edge to compare.
    Skip,
}

/// What a compared pixel shows, to count that every case was compared.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
enum Kind {
    Opaque,
    /// A surface seen through a masked-out texel of a nearer one.
    ThroughMask,
    /// The background seen through masked-out texels only.
    Background,
    Emissive,
    /// On the normal-mapped head, where the map tilts the normal.
    Bumped,
    Blended,
}

struct Model {
    meshes: Vec<RasterMesh>,
    materials: Vec<BadfMaterial>,
}

fn load() -> (Headless, Handle<Image>, Model) {
    let text = std::fs::read_to_string("assets/presets/game_toon.badf.ron").unwrap();
    let preset = parse_preset(&text, "game_toon.badf.ron").unwrap();
    let mut app = Headless::quiet_with_asset_root("assets");
    let scene = app
        .world()
        .resource::<AssetServer>()
        .load(GltfAssetLabel::Scene(0).from_asset("models/textured_toy.glb"));
    app.world_mut()
        .spawn((WorldAssetRoot(scene), BadfScene::from_preset(&preset)));
    let target = app
        .world_mut()
        .resource_mut::<Assets<Image>>()
        .add(target_image(VIEW.width, VIEW.height));
    app.world_mut().spawn(VIEW.camera(target.clone(), 5.0));
    app.run_until("the textured toy's conversion and textures", |world| {
        let converted = world
            .query::<&MeshMaterial3d<BadfMaterial>>()
            .iter(world)
            .count();
        let server = world.resource::<AssetServer>();
        let textures_loaded = world
            .resource::<Assets<BadfMaterial>>()
            .iter()
            .all(|(_, m)| {
                [&m.surface.base_color_texture, &m.surface.emissive_texture]
                    .into_iter()
                    .flatten()
                    .all(|t| server.is_loaded(t))
            });
        converted == 3 && textures_loaded
    })
    .unwrap();
    let world = app.world_mut();
    let mut meshes = Vec::new();
    let mut materials = Vec::new();
    let mut q = world.query::<(&Mesh3d, &MeshMaterial3d<BadfMaterial>, &GlobalTransform)>();
    let found: Vec<_> = q
        .iter(world)
        .map(|(m, mat, t)| (m.0.clone(), mat.0.clone(), *t))
        .collect();
    assert_eq!(found.len(), 3, "the body, head and card are converted");
    for (mesh, material, transform) in found {
        let mesh = world.resource::<Assets<Mesh>>().get(&mesh).unwrap();
        let id = meshes.len();
        meshes.push(RasterMesh::from_mesh(id, mesh, &transform).expect("positions and normals"));
        materials.push(
            world
                .resource::<Assets<BadfMaterial>>()
                .get(&material)
                .unwrap()
                .clone(),
        );
    }
    (app, target, Model { meshes, materials })
}

/// What a fragment's material writes there: linear RGBA, whether it emits, and whether its
/// normal map tilts the normal.
struct Shaded {
    out: [f64; 4],
    emissive: bool,
    bumped: bool,
}

/// The fragment shaded by its material: `None` where it cannot be compared (a texel edge),
/// `Some(Err(()))` where the mask cuts it out.
fn shade(model: &Model, images: &Assets<Image>, f: &Fragment) -> Option<Result<Shaded, ()>> {
    let m = &model.materials[f.mesh];
    let uv = f.uv.map(|uv| {
        let t = m.surface.uv_transform;
        let p = t.transform_point2(uv.as_vec2());
        p.as_dvec2()
    });
    let read = |texture: &Option<Handle<Image>>, raw: bool| {
        texture.as_ref().map(|h| {
            let image = images.get(h).expect("texture loaded");
            let uv = uv.expect("UVs");
            // A normal map is data: its bytes, not decoded.
            let s = if raw {
                sample_nearest_raw(image, uv)
            } else {
                sample_nearest(image, uv)
            }
            .expect("a nearest-filtered, readable texture");
            (s.rgba, s.edge)
        })
    };
    let base = read(&m.surface.base_color_texture, false);
    let emissive = read(&m.surface.emissive_texture, false);
    let bumps = read(&m.surface.normal_map_texture, true);
    if [base, emissive, bumps]
        .iter()
        .flatten()
        .any(|(_, e)| *e < EDGE_TEXELS)
    {
        return None;
    }
    let s = m
        .surface
        .reference(base.map(|b| b.0), f.color, emissive.map(|e| e.0));
    if let AlphaMode::Mask(cut) = m.alpha_mode
        && s.base_linear[3] < f64::from(cut)
    {
        return Some(Err(()));
    }
    // The mapped normal where the mesh has tangents (Bevy's loader made them), flipped on back
    // faces as the geometric one is.
    let (n, bumped) = match (bumps, f.tangent) {
        (Some((texel, _)), Some(t)) => {
            let texel = [texel[0], texel[1], texel[2]];
            let n = mapped_normal(f.normal, t, texel, m.surface.flip_normal_map_y);
            (n, n.angle_between(f.normal) > 0.1)
        }
        _ => (f.normal, false),
    };
    let n = if f.front { n } else { -n };
    let ctx = EvalContext {
        frame: IlluminationFrame::WORLD,
        world_from_view: DQuat::IDENTITY,
    };
    let c = m
        .badf
        .eval_surface(n, DVec3::Z, 0.0, &ctx, &LitPoint::default(), s.base_srgb());
    Some(Ok(Shaded {
        out: s.output_linear(c),
        emissive: s.emissive.iter().any(|&e| e > 0.0),
        bumped,
    }))
}

fn expected(model: &Model, images: &Assets<Image>, fragments: &[Fragment]) -> Expected {
    let mut through_mask = false;
    for f in fragments {
        let m = &model.materials[f.mesh];
        if !f.front && !m.double_sided {
            continue;
        }
        // At a silhouette the pixel may belong to either side; where two surfaces cross
        // (the head in the body) either may be nearer.
        let crossing = fragments
            .iter()
            .any(|g| g.mesh != f.mesh && (g.position.z - f.position.z).abs() < DEPTH_MARGIN);
        if f.edge_distance < EDGE_PIXELS || crossing {
            return Expected::Skip;
        }
        match shade(model, images, f) {
            None => return Expected::Skip,
            Some(Err(())) => {
                through_mask = true;
                continue;
            }
            Some(Ok(Shaded {
                out,
                emissive,
                bumped,
            })) => {
                let (lin, kind) = if m.alpha_mode == AlphaMode::Blend {
                    // Over the black background (nothing lies behind the card).
                    (
                        (0..3).map(|k| out[k] * out[3]).collect::<Vec<_>>(),
                        Kind::Blended,
                    )
                } else {
                    let kind = if through_mask {
                        Kind::ThroughMask
                    } else if emissive {
                        Kind::Emissive
                    } else if bumped {
                        Kind::Bumped
                    } else {
                        Kind::Opaque
                    };
                    (out[..3].to_vec(), kind)
                };
                let srgb = [0, 1, 2].map(|k| linear_to_srgb(lin[k].clamp(0.0, 1.0)));
                return Expected::Value(srgb, kind);
            }
        }
    }
    if through_mask {
        Expected::Value([0.0; 3], Kind::Background)
    } else {
        Expected::Skip
    }
}

#[test]
fn a_textured_masked_emissive_blended_gltf_model_matches_the_reference() {
    let (mut app, target, model) = load();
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
    let fragments = rasterize(&model.meshes, &VIEW);
    let mut counts = std::collections::HashMap::<_, usize>::new();
    let mut max_err = 0.0f64;
    let mut failures = Vec::new();
    for (i, frags) in fragments.iter().enumerate() {
        let Expected::Value(want, kind) = expected(&model, images, frags) else {
            continue;
        };
        *counts.entry(kind).or_default() += 1;
        let got = &data[4 * i..4 * i + 3];
        let err = (0..3)
            .map(|k| (f64::from(got[k]) - want[k] * 255.0).abs())
            .fold(0.0, f64::max);
        max_err = max_err.max(err);
        if err > 2.0 && failures.len() < 20 {
            let (x, y) = (i as u32 % VIEW.width, i as u32 / VIEW.width);
            failures.push(format!(
                "({x}, {y}) {kind:?}: GPU {got:?}, reference {:?}",
                want.map(|w| w * 255.0)
            ));
        }
    }
    let total: usize = counts.values().sum();
    println!("compared {total} pixels {counts:?}: max error {max_err:.3}/255");
    assert!(
        failures.is_empty(),
        "pixels off by more than 2/255:\n{}",
        failures.join("\n")
    );
    for (kind, at_least) in [
        (Kind::Opaque, 5000),
        (Kind::ThroughMask, 200),
        (Kind::Background, 20),
        (Kind::Emissive, 300),
        (Kind::Bumped, 1000),
        (Kind::Blended, 3000),
    ] {
        let n = counts.get(&kind).copied().unwrap_or(0);
        assert!(
            n >= at_least,
            "{n} {kind:?} pixels compared, fewer than {at_least}"
        );
    }
}

/// A 1×1 image of `bytes` in `format` (`layers` deep), nearest-filtered.
fn image(bytes: Vec<u8>, format: TextureFormat, layers: u32) -> Image {
    let mut image = Image::new(
        Extent3d {
            width: 1,
            height: 1,
            depth_or_array_layers: layers,
        },
        TextureDimension::D2,
        bytes,
        format,
        RenderAssetUsages::default(),
    );
    image.sampler = ImageSampler::nearest();
    image
}

/// A texture that fails to load, one of an integer format, an array texture, and (once the
/// mesh loses its UVs) every texture: the factor alone is drawn, no panic; a good texture
/// beside them is drawn, so the comparison tells the two apart.
#[test]
fn bad_textures_draw_the_factor_alone() {
    let mut app = Headless::quiet_with_asset_root("assets");
    let factor = Color::linear_rgb(0.7, 0.35, 0.2);
    let texel = [90u8, 200, 160, 255];
    let world = app.world_mut();
    let missing: Handle<Image> = world
        .resource::<AssetServer>()
        .load("models/no_such_texture.png");
    let mut images = world.resource_mut::<Assets<Image>>();
    let textures = [
        missing.clone(),
        images.add(image(vec![7; 4], TextureFormat::R32Uint, 1)),
        images.add(image(vec![9; 8], TextureFormat::Rgba8UnormSrgb, 2)),
        images.add(image(texel.to_vec(), TextureFormat::Rgba8UnormSrgb, 1)),
    ];
    // One layer: the base colour, alpha-blended over the background (its colour × the base).
    let badf = Badf::new(
        Rgba::rgb(0.1, 0.1, 0.1),
        vec![Layer::fill(Rgba::WHITE).with_color_source(ColorSource::TimesBase)],
    )
    .unwrap();
    let materials: Vec<BadfMaterial> = textures
        .iter()
        .map(|t| {
            BadfMaterial::new(badf.clone())
                .unwrap()
                .with_surface(BadfSurface {
                    base_color: factor,
                    base_color_texture: Some(t.clone()),
                    ..default()
                })
        })
        .collect();
    let sheet = SwatchSheet::for_count(materials.len(), 32);
    let scene = sheet.spawn(app.world_mut(), materials.clone());
    let decoded = Color::srgba_u8(texel[0], texel[1], texel[2], texel[3])
        .to_linear()
        .to_f32_array()
        .map(f64::from);
    let compare = |app: &mut Headless, good: Option<[f64; 4]>| {
        let image = app.capture(&scene.target).unwrap();
        let cmp = compare_surfaces(
            &image,
            &sheet,
            Tolerance {
                max_r: 0.9,
                delta: 1e-3,
                color: 2.0 / 255.0,
            },
            &[],
            |_, _| true,
            None,
            |_| Some((badf.clone(), EvalContext::default())),
            |i| {
                let t = if i == 3 { good } else { None };
                materials[i as usize].surface.reference(t, None, None)
            },
        )
        .unwrap();
        cmp.assert_clean(4 * sheet.interior_pixels(0.9));
        cmp
    };
    let cmp = compare(&mut app, Some(decoded));
    println!(
        "bad textures: {} pixels compared, max error {:.3}/255",
        cmp.pixels, cmp.max_err
    );
    let failed = app.world().resource::<FailedSurfaceTextures>();
    assert!(failed.0.contains(&missing.id()), "the failed load is known");
    assert_eq!(failed.0.len(), 1, "only it failed to load");
    // Without UVs every texture is left out.
    let mut meshes = app.world_mut().resource_mut::<Assets<Mesh>>();
    meshes
        .get_mut(&scene.mesh)
        .unwrap()
        .remove_attribute(Mesh::ATTRIBUTE_UV_0);
    compare(&mut app, None);
}

/// The curvature pass sees the normal map: with `curvature_from_normal_map` the normals it uses
/// (its normal AOV) are the mapped ones — tilted from the sphere's by the map's constant
/// tangent-space tilt, acos(0.8) = 36.9° — and without it the sphere's own.
#[test]
fn the_curvature_pass_measures_the_mapped_normal() {
    use bevy_badf::curvature::CurvatureAov;
    // Nt = (0.6, 0, 0.8): the texel (0.8, 0.5, 0.9) in half floats.
    let half = |x: f32| -> u16 {
        // Exact for these values: sign 0, exponent and 10-bit mantissa.
        let bits = x.to_bits();
        let exp = ((bits >> 23) & 0xff) as i32 - 127 + 15;
        ((exp as u16) << 10) | ((bits >> 13) & 0x3ff) as u16
    };
    let texel: Vec<u8> = [0.8f32, 0.5, 0.9, 1.0]
        .iter()
        .flat_map(|&x| half(x).to_le_bytes())
        .collect();
    let shaped = Badf::new(
        Rgba::BLACK,
        vec![
            Layer::fill(Rgba::WHITE).with_shape(bevy_badf::model::Shape {
                slope: 1.0,
                offset: 0.2,
                convex: Rgba::WHITE,
                concave: Rgba::rgb(0.2, 0.2, 0.2),
            }),
        ],
    )
    .unwrap();
    let mut angles = Vec::new();
    for from_map in [true, false] {
        let mut app = Headless::quiet();
        let map = app.world_mut().resource_mut::<Assets<Image>>().add(image(
            texel.clone(),
            TextureFormat::Rgba16Float,
            1,
        ));
        let material = BadfMaterial::new(shaped.clone())
            .unwrap()
            .with_surface(BadfSurface {
                normal_map_texture: Some(map),
                curvature_from_normal_map: from_map,
                ..default()
            });
        let sheet = SwatchSheet::single(64);
        let scene = sheet.spawn(app.world_mut(), vec![material]);
        app.world_mut()
            .resource_mut::<Assets<Mesh>>()
            .get_mut(&scene.mesh)
            .unwrap()
            .generate_tangents()
            .unwrap();
        let (w, h) = sheet.size();
        let aov = CurvatureAov::new(&mut app.world_mut().resource_mut::<Assets<Image>>(), w, h);
        app.world_mut().entity_mut(scene.camera).insert(aov.clone());
        app.capture(&scene.target).unwrap();
        let normals = app.read_f32(&aov.normal).unwrap();
        let mut tilt = Vec::new();
        for py in 0..h {
            for px in 0..w {
                let Some((_, n)) = sheet.normal_at(px, py, 0.8) else {
                    continue;
                };
                let o = 4 * (py * w + px) as usize;
                let got = bevy::math::DVec3::new(
                    f64::from(normals[o]),
                    f64::from(normals[o + 1]),
                    f64::from(normals[o + 2]),
                );
                tilt.push(got.angle_between(n).to_degrees());
            }
        }
        assert!(tilt.len() > 2000, "{} pixels", tilt.len());
        let (lo, hi) = tilt
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &t| (a.min(t), b.max(t)));
        angles.push((from_map, tilt.len(), lo, hi));
    }
    println!("normal AOV tilt from the sphere's normal (from map, pixels, min°, max°): {angles:?}");
    let expected = 0.8f64.acos().to_degrees();
    let (_, _, lo, hi) = angles[0];
    assert!(
        lo > expected - 1.5 && hi < expected + 1.5,
        "mapped: {lo:.2}–{hi:.2}°, not {expected:.2}°"
    );
    let (_, _, _, hi) = angles[1];
    assert!(hi < 1.0, "geometric: up to {hi:.2}°");
}
