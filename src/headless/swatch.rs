//! Swatch sheets: grids of unit spheres under an orthographic camera, whose every pixel has a
//! known normal — the material-preview view and the GPU tests' fixture.

use bevy::math::DVec3;
use bevy::prelude::*;

use super::target_image;
use crate::material::BadfMaterial;

/// What [`SwatchSheet::spawn`] made.
#[derive(Clone, Debug)]
pub struct SwatchScene {
    /// The render target to capture.
    pub target: Handle<Image>,
    /// The sphere mesh all swatches share.
    pub mesh: Handle<Mesh>,
    /// The swatch entities, in sheet order.
    pub swatches: Vec<Entity>,
    /// Each swatch's material, in sheet order.
    pub materials: Vec<Handle<BadfMaterial>>,
    /// The camera entity.
    pub camera: Entity,
}

/// A grid of swatches: unit spheres, each seen by an orthographic camera looking down −Z so
/// that its silhouette exactly fills a `cell` × `cell` pixel square, illumination frame =
/// world. The pixel whose centre is at (x, y) ∈ [−1, 1]² of a cell (y up) shows the normal
/// (x, y, √(1 − x² − y²)).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SwatchSheet {
    /// Swatches per row.
    pub cols: u32,
    /// Rows.
    pub rows: u32,
    /// Side of one swatch, pixels.
    pub cell: u32,
}

impl SwatchSheet {
    /// A single swatch of `size` × `size` pixels.
    pub fn single(size: u32) -> Self {
        Self {
            cols: 1,
            rows: 1,
            cell: size,
        }
    }

    /// A sheet with room for `count` swatches, about square.
    pub fn for_count(count: usize, cell: u32) -> Self {
        let cols = (count as f64).sqrt().ceil().max(1.0) as u32;
        let rows = (count as u32).div_ceil(cols).max(1);
        Self { cols, rows, cell }
    }

    /// Image width and height, pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.cols * self.cell, self.rows * self.cell)
    }

    /// Sphere tessellation (sectors, stacks) fine enough for this cell size: 8 sectors per
    /// pixel of the cell's side, from 128 to 256. At 256 (cells of 32 pixels and more) the
    /// interpolated normal is within 6 × 10⁻⁴ rad of the analytic one inside 0.97 of the
    /// radius, below every GPU test's normal tolerance; finer only costs vertices, which the
    /// software rasterizer's single-threaded vertex stage pays for.
    pub fn tessellation(&self) -> (u32, u32) {
        let sectors = (self.cell * 8).clamp(128, 256);
        (sectors, sectors / 2)
    }

    /// Spawns one swatch per material (row-major, from the top left), the camera and the
    /// target image; returns them, to [`Headless::capture`](super::Headless::capture) or to
    /// change the scene.
    pub fn spawn(&self, world: &mut World, materials: Vec<BadfMaterial>) -> SwatchScene {
        let handles = materials
            .into_iter()
            .map(|m| world.resource_mut::<Assets<BadfMaterial>>().add(m))
            .collect();
        self.spawn_handles(world, handles)
    }

    /// As [`SwatchSheet::spawn`], with one material per BADF (each validated: the first
    /// invalid one is the error, and nothing is spawned).
    pub fn spawn_badfs(
        &self,
        world: &mut World,
        badfs: &[crate::model::Badf],
    ) -> Result<SwatchScene, crate::model::BadfError> {
        let materials = badfs
            .iter()
            .map(|b| BadfMaterial::new(b.clone()))
            .collect::<Result<_, _>>()?;
        Ok(self.spawn(world, materials))
    }

    /// As [`SwatchSheet::spawn`], with material handles (repeat a handle to share — and so
    /// instance — one material across swatches).
    pub fn spawn_handles(
        &self,
        world: &mut World,
        materials: Vec<Handle<BadfMaterial>>,
    ) -> SwatchScene {
        let (w, h) = self.size();
        let target = world
            .resource_mut::<Assets<Image>>()
            .add(target_image(w, h));
        let (sectors, stacks) = self.tessellation();
        let mesh = world
            .resource_mut::<Assets<Mesh>>()
            .add(crate::meshes::sphere(sectors, stacks));
        let swatches = materials
            .iter()
            .cloned()
            .enumerate()
            .map(|(i, material)| {
                let center = self.center(i as u32);
                world
                    .spawn((
                        Mesh3d(mesh.clone()),
                        MeshMaterial3d(material),
                        Transform::from_xyz(center.x, center.y, 0.0),
                    ))
                    .id()
            })
            .collect();
        let camera = world.spawn(self.camera(target.clone())).id();
        SwatchScene {
            target,
            mesh,
            swatches,
            materials,
            camera,
        }
    }

    /// The sheet's orthographic camera (at +Z looking down −Z), rendering into `target` with
    /// no tonemapping, dithering or MSAA: the [`OrthoView`](super::raster::OrthoView) camera
    /// of its pixels.
    pub fn camera(&self, target: Handle<Image>) -> impl Bundle + use<> {
        let (width, height) = self.size();
        let view = super::raster::OrthoView {
            width,
            height,
            center: bevy::math::DVec2::ZERO,
            pixels_per_unit: f64::from(self.cell) / 2.0,
        };
        view.camera(target, 5.0)
    }

    /// World-space centre of swatch `i` (the camera looks at the sheet's centre).
    pub fn center(&self, i: u32) -> Vec2 {
        let (col, row) = (i % self.cols, i / self.cols);
        Vec2::new(
            2.0 * col as f32 + 1.0 - self.cols as f32,
            self.rows as f32 - 1.0 - 2.0 * row as f32,
        )
    }

    /// How many pixels of one swatch [`SwatchSheet::normal_at`] gives a normal for at radius
    /// `max_r`: what a comparison of every pixel of a swatch counts.
    pub fn interior_pixels(&self, max_r: f64) -> usize {
        (0..self.cell * self.cell)
            .filter(|i| {
                self.normal_at(i % self.cell, i / self.cell, max_r)
                    .is_some()
            })
            .count()
    }

    /// For pixel (px, py) of the image (y down): the swatch index and the analytic normal at
    /// the pixel's centre, if the centre lies within radius `max_r` of its swatch's centre.
    pub fn normal_at(&self, px: u32, py: u32, max_r: f64) -> Option<(u32, DVec3)> {
        let (col, row) = (px / self.cell, py / self.cell);
        if col >= self.cols || row >= self.rows {
            return None;
        }
        let c = self.cell as f64;
        let x = ((px % self.cell) as f64 + 0.5) / c * 2.0 - 1.0;
        let y = 1.0 - ((py % self.cell) as f64 + 0.5) / c * 2.0;
        let r2 = x * x + y * y;
        (r2 <= max_r * max_r).then(|| (row * self.cols + col, DVec3::new(x, y, (1.0 - r2).sqrt())))
    }
}
