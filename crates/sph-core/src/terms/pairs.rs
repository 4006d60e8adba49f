//! What a pair term sees and what it adds to: the particle fields, a chunk of pairs of one
//! target as lanes of a [`Real`] type, and the target's rates.
//!
//! [`Pairs`] holds [`Real::WIDTH`] pairs of one target `i`: one pair when the lane type is
//! `f64` (the scalar form), four in the passes' chunks. Lane `l` of a chunk is pair `4c + l`
//! of the target's neighbour stream and adds into partial sum `l` ([`RateLanes`]); the
//! partial sums are combined in a fixed order at the end ([`RateLanes::sum`]). The summation
//! order is therefore fixed by the neighbour stream alone, not by the thread count or the
//! copy of the pass that runs.

use crate::lanes::{F64x4, LANES, Lane, LaneVector, Real};
use crate::pairs_once::LaneSums;
use crate::particles::ParticleKind;
use crate::vector::{Matrix, Vector};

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
    /// Renormalised pressure gradients `Bᵀ Σ_j V_j (P_j − P_i) ∇_i W_ij` of every particle,
    /// fluid and ghosts (empty unless a term asks, [`super::PairTerm::NEEDS_RECONSTRUCTION`]).
    pub grad_p: &'a [V],
    /// Renormalised velocity gradients `∂v_a/∂x_b` of every particle, of the viscous
    /// velocities (empty unless a term asks, [`super::PairTerm::NEEDS_RECONSTRUCTION`]).
    pub grad_v: &'a [V::Matrix],
    /// Stress tensors (empty unless a term asks for them), from the scene's material.
    pub stress: &'a [V::Matrix],
    /// The Gray–Monaghan–Swift artificial stress of every particle (empty unless a term asks,
    /// [`super::PairTerm::NEEDS_ARTIFICIAL_STRESS`]).
    pub artificial_stress: &'a [V::Matrix],
    /// The artificial-viscosity coefficient α of every particle, fluid and ghosts, from the
    /// state of a switched material (empty unless a term asks, [`super::PairTerm::NEEDS_ALPHA`]).
    pub alpha: &'a [f64],
    /// Particle kinds (fluid or ghost), for terms that treat boundary pairs differently.
    pub kind: &'a [ParticleKind],
    /// Every particle's [`SingleRecord`] (empty unless the terms run in single precision,
    /// [`super::PairTerm::SINGLE`]): what the single-precision pass gathers a neighbour by.
    pub single: &'a [SingleRecord],
}

/// A particle as the single-precision pair pass reads a neighbour: `m, ρ, 1/ρ, P, c` and the
/// velocity's three components, each rounded once to f32, in one 32-byte record (one load a
/// neighbour where the f64 pass makes seven).
///
/// Explained in [docs: benchmarks.md, A single-precision pair pass](sph-docs:benchmarks.html#a-single-precision-pair-pass).
pub type SingleRecord = [f32; 8];

/// The [`SingleRecord`] of one particle.
///
/// Explained in [docs: benchmarks.md, A single-precision pair pass](sph-docs:benchmarks.html#a-single-precision-pair-pass).
#[inline]
pub fn single_record<V: Vector>((m, rho, inv_rho): (f64, f64, f64), (p, c): (f64, f64), v: V) -> SingleRecord {
    let va = |a: usize| if a < V::DIM { v.get(a) as f32 } else { 0.0 };
    [m as f32, rho as f32, inv_rho as f32, p as f32, c as f32, va(0), va(1), va(2)]
}

/// One interacting pair in vector form, as seen from particle `i`: what a term written one
/// pair at a time reads ([`each_lane`]).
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
    /// `∇_j W_ij`, the gradient with respect to the neighbour's position: `−grad` for a
    /// radial kernel, not for the ring kernel (`PairKernel::pair_gradients`).
    pub grad_j: V,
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

/// [`Real::WIDTH`] interacting pairs of one target `i`: what a pair term's one body reads.
///
/// The invalid lanes (padding past the target's last pair) have `j = i` and
/// `x_ij = v_ij = grad = 0`, `r2 = 0`: every term whose contribution carries one of those
/// factors adds an exact zero there and needs no mask; a term that does not (a constant
/// source, a non-radial kernel's self-interaction) must mask with [`Pairs::mask`].
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[derive(Clone, Copy, Debug)]
pub struct Pairs<'a, V: Vector, S: Real> {
    /// Index of the particle being updated.
    pub i: usize,
    /// Neighbour indices (a padding lane holds `i`).
    pub j: S::Index,
    /// All ones on the valid lanes.
    pub mask: S,
    /// `x_i − x_j`, component-wise (components beyond `V::DIM` are zero).
    pub x_ij: [S; 3],
    /// `|x_ij|²`.
    pub r2: S,
    /// `(h_i + h_j)/2`.
    pub h: S,
    /// `∇_i W_ij`.
    pub grad: [S; 3],
    /// `∇_j W_ij` (`−grad` for a radial kernel; `PairKernel::pair_gradients`), zero on the
    /// invalid lanes like `grad`.
    pub grad_j: [S; 3],
    /// `v_i − v_j`.
    pub v_ij: [S; 3],
    /// `m_j`.
    pub m_j: S,
    /// `ρ_j`.
    pub rho_j: S,
    /// `1/ρ_j`.
    pub inv_rho_j: S,
    /// `P_j`.
    pub p_j: S,
    /// `c_j`.
    pub c_j: S,
    /// All ones on the valid lanes whose neighbour is a ghost.
    pub ghost_mask: S,
    /// The fields.
    pub f: &'a Fields<'a, V>,
}

impl<'a, V: Vector, S: Real> Pairs<'a, V, S> {
    /// `Σ_a a_a b_a` over the first `V::DIM` components, in the order of [`Vector::dot`].
    #[inline(always)]
    pub fn dot(a: &[S; 3], b: &[S; 3]) -> S {
        let mut s = a[0] * b[0];
        for c in 1..V::DIM {
            s = s + a[c] * b[c];
        }
        s
    }

    /// A vector of the target's (or the scene's) as the same value on every lane.
    #[inline(always)]
    pub fn splat(v: V) -> [S; 3] {
        let mut out = [S::splat(0.0); 3];
        for (a, o) in out.iter_mut().enumerate().take(V::DIM) {
            *o = S::splat(v.get(a));
        }
        out
    }

    /// `s_j` per lane, for a field the struct does not carry already.
    #[inline(always)]
    pub fn gather(&self, s: &[f64]) -> S {
        S::gather(s, &self.j)
    }

    /// `v_i − v_j` with the neighbours' viscous velocities ([`Fields::v_viscous`]: the
    /// no-slip image of a no-slip ghost), what the viscous terms act on. Without a separate
    /// viscous set ([`Fields::viscous_differs`], a pass-wide constant) it is `v_ij`; padding
    /// lanes stay exactly zero.
    #[inline(always)]
    pub fn v_ij_viscous(&self) -> [S; 3] {
        if !self.f.viscous_differs {
            return self.v_ij;
        }
        let (vi, j) = (self.f.v[self.i], self.j.as_ref());
        let zero = S::splat(0.0);
        let mut out = [zero; 3];
        for (a, o) in out.iter_mut().enumerate().take(V::DIM) {
            let d = S::from_fn(|l| vi.get(a) - self.f.v_viscous[j[l]].get(a));
            *o = self.mask.select(d, zero);
        }
        out
    }

    /// Lane `l` as one pair in vector form.
    #[inline(always)]
    pub fn lane(&self, l: usize) -> Pair<'a, V> {
        let vec = |c: &[S; 3]| V::from_fn(|a| c[a].lane(l));
        Pair {
            i: self.i,
            j: self.j.as_ref()[l],
            x_ij: vec(&self.x_ij),
            r2: self.r2.lane(l),
            h: self.h.lane(l),
            grad: vec(&self.grad),
            grad_j: vec(&self.grad_j),
            v_ij: vec(&self.v_ij),
            f: self.f,
        }
    }
}

impl<'a, V: Vector> Pairs<'a, V, f64> {
    /// The one pair `p` as a single lane (the scalar form of the terms).
    #[inline(always)]
    pub fn one(p: &Pair<'a, V>) -> Self {
        let c = |v: V| [v.get(0), if V::DIM > 1 { v.get(1) } else { 0.0 }, if V::DIM > 2 { v.get(2) } else { 0.0 }];
        let (f, j) = (p.f, p.j);
        Pairs {
            i: p.i,
            j: [j],
            mask: f64::from_bits(u64::MAX),
            x_ij: c(p.x_ij),
            r2: p.r2,
            h: p.h,
            grad: c(p.grad),
            grad_j: c(p.grad_j),
            v_ij: c(p.v_ij),
            m_j: f.m[j],
            rho_j: f.rho[j],
            inv_rho_j: f.inv_rho[j],
            p_j: f.p[j],
            c_j: f.c[j],
            ghost_mask: f64::from_bits(crate::lanes::lane_mask(f.kind[j] == ParticleKind::Ghost)),
            f,
        }
    }
}

/// A target's rates in lanes of `S` (partial sums per lane).
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[derive(Clone, Copy, Debug)]
pub struct Rates<S: Real> {
    /// `dρ/dt` per lane.
    pub drho: S,
    /// `dv/dt` per lane, component-wise.
    pub dv: [S; 3],
    /// `du/dt` per lane.
    pub du: S,
}

impl<S: Real> Default for Rates<S> {
    fn default() -> Self {
        let z = S::splat(0.0);
        Self { drho: z, dv: [z; 3], du: z }
    }
}

impl<S: Real> Rates<S> {
    /// `dv[a] ∓= g[a] · s` over the first `V::DIM` components (`subtract` chooses the sign):
    /// for terms whose contribution vanishes on the invalid lanes by itself (see [`Pairs`]).
    #[inline(always)]
    pub fn add_dv<V: Vector>(&mut self, g: &[S; 3], s: S, subtract: bool) {
        for a in 0..V::DIM {
            let d = g[a] * s;
            self.dv[a] = if subtract { self.dv[a] - d } else { self.dv[a] + d };
        }
    }

    /// Lane `l` as a [`Rate`].
    #[inline(always)]
    pub fn lane<V: Vector>(&self, l: usize) -> Rate<V> {
        Rate { drho: self.drho.lane(l), dv: V::from_fn(|a| self.dv[a].lane(l)), du: self.du.lane(l) }
    }

    /// From one [`Rate`] per lane.
    #[inline(always)]
    pub fn from_rates<V: Vector>(r: &[Rate<V>]) -> Self {
        let mut dv = [S::splat(0.0); 3];
        for (a, d) in dv.iter_mut().enumerate().take(V::DIM) {
            *d = S::from_fn(|l| r[l].dv.get(a));
        }
        Self { drho: S::from_fn(|l| r[l].drho), dv, du: S::from_fn(|l| r[l].du) }
    }
}

/// A term written one pair at a time, in vector form: for a term whose arithmetic does not
/// pack (the ring kernel's Bessel tables), whose `PairTerm::pair` is then [`each_lane`].
///
/// Explained in [docs: adding-a-term.md](sph-docs:adding-a-term.html).
pub trait OnePair<V: Vector> {
    /// Adds the pair's contribution to particle i's rates (`#[inline(always)]` in the
    /// implementations, so that it is compiled into the lane loop of [`each_lane`]).
    fn one_pair(&self, p: &Pair<'_, V>, acc: &mut Rate<V>);
}

/// Runs `t` on each valid lane of `p` as one pair in vector form, adding into that lane's
/// partial sum: the lane form of a term written one pair at a time ([`OnePair`]). Each lane
/// gets the bits of the scalar call.
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[inline(always)]
pub fn each_lane<V: Vector, S: Real, T: OnePair<V>>(t: &T, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
    // Every lane's fields out of the vectors (up to eight lanes: the f32 lanes too), then
    // the pairs one at a time.
    const MAX: usize = crate::lanes::SINGLE_LANES;
    let lanes = |x: S| -> [f64; MAX] { core::array::from_fn(|l| if l < S::WIDTH { x.lane(l) } else { 0.0 }) };
    let vec = |c: &[S; 3]| [lanes(c[0]), lanes(c[1]), lanes(c[2])];
    let (x_ij, grad, grad_j, v_ij) = (vec(&p.x_ij), vec(&p.grad), vec(&p.grad_j), vec(&p.v_ij));
    let (r2, h) = (lanes(p.r2), lanes(p.h));
    let (mut drho, mut dv, mut du) = (lanes(acc.drho), vec(&acc.dv), lanes(acc.du));
    let j = p.j.as_ref();
    for l in 0..S::WIDTH {
        if !p.mask.is_set(l) {
            continue;
        }
        let at = |c: &[[f64; MAX]; 3]| V::from_fn(|a| c[a][l]);
        let pair = Pair {
            i: p.i,
            j: j[l],
            x_ij: at(&x_ij),
            r2: r2[l],
            h: h[l],
            grad: at(&grad),
            grad_j: at(&grad_j),
            v_ij: at(&v_ij),
            f: p.f,
        };
        let mut r = Rate { drho: drho[l], dv: at(&dv), du: du[l] };
        t.one_pair(&pair, &mut r);
        (drho[l], du[l]) = (r.drho, r.du);
        for (a, d) in dv.iter_mut().enumerate().take(V::DIM) {
            d[l] = r.dv.get(a);
        }
    }
    acc.drho = S::from_fn(|l| drho[l]);
    acc.du = S::from_fn(|l| du[l]);
    for a in 0..V::DIM {
        acc.dv[a] = S::from_fn(|l| dv[a][l]);
    }
}

/// Adds what the terms `t` add to particle `i` from the one pair `p` to `acc` (the scalar
/// form: `t.pair` on one lane, accumulating into `acc` as a lane of a pass does).
///
/// Explained in [docs: conservation.md §4](sph-docs:conservation.html#4-discretisation-seed-eqs-4550).
#[inline]
pub fn add_pair<V: Vector, T: super::PairTerm<V>>(t: &T, p: &Pair<'_, V>, acc: &mut Rate<V>) {
    let mut r = Rates::<f64>::from_rates(core::slice::from_ref(acc));
    t.pair(&Pairs::one(p), &mut r);
    *acc = r.lane(0);
}

/// The rates the terms `t` add to particle `i` from the one pair `p` alone ([`add_pair`]
/// from zero).
///
/// Explained in [docs: conservation.md §4](sph-docs:conservation.html#4-discretisation-seed-eqs-4550).
#[inline]
pub fn pair_rate<V: Vector, T: super::PairTerm<V>>(t: &T, p: &Pair<'_, V>) -> Rate<V> {
    let mut acc = Rate::default();
    add_pair(t, p, &mut acc);
    acc
}

/// The four partial sums of a target's rates, stored as arrays between chunks (the
/// accumulator of the passes; [`Rates`] is what the terms add to).
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RateLanes<V> {
    /// `dρ/dt` per lane.
    pub drho: Lane,
    /// `dv/dt` per lane, component-wise.
    pub dv: LaneVector,
    /// `du/dt` per lane.
    pub du: Lane,
    _v: core::marker::PhantomData<V>,
}

impl<V> Default for RateLanes<V> {
    fn default() -> Self {
        Self { drho: [0.0; LANES], dv: [[0.0; LANES]; 3], du: [0.0; LANES], _v: core::marker::PhantomData }
    }
}

impl<V: Vector> RateLanes<V> {
    /// The total: `((l0 + l1) + (l2 + l3))` for every field, a fixed order.
    #[inline(always)]
    pub fn sum(&self) -> Rate<V> {
        let s = |x: &Lane| (x[0] + x[1]) + (x[2] + x[3]);
        Rate { drho: s(&self.drho), dv: V::from_fn(|a| s(&self.dv[a])), du: s(&self.du) }
    }

    /// As lanes of `S`.
    #[inline(always)]
    pub fn load<S: F64x4>(&self) -> Rates<S> {
        Rates {
            drho: S::from_array(self.drho),
            dv: [S::from_array(self.dv[0]), S::from_array(self.dv[1]), S::from_array(self.dv[2])],
            du: S::from_array(self.du),
        }
    }

    /// Stores lanes of `S`.
    #[inline(always)]
    pub fn store<S: F64x4>(&mut self, r: &Rates<S>) {
        self.drho = r.drho.to_array();
        self.dv = [r.dv[0].to_array(), r.dv[1].to_array(), r.dv[2].to_array()];
        self.du = r.du.to_array();
    }

    /// Adds the eight f32 lanes of `r` (two chunks of the single-precision pass), widened
    /// exactly: partial sum `l` gets lane `l`, then lane `l + 4`, in f64.
    ///
    /// Explained in [docs: benchmarks.md, A single-precision pair pass](sph-docs:benchmarks.html#a-single-precision-pair-pass).
    #[inline(always)]
    pub fn add_single<S: F64x4>(&mut self, r: &Rates<S::Single>) {
        let mut a = self.load::<S>();
        let add = |x: S, y: S::Single| {
            let [lo, hi] = S::widen(y);
            (x + lo) + hi
        };
        a.drho = add(a.drho, r.drho);
        a.du = add(a.du, r.du);
        for c in 0..V::DIM {
            a.dv[c] = add(a.dv[c], r.dv[c]);
        }
        self.store(&a);
    }

    /// The eight f32 lanes of `r` widened exactly into two sets of partial sums (lanes 0–3,
    /// then 4–7): the neighbours' sides of a chunk pair in the single-precision once-pass.
    ///
    /// Explained in [docs: benchmarks.md, A single-precision pair pass](sph-docs:benchmarks.html#a-single-precision-pair-pass).
    #[inline(always)]
    pub fn from_single<S: F64x4>(r: &Rates<S::Single>) -> [Self; 2] {
        let zero = S::splat(0.0);
        let (mut lo, mut hi) =
            (Rates { drho: zero, dv: [zero; 3], du: zero }, Rates { drho: zero, dv: [zero; 3], du: zero });
        [lo.drho, hi.drho] = S::widen(r.drho);
        [lo.du, hi.du] = S::widen(r.du);
        for c in 0..V::DIM {
            [lo.dv[c], hi.dv[c]] = S::widen(r.dv[c]);
        }
        let (mut a, mut b) = (Self::default(), Self::default());
        a.store(&lo);
        b.store(&hi);
        [a, b]
    }
}

impl<V: Vector> LaneSums for RateLanes<V> {
    type Total = Rate<V>;
    #[inline(always)]
    fn add_to(&self, r: &mut Rate<V>) {
        let d = self.sum();
        r.drho += d.drho;
        r.dv += d.dv;
        r.du += d.du;
    }
    #[inline(always)]
    fn add_lane_to(&self, l: usize, s: &mut Rate<V>) {
        s.drho += self.drho[l];
        for a in 0..V::DIM {
            s.dv.set(a, s.dv.get(a) + self.dv[a][l]);
        }
        s.du += self.du[l];
    }
}

/// `Σ_a M_ra g_a` per component, over the first `V::DIM`, in the order of
/// [`Matrix::mul_vec`]; `m(r, c)` gives entry `(r, c)` per lane.
///
/// Explained in [docs: viscosity.md §2](sph-docs:viscosity.html#2-stress-divergence-in-sph--stressdivergence-seed-eqs-130136).
#[inline(always)]
pub fn mul_vec<V: Vector, S: Real>(m: impl Fn(usize, usize) -> S, g: &[S; 3]) -> [S; 3] {
    let mut out = [S::splat(0.0); 3];
    for (r, o) in out.iter_mut().enumerate().take(V::DIM) {
        let mut s = m(r, 0) * g[0];
        for c in 1..V::DIM {
            s = s + m(r, c) * g[c];
        }
        *o = s;
    }
    out
}

/// Entry `(r, c)` of the matrices `ms[j_l]` per lane.
///
/// Explained in [docs: viscosity.md §2](sph-docs:viscosity.html#2-stress-divergence-in-sph--stressdivergence-seed-eqs-130136).
#[inline(always)]
pub fn gather_entry<V: Vector, S: Real>(ms: &[V::Matrix], j: &S::Index, r: usize, c: usize) -> S {
    let j = j.as_ref();
    S::from_fn(|l| ms[j[l]].get(r, c))
}
