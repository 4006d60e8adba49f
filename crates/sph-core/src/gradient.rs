//! Interpolation, gradient and divergence estimators, kernel-gradient renormalisation and
//! the strain-rate and rotation tensors. Docs page `gradients.md`.
//!
//! With `V_j = m_j/ρ_j` and `∇_i W_ij` the gradient with respect to the target:
//! - plain (seed eq. 114): `⟨∇f⟩_i = Σ_j V_j f_j ∇_i W_ij`. The seed's eq. 26 writes
//!   `∇_j W_ij` without the minus sign that eq. 114 carries (errata eq. 26);
//! - difference (seed eqs. 124, 129): `⟨∇f⟩_i = Σ_j V_j (f_j − f_i) ∇_i W_ij`, exact for
//!   constants;
//! - renormalised (seed §3.4.4): `⟨∇f⟩_i = Σ_j V_j (f_j − f_i) Bᵢᵀ ∇_i W_ij` with
//!   `B_i = [Σ_j V_j (x_j − x_i) ⊗ ∇_i W_ij]⁻¹`, exact for linear fields on any particle
//!   distribution (the seed's scalar "1/∫…" is this matrix inverse; errata §3.4.4).

use crate::gather::{Neighbour, Neighbourhood, gather};
use crate::kernel::PairKernel;
use crate::vector::{Matrix, Vector};

/// `V_j ∇_i W_ij`, the volume-weighted kernel gradient every estimator below sums.
#[inline(always)]
fn volume_gradient<V: Vector, K: PairKernel<V>>(nb: &Neighbourhood<'_, V>, i: usize, n: &Neighbour<V>) -> V {
    K::pair_gradient_at(nb.x[i], n.x_ij, n.r2, n.h) * (nb.m[n.j] / nb.rho[n.j])
}

/// Which gradient estimator to use.
///
/// Derivation: [docs: gradients.md §3](sph-docs:gradients.html#3-what-each-estimate-is-exact-for).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GradientKind {
    /// Seed eq. 114.
    Plain,
    /// Seed eqs. 124/129.
    Difference,
    /// Difference form with the renormalisation matrix of §3.4.4.
    Renormalised,
}

impl GradientKind {
    /// Short name for reports.
    pub fn name(self) -> &'static str {
        match self {
            GradientKind::Plain => "plain",
            GradientKind::Difference => "difference",
            GradientKind::Renormalised => "renormalised",
        }
    }
}

/// SPH interpolant `⟨f⟩_i = Σ_j V_j f_j W_ij` (seed eq. 23) for targets `0..out.len()`; with
/// `shepard = true` divided by `Σ_j V_j W_ij` (exact for constants).
///
/// Derivation: [docs: kernel-estimate.md §3](sph-docs:kernel-estimate.html#3-the-discrete-form-particles-as-quadrature-points).
pub fn interpolate<V: Vector, K: PairKernel<V>>(nb: &Neighbourhood<'_, V>, f: &[f64], shepard: bool, out: &mut [f64]) {
    let mut tmp = vec![(0.0, 0.0); out.len()];
    gather(
        nb,
        K::CUTOFF,
        &mut tmp,
        |_| (0.0, 0.0),
        |i, n, acc: &mut (f64, f64)| {
            let w = K::pair_value_at(nb.x[i], n.x_ij, n.r2, n.h) * nb.m[n.j] / nb.rho[n.j];
            acc.0 += w * f[n.j];
            acc.1 += w;
        },
    );
    for (o, (s, w)) in out.iter_mut().zip(tmp) {
        *o = if shepard { s / w } else { s };
    }
}

/// Renormalisation matrices `B_i = [Σ_j V_j (x_j − x_i) ⊗ ∇_i W_ij]⁻¹` for targets
/// `0..out.len()`. Where the sum is singular (an isolated particle) `B_i = I`, falling back
/// to the difference form rather than producing infinities.
///
/// Derivation: [docs: gradients.md §4](sph-docs:gradients.html#4-renormalisation-seed-344).
pub fn renormalisation<V: Vector, K: PairKernel<V>>(nb: &Neighbourhood<'_, V>, out: &mut [V::Matrix]) {
    gather(
        nb,
        K::CUTOFF,
        out,
        |_| V::Matrix::zero(),
        |i, n, acc: &mut V::Matrix| {
            let g = volume_gradient::<V, K>(nb, i, &n);
            *acc += (-n.x_ij).outer(g);
        },
    );
    for b in out.iter_mut() {
        *b = b.try_inverse().unwrap_or_else(V::Matrix::identity);
    }
}

/// Gradient of the scalar field `f` at targets `0..out.len()`. `renorm` must hold the
/// matrices of [`renormalisation`] when `kind` is [`GradientKind::Renormalised`].
///
/// Derivation: [docs: gradients.md §2](sph-docs:gradients.html#2-difference-forms-seed-eqs-116129).
pub fn gradient<V: Vector, K: PairKernel<V>>(
    nb: &Neighbourhood<'_, V>,
    f: &[f64],
    kind: GradientKind,
    renorm: &[V::Matrix],
    out: &mut [V],
) {
    let diff = kind != GradientKind::Plain;
    gather(
        nb,
        K::CUTOFF,
        out,
        |_| V::zero(),
        |i, n, acc: &mut V| {
            let g = volume_gradient::<V, K>(nb, i, &n);
            let df = if diff { f[n.j] - f[i] } else { f[n.j] };
            *acc += g * df;
        },
    );
    if kind == GradientKind::Renormalised {
        for (o, b) in out.iter_mut().zip(renorm) {
            *o = b.transpose().mul_vec(*o);
        }
    }
}

/// Divergence of the vector field `v`: plain `Σ V_j v_j·∇_i W_ij`, difference (seed eq. 129)
/// `Σ V_j (v_j − v_i)·∇_i W_ij`, or renormalised (the trace of [`velocity_gradient`]).
///
/// Derivation: [docs: gradients.md §5](sph-docs:gradients.html#5-velocity-gradient-divergence-strain-and-rotation).
pub fn divergence<V: Vector, K: PairKernel<V>>(
    nb: &Neighbourhood<'_, V>,
    v: &[V],
    kind: GradientKind,
    renorm: &[V::Matrix],
    out: &mut [f64],
) {
    if kind == GradientKind::Renormalised {
        let mut g = vec![V::Matrix::zero(); out.len()];
        velocity_gradient::<V, K>(nb, v, kind, renorm, &mut g);
        for (o, gi) in out.iter_mut().zip(&g) {
            *o = gi.trace();
        }
        return;
    }
    let diff = kind == GradientKind::Difference;
    gather(
        nb,
        K::CUTOFF,
        out,
        |_| 0.0,
        |i, n, acc: &mut f64| {
            let g = volume_gradient::<V, K>(nb, i, &n);
            let dv = if diff { v[n.j] - v[i] } else { v[n.j] };
            *acc += dv.dot(g);
        },
    );
}

/// Velocity gradient `G_i = ∂v_r/∂x_c` (seed eq. 93) at targets `0..out.len()`, as
/// `Σ_j V_j (v_j − v_i) ⊗ ∇_i W_ij` (difference) or with the renormalised kernel gradient
/// (exact for linear velocity fields). `Plain` uses `v_j` in place of `v_j − v_i`.
///
/// Derivation: [docs: gradients.md §5](sph-docs:gradients.html#5-velocity-gradient-divergence-strain-and-rotation).
pub fn velocity_gradient<V: Vector, K: PairKernel<V>>(
    nb: &Neighbourhood<'_, V>,
    v: &[V],
    kind: GradientKind,
    renorm: &[V::Matrix],
    out: &mut [V::Matrix],
) {
    let diff = kind != GradientKind::Plain;
    let ren = kind == GradientKind::Renormalised;
    gather(
        nb,
        K::CUTOFF,
        out,
        |_| V::Matrix::zero(),
        |i, n, acc: &mut V::Matrix| {
            let mut g = volume_gradient::<V, K>(nb, i, &n);
            if ren {
                g = renorm[i].transpose().mul_vec(g);
            }
            let dv = if diff { v[n.j] - v[i] } else { v[n.j] };
            *acc += dv.outer(g);
        },
    );
}

/// Strain-rate tensor `d = ½ (G + Gᵀ)` (seed eqs. 31 and 95).
///
/// Derivation: [docs: gradients.md §5](sph-docs:gradients.html#5-velocity-gradient-divergence-strain-and-rotation).
pub fn strain_rate<V: Vector>(g: &V::Matrix) -> V::Matrix {
    (*g + g.transpose()) * 0.5
}

/// Rotation (spin) tensor `ω = ½ (G − Gᵀ)`.
///
/// Derivation: [docs: gradients.md §5](sph-docs:gradients.html#5-velocity-gradient-divergence-strain-and-rotation).
pub fn rotation_rate<V: Vector>(g: &V::Matrix) -> V::Matrix {
    (*g - g.transpose()) * 0.5
}
