//! Checkpoint and restart: a run stopped, checkpointed, restored into a fresh solver and
//! continued gives bitwise the same state as the uninterrupted run (rapier-style snapshot
//! round-trip). Covers both integrators, a resort boundary and the cached leapfrog rates.

use glam::DVec2;
use sph_core::eos::Tait;
use sph_core::kernel::WendlandC2;
use sph_core::terms::{Continuity, MonaghanViscosity, Pressure, SigmaTwo};
use sph_core::{Domain, Integrator, NoGhosts, ParticleInit, Particles, Solver, SolverConfig, lattice};

type Terms = (Continuity<SigmaTwo>, Pressure<SigmaTwo, false>, MonaghanViscosity<false>);

fn solver(integrator: Integrator) -> Solver<DVec2, WendlandC2, Tait, Terms, NoGhosts> {
    let dx = 1.0 / 24.0;
    let mut x = lattice::regular(DVec2::ZERO, DVec2::ONE, dx).unwrap();
    lattice::perturb(&mut x, dx, 0.1, 5);
    let tau = 2.0 * core::f64::consts::PI;
    let init: Vec<_> = x
        .iter()
        .map(|&x| ParticleInit {
            x,
            v: DVec2::new((tau * x.y).sin(), (tau * x.x).cos()) * 0.5,
            m: dx * dx,
            rho: 1.0,
            h: 1.3 * dx,
            u: 0.0,
        })
        .collect();
    let config = SolverConfig {
        domain: Domain::periodic_box(DVec2::ZERO, DVec2::ONE).unwrap(),
        integrator,
        resort_interval: 7,
        ..Default::default()
    };
    let terms = (
        Continuity(SigmaTwo),
        Pressure::<SigmaTwo, false>(SigmaTwo),
        MonaghanViscosity::<false>::new(0.05, 0.0).unwrap(),
    );
    Solver::new(Particles::from_init(&init).unwrap(), config, Tait::new(1.0, 10.0, 7.0, 0.0).unwrap(), terms, NoGhosts)
        .unwrap()
}

fn bits(s: &Solver<DVec2, WendlandC2, Tait, Terms, NoGhosts>) -> Vec<u64> {
    let p = s.particles();
    let mut out = vec![s.time().to_bits(), s.step_count()];
    out.extend(p.id.iter().copied());
    for v in p.x.iter().chain(&p.v) {
        out.extend([v.x.to_bits(), v.y.to_bits()]);
    }
    out.extend(p.rho.iter().map(|r| r.to_bits()));
    out
}

#[test]
fn restart_is_bitwise_identical() {
    for integrator in [Integrator::Leapfrog, Integrator::PredictorCorrector] {
        let mut straight = solver(integrator);
        for _ in 0..30 {
            straight.step(None).unwrap();
        }
        let mut first = solver(integrator);
        for _ in 0..13 {
            first.step(None).unwrap();
        }
        let cp = first.checkpoint();
        drop(first);
        let mut second = solver(integrator);
        second.restore(&cp).unwrap();
        for _ in 13..30 {
            second.step(None).unwrap();
        }
        assert_eq!(bits(&second), bits(&straight), "{integrator:?}");
    }
}

/// Regression guard for the reason checkpoints carry the rates: restarting from the
/// particles alone recomputes the leapfrog's first kick at the corrected state and departs
/// from the uninterrupted run.
#[test]
fn a_restart_without_the_cached_rates_differs() {
    let mut straight = solver(Integrator::Leapfrog);
    for _ in 0..20 {
        straight.step(None).unwrap();
    }
    let mut first = solver(Integrator::Leapfrog);
    for _ in 0..10 {
        first.step(None).unwrap();
    }
    let mut cp = first.checkpoint();
    cp.rates = None;
    let mut second = solver(Integrator::Leapfrog);
    second.restore(&cp).unwrap();
    for _ in 10..20 {
        second.step(None).unwrap();
    }
    assert_ne!(bits(&second), bits(&straight));
}
