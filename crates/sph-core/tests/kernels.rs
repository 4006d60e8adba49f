//! Kernel symmetry and gradient consistency, for every shipped kernel.
//!
//! Over random separations and smoothing lengths: `W_ij = W_ji` (also with the
//! symmetrised `h_ij = (h_i + h_j)/2`), `∇_i W_ij = −∇_j W_ji` bit for bit, the gradient
//! points inward, `W` and `∇W` vanish beyond the support, and the analytic gradient
//! equals a central finite difference of the kernel value in 1D, 2D and 3D.

use glam::{DVec2, DVec3};
use proptest::prelude::*;
use sph_core::Vector;
use sph_core::kernel::{CubicSpline, Kernel, QuinticSpline, TruncatedGaussian, WendlandC2, WendlandC4};

/// Case count: `PROPTEST_CASES` when set (the property-test runner), else `default`.
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

/// A separation of length `q · h` along the (normalised) direction `dir`.
fn separation<V: Vector>(dir: [f64; 3], q: f64, h: f64) -> V {
    let mut d = V::from_fn(|a| dir[a]);
    if d.norm() < 1e-3 {
        d = V::from_fn(|a| if a == 0 { 1.0 } else { 0.0 });
    }
    d * (q * h / d.norm())
}

fn check_symmetry<K: Kernel, V: Vector>(dir: [f64; 3], q: f64, hi: f64, hj: f64) {
    let h = 0.5 * (hi + hj);
    let x_ij = separation::<V>(dir, q, h);
    let x_ji = -x_ij;
    let w_ij = K::value::<V, f64>(x_ij.norm(), 0.5 * (hi + hj));
    let w_ji = K::value::<V, f64>(x_ji.norm(), 0.5 * (hj + hi));
    assert_eq!(w_ij.to_bits(), w_ji.to_bits(), "{}: W_ij ≠ W_ji", K::NAME);
    assert!(w_ij >= 0.0);
    let g_ij = K::gradient::<V>(x_ij, h);
    let g_ji = K::gradient::<V>(x_ji, h);
    for a in 0..V::DIM {
        assert_eq!(g_ij.get(a).to_bits(), (-g_ji.get(a)).to_bits(), "{}: gradient not antisymmetric", K::NAME);
    }
    // Inward (the shapes are non-increasing) and consistent with dW/dr.
    assert!(g_ij.dot(x_ij) <= 0.0, "{}: gradient points outward at q={q}", K::NAME);
    let r = x_ij.norm();
    let expect = K::dw_dr::<V, f64>(r, h).abs();
    assert!((g_ij.norm() - expect).abs() <= 1e-12 * (expect + K::normalisation(V::DIM) / h.powi(V::DIM as i32 + 1)));
    if q > K::SUPPORT {
        assert_eq!(w_ij, 0.0, "{}: W ≠ 0 beyond the support", K::NAME);
        assert_eq!(g_ij, V::zero(), "{}: ∇W ≠ 0 beyond the support", K::NAME);
    }
}

/// Central difference of `W(|x|, h)` along each axis against `∇W`, relative to the
/// gradient scale `σ_d / h^(d+1)`.
fn check_finite_difference<K: Kernel, V: Vector>(dir: [f64; 3], q: f64, h: f64) {
    let x = separation::<V>(dir, q, h);
    let g = K::gradient::<V>(x, h);
    let e = 1e-6 * h;
    let scale = K::normalisation(V::DIM) / h.powi(V::DIM as i32 + 1);
    for a in 0..V::DIM {
        let mut xp = x;
        xp.set(a, x.get(a) + e);
        let mut xm = x;
        xm.set(a, x.get(a) - e);
        let fd = (K::value::<V, f64>(xp.norm(), h) - K::value::<V, f64>(xm.norm(), h)) / (2.0 * e);
        assert!(
            (fd - g.get(a)).abs() <= 1e-6 * scale,
            "{} dim {} q={q} h={h} axis {a}: finite difference {fd} vs gradient {}",
            K::NAME,
            V::DIM,
            g.get(a)
        );
    }
}

/// Largest q used for the finite-difference check: the truncated Gaussian is
/// discontinuous at its cut, the others are smooth through their support.
fn fd_q_max<K: Kernel>() -> f64 {
    if K::NAME == TruncatedGaussian::NAME { K::SUPPORT - 1e-3 } else { 1.2 * K::SUPPORT }
}

macro_rules! kernel_props {
    ($($name:ident => $k:ty),+ $(,)?) => {
        mod symmetry {
            use super::*;
            proptest! {
                #![proptest_config(ProptestConfig { cases: cases(256), ..ProptestConfig::default() })]
                $(
                #[test]
                fn $name(
                    dir in prop::array::uniform3(-1.0f64..1.0),
                    q in 0.0f64..(1.3 * <$k>::SUPPORT),
                    hi in 1e-3f64..10.0,
                    hj in 1e-3f64..10.0,
                ) {
                    check_symmetry::<$k, f64>(dir, q, hi, hj);
                    check_symmetry::<$k, DVec2>(dir, q, hi, hj);
                    check_symmetry::<$k, DVec3>(dir, q, hi, hj);
                }
                )+
            }
        }
        mod finite_difference {
            use super::*;
            proptest! {
                #![proptest_config(ProptestConfig { cases: cases(256), ..ProptestConfig::default() })]
                $(
                #[test]
                fn $name(
                    dir in prop::array::uniform3(-1.0f64..1.0),
                    q in 1e-3f64..fd_q_max::<$k>(),
                    h in 1e-3f64..10.0,
                ) {
                    check_finite_difference::<$k, f64>(dir, q, h);
                    check_finite_difference::<$k, DVec2>(dir, q, h);
                    check_finite_difference::<$k, DVec3>(dir, q, h);
                }
                )+
            }
        }
    };
}

kernel_props! {
    prop_cubic_spline => CubicSpline,
    prop_quintic_spline => QuinticSpline,
    prop_wendland_c2 => WendlandC2,
    prop_wendland_c4 => WendlandC4,
    prop_truncated_gaussian => TruncatedGaussian,
}

/// The gradient at the origin is zero and finite close to it for every kernel.
#[test]
fn gradient_is_zero_at_the_origin_and_finite_near_it() {
    fn check<K: Kernel>() {
        assert_eq!(K::gradient(DVec3::ZERO, 0.5), DVec3::ZERO);
        assert_eq!(K::gradient(DVec2::ZERO, 0.5), DVec2::ZERO);
        assert_eq!(K::gradient(0.0f64, 0.5), 0.0);
        for r in [1e-300, 1e-200, 1e-20, 1e-10] {
            let g = K::gradient(DVec3::new(r, 0.0, 0.0), 0.5);
            assert!(g.is_finite() && g.x <= 0.0, "{} r={r}: {g:?}", K::NAME);
        }
        // The peak is at the origin.
        assert!(K::value::<DVec2, f64>(0.0, 1.0) >= K::value::<DVec2, f64>(0.1, 1.0));
    }
    check::<CubicSpline>();
    check::<QuinticSpline>();
    check::<WendlandC2>();
    check::<WendlandC4>();
    check::<TruncatedGaussian>();
}

fn check_derivative_over_q<K: Kernel>() {
    for dim in 1..=3 {
        for k in 1..=400 {
            let q = K::SUPPORT * 1.1 * k as f64 / 400.0;
            let expect = K::shape_derivative(q, dim) / q;
            let got = K::shape_derivative_over_q(q, dim);
            assert!(
                (got - expect).abs() <= 1e-14 * expect.abs().max(1e-300),
                "{} d = {dim} q = {q}: {got} vs {expect}",
                K::NAME
            );
        }
        assert!(K::shape_derivative_over_q(0.0, dim).is_finite());
    }
}

/// The division-free `f'(q)/q` overrides (Wendland, Gaussian) agree with `f'(q)/q`.
#[test]
fn shape_derivative_over_q_matches_the_quotient() {
    check_derivative_over_q::<CubicSpline>();
    check_derivative_over_q::<QuinticSpline>();
    check_derivative_over_q::<WendlandC2>();
    check_derivative_over_q::<WendlandC4>();
    check_derivative_over_q::<TruncatedGaussian>();
}
