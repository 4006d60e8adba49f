//! Riemann-solver SPH (Inutsuka 2002; in the weakly compressible form with the
//! low-dissipation limiter of Zhang, Hu & Adams 2017): the pair's pressure and normal
//! velocity are the star state of a linearised Riemann problem between i and j along
//! `x_ij`, in place of `P_i + P_j`, the artificial viscosity and the δ-SPH diffusion.
//!
//! With `n = −x_ij/r` (from i to j), `U_L = v_i·n`, `U_R = v_j·n` and the mean impedance
//! `Z = ρ̄ c̄`, the acoustic (linearised) solver gives
//!
//! $$P^{\ast} = \tfrac12 (P_i + P_j) + \tfrac12 \beta Z (U_L - U_R), \qquad
//! U^{\ast} = \tfrac12 (U_L + U_R) + \frac{P_i - P_j}{2Z},$$
//!
//! with `β = min(η max(U_L − U_R, 0)/c̄, 1)`: no dissipation where the pair separates, the
//! quadratic `½ η ρ̄ (U_L − U_R)²` where it approaches slowly, the full acoustic `½ Z (U_L − U_R)`
//! where it approaches faster than `c̄/η` (a shock). `U_L − U_R = −w`, `w = v_ij·x_ij/r`.
//! Derivation, conservation and the time step: docs `shocks.md` §3.

use super::{PairTerm, Pairs, Rates};
use crate::error::{Result, SphError};
use crate::lanes::Real;
use crate::vector::{Matrix, Vector};

/// The pair's star state, shared by [`RiemannContinuity`] and [`RiemannPressure`]: one body.
struct Star<S> {
    /// `ρ̄ = (ρ_i + ρ_j)/2`.
    rho_bar: S,
    /// `c̄ = (c_i + c_j)/2`.
    c_bar: S,
    /// `1/r` (finite on every lane).
    inv_r: S,
    /// `1/Z = 1/(ρ̄ c̄)`.
    inv_z: S,
    /// `x_ij·∇_i W_ij / r` (`−n·∇_i W_ij`; zero on the padding lanes).
    xg_over_r: S,
    /// `v_ij·∇_i W_ij`.
    vg: S,
}

impl<S: Real> Star<S> {
    #[inline(always)]
    fn of<V: Vector>(p: &Pairs<'_, V, S>) -> Self {
        let f = p.f;
        let rho_bar = S::splat(0.5) * (S::splat(f.rho[p.i]) + p.rho_j);
        let c_bar = S::splat(0.5) * (S::splat(f.c[p.i]) + p.c_j);
        // r ≥ the smallest normal: the padding lanes (x_ij = ∇W = 0) and a coincident pair
        // give 0/r = 0, never 0/0.
        let inv_r = S::splat(1.0) / p.r2.sqrt().max_of(S::splat(f64::MIN_POSITIVE));
        Self {
            rho_bar,
            c_bar,
            inv_r,
            inv_z: S::splat(1.0) / (rho_bar * c_bar),
            xg_over_r: Pairs::<V, S>::dot(&p.x_ij, &p.grad) * inv_r,
            vg: Pairs::<V, S>::dot(&p.v_ij, &p.grad),
        }
    }

    /// `(P_L − P_R)/Z · x_ij·∇W/r`: the pressure-difference part of `2 (v_i − v*)·∇_i W_ij`
    /// (the whole is `v_ij·∇W` plus this; j's side has it with the opposite sign).
    #[inline(always)]
    fn pressure_flux(&self, p_diff: S) -> S {
        p_diff * self.inv_z * self.xg_over_r
    }
}

/// `minmod(a, b)`: the one of smaller magnitude where both have one sign, else 0 (the slope
/// limiter of the reconstruction), lane by lane.
#[inline(always)]
fn minmod<S: Real>(a: S, b: S) -> S {
    let zero = S::splat(0.0);
    let m = a.abs().min_of(b.abs());
    let signed = a.gt(zero).select(m, zero - m);
    (a * b).gt(zero).select(signed, zero)
}

/// The pair's left and right states along `n`: `(U_L − U_R, P_L + P_R, P_L − P_R)`.
///
/// Without reconstruction they are i's and j's own values. With it (MUSCL, van Leer 1979),
/// each side moves half way towards the other along its own limited gradient: with
/// `d = x_j − x_i`, `U_L = U_i + ½ minmod(d·∇v_i·d/r, U_j − U_i)`,
/// `U_R = U_j − ½ minmod(d·∇v_j·d/r, U_j − U_i)`, and `P` the same with `∇P·d`. In a linear
/// field both meet at the midpoint (`U_L = U_R`: no dissipation), at a jump the slopes
/// vanish (the first-order scheme). Swapping i and j swaps the sides, so `U_L − U_R` and
/// `P_L + P_R` stay symmetric and `P_L − P_R` antisymmetric: the conservation holds.
#[inline(always)]
fn states<V: Vector, S: Real, const RECONSTRUCT: bool>(p: &Pairs<'_, V, S>, st: &Star<S>) -> (S, S, S) {
    let (p_sum, p_diff) = pressure_states::<V, S, RECONSTRUCT>(p);
    // U_j − U_i = v_ij·x_ij/r (zero on the padding lanes).
    let w = Pairs::<V, S>::dot(&p.v_ij, &p.x_ij) * st.inv_r;
    let zero = S::splat(0.0);
    if !RECONSTRUCT {
        return (zero - w, p_sum, p_diff);
    }
    let (f, j) = (p.f, p.j.as_ref());
    let gv_i = f.grad_v[p.i];
    let (mut su_i, mut su_j) = (zero, zero);
    for a in 0..V::DIM {
        for b in 0..V::DIM {
            // d_a d_b = x_a x_b: d·G·d with d = −x_ij.
            let dd = p.x_ij[a] * p.x_ij[b];
            su_i = su_i + S::splat(gv_i.get(a, b)) * dd;
            su_j = su_j + S::from_fn(|l| f.grad_v[j[l]].get(a, b)) * dd;
        }
    }
    let (mu_i, mu_j) = (minmod(su_i * st.inv_r, w), minmod(su_j * st.inv_r, w));
    (zero - w + S::splat(0.5) * (mu_i + mu_j), p_sum, p_diff)
}

/// `(P_L + P_R, P_L − P_R)` of [`states`], alone (what the continuity reads).
#[inline(always)]
fn pressure_states<V: Vector, S: Real, const RECONSTRUCT: bool>(p: &Pairs<'_, V, S>) -> (S, S) {
    let f = p.f;
    let (p_i, p_j) = (S::splat(f.p[p.i]), p.p_j);
    if !RECONSTRUCT {
        return (p_i + p_j, p_i - p_j);
    }
    let (j, gp_i, zero) = (p.j.as_ref(), f.grad_p[p.i], S::splat(0.0));
    let (mut sp_i, mut sp_j) = (zero, zero);
    for a in 0..V::DIM {
        sp_i = sp_i - S::splat(gp_i.get(a)) * p.x_ij[a];
        sp_j = sp_j - S::from_fn(|l| f.grad_p[j[l]].get(a)) * p.x_ij[a];
    }
    let dp = p_j - p_i;
    let (mp_i, mp_j) = (minmod(sp_i, dp), minmod(sp_j, dp));
    let half = S::splat(0.5);
    (p_i + p_j + half * (mp_i - mp_j), p_i - p_j + half * (mp_i + mp_j))
}

/// $$\frac{d\rho_i}{dt} = 2\rho_i \sum_j \frac{m_j}{\rho_j} (\mathbf v_i - \mathbf v_{ij}^{\ast})
/// \cdot \nabla_i W_{ij} = \rho_i \sum_j \frac{m_j}{\rho_j} \Bigl[\mathbf v_{ij} \cdot \nabla_i W_{ij}
/// + \frac{P_i - P_j}{\bar\rho \bar c} \frac{\mathbf x_{ij} \cdot \nabla_i W_{ij}}{r_{ij}}\Bigr]$$
///
/// The continuity equation of Riemann SPH: the σ = 1 form (seed eq. 49) plus a pressure
/// diffusion from the star velocity, which takes the place of δ-SPH's density diffusion (and
/// is not limited, as in Zhang, Hu & Adams 2017). Integrates density.
///
/// Derivation: [docs: shocks.md §3](sph-docs:shocks.html#3-riemann-solver-sph).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RiemannContinuity;

/// [`RiemannContinuity`] with the pressure difference of its diffusion taken between the
/// reconstructed left and right states, `P_L − P_R` (MUSCL, as in
/// [`RiemannPressure::reconstructed`]): the diffusion then vanishes at second order where the
/// pressure is smooth and stays where it jumps. The solver computes the gradients in its
/// pre-pass ([`PairTerm::NEEDS_RECONSTRUCTION`]).
///
/// Derivation: [docs: shocks.md §3](sph-docs:shocks.html#3-riemann-solver-sph).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RiemannContinuityReconstructed;

/// `v_ij·∇_i W_ij` and the pressure diffusion `(P_L − P_R)/Z · x_ij·∇W/r` of a pair: the
/// continuity of either form, one body.
#[inline(always)]
fn continuity_parts<V: Vector, S: Real, const RECONSTRUCT: bool>(p: &Pairs<'_, V, S>) -> (S, S) {
    let st = Star::of(p);
    let p_diff = pressure_states::<V, S, RECONSTRUCT>(p).1;
    (st.vg, st.pressure_flux(p_diff))
}

macro_rules! riemann_continuity {
    ($t:ty, $reconstruct:expr) => {
        impl<V: Vector> PairTerm<V> for $t {
            const INTEGRATES_DENSITY: bool = true;
            const NEEDS_RECONSTRUCTION: bool = $reconstruct;
            const TWO_SIDED: bool = true;
            #[inline(always)]
            fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
                let (vg, q) = continuity_parts::<V, S, { $reconstruct }>(p);
                let w = S::splat(p.f.rho[p.i]) * p.m_j * p.inv_rho_j;
                acc.drho = acc.drho + w * (vg + q);
            }
            /// `v_ji·∇_j W_ji = v_ij·∇_i W_ij` and `x_ji·∇_j W_ji = x_ij·∇_i W_ij`: j gets
            /// `ρ_j m_i/ρ_i` times the same bracket with the pressure difference reversed.
            #[inline(always)]
            fn pair_both<S: Real>(&self, p: &Pairs<'_, V, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
                let f = p.f;
                let (vg, q) = continuity_parts::<V, S, { $reconstruct }>(p);
                let wi = S::splat(f.rho[p.i]) * p.m_j * p.inv_rho_j;
                let wj = p.rho_j * S::splat(f.m[p.i] * f.inv_rho[p.i]);
                acc_i.drho = acc_i.drho + wi * (vg + q);
                acc_j.drho = acc_j.drho + wj * (vg - q);
            }
        }
    };
}
riemann_continuity!(RiemannContinuity, false);
riemann_continuity!(RiemannContinuityReconstructed, true);

/// $$\frac{d\mathbf v_i}{dt} = -\sum_j m_j \frac{2P_{ij}^{\ast}}{\rho_i\rho_j} \nabla_i W_{ij}$$
///
/// the momentum equation of Riemann SPH, with `P*` of the module's acoustic solver and its
/// limiter `η` ([`RiemannPressure::low_dissipation`]) or without it (`β = 1` on approach,
/// [`RiemannPressure::full`], for shocks). `P*` is symmetric in i ↔ j, so momentum is
/// conserved pair by pair. With `ENERGY = true` it adds the work of the star state,
/// $du_i/dt = \sum_j m_j \frac{2P_{ij}^{\ast}}{\rho_i\rho_j} (\mathbf v_i - \mathbf v_{ij}^{\ast})\cdot\nabla_i W_{ij}$,
/// which conserves the total energy pair by pair (`v*` is symmetric in i ↔ j). Replaces
/// [`super::Pressure`] and [`super::MonaghanViscosity`] in a scene's terms.
///
/// Derivation: [docs: shocks.md §3](sph-docs:shocks.html#3-riemann-solver-sph).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RiemannPressure<const ENERGY: bool = false, const RECONSTRUCT: bool = false> {
    eta: f64,
}

impl<const ENERGY: bool> RiemannPressure<ENERGY, false> {
    /// The low-dissipation limiter `β = min(η (U_L − U_R)₊/c̄, 1)` (Zhang, Hu & Adams 2017
    /// take η = 3): validated, `η` finite and > 0.
    pub fn low_dissipation(eta: f64) -> Result<Self> {
        if eta.is_finite() && eta > 0.0 {
            Ok(Self { eta })
        } else {
            Err(SphError::InvalidParameter { name: "eta", value: eta, reason: "must be finite and > 0" })
        }
    }
    /// No limiter: the full acoustic dissipation `½ Z (U_L − U_R)` wherever the pair
    /// approaches (Inutsuka's first-order Godunov SPH), for shocks.
    pub fn full() -> Self {
        // η·w is then infinite or far above c̄ unless w = 0, where 0·MAX = 0: β = 1 without
        // a second body.
        Self { eta: f64::MAX }
    }
    /// The same with the left and right states reconstructed from the limited pressure and
    /// velocity gradients (MUSCL; the module's `states`): second order where the flow is
    /// smooth, the first-order scheme at a jump. The solver then computes the gradients in
    /// its pre-pass ([`PairTerm::NEEDS_RECONSTRUCTION`]).
    pub fn reconstructed(self) -> RiemannPressure<ENERGY, true> {
        RiemannPressure { eta: self.eta }
    }
}

impl<const ENERGY: bool, const RECONSTRUCT: bool> RiemannPressure<ENERGY, RECONSTRUCT> {
    /// `η` (`f64::MAX` for [`RiemannPressure::full`]).
    pub fn eta(&self) -> f64 {
        self.eta
    }
    /// `2P*/(ρ_i ρ_j)` and `P_L − P_R` on every lane (the bracket is not zero on the padding
    /// lanes: `∇W = 0` there).
    #[inline(always)]
    fn bracket<V: Vector, S: Real>(&self, p: &Pairs<'_, V, S>, st: &Star<S>) -> (S, S) {
        let f = p.f;
        let (u_lr, p_sum, p_diff) = states::<V, S, RECONSTRUCT>(p, st);
        // (U_L − U_R)₊: approaching pairs only.
        let approach = u_lr.max_of(S::splat(0.0));
        // β Z (U_L − U_R)₊ = ρ̄ (U_L − U_R)₊ min(η (U_L − U_R)₊, c̄).
        let dissipation = st.rho_bar * approach * (S::splat(self.eta) * approach).min_of(st.c_bar);
        ((p_sum + dissipation) * S::splat(f.inv_rho[p.i]) * p.inv_rho_j, p_diff)
    }
}

impl<V: Vector, const ENERGY: bool, const RECONSTRUCT: bool> PairTerm<V> for RiemannPressure<ENERGY, RECONSTRUCT> {
    const TWO_SIDED: bool = true;
    const NEEDS_RECONSTRUCTION: bool = RECONSTRUCT;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
        let st = Star::of(p);
        let (b, p_diff) = self.bracket(p, &st);
        acc.add_dv::<V>(&p.grad, p.m_j * b, true);
        if ENERGY {
            acc.du = acc.du + S::splat(0.5) * p.m_j * b * (st.vg + st.pressure_flux(p_diff));
        }
    }
    /// `P*` is symmetric and `∇_j W_ji = −∇_i W_ij`: j gets `+m_i (2P*/ρ_iρ_j) ∇_i W_ij`, and
    /// the work with the pressure difference reversed.
    #[inline(always)]
    fn pair_both<S: Real>(&self, p: &Pairs<'_, V, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
        let st = Star::of(p);
        let (b, p_diff) = self.bracket(p, &st);
        let m_i = S::splat(p.f.m[p.i]);
        acc_i.add_dv::<V>(&p.grad, p.m_j * b, true);
        acc_j.add_dv::<V>(&p.grad, m_i * b, false);
        if ENERGY {
            let (half_b, q) = (S::splat(0.5) * b, st.pressure_flux(p_diff));
            acc_i.du = acc_i.du + p.m_j * half_b * (st.vg + q);
            acc_j.du = acc_j.du + m_i * half_b * (st.vg - q);
        }
    }
    /// The dissipation is at most the acoustic `½ Z (U_L − U_R)`, a Monaghan viscosity of
    /// α ≈ 1 at `r ≈ h` ([`RiemannPressure::full`]); with the limiter it is the quadratic
    /// `½ η ρ̄ (U_L − U_R)²` below `c̄/η`, a Monaghan β = η, which the time-step criterion
    /// leaves out as it does Monaghan's β (docs `shocks.md` §3).
    fn artificial_viscosity(&self) -> (f64, f64) {
        if self.eta == f64::MAX { (1.0, 0.0) } else { (0.0, self.eta) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_limiter_that_is_not_finite_and_positive_is_refused_with_its_name() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = RiemannPressure::<false>::low_dissipation(bad).unwrap_err().to_string();
            assert!(e.contains("eta"), "{e}");
        }
        assert_eq!(RiemannPressure::<true>::low_dissipation(3.0).unwrap().eta(), 3.0);
    }
}
