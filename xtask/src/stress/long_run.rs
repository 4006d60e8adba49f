//! Case `long-run`: the hydrostatic tank for 10⁵ steps (5·10³ with `--quick`), with no-slip
//! walls (the `walls/hydrostatic` set-up) and with free-slip walls.

use super::scenes::{TankRun, TankSample, TankSpec, run_tank};
use super::{Case, Ctx, Outcome, Plot, Table, fmt};
use crate::verify::Check;
use crate::verify::plot::Line;

pub const CASE: Case = Case {
    id: "long-run",
    description: "Still water in the 2 × 0.9 ghost-walled tank of `walls/hydrostatic` (σ = 2 + δ-SPH, Monaghan α = 0.02, leapfrog, default CFL), H/dx = 18 for 10⁵ steps (--quick: H/dx = 9, 5·10³ steps), with no-slip walls and with free-slip walls: every mass bit for bit, no particle through a wall, and bounded spurious kinetic energy, density noise and pressure error over the whole run, and no growth of the kinetic energy (its largest value over the last quarter of the run at most 10× its largest value over t ≤ 5 √(H/g)).",
    run,
};

/// Largest kinetic energy / (M g H) over the run.
pub const KINETIC_BOUND: f64 = 1e-4;
/// Largest RMS of ρ/ρ_exact − 1 over the run.
pub const NOISE_BOUND: f64 = 2e-3;
/// Final L1 pressure error / (ρ0 g H).
pub const PRESSURE_BOUND: f64 = 0.02;
/// Largest E_kin over the last quarter / largest E_kin over t ≤ 5 √(H/g).
pub const GROWTH_BOUND: f64 = 10.0;

fn growth(r: &TankRun) -> f64 {
    let h = &r.history;
    let early = h.iter().filter(|s| s.t > 0.0 && s.t <= 5.0).map(|s| s.kinetic).fold(0.0, f64::max);
    let t_last = h.last().map_or(0.0, |s| s.t);
    let late = h.iter().filter(|s| s.t >= 0.75 * t_last).map(|s| s.kinetic).fold(0.0, f64::max);
    if early > 0.0 { late / early } else { f64::INFINITY }
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let (layers, steps, every) = if ctx.quick { (9, 5_000u64, 50) } else { (18, 100_000u64, 250) };
    let mut out = Outcome::default();
    let mut lines = Vec::new();
    for (label, free_slip) in [("no-slip", false), ("free-slip", true)] {
        let spec = TankSpec {
            t_end: f64::INFINITY,
            max_steps: steps,
            record_every: every,
            band: 0.05,
            free_slip,
            ..TankSpec::hydrostatic(layers)
        };
        let r = run_tank(&spec)?;
        let last = r.last();
        let mut t = Table::new(
            format!("{label} walls: history (about ten of the recorded rows)"),
            &["step", "t/√(H/g)", "E_kin/(MgH)", "ρ noise (RMS)", "max |ρ/ρ_e − 1|", "p error L1"],
        );
        let stride = (r.history.len() / 10).max(1);
        for (k, s) in r.history.iter().enumerate() {
            if k % stride == 0 || k + 1 == r.history.len() {
                t.row(vec![
                    s.step.to_string(),
                    format!("{:.2}", s.t),
                    fmt(s.kinetic),
                    fmt(s.density_noise),
                    fmt(s.density_dev),
                    fmt(s.pressure_error),
                ]);
            }
        }
        out.tables.push(t);
        let g = growth(&r);
        out.checks.push(Check::at_least(format!("{label}: steps completed"), r.steps as f64, steps as f64));
        out.checks.push(Check::at_most(
            format!("{label}: mass not bitwise conserved (0 = exact)"),
            if r.mass_exact { 0.0 } else { 1.0 },
            0.0,
        ));
        out.checks.push(Check::at_most(
            format!("{label}: particles through a wall"),
            (r.penetrations + r.worst.outside) as f64,
            0.0,
        ));
        out.checks.push(Check::at_most(
            format!("{label}: max E_kin/(MgH) over the run"),
            r.worst.kinetic,
            KINETIC_BOUND,
        ));
        out.checks.push(Check::at_most(
            format!("{label}: max RMS(ρ/ρ_exact − 1) over the run"),
            r.worst.density_noise,
            NOISE_BOUND,
        ));
        out.checks.push(Check::at_most(
            format!("{label}: final L1 pressure error / (ρ0 g H)"),
            last.pressure_error,
            PRESSURE_BOUND,
        ));
        out.checks.push(Check::at_most(
            format!("{label}: kinetic-energy growth, last quarter / t ≤ 5"),
            g,
            GROWTH_BOUND,
        ));
        if let Some(f) = &r.failure {
            out.notes.push(format!("{label}: run stopped early: {f}"));
        }
        out.notes.push(format!(
            "{label}: {} particles, {} steps to t = {:.1} √(H/g) in {:.1} s ({:.0} steps/s); final E_kin/(MgH) {}, density noise {}, max |ρ/ρ_exact − 1| over the run {}, growth {}.",
            r.n,
            r.steps,
            last.t,
            r.wall_s,
            r.steps as f64 / r.wall_s.max(1e-9),
            fmt(last.kinetic),
            fmt(last.density_noise),
            fmt(r.worst.density_dev),
            fmt(g)
        ));
        let pts = |f: fn(&TankSample) -> f64| r.history.iter().skip(1).map(|s| (s.t, f(s))).collect();
        lines.push(Line { label: format!("{label}: E_kin / (M g H)"), points: pts(|s| s.kinetic), markers: false });
        lines.push(Line {
            label: format!("{label}: RMS(ρ/ρ_exact − 1)"),
            points: pts(|s| s.density_noise),
            markers: false,
        });
        lines.push(Line {
            label: format!("{label}: L1 p error / (ρ0 g H)"),
            points: pts(|s| s.pressure_error),
            markers: false,
        });
    }
    out.plots.push(Plot {
        stem: "history".into(),
        title: format!("Hydrostatic tank, H/dx = {layers}, up to {steps} steps"),
        x_label: "t / √(H/g)".into(),
        y_label: "relative figure".into(),
        log_x: false,
        log_y: true,
        lines,
    });
    Ok(out)
}
