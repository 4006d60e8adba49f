//! The single-precision pair pass (`SinglePrecision`): its rates are the f64 pass's to f32
//! round-off, its AVX2 copy gives the bits of its baseline copy (each fluid pair once and
//! from both sides), and a run gives the same bits on any number of threads.
//!
//! A bug in how the pass builds its eight lanes from two chunks of four (a lane read from
//! the wrong chunk, a neighbour's side added to the wrong sum, a chunk past the end of the
//! stream not masked) makes the rates differ from the f64 pass by the size of a pair's
//! contribution, far above the bound asserted here.

use glam::{DVec2, DVec3};
use sph_core::cpu::Simd;
use sph_core::eos::Tait;
use sph_core::kernel::{CubicSpline, Kernel, WendlandC2};
use sph_core::lattice;
use sph_core::solver::PairPass;
use sph_core::terms::{
    Continuity, FourtakasDiffusion, MonaghanViscosity, MorrisViscosity, PairTerm, Pressure, Rate, SigmaTwo,
    SinglePrecision,
};
use sph_core::{Domain, NoGhosts, ParticleInit, Particles, Solver, SolverConfig, Vector};

mod common;
use common::particles;

/// The dam break's terms with lane forms.
type DamTerms<V> =
    (Continuity<SigmaTwo>, Pressure<SigmaTwo, true>, MonaghanViscosity<true>, FourtakasDiffusion<V>, MorrisViscosity);

/// [`DamTerms`] with gravity along the last axis.
fn terms<V: Vector>() -> (DamTerms<V>, V) {
    let mut g = V::zero();
    g.set(V::DIM - 1, -1.0);
    let t = (
        Continuity(SigmaTwo),
        Pressure::<SigmaTwo, true>(SigmaTwo),
        MonaghanViscosity::<true>::new(0.1, 0.2).unwrap(),
        FourtakasDiffusion::new(0.1, 20.0, 1.0, 7.0, g).unwrap(),
        MorrisViscosity::new(1e-3).unwrap(),
    );
    (t, g)
}

/// One evaluation's rates with the terms `t`.
fn rates<V: Vector, K: Kernel, T: PairTerm<V>>(
    t: T,
    g: V,
    (dx, h_over_dx): (f64, f64),
    (simd, pass): (Simd, PairPass),
) -> Vec<Rate<V>> {
    let cfg =
        SolverConfig::<V> { domain: Domain::OPEN, body_force: Some(g), pair_pass: pass, simd, ..Default::default() };
    let eos = Tait::new(1.0, 20.0, 7.0, 0.0).unwrap();
    let mut s = Solver::<V, K, _, _, _>::new(particles::<V>(dx, h_over_dx), cfg, eos, t, NoGhosts).unwrap();
    s.evaluate().unwrap();
    s.rates().to_vec()
}

fn bits<V: Vector>(r: &[Rate<V>]) -> Vec<u64> {
    r.iter()
        .flat_map(|r| [r.drho.to_bits(), r.du.to_bits()].into_iter().chain((0..V::DIM).map(|a| r.dv.get(a).to_bits())))
        .collect()
}

/// The largest difference of each rate over the particles, relative to the largest f64
/// value of that rate: `(dρ/dt, dv/dt, du/dt)`.
fn relative_differences<V: Vector>(single: &[Rate<V>], double: &[Rate<V>]) -> [f64; 3] {
    let max = |f: &dyn Fn(&Rate<V>) -> f64, r: &[Rate<V>]| r.iter().map(f).fold(0.0f64, f64::max);
    let diff = |f: &dyn Fn(&Rate<V>) -> f64| {
        single.iter().zip(double).map(|(a, b)| (f(a) - f(b)).abs()).fold(0.0f64, f64::max)
            / max(&|r| f(r).abs(), double)
    };
    [diff(&|r| r.drho), diff(&|r| (r.dv - V::zero()).norm2().sqrt()).max(diff(&|r| r.dv.get(0))), diff(&|r| r.du)]
}

fn check_against_double<V: Vector, K: Kernel>(dx: f64, h_over_dx: f64) {
    let (t, g) = terms::<V>();
    for pass in [PairPass::Auto, PairPass::BothSides] {
        let double = rates::<V, K, _>(t, g, (dx, h_over_dx), (Simd::Auto, pass));
        let single = rates::<V, K, _>(SinglePrecision(t), g, (dx, h_over_dx), (Simd::Auto, pass));
        let d = relative_differences(&single, &double);
        // f32 has a relative round-off of 6e-8; a pair's few dozen operations and the
        // cancellation of a sum over a near-uniform neighbourhood leave ~1e-5 of the
        // largest rate. A wrong lane is of order one.
        assert!(d.iter().all(|&e| e < 1e-4), "{}D {pass:?}: single against double {d:?}", V::DIM);
        assert!(d.iter().any(|&e| e > 0.0), "{}D {pass:?}: the single pass gave the f64 bits", V::DIM);
    }
}

#[test]
fn single_rates_are_the_double_rates_to_f32_round_off() {
    check_against_double::<f64, CubicSpline>(0.002, 2.0);
    check_against_double::<DVec2, WendlandC2>(0.02, 1.41);
    check_against_double::<DVec3, CubicSpline>(0.1, 1.73);
    // More neighbours than a lane block holds: the block's carry-over, in pairs of chunks.
    check_against_double::<DVec3, CubicSpline>(0.1, 2.6);
}

#[test]
fn single_avx2_and_baseline_copies_agree_bit_for_bit() {
    fn case<V: Vector, K: Kernel>(dx: f64, h_over_dx: f64) {
        let (t, g) = terms::<V>();
        for pass in [PairPass::Auto, PairPass::BothSides] {
            let r = |simd| bits(&rates::<V, K, _>(SinglePrecision(t), g, (dx, h_over_dx), (simd, pass)));
            let (auto, avx2, base) = (r(Simd::Auto), r(Simd::Avx2), r(Simd::Baseline));
            assert!(auto == base && avx2 == base, "{}D {pass:?}: the copies of the single pass differ", V::DIM);
        }
    }
    case::<f64, CubicSpline>(0.002, 2.0);
    case::<DVec2, WendlandC2>(0.02, 1.41);
    case::<DVec3, CubicSpline>(0.1, 1.73);
    case::<DVec3, CubicSpline>(0.1, 2.6);
}

#[test]
fn single_run_gives_the_same_bits_on_any_thread_count() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let (t, g) = terms::<DVec2>();
            let cfg = SolverConfig::<DVec2> { domain: Domain::OPEN, body_force: Some(g), ..Default::default() };
            let eos = Tait::new(1.0, 20.0, 7.0, 0.0).unwrap();
            let mut s = Solver::<DVec2, WendlandC2, _, _, _>::new(
                particles(0.02, 1.41),
                cfg,
                eos,
                SinglePrecision(t),
                NoGhosts,
            )
            .unwrap();
            for _ in 0..5 {
                s.step(None).unwrap();
            }
            let p = s.particles();
            let mut out: Vec<u64> = p.x.iter().chain(&p.v).flat_map(|v| [v.x.to_bits(), v.y.to_bits()]).collect();
            out.extend(p.rho.iter().map(|r| r.to_bits()));
            out.extend(bits(s.rates()));
            out
        })
    };
    let one = run(1);
    assert!(one == run(2) && one == run(3), "the single pass's bits depend on the thread count");
}

/// A run, not one evaluation: a Taylor–Green vortex in the periodic unit square (σ = 2
/// continuity and pressure, Monaghan viscosity) for 200 steps, in f64 and with the terms in
/// f32. The kinetic energies differ by far less than the vortex's own decay over the run
/// (a few per cent), so single precision is no error the run can see; a broken pass would
/// change it by the decay's order or blow up.
#[test]
fn single_run_follows_the_double_run() {
    const TWO_PI: f64 = 2.0 * core::f64::consts::PI;
    let (side, steps) = (40, 200);
    let dx = 1.0 / side as f64;
    let mut x = lattice::regular(DVec2::ZERO, DVec2::ONE, dx).unwrap();
    lattice::perturb(&mut x, dx, 0.05, 5);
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
    fn energy_after<T: PairTerm<DVec2>>(init: &[ParticleInit<DVec2>], terms: T, steps: usize) -> f64 {
        let domain = Domain::periodic_box(DVec2::ZERO, DVec2::ONE).unwrap();
        let eos = Tait::new(1000.0, 10.0, 7.0, 0.0).unwrap();
        let p = Particles::from_init(init).unwrap();
        let mut s = Solver::<DVec2, WendlandC2, _, _, _>::new(
            p,
            SolverConfig { domain, ..Default::default() },
            eos,
            terms,
            NoGhosts,
        )
        .unwrap();
        for _ in 0..steps {
            s.step(None).unwrap();
        }
        let p = s.particles();
        p.v.iter().zip(&p.m).map(|(v, m)| 0.5 * m * v.length_squared()).sum()
    }
    let terms = (
        Continuity(SigmaTwo),
        Pressure::<SigmaTwo, false>(SigmaTwo),
        MonaghanViscosity::<false>::new(0.1, 0.0).unwrap(),
    );
    let e0: f64 = init.iter().map(|q| 0.5 * q.m * q.v.length_squared()).sum();
    let (double, single) = (energy_after(&init, terms, steps), energy_after(&init, SinglePrecision(terms), steps));
    let (decay, gap) = ((e0 - double) / e0, (single - double).abs() / double);
    assert!(decay > 1e-3, "the vortex should decay visibly: {decay:e}");
    assert!(gap < 1e-3 * decay, "f32 against f64 kinetic energy: {gap:e} (the decay {decay:e})");
}
