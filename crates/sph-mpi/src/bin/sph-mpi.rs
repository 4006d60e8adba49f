//! `mpirun -np N sph-mpi …`: a distributed run of a scene file or of the Taylor–Green case.

use clap::{Parser, Subcommand};
use sph::Scene;
use sph::build::{WallDim, placed_outlines};
use sph::dispatch::{Job, Medium, Parts, SceneWalls, dispatch};
use sph::probes::Probes;
use sph::run::{CHECKPOINT, SCENE_COPY, SERIES};
use sph::snapshot_fields::{SnapshotFields, StateArrays};
use sph::wall_force::{Placement, placements};
use sph_core::eos::{EquationOfState, Tait};
use sph_core::kernel::PairKernel;
use sph_core::material::Material;
use sph_core::terms::PairTerm;
use sph_core::{GhostSource, Particles, Solver, Vector};
use sph_mpi::folder::RunLog;
use sph_mpi::{Balance, Comm, DistError, Distributed, Mpi, ParallelVtk, agree, cases};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

#[derive(Parser)]
#[command(name = "sph-mpi", version, about = "A distributed sph run: mpirun -np N sph-mpi run SCENE.toml")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Runs a scene file (2D or 3D, whatever kernel, viscosity and density diffusion it
    /// chooses, as `sph run` does).
    Run {
        /// The scene file.
        scene: PathBuf,
        /// Override a key of the file: `--set scheme.dx=0.01` (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        #[command(flatten)]
        common: Common,
    },
    /// Continues the run in an output folder (written by `run --out DIR`) from its last
    /// checkpoint, on any number of ranks: the bits of the uninterrupted run.
    Resume {
        /// The output folder.
        dir: PathBuf,
        #[command(flatten)]
        common: Common,
    },
    /// Reports the partition of a scene on N ranks (in one process, no mpirun needed): each
    /// rank's layers, fluid and halo particles at the start.
    Check {
        /// The scene file.
        scene: PathBuf,
        /// Override a key of the file (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// The ranks to partition for.
        #[arg(long, default_value_t = 4)]
        ranks: usize,
    },
    /// Runs the periodic Taylor–Green vortex on `side²` particles.
    TaylorGreen {
        /// Particles per side.
        #[arg(long, default_value_t = 40)]
        side: usize,
        /// With particle shifting after every step.
        #[arg(long)]
        shifting: bool,
        #[command(flatten)]
        common: Common,
    },
}

#[derive(clap::Args)]
struct Common {
    /// Stop after this many steps (else at the scene's end time).
    #[arg(long)]
    steps: Option<u64>,
    /// Write the final fluid (id, x, v, ρ, P of every particle in id order, as the bits of
    /// each value) to this file, from rank 0.
    #[arg(long)]
    dump: Option<PathBuf>,
    /// What the partition balances at each re-sort: the particles, or their measured cost.
    #[arg(long, value_enum, default_value_t = BalanceArg::Cost)]
    balance: BalanceArg,
    /// Write parallel VTK here (per-rank `.vtu` pieces, a `.pvtu` per output time and a
    /// `.pvd` collection for ParaView), at the scene's output interval.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write a checkpoint of the whole run here at the end (from rank 0; `--restart` takes
    /// it on any number of ranks).
    #[arg(long)]
    checkpoint: Option<PathBuf>,
    /// Continue from this checkpoint (written by `--checkpoint` on any number of ranks).
    #[arg(long)]
    restart: Option<PathBuf>,
    /// Test hook: this rank reads a scene file that does not exist.
    #[arg(long, hide = true)]
    test_bad_input_rank: Option<usize>,
    /// Test hook: this rank's first particle gets a non-finite velocity before the run.
    #[arg(long, hide = true)]
    test_diverge_rank: Option<usize>,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum BalanceArg {
    /// Each particle weighs one.
    Particles,
    /// Each particle weighs its rank's measured compute time per particle.
    Cost,
}

fn main() -> ExitCode {
    let Some((universe, _)) = mpi::initialize_with_threading(mpi::Threading::Funneled) else {
        eprintln!("sph-mpi: MPI could not be initialised");
        return ExitCode::from(2);
    };
    let comm = Arc::new(Mpi::world(universe.world()));
    let cli = Cli::parse();
    // The run inside its own rayon pool with this thread one of its workers
    // (`use_current_thread`): a parallel pass starts on the loop's thread without waking
    // another and waiting for it (the hand-over `sph run`'s pool removed: docs
    // benchmarks.md, "The pool the run is in"), and every MPI call stays on the thread that
    // initialised MPI, as `Funneled` requires. Its size is rayon's default
    // (`RAYON_NUM_THREADS`, else one a core).
    let pool = match rayon::ThreadPoolBuilder::new().use_current_thread().build() {
        Ok(pool) => pool,
        Err(e) => {
            eprintln!("sph-mpi: no thread pool: {e}");
            return ExitCode::from(2);
        }
    };
    let outcome = pool.install(|| match cli.command {
        Command::Run { scene, sets, common } => {
            let path =
                if common.test_bad_input_rank == Some(comm.rank()) { scene.with_extension("missing") } else { scene };
            agree(&*comm, sph::load_file(&path, &sets)).and_then(|s| {
                // The scene's solver, of the file's types (sph's one dispatch per run); a
                // rank whose build fails says so at the point where the others say they built.
                match dispatch(&s, RunJob { comm: &comm, common: &common, resume: false }) {
                    Ok(ran) => ran,
                    Err(e) => agree(&*comm, Err::<(), _>(e)),
                }
            })
        }
        Command::Resume { dir, mut common } => {
            let wrong = common.restart.is_some() || common.out.as_ref().is_some_and(|o| *o != dir);
            let loaded = if wrong {
                Err("resume continues in its own folder from its own checkpoint: give neither --out nor --restart"
                    .into())
            } else {
                sph::load_file(&dir.join(SCENE_COPY), &[]).map_err(|e| e.to_string())
            };
            common.out = Some(dir);
            agree(&*comm, loaded).and_then(|s| {
                match dispatch(&s, RunJob { comm: &comm, common: &common, resume: true }) {
                    Ok(ran) => ran,
                    Err(e) => agree(&*comm, Err::<(), _>(e)),
                }
            })
        }
        Command::Check { scene, sets, ranks } => sph::load_file(&scene, &sets)
            .and_then(|s| dispatch(&s, CheckJob { ranks }))
            .map_err(|e| DistError::Rank { rank: 0, message: e.to_string() })
            .and_then(|checked| checked),
        Command::TaylorGreen { side, shifting, common } => {
            let fields = SnapshotFields::new(None, &[], Some(0));
            let output = Output { name: "taylor-green".into(), interval: 0.02, probes: None, folder: None, fields };
            let none: Option<&WallsOf<sph_core::NoGhosts>> = None;
            agree(&*comm, cases::taylor_green(side, shifting))
                .and_then(|solver| drive(solver, &comm, (1.0, output), &common, none))
        }
    });
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // Every rank has the agreed error; one reports it.
            if comm.rank() == 0 {
                eprintln!("sph-mpi: {e}");
            }
            ExitCode::from(1)
        }
    }
}

/// A distributed run of a scene's solver, whatever types the file chose.
struct RunJob<'a> {
    comm: &'a Arc<Mpi>,
    common: &'a Common,
    /// Continue the output folder's run from its checkpoint.
    resume: bool,
}

impl Job for RunJob<'_> {
    type Output = Result<(), DistError>;

    fn run<V: WallDim, K: PairKernel<V>, T: PairTerm<V>, G: SceneWalls<V>>(
        self,
        scene: &Scene,
        solver: Solver<V, K, Tait, T, G>,
        parts: Parts,
    ) -> Self::Output {
        // Every rank has built its solver (a rank that could not says so in `main`).
        agree(&**self.comm, Ok::<(), String>(()))?;
        let s = &scene.file;
        let end = s.scene.end_time;
        let output = Output {
            name: s.scene.name.clone(),
            interval: s.output.interval.unwrap_or(end / 50.0),
            probes: Some(Probes::new(s, solver.particles(), solver.ghosts().bodies(), &parts.outlines)),
            fields: SnapshotFields::new(s.output.fields.as_deref(), &parts.counts, Some(0)),
            folder: Some(Folder {
                text: scene.text.clone(),
                checkpoint_every: u64::from(s.output.checkpoint_every),
                resume: self.resume,
            }),
        };
        let outlines = parts.outlines;
        let walls = move |w: &G, t| (placed_outlines(w.bodies(), &outlines, t), placements(w.bodies(), t));
        drive(solver, self.comm, (end, output), self.common, Some(&walls))
    }

    fn run_medium<V, K, E, T, G, M>(
        self,
        _scene: &Scene,
        _solver: Solver<V, K, E, T, G, M>,
        parts: Parts,
    ) -> Self::Output
    where
        V: WallDim,
        K: PairKernel<V>,
        E: EquationOfState,
        T: PairTerm<V>,
        G: SceneWalls<V>,
        M: Material<V, State: StateArrays<V>>,
    {
        Err(match parts.medium {
            Medium::Gas => DistError::Unsupported {
                what: "gas scenes",
                why: "a gas's smoothing lengths follow its density, and variable smoothing lengths are not yet distributed (the halo's reach would follow the largest); run it with `sph run` on one machine",
            },
            _ => DistError::Unsupported {
                what: "solid scenes",
                why: "a solid's stress and plastic strain do not yet travel with its particles between ranks or into the halo; run it with `sph run` on one machine",
            },
        })
    }
}

/// The partition report of a scene's solver on `ranks`.
struct CheckJob {
    ranks: usize,
}

impl Job for CheckJob {
    type Output = Result<(), DistError>;

    fn run<V: WallDim, K: PairKernel<V>, T: PairTerm<V>, G: SceneWalls<V>>(
        self,
        scene: &Scene,
        solver: Solver<V, K, Tait, T, G>,
        _parts: Parts,
    ) -> Self::Output {
        check(&scene.file.scene.name, &solver, self.ranks)
    }

    fn run_medium<V, K, E, T, G, M>(
        self,
        scene: &Scene,
        solver: Solver<V, K, E, T, G, M>,
        _parts: Parts,
    ) -> Self::Output
    where
        V: WallDim,
        K: PairKernel<V>,
        E: EquationOfState,
        T: PairTerm<V>,
        G: SceneWalls<V>,
        M: Material<V, State: StateArrays<V>>,
    {
        check(&scene.file.scene.name, &solver, self.ranks)
    }
}

/// Prints the partition of `solver`'s particles on `ranks`.
fn check<V, K, E, T, G, M>(name: &str, solver: &Solver<V, K, E, T, G, M>, ranks: usize) -> Result<(), DistError>
where
    V: Vector,
    K: PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V>,
    G: GhostSource<V>,
    M: Material<V>,
{
    let p = solver.particles();
    let radius = K::CUTOFF * p.h.iter().copied().fold(0.0, f64::max);
    let loads = sph_mpi::model::partition_of(&p.x[..p.n_fluid()], radius, &solver.config().domain, ranks);
    let loads = loads.map_err(|e| DistError::Rank { rank: 0, message: e.to_string() })?;
    println!("{name}: {} fluid particles on {ranks} ranks (slabs of cell layers along the last axis)", p.n_fluid());
    for (r, l) in loads.iter().enumerate() {
        let share = 100.0 * l.fluid as f64 / p.n_fluid() as f64;
        println!(
            "  rank {r}: layers {}..{}, {} fluid ({share:.1} %), {} halo",
            l.layers.start, l.layers.end, l.fluid, l.halo
        );
    }
    Ok(())
}

/// The walls of the inner ghost source `G` placed at a time, for the output.
type WallsOf<G> = dyn Fn(&G, f64) -> (sph_mpi::Walls, Vec<Placement>);

/// What `--out` writes: the collection's name and the simulated time between snapshots.
struct Output {
    name: String,
    interval: f64,
    /// The scene's probes, for `series.csv`.
    probes: Option<Probes>,
    /// A scene's run folder (`--out`): its copy of the scene, log and checkpoints.
    folder: Option<Folder>,
    /// The snapshots' point arrays.
    fields: SnapshotFields,
}

/// A scene's run folder, as `sph run` writes it.
struct Folder {
    /// The scene file with its overrides (the folder's `scene.toml`).
    text: String,
    /// Snapshots between checkpoints.
    checkpoint_every: u64,
    /// Continue from the folder's checkpoint rather than start.
    resume: bool,
}

/// Runs `solver` distributed to `end` (or for `--steps`), writing the snapshots of `--out`,
/// then the checkpoint and the dump.
fn drive<V, K, E, T, G, M>(
    solver: Solver<V, K, E, T, G, M>,
    comm: &Arc<Mpi>,
    (end, output): (f64, Output),
    common: &Common,
    walls: Option<&WallsOf<G>>,
) -> Result<(), DistError>
where
    V: Vector,
    K: PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V>,
    G: GhostSource<V>,
    M: Material<V, State = ()>,
{
    let mut solver = solver;
    sph::run::initial_pressures(&mut solver);
    let mut dist = Distributed::new(solver, comm.clone())?;
    dist.set_balance(match common.balance {
        BalanceArg::Particles => Balance::Particles,
        BalanceArg::Cost => Balance::MeasuredCost,
    });
    if let Some(path) = &common.restart {
        let cp = agree(&**comm, sph::checkpoint::read::<V, ()>(path).map_err(|e| format!("{}: {e}", path.display())))?;
        dist.restore(&cp.solver)?;
    }
    let me = comm.rank();
    // A resumed run: the folder's checkpoint, and the snapshots written before it.
    let resumed = match (&common.out, &output.folder) {
        (Some(dir), Some(f)) if f.resume => {
            let path = dir.join(CHECKPOINT);
            let cp =
                agree(&**comm, sph::checkpoint::read::<V, ()>(&path).map_err(|e| format!("{}: {e}", path.display())))?;
            dist.restore(&cp.solver)?;
            Some(cp.frames)
        }
        _ => None,
    };
    let mut vtk = match (&common.out, resumed) {
        (Some(dir), Some(frames)) => Some(ParallelVtk::resume(&**comm, dir, &output.name, frames, &output.fields)?),
        (Some(dir), None) => Some(ParallelVtk::create(&**comm, dir, &output.name, &output.fields)?),
        (None, _) => None,
    };
    let mut log = match (&common.out, &output.folder, resumed) {
        (Some(dir), Some(_), Some(frames)) => {
            let (t, step) = (dist.solver().time(), dist.solver().step_count());
            let said = format!("resumed at t = {t} (step {step}, {frames} snapshots) on {} ranks", comm.size());
            Some(RunLog::resume(&**comm, dir, frames, &said)?)
        }
        (Some(dir), Some(f), None) => {
            let p = dist.solver().particles();
            let header = format!("{}: {} fluid particles on rank 0, {} ranks", output.name, p.n_fluid(), comm.size());
            Some(RunLog::create(&**comm, dir, &f.text, &header)?)
        }
        _ => None,
    };
    // The next snapshot's index (the first at the start of a fresh run); snapshot `k` is
    // at `k · interval`, the last at the end time.
    let t0 = dist.solver().time();
    let mut frame = resumed.unwrap_or(if t0 == 0.0 { 0 } else { (t0 / output.interval + 1e-9).floor() as u64 + 1 });
    let at_end = |t: f64| t >= end * (1.0 - 1e-12);
    let start = std::time::Instant::now();
    let mut steps = 0u64;
    while common.steps.is_none_or(|n| steps < n) {
        let t_frame = frame as f64 * output.interval;
        let target = if vtk.is_some() && !at_end(t_frame) { t_frame } else { end };
        if dist.step_towards(target)?.is_some() {
            steps += 1;
            if steps == 1 && common.test_diverge_rank == Some(me) {
                dist.poison_first_particle();
            }
            continue;
        }
        let Some(vtk) = &mut vtk else { break };
        let time = dist.solver().time();
        let placed = walls.map(|w| w(dist.solver().ghosts().inner(), time));
        vtk.snapshot(&**comm, dist.solver().particles(), time, placed.as_ref().map(|p| &p.0))?;
        if let (Some(probes), Some(dir)) = (&output.probes, &common.out) {
            let bodies = placed.as_ref().map_or(&[][..], |p| &p.1[..]);
            series(&mut dist, probes, bodies, &dir.join(SERIES))?;
        }
        frame += 1;
        if let (Some(log), Some(dir), Some(f)) = (&mut log, &common.out, &output.folder) {
            let step = dist.solver().step_count();
            log.line(&**comm, &format!("t = {time}: step {step}, snapshot {}", frame - 1))?;
            if frame.is_multiple_of(f.checkpoint_every) {
                write_checkpoint(&mut dist, &dir.join(CHECKPOINT), frame)?;
            }
        }
        if at_end(target) {
            break;
        }
    }
    let wall = start.elapsed().as_secs_f64();
    let n = dist.solver().particles().n_fluid();
    let halo = dist.solver().ghosts().stats();
    if let Some(path) = &common.checkpoint {
        write_checkpoint(&mut dist, path, 0)?;
    }
    let loads = dist.loads();
    let communicated = sph_mpi::gather_all(&**comm, dist.solver().ghosts().communication_time().as_secs_f64());
    let all = dist.gather();
    if me == 0 {
        println!(
            "sph-mpi: {} ranks, {steps} steps to t = {:.6}, {:.3} s; rank 0 holds {n} fluid particles, received {} halo particles",
            comm.size(),
            dist.solver().time(),
            wall,
            halo.received
        );
        let slabs = dist.slabs();
        for (r, (fluid, halo)) in loads.iter().enumerate() {
            let layers = slabs.starts.get(r..r + 2).map_or(String::new(), |s| format!("layers {}..{}", s[0], s[1]));
            let waited = communicated[r];
            let share = 100.0 * waited / wall;
            println!(
                "  rank {r}: {fluid} fluid, {halo} halo, {layers}; {waited:.3} s ({share:.1} %) in the halo's exchanges"
            );
        }
    }
    if let (Some(path), Some(all)) = (&common.dump, all) {
        std::fs::write(path, dump(&all, dist.solver().time(), dist.solver().step_count()))
            .map_err(|e| DistError::Rank { rank: 0, message: format!("{}: {e}", path.display()) })?;
    }
    Ok(())
}

/// Appends the probes' row at the current time to `path` (with the header first), from
/// rank 0 over the whole fluid in the whole set's order: the one-rank run's values, bit for
/// bit. Collective.
fn series<V, K, E, T, G, M, C>(
    dist: &mut Distributed<V, K, E, T, G, M, C>,
    probes: &Probes,
    placed: &[Placement],
    path: &std::path::Path,
) -> Result<(), DistError>
where
    V: Vector,
    K: PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V>,
    G: GhostSource<V>,
    M: Material<V>,
    C: Comm,
{
    use std::io::Write as _;
    let time = dist.solver().time();
    let written = match dist.gather_ordered() {
        None => Ok(()),
        Some(all) => (|| {
            // A fresh folder has no series yet (a fresh run's `RunLog` removes an old one).
            let fresh = !path.exists();
            let mut f = std::fs::OpenOptions::new().create(true).append(true).open(path)?;
            if fresh {
                writeln!(f, "t,{}", probes.header(V::DIM).join(","))?;
            }
            let row: Vec<String> = probes.values::<V, K>(&all, placed).iter().map(|v| format!("{v:e}")).collect();
            writeln!(f, "{time:e},{}", row.join(","))
        })(),
    };
    agree(dist.comm(), written.map_err(|e| format!("{}: {e}", path.display())))
}

/// Writes the whole run's checkpoint to `path` from rank 0 (`frames`: the snapshots
/// before it, for a resume). Collective.
fn write_checkpoint<V, K, E, T, G, M, C>(
    dist: &mut Distributed<V, K, E, T, G, M, C>,
    path: &std::path::Path,
    frames: u64,
) -> Result<(), DistError>
where
    V: Vector,
    K: PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V>,
    G: GhostSource<V>,
    M: Material<V, State = ()>,
    C: Comm,
{
    let cp = dist.checkpoint().map(|solver| sph::checkpoint::RunCheckpoint { solver, frames });
    let written = cp.map_or(Ok(()), |cp| sph::checkpoint::write(path, &cp));
    agree(dist.comm(), written.map_err(|e| format!("{}: {e}", path.display())))
}

/// The dump's bytes: time, the run's step count, particle count, then id, x, v, ρ, P per particle (little-endian).
fn dump<V: Vector>(p: &Particles<V>, time: f64, steps: u64) -> Vec<u8> {
    let mut w = vec![time.to_bits(), steps, p.n_fluid() as u64];
    for k in 0..p.n_fluid() {
        w.push(p.id[k]);
        for a in 0..V::DIM {
            w.extend([p.x[k].get(a).to_bits(), p.v[k].get(a).to_bits()]);
        }
        w.extend([p.rho[k].to_bits(), p.p[k].to_bits()]);
    }
    w.iter().flat_map(|x| x.to_le_bytes()).collect()
}
