//! Wendland (1995) compactly supported kernels, in the support-2h scaling of Dehnen & Aly (2012).

use super::Kernel;
use crate::lanes::Real;

/// Wendland C2, support 2h.
///
/// 2D/3D: $f(q) = (1 - q/2)^4 (2q + 1)$, normalisation $\sigma_2 = \tfrac{7}{4\pi}$ and
/// $\sigma_3 = \tfrac{21}{16\pi}$. 1D (the C2 function of the 1D family):
/// $f(q) = (1 - q/2)^3 (\tfrac32 q + 1)$, normalisation $\sigma_1 = \tfrac58$.
///
/// Derivation: [docs: kernels.md, Wendland C2](sph-docs:kernels.html#c2).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct WendlandC2;

/// Wendland C4, support 2h.
///
/// 2D/3D: $f(q) = (1 - q/2)^6 (\tfrac{35}{12} q^2 + 3q + 1)$, normalisation
/// $\sigma_2 = \tfrac{9}{4\pi}$ and $\sigma_3 = \tfrac{495}{256\pi}$. 1D:
/// $f(q) = (1 - q/2)^5 (2q^2 + \tfrac52 q + 1)$, normalisation $\sigma_1 = \tfrac34$.
///
/// Derivation: [docs: kernels.md, Wendland C4](sph-docs:kernels.html#c4).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct WendlandC4;

impl Kernel for WendlandC2 {
    const NAME: &'static str = "wendland-c2";
    const SUPPORT: f64 = 2.0;

    #[inline(always)]
    fn shape<S: Real>(q: S, dim: usize) -> S {
        let t = (S::splat(1.0) - S::splat(0.5) * q).max_of(S::splat(0.0));
        if dim == 1 {
            t * t * t * (S::splat(1.5) * q + S::splat(1.0))
        } else {
            (t * t) * (t * t) * (S::splat(2.0) * q + S::splat(1.0))
        }
    }

    #[inline(always)]
    fn shape_derivative<S: Real>(q: S, dim: usize) -> S {
        let t = (S::splat(1.0) - S::splat(0.5) * q).max_of(S::splat(0.0));
        // d/dq[t³ (3q/2 + 1)] = −3 q t² (1D);  d/dq[t⁴ (2q + 1)] = −5 q t³ (2D/3D)
        if dim == 1 { S::splat(-3.0) * q * t * t } else { S::splat(-5.0) * q * t * t * t }
    }

    #[inline(always)]
    fn shape_derivative_over_q<S: Real>(q: S, dim: usize) -> S {
        let t = (S::splat(1.0) - S::splat(0.5) * q).max_of(S::splat(0.0));
        if dim == 1 { S::splat(-3.0) * t * t } else { S::splat(-5.0) * t * t * t }
    }

    #[inline(always)]
    fn normalisation(dim: usize) -> f64 {
        match dim {
            1 => 5.0 / 8.0,
            2 => 7.0 / (4.0 * core::f64::consts::PI),
            _ => 21.0 / (16.0 * core::f64::consts::PI),
        }
    }
}

impl Kernel for WendlandC4 {
    const NAME: &'static str = "wendland-c4";
    const SUPPORT: f64 = 2.0;

    #[inline(always)]
    fn shape<S: Real>(q: S, dim: usize) -> S {
        let t = (S::splat(1.0) - S::splat(0.5) * q).max_of(S::splat(0.0));
        let t2 = t * t;
        if dim == 1 {
            t2 * t2 * t * ((S::splat(2.0) * q + S::splat(2.5)) * q + S::splat(1.0))
        } else {
            t2 * t2 * t2 * ((S::splat(35.0 / 12.0) * q + S::splat(3.0)) * q + S::splat(1.0))
        }
    }

    #[inline(always)]
    fn shape_derivative<S: Real>(q: S, dim: usize) -> S {
        let t = (S::splat(1.0) - S::splat(0.5) * q).max_of(S::splat(0.0));
        let t2 = t * t;
        if dim == 1 {
            // d/dq[t⁵ (2q² + 5q/2 + 1)] = −(7/2) q (2q + 1) t⁴
            S::splat(-3.5) * q * (S::splat(2.0) * q + S::splat(1.0)) * t2 * t2
        } else {
            // d/dq[t⁶ (35q²/12 + 3q + 1)] = −(7/3) q (5q + 2) t⁵
            S::splat(-(7.0 / 3.0)) * q * (S::splat(5.0) * q + S::splat(2.0)) * t2 * t2 * t
        }
    }

    #[inline(always)]
    fn shape_derivative_over_q<S: Real>(q: S, dim: usize) -> S {
        let t = (S::splat(1.0) - S::splat(0.5) * q).max_of(S::splat(0.0));
        let t2 = t * t;
        if dim == 1 {
            S::splat(-3.5) * (S::splat(2.0) * q + S::splat(1.0)) * t2 * t2
        } else {
            S::splat(-(7.0 / 3.0)) * (S::splat(5.0) * q + S::splat(2.0)) * t2 * t2 * t
        }
    }

    #[inline(always)]
    fn normalisation(dim: usize) -> f64 {
        match dim {
            1 => 0.75,
            2 => 9.0 / (4.0 * core::f64::consts::PI),
            _ => 495.0 / (256.0 * core::f64::consts::PI),
        }
    }
}
