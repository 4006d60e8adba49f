//! Strain rates `ε̇_rr, ε̇_θθ, ε̇_zz, ε̇_rz`, the density rate and the hoop vorticity `Ω^θ`
//! (seed §3.5.2–3.5.3, eqs. 176–191, corrected).
//!
//! They are the ring averages of the 3D difference-form velocity gradient
//! `(∇v)_i = Σ_j V_j (v_j − v_i) ⊗ ∇_i W3` (seed eq. 129) in the basis of i, `V_j = m_j/ρ_j` the
//! ring volume (docs page `axisymmetric.md`, §5). With `k₂ = (2/h²) Wc V_j`, `Δr = r_i − r_j`,
//! `Δz = z_i − z_j`, `R1 = I1/I0`, `S1 = 1 − R1`, `⟨sin²⟩ = (1 − I2/I0)/2`:
//!
//! ```text
//! ε̇_rr += k₂ [ U^r_i (Δr + r_j S1) − U^r_j (Δr − r_i S1 + r_j ⟨sin²⟩) ]      (seed eq. 183 × 2/h²)
//! ε̇_θθ += k₂ U^r_j r_j ⟨sin²⟩                                                (seed eq. 182)
//! ε̇_zz += k₂ (U^z_i − U^z_j) Δz                                              (seed eq. 184)
//! ε̇_rz += ½ k₂ [ (U^r_i − U^r_j R1) Δz + (U^z_i − U^z_j)(Δr + r_j S1) ]       (seed eq. 185)
//! Ω^θ  += ½ k₂ [ (U^r_i − U^r_j R1) Δz − (U^z_i − U^z_j)(Δr + r_j S1) ]       (seed eq. 191)
//! ```
//!
//! `Δr − r_i S1 + r_j⟨sin²⟩ = r_i R1 − r_j (1 + I2/I0)/2`. `ε̇_θθ = U^r/r` has a removable 0/0
//! at the axis; the ring form above has none (the seed's `(1/r_i) β = 2 r_j/h²` cancelled), so
//! a particle on the axis gets `ε̇_θθ = ε̇_rr`, finite. The velocity divergence is the trace,
//! and `dρ_i/dt = −ρ_i (ε̇_rr + ε̇_θθ + ε̇_zz)`.

use crate::kernel::{KAPPA, RingLanes, RingPair};
use glam::DVec2;
use sph_core::gather::{Neighbourhood, gather};
use sph_core::lanes::Real;

/// The strain-rate components and hoop vorticity of one ring. Docs page `axisymmetric.md`,
/// §5; seed eqs. 182–185 and 191.
///
/// Derivation: [docs: axisymmetric.md §5](sph-docs:axisymmetric.html#5-strain-rates-the-density-rate-and-the-hoop-vorticity).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StrainRate {
    /// `ε̇_rr = ∂U^r/∂r`.
    pub rr: f64,
    /// `ε̇_θθ = U^r/r`.
    pub tt: f64,
    /// `ε̇_zz = ∂U^z/∂z`.
    pub zz: f64,
    /// `ε̇_rz = ½ (∂U^r/∂z + ∂U^z/∂r)`.
    pub rz: f64,
    /// `Ω^θ = ½ (∂U^r/∂z − ∂U^z/∂r)` (seed eq. 186).
    pub omega: f64,
}

impl StrainRate {
    /// `∇·U = ε̇_rr + ε̇_θθ + ε̇_zz`.
    pub fn divergence(&self) -> f64 {
        self.rr + self.tt + self.zz
    }
    /// `dρ/dt = −ρ ∇·U`.
    pub fn density_rate(&self, rho: f64) -> f64 {
        -rho * self.divergence()
    }
}

impl core::ops::AddAssign for StrainRate {
    fn add_assign(&mut self, o: Self) {
        self.rr += o.rr;
        self.tt += o.tt;
        self.zz += o.zz;
        self.rz += o.rz;
        self.omega += o.omega;
    }
}

/// The ring-averaged difference-form velocity gradient `Σ_j V_j ⟨(v_j − v_i) ⊗ ∇_i W3⟩` in the
/// basis of i: its meridional block and its hoop entry (the other entries vanish by symmetry).
/// Docs page `axisymmetric.md`, §5; seed eqs. 182–185.
///
/// Derivation: [docs: axisymmetric.md §5](sph-docs:axisymmetric.html#5-strain-rates-the-density-rate-and-the-hoop-vorticity).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RingGradient {
    /// `∂U^r/∂r`.
    pub rr: f64,
    /// `∂U^r/∂z`.
    pub rz: f64,
    /// `∂U^z/∂r`.
    pub zr: f64,
    /// `∂U^z/∂z`.
    pub zz: f64,
    /// `U^r/r` (the hoop entry).
    pub tt: f64,
}

impl core::ops::AddAssign for RingGradient {
    fn add_assign(&mut self, o: Self) {
        self.rr += o.rr;
        self.rz += o.rz;
        self.zr += o.zr;
        self.zz += o.zz;
        self.tt += o.tt;
    }
}

impl From<RingGradient> for StrainRate {
    fn from(g: RingGradient) -> Self {
        StrainRate { rr: g.rr, tt: g.tt, zz: g.zz, rz: 0.5 * (g.rz + g.zr), omega: 0.5 * (g.rz - g.zr) }
    }
}

/// The pair contribution of ring `j` to the velocity gradient of ring `i` (module docs; docs
/// page `axisymmetric.md`, §5). `p` is
/// `RingPair::new(ri, rj, dz, h)`, `vi`, `vj` the velocities `(U^r, U^z)`, `vol_j = m_j/ρ_j`.
///
/// Derivation: [docs: axisymmetric.md §5](sph-docs:axisymmetric.html#5-strain-rates-the-density-rate-and-the-hoop-vorticity).
#[inline(always)]
pub fn gradient_pair(p: &RingPair, ri: f64, rj: f64, dz: f64, vi: DVec2, vj: DVec2, vol_j: f64) -> RingGradient {
    let [rr, rz, zr, zz, tt] = gradient_pair_real(&p.lanes(ri, rj, dz), [vi.x, vi.y], [vj.x, vj.y], vol_j);
    RingGradient { rr, rz, zr, zz, tt }
}

/// [`gradient_pair`] on every lane, as `[∂U^r/∂r, ∂U^r/∂z, ∂U^z/∂r, ∂U^z/∂z, U^r/r]` (the
/// same operations, so each lane has the bits of the one-pair call).
///
/// Derivation: [docs: axisymmetric.md §5](sph-docs:axisymmetric.html#5-strain-rates-the-density-rate-and-the-hoop-vorticity).
#[inline(always)]
pub fn gradient_pair_real<S: Real>(p: &RingLanes<S>, vi: [S; 2], vj: [S; 2], vol_j: S) -> [S; 5] {
    let (ri, rj, dr, dz) = (p.ri, p.rj, p.dr, p.dz);
    let k2 = -p.k * vol_j;
    let gr = dr + rj * p.s1; // r_i − r_j R1
    let a = (vi[0] - vj[0]) + vj[0] * p.s1; // U^r_i − U^r_j R1
    let dvz = vi[1] - vj[1];
    [
        k2 * (vi[0] * gr - vj[0] * (dr - ri * p.s1 + rj * p.sin2)),
        k2 * a * dz,
        k2 * dvz * gr,
        k2 * dvz * dz,
        k2 * vj[0] * rj * p.sin2,
    ]
}

/// The pair contribution of ring `j` to the strain rates of ring `i` (module docs; seed eqs.
/// 182–185 and 191, corrected).
///
/// Derivation: [docs: axisymmetric.md §5](sph-docs:axisymmetric.html#5-strain-rates-the-density-rate-and-the-hoop-vorticity).
#[inline(always)]
pub fn strain_pair(p: &RingPair, ri: f64, rj: f64, dz: f64, vi: DVec2, vj: DVec2, vol_j: f64) -> StrainRate {
    gradient_pair(p, ri, rj, dz, vi, vj, vol_j).into()
}

/// Strain rates and hoop vorticity (seed eqs. 182–185, 191 corrected; docs page
/// `axisymmetric.md`, §5) of the targets `0..out.len()`, velocities
/// `v = (U^r, U^z)` of every indexed particle; the cell list must have radius `≥ κ h_max`.
///
/// Derivation: [docs: axisymmetric.md §5](sph-docs:axisymmetric.html#5-strain-rates-the-density-rate-and-the-hoop-vorticity).
pub fn strain_rates(nb: &Neighbourhood<'_, DVec2>, v: &[DVec2], out: &mut [StrainRate]) {
    gather(
        nb,
        KAPPA,
        out,
        |_| StrainRate::default(),
        |i, n, acc: &mut StrainRate| {
            let (ri, rj) = (nb.x[i].x, nb.x[n.j].x);
            let p = RingPair::new(ri, rj, n.x_ij.y, n.h);
            *acc += strain_pair(&p, ri, rj, n.x_ij.y, v[i], v[n.j], nb.m[n.j] / nb.rho[n.j]);
        },
    );
}

/// Renormalised strain rates: the ring gradient `G` corrected by the ring-averaged
/// renormalisation matrix `L = Σ_j V_j ⟨(x_j − x_i) ⊗ ∇_i W3⟩` (the same sum with the position
/// as the velocity), `∇U ≈ G L⁻¹` on the meridional block and `U^r/r ≈ G_θθ/L_θθ`. Exact for
/// every field linear in 3D (`U^r = a r`, `U^z = b z + c`) on any ring configuration, which
/// removes the ring-quadrature error of the plain sums near the axis (docs page
/// `axisymmetric.md`, §5). A singular `L` (an isolated ring) falls back to the plain sums.
///
/// Derivation: [docs: axisymmetric.md §5](sph-docs:axisymmetric.html#5-strain-rates-the-density-rate-and-the-hoop-vorticity).
pub fn strain_rates_renormalised(nb: &Neighbourhood<'_, DVec2>, v: &[DVec2], out: &mut [StrainRate]) {
    let mut acc = vec![(RingGradient::default(), RingGradient::default()); out.len()];
    gather(
        nb,
        KAPPA,
        &mut acc,
        |_| (RingGradient::default(), RingGradient::default()),
        |i, n, a: &mut (RingGradient, RingGradient)| {
            let (ri, rj, dz) = (nb.x[i].x, nb.x[n.j].x, n.x_ij.y);
            let p = RingPair::new(ri, rj, dz, n.h);
            let vol = nb.m[n.j] / nb.rho[n.j];
            a.0 += gradient_pair(&p, ri, rj, dz, v[i], v[n.j], vol);
            // The position as the velocity: U^r = r, and U^z_i − U^z_j = z_i − z_j.
            a.1 += gradient_pair(&p, ri, rj, dz, DVec2::new(ri, dz), DVec2::new(rj, 0.0), vol);
        },
    );
    for (o, (g, l)) in out.iter_mut().zip(acc) {
        let det = l.rr * l.zz - l.rz * l.zr;
        let scale = (l.rr.abs() + l.zz.abs()).powi(2);
        *o = if det.abs() > 1e-12 * scale && l.tt != 0.0 {
            let inv = 1.0 / det;
            let (arr, arz, azr, azz) = (l.zz * inv, -l.rz * inv, -l.zr * inv, l.rr * inv);
            RingGradient {
                rr: g.rr * arr + g.rz * azr,
                rz: g.rr * arz + g.rz * azz,
                zr: g.zr * arr + g.zz * azr,
                zz: g.zr * arz + g.zz * azz,
                tt: g.tt / l.tt,
            }
            .into()
        } else {
            g.into()
        };
    }
}

/// The 3D continuity sum `dρ_i/dt = Σ_j m_j ⟨(v_i − v_j)·∇_i W3⟩` of one pair: the exact
/// time derivative of the summation density `Σ m_j Wc`,
/// `m_j (U^r_i ∂Wc/∂r_i + U^r_j ∂Wc/∂r_j + (U^z_i − U^z_j) ∂Wc/∂z_i)`. Docs page
/// `axisymmetric.md`, §5.
///
/// Derivation: [docs: axisymmetric.md §5](sph-docs:axisymmetric.html#5-strain-rates-the-density-rate-and-the-hoop-vorticity).
#[inline(always)]
pub fn continuity_pair(p: &RingPair, vi: DVec2, vj: DVec2, mj: f64) -> f64 {
    mj * (vi.x * p.grad_i.x + vj.x * p.dw_drj + (vi.y - vj.y) * p.grad_i.y)
}
