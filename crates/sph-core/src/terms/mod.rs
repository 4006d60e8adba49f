//! Pair terms: the physics a scene composes, as types.
//!
//! The force pass visits every fluid particle `i` and its neighbours `j`, builds the lanes
//! of [`Pairs`] (separations, symmetrised smoothing lengths, kernel gradients, velocity
//! differences, the neighbours' fields) and hands them to the scene's terms. A scene's
//! physics is a tuple of terms, e.g. `(Continuity<SigmaTwo>, Pressure<SigmaTwo, false>,
//! MonaghanViscosity)`; the pass is generic over it, so each term is inlined into the loop
//! and a term the scene does not use is simply not in the tuple: it costs nothing, with no
//! per-pair branch on options.
//!
//! Each term is written once, generic over the lane type ([`crate::lanes::Real`]): the
//! scalar form (`f64`, one pair), the baseline copy of a pass and its AVX2 and AVX-512
//! copies all compile from that one body, so they give the same bits by construction.
//! Docs page `conservation.md` (σ-family), `viscosity.md`, `density-diffusion.md`, and
//! `adding-a-term.md` for how to write one.

mod continuity;
mod delta_sph;
mod gray2001_artificial_stress;
mod momentum;
mod monaghan1992_viscosity;
mod morris1997_viscosity;
mod pairs;
mod price2008_conductivity;
mod single_precision;
mod stress_divergence;
mod zhang2017_riemann;

pub use continuity::Continuity;
pub use delta_sph::{AntuonoDiffusion, FourtakasDiffusion, MolteniColagrossiDiffusion, TaitRoot};
pub use gray2001_artificial_stress::{ArtificialStress, artificial_stress_tensor, symmetric_eigen};
pub use momentum::{Pressure, Sigma, SigmaForm, SigmaOne, SigmaTwo};
pub use monaghan1992_viscosity::{MonaghanViscosity, SwitchedViscosity};
pub use morris1997_viscosity::MorrisViscosity;
pub use pairs::{
    Fields, OnePair, Pair, Pairs, Rate, RateLanes, Rates, SingleRecord, add_pair, each_lane, gather_entry, mul_vec,
    pair_rate, single_record,
};
pub use price2008_conductivity::ArtificialConductivity;
pub use single_precision::SinglePrecision;
pub use stress_divergence::{StressDivergence, StressDivergenceWithWork};
pub use zhang2017_riemann::{RiemannContinuity, RiemannContinuityReconstructed, RiemannPressure};

use crate::lanes::Real;
use crate::vector::Vector;

/// One pair contribution to the rates: one body, [`PairTerm::pair`], generic over the lane
/// type, and for the terms that declare [`PairTerm::TWO_SIDED`] a second,
/// [`PairTerm::pair_both`], that gives both sides of a pair of fluid particles.
///
/// Explained in [docs: adding-a-term.md](sph-docs:adding-a-term.html).
pub trait PairTerm<V: Vector>: Copy + Send + Sync + core::fmt::Debug {
    /// True when the term reads [`Fields::grad_rho`] (the solver then computes it first).
    const NEEDS_DENSITY_GRADIENT: bool = false;
    /// True when the term reads [`Fields::stress`] (the scene's material then provides it).
    const NEEDS_STRESS: bool = false;
    /// True when the term reads [`Fields::artificial_stress`] (the solver then computes it
    /// from the material's stress with [`PairTerm::artificial_stress_epsilon`]).
    const NEEDS_ARTIFICIAL_STRESS: bool = false;
    /// True when the term reads [`Fields::grad_p`] and [`Fields::grad_v`], the renormalised
    /// pressure and velocity gradients of every particle (a reconstruction of the pair's
    /// left and right states: the solver then computes them in its pre-pass).
    const NEEDS_RECONSTRUCTION: bool = false;
    /// True when the term reads [`Fields::alpha`], the per-particle viscosity coefficient of
    /// a switched material (`material::Material::SWITCHED`, which the scene must then use).
    const NEEDS_ALPHA: bool = false;
    /// True when the term integrates density (a continuity equation); with none, the solver
    /// uses summation density.
    const INTEGRATES_DENSITY: bool = false;
    /// True when [`PairTerm::pair_both`] gives both sides of a pair of fluid particles, so
    /// that the solver may visit each such pair once ([`crate::pairs_once`]). Every term
    /// states it; a tuple is two-sided when all its terms are. A term that declares it must
    /// define `pair_both` (the default refuses to compile for it).
    const TWO_SIDED: bool;
    /// True when [`PairTerm::pair_both`] takes the neighbour's side from the pair's second
    /// gradient ([`Pairs::grad_j`], `∇_j W_ij`) and not from `∇_j W_ji = −∇_i W_ij`: then it
    /// holds for a kernel whose gradient is not antisymmetric (the ring kernel), and the
    /// solver visits each fluid pair once with such a kernel too. A tuple reads it when all
    /// its terms do.
    ///
    /// Derivation: [docs: benchmarks.md, Each fluid pair once](sph-docs:benchmarks.html#each-fluid-pair-once).
    const BOTH_READS_GRAD_J: bool = false;
    /// True when the pair pass computes the terms on eight f32 lanes ([`SinglePrecision`]);
    /// a tuple does when one of its members does.
    ///
    /// Explained in [docs: benchmarks.md, A single-precision pair pass](sph-docs:benchmarks.html#a-single-precision-pair-pass).
    const SINGLE: bool = false;
    /// Adds the contributions of the [`Real::WIDTH`] pairs of `p` to the lane partial sums
    /// of particle `i`'s rates. Padding lanes must add nothing (see [`Pairs`]).
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>);
    /// Both sides of pairs of *fluid* particles `(i, j_l)` (no lane is a ghost): adds i's
    /// contributions to `acc_i`, as [`PairTerm::pair`] does, and to lane `l` of `acc_j` what
    /// `pair` would add to `j_l` from the pair `(j_l, i)`, reusing what the two share (with
    /// a radial kernel `∇_j W_ji = −∇_i W_ij`). The solver calls it only on two-sided terms;
    /// the default stops the build for a term that declares [`PairTerm::TWO_SIDED`] and
    /// does not define it (so no side is ever dropped silently).
    ///
    /// Derivation: [docs: benchmarks.md, Each fluid pair once](sph-docs:benchmarks.html#each-fluid-pair-once).
    #[inline(always)]
    fn pair_both<S: Real>(&self, p: &Pairs<'_, V, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
        const { assert!(!Self::TWO_SIDED, "a PairTerm that declares TWO_SIDED must define pair_both") };
        let _ = (p, acc_i, acc_j);
    }
    /// Largest kinematic viscosity the term applies (for the viscous time-step limit).
    fn kinematic_viscosity(&self) -> f64 {
        0.0
    }
    /// Artificial-viscosity `(α, β)`, for the Monaghan time-step criterion.
    fn artificial_viscosity(&self) -> (f64, f64) {
        (0.0, 0.0)
    }
    /// The ε of the Gray–Monaghan–Swift artificial stress the term reads (0 for none).
    fn artificial_stress_epsilon(&self) -> f64 {
        0.0
    }
}

impl<V: Vector> PairTerm<V> for () {
    const TWO_SIDED: bool = true;
    const BOTH_READS_GRAD_J: bool = true;
    #[inline(always)]
    fn pair<S: Real>(&self, _p: &Pairs<'_, V, S>, _acc: &mut Rates<S>) {}
    #[inline(always)]
    fn pair_both<S: Real>(&self, _p: &Pairs<'_, V, S>, _i: &mut Rates<S>, _j: &mut Rates<S>) {}
}

macro_rules! tuple_terms {
    ($($t:ident $n:tt),+) => {
        impl<V: Vector, $($t: PairTerm<V>),+> PairTerm<V> for ($($t,)+) {
            const NEEDS_DENSITY_GRADIENT: bool = false $(|| $t::NEEDS_DENSITY_GRADIENT)+;
            const NEEDS_STRESS: bool = false $(|| $t::NEEDS_STRESS)+;
            const INTEGRATES_DENSITY: bool = false $(|| $t::INTEGRATES_DENSITY)+;
            const NEEDS_ARTIFICIAL_STRESS: bool = false $(|| $t::NEEDS_ARTIFICIAL_STRESS)+;
            const NEEDS_RECONSTRUCTION: bool = false $(|| $t::NEEDS_RECONSTRUCTION)+;
            const NEEDS_ALPHA: bool = false $(|| $t::NEEDS_ALPHA)+;
            const TWO_SIDED: bool = true $(&& $t::TWO_SIDED)+;
            const BOTH_READS_GRAD_J: bool = true $(&& $t::BOTH_READS_GRAD_J)+;
            const SINGLE: bool = false $(|| $t::SINGLE)+;
            #[inline(always)]
            fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
                $(self.$n.pair(p, acc);)+
            }
            #[inline(always)]
            fn pair_both<S: Real>(&self, p: &Pairs<'_, V, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
                $(self.$n.pair_both(p, acc_i, acc_j);)+
            }
            fn kinematic_viscosity(&self) -> f64 {
                0.0f64 $(.max(self.$n.kinematic_viscosity()))+
            }
            fn artificial_viscosity(&self) -> (f64, f64) {
                let mut ab = (0.0f64, 0.0f64);
                $(let t = self.$n.artificial_viscosity(); ab = (ab.0.max(t.0), ab.1.max(t.1));)+
                ab
            }
            fn artificial_stress_epsilon(&self) -> f64 {
                0.0f64 $(.max(self.$n.artificial_stress_epsilon()))+
            }
        }
    };
}
tuple_terms!(A 0);
tuple_terms!(A 0, B 1);
tuple_terms!(A 0, B 1, C 2);
tuple_terms!(A 0, B 1, C 2, D 3);
tuple_terms!(A 0, B 1, C 2, D 3, E 4);
tuple_terms!(A 0, B 1, C 2, D 3, E 4, F 5);
tuple_terms!(A 0, B 1, C 2, D 3, E 4, F 5, G 6);
