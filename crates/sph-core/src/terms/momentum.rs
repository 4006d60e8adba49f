//! The σ-family of symmetric pressure-gradient forms, seed eqs. 42, 46, 48, 50.
//!
//! $$\frac{\nabla P}{\rho} = \frac{P}{\rho^\sigma} \nabla\left(\rho^{\sigma-1}\right)
//! + \rho^{\sigma-2} \nabla\left(\frac{P}{\rho^{\sigma-1}}\right)$$
//!
//! (eq. 42, checked on the docs page `conservation.md`) discretised gives
//!
//! $$\frac{d\mathbf v_i}{dt} = -\sum_j m_j \left[\frac{P_i}{\rho_i^\sigma \rho_j^{2-\sigma}}
//! + \frac{P_j}{\rho_i^{2-\sigma} \rho_j^\sigma}\right] \nabla_i W_{ij}$$
//!
//! (eq. 46; the seed's `ρ − i^σ` is a typo for $\rho_i^\sigma$). The bracket is symmetric under i ↔ j, so with
//! the antisymmetric gradient the pair forces cancel and linear momentum is conserved
//! exactly. σ = 2 is eq. 48, σ = 1 eq. 50.

use super::{PairTerm, Pairs, Rates};
use crate::lanes::Real;
use crate::vector::Vector;

/// A member of the σ-family: the density weights of the continuity and momentum sums, on
/// lanes of any [`Real`] type (the i-side values splatted where the pair pass knows them once).
///
/// Derivation: [docs: conservation.md §3](sph-docs:conservation.html#3-the-σ-identities).
pub trait SigmaForm: Copy + Send + Sync + core::fmt::Debug + Default {
    /// $(\rho_i/\rho_j)^{2-\sigma}$, the continuity weight of eq. 45, given also `1/ρ_j`
    /// (the hot loop multiplies by the inverse instead of dividing).
    fn continuity_weight<S: Real>(&self, rho_i: S, rho_j: S, inv_j: S) -> S;
    /// $\bigl(1/(\rho_i^\sigma \rho_j^{2-\sigma}), 1/(\rho_i^{2-\sigma} \rho_j^\sigma)\bigr)$, the weights of $P_i$ and $P_j$ in eq. 46,
    /// given also the inverse densities.
    fn pressure_weights<S: Real>(&self, rho_i: S, rho_j: S, inv_i: S, inv_j: S) -> (S, S);
}

/// σ = 2 (seed eqs. 47–48): $\dfrac{P_i}{\rho_i^2} + \dfrac{P_j}{\rho_j^2}$.
///
/// Derivation: [docs: conservation.md §6](sph-docs:conservation.html#6-σ--2-or-σ--1).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SigmaTwo;
/// σ = 1 (seed eqs. 49–50): $\dfrac{P_i + P_j}{\rho_i \rho_j}$.
///
/// Derivation: [docs: conservation.md §6](sph-docs:conservation.html#6-σ--2-or-σ--1).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SigmaOne;
/// A general real σ (eqs. 45–46); slower (two `powf` per pair).
///
/// Derivation: [docs: conservation.md §4](sph-docs:conservation.html#4-discretisation-seed-eqs-4550).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sigma(pub f64);

impl SigmaForm for SigmaTwo {
    #[inline(always)]
    fn continuity_weight<S: Real>(&self, _ri: S, _rj: S, _inv_j: S) -> S {
        S::splat(1.0)
    }
    #[inline(always)]
    fn pressure_weights<S: Real>(&self, _ri: S, _rj: S, inv_i: S, inv_j: S) -> (S, S) {
        (inv_i * inv_i, inv_j * inv_j)
    }
}

impl SigmaForm for SigmaOne {
    #[inline(always)]
    fn continuity_weight<S: Real>(&self, ri: S, _rj: S, inv_j: S) -> S {
        ri * inv_j
    }
    #[inline(always)]
    fn pressure_weights<S: Real>(&self, _ri: S, _rj: S, inv_i: S, inv_j: S) -> (S, S) {
        let w = inv_i * inv_j;
        (w, w)
    }
}

impl SigmaForm for Sigma {
    #[inline(always)]
    fn continuity_weight<S: Real>(&self, ri: S, rj: S, _inv_j: S) -> S {
        let e = 2.0 - self.0;
        (ri / rj).map(|x| x.powf(e))
    }
    #[inline(always)]
    fn pressure_weights<S: Real>(&self, ri: S, rj: S, _inv_i: S, _inv_j: S) -> (S, S) {
        let e = 1.0 - self.0;
        let ratio = (ri / rj).map(|x| x.powf(e)); // (ρ_i/ρ_j)^{1−σ}
        let base = S::splat(1.0) / (ri * rj);
        (base * ratio, base / ratio)
    }
}

/// Pressure gradient in the σ-family (seed eq. 46). With `ENERGY = true` it also adds the
/// matching compression work
///
/// $$\frac{du_i}{dt} = \sum_j m_j \frac{P_i}{\rho_i^\sigma \rho_j^{2-\sigma}} \mathbf v_{ij} \cdot \nabla_i W_{ij},$$
///
/// which makes total energy conserved pairwise (derivation on `conservation.md`).
///
/// Derivation: [docs: conservation.md §4](sph-docs:conservation.html#4-discretisation-seed-eqs-4550).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pressure<S: SigmaForm, const ENERGY: bool>(pub S);

impl<V: Vector, F: SigmaForm, const ENERGY: bool> PairTerm<V> for Pressure<F, ENERGY> {
    const TWO_SIDED: bool = true;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
        let f = p.f;
        let (rho_i, inv_i, p_i) = (S::splat(f.rho[p.i]), S::splat(f.inv_rho[p.i]), S::splat(f.p[p.i]));
        let (wi, wj) = self.0.pressure_weights(rho_i, p.rho_j, inv_i, p.inv_rho_j);
        let ai = p_i * wi;
        let s = p.m_j * (ai + p.p_j * wj);
        // No masks: ∇W = 0 on the invalid lanes.
        acc.add_dv::<V>(&p.grad, s, true);
        if ENERGY {
            let vg = Pairs::<V, S>::dot(&p.v_ij, &p.grad);
            acc.du = acc.du + p.m_j * ai * vg;
        }
    }
    /// The bracket of eq. 46 is symmetric under i ↔ j (every σ-form's weights swap with
    /// their arguments) and `∇_j W_ji = −∇_i W_ij`: j gets `+m_i (bracket) ∇_i W_ij`, and
    /// the work `m_i (P_j w_j) v_ij·∇_i W_ij`.
    #[inline(always)]
    fn pair_both<S: Real>(&self, p: &Pairs<'_, V, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
        let f = p.f;
        let (rho_i, inv_i, p_i, m_i) = (f.rho[p.i], f.inv_rho[p.i], f.p[p.i], S::splat(f.m[p.i]));
        let (wi, wj) = self.0.pressure_weights(S::splat(rho_i), p.rho_j, S::splat(inv_i), p.inv_rho_j);
        let ai = S::splat(p_i) * wi;
        let aj = p.p_j * wj;
        let bracket = ai + aj;
        // No masks: ∇W = 0 on the invalid lanes.
        acc_i.add_dv::<V>(&p.grad, p.m_j * bracket, true);
        acc_j.add_dv::<V>(&p.grad, m_i * bracket, false);
        if ENERGY {
            let vg = Pairs::<V, S>::dot(&p.v_ij, &p.grad);
            acc_i.du = acc_i.du + p.m_j * ai * vg;
            acc_j.du = acc_j.du + m_i * aj * vg;
        }
    }
}
