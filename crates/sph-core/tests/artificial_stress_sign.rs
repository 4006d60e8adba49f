//! The Gray–Monaghan–Swift artificial stress pushes a close pair of particles in tension
//! apart (and does nothing in compression).

use glam::DVec2;
use sph_core::eos::LinearEos;
use sph_core::kernel::CubicSpline;
use sph_core::material::Inviscid;
use sph_core::terms::{ArtificialStress, Continuity, PairTerm, SigmaTwo, StressDivergence};
use sph_core::{NoGhosts, ParticleInit, Particles, Solver, SolverConfig};

fn accel<T: PairTerm<DVec2>>(rho: f64, terms: T) -> DVec2 {
    let h = 1.0;
    let init: Vec<_> = [DVec2::ZERO, DVec2::new(0.8, 0.0)]
        .iter()
        .map(|&x| ParticleInit { x, v: DVec2::ZERO, m: 1.0, rho, h, u: 0.0 })
        .collect();
    let p = Particles::from_init(&init).unwrap();
    let config = SolverConfig { resort_interval: 0, ..SolverConfig::default() };
    let eos = LinearEos::new(1.0, 1.0, 0.0).unwrap();
    let mut s =
        Solver::<DVec2, CubicSpline, _, _, NoGhosts, _>::with_material(p, config, eos, terms, NoGhosts, Inviscid)
            .unwrap();
    s.evaluate().unwrap();
    let k = s.particles().index_of(0).unwrap();
    s.rates()[k].dv
}

#[test]
fn artificial_stress_pushes_a_close_pair_in_tension_apart() {
    let a = ArtificialStress::<CubicSpline>::new(0.3, 4, 1.0, 2).unwrap();
    // Tension (ρ < ρ0: P < 0): the stress pulls particle 0 (at the origin) towards +x; the
    // artificial stress pushes it towards −x.
    // (Continuity keeps the densities as set: no summation.)
    let c = Continuity(SigmaTwo);
    let plain = accel(0.9, (c, StressDivergence));
    let with = accel(0.9, (c, StressDivergence, a));
    assert!(plain.x > 0.0, "tension attracts: {plain:?}");
    assert!(with.x < plain.x, "the artificial stress repels: {with:?} vs {plain:?}");
    // Compression: no artificial stress at all.
    assert_eq!(accel(1.1, (c, StressDivergence)), accel(1.1, (c, StressDivergence, a)));
}
