//! The r–z solid in the core solver: the material stage reads the ring strain rates (seed
//! eqs. 182–185 through `RingKernel`'s velocity-gradient hook), the stress divergence
//! conserves z-momentum and, with the stress's work, total energy, and with a pressure alone
//! it is the ring pressure term.

mod common;

use common::random_rings;
use glam::{DMat2, DVec2};
use sph_axisym::strain::gradient_pair;
use sph_axisym::{
    KAPPA, RingContinuity, RingKernel, RingPair, RingPressure, RingStressDivergence, axis_domain, ring_particles,
};
use sph_core::eos::{IdealGas, SolidEos};
use sph_core::lattice::SplitMix64;
use sph_core::material::{Elastic, Inviscid, Material, ParticleAt, State};
use sph_core::{NoGhosts, Solver, SolverConfig};

/// The velocity gradient a material sees, recorded as its state's rate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Gradient([f64; 5]);

impl State<DVec2> for Gradient {
    const FIELDS: &'static [&'static str] = &["l_rr", "l_rz", "l_zr", "l_zz", "hoop"];
    fn component(&self, k: usize) -> f64 {
        self.0[k]
    }
    fn from_components(c: &[f64]) -> Self {
        Gradient(core::array::from_fn(|k| c[k]))
    }
    fn advance(&self, rate: &Self, dt: f64) -> Self {
        Gradient(core::array::from_fn(|k| self.0[k] + rate.0[k] * dt))
    }
    fn mirror(&self, _q: &DMat2) -> Self {
        *self
    }
}

#[derive(Clone, Copy, Debug)]
struct Recorder;

impl Material<DVec2> for Recorder {
    type State = Gradient;
    const NEEDS_VELOCITY_GRADIENT: bool = true;
    const RENORMALISED_VELOCITY_GRADIENT: bool = false;
    fn evaluate(&self, at: &ParticleAt<'_, DVec2, Gradient>) -> (DMat2, Gradient) {
        let l = at.velocity_gradient;
        (
            DMat2::IDENTITY * -at.p,
            Gradient([l.x_axis.x, l.y_axis.x, l.x_axis.y, l.y_axis.y, at.out_of_plane_strain_rate]),
        )
    }
}

/// Regression for the padding lanes: the pre-pass's lane sums gave a ring kernel's padding
/// lanes (the target itself) a non-zero gradient, which a radial kernel's is not.
#[test]
fn the_material_stage_reads_the_ring_strain_rates() {
    let init = random_rings(160, 7);
    let particles = ring_particles(&init).unwrap();
    let config = SolverConfig { domain: axis_domain(), ..Default::default() };
    let eos = IdealGas::new(1.4).unwrap();
    let mut solver = Solver::<DVec2, RingKernel, _, _, NoGhosts, Recorder>::with_material(
        particles,
        config,
        eos,
        (RingContinuity, RingStressDivergence::<false>),
        NoGhosts,
        Recorder,
    )
    .unwrap();
    solver.evaluate().unwrap();
    let p = solver.particles();
    let rates = solver.state_rates();
    let mut worst = 0.0f64;
    for i in 0..p.n_fluid() {
        let (mut want, mut size) = ([0.0; 5], 0.0);
        for j in 0..p.len() {
            let x_ij = p.x[i] - p.x[j];
            let h = 0.5 * (p.h[i] + p.h[j]);
            if x_ij.length_squared() > (KAPPA * h).powi(2) {
                continue;
            }
            let rp = RingPair::new(p.x[i].x, p.x[j].x, x_ij.y, h);
            let g = gradient_pair(&rp, p.x[i].x, p.x[j].x, x_ij.y, p.v[i], p.v[j], p.m[j] / p.rho[j]);
            for (w, e) in want.iter_mut().zip([g.rr, g.rz, g.zr, g.zz, g.tt]) {
                *w += e;
                size += e.abs();
            }
        }
        for (k, w) in want.iter().enumerate() {
            let e = (rates[i].0[k] - w).abs() / size.max(1e-300);
            assert!(e < 1e-13, "ring {i}, {}: {} vs {w}", Gradient::FIELDS[k], rates[i].0[k]);
            worst = worst.max(e);
        }
    }
    assert!(worst < 1e-13);
}

fn solid_solver(n: usize, seed: u64) -> SolidSolver {
    solid_solver_with(n, seed, sph_core::PairPass::Auto)
}

type SolidSolver = Solver<
    DVec2,
    RingKernel,
    SolidEos<sph_core::eos::LinearEos>,
    (RingContinuity, RingStressDivergence<true>),
    NoGhosts,
    Elastic,
>;

fn solid_solver_with(n: usize, seed: u64, pair_pass: sph_core::PairPass) -> SolidSolver {
    let init = random_rings(n, seed);
    let particles = ring_particles(&init).unwrap();
    let config = SolverConfig { domain: axis_domain(), pair_pass, ..Default::default() };
    let moduli = sph_core::eos::ElasticModuli::from_young_poisson(3.0, 0.3).unwrap();
    let eos = SolidEos::linear(1.0, moduli).unwrap();
    let material = Elastic::new(moduli.shear, sph_core::material::NoYield).unwrap();
    let terms = (RingContinuity, RingStressDivergence::<true>);
    let mut solver = Solver::with_material(particles, config, eos, terms, NoGhosts, material).unwrap();
    let mut rng = SplitMix64(seed ^ 0xabc);
    for s in solver.state_mut() {
        let (a, b, c) = (rng.symmetric(), rng.symmetric(), rng.symmetric());
        s.deviator = DMat2::from_cols(DVec2::new(a, b), DVec2::new(b, c));
    }
    solver
}

/// The solid's stress divergence visits each pair of fluid rings once, its j side from the
/// swapped pair (`RingLanes::swapped`): the rates of the pass from both sides, to round-off.
#[test]
fn each_solid_ring_pair_once_is_both_sides() {
    for seed in [4, 41] {
        let mut once = solid_solver_with(150, seed, sph_core::PairPass::Auto);
        let mut both = solid_solver_with(150, seed, sph_core::PairPass::BothSides);
        once.evaluate().unwrap();
        both.evaluate().unwrap();
        for (k, (a, b)) in once.rates().iter().zip(both.rates()).enumerate() {
            let scale = b.dv.length() + b.du.abs() + b.drho.abs();
            let d = (a.dv - b.dv).length() + (a.du - b.du).abs() + (a.drho - b.drho).abs();
            assert!(d < 1e-13 * scale, "seed {seed}, ring {k}: {a:?} vs {b:?}");
        }
    }
}

#[test]
fn the_solid_conserves_z_momentum_and_total_energy() {
    for seed in [3, 17, 29] {
        let mut solver = solid_solver(150, seed);
        solver.evaluate().unwrap();
        let (p, r) = (solver.particles(), solver.rates());
        let (mut pz, mut pz_size, mut e, mut e_size) = (0.0, 0.0, 0.0, 0.0);
        for k in 0..p.n_fluid() {
            pz += p.m[k] * r[k].dv.y;
            pz_size += (p.m[k] * r[k].dv.y).abs();
            e += p.m[k] * (p.v[k].dot(r[k].dv) + r[k].du);
            e_size += p.m[k] * (p.v[k].dot(r[k].dv).abs() + r[k].du.abs());
        }
        assert!(pz_size > 0.0 && e_size > 0.0);
        assert!(pz.abs() < 1e-13 * pz_size, "seed {seed}: Σ m a_z = {pz:e} of {pz_size:e}");
        assert!(e.abs() < 1e-13 * e_size, "seed {seed}: dE/dt = {e:e} of {e_size:e}");
    }
}

#[test]
fn with_a_pressure_alone_the_stress_divergence_is_the_ring_pressure_term() {
    let init = random_rings(120, 5);
    let config = SolverConfig { domain: axis_domain(), ..Default::default() };
    let eos = IdealGas::new(5.0 / 3.0).unwrap();
    let mut stress = Solver::<DVec2, RingKernel, _, _, NoGhosts, Inviscid>::with_material(
        ring_particles(&init).unwrap(),
        config,
        eos,
        (RingContinuity, RingStressDivergence::<true>),
        NoGhosts,
        Inviscid,
    )
    .unwrap();
    let mut pressure = Solver::<DVec2, RingKernel, _, _, NoGhosts>::new(
        ring_particles(&init).unwrap(),
        config,
        eos,
        (RingContinuity, RingPressure::<true>),
        NoGhosts,
    )
    .unwrap();
    stress.evaluate().unwrap();
    pressure.evaluate().unwrap();
    for (k, (a, b)) in stress.rates().iter().zip(pressure.rates()).enumerate() {
        let scale = b.dv.length() + b.du.abs() + 1e-300;
        assert!((a.dv - b.dv).length() < 1e-13 * scale, "ring {k}: {:?} vs {:?}", a.dv, b.dv);
        assert!((a.du - b.du).abs() < 1e-13 * scale, "ring {k}: du {} vs {}", a.du, b.du);
    }
}
