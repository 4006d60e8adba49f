//! The continuity equation in the σ-family, seed eqs. 45, 47, 49 (and 124).

use super::lanes::{LANES, lane_dot};
use super::simd::{F64x4, PairSimd, RateSimd};
use super::{Pair, PairLanes, PairTerm, Rate, RateLanes, SigmaForm};
use crate::vector::Vector;

/// $$\frac{d\rho_i}{dt} = \sum_j m_j \left(\frac{\rho_i}{\rho_j}\right)^{2-\sigma}
/// \mathbf v_{ij} \cdot \nabla_i W_{ij}$$
///
/// (seed eq. 45; σ = 2 is eq. 47, σ = 1 is eq. 49). Its presence switches the solver from summation density to integrated density.
///
/// Derivation: [docs: conservation.md §4](sph-docs:conservation.html#4-discretisation-seed-eqs-4550).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Continuity<S: SigmaForm>(pub S);

impl<V: Vector, S: SigmaForm> PairTerm<V> for Continuity<S> {
    const INTEGRATES_DENSITY: bool = true;
    const TWO_SIDED: bool = true;
    #[inline(always)]
    fn pair(&self, p: &Pair<'_, V>, acc: &mut Rate<V>) {
        let f = p.f;
        let w = self.0.continuity_weight_inv(f.rho[p.i], f.rho[p.j], f.inv_rho[p.j]);
        acc.drho += f.m[p.j] * w * p.v_ij.dot(p.grad);
    }
    #[inline(always)]
    fn pair_lanes(&self, p: &PairLanes<'_, V>, acc: &mut RateLanes) {
        let f = p.f;
        let (rho_i, rho_j, inv_j, m_j) = (f.rho[p.i], p.rho_j, p.inv_rho_j, p.m_j);
        let vg = lane_dot::<V>(&p.v_ij, &p.grad);
        // No mask: v_ij·∇W = 0 on the invalid lanes.
        for l in 0..LANES {
            acc.drho[l] += m_j[l] * self.0.continuity_weight_inv(rho_i, rho_j[l], inv_j[l]) * vg[l];
        }
    }
    #[inline(always)]
    fn pair_simd<X: F64x4>(&self, p: &PairSimd<'_, V, X>, acc: &mut RateSimd<X>) {
        let rho_i = p.f.rho[p.i];
        let vg = PairSimd::<V, X>::dot(&p.v_ij, &p.grad);
        // No mask: v_ij·∇W = 0 on the invalid lanes.
        acc.drho = acc.drho + p.m_j * self.0.continuity_weight_simd(rho_i, p.rho_j, p.inv_rho_j) * vg;
    }
    /// `v_ji·∇_j W_ji = v_ij·∇_i W_ij`: j gets `m_i w(ρ_j, ρ_i)` times the same product.
    #[inline(always)]
    fn pair_both_simd<X: F64x4>(&self, p: &PairSimd<'_, V, X>, acc_i: &mut RateSimd<X>, acc_j: &mut RateSimd<X>) {
        let f = p.f;
        let (rho_i, inv_i, m_i) = (f.rho[p.i], f.inv_rho[p.i], f.m[p.i]);
        let vg = PairSimd::<V, X>::dot(&p.v_ij, &p.grad);
        let (wi, wj) = self.0.continuity_weights_both_simd(rho_i, inv_i, p.rho_j, p.inv_rho_j);
        acc_i.drho = acc_i.drho + p.m_j * wi * vg;
        acc_j.drho = acc_j.drho + X::splat(m_i) * wj * vg;
    }
}
