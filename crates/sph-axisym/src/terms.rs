//! Axisymmetric pair terms for the core solver (`Solver<DVec2, RingKernel, …>`).
//!
//! With `σ = −P I` the ring-averaged stress divergence of [`crate::stress`] collapses to
//! `a_i = −Σ_j m_j (P_i/ρ_i² + P_j/ρ_j²) ∇_i Wc`, the core's σ = 2 pressure term with the
//! ring-kernel gradient (the hoop term `P/r` is inside `∂Wc/∂r_i`). What does *not* carry
//! over from the Cartesian terms is everything built on `v_ij·∇_i W`: the ring average of
//! the 3D `(v_i − v_j)·∇_i W3` is `U^r_i ∂Wc/∂r_i + U^r_j ∂Wc/∂r_j + (U^z_i − U^z_j) ∂Wc/∂z_i`,
//! not `v_ij·∇_i Wc` (the hoop compression `U^r/r` lives in the `U^r_j ∂Wc/∂r_j` part). So
//! the continuity equation, the compression work and the viscous heating are re-derived here
//! (docs page `axisymmetric.md`, §6); with them total energy is conserved pairwise and the
//! continuity equation is the exact time derivative of `Σ m_j Wc`.

use crate::kernel::RingKernel;
#[cfg(doc)]
use crate::strain::continuity_pair;
use glam::DVec2;
use sph_core::Result;
use sph_core::kernel::PairKernel;
use sph_core::lanes::Real;
use sph_core::terms::{ArtificialConductivity, MonaghanViscosity, PairTerm, Pairs, Rates, TaitRoot};

/// `m_j (U^r_i ∂Wc/∂r_i + U^r_j ∂Wc/∂r_j + (U^z_i − U^z_j) ∂Wc/∂z_i)` on every lane, from the
/// pass's two gradients (`grad`, `grad_j`): [`continuity_pair`]'s arithmetic, with `vj` the
/// neighbours' velocities and `dvz = U^z_i − U^z_j` (`v` and `v_ij`, or the viscous ones).
/// Zero on the padding lanes, where both gradients are.
///
/// Derivation: [docs: axisymmetric.md §6](sph-docs:axisymmetric.html#6-pair-terms-for-the-core-solver).
#[inline(always)]
fn continuity_rate<S: Real>(p: &Pairs<'_, DVec2, S>, vj: &[DVec2], dvz: S) -> S {
    p.m_j * bracket(p, vj, dvz)
}

/// The bracket of [`continuity_rate`], `⟨(v_i − v_j)·∇_i W3⟩` per unit `m_j`: symmetric in
/// the pair, so a two-sided term gives it to both sides.
#[inline(always)]
fn bracket<S: Real>(p: &Pairs<'_, DVec2, S>, vj: &[DVec2], dvz: S) -> S {
    let j = p.j.as_ref();
    let vjr = S::from_fn(|l| vj[j[l]].x);
    S::splat(p.f.v[p.i].x) * p.grad[0] + vjr * p.grad_j[0] + dvz * p.grad[1]
}

/// The 3D continuity equation averaged over rings (σ = 2 form, seed eq. 47 in 3D):
/// `dρ_i/dt = Σ_j m_j (U^r_i ∂Wc/∂r_i + U^r_j ∂Wc/∂r_j + (U^z_i − U^z_j) ∂Wc/∂z_i)`, the exact
/// time derivative of `ρ_i = Σ m_j Wc` at fixed h. Its presence switches the solver to
/// integrated density. Docs page `axisymmetric.md`, §5–6.
///
/// Derivation: [docs: axisymmetric.md §6](sph-docs:axisymmetric.html#6-pair-terms-for-the-core-solver).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RingContinuity;

impl PairTerm<DVec2> for RingContinuity {
    const INTEGRATES_DENSITY: bool = true;
    const TWO_SIDED: bool = true;
    const BOTH_READS_GRAD_J: bool = true;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, DVec2, S>, acc: &mut Rates<S>) {
        acc.drho = acc.drho + continuity_rate(p, p.f.v, p.v_ij[1]);
    }
    /// The bracket is the pair's own: `U^r_j ∂Wc/∂r_j + U^r_i ∂Wc/∂r_i + (U^z_j − U^z_i)
    /// ∂Wc/∂z_j` is the same sum, so j gets `m_i` times it.
    #[inline(always)]
    fn pair_both<S: Real>(&self, p: &Pairs<'_, DVec2, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
        let c = bracket(p, p.f.v, p.v_ij[1]);
        acc_i.drho = acc_i.drho + p.m_j * c;
        acc_j.drho = acc_j.drho + S::splat(p.f.m[p.i]) * c;
    }
}

/// The pressure gradient `dU_i/dt = −Σ_j m_j (P_i/ρ_i² + P_j/ρ_j²) ∇_i Wc` (the stress
/// divergence of [`crate::stress`] with `σ = −P I`, seed §3.5.1). With `ENERGY = true` it adds
/// the compression work `du_i/dt = (P_i/ρ_i²) Σ_j m_j ⟨(v_i − v_j)·∇_i W3⟩`, which makes total
/// energy `Σ m (½|U|² + u)` conserved pairwise. Docs page `axisymmetric.md`, §6.
///
/// Derivation: [docs: axisymmetric.md §6](sph-docs:axisymmetric.html#6-pair-terms-for-the-core-solver).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RingPressure<const ENERGY: bool>;

impl<const ENERGY: bool> PairTerm<DVec2> for RingPressure<ENERGY> {
    const TWO_SIDED: bool = true;
    const BOTH_READS_GRAD_J: bool = true;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, DVec2, S>, acc: &mut Rates<S>) {
        let f = p.f;
        let rho_i = f.rho[p.i];
        let ai = S::splat(f.p[p.i] / (rho_i * rho_i));
        let aj = p.p_j / (p.rho_j * p.rho_j);
        // Zero on the padding lanes: the gradient is.
        acc.add_dv::<DVec2>(&p.grad, p.m_j * (ai + aj), true);
        if ENERGY {
            acc.du = acc.du + ai * continuity_rate(p, f.v, p.v_ij[1]);
        }
    }
    /// j's acceleration is `−m_i (P_j/ρ_j² + P_i/ρ_i²) ∇_j Wc` (its own gradient, not
    /// `−∇_i Wc`); its work is `P_j/ρ_j²` times the pair's symmetric bracket.
    #[inline(always)]
    fn pair_both<S: Real>(&self, p: &Pairs<'_, DVec2, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
        let f = p.f;
        let rho_i = f.rho[p.i];
        let ai = S::splat(f.p[p.i] / (rho_i * rho_i));
        let aj = p.p_j / (p.rho_j * p.rho_j);
        let (m_i, a) = (S::splat(f.m[p.i]), ai + aj);
        acc_i.add_dv::<DVec2>(&p.grad, p.m_j * a, true);
        acc_j.add_dv::<DVec2>(&p.grad_j, m_i * a, true);
        if ENERGY {
            let c = bracket(p, f.v, p.v_ij[1]);
            acc_i.du = acc_i.du + ai * (p.m_j * c);
            acc_j.du = acc_j.du + aj * (m_i * c);
        }
    }
}

/// Monaghan's artificial viscosity (seed eqs. 53–54, as `sph_core::terms::MonaghanViscosity`)
/// in the meridional plane: `μ_ij = h v_ij·x_ij/(|x_ij|² + 0.01h²)` for approaching pairs,
/// `Π_ij = (−α c̄ μ + β μ²)/ρ̄`, `dU_i/dt −= Σ m_j Π_ij ∇_i Wc`. With `ENERGY = true` the
/// matching heating is `du_i/dt += ½ Σ m_j Π_ij ⟨(v_i − v_j)·∇_i W3⟩` (ring-averaged, so total
/// energy is conserved). Docs page `axisymmetric.md`, §6.
///
/// Derivation: [docs: axisymmetric.md §6](sph-docs:axisymmetric.html#6-pair-terms-for-the-core-solver).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RingMonaghanViscosity<const ENERGY: bool> {
    // Π_ij is the Cartesian one; only the heating term differs in r–z.
    cartesian: MonaghanViscosity<false>,
}

impl<const ENERGY: bool> RingMonaghanViscosity<ENERGY> {
    /// Validated constructor (`α, β ≥ 0`).
    pub fn new(alpha: f64, beta: f64) -> Result<Self> {
        Ok(Self { cartesian: MonaghanViscosity::new(alpha, beta)? })
    }
}

impl<const ENERGY: bool> PairTerm<DVec2> for RingMonaghanViscosity<ENERGY> {
    const TWO_SIDED: bool = true;
    const BOTH_READS_GRAD_J: bool = true;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, DVec2, S>, acc: &mut Rates<S>) {
        // The neighbours' viscous velocities (a no-slip ghost's no-slip image), as in `pi_ij`;
        // Π = 0 for receding pairs and on the padding lanes (the gradient is 0 there too).
        let v_ij = p.v_ij_viscous();
        let pi_ij = self.cartesian.pi_ij(p, &v_ij);
        acc.add_dv::<DVec2>(&p.grad, p.m_j * pi_ij, true);
        if ENERGY {
            acc.du = acc.du + S::splat(0.5) * pi_ij * continuity_rate(p, p.f.v_viscous, v_ij[1]);
        }
    }
    /// `Π_ij` is symmetric: j gets `−m_i Π ∇_j Wc` and half of `Π` times the symmetric
    /// bracket (fluid pairs only, whose viscous velocities are their velocities).
    #[inline(always)]
    fn pair_both<S: Real>(&self, p: &Pairs<'_, DVec2, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
        let v_ij = p.v_ij_viscous();
        let pi_ij = self.cartesian.pi_ij(p, &v_ij);
        let m_i = S::splat(p.f.m[p.i]);
        acc_i.add_dv::<DVec2>(&p.grad, p.m_j * pi_ij, true);
        acc_j.add_dv::<DVec2>(&p.grad_j, m_i * pi_ij, true);
        if ENERGY {
            let q = S::splat(0.5) * pi_ij * bracket(p, p.f.v_viscous, v_ij[1]);
            acc_i.du = acc_i.du + p.m_j * q;
            acc_j.du = acc_j.du + m_i * q;
        }
    }
    fn artificial_viscosity(&self) -> (f64, f64) {
        self.cartesian.coefficients()
    }
}

/// Fourtakas et al. (2019) density diffusion on rings (docs page `axisymmetric.md`, §6; the
/// Cartesian term is `sph_core::terms::FourtakasDiffusion`, docs page `density-diffusion.md`):
/// `dρ_i/dt += δ h c0 Σ_j V_j ⟨ψ_ij·∇_i W3⟩`, `ψ_ij = 2[(ρ_j − ρ_i) − ρ^H_ji] x_ji/|x_ji|²`.
/// For the Gaussian, `x_ji·∇_i W3 = (2/h²)|x_ji|² W3`, so `ψ_ij·∇_i W3 = (4/h²)[…] W3`: the
/// distance cancels, the bracket depends on `z` only, and the ring average is exactly
/// `(4/h²)[(ρ_j − ρ_i) − ρ^H_ji] Wc` (the Cartesian term's `0.01h²` regulariser of `|x|²` is
/// not needed: the only pair at zero distance is a ring with itself, whose bracket is 0).
/// `ρ^H_ji = ρ0 [(1 + γ g (z_j − z_i)/c0²)^{1/γ} − 1]` with gravity `(0, g)` along z, so a
/// column at hydrostatic rest is left unchanged.
///
/// Derivation: [docs: axisymmetric.md §6](sph-docs:axisymmetric.html#6-pair-terms-for-the-core-solver).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RingFourtakasDiffusion {
    delta_c0: f64,
    rho0: f64,
    /// `(1 + u)^{1/γ} − 1` without a `powf` a pair (sph-core's series).
    root: TaitRoot,
    /// `γ g / c0²`.
    g_scaled: f64,
}

impl RingFourtakasDiffusion {
    /// The term of strength `delta` for the liquid `liquid` (its ρ0, c0, γ and the z
    /// component of its gravity).
    pub fn for_liquid(delta: f64, liquid: &sph_core::Liquid<DVec2>) -> crate::Result<Self> {
        Self::new(delta, liquid.c0(), liquid.rho0(), liquid.gamma(), liquid.gravity().y)
    }
    /// `δ ≥ 0`, `c0 > 0`, the reference density ρ0 > 0, the Tait exponent γ > 0 and the
    /// z component of gravity `g_z` (finite).
    pub fn new(delta: f64, c0: f64, rho0: f64, gamma: f64, g_z: f64) -> crate::Result<Self> {
        use crate::error::{AxisymError, positive};
        if !(delta.is_finite() && delta >= 0.0) {
            return Err(AxisymError::InvalidParameter {
                field: "delta",
                value: delta,
                reason: "must be finite and ≥ 0",
            });
        }
        positive("c0", c0)?;
        positive("rho0", rho0)?;
        positive("gamma", gamma)?;
        if !g_z.is_finite() {
            return Err(AxisymError::InvalidParameter { field: "g_z", value: g_z, reason: "must be finite" });
        }
        Ok(Self { delta_c0: delta * c0, rho0, root: TaitRoot::new(gamma), g_scaled: g_z * gamma / (c0 * c0) })
    }
}

impl PairTerm<DVec2> for RingFourtakasDiffusion {
    const TWO_SIDED: bool = true;
    const BOTH_READS_GRAD_J: bool = true;
    /// `Wc` is symmetric; the hydrostatic reference flips with the pair (both roots from
    /// one series, as in the Cartesian term).
    #[inline(always)]
    fn pair_both<S: Real>(&self, p: &Pairs<'_, DVec2, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
        let f = p.f;
        let (rho_i, m_i, inv_i) = (f.rho[p.i], f.m[p.i], f.inv_rho[p.i]);
        let w = p.mask.select(RingKernel::pair_value(f.x[p.i], &p.x_ij, p.r2, p.h), S::splat(0.0));
        let (root_i, root_j) = self.root.roots_both(-S::splat(self.g_scaled) * p.x_ij[1]);
        let h = p.h;
        let k = S::splat(self.delta_c0) * h * S::splat(4.0) * w / (h * h);
        let (rho0, diff) = (S::splat(self.rho0), p.rho_j - S::splat(rho_i));
        acc_i.drho = acc_i.drho + k * (diff - rho0 * root_i) * (p.m_j / p.rho_j);
        acc_j.drho = acc_j.drho + k * (-diff - rho0 * root_j) * S::splat(m_i * inv_i);
    }
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, DVec2, S>, acc: &mut Rates<S>) {
        let f = p.f;
        let vj = p.m_j / p.rho_j;
        // Wc is not zero at x_ij = 0: the padding lanes are masked.
        let w = p.mask.select(RingKernel::pair_value(f.x[p.i], &p.x_ij, p.r2, p.h), S::splat(0.0));
        // g·x_ji = g_z (z_j − z_i) = −g_z x_ij.y.
        let rho_h = S::splat(self.rho0) * self.root.root_minus_one(-S::splat(self.g_scaled) * p.x_ij[1]);
        let dyn_diff = (p.rho_j - S::splat(f.rho[p.i])) - rho_h;
        let h = p.h;
        acc.drho = acc.drho + S::splat(self.delta_c0) * h * S::splat(4.0) * dyn_diff * w / (h * h) * vj;
    }
}

/// Price's artificial conductivity on rings (`sph_core::terms::ArtificialConductivity`, docs
/// page `shocks.md` §1): `du_i/dt += Σ_j (m_j/ρ̄) α_u v^u h (u_i − u_j) ⟨x_ij·∇_i W3/r²⟩`. For
/// the Gaussian `x·∇W3/r² = −(2/h²) W3` at every point of the ring, so the ring average is
/// exactly `−(2/h²) Wc`: no regulariser and no quadrature. Antisymmetric, so total energy is
/// conserved pair by pair.
///
/// Derivation: [docs: shocks.md §1](sph-docs:shocks.html#1-artificial-conductivity).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RingArtificialConductivity {
    cartesian: ArtificialConductivity,
}

impl RingArtificialConductivity {
    /// Validated: `α_u ≥ 0`.
    pub fn new(alpha_u: f64) -> Result<Self> {
        Ok(Self { cartesian: ArtificialConductivity::new(alpha_u)? })
    }
}

impl PairTerm<DVec2> for RingArtificialConductivity {
    const TWO_SIDED: bool = true;
    const BOTH_READS_GRAD_J: bool = true;
    /// The flux is antisymmetric: j gets `−m_i` times i's per unit mass.
    #[inline(always)]
    fn pair_both<S: Real>(&self, p: &Pairs<'_, DVec2, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
        let q = self.flux(p);
        acc_i.du = acc_i.du - p.m_j * q;
        acc_j.du = acc_j.du + S::splat(p.f.m[p.i]) * q;
    }
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, DVec2, S>, acc: &mut Rates<S>) {
        acc.du = acc.du - p.m_j * self.flux(p);
    }
}

impl RingArtificialConductivity {
    /// `κ (u_i − u_j) (2/h²) Wc`, what i loses per unit `m_j` (zero on the padding lanes).
    #[inline(always)]
    fn flux<S: Real>(&self, p: &Pairs<'_, DVec2, S>) -> S {
        let f = p.f;
        let kappa = self.cartesian.coefficient(p);
        // Wc is not zero at x_ij = 0: the padding lanes are masked.
        let w = p.mask.select(RingKernel::pair_value(f.x[p.i], &p.x_ij, p.r2, p.h), S::splat(0.0));
        let du = S::splat(f.u[p.i]) - p.gather(f.u);
        kappa * du * S::splat(2.0) * w / (p.h * p.h)
    }
}
