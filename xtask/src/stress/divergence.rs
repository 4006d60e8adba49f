//! Case `divergence`: runs made to blow up must stop with `SphError::Diverged` at the first
//! bad value, write the last good state, and leave earlier output readable.

use super::scenes::{DamSolver, dam_solver};
use super::{Case, Ctx, Outcome, Table};
use crate::scenes::{DriveError, read_snapshot};
use crate::verify::Check;
use sph_core::{Integrator, SphError, TimeStepControl};

pub const CASE: Case = Case {
    id: "divergence",
    description: "The 2D dam break (a/dx = 20, the scene's health limits: density band 0.5–2 ρ0, speed cap 10 c0) driven through `cargo xtask run`'s output loop (snapshots every 0.05 √(a/g)) with CFL 3, and with a fixed step 10× the default stable one, for both integrators. Asserted: the run stops with SphError::Diverged whose step and time are the solver's clock at the bad state and whose particle id and field hold the reported value there; last_good.csv is written, reads back with every value finite and equals the last snapshot byte for byte; every earlier snapshot and series.csv read back whole.",
    run,
};

struct Verdict {
    diverged: bool,
    consistent: bool,
    last_good_ok: bool,
    earlier_ok: bool,
    row: Vec<String>,
}

fn field_value(s: &DamSolver, k: usize, field: &str, value: f64) -> bool {
    let p = s.particles();
    let same = |a: f64| a.to_bits() == value.to_bits() || (a.is_nan() && value.is_nan());
    match field {
        "x" => same(p.x[k].x) || same(p.x[k].y),
        "v" => same(p.v[k].x) || same(p.v[k].y) || same(p.v[k].length()),
        "rho" => same(p.rho[k]),
        "p" => same(p.p[k]),
        "u" => same(p.u[k]),
        _ => false,
    }
}

fn probe(ctx: &Ctx, name: &str, integrator: Integrator, ts: TimeStepControl) -> Result<Verdict, String> {
    let dir = ctx.out.join("divergence").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
    let mut s = dam_solver(20, integrator, ts)?;
    let n = s.particles().n_fluid();
    let result = crate::scenes::drive_checked(
        &mut s,
        4.0,
        0.05,
        &dir,
        "kinetic_energy",
        |s| s.particles().fluid_kinetic_energy().to_string(),
        false,
    );
    let mut v = Verdict { diverged: false, consistent: false, last_good_ok: false, earlier_ok: false, row: vec![] };
    let (err_text, lg_time) = match result {
        Ok(()) => ("ran to the end without an error".to_string(), f64::NAN),
        Err(DriveError::Io(e)) => return Err(e),
        Err(DriveError::Solver { error, last_good, last_good_time, last_good_step }) => {
            if let SphError::Diverged { step, time, id, field, value, .. } = &error {
                v.diverged = true;
                v.consistent = *step == s.step_count()
                    && time.to_bits() == s.time().to_bits()
                    && s.particles().index_of(*id).is_some_and(|k| field_value(&s, k, field, *value));
            }
            // The last good state: whole, finite, the same bytes as the last snapshot.
            let frames: Vec<_> =
                (0..).map(|k| dir.join(format!("snap_{k:04}.csv"))).take_while(|p| p.exists()).collect();
            let lg = read_snapshot(&last_good);
            v.last_good_ok = match (&lg, frames.last()) {
                (Ok(snap), Some(last)) => {
                    snap.rows.len() == n
                        && snap.rows.iter().flatten().all(|x| x.is_finite())
                        && snap.column("rho").is_some_and(|r| r.iter().all(|&x| x > 0.0))
                        && std::fs::read(&last_good).ok() == std::fs::read(last).ok()
                }
                _ => false,
            };
            let series = std::fs::read_to_string(dir.join("series.csv")).unwrap_or_default();
            let series_rows = series.lines().skip(1).filter(|l| l.split(',').all(|x| x.parse::<f64>().is_ok())).count();
            v.earlier_ok = !frames.is_empty()
                && series_rows == frames.len()
                && frames.iter().all(|f| read_snapshot(f).is_ok_and(|s| s.rows.len() == n));
            v.row = vec![name.into(), frames.len().to_string(), format!("{last_good_time:.3} (step {last_good_step})")];
            (error.to_string(), last_good_time)
        }
    };
    if v.row.is_empty() {
        v.row = vec![name.into(), "–".into(), "–".into()];
    }
    let _ = lg_time;
    v.row.extend([
        if v.diverged { "yes".into() } else { "NO".into() },
        if v.consistent { "yes".into() } else { "NO".into() },
        if v.last_good_ok { "yes".into() } else { "NO".into() },
        if v.earlier_ok { "yes".into() } else { "NO".into() },
        err_text,
    ]);
    Ok(v)
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let mut out = Outcome::default();
    let mut t = Table::new(
        "Forced blow-ups",
        &[
            "run",
            "snapshots",
            "last good t",
            "Diverged",
            "names the bad state",
            "last_good.csv",
            "earlier output",
            "error",
        ],
    );
    // The default stable step of the initial state, for the fixed-step variant.
    let dt0 = {
        let mut s = dam_solver(20, Integrator::Leapfrog, TimeStepControl::default())?;
        s.evaluate().map_err(|e| e.to_string())?;
        s.stable_dt().map_err(|e| e.to_string())?
    };
    for integrator in [Integrator::Leapfrog, Integrator::PredictorCorrector] {
        for (label, ts) in [
            ("cfl3", TimeStepControl { cfl: 3.0, ..Default::default() }),
            ("fixed10", TimeStepControl { fixed: Some(10.0 * dt0), ..Default::default() }),
        ] {
            let name = format!("{label}-{}", integrator.name());
            let v = probe(ctx, &name, integrator, ts)?;
            for (what, ok) in [
                ("stopped with SphError::Diverged", v.diverged),
                ("error names the solver's step, time, particle and value", v.consistent),
                ("last_good.csv whole, finite, equal to the last snapshot", v.last_good_ok),
                ("earlier snapshots and series.csv read back", v.earlier_ok),
            ] {
                out.checks.push(Check::at_most(format!("{name}: {what} (0 = yes)"), if ok { 0.0 } else { 1.0 }, 0.0));
            }
            t.row(v.row);
        }
    }
    out.tables.push(t);
    out.notes.push(format!(
        "Fixed step 10 × {dt0:.3e} (the default-CFL step of the initial state). Output under {}/divergence/.",
        ctx.out.display()
    ));
    Ok(out)
}
