//! The AVX2 copy of the pass that visits each fluid pair once gives the same bits as its
//! baseline copy.
//!
//! `sph_core::pairs_once` fills its two blocks (later fluid neighbours, ghosts) with a packed
//! fill over the target's runs cut at its position, rows behind it skipped when a prefix
//! count finds no ghost there; the baseline copy fills them one candidate at a time from
//! every row. Both must put the same candidates in the same order and do the same IEEE
//! operations, so the rates agree bit for bit. The scene is a jittered 2D block of fluid in a
//! no-slip box, with the dam break's two-sided terms; with h = 7 dx a target has more than a
//! block (256) of later fluid neighbours, and near the walls more than a block of ghosts, so
//! both blocks overrun and carry over. On a machine without AVX2 both evaluations take the
//! baseline copy and the test is trivially true. Its own test binary: the switch is
//! process-wide.

use sph_core::eos::Tait;
use sph_core::gather::allow_simd;
use sph_core::glam::DVec2;
use sph_core::kernel::{Kernel, WendlandC2};
use sph_core::lattice;
use sph_core::terms::{Continuity, FourtakasDiffusion, MonaghanViscosity, Pressure, SigmaTwo};
use sph_core::{PairPass, ParticleInit, Particles, Solver, SolverConfig};
use sph_walls::{GhostDensity, Motion, NoWallTension, Segment, Slip, WallBody, Walls};

fn rates_bits(h_over_dx: f64, simd: bool) -> Vec<u64> {
    let dx = 1.0 / 48.0;
    let mut x = lattice::regular(DVec2::ZERO, DVec2::new(1.0, 0.75), dx).unwrap();
    lattice::perturb(&mut x, dx, 0.2, 7);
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
    let g = DVec2::new(0.0, -1.0);
    let walls = Walls::new(WendlandC2::SUPPORT, g, GhostDensity::Mirror).unwrap().with_body(
        WallBody::new("box", Motion::sliding(DVec2::new(0.3, 0.0)), Slip::NoSlip)
            .with_wall(Segment::new("floor", DVec2::ZERO, DVec2::new(1.0, 0.0), DVec2::Y).unwrap())
            .with_wall(Segment::new("left", DVec2::ZERO, DVec2::new(0.0, 1.0), DVec2::X).unwrap())
            .with_wall(Segment::new("right", DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0), -DVec2::X).unwrap()),
    );
    let terms = (
        Continuity(SigmaTwo),
        Pressure::<SigmaTwo, true>(SigmaTwo),
        NoWallTension(SigmaTwo),
        MonaghanViscosity::<true>::new(0.1, 0.2).unwrap(),
        FourtakasDiffusion::new(0.1, 20.0, 1.0, 7.0, g).unwrap(),
    );
    let config = SolverConfig { body_force: Some(g), pair_pass: PairPass::Auto, ..SolverConfig::default() };
    let eos = Tait::new(1.0, 20.0, 7.0, 0.0).unwrap();
    let p = Particles::from_init(&init).unwrap();
    let mut s = Solver::<DVec2, WendlandC2, _, _, _>::new(p, config, eos, terms, walls).unwrap();
    allow_simd(simd);
    s.evaluate().unwrap();
    allow_simd(true);
    s.rates().iter().flat_map(|r| [r.drho.to_bits(), r.dv.x.to_bits(), r.dv.y.to_bits(), r.du.to_bits()]).collect()
}

#[test]
fn avx2_and_baseline_pairs_once_agree_bit_for_bit() {
    for h_over_dx in [1.41, 7.0] {
        let (a, b) = (rates_bits(h_over_dx, true), rates_bits(h_over_dx, false));
        assert_eq!(a.len(), b.len());
        assert!(a == b, "h = {h_over_dx} dx: the AVX2 pass differs from the baseline pass");
    }
}
