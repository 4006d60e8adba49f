//! One log–log SVG plot per study (plotters' SVG backend: no font libraries needed).

use super::StudyResult;
use plotters::prelude::*;
use std::path::Path;

/// File stem of a study's plot: the id with `/` replaced.
pub fn file_stem(id: &str) -> String {
    id.replace('/', "_")
}

/// Error against resolution on log–log axes, one line per series, each asserted series with
/// its expected order drawn as a thin slope through its first point.
pub fn study_plot(dir: &Path, r: &StudyResult) -> Result<(), Box<dyn std::error::Error>> {
    let path = dir.join(format!("{}.svg", file_stem(&r.id)));
    let root = SVGBackend::new(&path, (720, 480)).into_drawing_area();
    root.fill(&WHITE)?;
    let pts: Vec<(f64, f64)> = r
        .series
        .iter()
        .flat_map(|s| s.resolutions.iter().copied().zip(s.errors.iter().copied()))
        .filter(|(n, e)| *n > 0.0 && *e > 0.0 && e.is_finite())
        .collect();
    if pts.is_empty() {
        return Ok(());
    }
    let (nmin, nmax) = pts.iter().fold((f64::MAX, f64::MIN), |a, p| (a.0.min(p.0), a.1.max(p.0)));
    let (emin, emax) = pts.iter().fold((f64::MAX, f64::MIN), |a, p| (a.0.min(p.1), a.1.max(p.1)));
    let mut chart = ChartBuilder::on(&root)
        .caption(&r.id, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d((nmin / 1.3..nmax * 1.3).log_scale(), (emin / 3.0..emax * 3.0).log_scale())?;
    chart.configure_mesh().x_desc(&r.resolution_label).y_desc(&r.error_label).draw()?;
    for (k, s) in r.series.iter().enumerate() {
        let color = Palette99::pick(k).to_rgba();
        let data: Vec<(f64, f64)> = s
            .resolutions
            .iter()
            .copied()
            .zip(s.errors.iter().copied())
            .filter(|(n, e)| *n > 0.0 && *e > 0.0 && e.is_finite())
            .collect();
        let label = match s.observed_order {
            Some(p) => format!("{} (order {p:.2})", s.label),
            None => s.label.clone(),
        };
        chart
            .draw_series(LineSeries::new(data.clone(), color.stroke_width(2)))?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        chart.draw_series(data.iter().map(|&(x, y)| Circle::new((x, y), 4, color.filled())))?;
        // The expected order as a slope through the series' first point, in its colour, thin.
        if let (Some(p), Some(&(n0, e0)), Some(&(n1, _))) = (s.expected_order, data.first(), data.last()) {
            let slope = vec![(n0, e0), (n1, e0 * (n1 / n0).powf(-p))];
            chart
                .draw_series(LineSeries::new(slope, color.mix(0.5).stroke_width(1)))?
                .label(format!("expected order {p}"))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.mix(0.5).stroke_width(1)));
        }
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    root.present()?;
    Ok(())
}

/// One line of an [`xy_plot`].
#[derive(Clone, Debug)]
pub struct Line {
    /// Legend entry.
    pub label: String,
    /// Points `(x, y)`; non-finite points (and non-positive ones on a log axis) are skipped.
    pub points: Vec<(f64, f64)>,
    /// Draw a marker at every point.
    pub markers: bool,
}

/// A general line plot (used by `cargo xtask stress` for histories and sweeps): linear or
/// logarithmic axes, one colour per line, legend.
pub fn xy_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    lines: &[Line],
    log_x: bool,
    log_y: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    let keep = |&(x, y): &(f64, f64)| x.is_finite() && y.is_finite() && (!log_x || x > 0.0) && (!log_y || y > 0.0);
    let data: Vec<Vec<(f64, f64)>> = lines.iter().map(|l| l.points.iter().copied().filter(keep).collect()).collect();
    let all: Vec<(f64, f64)> = data.iter().flatten().copied().collect();
    if all.is_empty() {
        return Ok(());
    }
    let (xmin, xmax) = all.iter().fold((f64::MAX, f64::MIN), |a, p| (a.0.min(p.0), a.1.max(p.0)));
    let (ymin, ymax) = all.iter().fold((f64::MAX, f64::MIN), |a, p| (a.0.min(p.1), a.1.max(p.1)));
    let pad = |lo: f64, hi: f64, log: bool| -> (f64, f64) {
        if log {
            (lo / 1.5, hi * 1.5)
        } else {
            let d = if hi > lo { 0.05 * (hi - lo) } else { 0.5 * lo.abs().max(1e-300) };
            (lo - d, hi + d)
        }
    };
    let (x0, x1) = pad(xmin, xmax, log_x);
    let (y0, y1) = pad(ymin, ymax, log_y);
    let root = SVGBackend::new(path, (720, 480)).into_drawing_area();
    root.fill(&WHITE)?;
    macro_rules! draw {
        ($xs:expr, $ys:expr) => {{
            let mut chart = ChartBuilder::on(&root)
                .caption(title, ("sans-serif", 20))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(80)
                .build_cartesian_2d($xs, $ys)?;
            chart.configure_mesh().x_desc(x_label).y_desc(y_label).draw()?;
            for (k, (l, pts)) in lines.iter().zip(&data).enumerate() {
                let color = Palette99::pick(k).to_rgba();
                chart
                    .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))?
                    .label(l.label.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
                if l.markers {
                    chart.draw_series(pts.iter().map(|&(x, y)| Circle::new((x, y), 3, color.filled())))?;
                }
            }
            chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
        }};
    }
    match (log_x, log_y) {
        (false, false) => draw!(x0..x1, y0..y1),
        (true, false) => draw!((x0..x1).log_scale(), y0..y1),
        (false, true) => draw!(x0..x1, (y0..y1).log_scale()),
        (true, true) => draw!((x0..x1).log_scale(), (y0..y1).log_scale()),
    }
    root.present()?;
    Ok(())
}
