//! The reference's layer textures ([`TexelSource`]): texels of loaded images read on the CPU as
//! the GPU's sampler of a [`TextureKey`] reads them — level 0, nearest or bilinear, clamped to
//! the edge or repeated, the image's format decoded as the GPU decodes it (an sRGB format to
//! linear, a unorm one as stored).

use std::cell::Cell;
use std::collections::HashMap;

use bevy::math::DVec2;
use bevy::prelude::*;

use crate::model::{TexelSource, TextureAddress, TextureFilter, TextureKey};

/// Images by the asset path the BADF names them with, read as the GPU reads them; remembers
/// how near a nearest-filtered read came to a texel edge (where the GPU's fixed-point
/// coordinate may pick the neighbour), so a comparison can leave such pixels out.
pub struct ImageTexels<'a> {
    images: HashMap<String, &'a Image>,
    nearest_edge: Cell<f64>,
}

impl<'a> ImageTexels<'a> {
    /// The images of `names` (a material's [`layer_images`](crate::material::BadfMaterial::layer_images)
    /// resolved); an image missing from `images` reads as absent.
    pub fn new(names: impl IntoIterator<Item = (String, &'a Image)>) -> Self {
        Self {
            images: names.into_iter().collect(),
            nearest_edge: Cell::new(f64::MAX),
        }
    }

    /// The smallest distance (texels, `[0, ½]`) from a texel edge of the nearest-filtered
    /// reads since the last call, then reset (`f64::MAX` without one).
    pub fn take_nearest_edge(&self) -> f64 {
        self.nearest_edge.replace(f64::MAX)
    }
}

/// Texel `i` of `n` under `address`.
fn wrap(address: TextureAddress, i: i64, n: u32) -> u32 {
    let n = i64::from(n);
    match address {
        TextureAddress::Repeat => i.rem_euclid(n) as u32,
        TextureAddress::ClampToEdge => i.clamp(0, n - 1) as u32,
    }
}

/// How far texel coordinate `t` is from the nearest boundary between two different texels of
/// `n` under `address` (a boundary that clamping folds onto one texel is none).
fn edge_distance(t: f64, n: u32, address: TextureAddress) -> f64 {
    let b = t.round();
    if wrap(address, b as i64 - 1, n) == wrap(address, b as i64, n) {
        return f64::MAX;
    }
    (t - b).abs()
}

/// Texel (x, y), linear RGBA (decoded as the GPU decodes the format).
fn texel(image: &Image, x: u32, y: u32) -> Option<[f64; 4]> {
    let c = image.get_color_at(x, y).ok()?;
    Some(c.to_linear().to_f32_array().map(f64::from))
}

/// The texel of `image` a sampler of `filter` and `address` reads at level 0 at `uv`, and for a
/// nearest read its distance from the nearest texel edge (texels).
pub fn sample_level0(
    image: &Image,
    uv: DVec2,
    filter: TextureFilter,
    address: TextureAddress,
) -> Option<([f64; 4], f64)> {
    let (w, h) = (image.width(), image.height());
    if w == 0 || h == 0 || !uv.is_finite() {
        return None;
    }
    let t = uv * DVec2::new(f64::from(w), f64::from(h));
    match filter {
        TextureFilter::Nearest => {
            let edge = edge_distance(t.x, w, address).min(edge_distance(t.y, h, address));
            let x = wrap(address, t.x.floor() as i64, w);
            let y = wrap(address, t.y.floor() as i64, h);
            Some((texel(image, x, y)?, edge))
        }
        TextureFilter::Linear => {
            let t = t - DVec2::splat(0.5);
            let (i, f) = (t.floor(), t - t.floor());
            let mut out = [0.0; 4];
            for (dx, dy, wgt) in [
                (0, 0, (1.0 - f.x) * (1.0 - f.y)),
                (1, 0, f.x * (1.0 - f.y)),
                (0, 1, (1.0 - f.x) * f.y),
                (1, 1, f.x * f.y),
            ] {
                let x = wrap(address, i.x as i64 + dx, w);
                let y = wrap(address, i.y as i64 + dy, h);
                let c = texel(image, x, y)?;
                (0..4).for_each(|k| out[k] += wgt * c[k]);
            }
            Some((out, 0.5))
        }
    }
}

impl TexelSource for ImageTexels<'_> {
    fn texel(&self, key: &TextureKey, uv: DVec2) -> Option<[f64; 4]> {
        let image = self.images.get(&key.image)?;
        let (rgba, edge) = sample_level0(image, uv, key.filter, key.address)?;
        if key.filter == TextureFilter::Nearest {
            self.nearest_edge.set(self.nearest_edge.get().min(edge));
        }
        Some(rgba)
    }
}
