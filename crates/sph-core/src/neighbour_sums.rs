//! The sums over neighbours that the shifting pass and the renormalised pre-passes read, in
//! one lane pass (four neighbours at a time, [`gather_lanes`]): the concentration gradient
//! of particle shifting with its anti-clustering term, the renormalisation matrix, and the
//! raw (not yet renormalised) gradients of the velocity and the density. A scene asks for
//! the sums it reads; each one it does not ask for costs a branch a chunk.
//!
//! Derivations: docs `shifting.md` (the concentration gradient) and `gradients.md` §4–5 (the
//! renormalised gradients: `Bᵀ Σ_j V_j (f_j − f_i) ∇_i W_ij` and `[Σ_j V_j (v_j − v_i) ⊗
//! ∇_i W_ij] B` with `B = [Σ_j V_j (x_j − x_i) ⊗ ∇_i W_ij]⁻¹`).

use crate::cpu::Simd;
use crate::gather::{LanePair, NeighbourLanes, Neighbourhood, gather_lanes};
use crate::kernel::{PairKernel, UniformScale};
use crate::lanes::{F64x4, LANES, Lane, LaneVector, powi};
use crate::neighbour::CellGrid;
use crate::pairs_once::{LanePairBoth, LaneSums, PairsOnceScratch, pairs_once};
use crate::particles::Particles;
use crate::shifting::ParticleShifting;
use crate::vector::{Matrix, Vector};

/// Which sums a pass wants.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Wanted<'a, V> {
    /// The shifting concentration gradient `Σ_j [1 + R (W_ij/W(Δx))^n] ∇_i W_ij V_j`.
    pub concentration: Option<ParticleShifting>,
    /// The matrix `Σ_j V_j (x_j − x_i) ⊗ ∇_i W_ij`, whose inverse is `B_i`.
    pub matrix: bool,
    /// `Σ_j V_j (v_j − v_i) ⊗ ∇_i W_ij` of this velocity field.
    pub velocity: Option<&'a [V]>,
    /// `Σ_j V_j (ρ_j − ρ_i) ∇_i W_ij`.
    pub density: bool,
    /// `Σ_j V_j (P_j − P_i) ∇_i W_ij`.
    pub pressure: bool,
}

/// The sums of one target (zero where not wanted).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sums<V: Vector> {
    pub grad_c: V,
    pub l: V::Matrix,
    pub grad_v: V::Matrix,
    /// The out-of-plane entry of the velocity gradient ([`PairKernel::OUT_OF_PLANE`]).
    pub out_of_plane_v: f64,
    pub grad_rho: V,
    pub grad_p: V,
}

impl<V: Vector> Sums<V> {
    fn zero() -> Self {
        Self {
            grad_c: V::zero(),
            l: V::Matrix::zero(),
            grad_v: V::Matrix::zero(),
            out_of_plane_v: 0.0,
            grad_rho: V::zero(),
            grad_p: V::zero(),
        }
    }

    /// `B_i`: the inverse of the matrix sum, or the identity where it is singular (an
    /// isolated particle), which falls back to the difference form.
    pub fn renormalisation(&self) -> V::Matrix {
        self.l.try_inverse().unwrap_or_else(V::Matrix::identity)
    }

    /// The renormalised velocity gradient `[Σ_j V_j (v_j − v_i) ⊗ ∇_i W_ij] B` (the sum of
    /// `(v_j − v_i) ⊗ Bᵀ V_j ∇_i W_ij`, with `B` applied once).
    pub fn velocity_gradient(&self, b: &V::Matrix) -> V::Matrix {
        V::Matrix::from_fn(|r, c| (0..V::DIM).map(|m| self.grad_v.get(r, m) * b.get(m, c)).sum())
    }

    /// The renormalised density gradient `Bᵀ Σ_j V_j (ρ_j − ρ_i) ∇_i W_ij`.
    pub fn density_gradient(&self, b: &V::Matrix) -> V {
        b.transpose().mul_vec(self.grad_rho)
    }

    /// The renormalised pressure gradient `Bᵀ Σ_j V_j (P_j − P_i) ∇_i W_ij`.
    pub fn pressure_gradient(&self, b: &V::Matrix) -> V {
        b.transpose().mul_vec(self.grad_p)
    }
}

/// Caller-owned scratch: the sums of every target and the volumes `m/ρ`.
#[derive(Clone, Debug, Default)]
pub(crate) struct SumsScratch<V: Vector> {
    pub sums: Vec<Sums<V>>,
    volume: Vec<f64>,
    /// The once-pass's sums by position, for the velocity gradient alone.
    once: PairsOnceScratch<Sums<V>>,
}

impl<V: Vector> Default for Sums<V> {
    fn default() -> Self {
        Self::zero()
    }
}

/// The wanted sums of targets `0..targets` into `scratch.sums`, over the neighbours the cell
/// list `grid` (built over all of `p`) gives; `uniform_h` the one smoothing length of every
/// particle, if there is one.
pub(crate) fn neighbour_sums<V: Vector, K: PairKernel<V>>(
    grid: &CellGrid<V>,
    p: &Particles<V>,
    targets: usize,
    wanted: Wanted<'_, V>,
    (uniform_h, simd): (Option<f64>, Simd),
    scratch: &mut SumsScratch<V>,
) {
    let SumsScratch { sums, volume, once } = scratch;
    // The neighbours' volumes m/ρ once a particle (fluid and ghosts), not a division a pair:
    // the same quotients, so the same bits.
    volume.clear();
    volume.extend(p.m.iter().zip(&p.rho).map(|(m, rho)| m / rho));
    let nb = Neighbourhood { grid, x: &p.x, m: &p.m, rho: &p.rho, h: &p.h };
    sums.resize(targets.min(p.len()), Sums::zero());
    let pair = SumsPair::<V, K> {
        p,
        volume,
        wanted,
        uniform: uniform_h.map(|h| (h, K::uniform_scale(h))),
        _kernel: core::marker::PhantomData,
    };
    // The velocity gradient alone (a solid's material stage): each pair of fluid particles
    // once, j's share from the same evaluation (`PairKernel::velocity_gradient_pair_both`).
    let velocity_only = wanted.velocity.is_some()
        && wanted.concentration.is_none()
        && !wanted.matrix
        && !wanted.density
        && !wanted.pressure;
    if const { K::VELOCITY_GRADIENT_BOTH } && velocity_only && targets == p.n_fluid() {
        pairs_once(&nb, (K::CUTOFF, simd), once, &pair, &mut sums[..], |s| s);
        return;
    }
    let init = |i: usize| SumLanes::new(wanted.concentration.map_or(0.0, |s| pair.reference(&s, i, p.h[i])));
    gather_lanes(&nb, K::CUTOFF, simd, &mut sums[..], init, &pair, |a| a.sum::<V>());
}

/// `x^n` lane by lane by repeated squaring, the steps of the runtime library's `powi`
/// (`__powidf2`, which `f64::powi` calls for an exponent known only at run time), so the
/// same bits, inlined: the call was 3% of a Taylor–Green step (the anti-clustering power of
/// every shifting pair).
#[inline(always)]
fn powi_signed<S: F64x4>(x: S, n: i32) -> S {
    let r = powi(x, n.unsigned_abs() as usize);
    if n < 0 { S::splat(1.0) / r } else { r }
}

/// The sums in lanes (lane `l` sums the target's pairs `4c + l`), and the target's `W(Δx)`.
struct SumLanes {
    grad_c: LaneVector,
    l: [LaneVector; 3],
    grad_v: [LaneVector; 3],
    out_of_plane_v: Lane,
    grad_rho: LaneVector,
    grad_p: LaneVector,
    w_ref: f64,
}

impl SumLanes {
    #[inline(always)]
    fn new(w_ref: f64) -> Self {
        let z = [[0.0; LANES]; 3];
        Self { grad_c: z, l: [z; 3], grad_v: [z; 3], out_of_plane_v: [0.0; LANES], grad_rho: z, grad_p: z, w_ref }
    }

    /// The totals, `((l0 + l1) + (l2 + l3))` for every entry (as `RateLanes::sum`).
    #[inline(always)]
    fn sum<V: Vector>(&self) -> Sums<V> {
        let s = |x: &Lane| (x[0] + x[1]) + (x[2] + x[3]);
        Sums {
            grad_c: V::from_fn(|a| s(&self.grad_c[a])),
            l: V::Matrix::from_fn(|r, c| s(&self.l[r][c])),
            grad_v: V::Matrix::from_fn(|r, c| s(&self.grad_v[r][c])),
            out_of_plane_v: s(&self.out_of_plane_v),
            grad_rho: V::from_fn(|a| s(&self.grad_rho[a])),
            grad_p: V::from_fn(|a| s(&self.grad_p[a])),
        }
    }
}

/// `acc += x`, lane by lane.
#[inline(always)]
fn add_lanes<S: F64x4>(acc: &mut Lane, x: S) {
    *acc = (S::from_array(*acc) + x).to_array();
}

/// The pair of the pass, four neighbours at a time. Every lane does the operations of one
/// pair; the sums are four partial sums added at the end.
struct SumsPair<'a, V: Vector, K> {
    p: &'a Particles<V>,
    volume: &'a [f64],
    wanted: Wanted<'a, V>,
    /// The one smoothing length of every particle, and the kernel's factors of it.
    uniform: Option<(f64, UniformScale)>,
    _kernel: core::marker::PhantomData<K>,
}

impl<V: Vector, K: PairKernel<V>> SumsPair<'_, V, K> {
    /// `W(Δx)` of target `i` at smoothing length `h`.
    #[inline(always)]
    fn reference(&self, s: &ParticleShifting, i: usize, h: f64) -> f64 {
        K::reference_value(self.p.x[i], s.dx_over_h * h, h)
    }

    /// `∇_i W` of the lanes' pairs (with the one length's factors where every h is one).
    #[inline(always)]
    fn gradient<S: F64x4>(&self, i: usize, n: &NeighbourLanes<S>) -> [S; 3] {
        match &self.uniform {
            Some((_, scale)) => K::pair_gradient_uniform(self.p.x[i], &n.x_ij, n.r2, scale),
            None => K::pair_gradient(self.p.x[i], &n.x_ij, n.r2, n.h),
        }
    }
}

/// The target's velocity and the lanes' neighbours' velocities from `v`, component-wise (zero
/// past the dimension). A loop, not a closure over lanes: a closure would not get the pass's
/// target features.
#[inline(always)]
fn velocities<V: Vector, S: F64x4>(v: &[V], i: usize, n: &NeighbourLanes<S>) -> ([S; 3], [S; 3]) {
    let zero = S::splat(0.0);
    let (mut v_i, mut v_j) = ([zero; 3], [zero; 3]);
    for r in 0..V::DIM {
        v_i[r] = S::splat(v[i].get(r));
        v_j[r] = S::from_array(n.j.map(|j| v[j].get(r)));
    }
    (v_i, v_j)
}

impl<V: Vector, K: PairKernel<V>> LanePair<SumLanes> for SumsPair<'_, V, K> {
    #[inline(always)]
    fn pair<S: F64x4>(&self, i: usize, n: &NeighbourLanes<S>, acc: &mut SumLanes) {
        let p = self.p;
        let xi = p.x[i];
        let grad = self.gradient(i, n);
        // The padding lanes are the target itself at x_ij = 0: a radial kernel's ∇W is 0
        // there, a ring kernel's is not (the ring of i sees itself, and the real self pair is
        // already among the valid lanes). Their volume is masked to 0, so every sum below
        // gets zeros from them (the same bits on the valid lanes).
        let vj = n.mask.and(S::gather(self.volume, &n.j));
        let g: [S; 3] = core::array::from_fn(|a| grad[a] * vj);
        if let Some(s) = &self.wanted.concentration {
            // W(Δx) at target i's own length for every lane whose h_ij is h_i (all of them
            // with one smoothing length, where ½(h + h) = h exactly): the same arguments,
            // the same bits.
            let w_ref = if self.uniform.is_some() {
                S::splat(acc.w_ref)
            } else {
                let (hi, h) = (p.h[i], n.h.to_array());
                S::from_array(h.map(|h| if h == hi { acc.w_ref } else { self.reference(s, i, h) }))
            };
            let w = K::pair_value(xi, &n.x_ij, n.r2, n.h) / w_ref;
            let f = S::splat(1.0) + S::splat(s.r) * powi_signed(w, s.n);
            for a in 0..V::DIM {
                add_lanes(&mut acc.grad_c[a], g[a] * f);
            }
        }
        if self.wanted.matrix {
            for r in 0..V::DIM {
                let x = -n.x_ij[r];
                for c in 0..V::DIM {
                    add_lanes(&mut acc.l[r][c], x * g[c]);
                }
            }
        }
        if let Some(v) = self.wanted.velocity {
            let (v_i, v_j) = velocities(v, i, n);
            let (gv, hoop) = K::velocity_gradient_pair(xi, (&n.x_ij, n.r2, n.h), (&g, vj), (&v_i, &v_j));
            for r in 0..V::DIM {
                for c in 0..V::DIM {
                    add_lanes(&mut acc.grad_v[r][c], gv[r][c]);
                }
            }
            if K::OUT_OF_PLANE {
                add_lanes(&mut acc.out_of_plane_v, hoop);
            }
        }
        if self.wanted.density {
            let drho = S::gather(&p.rho, &n.j) - S::splat(p.rho[i]);
            for a in 0..V::DIM {
                add_lanes(&mut acc.grad_rho[a], g[a] * drho);
            }
        }
        if self.wanted.pressure {
            let dp = S::gather(&p.p, &n.j) - S::splat(p.p[i]);
            for a in 0..V::DIM {
                add_lanes(&mut acc.grad_p[a], g[a] * dp);
            }
        }
    }

    fn uniform_h(&self) -> Option<f64> {
        self.uniform.map(|(h, _)| h)
    }
}

impl Default for SumLanes {
    fn default() -> Self {
        Self::new(0.0)
    }
}

impl<V: Vector> LaneSums for SumLanesOf<V> {
    type Total = Sums<V>;
    #[inline(always)]
    fn add_to(&self, r: &mut Sums<V>) {
        let s = self.0.sum::<V>();
        r.grad_c += s.grad_c;
        r.l += s.l;
        r.grad_v += s.grad_v;
        r.out_of_plane_v += s.out_of_plane_v;
        r.grad_rho += s.grad_rho;
        r.grad_p += s.grad_p;
    }
    #[inline(always)]
    fn add_lane_to(&self, l: usize, r: &mut Sums<V>) {
        let s = &self.0;
        r.grad_v += V::Matrix::from_fn(|a, b| s.grad_v[a][b][l]);
        r.out_of_plane_v += s.out_of_plane_v[l];
    }
}

/// [`SumLanes`] with its dimension, the sums of the once-pass (velocity gradient alone).
#[derive(Default)]
struct SumLanesOf<V>(SumLanes, core::marker::PhantomData<V>);

impl<V: Vector, K: PairKernel<V>> LanePair<SumLanesOf<V>> for SumsPair<'_, V, K> {
    #[inline(always)]
    fn pair<S: F64x4>(&self, i: usize, n: &NeighbourLanes<S>, acc: &mut SumLanesOf<V>) {
        <Self as LanePair<SumLanes>>::pair(self, i, n, &mut acc.0);
    }
    fn uniform_h(&self) -> Option<f64> {
        self.uniform.map(|(h, _)| h)
    }
}

impl<V: Vector, K: PairKernel<V>> LanePairBoth<SumLanesOf<V>> for SumsPair<'_, V, K> {
    // A ring's pair with itself has a hoop entry; a radial kernel's is zero.
    const SELF_PAIR: bool = !K::ANTISYMMETRIC;
    /// The velocity gradient's two shares of the lanes' pairs (the only sum the once-pass
    /// runs for): padding lanes have both volumes 0.
    #[inline(always)]
    fn both<S: F64x4>(&self, i: usize, n: &NeighbourLanes<S>, acc_i: &mut SumLanesOf<V>, acc_j: &mut SumLanesOf<V>) {
        let Some(v) = self.wanted.velocity else { return };
        let grad = self.gradient(i, n);
        let vol_j = n.mask.and(S::gather(self.volume, &n.j));
        let vol_i = n.mask.and(S::splat(self.volume[i]));
        let (v_i, v_j) = velocities(v, i, n);
        let [(gi, hoop_i), (gj, hoop_j)] =
            K::velocity_gradient_pair_both(self.p.x[i], (&n.x_ij, n.r2, n.h), (&grad, vol_i, vol_j), (&v_i, &v_j));
        for r in 0..V::DIM {
            for c in 0..V::DIM {
                add_lanes(&mut acc_i.0.grad_v[r][c], gi[r][c]);
                add_lanes(&mut acc_j.0.grad_v[r][c], gj[r][c]);
            }
        }
        if K::OUT_OF_PLANE {
            add_lanes(&mut acc_i.0.out_of_plane_v, hoop_i);
            add_lanes(&mut acc_j.0.out_of_plane_v, hoop_j);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{SumsScratch, Wanted, neighbour_sums, powi_signed};
    use crate::cpu::Simd;
    use crate::lanes::{F64x4, Portable};
    use glam::DVec2;

    /// The lane pass (four neighbours at a time, four partial sums) gives the sums
    /// of the formula taken one pair at a time over every pair (no cell list), to round-off:
    /// 2D and 3D, one smoothing length and several (where W(Δx) is evaluated per lane), with
    /// the renormalisation matrix and the velocity and density gradients.
    #[test]
    fn packed_sums_match_the_pairwise_formula() {
        use crate::kernel::{CubicSpline, Kernel, PairKernel, QuinticSpline};
        use crate::lattice::random_cloud;
        use crate::shifting::ParticleShifting;
        use crate::vector::{Matrix, Vector};
        use glam::DVec3;

        fn check<V: Vector, K: Kernel>(varied_h: bool) {
            let (n, h0) = (700, 0.12);
            let seed = 11 + V::DIM as u64 + u64::from(varied_h);
            let (mut p, grid) = random_cloud::<V>(seed, n, (h0, if varied_h { 0.5 } else { 0.0 }), K::SUPPORT);
            for (k, q) in p.p.iter_mut().enumerate() {
                *q = 2.0 + (0.37 * k as f64).sin();
            }
            let mut s = ParticleShifting::new(2.0, 1.0 / 1.3).unwrap();
            s.n = 3;
            let mut scratch = SumsScratch::default();
            let wanted =
                Wanted { concentration: Some(s), matrix: true, velocity: Some(&p.v), density: true, pressure: true };
            neighbour_sums::<V, K>(&grid, &p, n, wanted, ((!varied_h).then_some(h0), Simd::Auto), &mut scratch);
            // The velocity gradient alone runs each pair once (a solid's pre-pass).
            let mut once = SumsScratch::default();
            let velocity =
                Wanted { concentration: None, matrix: false, velocity: Some(&p.v), density: false, pressure: false };
            neighbour_sums::<V, K>(&grid, &p, n, velocity, ((!varied_h).then_some(h0), Simd::Auto), &mut once);
            for i in 0..n {
                let (mut gc, mut l, mut gv, mut gr) = (V::zero(), V::Matrix::zero(), V::Matrix::zero(), V::zero());
                let mut gp = V::zero();
                let mut scale = 0.0;
                for j in 0..n {
                    let x_ij = p.x[i] - p.x[j];
                    let (r2, h) = (x_ij.norm2(), 0.5 * (p.h[i] + p.h[j]));
                    if r2 > (K::SUPPORT * h).powi(2) {
                        continue;
                    }
                    let w = <K as PairKernel<V>>::pair_value_at(p.x[i], x_ij, r2, h)
                        / <K as PairKernel<V>>::reference_value(p.x[i], s.dx_over_h * h, h);
                    let g = <K as PairKernel<V>>::pair_gradient_at(p.x[i], x_ij, r2, h) * (p.m[j] / p.rho[j]);
                    gc += g * (1.0 + s.r * w.powi(s.n));
                    l += (-x_ij).outer(g);
                    gv += (p.v[j] - p.v[i]).outer(g);
                    gr += g * (p.rho[j] - p.rho[i]);
                    gp += g * (p.p[j] - p.p[i]);
                    scale += g.norm() * (1.0 + s.r * w.powi(s.n) + x_ij.norm() + (p.v[j] - p.v[i]).norm())
                        + g.norm() * ((p.rho[j] - p.rho[i]).abs() + (p.p[j] - p.p[i]).abs());
                }
                let a = scratch.sums[i];
                let tol = 1e-13 * scale.max(1e-300);
                let close = |x: f64, y: f64, what: &str| {
                    assert!(
                        (x - y).abs() <= tol,
                        "{}D varied h {varied_h}, particle {i}, {what}: {x:e} vs {y:e}",
                        V::DIM
                    )
                };
                for r in 0..V::DIM {
                    close(a.grad_c.get(r), gc.get(r), "∇C");
                    close(a.grad_rho.get(r), gr.get(r), "∇ρ");
                    close(a.grad_p.get(r), gp.get(r), "∇P");
                    for c in 0..V::DIM {
                        close(a.l.get(r, c), l.get(r, c), "L");
                        close(a.grad_v.get(r, c), gv.get(r, c), "∇v");
                        close(once.sums[i].grad_v.get(r, c), gv.get(r, c), "∇v, each pair once");
                    }
                }
            }
        }
        for varied in [false, true] {
            check::<DVec2, QuinticSpline>(varied);
            check::<DVec3, CubicSpline>(varied);
        }
    }

    /// The shifting pass's inlined power is the library's `powi` bit for bit, for negative
    /// exponents as well (the anti-clustering exponent is a public field).
    #[test]
    fn inlined_powi_is_the_library_powi() {
        let mut x = 1.0e-3_f64;
        while x < 1.0e3 {
            for n in -9..=9 {
                let lanes = powi_signed(Portable::from_array([x, 1.0 / x, -x, 0.5 * x]), n).to_array();
                for (l, y) in [x, 1.0 / x, -x, 0.5 * x].into_iter().enumerate() {
                    assert_eq!(lanes[l].to_bits(), y.powi(n).to_bits(), "{y}^{n}");
                }
            }
            x *= 1.37;
        }
    }

    /// The renormalised gradients from the sums (`Bᵀ Σ…` and `[Σ…] B`) are those of the public
    /// one-estimate-a-pass functions of `gradient.rs`, which apply `Bᵀ` to every pair, to
    /// round-off.
    #[test]
    fn renormalised_gradients_from_the_sums_match_the_gradient_functions() {
        use crate::gather::Neighbourhood;
        use crate::gradient::{GradientKind, gradient, renormalisation, velocity_gradient};
        use crate::kernel::{Kernel, WendlandC2};
        use crate::lattice::random_cloud;
        use glam::DMat2;
        let (p, grid) = random_cloud::<DVec2>(5, 600, (0.05, 1.0), WendlandC2::SUPPORT);
        let n = p.len();
        let nb = Neighbourhood { grid: &grid, x: &p.x, m: &p.m, rho: &p.rho, h: &p.h };
        let mut b = vec![DMat2::ZERO; n];
        renormalisation::<DVec2, WendlandC2>(&nb, &mut b);
        let mut gv = vec![DMat2::ZERO; n];
        velocity_gradient::<DVec2, WendlandC2>(&nb, &p.v, GradientKind::Renormalised, &b, &mut gv);
        let mut gr = vec![DVec2::ZERO; n];
        gradient::<DVec2, WendlandC2>(&nb, &p.rho, GradientKind::Renormalised, &b, &mut gr);
        let mut scratch = SumsScratch::default();
        let wanted = Wanted { concentration: None, matrix: true, velocity: Some(&p.v), density: true, pressure: false };
        neighbour_sums::<DVec2, WendlandC2>(&grid, &p, n, wanted, (None, Simd::Auto), &mut scratch);
        for i in 0..n {
            let s = &scratch.sums[i];
            let bi = s.renormalisation();
            let (g, r) = (s.velocity_gradient(&bi), s.density_gradient(&bi));
            let scale_v = gv[i].abs().to_cols_array().iter().fold(1e-300f64, |m, x| m.max(*x));
            for (x, y) in g.to_cols_array().iter().zip(gv[i].to_cols_array()) {
                assert!((x - y).abs() <= 1e-12 * scale_v, "particle {i}: ∇v {g:?} vs {:?}", gv[i]);
            }
            let scale_r = gr[i].abs().max_element().max(1e-300);
            assert!((r - gr[i]).abs().max_element() <= 1e-12 * scale_r, "particle {i}: ∇ρ {r} vs {}", gr[i]);
            assert!(
                (bi - b[i])
                    .abs()
                    .to_cols_array()
                    .iter()
                    .all(|d| *d <= 1e-12 * b[i].abs().to_cols_array().iter().fold(0.0f64, |m, x| m.max(*x)))
            );
        }
    }
}
