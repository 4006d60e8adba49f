//! The Petschek–Libersky ring kernel: the azimuthal average of the 3D Gaussian.
//!
//! A particle is a ring of radius `r` at height `z` carrying the whole ring's mass. Averaging
//! the 3D Gaussian $W_3(\mathbf x) = e^{-|\mathbf x|^2/h^2}/(\pi^{3/2} h^3)$ over the ring of
//! $j$, with $|\mathbf x_i - \mathbf x_j|^2 = d^2 + 2 r_i r_j (1 - \cos\theta)$, gives (seed
//! §3.1, corrected — errata "§3.1"; docs page `axisymmetric.md`, §1)
//!
//! $$W_c = e^{-d^2/h^2} \frac{e^{-\beta} I_0(\beta)}{\pi^{3/2} h^3}, \qquad
//! d^2 = (r_i - r_j)^2 + (z_i - z_j)^2, \qquad \beta = \frac{2 r_i r_j}{h^2},$$
//!
//! so that $\rho_i = \sum_j m_j W_c$ is the 3D summation density. Its derivatives (seed eqs. 154
//! and 155) are
//!
//! $$\frac{\partial W_c}{\partial r_i} = -\frac{2}{h^2} \left(r_i - r_j \frac{I_1}{I_0}\right) W_c, \qquad
//! \frac{\partial W_c}{\partial z_i} = -\frac{2}{h^2} (z_i - z_j) W_c;$$
//!
//! only the z-derivative is antisymmetric in i ↔ j. Here $r_i - r_j I_1/I_0$ is formed as
//! $(r_i - r_j) + r_j (1 - I_1/I_0)$ so it keeps its relative accuracy far from the axis.
//!
//! Truncation: pairs interact when the *meridional* distance `d ≤ κh`, [`KAPPA`] = 4. The
//! kernel mass beyond the cut is 5.2e-7 on the axis (the 3D ball) and 1.1e-7 far from it (the
//! planar limit), and the jump at the cut is `e^{−16} = 1.1e-7` of the peak: both below the
//! discretisation error of every study, so the truncation never shows in a convergence or
//! conservation figure. κ = 3 would be 1.8× cheaper but leaves a 1.2e-4–4.4e-4 mass defect.

use crate::bessel::{self, ASYMPTOTIC_START, FAR_Y, SERIES_END};
use crate::error::{AxisymError, Result, positive, radius};
use crate::fastexp::exp_neg;
use glam::DVec2;
use sph_core::kernel::{PairKernel, UniformScale};
use sph_core::lanes::Real;

/// Cut-off of the meridional distance in units of h (docs page `axisymmetric.md`, §1).
///
/// Derivation: [docs: axisymmetric.md §1](sph-docs:axisymmetric.html#1-the-ring-kernel-from-the-3d-gaussian).
pub const KAPPA: f64 = 4.0;
/// $\pi^{-3/2}$, the normalisation of the 3D Gaussian $e^{-|\mathbf x|^2/h^2}$ (not the seed's
/// $\alpha = 1/(h\sqrt\pi)$, errata "§3.1"; docs page `axisymmetric.md`, §1).
///
/// Derivation: [docs: axisymmetric.md §1](sph-docs:axisymmetric.html#1-the-ring-kernel-from-the-3d-gaussian).
pub const NORM_3D: f64 = 0.179_587_122_125_166_57;
/// `π^{−3/2}/√(2π) = 1/(√2 π²)`: far from the axis `NORM_3D e^{−β}I0(β) = NORM_FAR G(1/β)/√β`.
const NORM_FAR: f64 = 0.071_644_896_031_344_54;

/// The ring kernel as the core solver's pair kernel (`x = r`, `y = z`). With it the core
/// summation density $\rho_i = \sum_j m_j W_c$ is the ring density; the pair gradient is
/// $(\partial W_c/\partial r_i, \partial W_c/\partial z_i)$ (seed eqs. 154–155). Docs page `axisymmetric.md`, §1.
///
/// Derivation: [docs: axisymmetric.md §1](sph-docs:axisymmetric.html#1-the-ring-kernel-from-the-3d-gaussian).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RingKernel;

/// One evaluated pair `(i, j)` of rings: the kernel, its gradients and the angular moments
/// (seed eqs. 143–145, 154–155; docs page `axisymmetric.md`, §1 and §3). Every pair term of
/// this crate is written in these quantities.
///
/// Derivation: [docs: axisymmetric.md §3](sph-docs:axisymmetric.html#3-angular-moments-and-derivative-identities).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RingPair {
    /// `Wc`.
    pub w: f64,
    /// `(∂Wc/∂r_i, ∂Wc/∂z_i)`.
    pub grad_i: DVec2,
    /// `∂Wc/∂r_j = −(2/h²)(r_j − r_i I1/I0) Wc` (and `∂Wc/∂z_j = −∂Wc/∂z_i`).
    pub dw_drj: f64,
    /// `I1/I0 = ⟨cos θ⟩`.
    pub r1: f64,
    /// `1 − I1/I0`.
    pub s1: f64,
    /// `I2/I0`.
    pub q2: f64,
    /// `⟨sin²θ⟩ = (1 − I2/I0)/2`.
    pub sin2: f64,
    /// `−(2/h²) Wc`, the common factor of every first-derivative term.
    pub k: f64,
}

/// What the value and the gradients of a pair need, on every lane: `NORM_3D e^{−β}I0(β)/h³`,
/// `1/h²`, `1 − I1/I0` and `x = 1/β`.
#[derive(Clone, Copy)]
struct Lanes<S> {
    pre: S,
    inv_h2: S,
    s1: S,
    x: S,
}

/// The Bessel part of the pair at `β = 2 r_i r_j/h²` on every lane (docs page
/// `axisymmetric.md`, §2, "Cost"). No division in the polynomials; the two divisions `1/h`
/// and `x = 1/β = h²/(2 r_i r_j)` are independent, so the exponential (which needs only
/// `1/h²`) and the Bessel part start at once and run in parallel:
///
/// * near (`β < 32.25`): `β = 2 r_i r_j (1/h)²` and the near tables;
/// * far (`β ≥ 32.25`, the common case): `4096x` picks the piece and `1 − I1/I0 = x S`; `√x`
///   (the one square root) scales `G` to `e^{−β}I0 = G √x/√(2π)`, off the gradient's
///   critical path.
///
/// One lane takes one region; several take the far one on every lane and the near one
/// where any lane needs it, then pick per lane: each lane has the bits of the one-lane call.
#[inline(always)]
fn bessel_core<S: Real>(ri: S, rj: S, h: S) -> Lanes<S> {
    bessel_core_scaled(ri, rj, h, S::splat(1.0) / h)
}

/// [`bessel_core`] with `inv_h = 1/h` given (a pass with one smoothing length divides once).
#[inline(always)]
fn bessel_core_scaled<S: Real>(ri: S, rj: S, h: S, inv_h: S) -> Lanes<S> {
    let p2 = S::splat(2.0) * ri * rj;
    let inv_h2 = inv_h * inv_h;
    // 1/β (∞ on the axis); the region test reads it, so the common path has no other.
    let x = (h * h) / p2;
    let near = x.gt(S::splat(1.0 / ASYMPTOTIC_START));
    let any_near = near.any();
    let zero = S::splat(0.0);
    let (mut pre, mut s1) = (zero, zero);
    if S::WIDTH > 1 || !any_near {
        let [g, sv] = bessel::far(S::splat(FAR_Y) * x);
        s1 = x * sv;
        // NORM_3D e^{−β}I0/h³ = NORM_FAR G √x/h³.
        pre = ((S::splat(NORM_FAR) * inv_h) * inv_h2) * (x.sqrt() * g);
    }
    if any_near {
        let [e, s1_near] = bessel::near(p2 * inv_h2);
        s1 = near.select(s1_near, s1);
        pre = near.select(S::splat(NORM_3D) * inv_h2 * inv_h * e, pre);
    }
    Lanes { pre, inv_h2, s1, x }
}

/// `I1/I0`, `⟨sin²θ⟩`, `I2/I0` on every lane from the core and `β = 2 r_i r_j/h²`: far from
/// the axis `R1 = 1 − S1`, `⟨sin²θ⟩ = R1 x`; near it `⟨sin²θ⟩ = R1/β` for β ≥ 1 and the
/// Taylor series below (where `I1/I0 ≈ β/2` must keep its relative accuracy); `I2/I0 = 1 −
/// 2⟨sin²θ⟩` but in the series. A region's arithmetic runs only when a lane is in it.
#[inline(always)]
fn bessel_ratios<S: Real>(c: &Lanes<S>, beta: impl Fn() -> S) -> (S, S, S) {
    let one = S::splat(1.0);
    let mut r1 = one - c.s1;
    let near = c.x.gt(S::splat(1.0 / ASYMPTOTIC_START));
    let mut sin2 = r1 * c.x;
    let mut q2;
    if near.any() {
        let beta = beta();
        sin2 = near.select(r1 / beta, sin2);
        q2 = one - S::splat(2.0) * sin2;
        let series = near.and(beta.lt(S::splat(SERIES_END)));
        if series.any() {
            let (r1s, q2s) = bessel::series_ratios(beta);
            r1 = series.select(r1s, r1);
            sin2 = series.select(S::splat(0.5) - S::splat(0.5) * q2s, sin2);
            q2 = series.select(q2s, q2);
        }
    } else {
        q2 = one - S::splat(2.0) * sin2;
    }
    (r1, sin2, q2)
}

/// [`RingPair`] on every lane of `S`: the pair as a lane pass sees it (`x_i`, the lanes'
/// `x_ij`, `r2`, `h`; `r_j = r_i − x_ij.x`), each lane with the bits of
/// [`RingPair::from_neighbour`] (docs page `axisymmetric.md`, §1 and §3).
///
/// Derivation: [docs: axisymmetric.md §3](sph-docs:axisymmetric.html#3-angular-moments-and-derivative-identities).
#[derive(Clone, Copy, Debug)]
pub struct RingLanes<S> {
    /// `r_i`, `r_j`, `dr = r_i − r_j`, `dz = z_i − z_j`.
    pub ri: S,
    /// `r_j`.
    pub rj: S,
    /// `r_i − r_j`.
    pub dr: S,
    /// `z_i − z_j`.
    pub dz: S,
    /// `Wc`.
    pub w: S,
    /// `(∂Wc/∂r_i, ∂Wc/∂z_i)`.
    pub grad_i: [S; 2],
    /// `∂Wc/∂r_j`.
    pub dw_drj: S,
    /// `I1/I0`.
    pub r1: S,
    /// `1 − I1/I0`.
    pub s1: S,
    /// `I2/I0`.
    pub q2: S,
    /// `⟨sin²θ⟩`.
    pub sin2: S,
    /// `−(2/h²) Wc`.
    pub k: S,
}

impl<S: Real> RingLanes<S> {
    /// The pairs from the lanes of a pass (see the type's docs).
    #[inline(always)]
    pub fn from_neighbours(xi: DVec2, x_ij: &[S; 3], r2: S, h: S) -> Self {
        let ri = S::splat(xi.x);
        Self::from_parts(ri, ri - x_ij[0], x_ij[0], x_ij[1], r2, h)
    }

    /// The same pairs seen from `j`: the radii and the separation swapped, `∇_j Wc` as the
    /// first gradient and `∂Wc/∂r_i` as the other; `Wc`, `k` and the Bessel ratios (functions
    /// of `β = 2 r_i r_j/h²`) are the pair's own. What a two-sided term gives `j` without a
    /// second evaluation.
    #[inline(always)]
    pub fn swapped(&self) -> Self {
        Self {
            ri: self.rj,
            rj: self.ri,
            dr: -self.dr,
            dz: -self.dz,
            grad_i: [self.dw_drj, -self.grad_i[1]],
            dw_drj: self.grad_i[0],
            ..*self
        }
    }

    #[inline(always)]
    fn from_parts(ri: S, rj: S, dr: S, dz: S, d2: S, h: S) -> Self {
        let c = bessel_core(ri, rj, h);
        let (r1, sin2, q2) = bessel_ratios(&c, || S::splat(2.0) * ri * rj * c.inv_h2);
        let (w, k) = value_and_k(c.pre, c.inv_h2, d2);
        Self {
            ri,
            rj,
            dr,
            dz,
            w,
            grad_i: [k * (dr + rj * c.s1), k * dz],
            dw_drj: k * (ri * c.s1 - dr),
            r1,
            s1: c.s1,
            q2,
            sin2,
            k,
        }
    }
}

/// `Wc` and `k = −(2/h²) Wc` from the core's `pre`, `1/h²` and `d²`: the one exponential.
#[inline(always)]
fn value_and_k<S: Real>(pre: S, inv_h2: S, d2: S) -> (S, S) {
    let e = exp_neg(d2 * inv_h2);
    // The factors are formed before the exponential arrives: one multiply after it each.
    (pre * e, (S::splat(-2.0) * inv_h2 * pre) * e)
}

impl RingPair {
    /// Evaluates the pair at radii `ri, rj ≥ 0`, axial separation `dz = z_i − z_j`, smoothing
    /// length `h > 0`: one `exp`, one piecewise polynomial evaluation (two lanes), two
    /// divisions and one `sqrt` (near the axis, β < 32: one division, and below β = 1 the
    /// series of `I1/I0` and `I2/I0` with a second one).
    #[inline(always)]
    pub fn new(ri: f64, rj: f64, dz: f64, h: f64) -> Self {
        let dr = ri - rj;
        Self::from_parts(ri, rj, dr, dz, dr * dr + dz * dz, h)
    }

    /// The pair as the solver's pair loop sees it: `x_i`, `x_ij = x_i − x_j`, `r2 = |x_ij|²`
    /// and `h` (so `r_j = r_i − x_ij.x`): the same arithmetic as [`RingKernel`]'s
    /// `pair_gradient`, which lets the compiler share the two when a pair term needs both.
    #[inline(always)]
    pub fn from_neighbour(xi: DVec2, x_ij: DVec2, r2: f64, h: f64) -> Self {
        Self::from_parts(xi.x, xi.x - x_ij.x, x_ij.x, x_ij.y, r2, h)
    }

    #[inline(always)]
    fn from_parts(ri: f64, rj: f64, dr: f64, dz: f64, d2: f64, h: f64) -> Self {
        RingLanes::<f64>::from_parts(ri, rj, dr, dz, d2, h).into()
    }

    /// The pair as one lane of [`RingLanes`], for the formulas written over lanes.
    #[inline(always)]
    pub fn lanes(&self, ri: f64, rj: f64, dz: f64) -> RingLanes<f64> {
        let (w, k, r1, s1, q2, sin2) = (self.w, self.k, self.r1, self.s1, self.q2, self.sin2);
        RingLanes {
            ri,
            rj,
            dr: ri - rj,
            dz,
            w,
            grad_i: [self.grad_i.x, self.grad_i.y],
            dw_drj: self.dw_drj,
            r1,
            s1,
            q2,
            sin2,
            k,
        }
    }

    /// [`RingPair::new`] with its input checked: radii finite and `≥ 0`, `h` finite and `> 0`,
    /// `dz` finite. The error names the field and the value.
    pub fn checked(ri: f64, rj: f64, dz: f64, h: f64) -> Result<Self> {
        radius(0, ri)?;
        radius(1, rj)?;
        positive("h", h)?;
        if !dz.is_finite() {
            return Err(AxisymError::InvalidParameter { field: "dz", value: dz, reason: "must be finite" });
        }
        Ok(Self::new(ri, rj, dz, h))
    }
}

/// The ring gradient `[rr, rz, zr, zz, tt]` as the core's velocity-gradient block and hoop
/// entry, zero where the volume is (the padding lanes). No closure over lanes: it would not
/// get the pass's target features.
#[inline(always)]
fn masked_gradient<S: Real>(g: [S; 5], vol: S) -> ([[S; 3]; 3], S) {
    let (z, valid) = (S::splat(0.0), vol.ne(S::splat(0.0)));
    let [rr, rz, zr, zz, tt] = g;
    let (rr, rz, zr, zz, tt) =
        (valid.select(rr, z), valid.select(rz, z), valid.select(zr, z), valid.select(zz, z), valid.select(tt, z));
    ([[rr, rz, z], [zr, zz, z], [z, z, z]], tt)
}

impl From<RingLanes<f64>> for RingPair {
    #[inline(always)]
    fn from(p: RingLanes<f64>) -> Self {
        let RingLanes { w, grad_i, dw_drj, r1, s1, q2, sin2, k, .. } = p;
        RingPair { w, grad_i: DVec2::new(grad_i[0], grad_i[1]), dw_drj, r1, s1, q2, sin2, k }
    }
}

/// `Wc(r_i, r_j, d², h)` alone (the density pass; seed §3.1 corrected, docs page
/// `axisymmetric.md`, §1): one `exp` and `e^{−β}I0`.
///
/// Derivation: [docs: axisymmetric.md §1](sph-docs:axisymmetric.html#1-the-ring-kernel-from-the-3d-gaussian).
#[inline(always)]
pub fn ring_value(ri: f64, rj: f64, d2: f64, h: f64) -> f64 {
    let c = bessel_core::<f64>(ri, rj, h);
    value_and_k(c.pre, c.inv_h2, d2).0
}

/// `(∂Wc/∂r_i, ∂Wc/∂z_i)` alone (seed eqs. 154–155; docs page `axisymmetric.md`, §3).
///
/// Derivation: [docs: axisymmetric.md §3](sph-docs:axisymmetric.html#3-angular-moments-and-derivative-identities).
#[inline(always)]
pub fn ring_gradient(ri: f64, rj: f64, dz: f64, h: f64) -> DVec2 {
    let dr = ri - rj;
    let [g, _] = gradients::<f64>(ri, rj, dr, dz, dr * dr + dz * dz, (h, 1.0 / h));
    DVec2::new(g[0], g[1])
}

/// `[∇_i Wc, ∇_j Wc]` on every lane from `r_i`, `r_j`, `x_ij = (dr, dz)`, `d²` and `h`:
/// `∂Wc/∂r_i = k (dr + r_j (1 − I1/I0))`, `∂Wc/∂r_j = k (r_i (1 − I1/I0) − dr)`,
/// `∂Wc/∂z_i = −∂Wc/∂z_j = k dz` with `k = −(2/h²) Wc` (seed eqs. 154–155).
#[inline(always)]
fn gradients<S: Real>(ri: S, rj: S, dr: S, dz: S, d2: S, (h, inv_h): (S, S)) -> [[S; 3]; 2] {
    let c = bessel_core_scaled(ri, rj, h, inv_h);
    let (_, k) = value_and_k(c.pre, c.inv_h2, d2);
    let (gz, zero) = (k * dz, S::splat(0.0));
    [[k * (dr + rj * c.s1), gz, zero], [k * (ri * c.s1 - dr), -gz, zero]]
}

impl RingKernel {
    /// `Wc` and `∇_i Wc` of one pair from one evaluation, with the arguments of
    /// [`PairKernel::pair_value_at`] (docs page `axisymmetric.md`, §2, "Cost").
    #[inline(always)]
    pub fn value_gradient(xi: DVec2, x_ij: DVec2, r2: f64, h: f64) -> (f64, DVec2) {
        let rj = xi.x - x_ij.x;
        let c = bessel_core::<f64>(xi.x, rj, h);
        let (w, k) = value_and_k(c.pre, c.inv_h2, r2);
        (w, DVec2::new(k * (x_ij.x + rj * c.s1), k * x_ij.y))
    }
}

impl PairKernel<DVec2> for RingKernel {
    const CUTOFF: f64 = KAPPA;
    /// Four pairs at once in the passes (the Bessel tables per lane; docs page
    /// `axisymmetric.md`, §2).
    #[inline(always)]
    fn pair_value<S: Real>(xi: DVec2, x_ij: &[S; 3], r2: S, h: S) -> S {
        let ri = S::splat(xi.x);
        let c = bessel_core(ri, ri - x_ij[0], h);
        value_and_k(c.pre, c.inv_h2, r2).0
    }
    #[inline(always)]
    fn pair_gradient<S: Real>(xi: DVec2, x_ij: &[S; 3], r2: S, h: S) -> [S; 3] {
        Self::pair_gradients(xi, x_ij, r2, h)[0]
    }
    /// `[∇_i Wc, ∇_j Wc]` from one evaluation: `∂Wc/∂r_j ≠ −∂Wc/∂r_i` (seed eqs. 154–155).
    #[inline(always)]
    fn pair_gradients<S: Real>(xi: DVec2, x_ij: &[S; 3], r2: S, h: S) -> [[S; 3]; 2] {
        let ri = S::splat(xi.x);
        gradients(ri, ri - x_ij[0], x_ij[0], x_ij[1], r2, (h, S::splat(1.0) / h))
    }
    /// [`PairKernel::pair_gradients`] with `1/h` from the scale: one division less a chunk,
    /// the same bits.
    #[inline(always)]
    fn pair_gradients_uniform<S: Real>(xi: DVec2, x_ij: &[S; 3], r2: S, scale: &UniformScale) -> [[S; 3]; 2] {
        let ri = S::splat(xi.x);
        gradients(ri, ri - x_ij[0], x_ij[0], x_ij[1], r2, (S::splat(scale.h), S::splat(scale.inv_h)))
    }
    const OUT_OF_PLANE: bool = true;
    /// The ring average of the 3D difference-form gradient (seed eqs. 182–185 corrected,
    /// [`crate::strain::gradient_pair`]), in lanes: `[[∂U^r/∂r, ∂U^r/∂z], [∂U^z/∂r,
    /// ∂U^z/∂z]]` and the hoop entry `U^r/r`. The volume `vol` is 0 on padding lanes, and so
    /// is every entry there.
    #[inline(always)]
    fn velocity_gradient_pair<S: Real>(
        xi: DVec2,
        (x_ij, r2, h): (&[S; 3], S, S),
        (_, vol): (&[S; 3], S),
        (vi, vj): (&[S; 3], &[S; 3]),
    ) -> ([[S; 3]; 3], S) {
        let p = RingLanes::from_neighbours(xi, x_ij, r2, h);
        masked_gradient(crate::strain::gradient_pair_real(&p, [vi[0], vi[1]], [vj[0], vj[1]], vol), vol)
    }
    const VELOCITY_GRADIENT_BOTH: bool = true;
    /// Both sides from one evaluation of the ring pair: `j`'s share is the same ring sum on
    /// the pair seen from `j` ([`RingLanes::swapped`]).
    #[inline(always)]
    fn velocity_gradient_pair_both<S: Real>(
        xi: DVec2,
        (x_ij, r2, h): (&[S; 3], S, S),
        (_, vol_i, vol_j): (&[S; 3], S, S),
        (vi, vj): (&[S; 3], &[S; 3]),
    ) -> [([[S; 3]; 3], S); 2] {
        let p = RingLanes::from_neighbours(xi, x_ij, r2, h);
        let (vi, vj) = ([vi[0], vi[1]], [vj[0], vj[1]]);
        let gi = crate::strain::gradient_pair_real(&p, vi, vj, vol_j);
        let gj = crate::strain::gradient_pair_real(&p.swapped(), vj, vi, vol_i);
        [masked_gradient(gi, vol_j), masked_gradient(gj, vol_i)]
    }
    /// A neighbour at the same radius, displaced axially by `r`.
    #[inline(always)]
    fn reference_value(xi: DVec2, r: f64, h: f64) -> f64 {
        ring_value(xi.x, xi.x, r * r, h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_gradient_and_pair_agree() {
        for (ri, rj, dz, h) in [(0.0, 0.3, 0.1, 0.2), (1.0, 1.1, -0.2, 0.15), (50.0, 50.2, 0.3, 0.1)] {
            let p = RingPair::new(ri, rj, dz, h);
            let d2 = (ri - rj) * (ri - rj) + dz * dz;
            assert!((ring_value(ri, rj, d2, h) / p.w - 1.0).abs() < 1e-15);
            let g = ring_gradient(ri, rj, dz, h);
            assert!((g - p.grad_i).length() <= 1e-15 * p.grad_i.length());
        }
    }

    #[test]
    fn on_axis_the_kernel_is_the_3d_gaussian() {
        let (rj, dz, h) = (0.37, -0.21, 0.3);
        let p = RingPair::new(0.0, rj, dz, h);
        let d2 = rj * rj + dz * dz;
        let w3 = NORM_3D / (h * h * h) * (-d2 / (h * h)).exp();
        assert!((p.w / w3 - 1.0).abs() < 1e-15);
        assert_eq!(p.grad_i.x, 0.0);
        assert_eq!((p.r1, p.q2, p.s1, p.sin2), (0.0, 0.0, 1.0, 0.5));
    }
}

#[cfg(test)]
mod uniform_tests {
    use super::*;

    #[test]
    fn the_uniform_gradients_are_the_gradients() {
        let h = 1.2 / 256.0;
        let scale = <RingKernel as PairKernel<DVec2>>::uniform_scale(h);
        for k in 0..1000 {
            let xi = DVec2::new(0.001 * k as f64, 0.3);
            let x_ij = [0.002 * ((k % 7) as f64 - 3.0), 0.001 * ((k % 5) as f64 - 2.0), 0.0];
            let r2 = x_ij[0] * x_ij[0] + x_ij[1] * x_ij[1];
            let a = RingKernel::pair_gradients::<f64>(xi, &x_ij, r2, h);
            let b = RingKernel::pair_gradients_uniform::<f64>(xi, &x_ij, r2, &scale);
            assert_eq!(a, b, "{k}");
        }
    }
}
