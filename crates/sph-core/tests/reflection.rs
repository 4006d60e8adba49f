//! Reflecting planes (`Domain::mirror_below`, the r = 0 axis of sph-axisym) under both
//! integrators: a force-free particle must bounce off the plane exactly, r → −r and
//! U^r → −U^r, whichever sub-step carries it across.

use glam::DVec2;
use sph_core::eos::Tait;
use sph_core::kernel::CubicSpline;
use sph_core::terms::{Pressure, SigmaTwo};
use sph_core::{Domain, Integrator, NoGhosts, ParticleInit, Particles, Solver, SolverConfig};

/// One lone particle (no neighbours, so no force) at `x` moving with `v`, one step `dt`.
fn bounce(integrator: Integrator, x: DVec2, v: DVec2, dt: f64) -> (DVec2, DVec2) {
    let init = [ParticleInit { x, v, m: 1.0, rho: 1.0, h: 0.01, u: 0.0 }];
    let config = SolverConfig {
        domain: Domain::OPEN.with_mirror_below(0, 0.0).unwrap(),
        integrator,
        resort_interval: 0,
        ..SolverConfig::default()
    };
    let mut s = Solver::<DVec2, CubicSpline, _, _>::new(
        Particles::from_init(&init).unwrap(),
        config,
        Tait::new(1.0, 10.0, 7.0, 0.0).unwrap(),
        (Pressure::<_, false>(SigmaTwo),),
        NoGhosts,
    )
    .unwrap();
    s.step(Some(dt)).unwrap();
    (s.particles().x[0], s.particles().v[0])
}

/// The bug: the predictor–corrector reflected the predicted (half-step) state but drifted the
/// corrector from the unmirrored start with the mirrored midpoint velocity, so a particle that
/// crossed the plane in the first half step ended at x0 + |v| dt with its incoming velocity.
#[test]
fn predictor_corrector_mirrors_the_start_state_at_a_plane() {
    let (x0, v0) = (DVec2::new(0.1, 0.5), DVec2::new(-1.0, 0.25));
    // Crosses in the predictor's half step (0.1 − 0.15 < 0) and the corrector's full step.
    let dt = 0.3;
    let exact_x = DVec2::new(-(0.1 - 0.3), 0.5 + 0.25 * dt);
    let exact_v = DVec2::new(1.0, 0.25);
    for integrator in [Integrator::Leapfrog, Integrator::PredictorCorrector] {
        let (x, v) = bounce(integrator, x0, v0, dt);
        assert!((x - exact_x).length() < 1e-14, "{integrator:?}: x = {x:?}, exact {exact_x:?}");
        assert!((v - exact_v).length() < 1e-14, "{integrator:?}: v = {v:?}, exact {exact_v:?}");
    }
    // Crossing only in the corrector's full step was already right; it must stay so.
    let (x, v) = bounce(Integrator::PredictorCorrector, DVec2::new(0.1, 0.5), DVec2::new(-1.0, 0.0), 0.15);
    assert!((x - DVec2::new(0.05, 0.5)).length() < 1e-14 && (v - DVec2::new(1.0, 0.0)).length() < 1e-14, "{x:?} {v:?}");
}
