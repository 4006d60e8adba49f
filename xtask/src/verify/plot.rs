//! One log–log SVG plot per study (plotters' SVG backend: no font libraries needed).

use super::StudyResult;
use plotters::prelude::*;
use std::path::Path;

/// File stem of a study's plot: the id with `/` replaced.
pub fn file_stem(id: &str) -> String {
    id.replace('/', "_")
}

/// Error against resolution on log–log axes, one line per series.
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
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    root.present()?;
    Ok(())
}
