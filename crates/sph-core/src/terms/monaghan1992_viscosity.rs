//! Monaghan's artificial viscosity (Monaghan & Gingold 1983; Monaghan 1992), seed eqs. 53–54.

use super::{PairTerm, Pairs, Rates};
use crate::error::{Result, non_negative};
use crate::lanes::Real;
use crate::vector::Vector;

/// $$\Pi_{ij} = \frac{-\alpha \bar c_{ij} \mu_{ij} + \beta \mu_{ij}^2}{\bar\rho_{ij}}, \qquad
/// \mu_{ij} = \frac{h \mathbf v_{ij} \cdot \mathbf x_{ij}}{r_{ij}^2 + 0.01 h^2}$$
///
/// when $\mathbf v_{ij} \cdot \mathbf x_{ij} < 0$, else 0; added to the pressure bracket:
/// $d\mathbf v_i/dt \mathrel{-}= \sum_j m_j \Pi_{ij} \nabla_i W_{ij}$. The seed's eq. 54 has
/// $r^2 + h^2$ in the denominator: the regulariser is $\eta^2 = 0.01 h^2$ (errata eq. 54).
/// With `ENERGY = true` it adds the viscous heating
/// $du_i/dt \mathrel{+}= \tfrac12 \sum_j m_j \Pi_{ij} \mathbf v_{ij} \cdot \nabla_i W_{ij}$.
/// Here `v_ij` is [`Pairs::v_ij_viscous`]: against a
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
    /// `Π_ij` of seed eqs. 53–54 on every lane (0 for receding pairs, branch-free: the
    /// `minpd` rule for the approaching-pairs cut), with `v_ij` the velocity differences the
    /// viscosity sees. Shared by every geometry that uses this viscosity (the r–z terms of
    /// sph-axisym too).
    #[inline(always)]
    pub fn pi_ij<V: Vector, S: Real>(&self, p: &Pairs<'_, V, S>, v_ij: &[S; 3]) -> S {
        pi_with(p, v_ij, (S::splat(self.alpha), S::splat(self.beta)))
    }
    /// `(α, β)`.
    pub fn coefficients(&self) -> (f64, f64) {
        (self.alpha, self.beta)
    }
}

/// `Π_ij` of seed eqs. 53–54 with the pair's coefficients `(α, β)` on every lane: the one
/// body of the fixed and the switched viscosity.
#[inline(always)]
fn pi_with<V: Vector, S: Real>(p: &Pairs<'_, V, S>, v_ij: &[S; 3], (alpha, beta): (S, S)) -> S {
    let f = p.f;
    let vr = Pairs::<V, S>::dot(v_ij, &p.x_ij).min_of(S::splat(0.0)); // approaching pairs only
    let (c_i, rho_i) = (f.c[p.i], f.rho[p.i]);
    let c_bar = S::splat(0.5) * (S::splat(c_i) + p.c_j);
    let rho_bar = S::splat(0.5) * (S::splat(rho_i) + p.rho_j);
    // μ = h vr/D with D = r² + 0.01h²; (−α c̄ μ + β μ²)/ρ̄ written over one division.
    let h = p.h;
    let d = p.r2 + S::splat(0.01) * h * h;
    let hv = h * vr;
    hv * (beta * hv - alpha * c_bar * d) / (d * d * rho_bar)
}

/// The viscosity's momentum and heating for `Π_ij` on i's side (`acc`), and with `m_i` on
/// j's (`both`), one body for the fixed and the switched coefficients.
#[inline(always)]
fn add_viscosity<V: Vector, S: Real, const ENERGY: bool>(
    p: &Pairs<'_, V, S>,
    (v_ij, pi_ij): (&[S; 3], S),
    acc: &mut Rates<S>,
    both: Option<&mut Rates<S>>,
) {
    // No masks: ∇W = 0 (and Π = 0) on the invalid lanes.
    acc.add_dv::<V>(&p.grad, p.m_j * pi_ij, true);
    match both {
        None if ENERGY => {
            let vg = Pairs::<V, S>::dot(v_ij, &p.grad);
            acc.du = acc.du + S::splat(0.5) * p.m_j * pi_ij * vg;
        }
        None => {}
        Some(acc_j) => {
            let m_i = S::splat(p.f.m[p.i]);
            acc_j.add_dv::<V>(&p.grad, m_i * pi_ij, false);
            if ENERGY {
                let half_vg = S::splat(0.5) * pi_ij * Pairs::<V, S>::dot(v_ij, &p.grad);
                acc.du = acc.du + p.m_j * half_vg;
                acc_j.du = acc_j.du + m_i * half_vg;
            }
        }
    }
}

impl<V: Vector, const ENERGY: bool> PairTerm<V> for MonaghanViscosity<ENERGY> {
    const TWO_SIDED: bool = true;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
        // The neighbours' viscous velocities: a no-slip ghost's no-slip image (walls.md §3.6).
        let v_ij = p.v_ij_viscous();
        let pi_ij = self.pi_ij(p, &v_ij);
        add_viscosity::<V, S, ENERGY>(p, (&v_ij, pi_ij), acc, None);
    }
    /// `Π_ij` is symmetric under i ↔ j and `∇_j W_ji = −∇_i W_ij`: j gets
    /// `+m_i Π_ij ∇_i W_ij` (and the same heating with `m_i`).
    #[inline(always)]
    fn pair_both<S: Real>(&self, p: &Pairs<'_, V, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
        // Fluid pairs only: the viscous velocity is the velocity.
        let v_ij = p.v_ij;
        let pi_ij = self.pi_ij(p, &v_ij);
        add_viscosity::<V, S, ENERGY>(p, (&v_ij, pi_ij), acc_i, Some(acc_j));
    }
    fn artificial_viscosity(&self) -> (f64, f64) {
        (self.alpha, self.beta)
    }
}

/// Monaghan's viscosity with per-particle coefficients (a viscosity switch,
/// `material::MorrisMonaghanSwitch`): `Π_ij` as [`MonaghanViscosity`]'s with
///
/// $$\alpha_{ij} = \tfrac12 (\alpha_i + \alpha_j), \qquad \beta_{ij} = b \alpha_{ij},$$
///
/// the α of each particle read from [`super::Fields::alpha`] (the switched material's state; a
/// ghost's is its source's), `b` the β/α ratio (Morris & Monaghan: 2). With `ENERGY = true`
/// the same heating. Symmetric under i ↔ j, so each fluid pair is visited once.
///
/// Derivation: [docs: shocks.md §5](sph-docs:shocks.html#5-viscosity-switches).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwitchedViscosity<const ENERGY: bool = false> {
    alpha_max: f64,
    beta_ratio: f64,
}

impl<const ENERGY: bool> SwitchedViscosity<ENERGY> {
    /// Validated constructor: the largest α the switch reaches (`α_max > 0`, for the time
    /// step) and the ratio `β/α ≥ 0`.
    pub fn new(alpha_max: f64, beta_ratio: f64) -> Result<Self> {
        Ok(Self {
            alpha_max: crate::error::positive("alpha_max", alpha_max)?,
            beta_ratio: non_negative("beta_ratio", beta_ratio)?,
        })
    }
    /// The pair's `(α_ij, β_ij)` on every lane.
    #[inline(always)]
    fn coefficients<V: Vector, S: Real>(&self, p: &Pairs<'_, V, S>) -> (S, S) {
        let alpha = S::splat(0.5) * (S::splat(p.f.alpha[p.i]) + p.gather(p.f.alpha));
        (alpha, S::splat(self.beta_ratio) * alpha)
    }
}

impl<V: Vector, const ENERGY: bool> PairTerm<V> for SwitchedViscosity<ENERGY> {
    const TWO_SIDED: bool = true;
    const NEEDS_ALPHA: bool = true;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
        let v_ij = p.v_ij_viscous();
        let pi_ij = pi_with(p, &v_ij, self.coefficients(p));
        add_viscosity::<V, S, ENERGY>(p, (&v_ij, pi_ij), acc, None);
    }
    /// `α_ij` is symmetric too: j gets `+m_i Π_ij ∇_i W_ij`, as with fixed coefficients.
    #[inline(always)]
    fn pair_both<S: Real>(&self, p: &Pairs<'_, V, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
        let v_ij = p.v_ij;
        let pi_ij = pi_with(p, &v_ij, self.coefficients(p));
        add_viscosity::<V, S, ENERGY>(p, (&v_ij, pi_ij), acc_i, Some(acc_j));
    }
    /// The largest coefficients the switch allows, for the time step.
    fn artificial_viscosity(&self) -> (f64, f64) {
        (self.alpha_max, self.beta_ratio * self.alpha_max)
    }
}
