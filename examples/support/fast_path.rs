//! Part (d) of the error-against-run-time report: the prepared f32 path against the exact f64
//! path, on the CPU.

use std::hint::black_box;
use std::time::Instant;

use bevy::math::{DVec3, Quat};
use bevy_badf::material::{BadfUniform, eval_prepared, prepare};
use bevy_badf::model::*;

use super::plot;
use bevy_badf::headless::random::EdgeBiased;

/// Part (d): the one fast path the code offers, the f32 *prepared* evaluation (β, γ, widths and
/// light directions computed once per material by `material::prepare`, then f32 arithmetic: what
/// the shader runs, mirrored on the CPU as `material::eval_prepared`) against the exact path, the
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

/// Error and speed of the prepared f32 path against the f64 path, over the same edge-biased
/// BADFs as the GPU sweep and random normals and view directions.
pub fn cpu_paths(materials: usize, samples: usize) -> Vec<FastPathRow> {
    let mut rng = EdgeBiased::new(0xD1B5_4A32_D192_ED03);
    let ctx = EvalContext::default();
    [1, 4, 16]
        .into_iter()
        .map(|layers| {
            let badfs: Vec<Badf> = (0..materials).map(|_| rng.badf(layers)).collect();
            let points: Vec<(DVec3, DVec3)> = (0..samples)
                .map(|_| (rng.unit_vector(), rng.unit_vector()))
                .collect();
            // `prepare` is timed as the best of 10 rounds over the materials (one round is
            // short enough for a cold cache to dominate).
            let mut prepared: Vec<BadfUniform> = Vec::new();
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
pub fn table(rows: &[FastPathRow]) -> String {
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
pub fn figure(rows: &[FastPathRow]) -> String {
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
