//! Part (a) of the error-against-run-time report: the GPU's f32 shading against the f64
//! reference across a parameter sweep that includes the extreme cases, with the shader's cost.
//!
//! BADFs of 1, 2, 4, 8 and 16 layers are drawn from an edge-biased generator (a fixed seed):
//! angles at 0, π/2, π, 1e-7 from either end or anywhere; ties f = τ (γ = ∞) and f = c; cut-off
//! widths of 1e-7; lights along, against and across the view; every shading type and blend;
//! colours with 0, 1 or any channel and alpha. Each is rendered on a sheet of swatches and every
//! interior pixel (normals to 14° from grazing) is compared with the reference (as the GPU
//! tests do): the error is the largest |GPU − f64| over pixels where the reference is smooth,
//! in 1/255; "outside" counts pixels (smooth or not) out of the reference's range ± 2/255.
//! Cost: the median frame of one `cost_size`² swatch of the first BADF of each size, less the
//! frame of a BADF with no layers, in the same run. Named extreme cases get a table of their
//! own. Shape features are part (c) (they need the curvature pass) and the `gpu_sweep` test.

use core::f64::consts::PI;

use bevy::math::DVec3;
use bevy_badf::headless::{Headless, SwatchSheet, compare_sheet};
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;

use super::plot;
use bevy_badf::headless::random::EdgeBiased;

/// What to measure.
pub struct Options {
    /// Swatch side on the error sheets, pixels.
    pub cell: u32,
    /// BADFs per layer count.
    pub per_size: usize,
    /// Side of the swatch the cost is timed on, pixels.
    pub cost_size: u32,
    /// Timed frames per variant.
    pub frames: u32,
}

/// Error and cost of one layer count.
pub struct SizeRow {
    /// Layers per BADF.
    pub layers: usize,
    /// Pixels compared.
    pub pixels: usize,
    /// Largest error over smooth pixels, 1/255.
    pub max_err: f64,
    /// Pixels out of the reference's range ± 2/255.
    pub outside: usize,
    /// Median frame, ms.
    pub frame_ms: f64,
    /// `frame_ms` less the no-layer frame, ms.
    pub shader_ms: f64,
}

/// Error on one named extreme case.
pub struct CaseRow {
    /// What it is.
    pub name: &'static str,
    /// Pixels compared.
    pub pixels: usize,
    /// Largest error over smooth pixels, 1/255.
    pub max_err: f64,
    /// Pixels out of the reference's range ± 2/255.
    pub outside: usize,
}

/// The measurements.
pub struct Report {
    /// The options used.
    pub cost_size: u32,
    /// The no-layer frame, ms.
    pub empty_ms: f64,
    /// Per layer count.
    pub sizes: Vec<SizeRow>,
    /// Per extreme case.
    pub cases: Vec<CaseRow>,
}

/// The named extreme cases, one layer each over grey.
fn cases() -> Vec<(&'static str, Badf)> {
    let one = |shading, light: DVec3, t: f64, f: f64, c: f64, blend| Badf {
        background: Rgba::new(0.5, 0.5, 0.5, 1.0),
        layers: vec![Layer {
            light,
            shading,
            profile: Profile::new(t, f, c).expect("valid"),
            color: Rgba::new(0.9, 0.6, 0.2, 1.0),
            blend,
            shape: None,
            scene: Default::default(),
            color_source: Default::default(),
            warp: None,
            textures: Default::default(),
        }],
    };
    let d = f64::to_radians;
    let l = DVec3::new(0.3, 0.4, 1.0);
    use Blend::*;
    use ShadingType::*;
    vec![
        (
            "cartoon step τ = f = c = 60°",
            one(Diffuse, l, d(60.0), d(60.0), d(60.0), Alpha),
        ),
        (
            "f = τ (γ = ∞), c = 90°",
            one(Diffuse, l, d(20.0), d(20.0), d(90.0), Add),
        ),
        (
            "cut-off width 1e-7 rad",
            one(Diffuse, l, d(45.0), d(45.0), d(45.0) + 1e-7, Add),
        ),
        (
            "f = c = π (the 0/0 limit)",
            one(Diffuse, l, 0.0, PI, PI, Add),
        ),
        ("fill τ = π", one(Diffuse, l, PI, PI, PI, Multiply)),
        (
            "Lambert, light along the view",
            one(Diffuse, DVec3::Z, 0.0, d(90.0), d(90.0), Add),
        ),
        (
            "Lambert, light from behind",
            one(Diffuse, -DVec3::Z, 0.0, d(90.0), d(90.0), Subtract),
        ),
        ("Phong, c = 1e-7 rad", one(Specular, l, 0.0, 0.0, 1e-7, Add)),
        ("specular f = c = π", one(Specular, l, 0.0, PI, PI, Alpha)),
        (
            "screen rim at the silhouette",
            one(Screen, -DVec3::Z, d(95.0), d(100.0), d(105.0), Alpha),
        ),
        (
            "widths 1e-7 near π",
            one(Diffuse, l, PI - 2e-7, PI - 1e-7, PI, Add),
        ),
        (
            "16 layers of the same step",
            Badf {
                background: Rgba::BLACK,
                layers: vec![
                    Layer {
                        light: l,
                        shading: Diffuse,
                        profile: Profile::cartoon(d(50.0)).expect("valid"),
                        color: Rgba::new(0.06, 0.05, 0.04, 1.0),
                        blend: Add,
                        shape: None,
                        scene: Default::default(),
                        color_source: Default::default(),
                        warp: None,
                        textures: Default::default(),
                    };
                    MAX_LAYERS
                ],
            },
        ),
    ]
}

/// Renders `badfs` on one sheet and compares every swatch with the reference.
fn errors(badfs: &[Badf], cell: u32) -> Result<Vec<(usize, f64, usize)>, String> {
    let sheet = SwatchSheet::for_count(badfs.len(), cell);
    let mut app = Headless::quiet();
    let scene = sheet.spawn(
        app.world_mut(),
        badfs
            .iter()
            .map(|b| BadfMaterial::new(b.clone()).map_err(|e| e.to_string()))
            .collect::<Result<_, _>>()?,
    );
    let image = app.capture(&scene.target).map_err(|e| e.to_string())?;
    (0..badfs.len())
        .map(|k| {
            let cmp = compare_sheet(&image, &sheet, 0.97, 6e-3, 2.0 / 255.0, |i| {
                (i as usize == k).then(|| (badfs[k].clone(), EvalContext::default()))
            })
            .map_err(|e| e.to_string())?;
            Ok((cmp.pixels, cmp.max_err, cmp.outside))
        })
        .collect()
}

/// The median frame of one `size`² swatch of `badf`, ms.
fn frame_ms(badf: &Badf, size: u32, frames: u32) -> Result<f64, String> {
    let mut app = Headless::quiet();
    SwatchSheet::single(size).spawn(
        app.world_mut(),
        vec![BadfMaterial::new(badf.clone()).map_err(|e| e.to_string())?],
    );
    app.median_frame_ms(frames).map_err(|e| e.to_string())
}

/// The sweep, the cases and the costs, in one run.
pub fn run(opts: &Options) -> Result<Report, String> {
    let mut rng = EdgeBiased::new(0x9E37_79B9_7F4A_7C15);
    let empty_ms = frame_ms(&Badf::default(), opts.cost_size, opts.frames)?;
    let mut sizes = Vec::new();
    for layers in [1, 2, 4, 8, 16] {
        let badfs: Vec<Badf> = (0..opts.per_size).map(|_| rng.badf(layers)).collect();
        let per = errors(&badfs, opts.cell)?;
        let ms = frame_ms(&badfs[0], opts.cost_size, opts.frames)?;
        sizes.push(SizeRow {
            layers,
            pixels: per.iter().map(|p| p.0).sum(),
            max_err: per.iter().map(|p| p.1).fold(0.0, f64::max),
            outside: per.iter().map(|p| p.2).sum(),
            frame_ms: ms,
            shader_ms: ms - empty_ms,
        });
    }
    let named = cases();
    let badfs: Vec<Badf> = named.iter().map(|(_, b)| b.clone()).collect();
    let cases = named
        .iter()
        .zip(errors(&badfs, opts.cell)?)
        .map(|((name, _), (pixels, max_err, outside))| CaseRow {
            name,
            pixels,
            max_err,
            outside,
        })
        .collect();
    Ok(Report {
        cost_size: opts.cost_size,
        empty_ms,
        sizes,
        cases,
    })
}

/// The two markdown tables.
pub fn table(r: &Report) -> String {
    let mut s = format!(
        "| layers | pixels | max error (1/255) | outside ± 2/255 | frame ms ({0}²) | shader ms (frame − no-layer frame, {1:.2} ms) |\n| ---: | ---: | ---: | ---: | ---: | ---: |\n",
        r.cost_size, r.empty_ms
    );
    for row in &r.sizes {
        s += &format!(
            "| {} | {} | {:.3} | {} | {:.2} | {:.2} |\n",
            row.layers, row.pixels, row.max_err, row.outside, row.frame_ms, row.shader_ms
        );
    }
    s += "\n| extreme case | pixels | max error (1/255) | outside ± 2/255 |\n| --- | ---: | ---: | ---: |\n";
    for c in &r.cases {
        s += &format!(
            "| {} | {} | {:.3} | {} |\n",
            c.name, c.pixels, c.max_err, c.outside
        );
    }
    s
}

/// Max error against the shader's cost, one point per layer count.
pub fn figure(r: &Report) -> String {
    plot::log_log(
        &[plot::Series {
            name: "edge-biased sweep".into(),
            color: plot::PALETTE[0],
            points: r
                .sizes
                .iter()
                .map(|row| {
                    (
                        row.shader_ms.max(1e-3),
                        row.max_err.max(1e-3),
                        format!("{} layers", row.layers),
                    )
                })
                .collect(),
        }],
        &format!("shader cost per frame ({0}² swatch)", r.cost_size),
        "ms",
        "max |GPU − f64| (1/255, smooth pixels)",
    )
}
