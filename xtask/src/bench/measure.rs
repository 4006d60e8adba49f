//! Timing helpers: repetitions in a rayon pool of a given size, medians with min and max.

use serde::Serialize;
use sph_core::eos::EquationOfState;
use sph_core::gather::{Neighbourhood, gather};
use sph_core::kernel::PairKernel;
use sph_core::terms::PairTerm;
use sph_core::{GhostSource, Solver, Vector};
use std::time::Instant;

/// Median, minimum and maximum of repeated measurements.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Stats {
    /// Median.
    pub median: f64,
    /// Smallest.
    pub min: f64,
    /// Largest.
    pub max: f64,
    /// Repetitions.
    pub reps: usize,
}

impl Stats {
    /// `median (min–max)` with `d` decimals, as the report's tables print a figure.
    pub fn show(&self, d: usize) -> String {
        format!("{:.d$} ({:.d$}–{:.d$})", self.median, self.min, self.max)
    }
    /// Statistics of `v` (non-empty).
    pub fn of(v: &[f64]) -> Stats {
        let mut s = v.to_vec();
        s.sort_by(f64::total_cmp);
        let n = s.len();
        let median = if n == 0 {
            f64::NAN
        } else if n % 2 == 1 {
            s[n / 2]
        } else {
            0.5 * (s[n / 2 - 1] + s[n / 2])
        };
        Stats {
            median,
            min: s.first().copied().unwrap_or(f64::NAN),
            max: s.last().copied().unwrap_or(f64::NAN),
            reps: n,
        }
    }
}

/// A rayon pool with exactly `threads` workers.
pub fn pool(threads: usize) -> Result<rayon::ThreadPool, String> {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| e.to_string())
}

/// Timing of one repetition of `steps` solver steps.
#[derive(Clone, Copy, Debug, Default)]
pub struct Rep {
    /// Wall seconds of the steps.
    pub wall_s: f64,
    /// Of which neighbour search (cell-list builds and re-sorts).
    pub neighbours_s: f64,
    /// Ghost generation.
    pub ghosts_s: f64,
    /// Summation density, EOS, gradients.
    pub density_s: f64,
    /// Pair pass.
    pub pairs_s: f64,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
}

/// Runs `steps` steps of `solver` (stable time step) and returns their timing split.
pub fn time_steps<V, K, E, T, G>(solver: &mut Solver<V, K, E, T, G>, steps: usize) -> Result<Rep, String>
where
    V: Vector,
    K: PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V>,
    G: GhostSource<V>,
{
    solver.reset_phase_times();
    let t0 = Instant::now();
    for _ in 0..steps {
        solver.step(None).map_err(|e| e.to_string())?;
    }
    let wall_s = t0.elapsed().as_secs_f64();
    let t = solver.phase_times();
    Ok(Rep {
        wall_s,
        neighbours_s: t.neighbours.as_secs_f64(),
        ghosts_s: t.ghosts.as_secs_f64(),
        density_s: t.density.as_secs_f64(),
        pairs_s: t.pairs.as_secs_f64(),
        evaluations: t.evaluations,
    })
}

/// Mean number of neighbours (within the kernel support, the particle itself included)
/// per fluid particle at the solver's last evaluation, ghosts counted.
pub fn neighbours_per_particle<V, K, E, T, G, M>(solver: &Solver<V, K, E, T, G, M>) -> f64
where
    V: Vector,
    K: PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V>,
    G: GhostSource<V>,
    M: sph_core::material::Material<V>,
{
    let p = solver.particles();
    let nb = Neighbourhood { grid: solver.grid(), x: &p.x, m: &p.m, rho: &p.rho, h: &p.h };
    let mut counts = vec![0u32; p.n_fluid()];
    gather(&nb, K::CUTOFF, &mut counts, |_| 0u32, |_, _, c: &mut u32| *c += 1);
    counts.iter().map(|&c| c as f64).sum::<f64>() / counts.len().max(1) as f64
}
