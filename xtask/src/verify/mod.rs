//! The verification framework: studies, order fits, the report and the plots.

pub mod plot;

use serde::Serialize;
use std::path::PathBuf;
use std::time::Instant;

/// One convergence series: error against resolution.
#[derive(Clone, Debug, Serialize)]
pub struct Series {
    /// What the series is (e.g. "2D cubic spline, h/dx = 1.5").
    pub label: String,
    /// Resolution measure (particles per unit length, or particle count).
    pub resolutions: Vec<f64>,
    /// Error norm at each resolution.
    pub errors: Vec<f64>,
    /// Fitted order `p` in `error ∝ resolution^(−p)` (least squares on the log–log data).
    pub observed_order: Option<f64>,
    /// The order the scheme should show, if the series is asserted.
    pub expected_order: Option<f64>,
    /// Smallest observed order that passes.
    pub min_order: Option<f64>,
    /// Pass/fail of this series.
    pub pass: bool,
}

impl Series {
    /// A series asserted to converge at `expected` (passing from `min_order`).
    pub fn ordered(label: impl Into<String>, res: Vec<f64>, err: Vec<f64>, expected: f64, min_order: f64) -> Self {
        let mut s = Self::informational(label, res, err);
        s.expected_order = Some(expected);
        s.min_order = Some(min_order);
        s.pass = s.errors.iter().all(|e| e.is_finite()) && s.observed_order.is_some_and(|p| p >= min_order);
        s
    }
    /// A series that is reported, not asserted.
    pub fn informational(label: impl Into<String>, res: Vec<f64>, err: Vec<f64>) -> Self {
        let observed_order = fit_order(&res, &err);
        Self {
            label: label.into(),
            resolutions: res,
            errors: err,
            observed_order,
            expected_order: None,
            min_order: None,
            pass: true,
        }
    }
}

/// Least-squares slope of `log e` against `log n`, negated.
pub fn fit_order(n: &[f64], e: &[f64]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = n
        .iter()
        .zip(e)
        .filter(|(a, b)| **a > 0.0 && **b > 0.0 && b.is_finite())
        .map(|(a, b)| (a.ln(), b.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let k = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / k;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / k;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    (sxx > 0.0).then(|| -sxy / sxx)
}

/// The times where a sampled signal `(t, a)` changes sign, by linear interpolation between
/// the samples around each change (where an oscillation crosses zero it is nearly straight).
pub fn zero_crossings(samples: &[(f64, f64)]) -> Vec<f64> {
    samples
        .windows(2)
        .filter(|w| w[0].1 * w[1].1 < 0.0)
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * w[0].1 / (w[0].1 - w[1].1))
        .collect()
}

/// Where a binned radial profile, read from outside in, first reaches `level`: the outermost
/// bin `b` with a mean `≥ level`, interpolated linearly with bin `b + 1` (an empty bin counts
/// as 0), bin `b` centred at `(b + ½) bin`; `None` when no bin reaches it. The shock fronts of
/// `axisym/noh` and the Sedov studies.
pub fn outermost_crossing(means: &[Option<f64>], bin: f64, level: f64) -> Option<f64> {
    (0..means.len().saturating_sub(1)).rev().find_map(|b| {
        let d0 = means[b].filter(|&d| d >= level)?;
        let d1 = means[b + 1].unwrap_or(0.0);
        let (r0, r1) = ((b as f64 + 0.5) * bin, (b as f64 + 1.5) * bin);
        Some(if d0 != d1 { r0 + (r1 - r0) * (d0 - level) / (d0 - d1) } else { r0 })
    })
}

/// Steps `s` to `t_end` at its stable time step, re-evaluating at the start of every step and
/// setting each fluid particle's smoothing length from the density of that evaluation,
/// `h = h_of(m, ρ, x)` (the predictor–corrector re-evaluates there anyway, so this costs
/// nothing extra), then evaluates the final state. The implosions and blasts whose `h` must
/// follow a density that changes by orders of magnitude (`axisym/noh`, the Sedov studies).
pub fn run_with_smoothing<V, K, E, T, G, M>(
    s: &mut sph_core::Solver<V, K, E, T, G, M>,
    t_end: f64,
    h_of: impl Fn(f64, f64, V) -> f64,
) -> Result<(), String>
where
    V: sph_core::Vector,
    K: sph_core::kernel::PairKernel<V>,
    E: sph_core::eos::EquationOfState,
    T: sph_core::terms::PairTerm<V>,
    G: sph_core::GhostSource<V>,
    M: sph_core::material::Material<V>,
{
    let e = |e: sph_core::SphError| e.to_string();
    while s.time() < t_end * (1.0 - 1e-12) {
        s.evaluate().map_err(e)?;
        let dt = s.stable_dt().map_err(e)?.min(t_end - s.time());
        s.step(Some(dt)).map_err(e)?;
        let p = s.particles_mut();
        for k in 0..p.n_fluid() {
            p.h[k] = h_of(p.m[k], p.rho[k], p.x[k]);
        }
    }
    s.evaluate().map_err(e)
}

/// Least-squares slope of `ys` against `xs`.
pub fn line_slope(xs: &[f64], ys: &[f64]) -> f64 {
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    xs.iter().zip(ys).map(|(x, y)| (x - mx) * (y - my)).sum::<f64>() / xs.iter().map(|x| (x - mx).powi(2)).sum::<f64>()
}

/// A study's outcome.
#[derive(Clone, Debug, Serialize)]
pub struct StudyResult {
    /// Study id (`core/sod`).
    pub id: String,
    /// What it checks.
    pub description: String,
    /// Primary series' resolutions.
    pub resolutions: Vec<f64>,
    /// Primary series' errors.
    pub errors: Vec<f64>,
    /// Primary series' fitted order.
    pub observed_order: Option<f64>,
    /// Primary series' expected order.
    pub expected_order: Option<f64>,
    /// All series and checks passed.
    pub pass: bool,
    /// Wall time of the study.
    pub wall_s: f64,
    /// Label of the resolution axis.
    pub resolution_label: String,
    /// Label of the error axis.
    pub error_label: String,
    /// Every series.
    pub series: Vec<Series>,
    /// Extra scalar checks (name, value, bound, pass).
    pub checks: Vec<Check>,
    /// Free-form notes (settings, figures for scale).
    pub notes: Vec<String>,
}

/// A scalar check with a bound.
#[derive(Clone, Debug, Serialize)]
pub struct Check {
    /// What is checked.
    pub name: String,
    /// Measured value.
    pub value: f64,
    /// Bound: `value ≤ bound` passes (`value ≥ bound` when `at_least`).
    pub bound: f64,
    /// The check is `value ≥ bound`.
    pub at_least: bool,
    /// Outcome.
    pub pass: bool,
}

impl Check {
    /// `value ≤ bound`.
    pub fn at_most(name: impl Into<String>, value: f64, bound: f64) -> Self {
        Self { name: name.into(), value, bound, at_least: false, pass: value.is_finite() && value <= bound }
    }
    /// `value ≥ bound`.
    pub fn at_least(name: impl Into<String>, value: f64, bound: f64) -> Self {
        Self { name: name.into(), value, bound, at_least: true, pass: value.is_finite() && value >= bound }
    }
}

/// What a study function returns before the framework adds id, time and verdict.
pub struct Outcome {
    /// Series, the first is primary.
    pub series: Vec<Series>,
    /// Scalar checks.
    pub checks: Vec<Check>,
    /// Notes.
    pub notes: Vec<String>,
    /// Axis labels.
    pub resolution_label: String,
    /// Axis labels.
    pub error_label: String,
}

/// Options every study sees.
#[derive(Clone, Copy, Debug)]
pub struct Ctx {
    /// `--full`: add the long resolutions.
    pub full: bool,
}

/// A registered study.
pub struct Study {
    /// Unique id, `crate/name`.
    pub id: &'static str,
    /// One line.
    pub description: &'static str,
    /// Only with `--full`.
    pub full_only: bool,
    /// The study.
    pub run: fn(&Ctx) -> Result<Outcome, String>,
}

#[derive(Serialize)]
struct Report<'a> {
    full: bool,
    threads: usize,
    studies: &'a [StudyResult],
}

/// Runs the selected studies; returns whether all passed.
pub fn run(only: Option<&str>, full: bool, list: bool, out: Option<PathBuf>) -> Result<bool, String> {
    let all = crate::studies::all();
    if list {
        for s in &all {
            println!("{:32} {}{}", s.id, s.description, if s.full_only { " [--full]" } else { "" });
        }
        return Ok(true);
    }
    let out = out.unwrap_or_else(|| workspace_root().join("target/verify"));
    std::fs::create_dir_all(&out).map_err(|e| format!("creating {}: {e}", out.display()))?;
    let ctx = Ctx { full };
    let selected: Vec<&Study> =
        all.iter().filter(|s| only.is_none_or(|p| s.id.contains(p)) && (full || !s.full_only)).collect();
    if selected.is_empty() {
        return Err(format!("no study matches {:?}", only.unwrap_or("")));
    }
    let mut results = Vec::new();
    println!("{:30} {:>9} {:>9} {:>12} {:>8} {:>6}", "study", "observed", "expected", "finest err", "wall s", "");
    for s in selected {
        let t0 = Instant::now();
        let outcome = (s.run)(&ctx);
        let wall_s = t0.elapsed().as_secs_f64();
        let r = match outcome {
            Ok(o) => finish(s, o, wall_s),
            Err(e) => StudyResult {
                id: s.id.into(),
                description: s.description.into(),
                resolutions: vec![],
                errors: vec![],
                observed_order: None,
                expected_order: None,
                pass: false,
                wall_s,
                resolution_label: String::new(),
                error_label: String::new(),
                series: vec![],
                checks: vec![],
                notes: vec![format!("study failed to run: {e}")],
            },
        };
        println!(
            "{:30} {:>9} {:>9} {:>12} {:>8.2} {:>6}",
            r.id,
            r.observed_order.map_or("-".into(), |p| format!("{p:.2}")),
            r.expected_order.map_or("-".into(), |p| format!("{p:.2}")),
            r.errors.last().map_or("-".into(), |e| format!("{e:.3e}")),
            r.wall_s,
            if r.pass { "pass" } else { "FAIL" }
        );
        for c in r.checks.iter().filter(|c| !c.pass) {
            println!("    failed check: {} = {:.3e} (bound {:.3e})", c.name, c.value, c.bound);
        }
        for sr in r.series.iter().filter(|x| !x.pass) {
            println!("    failed series: {} (order {:?}, errors {:?})", sr.label, sr.observed_order, sr.errors);
        }
        for n in r.notes.iter().filter(|n| n.starts_with("study failed")) {
            println!("    {n}");
        }
        // Write after every study so a later failure never loses earlier results.
        results.push(r);
        write_reports(&out, full, &results)?;
        if let Some(last) = results.last().filter(|r| !r.series.is_empty()) {
            plot::study_plot(&out, last).map_err(|e| format!("plot {}: {e}", last.id))?;
        }
    }
    let ok = results.iter().all(|r| r.pass);
    println!(
        "{} of {} studies passed; report in {}",
        results.iter().filter(|r| r.pass).count(),
        results.len(),
        out.join("report.md").display()
    );
    Ok(ok)
}

fn finish(s: &Study, o: Outcome, wall_s: f64) -> StudyResult {
    let primary = o.series.first();
    let pass = o.series.iter().all(|x| x.pass) && o.checks.iter().all(|c| c.pass);
    StudyResult {
        id: s.id.into(),
        description: s.description.into(),
        resolutions: primary.map(|p| p.resolutions.clone()).unwrap_or_default(),
        errors: primary.map(|p| p.errors.clone()).unwrap_or_default(),
        observed_order: primary.and_then(|p| p.observed_order),
        expected_order: primary.and_then(|p| p.expected_order),
        pass,
        wall_s,
        resolution_label: o.resolution_label,
        error_label: o.error_label,
        series: o.series,
        checks: o.checks,
        notes: o.notes,
    }
}

fn write_reports(out: &std::path::Path, full: bool, results: &[StudyResult]) -> Result<(), String> {
    let report = Report { full, threads: rayon::current_num_threads(), studies: results };
    let json = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
    std::fs::write(out.join("report.json"), json).map_err(|e| format!("writing report.json: {e}"))?;
    std::fs::write(out.join("report.md"), markdown(results, full)).map_err(|e| format!("writing report.md: {e}"))?;
    Ok(())
}

fn markdown(results: &[StudyResult], full: bool) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(s, "# Verification report{}\n", if full { " (--full)" } else { "" });
    let _ = writeln!(s, "| study | observed order | expected | finest error | wall s | result |");
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    for r in results {
        let _ = writeln!(
            s,
            "| `{}` | {} | {} | {} | {:.2} | {} |",
            r.id,
            r.observed_order.map_or("–".into(), |p| format!("{p:.2}")),
            r.expected_order.map_or("–".into(), |p| format!("{p:.2}")),
            r.errors.last().map_or("–".into(), |e| format!("{e:.3e}")),
            r.wall_s,
            if r.pass { "pass" } else { "**FAIL**" }
        );
    }
    for r in results {
        let _ = writeln!(s, "\n## `{}`\n\n{}\n", r.id, r.description);
        for sr in &r.series {
            let _ = writeln!(
                s,
                "**{}** — observed order {}, expected {}{}: {}\n",
                sr.label,
                sr.observed_order.map_or("–".into(), |p| format!("{p:.2}")),
                sr.expected_order.map_or("– (reported only)".into(), |p| format!("{p:.2}")),
                sr.min_order.map_or(String::new(), |m| format!(" (pass ≥ {m:.2})")),
                if sr.pass { "pass" } else { "**FAIL**" }
            );
            let _ = writeln!(s, "| {} | {} |\n|---|---|", r.resolution_label, r.error_label);
            for (n, e) in sr.resolutions.iter().zip(&sr.errors) {
                let _ = writeln!(s, "| {n} | {e:.4e} |");
            }
            s.push('\n');
        }
        if !r.checks.is_empty() {
            let _ = writeln!(s, "| check | value | bound | result |\n|---|---|---|---|");
            for c in &r.checks {
                let _ = writeln!(
                    s,
                    "| {} | {:.4e} | {} {:.3e} | {} |",
                    c.name,
                    c.value,
                    if c.at_least { "≥" } else { "≤" },
                    c.bound,
                    if c.pass { "pass" } else { "**FAIL**" }
                );
            }
            s.push('\n');
        }
        for n in &r.notes {
            let _ = writeln!(s, "- {n}");
        }
        if !r.series.is_empty() {
            let _ = writeln!(s, "\n![{}]({}.svg)", r.id, plot::file_stem(&r.id));
        }
    }
    s
}

/// The workspace root (the parent of the xtask crate).
pub fn workspace_root() -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    here.parent().map(PathBuf::from).unwrap_or(here)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_fit_recovers_a_power_law() {
        let n = [10.0, 20.0, 40.0, 80.0];
        let e: Vec<f64> = n.iter().map(|x: &f64| 3.0 * x.powf(-1.7)).collect();
        assert!((fit_order(&n, &e).unwrap() - 1.7).abs() < 1e-12);
        assert!(fit_order(&[1.0], &[1.0]).is_none());
    }

    #[test]
    fn a_series_below_its_order_fails() {
        let s = Series::ordered("x", vec![10.0, 20.0], vec![1.0, 0.6], 2.0, 1.5);
        assert!(!s.pass);
        let s = Series::ordered("x", vec![10.0, 20.0], vec![1.0, 0.25], 2.0, 1.5);
        assert!(s.pass);
    }

    #[test]
    fn study_ids_are_unique() {
        let all = crate::studies::all();
        let mut ids: Vec<_> = all.iter().map(|s| s.id).collect();
        ids.sort();
        let n = ids.len();
        ids.dedup();
        assert_eq!(ids.len(), n);
    }
}
