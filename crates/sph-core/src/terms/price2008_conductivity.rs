//! Artificial conductivity (Price 2008): the energy equation's analogue of the artificial
//! viscosity, which smooths the internal energy across a discontinuity of it (a contact, or
//! the wall heating of a reflected shock) without moving the fluid.

use super::{PairTerm, Pairs, Rates};
use crate::error::{Result, non_negative};
use crate::lanes::Real;
use crate::vector::Vector;

/// $$\frac{du_i}{dt} \mathrel{+}= \sum_j \frac{m_j}{\bar\rho_{ij}} \alpha_u v^u_{ij} h_{ij}
/// (u_i - u_j) \frac{\mathbf x_{ij}\cdot\nabla_i W_{ij}}{r_{ij}^2 + 0.01h_{ij}^2}, \qquad
/// v^u_{ij} = \sqrt{\frac{\lvert P_i - P_j\rvert}{\bar\rho_{ij}}}$$
///
/// Price's (2008) conductivity with his pressure signal speed, written in Brookshaw's
/// second-derivative form (a diffusion of `u` with conductivity `½ α_u v^u h`): the two
/// agree for neighbours at `r = h`, and in this form the distance cancels for a Gaussian
/// kernel (`x·∇W/r² = −2W/h²`), so the ring average of sph-axisym is exact. The bracket is
/// antisymmetric in `i ↔ j` and the rest symmetric, so `Σ m_i du_i/dt = 0` pair by pair: the
/// total energy is conserved. Ghosts carry their source's `u` (an adiabatic wall). Off
/// unless a scene adds it.
///
/// Derivation: [docs: shocks.md §1](sph-docs:shocks.html#1-artificial-conductivity).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArtificialConductivity {
    alpha_u: f64,
}

impl ArtificialConductivity {
    /// Validated: `α_u ≥ 0` (Price uses 1).
    pub fn new(alpha_u: f64) -> Result<Self> {
        Ok(Self { alpha_u: non_negative("alpha_u", alpha_u)? })
    }
    /// `α_u`.
    pub fn alpha_u(&self) -> f64 {
        self.alpha_u
    }
    /// `α_u v^u_ij h/ρ̄_ij` on every lane: the pair's conductivity over the mean density (the
    /// r–z term of sph-axisym reads it too).
    #[inline(always)]
    pub fn coefficient<V: Vector, S: Real>(&self, p: &Pairs<'_, V, S>) -> S {
        let f = p.f;
        let rho_bar = S::splat(0.5) * (S::splat(f.rho[p.i]) + p.rho_j);
        let v_sig = ((S::splat(f.p[p.i]) - p.p_j).abs() / rho_bar).sqrt();
        S::splat(self.alpha_u) * v_sig * p.h / rho_bar
    }
    /// `(u_i − u_j) x_ij·∇W/(r² + 0.01h²)` times the coefficient: the pair's flux into `i`
    /// per unit `m_j`. No mask: `x_ij = 0` on the padding lanes.
    #[inline(always)]
    fn flux<V: Vector, S: Real>(&self, p: &Pairs<'_, V, S>) -> S {
        let du = S::splat(p.f.u[p.i]) - p.gather(p.f.u);
        let xg = Pairs::<V, S>::dot(&p.x_ij, &p.grad);
        self.coefficient(p) * du * xg / (p.r2 + S::splat(0.01) * p.h * p.h)
    }
}

impl<V: Vector> PairTerm<V> for ArtificialConductivity {
    const TWO_SIDED: bool = true;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
        acc.du = acc.du + p.m_j * self.flux(p);
    }
    /// The flux is antisymmetric: `j` gets `−m_i` times it.
    #[inline(always)]
    fn pair_both<S: Real>(&self, p: &Pairs<'_, V, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
        let q = self.flux(p);
        acc_i.du = acc_i.du + p.m_j * q;
        acc_j.du = acc_j.du - S::splat(p.f.m[p.i]) * q;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_negative_coefficient_is_refused_with_its_name() {
        assert!(ArtificialConductivity::new(-1.0).unwrap_err().to_string().contains("alpha_u"));
        assert_eq!(ArtificialConductivity::new(1.0).unwrap().alpha_u(), 1.0);
    }
}
