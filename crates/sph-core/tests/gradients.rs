//! Consistency of the gradient estimators on irregular particle distributions.
//!
//! On a lattice perturbed by up to 20 % of its spacing, with random densities (so random
//! volumes `m/ρ`), in 2D and 3D and for every kernel:
//! - the renormalised gradient of a linear scalar field is exact to 1e-12 (relative to
//!   the gradient), boundary particles included;
//! - the renormalised velocity gradient of a linear vector field is exact to 1e-12, and so
//!   is the renormalised divergence (its trace); strain and rotation rates split it;
//! - the difference (and renormalised) estimators give exactly zero for constant fields,
//!   and the Shepard interpolant reproduces a constant.

use glam::{DVec2, DVec3};
use proptest::prelude::*;
use sph_core::gather::Neighbourhood;
use sph_core::gradient::{
    GradientKind, divergence, gradient, interpolate, renormalisation, rotation_rate, strain_rate, velocity_gradient,
};
use sph_core::kernel::{CubicSpline, Kernel, QuinticSpline, TruncatedGaussian, WendlandC2, WendlandC4};
use sph_core::lattice::{self, SplitMix64};
use sph_core::{CellGrid, Domain, Matrix, Vector};

/// Case count: `PROPTEST_CASES` when set (the property-test runner), else `default`.
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

/// A perturbed lattice in the unit box with random densities and uniform `h = eta · dx`.
struct Cloud<V: Vector> {
    x: Vec<V>,
    m: Vec<f64>,
    rho: Vec<f64>,
    h: Vec<f64>,
    grid: CellGrid<V>,
}

impl<V: Vector> Cloud<V> {
    fn new<K: Kernel>(dx: f64, eta: f64, jitter: f64, seed: u64) -> Self {
        let mut x = lattice::regular(V::zero(), V::splat(1.0), dx).unwrap();
        lattice::perturb(&mut x, dx, jitter, seed);
        let mut rng = SplitMix64(seed ^ 0x5EED);
        let n = x.len();
        let rho: Vec<f64> = (0..n).map(|_| 1000.0 * (1.0 + 0.2 * rng.symmetric())).collect();
        let m: Vec<f64> = (0..n).map(|_| 1000.0 * dx.powi(V::DIM as i32) * (1.0 + 0.2 * rng.symmetric())).collect();
        let h = vec![eta * dx; n];
        let mut grid = CellGrid::new();
        grid.build(&x, K::SUPPORT * eta * dx, &Domain::OPEN).unwrap();
        Self { x, m, rho, h, grid }
    }
    fn nb(&self) -> Neighbourhood<'_, V> {
        Neighbourhood { grid: &self.grid, x: &self.x, m: &self.m, rho: &self.rho, h: &self.h }
    }
    fn renorm<K: Kernel>(&self) -> Vec<V::Matrix> {
        let mut b = vec![V::Matrix::zero(); self.x.len()];
        renormalisation::<V, K>(&self.nb(), &mut b);
        b
    }
}

fn mat_err<V: Vector>(a: &V::Matrix, b: &V::Matrix) -> f64 {
    let d = *a - *b;
    d.ddot(&d).sqrt()
}

/// Linear scalar `f = a·x + b` and linear vector `v = A x + c` fields.
fn check_linear_fields<V: Vector, K: Kernel>(dx: f64, eta: f64, seed: u64, coef: &[f64; 16]) {
    let cloud = Cloud::<V>::new::<K>(dx, eta, 0.2, seed);
    let nb = cloud.nb();
    let n = cloud.x.len();
    let renorm = cloud.renorm::<K>();
    let a = V::from_fn(|k| coef[k]);
    let b = coef[3];
    let f: Vec<f64> = cloud.x.iter().map(|x| a.dot(*x) + b).collect();
    let mut g = vec![V::zero(); n];
    gradient::<V, K>(&nb, &f, GradientKind::Renormalised, &renorm, &mut g);
    let tol = 1e-12 * (a.norm() + b.abs());
    for (i, gi) in g.iter().enumerate() {
        let err = (*gi - a).norm();
        assert!(err <= tol, "{}D {}: particle {i} at {:?}: ∇f = {gi:?}, exact {a:?}", V::DIM, K::NAME, cloud.x[i]);
    }

    let am = V::Matrix::from_fn(|r, c| coef[4 + 3 * r + c]);
    let cv = V::from_fn(|k| coef[13 + k]);
    let v: Vec<V> = cloud.x.iter().map(|x| am.mul_vec(*x) + cv).collect();
    let mut gv = vec![V::Matrix::zero(); n];
    velocity_gradient::<V, K>(&nb, &v, GradientKind::Renormalised, &renorm, &mut gv);
    let scale = am.ddot(&am).sqrt() + cv.norm();
    let tol = 1e-12 * scale;
    for (i, gi) in gv.iter().enumerate() {
        let err = mat_err::<V>(gi, &am);
        assert!(err <= tol, "{}D {}: particle {i}: ∇v = {gi:?}, exact {am:?} (err {err:e})", V::DIM, K::NAME);
        let d = strain_rate::<V>(gi);
        let w = rotation_rate::<V>(gi);
        assert!(mat_err::<V>(&(d + w), gi) <= 1e-15 * scale);
        assert!(mat_err::<V>(&d, &d.transpose()) == 0.0);
    }
    let mut div = vec![0.0; n];
    divergence::<V, K>(&nb, &v, GradientKind::Renormalised, &renorm, &mut div);
    for (i, di) in div.iter().enumerate() {
        assert!((di - am.trace()).abs() <= tol, "{}D: particle {i}: ∇·v = {di}, exact {}", V::DIM, am.trace());
    }
}

fn coef_strategy() -> impl Strategy<Value = [f64; 16]> {
    prop::array::uniform16(-1.0f64..1.0)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(64), ..ProptestConfig::default() })]

    #[test]
    fn prop_renormalised_gradient_exact_for_linear_fields_2d(
        seed in any::<u64>(), eta in 1.1f64..1.6, coef in coef_strategy()
    ) {
        check_linear_fields::<DVec2, CubicSpline>(0.1, eta, seed, &coef);
        check_linear_fields::<DVec2, WendlandC4>(0.1, eta, seed, &coef);
    }

    #[test]
    fn prop_renormalised_gradient_exact_for_linear_fields_3d(
        seed in any::<u64>(), eta in 1.1f64..1.6, coef in coef_strategy()
    ) {
        check_linear_fields::<DVec3, WendlandC2>(0.125, eta, seed, &coef);
    }

    #[test]
    fn prop_difference_gradient_zero_for_constants(
        seed in any::<u64>(), eta in 1.1f64..1.6, value in -1e3f64..1e3, vc in prop::array::uniform3(-10.0f64..10.0)
    ) {
        check_constants::<DVec2, CubicSpline>(0.1, eta, seed, value, vc);
        check_constants::<DVec3, QuinticSpline>(0.25, eta, seed, value, vc);
    }
}

fn check_constants<V: Vector, K: Kernel>(dx: f64, eta: f64, seed: u64, value: f64, vc: [f64; 3]) {
    let cloud = Cloud::<V>::new::<K>(dx, eta, 0.2, seed);
    let nb = cloud.nb();
    let n = cloud.x.len();
    let renorm = cloud.renorm::<K>();
    let f = vec![value; n];
    let v = vec![V::from_fn(|k| vc[k]); n];
    for kind in [GradientKind::Difference, GradientKind::Renormalised] {
        let mut g = vec![V::splat(f64::NAN); n];
        gradient::<V, K>(&nb, &f, kind, &renorm, &mut g);
        assert!(g.iter().all(|gi| *gi == V::zero()), "{} gradient of a constant is not zero", kind.name());
        let mut gv = vec![V::Matrix::identity(); n];
        velocity_gradient::<V, K>(&nb, &v, kind, &renorm, &mut gv);
        assert!(gv.iter().all(|gi| *gi == V::Matrix::zero()), "{} velocity gradient of a constant", kind.name());
        let mut div = vec![f64::NAN; n];
        divergence::<V, K>(&nb, &v, kind, &renorm, &mut div);
        assert!(div.iter().all(|d| *d == 0.0), "{} divergence of a constant", kind.name());
    }
    let mut s = vec![0.0; n];
    interpolate::<V, K>(&nb, &f, true, &mut s);
    for si in &s {
        assert!((si - value).abs() <= 1e-13 * value.abs().max(1e-300), "Shepard interpolant {si} ≠ {value}");
    }
}

/// Every kernel, once each, at a fixed configuration: the renormalised estimators are
/// exact for linear fields whatever the kernel.
#[test]
fn renormalised_gradient_is_exact_for_every_kernel() {
    let coef: [f64; 16] = core::array::from_fn(|k| ((k as f64) * 0.37).sin());
    check_linear_fields::<DVec2, CubicSpline>(0.05, 1.3, 1, &coef);
    check_linear_fields::<DVec2, QuinticSpline>(0.05, 1.0, 2, &coef);
    check_linear_fields::<DVec2, WendlandC2>(0.05, 1.3, 3, &coef);
    check_linear_fields::<DVec2, WendlandC4>(0.05, 1.3, 4, &coef);
    check_linear_fields::<DVec2, TruncatedGaussian>(0.05, 1.0, 5, &coef);
    check_linear_fields::<DVec3, CubicSpline>(0.1, 1.3, 6, &coef);
    check_linear_fields::<DVec3, TruncatedGaussian>(0.2, 1.0, 7, &coef);
    check_linear_fields::<f64, CubicSpline>(0.01, 1.3, 8, &coef);
    check_linear_fields::<f64, WendlandC4>(0.01, 1.3, 9, &coef);
}

/// The plain and difference estimators are not exact on a perturbed lattice (so the exact
/// result above is the renormalisation's doing), but the difference form is close in the
/// interior.
#[test]
fn unrenormalised_gradients_are_only_approximate() {
    let cloud = Cloud::<DVec2>::new::<CubicSpline>(0.05, 1.3, 0.2, 11);
    let nb = cloud.nb();
    let n = cloud.x.len();
    let a = DVec2::new(0.3, -0.7);
    let f: Vec<f64> = cloud.x.iter().map(|x| a.dot(*x)).collect();
    let mut g = vec![DVec2::ZERO; n];
    gradient::<DVec2, CubicSpline>(&nb, &f, GradientKind::Difference, &[], &mut g);
    let interior: Vec<usize> =
        (0..n).filter(|&i| cloud.x[i].min_element() > 0.2 && cloud.x[i].max_element() < 0.8).collect();
    let max_err = interior.iter().map(|&i| (g[i] - a).length()).fold(0.0f64, f64::max);
    assert!(max_err > 1e-6, "difference gradient unexpectedly exact ({max_err:e})");
    assert!(max_err < 0.5 * a.length(), "difference gradient far off in the interior ({max_err:e})");
}
