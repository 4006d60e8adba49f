//! Smoothing kernels as zero-sized types behind one trait.
//!
//! A kernel is
//!
//! $$W(r, h) = \frac{\sigma_d}{h^d} f(q), \qquad q = \frac{r}{h},$$
//!
//! with $f$ a dimensionless shape of compact support $q \le$ `K::SUPPORT` and $\sigma_d$ the
//! normalisation that makes $\int W \thinspace dV = 1$ in $d$ dimensions (seed eqs. 16–17;
//! derivations on the docs page `kernels.md`). The gradient with respect to the first
//! particle is
//!
//! $$\nabla_i W_{ij} = \frac{\sigma_d}{h^{d+1}} f^\prime(q) \frac{\mathbf x_{ij}}{r}, \qquad
//! \mathbf x_{ij} = \mathbf x_i - \mathbf x_j$$
//!
//! (seed eqs. 74–88, with the seed's sign and prefactor corrected: see the errata page).
//! Maths renders with KaTeX on docs.rs and in `cargo xtask docs` (`katex-header.html`).

use crate::terms::simd::F64x4;
mod cubic_spline;
mod gaussian;
mod quintic_spline;
mod wendland;

pub use cubic_spline::CubicSpline;
pub use gaussian::TruncatedGaussian;
pub use quintic_spline::QuinticSpline;
pub use wendland::{WendlandC2, WendlandC4};

use crate::terms::lanes::{LANES, Lane, LaneVector};
use crate::vector::Vector;

/// A radially symmetric smoothing kernel.
///
/// Implementors are zero-sized: every method is an associated function, so a kernel choice
/// is resolved at compile time and costs nothing per pair.
///
/// Derivation: [docs: kernels.md](sph-docs:kernels.html).
pub trait Kernel: Copy + Default + Send + Sync + core::fmt::Debug + 'static {
    /// Human-readable name (used in reports).
    const NAME: &'static str;
    /// Support radius in units of h: `W = 0` for `q > SUPPORT`.
    const SUPPORT: f64;

    /// Dimensionless shape `f(q)` in `dim` dimensions (Wendland shapes differ in 1D).
    fn shape(q: f64, dim: usize) -> f64;
    /// Derivative `df/dq`.
    fn shape_derivative(q: f64, dim: usize) -> f64;
    /// Normalisation `σ_d` such that `∫ σ_d f(|x|) d^d x = 1`.
    fn normalisation(dim: usize) -> f64;

    /// Kernel value `W(r, h)` in the dimension of `V`.
    #[inline(always)]
    fn value<V: Vector>(r: f64, h: f64) -> f64 {
        let inv_h = 1.0 / h;
        Self::normalisation(V::DIM) * powi_by_squaring(inv_h, V::DIM) * Self::shape(r * inv_h, V::DIM)
    }

    /// Radial derivative `∂W/∂r`.
    #[inline(always)]
    fn dw_dr<V: Vector>(r: f64, h: f64) -> f64 {
        let inv_h = 1.0 / h;
        Self::normalisation(V::DIM) * powi_by_squaring(inv_h, V::DIM + 1) * Self::shape_derivative(r * inv_h, V::DIM)
    }

    /// $F(r) = \frac{1}{r} \frac{\partial W}{\partial r} = \sigma_d h^{-(d+2)} f^\prime(q)/q$, so that
    /// $\nabla_i W_{ij} = F \mathbf x_{ij}$. Finite at $r \to 0$ for every kernel here since
    /// $f^\prime(0) = 0$ (see
    /// [`Kernel::shape_derivative_over_q`]); the gradient is exactly zero at `r = 0`.
    #[inline(always)]
    fn gradient_factor<V: Vector>(r: f64, h: f64) -> f64 {
        let inv_h = 1.0 / h;
        Self::normalisation(V::DIM)
            * powi_by_squaring(inv_h, V::DIM + 2)
            * Self::shape_derivative_over_q(r * inv_h, V::DIM)
    }

    /// `f'(q)/q`, finite at `q = 0` where the gradient `x_ij f'(q)/q` vanishes with `x_ij`.
    /// Kernels whose `f'` carries a factor `q` (Wendland, Gaussian) override it to avoid a
    /// division per pair.
    #[inline(always)]
    fn shape_derivative_over_q(q: f64, dim: usize) -> f64 {
        if q > 0.0 { Self::shape_derivative(q, dim) / q } else { 0.0 }
    }

    /// [`Kernel::shape_derivative_over_q`] on four lanes ([`F64x4`]). The default runs it
    /// lane by lane; the kernels of the benchmarks override it with packed operations that
    /// give each lane the same bits.
    #[inline(always)]
    fn shape_derivative_over_q_simd<S: F64x4>(q: S, dim: usize) -> S {
        S::from_array(q.to_array().map(|q| Self::shape_derivative_over_q(q, dim)))
    }

    /// [`Kernel::shape`] on four lanes ([`F64x4`]), for the packed shifting pass. The default
    /// runs it lane by lane; the polynomial kernels override it with packed operations that
    /// give each lane the same bits (test `packed_shapes_are_the_scalar_ones`).
    #[inline(always)]
    fn shape_simd<S: F64x4>(q: S, dim: usize) -> S {
        S::from_array(q.to_array().map(|q| Self::shape(q, dim)))
    }

    /// Kernel gradient with respect to particle i: `∇_i W(|x_ij|, h)`, `x_ij = x_i − x_j`.
    #[inline(always)]
    fn gradient<V: Vector>(x_ij: V, h: f64) -> V {
        let r = x_ij.norm();
        x_ij * Self::gradient_factor::<V>(r, h)
    }

    /// Support radius `SUPPORT · h`.
    #[inline(always)]
    fn radius(h: f64) -> f64 {
        Self::SUPPORT * h
    }
}

/// `x^n` by binary exponentiation (square, and multiply in at each set bit, from the lowest):
/// the products, in the order, that `f64::powi` with a constant exponent compiles to (LLVM
/// expands a constant `powi` so, and compiler-rt's `__powidf2` computes the same products),
/// so the bits are the same. Written out because a loop over lanes calling `powi` is not
/// vectorised (the intrinsic is expanded lane by lane, after the vectoriser has run), while
/// these multiplications are (test `kernel::tests::powi_by_squaring_is_powi`).
#[inline(always)]
pub(crate) fn powi_by_squaring(mut x: f64, mut n: usize) -> f64 {
    let mut r = 1.0;
    loop {
        if n & 1 == 1 {
            r *= x;
        }
        n >>= 1;
        if n == 0 {
            return r;
        }
        x *= x;
    }
}

/// A kernel as the pair loops see it: a weight and a gradient for the pair `(i, j)`.
///
/// Every radial [`Kernel`] is a `PairKernel` through the blanket impl below (`W(|x_ij|, h)`
/// and `F(r) x_ij`). Geometries whose kernel is not a function of `|x_ij|` alone — the
/// axisymmetric ring kernel, which depends on both radii — implement it directly, and then
/// reuse the solver, the cell list and the integrators unchanged.
///
/// Derivation: [docs: kernels.md, The kernel gradient](sph-docs:kernels.html#the-kernel-gradient).
pub trait PairKernel<V: Vector>: Copy + Default + Send + Sync + core::fmt::Debug + 'static {
    /// Cut-off radius in units of h: pairs with `|x_ij| > CUTOFF · h` do not interact.
    const CUTOFF: f64;
    /// True when `∇_j W_ji = −∇_i W_ij` for every pair (a radial kernel): then a pair's two
    /// sides share one gradient, and the solver may visit each fluid pair once
    /// ([`crate::pairs_once`]).
    const ANTISYMMETRIC: bool = false;
    /// Weight `W_ij` of neighbour `j` seen from `i` at `x_i`, with `x_ij = x_i − x_j`.
    fn pair_value(xi: V, x_ij: V, r2: f64, h: f64) -> f64;
    /// Gradient `∇_i W_ij` with respect to the position of `i`.
    fn pair_gradient(xi: V, x_ij: V, r2: f64, h: f64) -> V;
    /// [`PairKernel::pair_gradient`] for [`LANES`] pairs, component-wise (see
    /// [`crate::terms::lanes`]). The default calls it lane by lane; the radial kernels
    /// evaluate `F(r)` over the lanes in one loop the compiler vectorises (same bits).
    #[inline(always)]
    fn pair_gradient_lanes(xi: V, x_ij: &LaneVector, r2: &Lane, h: &Lane) -> LaneVector {
        let mut g = [[0.0; LANES]; 3];
        for l in 0..LANES {
            let mut x = V::zero();
            for a in 0..V::DIM {
                x.set(a, x_ij[a][l]);
            }
            let gl = Self::pair_gradient(xi, x, r2[l], h[l]);
            for a in 0..V::DIM {
                g[a][l] = gl.get(a);
            }
        }
        g
    }
    /// [`PairKernel::pair_gradient_lanes`] on [`F64x4`] lanes (the form the pair pass
    /// calls). The default goes through the array lanes; the radial kernels use packed
    /// operations (same bits).
    ///
    /// Derivation: [docs: kernels.md, The kernel gradient](sph-docs:kernels.html#the-kernel-gradient).
    #[inline(always)]
    fn pair_gradient_simd<S: F64x4>(xi: V, x_ij: &[S; 3], r2: S, h: S) -> [S; 3] {
        let x = [x_ij[0].to_array(), x_ij[1].to_array(), x_ij[2].to_array()];
        let g = Self::pair_gradient_lanes(xi, &x, &r2.to_array(), &h.to_array());
        [S::from_array(g[0]), S::from_array(g[1]), S::from_array(g[2])]
    }
    /// The factors of the gradient that depend on the smoothing length alone, for a pass
    /// in which every pair has the same `h` ([`PairKernel::pair_gradient_simd_uniform`]
    /// reads them instead of computing them for every chunk). The default keeps `h` only.
    ///
    /// Explained in [docs: benchmarks.md, One smoothing length](sph-docs:benchmarks.html#one-smoothing-length).
    #[inline]
    fn uniform_scale(h: f64) -> UniformScale {
        UniformScale { h, inv_h: 1.0 / h, factor: 1.0 }
    }
    /// [`PairKernel::pair_gradient_simd`] with every lane's smoothing length `scale.h`, from
    /// [`PairKernel::uniform_scale`]: the same bits. The radial kernels skip the division
    /// and the power of `1/h` that each chunk computed (the default calls
    /// `pair_gradient_simd`).
    ///
    /// Explained in [docs: benchmarks.md, One smoothing length](sph-docs:benchmarks.html#one-smoothing-length).
    #[inline(always)]
    fn pair_gradient_simd_uniform<S: F64x4>(xi: V, x_ij: &[S; 3], r2: S, scale: &UniformScale) -> [S; 3] {
        Self::pair_gradient_simd(xi, x_ij, r2, S::splat(scale.h))
    }
    /// Weight at separation `r` in the bulk around `x_i` (the `W(Δx)` of the shifting
    /// anti-clustering term).
    fn reference_value(xi: V, r: f64, h: f64) -> f64;
    /// [`PairKernel::pair_value`] on [`F64x4`] lanes, for the packed shifting pass. The
    /// default calls it lane by lane; the radial kernels use packed operations (same bits,
    /// test `packed_pair_values_are_the_scalar_ones`).
    ///
    /// Derivation: [docs: shifting.md](sph-docs:shifting.html).
    #[inline(always)]
    fn pair_value_simd<S: F64x4>(xi: V, x_ij: &[S; 3], r2: S, h: S) -> S {
        let (x, r2, h) = ([x_ij[0].to_array(), x_ij[1].to_array(), x_ij[2].to_array()], r2.to_array(), h.to_array());
        S::from_array(core::array::from_fn(|l| {
            let mut d = V::zero();
            for a in 0..V::DIM {
                d.set(a, x[a][l]);
            }
            Self::pair_value(xi, d, r2[l], h[l])
        }))
    }
}

impl<V: Vector, K: Kernel> PairKernel<V> for K {
    const CUTOFF: f64 = K::SUPPORT;
    const ANTISYMMETRIC: bool = true;
    #[inline(always)]
    fn pair_value(_xi: V, _x_ij: V, r2: f64, h: f64) -> f64 {
        K::value::<V>(r2.sqrt(), h)
    }
    #[inline(always)]
    fn pair_gradient(_xi: V, x_ij: V, r2: f64, h: f64) -> V {
        x_ij * K::gradient_factor::<V>(r2.sqrt(), h)
    }
    #[inline(always)]
    fn pair_gradient_lanes(_xi: V, x_ij: &LaneVector, r2: &Lane, h: &Lane) -> LaneVector {
        let f: Lane = core::array::from_fn(|l| K::gradient_factor::<V>(r2[l].sqrt(), h[l]));
        let mut g = [[0.0; LANES]; 3];
        for a in 0..V::DIM {
            for l in 0..LANES {
                g[a][l] = x_ij[a][l] * f[l];
            }
        }
        g
    }
    #[inline(always)]
    fn pair_gradient_simd<S: F64x4>(_xi: V, x_ij: &[S; 3], r2: S, h: S) -> [S; 3] {
        let (inv_h, factor) = radial_scale::<V, K, S>(h);
        radial_gradient::<V, K, S>(x_ij, r2, inv_h, factor)
    }
    #[inline]
    fn uniform_scale(h: f64) -> UniformScale {
        // The lanes' own arithmetic on one value, so the factors have the bits each chunk
        // computed.
        let (inv_h, factor) =
            radial_scale::<V, K, crate::terms::simd::Portable>(crate::terms::simd::Portable::splat(h));
        UniformScale { h, inv_h: inv_h.to_array()[0], factor: factor.to_array()[0] }
    }
    #[inline(always)]
    fn pair_gradient_simd_uniform<S: F64x4>(_xi: V, x_ij: &[S; 3], r2: S, scale: &UniformScale) -> [S; 3] {
        radial_gradient::<V, K, S>(x_ij, r2, S::splat(scale.inv_h), S::splat(scale.factor))
    }
    #[inline(always)]
    fn reference_value(_xi: V, r: f64, h: f64) -> f64 {
        K::value::<V>(r, h)
    }
    #[inline(always)]
    fn pair_value_simd<S: F64x4>(_xi: V, _x_ij: &[S; 3], r2: S, h: S) -> S {
        // `Kernel::value`'s operations in its order: σ_d h^-d f(r/h).
        let inv_h = S::splat(1.0) / h;
        S::splat(K::normalisation(V::DIM)) * powi_lanes(inv_h, V::DIM) * K::shape_simd(r2.sqrt() * inv_h, V::DIM)
    }
}

/// `1/h` and `σ_d h^-(d+2)` of a radial kernel on four lanes: the factors of `gradient_factor`
/// that depend on `h` alone.
#[inline(always)]
fn radial_scale<V: Vector, K: Kernel, S: F64x4>(h: S) -> (S, S) {
    let inv_h = S::splat(1.0) / h;
    (inv_h, S::splat(K::normalisation(V::DIM)) * powi_lanes(inv_h, V::DIM + 2))
}

/// [`powi_by_squaring`] lane by lane: the same multiplications, so each lane has its bits.
#[inline(always)]
pub(crate) fn powi_lanes<S: F64x4>(mut x: S, mut n: usize) -> S {
    let mut r = S::splat(1.0);
    loop {
        if n & 1 == 1 {
            r = r * x;
        }
        n >>= 1;
        if n == 0 {
            return r;
        }
        x = x * x;
    }
}

/// `gradient_factor` on four lanes, `σ_d h^-(d+2) · f'(q)/q` (the same operations in the same
/// order), times `x_ij`; `factor = σ_d h^-(d+2)` from [`radial_scale`].
#[inline(always)]
fn radial_gradient<V: Vector, K: Kernel, S: F64x4>(x_ij: &[S; 3], r2: S, inv_h: S, factor: S) -> [S; 3] {
    let f = factor * K::shape_derivative_over_q_simd(r2.sqrt() * inv_h, V::DIM);
    let mut g = [S::splat(0.0); 3];
    for a in 0..V::DIM {
        g[a] = x_ij[a] * f;
    }
    g
}

/// The factors of a kernel gradient that depend on the smoothing length alone
/// ([`PairKernel::uniform_scale`]): a pass over particles that all have one `h` computes
/// them once.
///
/// Explained in [docs: benchmarks.md, One smoothing length](sph-docs:benchmarks.html#one-smoothing-length).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UniformScale {
    /// The smoothing length.
    pub h: f64,
    /// `1/h`.
    pub inv_h: f64,
    /// The kernel's factor of `h` (`σ_d h^-(d+2)` for a radial kernel; 1 by default).
    pub factor: f64,
}

/// The kernels shipped with the crate, for runtime selection in runners and reports.
///
/// Explained in [docs: kernels.md, Summary of constants and moments](sph-docs:kernels.html#summary-of-constants-and-moments).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum KernelKind {
    /// [`CubicSpline`]
    CubicSpline,
    /// [`QuinticSpline`]
    QuinticSpline,
    /// [`WendlandC2`]
    WendlandC2,
    /// [`WendlandC4`]
    WendlandC4,
    /// [`TruncatedGaussian`]
    TruncatedGaussian,
}

impl KernelKind {
    /// Every kernel, in a fixed order.
    pub const ALL: [KernelKind; 5] = [
        KernelKind::CubicSpline,
        KernelKind::QuinticSpline,
        KernelKind::WendlandC2,
        KernelKind::WendlandC4,
        KernelKind::TruncatedGaussian,
    ];
    /// The kernel's name.
    pub fn name(self) -> &'static str {
        match self {
            KernelKind::CubicSpline => CubicSpline::NAME,
            KernelKind::QuinticSpline => QuinticSpline::NAME,
            KernelKind::WendlandC2 => WendlandC2::NAME,
            KernelKind::WendlandC4 => WendlandC4::NAME,
            KernelKind::TruncatedGaussian => TruncatedGaussian::NAME,
        }
    }
}

/// Calls `$body` with the type alias `$k` bound to the kernel type selected by `$kind`.
/// This is the one dispatch per scene that turns a runtime choice into a monomorphised run.
///
/// Explained in [docs: kernels.md, Summary of constants and moments](sph-docs:kernels.html#summary-of-constants-and-moments).
#[macro_export]
macro_rules! with_kernel {
    ($kind:expr, $k:ident => $body:expr) => {
        match $kind {
            $crate::kernel::KernelKind::CubicSpline => {
                type $k = $crate::kernel::CubicSpline;
                $body
            }
            $crate::kernel::KernelKind::QuinticSpline => {
                type $k = $crate::kernel::QuinticSpline;
                $body
            }
            $crate::kernel::KernelKind::WendlandC2 => {
                type $k = $crate::kernel::WendlandC2;
                $body
            }
            $crate::kernel::KernelKind::WendlandC4 => {
                type $k = $crate::kernel::WendlandC4;
                $body
            }
            $crate::kernel::KernelKind::TruncatedGaussian => {
                type $k = $crate::kernel::TruncatedGaussian;
                $body
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec2, DVec3};

    /// Radial quadrature of `∫ W dV` by composite Gauss–Legendre on unit sub-intervals of q.
    fn integral<K: Kernel>(dim: usize) -> f64 {
        const X: [f64; 5] =
            [-0.906_179_845_938_664, -0.538_469_310_105_683, 0.0, 0.538_469_310_105_683, 0.906_179_845_938_664];
        const W: [f64; 5] = [
            0.236_926_885_056_189,
            0.478_628_670_499_366,
            0.568_888_888_888_889,
            0.478_628_670_499_366,
            0.236_926_885_056_189,
        ];
        let n = 400;
        let dq = K::SUPPORT / n as f64;
        let mut s = 0.0;
        for k in 0..n {
            let a = k as f64 * dq;
            for (x, w) in X.iter().zip(W) {
                let q = a + 0.5 * dq * (1.0 + x);
                let shell = match dim {
                    1 => 2.0,
                    2 => 2.0 * core::f64::consts::PI * q,
                    _ => 4.0 * core::f64::consts::PI * q * q,
                };
                s += 0.5 * dq * w * shell * K::shape(q, dim);
            }
        }
        s * K::normalisation(dim)
    }

    fn check<K: Kernel>() {
        for dim in 1..=3 {
            let i = integral::<K>(dim);
            assert!((i - 1.0).abs() < 1e-10, "{} dim {dim}: ∫W = {i}", K::NAME);
            assert_eq!(K::shape(K::SUPPORT + 1e-9, dim), 0.0);
            assert_eq!(K::shape_derivative(K::SUPPORT + 1e-9, dim), 0.0);
            for k in 1..60 {
                let q = k as f64 * K::SUPPORT / 60.0;
                let e = 1e-6;
                let fd = (K::shape(q + e, dim) - K::shape(q - e, dim)) / (2.0 * e);
                let d = K::shape_derivative(q, dim);
                assert!((fd - d).abs() < 1e-6 * (1.0 + d.abs()), "{} q={q} {fd} {d}", K::NAME);
            }
        }
    }

    /// The hand-written power gives the bits of `powi` for the exponents the kernels use
    /// (and a few more), over a range of magnitudes.
    #[test]
    fn powi_by_squaring_is_powi() {
        let mut x = 1.0e-3_f64;
        while x < 1.0e3 {
            for n in 0..=9usize {
                assert_eq!(powi_by_squaring(x, n).to_bits(), x.powi(n as i32).to_bits(), "{x}^{n}");
            }
            x *= 1.37;
        }
    }

    /// `packed(q, dim)` gives each lane the bits of `scalar(q, dim)`, in every dimension, for
    /// q from 0 past the support in steps of `dq`, on both sides of every piece boundary.
    fn packed_matches_scalar(
        name: &str,
        dq: f64,
        packed: fn(crate::terms::simd::Portable, usize) -> crate::terms::simd::Portable,
        scalar: fn(f64, usize) -> f64,
    ) {
        use crate::terms::simd::{F64x4, Portable};
        for dim in 1..=3 {
            let mut q = 0.0f64;
            while q < 3.6 {
                let qs = [q, q + 1e-9, (q - 1e-9).max(0.0), q * 0.999];
                let lanes = packed(Portable::from_array(qs), dim).to_array();
                for l in 0..4 {
                    assert_eq!(lanes[l].to_bits(), scalar(qs[l], dim).to_bits(), "{name} {dim}D q = {}", qs[l]);
                }
                q += dq;
            }
        }
    }

    /// The packed shape of every kernel gives each lane the bits of the scalar one, in every
    /// dimension, on both sides of every piece boundary and past the support.
    #[test]
    fn packed_shapes_are_the_scalar_ones() {
        fn check<K: Kernel>() {
            packed_matches_scalar(K::NAME, 0.125, K::shape_simd, K::shape);
        }
        check::<CubicSpline>();
        check::<QuinticSpline>();
        check::<WendlandC2>();
        check::<WendlandC4>();
        check::<TruncatedGaussian>();
    }

    /// The packed pair value of a radial kernel is `Kernel::value` lane by lane, bit for bit,
    /// in 1D, 2D and 3D, with a different h on every lane and one pair past the support.
    #[test]
    fn packed_pair_values_are_the_scalar_ones() {
        use crate::terms::simd::{F64x4, Portable};
        fn check<V: Vector, K: Kernel>() {
            let h = [0.1, 0.13, 0.07, 0.2];
            let mut r = 0.0f64;
            while r < 0.7 {
                let rs = [r, 0.5 * r, 1.5 * r, 0.9 * r];
                let r2 = Portable::from_array(rs.map(|r| r * r));
                let zero = Portable::splat(0.0);
                let packed = <K as PairKernel<V>>::pair_value_simd(V::zero(), &[zero; 3], r2, Portable::from_array(h))
                    .to_array();
                for l in 0..4 {
                    let scalar = <K as PairKernel<V>>::pair_value(V::zero(), V::zero(), rs[l] * rs[l], h[l]);
                    assert_eq!(packed[l].to_bits(), scalar.to_bits(), "{} {}D r = {}", K::NAME, V::DIM, rs[l]);
                }
                r += 0.01;
            }
        }
        fn all<V: Vector>() {
            check::<V, CubicSpline>();
            check::<V, QuinticSpline>();
            check::<V, WendlandC2>();
            check::<V, WendlandC4>();
            check::<V, TruncatedGaussian>();
        }
        all::<f64>();
        all::<DVec2>();
        all::<DVec3>();
    }

    /// The packed `f'(q)/q` of every kernel gives each lane the bits of the scalar one, in
    /// every dimension, on both sides of every piece boundary and past the support.
    #[test]
    fn packed_shape_derivatives_are_the_scalar_ones() {
        fn check<K: Kernel>() {
            packed_matches_scalar(K::NAME, 0.0625, K::shape_derivative_over_q_simd, K::shape_derivative_over_q);
        }
        check::<CubicSpline>();
        check::<QuinticSpline>();
        check::<WendlandC2>();
        check::<WendlandC4>();
        check::<TruncatedGaussian>();
    }

    #[test]
    fn every_kernel_is_normalised_and_differentiated_consistently() {
        check::<CubicSpline>();
        check::<QuinticSpline>();
        check::<WendlandC2>();
        check::<WendlandC4>();
        check::<TruncatedGaussian>();
    }

    #[test]
    fn gradient_is_antisymmetric_and_points_inward() {
        let x = DVec3::new(0.3, -0.2, 0.5);
        let g1 = CubicSpline::gradient(x, 0.7);
        let g2 = CubicSpline::gradient(-x, 0.7);
        assert_eq!(g1, -g2);
        assert!(g1.dot(x) < 0.0);
        let x2 = DVec2::new(1e-300, 0.0);
        assert!(WendlandC2::gradient(x2, 1.0).is_finite());
        assert_eq!(QuinticSpline::gradient(DVec2::ZERO, 1.0), DVec2::ZERO);
    }

    #[test]
    fn cubic_spline_matches_seed_eq16_in_2d() {
        // Seed eq. 16 with alpha = 10/(7 pi) and h^2: the 2D form.
        let h: f64 = 0.5;
        let q: f64 = 0.6;
        let seed = 10.0 / (7.0 * core::f64::consts::PI) / (h * h) * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
        assert!((CubicSpline::value::<DVec2>(q * h, h) - seed).abs() < 1e-14);
    }
}
