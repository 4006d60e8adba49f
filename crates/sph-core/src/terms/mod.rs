//! Pair terms: the physics a scene composes, as types.
//!
//! The force pass visits every fluid particle `i` and its neighbours `j` once, builds a
//! [`Pair`] (separation, symmetrised smoothing length, kernel gradient, velocity
//! difference) and hands it to the scene's terms. A scene's physics is a tuple of terms,
//! e.g. `(Continuity<SigmaTwo>, Pressure<SigmaTwo, false>, MonaghanViscosity)`; the pass is
//! generic over it, so each term is inlined into the loop and a term the scene does not use
//! is simply not in the tuple: it costs nothing, with no per-pair branch on options.
//! Docs page `conservation.md` (σ-family), `viscosity.md`, `density-diffusion.md`.

mod continuity;
mod delta_sph;
pub mod lanes;
mod momentum;
mod monaghan1992_viscosity;
mod morris1997_viscosity;
pub mod simd;
mod stress_divergence;

pub use continuity::Continuity;
pub use delta_sph::{AntuonoDiffusion, FourtakasDiffusion, MolteniColagrossiDiffusion, TaitRoot};
pub use lanes::{LANES, PairLanes, RateLanes};
pub use momentum::{Pressure, Sigma, SigmaForm, SigmaOne, SigmaTwo};
pub use monaghan1992_viscosity::MonaghanViscosity;
pub use morris1997_viscosity::MorrisViscosity;
pub use simd::{F64x4, PairSimd, Portable, RateSimd};
pub use stress_divergence::StressDivergence;

use crate::vector::Vector;

/// Read-only views of the particle fields seen by the pair loop.
///
/// Derivation: [docs: conservation.md §4](sph-docs:conservation.html#4-discretisation-seed-eqs-4550).
#[derive(Clone, Copy, Debug)]
pub struct Fields<'a, V: Vector> {
    /// Positions.
    pub x: &'a [V],
    /// Velocities.
    pub v: &'a [V],
    /// Velocities seen by the viscous terms ([`crate::Particles::viscous_velocities`]): the
    /// same as `v` except for ghosts of no-slip walls, whose no-slip image lives here while
    /// `v` holds the free-slip image that continuity and the inviscid terms need.
    pub v_viscous: &'a [V],
    /// Whether some particle's viscous velocity differs from its velocity (`v_viscous` is a
    /// separate set): when false the viscous terms reuse `v_ij` and read nothing more.
    pub viscous_differs: bool,
    /// Masses.
    pub m: &'a [f64],
    /// Densities.
    pub rho: &'a [f64],
    /// Pressures.
    pub p: &'a [f64],
    /// Sound speeds.
    pub c: &'a [f64],
    /// Specific internal energies.
    pub u: &'a [f64],
    /// Smoothing lengths.
    pub h: &'a [f64],
    /// Inverse densities `1/ρ`, computed once per evaluation so pair terms multiply
    /// instead of divide.
    pub inv_rho: &'a [f64],
    /// Renormalised density gradients (empty unless a term asks for them).
    pub grad_rho: &'a [V],
    /// Stress tensors (empty unless a term asks for them).
    pub stress: &'a [V::Matrix],
    /// Particle kinds (fluid or ghost), for terms that treat boundary pairs differently.
    pub kind: &'a [crate::particles::ParticleKind],
}

/// One interacting pair, as seen from particle `i`.
///
/// Derivation: [docs: kernel-estimate.md §4.3](sph-docs:kernel-estimate.html#43-discrete-form-and-the-sign-of-the-seeds-eq-26).
#[derive(Clone, Copy, Debug)]
pub struct Pair<'a, V: Vector> {
    /// Index of the particle being updated.
    pub i: usize,
    /// Index of its neighbour.
    pub j: usize,
    /// `x_i − x_j` (nearest periodic image).
    pub x_ij: V,
    /// `|x_ij|²`.
    pub r2: f64,
    /// Symmetrised smoothing length `(h_i + h_j)/2`.
    pub h: f64,
    /// `∇_i W(|x_ij|, h)`; antisymmetric in i, j.
    pub grad: V,
    /// `v_i − v_j`.
    pub v_ij: V,
    /// The fields.
    pub f: &'a Fields<'a, V>,
}

impl<V: Vector> Pair<'_, V> {
    /// `v_i − v_j` with the neighbour's viscous velocity ([`Fields::v_viscous`]): what
    /// artificial and laminar viscosity act on (differs from `v_ij` only for no-slip ghosts).
    #[inline(always)]
    pub fn v_ij_viscous(&self) -> V {
        // A pass-wide constant: the branch is predicted every time, and scenes without no-slip
        // walls read no second velocity.
        if self.f.viscous_differs { self.f.v[self.i] - self.f.v_viscous[self.j] } else { self.v_ij }
    }
}

/// Per-particle rates accumulated by the pair terms.
///
/// Derivation: [docs: conservation.md §4](sph-docs:conservation.html#4-discretisation-seed-eqs-4550).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rate<V> {
    /// `dρ/dt`.
    pub drho: f64,
    /// `dv/dt` (without the body force).
    pub dv: V,
    /// `du/dt`.
    pub du: f64,
}

/// One pair contribution to the rates.
///
/// Derivation: [docs: conservation.md §4](sph-docs:conservation.html#4-discretisation-seed-eqs-4550).
pub trait PairTerm<V: Vector>: Copy + Send + Sync + core::fmt::Debug {
    /// True when the term reads [`Fields::grad_rho`] (the solver then computes it first).
    const NEEDS_DENSITY_GRADIENT: bool = false;
    /// True when the term reads [`Fields::stress`].
    const NEEDS_STRESS: bool = false;
    /// True when the term integrates density (a continuity equation); with none, the solver
    /// uses summation density.
    const INTEGRATES_DENSITY: bool = false;
    /// True when [`PairTerm::pair_both_simd`] gives both sides of a pair of fluid particles,
    /// so that the solver may visit each such pair once ([`crate::pairs_once`]). A tuple is
    /// two-sided when all its terms are.
    const TWO_SIDED: bool = false;
    /// Adds the pair's contribution to particle i's rates.
    fn pair(&self, p: &Pair<'_, V>, acc: &mut Rate<V>);
    /// Adds the contributions of [`LANES`] pairs to the lane partial sums (the form the
    /// solver's pair pass calls; see [`lanes`]). The default runs [`PairTerm::pair`] lane
    /// by lane; the hot terms override it with a branch-free form the compiler vectorises,
    /// giving each pair the same bits as `pair`.
    #[inline(always)]
    fn pair_lanes(&self, p: &PairLanes<'_, V>, acc: &mut RateLanes) {
        for l in 0..LANES {
            if p.is_valid(l) {
                let mut r = acc.lane::<V>(l);
                self.pair(&p.pair(l), &mut r);
                acc.set_lane(l, r);
            }
        }
    }
    /// The explicit-vector form of [`PairTerm::pair_lanes`] (see [`simd`]): what the
    /// solver's pair pass calls, with `S` the vector type of the copy of the pass that runs.
    /// The default goes through the array lanes of `pair_lanes`; the hot terms override it,
    /// giving each pair the same bits.
    #[inline(always)]
    fn pair_simd<S: F64x4>(&self, p: &PairSimd<'_, V, S>, acc: &mut RateSimd<S>) {
        let mut r = acc.to_lanes();
        self.pair_lanes(&p.to_lanes(), &mut r);
        *acc = RateSimd::from_lanes(&r);
    }
    /// Both sides of [`LANES`] pairs of *fluid* particles `(i, j_l)` (no lane is a ghost):
    /// adds i's contributions to `acc_i`, as [`PairTerm::pair_simd`] does, and to lane `l`
    /// of `acc_j` what `pair_simd` would add to `j_l` from the pair `(j_l, i)`, reusing what
    /// the two share (with a radial kernel `∇_j W_ji = −∇_i W_ij`). The default adds i's
    /// side only: right for a term that adds nothing between fluid particles (a wall
    /// term), which may then set [`PairTerm::TWO_SIDED`]; any other term that sets it
    /// overrides this.
    ///
    /// Derivation: [docs: benchmarks.md, Each fluid pair once](sph-docs:benchmarks.html#each-fluid-pair-once).
    #[inline(always)]
    fn pair_both_simd<S: F64x4>(&self, p: &PairSimd<'_, V, S>, acc_i: &mut RateSimd<S>, acc_j: &mut RateSimd<S>) {
        let _ = acc_j;
        self.pair_simd(p, acc_i);
    }
    /// Largest kinematic viscosity the term applies (for the viscous time-step limit).
    fn kinematic_viscosity(&self) -> f64 {
        0.0
    }
    /// Artificial-viscosity `(α, β)`, for the Monaghan time-step criterion.
    fn artificial_viscosity(&self) -> (f64, f64) {
        (0.0, 0.0)
    }
}

impl<V: Vector> PairTerm<V> for () {
    const TWO_SIDED: bool = true;
    #[inline(always)]
    fn pair(&self, _p: &Pair<'_, V>, _acc: &mut Rate<V>) {}
    #[inline(always)]
    fn pair_lanes(&self, _p: &PairLanes<'_, V>, _acc: &mut RateLanes) {}
    #[inline(always)]
    fn pair_simd<S: F64x4>(&self, _p: &PairSimd<'_, V, S>, _acc: &mut RateSimd<S>) {}
    #[inline(always)]
    fn pair_both_simd<S: F64x4>(&self, _p: &PairSimd<'_, V, S>, _i: &mut RateSimd<S>, _j: &mut RateSimd<S>) {}
}

macro_rules! tuple_terms {
    ($($t:ident $n:tt),+) => {
        impl<V: Vector, $($t: PairTerm<V>),+> PairTerm<V> for ($($t,)+) {
            const NEEDS_DENSITY_GRADIENT: bool = false $(|| $t::NEEDS_DENSITY_GRADIENT)+;
            const NEEDS_STRESS: bool = false $(|| $t::NEEDS_STRESS)+;
            const INTEGRATES_DENSITY: bool = false $(|| $t::INTEGRATES_DENSITY)+;
            const TWO_SIDED: bool = true $(&& $t::TWO_SIDED)+;
            #[inline(always)]
            fn pair(&self, p: &Pair<'_, V>, acc: &mut Rate<V>) {
                $(self.$n.pair(p, acc);)+
            }
            #[inline(always)]
            fn pair_lanes(&self, p: &PairLanes<'_, V>, acc: &mut RateLanes) {
                $(self.$n.pair_lanes(p, acc);)+
            }
            #[inline(always)]
            fn pair_simd<S: F64x4>(&self, p: &PairSimd<'_, V, S>, acc: &mut RateSimd<S>) {
                $(self.$n.pair_simd(p, acc);)+
            }
            #[inline(always)]
            fn pair_both_simd<S: F64x4>(&self, p: &PairSimd<'_, V, S>, acc_i: &mut RateSimd<S>, acc_j: &mut RateSimd<S>) {
                $(self.$n.pair_both_simd(p, acc_i, acc_j);)+
            }
            fn kinematic_viscosity(&self) -> f64 {
                0.0f64 $(.max(self.$n.kinematic_viscosity()))+
            }
            fn artificial_viscosity(&self) -> (f64, f64) {
                let mut ab = (0.0f64, 0.0f64);
                $(let t = self.$n.artificial_viscosity(); ab = (ab.0.max(t.0), ab.1.max(t.1));)+
                ab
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
