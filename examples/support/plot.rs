//! A small SVG log–log plot shared by the examples that write error-against-cost figures.

use std::fmt::Write as _;

/// One series: a name (legend), a colour and its labelled points (x, y, label), x and y > 0.
pub struct Series {
    pub name: String,
    pub color: &'static str,
    pub points: Vec<(f64, f64, String)>,
}

/// A log–log plot of the series, decades marked on both axes.
pub fn log_log(series: &[Series], x_label: &str, x_unit: &str, y_label: &str) -> String {
    let (w, h, m) = (600.0, 380.0, 64.0);
    let all: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| {
            s.points
                .iter()
                .map(|p| (p.0.max(1e-12).log10(), p.1.max(1e-12).log10()))
        })
        .collect();
    let fold = |f: fn(&(f64, f64)) -> f64, init: f64, g: fn(f64, f64) -> f64| {
        all.iter().map(f).fold(init, g)
    };
    let (x0, x1) = (
        fold(|p| p.0, f64::MAX, f64::min).floor(),
        fold(|p| p.0, f64::MIN, f64::max).ceil(),
    );
    let (y0, y1) = (
        fold(|p| p.1, f64::MAX, f64::min).floor(),
        fold(|p| p.1, f64::MIN, f64::max).ceil(),
    );
    let px = |x: f64| m + (x - x0) / (x1 - x0).max(1e-9) * (w - 2.0 * m);
    let py = |y: f64| h - m - (y - y0) / (y1 - y0).max(1e-9) * (h - 2.0 * m);
    let mut s = String::new();
    writeln!(s, r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">"#).unwrap();
    writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#).unwrap();
    let (b, r) = (h - m, w - m);
    writeln!(
        s,
        r#"<line x1="{m}" y1="{b}" x2="{r}" y2="{b}" stroke="black"/>"#
    )
    .unwrap();
    writeln!(
        s,
        r#"<line x1="{m}" y1="{m}" x2="{m}" y2="{b}" stroke="black"/>"#
    )
    .unwrap();
    for e in x0 as i32..=x1 as i32 {
        let x = px(e as f64);
        writeln!(
            s,
            r#"<text x="{x}" y="{}" text-anchor="middle">1e{e} {x_unit}</text>"#,
            b + 18.0
        )
        .unwrap();
    }
    for e in y0 as i32..=y1 as i32 {
        let y = py(e as f64);
        writeln!(
            s,
            r#"<text x="{}" y="{y}" text-anchor="end">1e{e}</text>"#,
            m - 6.0
        )
        .unwrap();
    }
    writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">{x_label}</text>"#,
        w / 2.0,
        h - 12.0
    )
    .unwrap();
    writeln!(s, r#"<text x="14" y="{}" transform="rotate(-90 14 {})" text-anchor="middle">{y_label}</text>"#, h / 2.0, h / 2.0).unwrap();
    for (k, ser) in series.iter().enumerate() {
        let pts: Vec<(f64, f64)> = ser
            .points
            .iter()
            .map(|p| (px(p.0.max(1e-12).log10()), py(p.1.max(1e-12).log10())))
            .collect();
        let line: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
        let c = ser.color;
        writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{c}" stroke-width="2"/>"#,
            line.join(" ")
        )
        .unwrap();
        for ((x, y), p) in pts.iter().zip(&ser.points) {
            writeln!(s, r#"<circle cx="{x:.1}" cy="{y:.1}" r="4" fill="{c}"/><text x="{:.1}" y="{:.1}" font-size="10">{}</text>"#, x + 6.0, y - 6.0, p.2).unwrap();
        }
        if series.len() > 1 {
            let ly = m + 16.0 * k as f64;
            writeln!(s, r#"<rect x="{}" y="{}" width="10" height="10" fill="{c}"/><text x="{}" y="{}">{}</text>"#, r - 150.0, ly - 9.0, r - 136.0, ly, ser.name).unwrap();
        }
    }
    s.push_str("</svg>\n");
    s
}
