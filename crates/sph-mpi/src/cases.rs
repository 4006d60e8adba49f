//! The case the distributed tests run on any number of ranks besides the scene files (which
//! come through `sph::dispatch`, as in the `sph` command): a periodic Taylor–Green vortex.

use sph_core::eos::Tait;
use sph_core::glam::DVec2;
use sph_core::kernel::WendlandC2;
use sph_core::shifting::ParticleShifting;
use sph_core::terms::{AntuonoDiffusion, Continuity, MonaghanViscosity, Pressure, SigmaTwo};
use sph_core::{Domain, NoGhosts, ParticleInit, Particles, Solver, SolverConfig, lattice};

/// The Taylor–Green case's terms: continuity, the σ = 2 pressure gradient, Monaghan's
/// viscosity and Antuono's δ-SPH (which reads the renormalised density gradients, so the
/// halo's pre-pass values are tested too).
///
/// Explained in [docs: distributed.md §5](sph-docs:distributed.html#5-determinism-and-failures).
pub type TaylorGreenTerms =
    (Continuity<SigmaTwo>, Pressure<SigmaTwo, false>, MonaghanViscosity<false>, AntuonoDiffusion);

/// The Taylor–Green case's solver.
///
/// Explained in [docs: distributed.md §5](sph-docs:distributed.html#5-determinism-and-failures).
pub type TaylorGreen = Solver<DVec2, WendlandC2, Tait, TaylorGreenTerms, NoGhosts>;

/// A Taylor–Green vortex (`u = sin 2πx cos 2πy`, `v = −cos 2πx sin 2πy`) on `side²`
/// particles of the periodic unit square, the lattice jittered by 10 % of its spacing;
/// Tait water with c0 = 10, re-sorted every 5 steps; with `shifting`, Lind et al.'s particle
/// shifting (A = 2) after every step.
///
/// Explained in [docs: distributed.md §5](sph-docs:distributed.html#5-determinism-and-failures).
pub fn taylor_green(side: usize, shifting: bool) -> sph_core::Result<TaylorGreen> {
    const TWO_PI: f64 = 2.0 * core::f64::consts::PI;
    let dx = 1.0 / side as f64;
    let mut x = lattice::regular(DVec2::ZERO, DVec2::ONE, dx)?;
    lattice::perturb(&mut x, dx, 0.1, 7);
    let init: Vec<_> = x
        .iter()
        .map(|&x| ParticleInit {
            x,
            v: DVec2::new((TWO_PI * x.x).sin() * (TWO_PI * x.y).cos(), -(TWO_PI * x.x).cos() * (TWO_PI * x.y).sin()),
            m: 1000.0 * dx * dx,
            rho: 1000.0,
            h: 1.3 * dx,
            u: 0.0,
        })
        .collect();
    let domain = Domain::periodic_box(DVec2::ZERO, DVec2::ONE)?;
    let shifting = if shifting { Some(ParticleShifting::new(2.0, 1.0 / 1.3)?) } else { None };
    let config = SolverConfig { domain, resort_interval: 5, shifting, ..SolverConfig::default() };
    let terms = (
        Continuity(SigmaTwo),
        Pressure::<_, false>(SigmaTwo),
        MonaghanViscosity::<false>::new(0.1, 0.0)?,
        AntuonoDiffusion::new(0.1, 10.0)?,
    );
    let eos = Tait::new(1000.0, 10.0, 7.0, 0.0)?;
    Solver::new(Particles::from_init(&init)?, config, eos, terms, NoGhosts)
}
