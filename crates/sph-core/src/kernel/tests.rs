//! Unit tests of the kernels: normalisation, derivatives, the lane forms.

use super::*;
use crate::lanes::{F64x4, Portable};
use glam::{DVec2, DVec3};

/// Radial quadrature of `∫ W dV` by composite Gauss–Legendre on unit sub-intervals of q.
fn integral<K: Kernel>(dim: usize) -> f64 {
    const X: [f64; 5] =
        [-0.906_179_845_938_664, -0.538_469_310_105_683, 0.0, 0.538_469_310_105_683, 0.906_179_845_938_664];
    const W: [f64; 5] = [
        0.236_926_885_056_189,
        0.478_628_670_499_366,
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
    ];
    let n = 400;
    let dq = K::SUPPORT / n as f64;
    let mut s = 0.0;
    for k in 0..n {
        let a = k as f64 * dq;
        for (x, w) in X.iter().zip(W) {
            let q = a + 0.5 * dq * (1.0 + x);
            let shell = match dim {
                1 => 2.0,
                2 => 2.0 * core::f64::consts::PI * q,
                _ => 4.0 * core::f64::consts::PI * q * q,
            };
            s += 0.5 * dq * w * shell * K::shape(q, dim);
        }
    }
    s * K::normalisation(dim)
}

fn check<K: Kernel>() {
    for dim in 1..=3 {
        let i = integral::<K>(dim);
        assert!((i - 1.0).abs() < 1e-10, "{} dim {dim}: ∫W = {i}", K::NAME);
        assert_eq!(K::shape(K::SUPPORT + 1e-9, dim), 0.0);
        assert_eq!(K::shape_derivative(K::SUPPORT + 1e-9, dim), 0.0);
        for k in 1..60 {
            let q = k as f64 * K::SUPPORT / 60.0;
            let e = 1e-6;
            let fd = (K::shape(q + e, dim) - K::shape(q - e, dim)) / (2.0 * e);
            let d = K::shape_derivative(q, dim);
            assert!((fd - d).abs() < 1e-6 * (1.0 + d.abs()), "{} q={q} {fd} {d}", K::NAME);
        }
    }
}

/// The hand-written power gives the bits of `powi` for the exponents the kernels use
/// (and a few more), over a range of magnitudes.
#[test]
fn powi_is_the_runtime_powi() {
    let mut x = 1.0e-3_f64;
    while x < 1.0e3 {
        for n in 0..=9usize {
            assert_eq!(powi(x, n).to_bits(), x.powi(n as i32).to_bits(), "{x}^{n}");
        }
        x *= 1.37;
    }
}

/// `four(q, dim)` gives each lane the bits of `one(q, dim)` (the same body on one lane), in
/// every dimension, for q from 0 past the support in steps of `dq`, on both sides of every
/// piece boundary.
fn four_lanes_are_one_lane(name: &str, dq: f64, four: fn(Portable, usize) -> Portable, one: fn(f64, usize) -> f64) {
    for dim in 1..=3 {
        let mut q = 0.0f64;
        while q < 3.6 {
            let qs = [q, q + 1e-9, (q - 1e-9).max(0.0), q * 0.999];
            let lanes = four(Portable::from_array(qs), dim).to_array();
            for l in 0..4 {
                assert_eq!(lanes[l].to_bits(), one(qs[l], dim).to_bits(), "{name} {dim}D q = {}", qs[l]);
            }
            q += dq;
        }
    }
}

/// The four-lane shape of every kernel gives each lane the bits of the one-lane shape, in
/// every dimension, on both sides of every piece boundary and past the support; and so do
/// the derivative and `f'(q)/q`.
#[test]
fn four_lane_shapes_are_the_one_lane_shapes() {
    fn check<K: Kernel>() {
        four_lanes_are_one_lane(K::NAME, 0.125, K::shape::<Portable>, K::shape::<f64>);
        four_lanes_are_one_lane(K::NAME, 0.0625, K::shape_derivative::<Portable>, K::shape_derivative::<f64>);
        let (four, one) = (K::shape_derivative_over_q::<Portable>, K::shape_derivative_over_q::<f64>);
        four_lanes_are_one_lane(K::NAME, 0.0625, four, one);
    }
    check::<CubicSpline>();
    check::<QuinticSpline>();
    check::<WendlandC2>();
    check::<WendlandC4>();
    check::<TruncatedGaussian>();
}

/// The branch-free shapes are the textbook piecewise definitions (seed eq. 16 for the cubic
/// spline; docs `kernels.md` for the others), evaluated with branches, to round-off, on both
/// sides of every piece boundary and past the support.
#[test]
fn branch_free_shapes_are_the_piecewise_definitions() {
    let cubic = |q: f64| {
        if q < 1.0 {
            1.0 - 1.5 * q * q + 0.75 * q * q * q
        } else if q < 2.0 {
            0.25 * (2.0 - q).powi(3)
        } else {
            0.0
        }
    };
    let p5 = |t: f64| if t > 0.0 { t.powi(5) } else { 0.0 };
    let quintic = |q: f64| p5(3.0 - q) - 6.0 * p5(2.0 - q) + 15.0 * p5(1.0 - q);
    let gaussian = |q: f64| if q < 3.0 { (-q * q).exp() } else { 0.0 };
    let c2 = |q: f64| if q < 2.0 { (1.0 - 0.5 * q).powi(4) * (2.0 * q + 1.0) } else { 0.0 };
    let mut q = 0.0f64;
    while q < 3.5 {
        for q in [q, q + 1e-12, (q - 1e-12).max(0.0)] {
            for (name, got, want) in [
                ("cubic", CubicSpline::shape(q, 2), cubic(q)),
                ("quintic", QuinticSpline::shape(q, 2), quintic(q)),
                ("gaussian", TruncatedGaussian::shape(q, 2), gaussian(q)),
                ("wendland-c2", WendlandC2::shape(q, 2), c2(q)),
            ] {
                assert!((got - want).abs() <= 1e-14 * (1.0 + want.abs()), "{name} q = {q}: {got} vs {want}");
            }
        }
        q += 0.25;
    }
}

/// The four-lane pair value of a radial kernel is `Kernel::value` lane by lane, bit for bit,
/// in 1D, 2D and 3D, with a different h on every lane and one pair past the support.
#[test]
fn four_lane_pair_values_are_the_one_lane_values() {
    fn check<V: Vector, K: Kernel>() {
        let h = [0.1, 0.13, 0.07, 0.2];
        let mut r = 0.0f64;
        while r < 0.7 {
            let rs = [r, 0.5 * r, 1.5 * r, 0.9 * r];
            let r2 = Portable::from_array(rs.map(|r| r * r));
            let zero = Portable::splat(0.0);
            let four = <K as PairKernel<V>>::pair_value(V::zero(), &[zero; 3], r2, Portable::from_array(h)).to_array();
            for l in 0..4 {
                let one = <K as PairKernel<V>>::pair_value_at(V::zero(), V::zero(), rs[l] * rs[l], h[l]);
                assert_eq!(four[l].to_bits(), one.to_bits(), "{} {}D r = {}", K::NAME, V::DIM, rs[l]);
            }
            r += 0.01;
        }
    }
    fn all<V: Vector>() {
        check::<V, CubicSpline>();
        check::<V, QuinticSpline>();
        check::<V, WendlandC2>();
        check::<V, WendlandC4>();
        check::<V, TruncatedGaussian>();
    }
    all::<f64>();
    all::<DVec2>();
    all::<DVec3>();
}

#[test]
fn every_kernel_is_normalised_and_differentiated_consistently() {
    check::<CubicSpline>();
    check::<QuinticSpline>();
    check::<WendlandC2>();
    check::<WendlandC4>();
    check::<TruncatedGaussian>();
}

#[test]
fn gradient_is_antisymmetric_and_points_inward() {
    let x = DVec3::new(0.3, -0.2, 0.5);
    let g1 = CubicSpline::gradient(x, 0.7);
    let g2 = CubicSpline::gradient(-x, 0.7);
    assert_eq!(g1, -g2);
    assert!(g1.dot(x) < 0.0);
    let x2 = DVec2::new(1e-300, 0.0);
    assert!(WendlandC2::gradient(x2, 1.0).is_finite());
    assert_eq!(QuinticSpline::gradient(DVec2::ZERO, 1.0), DVec2::ZERO);
}

#[test]
fn cubic_spline_matches_seed_eq16_in_2d() {
    // Seed eq. 16 with alpha = 10/(7 pi) and h^2: the 2D form.
    let h: f64 = 0.5;
    let q: f64 = 0.6;
    let seed = 10.0 / (7.0 * core::f64::consts::PI) / (h * h) * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    assert!((CubicSpline::value::<DVec2, f64>(q * h, h) - seed).abs() < 1e-14);
}
