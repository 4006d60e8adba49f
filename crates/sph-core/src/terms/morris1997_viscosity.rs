//! Laminar viscosity of Morris, Fox & Zhu (1997), the viscous part of seed eq. 30.

use super::{PairTerm, Pairs, Rates};
use crate::error::{Result, non_negative};
use crate::lanes::Real;
use crate::vector::Vector;

/// $$\frac{d\mathbf v_i}{dt} \mathrel{+}= \sum_j m_j \frac{\mu_i + \mu_j}{\rho_i \rho_j}
/// \frac{\mathbf x_{ij} \cdot \nabla_i W_{ij}}{\max(r_{ij}^2, 0.01 h^2)} \mathbf v_{ij}$$
///
/// with $\mu = \rho \nu$ (uniform kinematic viscosity $\nu$), evaluated as
/// $m_j \nu (1/\rho_i + 1/\rho_j) \dots$ (the same factor, with one division per pair instead of two). It approximates
/// $\frac1\rho \nabla \cdot (\mu \nabla \mathbf v)$, the incompressible limit of
/// $\nabla \cdot \boldsymbol\sigma_\text{visc} / \rho$ with $\boldsymbol\sigma_\text{visc}$ from
/// eq. 30; the pair force is along
/// `v_ij` and antisymmetric, so momentum is conserved (docs `viscosity.md`). `v_ij` is taken
/// with the neighbour's viscous velocity ([`Pairs::v_ij_viscous`]: the no-slip image of a
/// no-slip ghost).
///
/// Morris et al. regularise with $r^2 + 0.01 h^2$; at a fixed $h/\Delta x$ that biases the
/// viscous force low by about $0.01 (h/\Delta x)^2$ (1.4% at $h = 1.2 \Delta x$) at every
/// resolution, which the Taylor–Green study exposed as a decay-rate error that did not
/// converge. The floor $\max(r^2, 0.01 h^2)$ guards the same singularity without the bias (regression test
/// `morris_viscosity_has_no_regulariser_bias`).
///
/// Derivation: [docs: viscosity.md §3](sph-docs:viscosity.html#3-laminar-viscosity--morrisviscosity-morris-fox--zhu-1997).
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
    const TWO_SIDED: bool = true;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
        let inv_i = S::splat(p.f.inv_rho[p.i]);
        let xg = Pairs::<V, S>::dot(&p.x_ij, &p.grad);
        let v = p.v_ij_viscous();
        // (μ_i + μ_j)/(ρ_i ρ_j) = ν (1/ρ_i + 1/ρ_j): one division per pair, not two. No mask:
        // a padding lane has x_ij·∇W = 0 and h = h_i > 0 (validated), so it adds an exact zero.
        let h = p.h;
        let s = p.m_j * (S::splat(self.nu) * (inv_i + p.inv_rho_j)) * xg / p.r2.max_of(S::splat(0.01) * h * h);
        acc.add_dv::<V>(&v, s, false);
    }
    /// The factor `ν (1/ρ_i + 1/ρ_j) x_ij·∇_i W_ij / max(r², 0.01 h²)` is symmetric and
    /// `v_ji = −v_ij`: j gets `−m_i` times it times `v_ij` (fluid pairs: the viscous velocity
    /// is the velocity).
    #[inline(always)]
    fn pair_both<S: Real>(&self, p: &Pairs<'_, V, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
        let f = p.f;
        let (inv_i, m_i) = (S::splat(f.inv_rho[p.i]), S::splat(f.m[p.i]));
        let xg = Pairs::<V, S>::dot(&p.x_ij, &p.grad);
        let h = p.h;
        let k = (S::splat(self.nu) * (inv_i + p.inv_rho_j)) * xg / p.r2.max_of(S::splat(0.01) * h * h);
        acc_i.add_dv::<V>(&p.v_ij, p.m_j * k, false);
        acc_j.add_dv::<V>(&p.v_ij, m_i * k, true);
    }
    fn kinematic_viscosity(&self) -> f64 {
        self.nu
    }
}

#[cfg(test)]
mod tests {
    use crate::kernel::{Kernel, QuinticSpline};
    use glam::DVec2;

    /// Regression: with `r² + 0.01h²` the lattice Laplacian of a shear wave came out ~1%
    /// low at every resolution. The operator's lattice sum for `v = sin(k y)` must approach
    /// `−k² sin(k y)` as the lattice is refined at fixed h/Δx.
    #[test]
    fn morris_viscosity_has_no_regulariser_bias() {
        let k = 2.0 * core::f64::consts::PI;
        let mut errs = vec![];
        for n in [50usize, 100, 200] {
            let dx = 1.0 / n as f64;
            let h = 1.2 * dx;
            let yi = 0.25; // sin(k y) = 1: the Laplacian is −k²
            let mut lap = 0.0;
            let m = (QuinticSpline::SUPPORT * h / dx).ceil() as i64 + 1;
            for a in -m..=m {
                for b in -m..=m {
                    let x_ij = -DVec2::new(a as f64 * dx, b as f64 * dx);
                    let r2 = x_ij.length_squared();
                    if r2 == 0.0 || r2 > (QuinticSpline::SUPPORT * h).powi(2) {
                        continue;
                    }
                    let g = QuinticSpline::gradient(x_ij, h);
                    let vj = (k * (yi + b as f64 * dx)).sin();
                    // Σ V_j 2 x_ij·∇W/r² (v_i − v_j) with μ_i + μ_j = 2ρν, ν = 1.
                    lap += dx * dx * 2.0 * x_ij.dot(g) / r2.max(0.01 * h * h) * (1.0 - vj);
                }
            }
            errs.push((lap + k * k).abs() / (k * k));
        }
        assert!(errs[2] < 2e-3, "{errs:?}");
        assert!(errs[2] < errs[0], "{errs:?}");
    }
}
