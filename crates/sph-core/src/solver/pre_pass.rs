//! What the pair pass reads besides the particles' own fields, computed before it: the
//! renormalised density gradients (for the terms that ask) and the material's stage, the
//! stress of every particle and the rate of every fluid particle's state.

use crate::cpu::Simd;
use crate::kernel::PairKernel;
use crate::material::{Material, ParticleAt};
use crate::neighbour::CellGrid;
use crate::neighbour_sums::{SumsScratch, Wanted, neighbour_sums};
use crate::particles::Particles;
use crate::terms::artificial_stress_tensor;
use crate::vector::{Matrix, Vector};
use rayon::prelude::*;

/// Particles per rayon job of the material stage.
const STAGE_CHUNK: usize = 512;

/// What the scene reads before the pair pass.
#[derive(Clone, Copy, Debug)]
pub(super) struct Needs {
    /// A term reads the renormalised density gradient.
    pub(super) density_gradient: bool,
    /// A term reads the renormalised pressure and velocity gradients (a reconstruction).
    pub(super) reconstruction: bool,
    /// The material's stage runs: a term reads the stress, or the material has state.
    pub(super) material: bool,
    /// A term reads the artificial stress, with this ε (then `material` is true too).
    pub(super) artificial_stress: Option<f64>,
}

/// The buffers the pre-pass fills (caller-owned, reused every step).
#[derive(Debug)]
pub(super) struct PrePassOut<'a, V: Vector, S> {
    pub(super) sums: &'a mut SumsScratch<V>,
    pub(super) grad_rho: &'a mut Vec<V>,
    pub(super) grad_p: &'a mut Vec<V>,
    pub(super) grad_v: &'a mut Vec<V::Matrix>,
    pub(super) stress: &'a mut Vec<V::Matrix>,
    pub(super) artificial_stress: &'a mut Vec<V::Matrix>,
    pub(super) state_rates: &'a mut Vec<S>,
}

/// The pre-pass over every particle of `p` (fluid and ghosts): one lane pass of neighbour
/// sums for the renormalisation matrices and the raw gradients the scene reads (each
/// gradient was a pass of its own, one neighbour at a time: 61% of the spin-up study's
/// time), `B = M⁻¹` once a particle, then the material's stress of every particle and the
/// rate of every fluid particle's state (`state`: fluid, then the ghosts' mirrored states).
/// Generic over the dimension, kernel and material alone, so every term tuple of a build
/// shares one copy. The velocity gradient is that of the viscous velocities (a no-slip
/// ghost's no-slip image, walls.md §3.6).
pub(super) fn pre_pass<V: Vector, K: PairKernel<V>, M: Material<V>>(
    (grid, p): (&CellGrid<V>, &Particles<V>),
    (material, state): (&M, &[M::State]),
    needs: Needs,
    (uniform_h, simd): (Option<f64>, Simd),
    out: PrePassOut<'_, V, M::State>,
) {
    let (n_all, nf) = (p.len(), p.n_fluid());
    let velocity = (needs.material && M::NEEDS_VELOCITY_GRADIENT) || needs.reconstruction;
    let density = needs.density_gradient || (needs.material && M::NEEDS_DENSITY_GRADIENT);
    let summed = density || velocity;
    // B = M⁻¹ only where something reads it: a density gradient, a reconstruction, or a
    // material that reads the renormalised velocity gradient (a solid reads the plain one and
    // needs no matrix).
    let renormalised = density || needs.reconstruction || (velocity && M::RENORMALISED_VELOCITY_GRADIENT);
    if summed {
        let velocities = velocity.then(|| p.viscous_velocities());
        let pressure = needs.reconstruction;
        let wanted = Wanted { concentration: None, matrix: renormalised, velocity: velocities, density, pressure };
        neighbour_sums::<V, K>(grid, p, n_all, wanted, (uniform_h, simd), out.sums);
    }
    // Every particle's values are its own (no sums across particles here), so the passes run
    // in parallel chunks with the same bits on any thread count.
    let sums = &out.sums.sums;
    let at_k = |k: usize| {
        let s = sums.get(k).filter(|_| summed);
        (s, s.filter(|_| renormalised).map(|s| s.renormalisation()))
    };
    let density_gradient = |s: Option<&crate::neighbour_sums::Sums<V>>, b: &Option<V::Matrix>| match (s, b) {
        (Some(s), Some(b)) => s.density_gradient(b),
        _ => V::zero(),
    };
    if needs.density_gradient {
        out.grad_rho.clear();
        out.grad_rho.resize(n_all, V::zero());
        out.grad_rho.par_chunks_mut(STAGE_CHUNK).enumerate().for_each(|(c, g)| {
            for (l, o) in g.iter_mut().enumerate() {
                let (s, b) = at_k(c * STAGE_CHUNK + l);
                *o = density_gradient(s, &b);
            }
        });
    }
    if needs.reconstruction {
        out.grad_p.resize(n_all, V::zero());
        out.grad_v.resize(n_all, V::Matrix::zero());
        out.grad_p.par_chunks_mut(STAGE_CHUNK).zip(out.grad_v.par_chunks_mut(STAGE_CHUNK)).enumerate().for_each(
            |(c, (gp, gv))| {
                for (l, (p, v)) in gp.iter_mut().zip(gv.iter_mut()).enumerate() {
                    if let (Some(s), Some(b)) = at_k(c * STAGE_CHUNK + l) {
                        (*p, *v) = (s.pressure_gradient(&b), s.velocity_gradient(&b));
                    }
                }
            },
        );
    }
    if !needs.material {
        return;
    }
    out.stress.resize(n_all, V::Matrix::zero());
    out.state_rates.resize(nf, M::State::default());
    let no_state = M::State::default();
    let grad_rho_done = &out.grad_rho[..];
    let evaluate = |k: usize| {
        let (s, b) = at_k(k);
        let velocity_gradient = match (velocity, s, &b) {
            (true, Some(s), Some(b)) if M::RENORMALISED_VELOCITY_GRADIENT => s.velocity_gradient(b),
            (true, Some(s), _) => s.grad_v,
            _ => V::Matrix::zero(),
        };
        // The out-of-plane entry of the kernel's gradient (plain: it has no renormalisation).
        let out_of_plane_strain_rate = match s {
            Some(s) if K::OUT_OF_PLANE && velocity => s.out_of_plane_v,
            _ => 0.0,
        };
        let density_gradient = match grad_rho_done.get(k) {
            _ if !M::NEEDS_DENSITY_GRADIENT => V::zero(),
            Some(&g) => g, // the density pass's, not computed again
            None => density_gradient(s, &b),
        };
        let at = ParticleAt {
            rho: p.rho[k],
            p: p.p[k],
            c: p.c[k],
            u: p.u[k],
            h: p.h[k],
            velocity_gradient,
            out_of_plane_strain_rate,
            density_gradient,
            renormalisation: b.unwrap_or_else(V::Matrix::identity),
            state: state.get(k).unwrap_or(&no_state),
        };
        material.evaluate(&at)
    };
    // The fluid (stress and state rate), then the ghosts (stress only).
    let (fluid, ghosts) = out.stress.split_at_mut(nf);
    fluid.par_chunks_mut(STAGE_CHUNK).zip(out.state_rates.par_chunks_mut(STAGE_CHUNK)).enumerate().for_each(
        |(c, (sigma, rate))| {
            for (l, (s, r)) in sigma.iter_mut().zip(rate.iter_mut()).enumerate() {
                (*s, *r) = evaluate(c * STAGE_CHUNK + l);
            }
        },
    );
    ghosts.par_chunks_mut(STAGE_CHUNK).enumerate().for_each(|(c, sigma)| {
        for (l, s) in sigma.iter_mut().enumerate() {
            *s = evaluate(nf + c * STAGE_CHUNK + l).0;
        }
    });
    if let Some(eps) = needs.artificial_stress {
        out.artificial_stress.resize(n_all, V::Matrix::zero());
        let stress = &out.stress[..];
        out.artificial_stress.par_chunks_mut(STAGE_CHUNK).enumerate().for_each(|(c, r)| {
            for (l, o) in r.iter_mut().enumerate() {
                let k = c * STAGE_CHUNK + l;
                *o = artificial_stress_tensor::<V>(&stress[k], p.rho[k], eps);
            }
        });
    }
}
