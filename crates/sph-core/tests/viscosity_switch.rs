//! The Morris–Monaghan viscosity switch (`MorrisMonaghanSwitch`, `SwitchedViscosity`) and
//! the consistent smoothing lengths it needs (`SmoothingLength::Consistent`), docs
//! `shocks.md` §5.
//!
//! A switched viscosity that read the wrong particle's α, or averaged it one-sidedly, would
//! break the equality with the fixed viscosity or the momentum balance below; a switch whose
//! rate had the wrong sign or scale would miss its closed-form value; and smoothing lengths
//! that lag the particles by a step grow a grid-scale instability in a gas at rest.

use glam::DVec2;
use sph_core::eos::{IdealGas, Tait};
use sph_core::kernel::{CubicSpline, WendlandC2};
use sph_core::material::{Material, MorrisMonaghanSwitch, ParticleAt, SwitchState};
use sph_core::solver::PairPass;
use sph_core::terms::{MonaghanViscosity, Pressure, Rate, SigmaTwo};
use sph_core::{
    Domain, Integrator, Matrix, NoGhosts, ParticleInit, Particles, SmoothingLength, Solver, SolverConfig,
    TimeStepControl, Vector,
};

mod common;
use common::particles;

fn bits(r: &[Rate<DVec2>]) -> Vec<u64> {
    r.iter().flat_map(|r| [r.drho.to_bits(), r.du.to_bits(), r.dv.x.to_bits(), r.dv.y.to_bits()]).collect()
}

/// With every particle at one α, the switched viscosity is the fixed one with that α and
/// β = 2α, bit for bit, from both sides of each pair and from one.
#[test]
fn a_switch_at_one_alpha_is_the_fixed_viscosity() {
    for pass in [PairPass::Auto, PairPass::BothSides] {
        let cfg = || SolverConfig::<DVec2> { domain: Domain::OPEN, pair_pass: pass, ..Default::default() };
        let eos = Tait::new(1.0, 20.0, 7.0, 0.0).unwrap();
        let switch = MorrisMonaghanSwitch::new(0.1, 2.0, 0.1).unwrap();
        let terms = (Pressure::<SigmaTwo, true>(SigmaTwo), switch.viscosity::<true>(2.0).unwrap());
        let mut switched = Solver::<DVec2, WendlandC2, _, _, _, _>::with_material(
            particles::<DVec2>(0.05, 1.3),
            cfg(),
            eos,
            terms,
            NoGhosts,
            switch,
        )
        .unwrap();
        switched.state_mut().iter_mut().for_each(|s| s.alpha = 0.7);
        switched.evaluate().unwrap();
        let fixed_terms = (Pressure::<SigmaTwo, true>(SigmaTwo), MonaghanViscosity::<true>::new(0.7, 1.4).unwrap());
        let mut fixed =
            Solver::<DVec2, WendlandC2, _, _, _>::new(particles::<DVec2>(0.05, 1.3), cfg(), eos, fixed_terms, NoGhosts)
                .unwrap();
        fixed.evaluate().unwrap();
        assert_eq!(bits(switched.rates()), bits(fixed.rates()), "{pass:?}");
    }
}

/// With a different α on every particle the pair's `α_ij` is symmetric: the total momentum
/// rate vanishes to round-off, and the heating is the viscosity's work (total energy rate 0).
#[test]
fn a_switched_viscosity_conserves_momentum_and_energy() {
    let eos = IdealGas::new(1.4).unwrap();
    let switch = MorrisMonaghanSwitch::new(0.1, 1.0, 0.1).unwrap();
    let terms = (Pressure::<SigmaTwo, true>(SigmaTwo), switch.viscosity::<true>(2.0).unwrap());
    let mut p = particles::<DVec2>(0.05, 1.3);
    p.u.iter_mut().for_each(|u| *u = 2.5);
    let cfg = SolverConfig::<DVec2> { domain: Domain::OPEN, ..Default::default() };
    let mut s = Solver::<DVec2, CubicSpline, _, _, _, _>::with_material(p, cfg, eos, terms, NoGhosts, switch).unwrap();
    for (k, st) in s.state_mut().iter_mut().enumerate() {
        st.alpha = 0.1 + 0.9 * ((k * 37) % 101) as f64 / 100.0;
    }
    s.evaluate().unwrap();
    let p = s.particles();
    let (mut momentum, mut energy, mut scale) = (DVec2::ZERO, 0.0, 0.0);
    for (k, r) in s.rates().iter().enumerate() {
        momentum += r.dv * p.m[k];
        energy += p.m[k] * (p.v[k].dot(r.dv) + r.du);
        scale += p.m[k] * r.dv.length();
    }
    assert!(momentum.length() < 1e-13 * scale, "momentum rate {momentum} of {scale}");
    assert!(energy.abs() < 1e-12 * scale, "energy rate {energy} of {scale}");
}

/// The switch's rate in closed form: source `max(−∇·v, 0)(α_max − α)` minus the decay
/// `(α − α_min) ℓ c/h`, and the state held in `[α_min, α_max]`.
#[test]
fn the_switch_rate_is_its_source_minus_its_decay() {
    let m = MorrisMonaghanSwitch::new(0.1, 1.0, 0.1).unwrap();
    let state = SwitchState { alpha: 0.5 };
    let mut at = ParticleAt::<DVec2, SwitchState> {
        rho: 1.0,
        p: 1.0,
        c: 2.0,
        u: 0.0,
        h: 0.1,
        velocity_gradient: <DVec2 as Vector>::Matrix::identity() * -1.0,
        out_of_plane_strain_rate: 0.0,
        density_gradient: DVec2::ZERO,
        renormalisation: <DVec2 as Vector>::Matrix::identity(),
        state: &state,
    };
    // ∇·v = −2: source 2 · 0.5 = 1; decay 0.4 · 0.1 · 2 / 0.1 = 0.8.
    let (sigma, rate) = Material::<DVec2>::evaluate(&m, &at);
    assert!((rate.alpha - 0.2).abs() < 1e-14, "{}", rate.alpha);
    assert_eq!(sigma, <DVec2 as Vector>::Matrix::identity() * -1.0);
    // Expanding (∇·v = +2, with a ring's hoop entry adding 1): decay alone.
    at.velocity_gradient = <DVec2 as Vector>::Matrix::identity();
    at.out_of_plane_strain_rate = 1.0;
    let (_, rate) = Material::<DVec2>::evaluate(&m, &at);
    assert!((rate.alpha + 0.8).abs() < 1e-14, "{}", rate.alpha);
    // A cold gas (c = 0) keeps its α: no division by zero.
    at.c = 0.0;
    assert_eq!(Material::<DVec2>::evaluate(&m, &at).1.alpha, 0.0);
    for (a, held) in [(-0.3, 0.1), (0.4, 0.4), (1.7, 1.0)] {
        let mut s = SwitchState { alpha: a };
        Material::<DVec2>::constrain(&m, &mut s);
        assert_eq!(s.alpha, held);
    }
    assert_eq!(Material::<DVec2>::initial_state(&m).alpha, 0.1);
}

/// The largest speed of a 1D periodic ideal gas at rest (ρ = 1, P = 1) after `t_end`, its
/// velocities seeded with noise of 1e-8, under Monaghan's viscosity α = 0.3, β = 0.6.
fn noise_after(smoothing: SmoothingLength, t_end: f64) -> f64 {
    let n = 1000;
    let dx = 1.0 / n as f64;
    let eos = IdealGas::new(1.4).unwrap();
    let mut seed: u64 = 12345;
    let init: Vec<_> = (0..n)
        .map(|k| {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let r = (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            ParticleInit {
                x: (k as f64 + 0.5) * dx,
                v: 1e-8 * r,
                m: dx,
                rho: 1.0,
                h: 2.0 * dx,
                u: eos.energy(1.0, 1.0),
            }
        })
        .collect();
    let config = SolverConfig::<f64> {
        smoothing,
        integrator: Integrator::Leapfrog,
        timestep: TimeStepControl { cfl: 0.5, ..Default::default() },
        domain: Domain::periodic_box(0.0, 1.0).unwrap(),
        ..Default::default()
    };
    let terms = (Pressure::<SigmaTwo, true>(SigmaTwo), MonaghanViscosity::<true>::new(0.3, 0.6).unwrap());
    let p = Particles::from_init(&init).unwrap();
    let mut s = Solver::<f64, CubicSpline, _, _, _>::new(p, config, eos, terms, NoGhosts).unwrap();
    while s.time() < t_end {
        s.step(None).unwrap();
    }
    s.particles().v[..n].iter().fold(0.0f64, |a, v| a.max(v.abs()))
}

/// Regression: smoothing lengths set from the last evaluation's summation density lag the
/// particles by a step, and the lag drives a grid-scale mode that a weak viscosity does not
/// damp (the Sod tube with the switch went to L1 ≈ 1e-2 at N = 1600 with them). Iterated to
/// their densities, the same gas stays at rest.
#[test]
fn lagged_smoothing_lengths_grow_noise_that_consistent_ones_do_not() {
    let t_end = 0.3;
    let lagged = noise_after(SmoothingLength::Adaptive { eta: 2.0 }, t_end);
    let consistent = noise_after(SmoothingLength::Consistent { eta: 2.0, tolerance: 1e-6 }, t_end);
    assert!(consistent < 1e-7, "consistent h: noise grew to {consistent:e}");
    assert!(lagged > 1e3 * consistent, "lagged h: noise {lagged:e}, consistent {consistent:e}");
}

#[test]
fn bad_switches_and_tolerances_are_refused_by_name() {
    let e = MorrisMonaghanSwitch::new(0.5, 0.2, 0.1).unwrap_err().to_string();
    assert!(e.contains("alpha_max") && e.contains("0.2"), "{e}");
    let e = MorrisMonaghanSwitch::new(0.1, 1.0, 0.0).unwrap_err().to_string();
    assert!(e.contains("decay"), "{e}");
    let e = MorrisMonaghanSwitch::new(-0.1, 1.0, 0.1).unwrap_err().to_string();
    assert!(e.contains("alpha_min"), "{e}");
    let eos = IdealGas::new(1.4).unwrap();
    let p = Particles::from_init(&[ParticleInit { x: 0.0, v: 0.0, m: 1.0, rho: 1.0, h: 1.0, u: 1.0 }]).unwrap();
    let config = SolverConfig::<f64> {
        smoothing: SmoothingLength::Consistent { eta: 1.2, tolerance: 1.5 },
        ..Default::default()
    };
    let terms = (Pressure::<SigmaTwo, true>(SigmaTwo),);
    let e = Solver::<f64, CubicSpline, _, _, _>::new(p, config, eos, terms, NoGhosts).err().unwrap().to_string();
    assert!(e.contains("tolerance") && e.contains("1.5"), "{e}");
}

/// A switched run with consistent smoothing lengths (iterations to a tolerance, a maximum over
/// the particles) gives the same bits on any number of threads.
#[test]
fn a_switched_run_with_consistent_lengths_has_the_same_bits_on_any_thread_count() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let eos = IdealGas::new(1.4).unwrap();
            let switch = MorrisMonaghanSwitch::new(0.1, 1.0, 0.1).unwrap();
            let terms = (Pressure::<SigmaTwo, true>(SigmaTwo), switch.viscosity::<true>(2.0).unwrap());
            let mut p = particles::<DVec2>(0.04, 1.3);
            p.u.iter_mut().for_each(|u| *u = 2.5);
            let config = SolverConfig::<DVec2> {
                domain: Domain::periodic_box(DVec2::ZERO, DVec2::ONE).unwrap(),
                smoothing: SmoothingLength::Consistent { eta: 1.3, tolerance: 1e-6 },
                ..Default::default()
            };
            let mut s = Solver::<DVec2, WendlandC2, _, _, _, _>::with_material(p, config, eos, terms, NoGhosts, switch)
                .unwrap();
            for _ in 0..20 {
                s.step(None).unwrap();
            }
            let p = s.particles();
            let n = p.n_fluid();
            let mut b: Vec<u64> =
                (0..n).flat_map(|k| [p.x[k].x.to_bits(), p.h[k].to_bits(), p.u[k].to_bits()]).collect();
            b.extend(s.state()[..n].iter().map(|st| st.alpha.to_bits()));
            b
        })
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
}
