//! Accelerations `a_r`, `a_z` from the axisymmetric stress tensor (seed §3.5.1, corrected).
//!
//! The pair terms are the 3D SPH momentum sum `a_i = Σ_j m_j (σ_i/ρ_i² + σ_j/ρ_j²)·∇_i W3`
//! (Cauchy stress, tension positive, `a = ∇·σ/ρ`) averaged over the ring of `j` in the basis
//! of `i` (docs page `axisymmetric.md`, §4). With `k = −(2/h²) Wc`, `Δr = r_i − r_j`,
//! `Δz = z_i − z_j`, `R1 = I1/I0`, `S1 = 1 − R1`, `⟨sin²⟩ = (1 − I2/I0)/2`:
//!
//! ```text
//! a_r += m_j [ (σ_rr/ρ²)_i ∂Wc/∂r_i + (σ_rz/ρ²)_i ∂Wc/∂z_i
//!            + k ( (σ_rr/ρ²)_j (Δr + r_j S1 − r_i ⟨sin²⟩) + (σ_θθ/ρ²)_j r_i ⟨sin²⟩ + (σ_rz/ρ²)_j Δz R1 ) ]
//! a_z += m_j [ (σ_rz/ρ²)_i ∂Wc/∂r_i + (σ_zz/ρ²)_i ∂Wc/∂z_i
//!            + k ( (σ_rz/ρ²)_j (Δr − r_i S1) + (σ_zz/ρ²)_j Δz ) ]
//! ```
//!
//! (`Δr + r_j S1 − r_i⟨sin²⟩ = r_i (I0 + I2)/(2I0) − r_j R1`; `Δr − r_i S1 = r_i R1 − r_j`.)
//! These are the seed's final forms after its eqs. 153 and 175 with the overall sign
//! reversed (the seed drops the sign of `∇_j = −∇_i` between its eqs. 141 and 142, so its
//! forms hold for compression-positive stress), `σ_zz` for the seed's `σ_rz` in the
//! `Δz` term of `a_z` (eq. 170), `σ_rz` for `σ_rr` in eq. 174, and `I1/I0` for `I1/I2` in
//! eq. 160. The `(I1 − I3)/(4I0)` hoop terms of eqs. 147, 148 and 153 cancel against the
//! `⟨cos³θ⟩` part of the `σ_rr` term. The z-part is antisymmetric in i ↔ j, so
//! `Σ m_i a_z,i = 0` to round-off; `a_r` is not (radial momentum is not conserved in r–z).

use crate::kernel::{KAPPA, RingLanes, RingPair};
use glam::DVec2;
use sph_core::gather::{Neighbourhood, gather};
use sph_core::lanes::Real;

/// The axisymmetric stress components (no swirl: `σ_rθ = σ_θz = 0`), Cauchy convention
/// (tension positive). Seed eq. 138. Docs page `axisymmetric.md`, §4.
///
/// Derivation: [docs: axisymmetric.md §4](sph-docs:axisymmetric.html#4-accelerations-from-the-stress-tensor).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AxiStress {
    /// `σ_rr`.
    pub rr: f64,
    /// `σ_θθ` (hoop).
    pub tt: f64,
    /// `σ_zz`.
    pub zz: f64,
    /// `σ_rz`.
    pub rz: f64,
}

impl AxiStress {
    /// An isotropic pressure: `σ = −p I`.
    pub fn pressure(p: f64) -> Self {
        Self { rr: -p, tt: -p, zz: -p, rz: 0.0 }
    }
    /// The stress scaled by `s` (e.g. `1/ρ²`).
    pub fn scaled(self, s: f64) -> Self {
        Self { rr: self.rr * s, tt: self.tt * s, zz: self.zz * s, rz: self.rz * s }
    }
    /// As `[σ_rr, σ_θθ, σ_zz, σ_rz]`.
    pub fn to_array(self) -> [f64; 4] {
        [self.rr, self.tt, self.zz, self.rz]
    }
}

/// The pair contribution `(a_r, a_z)` of ring `j` to ring `i` (module docs; seed §3.5.1
/// after eqs. 153 and 175, corrected). `p = RingPair::new(ri, rj, dz, h)`; `si`, `sj` are
/// `σ/ρ²` of i and j; `dz = z_i − z_j`.
///
/// Derivation: [docs: axisymmetric.md §4](sph-docs:axisymmetric.html#4-accelerations-from-the-stress-tensor).
#[inline(always)]
pub fn stress_pair(p: &RingPair, ri: f64, rj: f64, dz: f64, si: AxiStress, sj: AxiStress, mj: f64) -> DVec2 {
    let [ar, az] = stress_pair_real(&p.lanes(ri, rj, dz), &si.to_array(), &sj.to_array(), mj);
    DVec2::new(ar, az)
}

/// [`stress_pair`] on every lane: `si`, `sj` as `[σ_rr, σ_θθ, σ_zz, σ_rz]/ρ²` (the same
/// operations, so each lane has the bits of the one-pair call).
///
/// Derivation: [docs: axisymmetric.md §4](sph-docs:axisymmetric.html#4-accelerations-from-the-stress-tensor).
#[inline(always)]
pub fn stress_pair_real<S: Real>(p: &RingLanes<S>, si: &[S; 4], sj: &[S; 4], mj: S) -> [S; 2] {
    let ([rr_i, _, zz_i, rz_i], [rr_j, tt_j, zz_j, rz_j]) = (*si, *sj);
    let (ri, rj, dr, dz) = (p.ri, p.rj, p.dr, p.dz);
    let g = p.grad_i;
    let ar_i = rr_i * g[0] + rz_i * g[1];
    let az_i = rz_i * g[0] + zz_i * g[1];
    let ar_j = p.k * (rr_j * (dr + rj * p.s1 - ri * p.sin2) + tt_j * (ri * p.sin2) + rz_j * (dz * p.r1));
    let az_j = p.k * (rz_j * (dr - ri * p.s1) + zz_j * dz);
    [(ar_i + ar_j) * mj, (az_i + az_j) * mj]
}

/// `(a_r, a_z) = (∇·σ/ρ)` (seed §3.5.1 corrected; docs page `axisymmetric.md`, §4, eq. 2)
/// for the targets `0..out.len()` of a neighbourhood built with
/// search radius `≥ κ h_max` (the cell list over `nb.x`, `x = r`, `y = z`). `stress` holds
/// `σ` (not divided by ρ²) for every indexed particle.
///
/// Derivation: [docs: axisymmetric.md §4](sph-docs:axisymmetric.html#4-accelerations-from-the-stress-tensor).
pub fn stress_acceleration(nb: &Neighbourhood<'_, DVec2>, stress: &[AxiStress], out: &mut [DVec2]) {
    gather(
        nb,
        KAPPA,
        out,
        |_| DVec2::ZERO,
        |i, n, acc: &mut DVec2| {
            let (xi, xj) = (nb.x[i], nb.x[n.j]);
            let p = RingPair::new(xi.x, xj.x, n.x_ij.y, n.h);
            let si = stress[i].scaled(1.0 / (nb.rho[i] * nb.rho[i]));
            let sj = stress[n.j].scaled(1.0 / (nb.rho[n.j] * nb.rho[n.j]));
            *acc += stress_pair(&p, xi.x, xj.x, n.x_ij.y, si, sj, nb.m[n.j]);
        },
    );
}
