//! Running a scene: snapshots (VTK), the time series, checkpoints, the log and the progress
//! bar, and what happens when a run is interrupted or diverges. One loop for `sph run`,
//! `sph resume` and `sph check`.

use crate::build::WallDim;
use crate::checkpoint::{self, RunCheckpoint};
use crate::dispatch::{Job, Parts, SceneWalls};
use crate::load::{Scene, SceneError};
use crate::probes::Probes;
use crate::snapshot_fields::{SnapshotFields, StateArrays};
use crate::vtk;
use indicatif::{ProgressBar, ProgressStyle};
use sph_core::eos::{EquationOfState, Tait};
use sph_core::kernel::PairKernel;
use sph_core::material::Material;
use sph_core::terms::PairTerm;
use sph_core::{Solver, SphError};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// What a run does.
///
/// [docs: scene-files.md §4](sph-docs:scene-files.html#4-checkpoints-resume-interruptions).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// From the start.
    Run,
    /// From the output folder's checkpoint.
    Resume,
    /// Build, evaluate once, time two steps and report.
    Check,
}

/// How a run runs.
///
/// [docs: scene-files.md §4](sph-docs:scene-files.html#4-checkpoints-resume-interruptions).
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// The output folder.
    pub out: PathBuf,
    /// Draw the progress bar.
    pub progress: bool,
    /// Set (by a Ctrl-C handler) to stop at the next step with a snapshot and a checkpoint.
    pub interrupt: Arc<AtomicBool>,
    /// Stop after this many steps, as an interrupt would (for tests).
    pub stop_after: Option<u64>,
}

/// The names of a run folder's files besides its snapshots: the scene file with its
/// overrides (what a resume reads), the checkpoint, the log and the probes' series; a
/// distributed run (`sph-mpi`) writes the same.
///
/// [docs: scene-files.md §4](sph-docs:scene-files.html#4-checkpoints-resume-interruptions).
pub const SCENE_COPY: &str = "scene.toml";
/// The run folder's checkpoint (see [`SCENE_COPY`]).
///
/// [docs: scene-files.md §4](sph-docs:scene-files.html#4-checkpoints-resume-interruptions).
pub const CHECKPOINT: &str = "checkpoint.bin";
/// The run folder's log (see [`SCENE_COPY`]).
///
/// [docs: scene-files.md §4](sph-docs:scene-files.html#4-checkpoints-resume-interruptions).
pub const LOG: &str = "sph.log";
/// The run folder's series of the probes (see [`SCENE_COPY`]).
///
/// [docs: scene-files.md §4](sph-docs:scene-files.html#4-checkpoints-resume-interruptions).
pub const SERIES: &str = "series.csv";

/// Cuts a series file to its header and the rows of the first `snapshots` snapshots (a
/// resume continues after them; a row written after the checkpoint would appear twice).
///
/// [docs: scene-files.md §4](sph-docs:scene-files.html#4-checkpoints-resume-interruptions).
pub fn keep_series_rows(path: &Path, snapshots: u64) -> std::io::Result<()> {
    let text = std::fs::read_to_string(path)?;
    let kept: Vec<&str> = text.lines().take(1 + snapshots as usize).collect();
    vtk::write_atomic(path, format!("{}\n", kept.join("\n")).as_bytes())
}

/// Sets the pressure and sound speed of every fluid particle of a solver that has not
/// stepped yet from its equation of state: the state as built has none until the first
/// evaluation, so the first snapshot and the first row of the probes showed zero pressures
/// (regression test `the_first_row_has_the_pressure_of_the_state_as_built`). The first step
/// recomputes both from the same densities before it uses them, so the run's bits do not
/// change.
///
/// [docs: scene-files.md §3](sph-docs:scene-files.html#3-output-what-paraview-opens).
pub fn initial_pressures<V, K, E, T, G, M>(solver: &mut Solver<V, K, E, T, G, M>)
where
    V: sph_core::Vector,
    K: PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V>,
    G: sph_core::GhostSource<V>,
    M: Material<V>,
{
    if solver.step_count() > 0 {
        return;
    }
    let eos = *solver.eos();
    let p = solver.particles_mut();
    for k in 0..p.n_fluid() {
        p.p[k] = eos.pressure(p.rho[k], p.u[k]);
        p.c[k] = eos.sound_speed(p.rho[k], p.u[k]);
    }
}

/// How a run ended.
///
/// [docs: scene-files.md §4](sph-docs:scene-files.html#4-checkpoints-resume-interruptions).
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// It reached the end time.
    Finished {
        /// Steps taken.
        steps: u64,
        /// Snapshots written.
        frames: u64,
        /// Wall seconds.
        seconds: f64,
    },
    /// It was interrupted; the state at `time` is checkpointed.
    Interrupted {
        /// Simulated time.
        time: f64,
    },
    /// The summary of `sph check`.
    Checked(Summary),
}

/// What `sph check` reports.
///
/// [docs: scene-files.md §4](sph-docs:scene-files.html#4-checkpoints-resume-interruptions).
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Fluid particles per block.
    pub blocks: Vec<usize>,
    /// Ghost particles of the first evaluation.
    pub ghosts: usize,
    /// Smoothing length.
    pub h: f64,
    /// The kernel.
    pub kernel: &'static str,
    /// Reference sound speed.
    pub c0: f64,
    /// The first stable time step.
    pub dt: f64,
    /// About this many steps to the end time.
    pub steps: f64,
    /// About this many seconds of wall time (from two timed steps).
    pub seconds: f64,
}

/// Why a run stopped before its end.
///
/// [docs: scene-files.md §4](sph-docs:scene-files.html#4-checkpoints-resume-interruptions).
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// Writing or reading the output failed.
    #[error("{0}")]
    Io(String),
    /// The output folder's scene no longer matches its checkpoint (`sph resume`).
    #[error("{0}")]
    Resume(String),
    /// The solver stopped (a divergence names the particle and the field); the last
    /// checkpoint is left for `sph resume`.
    #[error(
        "{error}\n  the state at the failure is in {snapshot}; the last checkpoint (t = {checkpoint_time}) is in {dir}: `sph resume {dir}` continues from it"
    )]
    Solver {
        /// The solver's error.
        error: Box<SphError>,
        /// The snapshot of the failing state.
        snapshot: String,
        /// The output folder.
        dir: String,
        /// The time of the last checkpoint.
        checkpoint_time: f64,
    },
}

/// Runs `scene` in `mode`: the one dispatch of `sph run`, `sph resume` and `sph check`, and
/// the one place its 129 solver types are instantiated (a caller in another crate, the binary
/// or a test, calls this plain function and compiles none of them again). The outer error is
/// a scene that cannot be built, the inner one a run that failed.
///
/// [docs: scene-files.md §6](sph-docs:scene-files.html#6-what-the-file-chooses-and-what-it-costs).
pub fn run_scene(scene: &Scene, mode: Mode, options: RunOptions) -> Result<Result<Outcome, RunError>, SceneError> {
    crate::dispatch::dispatch(scene, Runner { mode, options })
}

/// The runner: the [`Job`] of `sph run`, `sph resume` and `sph check`.
///
/// [docs: scene-files.md §4](sph-docs:scene-files.html#4-checkpoints-resume-interruptions).
#[derive(Clone, Debug)]
pub struct Runner {
    /// What to do.
    pub mode: Mode,
    /// How.
    pub options: RunOptions,
}

impl Job for Runner {
    type Output = Result<Outcome, RunError>;
    fn run<V: WallDim, K: PairKernel<V>, T: PairTerm<V>, G: SceneWalls<V>>(
        self,
        scene: &Scene,
        solver: Solver<V, K, Tait, T, G>,
        parts: Parts,
    ) -> Self::Output {
        self.start(scene, solver, parts)
    }
    fn run_medium<V, K, E, T, G, M>(self, scene: &Scene, solver: Solver<V, K, E, T, G, M>, parts: Parts) -> Self::Output
    where
        V: WallDim,
        K: PairKernel<V>,
        E: EquationOfState,
        T: PairTerm<V>,
        G: SceneWalls<V>,
        M: Material<V, State: StateArrays<V>>,
    {
        self.start(scene, solver, parts)
    }
}

impl Runner {
    /// The one loop of every scene's solver, liquid, solid or gas.
    fn start<V, K, E, T, G, M>(
        self,
        scene: &Scene,
        solver: Solver<V, K, E, T, G, M>,
        parts: Parts,
    ) -> Result<Outcome, RunError>
    where
        V: WallDim,
        K: PairKernel<V>,
        E: EquationOfState,
        T: PairTerm<V>,
        G: SceneWalls<V>,
        M: Material<V, State: StateArrays<V>>,
    {
        let run = Run { scene, solver, parts, opts: self.options, frames: 0, next: 0.0, pvd: Vec::new() };
        match self.mode {
            Mode::Check => run.check(),
            Mode::Run => run.go(false),
            Mode::Resume => run.go(true),
        }
    }
}

/// A run in progress.
struct Run<'a, V: WallDim, K: PairKernel<V>, E: EquationOfState, T: PairTerm<V>, G: SceneWalls<V>, M: Material<V>> {
    scene: &'a Scene,
    solver: Solver<V, K, E, T, G, M>,
    parts: Parts,
    opts: RunOptions,
    /// Snapshots written.
    frames: u64,
    /// The next output time.
    next: f64,
    /// The collection's entries.
    pvd: Vec<(f64, String, usize)>,
}

fn io<E: std::fmt::Display>(what: &Path) -> impl Fn(E) -> RunError + '_ {
    move |e| RunError::Io(format!("{}: {e}", what.display()))
}

impl<V, K, E, T, G, M> Run<'_, V, K, E, T, G, M>
where
    V: WallDim,
    K: PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V>,
    G: SceneWalls<V>,
    M: Material<V, State: StateArrays<V>>,
{
    fn interval(&self) -> f64 {
        let s = &self.scene.file;
        s.output.interval.unwrap_or(s.scene.end_time / 50.0)
    }

    fn check(mut self) -> Result<Outcome, RunError> {
        let solver_err = |error: SphError| RunError::Solver {
            error: Box::new(error),
            snapshot: "-".into(),
            dir: "-".into(),
            checkpoint_time: 0.0,
        };
        self.solver.evaluate().map_err(solver_err)?;
        let p = self.solver.particles();
        let ghosts = p.len() - p.n_fluid();
        let h = p.h[0];
        let dt = self.solver.stable_dt().map_err(solver_err)?;
        let t0 = Instant::now();
        for _ in 0..2 {
            self.solver.step(None).map_err(solver_err)?;
            self.follow_density();
        }
        let per_step = t0.elapsed().as_secs_f64() / 2.0;
        let steps = self.scene.file.scene.end_time / dt;
        Ok(Outcome::Checked(Summary {
            blocks: self.parts.counts.clone(),
            ghosts,
            h,
            kernel: self.parts.kernel,
            c0: self.scene.file.sound_speed(),
            dt,
            steps,
            seconds: steps * per_step,
        }))
    }

    fn go(mut self, resume: bool) -> Result<Outcome, RunError> {
        let out = self.opts.out.clone();
        std::fs::create_dir_all(&out).map_err(io(&out))?;
        let probes =
            Probes::new(&self.scene.file, self.solver.particles(), self.solver.ghosts().bodies(), &self.parts.outlines);
        let series_path = out.join(SERIES);
        let mut log = std::fs::OpenOptions::new().create(true).append(true).open(out.join(LOG)).map_err(io(&out))?;
        let mut series;
        if resume {
            let cp: RunCheckpoint<V, M::State> = checkpoint::read(&out.join(CHECKPOINT)).map_err(RunError::Io)?;
            self.solver.restore(&cp.solver).map_err(|e| RunError::Io(e.to_string()))?;
            self.frames = cp.frames;
            self.check_interval(&out)?;
            for k in 0..self.frames {
                self.pvd.extend(self.entries(k, k as f64 * self.interval()));
            }
            self.next = self.frames as f64 * self.interval();
            // The series up to the checkpoint: its header and one row a snapshot.
            keep_series_rows(&series_path, self.frames).map_err(io(&series_path))?;
            series = std::fs::OpenOptions::new().append(true).open(&series_path).map_err(io(&series_path))?;
            writeln!(
                log,
                "resumed at t = {} (step {}, {} snapshots)",
                self.solver.time(),
                self.solver.step_count(),
                self.frames
            )
            .map_err(io(&out))?;
        } else {
            initial_pressures(&mut self.solver);
            vtk::write_atomic(&out.join(SCENE_COPY), self.scene.text.as_bytes()).map_err(io(&out))?;
            series = std::fs::File::create(&series_path).map_err(io(&series_path))?;
            let header = probes.header(V::DIM);
            writeln!(series, "t{}{}", if header.is_empty() { "" } else { "," }, header.join(","))
                .map_err(io(&series_path))?;
            let p = self.solver.particles();
            writeln!(
                log,
                "{}: {} fluid particles in {} blocks, {} kernel, h = {}, c0 = {}, end time {}",
                self.scene.file.scene.name,
                p.n_fluid(),
                self.parts.counts.len(),
                self.parts.kernel,
                p.h[0],
                self.scene.file.sound_speed(),
                self.scene.file.scene.end_time
            )
            .map_err(io(&out))?;
        }
        let t_end = self.scene.file.scene.end_time;
        let bar = if self.opts.progress { ProgressBar::new(1000) } else { ProgressBar::hidden() };
        bar.set_style(
            ProgressStyle::with_template("{bar:40} t = {msg} [{elapsed_precise} < {eta_precise}]")
                .map_err(|e| RunError::Io(e.to_string()))?,
        );
        let (t0, steps0) = (Instant::now(), self.solver.step_count());
        let every = u64::from(self.scene.file.output.checkpoint_every);
        let mut checkpoint_time = self.solver.time();
        loop {
            if self.solver.time() + 1e-12 >= self.next {
                self.snapshot(&out)?;
                let placed = crate::wall_force::placements(self.solver.ghosts().bodies(), self.solver.time());
                let row = probes.values::<V, K>(self.solver.particles(), &placed);
                let cells: Vec<String> =
                    core::iter::once(self.solver.time()).chain(row).map(|v| v.to_string()).collect();
                writeln!(series, "{}", cells.join(",")).map_err(io(&series_path))?;
                series.flush().map_err(io(&series_path))?;
                self.frames += 1;
                // A multiple of the interval, not a sum of them: the output times do not drift.
                self.next = self.frames as f64 * self.interval();
                if self.frames.is_multiple_of(every) {
                    self.checkpoint(&out)?;
                    checkpoint_time = self.solver.time();
                }
                writeln!(
                    log,
                    "t = {}: step {}, snapshot {}",
                    self.solver.time(),
                    self.solver.step_count(),
                    self.frames - 1
                )
                .map_err(io(&out))?;
            }
            if self.solver.time() >= t_end * (1.0 - 1e-12) {
                break;
            }
            let target = self.next.min(t_end);
            loop {
                match self.solver.step_towards(target) {
                    Ok(Some(_)) => self.follow_density(),
                    Ok(None) => break,
                    Err(error) => {
                        bar.abandon();
                        let path = out.join("particles_failed.vtu");
                        self.particles_vtu(&path)?;
                        writeln!(log, "stopped: {error}").map_err(io(&out))?;
                        let (snapshot, dir) = (path.display().to_string(), out.display().to_string());
                        return Err(RunError::Solver { error: Box::new(error), snapshot, dir, checkpoint_time });
                    }
                }
                let s = &self.solver;
                bar.set_position((1000.0 * s.time() / t_end) as u64);
                let sps = (s.step_count() - steps0) as f64 / t0.elapsed().as_secs_f64().max(1e-9);
                bar.set_message(format!("{:.4} / {t_end} ({sps:.0} steps/s)", s.time()));
                let stop = self.opts.stop_after.is_some_and(|n| s.step_count() >= n);
                if self.opts.interrupt.load(Ordering::Relaxed) || stop {
                    bar.abandon();
                    self.checkpoint(&out)?;
                    self.particles_vtu(&out.join("particles_interrupted.vtu"))?;
                    writeln!(log, "interrupted at t = {} (step {})", self.solver.time(), self.solver.step_count())
                        .map_err(io(&out))?;
                    return Ok(Outcome::Interrupted { time: self.solver.time() });
                }
            }
        }
        let seconds = t0.elapsed().as_secs_f64();
        bar.finish_with_message(format!("{t_end} done in {seconds:.1} s, {} steps", self.solver.step_count()));
        writeln!(
            log,
            "finished at t = {} after {} steps, {seconds:.2} s",
            self.solver.time(),
            self.solver.step_count()
        )
        .map_err(io(&out))?;
        Ok(Outcome::Finished { steps: self.solver.step_count(), frames: self.frames, seconds })
    }

    /// The smoothing lengths from the densities, where the scene asks (after every step, as
    /// the shock studies' driver sets them: the next step evaluates afresh with them).
    fn follow_density(&mut self) {
        if let Some(rule) = self.parts.smoothing {
            rule.apply(self.solver.particles_mut());
        }
    }

    /// On resume: the checkpoint's time must follow the last snapshot at the interval of
    /// the folder's `scene.toml` (snapshot `k` at `k × interval`). An edited interval would
    /// otherwise rename the written snapshots' times and, made smaller, write a snapshot for
    /// every missed output time at the checkpoint's time (tens of thousands of files); the
    /// end time may change, the output times may not (regression test
    /// `resume_refuses_a_changed_output_interval`).
    fn check_interval(&self, out: &Path) -> Result<(), RunError> {
        let (t, interval, k) = (self.solver.time(), self.interval(), self.frames as f64);
        let tol = 1e-9 * t.abs().max(interval);
        let last = (k - 1.0).max(0.0) * interval;
        if t + tol >= last && t < k * interval + tol {
            return Ok(());
        }
        Err(RunError::Resume(format!(
            "cannot resume: `output.interval` = {interval} in {}, but the checkpoint at t = {t} follows snapshot {} of the run, which was written at a different interval (about {:.6}); restore `output.interval` (the end time may change, the output times may not)",
            out.join(SCENE_COPY).display(),
            self.frames.saturating_sub(1),
            t / (k - 1.0).max(1.0),
        )))
    }

    /// The collection's entries of snapshot `k` at time `t`.
    fn entries(&self, k: u64, t: f64) -> Vec<(f64, String, usize)> {
        let mut e = vec![(t, format!("particles_{k:05}.vtu"), 0)];
        if !self.parts.outlines.is_empty() {
            e.push((t, format!("walls_{k:05}.vtp"), 1));
        }
        e
    }

    /// The particles, the walls and the collection at the current time.
    fn snapshot(&mut self, out: &Path) -> Result<(), RunError> {
        let k = self.frames;
        let t = self.solver.time();
        self.particles_vtu(&out.join(format!("particles_{k:05}.vtu")))?;
        if !self.parts.outlines.is_empty() {
            self.walls_vtp(&out.join(format!("walls_{k:05}.vtp")), t)?;
        }
        self.pvd.extend(self.entries(k, t));
        let name = &self.scene.file.scene.name;
        let path = out.join(format!("{name}.pvd"));
        vtk::collection(&path, &self.pvd).map_err(io(&path))
    }

    fn checkpoint(&self, out: &Path) -> Result<(), RunError> {
        let path = out.join(CHECKPOINT);
        let cp = RunCheckpoint { solver: self.solver.checkpoint(), frames: self.frames };
        checkpoint::write(&path, &cp).map_err(io(&path))
    }

    fn particles_vtu(&self, path: &Path) -> Result<(), RunError> {
        let p = self.solver.particles();
        let fields = SnapshotFields::new(self.scene.file.output.fields.as_deref(), &self.parts.counts, None)
            .energy(E::NEEDS_ENERGY);
        fields.write(path, p, self.solver.state()).map_err(io(path))
    }

    fn walls_vtp(&self, path: &Path, t: f64) -> Result<(), RunError> {
        let (lines, polys) = crate::build::placed_outlines(self.solver.ghosts().bodies(), &self.parts.outlines, t);
        vtk::walls(path, &lines, &polys).map_err(io(path))
    }
}
