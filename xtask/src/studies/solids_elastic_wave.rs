//! `solids/elastic-wave` and `solids/shear-wave`: standing elastic waves in a periodic solid;
//! their frequencies against `c_p k` and `c_s k`.

use crate::verify::{Check, Ctx, Outcome, Series, Study, line_slope, zero_crossings};
use glam::DVec2;
use sph_core::eos::{ElasticModuli, LinearEos, SolidEos};
use sph_core::kernel::{Kernel, QuinticSpline};
use sph_core::material::{Elastic, NoYield, SolidState};
use sph_core::terms::{Continuity, SigmaTwo, StressDivergence};
use sph_core::{Domain, NoGhosts, ParticleInit, Particles, Solver, SolverConfig, TimeStepControl, Vector, lattice};
use std::f64::consts::PI;
use std::time::Instant;

pub const LONGITUDINAL: Study = Study {
    id: "solids/elastic-wave",
    description: "A standing longitudinal wave v_x = A sin(2πx) in a periodic elastic solid (ElasticPlastic without yield, linear SolidEos, K = 0.5, G = 0.375, ρ0 = 1, so c_p = √((K + 4G/3)/ρ) = 1 while a fluid of the same K would give 0.71), 1D uniaxial strain and 2D plane strain, quintic spline, h = Δ, integrated continuity + stress divergence, leapfrog: the frequency from four zero crossings of the mode amplitude against c_p k, O(Δ²).",
    full_only: false,
    run: run_longitudinal,
};

pub const SHEAR: Study = Study {
    id: "solids/shear-wave",
    description: "A standing shear wave v_y = A sin(2πx) in the same 2D plane-strain solid: its frequency against c_s k = √(G/ρ) k (a fluid has no shear wave at all), O(Δ²).",
    full_only: false,
    run: run_shear,
};

const RHO0: f64 = 1.0;
const BULK: f64 = 0.5;
const SHEAR_MODULUS: f64 = 0.375;
/// h = Δ (the quintic's support 3Δ): the lattice's aliasing error of the SPH gradient sums,
/// which does not fall with Δ at fixed h/Δ, is then below the O(Δ²) error up to 160
/// particles per wavelength (Wendland C2 at h = 1.3Δ plateaus at 1–2%).
const H_OVER_DX: f64 = 1.0;
const AMPLITUDE: f64 = 1e-4;
/// Height of the 2D box (periodic; at least three kernel supports at the coarsest lattice).
const STRIP: f64 = 1.0;

/// One run: the relative frequency error, steps and wall seconds.
struct WaveRun {
    error: f64,
    steps: u64,
    wall_s: f64,
}

/// The standing-wave solid of the studies (and of the stress suite's `solids` case).
pub type WaveSolver<V, K> =
    Solver<V, K, SolidEos<LinearEos>, (Continuity<SigmaTwo>, StressDivergence), NoGhosts, Elastic>;

/// The periodic solid with `nx` particles per wavelength and `v_axis = A sin(2πx)`, in `V`'s
/// dimension (2D: a unit square), with the time-step control `timestep`.
pub fn wave_solver<V: Vector, K: Kernel>(
    nx: usize,
    axis: usize,
    timestep: TimeStepControl,
) -> Result<WaveSolver<V, K>, String> {
    let e = |e: sph_core::SphError| e.to_string();
    let dx = 1.0 / nx as f64;
    let k = 2.0 * PI;
    let hi = V::from_fn(|a| if a == 0 { 1.0 } else { STRIP });
    let init: Vec<ParticleInit<V>> = lattice::regular(V::zero(), hi, dx)
        .map_err(e)?
        .into_iter()
        .map(|x| {
            let v = V::from_fn(|a| if a == axis { AMPLITUDE * (k * x.get(0)).sin() } else { 0.0 });
            ParticleInit { x, v, m: RHO0 * dx.powi(V::DIM as i32), rho: RHO0, h: H_OVER_DX * dx, u: 0.0 }
        })
        .collect();
    let eos = SolidEos::linear(RHO0, moduli()?).map_err(e)?;
    let config =
        SolverConfig::<V> { domain: Domain::periodic_box(V::zero(), hi).map_err(e)?, timestep, ..Default::default() };
    let material = Elastic::new(SHEAR_MODULUS, NoYield).map_err(e)?;
    let terms = (Continuity(SigmaTwo), StressDivergence);
    let particles = Particles::from_init(&init).map_err(e)?;
    Solver::with_material(particles, config, eos, terms, NoGhosts, material).map_err(e)
}

/// The solid's moduli.
pub fn moduli() -> Result<ElasticModuli, String> {
    ElasticModuli::new(BULK, SHEAR_MODULUS).map_err(|e| e.to_string())
}

/// The kinetic and elastic energy of a linear solid of moduli `moduli`,
/// `Σ m (v²/2 + (P²/2K + S:S/4G)/ρ)` (out-of-plane deviator included): conserved by the
/// continuum.
pub fn linear_elastic_energy<V: Vector>(p: &Particles<V>, state: &[SolidState<V>], moduli: &ElasticModuli) -> f64 {
    (0..p.n_fluid())
        .map(|i| {
            let elastic =
                (p.p[i] * p.p[i] / (2.0 * moduli.bulk) + state[i].deviator_norm2() / (4.0 * moduli.shear)) / p.rho[i];
            p.m[i] * (0.5 * p.v[i].dot(p.v[i]) + elastic)
        })
        .sum()
}

/// [`linear_elastic_energy`] of the wave's solid.
pub fn total_energy<V: Vector, K: Kernel>(s: &WaveSolver<V, K>) -> f64 {
    let moduli = ElasticModuli { bulk: BULK, shear: SHEAR_MODULUS };
    linear_elastic_energy(s.particles(), s.state(), &moduli)
}

/// A standing wave of `nx` particles per wavelength with velocity along `axis`, in `V`'s
/// dimension; frequency error against `speed · 2π`.
fn standing_wave<V: Vector, K: Kernel>(nx: usize, axis: usize, speed: f64) -> Result<WaveRun, String> {
    let e = |e: sph_core::SphError| e.to_string();
    let k = 2.0 * PI;
    let mut solver = wave_solver::<V, K>(nx, axis, TimeStepControl::default())?;
    // The mode's amplitude: the least-squares projection of v_axis on sin(kx).
    let amplitude = |p: &Particles<V>| {
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..p.n_fluid() {
            let s = (k * p.x[i].get(0)).sin();
            num += p.m[i] * p.v[i].get(axis) * s;
            den += p.m[i] * s * s;
        }
        num / den
    };
    let omega = speed * k;
    let t_end = 4.2 * PI / omega;
    let mut samples = vec![(0.0, amplitude(solver.particles()))];
    let t0 = Instant::now();
    solver.run_until(t_end, |s| samples.push((s.time(), amplitude(s.particles())))).map_err(e)?;
    let wall_s = t0.elapsed().as_secs_f64();
    // Zero crossings (a(t) ∝ cos ωt is straight there), at (k + ½)π/ω.
    let crossings = zero_crossings(&samples);
    if crossings.len() < 4 {
        return Err(format!("nx = {nx}: {} zero crossings of the mode amplitude, 4 expected", crossings.len()));
    }
    let xs: Vec<f64> = (0..crossings.len()).map(|j| j as f64 + 0.5).collect();
    let slope = line_slope(&xs, &crossings);
    Ok(WaveRun { error: (PI / slope / omega - 1.0).abs(), steps: solver.step_count(), wall_s })
}

fn series<V: Vector>(
    label: &str,
    ns: &[usize],
    axis: usize,
    speed: f64,
    notes: &mut Vec<String>,
) -> Result<Series, String> {
    let mut errs = Vec::new();
    for &nx in ns {
        let r = standing_wave::<V, QuinticSpline>(nx, axis, speed)?;
        notes.push(format!(
            "{label}, nx = {nx}: |ω/ω_exact − 1| = {:.3e}, {} steps, {:.2} s",
            r.error, r.steps, r.wall_s
        ));
        errs.push(r.error);
    }
    Ok(Series::ordered(label, ns.iter().map(|&n| n as f64).collect(), errs, 2.0, 1.7))
}

fn finish(series: Vec<Series>, notes: Vec<String>) -> Outcome {
    let finest = series.iter().map(|s| *s.errors.last().unwrap_or(&f64::NAN)).fold(0.0, f64::max);
    Outcome {
        checks: vec![Check::at_most("frequency error at the finest resolution", finest, 5e-3)],
        series,
        notes,
        resolution_label: "particles per wavelength".into(),
        error_label: "|ω/ω_exact − 1|".into(),
    }
}

fn run_longitudinal(ctx: &Ctx) -> Result<Outcome, String> {
    let cp = moduli()?.longitudinal_speed(RHO0);
    let mut notes = Vec::new();
    let ns1: Vec<usize> = if ctx.full { vec![20, 40, 80, 160, 320] } else { vec![20, 40, 80, 160] };
    let ns2: Vec<usize> = if ctx.full { vec![16, 32, 64, 128] } else { vec![16, 32, 64] };
    let s1 = series::<f64>("1D uniaxial strain, c_p", &ns1, 0, cp, &mut notes)?;
    let s2 = series::<DVec2>("2D plane strain, c_p", &ns2, 0, cp, &mut notes)?;
    Ok(finish(vec![s1, s2], notes))
}

fn run_shear(ctx: &Ctx) -> Result<Outcome, String> {
    let mut notes = Vec::new();
    let ns: Vec<usize> = if ctx.full { vec![16, 32, 64, 128] } else { vec![16, 32, 64] };
    let s = series::<DVec2>("2D plane strain, c_s", &ns, 1, moduli()?.shear_speed(RHO0), &mut notes)?;
    Ok(finish(vec![s], notes))
}
