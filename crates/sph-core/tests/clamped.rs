//! Clamped particles stay where they are, through steps, re-sorts and a checkpoint, while
//! their neighbours move; shifting is refused with them.

use glam::DVec2;
use sph_core::eos::LinearEos;
use sph_core::kernel::WendlandC2;
use sph_core::shifting::ParticleShifting;
use sph_core::terms::{Continuity, Pressure, SigmaTwo};
use sph_core::{NoGhosts, ParticleInit, ParticleKind, Particles, Solver, SolverConfig, lattice};

fn particles() -> Particles<DVec2> {
    let dx = 0.1;
    let init: Vec<_> = lattice::regular(DVec2::ZERO, DVec2::new(1.0, 0.5), dx)
        .unwrap()
        .into_iter()
        .map(|x| ParticleInit { x, v: DVec2::new(0.0, -0.5 * x.x), m: dx * dx, rho: 1.0, h: 1.5 * dx, u: 0.0 })
        .collect();
    Particles::from_init(&init).unwrap()
}

#[test]
fn clamped_particles_hold_their_place_through_resorts_and_restarts() {
    let mut p = particles();
    let n = p.clamp(|_, x| x.x < 0.25);
    assert_eq!(n, 10);
    let held: Vec<(u64, DVec2)> =
        (0..p.n_fluid()).filter(|&k| p.kind[k] == ParticleKind::Clamped).map(|k| (p.id[k], p.x[k])).collect();
    let config =
        SolverConfig { resort_interval: 3, body_force: Some(DVec2::new(0.0, -1.0)), ..SolverConfig::default() };
    let eos = LinearEos::new(1.0, 10.0, 0.0).unwrap();
    let terms = (Continuity(SigmaTwo), Pressure::<_, false>(SigmaTwo));
    let mut s = Solver::<DVec2, WendlandC2, _, _, NoGhosts>::new(p, config, eos, terms, NoGhosts).unwrap();
    for _ in 0..10 {
        s.step(None).unwrap();
    }
    let cp = s.checkpoint();
    let mut t = Solver::<DVec2, WendlandC2, _, _, NoGhosts>::new(particles(), config, eos, terms, NoGhosts).unwrap();
    t.restore(&cp).unwrap();
    for _ in 0..10 {
        s.step(None).unwrap();
        t.step(None).unwrap();
    }
    for solver in [&s, &t] {
        let p = solver.particles();
        assert_eq!(p.n_clamped(), 10);
        for &(id, x) in &held {
            let k = p.index_of(id).unwrap();
            assert_eq!(p.kind[k], ParticleKind::Clamped);
            assert_eq!((p.x[k], p.v[k]), (x, DVec2::ZERO), "clamped particle {id} moved");
        }
        // The others fall and drift.
        let free = (0..p.n_fluid()).find(|&k| p.kind[k] == ParticleKind::Fluid).unwrap();
        assert!(p.v[free].length() > 0.1);
    }
    assert_eq!(s.particles().x, t.particles().x, "the restart is bitwise the uninterrupted run");
}

#[test]
fn clamped_particles_refuse_shifting() {
    let mut p = particles();
    p.clamp(|k, _| k == 0);
    let config =
        SolverConfig { shifting: Some(ParticleShifting::new(4.0, 1.0 / 1.5).unwrap()), ..SolverConfig::default() };
    let eos = LinearEos::new(1.0, 10.0, 0.0).unwrap();
    let err = Solver::<DVec2, WendlandC2, _, _, NoGhosts>::new(p, config, eos, (), NoGhosts).err().unwrap();
    assert!(err.to_string().contains("`shifting`"), "{err}");
}
