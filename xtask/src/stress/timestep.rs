//! Case `timestep`: the largest stable acoustic CFL coefficient of each integrator on the
//! hydrostatic tank, the 2D dam break and the Sod tube.

use super::scenes::{DamSpec, TankSpec, run_dam, run_tank};
use super::{Case, Ctx, Outcome, Plot, Table};
use crate::studies::sod::{SodRun, run_sod_cfl, run_sod_switched, run_sod_terms};
use crate::verify::Check;
use crate::verify::plot::Line;
use sph_core::kernel::CubicSpline;
use sph_core::terms::RiemannPressure;
use sph_core::{Integrator, SmoothingLength, TimeStepControl};

pub const CASE: Case = Case {
    id: "timestep",
    description: "Largest stable acoustic CFL coefficient, leapfrog and predictor–corrector, on the hydrostatic tank (ghost walls), the 2D dam break and the Sod tube (with the Monaghan viscosity and with Riemann-solver SPH, β = 1): a grid scan upwards from the default 0.25 to the first unstable value, then bisection. Stable: the run reaches its end time with every value finite and the density within its band (tank |ρ/ρ_exact − 1| ≤ 0.3 %, dam break |ρ/ρ0 − 1| ≤ 50 %, the lower edge of the scene’s own health band 0.5–2 ρ0, Sod 0.8·0.125 ≤ ρ ≤ 1.2); particles through a wall are counted separately and asserted zero at the default CFL. Asserted: the limit is at least 1.25 × the default CFL.",
    run,
};

/// Stability band of the tank probes, |ρ/ρ_exact − 1|: 0.3 % is a pressure error of about
/// 0.3 ρ0gH at c0 = 10√(gH), γ = 7, and some fifteen times the density noise at the default CFL.
const TANK_BAND: f64 = 0.003;

/// The margin asserted over the default CFL.
const MARGIN: f64 = 1.25;

/// Outcome of one stability probe.
struct Probe {
    stable: bool,
    /// Particle-steps through a wall (dam break: reported, not part of `stable`).
    penetrations: usize,
    steps: u64,
    /// A scene figure at the end (tank: pressure error, dam: front, Sod: L1).
    figure: f64,
    why: String,
}

fn scan(grid: &[f64], bisections: usize, probe: &mut dyn FnMut(f64) -> Probe) -> (f64, Option<f64>, Vec<(f64, Probe)>) {
    let mut seen = Vec::new();
    let mut last_ok = f64::NAN;
    let mut first_bad = None;
    for &c in grid {
        let p = probe(c);
        let ok = p.stable;
        seen.push((c, p));
        if ok {
            last_ok = c;
        } else {
            first_bad = Some(c);
            break;
        }
    }
    if let Some(mut hi) = first_bad
        && last_ok.is_finite()
    {
        let mut lo = last_ok;
        for _ in 0..bisections {
            let mid = 0.5 * (lo + hi);
            let p = probe(mid);
            if p.stable {
                lo = mid;
            } else {
                hi = mid;
            }
            seen.push((mid, p));
        }
        last_ok = lo;
        first_bad = Some(hi);
    }
    seen.sort_by(|a, b| a.0.total_cmp(&b.0));
    (last_ok, first_bad, seen)
}

/// A Sod run as a probe: stable when its density stays within 0.8·0.125 ≤ ρ ≤ 1.2.
fn sod_probe(run: Result<SodRun, String>) -> Probe {
    match run {
        Ok(r) => {
            let ok = r.rho_range.0 >= 0.8 * 0.125 && r.rho_range.1 <= 1.2 && r.l1.is_finite();
            Probe {
                stable: ok,
                penetrations: 0,
                steps: r.steps,
                figure: r.l1,
                why: if ok {
                    String::new()
                } else {
                    format!("density range [{:.3}, {:.3}]", r.rho_range.0, r.rho_range.1)
                },
            }
        }
        Err(e) => Probe { stable: false, penetrations: 0, steps: 0, figure: f64::NAN, why: e },
    }
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let default = TimeStepControl::default().cfl;
    let grid: &[f64] = if ctx.quick {
        &[0.25, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0, 3.0]
    } else {
        &[0.25, 0.3, 0.35, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0]
    };
    let bisections = if ctx.quick { 1 } else { 4 };
    let (tank_layers, tank_t) = if ctx.quick { (9, 5.0) } else { (18, 10.0) };
    let (dam_res, dam_t) = if ctx.quick { (16, 2.5) } else { (40, 4.0) };
    let sod_n = if ctx.quick { 400 } else { 1600 };
    let mut out = Outcome::default();
    let mut summary = Table::new(
        "Largest stable CFL (first unstable value in brackets)",
        &["scene", "integrator", "largest stable", "first unstable", "× default", "why the first unstable failed"],
    );
    let mut lines = Vec::new();
    for integrator in [Integrator::Leapfrog, Integrator::PredictorCorrector] {
        type Prober<'a> = Box<dyn FnMut(f64) -> Probe + 'a>;
        let scenes: Vec<(&str, &str, Prober)> = vec![
            (
                "tank",
                "pressure L1 error / ρ0gH",
                Box::new(move |cfl| {
                    let spec = TankSpec {
                        integrator,
                        cfl,
                        t_end: tank_t,
                        band: TANK_BAND,
                        ..TankSpec::hydrostatic(tank_layers)
                    };
                    match run_tank(&spec) {
                        Ok(r) => Probe {
                            stable: r.stable(),
                            penetrations: r.penetrations,
                            steps: r.steps,
                            figure: r.last().pressure_error,
                            why: r.failure.unwrap_or_default(),
                        },
                        Err(e) => Probe { stable: false, penetrations: 0, steps: 0, figure: f64::NAN, why: e },
                    }
                }),
            ),
            (
                "dam break",
                "front x at the end",
                Box::new(move |cfl| {
                    let spec = DamSpec { resolution: dam_res, integrator, cfl, t_end: dam_t, band: 0.5 };
                    match run_dam(&spec) {
                        Ok(r) => Probe {
                            stable: r.stable(),
                            penetrations: r.penetrations,
                            steps: r.steps,
                            figure: r.front,
                            why: match (r.failure, r.first_penetration) {
                                (Some(f), _) => f,
                                (None, Some(p)) => format!("first through a wall: {p}"),
                                (None, None) => String::new(),
                            },
                        },
                        Err(e) => Probe { stable: false, penetrations: 0, steps: 0, figure: f64::NAN, why: e },
                    }
                }),
            ),
            (
                "Sod",
                "L1 density error",
                Box::new(move |cfl| sod_probe(run_sod_cfl::<CubicSpline>(sod_n, 2.0, integrator, cfl))),
            ),
            (
                "Sod, Riemann",
                "L1 density error",
                Box::new(move |cfl| {
                    let terms = (RiemannPressure::<true>::full(),);
                    sod_probe(run_sod_terms::<CubicSpline, _>(sod_n, 2.0, integrator, cfl, terms))
                }),
            ),
            (
                "Sod, viscosity switch",
                "L1 density error",
                Box::new(move |cfl| {
                    let smoothing = SmoothingLength::Consistent { eta: 2.0, tolerance: 1e-3 };
                    sod_probe(run_sod_switched::<CubicSpline>(sod_n, smoothing, (integrator, cfl)))
                }),
            ),
        ];
        for (scene, figure_name, mut probe) in scenes {
            let (best, bad, seen) = scan(grid, bisections, &mut *probe);
            let mut t = Table::new(
                format!("{scene}, {}: probes", integrator.name()),
                &["CFL", "stable", "steps", "through a wall", figure_name, "failure / note"],
            );
            for (c, p) in &seen {
                t.row(vec![
                    format!("{c:.4}"),
                    if p.stable { "yes".into() } else { "no".into() },
                    p.steps.to_string(),
                    p.penetrations.to_string(),
                    super::fmt(p.figure),
                    p.why.clone(),
                ]);
            }
            out.tables.push(t);
            let why = seen.iter().find(|(c, _)| Some(*c) == bad).map(|(_, p)| p.why.clone()).unwrap_or_default();
            summary.row(vec![
                scene.into(),
                integrator.name().into(),
                format!("{best:.4}"),
                bad.map_or("none up to 3".into(), |b| format!("{b:.4}")),
                format!("{:.2}", best / default),
                why,
            ]);
            out.checks.push(Check::at_least(
                format!("{scene}, {}: largest stable CFL", integrator.name()),
                best,
                MARGIN * default,
            ));
            if let Some((_, p)) = seen.iter().find(|(c, _)| *c == default) {
                out.checks.push(Check::at_most(
                    format!("{scene}, {}: particle-steps through a wall at the default CFL", integrator.name()),
                    p.penetrations as f64,
                    0.0,
                ));
            }
            lines.push(Line {
                label: format!("{scene}, {}", integrator.name()),
                points: seen.iter().filter(|(_, p)| p.stable).map(|(c, p)| (*c, p.figure)).collect(),
                markers: true,
            });
        }
    }
    out.tables.insert(0, summary);
    out.plots.push(Plot {
        stem: "cfl_sweep".into(),
        title: "CFL sweep: scene figure of every stable probe".into(),
        x_label: "CFL coefficient".into(),
        y_label: "tank pressure error, dam front, Sod L1".into(),
        log_x: true,
        log_y: true,
        lines,
    });
    out.notes.push(format!(
        "Sizes: tank H/dx = {tank_layers} for {tank_t} √(H/g); dam break a/dx = {dam_res} to t = {dam_t} √(a/g); Sod N = {sod_n} to t = 0.2. Default CFL {default} (TimeStepControl::default); the Sod study itself runs at 0.5. Only the acoustic coefficient is varied (force 0.25 and viscous 0.125 criteria stay)."
    ));
    Ok(out)
}
