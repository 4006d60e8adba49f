//! `core/sod`: the Sod shock tube against the exact Riemann solution.

use crate::exact::riemann::{Riemann, State};
use crate::verify::{Check, Ctx, Outcome, Series, Study};
use sph_core::eos::IdealGas;
use sph_core::kernel::{CubicSpline, Kernel, QuinticSpline};
use sph_core::material::{Inviscid, Material, MorrisMonaghanSwitch};
use sph_core::terms::{
    ArtificialConductivity, MonaghanViscosity, PairTerm, Pressure, RiemannPressure, SigmaForm, SigmaTwo,
};
use sph_core::{
    Domain, GhostImage, GhostSource, Integrator, NoGhosts, ParticleInit, Particles, SmoothingLength, Solver,
    SolverConfig, TimeStepControl,
};
use std::time::Instant;

pub const STUDY: Study = Study {
    id: "core/sod",
    description: "Sod shock tube (1D ideal gas γ = 1.4, Monaghan viscosity α = 1, β = 2, summation density, adaptive h, energy equation) at t = 0.2 against the exact Riemann solution: volume-weighted L1 density error over [−0.5, 0.5], expected order about 1; and the same with Morris & Monaghan's viscosity switch (α ∈ [0.1, 1]) and consistent smoothing lengths, held to L1 ≤ 1e-3 at N = 1600, and so the shipped scene sod-shock-tube-1d.toml's set-up (a periodic double tube) at N ≈ 1500.",
    full_only: false,
    run,
};

const GAMMA: f64 = 1.4;
const T_END: f64 = 0.2;
/// The study's integrator and CFL coefficient.
const LEAPFROG_05: (Integrator, f64) = (Integrator::Leapfrog, 0.5);

/// Result of one Sod run.
pub struct SodRun {
    /// Volume-weighted L1 density error over |x| ≤ 0.5.
    pub l1: f64,
    /// Wall seconds.
    pub wall_s: f64,
    /// Steps.
    pub steps: u64,
    /// Fluid particles (the fixed end buffers excluded).
    pub particles: usize,
    /// Smallest and largest fluid density at the end.
    pub rho_range: (f64, f64),
}

/// Fixed particles at both ends of the tube: they hold the undisturbed left and right
/// states (neither wave reaches them by t = 0.2), so the fluid near the ends keeps a full
/// kernel and its smoothing length stays bounded.
/// A material's state on a buffer particle (a switch's α) is that of the fluid's end
/// particle on its side (identity images): the undisturbed state's.
#[derive(Clone, Debug)]
struct FixedBuffer(Vec<ParticleInit<f64>>, Vec<GhostImage<f64>>);

impl GhostSource<f64> for FixedBuffer {
    fn generate(&mut self, _time: f64, particles: &mut Particles<f64>) -> sph_core::Result<()> {
        let nf = particles.n_fluid();
        let end = |further: fn(f64, f64) -> bool| {
            (0..nf).fold(0, |best, k| if further(particles.x[k], particles.x[best]) { k } else { best })
        };
        let (left, right) = (end(|a, b| a < b), end(|a, b| a > b));
        self.1.clear();
        for (k, p) in self.0.iter().enumerate() {
            particles.push_ghost(k as u64, p);
            self.1.push(GhostImage { source: if p.x < 0.0 { left } else { right }, map: 1.0 });
        }
        Ok(())
    }
    fn record_images(&mut self) -> bool {
        true
    }
    fn images(&self) -> &[GhostImage<f64>] {
        &self.1
    }
}

/// Runs Sod's problem with `n` particles in [−0.5, 0.5] (equal masses: 8n/9 left, n/9
/// right). The fluid extends to ±0.75 with the same spacings, then fixed buffer particles.
pub fn run_sod<K: Kernel>(n: usize, eta: f64, integrator: Integrator) -> Result<SodRun, String> {
    run_sod_general::<K, SigmaTwo, ()>(n, eta, integrator, SigmaTwo, 0.5, ())
}

/// [`run_sod`] with Price's artificial conductivity `α_u` added (docs `shocks.md` §1).
pub fn run_sod_conductive<K: Kernel>(
    n: usize,
    eta: f64,
    integrator: Integrator,
    alpha_u: f64,
) -> Result<SodRun, String> {
    let ac = ArtificialConductivity::new(alpha_u).map_err(|e| e.to_string())?;
    run_sod_general::<K, SigmaTwo, _>(n, eta, integrator, SigmaTwo, 0.5, ac)
}

/// [`run_sod`] with the momentum and energy equations in the σ-form `sigma` (the run time
/// against error sweep of `cargo xtask bench`).
pub fn run_sod_with<K: Kernel, S: SigmaForm + 'static>(
    n: usize,
    eta: f64,
    integrator: Integrator,
    sigma: S,
) -> Result<SodRun, String> {
    run_sod_general::<K, S, ()>(n, eta, integrator, sigma, 0.5, ())
}

/// [`run_sod`] with the acoustic CFL coefficient `cfl` (the study uses 0.5).
pub fn run_sod_cfl<K: Kernel>(n: usize, eta: f64, integrator: Integrator, cfl: f64) -> Result<SodRun, String> {
    run_sod_general::<K, SigmaTwo, ()>(n, eta, integrator, SigmaTwo, cfl, ())
}

/// Sod with every choice explicit: kernel, σ-form, integrator, CFL coefficient, and a term
/// added to the pressure and the viscosity (`()` for none).
pub fn run_sod_general<K: Kernel, S: SigmaForm + 'static, X: PairTerm<f64> + 'static>(
    n: usize,
    eta: f64,
    integrator: Integrator,
    sigma: S,
    cfl: f64,
    extra: X,
) -> Result<SodRun, String> {
    let terms =
        (Pressure::<S, true>(sigma), MonaghanViscosity::<true>::new(1.0, 2.0).map_err(|e| e.to_string())?, extra);
    run_sod_terms::<K, _>(n, eta, integrator, cfl, terms)
}

/// Sod with Riemann-solver SPH (docs `shocks.md` §3) in place of the pressure and the
/// viscosity: `RiemannPressure::<true>::full()`, summation density.
pub fn run_sod_riemann<K: Kernel>(n: usize, eta: f64, integrator: Integrator) -> Result<SodRun, String> {
    run_sod_terms::<K, _>(n, eta, integrator, 0.5, (RiemannPressure::<true>::full(),))
}

/// Sod with the scene's whole term tuple given (it must carry the energy equation).
pub fn run_sod_terms<K: Kernel, T: PairTerm<f64> + 'static>(
    n: usize,
    eta: f64,
    integrator: Integrator,
    cfl: f64,
    terms: T,
) -> Result<SodRun, String> {
    let smoothing = SmoothingLength::Adaptive { eta };
    run_sod_material::<K, T, Inviscid>(n, (smoothing, integrator, cfl), terms, Inviscid)
}

/// The switch of the Sod runs: α in [0.1, 1], decay ℓ = 0.1 (Morris & Monaghan's values).
pub fn sod_switch() -> Result<MorrisMonaghanSwitch, String> {
    MorrisMonaghanSwitch::new(0.1, 1.0, 0.1).map_err(|e| e.to_string())
}

/// Sod with Morris & Monaghan's viscosity switch ([`sod_switch`], docs `shocks.md` §5): the
/// σ = 2 pressure and the switched viscosity (β = 2α, heating), leapfrog, CFL 0.5, with the
/// smoothing lengths `smoothing` (`Consistent` for a stable run, `Adaptive` shows the lag's
/// instability), the integrator and CFL coefficient given (the study: leapfrog, 0.5).
pub fn run_sod_switched<K: Kernel>(
    n: usize,
    smoothing: SmoothingLength,
    (integrator, cfl): (Integrator, f64),
) -> Result<SodRun, String> {
    let switch = sod_switch()?;
    let terms = (Pressure::<SigmaTwo, true>(SigmaTwo), switch.viscosity::<true>(2.0).map_err(|e| e.to_string())?);
    run_sod_material::<K, _, _>(n, (smoothing, integrator, cfl), terms, switch)
}

/// Sod with the terms and the material given (a switch's state beside the particles); `η`
/// is that of `smoothing` (the initial `h = η Δx`).
pub fn run_sod_material<K: Kernel, T: PairTerm<f64> + 'static, M: Material<f64>>(
    n: usize,
    (smoothing, integrator, cfl): (SmoothingLength, Integrator, f64),
    terms: T,
    material: M,
) -> Result<SodRun, String> {
    let eta = match smoothing {
        SmoothingLength::Adaptive { eta } | SmoothingLength::Consistent { eta, .. } => eta,
        SmoothingLength::Fixed => return Err("the Sod runs adapt their smoothing lengths".into()),
    };
    let nl = 8 * n / 9;
    let nr = n - nl;
    let (dxl, dxr) = (0.5 / nl as f64, 0.5 / nr as f64);
    let m = 1.0 * dxl;
    let eos = IdealGas::new(GAMMA).map_err(|e| e.to_string())?;
    let left = |x: f64| ParticleInit { x, v: 0.0, m, rho: 1.0, h: eta * dxl, u: eos.energy(1.0, 1.0) };
    let right = |x: f64| ParticleInit { x, v: 0.0, m, rho: 0.125, h: eta * dxr, u: eos.energy(0.125, 0.1) };
    let (fl, fr) = ((0.75 / dxl).round() as usize, (0.75 / dxr).round() as usize);
    let (bl, br) = ((2.0 * K::SUPPORT * eta).ceil() as usize + 1, (2.0 * K::SUPPORT * eta).ceil() as usize + 1);
    let mut init = Vec::with_capacity(fl + fr);
    init.extend((0..fl).map(|k| left(-0.5 * dxl - k as f64 * dxl)));
    init.extend((0..fr).map(|k| right(0.5 * dxr + k as f64 * dxr)));
    let mut buffer = Vec::with_capacity(bl + br);
    buffer.extend((fl..fl + bl).map(|k| left(-0.5 * dxl - k as f64 * dxl)));
    buffer.extend((fr..fr + br).map(|k| right(0.5 * dxr + k as f64 * dxr)));
    let particles = Particles::from_init(&init).map_err(|e| e.to_string())?;
    let config = SolverConfig::<f64> {
        smoothing,
        integrator,
        timestep: TimeStepControl { cfl, ..Default::default() },
        ..Default::default()
    };
    let buffer = FixedBuffer(buffer, Vec::new());
    let solver = Solver::<f64, K, _, _, FixedBuffer, M>::with_material(particles, config, eos, terms, buffer, material)
        .map_err(|e| e.to_string())?;
    finish(solver)
}

/// The set-up of the shipped scene `sod-shock-tube-1d.toml` at spacing `dx` (its test in
/// `crates/sph/tests/gas_scenes.rs` holds the file to this set-up written again): the
/// periodic double tube over [−1.2, 1.2], the left state on [−1.2, 0] and the right on
/// [0, 1.2] at spacing 8 dx (equal masses), so a mirrored problem starts at x = ±1.2 whose
/// waves stay outside [−0.5, 0.5] until after t = 0.2; the switch ([`sod_switch`]) with consistent h
/// (tolerance 1e-3), cubic spline η = 2, leapfrog, CFL 0.5.
pub fn run_sod_double_tube(dx: f64) -> Result<SodRun, String> {
    let eos = IdealGas::new(GAMMA).map_err(|e| e.to_string())?;
    let dxr = 8.0 * dx;
    let (nl, nr) = ((1.2 / dx).round() as usize, (1.2 / dxr).round() as usize);
    let at = |x: f64, spacing: f64, rho: f64, p: f64| ParticleInit {
        x,
        v: 0.0,
        m: rho * spacing,
        rho,
        h: 2.0 * spacing,
        u: eos.energy(rho, p),
    };
    let init: Vec<_> = (0..nl)
        .map(|k| at(-1.2 + (k as f64 + 0.5) * dx, dx, 1.0, 1.0))
        .chain((0..nr).map(|k| at((k as f64 + 0.5) * dxr, dxr, 0.125, 0.1)))
        .collect();
    let switch = sod_switch()?;
    let terms = (Pressure::<SigmaTwo, true>(SigmaTwo), switch.viscosity::<true>(2.0).map_err(|e| e.to_string())?);
    let config = SolverConfig::<f64> {
        domain: Domain::OPEN.with_periodic_axis(0, -1.2, 1.2).map_err(|e| e.to_string())?,
        smoothing: SmoothingLength::Consistent { eta: 2.0, tolerance: 1e-3 },
        integrator: Integrator::Leapfrog,
        timestep: TimeStepControl { cfl: 0.5, ..Default::default() },
        ..Default::default()
    };
    let particles = Particles::from_init(&init).map_err(|e| e.to_string())?;
    let solver =
        Solver::<f64, CubicSpline, _, _, NoGhosts, _>::with_material(particles, config, eos, terms, NoGhosts, switch)
            .map_err(|e| e.to_string())?;
    finish(solver)
}

/// Runs a Sod solver to t = 0.2 and measures it against the exact solution in [−0.5, 0.5].
fn finish<K, T, G, M>(mut solver: Solver<f64, K, IdealGas, T, G, M>) -> Result<SodRun, String>
where
    K: Kernel,
    T: PairTerm<f64>,
    G: GhostSource<f64>,
    M: Material<f64>,
{
    let t0 = Instant::now();
    solver.run_until(T_END, |_| {}).map_err(|e| e.to_string())?;
    // Density at the final positions (summation density of the final state).
    solver.evaluate().map_err(|e| e.to_string())?;
    let wall_s = t0.elapsed().as_secs_f64();
    let exact = Riemann::solve(State { rho: 1.0, u: 0.0, p: 1.0 }, State { rho: 0.125, u: 0.0, p: 0.1 }, GAMMA)
        .ok_or("vacuum in the Sod problem")?;
    let p = solver.particles();
    let mut l1 = 0.0;
    for k in 0..p.n_fluid() {
        let x = p.x[k];
        if x.abs() <= 0.5 {
            let rho_e = exact.sample(x / T_END).rho;
            l1 += p.m[k] / p.rho[k] * (p.rho[k] - rho_e).abs();
        }
    }
    let rho_range =
        p.rho[..p.n_fluid()].iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, &r| (a.0.min(r), a.1.max(r)));
    Ok(SodRun { l1, wall_s, steps: solver.step_count(), particles: p.n_fluid(), rho_range })
}

/// The L1 errors of a reported series, one run per resolution, each noted under `label`.
fn reported(
    ns: &[usize],
    notes: &mut Vec<String>,
    label: &str,
    run: impl Fn(usize) -> Result<SodRun, String>,
) -> Result<Vec<f64>, String> {
    ns.iter()
        .map(|&n| {
            let r = run(n)?;
            notes.push(format!("{label}, N = {n}: L1 = {:.4e}, {} steps, {:.3} s", r.l1, r.steps, r.wall_s));
            Ok(r.l1)
        })
        .collect()
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let ns: Vec<usize> = if ctx.full { vec![200, 400, 800, 1600, 3200, 6400] } else { vec![200, 400, 800, 1600] };
    let mut errs = Vec::new();
    let mut notes = Vec::new();
    let mut last_wall = 0.0;
    for &n in &ns {
        let r = run_sod::<CubicSpline>(n, 2.0, Integrator::Leapfrog)?;
        notes.push(format!(
            "N = {n}: L1 = {:.4e}, {} steps, {} fluid particles plus fixed end buffers, {:.3} s",
            r.l1, r.steps, r.particles, r.wall_s
        ));
        errs.push(r.l1);
        last_wall = r.wall_s;
        if n == 1600 {
            notes.push(format!("For scale: PySPH's best schemes reach ≈1.1e-3 at ≈1500 particles in ≈5 s; here N = 1600 gives {:.3e} in {:.3} s.", r.l1, r.wall_s));
        }
    }
    // The same with Price's artificial conductivity (α_u = 1): it smooths u across the contact,
    // where the pressure blip of the plain scheme sits.
    let errs_ac = reported(&ns, &mut notes, "with artificial conductivity α_u = 1", |n| {
        run_sod_conductive::<CubicSpline>(n, 2.0, Integrator::Leapfrog, 1.0)
    })?;
    // Riemann-solver SPH (Inutsuka's first-order scheme, β = 1): the star pressure in place
    // of P_i + P_j and the viscosity, its work in the energy equation.
    let errs_riemann = reported(&ns, &mut notes, "Riemann-solver SPH (full acoustic dissipation)", |n| {
        run_sod_riemann::<CubicSpline>(n, 2.0, Integrator::Leapfrog)
    })?;
    // The same with the left and right states reconstructed (MUSCL, minmod-limited).
    let errs_muscl = reported(&ns, &mut notes, "Riemann-solver SPH, MUSCL reconstruction", |n| {
        let terms = (RiemannPressure::<true>::full().reconstructed(),);
        run_sod_terms::<CubicSpline, _>(n, 2.0, Integrator::Leapfrog, 0.5, terms)
    })?;
    // Morris & Monaghan's switch with consistent smoothing lengths (the lagged ones of the
    // other series make the weakly damped state unstable: the series after it).
    let consistent = |eta| SmoothingLength::Consistent { eta, tolerance: 1e-3 };
    let errs_switch = reported(&ns, &mut notes, "switch, consistent h, cubic η = 2", |n| {
        run_sod_switched::<CubicSpline>(n, consistent(2.0), LEAPFROG_05)
    })?;
    // The quintic spline with the switch (the lowest error here; --full only: its runs take
    // twice the steps of the cubic's).
    let errs_quintic = if ctx.full {
        reported(&ns, &mut notes, "switch, consistent h, quintic η = 1", |n| {
            run_sod_switched::<QuinticSpline>(n, consistent(1.0), LEAPFROG_05)
        })?
    } else {
        Vec::new()
    };
    let errs_lagged = reported(&ns, &mut notes, "switch, lagged h (SmoothingLength::Adaptive), cubic η = 2", |n| {
        run_sod_switched::<CubicSpline>(n, SmoothingLength::Adaptive { eta: 2.0 }, LEAPFROG_05)
    })?;
    // The shipped scene's set-up (`sod-shock-tube-1d.toml`): the periodic double tube, the
    // issue's N ≈ 1500 at its own dx = 3.75e-4 (1333 + 167 particles in [−0.5, 0.5]).
    let tube_dx = [1.5e-3, 7.5e-4, 3.75e-4];
    let mut tube_n = Vec::new();
    let mut errs_tube = Vec::new();
    for &dx in &tube_dx {
        let r = run_sod_double_tube(dx)?;
        let n = (0.5 / dx).round() + (0.5 / (8.0 * dx)).round();
        notes.push(format!(
            "sod-shock-tube-1d.toml's set-up (periodic double tube, switch, consistent h), dx = {dx:e}, N = {n} in [−0.5, 0.5] ({} in the tube): L1 = {:.4e}, {} steps, {:.3} s",
            r.particles, r.l1, r.steps, r.wall_s
        ));
        tube_n.push(n);
        errs_tube.push(r.l1);
    }
    let tube_finest = *errs_tube.last().unwrap_or(&f64::NAN);
    let res: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
    let at_1600 = |e: &[f64]| ns.iter().position(|&n| n == 1600).map(|k| e[k]).unwrap_or(f64::NAN);
    let (finest_1600, switch_1600) = (at_1600(&errs), at_1600(&errs_switch));
    let quiet = switch_1600 / at_1600(&errs_lagged);
    Ok(Outcome {
        series: [
            Series::ordered("cubic spline, η = 2, leapfrog", res.clone(), errs, 1.0, 0.7),
            // Reported: conductivity diffuses u across the shock and the rarefaction and widens
            // the contact's density jump (docs shocks.md §1).
            Series::informational("the same with artificial conductivity α_u = 1", res.clone(), errs_ac),
            Series::informational("Riemann-solver SPH, β = 1 (docs shocks.md §3)", res.clone(), errs_riemann),
            Series::informational("Riemann-solver SPH, MUSCL reconstruction", res.clone(), errs_muscl),
            Series::ordered(
                "Morris–Monaghan switch α ∈ [0.1, 1], consistent h (docs shocks.md §5)",
                res.clone(),
                errs_switch,
                1.0,
                0.7,
            ),
            Series::informational("the switch with lagged h (unstable at N = 1600)", res.clone(), errs_lagged),
            Series::ordered("the shipped sod-shock-tube-1d.toml's set-up (periodic)", tube_n, errs_tube, 1.0, 0.7),
        ]
        .into_iter()
        .chain(ctx.full.then(|| {
            Series::informational("the switch with the quintic spline, η = 1, consistent h (--full)", res, errs_quintic)
        }))
        .collect(),
        checks: vec![
            Check::at_most("L1 density error at N = 1600", finest_1600, 2.5e-3),
            Check::at_most("L1 density error at N = 1600, switch and consistent h", switch_1600, 1.0e-3),
            Check::at_most("the same over the switch with lagged h (the lag's instability)", quiet, 0.5),
            Check::at_most("L1 density error at N ≈ 1500, sod-shock-tube-1d.toml's set-up", tube_finest, 1.0e-3),
            Check::at_most("wall seconds of the finest quick run", last_wall, 5.0),
        ],
        notes,
        resolution_label: "particles in [−0.5, 0.5]".into(),
        error_label: "L1 density error".into(),
    })
}
