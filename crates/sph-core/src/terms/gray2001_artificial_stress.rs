//! The artificial stress of Gray, Monaghan & Swift (2001) against the tensile instability.

use super::{PairTerm, Pairs, Rates, gather_entry, mul_vec};
use crate::error::{Result, SphError, positive};
use crate::kernel::Kernel;
use crate::lanes::{Real, powi};
use crate::vector::{Matrix, Vector};

/// The artificial stress `R_i` of a particle of stress `σ` and density `ρ`: in the principal
/// frame of `σ` (tension positive), $R^{a} = -\varepsilon \sigma^{a}/\rho^2$ where $\sigma^a > 0$
/// and 0 where the principal stress is compressive, rotated back, $R = \sum_a R^a \mathbf
/// e_a \mathbf e_a^\mathsf{T}$ (Gray et al. 2001).
///
/// Derivation: [docs: solids.md §8](sph-docs:solids.html#8-the-tensile-instability-and-the-artificial-stress).
pub fn artificial_stress_tensor<V: Vector>(sigma: &V::Matrix, rho: f64, epsilon: f64) -> V::Matrix {
    let (values, vectors) = symmetric_eigen::<V>(sigma);
    let mut r = [0.0; 3];
    for a in 0..V::DIM {
        r[a] = if values[a] > 0.0 { -epsilon * values[a] / (rho * rho) } else { 0.0 };
    }
    V::Matrix::from_fn(|i, j| (0..V::DIM).map(|a| r[a] * vectors[i][a] * vectors[j][a]).sum())
}

/// Eigenvalues and eigenvectors (the columns of the second array) of the symmetric part of
/// `m`, by cyclic Jacobi rotations (at most 16 sweeps; one rotation is exact in 2D).
///
/// Derivation: [docs: solids.md §8](sph-docs:solids.html#8-the-tensile-instability-and-the-artificial-stress).
pub fn symmetric_eigen<V: Vector>(m: &V::Matrix) -> ([f64; 3], [[f64; 3]; 3]) {
    let d = V::DIM;
    let mut a = [[0.0; 3]; 3];
    let mut v = [[0.0; 3]; 3];
    for i in 0..d {
        v[i][i] = 1.0;
        for j in 0..d {
            a[i][j] = 0.5 * (m.get(i, j) + m.get(j, i));
        }
    }
    let scale: f64 = (0..d).flat_map(|i| (0..d).map(move |j| (i, j))).map(|(i, j)| a[i][j] * a[i][j]).sum();
    for _ in 0..16 {
        let off: f64 = (0..d).flat_map(|p| (p + 1..d).map(move |q| (p, q))).map(|(p, q)| a[p][q] * a[p][q]).sum();
        // Converged (or a NaN entry: no rotation is meaningful then).
        if off.is_nan() || off <= 1e-32 * scale {
            break;
        }
        for p in 0..d {
            for q in p + 1..d {
                if a[p][q] == 0.0 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for row in a.iter_mut().take(d) {
                    let (kp, kq) = (row[p], row[q]);
                    row[p] = c * kp - s * kq;
                    row[q] = s * kp + c * kq;
                }
                for k in 0..d {
                    let (pk, qk) = (a[p][k], a[q][k]);
                    a[p][k] = c * pk - s * qk;
                    a[q][k] = s * pk + c * qk;
                }
                for row in v.iter_mut().take(d) {
                    let (kp, kq) = (row[p], row[q]);
                    row[p] = c * kp - s * kq;
                    row[q] = s * kp + c * kq;
                }
            }
        }
    }
    ([a[0][0], a[1][1], a[2][2]], v)
}

/// The artificial stress term of Gray, Monaghan & Swift (2001):
///
/// $$\frac{d\mathbf v_i}{dt} \mathrel{+}= \sum_j m_j f_{ij}^n (R_i + R_j) \nabla_i W_{ij},
/// \qquad f_{ij} = \frac{W(r_{ij})}{W(\Delta p)},$$
///
/// with `R` from [`artificial_stress_tensor`] (the solver computes it once a particle, from
/// the material's stress, with this term's ε), `Δp` the initial particle spacing and `n` the
/// exponent (4 in the paper). It repels particles that a tensile stress would pull into
/// clumps, and vanishes with the tension. `K` must be the scene's kernel (`f_ij` is its shape
/// ratio, `f(q)/f(Δp/h)`).
///
/// Derivation: [docs: solids.md §8](sph-docs:solids.html#8-the-tensile-instability-and-the-artificial-stress).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArtificialStress<K> {
    epsilon: f64,
    exponent: usize,
    inv_shape_dp: f64,
    _kernel: core::marker::PhantomData<K>,
}

impl<K: Kernel> ArtificialStress<K> {
    /// Validated: `0 < ε ≤ 1` (the paper uses 0.2–0.3), `n ≥ 1`, and the initial spacing over
    /// the smoothing length `Δp/h` inside the kernel's support, in `dim` dimensions.
    pub fn new(epsilon: f64, exponent: usize, dp_over_h: f64, dim: usize) -> Result<Self> {
        positive("epsilon", epsilon)?;
        if epsilon > 1.0 {
            let reason = "an artificial stress above the tensile stress itself (ε > 1) is not a correction";
            return Err(SphError::InvalidParameter { name: "epsilon", value: epsilon, reason });
        }
        if exponent == 0 {
            let reason = "n = 0 applies the artificial stress at every distance alike";
            return Err(SphError::InvalidParameter { name: "exponent", value: 0.0, reason });
        }
        positive("dp_over_h", dp_over_h)?;
        let shape = K::shape::<f64>(dp_over_h, dim);
        if shape.is_nan() || shape <= 0.0 {
            let reason = "the initial spacing must lie inside the kernel's support";
            return Err(SphError::InvalidParameter { name: "dp_over_h", value: dp_over_h, reason });
        }
        Ok(Self { epsilon, exponent, inv_shape_dp: 1.0 / shape, _kernel: core::marker::PhantomData })
    }
}

impl<V: Vector, K: Kernel> PairTerm<V> for ArtificialStress<K> {
    const NEEDS_STRESS: bool = true;
    const NEEDS_ARTIFICIAL_STRESS: bool = true;
    const TWO_SIDED: bool = false;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
        let f = p.f;
        let q = p.r2.sqrt() / p.h;
        let fn_ = powi(K::shape(q, V::DIM) * S::splat(self.inv_shape_dp), self.exponent) * p.m_j;
        let ri = &f.artificial_stress[p.i];
        // Entries into an array first (see `stress_divergence.rs`): no lane arithmetic in a
        // closure. No mask: ∇W = 0 on the invalid lanes.
        let mut s = [[S::splat(0.0); 3]; 3];
        for (r, row) in s.iter_mut().enumerate().take(V::DIM) {
            for (c, e) in row.iter_mut().enumerate().take(V::DIM) {
                *e = (S::splat(ri.get(r, c)) + gather_entry::<V, S>(f.artificial_stress, &p.j, r, c)) * fn_;
            }
        }
        let sg = mul_vec::<V, S>(|r, c| s[r][c], &p.grad);
        for a in 0..V::DIM {
            acc.dv[a] = acc.dv[a] + sg[a];
        }
    }
    fn artificial_stress_epsilon(&self) -> f64 {
        self.epsilon
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::CubicSpline;
    use glam::{DMat2, DMat3, DVec2, DVec3};

    #[test]
    fn jacobi_diagonalises_symmetric_matrices() {
        let m = DMat3::from_cols(DVec3::new(4.0, 1.0, -2.0), DVec3::new(1.0, -3.0, 0.5), DVec3::new(-2.0, 0.5, 1.0));
        let (w, v) = symmetric_eigen::<DVec3>(&m);
        // v[k][a] is component k of eigenvector a: as columns, that array is Vᵀ.
        let vm = DMat3::from_cols_array_2d(&v).transpose();
        let rebuilt = vm * DMat3::from_diagonal(DVec3::new(w[0], w[1], w[2])) * vm.transpose();
        assert!((rebuilt - m).to_cols_array().iter().all(|e| e.abs() < 1e-13), "{rebuilt:?}");
        assert!((vm.transpose() * vm - DMat3::IDENTITY).to_cols_array().iter().all(|e| e.abs() < 1e-14));
        let m2 = DMat2::from_cols(DVec2::new(2.0, 1.0), DVec2::new(1.0, 2.0));
        let (w2, _) = symmetric_eigen::<DVec2>(&m2);
        let mut sorted = [w2[0], w2[1]];
        sorted.sort_by(f64::total_cmp);
        assert!((sorted[0] - 1.0).abs() < 1e-15 && (sorted[1] - 3.0).abs() < 1e-15);
    }

    #[test]
    fn the_artificial_stress_opposes_tension_only() {
        // Uniaxial tension along the diagonal: R = −ε σ/ρ² along it, nothing across.
        let e = DVec2::new(1.0, 1.0).normalize();
        let sigma = DMat2::from_cols(e * e.x, e * e.y) * 5.0
            - DMat2::from_cols(DVec2::new(-e.y, e.x) * -e.y, DVec2::new(-e.y, e.x) * e.x) * 2.0;
        let r = artificial_stress_tensor::<DVec2>(&sigma, 2.0, 0.3);
        let want = DMat2::from_cols(e * e.x, e * e.y) * (-0.3 * 5.0 / 4.0);
        assert!((r - want).to_cols_array().iter().all(|x| x.abs() < 1e-14), "{r:?} vs {want:?}");
        assert_eq!(artificial_stress_tensor::<DVec2>(&(DMat2::IDENTITY * -1.0), 1.0, 0.3), DMat2::ZERO);
        assert!(ArtificialStress::<CubicSpline>::new(0.3, 4, 2.5, 2).unwrap_err().to_string().contains("dp_over_h"));
        assert!(
            ArtificialStress::<CubicSpline>::new(1.5, 4, 1.0, 2).unwrap_err().to_string().contains("`epsilon` = 1.5")
        );
    }
}
