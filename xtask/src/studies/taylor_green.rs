//! `core/taylor-green`: the 2D Taylor–Green vortex at Re = 100.

use crate::verify::{Check, Ctx, Outcome, Series, Study, line_slope};
use glam::DVec2;
use sph_core::eos::LinearEos;
use sph_core::kernel::{Kernel, QuinticSpline};
use sph_core::shifting::ParticleShifting;
use sph_core::terms::{
    Continuity, MolteniColagrossiDiffusion, MorrisViscosity, PairTerm, Pressure, RiemannContinuity,
    RiemannContinuityReconstructed, RiemannPressure, SigmaForm, SigmaOne, SinglePrecision,
};
use sph_core::{Domain, Integrator, NoGhosts, ParticleInit, Particles, Solver, SolverConfig, lattice};
use std::f64::consts::PI;
use std::time::Instant;

pub const STUDY: Study = Study {
    id: "core/taylor-green",
    description: "2D Taylor–Green vortex, Re = 100, periodic unit box, weakly compressible (c0 = 10U) with Morris viscosity, δ-SPH density diffusion and particle shifting: error of the decay rate of the Taylor–Green mode against −8π²/Re at nx = 25, 50 (and 100, 200 with --full): ≤ 1% at every resolution (the issue's target is ≤ 1% at nx = 50).",
    full_only: false,
    run,
};

const RE: f64 = 100.0;
const U: f64 = 1.0;
const C0: f64 = 10.0;
const H_OVER_DX: f64 = 1.2;
const T_END: f64 = 1.0;
/// δ-SPH coefficient (Molteni & Colagrossi 2009).
const DELTA: f64 = 0.1;
/// Shifting coefficient: A = 4 is δr = −CFL·Ma·(2h)² ∇C of Sun et al. (2017).
const SHIFT_A: f64 = 4.0;

/// One run's outcome.
pub struct TgvRun {
    /// Relative error of the fitted decay rate (positive: decays too slowly).
    pub signed_error: f64,
    /// Wall seconds.
    pub wall_s: f64,
    /// Steps.
    pub steps: u64,
}

/// Runs the vortex on an `nx × nx` lattice with sound speed `c0` and fits the decay rate of
/// the Taylor–Green mode's amplitude over t ∈ [0.1, T_END].
pub fn run_tgv<K: Kernel>(nx: usize, c0: f64) -> Result<TgvRun, String> {
    run_tgv_general::<K, SigmaOne>(nx, c0, SigmaOne, Integrator::Leapfrog, 0.0, 0)
}

/// [`run_tgv`] with continuity and momentum in the σ-form `sigma` and the given integrator
/// (the run time against error sweep of `cargo xtask bench`).
pub fn run_tgv_with<K: Kernel, S: SigmaForm>(
    nx: usize,
    c0: f64,
    sigma: S,
    integrator: Integrator,
) -> Result<TgvRun, String> {
    run_tgv_general::<K, S>(nx, c0, sigma, integrator, 0.0, 0)
}

/// [`run_tgv`] from a lattice perturbed by `jitter · dx` (seed `seed`); the initial fields are
/// set at the perturbed positions.
pub fn run_tgv_perturbed<K: Kernel>(nx: usize, c0: f64, jitter: f64, seed: u64) -> Result<TgvRun, String> {
    run_tgv_general::<K, SigmaOne>(nx, c0, SigmaOne, Integrator::Leapfrog, jitter, seed)
}

/// Which states the Riemann-solver SPH of [`run_tgv_riemann`] takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reconstruction {
    /// i's and j's own (first order).
    None,
    /// Reconstructed (MUSCL) in the momentum equation's star pressure.
    Pressure,
    /// Reconstructed in the momentum equation and in the continuity's pressure diffusion.
    Both,
}

/// [`run_tgv`] with Riemann-solver SPH (docs `shocks.md` §3): `RiemannContinuity` and
/// `RiemannPressure::low_dissipation(eta_limiter)` in place of the σ = 1 continuity and
/// pressure and the δ-SPH diffusion (Morris viscosity and shifting as in the study), with
/// the left and right states `states`.
pub fn run_tgv_riemann<K: Kernel>(
    nx: usize,
    c0: f64,
    eta_limiter: f64,
    states: Reconstruction,
) -> Result<TgvRun, String> {
    let (particles, config, eos) = setup(nx, c0, Integrator::Leapfrog, 0.0, 0)?;
    let visc = MorrisViscosity::new(U / RE).map_err(|e| e.to_string())?;
    let pressure = RiemannPressure::<false>::low_dissipation(eta_limiter).map_err(|e| e.to_string())?;
    match states {
        Reconstruction::None => finish::<K, _>(particles, config, eos, (RiemannContinuity, pressure, visc)),
        Reconstruction::Pressure => {
            finish::<K, _>(particles, config, eos, (RiemannContinuity, pressure.reconstructed(), visc))
        }
        Reconstruction::Both => {
            let terms = (RiemannContinuityReconstructed, pressure.reconstructed(), visc);
            finish::<K, _>(particles, config, eos, terms)
        }
    }
}

/// Taylor–Green with every choice explicit.
pub fn run_tgv_general<K: Kernel, S: SigmaForm>(
    nx: usize,
    c0: f64,
    sigma: S,
    integrator: Integrator,
    jitter: f64,
    seed: u64,
) -> Result<TgvRun, String> {
    let (particles, config, eos) = setup(nx, c0, integrator, jitter, seed)?;
    let visc = MorrisViscosity::new(U / RE).map_err(|e| e.to_string())?;
    let terms = (
        Continuity(sigma),
        Pressure::<S, false>(sigma),
        visc,
        MolteniColagrossiDiffusion::new(DELTA, c0).map_err(|e| e.to_string())?,
    );
    finish::<K, _>(particles, config, eos, terms)
}

/// [`run_tgv`] (σ = 1, leapfrog) with its terms computed by the single-precision pair pass
/// (`SinglePrecision`; the study `core/single-precision`).
pub fn run_tgv_single<K: Kernel>(nx: usize, c0: f64) -> Result<TgvRun, String> {
    let (particles, config, eos) = setup(nx, c0, Integrator::Leapfrog, 0.0, 0)?;
    let visc = MorrisViscosity::new(U / RE).map_err(|e| e.to_string())?;
    let delta = MolteniColagrossiDiffusion::new(DELTA, c0).map_err(|e| e.to_string())?;
    let terms = (Continuity(SigmaOne), Pressure::<SigmaOne, false>(SigmaOne), visc, delta);
    finish::<K, _>(particles, config, eos, SinglePrecision(terms))
}

/// The vortex's particles, configuration (periodic box, shifting) and equation of state.
fn setup(
    nx: usize,
    c0: f64,
    integrator: Integrator,
    jitter: f64,
    seed: u64,
) -> Result<(Particles<DVec2>, SolverConfig<DVec2>, LinearEos), String> {
    let dx = 1.0 / nx as f64;
    let (h_over_dx, p0, shift_a) = (H_OVER_DX, 0.0, SHIFT_A);
    let k = 2.0 * PI;
    let eos = LinearEos::new(1.0, c0, p0).map_err(|e| e.to_string())?;
    let mut pts = lattice::regular(DVec2::ZERO, DVec2::ONE, dx).map_err(|e| e.to_string())?;
    if jitter > 0.0 {
        lattice::perturb(&mut pts, dx, jitter, seed);
    }
    let init: Vec<ParticleInit<DVec2>> = pts
        .iter()
        .map(|p| {
            let (x, y) = (p.x, p.y);
            let v = DVec2::new(-U * (k * x).cos() * (k * y).sin(), U * (k * x).sin() * (k * y).cos());
            let pr = -0.25 * U * U * ((2.0 * k * x).cos() + (2.0 * k * y).cos());
            let rho = eos.density(pr);
            ParticleInit { x: *p, v, m: rho * dx * dx, rho, h: h_over_dx * dx, u: 0.0 }
        })
        .collect();
    let particles = Particles::from_init(&init).map_err(|e| e.to_string())?;
    let config = SolverConfig::<DVec2> {
        domain: Domain::periodic_box(DVec2::ZERO, DVec2::ONE).map_err(|e| e.to_string())?,
        integrator,
        shifting: Some(ParticleShifting::new(shift_a, 1.0 / h_over_dx).map_err(|e| e.to_string())?),
        ..Default::default()
    };
    Ok((particles, config, eos))
}

/// Runs the vortex with `terms` and measures the decay rate's error.
fn finish<K: Kernel, T: PairTerm<DVec2>>(
    particles: Particles<DVec2>,
    config: SolverConfig<DVec2>,
    eos: LinearEos,
    terms: T,
) -> Result<TgvRun, String> {
    let (slope, wall_s, steps) = simulate::<K, _>(particles, config, eos, terms)?;
    let exact = -8.0 * PI * PI / RE;
    Ok(TgvRun { signed_error: (slope - exact) / exact.abs(), wall_s, steps })
}

/// Runs to `T_END` and fits the decay rate of the mode amplitude over t ∈ [0.1, T_END];
/// returns (rate, wall seconds, steps).
fn simulate<K: Kernel, T: PairTerm<DVec2>>(
    particles: Particles<DVec2>,
    config: SolverConfig<DVec2>,
    eos: LinearEos,
    terms: T,
) -> Result<(f64, f64, u64), String> {
    let mut solver =
        Solver::<DVec2, K, _, _, NoGhosts>::new(particles, config, eos, terms, NoGhosts).map_err(|e| e.to_string())?;
    // Amplitude of the Taylor–Green mode: the least-squares projection of the particle
    // velocities on φ(x) = (−cos kx sin ky, sin kx cos ky). Unlike √(2E_k/M) it ignores the
    // energy of particle noise and acoustic modes.
    let amp = |s: &Solver<DVec2, K, LinearEos, T, NoGhosts>| {
        let p = s.particles();
        let k = 2.0 * PI;
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..p.n_fluid() {
            let x = p.x[i];
            let phi = DVec2::new(-(k * x.x).cos() * (k * x.y).sin(), (k * x.x).sin() * (k * x.y).cos());
            num += p.m[i] * p.v[i].dot(phi);
            den += p.m[i] * phi.dot(phi);
        }
        num / den
    };
    let mut samples = vec![(0.0, amp(&solver).ln())];
    let t0 = Instant::now();
    solver.run_until(T_END, |s| samples.push((s.time(), amp(s).ln()))).map_err(|e| e.to_string())?;
    let wall_s = t0.elapsed().as_secs_f64();
    let (ts, ys): (Vec<f64>, Vec<f64>) = samples.into_iter().filter(|(t, _)| *t >= 0.1).unzip();
    let slope = line_slope(&ts, &ys);
    Ok((slope, wall_s, solver.step_count()))
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    // nx = 100 (28 s, a third of the quick studies' CI time spent on one reported point) only
    // with --full; the asserted bound is at nx = 50.
    let ns: Vec<usize> = if ctx.full { vec![25, 50, 100, 200] } else { vec![25, 50] };
    let mut errs = Vec::new();
    let mut notes = Vec::new();
    for &n in &ns {
        let r = run_tgv::<QuinticSpline>(n, C0)?;
        notes.push(format!(
            "nx = {n}: decay-rate error {:+.3}%, {} steps, {:.2} s",
            100.0 * r.signed_error,
            r.steps,
            r.wall_s
        ));
        errs.push(r.signed_error.abs());
    }
    // Riemann-solver SPH with the low-dissipation limiter (η = 3) in place of the σ = 1
    // continuity and pressure and δ-SPH: the states reconstructed in the momentum equation,
    // and in the continuity too; the first-order scheme and nx = 100 only with --full.
    let ns_riemann: Vec<usize> = ns.iter().copied().filter(|&n| ctx.full || n <= 50).collect();
    let mut riemann_series = Vec::new();
    let schemes: &[(Reconstruction, &str)] = if ctx.full {
        &[
            (Reconstruction::Pressure, "P* reconstructed"),
            (Reconstruction::Both, "P* and continuity reconstructed"),
            (Reconstruction::None, "first order"),
        ]
    } else {
        &[(Reconstruction::Pressure, "P* reconstructed"), (Reconstruction::Both, "P* and continuity reconstructed")]
    };
    for &(states, name) in schemes {
        let mut errs_riemann = Vec::new();
        for &n in &ns_riemann {
            let r = run_tgv_riemann::<QuinticSpline>(n, C0, 3.0, states)?;
            notes.push(format!(
                "Riemann-solver SPH (η = 3, {name}), nx = {n}: decay-rate error {:+.3}%, {} steps, {:.2} s",
                100.0 * r.signed_error,
                r.steps,
                r.wall_s
            ));
            errs_riemann.push(r.signed_error.abs());
        }
        riemann_series.push(Series::informational(
            format!("Riemann-solver SPH, η = 3, {name} (docs shocks.md §3)"),
            ns_riemann.iter().map(|&n| n as f64).collect(),
            errs_riemann,
        ));
    }
    let mut checks = vec![];
    let at50 = ns.iter().position(|&n| n == 50).map(|k| errs[k]).unwrap_or(f64::NAN);
    checks.push(Check::at_most("decay-rate error at nx = 50", at50, 0.01));
    checks.push(Check::at_most(
        "largest decay-rate error over the resolutions",
        errs.iter().copied().fold(0.0, f64::max),
        0.01,
    ));
    if ctx.full {
        // Halving the Mach number removes the O(Ma²) compressibility floor that limits the
        // quick series beyond nx = 50.
        let r = run_tgv::<QuinticSpline>(100, 2.0 * C0)?;
        notes.push(format!("nx = 100, c0 = 20U (Ma = 0.05): decay-rate error {:+.4}%", 100.0 * r.signed_error));
        checks.push(Check::at_most("decay-rate error at nx = 100, Ma = 0.05", r.signed_error.abs(), 2e-3));
    }
    notes.push(
        "With c0 = 10U the error settles at a few tenths of a percent from nx = 50 on: the O(Ma²) \
         compressibility error of weakly compressible SPH (at nx = 100 with c0 = 20U it drops to 0.002%, \
         `--full`). The series is therefore reported, not fitted; the 1% bounds are asserted."
            .into(),
    );
    let res: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
    Ok(Outcome {
        series: vec![Series::informational(
            "quintic spline, h = 1.2 dx, c0 = 10U, δ = 0.1, shifting A = 4 (Sun et al. 2017)",
            res,
            errs,
        )]
        .into_iter()
        .chain(riemann_series)
        .collect(),
        checks,
        notes,
        resolution_label: "nx".into(),
        error_label: "|relative decay-rate error|".into(),
    })
}
