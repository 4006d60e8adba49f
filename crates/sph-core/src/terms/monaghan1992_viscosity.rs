//! Monaghan's artificial viscosity (Monaghan & Gingold 1983; Monaghan 1992), seed eqs. 53–54.

use super::lanes::{LANES, Lane, lane_dot};
use super::simd::{F64x4, PairSimd, RateSimd};
use super::{Pair, PairLanes, PairTerm, Rate, RateLanes};
use crate::error::{Result, non_negative};
use crate::vector::Vector;

/// $$\Pi_{ij} = \frac{-\alpha \bar c_{ij} \mu_{ij} + \beta \mu_{ij}^2}{\bar\rho_{ij}}, \qquad
/// \mu_{ij} = \frac{h \mathbf v_{ij} \cdot \mathbf x_{ij}}{r_{ij}^2 + 0.01 h^2}$$
///
/// when $\mathbf v_{ij} \cdot \mathbf x_{ij} < 0$, else 0; added to the pressure bracket:
/// $d\mathbf v_i/dt \mathrel{-}= \sum_j m_j \Pi_{ij} \nabla_i W_{ij}$. The seed's eq. 54 has
/// $r^2 + h^2$ in the denominator: the regulariser is $\eta^2 = 0.01 h^2$ (errata eq. 54).
/// With `ENERGY = true` it adds the viscous heating
/// $du_i/dt \mathrel{+}= \tfrac12 \sum_j m_j \Pi_{ij} \mathbf v_{ij} \cdot \nabla_i W_{ij}$.
/// Here `v_ij` is [`Pair::v_ij_viscous`]: against a
/// no-slip ghost the viscosity sees the no-slip image, continuity the free-slip one.
///
/// Derivation: [docs: viscosity.md §4](sph-docs:viscosity.html#4-artificial-viscosity--monaghanviscosity-seed-eqs-5357).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MonaghanViscosity<const ENERGY: bool = false> {
    alpha: f64,
    beta: f64,
}

impl<const ENERGY: bool> MonaghanViscosity<ENERGY> {
    /// Validated constructor (`α, β ≥ 0`).
    pub fn new(alpha: f64, beta: f64) -> Result<Self> {
        Ok(Self { alpha: non_negative("alpha", alpha)?, beta: non_negative("beta", beta)? })
    }
}

impl<const ENERGY: bool> MonaghanViscosity<ENERGY> {
    /// `Π_ij` of seed eqs. 53–54 for one pair (0 for receding pairs, branch-free). Shared by
    /// every geometry that uses this viscosity (the r–z terms of sph-axisym too).
    #[inline(always)]
    pub fn pi_ij<V: Vector>(&self, p: &Pair<'_, V>) -> f64 {
        let f = p.f;
        // The neighbour's viscous velocity: a no-slip ghost's no-slip image (walls.md §3.6).
        let vr = p.v_ij_viscous().dot(p.x_ij).min(0.0); // approaching pairs only
        let c_bar = 0.5 * (f.c[p.i] + f.c[p.j]);
        let rho_bar = 0.5 * (f.rho[p.i] + f.rho[p.j]);
        // μ = h vr/D with D = r² + 0.01h²; (−α c̄ μ + β μ²)/ρ̄ written over one division.
        let d = p.r2 + 0.01 * p.h * p.h;
        let hv = p.h * vr;
        hv * (self.beta * hv - self.alpha * c_bar * d) / (d * d * rho_bar)
    }
    /// [`MonaghanViscosity::pi_ij`] for every lane (the same expression, lane-wise).
    #[inline(always)]
    pub fn pi_ij_lanes<V: Vector>(&self, p: &PairLanes<'_, V>) -> Lane {
        let f = p.f;
        // The neighbours' viscous velocities (a no-slip ghost's no-slip image), as in `pi_ij`.
        let v_ij = p.v_ij_viscous();
        let vx = lane_dot::<V>(&v_ij, &p.x_ij);
        let (c_i, rho_i, c_j, rho_j) = (f.c[p.i], f.rho[p.i], p.c_j, p.rho_j);
        core::array::from_fn(|l| {
            let vr = vx[l].min(0.0);
            let c_bar = 0.5 * (c_i + c_j[l]);
            let rho_bar = 0.5 * (rho_i + rho_j[l]);
            let h = p.h[l];
            let d = p.r2[l] + 0.01 * h * h;
            let hv = h * vr;
            hv * (self.beta * hv - self.alpha * c_bar * d) / (d * d * rho_bar)
        })
    }
    /// `(α, β)`.
    pub fn coefficients(&self) -> (f64, f64) {
        (self.alpha, self.beta)
    }
}

impl<V: Vector, const ENERGY: bool> PairTerm<V> for MonaghanViscosity<ENERGY> {
    const TWO_SIDED: bool = true;
    #[inline(always)]
    fn pair(&self, p: &Pair<'_, V>, acc: &mut Rate<V>) {
        let f = p.f;
        let pi_ij = self.pi_ij(p);
        let mj = f.m[p.j];
        acc.dv -= p.grad * (mj * pi_ij);
        if ENERGY {
            acc.du += 0.5 * mj * pi_ij * p.v_ij_viscous().dot(p.grad);
        }
    }
    #[inline(always)]
    fn pair_lanes(&self, p: &PairLanes<'_, V>, acc: &mut RateLanes) {
        let pi_ij = self.pi_ij_lanes(p);
        let m_j = p.m_j;
        let s: Lane = core::array::from_fn(|l| m_j[l] * pi_ij[l]);
        // No masks: ∇W = 0 (and Π = 0) on the invalid lanes.
        acc.add_dv::<V>(&p.grad, &s, true);
        if ENERGY {
            let vg = lane_dot::<V>(&p.v_ij_viscous(), &p.grad);
            for l in 0..LANES {
                acc.du[l] += 0.5 * m_j[l] * pi_ij[l] * vg[l];
            }
        }
    }
    #[inline(always)]
    fn pair_simd<S: F64x4>(&self, p: &PairSimd<'_, V, S>, acc: &mut RateSimd<S>) {
        let v_ij = p.v_ij_viscous();
        let pi_ij = self.pi_ij_simd(p, &v_ij);
        // No masks: ∇W = 0 (and Π = 0) on the invalid lanes.
        acc.add_dv::<V>(&p.grad, p.m_j * pi_ij, true);
        if ENERGY {
            let vg = PairSimd::<V, S>::dot(&v_ij, &p.grad);
            acc.du = acc.du + S::splat(0.5) * p.m_j * pi_ij * vg;
        }
    }
    /// `Π_ij` is symmetric under i ↔ j and `∇_j W_ji = −∇_i W_ij`: j gets
    /// `+m_i Π_ij ∇_i W_ij` (and the same heating with `m_i`).
    #[inline(always)]
    fn pair_both_simd<S: F64x4>(&self, p: &PairSimd<'_, V, S>, acc_i: &mut RateSimd<S>, acc_j: &mut RateSimd<S>) {
        // Fluid pairs only: the viscous velocity is the velocity.
        let v_ij = p.v_ij;
        let pi_ij = self.pi_ij_simd(p, &v_ij);
        let m_i = S::splat(p.f.m[p.i]);
        acc_i.add_dv::<V>(&p.grad, p.m_j * pi_ij, true);
        acc_j.add_dv::<V>(&p.grad, m_i * pi_ij, false);
        if ENERGY {
            let half_vg = S::splat(0.5) * pi_ij * PairSimd::<V, S>::dot(&v_ij, &p.grad);
            acc_i.du = acc_i.du + p.m_j * half_vg;
            acc_j.du = acc_j.du + m_i * half_vg;
        }
    }
    fn artificial_viscosity(&self) -> (f64, f64) {
        (self.alpha, self.beta)
    }
}

impl<const ENERGY: bool> MonaghanViscosity<ENERGY> {
    /// [`MonaghanViscosity::pi_ij`] on explicit vectors, with the `minpd` rule for the
    /// approaching-pairs cut (`v_ij` the velocity differences the viscosity sees).
    #[inline(always)]
    fn pi_ij_simd<V: Vector, S: F64x4>(&self, p: &PairSimd<'_, V, S>, v_ij: &[S; 3]) -> S {
        let f = p.f;
        let v_ij = *v_ij;
        let vr = PairSimd::<V, S>::dot(&v_ij, &p.x_ij).min_of(S::splat(0.0));
        let (c_i, rho_i) = (f.c[p.i], f.rho[p.i]);
        let c_bar = S::splat(0.5) * (S::splat(c_i) + p.c_j);
        let rho_bar = S::splat(0.5) * (S::splat(rho_i) + p.rho_j);
        let h = p.h;
        let d = p.r2 + S::splat(0.01) * h * h;
        let hv = h * vr;
        hv * (S::splat(self.beta) * hv - S::splat(self.alpha) * c_bar * d) / (d * d * rho_bar)
    }
}
