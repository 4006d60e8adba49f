//! The r–z step against the 2D Cartesian step on the same points: a block of rings
//! (`RingLattice`, h = 1.2 Δ, the ring kernel cut at 4h = 4.8 Δ) stepped as the r–z fluid
//! (ring continuity + ring pressure), and the same positions, the same axis mirror and
//! periodic z stepped as a 2D fluid (continuity + σ = 2 pressure) with the quintic spline at
//! h = 1.6 Δ, whose cut 3h is the same 4.8 Δ: the same particle count and the same
//! neighbours, so the ratio is the ring pair's cost over the Cartesian pair's. Target of the
//! performance issue: at most 1.5×. Docs page `benchmarks.md`, "The r–z step".

use super::measure::{Stats, neighbours_per_particle, pool};
use glam::DVec2;
use serde::Serialize;
use sph_axisym::{RingContinuity, RingKernel, RingLattice, RingPressure};
use sph_core::eos::LinearEos;
use sph_core::kernel::QuinticSpline;
use sph_core::terms::{Continuity, Pressure, SigmaTwo};
use sph_core::{NoGhosts, ParticleInit, Particles, Solver, SolverConfig, TimeStepControl};
use std::time::Instant;

/// The r–z fluid of the comparison.
pub type RingFluid = Solver<DVec2, RingKernel, LinearEos, (RingContinuity, RingPressure<false>), NoGhosts>;
/// The 2D fluid on the same points and neighbours.
pub type PlaneFluid =
    Solver<DVec2, QuinticSpline, LinearEos, (Continuity<SigmaTwo>, Pressure<SigmaTwo, false>), NoGhosts>;

/// One thread count's figures.
#[derive(Clone, Debug, Serialize)]
pub struct RzRow {
    /// Rings across the radius (and along z).
    pub rings_across: usize,
    /// Particles (rings).
    pub particles: usize,
    /// Threads.
    pub threads: usize,
    /// Neighbours per particle, r–z and 2D (the same cut: equal up to the axis mirror).
    pub neighbours: [f64; 2],
    /// ns per particle-step of the r–z fluid.
    pub rz_ns: Stats,
    /// ns per particle-step of the 2D fluid.
    pub plane_ns: Stats,
    /// r–z over 2D, the median of the ratios of adjacent repetitions.
    pub ratio: Stats,
}

fn axisym_error(e: sph_axisym::AxisymError) -> String {
    e.to_string()
}

/// `n × n` rings on r ∈ (0, 1), z ∈ (0, 1) (h = 1.2 Δ) with a small radial velocity, and the
/// axis mirror with periodic z: what every case of this section steps.
fn rings(n: usize) -> Result<(Vec<ParticleInit<DVec2>>, SolverConfig<DVec2>), String> {
    let lattice = RingLattice { r_max: 1.0, z_min: 0.0, z_max: 1.0, dx: 1.0 / n as f64, eta: 1.2, rho0: 1.0, u0: 0.0 };
    let mut rings = lattice.build().map_err(axisym_error)?;
    for p in &mut rings {
        p.v = DVec2::new(1e-4 * p.x.x, 0.0);
    }
    let config = SolverConfig {
        domain: sph_axisym::axis_domain_periodic_z(0.0, 1.0).map_err(axisym_error)?,
        timestep: TimeStepControl::default(),
        ..Default::default()
    };
    Ok((rings, config))
}

/// The two solvers on `n × n` rings (r ∈ (0, 1), z periodic over the same length).
pub fn solvers(n: usize) -> Result<(RingFluid, PlaneFluid), String> {
    let ea = axisym_error;
    let e = |e: sph_core::SphError| e.to_string();
    let dx = 1.0 / n as f64;
    let (rings, config) = rings(n)?;
    let plane: Vec<ParticleInit<DVec2>> =
        rings.iter().map(|p| ParticleInit { m: dx * dx, h: 1.6 * dx, ..*p }).collect();
    let eos = LinearEos::new(1.0, 1.0, 0.0).map_err(e)?;
    let rz = Solver::new(
        sph_axisym::ring_particles(&rings).map_err(ea)?,
        config,
        eos,
        (RingContinuity, RingPressure::<false>),
        NoGhosts,
    )
    .map_err(e)?;
    let pl = Solver::new(
        Particles::from_init(&plane).map_err(e)?,
        config,
        eos,
        (Continuity(SigmaTwo), Pressure::<_, false>(SigmaTwo)),
        NoGhosts,
    )
    .map_err(e)?;
    Ok((rz, pl))
}

/// The r–z elastic solid on the same rings (`ElasticPlastic` without yield on the ring strain
/// rates, `RingContinuity` + `RingStressDivergence`), for `cargo xtask profile rz-solid`.
pub type RingSolid = Solver<
    DVec2,
    RingKernel,
    sph_core::eos::SolidEos<LinearEos>,
    (RingContinuity, sph_axisym::RingStressDivergence<false>),
    NoGhosts,
    sph_core::material::Elastic,
>;

/// [`RingSolid`] on `n × n` rings.
pub fn solid(n: usize) -> Result<RingSolid, String> {
    let e = |e: sph_core::SphError| e.to_string();
    let (rings, config) = rings(n)?;
    let moduli = sph_core::eos::ElasticModuli::from_young_poisson(1.0, 0.3).map_err(e)?;
    let eos = sph_core::eos::SolidEos::linear(1.0, moduli).map_err(e)?;
    let material = sph_core::material::Elastic::new(moduli.shear, sph_core::material::NoYield).map_err(e)?;
    Solver::with_material(
        sph_axisym::ring_particles(&rings).map_err(axisym_error)?,
        config,
        eos,
        (RingContinuity, sph_axisym::RingStressDivergence::<false>),
        NoGhosts,
        material,
    )
    .map_err(e)
}

fn ns_per_particle_step<S: FnMut() -> Result<(), String>>(n: usize, steps: usize, mut step: S) -> Result<f64, String> {
    let t0 = Instant::now();
    for _ in 0..steps {
        step()?;
    }
    Ok(1e9 * t0.elapsed().as_secs_f64() / (steps * n) as f64)
}

/// Times both on one and two threads, alternating repetition by repetition.
pub fn run(quick: bool, reps: usize) -> Result<Vec<RzRow>, String> {
    let (n, steps) = if quick { (128, 10) } else { (256, 10) };
    let (mut rz, mut pl) = solvers(n)?;
    let particles = rz.particles().n_fluid();
    let dt = Some(1e-4);
    let mut rows = Vec::new();
    for threads in [1, 2] {
        let pool = pool(threads)?;
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for rep in 0..=reps {
            let ta = pool.install(|| {
                ns_per_particle_step(particles, steps, || rz.step(dt).map(|_| ()).map_err(|e| e.to_string()))
            })?;
            let tb = pool.install(|| {
                ns_per_particle_step(particles, steps, || pl.step(dt).map(|_| ()).map_err(|e| e.to_string()))
            })?;
            if rep > 0 {
                // The first repetition warms up.
                a.push(ta);
                b.push(tb);
            }
        }
        let ratios: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x / y).collect();
        let row = RzRow {
            rings_across: n,
            particles,
            threads,
            neighbours: [neighbours_per_particle(&rz), neighbours_per_particle(&pl)],
            rz_ns: Stats::of(&a),
            plane_ns: Stats::of(&b),
            ratio: Stats::of(&ratios),
        };
        eprintln!(
            "  r–z {n}×{n} rings, {threads} thread(s): r–z {:.0} ns/particle-step, 2D {:.0} ({:.1} and {:.1} neighbours): {:.2}× (target ≤ 1.5×)",
            row.rz_ns.median, row.plane_ns.median, row.neighbours[0], row.neighbours[1], row.ratio.median
        );
        rows.push(row);
    }
    Ok(rows)
}
