//! Throughput and scaling: particle-steps per second of the full dam-break step (neighbour
//! search, ghosts, continuity, EOS, σ = 2 momentum, artificial viscosity, δ-SPH diffusion,
//! leapfrog integration) at several sizes, 1 and 2 threads, with the phase split.

use super::measure::{Rep, Stats, neighbours_per_particle, pool, time_steps};
use crate::scenes::dam_setup::{DamBreak, FullTerms, solver};
use glam::{DVec2, DVec3};
use serde::Serialize;
use sph_core::eos::Tait;
use sph_core::kernel::{CubicSpline, PairKernel, WendlandC2};
use sph_core::terms::{PairTerm, SinglePrecision};
use sph_core::{GhostSource, Solver, Vector};
use sph_walls::Walls;

/// One measured configuration.
#[derive(Clone, Debug, Serialize)]
pub struct ThroughputRow {
    /// Case name.
    pub case: String,
    /// "2D" or "3D".
    pub dim: String,
    /// Kernel name.
    pub kernel: String,
    /// h/dx.
    pub h_over_dx: f64,
    /// Fluid particles.
    pub particles: usize,
    /// Ghost (wall) particles at the last step.
    pub ghosts: usize,
    /// Mean neighbours per fluid particle (itself and ghosts included).
    pub neighbours: f64,
    /// Precision of the pair pass: "f64", or "f32" (`SinglePrecision`: eight f32 lanes,
    /// f64 sums and particles).
    pub precision: String,
    /// Threads.
    pub threads: usize,
    /// Steps per repetition.
    pub steps: usize,
    /// Fluid particle-steps per second.
    pub particle_steps_per_s: Stats,
    /// Wall seconds per particle-step (ns), median.
    pub ns_per_particle_step: f64,
    /// Pair interactions per second in the pair pass (fluid × neighbours / pair-pass time).
    pub pairs_per_s: f64,
    /// Fractions of the step (median repetition): neighbour search, ghosts, density/EOS,
    /// pair pass, integration and the rest.
    pub split: Split,
    /// On the 2-thread row: the speed-up over one thread, from the ratio of each pair of
    /// adjacent repetitions (1 thread, then 2), so that a change in the machine's load
    /// between repetitions cancels; `None` on the 1-thread row.
    pub speed_up: Option<Stats>,
}

/// Fractions of a step's wall time.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Split {
    /// Cell-list builds and re-sorts.
    pub neighbours: f64,
    /// Ghost generation.
    pub ghosts: f64,
    /// Summation density, EOS, gradients.
    pub density: f64,
    /// Pair pass.
    pub pairs: f64,
    /// Integration, time-step criteria, health checks.
    pub other: f64,
}

impl Split {
    fn of(r: &Rep) -> Split {
        let t = r.wall_s.max(1e-12);
        Split {
            neighbours: r.neighbours_s / t,
            ghosts: r.ghosts_s / t,
            density: r.density_s / t,
            pairs: r.pairs_s / t,
            other: (r.wall_s - r.neighbours_s - r.ghosts_s - r.density_s - r.pairs_s).max(0.0) / t,
        }
    }
}

/// A size to measure.
#[derive(Clone, Copy, Debug)]
pub struct Case {
    /// `--only` name, e.g. `throughput/2d-1e5`.
    pub name: &'static str,
    /// Dimension.
    pub dim: usize,
    /// About this many fluid particles.
    pub target: f64,
}

/// The sizes measured: 10^4–10^6 for scaling, plus the peers' case sizes (DualSPHysics'
/// 2D dam break has 21,001 particles, its 3D one 171,496; PySPH's 2D 25,153).
pub fn cases(quick: bool) -> Vec<Case> {
    let c = |name, dim, target| Case { name, dim, target };
    let mut v = vec![
        c("throughput/2d-1e4", 2, 1e4),
        c("throughput/2d-peer", 2, 2.1e4),
        c("throughput/2d-1e5", 2, 1e5),
        c("throughput/3d-peer", 3, 1.7e5),
    ];
    if !quick {
        v.push(c("throughput/2d-1e6", 2, 1e6));
        v.push(c("throughput/3d-1e5", 3, 1e5));
        v.push(c("throughput/3d-1e6", 3, 1e6));
    }
    v
}

/// Measures every case with 1 and 2 threads (repetitions interleaved between the pools so
/// both see the same machine state).
pub fn run(quick: bool, reps: usize, wanted: &(dyn Fn(&str) -> bool + Sync)) -> Result<Vec<ThroughputRow>, String> {
    let mut rows = Vec::new();
    for Case { name, dim, target } in cases(quick) {
        if !wanted(name) {
            continue;
        }
        // Each case in f64, then with the single-precision pair pass.
        if dim == 2 {
            let (d, mut s) = dam_2d(target)?;
            rows.extend(measure(&mut s, name, ("2D", "Wendland C2"), d.h_over_dx, reps)?);
            let (d, mut s) = dam_2d_single(target)?;
            rows.extend(measure(&mut s, name, ("2D", "Wendland C2"), d.h_over_dx, reps)?);
        } else {
            let (d, mut s) = dam_3d(target)?;
            rows.extend(measure(&mut s, name, ("3D", "cubic spline"), d.h_over_dx, reps)?);
            let (d, mut s) = dam_3d_single(target)?;
            rows.extend(measure(&mut s, name, ("3D", "cubic spline"), d.h_over_dx, reps)?);
        }
    }
    Ok(rows)
}

/// Steps per repetition: about `work` particle-steps (a second or two), at least 3.
pub fn steps_for(n: usize, dim: usize) -> usize {
    let work = if dim == 2 { 4e6 } else { 6e5 };
    ((work / n as f64).round() as usize).clamp(3, 400)
}

/// The 2D throughput scene at about `target` fluid particles: the dam break with the
/// DualSPHysics settings (Wendland C2, h = 1.41 dx).
pub type Dam2 = Solver<DVec2, WendlandC2, Tait, FullTerms<DVec2>, Walls<DVec2>>;
/// The 3D throughput scene (cubic spline, h = 1.73 dx).
pub type Dam3 = Solver<DVec3, CubicSpline, Tait, FullTerms<DVec3>, Walls<DVec3>>;

/// [`Dam2`] with the single-precision pair pass.
pub type Dam2Single = Solver<DVec2, WendlandC2, Tait, SinglePrecision<FullTerms<DVec2>>, Walls<DVec2>>;
/// [`Dam3`] with the single-precision pair pass.
pub type Dam3Single = Solver<DVec3, CubicSpline, Tait, SinglePrecision<FullTerms<DVec3>>, Walls<DVec3>>;

/// Builds [`Dam2Single`]: [`dam_2d`]'s scene, its terms computed in f32.
pub fn dam_2d_single(target: f64) -> Result<(DamBreak, Dam2Single), String> {
    let d = DamBreak::for_particles(target, 2, 1.41);
    let terms = SinglePrecision(d.full_terms::<DVec2>()?);
    let s = solver(&d, DamBreak::EXTENT_2D, true, terms, d.walls_2d::<WendlandC2>()?)?;
    Ok((d, s))
}

/// Builds [`Dam3Single`].
pub fn dam_3d_single(target: f64) -> Result<(DamBreak, Dam3Single), String> {
    let d = DamBreak::for_particles(target, 3, 1.73);
    let terms = SinglePrecision(d.full_terms::<DVec3>()?);
    let s = solver(&d, DamBreak::EXTENT_3D, true, terms, d.walls_3d::<CubicSpline>()?)?;
    Ok((d, s))
}

/// Builds [`Dam2`] (shared by the throughput cases and `cargo xtask profile`).
pub fn dam_2d(target: f64) -> Result<(DamBreak, Dam2), String> {
    let d = DamBreak::for_particles(target, 2, 1.41);
    let s = solver(&d, DamBreak::EXTENT_2D, true, d.full_terms::<DVec2>()?, d.walls_2d::<WendlandC2>()?)?;
    Ok((d, s))
}

/// Builds [`Dam3`].
pub fn dam_3d(target: f64) -> Result<(DamBreak, Dam3), String> {
    let d = DamBreak::for_particles(target, 3, 1.73);
    let s = solver(&d, DamBreak::EXTENT_3D, true, d.full_terms::<DVec3>()?, d.walls_3d::<CubicSpline>()?)?;
    Ok((d, s))
}

fn measure<V, K, T, G>(
    s: &mut Solver<V, K, Tait, T, G>,
    case: &str,
    (dim, kernel): (&str, &str),
    h_over_dx: f64,
    reps: usize,
) -> Result<Vec<ThroughputRow>, String>
where
    V: Vector,
    K: PairKernel<V>,
    T: PairTerm<V>,
    G: GhostSource<V>,
{
    let n = s.particles().n_fluid();
    let steps = steps_for(n, V::DIM);
    let precision = if T::SINGLE { "f32" } else { "f64" };
    let pools = [pool(1)?, pool(2)?];
    // Warm-up: first evaluation, buffers sized, caches and page tables touched.
    pools[1].install(|| time_steps(s, 2))?;
    let mut reps_by_pool: [Vec<Rep>; 2] = [Vec::new(), Vec::new()];
    for _ in 0..reps {
        for (k, p) in pools.iter().enumerate() {
            let r = p.install(|| time_steps(s, steps))?;
            reps_by_pool[k].push(r);
        }
    }
    let nbrs = neighbours_per_particle(s);
    let ghosts = s.particles().len() - n;
    // Repetition k of one thread and repetition k of two ran back to back.
    let paired: Vec<f64> = reps_by_pool[0].iter().zip(&reps_by_pool[1]).map(|(a, b)| a.wall_s / b.wall_s).collect();
    let mut rows = Vec::new();
    for (k, r) in reps_by_pool.iter().enumerate() {
        let rates: Vec<f64> = r.iter().map(|r| n as f64 * steps as f64 / r.wall_s).collect();
        let st = Stats::of(&rates);
        // The repetition closest to the median carries the split.
        let med = r
            .iter()
            .min_by(|a, b| {
                let (ra, rb) = (n as f64 * steps as f64 / a.wall_s, n as f64 * steps as f64 / b.wall_s);
                (ra - st.median).abs().total_cmp(&(rb - st.median).abs())
            })
            .copied()
            .unwrap_or_default();
        let pairs = n as f64 * nbrs * med.evaluations as f64 / med.pairs_s.max(1e-12);
        rows.push(ThroughputRow {
            case: case.into(),
            dim: dim.into(),
            kernel: kernel.into(),
            h_over_dx,
            precision: precision.into(),
            particles: n,
            ghosts,
            neighbours: nbrs,
            threads: k + 1,
            steps,
            particle_steps_per_s: st,
            ns_per_particle_step: 1e9 / st.median,
            pairs_per_s: pairs,
            split: Split::of(&med),
            speed_up: (k == 1).then(|| Stats::of(&paired)),
        });
        eprintln!(
            "  {dim} {kernel} h/dx = {h_over_dx} {precision}: N = {n}, {} thread(s): {:.2} M particle-steps/s (min {:.2}, max {:.2}), {:.0} neighbours, pair pass {:.0}%",
            k + 1,
            st.median / 1e6,
            st.min / 1e6,
            st.max / 1e6,
            nbrs,
            100.0 * Split::of(&med).pairs
        );
    }
    Ok(rows)
}
