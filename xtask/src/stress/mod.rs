//! `cargo xtask stress`: robustness cases with documented bounds (docs page `stress.md`).
//!
//! Each case runs scenes near the edge of their validity (large time steps, long runs,
//! disordered lattices, parameter extremes, the r = 0 axis, forced divergence, thread counts
//! and restarts), reports what it measured and asserts only the bounds that the docs page
//! states. Output: `--out DIR` (default `target/stress`) gets `report.json`, `report.md` and
//! one SVG per plot, rewritten after every case so a failure never loses earlier results.

mod axis;
mod determinism;
mod disorder;
mod divergence;
mod extremes;
mod long_run;
pub mod scenes;
mod solids;
mod timestep;

use crate::verify::Check;
use crate::verify::plot::{Line, xy_plot};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Options every case sees.
#[derive(Clone, Debug)]
pub struct Ctx {
    /// `--quick`: the CI sizes (about two minutes in all on two cores).
    pub quick: bool,
    /// Output directory (cases that write files use a sub-folder of it).
    pub out: PathBuf,
}

/// A table of measured figures in the report.
#[derive(Clone, Debug, Serialize)]
pub struct Table {
    /// Caption.
    pub title: String,
    /// Column headers.
    pub columns: Vec<String>,
    /// Rows, already formatted.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// An empty table with these columns.
    pub fn new(title: impl Into<String>, columns: &[&str]) -> Self {
        Self { title: title.into(), columns: columns.iter().map(|c| c.to_string()).collect(), rows: Vec::new() }
    }
    /// Appends a row.
    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }
}

/// A plot of a case, drawn with the verification framework's [`xy_plot`].
#[derive(Clone, Debug)]
pub struct Plot {
    /// File stem (the SVG is `<case>_<stem>.svg`).
    pub stem: String,
    /// Caption.
    pub title: String,
    /// Axis labels.
    pub x_label: String,
    /// Axis labels.
    pub y_label: String,
    /// Logarithmic axes.
    pub log_x: bool,
    /// Logarithmic axes.
    pub log_y: bool,
    /// The lines.
    pub lines: Vec<Line>,
}

/// What a case returns.
#[derive(Default)]
pub struct Outcome {
    /// Asserted bounds.
    pub checks: Vec<Check>,
    /// Measured figures.
    pub tables: Vec<Table>,
    /// Plots.
    pub plots: Vec<Plot>,
    /// Settings and figures for scale.
    pub notes: Vec<String>,
}

/// A registered case.
pub struct Case {
    /// Name on the command line (`--only`).
    pub id: &'static str,
    /// One line.
    pub description: &'static str,
    /// The case.
    pub run: fn(&Ctx) -> Result<Outcome, String>,
}

/// A case's result in the report.
#[derive(Clone, Debug, Serialize)]
pub struct CaseResult {
    /// Case id.
    pub id: String,
    /// What it checks.
    pub description: String,
    /// Every check passed and the case ran.
    pub pass: bool,
    /// Wall seconds.
    pub wall_s: f64,
    /// Asserted bounds.
    pub checks: Vec<Check>,
    /// Measured figures.
    pub tables: Vec<Table>,
    /// SVG files written.
    pub plots: Vec<String>,
    /// Notes.
    pub notes: Vec<String>,
}

#[derive(Serialize)]
struct Report<'a> {
    quick: bool,
    threads: usize,
    total_wall_s: f64,
    cases: &'a [CaseResult],
}

/// Every case, in report order.
pub fn all() -> Vec<Case> {
    vec![
        timestep::CASE,
        long_run::CASE,
        disorder::CASE,
        extremes::CASE,
        axis::CASE,
        divergence::CASE,
        determinism::CASE,
        solids::CASE,
    ]
}

/// Runs the selected cases; returns whether all passed.
pub fn run(quick: bool, only: Option<&str>, out: Option<PathBuf>) -> Result<bool, String> {
    let out = out.unwrap_or_else(|| crate::verify::workspace_root().join("target/stress"));
    std::fs::create_dir_all(&out).map_err(|e| format!("creating {}: {e}", out.display()))?;
    let cases: Vec<Case> = all().into_iter().filter(|c| only.is_none_or(|p| c.id.contains(p))).collect();
    if cases.is_empty() {
        let ids: Vec<&str> = all().iter().map(|c| c.id).collect();
        return Err(format!("no case matches {:?} (cases: {})", only.unwrap_or(""), ids.join(", ")));
    }
    let ctx = Ctx { quick, out: out.clone() };
    let t_all = Instant::now();
    let mut results: Vec<CaseResult> = Vec::new();
    println!(
        "stress{}: {} case(s), {} thread(s)",
        if quick { " --quick" } else { "" },
        cases.len(),
        rayon::current_num_threads()
    );
    for case in &cases {
        let t0 = Instant::now();
        let outcome = (case.run)(&ctx);
        let wall_s = t0.elapsed().as_secs_f64();
        let r = match outcome {
            Ok(o) => {
                let mut files = Vec::new();
                for p in &o.plots {
                    let name = format!("{}_{}.svg", case.id, p.stem);
                    xy_plot(&out.join(&name), &p.title, &p.x_label, &p.y_label, &p.lines, p.log_x, p.log_y)
                        .map_err(|e| format!("plot {name}: {e}"))?;
                    files.push(name);
                }
                CaseResult {
                    id: case.id.into(),
                    description: case.description.into(),
                    pass: o.checks.iter().all(|c| c.pass),
                    wall_s,
                    checks: o.checks,
                    tables: o.tables,
                    plots: files,
                    notes: o.notes,
                }
            }
            Err(e) => CaseResult {
                id: case.id.into(),
                description: case.description.into(),
                pass: false,
                wall_s,
                checks: vec![],
                tables: vec![],
                plots: vec![],
                notes: vec![format!("case failed to run: {e}")],
            },
        };
        print_case(&r);
        results.push(r);
        write_reports(&out, quick, t_all.elapsed().as_secs_f64(), &results)?;
    }
    println!("\n{:14} {:>7} {:>8} {:>8}", "case", "checks", "wall s", "");
    for r in &results {
        let passed = r.checks.iter().filter(|c| c.pass).count();
        println!(
            "{:14} {:>7} {:>8.1} {:>8}",
            r.id,
            format!("{passed}/{}", r.checks.len()),
            r.wall_s,
            if r.pass { "pass" } else { "FAIL" }
        );
    }
    let ok = results.iter().all(|r| r.pass);
    println!(
        "{} of {} cases passed in {:.1} s; report in {}",
        results.iter().filter(|r| r.pass).count(),
        results.len(),
        t_all.elapsed().as_secs_f64(),
        out.join("report.md").display()
    );
    Ok(ok)
}

fn print_case(r: &CaseResult) {
    println!("\n== {} ({:.1} s): {}", r.id, r.wall_s, if r.pass { "pass" } else { "FAIL" });
    for t in &r.tables {
        println!("  {}", t.title);
        let widths: Vec<usize> = (0..t.columns.len())
            .map(|k| {
                t.rows
                    .iter()
                    .map(|row| row.get(k).map_or(0, |c| c.chars().count()))
                    .chain([t.columns[k].chars().count()])
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let line = |cells: &[String]| {
            let s: Vec<String> = cells.iter().zip(&widths).map(|(c, w)| format!("{c:>w$}", w = *w)).collect();
            println!("    {}", s.join("  "));
        };
        line(&t.columns);
        for row in &t.rows {
            line(row);
        }
    }
    for c in &r.checks {
        println!(
            "  {} {} = {:.4e} ({} {:.3e})",
            if c.pass { "ok  " } else { "FAIL" },
            c.name,
            c.value,
            if c.at_least { "≥" } else { "≤" },
            c.bound
        );
    }
    for n in r.notes.iter().filter(|n| n.starts_with("case failed")) {
        println!("  {n}");
    }
}

fn write_reports(out: &Path, quick: bool, total: f64, results: &[CaseResult]) -> Result<(), String> {
    let report = Report { quick, threads: rayon::current_num_threads(), total_wall_s: total, cases: results };
    let json = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
    std::fs::write(out.join("report.json"), json).map_err(|e| format!("writing report.json: {e}"))?;
    std::fs::write(out.join("report.md"), markdown(results, quick, total))
        .map_err(|e| format!("writing report.md: {e}"))
}

fn markdown(results: &[CaseResult], quick: bool, total: f64) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(s, "# Stress report{}\n", if quick { " (--quick)" } else { "" });
    let _ = writeln!(s, "{} thread(s), {total:.1} s in all.\n", rayon::current_num_threads());
    let _ = writeln!(s, "| case | checks passed | wall s | result |\n|---|---|---|---|");
    for r in results {
        let _ = writeln!(
            s,
            "| `{}` | {}/{} | {:.1} | {} |",
            r.id,
            r.checks.iter().filter(|c| c.pass).count(),
            r.checks.len(),
            r.wall_s,
            if r.pass { "pass" } else { "**FAIL**" }
        );
    }
    for r in results {
        let _ = writeln!(s, "\n## `{}`\n\n{}\n", r.id, r.description);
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
        for t in &r.tables {
            let _ = writeln!(s, "**{}**\n", t.title);
            let _ = writeln!(s, "| {} |", t.columns.join(" | "));
            let _ = writeln!(s, "|{}", "---|".repeat(t.columns.len()));
            for row in &t.rows {
                let _ = writeln!(s, "| {} |", row.join(" | "));
            }
            s.push('\n');
        }
        for n in &r.notes {
            let _ = writeln!(s, "- {n}");
        }
        for p in &r.plots {
            let _ = writeln!(s, "\n![{p}]({p})");
        }
    }
    s
}

/// `value` with three significant digits, or `–` when it is not finite.
pub fn fmt(v: f64) -> String {
    if v.is_finite() { format!("{v:.3e}") } else { "–".into() }
}
