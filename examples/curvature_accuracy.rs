//! Error against run time of the curvature pass, per kernel radius: κ measured on analytic
//! shapes (see `bevy_badf::curvature` for the formula) and the frame time the pass (with the
//! normal prepass it needs) adds to a frame without it. Prints a markdown table and writes an
//! SVG plot.
//!
//! ```text
//! cargo run --release --example curvature_accuracy -- [--size 480] [--frames 30]
//!     [--svg docs/images/curvature-accuracy.svg] [--smoke]
//! ```
//!
//! `--smoke` (CI) measures radii 1 and 2 on a 96² view for two frames and writes no plot.
//!
//! Shapes (orthographic, the viewport is [−1, 1]², so r = ½ is a radius of half the viewport
//! height): a sphere of r = ½ (κ = 2) and of r = ¼ (κ = 4), a concave bowl of r = ½ (κ = −2),
//! a cylinder of r = ½ (κ = 1) and a plane (κ = 0). Errors are relative (absolute for the
//! plane), over the disc of 90 % of the shape's radius (the cylinder: |x|, |y| ≤ 0.8).
//! Times: wall time per frame (update + waiting for the GPU), median of `--frames` frames after
//! the pipelines are ready, for the r = ½ sphere at `--size`², against the same frame drawn by
//! a material without shape features (no prepass, no pass) and by that material with the depth
//! and normal prepasses forced on (so "pass alone" is the curvature pass's own cost), all in
//! the same run. On a software renderer (lavapipe) only the ratios mean anything.

#[path = "support/plot.rs"]
mod plot;

use std::time::Instant;

use bevy::core_pipeline::prepass::{DepthPrepass, NormalPrepass};
use bevy::prelude::*;
use bevy_badf::curvature::{CurvatureAov, CurvatureSettings, MAX_RADIUS};
use bevy_badf::headless::{Headless, SwatchSheet, target_image};
use bevy_badf::material::BadfMaterial;
use bevy_badf::meshes;
use bevy_badf::model::*;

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

struct Shape_ {
    name: &'static str,
    mesh: fn() -> Mesh,
    scale: f32,
    want: f64,
    /// Region: (disc radius, or half-width of a square when `square`), in viewport halves.
    region: f64,
    square: bool,
}

fn shapes() -> Vec<Shape_> {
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
    h.settle(4).map_err(|e| e.to_string())?;
    for _ in 0..3 {
        h.update();
        h.finish_gpu();
    }
    let mut times: Vec<f64> = (0..frames)
        .map(|_| {
            let start = Instant::now();
            h.update();
            h.finish_gpu();
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    Ok(times[times.len() / 2])
}

fn main() -> Result<(), String> {
    let mut size = 480;
    let mut frames = 30;
    let mut max_radius = MAX_RADIUS;
    let mut svg = Some("docs/images/curvature-accuracy.svg".to_string());
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut num = |name: &str| {
            it.next()
                .and_then(|v| v.parse::<u32>().ok())
                .filter(|v| *v >= 1)
                .ok_or(format!("{name} needs a positive whole number"))
        };
        match a.as_str() {
            "--size" => size = num("--size")?.clamp(64, 4096),
            "--frames" => frames = num("--frames")?,
            "--svg" => svg = it.next(),
            "--no-svg" => svg = None,
            "--smoke" => {
                (size, frames, max_radius) = (96, 2, 2);
                svg = None;
            }
            other => return Err(format!("unknown argument `{other}`")),
        }
    }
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
    println!("frame without shape features (no prepass, no pass): {base_ms:.2} ms at {size}²");
    println!(
        "the same with the depth + normal prepass the pass needs: {prepass_ms:.2} ms ({:.2} ×)\n",
        prepass_ms / base_ms
    );
    print!("| radius | window | frame ms | × baseline | pass alone ms |");
    for s in &shapes {
        print!(" {} max / RMS |", s.name);
    }
    println!();
    println!(
        "| ---: | ---: | ---: | ---: |{}",
        " ---: |".repeat(shapes.len())
    );
    let mut series: Vec<plot::Series> = shapes
        .iter()
        .zip(["steelblue", "darkorange", "seagreen", "crimson", "gray"])
        .map(|(s, color)| plot::Series {
            name: s.name.into(),
            color,
            points: vec![],
        })
        .collect();
    for radius in 1..=max_radius {
        let (mut h, camera) = app(size, meshes::sphere(512, 256), 1.0, shaped());
        h.world_mut().entity_mut(camera).insert(CurvatureSettings {
            radius,
            ..default()
        });
        let ms = frame_ms(&mut h, frames)?;
        drop(h);
        let side = 2 * radius + 1;
        print!(
            "| {radius} | {side}×{side} | {ms:.2} | {:.2} | {:.2} |",
            ms / base_ms,
            ms - prepass_ms
        );
        for (s, ser) in shapes.iter().zip(&mut series) {
            let (max, rms) = measure(size, s, radius)?;
            print!(" {:.2} % / {:.2} % |", max * 100.0, rms * 100.0);
            ser.points.push((
                (ms - base_ms).max(1e-3),
                max.max(1e-6),
                format!("r{radius}"),
            ));
        }
        println!();
    }
    if let Some(path) = svg {
        let figure = plot::log_log(
            &series,
            &format!("frame time added by the prepass + curvature pass ({size}², lavapipe)"),
            "ms",
            "max |κ error| / |κ| (plane: absolute)",
        );
        std::fs::write(&path, figure).map_err(|e| format!("{path}: {e}"))?;
        println!("\nwrote {path}");
    }
    Ok(())
}
