//! Part (c) of the error-against-run-time report: the curvature pass's error per kernel
//! radius against the frame time it adds (see the `curvature_accuracy` example for the setup).

use bevy::core_pipeline::prepass::{DepthPrepass, NormalPrepass};
use bevy::prelude::*;
use bevy_badf::curvature::{CurvatureAov, CurvatureSettings};
use bevy_badf::headless::{Headless, SwatchSheet, target_image};
use bevy_badf::material::BadfMaterial;
use bevy_badf::meshes;
use bevy_badf::model::*;

use super::plot;

/// What to measure.
pub struct Options {
    /// View size, pixels (square).
    pub size: u32,
    /// Measured frames per variant.
    pub frames: u32,
    /// Radii 1 ..= this.
    pub max_radius: u32,
}

/// One kernel radius: the frame time and the error on each shape.
pub struct RadiusRow {
    /// Kernel radius r (window (2r + 1)²).
    pub radius: u32,
    /// Median frame, ms.
    pub frame_ms: f64,
    /// (max, RMS) relative error per shape, in [`Report::shapes`] order.
    pub errors: Vec<(f64, f64)>,
}

/// The measurements.
pub struct Report {
    /// View size, pixels.
    pub size: u32,
    /// Shape names.
    pub shapes: Vec<&'static str>,
    /// A frame without shape features (no prepass, no pass), ms.
    pub base_ms: f64,
    /// The same with the depth + normal prepass forced on, ms.
    pub prepass_ms: f64,
    /// Per radius.
    pub rows: Vec<RadiusRow>,
}

fn shaped() -> Badf {
    Badf::new(
        Rgba::rgb(0.1, 0.1, 0.1),
        vec![
            Layer::new(
                bevy::math::DVec3::new(-0.4, 0.5, 0.8),
                ShadingType::Diffuse,
                Profile::HALF_LAMBERT,
                Rgba::WHITE,
                Blend::Add,
            )
            .expect("valid layer")
            .with_shape(Shape {
                slope: 0.8,
                offset: 0.4,
                convex: Rgba::rgb(1.0, 0.8, 0.6),
                concave: Rgba::rgb(0.2, 0.3, 0.6),
            }),
        ],
    )
    .expect("valid BADF")
}

fn plain() -> Badf {
    let mut b = shaped();
    b.layers[0].shape = None;
    b
}

/// An analytic shape and the κ it has.
pub struct Shape_ {
    /// Its name in the table.
    pub name: &'static str,
    mesh: fn() -> Mesh,
    scale: f32,
    want: f64,
    /// Region: (disc radius, or half-width of a square when `square`), in viewport halves.
    region: f64,
    square: bool,
}

pub fn shapes() -> Vec<Shape_> {
    let sphere = || meshes::sphere(512, 256);
    vec![
        Shape_ {
            name: "sphere r=1/2",
            mesh: sphere,
            scale: 1.0,
            want: 2.0,
            region: 0.9,
            square: false,
        },
        Shape_ {
            name: "sphere r=1/4",
            mesh: sphere,
            scale: 0.5,
            want: 4.0,
            region: 0.45,
            square: false,
        },
        Shape_ {
            name: "bowl r=1/2",
            mesh: || meshes::bowl(512, 256),
            scale: 1.0,
            want: -2.0,
            region: 0.9,
            square: false,
        },
        Shape_ {
            name: "cylinder r=1/2",
            mesh: || meshes::cylinder(1024),
            scale: 1.0,
            want: 1.0,
            region: 0.8,
            square: true,
        },
        Shape_ {
            name: "plane",
            mesh: || Plane3d::new(Vec3::Z, Vec2::ONE).mesh().build(),
            scale: 1.0,
            want: 0.0,
            region: 0.9,
            square: true,
        },
    ]
}

/// An app drawing `mesh` at `scale` with `badf` into a `size`² target; returns it and the
/// camera.
fn app(size: u32, mesh: Mesh, scale: f32, badf: Badf) -> (Headless, Entity) {
    let mut h = Headless::quiet();
    let world = h.world_mut();
    let target = world
        .resource_mut::<Assets<Image>>()
        .add(target_image(size, size));
    let mesh = world.resource_mut::<Assets<Mesh>>().add(mesh);
    let material = world
        .resource_mut::<Assets<BadfMaterial>>()
        .add(BadfMaterial::new(badf).expect("valid material"));
    world.spawn((
        Mesh3d(mesh),
        MeshMaterial3d(material),
        Transform::from_scale(Vec3::splat(scale)),
    ));
    // The swatch camera: orthographic over [−1, 1]², no tonemapping or MSAA.
    let camera = world.spawn(SwatchSheet::single(size).camera(target)).id();
    (h, camera)
}

/// (max, RMS) error of κ against the shape's value over its region.
fn measure(size: u32, shape: &Shape_, radius: u32) -> Result<(f64, f64), String> {
    let (mut h, camera) = app(size, (shape.mesh)(), shape.scale, shaped());
    let world = h.world_mut();
    let aov = CurvatureAov::new(&mut world.resource_mut::<Assets<Image>>(), size, size);
    world.entity_mut(camera).insert((
        aov.clone(),
        CurvatureSettings {
            radius,
            ..default()
        },
    ));
    h.settle(4).map_err(|e| e.to_string())?;
    let k = h.read_f32(&aov.curvature).map_err(|e| e.to_string())?;
    let c = size as f64 / 2.0;
    let (mut max, mut sum2, mut n) = (0.0f64, 0.0, 0usize);
    for (i, &x) in k.iter().enumerate() {
        let (dx, dy) = (
            ((i as u32 % size) as f64 + 0.5 - c) / c,
            ((i as u32 / size) as f64 + 0.5 - c) / c,
        );
        let inside = if shape.square {
            dx.abs() <= shape.region && dy.abs() <= shape.region
        } else {
            (dx * dx + dy * dy).sqrt() <= shape.region
        };
        if !inside {
            continue;
        }
        let e = (x as f64 - shape.want).abs() / shape.want.abs().max(1.0);
        max = max.max(e);
        sum2 += e * e;
        n += 1;
    }
    Ok((max, (sum2 / n.max(1) as f64).sqrt()))
}

/// Median wall time of a frame, ms (update + wait for the GPU).
fn frame_ms(h: &mut Headless, frames: u32) -> Result<f64, String> {
    h.median_frame_ms(frames).map_err(|e| e.to_string())
}

/// Measures every radius on every shape, and the frame times, in one run.
pub fn run(opts: &Options) -> Result<Report, String> {
    let Options {
        size,
        frames,
        max_radius,
    } = *opts;
    let shapes = shapes();
    let (mut base, _) = app(size, meshes::sphere(512, 256), 1.0, plain());
    let base_ms = frame_ms(&mut base, frames)?;
    drop(base);
    let (mut pre, camera) = app(size, meshes::sphere(512, 256), 1.0, plain());
    pre.world_mut()
        .entity_mut(camera)
        .insert((NormalPrepass, DepthPrepass));
    let prepass_ms = frame_ms(&mut pre, frames)?;
    drop(pre);
    let mut rows = Vec::new();
    for radius in 1..=max_radius {
        let (mut h, camera) = app(size, meshes::sphere(512, 256), 1.0, shaped());
        h.world_mut().entity_mut(camera).insert(CurvatureSettings {
            radius,
            ..default()
        });
        let ms = frame_ms(&mut h, frames)?;
        drop(h);
        let errors = shapes
            .iter()
            .map(|s| measure(size, s, radius))
            .collect::<Result<_, _>>()?;
        rows.push(RadiusRow {
            radius,
            frame_ms: ms,
            errors,
        });
    }
    Ok(Report {
        size,
        shapes: shapes.iter().map(|s| s.name).collect(),
        base_ms,
        prepass_ms,
        rows,
    })
}

/// The frame times and the markdown table.
pub fn table(r: &Report) -> String {
    let size = r.size;
    let mut s = format!(
        "Frame without shape features (no prepass, no pass): {:.2} ms at {size}²; with the depth + normal prepass the pass needs: {:.2} ms ({:.2} ×).\n\n",
        r.base_ms,
        r.prepass_ms,
        r.prepass_ms / r.base_ms
    );
    s += "| radius | window | frame ms | × baseline | pass alone ms |";
    for name in &r.shapes {
        s += &format!(" {name} max / RMS |");
    }
    s += &format!(
        "\n| ---: | ---: | ---: | ---: | ---: |{}\n",
        " ---: |".repeat(r.shapes.len())
    );
    for row in &r.rows {
        let side = 2 * row.radius + 1;
        s += &format!(
            "| {} | {side}×{side} | {:.2} | {:.2} | {:.2} |",
            row.radius,
            row.frame_ms,
            row.frame_ms / r.base_ms,
            row.frame_ms - r.prepass_ms
        );
        for (max, rms) in &row.errors {
            s += &format!(" {:.2} % / {:.2} % |", max * 100.0, rms * 100.0);
        }
        s += "\n";
    }
    s
}

/// Max error against the frame time the prepass + pass add, one series per shape.
pub fn figure(r: &Report) -> String {
    let series: Vec<plot::Series> = r
        .shapes
        .iter()
        .enumerate()
        .map(|(k, name)| plot::Series {
            name: (*name).into(),
            color: plot::PALETTE[k % plot::PALETTE.len()],
            points: r
                .rows
                .iter()
                .map(|row| {
                    (
                        (row.frame_ms - r.base_ms).max(1e-3),
                        row.errors[k].0.max(1e-6),
                        format!("r{}", row.radius),
                    )
                })
                .collect(),
        })
        .collect();
    plot::log_log(
        &series,
        &format!(
            "frame time added by the prepass + curvature pass ({}²)",
            r.size
        ),
        "ms",
        "max |κ error| / |κ| (plane: absolute)",
    )
}
