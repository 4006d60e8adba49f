//! Density diffusion (δ-SPH): Molteni & Colagrossi (2009), Antuono et al. (2010),
//! Fourtakas et al. (2019). Docs page `density-diffusion.md`.
//!
//! All three add $D_i = \delta h c_0 \sum_j \boldsymbol\psi_{ij} \cdot \nabla_i W_{ij} V_j$ to
//! $d\rho_i/dt$, $V_j = m_j/\rho_j$, with $\mathbf x_{ji} \cdot \nabla_i W_{ij} \ge 0$ so that the plain term is a Laplacian of ρ (it smooths the density
//! noise of weakly compressible runs and leaves a constant field alone).

use super::{PairTerm, Pairs, Rates};
use crate::error::{Result, non_negative, positive};
use crate::lanes::Real;
use crate::vector::Vector;

fn check(delta: f64, c0: f64) -> Result<()> {
    non_negative("delta", delta)?;
    positive("c0", c0)?;
    Ok(())
}

/// The Laplacian weight `−x_ij·∇_i W_ij / max(r², 0.01 h²)` of the diffusion terms (symmetric
/// in i ↔ j; the floor guards the singularity as in the Morris term).
#[inline(always)]
fn laplacian_weight<V: Vector, S: Real>(p: &Pairs<'_, V, S>) -> S {
    let h = p.h;
    -Pairs::<V, S>::dot(&p.x_ij, &p.grad) / p.r2.max_of(S::splat(0.01) * h * h)
}

/// Molteni & Colagrossi (2009): $\boldsymbol\psi_{ij} = 2 (\rho_j - \rho_i) \mathbf x_{ji} / r^2$
/// (with $r^2$ floored at $0.01 h^2$, as in the Morris term). Not consistent
/// with a hydrostatic density gradient (it diffuses it away near free surfaces).
///
/// Derivation: [docs: density-diffusion.md §1](sph-docs:density-diffusion.html#1-molteni--colagrossi-2009--moltenicolagrossidiffusion).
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
    const TWO_SIDED: bool = true;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
        let rho_i = S::splat(p.f.rho[p.i]);
        let vj = p.m_j * p.inv_rho_j;
        // No mask: x_ij·∇W = 0 on the invalid lanes.
        let lap = laplacian_weight(p);
        acc.drho = acc.drho + S::splat(self.delta_c0) * p.h * S::splat(2.0) * (p.rho_j - rho_i) * lap * vj;
    }
    /// The Laplacian weight is symmetric (`x_ji·∇_j W_ji = x_ij·∇_i W_ij`) and the density
    /// difference flips: j gets `δ h c0 · 2 (ρ_i − ρ_j) (lap) V_i`.
    #[inline(always)]
    fn pair_both<S: Real>(&self, p: &Pairs<'_, V, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
        let f = p.f;
        let (rho_i, vi) = (f.rho[p.i], f.m[p.i] * f.inv_rho[p.i]);
        // No mask: x_ij·∇W = 0 on the invalid lanes.
        let k = S::splat(self.delta_c0) * p.h * S::splat(2.0) * laplacian_weight(p);
        let diff = p.rho_j - S::splat(rho_i);
        acc_i.drho = acc_i.drho + k * diff * (p.m_j * p.inv_rho_j);
        acc_j.drho = acc_j.drho + k * -diff * S::splat(vi);
    }
}

/// Antuono et al. (2010):
/// $\boldsymbol\psi_{ij} = 2 (\rho_j - \rho_i) \mathbf x_{ji} / r^2 - (\langle\nabla\rho\rangle_i^L + \langle\nabla\rho\rangle_j^L)$,
/// with the
/// renormalised density gradients, so that a linear (hydrostatic) density field is left
/// unchanged to first order.
///
/// Derivation: [docs: density-diffusion.md §3](sph-docs:density-diffusion.html#3-antuono-et-al-2010--antuonodiffusion).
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
    const TWO_SIDED: bool = false;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
        let f = p.f;
        let (rho_i, gi, j) = (S::splat(f.rho[p.i]), f.grad_rho[p.i], p.j.as_ref());
        let vj = p.m_j * p.inv_rho_j;
        let lap = laplacian_weight(p);
        // (⟨∇ρ⟩_i + ⟨∇ρ⟩_j)·∇_i W_ij; no mask: ∇W = 0 on the invalid lanes.
        let mut sum = [S::splat(0.0); 3];
        for (a, s) in sum.iter_mut().enumerate().take(V::DIM) {
            *s = S::splat(gi.get(a)) + S::from_fn(|l| f.grad_rho[j[l]].get(a));
        }
        let corr = Pairs::<V, S>::dot(&sum, &p.grad);
        let diff = S::splat(2.0) * (p.rho_j - rho_i) * lap - corr;
        acc.drho = acc.drho + S::splat(self.delta_c0) * p.h * diff * vj;
    }
}

/// Fourtakas et al. (2019): the Molteni–Colagrossi term applied to the dynamic part of the
/// density difference, $\rho_{ji} - \rho_{ji}^H$. Hydrostatics under gravity $\mathbf g$ gives
/// $p_j - p_i = \rho_0 \mathbf g \cdot \mathbf x_{ji}$; inverting the Tait law about the
/// reference state,
///
/// $$\rho_{ji}^H = \rho_0 \left[\left(1 + \frac{\gamma \mathbf g \cdot \mathbf x_{ji}}{c_0^2}\right)^{1/\gamma} - 1\right].$$
///
/// A fluid at hydrostatic rest is therefore
/// left unchanged, which the plain term is not.
///
/// Derivation: [docs: density-diffusion.md §4](sph-docs:density-diffusion.html#4-fourtakas-et-al-2019--fourtakasdiffusion).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FourtakasDiffusion<V> {
    delta_c0: f64,
    rho0: f64,
    /// `(1 + u)^{1/γ} − 1` by its binomial series.
    root: TaitRoot,
    /// `γ g / c0²`.
    g_scaled: V,
}

impl<V: Vector> FourtakasDiffusion<V> {
    /// `δ`, `c0`, the reference density, the Tait exponent γ and gravity `g`.
    pub fn new(delta: f64, c0: f64, rho0: f64, gamma: f64, g: V) -> Result<Self> {
        check(delta, c0)?;
        positive("rho0", rho0)?;
        positive("gamma", gamma)?;
        Ok(Self { delta_c0: delta * c0, rho0, root: TaitRoot::new(gamma), g_scaled: g * (gamma / (c0 * c0)) })
    }
}

/// `(1 + u)^{1/γ} − 1`, the Tait law inverted about the reference state: the hydrostatic
/// density ratio `ρ^H/ρ0` of the Fourtakas term at `u = γ g·x_ji/c0²`, for the pair terms
/// of other geometries (the r–z ring term). By the binomial series for `|u| < 0.02` (exact
/// to round-off, no `powf` and no cancellation), else `expm1(ln1p(u)/γ)`.
///
/// Derivation: [docs: density-diffusion.md §4](sph-docs:density-diffusion.html#4-fourtakas-et-al-2019--fourtakasdiffusion).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaitRoot {
    inv_gamma: f64,
    /// `c_k = C(1/γ, k + 1)`, the series' coefficients.
    series: [f64; SERIES_TERMS],
}

impl TaitRoot {
    /// The root for the Tait exponent `γ` (> 0, checked by the caller's constructor).
    pub fn new(gamma: f64) -> Self {
        let inv_gamma = 1.0 / gamma;
        // c_k = C(1/γ, k) = Π_{m<k} (1/γ − m) / k!.
        let mut series = [0.0; SERIES_TERMS];
        let mut c = 1.0;
        for (k, s) in series.iter_mut().enumerate() {
            c *= (inv_gamma - k as f64) / (k + 1) as f64;
            *s = c;
        }
        Self { inv_gamma, series }
    }

    /// `(1 + u)^{1/γ} − 1` on every lane: within a kernel support `|u| = γ |g·x_ji|/c0²` is of
    /// order `γ Ma² h/H ≪ 0.02`, where the binomial series `Σ_k C(1/γ, k) u^k` (Horner, ten
    /// terms, no `powf`) is exact to round-off and also free of the cancellation of
    /// `powf(1 + u) − 1`; it runs on every lane (branch-free, packed), and the rare lanes
    /// beyond its range are redone by `TaitRoot::far`.
    #[inline(always)]
    pub fn root_minus_one<S: Real>(&self, u: S) -> S {
        let mut acc = S::splat(self.series[SERIES_TERMS - 1]);
        for &c in self.series[..SERIES_TERMS - 1].iter().rev() {
            acc = acc * u + S::splat(c);
        }
        self.beyond_the_series(u, acc * u, 1.0)
    }

    /// `((1 + u)^{1/γ} − 1, (1 − u)^{1/γ} − 1)`: the series of [`TaitRoot::root_minus_one`]
    /// split into its odd and even parts (Horner in `u²`), so both roots come from one series.
    #[inline(always)]
    pub fn roots_both<S: Real>(&self, u: S) -> (S, S) {
        // series[k] = C(1/γ, k + 1): odd powers at even k, even powers at odd k.
        const { assert!(SERIES_TERMS.is_multiple_of(2)) };
        let u2 = u * u;
        let mut odd = S::splat(self.series[SERIES_TERMS - 2]);
        let mut even = S::splat(self.series[SERIES_TERMS - 1]);
        for k in (0..SERIES_TERMS / 2 - 1).rev() {
            odd = odd * u2 + S::splat(self.series[2 * k]);
            even = even * u2 + S::splat(self.series[2 * k + 1]);
        }
        let (odd, even) = (odd * u, even * u2);
        (self.beyond_the_series(u, even + odd, 1.0), self.beyond_the_series(u, even - odd, -1.0))
    }

    /// `series` with the lanes where `|u| ≥` [`SERIES_LIMIT`] replaced by the root at `sign·u`
    /// from [`TaitRoot::far`].
    #[inline(always)]
    fn beyond_the_series<S: Real>(&self, u: S, series: S, sign: f64) -> S {
        let far = u.abs().ge(S::splat(SERIES_LIMIT));
        if !far.any() {
            return series;
        }
        S::from_fn(|l| if far.is_set(l) { self.far(sign * u.lane(l)) } else { series.lane(l) })
    }

    /// `expm1(ln1p(u)/γ)`, the root for `|u|` beyond the series' range (a coarse, slow-sound
    /// scene), also free of the cancellation of `powf(1 + u) − 1`.
    #[inline(never)]
    fn far(&self, u: f64) -> f64 {
        (u.max(-1.0 + 1e-12).ln_1p() * self.inv_gamma).exp_m1()
    }
}

/// Terms of the binomial series used for small arguments.
const SERIES_TERMS: usize = 10;
/// Below this |u| the series is exact to round-off: the first term left out is
/// `|C(1/γ, 11) u¹¹| ≤ 0.02¹⁰ |u| ≈ 1e-17 |u|`.
const SERIES_LIMIT: f64 = 0.02;

impl<V: Vector> PairTerm<V> for FourtakasDiffusion<V> {
    const TWO_SIDED: bool = true;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
        let rho_i = S::splat(p.f.rho[p.i]);
        // x_ji = −x_ij.
        let u = -Pairs::<V, S>::dot(&Pairs::<V, S>::splat(self.g_scaled), &p.x_ij);
        let root = self.root.root_minus_one(u);
        // No mask: x_ij·∇W = 0 on the invalid lanes.
        let vj = p.m_j * p.inv_rho_j;
        let lap = laplacian_weight(p);
        let dyn_diff = (p.rho_j - rho_i) - S::splat(self.rho0) * root;
        acc.drho = acc.drho + S::splat(self.delta_c0) * p.h * S::splat(2.0) * dyn_diff * lap * vj;
    }
    /// The Laplacian weight is symmetric (`x_ji·∇_j W_ji = x_ij·∇_i W_ij`); the hydrostatic
    /// reference flips with the pair, `ρ^H_ji = ρ0 ((1 − u)^{1/γ} − 1)`, so both roots come
    /// from the even and odd parts of one series in `u²` ([`TaitRoot::roots_both`]).
    #[inline(always)]
    fn pair_both<S: Real>(&self, p: &Pairs<'_, V, S>, acc_i: &mut Rates<S>, acc_j: &mut Rates<S>) {
        let f = p.f;
        let (rho_i, inv_i, m_i) = (f.rho[p.i], f.inv_rho[p.i], f.m[p.i]);
        let u = -Pairs::<V, S>::dot(&Pairs::<V, S>::splat(self.g_scaled), &p.x_ij);
        let (root_i, root_j) = self.root.roots_both(u);
        // No mask: x_ij·∇W = 0 on the invalid lanes.
        let k = S::splat(self.delta_c0) * p.h * S::splat(2.0) * laplacian_weight(p);
        let rho0 = S::splat(self.rho0);
        let diff = p.rho_j - S::splat(rho_i);
        acc_i.drho = acc_i.drho + k * (diff - rho0 * root_i) * (p.m_j * p.inv_rho_j);
        acc_j.drho = acc_j.drho + k * (-diff - rho0 * root_j) * S::splat(m_i * inv_i);
    }
}

#[cfg(test)]
mod series_tests {
    use super::*;

    /// The binomial series that replaced a per-pair `powf` gives the same reference density.
    #[test]
    fn fourtakas_reference_density_series_matches_powf() {
        for gamma in [1.0, 1.4, 7.0] {
            let d = FourtakasDiffusion::new(0.1, 10.0, 1.0, gamma, 0.0f64).unwrap();
            for k in -200..=200 {
                let u = k as f64 * 1e-4;
                let exact = (u.ln_1p() / gamma).exp_m1();
                let got = d.root.root_minus_one(u);
                let tol = 1e-15 * u.abs();
                assert!((got - exact).abs() <= tol, "γ = {gamma}, u = {u}: {got} vs {exact}");
            }
            // Above the limit the other branch takes over, continuously.
            let (below, above) = (d.root.root_minus_one(0.0199999), d.root.root_minus_one(0.02));
            assert!((above - below).abs() < 1e-6 && above > below);
        }
    }
}
