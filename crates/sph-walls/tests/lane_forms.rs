//! The lane forms of the viscous terms give each pair the bits of their scalar `pair`, with
//! no-slip ghosts (whose viscous velocity differs from the inviscid one) among the neighbours.
//!
//! The solver's pair pass calls `PairTerm::pair_lanes`; a term without its own lane form runs
//! `pair` lane by lane. Wrapping a term so that only its `pair` is visible gives that
//! reference, and the rates of one evaluation must agree bit for bit. The scene is a jittered
//! 2D block of fluid in a no-slip box with a swirling velocity, so every lane sees fluid and
//! ghost neighbours and `Pair::v_ij_viscous` differs from `v_ij` at the walls.

use sph_core::eos::Tait;
use sph_core::glam::DVec2;
use sph_core::kernel::{Kernel, WendlandC2};
use sph_core::lattice;
use sph_core::terms::{
    Continuity, FourtakasDiffusion, MonaghanViscosity, MorrisViscosity, Pair, PairTerm, Pressure, Rate, SigmaOne,
    SigmaTwo,
};
use sph_core::{ParticleInit, Particles, Solver, SolverConfig, Vector};
use sph_walls::{GhostDensity, Motion, Segment, Slip, WallBody, Walls};

/// A term seen only through its scalar `pair` (so the pass uses the default lane form).
#[derive(Clone, Copy, Debug)]
struct ScalarOnly<T>(T);

impl<V: Vector, T: PairTerm<V>> PairTerm<V> for ScalarOnly<T> {
    // The same solver set-up as the wrapped term (summation or integrated density).
    const INTEGRATES_DENSITY: bool = T::INTEGRATES_DENSITY;
    const NEEDS_DENSITY_GRADIENT: bool = T::NEEDS_DENSITY_GRADIENT;
    const NEEDS_STRESS: bool = T::NEEDS_STRESS;
    fn pair(&self, p: &Pair<'_, V>, acc: &mut Rate<V>) {
        self.0.pair(p, acc);
    }
    fn kinematic_viscosity(&self) -> f64 {
        self.0.kinematic_viscosity()
    }
    fn artificial_viscosity(&self) -> (f64, f64) {
        self.0.artificial_viscosity()
    }
}

fn rates<T: PairTerm<DVec2>>(terms: T) -> Vec<Rate<DVec2>> {
    let dx = 1.0 / 24.0;
    let mut x = lattice::regular(DVec2::ZERO, DVec2::new(1.0, 0.75), dx).unwrap();
    lattice::perturb(&mut x, dx, 0.2, 5);
    let init: Vec<_> = x
        .iter()
        .map(|&x| ParticleInit {
            x,
            v: DVec2::new((6.0 * x.y).sin(), -(5.0 * x.x).cos()),
            m: dx * dx,
            rho: 1.0 + 0.01 * (7.0 * x.x).sin(),
            h: 1.4 * dx,
            u: 0.0,
        })
        .collect();
    let walls = Walls::new(WendlandC2::SUPPORT, DVec2::new(0.0, -1.0), GhostDensity::Mirror).unwrap().with_body(
        WallBody::new("box", Motion::sliding(DVec2::new(0.3, 0.0)), Slip::NoSlip)
            .with_wall(Segment::new("floor", DVec2::ZERO, DVec2::new(1.0, 0.0), DVec2::Y).unwrap())
            .with_wall(Segment::new("left", DVec2::ZERO, DVec2::new(0.0, 1.0), DVec2::X).unwrap())
            .with_wall(Segment::new("right", DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0), -DVec2::X).unwrap()),
    );
    let eos = Tait::new(1.0, 10.0, 7.0, 0.0).unwrap();
    let p = Particles::from_init(&init).unwrap();
    let mut s = Solver::<DVec2, WendlandC2, _, _, _>::new(p, SolverConfig::default(), eos, terms, walls).unwrap();
    s.evaluate().unwrap();
    assert!(s.particles().has_viscous_velocities(), "no-slip ghosts must carry a viscous velocity");
    s.rates().to_vec()
}

fn assert_same_bits(a: &[Rate<DVec2>], b: &[Rate<DVec2>], what: &str) {
    assert_eq!(a.len(), b.len());
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        let bits = |r: &Rate<DVec2>| [r.drho.to_bits(), r.dv.x.to_bits(), r.dv.y.to_bits(), r.du.to_bits()];
        assert_eq!(bits(x), bits(y), "{what}: particle {k}: lane form {x:?} vs scalar {y:?}");
    }
}

#[test]
fn morris_lane_form_matches_its_scalar_pair() {
    let m = MorrisViscosity::new(0.01).unwrap();
    assert_same_bits(&rates((m,)), &rates((ScalarOnly(m),)), "Morris");
}

#[test]
fn monaghan_lane_form_matches_its_scalar_pair() {
    let av = MonaghanViscosity::<true>::new(0.5, 1.0).unwrap();
    assert_same_bits(&rates((av,)), &rates((ScalarOnly(av),)), "Monaghan");
}

/// The explicit-vector forms (`PairTerm::pair_simd`) of the terms of the benchmarks' scenes,
/// each against its scalar `pair`, with energy where the term has it, both σ forms, and the
/// wall guard with ghosts within its range.
#[test]
fn explicit_vector_forms_match_their_scalar_pairs() {
    let c2 = Continuity(SigmaTwo);
    assert_same_bits(&rates((c2,)), &rates((ScalarOnly(c2),)), "continuity σ = 2");
    let c1 = Continuity(SigmaOne);
    assert_same_bits(&rates((c1,)), &rates((ScalarOnly(c1),)), "continuity σ = 1");
    let p2 = Pressure::<SigmaTwo, true>(SigmaTwo);
    assert_same_bits(&rates((p2,)), &rates((ScalarOnly(p2),)), "pressure σ = 2");
    let p1 = Pressure::<SigmaOne, false>(SigmaOne);
    assert_same_bits(&rates((p1,)), &rates((ScalarOnly(p1),)), "pressure σ = 1");
    let av = MonaghanViscosity::<false>::new(1.0, 2.0).unwrap();
    assert_same_bits(&rates((av,)), &rates((ScalarOnly(av),)), "Monaghan without energy");
    // A large g γ/c0² so that some pairs fall beyond the series and take the exact branch.
    for g in [1.0, 40.0] {
        let d = FourtakasDiffusion::new(0.1, 10.0, 1.0, 7.0, DVec2::new(0.0, -g)).unwrap();
        assert_same_bits(&rates((d,)), &rates((ScalarOnly(d),)), "Fourtakas");
    }
    let nu = MorrisViscosity::new(0.02).unwrap();
    assert_same_bits(&rates((nu,)), &rates((ScalarOnly(nu),)), "Morris");
    let guard = sph_walls::WallRepulsion::new(0.05, 0.01).unwrap();
    assert_same_bits(&rates((guard,)), &rates((ScalarOnly(guard),)), "wall repulsion");
}
