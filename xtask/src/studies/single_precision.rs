//! `core/single-precision`: the f32 pair pass (`SinglePrecision`) against f64 on two studies
//! whose errors are known, the Taylor–Green vortex's decay rate and Sod's shock tube: both
//! precisions' errors side by side, the f32 runs held to the f64 studies' own bounds (and Sod
//! to its first order).
//! Docs page `benchmarks.md`, "A single-precision pair pass".

use super::sod::{SodRun, run_sod_terms};
use super::taylor_green::{run_tgv, run_tgv_single};
use crate::verify::{Check, Ctx, Outcome, Series, Study};
use sph_core::Integrator;
use sph_core::kernel::{CubicSpline, QuinticSpline};
use sph_core::terms::{MonaghanViscosity, Pressure, SigmaTwo, SinglePrecision};

pub const STUDY: Study = Study {
    id: "core/single-precision",
    description: "The single-precision pair pass (eight f32 lanes, f64 sums) against f64, judged by the f64 studies' own bounds: the Taylor–Green decay-rate error ≤ 1% at nx = 25, 50 (core/taylor-green's bound; nx = 100 reported with --full) and Sod's L1 density error converging at first order with ≤ 2.5e-3 at N = 1600 (core/sod's); both precisions' errors side by side, and where f32 departs from f64.",
    full_only: false,
    run,
};

/// Sod's study scheme (σ = 2 pressure with work, Monaghan viscosity α = 1, β = 2, η = 2),
/// in f64 or f32.
fn sod(n: usize, single: bool) -> Result<SodRun, String> {
    let terms =
        (Pressure::<SigmaTwo, true>(SigmaTwo), MonaghanViscosity::<true>::new(1.0, 2.0).map_err(|e| e.to_string())?);
    if single {
        run_sod_terms::<CubicSpline, _>(n, 2.0, Integrator::Leapfrog, 0.5, SinglePrecision(terms))
    } else {
        run_sod_terms::<CubicSpline, _>(n, 2.0, Integrator::Leapfrog, 0.5, terms)
    }
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let mut notes = Vec::new();
    let mut checks = Vec::new();
    // Taylor–Green (the study's scheme: σ = 1, Morris, δ-SPH, shifting; c0 = 10U).
    let tg_ns: Vec<usize> = if ctx.full { vec![25, 50, 100] } else { vec![25, 50] };
    let (mut tg64, mut tg32) = (Vec::new(), Vec::new());
    for &n in &tg_ns {
        let (d, s) = (run_tgv::<QuinticSpline>(n, 10.0)?, run_tgv_single::<QuinticSpline>(n, 10.0)?);
        notes.push(format!(
            "Taylor–Green nx = {n}: decay-rate error f64 {:+.4}% ({:.2} s), f32 {:+.4}% ({:.2} s)",
            100.0 * d.signed_error,
            d.wall_s,
            100.0 * s.signed_error,
            s.wall_s
        ));
        if n <= 50 {
            checks.push(Check::at_most(
                format!("Taylor–Green nx = {n}, f32: |decay-rate error|"),
                s.signed_error.abs(),
                0.01,
            ));
        }
        tg64.push(d.signed_error.abs());
        tg32.push(s.signed_error.abs());
    }
    // Sod (the study's scheme and resolutions).
    let sod_ns: Vec<usize> = if ctx.full { vec![200, 400, 800, 1600, 3200] } else { vec![200, 400, 800, 1600] };
    let (mut sod64, mut sod32) = (Vec::new(), Vec::new());
    for &n in &sod_ns {
        let (d, s) = (sod(n, false)?, sod(n, true)?);
        notes.push(format!(
            "Sod N = {n}: L1 density error f64 {:.5e} ({:.3} s), f32 {:.5e} ({:.3} s)",
            d.l1, d.wall_s, s.l1, s.wall_s
        ));
        if n == 1600 {
            checks.push(Check::at_most("Sod N = 1600, f32: L1 density error", s.l1, 2.5e-3));
        }
        sod64.push(d.l1);
        sod32.push(s.l1);
    }
    notes.push(
        "Where f32 departs: at nx = 25 and at N ≤ 800 the two precisions agree to 1e-2 of the error (Taylor–Green) \
         and 1e-5 (Sod); at nx = 50 the decay-rate error moves by about 1.3 percentage points and Sod's L1 at \
         N = 1600 by about 10%, while the f64 runs are insensitive to a perturbation of that size (a 1e-7 change \
         of the CFL coefficient moves Sod's L1 at N = 1600 by 1e-5 of itself). Both stay within the f64 studies' \
         bounds, asserted here; the cause of the departure is not established (docs benchmarks.md, A \
         single-precision pair pass), and f64 stays the default."
            .into(),
    );
    let tg_res: Vec<f64> = tg_ns.iter().map(|&n| n as f64).collect();
    let sod_res: Vec<f64> = sod_ns.iter().map(|&n| n as f64).collect();
    Ok(Outcome {
        series: vec![
            Series::ordered("Sod, f32 pair pass (cubic spline, η = 2)", sod_res.clone(), sod32, 1.0, 0.7),
            Series::informational("Sod, f64 (the core/sod series)", sod_res, sod64),
            Series::informational("Taylor–Green |decay-rate error|, f32 pair pass", tg_res.clone(), tg32),
            Series::informational("Taylor–Green |decay-rate error|, f64", tg_res, tg64),
        ],
        checks,
        notes,
        resolution_label: "nx (Taylor–Green) or N (Sod)".into(),
        error_label: "error (decay rate or L1 density)".into(),
    })
}
