//! Case `solids`: the elastic solid's time-step limit, a long elastic run's energy, bad
//! material input and a diverging solid.

use super::{Case, Ctx, Outcome, Table, fmt};
use crate::studies::solids_elastic_wave::{WaveSolver, total_energy, wave_solver};
use crate::verify::Check;
use glam::DVec2;
use sph_core::eos::{ElasticModuli, LinearEos, MieGruneisen, SolidEos};
use sph_core::kernel::QuinticSpline;
use sph_core::material::{ElasticPlastic, JohnsonCook, LinearHardening, NoYield};
use sph_core::{SphError, TimeStepControl, Vector};

pub const CASE: Case = Case {
    id: "solids",
    description: "The elastic solid of solids/elastic-wave (K = 0.5, G = 0.375, c_p = 1, quintic h = Δ, leapfrog): a CFL sweep of the 1D standing wave (CFL from the longitudinal speed c_p) for 20 periods; a 2D plane-strain wave (32²) for 20 periods (100 with --full), its total energy (kinetic + P²/2K + S:S/4G) against the start; bad material input (G ≤ 0, ν outside (−1, 0.5), σ_y < 0, NaN moduli, Johnson–Cook n < 0, Mie–Grüneisen s = NaN) as errors naming the parameter; and a 2D solid stepped at 20× its stable step, which must stop with SphError::Diverged naming a particle and a field. Asserted: stable with energy drift ≤ 1% at CFL 0.2 and the default 0.25 (the limit is reported); the long run's drift ≤ 1%; every bad input named; the divergence caught.",
    run,
};

type Wave1 = WaveSolver<f64, QuinticSpline>;

/// Runs `s` for `periods` of the P wave (period 1); returns (finite to the end, max |E/E0 − 1|,
/// the error if one stopped it).
fn energy_run<V: Vector>(s: &mut WaveSolver<V, QuinticSpline>, periods: f64) -> (bool, f64, Option<SphError>) {
    let e0 = total_energy(s);
    let mut drift = 0.0f64;
    let result = s.run_until(periods, |s| drift = drift.max((total_energy(s) / e0 - 1.0).abs()));
    match result {
        Ok(()) => (drift.is_finite(), drift, None),
        Err(e) => (false, drift, Some(e)),
    }
}

fn cfl_sweep(out: &mut Outcome) -> Result<(), String> {
    let mut t = Table::new("1D standing P wave, nx = 80, 20 periods", &["CFL", "steps", "max |E/E0 − 1|", "outcome"]);
    for cfl in [0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 1.0] {
        let ts = TimeStepControl { cfl, ..TimeStepControl::default() };
        let mut s: Wave1 = wave_solver(80, 0, ts)?;
        let (ok, drift, err) = energy_run(&mut s, 20.0);
        let stable = ok && drift < 0.01;
        t.row(vec![
            format!("{cfl}"),
            s.step_count().to_string(),
            fmt(drift),
            match &err {
                Some(e) => format!("stopped: {e}"),
                None if stable => "stable".into(),
                None => "energy grows".into(),
            },
        ]);
        if cfl <= 0.25 {
            out.checks.push(Check::at_most(format!("CFL {cfl}: energy drift over 20 periods"), drift, 0.01));
        }
    }
    out.tables.push(t);
    Ok(())
}

fn long_run(ctx: &Ctx, out: &mut Outcome) -> Result<(), String> {
    let periods = if ctx.quick { 20.0 } else { 100.0 };
    let mut s: WaveSolver<DVec2, QuinticSpline> = wave_solver(32, 0, TimeStepControl::default())?;
    let t0 = std::time::Instant::now();
    let (ok, drift, err) = energy_run(&mut s, periods);
    out.notes.push(format!(
        "2D plane-strain P wave, 32² particles, {periods} periods: {} steps in {:.1} s, max |E/E0 − 1| = {}{}",
        s.step_count(),
        t0.elapsed().as_secs_f64(),
        fmt(drift),
        err.map(|e| format!(", stopped: {e}")).unwrap_or_default()
    ));
    out.checks.push(Check::at_most(
        format!("2D, {periods} periods: energy drift"),
        if ok { drift } else { f64::INFINITY },
        0.01,
    ));
    Ok(())
}

fn bad_input(out: &mut Outcome) {
    let lin = LinearEos::new(1.0, 1.0, 0.0);
    let cases: Vec<(&str, Result<(), SphError>)> = vec![
        ("shear_modulus", ElasticPlastic::new(0.0, NoYield).map(|_| ())),
        ("shear_modulus", ElasticPlastic::new(-1.0, NoYield).map(|_| ())),
        ("poisson_ratio", ElasticModuli::from_young_poisson(117e9, 0.5).map(|_| ())),
        ("poisson_ratio", ElasticModuli::from_young_poisson(117e9, -1.2).map(|_| ())),
        ("young_modulus", ElasticModuli::from_young_poisson(f64::NAN, 0.3).map(|_| ())),
        ("bulk_modulus", ElasticModuli::new(-1.0, 1.0).map(|_| ())),
        ("yield_stress", LinearHardening::new(-4e8, 1e8).map(|_| ())),
        ("hardening_modulus", LinearHardening::new(4e8, f64::INFINITY).map(|_| ())),
        ("n", JohnsonCook::new(90e6, 292e6, -0.3).map(|_| ())),
        ("s", MieGruneisen::new(8930.0, 3940.0, f64::NAN, 2.0).map(|_| ())),
        ("shear_modulus", lin.and_then(|l| SolidEos::new(l, -1.0)).map(|_| ())),
    ];
    let mut t = Table::new("Bad material input", &["parameter", "error"]);
    for (name, r) in cases {
        let msg = match r {
            Ok(()) => "accepted".to_string(),
            Err(e) => e.to_string(),
        };
        let named = msg.contains(&format!("`{name}`"));
        out.checks.push(Check::at_most(
            format!("bad `{name}` refused with its name (0 = yes)"),
            if named { 0.0 } else { 1.0 },
            0.0,
        ));
        t.row(vec![name.into(), msg]);
    }
    out.tables.push(t);
}

fn divergence(out: &mut Outcome) -> Result<(), String> {
    let mut s: WaveSolver<DVec2, QuinticSpline> = wave_solver(16, 0, TimeStepControl::default())?;
    s.evaluate().map_err(|e| e.to_string())?;
    let dt = 20.0 * s.stable_dt().map_err(|e| e.to_string())?;
    let ts = TimeStepControl { fixed: Some(dt), ..TimeStepControl::default() };
    let mut s: WaveSolver<DVec2, QuinticSpline> = wave_solver(16, 0, ts)?;
    let r = s.run_until(2000.0 * dt, |_| {});
    let (caught, text) = match r {
        Err(e @ SphError::Diverged { .. }) => (true, e.to_string()),
        Err(e) => (false, format!("another error: {e}")),
        Ok(()) => (false, "ran to the end".into()),
    };
    out.notes.push(format!("2D solid at 20× the stable step: {text}"));
    out.checks.push(Check::at_most(
        "divergence caught as SphError::Diverged (0 = yes)",
        if caught { 0.0 } else { 1.0 },
        0.0,
    ));
    Ok(())
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let mut out = Outcome::default();
    cfl_sweep(&mut out)?;
    long_run(ctx, &mut out)?;
    bad_input(&mut out);
    divergence(&mut out)?;
    Ok(out)
}
