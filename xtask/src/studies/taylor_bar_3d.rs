//! The Taylor bar of `axisym/taylor-bar` in 3D Cartesian: a quarter of the bar between two
//! symmetry planes (free-slip ghost walls at x = 0 and y = 0) on the rigid frictionless wall
//! z = 0, the r–z run's cross-check.

use super::axisym_taylor_bar::{BarResult, TaylorBar, bar_shape};
use glam::DVec3;
use sph_core::eos::{ElasticModuli, LinearEos, SolidEos};
use sph_core::kernel::{PairKernel, WendlandC2};
use sph_core::material::{ElasticPlastic, LinearHardening};
use sph_core::terms::{Continuity, MonaghanViscosity, SigmaTwo, StressDivergence};
use sph_core::{ParticleInit, Particles, Solver, SolverConfig, lattice};
use sph_walls::{GhostDensity, Motion, Rectangle, Slip, WallBody, Walls};
use std::time::Instant;

/// `h/Δ` of the 3D run (Wendland C2, support 2h = 3Δ).
const ETA_3D: f64 = 1.5;

/// The quarter bar with `n` particles across the radius (`Δ = R/n`).
pub(crate) fn run_3d(bar: &TaylorBar, n: usize) -> Result<BarResult, String> {
    let e = |e: sph_core::SphError| e.to_string();
    let ew = |e: sph_walls::WallError| e.to_string();
    let dx = bar.radius / n as f64;
    let nz = (bar.length / dx).round();
    let hi = DVec3::new(bar.radius, bar.radius, nz * dx);
    let init: Vec<ParticleInit<DVec3>> = lattice::regular(DVec3::ZERO, hi, dx)
        .map_err(e)?
        .into_iter()
        .filter(|x| x.x.hypot(x.y) <= bar.radius)
        .map(|x| ParticleInit {
            x,
            v: DVec3::new(0.0, 0.0, -bar.speed),
            m: bar.rho0 * dx * dx * dx,
            rho: bar.rho0,
            h: ETA_3D * dx,
            u: 0.0,
        })
        .collect();
    let particles = Particles::from_init(&init).map_err(e)?;
    let moduli = ElasticModuli::from_young_poisson(bar.young, bar.poisson).map_err(e)?;
    let eos = SolidEos::<LinearEos>::linear(bar.rho0, moduli).map_err(e)?;
    let flow = LinearHardening::new(bar.yield_stress, bar.hardening_modulus()).map_err(e)?;
    let material = ElasticPlastic::new(moduli.shear, flow).map_err(e)?;
    let terms = (Continuity(SigmaTwo), StressDivergence, MonaghanViscosity::<false>::new(1.0, 2.0).map_err(e)?);
    // The rigid wall and the two symmetry planes: free-slip mirrors, all three.
    let (wide, tall) = (6.0 * bar.radius, 2.0 * bar.length);
    let plane = |name: &str, u: DVec3, v: DVec3, normal: DVec3| Rectangle::new(name, DVec3::ZERO, u, v, normal);
    let body = WallBody::new("bar walls", Motion::fixed(), Slip::FreeSlip)
        .with_wall(plane("wall", DVec3::X * wide, DVec3::Y * wide, DVec3::Z).map_err(ew)?)
        .with_wall(plane("symmetry x = 0", DVec3::Y * wide, DVec3::Z * tall, DVec3::X).map_err(ew)?)
        .with_wall(plane("symmetry y = 0", DVec3::X * wide, DVec3::Z * tall, DVec3::Y).map_err(ew)?);
    let cutoff = <WendlandC2 as PairKernel<DVec3>>::CUTOFF;
    let walls = Walls::new(cutoff, DVec3::ZERO, GhostDensity::Mirror).map_err(ew)?.with_body(body);
    let mut s: Solver<DVec3, WendlandC2, _, _, _, _> =
        Solver::with_material(particles, SolverConfig::default(), eos, terms, walls, material).map_err(e)?;
    let kinetic0 = s.particles().fluid_kinetic_energy();
    let t0 = Instant::now();
    while s.step_towards(bar.t_end).map_err(e)?.is_some() {}
    let wall_s = t0.elapsed().as_secs_f64();
    let p = s.particles();
    let nf = p.n_fluid();
    let (length, foot_radius) = bar_shape((0..nf).map(|k| (p.x[k].z, p.x[k].x.hypot(p.x[k].y))), dx);
    Ok(BarResult {
        length,
        foot_radius,
        max_plastic_strain: s.state().iter().map(|st| st.plastic_strain).fold(0.0, f64::max),
        rings: nf,
        steps: s.step_count(),
        wall_s,
        profile: Vec::new(),
        kinetic_left: p.fluid_kinetic_energy() / kinetic0,
    })
}
