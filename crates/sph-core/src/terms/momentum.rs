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

use super::lanes::{LANES, Lane, lane_dot};
use super::simd::{F64x4, PairSimd, RateSimd};
use super::{Pair, PairLanes, PairTerm, Rate, RateLanes};
use crate::vector::Vector;

/// A member of the σ-family: the density weights of the continuity and momentum sums.
///
/// Derivation: [docs: conservation.md §3](sph-docs:conservation.html#3-the-σ-identities).
pub trait SigmaForm: Copy + Send + Sync + core::fmt::Debug + Default {
    /// $(\rho_i/\rho_j)^{2-\sigma}$, the continuity weight of eq. 45.
    fn continuity_weight(&self, rho_i: f64, rho_j: f64) -> f64;
    /// $\bigl(1/(\rho_i^\sigma \rho_j^{2-\sigma}), 1/(\rho_i^{2-\sigma} \rho_j^\sigma)\bigr)$, the weights of $P_i$ and $P_j$ in eq. 46.
    fn pressure_weights(&self, rho_i: f64, rho_j: f64) -> (f64, f64);
    /// [`SigmaForm::continuity_weight`] given also `1/ρ_j`: the hot loop's form, which
    /// multiplies by the precomputed inverse instead of dividing.
    #[inline(always)]
    fn continuity_weight_inv(&self, rho_i: f64, rho_j: f64, _inv_j: f64) -> f64 {
        self.continuity_weight(rho_i, rho_j)
    }
    /// [`SigmaForm::pressure_weights`] given also `1/ρ_i` and `1/ρ_j` (hot-loop form).
    #[inline(always)]
    fn pressure_weights_inv(&self, rho_i: f64, rho_j: f64, _inv_i: f64, _inv_j: f64) -> (f64, f64) {
        self.pressure_weights(rho_i, rho_j)
    }
    /// [`SigmaForm::continuity_weight_inv`] on four lanes of neighbours (same bits per lane).
    #[inline(always)]
    fn continuity_weight_simd<S: F64x4>(&self, rho_i: f64, rho_j: S, inv_j: S) -> S {
        let (r, v) = (rho_j.to_array(), inv_j.to_array());
        S::from_array(core::array::from_fn(|l| self.continuity_weight_inv(rho_i, r[l], v[l])))
    }
    /// [`SigmaForm::pressure_weights_inv`] on four lanes of neighbours (same bits per lane).
    #[inline(always)]
    fn pressure_weights_simd<S: F64x4>(&self, rho_i: f64, rho_j: S, inv_i: f64, inv_j: S) -> (S, S) {
        let (r, v) = (rho_j.to_array(), inv_j.to_array());
        let w: [(f64, f64); LANES] = core::array::from_fn(|l| self.pressure_weights_inv(rho_i, r[l], inv_i, v[l]));
        (S::from_array(w.map(|w| w.0)), S::from_array(w.map(|w| w.1)))
    }
    /// The continuity weights of both sides of four pairs, `(w(ρ_i, ρ_j), w(ρ_j, ρ_i))` per
    /// lane ([`SigmaForm::continuity_weight_inv`]), for [`PairTerm::pair_both_simd`].
    #[inline(always)]
    fn continuity_weights_both_simd<S: F64x4>(&self, rho_i: f64, inv_i: f64, rho_j: S, inv_j: S) -> (S, S) {
        let wi = self.continuity_weight_simd(rho_i, rho_j, inv_j);
        let r = rho_j.to_array();
        (wi, S::from_array(core::array::from_fn(|l| self.continuity_weight_inv(r[l], rho_i, inv_i))))
    }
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
    fn continuity_weight(&self, _ri: f64, _rj: f64) -> f64 {
        1.0
    }
    #[inline(always)]
    fn pressure_weights(&self, ri: f64, rj: f64) -> (f64, f64) {
        (1.0 / (ri * ri), 1.0 / (rj * rj))
    }
    #[inline(always)]
    fn pressure_weights_inv(&self, _ri: f64, _rj: f64, inv_i: f64, inv_j: f64) -> (f64, f64) {
        (inv_i * inv_i, inv_j * inv_j)
    }
    #[inline(always)]
    fn continuity_weight_simd<S: F64x4>(&self, _ri: f64, _rj: S, _inv_j: S) -> S {
        S::splat(1.0)
    }
    #[inline(always)]
    fn pressure_weights_simd<S: F64x4>(&self, _ri: f64, _rj: S, inv_i: f64, inv_j: S) -> (S, S) {
        (S::splat(inv_i * inv_i), inv_j * inv_j)
    }
    #[inline(always)]
    fn continuity_weights_both_simd<S: F64x4>(&self, _ri: f64, _inv_i: f64, _rj: S, _inv_j: S) -> (S, S) {
        (S::splat(1.0), S::splat(1.0))
    }
}

impl SigmaForm for SigmaOne {
    #[inline(always)]
    fn continuity_weight(&self, ri: f64, rj: f64) -> f64 {
        ri / rj
    }
    #[inline(always)]
    fn pressure_weights(&self, ri: f64, rj: f64) -> (f64, f64) {
        let w = 1.0 / (ri * rj);
        (w, w)
    }
    #[inline(always)]
    fn continuity_weight_inv(&self, ri: f64, _rj: f64, inv_j: f64) -> f64 {
        ri * inv_j
    }
    #[inline(always)]
    fn pressure_weights_inv(&self, _ri: f64, _rj: f64, inv_i: f64, inv_j: f64) -> (f64, f64) {
        let w = inv_i * inv_j;
        (w, w)
    }
    #[inline(always)]
    fn continuity_weight_simd<S: F64x4>(&self, ri: f64, _rj: S, inv_j: S) -> S {
        S::splat(ri) * inv_j
    }
    #[inline(always)]
    fn pressure_weights_simd<S: F64x4>(&self, _ri: f64, _rj: S, inv_i: f64, inv_j: S) -> (S, S) {
        let w = S::splat(inv_i) * inv_j;
        (w, w)
    }
    #[inline(always)]
    fn continuity_weights_both_simd<S: F64x4>(&self, ri: f64, inv_i: f64, rj: S, inv_j: S) -> (S, S) {
        (S::splat(ri) * inv_j, rj * S::splat(inv_i))
    }
}

impl SigmaForm for Sigma {
    #[inline(always)]
    fn continuity_weight(&self, ri: f64, rj: f64) -> f64 {
        (ri / rj).powf(2.0 - self.0)
    }
    #[inline(always)]
    fn pressure_weights(&self, ri: f64, rj: f64) -> (f64, f64) {
        let ratio = (ri / rj).powf(1.0 - self.0); // (ρ_i/ρ_j)^{1−σ}
        let base = 1.0 / (ri * rj);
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

impl<V: Vector, S: SigmaForm, const ENERGY: bool> PairTerm<V> for Pressure<S, ENERGY> {
    const TWO_SIDED: bool = true;
    #[inline(always)]
    fn pair(&self, p: &Pair<'_, V>, acc: &mut Rate<V>) {
        let f = p.f;
        let (wi, wj) = self.0.pressure_weights_inv(f.rho[p.i], f.rho[p.j], f.inv_rho[p.i], f.inv_rho[p.j]);
        let ai = f.p[p.i] * wi;
        let aj = f.p[p.j] * wj;
        let mj = f.m[p.j];
        acc.dv -= p.grad * (mj * (ai + aj));
        if ENERGY {
            acc.du += mj * ai * p.v_ij.dot(p.grad);
        }
    }
    #[inline(always)]
    fn pair_lanes(&self, p: &PairLanes<'_, V>, acc: &mut RateLanes) {
        let f = p.f;
        let (rho_i, inv_i, p_i) = (f.rho[p.i], f.inv_rho[p.i], f.p[p.i]);
        let (rho_j, inv_j, p_j, m_j) = (p.rho_j, p.inv_rho_j, p.p_j, p.m_j);
        let mut ai: Lane = [0.0; LANES];
        let mut s: Lane = [0.0; LANES];
        for l in 0..LANES {
            let (wi, wj) = self.0.pressure_weights_inv(rho_i, rho_j[l], inv_i, inv_j[l]);
            ai[l] = p_i * wi;
            s[l] = m_j[l] * (ai[l] + p_j[l] * wj);
        }
        // No masks: ∇W = 0 on the invalid lanes.
        acc.add_dv::<V>(&p.grad, &s, true);
        if ENERGY {
            let vg = lane_dot::<V>(&p.v_ij, &p.grad);
            for l in 0..LANES {
                acc.du[l] += m_j[l] * ai[l] * vg[l];
            }
        }
    }
    #[inline(always)]
    fn pair_simd<X: F64x4>(&self, p: &PairSimd<'_, V, X>, acc: &mut RateSimd<X>) {
        let f = p.f;
        let (rho_i, inv_i, p_i) = (f.rho[p.i], f.inv_rho[p.i], f.p[p.i]);
        let (wi, wj) = self.0.pressure_weights_simd(rho_i, p.rho_j, inv_i, p.inv_rho_j);
        let ai = X::splat(p_i) * wi;
        let s = p.m_j * (ai + p.p_j * wj);
        // No masks: ∇W = 0 on the invalid lanes.
        acc.add_dv::<V>(&p.grad, s, true);
        if ENERGY {
            let vg = PairSimd::<V, X>::dot(&p.v_ij, &p.grad);
            acc.du = acc.du + p.m_j * ai * vg;
        }
    }
    /// The bracket of eq. 46 is symmetric under i ↔ j (every σ-form's weights swap with
    /// their arguments) and `∇_j W_ji = −∇_i W_ij`: j gets `+m_i (bracket) ∇_i W_ij`, and
    /// the work `m_i (P_j w_j) v_ij·∇_i W_ij`.
    #[inline(always)]
    fn pair_both_simd<X: F64x4>(&self, p: &PairSimd<'_, V, X>, acc_i: &mut RateSimd<X>, acc_j: &mut RateSimd<X>) {
        let f = p.f;
        let (rho_i, inv_i, p_i, m_i) = (f.rho[p.i], f.inv_rho[p.i], f.p[p.i], f.m[p.i]);
        let (wi, wj) = self.0.pressure_weights_simd(rho_i, p.rho_j, inv_i, p.inv_rho_j);
        let ai = X::splat(p_i) * wi;
        let aj = p.p_j * wj;
        let bracket = ai + aj;
        // No masks: ∇W = 0 on the invalid lanes.
        acc_i.add_dv::<V>(&p.grad, p.m_j * bracket, true);
        acc_j.add_dv::<V>(&p.grad, X::splat(m_i) * bracket, false);
        if ENERGY {
            let vg = PairSimd::<V, X>::dot(&p.v_ij, &p.grad);
            acc_i.du = acc_i.du + p.m_j * ai * vg;
            acc_j.du = acc_j.du + X::splat(m_i) * aj * vg;
        }
    }
}
