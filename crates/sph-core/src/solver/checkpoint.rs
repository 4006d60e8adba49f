//! What a run's state is between two steps ([`Checkpoint`]) and where its time went
//! ([`PhaseTimes`]).

use crate::particles::Particles;
use crate::terms::Rate;
use crate::vector::Vector;
use std::time::{Duration, Instant};

/// A restartable snapshot of a [`crate::Solver`] (see `Solver::checkpoint`): continuing from it
/// gives bitwise the same run as never having stopped.
///
/// Explained in [docs: stress.md, determinism: threads and restarts](sph-docs:stress.html#determinism-threads-and-restarts).
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint<V: Vector, S = ()> {
    /// The fluid particles (no ghosts).
    pub particles: Particles<V>,
    /// The rates of the last evaluation, if they were valid.
    pub rates: Option<Vec<Rate<V>>>,
    /// The material's state of every fluid particle (empty for a stateless material).
    pub state: Vec<S>,
    /// The rates of the material's state of the last evaluation, if they were valid.
    pub state_rates: Option<Vec<S>>,
    /// Simulated time.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
}

/// Wall time spent in each phase of the solver since the last `Solver::reset_phase_times`
/// (a handful of clock reads per evaluation; used by `cargo xtask bench` to split neighbour
/// search from interactions).
///
/// Explained in [docs: benchmarks.md, Throughput and scaling](sph-docs:benchmarks.html#throughput-and-scaling).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhaseTimes {
    /// Ghost generation and refresh (walls).
    pub ghosts: Duration,
    /// Cell-list builds and re-sorts.
    pub neighbours: Duration,
    /// Summation density, equation of state, the pre-passes and the material's stage.
    pub density: Duration,
    /// The pair pass of the terms (forces, continuity, diffusion).
    pub pairs: Duration,
    /// Everything else of a step: integration, time-step criteria, health checks, shifting.
    pub other: Duration,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
}

impl PhaseTimes {
    /// Sum of every phase.
    pub fn total(&self) -> Duration {
        self.ghosts + self.neighbours + self.density + self.pairs + self.other
    }
}

/// Time since `*clock`, and restarts it.
#[inline]
pub(super) fn lap(clock: &mut Instant) -> Duration {
    let now = Instant::now();
    let d = now - *clock;
    *clock = now;
    d
}
