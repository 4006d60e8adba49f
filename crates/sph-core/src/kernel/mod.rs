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

mod cubic_spline;
mod gaussian;
mod quintic_spline;
mod wendland;

pub use cubic_spline::CubicSpline;
pub use gaussian::TruncatedGaussian;
pub use quintic_spline::QuinticSpline;
pub use wendland::{WendlandC2, WendlandC4};

use crate::lanes::{Real, powi};
use crate::vector::Vector;

/// A radially symmetric smoothing kernel.
///
/// Implementors are zero-sized: every method is an associated function, so a kernel choice
/// is resolved at compile time and costs nothing per pair. The shape and its derivative are
/// written once over the lane type ([`Real`]): `f64` is the scalar form, and the lane passes
/// evaluate the same body on four lanes (the same bits).
///
/// Derivation: [docs: kernels.md](sph-docs:kernels.html).
pub trait Kernel: Copy + Default + Send + Sync + core::fmt::Debug + 'static {
    /// Human-readable name (used in reports).
    const NAME: &'static str;
    /// Support radius in units of h: `W = 0` for `q > SUPPORT`.
    const SUPPORT: f64;

    /// Dimensionless shape `f(q)` in `dim` dimensions (Wendland shapes differ in 1D).
    fn shape<S: Real>(q: S, dim: usize) -> S;
    /// Derivative `df/dq`.
    fn shape_derivative<S: Real>(q: S, dim: usize) -> S;
    /// Normalisation `σ_d` such that `∫ σ_d f(|x|) d^d x = 1`.
    fn normalisation(dim: usize) -> f64;

    /// `f'(q)/q`, finite at `q = 0` where the gradient `x_ij f'(q)/q` vanishes with `x_ij`
    /// (0 there). Kernels whose `f'` carries a factor `q` (Wendland, Gaussian) override it
    /// to avoid a division per pair.
    #[inline(always)]
    fn shape_derivative_over_q<S: Real>(q: S, dim: usize) -> S {
        let zero = S::splat(0.0);
        q.gt(zero).select(Self::shape_derivative(q, dim) / q, zero)
    }

    /// Kernel value `W(r, h) = σ_d h^{−d} f(r/h)` in the dimension of `V`.
    #[inline(always)]
    fn value<V: Vector, S: Real>(r: S, h: S) -> S {
        let inv_h = S::splat(1.0) / h;
        S::splat(Self::normalisation(V::DIM)) * powi(inv_h, V::DIM) * Self::shape(r * inv_h, V::DIM)
    }

    /// Radial derivative `∂W/∂r = σ_d h^{−(d+1)} f'(r/h)`.
    #[inline(always)]
    fn dw_dr<V: Vector, S: Real>(r: S, h: S) -> S {
        let inv_h = S::splat(1.0) / h;
        S::splat(Self::normalisation(V::DIM)) * powi(inv_h, V::DIM + 1) * Self::shape_derivative(r * inv_h, V::DIM)
    }

    /// $F(r) = \frac{1}{r} \frac{\partial W}{\partial r} = \sigma_d h^{-(d+2)} f^\prime(q)/q$, so that
    /// $\nabla_i W_{ij} = F \mathbf x_{ij}$. Finite at $r \to 0$ for every kernel here since
    /// $f^\prime(0) = 0$ (see [`Kernel::shape_derivative_over_q`]); the gradient is exactly
    /// zero at `r = 0`.
    #[inline(always)]
    fn gradient_factor<V: Vector, S: Real>(r: S, h: S) -> S {
        let (inv_h, factor) = radial_scale::<V, Self, S>(h);
        factor * Self::shape_derivative_over_q(r * inv_h, V::DIM)
    }

    /// Kernel gradient with respect to particle i: `∇_i W(|x_ij|, h)`, `x_ij = x_i − x_j`.
    #[inline(always)]
    fn gradient<V: Vector>(x_ij: V, h: f64) -> V {
        let r = x_ij.norm();
        x_ij * Self::gradient_factor::<V, f64>(r, h)
    }

    /// Support radius `SUPPORT · h`.
    #[inline(always)]
    fn radius(h: f64) -> f64 {
        Self::SUPPORT * h
    }
}

/// A kernel as the pair loops see it: a weight and a gradient for the pair `(i, j)`, on
/// lanes of any [`Real`] type (`x_ij` component-wise, components beyond `V::DIM` zero).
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
    /// Weight `W_ij` of the neighbours seen from `i` at `x_i`, with `x_ij = x_i − x_j`.
    fn pair_value<S: Real>(xi: V, x_ij: &[S; 3], r2: S, h: S) -> S;
    /// Gradient `∇_i W_ij` with respect to the position of `i`.
    fn pair_gradient<S: Real>(xi: V, x_ij: &[S; 3], r2: S, h: S) -> [S; 3];
    /// The factors of the gradient that depend on the smoothing length alone, for a pass
    /// in which every pair has the same `h` ([`PairKernel::pair_gradient_uniform`] reads
    /// them instead of computing them for every chunk). The default keeps `h` only.
    ///
    /// Explained in [docs: benchmarks.md, One smoothing length](sph-docs:benchmarks.html#one-smoothing-length).
    #[inline]
    fn uniform_scale(h: f64) -> UniformScale {
        UniformScale { h, inv_h: 1.0 / h, factor: 1.0 }
    }
    /// [`PairKernel::pair_gradient`] with every lane's smoothing length `scale.h`, from
    /// [`PairKernel::uniform_scale`]: the same bits. The radial kernels skip the division
    /// and the power of `1/h` that each chunk computed (the default calls `pair_gradient`).
    ///
    /// Explained in [docs: benchmarks.md, One smoothing length](sph-docs:benchmarks.html#one-smoothing-length).
    #[inline(always)]
    fn pair_gradient_uniform<S: Real>(xi: V, x_ij: &[S; 3], r2: S, scale: &UniformScale) -> [S; 3] {
        Self::pair_gradient(xi, x_ij, r2, S::splat(scale.h))
    }
    /// Both gradients of the pair, `[∇_i W_ij, ∇_j W_ij]` (the second with respect to the
    /// neighbour's position): what the pair pass hands the terms ([`crate::terms::Pairs`]'s
    /// `grad` and `grad_j`). For an [`PairKernel::ANTISYMMETRIC`] kernel the second is the
    /// first negated (the default, which a term that does not read it leaves out of the
    /// compiled loop); a kernel that is not antisymmetric must override it (checked when
    /// the default is compiled for one). The ring kernel's `∂Wc/∂r_j` is not `−∂Wc/∂r_i`,
    /// and the r–z continuity equation is `Σ m_j (v_i·∇_i Wc + v_j·∇_j Wc)`.
    ///
    /// Derivation: [docs: axisymmetric.md §6](sph-docs:axisymmetric.html#6-pair-terms-for-the-core-solver).
    #[inline(always)]
    fn pair_gradients<S: Real>(xi: V, x_ij: &[S; 3], r2: S, h: S) -> [[S; 3]; 2] {
        const { assert!(Self::ANTISYMMETRIC, "a kernel that is not antisymmetric overrides pair_gradients") };
        let g = Self::pair_gradient(xi, x_ij, r2, h);
        [g, negated(&g)]
    }
    /// [`PairKernel::pair_gradients`] with every lane's smoothing length `scale.h`, as
    /// [`PairKernel::pair_gradient_uniform`] is to [`PairKernel::pair_gradient`]: the same
    /// bits. The default negates `pair_gradient_uniform` for an antisymmetric kernel and
    /// calls `pair_gradients` otherwise.
    ///
    /// Explained in [docs: benchmarks.md, One smoothing length](sph-docs:benchmarks.html#one-smoothing-length).
    #[inline(always)]
    fn pair_gradients_uniform<S: Real>(xi: V, x_ij: &[S; 3], r2: S, scale: &UniformScale) -> [[S; 3]; 2] {
        if Self::ANTISYMMETRIC {
            let g = Self::pair_gradient_uniform(xi, x_ij, r2, scale);
            [g, negated(&g)]
        } else {
            Self::pair_gradients(xi, x_ij, r2, S::splat(scale.h))
        }
    }
    /// Weight at separation `r` in the bulk around `x_i` (the `W(Δx)` of the shifting
    /// anti-clustering term).
    fn reference_value(xi: V, r: f64, h: f64) -> f64;
    /// True when the kernel's velocity gradient has an out-of-plane diagonal entry beside its
    /// in-plane block: a 2D kernel of a body of revolution, whose hoop strain rate `U^r/r` is
    /// that entry (the ring kernel of sph-axisym). Then the pre-pass sums the out-of-plane part
    /// of [`PairKernel::velocity_gradient_pair`] too. False for every Cartesian kernel, where
    /// 2D is plane strain.
    ///
    /// Explained in [docs: solids.md §10](sph-docs:solids.html#10-the-rz-solid).
    const OUT_OF_PLANE: bool = false;
    /// One pair's share of the plain velocity gradient of particle `i`: the entries
    /// `[r][c]` of `V_j (v_j − v_i) ⊗ ∇_i W_ij` and the out-of-plane entry (0 unless
    /// [`PairKernel::OUT_OF_PLANE`]). `vol_grad` is `V_j ∇_i W_ij` (the gradient already scaled by the
    /// neighbour's volume `vol = V_j`), `vi`, `vj` the velocities' components. The default is
    /// the Cartesian outer product; a ring kernel returns the ring average of the 3D one,
    /// which is not the meridional outer product (docs `axisymmetric.md` §5).
    ///
    /// Explained in [docs: solids.md §10](sph-docs:solids.html#10-the-rz-solid).
    #[inline(always)]
    fn velocity_gradient_pair<S: Real>(
        _xi: V,
        _neighbour: (&[S; 3], S, S),
        (vol_grad, _vol): (&[S; 3], S),
        (vi, vj): (&[S; 3], &[S; 3]),
    ) -> ([[S; 3]; 3], S) {
        let mut g = [[S::splat(0.0); 3]; 3];
        for (r, row) in g.iter_mut().enumerate().take(V::DIM) {
            let dv = vj[r] - vi[r];
            for (c, e) in row.iter_mut().enumerate().take(V::DIM) {
                *e = dv * vol_grad[c];
            }
        }
        (g, S::splat(0.0))
    }
    /// True when [`PairKernel::velocity_gradient_pair_both`] holds for the kernel: every
    /// antisymmetric kernel (the default), and a kernel that overrides it (the ring kernel).
    /// Then the velocity-gradient pre-pass visits each pair of fluid particles once.
    ///
    /// Explained in [docs: solids.md §10](sph-docs:solids.html#10-the-rz-solid).
    const VELOCITY_GRADIENT_BOTH: bool = Self::ANTISYMMETRIC;
    /// Both sides of [`PairKernel::velocity_gradient_pair`] from one evaluation of the pair:
    /// `i`'s share from `j` and `j`'s share from `i`, given `∇_i W_ij` (`grad`, unscaled) and
    /// the volumes `V_i`, `V_j` (0 on padding lanes). The default, for an antisymmetric
    /// kernel: `i`'s share is `velocity_gradient_pair` with `V_j ∇_i W`, `j`'s the outer
    /// product `V_i (v_i − v_j) ⊗ ∇_j W` with `∇_j W = −∇_i W` (the bits of `j`'s own
    /// pair); a kernel that is not antisymmetric overrides it and sets
    /// [`PairKernel::VELOCITY_GRADIENT_BOTH`].
    ///
    /// Explained in [docs: solids.md §10](sph-docs:solids.html#10-the-rz-solid).
    #[inline(always)]
    fn velocity_gradient_pair_both<S: Real>(
        xi: V,
        neighbour: (&[S; 3], S, S),
        (grad, vol_i, vol_j): (&[S; 3], S, S),
        (vi, vj): (&[S; 3], &[S; 3]),
    ) -> [([[S; 3]; 3], S); 2] {
        const { assert!(Self::ANTISYMMETRIC, "a kernel that is not antisymmetric overrides velocity_gradient_pair_both") };
        let zero = S::splat(0.0);
        let (mut gi, mut gj) = ([zero; 3], [zero; 3]);
        for a in 0..V::DIM {
            gi[a] = grad[a] * vol_j;
            gj[a] = -grad[a] * vol_i;
        }
        let i_side = Self::velocity_gradient_pair(xi, neighbour, (&gi, vol_j), (vi, vj));
        let mut j_side = [[zero; 3]; 3];
        for (r, row) in j_side.iter_mut().enumerate().take(V::DIM) {
            let dv = vi[r] - vj[r];
            for (c, e) in row.iter_mut().enumerate().take(V::DIM) {
                *e = dv * gj[c];
            }
        }
        [i_side, (j_side, zero)]
    }
    /// [`PairKernel::pair_value`] of one pair in vector form.
    #[inline(always)]
    fn pair_value_at(xi: V, x_ij: V, r2: f64, h: f64) -> f64 {
        Self::pair_value::<f64>(xi, &components(x_ij), r2, h)
    }
    /// [`PairKernel::pair_gradient`] of one pair in vector form.
    #[inline(always)]
    fn pair_gradient_at(xi: V, x_ij: V, r2: f64, h: f64) -> V {
        let g = Self::pair_gradient::<f64>(xi, &components(x_ij), r2, h);
        V::from_fn(|a| g[a])
    }
}

/// `−g` component by component (a loop, not a closure over lanes: a closure would not get
/// the pass's target features).
#[inline(always)]
fn negated<S: Real>(g: &[S; 3]) -> [S; 3] {
    [-g[0], -g[1], -g[2]]
}

/// The components of `v`, zero beyond its dimension (the lanes' layout of a vector).
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[inline(always)]
pub fn components<V: Vector>(v: V) -> [f64; 3] {
    core::array::from_fn(|a| if a < V::DIM { v.get(a) } else { 0.0 })
}

impl<V: Vector, K: Kernel> PairKernel<V> for K {
    const CUTOFF: f64 = K::SUPPORT;
    const ANTISYMMETRIC: bool = true;
    #[inline(always)]
    fn pair_value<S: Real>(_xi: V, _x_ij: &[S; 3], r2: S, h: S) -> S {
        K::value::<V, S>(r2.sqrt(), h)
    }
    #[inline(always)]
    fn pair_gradient<S: Real>(_xi: V, x_ij: &[S; 3], r2: S, h: S) -> [S; 3] {
        let (inv_h, factor) = radial_scale::<V, K, S>(h);
        radial_gradient::<V, K, S>(x_ij, r2, inv_h, factor)
    }
    #[inline]
    fn uniform_scale(h: f64) -> UniformScale {
        // The lanes' own arithmetic on one value, so the factors have the bits each chunk
        // computed.
        let (inv_h, factor) = radial_scale::<V, K, f64>(h);
        UniformScale { h, inv_h, factor }
    }
    #[inline(always)]
    fn pair_gradient_uniform<S: Real>(_xi: V, x_ij: &[S; 3], r2: S, scale: &UniformScale) -> [S; 3] {
        radial_gradient::<V, K, S>(x_ij, r2, S::splat(scale.inv_h), S::splat(scale.factor))
    }
    #[inline(always)]
    fn reference_value(_xi: V, r: f64, h: f64) -> f64 {
        K::value::<V, f64>(r, h)
    }
}

/// `1/h` and `σ_d h^-(d+2)` of a radial kernel: the factors of `gradient_factor` that depend
/// on `h` alone.
#[inline(always)]
fn radial_scale<V: Vector, K: Kernel, S: Real>(h: S) -> (S, S) {
    let inv_h = S::splat(1.0) / h;
    (inv_h, S::splat(K::normalisation(V::DIM)) * powi(inv_h, V::DIM + 2))
}

/// `gradient_factor`, `σ_d h^-(d+2) · f'(q)/q` (the same operations in the same order), times
/// `x_ij`; `factor = σ_d h^-(d+2)` from [`radial_scale`].
#[inline(always)]
fn radial_gradient<V: Vector, K: Kernel, S: Real>(x_ij: &[S; 3], r2: S, inv_h: S, factor: S) -> [S; 3] {
    let f = factor * K::shape_derivative_over_q(r2.sqrt() * inv_h, V::DIM);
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
mod tests;
