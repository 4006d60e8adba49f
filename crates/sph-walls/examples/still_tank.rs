//! Still water in a tank with no-slip ghost walls: the pressure stays hydrostatic.
//! Run with `cargo run --release -p sph-walls --example still_tank`.

use sph_core::eos::{EquationOfState, Tait};
use sph_core::glam::DVec2;
use sph_core::kernel::{PairKernel, QuinticSpline};
use sph_core::terms::{Continuity, FourtakasDiffusion, MonaghanViscosity, Pressure, SigmaTwo};
use sph_core::{ParticleInit, Particles, Solver, SolverConfig, lattice};
use sph_walls::{GhostDensity, Motion, Segment, Slip, WallBody, Walls};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (depth, width, g, dx): (f64, f64, f64, f64) = (0.5, 1.0, 1.0, 0.025);
    let c0: f64 = 10.0 * (g * depth).sqrt();
    let eos = Tait::new(1.0, c0, 7.0, 0.0)?;
    let init: Vec<ParticleInit<DVec2>> = lattice::regular(DVec2::ZERO, DVec2::new(width, depth), dx)?
        .into_iter()
        .map(|x| {
            let rho = eos.density(g * (depth - x.y))?;
            Ok(ParticleInit { x, v: DVec2::ZERO, m: rho * dx * dx, rho, h: 1.2 * dx, u: 0.0 })
        })
        .collect::<Result<_, sph_core::SphError>>()?;
    let tank = WallBody::new("tank", Motion::fixed(), Slip::NoSlip)
        .with_wall(Segment::new("floor", DVec2::ZERO, DVec2::new(width, 0.0), DVec2::Y)?)
        .with_wall(Segment::new("left", DVec2::ZERO, DVec2::new(0.0, 1.0), DVec2::X)?)
        .with_wall(Segment::new("right", DVec2::new(width, 0.0), DVec2::new(width, 1.0), -DVec2::X)?);
    let gravity = DVec2::new(0.0, -g);
    let walls = Walls::new(
        <QuinticSpline as PairKernel<DVec2>>::CUTOFF,
        gravity,
        GhostDensity::Tait { rho0: 1.0, c0, gamma: 7.0 },
    )?
    .with_body(tank);
    let terms = (
        Continuity(SigmaTwo),
        Pressure::<SigmaTwo, false>(SigmaTwo),
        MonaghanViscosity::<false>::new(0.02, 0.0)?,
        FourtakasDiffusion::new(0.1, c0, 1.0, 7.0, gravity)?,
    );
    let config = SolverConfig { body_force: Some(gravity), ..Default::default() };
    let mut solver =
        Solver::<DVec2, QuinticSpline, _, _, _>::new(Particles::from_init(&init)?, config, eos, terms, walls)?;
    solver.run_until(2.0, |_| {})?;
    let p = solver.particles();
    let err = (0..p.n_fluid())
        .map(|k| (p.p[k] - eos.pressure(eos.density(g * (depth - p.x[k].y)).unwrap_or(1.0), 0.0)).abs())
        .sum::<f64>()
        / p.n_fluid() as f64
        / (g * depth);
    println!(
        "t = {:.2}: mean |p − p_hydrostatic| / ρ0 g H = {err:.2e}; ghosts: {:?}",
        solver.time(),
        solver.ghosts().stats()
    );
    Ok(())
}
