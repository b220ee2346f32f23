//! The camera-side face of the curvature pass: [`CurvatureSettings`] (what the user tunes) and
//! [`CurvatureAov`] (where the pass also writes κ and the normals it used, for debugging and
//! tests).

use bevy::asset::RenderAssetUsages;
use bevy::prelude::*;
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat, TextureUsages};

use crate::model::{BadfError, Range, Unit, check};

/// The largest kernel radius (pixels) of the curvature pass.
pub const MAX_RADIUS: u32 = 8;

/// The largest |κ| the pass writes (per viewport height): κ is clamped to it, so it is always
/// finite.
pub const MAX_CURVATURE: f32 = 1e6;

/// How a camera measures curvature κ for the BADF materials it sees. Optional: a camera
/// without it that needs κ uses [`CurvatureSettings::default`].
///
/// The pass only runs for a camera that sees a material with shape features (or the
/// curvature debug view); see [`crate::curvature`].
#[derive(Component, Reflect, Clone, Copy, Debug, PartialEq)]
#[reflect(Component, Default, Clone, Debug)]
pub struct CurvatureSettings {
    /// Multiplies κ (finite, `[−1e6, 1e6]`; default 1). The slope of Eq. 7 stays per layer;
    /// this scales every layer's view of the surface at once (negative flips convex and
    /// concave).
    pub scale: f32,
    /// Half-width of the least-squares window, pixels (`1 ..= MAX_RADIUS`; default 3): the
    /// normals of a (2r+1)² window are fitted by a plane. Larger windows average the 10-bit
    /// quantisation of the normal prepass away (more accurate κ on smooth shapes) and blur
    /// features smaller than the window (a coarser level of detail); cost grows as (2r+1)².
    pub radius: u32,
    /// Silhouette handling: a neighbour whose view depth differs from the centre's by more
    /// than this fraction of the centre's depth per pixel of distance is left out of the fit
    /// (finite, `(0, 1e6]`; default 0.05). Background pixels are always left out, and a pixel
    /// with too few neighbours left gets κ = 0.
    pub depth_threshold: f32,
}

impl Default for CurvatureSettings {
    fn default() -> Self {
        Self {
            scale: 1.0,
            radius: 3,
            depth_threshold: 0.05,
        }
    }
}

impl CurvatureSettings {
    /// Checks every field's range; paths `scale`, `radius`, `depth_threshold`.
    pub fn validate(&self) -> Result<(), BadfError> {
        check(
            "scale",
            f64::from(self.scale),
            Range::new(-1e6, 1e6, Unit::Number),
        )?;
        check(
            "radius",
            f64::from(self.radius),
            Range::new(1.0, f64::from(MAX_RADIUS), Unit::Pixel),
        )?;
        check(
            "depth_threshold",
            f64::from(self.depth_threshold),
            Range::open_min(0.0, 1e6, Unit::Number),
        )
    }
}

/// Put on a camera to get the curvature pass's output as images ("arbitrary output
/// variables"); the pass then runs for that camera whatever it sees: κ as one `R32Float` channel and the view-space normal the pass used as
/// `Rgba32Float` (xyz, w = 1 where there is geometry, 0 on the background). Pixels outside
/// the camera's viewport, and every pixel of a frame where the pass does not run, are left
/// as they were.
#[derive(Component, Clone, Debug, PartialEq)]
pub struct CurvatureAov {
    /// κ per pixel (the pass's units), `R32Float`, the size of the camera's target.
    pub curvature: Handle<Image>,
    /// View-space unit normal per pixel, `Rgba32Float`, the size of the camera's target.
    pub normal: Handle<Image>,
}

impl CurvatureAov {
    /// Adds two zeroed images of `width` × `height` (the camera target's size) to `images`.
    pub fn new(images: &mut Assets<Image>, width: u32, height: u32) -> Self {
        Self {
            curvature: images.add(aov_image(width, height, TextureFormat::R32Float)),
            normal: images.add(aov_image(width, height, TextureFormat::Rgba32Float)),
        }
    }
}

/// A zeroed storage image the pass can write and the app can read back.
pub fn aov_image(width: u32, height: u32, format: TextureFormat) -> Image {
    let size = Extent3d {
        width,
        height,
        depth_or_array_layers: 1,
    };
    let mut image = Image::new_fill(
        size,
        TextureDimension::D2,
        &vec![0; format.block_copy_size(None).unwrap_or(4) as usize],
        format,
        RenderAssetUsages::RENDER_WORLD,
    );
    image.texture_descriptor.usage = TextureUsages::STORAGE_BINDING
        | TextureUsages::TEXTURE_BINDING
        | TextureUsages::COPY_SRC
        | TextureUsages::COPY_DST;
    image
}
