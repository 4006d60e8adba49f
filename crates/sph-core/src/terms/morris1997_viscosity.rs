//! Laminar viscosity of Morris, Fox & Zhu (1997), the viscous part of seed eq. 30.

use super::{Pair, PairTerm, Rate};
use crate::error::{Result, non_negative};
use crate::vector::Vector;

/// `dv_i/dt += Σ_j m_j (μ_i + μ_j)/(ρ_i ρ_j) · x_ij·∇_i W_ij/(r_ij² + 0.01 h²) · v_ij` with
/// `μ = ρ ν` (uniform kinematic viscosity ν). It approximates `(1/ρ)∇·(μ∇v)`, the
/// incompressible limit of `∇·σ_visc/ρ` with σ_visc from eq. 30; the pair force is along
/// `v_ij` and antisymmetric, so momentum is conserved (docs `viscosity.md`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MorrisViscosity {
    nu: f64,
}

impl MorrisViscosity {
    /// Validated constructor (ν ≥ 0).
    pub fn new(nu: f64) -> Result<Self> {
        Ok(Self { nu: non_negative("nu", nu)? })
    }
    /// Kinematic viscosity.
    pub fn nu(&self) -> f64 {
        self.nu
    }
}

impl<V: Vector> PairTerm<V> for MorrisViscosity {
    #[inline(always)]
    fn pair(&self, p: &Pair<'_, V>, acc: &mut Rate<V>) {
        let f = p.f;
        let (ri, rj) = (f.rho[p.i], f.rho[p.j]);
        let mu_sum = self.nu * (ri + rj);
        let s = f.m[p.j] * mu_sum / (ri * rj) * p.x_ij.dot(p.grad) / (p.r2 + 0.01 * p.h * p.h);
        acc.dv += p.v_ij * s;
    }
    fn kinematic_viscosity(&self) -> f64 {
        self.nu
    }
}
