//! Stability properties of short periodic runs (`cargo xtask proptest` drives them with many
//! cases; `cargo test` runs 16).
//!
//! Random but valid small periodic scenes: lattice side 12–15 (three cubic-spline supports fit the period at h/dx = 2), perturbation 0–40 % of dx,
//! h/dx ∈ [1.2, 2], c0 ∈ [5, 40] with flow speeds up to 0.1 c0, CFL ∈ [0.1, 0.5] (inside the
//! range `cargo xtask stress` finds stable), σ = 1 or 2, both integrators, 200–300 steps.
//! Every value must stay finite, every particle keep its mass bit for bit (so the total,
//! summed by id, is the initial one), and the total linear momentum must drift by
//! round-off only (relative to the momentum scale of the run).

use glam::DVec2;
use proptest::prelude::*;
use sph_core::eos::Tait;
use sph_core::kernel::CubicSpline;
use sph_core::lattice::{self, SplitMix64};
use sph_core::terms::{Continuity, MonaghanViscosity, PairTerm, Pressure, SigmaForm, SigmaOne, SigmaTwo};
use sph_core::{Domain, Integrator, NoGhosts, ParticleInit, Particles, Solver, SolverConfig, TimeStepControl};

/// Case count: `PROPTEST_CASES` when set (the property-test runner), else `default`.
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

#[derive(Clone, Copy, Debug)]
struct Scene {
    side: usize,
    jitter: f64,
    eta: f64,
    c0: f64,
    cfl: f64,
    integrator: Integrator,
    steps: usize,
    seed: u64,
}

fn terms<S: SigmaForm>(s: S) -> (Continuity<S>, Pressure<S, false>, MonaghanViscosity<false>) {
    (Continuity(s), Pressure(s), MonaghanViscosity::<false>::new(0.05, 0.0).unwrap())
}

fn run<T: PairTerm<DVec2>>(sc: Scene, terms: T) -> Result<(), TestCaseError> {
    let dx = 1.0 / sc.side as f64;
    let mut x = lattice::regular(DVec2::ZERO, DVec2::ONE, dx).unwrap();
    lattice::perturb(&mut x, dx, sc.jitter, sc.seed);
    let mut rng = SplitMix64(sc.seed ^ 0x5EED);
    let u = 0.1 * sc.c0;
    let init: Vec<_> = x
        .iter()
        .map(|&x| ParticleInit {
            x,
            v: DVec2::new(rng.symmetric(), rng.symmetric()) * u,
            m: 1000.0 * dx * dx * (1.0 + 0.1 * rng.symmetric()),
            rho: 1000.0,
            h: sc.eta * dx,
            u: 0.0,
        })
        .collect();
    let p = Particles::from_init(&init).unwrap();
    let mass_bits: Vec<u64> = p.m.iter().map(|m| m.to_bits()).collect();
    let total = p.fluid_mass();
    let p0 = p.fluid_momentum();
    let config = SolverConfig {
        domain: Domain::periodic_box(DVec2::ZERO, DVec2::ONE).unwrap(),
        integrator: sc.integrator,
        timestep: TimeStepControl { cfl: sc.cfl, ..TimeStepControl::default() },
        resort_interval: 7,
        ..SolverConfig::default()
    };
    let eos = Tait::new(1000.0, sc.c0, 7.0, 0.0).unwrap();
    let mut s = Solver::<DVec2, CubicSpline, _, _>::new(p, config, eos, terms, NoGhosts).unwrap();
    // Momentum scale: the largest Σ m|v| plus the integrated Σ m|a|.
    let sum_mv = |p: &Particles<DVec2>| (0..p.n_fluid()).map(|k| p.m[k] * p.v[k].length()).sum::<f64>();
    let mut scale = sum_mv(s.particles());
    for step in 0..sc.steps {
        let dt = s.step(None).map_err(|e| TestCaseError::fail(format!("step {step}: {e}")))?;
        let p = s.particles();
        let force: f64 = (0..p.n_fluid()).map(|k| p.m[k] * s.rates()[k].dv.length()).sum();
        scale = scale.max(sum_mv(p)) + dt * force;
    }
    let p = s.particles();
    let n = p.n_fluid();
    prop_assert_eq!(n, sc.side * sc.side);
    let mut by_id = vec![0.0; n];
    for k in 0..n {
        prop_assert!(p.x[k].is_finite() && p.v[k].is_finite(), "particle {} not finite", p.id[k]);
        prop_assert!(p.rho[k].is_finite() && p.rho[k] > 0.0 && p.p[k].is_finite() && p.c[k].is_finite());
        prop_assert_eq!(p.m[k].to_bits(), mass_bits[p.id[k] as usize], "mass of particle {} changed", p.id[k]);
        by_id[p.id[k] as usize] = p.m[k];
    }
    prop_assert_eq!(by_id.iter().sum::<f64>().to_bits(), total.to_bits());
    let drift = (p.fluid_momentum() - p0).length() / scale;
    prop_assert!(drift <= 1e-12, "momentum drift {drift:e} after {} steps", sc.steps);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(16), ..ProptestConfig::default() })]

    #[test]
    fn prop_random_periodic_scenes_stay_finite_and_conservative(
        side in 12usize..16,
        jitter in 0.0f64..0.4,
        eta in 1.2f64..2.0,
        c0 in 5.0f64..40.0,
        cfl in 0.1f64..0.5,
        leapfrog in any::<bool>(),
        sigma_two in any::<bool>(),
        steps in 200usize..300,
        seed in any::<u64>(),
    ) {
        let integrator = if leapfrog { Integrator::Leapfrog } else { Integrator::PredictorCorrector };
        let sc = Scene { side, jitter, eta, c0, cfl, integrator, steps, seed };
        if sigma_two { run(sc, terms(SigmaTwo))?; } else { run(sc, terms(SigmaOne))?; }
    }
}
