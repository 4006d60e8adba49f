//! SVG plots of the benchmark: cost per particle-step against N, and error against wall
//! time with the Pareto front, one per problem.

use super::pareto::Problem;
use super::throughput::ThroughputRow;
use plotters::prelude::*;
use std::path::Path;

type PlotResult = Result<(), Box<dyn std::error::Error>>;

fn range(v: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    v.filter(|x| x.is_finite() && *x > 0.0).fold((f64::MAX, f64::MIN), |a, x| (a.0.min(x), a.1.max(x)))
}

/// ns per particle-step against particles, one line per dimension × threads.
pub fn scaling(dir: &Path, rows: &[ThroughputRow]) -> PlotResult {
    if rows.is_empty() {
        return Ok(());
    }
    let path = dir.join("scaling.svg");
    let root = SVGBackend::new(&path, (720, 480)).into_drawing_area();
    root.fill(&WHITE)?;
    let (nmin, nmax) = range(rows.iter().map(|r| r.particles as f64));
    let (tmin, tmax) = range(rows.iter().map(|r| r.ns_per_particle_step));
    let mut chart = ChartBuilder::on(&root)
        .caption("Dam break: cost per particle-step", ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d((nmin / 1.5..nmax * 1.5).log_scale(), (tmin / 1.5..tmax * 1.5).log_scale())?;
    chart.configure_mesh().x_desc("fluid particles").y_desc("ns per particle-step").draw()?;
    let mut keys: Vec<(String, String, usize)> =
        rows.iter().map(|r| (r.dim.clone(), r.precision.clone(), r.threads)).collect();
    keys.sort();
    keys.dedup();
    for (k, (dim, precision, threads)) in keys.iter().enumerate() {
        let color = Palette99::pick(k).to_rgba();
        let data: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| &r.dim == dim && &r.precision == precision && r.threads == *threads)
            .map(|r| (r.particles as f64, r.ns_per_particle_step))
            .collect();
        chart
            .draw_series(LineSeries::new(data.clone(), color.stroke_width(2)))?
            .label(format!("{dim} {precision}, {threads} thread(s)"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        chart.draw_series(data.iter().map(|&(x, y)| Circle::new((x, y), 4, color.filled())))?;
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    root.present()?;
    Ok(())
}

/// Error against wall seconds for one problem: one line per configuration (through its
/// resolutions), the Pareto front in black.
pub fn pareto(dir: &Path, p: &Problem) -> PlotResult {
    let pts: Vec<_> = p.points.iter().filter(|q| q.error.is_finite() && q.error > 0.0 && q.wall_s > 0.0).collect();
    if pts.is_empty() {
        return Ok(());
    }
    let path = dir.join(format!("pareto_{}.svg", p.name.replace('/', "_")));
    let root = SVGBackend::new(&path, (820, 540)).into_drawing_area();
    root.fill(&WHITE)?;
    let (tmin, tmax) = range(pts.iter().map(|q| q.wall_s));
    let (emin, emax) = range(pts.iter().map(|q| q.error));
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("{}: error against run time", p.name), ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d((tmin / 1.5..tmax * 1.5).log_scale(), (emin / 2.0..emax * 2.0).log_scale())?;
    chart.configure_mesh().x_desc("wall seconds (1 thread)").y_desc(p.error_label.as_str()).draw()?;
    let mut configs: Vec<&str> = pts.iter().map(|q| q.config.as_str()).collect();
    configs.sort();
    configs.dedup();
    for (k, c) in configs.iter().enumerate() {
        let color = Palette99::pick(k).to_rgba();
        let mut data: Vec<(f64, f64, usize)> =
            pts.iter().filter(|q| q.config == *c).map(|q| (q.wall_s, q.error, q.resolution)).collect();
        data.sort_by_key(|d| d.2);
        chart
            .draw_series(LineSeries::new(data.iter().map(|d| (d.0, d.1)), color.stroke_width(1)))?
            .label(c.to_string())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        chart.draw_series(data.iter().map(|d| Circle::new((d.0, d.1), 3, color.filled())))?;
    }
    let mut front: Vec<(f64, f64)> = pts.iter().filter(|q| q.pareto).map(|q| (q.wall_s, q.error)).collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    chart
        .draw_series(LineSeries::new(front.clone(), BLACK.stroke_width(2)))?
        .label("Pareto front")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
    chart.draw_series(front.iter().map(|&(x, y)| Circle::new((x, y), 5, BLACK.stroke_width(2))))?;
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}
