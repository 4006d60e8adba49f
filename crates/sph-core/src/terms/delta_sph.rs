//! Density diffusion (δ-SPH): Molteni & Colagrossi (2009), Antuono et al. (2010),
//! Fourtakas et al. (2019). Docs page `density-diffusion.md`.
//!
//! All three add `D_i = δ h c0 Σ_j ψ_ij·∇_i W_ij V_j` to `dρ_i/dt`, `V_j = m_j/ρ_j`, with
//! `x_ji·∇_i W_ij ≥ 0` so that the plain term is a Laplacian of ρ (it smooths the density
//! noise of weakly compressible runs and leaves a constant field alone).

use super::{Pair, PairTerm, Rate};
use crate::error::{Result, non_negative, positive};
use crate::vector::Vector;

fn check(delta: f64, c0: f64) -> Result<()> {
    non_negative("delta", delta)?;
    positive("c0", c0)?;
    Ok(())
}

/// Molteni & Colagrossi (2009): `ψ_ij = 2 (ρ_j − ρ_i) x_ji/r²` (with `r²` floored at `0.01h²`, as in the Morris term). Not consistent
/// with a hydrostatic density gradient (it diffuses it away near free surfaces).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MolteniColagrossiDiffusion {
    delta_c0: f64,
}

impl MolteniColagrossiDiffusion {
    /// `δ` (typically 0.1) and the reference sound speed `c0`.
    pub fn new(delta: f64, c0: f64) -> Result<Self> {
        check(delta, c0)?;
        Ok(Self { delta_c0: delta * c0 })
    }
}

impl<V: Vector> PairTerm<V> for MolteniColagrossiDiffusion {
    #[inline(always)]
    fn pair(&self, p: &Pair<'_, V>, acc: &mut Rate<V>) {
        let f = p.f;
        let vj = f.m[p.j] / f.rho[p.j];
        let lap = -p.x_ij.dot(p.grad) / p.r2.max(0.01 * p.h * p.h);
        acc.drho += self.delta_c0 * p.h * 2.0 * (f.rho[p.j] - f.rho[p.i]) * lap * vj;
    }
}

/// Antuono et al. (2010): `ψ_ij = 2 (ρ_j − ρ_i) x_ji/r² − (⟨∇ρ⟩_i^L + ⟨∇ρ⟩_j^L)`, with the
/// renormalised density gradients, so that a linear (hydrostatic) density field is left
/// unchanged to first order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AntuonoDiffusion {
    delta_c0: f64,
}

impl AntuonoDiffusion {
    /// `δ` (typically 0.1) and `c0`.
    pub fn new(delta: f64, c0: f64) -> Result<Self> {
        check(delta, c0)?;
        Ok(Self { delta_c0: delta * c0 })
    }
}

impl<V: Vector> PairTerm<V> for AntuonoDiffusion {
    const NEEDS_DENSITY_GRADIENT: bool = true;
    #[inline(always)]
    fn pair(&self, p: &Pair<'_, V>, acc: &mut Rate<V>) {
        let f = p.f;
        let vj = f.m[p.j] / f.rho[p.j];
        let lap = -p.x_ij.dot(p.grad) / p.r2.max(0.01 * p.h * p.h);
        let corr = (f.grad_rho[p.i] + f.grad_rho[p.j]).dot(p.grad);
        acc.drho += self.delta_c0 * p.h * (2.0 * (f.rho[p.j] - f.rho[p.i]) * lap - corr) * vj;
    }
}

/// Fourtakas et al. (2019): the Molteni–Colagrossi term applied to the dynamic part of the
/// density difference, `ρ_ji − ρ_ji^H`. Hydrostatics under gravity `g` gives
/// `p_j − p_i = ρ0 g·x_ji`; inverting the Tait law about the reference state,
/// `ρ_ji^H = ρ0 [(1 + γ g·x_ji/c0²)^{1/γ} − 1]`. A fluid at hydrostatic rest is therefore
/// left unchanged, which the plain term is not.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FourtakasDiffusion<V> {
    delta_c0: f64,
    rho0: f64,
    gamma: f64,
    /// `γ g / c0²`.
    g_scaled: V,
}

impl<V: Vector> FourtakasDiffusion<V> {
    /// `δ`, `c0`, the reference density, the Tait exponent γ and gravity `g`.
    pub fn new(delta: f64, c0: f64, rho0: f64, gamma: f64, g: V) -> Result<Self> {
        check(delta, c0)?;
        positive("rho0", rho0)?;
        positive("gamma", gamma)?;
        Ok(Self { delta_c0: delta * c0, rho0, gamma, g_scaled: g * (gamma / (c0 * c0)) })
    }
}

impl<V: Vector> PairTerm<V> for FourtakasDiffusion<V> {
    #[inline(always)]
    fn pair(&self, p: &Pair<'_, V>, acc: &mut Rate<V>) {
        let f = p.f;
        let vj = f.m[p.j] / f.rho[p.j];
        let lap = -p.x_ij.dot(p.grad) / p.r2.max(0.01 * p.h * p.h);
        // x_ji = −x_ij.
        let arg = 1.0 - self.g_scaled.dot(p.x_ij);
        let rho_h = self.rho0 * (arg.max(1e-12).powf(1.0 / self.gamma) - 1.0);
        let dyn_diff = (f.rho[p.j] - f.rho[p.i]) - rho_h;
        acc.drho += self.delta_c0 * p.h * 2.0 * dyn_diff * lap * vj;
    }
}
