//! A decaying shear wave in a periodic box: the laminar (Morris) viscosity against the exact
//! decay `u(t) = U e^{−ν k² t}`. Run with `cargo run --release -p sph-core --example shear_wave`.

use sph_core::eos::LinearEos;
use sph_core::glam::DVec2;
use sph_core::kernel::QuinticSpline;
use sph_core::terms::{Continuity, MorrisViscosity, Pressure, SigmaOne};
use sph_core::{Domain, NoGhosts, ParticleInit, Particles, Solver, SolverConfig, lattice};
use std::f64::consts::PI;

fn main() -> Result<(), sph_core::SphError> {
    let (n, u0, nu, c0) = (40usize, 0.01, 0.05, 1.0);
    let dx = 1.0 / n as f64;
    let k = 2.0 * PI;
    let init: Vec<ParticleInit<DVec2>> = lattice::regular(DVec2::ZERO, DVec2::ONE, dx)?
        .into_iter()
        .map(|x| ParticleInit {
            x,
            v: DVec2::new(u0 * (k * x.y).sin(), 0.0),
            m: dx * dx,
            rho: 1.0,
            h: 1.2 * dx,
            u: 0.0,
        })
        .collect();
    let config = SolverConfig { domain: Domain::periodic_box(DVec2::ZERO, DVec2::ONE)?, ..Default::default() };
    let terms = (Continuity(SigmaOne), Pressure::<SigmaOne, false>(SigmaOne), MorrisViscosity::new(nu)?);
    let eos = LinearEos::new(1.0, c0, 0.0)?;
    let mut solver = Solver::<DVec2, QuinticSpline, _, _, NoGhosts>::new(
        Particles::from_init(&init)?,
        config,
        eos,
        terms,
        NoGhosts,
    )?;
    let amplitude = |s: &Solver<DVec2, QuinticSpline, LinearEos, _, NoGhosts>| {
        (2.0 * s.particles().fluid_kinetic_energy() / s.particles().fluid_mass()).sqrt() * 2f64.sqrt()
    };
    println!("{:>8} {:>12} {:>12}", "t", "SPH u_max", "exact");
    for t_out in [0.1, 0.2, 0.3, 0.4, 0.5] {
        solver.run_until(t_out, |_| {})?;
        println!(
            "{:8.3} {:12.6e} {:12.6e}",
            solver.time(),
            amplitude(&solver),
            u0 * (-nu * k * k * solver.time()).exp()
        );
    }
    Ok(())
}
