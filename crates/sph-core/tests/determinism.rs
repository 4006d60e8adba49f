//! Thread-count independence: a run gives the same bits on any number of rayon threads.
//!
//! A small 2D weakly compressible run (periodic box, Taylor–Green initial velocity,
//! `Continuity + Pressure + MonaghanViscosity`) is advanced in rayon pools of one and two
//! threads (and three, oversubscribed), and every particle field, the rates and the clock
//! must agree bit for bit. The 400-particle case runs the serial gather path (below 512
//! targets); the 2500-particle cases run the parallel one, including a variant that goes
//! through every optional pass (adaptive h, renormalisation and density gradients for
//! δ-SPH, Newtonian stress, the predictor–corrector and particle shifting).

use glam::DVec2;
use sph_core::eos::Tait;
use sph_core::kernel::{CubicSpline, Kernel, WendlandC2};
use sph_core::lattice;
use sph_core::material::{Material, Newtonian};
use sph_core::shifting::ParticleShifting;
use sph_core::terms::{
    AntuonoDiffusion, Continuity, MonaghanViscosity, PairTerm, Pressure, SigmaTwo, StressDivergence,
};
use sph_core::{Domain, Integrator, NoGhosts, ParticleInit, Particles, SmoothingLength, Solver, SolverConfig};

const TWO_PI: f64 = 2.0 * core::f64::consts::PI;

/// Taylor–Green-like flow on a lattice of `side²` particles in the periodic unit square,
/// jittered by 10 % of the spacing.
fn taylor_green(side: usize, seed: u64) -> Particles<DVec2> {
    let dx = 1.0 / side as f64;
    let mut x = lattice::regular(DVec2::ZERO, DVec2::ONE, dx).unwrap();
    lattice::perturb(&mut x, dx, 0.1, seed);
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
    Particles::from_init(&init).unwrap()
}

/// Every bit of the state: fields, rates and clock.
fn snapshot<K: Kernel, T: PairTerm<DVec2>, M: Material<DVec2>>(s: &Solver<DVec2, K, Tait, T, NoGhosts, M>) -> Vec<u64> {
    let p = s.particles();
    let mut out = vec![s.time().to_bits(), s.step_count(), p.len() as u64, p.n_fluid() as u64];
    out.extend(p.id.iter().copied());
    out.extend(p.kind.iter().map(|k| *k as u64));
    for v in p.x.iter().chain(&p.v) {
        out.extend([v.x.to_bits(), v.y.to_bits()]);
    }
    for f in [&p.m, &p.rho, &p.p, &p.c, &p.u, &p.h] {
        out.extend(f.iter().map(|v| v.to_bits()));
    }
    for r in s.rates() {
        out.extend([r.drho.to_bits(), r.dv.x.to_bits(), r.dv.y.to_bits(), r.du.to_bits()]);
    }
    out
}

fn periodic_unit_square() -> Domain {
    Domain::periodic_box(DVec2::ZERO, DVec2::ONE).unwrap()
}

/// Runs `steps` steps of the basic weakly compressible scene in a pool of `threads`.
fn run_basic(threads: usize, side: usize, steps: usize) -> Vec<u64> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        let config = SolverConfig { domain: periodic_unit_square(), ..SolverConfig::default() };
        let terms =
            (Continuity(SigmaTwo), Pressure::<_, false>(SigmaTwo), MonaghanViscosity::<false>::new(0.1, 0.0).unwrap());
        let eos = Tait::new(1000.0, 10.0, 7.0, 0.0).unwrap();
        let mut s =
            Solver::<DVec2, CubicSpline, _, _>::new(taylor_green(side, 3), config, eos, terms, NoGhosts).unwrap();
        for _ in 0..steps {
            s.step(None).unwrap();
        }
        assert!(s.time() > 0.0);
        snapshot(&s)
    })
}

#[test]
fn serial_gather_path_is_thread_count_independent() {
    // 400 particles: below the parallel threshold of the gather, but the bounding box,
    // EOS, time-step and health passes still run on the pool.
    let one = run_basic(1, 20, 50);
    let two = run_basic(2, 20, 50);
    assert!(one == two, "400 particles, 50 steps: state differs between 1 and 2 threads");
}

#[test]
fn parallel_gather_path_is_thread_count_independent() {
    let one = run_basic(1, 50, 20);
    let two = run_basic(2, 50, 20);
    assert!(one == two, "2500 particles, 20 steps: state differs between 1 and 2 threads");
    let three = run_basic(3, 50, 20);
    assert!(one == three, "2500 particles, 20 steps: state differs between 1 and 3 threads");
}

#[test]
fn every_optional_pass_is_thread_count_independent() {
    let run = |threads: usize| -> Vec<u64> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let config = SolverConfig {
                domain: periodic_unit_square(),
                integrator: Integrator::PredictorCorrector,
                smoothing: SmoothingLength::Adaptive { eta: 1.3 },
                shifting: Some(ParticleShifting::new(2.0, 1.0 / 1.3).unwrap()),
                resort_interval: 5,
                ..SolverConfig::default()
            };
            let terms = (
                Continuity(SigmaTwo),
                StressDivergence,
                MonaghanViscosity::<false>::new(0.1, 0.0).unwrap(),
                AntuonoDiffusion::new(0.1, 10.0).unwrap(),
            );
            let eos = Tait::new(1000.0, 10.0, 7.0, 0.0).unwrap();
            let p = taylor_green(50, 5);
            let newtonian = Newtonian::new(1.0).unwrap();
            let mut s =
                Solver::<DVec2, WendlandC2, _, _, _, _>::with_material(p, config, eos, terms, NoGhosts, newtonian)
                    .unwrap();
            for _ in 0..12 {
                s.step(None).unwrap();
            }
            snapshot(&s)
        })
    };
    let one = run(1);
    let two = run(2);
    assert!(one == two, "full-featured run: state differs between 1 and 2 threads");
}

#[test]
fn repeated_runs_are_identical() {
    assert!(run_basic(2, 50, 5) == run_basic(2, 50, 5));
}

#[test]
fn a_plastic_solid_with_artificial_stress_is_thread_count_independent() {
    use sph_core::material::{ElasticPlastic, LinearHardening, State};
    use sph_core::terms::ArtificialStress;
    let run = |threads: usize| -> Vec<u64> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let config = SolverConfig { domain: periodic_unit_square(), resort_interval: 4, ..SolverConfig::default() };
            let terms = (
                Continuity(SigmaTwo),
                StressDivergence,
                ArtificialStress::<WendlandC2>::new(0.3, 4, 1.0 / 1.3, 2).unwrap(),
            );
            let eos = Tait::new(1000.0, 10.0, 7.0, 0.0).unwrap();
            // A yield stress the Taylor–Green shear exceeds within the run.
            let solid = ElasticPlastic::new(2.0e4, LinearHardening::new(50.0, 1.0e3).unwrap()).unwrap();
            let mut s = Solver::<DVec2, WendlandC2, _, _, _, _>::with_material(
                taylor_green(50, 9),
                config,
                eos,
                terms,
                NoGhosts,
                solid,
            )
            .unwrap();
            for _ in 0..12 {
                s.step(None).unwrap();
            }
            let mut out = snapshot(&s);
            for st in s.state() {
                out.extend((0..4).map(|k| State::<DVec2>::component(st, k).to_bits()));
            }
            assert!(s.state().iter().any(|st| st.plastic_strain > 0.0), "the run yields");
            out
        })
    };
    let one = run(1);
    let two = run(2);
    assert!(one == two, "plastic solid: state differs between 1 and 2 threads");
}
