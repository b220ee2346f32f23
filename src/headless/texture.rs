//! CPU texture sampling for the reference: the texel a GPU's nearest-filter sampler reads at a
//! UV, under the image's own address modes, decoded to linear light as the GPU decodes it.

use bevy::image::{ImageAddressMode, ImageFilterMode, ImageSampler};
use bevy::math::DVec2;
use bevy::prelude::*;

/// A texel read by [`sample_nearest`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TexelSample {
    /// The texel, linear RGBA (an sRGB format decoded).
    pub rgba: [f64; 4],
    /// How far the sample point is from the nearest texel edge, in texels (`[0, ½]`): where
    /// it is small, the GPU's fixed-point texel coordinate may pick the neighbour.
    pub edge: f64,
}

/// Why a texture cannot be sampled on the CPU.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SampleError {
    /// The reference reads textures whose samplers filter by nearest texel only.
    #[error("the image's sampler is not nearest-filtered (the reference samples texels exactly)")]
    NotNearest,
    /// The image's texels cannot be read (its format).
    #[error("texel ({x}, {y}) cannot be read: {reason}")]
    Unreadable {
        /// Texel column.
        x: u32,
        /// Texel row.
        y: u32,
        /// Bevy's reason.
        reason: String,
    },
}

fn address(mode: ImageAddressMode, i: i64, n: u32) -> u32 {
    let n = i64::from(n);
    let k = match mode {
        ImageAddressMode::Repeat => i.rem_euclid(n),
        ImageAddressMode::MirrorRepeat => {
            let m = i.rem_euclid(2 * n);
            if m < n { m } else { 2 * n - 1 - m }
        }
        _ => i.clamp(0, n - 1),
    };
    k as u32
}

/// The texel of `image` a nearest-filter sampler reads at `uv` (u right, v down, `[0, 1]` over
/// the image), under the image's address modes (clamp to edge for border modes).
///
/// # Errors
/// [`SampleError::NotNearest`] unless the image has its own sampler with nearest filters;
/// [`SampleError::Unreadable`] for a format Bevy cannot read back.
pub fn sample_nearest(image: &Image, uv: DVec2) -> Result<TexelSample, SampleError> {
    let ImageSampler::Descriptor(d) = &image.sampler else {
        return Err(SampleError::NotNearest);
    };
    if d.mag_filter != ImageFilterMode::Nearest || d.min_filter != ImageFilterMode::Nearest {
        return Err(SampleError::NotNearest);
    }
    let (w, h) = (image.width(), image.height());
    let t = uv * DVec2::new(f64::from(w), f64::from(h));
    let f = t - t.floor();
    let edge = f.x.min(1.0 - f.x).min(f.y).min(1.0 - f.y);
    let x = address(d.address_mode_u, t.x.floor() as i64, w);
    let y = address(d.address_mode_v, t.y.floor() as i64, h);
    let color = image
        .get_color_at(x, y)
        .map_err(|e| SampleError::Unreadable {
            x,
            y,
            reason: e.to_string(),
        })?;
    let rgba = color.to_linear().to_f32_array().map(f64::from);
    Ok(TexelSample { rgba, edge })
}

/// As [`sample_nearest`] for a data texture (a normal map): the texel's stored values, not
/// decoded (an 8-bit channel as `byte / 255`).
///
/// # Errors
/// As [`sample_nearest`]; [`SampleError::Unreadable`] unless the image is 8-bit RGBA.
pub fn sample_nearest_raw(image: &Image, uv: DVec2) -> Result<TexelSample, SampleError> {
    let decoded = sample_nearest(image, uv)?;
    let ImageSampler::Descriptor(d) = &image.sampler else {
        return Err(SampleError::NotNearest);
    };
    let (w, h) = (image.width(), image.height());
    let t = uv * DVec2::new(f64::from(w), f64::from(h));
    let x = address(d.address_mode_u, t.x.floor() as i64, w);
    let y = address(d.address_mode_v, t.y.floor() as i64, h);
    let format = image.texture_descriptor.format;
    let bytes = image
        .pixel_bytes(bevy::math::UVec3::new(x, y, 0))
        .ok()
        .filter(|b| b.len() == 4)
        .ok_or_else(|| SampleError::Unreadable {
            x,
            y,
            reason: format!("{format:?} is not 8-bit RGBA"),
        })?;
    Ok(TexelSample {
        rgba: core::array::from_fn(|k| f64::from(bytes[k]) / 255.0),
        edge: decoded.edge,
    })
}
