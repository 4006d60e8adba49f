//! The cost of what a scene does not use. Terms are composed by type, once per scene, so a
//! term a scene leaves out is not in the compiled loop at all; gravity and walls are
//! optional values checked once per step. This section measures, on one 2D dam break, the
//! cost of each optional part when it is on (its ratio to the lean scene), and the cost of
//! the ways of turning things off that are not "leave it out": an empty `Walls` instead of
//! `NoGhosts`, and driving the solver through a boxed per-step dispatch as a scene runner
//! that picks terms from a file would. Those ratios should be 1 within the noise.

use super::measure::{Stats, pool};
use crate::scenes::dam_setup::DamBreak;
use serde::Serialize;
use sph_core::eos::Tait;
use sph_core::kernel::WendlandC2;
use sph_core::terms::{
    Continuity, FourtakasDiffusion, MonaghanViscosity, MorrisViscosity, PairTerm, Pressure, SigmaTwo,
};
use sph_core::{GhostSource, NoGhosts, Solver};
use sph_walls::{GhostDensity, Walls};
use std::time::Instant;

/// One variant's cost per step relative to its reference.
#[derive(Clone, Debug, Serialize)]
pub struct UnusedRow {
    /// What was changed.
    pub variant: String,
    /// What it is compared with.
    pub reference: String,
    /// Wall seconds per step (median, min, max over repetitions).
    pub seconds_per_step: Stats,
    /// Median cost per step over the reference's median.
    pub ratio: f64,
    /// Whether the ratio should be 1 (a switched-off part): then `ratio ≤ 1 + tolerance`
    /// is the target.
    pub should_be_free: bool,
}

/// Relative tolerance for "costs nothing measurable" (the machines are noisy).
pub const TOLERANCE: f64 = 0.05;

type Runner = Box<dyn FnMut(usize) -> Result<f64, String> + Send>;

/// A runner timing `steps` steps of a solver, through one boxed call per repetition.
fn runner<T, G>(mut s: Solver<glam::DVec2, WendlandC2, Tait, T, G>) -> Runner
where
    T: PairTerm<glam::DVec2> + 'static,
    G: GhostSource<glam::DVec2> + 'static,
{
    Box::new(move |steps| {
        let t0 = Instant::now();
        for _ in 0..steps {
            s.step(None).map_err(|e| e.to_string())?;
        }
        Ok(t0.elapsed().as_secs_f64() / steps as f64)
    })
}

/// A runner that dispatches every step through a trait object (`dyn Step`), as a scene
/// runner choosing its solver at run time does.
fn dyn_runner<T, G>(s: Solver<glam::DVec2, WendlandC2, Tait, T, G>) -> Runner
where
    T: PairTerm<glam::DVec2> + 'static,
    G: GhostSource<glam::DVec2> + 'static,
{
    trait Step {
        fn step(&mut self) -> Result<(), String>;
    }
    impl<T: PairTerm<glam::DVec2>, G: GhostSource<glam::DVec2>> Step for Solver<glam::DVec2, WendlandC2, Tait, T, G> {
        fn step(&mut self) -> Result<(), String> {
            Solver::step(self, None).map(|_| ()).map_err(|e| e.to_string())
        }
    }
    let mut boxed: Box<dyn Step + Send> = Box::new(s);
    Box::new(move |steps| {
        let t0 = Instant::now();
        for _ in 0..steps {
            std::hint::black_box(&mut boxed).step()?;
        }
        Ok(t0.elapsed().as_secs_f64() / steps as f64)
    })
}

/// Runs the variants interleaved, `reps` repetitions of `steps` steps each, on one thread.
/// The scene every variant starts from (2·10⁴ fluid particles with `quick`, else 10⁵).
pub fn dam(quick: bool) -> DamBreak {
    DamBreak::for_particles(if quick { 2e4 } else { 1e5 }, 2, 1.41)
}

/// The lean scene's terms.
pub fn lean_terms() -> (Continuity<SigmaTwo>, Pressure<SigmaTwo, false>) {
    (Continuity(SigmaTwo), Pressure::<SigmaTwo, false>(SigmaTwo))
}

/// The laminar viscosity the Morris variant adds.
pub fn laminar() -> Result<MorrisViscosity, String> {
    MorrisViscosity::new(1e-6).map_err(|e| e.to_string())
}

pub fn run(quick: bool, reps: usize) -> Result<Vec<UnusedRow>, String> {
    let d = dam(quick);
    let g: glam::DVec2 = d.gravity();
    let c0 = d.c0();
    let base = lean_terms;
    let av = MonaghanViscosity::<false>::new(0.02, 0.0).map_err(|e| e.to_string())?;
    let laminar = laminar()?;
    let diffusion = FourtakasDiffusion::new(0.1, c0, 1.0, 7.0, g).map_err(|e| e.to_string())?;
    let ext = DamBreak::EXTENT_2D;
    let empty_walls =
        Walls::new(2.0, g, GhostDensity::Tait { rho0: 1.0, c0, gamma: 7.0 }).map_err(|e| e.to_string())?;
    let mk = |terms_name: &str| terms_name.to_string();
    let (b0, b1) = base();
    // (name, reference index, should be free, runner)
    let mut variants: Vec<(String, usize, bool, Runner)> = vec![
        (
            mk("lean: continuity + σ=2 pressure, gravity, walls"),
            0,
            false,
            runner(crate::scenes::dam_setup::solver(&d, ext, true, base(), d.walls_2d::<WendlandC2>()?)?),
        ),
        (
            mk("+ artificial viscosity (Monaghan α = 0.02)"),
            0,
            false,
            runner(crate::scenes::dam_setup::solver(&d, ext, true, (b0, b1, av), d.walls_2d::<WendlandC2>()?)?),
        ),
        (
            mk("+ laminar viscosity (Morris)"),
            0,
            false,
            runner(crate::scenes::dam_setup::solver(&d, ext, true, (b0, b1, laminar), d.walls_2d::<WendlandC2>()?)?),
        ),
        (
            mk("+ δ-SPH diffusion (Fourtakas)"),
            0,
            false,
            runner(crate::scenes::dam_setup::solver(&d, ext, true, (b0, b1, diffusion), d.walls_2d::<WendlandC2>()?)?),
        ),
        (
            mk("gravity off (body_force: None)"),
            0,
            true,
            runner(crate::scenes::dam_setup::solver(&d, ext, false, base(), d.walls_2d::<WendlandC2>()?)?),
        ),
        (
            mk("lean, stepped through a per-step dyn dispatch"),
            0,
            true,
            dyn_runner(crate::scenes::dam_setup::solver(&d, ext, true, base(), d.walls_2d::<WendlandC2>()?)?),
        ),
        (
            mk("no walls (NoGhosts)"),
            6,
            false,
            runner(crate::scenes::dam_setup::solver(&d, ext, true, base(), NoGhosts)?),
        ),
        (
            mk("walls off: an empty Walls instead of NoGhosts"),
            6,
            true,
            runner(crate::scenes::dam_setup::solver(&d, ext, true, base(), empty_walls)?),
        ),
    ];
    let steps = if quick { 40 } else { 30 };
    let p1 = pool(1)?;
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); variants.len()];
    p1.install(|| -> Result<(), String> {
        for v in variants.iter_mut() {
            (v.3)(2)?; // warm-up
        }
        for _ in 0..reps {
            for (k, v) in variants.iter_mut().enumerate() {
                times[k].push((v.3)(steps)?);
            }
        }
        Ok(())
    })?;
    let stats: Vec<Stats> = times.iter().map(|t| Stats::of(t)).collect();
    let rows = variants
        .iter()
        .enumerate()
        .map(|(k, v)| UnusedRow {
            variant: v.0.clone(),
            reference: variants[v.1].0.clone(),
            seconds_per_step: stats[k],
            ratio: stats[k].median / stats[v.1].median,
            should_be_free: v.2,
        })
        .collect::<Vec<_>>();
    for r in &rows {
        eprintln!(
            "  {:52} {:.3} ms/step  ×{:.3} vs {}",
            r.variant,
            1e3 * r.seconds_per_step.median,
            r.ratio,
            r.reference
        );
    }
    Ok(rows)
}
