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

/// What the scene reads before the pair pass.
#[derive(Clone, Copy, Debug)]
pub(super) struct Needs {
    /// A term reads the renormalised density gradient.
    pub(super) density_gradient: bool,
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
    let velocity = needs.material && M::NEEDS_VELOCITY_GRADIENT;
    let density = needs.density_gradient || (needs.material && M::NEEDS_DENSITY_GRADIENT);
    let summed = density || velocity;
    if summed {
        let wanted =
            Wanted { concentration: None, matrix: true, velocity: velocity.then(|| p.viscous_velocities()), density };
        neighbour_sums::<V, K>(grid, p, n_all, wanted, (uniform_h, simd), out.sums);
    }
    if needs.density_gradient {
        out.grad_rho.clear();
    }
    if needs.material {
        out.stress.resize(n_all, V::Matrix::zero());
        out.state_rates.resize(nf, M::State::default());
    }
    if needs.artificial_stress.is_some() {
        out.artificial_stress.resize(n_all, V::Matrix::zero());
    }
    let no_state = M::State::default();
    for k in 0..n_all {
        // B_i = M_i⁻¹ once a particle, for whichever of the two reads it.
        let sums = out.sums.sums.get(k).filter(|_| summed);
        let b = sums.map(|s| s.renormalisation());
        let grad_rho = match (density, sums, &b) {
            (true, Some(s), Some(b)) => s.density_gradient(b),
            _ => V::zero(),
        };
        if needs.density_gradient {
            out.grad_rho.push(grad_rho);
        }
        if needs.material {
            let velocity_gradient = match (velocity, sums, &b) {
                (true, Some(s), Some(b)) if M::RENORMALISED_VELOCITY_GRADIENT => s.velocity_gradient(b),
                (true, Some(s), Some(_)) => s.grad_v,
                _ => V::Matrix::zero(),
            };
            let at = ParticleAt {
                rho: p.rho[k],
                p: p.p[k],
                c: p.c[k],
                u: p.u[k],
                velocity_gradient,
                density_gradient: if M::NEEDS_DENSITY_GRADIENT { grad_rho } else { V::zero() },
                renormalisation: b.unwrap_or_else(V::Matrix::identity),
                state: state.get(k).unwrap_or(&no_state),
            };
            let (sigma, rate) = material.evaluate(&at);
            if let Some(eps) = needs.artificial_stress {
                out.artificial_stress[k] = artificial_stress_tensor::<V>(&sigma, p.rho[k], eps);
            }
            out.stress[k] = sigma;
            if let Some(r) = out.state_rates.get_mut(k) {
                *r = rate;
            }
        }
    }
}
