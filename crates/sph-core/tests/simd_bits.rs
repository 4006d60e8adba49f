//! The AVX2 copy of the lane pair pass gives the same bits as the baseline copy.
//!
//! `gather_lanes` runs a copy of the pair pass compiled for AVX2 when the CPU has it, with a
//! packed candidate fill (four distance tests at once, left-packed into the block). Both
//! copies do the same IEEE operations in the same order (Rust never contracts a multiply and
//! an add into an FMA by itself), so the rates must agree bit for bit; this test evaluates
//! one right-hand side each way, in 2D (Wendland C2) and 3D (cubic spline), with the terms of
//! the dam break that have lane forms (continuity, σ = 2 pressure, Monaghan viscosity,
//! Fourtakas δ-SPH, Morris). On a machine without AVX2 both evaluations take the baseline copy
//! and the test is trivially true. The copy is the solver's configuration
//! (`SolverConfig::simd`), not a process-wide switch.

use glam::{DVec2, DVec3};
use sph_core::cpu::Simd;
use sph_core::eos::Tait;
use sph_core::kernel::{CubicSpline, Kernel, WendlandC2};
use sph_core::solver::PairPass;
use sph_core::terms::{Continuity, FourtakasDiffusion, MonaghanViscosity, MorrisViscosity, Pressure, SigmaTwo};
use sph_core::{Domain, NoGhosts, Solver, SolverConfig, Vector};

mod common;
use common::particles;

fn rates_bits<V: Vector, K: Kernel>(dx: f64, h_over_dx: f64, simd: bool) -> Vec<u64> {
    rates_bits_with::<V, K>(dx, h_over_dx, (simd, true), PairPass::Auto)
}

/// The rates' bits with the AVX2 copies allowed or not and the one-smoothing-length shortcut
/// allowed or not (`(simd, uniform)`).
fn rates_bits_with<V: Vector, K: Kernel>(
    dx: f64,
    h_over_dx: f64,
    (simd, uniform): (bool, bool),
    pass: PairPass,
) -> Vec<u64> {
    let mut g = V::zero();
    g.set(V::DIM - 1, -1.0);
    let terms = (
        Continuity(SigmaTwo),
        Pressure::<SigmaTwo, true>(SigmaTwo),
        MonaghanViscosity::<true>::new(0.1, 0.2).unwrap(),
        FourtakasDiffusion::new(0.1, 20.0, 1.0, 7.0, g).unwrap(),
        MorrisViscosity::new(1e-3).unwrap(),
    );
    let cfg = SolverConfig::<V> {
        domain: Domain::OPEN,
        body_force: Some(g),
        pair_pass: pass,
        simd: if simd { Simd::Auto } else { Simd::Baseline },
        uniform_h_shortcut: uniform,
        ..Default::default()
    };
    let eos = Tait::new(1.0, 20.0, 7.0, 0.0).unwrap();
    let mut s = Solver::<V, K, _, _, _>::new(particles::<V>(dx, h_over_dx), cfg, eos, terms, NoGhosts).unwrap();
    s.evaluate().unwrap();
    s.rates()
        .iter()
        .flat_map(|r| {
            let mut b = vec![r.drho.to_bits(), r.du.to_bits()];
            b.extend((0..V::DIM).map(|a| r.dv.get(a).to_bits()));
            b
        })
        .collect()
}

#[test]
fn avx2_and_baseline_pair_passes_agree_bit_for_bit() {
    let (a, b) =
        (rates_bits::<DVec2, WendlandC2>(0.02, 1.41, true), rates_bits::<DVec2, WendlandC2>(0.02, 1.41, false));
    assert_eq!(a.len(), b.len());
    assert!(a == b, "2D: the AVX2 pass differs from the baseline pass");
    let (a, b) =
        (rates_bits::<DVec3, CubicSpline>(0.1, 1.73, true), rates_bits::<DVec3, CubicSpline>(0.1, 1.73, false));
    assert!(a == b, "3D: the AVX2 pass differs from the baseline pass");
}

/// With more than a block's worth of neighbours (the lane block holds 256 candidates; here
/// h = 2.6 dx gives interior particles ≈ 590), the AVX2 fill overruns a full block by up to
/// three candidates and carries them over after the flush; the chunks must stay aligned to
/// the neighbour stream, so the bits still match the baseline pass.
#[test]
fn avx2_pass_with_more_neighbours_than_a_block_agrees_bit_for_bit() {
    let (a, b) = (rates_bits::<DVec3, CubicSpline>(0.1, 2.6, true), rates_bits::<DVec3, CubicSpline>(0.1, 2.6, false));
    assert_eq!(a.len(), b.len());
    assert!(a == b, "3D, h = 2.6 dx: the AVX2 pass differs from the baseline pass");
}

/// Every particle here has one smoothing length, so the pair pass takes the kernel's factors
/// of `h` once (`PairKernel::uniform_scale`) instead of for each chunk: the same bits as the
/// general path, in both passes (each fluid pair once, and both sides), with and without
/// the AVX2 copy. Fails when the uniform factor is computed by another route than the
/// chunk's (`σ / h^(d+2)` instead of `σ · (1/h)^(d+2)` does).
#[test]
fn one_smoothing_length_shortcut_agrees_bit_for_bit() {
    for pass in [PairPass::Auto, PairPass::BothSides] {
        for simd in [true, false] {
            let bits = |uniform: bool| {
                (
                    rates_bits_with::<DVec2, WendlandC2>(0.02, 1.41, (simd, uniform), pass),
                    rates_bits_with::<DVec3, CubicSpline>(0.1, 1.73, (simd, uniform), pass),
                )
            };
            assert!(bits(true) == bits(false), "{pass:?}, simd {simd}: the shortcut changed the bits");
        }
    }
}
