//! The quintic B-spline M6 (Schoenberg 1946; Morris 1996).

use super::Kernel;
use crate::lanes::Real;

/// Quintic spline M6, support 3h.
///
/// $f(q) = (3 - q)^5_+ - 6 (2 - q)^5_+ + 15 (1 - q)^5_+$ with $t_+ = \max(t, 0)$;
/// normalisation $\sigma_d = \tfrac1{120}, \tfrac{7}{478\pi}, \tfrac{1}{120\pi}$ in 1D, 2D, 3D.
///
/// Derivation: [docs: kernels.md, Quintic spline M6](sph-docs:kernels.html#quintic-spline-m6-quinticspline-κ3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct QuinticSpline;

/// `max(t, 0)^5` (the `maxpd` rule, which agrees with `max` for every t here: no NaN, no −0).
#[inline(always)]
fn p5<S: Real>(t: S) -> S {
    let t = t.max_of(S::splat(0.0));
    let t2 = t * t;
    t2 * t2 * t
}

/// `max(t, 0)^4`.
#[inline(always)]
fn p4<S: Real>(t: S) -> S {
    let t = t.max_of(S::splat(0.0));
    let t2 = t * t;
    t2 * t2
}

impl Kernel for QuinticSpline {
    const NAME: &'static str = "quintic-spline";
    const SUPPORT: f64 = 3.0;

    #[inline(always)]
    fn shape<S: Real>(q: S, _dim: usize) -> S {
        p5(S::splat(3.0) - q) - S::splat(6.0) * p5(S::splat(2.0) - q) + S::splat(15.0) * p5(S::splat(1.0) - q)
    }

    #[inline(always)]
    fn shape_derivative<S: Real>(q: S, _dim: usize) -> S {
        S::splat(-5.0)
            * (p4(S::splat(3.0) - q) - S::splat(6.0) * p4(S::splat(2.0) - q) + S::splat(15.0) * p4(S::splat(1.0) - q))
    }

    #[inline(always)]
    fn normalisation(dim: usize) -> f64 {
        match dim {
            1 => 1.0 / 120.0,
            2 => 7.0 / (478.0 * core::f64::consts::PI),
            _ => 1.0 / (120.0 * core::f64::consts::PI),
        }
    }
}
