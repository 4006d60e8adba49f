//! The four-lane chunks of the pair pass give each pair the bits of the same term body run on
//! one lane, pair by pair, with no-slip ghosts (whose viscous velocity differs from the
//! inviscid one) among the neighbours.
//!
//! Every term has one body, generic over the lane type; the pass runs it on chunks of four
//! lanes. Wrapping a term so that it runs one pair at a time (`each_lane` with the one-lane
//! form) gives the reference, and the rates of one evaluation must agree bit for bit: the
//! chunks' assembly (gathered fields, kernel gradients, viscous velocities, masks) must be
//! what each pair alone sees. The scene is a jittered 2D block of fluid in a no-slip box with
//! a swirling velocity, so every lane sees fluid and ghost neighbours and
//! `Pairs::v_ij_viscous` differs from `v_ij` at the walls. Those comparisons run the pass from
//! both sides (`PairPass::BothSides`); the last tests check the pass that visits each fluid
//! pair once against it, across thread counts, and its AVX2 copy against its baseline copy.

use sph_core::cpu::Simd;
use sph_core::eos::Tait;
use sph_core::glam::DVec2;
use sph_core::kernel::{Kernel, WendlandC2};
use sph_core::lanes::Real;
use sph_core::lattice;
use sph_core::terms::{
    Continuity, FourtakasDiffusion, MolteniColagrossiDiffusion, MonaghanViscosity, MorrisViscosity, OnePair, Pair,
    PairTerm, Pairs, Pressure, Rate, Rates, RiemannContinuity, RiemannPressure, SigmaOne, SigmaTwo, add_pair,
    each_lane,
};
use sph_core::{Domain, PairPass, ParticleInit, Particles, Solver, SolverConfig, Vector};
use sph_walls::{GhostDensity, Motion, NoWallTension, Segment, Slip, WallBody, Walls};

/// A term run one pair at a time, on one lane (its one-lane form), in the four-lane pass.
#[derive(Clone, Copy, Debug)]
struct ScalarOnly<T>(T);

impl<V: Vector, T: PairTerm<V>> PairTerm<V> for ScalarOnly<T> {
    // The same solver set-up as the wrapped term (summation or integrated density).
    const INTEGRATES_DENSITY: bool = T::INTEGRATES_DENSITY;
    const NEEDS_DENSITY_GRADIENT: bool = T::NEEDS_DENSITY_GRADIENT;
    const NEEDS_STRESS: bool = T::NEEDS_STRESS;
    const NEEDS_RECONSTRUCTION: bool = T::NEEDS_RECONSTRUCTION;
    const TWO_SIDED: bool = false;
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
        each_lane(self, p, acc);
    }
    fn kinematic_viscosity(&self) -> f64 {
        self.0.kinematic_viscosity()
    }
    fn artificial_viscosity(&self) -> (f64, f64) {
        self.0.artificial_viscosity()
    }
}

impl<V: Vector, T: PairTerm<V>> OnePair<V> for ScalarOnly<T> {
    fn one_pair(&self, p: &Pair<'_, V>, acc: &mut Rate<V>) {
        add_pair(&self.0, p, acc);
    }
}

fn rates<T: PairTerm<DVec2>>(terms: T) -> Vec<Rate<DVec2>> {
    rates_with(terms, PairPass::BothSides, 1.0 / 24.0)
}

/// The rates of one evaluation of the scene with `terms`, the pass `pass` and spacing `dx`.
fn rates_with<T: PairTerm<DVec2>>(terms: T, pass: PairPass, dx: f64) -> Vec<Rate<DVec2>> {
    rates_in_box(terms, pass, dx, 1.4, PassCopy::Best)
}

/// Which copies of the passes may run: the best the CPU has, at most the AVX2 one, or the
/// baseline one.
#[derive(Clone, Copy, Debug, PartialEq)]
enum PassCopy {
    Best,
    Avx2,
    Baseline,
}

/// Which axes of the scene are periodic.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Periodic {
    /// Neither: a no-slip box open at the top.
    None,
    /// x, the fastest axis of the cell order: a channel with a no-slip floor and ceiling.
    X,
    /// Both, the slowest (y) among them: no walls.
    Both,
}

/// [`rates_with`] with `h = h_over_dx · dx`, and the AVX2 copies of the passes allowed or not.
fn rates_in_box<T: PairTerm<DVec2>>(
    terms: T,
    pass: PairPass,
    dx: f64,
    h_over_dx: f64,
    simd: PassCopy,
) -> Vec<Rate<DVec2>> {
    rates_in(terms, pass, dx, h_over_dx, simd, Periodic::None)
}

/// [`rates_in_box`] with the periodic axes `periodic` (the box is 1 × 0.75).
fn rates_in<T: PairTerm<DVec2>>(
    terms: T,
    pass: PairPass,
    dx: f64,
    h_over_dx: f64,
    simd: PassCopy,
    periodic: Periodic,
) -> Vec<Rate<DVec2>> {
    let top = DVec2::new(1.0, 0.75);
    let mut x = lattice::regular(DVec2::ZERO, top, dx).unwrap();
    lattice::perturb(&mut x, dx, 0.2, 5);
    let init: Vec<_> = x
        .iter()
        .map(|&x| ParticleInit {
            x,
            v: DVec2::new((6.0 * x.y).sin(), -(5.0 * x.x).cos()),
            m: dx * dx,
            rho: 1.0 + 0.01 * (7.0 * x.x).sin(),
            h: h_over_dx * dx,
            u: 0.0,
        })
        .collect();
    let walls = Walls::new(WendlandC2::SUPPORT, DVec2::new(0.0, -1.0), GhostDensity::Mirror).unwrap();
    let floor = Segment::new("floor", DVec2::ZERO, DVec2::new(1.0, 0.0), DVec2::Y).unwrap();
    let body = WallBody::new("box", Motion::sliding(DVec2::new(0.3, 0.0)), Slip::NoSlip).with_wall(floor);
    let (walls, domain) = match periodic {
        Periodic::None => (
            walls.with_body(
                body.with_wall(Segment::new("left", DVec2::ZERO, DVec2::new(0.0, 1.0), DVec2::X).unwrap())
                    .with_wall(Segment::new("right", DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0), -DVec2::X).unwrap()),
            ),
            Domain::OPEN,
        ),
        Periodic::X => (
            walls.with_body(body.with_wall(Segment::new("ceiling", top, DVec2::new(0.0, top.y), -DVec2::Y).unwrap())),
            Domain::OPEN.with_periodic_axis(0, 0.0, 1.0).unwrap(),
        ),
        Periodic::Both => (walls, Domain::periodic_box(DVec2::ZERO, top).unwrap()),
    };
    let eos = Tait::new(1.0, 10.0, 7.0, 0.0).unwrap();
    let p = Particles::from_init(&init).unwrap();
    let simd = match simd {
        PassCopy::Best => Simd::Auto,
        PassCopy::Avx2 => Simd::Avx2,
        PassCopy::Baseline => Simd::Baseline,
    };
    let config = SolverConfig { pair_pass: pass, domain, simd, ..SolverConfig::default() };
    let mut s = Solver::<DVec2, WendlandC2, _, _, _>::new(p, config, eos, terms, walls).unwrap();
    s.evaluate().unwrap();
    assert_eq!(
        s.particles().has_viscous_velocities(),
        periodic != Periodic::Both,
        "no-slip ghosts must carry a viscous velocity"
    );
    s.rates().to_vec()
}

/// The pass that visits each pair once (`once`) against both sides (`both`): every
/// component within 1e-13 of the largest of its kind, and some bits different (so the pass
/// ran, and is not the same one twice).
fn assert_once_matches_both(once: &[Rate<DVec2>], both: &[Rate<DVec2>], what: &str) {
    assert_eq!(once.len(), both.len());
    let comps = |r: &Rate<DVec2>| [r.drho, r.dv.x, r.dv.y, r.du];
    let mut scale = [0.0f64; 4];
    for r in both {
        for (s, c) in scale.iter_mut().zip(comps(r)) {
            *s = s.max(c.abs());
        }
    }
    let mut differ = false;
    for (k, (a, b)) in once.iter().zip(both).enumerate() {
        for (c, ((x, y), s)) in comps(a).into_iter().zip(comps(b)).zip(scale).enumerate() {
            assert!(
                (x - y).abs() <= 1e-13 * s,
                "{what}: particle {k}, component {c}: once {x} vs both sides {y} (scale {s})"
            );
            differ |= x.to_bits() != y.to_bits();
        }
    }
    assert!(differ, "{what}: the pass that visits each pair once gave the bits of both sides");
}

fn assert_same_bits(a: &[Rate<DVec2>], b: &[Rate<DVec2>], what: &str) {
    assert_eq!(a.len(), b.len());
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        let bits = |r: &Rate<DVec2>| [r.drho.to_bits(), r.dv.x.to_bits(), r.dv.y.to_bits(), r.du.to_bits()];
        assert_eq!(bits(x), bits(y), "{what}: particle {k}: {x:?} vs {y:?}");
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

/// The four-lane chunks of the terms of the benchmarks' scenes, each against the term run one
/// pair at a time, with energy where the term has it, both σ forms, the wall guards with
/// ghosts within their range, and the one-sided terms.
#[test]
fn four_lane_chunks_match_the_one_lane_form() {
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
    let mc = MolteniColagrossiDiffusion::new(0.1, 10.0).unwrap();
    assert_same_bits(&rates((mc,)), &rates((ScalarOnly(mc),)), "Molteni–Colagrossi");
    let guard = sph_walls::WallRepulsion::new(0.05, 0.01).unwrap();
    assert_same_bits(&rates((guard,)), &rates((ScalarOnly(guard),)), "wall repulsion");
    let cushion = sph_walls::WallCushion::new(0.05, 0.01).unwrap();
    assert_same_bits(&rates((cushion,)), &rates((ScalarOnly(cushion),)), "wall cushion");
    let tension = (Pressure::<SigmaTwo, false>(SigmaTwo), NoWallTension(SigmaTwo));
    assert_same_bits(&rates(tension), &rates((ScalarOnly(tension),)), "no wall tension");
    let antuono = sph_core::terms::AntuonoDiffusion::new(0.1, 10.0).unwrap();
    assert_same_bits(&rates((antuono,)), &rates((ScalarOnly(antuono),)), "Antuono");
    // Riemann-solver SPH, with and without the limiter (its 1/r guard on the padding lanes).
    let rc = RiemannContinuity;
    assert_same_bits(&rates((rc,)), &rates((ScalarOnly(rc),)), "Riemann continuity");
    let rcr = sph_core::terms::RiemannContinuityReconstructed;
    assert_same_bits(&rates((rcr,)), &rates((ScalarOnly(rcr),)), "Riemann continuity, reconstructed");
    for rp in [RiemannPressure::<true>::low_dissipation(3.0).unwrap(), RiemannPressure::<true>::full()] {
        assert_same_bits(&rates((rp,)), &rates((ScalarOnly(rp),)), "Riemann pressure");
        let muscl = rp.reconstructed();
        assert_same_bits(&rates((muscl,)), &rates((ScalarOnly(muscl),)), "Riemann pressure, reconstructed");
    }
}

/// Each fluid pair once (`PairPass::Auto` with two-sided terms) gives
/// the rates of both sides up to the summation order: within a few ulps of the largest rate,
/// for each two-sided term and for the dam-break set, with fluid and ghost neighbours; and
/// it is a different pass (some bits differ), not the same one twice.
#[test]
fn pairs_once_matches_both_sides() {
    fn check<T: PairTerm<DVec2>>(terms: T, what: &str) {
        assert!(T::TWO_SIDED, "{what} must have a two-sided form");
        let dx = 1.0 / 32.0;
        let (once, both) = (rates_with(terms, PairPass::Auto, dx), rates_with(terms, PairPass::BothSides, dx));
        assert_once_matches_both(&once, &both, what);
    }
    check((Continuity(SigmaTwo),), "continuity σ = 2");
    check((Continuity(SigmaOne),), "continuity σ = 1");
    check((Pressure::<SigmaTwo, true>(SigmaTwo),), "pressure σ = 2 with energy");
    check((Pressure::<SigmaOne, true>(SigmaOne),), "pressure σ = 1 with energy");
    check((MonaghanViscosity::<true>::new(0.5, 1.0).unwrap(),), "Monaghan with heating");
    check((MorrisViscosity::new(0.02).unwrap(),), "Morris");
    check((MolteniColagrossiDiffusion::new(0.1, 10.0).unwrap(),), "Molteni–Colagrossi");
    check((RiemannContinuity, RiemannPressure::<true>::low_dissipation(3.0).unwrap()), "Riemann SPH, η = 3");
    check((RiemannPressure::<true>::full(),), "Riemann SPH, β = 1");
    check((RiemannPressure::<true>::full().reconstructed(),), "Riemann SPH, reconstructed");
    check((sph_core::terms::RiemannContinuityReconstructed,), "Riemann continuity, reconstructed");
    // The second g puts some pairs beyond the series (the exact roots of both sides).
    for g in [1.0, 40.0] {
        check((FourtakasDiffusion::new(0.1, 10.0, 1.0, 7.0, DVec2::new(0.0, -g)).unwrap(),), "Fourtakas");
    }
    check(
        (
            Continuity(SigmaTwo),
            Pressure::<SigmaTwo, false>(SigmaTwo),
            NoWallTension(SigmaTwo),
            sph_walls::WallRepulsion::new(0.05, 0.01).unwrap(),
            MonaghanViscosity::<false>::new(0.02, 0.0).unwrap(),
            FourtakasDiffusion::new(0.1, 10.0, 1.0, 7.0, DVec2::new(0.0, -1.0)).unwrap(),
        ),
        "the dam-break terms",
    );
}

/// The pass that visits each fluid pair once gives the same bits on one and two threads
/// (its slabs, not the threads, fix the order of every sum).
#[test]
fn pairs_once_is_the_same_on_any_thread_count() {
    let terms = (
        Continuity(SigmaTwo),
        Pressure::<SigmaTwo, true>(SigmaTwo),
        MonaghanViscosity::<true>::new(0.5, 1.0).unwrap(),
        FourtakasDiffusion::new(0.1, 10.0, 1.0, 7.0, DVec2::new(0.0, -1.0)).unwrap(),
    );
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| rates_with(terms, PairPass::Auto, 1.0 / 96.0))
    };
    let one = run(1);
    for threads in [2, 3] {
        assert_same_bits(&run(threads), &one, &format!("{threads} threads against one"));
    }
}

/// With periodic axes the pass that visits each fluid pair once agrees with both sides to
/// rounding, and differs in bits (so it ran): across the fastest axis (x) the pairs are
/// two-sided, across the slowest (y) each particle takes its own side one-sided. A pair
/// dropped or counted twice (an image across y written outside the window, say) would be
/// off by a whole pair, far beyond rounding. Also the same bits on any thread count.
#[test]
fn pairs_once_matches_both_sides_with_periodic_axes() {
    periodic_once_against_both(
        (
            Continuity(SigmaTwo),
            Pressure::<SigmaTwo, true>(SigmaTwo),
            MonaghanViscosity::<true>::new(0.5, 1.0).unwrap(),
            FourtakasDiffusion::new(0.1, 10.0, 1.0, 7.0, DVec2::new(0.0, -1.0)).unwrap(),
        ),
        "dam-break terms",
    );
    // The Taylor–Green study's terms.
    periodic_once_against_both(
        (
            Continuity(SigmaOne),
            Pressure::<SigmaOne, false>(SigmaOne),
            MorrisViscosity::new(0.01).unwrap(),
            MolteniColagrossiDiffusion::new(0.1, 10.0).unwrap(),
        ),
        "Taylor–Green terms",
    );
}

/// The body of [`pairs_once_matches_both_sides_with_periodic_axes`] for one term tuple.
fn periodic_once_against_both<T: PairTerm<DVec2>>(terms: T, what: &str) {
    assert!(T::TWO_SIDED, "{what} must have a two-sided form");
    let dx = 1.0 / 40.0;
    for periodic in [Periodic::X, Periodic::Both] {
        let run = |pass: PairPass, threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| rates_in(terms, pass, dx, 1.4, PassCopy::Best, periodic))
        };
        let (once, both) = (run(PairPass::Auto, 1), run(PairPass::BothSides, 1));
        assert_once_matches_both(&once, &both, &format!("{what}, {periodic:?}"));
        for threads in [2, 3] {
            assert_same_bits(
                &run(PairPass::Auto, threads),
                &once,
                &format!("{what}, {periodic:?}, {threads} threads against one"),
            );
        }
    }
}

/// The AVX-512 and AVX2 copies of the pass that visits each fluid pair once give the same bits
/// as its baseline copy: all must put the same candidates in the same order into the two
/// blocks (later fluid neighbours, ghosts) and do the same IEEE operations. With h = 7 dx a
/// target has more than a block (256) of later fluid neighbours, and near the walls more than
/// a block of ghosts, so both blocks overrun and carry over. On a machine without AVX-512 (or
/// AVX2) the copies it lacks are the next one down and the comparison is trivially true there.
#[test]
fn avx512_avx2_and_baseline_pairs_once_agree_bit_for_bit() {
    let terms = (
        Continuity(SigmaTwo),
        Pressure::<SigmaTwo, true>(SigmaTwo),
        NoWallTension(SigmaTwo),
        MonaghanViscosity::<true>::new(0.1, 0.2).unwrap(),
        FourtakasDiffusion::new(0.1, 20.0, 1.0, 7.0, DVec2::new(0.0, -1.0)).unwrap(),
    );
    for h_over_dx in [1.41, 7.0] {
        let run = |simd: PassCopy| rates_in_box(terms, PairPass::Auto, 1.0 / 48.0, h_over_dx, simd);
        let base = run(PassCopy::Baseline);
        assert_same_bits(&run(PassCopy::Avx2), &base, &format!("h = {h_over_dx} dx: AVX2 against baseline"));
        assert_same_bits(&run(PassCopy::Best), &base, &format!("h = {h_over_dx} dx: AVX-512 against baseline"));
    }
    // Periodic axes: runs across the slowest one go one-sided in both copies. (h = 3 dx: a
    // periodic box is at least three supports long.)
    for (periodic, h_over_dx) in [(Periodic::X, 1.41), (Periodic::Both, 1.41), (Periodic::Both, 3.0)] {
        let run = |simd: PassCopy| rates_in(terms, PairPass::Auto, 1.0 / 48.0, h_over_dx, simd, periodic);
        let base = run(PassCopy::Baseline);
        for (copy, name) in [(PassCopy::Avx2, "AVX2"), (PassCopy::Best, "AVX-512")] {
            assert_same_bits(&run(copy), &base, &format!("{periodic:?}, h = {h_over_dx} dx: {name} against baseline"));
        }
    }
}
