//! The r–z solid: the stress divergence of the full axisymmetric stress tensor as a pair term
//! for the core solver, with the stress's work (docs page `solids.md`, §10).
//!
//! The material stage of the core solver hands a material the 2×2 meridional block of the
//! stress it returns (`Fields::stress`: `σ_rr, σ_rz, σ_zz`). The hoop component is not
//! stored: every material of the workspace has the stress `σ = −p I + S` with a deviator `S`
//! traceless in 3D (for the hypo-elastic solid, `S_θθ = −(S_rr + S_zz)` is what the 2D state
//! [`sph_core::material::SolidState`] keeps implicit, and the Jaumann rate preserves it), so
//! `σ_θθ = −p + S_θθ = −3p − (σ_rr + σ_zz)`, from the pressure the pair pass already reads.
//! The strain rates the material integrates are the ring sums of [`crate::strain`] (the core
//! pre-pass calls them through [`crate::RingKernel`]'s velocity-gradient hook), which are
//! the discrete adjoint of the ring stress divergence: the stress's power and the kinetic
//! energy trade pair by pair, as in 3D.

use crate::kernel::RingPair;
use crate::strain::gradient_pair;
use crate::stress::{AxiStress, stress_pair};
use glam::{DMat2, DVec2};
use sph_core::lanes::Real;
use sph_core::terms::{Fields, OnePair, Pair, PairTerm, Pairs, Rate, Rates, each_lane};

/// The full axisymmetric stress of particle `k`: its meridional block from
/// `Fields::stress` and the hoop component `σ_θθ = −3p − (σ_rr + σ_zz)` (module docs; a
/// deviator traceless in 3D).
///
/// Derivation: [docs: solids.md §10](sph-docs:solids.html#10-the-rz-solid).
#[inline(always)]
pub fn axi_stress(stress: &DMat2, p: f64) -> AxiStress {
    let (rr, rz, zz) = (stress.x_axis.x, stress.y_axis.x, stress.y_axis.y);
    AxiStress { rr, tt: -3.0 * p - (rr + zz), zz, rz }
}

#[inline(always)]
fn scaled_stress(f: &Fields<'_, DVec2>, k: usize) -> AxiStress {
    let rho = f.rho[k];
    axi_stress(&f.stress[k], f.p[k]).scaled(1.0 / (rho * rho))
}

/// `dU_i/dt = Σ_j m_j ⟨(σ_i/ρ_i² + σ_j/ρ_j²)·∇_i W3⟩`, the ring-averaged stress divergence
/// of the material's stress (seed §3.5.1 corrected, [`crate::stress::stress_pair`]), `σ_θθ`
/// from [`axi_stress`]. With `ENERGY = true` it adds the stress's work
/// `du_i/dt = (σ_i/ρ_i²) : Σ_j m_j ⟨(v_j − v_i) ⊗ ∇_i W3⟩` (the ring gradient of
/// [`crate::strain::gradient_pair`] with the hoop entry), so `Σ m (½|U|² + u)` is conserved
/// pair by pair (for a Mie–Grüneisen solid). With `σ = −P I` it is [`crate::RingPressure`].
///
/// Derivation: [docs: solids.md §10](sph-docs:solids.html#10-the-rz-solid).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RingStressDivergence<const ENERGY: bool>;

impl<const ENERGY: bool> PairTerm<DVec2> for RingStressDivergence<ENERGY> {
    const NEEDS_STRESS: bool = true;
    const TWO_SIDED: bool = false;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, DVec2, S>, acc: &mut Rates<S>) {
        // The ring arithmetic does not pack: one pair at a time.
        each_lane(self, p, acc);
    }
}

impl<const ENERGY: bool> OnePair<DVec2> for RingStressDivergence<ENERGY> {
    #[inline(always)]
    fn one_pair(&self, p: &Pair<'_, DVec2>, acc: &mut Rate<DVec2>) {
        let f = p.f;
        let (xi, mj) = (f.x[p.i], f.m[p.j]);
        let rp = RingPair::from_neighbour(xi, p.x_ij, p.r2, p.h);
        let (ri, rj, dz) = (xi.x, xi.x - p.x_ij.x, p.x_ij.y);
        let si = scaled_stress(f, p.i);
        acc.dv += stress_pair(&rp, ri, rj, dz, si, scaled_stress(f, p.j), mj);
        if ENERGY {
            let g = gradient_pair(&rp, ri, rj, dz, f.v[p.i], f.v[p.j], mj);
            acc.du += si.rr * g.rr + si.rz * (g.rz + g.zr) + si.zz * g.zz + si.tt * g.tt;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pressure_is_isotropic_in_three_dimensions() {
        let s = axi_stress(&DMat2::from_diagonal(DVec2::splat(-2.5)), 2.5);
        assert_eq!(s, AxiStress::pressure(2.5));
        // A deviator traceless in 3D: S = diag(1, −3) in the meridional plane, S_θθ = 2.
        let s = axi_stress(&(DMat2::from_diagonal(DVec2::new(1.0, -3.0)) - DMat2::IDENTITY * 0.5), 0.5);
        assert_eq!((s.rr, s.tt, s.zz), (0.5, 1.5, -3.5));
    }
}
