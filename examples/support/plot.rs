//! The log–log error-against-cost figures of the reports, drawn with plotters (SVG).

use plotters::prelude::*;

/// One series: a name (legend), a colour and its labelled points (x, y, label), x and y > 0
/// (smaller values are drawn at the axis floor, 1e-12).
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// Line and marker colour.
    pub color: RGBColor,
    /// (x, y, label) per point.
    pub points: Vec<(f64, f64, String)>,
}

/// Distinct colours for up to six series.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(70, 130, 180),
    RGBColor(255, 140, 0),
    RGBColor(46, 139, 87),
    RGBColor(220, 20, 60),
    RGBColor(128, 128, 128),
    RGBColor(106, 90, 205),
];

/// The range of `values` widened to whole decades.
fn decades(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values.fold((f64::MAX, f64::MIN), |(lo, hi), v| {
        let v = v.max(1e-12);
        (lo.min(v), hi.max(v))
    });
    let (lo, hi) = if lo > hi { (1.0, 10.0) } else { (lo, hi) };
    let lo = 10f64.powf(lo.log10().floor());
    let hi = 10f64.powf(hi.log10().ceil()).max(lo * 10.0);
    // At least two decades, so each axis has labelled decades at both ends.
    let lo = if hi / lo < 100.0 { lo / 10.0 } else { lo };
    lo..hi
}

/// A log–log plot of the series as an SVG document: x is a cost (`x_label`, in `x_unit`), y an
/// error.
pub fn log_log(series: &[Series], x_label: &str, x_unit: &str, y_label: &str) -> String {
    let mut svg = String::new();
    if let Err(e) = draw(&mut svg, series, x_label, x_unit, y_label) {
        panic!("drawing into a string cannot fail: {e}");
    }
    svg
}

fn draw<'a>(
    svg: &'a mut String,
    series: &[Series],
    x_label: &str,
    x_unit: &str,
    y_label: &str,
) -> Result<(), Box<dyn std::error::Error + 'a>> {
    let xs = decades(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let ys = decades(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
    let root = SVGBackend::with_string(svg, (680, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(xs.log_scale(), ys.log_scale())?;
    chart
        .configure_mesh()
        .x_desc(format!("{x_label} ({x_unit})"))
        .y_desc(y_label)
        .x_label_formatter(&|x| format!("{x:.0e}"))
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .draw()?;
    for s in series {
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .map(|p| (p.0.max(1e-12), p.1.max(1e-12)))
            .collect();
        let color = s.color;
        chart
            .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))?
            .label(s.name.clone())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 10, y + 5)], color.filled()));
        chart.draw_series(s.points.iter().zip(&pts).map(|(p, &at)| {
            EmptyElement::at(at)
                + Circle::new((0, 0), 4, color.filled())
                + Text::new(p.2.clone(), (6, -14), ("sans-serif", 11).into_font())
        }))?;
    }
    if series.len() > 1 {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()?;
    }
    root.present()?;
    Ok(())
}
