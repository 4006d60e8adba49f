//! The phases of a step that depend on neither the scene's terms nor its ghost source:
//! adaptive smoothing lengths, summation density, the equation of state, shifting, and in
//! submodules the time-step criteria ([`timestep`]), the integrators' particle updates
//! ([`integrate`]) and the health check ([`health`]).
//!
//! Free functions generic over as little as each phase needs (the dimension, the kernel or
//! the equation of state), not methods of [`crate::Solver`]: a closure in a generic method
//! is a new type for every scene, and so is each rayon job built from it, so as methods each
//! phase was compiled again for every term tuple of a build (a test binary with 26 scenes
//! held 26 copies of each). Here every scene of a build shares one copy. The flags that were
//! constants of the scene (`T::INTEGRATES_DENSITY`, `E::NEEDS_ENERGY`) are arguments: a
//! branch that goes the same way for every particle. Docs page `time-integration.md`.

pub(crate) mod health;
pub(crate) mod integrate;
pub(crate) mod timestep;

use crate::cpu::Simd;
use crate::gather::{LanePair, NeighbourLanes, Neighbourhood, gather_lanes};
use crate::kernel::PairKernel;
use crate::lanes::{F64x4, LANES, Lane};
use crate::neighbour::{CellGrid, Domain};
use crate::neighbour_sums::{SumsScratch, Wanted, neighbour_sums};
use crate::particles::Particles;
use crate::shifting::ParticleShifting;
use crate::vector::{Matrix, Vector};
use rayon::prelude::*;

/// Particles per rayon job of the EOS pass: a few microseconds of work each. (The same
/// minimum on the time-step criteria made them slower on 2 threads, 4 runs of 4.)
const PHASE_CHUNK: usize = 2048;

/// `h = η (m/ρ)^{1/d}` for the first `nf` particles (the fluid).
pub(crate) fn adapt_smoothing<V: Vector>(p: &mut Particles<V>, nf: usize, eta: f64) {
    p.h[..nf]
        .par_iter_mut()
        .zip(p.m[..nf].par_iter().zip(p.rho[..nf].par_iter()))
        .for_each(|(h, (&m, &rho))| *h = smoothing_length::<V>(eta, m, rho));
}

/// `h = η (m/ρ)^{1/d}`: one body for [`adapt_smoothing`] and the consistent lengths' iteration.
#[inline(always)]
pub(crate) fn smoothing_length<V: Vector>(eta: f64, m: f64, rho: f64) -> f64 {
    eta * (m / rho).powf(1.0 / V::DIM as f64)
}

/// Summation density `ρ_i = Σ_j m_j W_ij` of the first `rho.len()` particles over the cell
/// list `grid` (built over `p.x`), four neighbours at a time ([`gather_lanes`]); `uniform_h`
/// the one smoothing length of every particle, if there is one.
pub(crate) fn summation_density<V: Vector, K: PairKernel<V>>(
    grid: &CellGrid<V>,
    p: &Particles<V>,
    rho: &mut [f64],
    (uniform_h, simd): (Option<f64>, Simd),
) {
    let nb = Neighbourhood { grid, x: &p.x, m: &p.m, rho: &p.rho, h: &p.h };
    let pair = DensityPair::<V, K> { p, uniform_h, _kernel: core::marker::PhantomData };
    gather_lanes(&nb, K::CUTOFF, simd, rho, |_| [0.0; LANES], &pair, |a: Lane| (a[0] + a[1]) + (a[2] + a[3]));
}

/// The pair of [`summation_density`]: `m_j W_ij` on four lanes (each lane the operations of
/// the pair one at a time; four partial sums).
struct DensityPair<'a, V: Vector, K> {
    p: &'a Particles<V>,
    uniform_h: Option<f64>,
    _kernel: core::marker::PhantomData<K>,
}

impl<V: Vector, K: PairKernel<V>> LanePair<Lane> for DensityPair<'_, V, K> {
    #[inline(always)]
    fn pair<S: F64x4>(&self, i: usize, n: &NeighbourLanes<S>, acc: &mut Lane) {
        let w = K::pair_value(self.p.x[i], &n.x_ij, n.r2, n.h);
        // The padding lanes sit at r = 0, where W ≠ 0: masked out.
        let mw = n.mask.and(S::gather(&self.p.m, &n.j) * w);
        *acc = (S::from_array(*acc) + mw).to_array();
    }

    fn uniform_h(&self) -> Option<f64> {
        self.uniform_h
    }
}

/// Pressure, sound speed and inverse density of every particle (fluid and ghosts) from
/// their densities and energies.
pub(crate) fn equation_of_state<E: crate::eos::EquationOfState>(
    eos: E,
    (rho, u): (&[f64], &[f64]),
    (p, c): (&mut [f64], &mut [f64]),
    inv: &mut Vec<f64>,
) {
    inv.resize(rho.len(), 0.0);
    // Whole chunks a job: split particle by particle, rayon's jobs cost more than they do
    // (2D peer on 2 threads, interleaved runs: density and EOS 0.102–0.124 ms a step
    // before, 0.088–0.108 after).
    p.par_chunks_mut(PHASE_CHUNK)
        .zip(c.par_chunks_mut(PHASE_CHUNK))
        .zip(rho.par_chunks(PHASE_CHUNK).zip(u.par_chunks(PHASE_CHUNK)))
        .zip(inv.par_chunks_mut(PHASE_CHUNK))
        .for_each(|(((p, c), (rho, u)), inv)| {
            for (((pr, c), (rho, u)), inv) in p.iter_mut().zip(c).zip(rho.iter().zip(u)).zip(inv) {
                *pr = eos.pressure(*rho, *u);
                *c = eos.sound_speed(*rho, *u);
                *inv = 1.0 / *rho;
            }
        });
}

/// Particle shifting (Lind et al. 2012; Sun et al. 2017; docs: shifting.md): one lane pass
/// ([`neighbour_sums`]) accumulates the concentration gradient, the renormalisation matrix
/// and the raw velocity and density gradients together; the Taylor correction then uses the
/// renormalised gradients. `(s, dt, u_max)`: the settings, the step and the fastest fluid
/// speed; `density` when the density is integrated (and so corrected); `uniform_h` the one
/// smoothing length of every particle, if there is one.
pub(crate) fn shift_particles<V: Vector, K: PairKernel<V>>(
    grid: &CellGrid<V>,
    p: &mut Particles<V>,
    scratch: &mut SumsScratch<V>,
    (s, dt, u_max): (ParticleShifting, f64, f64),
    dom: &Domain,
    (density, uniform_h, simd): (bool, Option<f64>, Simd),
) {
    let nf = p.n_fluid();
    let need_l = s.free_surface.is_some() || s.correct_fields;
    let correct = s.correct_fields;
    let wanted = Wanted {
        concentration: Some(s),
        matrix: need_l,
        velocity: correct.then_some(&p.v[..]),
        density: correct && density,
        pressure: false,
    };
    neighbour_sums::<V, K>(grid, p, nf, wanted, (uniform_h, simd), scratch);
    let acc_buf = &scratch.sums;
    for k in 0..nf {
        let acc = acc_buf[k];
        let h = p.h[k];
        let b = if need_l { acc.renormalisation() } else { V::Matrix::identity() };
        let mut dr = acc.grad_c * (-s.a * h * u_max * dt);
        if let Some((splash, surface)) = s.free_surface {
            let lambda = acc.l.min_sym_eigenvalue();
            if lambda < splash {
                dr = V::zero();
            } else if lambda < surface {
                // Outward normal from the renormalised gradient of the unit field.
                let nvec = -b.transpose().mul_vec(acc.grad_c);
                let len = nvec.norm();
                if len > 0.0 {
                    let nn = nvec * (1.0 / len);
                    dr -= nn * dr.dot(nn);
                }
            }
        }
        let cap = s.max_fraction * h;
        let len = dr.norm();
        if len > cap {
            dr = dr * (cap / len);
        }
        let mut x = dom.wrap(p.x[k] + dr);
        dom.reflect(&mut x, &mut [&mut p.v[k]]);
        p.x[k] = x;
        if correct {
            // Renormalised gradients: G B and Bᵀ g (see gradient.rs).
            p.v[k] += acc.velocity_gradient(&b).mul_vec(dr);
            if density {
                p.rho[k] += acc.density_gradient(&b).dot(dr);
            }
        }
    }
}

/// The smoothing lengths of an evaluation: the one length of every particle, if there is
/// one, and the largest (the search radius's factor), from one scan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lengths {
    /// [`uniform_smoothing`] of every particle's length.
    pub(crate) uniform: Option<f64>,
    /// The largest length.
    pub(crate) max: f64,
}

impl Lengths {
    /// The lengths of `h`.
    pub(crate) fn of(h: &[f64]) -> Self {
        let uniform = uniform_smoothing(h);
        Self { uniform, max: uniform.unwrap_or_else(|| largest(h)) }
    }
}

/// The largest of `h` (0 for none), four running maxima: one is a chain of dependent
/// compares.
pub(crate) fn largest(h: &[f64]) -> f64 {
    let (chunks, tail) = h.as_chunks::<4>();
    let mut m = [0.0f64; 4];
    for c in chunks {
        for l in 0..4 {
            m[l] = m[l].max(c[l]);
        }
    }
    for (l, t) in tail.iter().enumerate() {
        m[l] = m[l].max(*t);
    }
    m[0].max(m[1]).max(m[2].max(m[3]))
}

/// The smoothing length of every particle in `h` when they are all the same one (bit for
/// bit, positive and finite; so that `½(h + h) = h`), the common case of a fixed smoothing
/// length: the pair pass then computes the kernel's factors of `h` once
/// (`PairKernel::uniform_scale`). Four at a time with no branch, so that it packs.
pub(crate) fn uniform_smoothing(h: &[f64]) -> Option<f64> {
    let h0 = *h.first()?;
    let (chunks, tail) = h.as_chunks::<4>();
    let mut differ = [0u64; 4];
    for c in chunks {
        for l in 0..4 {
            differ[l] |= c[l].to_bits() ^ h0.to_bits();
        }
    }
    for (l, t) in tail.iter().enumerate() {
        differ[l] |= t.to_bits() ^ h0.to_bits();
    }
    (differ == [0; 4] && h0 > 0.0 && (2.0 * h0).is_finite()).then_some(h0)
}

#[cfg(test)]
mod tests {
    use super::{largest, uniform_smoothing};
    use glam::DVec2;

    /// The lane summation density (four neighbours at a time, padding lanes masked) is
    /// `Σ_j m_j W_ij` over every pair (no cell list) to round-off: 2D and 3D, one smoothing
    /// length and several.
    #[test]
    fn lane_summation_density_is_the_pairwise_sum() {
        use super::summation_density;
        use crate::cpu::Simd;
        use crate::kernel::{CubicSpline, Kernel, PairKernel, WendlandC2};
        use crate::lattice::random_cloud;
        use crate::vector::Vector;
        use glam::DVec3;
        fn check<V: Vector, K: Kernel>(varied_h: bool) {
            let (h0, seed) = (0.1, 3 + V::DIM as u64 + u64::from(varied_h));
            let (p, grid) = random_cloud::<V>(seed, 800, (h0, if varied_h { 0.5 } else { 0.0 }), K::SUPPORT);
            let mut rho = vec![0.0; p.len()];
            summation_density::<V, K>(&grid, &p, &mut rho, ((!varied_h).then_some(h0), Simd::Auto));
            for i in 0..p.len() {
                let want: f64 = (0..p.len())
                    .map(|j| {
                        let (x_ij, h) = (p.x[i] - p.x[j], 0.5 * (p.h[i] + p.h[j]));
                        let r2 = x_ij.norm2();
                        if r2 > (K::SUPPORT * h).powi(2) {
                            0.0
                        } else {
                            p.m[j] * <K as PairKernel<V>>::pair_value_at(p.x[i], x_ij, r2, h)
                        }
                    })
                    .sum();
                assert!((rho[i] - want).abs() <= 1e-13 * want, "{}D, particle {i}: {} vs {want}", V::DIM, rho[i]);
            }
        }
        for varied in [false, true] {
            check::<DVec2, WendlandC2>(varied);
            check::<DVec3, CubicSpline>(varied);
        }
    }

    /// The four running maxima give the fold's maximum (ragged tail, NaN ignored, 0 for none).
    #[test]
    fn largest_is_the_folded_maximum() {
        assert_eq!(largest(&[]), 0.0);
        for n in 1..11 {
            for k in 0..n {
                let mut h: Vec<f64> = (0..n).map(|j| 0.1 + 0.01 * j as f64 % 0.03).collect();
                h[k] = 7.0;
                if n > 2 {
                    h[(k + 1) % n] = f64::NAN;
                }
                assert_eq!(largest(&h), 7.0, "the largest at {k} of {n}");
            }
        }
    }

    /// Regression guard for the four-at-a-time scan: a length that differs anywhere, the
    /// ragged tail included, or one that is not a positive finite number, turns the
    /// shortcut off.
    #[test]
    fn uniform_smoothing_sees_any_difference_and_bad_values() {
        assert_eq!(uniform_smoothing(&[]), None);
        for n in 1..11 {
            let h = vec![0.25; n];
            assert_eq!(uniform_smoothing(&h), Some(0.25), "{n} equal lengths");
            for k in (0..n).filter(|_| n > 1) {
                let mut d = h.clone();
                d[k] = 0.25 + f64::EPSILON;
                assert_eq!(uniform_smoothing(&d), None, "length {k} of {n} differs");
            }
        }
        for bad in [0.0, -0.25, f64::NAN, f64::INFINITY, f64::MAX] {
            assert_eq!(uniform_smoothing(&[bad; 6]), None, "h = {bad}");
        }
    }
}
