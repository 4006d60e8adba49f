//! Exact conservation of the symmetric pair terms, on random particle configurations.
//!
//! For random positions (2D and 3D, open box, variable h), random densities, masses and
//! velocities, one right-hand side ([`Solver::evaluate`]) must give
//! - linear momentum: `|Σ m_i a_i| ≈ 0` at round-off relative to `Σ m_i |a_i|`, for
//!   `(Continuity, Pressure, MonaghanViscosity, MorrisViscosity)` in the σ = 2, σ = 1 and
//!   general σ = 1.5 forms, and for the stress-divergence term;
//! - the stress-divergence term with `σ = −P I` equal to the σ = 2 pressure term;
//! - the general `Sigma(σ)` form equal to its special cases σ = 2 and σ = 1;
//! - total energy for an ideal gas with the energy-conserving pressure and artificial
//!   viscosity terms: `Σ m_i (v_i·a_i + du_i/dt) ≈ 0` at round-off.
//!
//! And over short periodic runs (≈200 particles, 20 steps, random lattice jitter,
//! h/Δx ∈ [1.1, 1.6], c0 ∈ [5, 20], both integrators): every value stays finite, every
//! particle keeps its mass bit for bit (so the total is exact), and the total momentum
//! drifts by round-off only.

use glam::{DVec2, DVec3};
use proptest::prelude::*;
use sph_core::eos::{EquationOfState, IdealGas, Tait};
use sph_core::kernel::{CubicSpline, Kernel, QuinticSpline, WendlandC2};
use sph_core::lattice::{self, SplitMix64};
use sph_core::material::{Inviscid, Material, Newtonian};
use sph_core::solver::total_force;
use sph_core::terms::{
    ArtificialConductivity, Continuity, MonaghanViscosity, MorrisViscosity, PairTerm, Pressure, Rate,
    RiemannContinuity, RiemannContinuityReconstructed, RiemannPressure, Sigma, SigmaForm, SigmaOne, SigmaTwo,
    StressDivergence, StressDivergenceWithWork,
};
use sph_core::{Domain, Integrator, NoGhosts, ParticleInit, Particles, Solver, SolverConfig, Vector};

/// Case count: `PROPTEST_CASES` when set (the property-test runner), else `default`.
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

/// Relative round-off allowed for a sum of O(n²) pair contributions in f64.
const TOL: f64 = 1e-13;

/// A random configuration in the unit box: `n` particles, smoothing lengths in
/// `[h_lo, 2 h_lo)`, densities ρ0 (1 ± 10 %), masses ±50 %, velocities in `[−1, 1)^d`,
/// energies in `[0.5, 1.5)`.
fn random_particles<V: Vector>(n: usize, h_lo: f64, rho0: f64, seed: u64) -> Particles<V> {
    let mut rng = SplitMix64(seed);
    let init: Vec<_> = (0..n)
        .map(|_| ParticleInit {
            x: V::from_fn(|_| rng.next_f64()),
            v: V::from_fn(|_| rng.symmetric()),
            m: rho0 * h_lo.powi(V::DIM as i32) * (0.5 + rng.next_f64()),
            rho: rho0 * (1.0 + 0.1 * rng.symmetric()),
            h: h_lo * (1.0 + rng.next_f64()),
            u: 0.5 + rng.next_f64(),
        })
        .collect();
    Particles::from_init(&init).unwrap()
}

/// One right-hand side of `terms` on `particles` with the material `material` (open box, no
/// body force).
fn evaluate<V, K, E, T, M>(particles: Particles<V>, eos: E, terms: T, material: M) -> Solver<V, K, E, T, NoGhosts, M>
where
    V: Vector,
    K: Kernel,
    E: EquationOfState,
    T: PairTerm<V>,
    M: Material<V>,
{
    let config = SolverConfig { resort_interval: 0, ..SolverConfig::default() };
    let mut s =
        Solver::<V, K, E, T, NoGhosts, M>::with_material(particles, config, eos, terms, NoGhosts, material).unwrap();
    s.evaluate().unwrap();
    s
}

/// `|Σ m a|` and `Σ m |a|` of the last evaluation.
fn momentum_residual<V, K, E, T, M>(s: &Solver<V, K, E, T, NoGhosts, M>) -> (f64, f64)
where
    V: Vector,
    K: Kernel,
    E: EquationOfState,
    T: PairTerm<V>,
    M: Material<V>,
{
    let p = s.particles();
    let scale: f64 = (0..p.n_fluid()).map(|k| p.m[k] * s.rates()[k].dv.norm()).sum();
    (total_force(p, s.rates()).norm(), scale)
}

fn check_momentum<V, K, T, M>(n: usize, h_lo: f64, c0: f64, seed: u64, terms: T, material: M)
where
    V: Vector,
    K: Kernel,
    T: PairTerm<V>,
    M: Material<V>,
{
    let eos = Tait::new(1000.0, c0, 7.0, 0.0).unwrap();
    let s = evaluate::<V, K, _, T, M>(random_particles::<V>(n, h_lo, 1000.0, seed), eos, terms, material);
    let (res, scale) = momentum_residual(&s);
    assert!(res <= TOL * scale, "{}D {terms:?}: |Σ m a| = {res:e}, Σ m|a| = {scale:e}", V::DIM);
    assert!(s.rates().iter().all(|r| r.dv.is_finite() && r.drho.is_finite()));
}

/// The four σ-family terms of a weakly compressible scene.
fn wcsph_terms<S: SigmaForm>(s: S) -> (Continuity<S>, Pressure<S, false>, MonaghanViscosity, MorrisViscosity) {
    (Continuity(s), Pressure(s), MonaghanViscosity::new(0.1, 0.2).unwrap(), MorrisViscosity::new(1e-2).unwrap())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(64), ..ProptestConfig::default() })]

    #[test]
    fn prop_momentum_sigma_two(n in 10usize..80, h in 0.08f64..0.15, c0 in 1.0f64..50.0, seed in any::<u64>()) {
        check_momentum::<DVec2, CubicSpline, _, _>(n, h, c0, seed, wcsph_terms(SigmaTwo), Inviscid);
        check_momentum::<DVec3, CubicSpline, _, _>(n + 20, 1.5 * h, c0, seed, wcsph_terms(SigmaTwo), Inviscid);
    }

    #[test]
    fn prop_momentum_sigma_one(n in 10usize..80, h in 0.08f64..0.15, c0 in 1.0f64..50.0, seed in any::<u64>()) {
        check_momentum::<DVec2, WendlandC2, _, _>(n, h, c0, seed, wcsph_terms(SigmaOne), Inviscid);
        check_momentum::<DVec3, WendlandC2, _, _>(n + 20, 1.5 * h, c0, seed, wcsph_terms(SigmaOne), Inviscid);
    }

    #[test]
    fn prop_momentum_sigma_general(
        n in 10usize..80, h in 0.08f64..0.15, c0 in 1.0f64..50.0, sigma in 0.5f64..2.5, seed in any::<u64>()
    ) {
        check_momentum::<DVec2, QuinticSpline, _, _>(n, 0.7 * h, c0, seed, wcsph_terms(Sigma(1.5)), Inviscid);
        check_momentum::<DVec3, CubicSpline, _, _>(n + 20, 1.5 * h, c0, seed, wcsph_terms(Sigma(1.5)), Inviscid);
        check_momentum::<DVec2, CubicSpline, _, _>(n, h, c0, seed, wcsph_terms(Sigma(sigma)), Inviscid);
    }

    /// Each term alone, so a non-conserving term cannot hide behind a larger one.
    #[test]
    fn prop_momentum_each_term_alone(n in 10usize..60, h in 0.08f64..0.15, seed in any::<u64>()) {
        let sp = Inviscid;
        check_momentum::<DVec2, CubicSpline, _, _>(n, h, 10.0, seed, (Pressure::<_, false>(SigmaTwo),), sp);
        check_momentum::<DVec2, CubicSpline, _, _>(n, h, 10.0, seed, (Pressure::<_, false>(SigmaOne),), sp);
        check_momentum::<DVec2, CubicSpline, _, _>(n, h, 10.0, seed, (Pressure::<_, false>(Sigma(1.5)),), sp);
        check_momentum::<DVec2, CubicSpline, _, _>(n, h, 10.0, seed, (MonaghanViscosity::<false>::new(1.0, 2.0).unwrap(),), sp);
        check_momentum::<DVec2, CubicSpline, _, _>(n, h, 10.0, seed, (MorrisViscosity::new(0.1).unwrap(),), sp);
        check_momentum::<DVec3, CubicSpline, _, _>(n + 20, 1.5 * h, 10.0, seed, (MorrisViscosity::new(0.1).unwrap(),), sp);
        check_momentum::<DVec2, CubicSpline, _, _>(n, h, 10.0, seed, (StressDivergence,), sp);
        check_momentum::<DVec3, CubicSpline, _, _>(n + 20, 1.5 * h, 10.0, seed, (StressDivergence,), sp);
        let newton = Newtonian::new(5.0).unwrap();
        check_momentum::<DVec2, CubicSpline, _, _>(n, h, 10.0, seed, (StressDivergence,), newton);
        check_momentum::<DVec3, CubicSpline, _, _>(n + 20, 1.5 * h, 10.0, seed, (StressDivergence,), newton);
    }

    /// `StressDivergence` with `σ = −P I` is the σ = 2 pressure term, particle by particle.
    #[test]
    fn prop_stress_divergence_of_pressure_is_sigma_two(
        n in 10usize..80, h in 0.08f64..0.15, c0 in 1.0f64..50.0, seed in any::<u64>()
    ) {
        fn compare<V: Vector>(n: usize, h: f64, c0: f64, seed: u64) {
            let eos = Tait::new(1000.0, c0, 7.0, 0.0).unwrap();
            let p = random_particles::<V>(n, h, 1000.0, seed);
            let a = evaluate::<V, CubicSpline, _, _, _>(p.clone(), eos, (StressDivergence,), Inviscid);
            let b = evaluate::<V, CubicSpline, _, _, _>(p, eos, (Pressure::<_, false>(SigmaTwo),), Inviscid);
            assert_rates_close(a.rates(), b.rates(), "StressDivergence(−P I) vs Pressure<SigmaTwo>");
        }
        compare::<DVec2>(n, h, c0, seed);
        compare::<DVec3>(n + 20, 1.5 * h, c0, seed);
    }

    /// `Sigma(2.0)` is `SigmaTwo` and `Sigma(1.0)` is `SigmaOne`, in the pressure and
    /// continuity sums (with integrated, non-uniform densities).
    #[test]
    fn prop_general_sigma_matches_special_cases(
        n in 10usize..80, h in 0.08f64..0.15, c0 in 1.0f64..50.0, seed in any::<u64>()
    ) {
        let eos = Tait::new(1000.0, c0, 7.0, 0.0).unwrap();
        let sp = Inviscid;
        let p = random_particles::<DVec2>(n, h, 1000.0, seed);
        let two = |s| (Continuity(s), Pressure::<_, false>(s));
        let a = evaluate::<DVec2, CubicSpline, _, _, _>(p.clone(), eos, two(Sigma(2.0)), sp);
        let b = evaluate::<DVec2, CubicSpline, _, _, _>(p.clone(), eos, (Continuity(SigmaTwo), Pressure::<_, false>(SigmaTwo)), sp);
        assert_rates_close(a.rates(), b.rates(), "Sigma(2.0) vs SigmaTwo");
        let a = evaluate::<DVec2, CubicSpline, _, _, _>(p.clone(), eos, two(Sigma(1.0)), sp);
        let b = evaluate::<DVec2, CubicSpline, _, _, _>(p, eos, (Continuity(SigmaOne), Pressure::<_, false>(SigmaOne)), sp);
        assert_rates_close(a.rates(), b.rates(), "Sigma(1.0) vs SigmaOne");
    }

    /// The σ-family weights are those of seed eqs. 45–46:
    /// `(ρ_i/ρ_j)^{2−σ}` and `(1/(ρ_i^σ ρ_j^{2−σ}), 1/(ρ_i^{2−σ} ρ_j^σ))`.
    #[test]
    fn prop_sigma_weights_follow_eq_46(ri in 500.0f64..2000.0, rj in 500.0f64..2000.0, sigma in 0.0f64..3.0) {
        let (inv_i, inv_j) = (1.0 / ri, 1.0 / rj);
        let (wi, wj) = Sigma(sigma).pressure_weights(ri, rj, inv_i, inv_j);
        let ei = 1.0 / (ri.powf(sigma) * rj.powf(2.0 - sigma));
        let ej = 1.0 / (ri.powf(2.0 - sigma) * rj.powf(sigma));
        prop_assert!((wi - ei).abs() <= 1e-12 * ei, "σ={}: weight of P_i {} vs {}", sigma, wi, ei);
        prop_assert!((wj - ej).abs() <= 1e-12 * ej, "σ={}: weight of P_j {} vs {}", sigma, wj, ej);
        let c = Sigma(sigma).continuity_weight(ri, rj, inv_j);
        let ec = (ri / rj).powf(2.0 - sigma);
        prop_assert!((c - ec).abs() <= 1e-12 * ec);
        let (ti, tj) = SigmaTwo.pressure_weights(ri, rj, inv_i, inv_j);
        prop_assert!((ti - 1.0 / (ri * ri)).abs() <= 1e-15 * ti && (tj - 1.0 / (rj * rj)).abs() <= 1e-15 * tj);
        let (oi, oj) = SigmaOne.pressure_weights(ri, rj, inv_i, inv_j);
        prop_assert_eq!(oi, oj);
        prop_assert!((oi - 1.0 / (ri * rj)).abs() <= 1e-15 * oi);
        prop_assert!((SigmaOne.continuity_weight(ri, rj, inv_j) - ri / rj).abs() <= 1e-15 * ri / rj);
    }

    /// Ideal gas with `Pressure<_, true>` and `MonaghanViscosity<true>`: the kinetic power
    /// `Σ m v·a` is returned exactly as internal-energy growth `Σ m du/dt`.
    #[test]
    fn prop_energy_conservation_ideal_gas(
        n in 10usize..80, h in 0.08f64..0.15, gamma in 1.1f64..1.7, seed in any::<u64>()
    ) {
        let eos = IdealGas::new(gamma).unwrap();
        check_energy::<DVec2, _>(n, h, eos, seed, (Pressure::<_, true>(SigmaTwo), MonaghanViscosity::<true>::new(1.0, 2.0).unwrap()));
        check_energy::<DVec3, _>(n + 20, 1.5 * h, eos, seed, (Pressure::<_, true>(SigmaTwo), MonaghanViscosity::<true>::new(1.0, 2.0).unwrap()));
        check_energy::<DVec2, _>(n, h, eos, seed, (Pressure::<_, true>(SigmaOne), MonaghanViscosity::<true>::new(0.5, 1.0).unwrap()));
        check_energy::<DVec2, _>(n, h, eos, seed, (Pressure::<_, true>(Sigma(1.5)), MonaghanViscosity::<true>::new(0.5, 1.0).unwrap()));
        // With integrated density the instantaneous balance holds as well.
        check_energy::<DVec2, _>(n, h, eos, seed, (Continuity(SigmaTwo), Pressure::<_, true>(SigmaTwo), MonaghanViscosity::<true>::new(1.0, 2.0).unwrap()));
    }

    /// Price's artificial conductivity only moves internal energy between particles: with it
    /// the balance of the ideal gas still holds pair by pair (2D and 3D, both pair passes).
    #[test]
    fn prop_artificial_conductivity_conserves_energy(
        n in 10usize..80, h in 0.08f64..0.15, gamma in 1.1f64..1.7, alpha_u in 0.1f64..3.0, seed in any::<u64>()
    ) {
        let eos = IdealGas::new(gamma).unwrap();
        let ac = ArtificialConductivity::new(alpha_u).unwrap();
        check_energy::<DVec2, _>(n, h, eos, seed, (Pressure::<_, true>(SigmaTwo), MonaghanViscosity::<true>::new(1.0, 2.0).unwrap(), ac));
        check_energy::<DVec3, _>(n + 20, 1.5 * h, eos, seed, (Pressure::<_, true>(SigmaTwo), ac));
        check_energy::<DVec2, _>(n, h, eos, seed, (ac,));
    }

    /// Riemann-solver SPH (docs shocks.md §3): `P*` is symmetric in i ↔ j, so momentum is
    /// conserved with and without the limiter (with its continuity, Tait); the star state's
    /// work `2P*(v_i − v*)·∇W` returns the kinetic power as internal energy (ideal gas,
    /// `v*` symmetric), also with the left and right states reconstructed. Without relative motion the star pressure is the mean pressure: the
    /// momentum equation is then the σ = 1 pressure term.
    #[test]
    fn prop_riemann_sph_conserves_momentum_and_energy(
        n in 10usize..80, h in 0.08f64..0.15, c0 in 1.0f64..50.0, gamma in 1.1f64..1.7, eta in 0.5f64..6.0,
        seed in any::<u64>()
    ) {
        let low = RiemannPressure::<false>::low_dissipation(eta).unwrap();
        check_momentum::<DVec2, WendlandC2, _, _>(n, h, c0, seed, (RiemannContinuity, low), Inviscid);
        check_momentum::<DVec3, CubicSpline, _, _>(n + 20, 1.5 * h, c0, seed, (RiemannContinuity, RiemannPressure::<false>::full()), Inviscid);
        let eos = IdealGas::new(gamma).unwrap();
        check_energy::<DVec2, _>(n, h, eos, seed, (RiemannPressure::<true>::full(),));
        check_energy::<DVec3, _>(n + 20, 1.5 * h, eos, seed, (RiemannPressure::<true>::low_dissipation(eta).unwrap(),));
        // The reconstructed (MUSCL) states keep both.
        let muscl = RiemannPressure::<true>::full().reconstructed();
        check_energy::<DVec2, _>(n, h, eos, seed, (muscl,));
        check_momentum::<DVec3, CubicSpline, _, _>(n + 20, 1.5 * h, c0, seed, (RiemannContinuityReconstructed, muscl), Inviscid);
        let mut p = random_particles::<DVec2>(n, h, 1.0, seed);
        p.v.iter_mut().for_each(|v| *v = DVec2::ZERO);
        let a = evaluate::<DVec2, CubicSpline, _, _, _>(p.clone(), eos, (RiemannPressure::<true>::full(),), Inviscid);
        let b = evaluate::<DVec2, CubicSpline, _, _, _>(p, eos, (Pressure::<_, true>(SigmaOne),), Inviscid);
        assert_rates_close(a.rates(), b.rates(), "RiemannPressure at rest vs Pressure<SigmaOne>");
    }

    /// `StressDivergenceWithWork` returns the power of a full stress tensor (here a Newtonian
    /// one, deviatoric part included) as internal energy, and with `σ = −P I` it moves the
    /// particles as the σ = 2 pressure term.
    #[test]
    fn prop_stress_work_conserves_energy(
        n in 10usize..80, h in 0.08f64..0.15, gamma in 1.1f64..1.7, seed in any::<u64>()
    ) {
        let eos = IdealGas::new(gamma).unwrap();
        let newton = Newtonian::new(0.3).unwrap();
        check_energy_with::<DVec2, _, _>(n, h, eos, seed, (StressDivergenceWithWork,), newton);
        check_energy_with::<DVec3, _, _>(n + 20, 1.5 * h, eos, seed, (StressDivergenceWithWork,), newton);
        let p = random_particles::<DVec2>(n, h, 1.0, seed);
        let a = evaluate::<DVec2, CubicSpline, _, _, _>(p.clone(), eos, (StressDivergenceWithWork,), Inviscid);
        let b = evaluate::<DVec2, CubicSpline, _, _, _>(p, eos, (Pressure::<_, true>(SigmaTwo),), Inviscid);
        // The accelerations agree; the energies are two conserving splits of one work (the
        // pair-averaged ½(P_i/ρ_i² + P_j/ρ_j²) here, P_i/ρ_i² in `Pressure`).
        assert_rates_close(a.rates(), b.rates(), "StressDivergenceWithWork(−P I) vs Pressure<SigmaTwo, true>");
    }
}

fn assert_rates_close<V: Vector>(a: &[Rate<V>], b: &[Rate<V>], what: &str) {
    assert_eq!(a.len(), b.len());
    let scale = a.iter().map(|r| r.dv.norm()).fold(0.0f64, f64::max);
    let dscale = a.iter().map(|r| r.drho.abs()).fold(0.0f64, f64::max);
    for (k, (ra, rb)) in a.iter().zip(b).enumerate() {
        assert!((ra.dv - rb.dv).norm() <= 1e-12 * scale, "{what}: particle {k}: {:?} vs {:?}", ra.dv, rb.dv);
        assert!((ra.drho - rb.drho).abs() <= 1e-12 * dscale, "{what}: particle {k}: dρ {} vs {}", ra.drho, rb.drho);
    }
}

fn check_energy<V: Vector, T: PairTerm<V>>(n: usize, h: f64, eos: IdealGas, seed: u64, terms: T) {
    check_energy_with(n, h, eos, seed, terms, Inviscid);
}

fn check_energy_with<V: Vector, T: PairTerm<V>, M: Material<V>>(
    n: usize,
    h: f64,
    eos: IdealGas,
    seed: u64,
    terms: T,
    material: M,
) {
    let s = evaluate::<V, CubicSpline, _, T, _>(random_particles::<V>(n, h, 1.0, seed), eos, terms, material);
    let p = s.particles();
    let mut de = 0.0;
    let mut scale = 0.0;
    for k in 0..p.n_fluid() {
        let r = s.rates()[k];
        let kin = p.m[k] * p.v[k].dot(r.dv);
        let int = p.m[k] * r.du;
        de += kin + int;
        scale += kin.abs() + int.abs();
    }
    assert!(de.abs() <= TOL * scale, "{}D {terms:?}: dE/dt = {de:e}, scale {scale:e}", V::DIM);
    let (res, fscale) = momentum_residual(&s);
    assert!(res <= TOL * fscale, "{}D {terms:?}: |Σ m a| = {res:e}, Σ m|a| = {fscale:e}", V::DIM);
}

/// Deterministic spot check on a random configuration of moderate size (300 particles),
/// with every term at once.
#[test]
fn momentum_on_a_larger_random_configuration() {
    let p = random_particles::<DVec2>(300, 0.05, 1000.0, 123);
    let s = evaluate::<DVec2, CubicSpline, _, _, _>(
        p,
        Tait::new(1000.0, 20.0, 7.0, 0.0).unwrap(),
        (
            Continuity(SigmaTwo),
            Pressure::<_, false>(SigmaTwo),
            MonaghanViscosity::<false>::new(0.1, 0.2).unwrap(),
            MorrisViscosity::new(1e-3).unwrap(),
            StressDivergence,
        ),
        Newtonian::new(1.0).unwrap(),
    );
    let (res, scale) = momentum_residual(&s);
    assert!(res <= TOL * scale, "|Σ m a| = {res:e}, Σ m|a| = {scale:e}");
}

/// Short periodic weakly compressible run; checks finiteness, exact mass and momentum to
/// round-off. Returns the relative momentum drift.
fn periodic_run(side: usize, eta: f64, c0: f64, jitter: f64, integrator: Integrator, seed: u64) -> f64 {
    let dx = 1.0 / side as f64;
    let mut x = lattice::regular(DVec2::ZERO, DVec2::ONE, dx).unwrap();
    lattice::perturb(&mut x, dx, jitter, seed);
    let mut rng = SplitMix64(seed ^ 0xC0FFEE);
    let u = 0.05 * c0;
    let init: Vec<_> = x
        .iter()
        .map(|&x| ParticleInit {
            x,
            v: DVec2::new(rng.symmetric(), rng.symmetric()) * u,
            m: 1000.0 * dx * dx * (1.0 + 0.2 * rng.symmetric()),
            rho: 1000.0,
            h: eta * dx,
            u: 0.0,
        })
        .collect();
    let p = Particles::from_init(&init).unwrap();
    let mass_by_id: Vec<u64> = p.m.iter().map(|m| m.to_bits()).collect();
    let total_mass = p.fluid_mass();
    let p0 = p.fluid_momentum();
    let config = SolverConfig {
        domain: Domain::periodic_box(DVec2::ZERO, DVec2::ONE).unwrap(),
        integrator,
        resort_interval: 7,
        ..SolverConfig::default()
    };
    let terms =
        (Continuity(SigmaTwo), Pressure::<_, false>(SigmaTwo), MonaghanViscosity::<false>::new(0.1, 0.0).unwrap());
    let eos = Tait::new(1000.0, c0, 7.0, 0.0).unwrap();
    let mut s = Solver::<DVec2, CubicSpline, _, _>::new(p, config, eos, terms, NoGhosts).unwrap();
    // Round-off scale: the largest Σ m|v| plus the integrated Σ m|a|.
    let sum_mv = |p: &Particles<DVec2>| (0..p.n_fluid()).map(|k| p.m[k] * p.v[k].length()).sum::<f64>();
    let mut scale = sum_mv(s.particles());
    for _ in 0..20 {
        let dt = s.step(None).unwrap();
        let p = s.particles();
        let force: f64 = (0..p.n_fluid()).map(|k| p.m[k] * s.rates()[k].dv.length()).sum();
        scale = scale.max(sum_mv(p)) + dt * force;
    }
    let p = s.particles();
    let n = p.n_fluid();
    assert_eq!(n, side * side);
    for k in 0..n {
        assert!(p.x[k].is_finite() && p.v[k].is_finite(), "particle {} not finite", p.id[k]);
        assert!(p.rho[k].is_finite() && p.rho[k] > 0.0 && p.p[k].is_finite() && p.c[k].is_finite());
        assert!(p.x[k].cmpge(DVec2::ZERO).all() && p.x[k].cmplt(DVec2::ONE).all(), "not wrapped: {:?}", p.x[k]);
        assert!(s.rates()[k].dv.is_finite() && s.rates()[k].drho.is_finite());
        // Every particle keeps its own mass, bit for bit.
        assert_eq!(p.m[k].to_bits(), mass_by_id[p.id[k] as usize], "mass of particle {} changed", p.id[k]);
    }
    // Summed in the original (id) order, the total is bitwise the initial one.
    let mut by_id = vec![0.0; n];
    for k in 0..n {
        by_id[p.id[k] as usize] = p.m[k];
    }
    assert_eq!(by_id.iter().sum::<f64>().to_bits(), total_mass.to_bits());
    assert!((p.fluid_mass() - total_mass).abs() <= 1e-15 * n as f64 * total_mass);
    let drift = (p.fluid_momentum() - p0).length() / scale;
    assert!(
        drift <= 1e-13,
        "momentum drift {drift:e} (|ΔP| = {:e}, scale {scale:e})",
        (p.fluid_momentum() - p0).length()
    );
    drift
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(48), ..ProptestConfig::default() })]

    #[test]
    fn prop_periodic_run_conserves_mass_and_momentum(
        side in 10usize..15,
        eta in 1.1f64..1.6,
        c0 in 5.0f64..20.0,
        jitter in 0.0f64..0.2,
        leapfrog in any::<bool>(),
        seed in any::<u64>(),
    ) {
        let integrator = if leapfrog { Integrator::Leapfrog } else { Integrator::PredictorCorrector };
        periodic_run(side, eta, c0, jitter, integrator, seed);
    }
}
