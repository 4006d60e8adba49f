//! `cargo xtask profile CASE`: a fixed number of steps of one throughput case on a pool of a
//! chosen size, with no repetitions or warm-up beyond one step, so that a run under
//! `valgrind --tool=callgrind` stays short and its instruction counts can be divided by the
//! pair count printed at the end (instructions per pair of the pair pass).

use super::measure::{neighbours_per_particle, pool};
use super::throughput::{cases, dam_2d, dam_2d_single, dam_3d, dam_3d_single};
use sph_core::eos::EquationOfState;
use sph_core::kernel::PairKernel;
use sph_core::terms::PairTerm;
use sph_core::{GhostSource, Solver, Vector};

/// Runs `steps` steps of the throughput case whose name contains `case` (or of the unused-terms
/// benchmark's `unused-lean` / `unused-morris` scene, or the r–z step's `rz-fluid` /
/// `rz-plane` / `rz-solid`) on `threads` threads.
pub fn run(case: &str, steps: usize, threads: usize) -> Result<bool, String> {
    let pool = pool(threads)?;
    // The lean and lean + Morris scenes of the unused-terms benchmark (2D, quick size).
    if case == "unused-lean" || case == "unused-morris" {
        use super::unused::{dam, laminar, lean_terms};
        use crate::scenes::dam_setup::{DamBreak, solver};
        use sph_core::kernel::WendlandC2;
        let d = dam(true);
        let (ext, walls, base) = (DamBreak::EXTENT_2D, d.walls_2d::<WendlandC2>()?, lean_terms());
        return pool.install(|| {
            if case == "unused-lean" {
                steps_of(&mut solver::<_, WendlandC2, _, _>(&d, ext, true, base, walls)?, case, steps)?;
            } else {
                let terms = (base.0, base.1, laminar()?);
                steps_of(&mut solver::<_, WendlandC2, _, _>(&d, ext, true, terms, walls)?, case, steps)?;
            }
            Ok(true)
        });
    }
    // The r–z fluid and the 2D fluid on the same points and neighbours (`bench --only rz-step`).
    if case == "rz-solid" {
        let mut s = super::rz::solid(256)?;
        return pool.install(|| steps_of(&mut s, case, steps)).map(|()| true);
    }
    if case == "rz-fluid" || case == "rz-plane" {
        let (mut rz, mut pl) = super::rz::solvers(256)?;
        return pool
            .install(
                || {
                    if case == "rz-fluid" { steps_of(&mut rz, case, steps) } else { steps_of(&mut pl, case, steps) }
                },
            )
            .map(|()| true);
    }
    // `CASE-f32`: the case with the single-precision pair pass.
    let (case, single) = match case.strip_suffix("-f32") {
        Some(c) => (c, true),
        None => (case, false),
    };
    let Some(c) = cases(false).into_iter().find(|c| c.name.contains(case)) else {
        return Err(format!("no throughput case matches `{case}`"));
    };
    pool.install(|| match (c.dim, single) {
        (2, false) => steps_of(&mut dam_2d(c.target)?.1, c.name, steps),
        (2, true) => steps_of(&mut dam_2d_single(c.target)?.1, c.name, steps),
        (_, false) => steps_of(&mut dam_3d(c.target)?.1, c.name, steps),
        (_, true) => steps_of(&mut dam_3d_single(c.target)?.1, c.name, steps),
    })?;
    Ok(true)
}

fn steps_of<V, K, E, T, G, M>(s: &mut Solver<V, K, E, T, G, M>, name: &str, steps: usize) -> Result<(), String>
where
    V: Vector,
    K: PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V>,
    G: GhostSource<V>,
    M: sph_core::material::Material<V>,
{
    // One step first, so the buffers are sized before the measured ones.
    s.step(None).map_err(|e| e.to_string())?;
    s.reset_phase_times();
    measured_steps(s, steps)?;
    let n = s.particles().n_fluid();
    let nbrs = neighbours_per_particle(s);
    let t = s.phase_times();
    eprintln!(
        "{name}: N = {n}, {steps} steps, {} evaluations, {nbrs:.2} neighbours per particle, {:.4e} pairs in the measured steps",
        t.evaluations,
        n as f64 * nbrs * t.evaluations as f64
    );
    // Wall time of the measured steps, split by phase (the figures to compare between two
    // binaries run alternately; callgrind's instruction counts are the steadier measure).
    let total = t.total().as_secs_f64();
    let ms = |d: std::time::Duration| 1e3 * d.as_secs_f64() / steps.max(1) as f64;
    eprintln!(
        "{name}: {:.3} M particle-steps/s; per step {:.3} ms: pairs {:.3}, neighbours {:.3}, ghosts {:.3}, density+EOS {:.3}, other {:.3}",
        n as f64 * steps as f64 / total / 1e6,
        ms(t.total()),
        ms(t.pairs),
        ms(t.neighbours),
        ms(t.ghosts),
        ms(t.density),
        ms(t.other)
    );
    // The state's bits, so that two builds can be compared for bit-identical results.
    eprintln!("{name}: state fingerprint {:016x}", fingerprint(s.particles()));
    Ok(())
}

/// FNV-1a over the bits of every fluid particle's id, position, velocity, density and
/// energy, in storage order: equal fingerprints mean bitwise equal states (to a hash).
fn fingerprint<V: Vector>(p: &sph_core::Particles<V>) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut eat = |x: u64| {
        for b in x.to_le_bytes() {
            h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    };
    for k in 0..p.n_fluid() {
        eat(p.id[k]);
        for a in 0..V::DIM {
            eat(p.x[k].get(a).to_bits());
            eat(p.v[k].get(a).to_bits());
        }
        eat(p.rho[k].to_bits());
        eat(p.u[k].to_bits());
    }
    h
}

/// The measured steps, in a function of their own so that
/// `valgrind --tool=callgrind --toggle-collect='*measured_steps*'` counts only them.
#[inline(never)]
fn measured_steps<V, K, E, T, G, M>(s: &mut Solver<V, K, E, T, G, M>, steps: usize) -> Result<(), String>
where
    V: Vector,
    K: PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V>,
    G: GhostSource<V>,
    M: sph_core::material::Material<V>,
{
    for _ in 0..steps {
        s.step(None).map_err(|e| e.to_string())?;
    }
    Ok(())
}
