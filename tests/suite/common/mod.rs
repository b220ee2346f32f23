//! Shared by the tests: fixtures (the key tests' BADF and keys, a BADF per shader permutation)
//! and, with the `headless` feature, capturing swatch sheets with the curvature pass's κ.

#![allow(dead_code)]

#[cfg(feature = "headless")]
pub mod axes;
#[cfg(feature = "headless")]
pub mod curvature;
#[cfg(feature = "editor")]
pub mod editor;
#[cfg(feature = "headless")]
pub mod lights;
#[cfg(feature = "headless")]
pub mod permutation_sheet;

/// The fast tier's app: minimal plugins, assets (materials, images, buffers) and transforms,
/// no renderer or GPU.
pub fn bare_app() -> bevy::prelude::App {
    use bevy::prelude::*;
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, AssetPlugin::default(), TransformPlugin))
        .init_asset::<bevy_badf::material::BadfMaterial>()
        .init_asset::<Image>()
        .init_asset::<bevy::render::storage::ShaderBuffer>();
    app
}
/// The (frame, override) slots entity `e`'s `MeshTag` gives its draws, as the shader finds
/// them: through its draw row, whose published texel must say the same; `None` without the
/// plugin's tag.
pub fn drawn(
    app: &bevy::prelude::App,
    e: bevy::prelude::Entity,
) -> Option<(Option<u32>, Option<u32>)> {
    use bevy_badf::scene_table::{DRAW_ROW_MASK, DrawRowTexels, DrawSlots};
    let tag = app.world().get::<bevy::mesh::MeshTag>(e)?.clone();
    let slots = app
        .world()
        .resource::<DrawSlots>()
        .slots_of_tag(tag.clone())?;
    let row = (tag.0 & DRAW_ROW_MASK) as usize - 1;
    let texel = app.world().resource::<DrawRowTexels>().0[row];
    assert_eq!(texel, slots.texel(), "the draw row's texel holds its slots");
    Some((slots.frame, slots.overrides))
}

/// Compares `image` of `sheet` with the f64 reference of each swatch (`refs[i]`, at most
/// 2/255 per channel over the interior at radius 0.95), prints the pixel count and maximum
/// error under `label`, asserts that every swatch's interior was compared; the maximum error.
#[cfg(feature = "headless")]
pub fn check_sheet(
    label: &str,
    image: &bevy::prelude::Image,
    sheet: &bevy_badf::headless::SwatchSheet,
    refs: &[(bevy_badf::model::Badf, bevy_badf::model::EvalContext)],
) -> f64 {
    let cmp = bevy_badf::headless::compare_sheet(image, sheet, 0.95, 3e-3, 2.0 / 255.0, |i| {
        refs.get(i as usize).cloned()
    })
    .unwrap();
    println!(
        "{label}: {} pixels, max error {:.3}/255",
        cmp.pixels, cmp.max_err
    );
    cmp.assert_clean(refs.len() * sheet.interior_pixels(0.95));
    cmp.max_err
}

pub mod permutations;
#[cfg(feature = "headless")]
pub mod presets;

use bevy::math::DVec3;
use bevy_badf::model::*;

#[cfg(feature = "headless")]
#[allow(unused_imports)]
pub use gpu::*;

#[cfg(feature = "headless")]
mod gpu {
    use bevy::image::Image;
    use bevy::prelude::Assets;
    use bevy_badf::curvature::CurvatureSettings;
    use bevy_badf::headless::{Headless, SwatchScene, SwatchSheet};

    #[allow(unused_imports)]
    pub use bevy_badf::headless::{Comparison, compare_sheet, compare_sheet_with_curvature};

    /// A swatch of `badf` under `frame` with `keys`: its material, and its f64 reference on an
    /// orthographic swatch — the keyed BADF at ω, which is constant over such a swatch for
    /// every key source (the view vector is the camera's direction everywhere).
    pub fn swatch_case(
        badf: &bevy_badf::model::Badf,
        frame: bevy_badf::model::IlluminationFrame,
        keys: &bevy_badf::model::Keys,
    ) -> (
        bevy_badf::material::BadfMaterial,
        (bevy_badf::model::Badf, bevy_badf::model::EvalContext),
    ) {
        let material = bevy_badf::material::BadfMaterial::new(badf.clone())
            .unwrap()
            .with_frame(frame)
            .with_keys(keys.clone())
            .unwrap();
        let ctx = bevy_badf::model::EvalContext {
            frame,
            ..Default::default()
        };
        let reference = if keys.is_empty() {
            (badf.clone(), ctx)
        } else {
            let keyed = bevy_badf::keys::KeyedBadf::new(badf.clone(), keys.clone()).unwrap();
            let omega = bevy_badf::keys::key_direction(
                keys.source,
                bevy::math::DVec3::Z,
                &ctx,
                bevy::math::DQuat::IDENTITY,
            );
            (keyed.at(omega), ctx)
        };
        (material, reference)
    }

    /// Swaps the sphere of `scene` for one of the permutation sheets' 128 sectors
    /// (`permutation_sheet::PERMUTATION_SECTORS`): a quarter of the sheet's default vertices
    /// at cells of 32 pixels and more, for the tests whose normal tolerance allows it.
    pub fn use_coarse_sphere(app: &mut Headless, scene: &SwatchScene) {
        let sectors = super::permutation_sheet::PERMUTATION_SECTORS;
        *app.world_mut()
            .resource_mut::<Assets<bevy::prelude::Mesh>>()
            .get_mut(&scene.mesh)
            .expect("the sheet's sphere") = bevy_badf::meshes::sphere(sectors, sectors / 2);
    }

    /// Captures `scene` with its camera asking for the curvature pass's output under `settings`:
    /// the image and the κ the pass measured per pixel, for [`compare_sheet_with_curvature`].
    /// The κ image starts as NaN and every pixel must come back written: the pass ran.
    pub fn capture_with_curvature(
        app: &mut Headless,
        sheet: &SwatchSheet,
        scene: &SwatchScene,
        settings: CurvatureSettings,
    ) -> (Image, Vec<f32>) {
        let (w, h) = sheet.size();
        let world = app.world_mut();
        let aov = super::curvature::sentinel_aov(&mut world.resource_mut::<Assets<Image>>(), w, h);
        world
            .entity_mut(scene.camera)
            .insert((aov.clone(), settings));
        let image = app
            .capture(&scene.target)
            .expect("render (a pipeline failed to compile or validate)");
        let kappa = app.read_f32(&aov.curvature).expect("κ read-back");
        let unwritten = kappa.iter().filter(|k| !k.is_finite()).count();
        assert_eq!(
            unwritten, 0,
            "{unwritten} κ pixels not written: the pass did not run"
        );
        (image, kappa)
    }
}

/// A two-layer BADF for the key tests: a half-Lambert diffuse and an alpha back-light.
/// A `w` × `h` RGBA8 image (unorm: texels as stored) from `f(x, y)`.
pub fn rgba8_image(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 4]) -> bevy::prelude::Image {
    use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat};
    let data = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .flat_map(|(x, y)| f(x, y))
        .collect();
    bevy::prelude::Image::new(
        Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        TextureDimension::D2,
        data,
        TextureFormat::Rgba8Unorm,
        bevy::asset::RenderAssetUsages::all(),
    )
}

pub fn base() -> Badf {
    Badf::new(
        Rgba::rgb(0.1, 0.1, 0.15),
        vec![
            Layer::new(
                DVec3::new(-1.0, 1.0, 1.0),
                ShadingType::Diffuse,
                Profile::HALF_LAMBERT,
                Rgba::rgb(0.8, 0.5, 0.3),
                Blend::Add,
            )
            .unwrap(),
            Layer::new(
                DVec3::new(1.0, 0.0, 0.3),
                ShadingType::Diffuse,
                Profile::new(0.2, 0.4, 0.8).unwrap(),
                Rgba::rgb(0.3, 0.6, 1.0),
                Blend::Alpha,
            )
            .unwrap(),
        ],
    )
    .unwrap()
}

/// Keys of another look than `front_back`'s: keyed at ±X, the first layer's colour and
/// offset changed.
pub fn side_keys(source: KeySource) -> Keys {
    Keys {
        source,
        level: 4,
        keys: vec![
            Key {
                direction: DVec3::X,
                layers: vec![LayerKey {
                    color: Some(Rgba::rgb(0.9, 0.1, 0.1)),
                    offset: Some(0.6),
                    ..Default::default()
                }],
            },
            Key {
                direction: -DVec3::X,
                layers: vec![],
            },
        ],
        axis: None,
    }
}

/// Keyed at the front and back: from behind, the diffuse is wider and the back-light darker.
pub fn front_back(source: KeySource) -> Keys {
    Keys {
        source,
        level: 5,
        keys: vec![
            Key {
                direction: DVec3::Z,
                layers: vec![],
            },
            Key {
                direction: -DVec3::Z,
                layers: vec![
                    LayerKey {
                        fall_off: Some(1.2),
                        cut_off: Some(2.0),
                        ..Default::default()
                    },
                    LayerKey {
                        color: Some(Rgba::rgb(0.1, 0.2, 0.4)),
                        offset: Some(0.5),
                        fall_off: Some(0.9),
                        cut_off: Some(1.4),
                        light: Some(DVec3::new(0.5, 0.5, 0.5)),
                        ..Default::default()
                    },
                ],
            },
        ],
        axis: None,
    }
}
