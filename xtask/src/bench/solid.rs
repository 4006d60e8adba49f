//! The solid step against the fluid step: the elastic solid of `solids/elastic-wave`
//! (material stage, plain velocity gradient, state integration, `StressDivergence`)
//! and, on the same lattice, kernel and time step, the fluid (continuity + σ = 2 pressure)
//! and the fluid written as a stress divergence (`Inviscid` + `StressDivergence`); in r–z the
//! solid of `axisym/cylinder-breathing` (ring strain rates, `RingStressDivergence`) against
//! the ring fluid (ring continuity + ring pressure) on the same rings.

use super::measure::{Stats, pool};
use serde::Serialize;
use sph_core::eos::{EquationOfState, LinearEos};
use sph_core::kernel::QuinticSpline;
use sph_core::material::{Inviscid, Material};
use sph_core::terms::{Continuity, PairTerm, Pressure, SigmaTwo, StressDivergence};
use sph_core::{Domain, NoGhosts, ParticleInit, Particles, Solver, SolverConfig, TimeStepControl, Vector, lattice};
use std::f64::consts::PI;
use std::time::Instant;

/// One variant's cost.
#[derive(Clone, Debug, Serialize)]
pub struct SolidRow {
    /// Dimension and lattice.
    pub case: String,
    /// What runs.
    pub variant: String,
    /// Fluid particles.
    pub particles: usize,
    /// Threads.
    pub threads: usize,
    /// Nanoseconds per particle-step (median, min, max over repetitions).
    pub ns_per_particle_step: Stats,
    /// Median over the fluid step's median on as many threads.
    pub ratio_to_fluid: f64,
}

type Step = Box<dyn FnMut(usize) -> Result<f64, String> + Send>;

/// Named timed solvers.
type Variants = Vec<(&'static str, Step)>;

/// The timed steps of a solver (one boxed call per repetition, not per step).
fn stepper<V, K, E, T, M>(mut s: Solver<V, K, E, T, NoGhosts, M>) -> Step
where
    V: Vector,
    K: sph_core::kernel::PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V> + 'static,
    M: Material<V>,
{
    let n = s.particles().n_fluid() as f64;
    Box::new(move |steps| {
        let t0 = Instant::now();
        for _ in 0..steps {
            s.step(Some(1e-4)).map_err(|e| e.to_string())?;
        }
        Ok(1e9 * t0.elapsed().as_secs_f64() / (steps as f64 * n))
    })
}

/// The wave's lattice with the fluid's set-up (same h, masses, velocities).
fn fluid_particles<V: Vector>(nx: usize) -> Result<(Particles<V>, SolverConfig<V>), String> {
    let e = |e: sph_core::SphError| e.to_string();
    let dx = 1.0 / nx as f64;
    let init: Vec<ParticleInit<V>> = lattice::regular(V::zero(), V::splat(1.0), dx)
        .map_err(e)?
        .into_iter()
        .map(|x| {
            let v = V::from_fn(|a| if a == 0 { 1e-4 * (2.0 * PI * x.get(0)).sin() } else { 0.0 });
            ParticleInit { x, v, m: dx.powi(V::DIM as i32), rho: 1.0, h: dx, u: 0.0 }
        })
        .collect();
    let config = SolverConfig::<V> {
        domain: Domain::periodic_box(V::zero(), V::splat(1.0)).map_err(e)?,
        timestep: TimeStepControl::default(),
        ..Default::default()
    };
    Ok((Particles::from_init(&init).map_err(e)?, config))
}

fn variants<V: Vector>(nx: usize) -> Result<Variants, String> {
    let e = |e: sph_core::SphError| e.to_string();
    let solid =
        crate::studies::solids_elastic_wave::wave_solver::<V, QuinticSpline>(nx, 0, TimeStepControl::default())?;
    let eos = LinearEos::new(1.0, 1.0, 0.0).map_err(e)?;
    let (p, c) = fluid_particles::<V>(nx)?;
    let fluid = Solver::<V, QuinticSpline, _, _, NoGhosts, _>::with_material(
        p,
        c,
        eos,
        (Continuity(SigmaTwo), Pressure::<_, false>(SigmaTwo)),
        NoGhosts,
        Inviscid,
    )
    .map_err(e)?;
    let (p, c) = fluid_particles::<V>(nx)?;
    let stress_fluid = Solver::<V, QuinticSpline, _, _, NoGhosts, _>::with_material(
        p,
        c,
        eos,
        (Continuity(SigmaTwo), StressDivergence),
        NoGhosts,
        Inviscid,
    )
    .map_err(e)?;
    Ok(vec![
        ("fluid: continuity + σ = 2 pressure", stepper(fluid)),
        ("fluid as a stress: Inviscid + StressDivergence", stepper(stress_fluid)),
        ("elastic solid: ElasticPlastic + StressDivergence", stepper(solid)),
    ])
}

/// The r–z variants on a cylinder of `n` rings across its radius, uniform in z (the rings of
/// `axisym/cylinder-breathing`).
fn ring_variants(n: usize) -> Result<(Variants, usize), String> {
    use sph_axisym::{RingContinuity, RingKernel, RingLattice, RingPressure, RingStressDivergence};
    let e = |e: sph_core::SphError| e.to_string();
    let ea = |e: sph_axisym::AxisymError| e.to_string();
    let dx = 1.0 / n as f64;
    let lz = (3.0 * sph_axisym::KAPPA * 1.2).ceil() * dx;
    let lattice = RingLattice { r_max: 1.0, z_min: 0.0, z_max: lz, dx, eta: 1.2, rho0: 1.0, u0: 0.0 };
    let mut init = lattice.build().map_err(ea)?;
    for p in &mut init {
        p.v = glam::DVec2::new(1e-4 * p.x.x, 0.0);
    }
    let rings = init.len();
    let config = || -> Result<SolverConfig<glam::DVec2>, String> {
        Ok(SolverConfig {
            domain: sph_axisym::axis_domain_periodic_z(0.0, lz).map_err(ea)?,
            timestep: TimeStepControl::default(),
            ..Default::default()
        })
    };
    let moduli = sph_core::eos::ElasticModuli::from_young_poisson(1.0, 0.3).map_err(e)?;
    let particles = || sph_axisym::ring_particles(&init).map_err(ea);
    let eos = sph_core::eos::SolidEos::linear(1.0, moduli).map_err(e)?;
    let fluid = Solver::<_, RingKernel, _, _, NoGhosts, _>::with_material(
        particles()?,
        config()?,
        LinearEos::new(1.0, 1.0, 0.0).map_err(e)?,
        (RingContinuity, RingPressure::<false>),
        NoGhosts,
        Inviscid,
    )
    .map_err(e)?;
    let material = sph_core::material::Elastic::new(moduli.shear, sph_core::material::NoYield).map_err(e)?;
    let solid = Solver::<_, RingKernel, _, _, NoGhosts, _>::with_material(
        particles()?,
        config()?,
        eos,
        (RingContinuity, RingStressDivergence::<false>),
        NoGhosts,
        material,
    )
    .map_err(e)?;
    Ok((
        vec![
            ("r–z fluid: ring continuity + ring pressure", stepper(fluid)),
            ("r–z elastic solid: ElasticPlastic + RingStressDivergence", stepper(solid)),
        ],
        rings,
    ))
}

/// Times every variant in 2D and 3D on one and two threads, the variants alternating
/// repetition by repetition (the machines are noisy).
pub fn run(quick: bool, reps: usize) -> Result<Vec<SolidRow>, String> {
    let (n2, n3, nr, steps) = if quick { (64, 16, 64, 20) } else { (128, 24, 128, 40) };
    let mut rows = Vec::new();
    for threads in [1, 2] {
        let pool = pool(threads)?;
        let (rz, rings) = ring_variants(nr)?;
        for (case, mut vs, particles) in [
            (format!("2D, {n2}²"), variants::<glam::DVec2>(n2)?, n2 * n2),
            (format!("3D, {n3}³"), variants::<glam::DVec3>(n3)?, n3 * n3 * n3),
            (format!("r–z, {nr} rings across"), rz, rings),
        ] {
            let mut times = vec![Vec::new(); vs.len()];
            for rep in 0..=reps {
                for (k, (_, v)) in vs.iter_mut().enumerate() {
                    let t = pool.install(|| v(steps))?;
                    if rep > 0 {
                        times[k].push(t); // the first repetition warms up
                    }
                }
            }
            let fluid = Stats::of(&times[0]).median;
            for ((name, _), t) in vs.iter().zip(&times) {
                let st = Stats::of(t);
                eprintln!(
                    "  {case}, {threads} thread(s), {name}: {:.0} ns/particle-step ({:.2}× the fluid)",
                    st.median,
                    st.median / fluid
                );
                rows.push(SolidRow {
                    case: case.clone(),
                    variant: name.to_string(),
                    particles,
                    threads,
                    ratio_to_fluid: st.median / fluid,
                    ns_per_particle_step: st,
                });
            }
        }
    }
    Ok(rows)
}
