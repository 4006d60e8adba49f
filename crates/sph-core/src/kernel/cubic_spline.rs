//! The cubic B-spline M4 (Monaghan & Lattanzio 1985), seed eq. 16 and eqs. 80–88.

use super::Kernel;
use crate::lanes::Real;

/// Cubic spline M4, support 2h.
///
/// $$f(q) = \begin{cases} 1 - \tfrac32 q^2 + \tfrac34 q^3, & 0 \le q < 1, \cr
/// \tfrac14 (2 - q)^3, & 1 \le q < 2, \cr 0, & q \ge 2, \end{cases}$$
///
/// normalisation $\sigma_d = \tfrac23, \tfrac{10}{7\pi}, \tfrac1\pi$ in 1D, 2D, 3D. The seed's
/// eq. 16 writes the prefactor as $\alpha/h^2$, which is the 2D case only ($\alpha/h^d$ in
/// general); docs page `kernels.md`, errata eq. 16.
///
/// Derivation: [docs: kernels.md, Cubic spline M4](sph-docs:kernels.html#cubic-spline-m4-cubicspline-κ2).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CubicSpline;

impl Kernel for CubicSpline {
    const NAME: &'static str = "cubic-spline";
    const SUPPORT: f64 = 2.0;

    #[inline(always)]
    fn shape<S: Real>(q: S, _dim: usize) -> S {
        // Both pieces computed and selected (branch-free, so the lanes pack).
        let inner = S::splat(1.0) - S::splat(1.5) * q * q + S::splat(0.75) * q * q * q;
        let t = S::splat(2.0) - q;
        let outer = S::splat(0.25) * t * t * t;
        q.lt(S::splat(1.0)).select(inner, q.lt(S::splat(2.0)).select(outer, S::splat(0.0)))
    }

    /// Seed eqs. 80–81: $\tfrac94 q^2 - 3q$ and $3(-q^2/4 + q - 1) = -\tfrac34 (2 - q)^2$.
    #[inline(always)]
    fn shape_derivative<S: Real>(q: S, _dim: usize) -> S {
        let inner = (S::splat(2.25) * q - S::splat(3.0)) * q;
        let t = S::splat(2.0) - q;
        let outer = S::splat(-0.75) * t * t;
        q.lt(S::splat(1.0)).select(inner, q.lt(S::splat(2.0)).select(outer, S::splat(0.0)))
    }

    #[inline(always)]
    fn normalisation(dim: usize) -> f64 {
        match dim {
            1 => 2.0 / 3.0,
            2 => 10.0 / (7.0 * core::f64::consts::PI),
            _ => core::f64::consts::FRAC_1_PI,
        }
    }
}
