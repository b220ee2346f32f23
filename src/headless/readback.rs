//! Reading an image back from the GPU as floats ([`Headless::read_f32`]).

use std::sync::{Arc, Mutex};

use bevy::prelude::*;
use bevy::render::render_resource::TextureFormat;

use super::{Headless, HeadlessError};

impl Headless {
    /// Reads back the GPU copy of `image` (which needs `COPY_SRC`, as
    /// [`aov_image`](crate::curvature::aov_image)s have) as it is after the next frame: one
    /// `f32` per channel, rows top to bottom, no padding. For `R32Float` and `Rgba32Float`
    /// images such as [`CurvatureAov`](crate::curvature::CurvatureAov)'s, and half-float ones
    /// (`R16Float`, `Rgba16Float`: the κ texture under
    /// [`CurvatureSupport::FragmentHalf`](crate::curvature::CurvatureSupport)), widened.
    pub fn read_f32(&mut self, image: &Handle<Image>) -> Result<Vec<f32>, HeadlessError> {
        use bevy::render::gpu_readback::{Readback, ReadbackComplete};
        let (width, height, texel, half) = {
            let images = self.app.world().resource::<Assets<Image>>();
            let d = &images
                .get(image)
                .ok_or_else(|| HeadlessError::Timeout("no such image to read back".into()))?
                .texture_descriptor;
            let texel = d.format.block_copy_size(None).unwrap_or(4) as usize;
            let half = matches!(
                d.format,
                TextureFormat::R16Float | TextureFormat::Rgba16Float
            );
            (d.size.width as usize, d.size.height as usize, texel, half)
        };
        let slot: Arc<Mutex<Option<Vec<u8>>>> = Arc::default();
        let out = slot.clone();
        let reader = self
            .app
            .world_mut()
            .spawn(Readback::texture(image.clone()))
            .observe(move |done: On<ReadbackComplete>| {
                *out.lock().expect("readback slot") = Some(done.data.clone());
            })
            .id();
        let data = self.wait_for_slot(&slot, "the image")?;
        self.app.world_mut().despawn(reader);
        let row = width * texel;
        let padded = row.div_ceil(256) * 256;
        let mut floats = Vec::with_capacity(width * height * texel / if half { 2 } else { 4 });
        for y in 0..height {
            let bytes = &data[y * padded..y * padded + row];
            if half {
                floats.extend(
                    bytemuck::pod_collect_to_vec::<u8, u16>(bytes)
                        .into_iter()
                        .map(|h| half::f16::from_bits(h).to_f32()),
                );
            } else {
                floats.extend(bytemuck::pod_collect_to_vec::<u8, f32>(bytes));
            }
        }
        Ok(floats)
    }
}
