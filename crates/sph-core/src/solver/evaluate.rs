//! One evaluation of the right-hand side, top to bottom: the ghosts and the material state
//! they mirror, the cell list, density and the equation of state, the pre-pass and the
//! material's stage, the pair pass.

use super::checkpoint::lap;
use super::pair_pass::pair_pass;
use super::pre_pass::{Needs, PrePassOut, pre_pass};
use super::{GhostSource, Solver};
use crate::config::{PairPass, SmoothingLength};
use crate::eos::EquationOfState;
use crate::error::{Result, SphError};
use crate::gather::Neighbourhood;
use crate::kernel::PairKernel;
use crate::material::{Material, State};
use crate::particles::ParticleKind;
use crate::step_phases::{self, Lengths};
use crate::terms::{Fields, PairTerm, Rate, single_record};
use crate::vector::Vector;
use rayon::prelude::*;
use std::time::Instant;

impl<V, K, E, T, G, M> Solver<V, K, E, T, G, M>
where
    V: Vector,
    K: PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V>,
    G: GhostSource<V>,
    M: Material<V>,
{
    /// Evaluates every rate at the current state: ghosts (and the material state they
    /// mirror), cell list, density (summation unless a term integrates it) and EOS, the
    /// pre-pass (density gradients) and the material's stage (stress, state rates) where the
    /// scene reads them, then the pair pass. Public so tests and studies can inspect a
    /// single right-hand side.
    pub fn evaluate(&mut self) -> Result<()> {
        let mut clock = Instant::now();
        let nf = self.particles.n_fluid();
        self.particles.clear_ghosts();
        if let SmoothingLength::Adaptive { eta } | SmoothingLength::Consistent { eta, .. } = self.config.smoothing {
            step_phases::adapt_smoothing(&mut self.particles, nf, eta);
        }
        self.times.other += lap(&mut clock);
        self.ghosts.generate(self.time, &mut self.particles)?;
        if Self::HAS_STATE {
            self.mirror_state_onto_ghosts()?;
        }
        self.times.ghosts += lap(&mut clock);

        // One scan of the lengths gives both the passes' shortcut and the search radius.
        let lengths = Lengths::of(&self.particles.h);
        self.lengths = Some(lengths);
        let (simd, mut uniform_h) = (self.config.simd, lengths.uniform.filter(|_| self.config.uniform_h_shortcut));
        let radius = K::CUTOFF * lengths.max;
        if T::INTEGRATES_DENSITY {
            // The densities are the integrated ones (the ghosts carry theirs), so the
            // equation of state needs no cell list: it runs beside the build, on another
            // worker when there is one (2D peer on 2 threads: it took 0.08 ms a step after
            // the build). Element-wise, so the same bits.
            let (grid, p, inv) = (&mut self.grid, &mut self.particles, &mut self.scratch.inv_rho);
            let (domain, eos, frame) = (&self.config.domain, self.eos, self.ghosts.grid_frame());
            let (built, ()) = rayon::join(
                || grid.build_in(&p.x, radius, domain, frame),
                || step_phases::equation_of_state(eos, (&p.rho, &p.u), (&mut p.p, &mut p.c), inv),
            );
            built?;
            self.times.neighbours += lap(&mut clock);
        } else {
            self.grid.build_in(&self.particles.x, radius, &self.config.domain, self.ghosts.grid_frame())?;
            self.times.neighbours += lap(&mut clock);
            let mut rho = core::mem::take(&mut self.scratch.rho_tmp);
            rho.resize(nf, 0.0);
            step_phases::summation_density::<V, K>(&self.grid, &self.particles, &mut rho, (uniform_h, simd));
            if let SmoothingLength::Consistent { eta, tolerance } = self.config.smoothing {
                uniform_h = self.consistent_smoothing((eta, tolerance), radius, &mut rho)?;
            }
            self.particles.rho[..nf].copy_from_slice(&rho);
            self.scratch.rho_tmp = rho;
            self.times.density += lap(&mut clock);
            self.ghosts.refresh(self.time, &mut self.particles)?;
            self.times.ghosts += lap(&mut clock);
            // The equation of state for fluid and ghosts, and the pair pass's inverse densities.
            let p = &mut self.particles;
            let fields = ((&p.rho[..], &p.u[..]), (&mut p.p[..], &mut p.c[..]));
            step_phases::equation_of_state(self.eos, fields.0, fields.1, &mut self.scratch.inv_rho);
        }

        let needs = Needs {
            density_gradient: T::NEEDS_DENSITY_GRADIENT,
            reconstruction: T::NEEDS_RECONSTRUCTION,
            material: T::NEEDS_STRESS || Self::HAS_STATE,
            artificial_stress: T::NEEDS_ARTIFICIAL_STRESS.then(|| self.terms.artificial_stress_epsilon()),
        };
        if needs.density_gradient || needs.reconstruction || needs.material {
            let s = &mut self.scratch;
            let out = PrePassOut {
                sums: &mut s.sums,
                grad_rho: &mut s.grad_rho,
                grad_p: &mut s.grad_p,
                grad_v: &mut s.grad_v,
                stress: &mut s.stress,
                artificial_stress: &mut s.artificial_stress,
                state_rates: &mut self.state_rates,
            };
            let material = (&self.material, &self.state[..]);
            pre_pass::<V, K, M>((&self.grid, &self.particles), material, needs, (uniform_h, simd), out);
        }
        if T::NEEDS_ALPHA {
            // The switched viscosity's coefficients, fluid and ghosts (their mirrored states).
            const {
                assert!(
                    !T::NEEDS_ALPHA || M::SWITCHED,
                    "a term reads the viscosity coefficient α: the material must be switched"
                )
            };
            let (material, state) = (&self.material, &self.state);
            self.scratch.alpha.resize(state.len(), 0.0);
            self.scratch.alpha.par_iter_mut().with_min_len(4096).zip(state.par_iter()).for_each(|(a, s)| {
                *a = material.alpha(s);
            });
        }
        self.times.density += lap(&mut clock);

        // The pair pass (its records first, when it runs in single precision).
        if T::SINGLE {
            let (p, inv) = (&self.particles, &self.scratch.inv_rho);
            self.scratch.single.resize(p.len(), [0.0; 8]);
            self.scratch.single.par_iter_mut().with_min_len(4096).enumerate().for_each(|(k, r)| {
                *r = single_record((p.m[k], p.rho[k], inv[k]), (p.p[k], p.c[k]), p.v[k]);
            });
        }
        let p = &self.particles;
        let fields = Fields {
            x: &p.x,
            v: &p.v,
            v_viscous: p.viscous_velocities(),
            viscous_differs: p.has_viscous_velocities(),
            m: &p.m,
            rho: &p.rho,
            p: &p.p,
            c: &p.c,
            u: &p.u,
            h: &p.h,
            inv_rho: &self.scratch.inv_rho,
            grad_rho: &self.scratch.grad_rho,
            grad_p: &self.scratch.grad_p,
            grad_v: &self.scratch.grad_v,
            stress: &self.scratch.stress,
            artificial_stress: &self.scratch.artificial_stress,
            alpha: &self.scratch.alpha,
            kind: &p.kind,
            single: &self.scratch.single,
        };
        let nb = Neighbourhood { grid: &self.grid, x: &p.x, m: &p.m, rho: &p.rho, h: &p.h };
        let g = self.config.body_force;
        self.rates.resize(nf, Rate::default());
        // The body force is added as each target's sum is stored (no second pass over the rates).
        // The once-pass where the configuration allows it (`pair_pass` takes it only where
        // the kernel and the terms allow it too).
        let scratch = (self.config.pair_pass == PairPass::Auto).then_some(&mut self.scratch.once);
        pair_pass::<V, K, T>(&nb, &fields, self.terms, g, (scratch, uniform_h, simd), &mut self.rates);
        if self.particles.n_clamped() > 0 {
            // Held in place: no acceleration (their velocity is and stays zero).
            for (r, kind) in self.rates.iter_mut().zip(&self.particles.kind) {
                if *kind == ParticleKind::Clamped {
                    r.dv = V::zero();
                }
            }
        }
        self.rates_valid = true;
        self.times.pairs += lap(&mut clock);
        self.times.evaluations += 1;
        Ok(())
    }

    /// Iterates the fluid's smoothing lengths to their summation densities
    /// (`SmoothingLength::Consistent`): `rho` holds the densities of the current lengths on
    /// entry and those of the final lengths on return; the cell list is rebuilt when a length
    /// outgrows its search radius `radius`. Returns the uniform-length shortcut for the passes
    /// that follow (the lengths have changed).
    fn consistent_smoothing(
        &mut self,
        (eta, tolerance): (f64, f64),
        mut radius: f64,
        rho: &mut [f64],
    ) -> Result<Option<f64>> {
        const MOST_ITERATIONS: usize = 32;
        let nf = self.particles.n_fluid();
        let mut change = f64::INFINITY;
        for _ in 0..MOST_ITERATIONS {
            let p = &mut self.particles;
            // The largest relative change, a maximum: the same on any thread count.
            change = p.h[..nf]
                .par_iter_mut()
                .zip(p.m[..nf].par_iter().zip(rho.par_iter()))
                .map(|(h, (&m, &r))| {
                    let new = step_phases::smoothing_length::<V>(eta, m, r);
                    let c = ((new - *h) / *h).abs();
                    *h = new;
                    c
                })
                .reduce(|| 0.0, f64::max);
            let lengths = Lengths::of(&p.h);
            self.lengths = Some(lengths);
            if K::CUTOFF * lengths.max > radius {
                radius = K::CUTOFF * lengths.max;
                self.grid.build_in(&p.x, radius, &self.config.domain, self.ghosts.grid_frame())?;
            }
            let uniform_h = lengths.uniform.filter(|_| self.config.uniform_h_shortcut);
            step_phases::summation_density::<V, K>(&self.grid, &self.particles, rho, (uniform_h, self.config.simd));
            if change <= tolerance {
                return Ok(uniform_h);
            }
        }
        Err(SphError::SmoothingLengths { iterations: MOST_ITERATIONS, change, tolerance })
    }

    /// Each ghost's material state: its source's record seen through the ghost's mirror
    /// (the ghost source's images, [`GhostSource::images`]).
    fn mirror_state_onto_ghosts(&mut self) -> Result<()> {
        let nf = self.particles.n_fluid();
        let images = self.ghosts.images();
        let ghosts = self.particles.len() - nf;
        if images.len() != ghosts {
            let reason = format!("the ghost source gave {} images for {ghosts} ghosts", images.len());
            return Err(SphError::GhostImages { reason });
        }
        self.state.truncate(nf);
        for (g, image) in images.iter().enumerate() {
            let Some(source) = self.state.get(image.source).copied() else {
                let reason =
                    format!("the image of ghost {g} names particle {}, not one of the {nf} fluid ones", image.source);
                return Err(SphError::GhostImages { reason });
            };
            self.state.push(source.mirror(&image.map));
        }
        Ok(())
    }
}
