//! `sph`: run a scene file, check it, resume a run, list or write the example scenes, print
//! the scene format's JSON schema. Docs page `scene-files.md`. Under `mpirun` a run is
//! distributed (`launcher.rs`, docs page `distributed.md`).

mod launcher;

use clap::{Parser, Subcommand};
use sph::run::{Mode, Outcome, RunOptions, run_scene};
use sph::{Scene, SceneError, examples, load_file, load_str};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

#[derive(Parser)]
#[command(name = "sph", version, about = "Smoothed particle hydrodynamics from a scene file")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run a scene: VTK snapshots (open the .pvd in ParaView), series.csv, checkpoints.
    Run {
        /// The scene file (TOML).
        scene: PathBuf,
        /// Output folder (default: out/NAME).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Rayon threads (default: the scene's, else all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Override a key of the file: `--set scheme.dx=0.01` (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Check a scene: validate it, build it, and print particle counts, h, c0, the time
    /// step, and the estimated steps and run time.
    Check {
        /// The scene file.
        scene: PathBuf,
        /// Override a key of the file (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Also report the partition of a distributed run on this many ranks (`mpirun -np
        /// N sph run`): each rank's cell layers, fluid and halo particles at the start.
        #[arg(long)]
        ranks: Option<usize>,
    },
    /// Continue a run from its output folder's last checkpoint (bitwise the run it was).
    Resume {
        /// The output folder of the run.
        dir: PathBuf,
        /// Rayon threads.
        #[arg(long)]
        threads: Option<usize>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// List the example scenes, or write them to a folder.
    Examples {
        /// Write every example scene here.
        #[arg(long)]
        write: Option<PathBuf>,
    },
    /// Print the JSON schema of the scene format (for an editor's completion and checks).
    Schema,
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The run's own thread pool: `n` threads (default all cores). The run goes inside it
/// (`ThreadPool::install`), so the loop's thread is one of the pool's workers and a pass
/// starts on it without a hand-over: from outside (the global pool) every parallel pass
/// woke a worker and waited for it on a futex, about half of a small scene's run time (the
/// 672-particle cantilever on one thread: 1.9× faster inside; docs benchmarks.md, "The pool
/// the run is in").
fn pool(n: Option<usize>) -> Result<rayon::ThreadPool, String> {
    if n == Some(0) {
        return Err("--threads 0: give at least 1".into());
    }
    rayon::ThreadPoolBuilder::new().num_threads(n.unwrap_or(0)).build().map_err(|e| e.to_string())
}

/// The Ctrl-C flag: the run stops at its next step with a snapshot and a checkpoint.
fn interrupt() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    let f = flag.clone();
    // A second handler cannot be installed (only in tests): the run then has no Ctrl-C stop.
    let _ = ctrlc::set_handler(move || f.store(true, std::sync::atomic::Ordering::Relaxed));
    flag
}

fn run(cli: Cli) -> Result<ExitCode, String> {
    let e = |e: SceneError| e.to_string();
    match cli.cmd {
        Cmd::Run { scene: path, out, threads: t, sets, quiet } => {
            let scene = load_file(&path, &sets).map_err(e)?;
            let out = out.unwrap_or_else(|| Path::new("out").join(&scene.file.scene.name));
            if let Some((variable, value)) = launcher::launched_by_mpi() {
                return launcher::run_distributed(
                    (variable, &value),
                    &path,
                    &out,
                    &sets,
                    t.or(scene.file.scene.threads),
                );
            }
            pool(t.or(scene.file.scene.threads))?.install(|| go(&scene, Mode::Run, out, quiet))
        }
        Cmd::Resume { dir, threads: t, quiet } => {
            if let Some((variable, value)) = launcher::launched_by_mpi() {
                return launcher::resume_distributed((variable, &value), &dir, t);
            }
            let scene = load_file(&dir.join(sph::run::SCENE_COPY), &[]).map_err(e)?;
            pool(t.or(scene.file.scene.threads))?.install(|| go(&scene, Mode::Resume, dir, quiet))
        }
        Cmd::Check { scene: path, sets, ranks } => {
            if ranks == Some(0) {
                return Err("--ranks 0: give at least 1".into());
            }
            let scene = load_file(&path, &sets).map_err(e)?;
            let options =
                RunOptions { out: PathBuf::new(), progress: false, interrupt: Arc::default(), stop_after: None };
            // In the pool the run would have, so that its two timed steps are the run's.
            let pool = pool(scene.file.scene.threads)?;
            let checked = pool.install(|| run_scene(&scene, Mode::Check, options));
            match checked.map_err(e)? {
                Ok(Outcome::Checked(s)) => {
                    let total: usize = s.blocks.iter().sum();
                    println!("{}: valid", scene.file.scene.name);
                    println!("  fluid particles {total} (blocks {:?}), ghosts {}", s.blocks, s.ghosts);
                    println!("  kernel {}, h = {:.4e}, c0 = {}", s.kernel, s.h, s.c0);
                    println!(
                        "  time step {:.3e}: about {:.0} steps to t = {}",
                        s.dt, s.steps, scene.file.scene.end_time
                    );
                    println!("  estimated run time {:.0} s on {} threads", s.seconds, pool.current_num_threads());
                    if let Some(ranks) = ranks {
                        launcher::check_partition(&path, &sets, ranks)?;
                    }
                    Ok(ExitCode::SUCCESS)
                }
                Ok(other) => Err(format!("unexpected outcome {other:?}")),
                Err(x) => Err(x.to_string()),
            }
        }
        Cmd::Examples { write } => {
            match write {
                None => {
                    for (name, text) in examples::ALL {
                        let description = load_str(text, name, Path::new("."), &[])
                            .map(|s| s.file.scene.description.unwrap_or_default())
                            .unwrap_or_default();
                        println!("{name:28} {description}");
                    }
                }
                Some(dir) => {
                    std::fs::create_dir_all(&dir).map_err(|x| format!("{}: {x}", dir.display()))?;
                    for (name, text) in examples::ALL {
                        let path = dir.join(name);
                        std::fs::write(&path, text).map_err(|x| format!("{}: {x}", path.display()))?;
                        println!("wrote {}", path.display());
                    }
                }
            }
            Ok(ExitCode::SUCCESS)
        }
        Cmd::Schema => {
            let schema = schemars::schema_for!(sph::spec::SceneFile);
            println!("{}", serde_json::to_string_pretty(&schema).map_err(|x| x.to_string())?);
            Ok(ExitCode::SUCCESS)
        }
    }
}

fn go(scene: &Scene, mode: Mode, out: PathBuf, quiet: bool) -> Result<ExitCode, String> {
    let options = RunOptions { out: out.clone(), progress: !quiet, interrupt: interrupt(), stop_after: None };
    let outcome = run_scene(scene, mode, options).map_err(|x| x.to_string())?.map_err(|x| x.to_string())?;
    match outcome {
        Outcome::Finished { steps, frames, seconds } => {
            let pvd = out.join(format!("{}.pvd", scene.file.scene.name));
            println!("done: {steps} steps, {frames} snapshots in {seconds:.1} s; open {} in ParaView", pvd.display());
            Ok(ExitCode::SUCCESS)
        }
        Outcome::Interrupted { time } => {
            eprintln!("interrupted at t = {time}; the state is checkpointed: `sph resume {}` continues", out.display());
            Ok(ExitCode::from(130))
        }
        Outcome::Checked(_) => Ok(ExitCode::SUCCESS),
    }
}
