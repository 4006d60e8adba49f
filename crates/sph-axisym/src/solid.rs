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

use crate::kernel::RingLanes;
use crate::strain::gradient_pair_real;
use crate::stress::{AxiStress, stress_pair_real};
use glam::{DMat2, DVec2};
use sph_core::lanes::Real;
use sph_core::terms::{Fields, PairTerm, Pairs, Rates};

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
/// of the material's stress (seed §3.5.1 corrected, [`crate::stress::stress_pair`], in
/// lanes), `σ_θθ`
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
    const TWO_SIDED: bool = true;
    const BOTH_READS_GRAD_J: bool = true;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, DVec2, S>, acc: &mut Rates<S>) {
        let f = p.f;
        let rp = RingLanes::from_neighbours(f.x[p.i], &p.x_ij, p.r2, p.h);
        let (si, sj) = (scaled_stress_splat(f, p.i), neighbour_scaled_stress(p));
        let (vi, vj) = (velocity_splat(f, p.i), neighbour_velocities(p));
        // A ring's pair with itself (the padding lanes) is not zero: masked.
        add_side::<S, ENERGY>(&rp, (&si, &sj), (vi, vj), p.m_j, p.mask, acc);
    }
    /// j's side is the same formula on the swapped pair ([`RingLanes::swapped`]): its own
    /// stress and velocity first, `m_i`, one evaluation of the ring pair for both.
    #[inline(always)]
    fn pair_both<S: Real>(&self, p: &Pairs<'_, DVec2, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
        let f = p.f;
        let rp = RingLanes::from_neighbours(f.x[p.i], &p.x_ij, p.r2, p.h);
        let (si, sj) = (scaled_stress_splat(f, p.i), neighbour_scaled_stress(p));
        let (vi, vj) = (velocity_splat(f, p.i), neighbour_velocities(p));
        add_side::<S, ENERGY>(&rp, (&si, &sj), (vi, vj), p.m_j, p.mask, acc_i);
        add_side::<S, ENERGY>(&rp.swapped(), (&sj, &si), (vj, vi), S::splat(f.m[p.i]), p.mask, acc_j);
    }
}

/// One side of a pair: `a += m_j ⟨(σ_a/ρ_a² + σ_b/ρ_b²)·∇W3⟩` and, with `ENERGY`, the work
/// `(σ_a/ρ_a²) : m_j ⟨(v_b − v_a) ⊗ ∇W3⟩`, zero off the `mask`.
#[inline(always)]
fn add_side<S: Real, const ENERGY: bool>(
    rp: &RingLanes<S>,
    (sa, sb): (&[S; 4], &[S; 4]),
    (va, vb): ([S; 2], [S; 2]),
    m_b: S,
    mask: S,
    acc: &mut Rates<S>,
) {
    let zero = S::splat(0.0);
    let [ar, az] = stress_pair_real(rp, sa, sb, m_b);
    acc.dv[0] = acc.dv[0] + mask.select(ar, zero);
    acc.dv[1] = acc.dv[1] + mask.select(az, zero);
    if ENERGY {
        let [rr, rz, zr, zz, tt] = gradient_pair_real(rp, va, vb, m_b);
        let work = sa[0] * rr + sa[3] * (rz + zr) + sa[2] * zz + sa[1] * tt;
        acc.du = acc.du + mask.select(work, zero);
    }
}

/// [`scaled_stress`] of particle `k` on every lane, `[σ_rr, σ_θθ, σ_zz, σ_rz]/ρ²`.
#[inline(always)]
fn scaled_stress_splat<S: Real>(f: &Fields<'_, DVec2>, k: usize) -> [S; 4] {
    let s = scaled_stress(f, k);
    [S::splat(s.rr), S::splat(s.tt), S::splat(s.zz), S::splat(s.rz)]
}

/// The velocity of particle `k` on every lane.
#[inline(always)]
fn velocity_splat<S: Real>(f: &Fields<'_, DVec2>, k: usize) -> [S; 2] {
    [S::splat(f.v[k].x), S::splat(f.v[k].y)]
}

/// The lanes' neighbours' velocities.
#[inline(always)]
fn neighbour_velocities<S: Real>(p: &Pairs<'_, DVec2, S>) -> [S; 2] {
    let (v, j) = (p.f.v, p.j.as_ref());
    [S::from_fn(|l| v[j[l]].x), S::from_fn(|l| v[j[l]].y)]
}

/// [`scaled_stress`] of the lanes' neighbours: `[σ_rr, σ_θθ, σ_zz, σ_rz]/ρ_j²`.
#[inline(always)]
fn neighbour_scaled_stress<S: Real>(p: &Pairs<'_, DVec2, S>) -> [S; 4] {
    let (stress, j) = (p.f.stress, p.j.as_ref());
    let rr = S::from_fn(|l| stress[j[l]].x_axis.x);
    let rz = S::from_fn(|l| stress[j[l]].y_axis.x);
    let zz = S::from_fn(|l| stress[j[l]].y_axis.y);
    let tt = S::splat(-3.0) * p.p_j - (rr + zz);
    let s = S::splat(1.0) / (p.rho_j * p.rho_j);
    [rr * s, tt * s, zz * s, rz * s]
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
