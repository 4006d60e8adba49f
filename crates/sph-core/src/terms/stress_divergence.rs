//! The stress-divergence form for a full stress tensor, seed eq. 136.

use super::{PairTerm, Pairs, Rates, gather_entry, mul_vec};
use crate::lanes::Real;
use crate::vector::{Matrix, Vector};

/// `dv_i/dt += Σ_j m_j (σ_i/ρ_i² + σ_j/ρ_j²) ∇_i W_ij`, Cauchy stress (tension positive).
/// The seed's eq. 136 writes `−Σ(…) ∇_j W_ij`, the same thing; its eq. 135 has `σ_i/ρ_j²`
/// for `σ_i/ρ_i²` (errata eq. 135). With `σ = −P I` this is the σ = 2 pressure term.
/// Reads the stress from [`super::Fields::stress`].
///
/// Derivation: [docs: viscosity.md §2](sph-docs:viscosity.html#2-stress-divergence-in-sph--stressdivergence-seed-eqs-130136).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StressDivergence;

impl<V: Vector> PairTerm<V> for StressDivergence {
    const NEEDS_STRESS: bool = true;
    const TWO_SIDED: bool = false;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
        let sg = stress_pair(p);
        for a in 0..V::DIM {
            acc.dv[a] = acc.dv[a] + sg[a] * p.m_j;
        }
    }
}

/// [`StressDivergence`] with the work of the stress in the energy equation,
/// `du_i/dt += −½ Σ_j m_j v_ij · (σ_i/ρ_i² + σ_j/ρ_j²) ∇_i W_ij`, so that `Σ m (v²/2 + u)` is
/// conserved pair by pair (with `σ = −P I` the σ = 2 pressure work). For a solid whose
/// equation of state reads the energy (`MieGruneisen`): the deviatoric part is the plastic and
/// elastic work `S : ε̇ / ρ`.
///
/// Derivation: [docs: solids.md §3](sph-docs:solids.html#3-hypo-elastic-stress-the-jaumann-rate).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StressDivergenceWithWork;

impl<V: Vector> PairTerm<V> for StressDivergenceWithWork {
    const NEEDS_STRESS: bool = true;
    const TWO_SIDED: bool = false;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
        let sg = stress_pair(p);
        let mut work = S::splat(0.0);
        for a in 0..V::DIM {
            acc.dv[a] = acc.dv[a] + sg[a] * p.m_j;
            work = work + p.v_ij[a] * sg[a];
        }
        acc.du = acc.du - S::splat(0.5) * p.m_j * work;
    }
}

/// `(σ_i/ρ_i² + σ_j/ρ_j²) ∇_i W_ij`, lane by lane: the one body of both stress terms.
#[inline(always)]
fn stress_pair<V: Vector, S: Real>(p: &Pairs<'_, V, S>) -> [S; 3] {
    let f = p.f;
    let ri = f.rho[p.i];
    let (wi, wj) = (S::splat(1.0 / (ri * ri)), S::splat(1.0) / (p.rho_j * p.rho_j));
    let si = &f.stress[p.i];
    // s = σ_i/ρ_i² + σ_j/ρ_j², entry by entry; no mask: ∇W = 0 on the invalid lanes. The
    // entries go to an array first: arithmetic inside a closure is compiled without the AVX2
    // copy's target features, and its lane products then stay out-of-line calls (measured:
    // the 2D stress pass 6× slower than the pressure pass, `cargo xtask bench --only solid-step`).
    let mut s = [[S::splat(0.0); 3]; 3];
    for (r, row) in s.iter_mut().enumerate().take(V::DIM) {
        for (c, e) in row.iter_mut().enumerate().take(V::DIM) {
            *e = S::splat(si.get(r, c)) * wi + gather_entry::<V, S>(f.stress, &p.j, r, c) * wj;
        }
    }
    mul_vec::<V, S>(|r, c| s[r][c], &p.grad)
}
