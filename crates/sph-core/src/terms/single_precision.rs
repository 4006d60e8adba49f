//! The single-precision pair pass as a choice of the scene: [`SinglePrecision`] wraps a tuple
//! of terms, and the pair pass then runs them on eight f32 lanes (two chunks of the f64 pass
//! at a time) and adds each chunk's results to its f64 sums. The particles, the neighbour
//! search, the density, the pre-pass and the integrator stay f64. Docs page `benchmarks.md`,
//! "A single-precision pair pass".

use super::{PairTerm, Pairs, Rates};
use crate::lanes::Real;
use crate::vector::Vector;

/// The terms `T`, computed by the pair pass in single precision (eight f32 lanes: each pair's
/// separation, kernel gradient, velocity difference and the neighbour's fields rounded once
/// from f64, the terms' arithmetic in f32, the sums in f64). A scene that does not wrap its
/// terms compiles no f32 code. Terms whose lanes are not all packed arithmetic (the ring
/// kernel's, those written a pair at a time with `each_lane`) do not build under it: the
/// four-lane conversions they use refuse eight lanes at compile time.
///
/// Explained in [docs: benchmarks.md, A single-precision pair pass](sph-docs:benchmarks.html#a-single-precision-pair-pass).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SinglePrecision<T>(pub T);

impl<V: Vector, T: PairTerm<V>> PairTerm<V> for SinglePrecision<T> {
    const NEEDS_DENSITY_GRADIENT: bool = T::NEEDS_DENSITY_GRADIENT;
    const NEEDS_STRESS: bool = T::NEEDS_STRESS;
    const NEEDS_ARTIFICIAL_STRESS: bool = T::NEEDS_ARTIFICIAL_STRESS;
    const NEEDS_RECONSTRUCTION: bool = T::NEEDS_RECONSTRUCTION;
    const NEEDS_ALPHA: bool = T::NEEDS_ALPHA;
    const INTEGRATES_DENSITY: bool = T::INTEGRATES_DENSITY;
    const TWO_SIDED: bool = T::TWO_SIDED;
    const BOTH_READS_GRAD_J: bool = T::BOTH_READS_GRAD_J;
    const SINGLE: bool = true;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
        self.0.pair(p, acc);
    }
    #[inline(always)]
    fn pair_both<S: Real>(&self, p: &Pairs<'_, V, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
        self.0.pair_both(p, acc_i, acc_j);
    }
    fn kinematic_viscosity(&self) -> f64 {
        self.0.kinematic_viscosity()
    }
    fn artificial_viscosity(&self) -> (f64, f64) {
        self.0.artificial_viscosity()
    }
    fn artificial_stress_epsilon(&self) -> f64 {
        self.0.artificial_stress_epsilon()
    }
}
