//! The seams a distributed run needs: the solver taken apart and rebuilt around another
//! ghost source, its fluid handed over for migration, the cached rates' validity.

use super::{GhostSource, Solver};
use crate::config::SolverConfig;
use crate::eos::EquationOfState;
use crate::error::{Result, SphError};
use crate::kernel::PairKernel;
use crate::material::Material;
use crate::particles::Particles;
use crate::terms::{PairTerm, Rate};
use crate::vector::Vector;

impl<V, K, E, T, G, M> Solver<V, K, E, T, G, M>
where
    V: Vector,
    K: PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V>,
    G: GhostSource<V>,
    M: Material<V>,
{
    /// Whether the cached rates belong to the current state (the next step then starts
    /// without an evaluation).
    pub fn rates_valid(&self) -> bool {
        self.rates_valid
    }

    /// Hands the fluid (ghosts removed) and its cached rates to `exchange`, which may remove,
    /// add and re-order particles and their rates together: a distributed run's migration.
    /// The rates stay valid where they were and `exchange` leaves one per particle. Refused
    /// for a material with state (its records would have to travel too).
    ///
    /// Explained in [docs: distributed.md §4](sph-docs:distributed.html#4-migration-and-the-global-order).
    pub fn migrate(&mut self, exchange: impl FnOnce(&mut Particles<V>, &mut Vec<Rate<V>>) -> Result<()>) -> Result<()> {
        if Self::HAS_STATE {
            return Err(SphError::InvalidParameter {
                name: "material",
                value: 0.0,
                reason: "a material with per-particle state cannot migrate between parts yet",
            });
        }
        self.particles.clear_ghosts();
        exchange(&mut self.particles, &mut self.rates)?;
        self.rates_valid &= self.rates.len() == self.particles.n_fluid();
        self.lengths = None;
        Ok(())
    }

    /// The solver's parts, to build another solver of them (a distributed run wraps the
    /// ghost source in its halo): the particles (ghosts removed), the configuration, the
    /// equation of state, the terms, the ghost source and the material. The material's
    /// state, the cached rates and the clock are not kept.
    ///
    /// Explained in [docs: distributed.md §3](sph-docs:distributed.html#3-the-halo-is-a-ghost-source).
    pub fn into_parts(mut self) -> (Particles<V>, SolverConfig<V>, E, T, G, M) {
        self.particles.clear_ghosts();
        (self.particles, self.config, self.eos, self.terms, self.ghosts, self.material)
    }
}
