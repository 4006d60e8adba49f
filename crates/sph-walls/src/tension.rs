//! No tension across a wall: a fluid particle and the ghosts of a wall interact through the
//! positive part of their pressures only.
//!
//! With `P0 = 0` a weakly compressible fluid has slightly negative pressures wherever it is
//! a little under-dense: at a free surface, in the thin toe of a dam break. Against a ghost
//! wall the σ-form pressure force `−m_j (P_i w_i + P_j w_j) ∇_i W_ij` then pulls the particle
//! *towards* its own mirror image, i.e. into the wall; `cargo xtask stress` found the toe of
//! the dam break going through the floor that way (`P_i ≈ −0.26 ρ0 g a`, moving down). A
//! wall can push but cannot pull, so this term adds back the tensile part of the pair force
//! for ghost neighbours: with `P⁻ = min(P, 0)` it adds `m_j (P_i⁻ w_i + P_j⁻ w_j) ∇_i W_ij`,
//! leaving `−m_j (P_i⁺ w_i + P_j⁺ w_j) ∇_i W_ij`. Fluid–fluid pairs are untouched (the
//! tension inside the fluid is physical). Compose it after [`sph_core::terms::Pressure`]
//! with the same σ-form; it is off unless a scene adds it. Docs page `walls.md`.

use sph_core::Vector;
use sph_core::lanes::Real;
use sph_core::terms::{PairTerm, Pairs, Rates, SigmaForm};

/// Removes the attraction of ghost walls (see the module docs); `S` must be the σ-form of
/// the scene's pressure term.
///
/// Derivation: [docs: walls.md §9.1](sph-docs:walls.html#91-walls-push-never-pull-nowalltension).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NoWallTension<S: SigmaForm>(pub S);

impl<V: Vector, F: SigmaForm> PairTerm<V> for NoWallTension<F> {
    const TWO_SIDED: bool = true;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
        // Most chunks have no ghost at all (the fluid away from the walls): one branch each.
        if !p.ghost_mask.any() {
            return;
        }
        let f = p.f;
        let zero = S::splat(0.0);
        let (rho_i, inv_i) = (S::splat(f.rho[p.i]), S::splat(f.inv_rho[p.i]));
        let (pi, pj) = (S::splat(f.p[p.i]).min_of(zero), p.p_j.min_of(zero));
        let (wi, wj) = self.0.pressure_weights(rho_i, p.rho_j, inv_i, p.inv_rho_j);
        let s = p.m_j * (pi * wi + pj * wj);
        // Ghost lanes with some tension (P⁻ ≠ 0) only.
        let on = p.ghost_mask.and(pi.ne(zero).or(pj.ne(zero)));
        for a in 0..V::DIM {
            acc.dv[a] = acc.dv[a] + on.select(p.grad[a] * s, zero);
        }
    }
    /// A ghost-pair term: nothing between fluid particles.
    #[inline(always)]
    fn pair_both<S: Real>(&self, _p: &Pairs<'_, V, S>, _i: &mut Rates<S>, _j: &mut Rates<S>) {}
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{GhostDensity, Motion, PointWall, Slip, WallBody, Walls};
    use sph_core::eos::LinearEos;
    use sph_core::kernel::CubicSpline;
    use sph_core::terms::{Pressure, SigmaTwo};
    use sph_core::{ParticleInit, Particles, Solver, SolverConfig};

    /// Force on the fluid particle nearest a wall at x = 0 (fluid on x > 0) in an
    /// under-dense (negative-pressure) 1D column, with and without `NoWallTension`.
    fn wall_force(with: bool) -> f64 {
        let dx = 0.1;
        let init: Vec<_> = (0..20)
            .map(|k| ParticleInit { x: (k as f64 + 0.5) * dx, v: 0.0, m: 0.99 * dx, rho: 0.99, h: 1.3 * dx, u: 0.0 })
            .collect();
        let walls = Walls::new(2.0, 0.0, GhostDensity::Mirror).unwrap().with_body(
            WallBody::new("wall", Motion::fixed(), Slip::FreeSlip).with_wall(PointWall::new("w", 0.0, 1.0).unwrap()),
        );
        let eos = LinearEos::new(1.0, 1.0, 0.0).unwrap();
        let p = Particles::from_init(&init).unwrap();
        let cfg = SolverConfig::default();
        if with {
            let mut s = Solver::<f64, CubicSpline, _, _, _>::new(
                p,
                cfg,
                eos,
                (Pressure::<SigmaTwo, false>(SigmaTwo), NoWallTension(SigmaTwo)),
                walls,
            )
            .unwrap();
            s.evaluate().unwrap();
            s.rates()[0].dv
        } else {
            let mut s =
                Solver::<f64, CubicSpline, _, _, _>::new(p, cfg, eos, (Pressure::<SigmaTwo, false>(SigmaTwo),), walls)
                    .unwrap();
            s.evaluate().unwrap();
            s.rates()[0].dv
        }
    }

    /// Regression (the dam-break toe through the floor): with negative pressures the plain
    /// σ = 2 force pulls the first particle into the wall; with `NoWallTension` the wall
    /// does not pull.
    #[test]
    fn a_wall_does_not_pull_an_under_dense_particle_in() {
        let plain = wall_force(false);
        let clamped = wall_force(true);
        assert!(plain < 0.0, "expected the plain force to point into the wall, got {plain}");
        assert!(clamped >= 0.0, "the wall still pulls: {clamped}");
    }
}
