//! Conservation for random ring configurations: z-momentum exactly (Σ m a_z at round-off)
//! for any stress field, total energy with the ring pressure and viscosity terms, and the
//! continuity equation as the time derivative of the summation density.

mod common;

use common::random_rings;
use glam::DVec2;
use proptest::prelude::*;
use sph_axisym::strain::continuity_pair;
use sph_axisym::stress::{AxiStress, stress_acceleration};
use sph_axisym::{
    RingArtificialConductivity, RingContinuity, RingKernel, RingMonaghanViscosity, RingPair, RingPressure, axis_domain,
    ring_particles,
};
use sph_core::eos::IdealGas;
use sph_core::gather::{Neighbourhood, gather};
use sph_core::lattice::SplitMix64;
use sph_core::{CellGrid, NoGhosts, ParticleInit, Solver, SolverConfig};

fn z_momentum_residual(init: &[ParticleInit<DVec2>], seed: u64) -> (f64, f64) {
    let mut rng = SplitMix64(seed ^ 0x5eed);
    let x: Vec<DVec2> = init.iter().map(|p| p.x).collect();
    let m: Vec<f64> = init.iter().map(|p| p.m).collect();
    let rho: Vec<f64> = init.iter().map(|p| p.rho).collect();
    let h: Vec<f64> = init.iter().map(|p| p.h).collect();
    let stress: Vec<AxiStress> = (0..init.len())
        .map(|_| AxiStress { rr: rng.symmetric(), tt: rng.symmetric(), zz: rng.symmetric(), rz: rng.symmetric() })
        .collect();
    let mut grid = CellGrid::new();
    let hmax = h.iter().fold(0.0f64, |a, b| a.max(*b));
    grid.build(&x, sph_axisym::KAPPA * hmax, &axis_domain()).unwrap();
    let nb = Neighbourhood { grid: &grid, x: &x, m: &m, rho: &rho, h: &h };
    let mut a = vec![DVec2::ZERO; x.len()];
    stress_acceleration(&nb, &stress, &mut a);
    let total: f64 = a.iter().zip(&m).map(|(a, m)| m * a.y).sum();
    // The round-off scale is the size of the pieces each pair term is made of, not of the net
    // accelerations: the r-derivative pieces (2/h²)(r_i − r_j I1/I0) W cancel within a pair
    // when β is large, and in z-momentum the σ_rz parts of the i→j and j→i terms cancel only
    // through that identity. So bound each piece by m_j W (2/h²)(r_i + r_j + |Δz|) times
    // the stresses' magnitudes (regression: n = 3, seed = 156006 left 3.6e-19 against a net
    // Σ|m a_z| of only 7.0e-8).
    let mut pair_sizes = vec![0.0f64; x.len()];
    gather(
        &nb,
        sph_axisym::KAPPA,
        &mut pair_sizes,
        |_| 0.0,
        |i, n, acc: &mut f64| {
            let (xi, xj) = (x[i], x[n.j]);
            let p = RingPair::new(xi.x, xj.x, n.x_ij.y, n.h);
            let mag = |s: AxiStress, rho: f64| s.to_array().iter().map(|c| c.abs()).sum::<f64>() / (rho * rho);
            let pieces = 2.0 / (n.h * n.h) * (xi.x + xj.x + n.x_ij.y.abs());
            *acc += m[n.j] * p.w * pieces * (mag(stress[i], rho[i]) + mag(stress[n.j], rho[n.j]));
        },
    );
    let size: f64 = pair_sizes.iter().zip(&m).map(|(s, m)| m * s).sum();
    (total, size)
}

#[test]
fn z_momentum_is_conserved_for_a_random_stress_field() {
    let init = random_rings(200, 3);
    let (total, size) = z_momentum_residual(&init, 3);
    assert!(total.abs() < 1e-14 * size, "Σ m a_z = {total:e} of {size:e}");
}

/// Regression: three rings where the pair terms' pieces cancel (the proptest case that failed
/// when the residual was measured against the net Σ|m a_z|).
#[test]
fn z_momentum_residual_is_measured_against_the_pair_terms() {
    let init = random_rings(3, 156006);
    let (total, size) = z_momentum_residual(&init, 156006);
    assert!(total.abs() <= 1e-14 * size, "Σ m a_z = {total:e} of {size:e}");
}

#[test]
fn solver_terms_conserve_z_momentum_and_energy() {
    let init = random_rings(150, 11);
    let particles = ring_particles(&init).unwrap();
    let config = SolverConfig { domain: axis_domain(), ..Default::default() };
    let eos = IdealGas::new(5.0 / 3.0).unwrap();
    let terms = (
        RingContinuity,
        RingPressure::<true>,
        RingMonaghanViscosity::<true>::new(1.0, 2.0).unwrap(),
        RingArtificialConductivity::new(1.0).unwrap(),
    );
    let mut solver = Solver::<DVec2, RingKernel, _, _, NoGhosts>::new(particles, config, eos, terms, NoGhosts).unwrap();
    solver.evaluate().unwrap();
    let p = solver.particles();
    let r = solver.rates();
    let (mut pz, mut pz_size, mut e, mut e_size) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..p.n_fluid() {
        pz += p.m[k] * r[k].dv.y;
        pz_size += (p.m[k] * r[k].dv.y).abs();
        let de = p.m[k] * (p.v[k].dot(r[k].dv) + r[k].du);
        e += de;
        e_size += p.m[k] * (p.v[k].dot(r[k].dv).abs() + r[k].du.abs());
    }
    assert!(pz.abs() < 1e-14 * pz_size, "Σ m a_z = {pz:e} of {pz_size:e}");
    assert!(e.abs() < 1e-14 * e_size, "dE/dt = {e:e} of {e_size:e}");
}

/// Each fluid pair once (the default pair pass, which the r–z terms take since they read the
/// neighbour's own gradient `∂Wc/∂r_j`) gives the rates of the pass from both sides, to
/// round-off, for every r–z term, with varying and with one smoothing length. Regression:
/// the first once-pass over rings left out each ring's pair with itself (whose `∂Wc/∂r_i`
/// is the hoop term, unlike a radial kernel's zero), and `a_r` of the ring nearest the axis
/// moved by 18%.
#[test]
fn each_ring_pair_once_is_both_sides() {
    use sph_axisym::RingFourtakasDiffusion;
    use sph_core::PairPass;
    for uniform in [false, true] {
        let mut init = random_rings(150, 23);
        if uniform {
            init.iter_mut().for_each(|p| p.h = 0.1);
        }
        let rates = |pair_pass: PairPass| {
            let config = SolverConfig { domain: axis_domain(), pair_pass, ..Default::default() };
            let terms = (
                RingContinuity,
                RingPressure::<true>,
                RingMonaghanViscosity::<true>::new(1.0, 2.0).unwrap(),
                RingArtificialConductivity::new(1.0).unwrap(),
                RingFourtakasDiffusion::new(0.1, 10.0, 1.0, 7.0, -1.0).unwrap(),
            );
            let eos = IdealGas::new(5.0 / 3.0).unwrap();
            let mut s = Solver::<DVec2, RingKernel, _, _, NoGhosts>::new(
                ring_particles(&init).unwrap(),
                config,
                eos,
                terms,
                NoGhosts,
            )
            .unwrap();
            s.evaluate().unwrap();
            s.rates().to_vec()
        };
        let (once, both) = (rates(PairPass::Auto), rates(PairPass::BothSides));
        for (k, (a, b)) in once.iter().zip(&both).enumerate() {
            let scale = b.dv.length() + b.du.abs() + b.drho.abs();
            let d = (a.dv - b.dv).length() + (a.du - b.du).abs() + (a.drho - b.drho).abs();
            assert!(d < 1e-13 * scale, "uniform h {uniform}, ring {k}: {a:?} vs {b:?}");
        }
    }
}

#[test]
fn continuity_is_the_time_derivative_of_summation_density() {
    let init = random_rings(40, 5);
    let density = |t: f64, i: usize| -> f64 {
        let xi = init[i].x + init[i].v * t;
        init.iter()
            .map(|q| {
                let xj = q.x + q.v * t;
                let h = 0.5 * (init[i].h + q.h);
                q.m * RingPair::new(xi.x, xj.x, xi.y - xj.y, h).w
            })
            .sum()
    };
    for i in 0..init.len() {
        let dt = 1e-6;
        let fd = (density(dt, i) - density(-dt, i)) / (2.0 * dt);
        let rate: f64 = init
            .iter()
            .map(|q| {
                let h = 0.5 * (init[i].h + q.h);
                let p = RingPair::new(init[i].x.x, q.x.x, init[i].x.y - q.x.y, h);
                continuity_pair(&p, init[i].v, q.v, q.m)
            })
            .sum();
        assert!((fd - rate).abs() < 1e-6 * (1.0 + rate.abs()), "ring {i}: {fd} vs {rate}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn prop_z_momentum_conserved_for_random_rings(n in 2usize..120, seed in 0u64..1_000_000) {
        let init = random_rings(n, seed);
        let (total, size) = z_momentum_residual(&init, seed);
        prop_assert!(total.abs() <= 1e-14 * size.max(1e-300), "Σ m a_z = {:e} of {:e}", total, size);
    }
}
