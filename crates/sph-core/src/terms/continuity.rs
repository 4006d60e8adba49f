//! The continuity equation in the σ-family, seed eqs. 45, 47, 49 (and 124).

use super::{PairTerm, Pairs, Rates, SigmaForm};
use crate::lanes::Real;
use crate::vector::Vector;

/// $$\frac{d\rho_i}{dt} = \sum_j m_j \left(\frac{\rho_i}{\rho_j}\right)^{2-\sigma}
/// \mathbf v_{ij} \cdot \nabla_i W_{ij}$$
///
/// (seed eq. 45; σ = 2 is eq. 47, σ = 1 is eq. 49). Its presence switches the solver from summation density to integrated density.
///
/// Derivation: [docs: conservation.md §4](sph-docs:conservation.html#4-discretisation-seed-eqs-4550).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Continuity<S: SigmaForm>(pub S);

impl<V: Vector, F: SigmaForm> PairTerm<V> for Continuity<F> {
    const INTEGRATES_DENSITY: bool = true;
    const TWO_SIDED: bool = true;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
        let rho_i = S::splat(p.f.rho[p.i]);
        let vg = Pairs::<V, S>::dot(&p.v_ij, &p.grad);
        // No mask: v_ij·∇W = 0 on the invalid lanes.
        acc.drho = acc.drho + p.m_j * self.0.continuity_weight(rho_i, p.rho_j, p.inv_rho_j) * vg;
    }
    /// `v_ji·∇_j W_ji = v_ij·∇_i W_ij`: j gets `m_i w(ρ_j, ρ_i)` times the same product.
    #[inline(always)]
    fn pair_both<S: Real>(&self, p: &Pairs<'_, V, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
        let f = p.f;
        let (rho_i, inv_i, m_i) = (S::splat(f.rho[p.i]), S::splat(f.inv_rho[p.i]), S::splat(f.m[p.i]));
        let vg = Pairs::<V, S>::dot(&p.v_ij, &p.grad);
        let wi = self.0.continuity_weight(rho_i, p.rho_j, p.inv_rho_j);
        let wj = self.0.continuity_weight(p.rho_j, rho_i, inv_i);
        acc_i.drho = acc_i.drho + p.m_j * wi * vg;
        acc_j.drho = acc_j.drho + m_i * wj * vg;
    }
}
