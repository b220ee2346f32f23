//! A BADF for every shader permutation: the fixture of the permutation tests.

use bevy::asset::RenderAssetUsages;
use bevy::image::{Image, ImageSampler};
use bevy::math::{DQuat, DVec3};
use bevy::prelude::{AlphaMode, Assets, Color, ColorToComponents, Handle, LinearRgba};
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat};
use bevy_badf::material::BadfPipelineKey as K;
use bevy_badf::material::{BadfMaterial, BadfSurface, SurfaceSample};
use bevy_badf::model::*;

/// The light of layer `i` of `n` for `key`: with `SUN` the first layer follows the sun, with
/// `CHANNELS` the second (or the only) layer channel 0's light; with `PER_LIGHT` the last
/// layer is applied per point and spot light; they receive shadows with `SHADOWS` (sun,
/// channel) and `LIGHT_SHADOWS` (per light). The others keep the frame's light.
fn scene_light(key: K, i: usize, n: usize) -> SceneLight {
    let source = if key.contains(K::SUN) && i == 0 {
        LightSource::Sun
    } else if key.contains(K::CHANNELS) && (i == 1 || n == 1) {
        LightSource::Channel(0)
    } else if key.contains(K::PER_LIGHT) && i + 1 == n {
        LightSource::AllLights
    } else {
        return SceneLight::default();
    };
    SceneLight {
        shadows: key.contains(if source.per_light() {
            K::LIGHT_SHADOWS
        } else {
            K::SHADOWS
        }),
        ..SceneLight::from(source)
    }
}

/// The warp of layer `i` in the `WARP` permutations: every step in use (a small split, whose
/// edge the comparison's normal tolerance covers), differing per layer.
fn permutation_warp(i: usize) -> Warp {
    Warp {
        translation: bevy::math::DVec2::new(0.1, -0.15),
        rotation: [0.4, -0.9, 1.3, 0.0][i % 4],
        split: bevy::math::DVec2::new([0.0, 0.15, 0.1, 0.0][i % 4], 0.0),
        scale: bevy::math::DVec2::new([1.5, 0.5, 1.0, 2.0][i % 4], [0.7, 1.0, 0.0, 1.2][i % 4]),
        squareness: [0.0, 1.0, 0.5, 0.3][i % 4],
    }
}

/// A BADF, frame and keys whose pipeline key is `key`: one layer per used shading type and
/// blend, with `SHAPE` shape features on every layer, with `KEYS` a front and a back key
/// that change the first layer (and its shape features), and scene lights as
/// `scene_light` gives them.
/// The image every texture of the texture permutations reads: one white texel, under which
/// a colour ramp, a MatCap and a mask change nothing (and the shift map moves u by 0), so the
/// reference without textures holds; what the textures do is compared in gpu_layer_textures.
pub const WHITE_TEXTURE: &str = "permutations/white.png";

/// A face shadow map the permutations name but do not bind: the face code is compiled and
/// validated, and the layer drawn without it, as the reference draws it (what a face shadow
/// does is compared in gpu_layer_textures).
pub const ABSENT_FACE_MAP: &str = "permutations/absent-face.png";

/// The textures of layer `i` (of shading type `shading`) in the `RAMP`, `MATCAP`,
/// `PARAMETER_MAPS` and `FACE_SHADOW` permutations: a colour ramp on each axis in turn, a
/// MatCap, a zero shift map and a mask, an unbound face shadow on a diffuse or specular layer.
fn permutation_textures(key: K, i: usize, shading: ShadingType) -> LayerTextures {
    let image = || WHITE_TEXTURE.to_string();
    let axis = [
        RampAxis::Flat,
        RampAxis::Depth {
            near: 0.5,
            far: 8.0,
        },
        RampAxis::Orientation { exponent: 2.0 },
    ][i % 3];
    let maps = key.contains(K::PARAMETER_MAPS);
    LayerTextures {
        ramp: key.contains(K::RAMP).then(|| Ramp {
            image: image(),
            filter: TextureFilter::Linear,
            target: RampTarget::Color,
            axis,
        }),
        matcap: key.contains(K::MATCAP).then(|| MatCap {
            image: image(),
            filter: TextureFilter::Nearest,
        }),
        shift_map: maps.then(|| ShiftMap {
            image: image(),
            filter: TextureFilter::Linear,
            amount: 0.0,
        }),
        mask_map: maps.then(|| MaskMap {
            image: image(),
            filter: TextureFilter::Linear,
        }),
        face_shadow: (key.contains(K::FACE_SHADOW) && shading != ShadingType::Screen).then(|| {
            FaceShadow {
                image: ABSENT_FACE_MAP.into(),
                filter: TextureFilter::Linear,
            }
        }),
    }
}

pub fn example(key: K) -> (Badf, IlluminationFrame, Keys) {
    let shadings: Vec<ShadingType> = ShadingType::ALL
        .into_iter()
        .filter(|s| key.contains(K::shading(*s)))
        .collect();
    let blends: Vec<Blend> = Blend::ALL
        .into_iter()
        .filter(|b| key.contains(K::blend(*b)))
        .collect();
    let n = if key.contains(K::HAS_LAYERS) {
        shadings.len().max(blends.len())
    } else {
        0
    };
    let shaped = key.contains(K::SHAPE);
    let palette = [
        Rgba::rgb(0.9, 0.5, 0.2),
        Rgba::new(0.3, 0.8, 0.6, 0.8),
        Rgba::rgb(0.2, 0.3, 0.9),
        Rgba::new(1.0, 0.9, 0.7, 0.6),
    ];
    let lights = [
        DVec3::new(-0.5, 0.6, 0.6),
        DVec3::new(0.4, 0.3, 0.9),
        DVec3::new(0.0, -0.7, 0.7),
        DVec3::new(0.7, 0.0, 0.7),
    ];
    let profiles = [
        Profile::HALF_LAMBERT,
        Profile::new(0.1, 0.5, 1.0).expect("valid"),
        Profile::LAMBERT,
        Profile::new(0.3, 0.6, 1.4).expect("valid"),
    ];
    let layers = (0..n)
        .map(|i| Layer {
            light: lights[i % 4],
            shading: shadings[i % shadings.len()],
            profile: profiles[i % 4],
            color: palette[i % 4],
            blend: blends[i % blends.len()],
            shape: shaped.then(|| Shape {
                slope: [0.8, 2.0, 0.3, 5.0][i % 4],
                offset: [0.5, -0.3, 0.8, 0.2][i % 4],
                convex: palette[(i + 1) % 4],
                concave: palette[(i + 3) % 4].map(|x| x * 0.5),
            }),
            scene: scene_light(key, i, n),
            // With BASE_COLOR the first and third layers take the base colour.
            color_source: if key.contains(K::BASE_COLOR) && i % 2 == 0 {
                ColorSource::TimesBase
            } else {
                ColorSource::Own
            },
            warp: key.contains(K::WARP).then(|| permutation_warp(i)),
            textures: permutation_textures(key, i, shadings[i % shadings.len()]),
        })
        .collect();
    let badf = Badf {
        background: Rgba::rgb(0.25, 0.2, 0.3),
        layers,
    };
    let frame = if key.contains(K::VIEW_SPACE) && !key.contains(K::SCREEN) {
        IlluminationFrame::view(DQuat::from_rotation_y(0.3))
    } else {
        IlluminationFrame::world(DQuat::from_rotation_x(-0.2))
    };
    let mut keys = Keys::default();
    if key.contains(K::KEYS) {
        keys.level = 3;
        if key.contains(K::KEYS_PER_PIXEL) {
            keys.source = KeySource::ViewInWorldPerPixel;
        }
        keys.keys = vec![
            Key {
                direction: DVec3::Z,
                layers: vec![],
            },
            Key {
                direction: DVec3::new(0.3, 0.2, -1.0),
                layers: vec![LayerKey {
                    offset: Some(0.0),
                    fall_off: Some(0.8),
                    cut_off: Some(2.2),
                    color: Some(Rgba::rgb(0.2, 0.9, 0.4)),
                    slope: shaped.then_some(3.0),
                    shape_offset: shaped.then_some(-0.6),
                    concave: shaped.then_some(Rgba::rgb(0.1, 0.1, 0.4)),
                    ..Default::default()
                }],
            },
        ];
        if key.contains(K::KEYS_DEPTH) {
            // Every swatch is nearer than `near`: s = 0, the first axis key, whose values
            // (over each key direction) the tensor product's code reads for every pixel. The
            // blend along the axis is compared in gpu_key_axes.
            keys.axis = Some(KeyAxis {
                source: AxisSource::Depth {
                    near: 1e6,
                    far: 1e7,
                },
                keys: vec![
                    AxisKey {
                        at: 0.0,
                        layers: vec![LayerKey {
                            color: Some(Rgba::rgb(0.8, 0.2, 0.7)),
                            cut_off: Some(2.6),
                            ..Default::default()
                        }],
                    },
                    AxisKey {
                        at: 1.0,
                        layers: vec![],
                    },
                ],
            });
        }
    }
    (badf, frame, keys)
}

/// The base colour factor of the surface permutations (linear).
const BASE_FACTOR: [f32; 4] = [0.8, 0.6, 0.9, 1.0];
/// Their 1×1 base colour texture (sRGB bytes: constant over the swatch, whatever the UV).
const BASE_TEXEL: [u8; 4] = [200, 150, 90, 255];
/// Their emissive factor (linear) and 1×1 emissive texture (sRGB bytes).
const EMISSIVE_FACTOR: [f32; 3] = [0.3, 0.2, 0.05];
const EMISSIVE_TEXEL: [u8; 4] = [255, 128, 64, 255];

fn texel_image(texel: [u8; 4]) -> Image {
    let mut image = Image::new(
        Extent3d::default(),
        TextureDimension::D2,
        texel.to_vec(),
        TextureFormat::Rgba8UnormSrgb,
        RenderAssetUsages::default(),
    );
    image.sampler = ImageSampler::nearest();
    image
}

/// `material` on the surface `key` asks for (its `BASE_COLOR`, `BASE_COLOR_TEXTURE`,
/// `ALPHA_MASK`, `EMISSIVE`, `EMISSIVE_TEXTURE` and `NORMAL_MAP` flags; the mask cuts nothing
/// out, the normal map is flat), with the textures added to `images`; and that surface's
/// reference.
pub fn with_surface(
    key: K,
    mut material: BadfMaterial,
    images: &mut Assets<Image>,
) -> (BadfMaterial, SurfaceSample) {
    let mut surface = BadfSurface::default();
    let mut texel = None;
    let mut emissive_texel = None;
    let decode = |t: [u8; 4]| {
        Color::srgba_u8(t[0], t[1], t[2], t[3])
            .to_linear()
            .to_f32_array()
            .map(f64::from)
    };
    if key.contains(K::BASE_COLOR) {
        surface.base_color = Color::linear_rgba(
            BASE_FACTOR[0],
            BASE_FACTOR[1],
            BASE_FACTOR[2],
            BASE_FACTOR[3],
        );
    }
    if key.contains(K::BASE_COLOR_TEXTURE) {
        surface.base_color_texture = Some(images.add(texel_image(BASE_TEXEL)));
        texel = Some(decode(BASE_TEXEL));
    }
    if key.contains(K::ALPHA_MASK) {
        material.alpha_mode = AlphaMode::Mask(0.5);
    }
    if key.contains(K::EMISSIVE) {
        let [r, g, b] = EMISSIVE_FACTOR;
        surface.emissive = LinearRgba::rgb(r, g, b);
    }
    if key.contains(K::EMISSIVE_TEXTURE) {
        surface.emissive_texture = Some(images.add(texel_image(EMISSIVE_TEXEL)));
        emissive_texel = Some(decode(EMISSIVE_TEXEL));
    }
    if key.contains(K::NORMAL_MAP) {
        // A flat texel, exact in half floats (0.5 = 0x3800, 1.0 = 0x3c00): the mapped normal
        // is the geometric one.
        let bytes = [0x3800u16, 0x3800, 0x3c00, 0x3c00]
            .iter()
            .flat_map(|x| x.to_le_bytes())
            .collect();
        let mut image = Image::new(
            Extent3d::default(),
            TextureDimension::D2,
            bytes,
            TextureFormat::Rgba16Float,
            RenderAssetUsages::default(),
        );
        image.sampler = ImageSampler::nearest();
        surface.normal_map_texture = Some(images.add(image));
    }
    if key.intersects(K::RAMP | K::MATCAP | K::PARAMETER_MAPS) {
        let white = Image::new(
            Extent3d::default(),
            TextureDimension::D2,
            vec![255; 4],
            TextureFormat::Rgba8Unorm,
            RenderAssetUsages::default(),
        );
        material = material.with_layer_image(WHITE_TEXTURE, images.add(white));
    }
    let reference = surface.reference(texel, None, emissive_texel);
    (material.with_surface(surface), reference)
}

/// A surface with the flags of `key`, its textures as placeholder handles: for the model
/// tests, which need no images.
pub fn placeholder_surface(key: K, material: BadfMaterial) -> BadfMaterial {
    let mut images = Assets::<Image>::default();
    let (mut m, _) = with_surface(key, material, &mut images);
    if m.surface.base_color_texture.is_some() {
        m.surface.base_color_texture = Some(Handle::default());
    }
    if m.surface.emissive_texture.is_some() {
        m.surface.emissive_texture = Some(Handle::default());
    }
    if m.surface.normal_map_texture.is_some() {
        m.surface.normal_map_texture = Some(Handle::default());
    }
    m
}
