//! The Gaussian kernel truncated at 3h, with its normalisation renormalised for the cut.

use super::Kernel;
use crate::lanes::Real;

/// Gaussian $f(q) = e^{-q^2}$ for $q < 3$, zero beyond.
///
/// The untruncated normalisation is $\pi^{-d/2}$; the cut at $q = 3$ removes the mass
/// $\operatorname{erfc} 3$ (1D), $e^{-9}$ (2D) and $\operatorname{erfc} 3 + 6 e^{-9}/\sqrt\pi$
/// (3D), so the constants below are $\pi^{-d/2} / (1 - \text{missing})$, evaluated in 30-digit
/// arithmetic (docs page `kernels.md`). The kernel is discontinuous at the cut by
/// $e^{-9} \approx 1.2 \times 10^{-4}$ of its peak.
///
/// Derivation: [docs: kernels.md, Truncated Gaussian](sph-docs:kernels.html#truncated-gaussian-truncatedgaussian-κ3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TruncatedGaussian;

impl Kernel for TruncatedGaussian {
    const NAME: &'static str = "gaussian-3h";
    const SUPPORT: f64 = 3.0;

    #[inline(always)]
    fn shape<S: Real>(q: S, _dim: usize) -> S {
        q.lt(S::splat(3.0)).select((-q * q).map(f64::exp), S::splat(0.0))
    }

    #[inline(always)]
    fn shape_derivative<S: Real>(q: S, _dim: usize) -> S {
        q.lt(S::splat(3.0)).select(S::splat(-2.0) * q * (-q * q).map(f64::exp), S::splat(0.0))
    }

    #[inline(always)]
    fn shape_derivative_over_q<S: Real>(q: S, _dim: usize) -> S {
        q.lt(S::splat(3.0)).select(S::splat(-2.0) * (-q * q).map(f64::exp), S::splat(0.0))
    }

    #[inline(always)]
    fn normalisation(dim: usize) -> f64 {
        match dim {
            1 => 0.564_202_047_051_383_3,
            2 => 0.318_349_173_592_934_9,
            _ => 0.179_666_148_218_087_2,
        }
    }
}
