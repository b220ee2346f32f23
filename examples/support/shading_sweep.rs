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

use std::hint::black_box;
use std::time::Instant;

use bevy::math::{DVec3, Quat};
use bevy_badf::headless::{Headless, SwatchSheet, compare_sheet};
use bevy_badf::material::BadfMaterial;
use bevy_badf::model::*;

use super::plot;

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

/// A small deterministic generator (xorshift64*), so the sweep is the same every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pick(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn angle(&mut self) -> f64 {
        [
            0.0,
            PI,
            PI / 2.0,
            1e-7,
            PI - 1e-7,
            PI * self.unit(),
            PI * self.unit(),
        ][self.pick(7)]
    }
    fn channel(&mut self) -> f64 {
        [0.0, 1.0, self.unit(), self.unit()][self.pick(4)]
    }
    fn color(&mut self) -> Rgba {
        Rgba::new(
            self.channel(),
            self.channel(),
            self.channel(),
            self.channel(),
        )
    }
    fn light(&mut self) -> DVec3 {
        match self.pick(4) {
            0 => DVec3::Z,
            1 => -DVec3::Z,
            2 => DVec3::X,
            _ => loop {
                let v = DVec3::new(self.unit(), self.unit(), self.unit()) * 2.0 - 1.0;
                if v.length() > 0.05 {
                    break v;
                }
            },
        }
    }
    fn profile(&mut self) -> Profile {
        let mut v = [self.angle(), self.angle(), self.angle()];
        v.sort_by(f64::total_cmp);
        match self.pick(4) {
            0 => v[2] = v[1],
            1 => v[1] = v[0],
            2 => v[2] = (v[1] + 1e-7).min(PI),
            _ => {}
        }
        Profile::new(v[0], v[1], v[2]).expect("sorted angles are valid")
    }
    fn layer(&mut self) -> Layer {
        Layer {
            light: self.light(),
            shading: ShadingType::ALL[self.pick(3)],
            profile: self.profile(),
            color: self.color(),
            blend: Blend::ALL[self.pick(4)],
            shape: None,
        }
    }
    fn badf(&mut self, layers: usize) -> Badf {
        Badf {
            background: self.color(),
            layers: (0..layers).map(|_| self.layer()).collect(),
        }
    }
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
    Ok((0..badfs.len())
        .map(|k| {
            let cmp = compare_sheet(&image, &sheet, 0.97, 6e-3, 2.0 / 255.0, |i| {
                (i as usize == k).then(|| (badfs[k].clone(), EvalContext::default()))
            });
            (cmp.pixels, cmp.max_err, cmp.outside)
        })
        .collect())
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
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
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

/// Part (d): the one fast path the code offers, the f32 *prepared* evaluation (β, γ, widths and
/// light directions computed once per material by `model::prepare`, then f32 arithmetic: what
/// the shader runs, mirrored on the CPU as `model::eval_prepared`) against the exact path, the
/// f64 reference `Badf::eval` that derives everything per call.
pub struct FastPathRow {
    /// Layers per BADF.
    pub layers: usize,
    /// Samples compared ((n, v) pairs × BADFs).
    pub samples: usize,
    /// Largest error where the reference is smooth (varies < 1/255 within 1e-4 rad), 1/255.
    pub max_err: f64,
    /// Samples off by more than 1/255 (at hard steps, where 1 ulp of u moves the step).
    pub off: usize,
    /// The exact path, ns per evaluation.
    pub exact_ns: f64,
    /// The prepared f32 path, ns per evaluation.
    pub fast_ns: f64,
    /// `prepare`, ns per material.
    pub prepare_ns: f64,
}

fn unit_vector(rng: &mut Rng) -> DVec3 {
    loop {
        let v = DVec3::new(rng.unit(), rng.unit(), rng.unit()) * 2.0 - 1.0;
        if (0.05..=1.0).contains(&v.length()) {
            break v.normalize();
        }
    }
}

/// Error and speed of the prepared f32 path against the f64 path, over the same edge-biased
/// BADFs as the GPU sweep and random normals and view directions.
pub fn cpu_paths(materials: usize, samples: usize) -> Vec<FastPathRow> {
    let mut rng = Rng(0xD1B5_4A32_D192_ED03);
    let ctx = EvalContext::default();
    [1, 4, 16]
        .into_iter()
        .map(|layers| {
            let badfs: Vec<Badf> = (0..materials).map(|_| rng.badf(layers)).collect();
            let points: Vec<(DVec3, DVec3)> = (0..samples)
                .map(|_| (unit_vector(&mut rng), unit_vector(&mut rng)))
                .collect();
            // `prepare` is timed as the best of 10 rounds over the materials (one round is
            // short enough for a cold cache to dominate).
            let mut prepared: Vec<PreparedBadf> = Vec::new();
            let mut prepare_ns = f64::MAX;
            for _ in 0..10 {
                let start = Instant::now();
                prepared = badfs
                    .iter()
                    .map(|b| black_box(prepare(b, &ctx.frame)))
                    .collect();
                prepare_ns = prepare_ns.min(start.elapsed().as_secs_f64() * 1e9 / materials as f64);
            }
            let evals = (materials * samples) as f64;
            let start = Instant::now();
            for b in &badfs {
                for (n, v) in &points {
                    black_box(b.eval(*n, *v, &ctx));
                }
            }
            let exact_ns = start.elapsed().as_secs_f64() * 1e9 / evals;
            let start = Instant::now();
            for p in &prepared {
                for (n, v) in &points {
                    black_box(eval_prepared(p, n.as_vec3(), v.as_vec3(), Quat::IDENTITY));
                }
            }
            let fast_ns = start.elapsed().as_secs_f64() * 1e9 / evals;
            let (mut max_err, mut off) = (0.0f64, 0);
            for (b, p) in badfs.iter().zip(&prepared) {
                for (n, v) in &points {
                    let want = b.eval(*n, *v, &ctx);
                    let got = eval_prepared(p, n.as_vec3(), v.as_vec3(), Quat::IDENTITY);
                    let t = n.any_orthonormal_vector();
                    let smooth = [t, -t, n.cross(t), -n.cross(t)].iter().all(|d| {
                        let c = b.eval(*n + 1e-4 * *d, *v, &ctx);
                        (0..3).all(|k| (c[k] - want[k]).abs() < 1.0 / 255.0)
                    });
                    let err = (0..3)
                        .map(|k| (got[k] as f64 - want[k]).abs() * 255.0)
                        .fold(0.0, f64::max);
                    if smooth {
                        max_err = max_err.max(err);
                    }
                    off += usize::from(err > 1.0);
                }
            }
            FastPathRow {
                layers,
                samples: materials * samples,
                max_err,
                off,
                exact_ns,
                fast_ns,
                prepare_ns,
            }
        })
        .collect()
}

/// The markdown table of part (d).
pub fn fast_path_table(rows: &[FastPathRow]) -> String {
    let mut s = String::from(
        "| layers | samples | max error (1/255, smooth) | samples off > 1/255 | exact f64 ns/eval | prepared f32 ns/eval | speed-up | prepare ns/material |\n| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
    );
    for r in rows {
        s += &format!(
            "| {} | {} | {:.4} | {} | {:.0} | {:.0} | {:.2} × | {:.0} |\n",
            r.layers,
            r.samples,
            r.max_err,
            r.off,
            r.exact_ns,
            r.fast_ns,
            r.exact_ns / r.fast_ns,
            r.prepare_ns
        );
    }
    s
}

/// Error of the fast path against its time per evaluation, next to the exact path's time.
pub fn fast_path_figure(rows: &[FastPathRow]) -> String {
    plot::log_log(
        &[plot::Series {
            name: "prepared f32 vs f64".into(),
            color: plot::PALETTE[1],
            points: rows
                .iter()
                .map(|r| {
                    (
                        r.fast_ns,
                        r.max_err.max(1e-4),
                        format!("{} layers", r.layers),
                    )
                })
                .collect(),
        }],
        "CPU time per evaluation (prepared f32 path)",
        "ns",
        "max |f32 − f64| (1/255, smooth samples)",
    )
}
