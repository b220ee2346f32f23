//! Data textures: how the material's large or shared tables (the key weights, the scene
//! table) reach the shader. A texture binds on every platform Bevy ships on — storage buffers
//! do not exist under WebGL2-class limits — and is read with `textureLoad`, no sampler, one
//! `vec4<f32>` per texel. (The key table, read per fragment, is a uniform instead: on a
//! software rasterizer a texel read costs much more than a uniform read.)

use bevy::asset::RenderAssetUsages;
use bevy::image::Image;
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat};

/// The widest data texture, texels: WebGL2's guaranteed 2D size (`max_texture_dimension_2d`
/// of `wgpu::Limits::downlevel_webgl2_defaults`). A longer table wraps onto more rows; the
/// shaders read the width from the texture.
pub(crate) const DATA_TEXTURE_WIDTH: usize = 2048;

/// An `Rgba32Float` texture holding `values` four to a texel, row after row
/// ([`DATA_TEXTURE_WIDTH`] texels wide at most, the last texel padded with zeros); kept in the
/// main world too when `keep` (to compare the next version with, and rewrite in place).
pub(crate) fn data_image(values: &[f32], keep: bool) -> Image {
    let texels = values.len().div_ceil(4).max(1);
    let width = texels.min(DATA_TEXTURE_WIDTH);
    let height = texels.div_ceil(width);
    let mut data = vec![0.0f32; width * height * 4];
    data[..values.len()].copy_from_slice(values);
    let usage = if keep {
        RenderAssetUsages::RENDER_WORLD | RenderAssetUsages::MAIN_WORLD
    } else {
        RenderAssetUsages::RENDER_WORLD
    };
    Image::new(
        Extent3d {
            width: width as u32,
            height: height as u32,
            depth_or_array_layers: 1,
        },
        TextureDimension::D2,
        bytemuck::cast_slice(&data).to_vec(),
        TextureFormat::Rgba32Float,
        usage,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_tables_wrap_onto_rows_of_the_webgl2_width() {
        let values: Vec<f32> = (0..(DATA_TEXTURE_WIDTH * 4 + 6))
            .map(|i| i as f32)
            .collect();
        let image = data_image(&values, false);
        assert_eq!(image.width() as usize, DATA_TEXTURE_WIDTH);
        assert_eq!(image.height(), 2);
        let data: &[f32] = bytemuck::cast_slice(image.data.as_ref().unwrap());
        assert_eq!(&data[..values.len()], &values[..]);
        assert!(data[values.len()..].iter().all(|v| *v == 0.0));
        let small = data_image(&[1.0, 2.0, 3.0, 4.0, 5.0], false);
        assert_eq!((small.width(), small.height()), (2, 1));
    }
}
