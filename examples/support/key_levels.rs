//! Part (b) of the error-against-run-time report: the biharmonic key weights per sphere level.
//! Keys: 8 generic directions (the documented maximum). Error: the largest and RMS |w − w_finest|
//! of the raw weights over a 96 × 48 longitude/latitude grid, against the finest level
//! computed. Times: assembling + factoring M, and the K solves, in milliseconds, best of 3.

use bevy::math::DVec3;
use bevy_badf::keys::KeyWeights;

use super::plot;

fn dir(lon_deg: f64, lat_deg: f64) -> DVec3 {
    let (lon, lat) = (lon_deg.to_radians(), lat_deg.to_radians());
    DVec3::new(lat.cos() * lon.sin(), lat.sin(), lat.cos() * lon.cos())
}

/// One sphere level's cost and error.
pub struct Row {
    /// Subdivision level.
    pub level: u32,
    /// Sphere vertices.
    pub vertices: usize,
    /// Assembling + factoring, ms.
    pub factor_ms: f64,
    /// The 8 solves, ms.
    pub solve_ms: f64,
    /// Largest weight error against the finest level.
    pub max_err: f64,
    /// RMS weight error.
    pub rms_err: f64,
}

/// Levels 1 ..= `max_level`, the last being the reference (error 0).
pub fn measure(max_level: u32) -> Result<Vec<Row>, String> {
    let keys = [
        dir(10.0, 20.0),
        dir(-100.0, 5.0),
        dir(150.0, -40.0),
        dir(60.0, 70.0),
        dir(-30.0, -60.0),
        dir(100.0, -10.0),
        dir(-150.0, 45.0),
        dir(40.0, -35.0),
    ];
    let probes: Vec<DVec3> = (0..48)
        .flat_map(|j| (0..96).map(move |i| (i, j)))
        .map(|(i, j)| {
            dir(
                -180.0 + (i as f64 + 0.5) * 3.75,
                90.0 - (j as f64 + 0.5) * 3.75,
            )
        })
        .collect();
    let solve = |level: u32| -> Result<(KeyWeights, f64, f64), String> {
        let mut best: Option<(KeyWeights, f64, f64)> = None;
        for _ in 0..if level >= 7 { 1 } else { 3 } {
            let w = KeyWeights::new(&keys, level).map_err(|e| e.to_string())?;
            let (f, s) = (w.raw().factor_seconds * 1e3, w.raw().solve_seconds * 1e3);
            if best.as_ref().is_none_or(|b| f + s < b.1 + b.2) {
                best = Some((w, f, s));
            }
        }
        Ok(best.expect("at least one run"))
    };
    let (finest, ff, fs) = solve(max_level)?;
    let reference: Vec<Vec<f64>> = probes.iter().map(|d| finest.eval_raw(*d)).collect();
    let mut rows = Vec::new();
    for level in 1..max_level {
        let (w, factor_ms, solve_ms) = solve(level)?;
        let (mut max_err, mut sum2, mut n) = (0.0f64, 0.0, 0usize);
        for (d, r) in probes.iter().zip(&reference) {
            for (a, b) in w.eval_raw(*d).iter().zip(r) {
                max_err = max_err.max((a - b).abs());
                sum2 += (a - b) * (a - b);
                n += 1;
            }
        }
        rows.push(Row {
            level,
            vertices: w.sphere().vertices.len(),
            factor_ms,
            solve_ms,
            max_err,
            rms_err: (sum2 / n as f64).sqrt(),
        });
    }
    rows.push(Row {
        level: max_level,
        vertices: finest.sphere().vertices.len(),
        factor_ms: ff,
        solve_ms: fs,
        max_err: 0.0,
        rms_err: 0.0,
    });
    Ok(rows)
}

/// The markdown table.
pub fn table(rows: &[Row]) -> String {
    let mut s = String::from(
        "| level | vertices | factor (ms) | solve, 8 keys (ms) | max error | RMS error |\n| ---: | ---: | ---: | ---: | ---: | ---: |\n",
    );
    for r in rows {
        s += &format!(
            "| {} | {} | {:.1} | {:.2} | {:.2e} | {:.2e} |\n",
            r.level, r.vertices, r.factor_ms, r.solve_ms, r.max_err, r.rms_err
        );
    }
    s
}

/// A log–log plot of max error against factor + solve time, one labelled point per level (the
/// reference level left out).
pub fn figure(rows: &[Row]) -> String {
    plot::log_log(
        &[plot::Series {
            name: "8 keys".into(),
            color: plot::PALETTE[0],
            points: rows[..rows.len().saturating_sub(1)]
                .iter()
                .map(|r| {
                    (
                        r.factor_ms + r.solve_ms,
                        r.max_err,
                        format!("level {}", r.level),
                    )
                })
                .collect(),
        }],
        "factor + solve time (8 keys)",
        "ms",
        "max weight error vs finest level",
    )
}
