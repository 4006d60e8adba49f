//! The pair pass of the terms: for each fluid particle, the sum over its neighbours of the
//! scene's tuple of pair terms, four neighbours at a time, in the copy of the lane pass the
//! configuration allows; each pair of fluid particles once where the kernel and the terms
//! allow it ([`crate::pairs_once`]).

use crate::cpu::Simd;
use crate::gather::{LanePair, NeighbourLanes, Neighbourhood, gather_lanes};
use crate::kernel::{PairKernel, UniformScale};
use crate::lanes::{F64x4, LANES, Real, SINGLE_LANES, Single, lane_mask};
use crate::pairs_once::{LanePairBoth, PairsOnceScratch, pairs_once};
use crate::particles::{ParticleKind, Particles};
use crate::terms::{Fields, PairTerm, Pairs, Rate, RateLanes, Rates};
use crate::vector::Vector;

/// The pair pass of the terms: `rates[i] = Σ_j terms(i, j)` (plus the body force on `dv`)
/// over the fluid targets; with `once` scratch and two-sided terms (over an antisymmetric
/// kernel gradient, or reading the neighbour's own), each pair of fluid particles once
/// ([`crate::pairs_once`]), else from both sides.
///
/// Not inlined into [`Solver::evaluate`], so that profiles (callgrind) show it as one
/// function: the cost of one call per evaluation is nothing next to the pass.
#[inline(never)]
pub(super) fn pair_pass<V: Vector, K: PairKernel<V>, T: PairTerm<V>>(
    nb: &Neighbourhood<'_, V>,
    fields: &Fields<'_, V>,
    terms: T,
    body_force: Option<V>,
    (once, uniform_h, simd): (Option<&mut PairsOnceScratch<Rate<V>>>, Option<f64>, Simd),
    rates: &mut [Rate<V>],
) {
    // The lanes read the neighbours' fields unchecked (`TermPass::pair`): every neighbour
    // index is an entry of the cell order, a permutation of `0..n` (and every target is
    // below n), so this one check per pass covers every read.
    let n = nb.grid.cell_order().len();
    let sized = [fields.x.len(), fields.v.len(), fields.m.len(), fields.rho.len(), fields.inv_rho.len()]
        .into_iter()
        .chain([fields.p.len(), fields.c.len(), fields.kind.len(), nb.h.len(), nb.x.len()])
        .all(|len| len >= n)
        && (!T::SINGLE || fields.single.len() >= n);
    assert!(sized && rates.len() <= n, "pair pass: the fields must cover the cell list's {n} particles");
    const {
        assert!(
            !T::SINGLE || K::ANTISYMMETRIC,
            "SinglePrecision: the single-precision pair pass is for radial kernels (the ring kernel's tables are f64)"
        )
    };
    // `uniform_h`: `uniform_smoothing` of every particle's length (the caller's scan).
    let uniform = uniform_h.map(K::uniform_scale);
    let pass = TermPass::<V, K, T> { fields, terms, uniform, _kernel: core::marker::PhantomData };
    let add_body_force = |mut r: Rate<V>| {
        if let Some(g) = body_force {
            r.dv += g;
        }
        r
    };
    // The once-pass needs two-sided terms, and an antisymmetric kernel gradient unless the
    // terms take the neighbour's side from its own gradient (`grad_j`). That is a constant
    // condition, so a scene whose kernel or terms rule it out does not compile it: codegen
    // skips the dead arm and everything only it calls (the two copies of the once-pass in a
    // ring-kernel test binary, over terms written a pair at a time, had made it a 9-minute
    // build).
    if const { T::TWO_SIDED && (K::ANTISYMMETRIC || T::BOTH_READS_GRAD_J) }
        && let Some(scratch) = once
    {
        return pairs_once(nb, (K::CUTOFF, simd), scratch, &pass, rates, add_body_force);
    }
    let finish = |acc: RateLanes<V>| add_body_force(acc.sum());
    gather_lanes(nb, K::CUTOFF, simd, rates, |_| RateLanes::default(), &pass, finish);
}

/// The pair of the pair pass: kernel gradients and velocity differences of the lanes, then
/// the terms.
struct TermPass<'a, V: Vector, K, T> {
    fields: &'a Fields<'a, V>,
    terms: T,
    /// The kernel's factors of `h` when every particle has the same one.
    uniform: Option<UniformScale>,
    _kernel: core::marker::PhantomData<K>,
}

impl<V: Vector, K: PairKernel<V>, T: PairTerm<V>> LanePair<RateLanes<V>> for TermPass<'_, V, K, T> {
    #[inline(always)]
    fn pair<S: F64x4>(&self, i: usize, n: &NeighbourLanes<S>, acc: &mut RateLanes<V>) {
        let lanes = self.lanes::<S, true>(i, n);
        let mut r = acc.load::<S>();
        self.terms.pair(&lanes, &mut r);
        acc.store(&r);
    }
    #[inline(always)]
    fn uniform_h(&self) -> Option<f64> {
        self.uniform.map(|s| s.h)
    }
    const CHUNKS: usize = if T::SINGLE { 2 } else { 1 };
    /// The single-precision pass: both chunks as eight f32 lanes, added to the f64 sums.
    #[inline(always)]
    fn pair_two<S: F64x4>(&self, i: usize, n: &[NeighbourLanes<S>; 2], acc: &mut RateLanes<V>) {
        let lanes = self.single_lanes::<S, true>(i, n);
        let mut r = Rates::<S::Single>::default();
        self.terms.pair(&lanes, &mut r);
        acc.add_single::<S>(&r);
    }
}

impl<V: Vector, K: PairKernel<V>, T: PairTerm<V>> LanePairBoth<RateLanes<V>> for TermPass<'_, V, K, T> {
    // A radial kernel's gradient vanishes at x_ij = 0; a ring's with itself does not.
    const SELF_PAIR: bool = !K::ANTISYMMETRIC;
    #[inline(always)]
    fn both<S: F64x4>(&self, i: usize, n: &NeighbourLanes<S>, acc_i: &mut RateLanes<V>, acc_j: &mut RateLanes<V>) {
        // Fluid neighbours only: no kinds to read.
        let lanes = self.lanes::<S, false>(i, n);
        let (mut ri, mut rj) = (acc_i.load::<S>(), acc_j.load::<S>());
        self.terms.pair_both(&lanes, &mut ri, &mut rj);
        acc_i.store(&ri);
        acc_j.store(&rj);
    }
    #[inline(always)]
    fn both_two<S: F64x4>(
        &self,
        i: usize,
        n: &[NeighbourLanes<S>; 2],
        acc_i: &mut RateLanes<V>,
        acc_j: &mut [RateLanes<V>; 2],
    ) {
        let lanes = self.single_lanes::<S, false>(i, n);
        let (mut ri, mut rj) = (Rates::<S::Single>::default(), Rates::<S::Single>::default());
        self.terms.pair_both(&lanes, &mut ri, &mut rj);
        acc_i.add_single::<S>(&ri);
        *acc_j = RateLanes::from_single::<S>(&rj);
    }
}

impl<V: Vector, K: PairKernel<V>, T: PairTerm<V>> TermPass<'_, V, K, T> {
    /// Both kernel gradients of the lanes (of any width), zero on the invalid lanes (a
    /// non-radial kernel need not vanish at x_ij = 0), so the terms need no masks there (see
    /// `Pairs`).
    #[inline(always)]
    fn gradients<S: Real>(&self, xi: V, (x_ij, r2, h): (&[S; 3], S, S), mask: S) -> [[S; 3]; 2] {
        let [mut grad, mut grad_j] = match &self.uniform {
            Some(scale) => K::pair_gradients_uniform::<S>(xi, x_ij, r2, scale),
            None => K::pair_gradients::<S>(xi, x_ij, r2, h),
        };
        for a in 0..V::DIM {
            grad[a] = mask.select(grad[a], S::splat(0.0));
            // An antisymmetric kernel's second gradient is the first negated: from the masked
            // one, so no select more (and nothing at all where no term reads it).
            grad_j[a] = if K::ANTISYMMETRIC { -grad[a] } else { mask.select(grad_j[a], S::splat(0.0)) };
        }
        [grad, grad_j]
    }

    /// The lanes' fields, kernel gradients and velocity differences; the ghost mask only
    /// when `GHOSTS` (else no lane is a ghost).
    #[inline(always)]
    fn lanes<S: F64x4, const GHOSTS: bool>(&self, i: usize, n: &NeighbourLanes<S>) -> Pairs<'_, V, S> {
        let f = self.fields;
        let vi = f.v[i];
        let mut v_ij = [[0.0; LANES]; 3];
        let (mut m_j, mut rho_j, mut inv_rho_j, mut p_j, mut c_j) =
            ([0.0; LANES], [0.0; LANES], [0.0; LANES], [0.0; LANES], [0.0; LANES]);
        let mut ghost_mask = [0u64; LANES];
        for l in 0..LANES {
            let j = n.j[l];
            // SAFETY: j is an entry of the cell order (or the target i), below the length
            // of every field (checked once in `pair_pass`).
            let vj = unsafe {
                m_j[l] = *f.m.get_unchecked(j);
                rho_j[l] = *f.rho.get_unchecked(j);
                inv_rho_j[l] = *f.inv_rho.get_unchecked(j);
                p_j[l] = *f.p.get_unchecked(j);
                c_j[l] = *f.c.get_unchecked(j);
                if GHOSTS {
                    ghost_mask[l] = lane_mask(*f.kind.get_unchecked(j) == ParticleKind::Ghost);
                }
                *f.v.get_unchecked(j)
            };
            for a in 0..V::DIM {
                v_ij[a][l] = vi.get(a) - vj.get(a);
            }
        }
        let vec = |c: &[[f64; LANES]; 3]| [S::from_array(c[0]), S::from_array(c[1]), S::from_array(c[2])];
        let (mask, x_ij, r2, h) = (n.mask, n.x_ij, n.r2, n.h);
        let [grad, grad_j] = self.gradients(f.x[i], (&x_ij, r2, h), mask);
        Pairs {
            i,
            j: n.j,
            mask,
            ghost_mask: mask.and(S::from_bits(ghost_mask)),
            x_ij,
            r2,
            h,
            grad,
            grad_j,
            v_ij: vec(&v_ij),
            m_j: S::from_array(m_j),
            rho_j: S::from_array(rho_j),
            inv_rho_j: S::from_array(inv_rho_j),
            p_j: S::from_array(p_j),
            c_j: S::from_array(c_j),
            f,
        }
    }
}

impl<V: Vector, K: PairKernel<V>, T: PairTerm<V>> TermPass<'_, V, K, T> {
    /// [`TermPass::lanes`] of two chunks as eight f32 lanes: the separations, `r²` and `h` of
    /// the fill rounded from f64, the neighbours' fields from their records
    /// ([`Fields::single`], one load a neighbour and a transpose), `v_ij` from the rounded
    /// velocities, then the kernel gradients in f32.
    #[inline(always)]
    fn single_lanes<S: F64x4, const GHOSTS: bool>(
        &self,
        i: usize,
        n: &[NeighbourLanes<S>; 2],
    ) -> Pairs<'_, V, S::Single> {
        const W: usize = SINGLE_LANES;
        type L<S> = <S as F64x4>::Single;
        let f = self.fields;
        let j: [usize; W] = [n[0].j[0], n[0].j[1], n[0].j[2], n[0].j[3], n[1].j[0], n[1].j[1], n[1].j[2], n[1].j[3]];
        // SAFETY: as in `lanes`: every j is an entry of the cell order (or the target), below
        // the length of every field, the records' included (checked once in `pair_pass`).
        let rec = |l: usize| unsafe { f.single.get_unchecked(j[l]) };
        let [m_j, rho_j, inv_rho_j, p_j, c_j, vx, vy, vz] =
            L::<S>::from_records([rec(0), rec(1), rec(2), rec(3), rec(4), rec(5), rec(6), rec(7)]);
        let mut ghost_mask = [0u32; W];
        if GHOSTS {
            for l in 0..W {
                // SAFETY: as above.
                ghost_mask[l] = lane_mask(unsafe { *f.kind.get_unchecked(j[l]) } == ParticleKind::Ghost) as u32;
            }
        }
        // SAFETY: i is a target, below every field's length.
        let own = unsafe { f.single.get_unchecked(i) };
        let vj = [vx, vy, vz];
        let zero = L::<S>::splat(0.0);
        let mut v_ij = [zero; 3];
        for a in 0..V::DIM {
            v_ij[a] = L::<S>::splat(f64::from(own[5 + a])) - vj[a];
        }
        let mask = S::narrow_mask(n[0].mask, n[1].mask);
        let narrow = |a: usize| S::narrow(n[0].x_ij[a], n[1].x_ij[a]);
        let x_ij = [narrow(0), narrow(1), narrow(2)];
        let (r2, h) = (S::narrow(n[0].r2, n[1].r2), S::narrow(n[0].h, n[1].h));
        let [grad, grad_j] = self.gradients(f.x[i], (&x_ij, r2, h), mask);
        Pairs {
            i,
            j,
            mask,
            ghost_mask: mask.and(L::<S>::from_bits(ghost_mask)),
            x_ij,
            r2,
            h,
            grad,
            grad_j,
            v_ij,
            m_j,
            rho_j,
            inv_rho_j,
            p_j,
            c_j,
            f,
        }
    }
}

/// Sum of `m_i a_i` over the fluid: zero to round-off for momentum-conserving terms
/// without body force or ghosts.
///
/// Derivation: [docs: conservation.md §5.1](sph-docs:conservation.html#51-linear-momentum).
pub fn total_force<V: Vector>(particles: &Particles<V>, rates: &[Rate<V>]) -> V {
    let mut s = V::zero();
    for k in 0..particles.n_fluid() {
        debug_assert_ne!(particles.kind[k], ParticleKind::Ghost);
        s += rates[k].dv * particles.m[k];
    }
    s
}
