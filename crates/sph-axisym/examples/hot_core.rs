//! A z-periodic column of ideal gas (γ = 5/3) with a hot core on the axis, run in r–z with
//! the ring kernel through the core solver: summation density, ring pressure with its
//! compression work, ring Monaghan viscosity with its heating, leapfrog.
//!
//! Prints the total energy (conserved to the time-integration error), the axial momentum
//! (zero to round-off) and the radius of the density peak of the cylindrical blast wave.
//!
//! `cargo run --release -p sph-axisym --example hot_core`

use sph_axisym::{
    RingKernel, RingLattice, RingMonaghanViscosity, RingPressure, axis_domain_periodic_z, ring_particles,
};
use sph_core::eos::IdealGas;
use sph_core::glam::DVec2;
use sph_core::{NoGhosts, Solver, SolverConfig, TimeStepControl};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (dx, gamma) = (1.0 / 48.0, 5.0 / 3.0);
    let lattice = RingLattice { r_max: 0.5, z_min: 0.0, z_max: 0.375, dx, eta: 1.2, rho0: 1.0, u0: 1.0 };
    let mut init = lattice.build()?;
    for p in &mut init {
        p.u = 1.0 + 20.0 * (-(p.x.x * p.x.x) / 0.005).exp(); // the hot core, r ≲ 0.07
    }
    let particles = ring_particles(&init)?;
    let config = SolverConfig {
        domain: axis_domain_periodic_z(0.0, 0.375)?,
        timestep: TimeStepControl { cfl: 0.3, ..Default::default() },
        ..Default::default()
    };
    let terms = (RingPressure::<true>, RingMonaghanViscosity::<true>::new(1.0, 2.0)?);
    let mut solver =
        Solver::<DVec2, RingKernel, _, _, NoGhosts>::new(particles, config, IdealGas::new(gamma)?, terms, NoGhosts)?;
    let energy = |s: &Solver<DVec2, RingKernel, IdealGas, _, NoGhosts>| s.particles().fluid_total_energy();
    solver.evaluate()?;
    let e0 = energy(&solver);
    for k in 1..=4 {
        solver.run_until(0.02 * k as f64, |_| {})?;
        let p = solver.particles();
        // The blast front: the density peak inside r < 0.4 (the column's free edge at r ≈ 0.5
        // expands too, into vacuum).
        let peak = (0..p.n_fluid()).filter(|&i| p.x[i].x < 0.4).max_by(|&a, &b| p.rho[a].total_cmp(&p.rho[b]));
        let front = peak.map_or(0.0, |i| p.x[i].x);
        println!(
            "t = {:.3}: {} steps, energy drift {:+.2e}, axial momentum {:+.1e}, front at r ≈ {front:.3}",
            solver.time(),
            solver.step_count(),
            energy(&solver) / e0 - 1.0,
            p.fluid_momentum().y,
        );
    }
    Ok(())
}
