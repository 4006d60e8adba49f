//! `mpirun -np N sph run SCENE.toml`: under an MPI launcher the run is distributed, by the
//! `sph-mpi` binary beside this one (docs page `distributed.md` §6).
//!
//! Why a second binary: `sph-mpi` is built on the system's MPI (feature `mpi`), which the
//! default build must not need, and it depends on this crate's library, so `sph` cannot
//! link it. Under a launcher `sph run` replaces itself by `sph-mpi run` with the same scene,
//! output folder and overrides, before anything has initialised MPI; every rank does the
//! same, so the launcher sees the processes it started. `sph resume DIR` becomes `sph-mpi
//! resume DIR` the same way.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

/// The environment variables an MPI launcher sets in every process it starts: Open MPI's
/// `mpirun`, MPICH's and Intel MPI's Hydra (and Slurm's `srun` with PMI-2), PMIx launchers.
const LAUNCHER_VARIABLES: [&str; 3] = ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"];

/// The launcher variable this process was started with, and its value, if any.
///
/// [docs: distributed.md §6](sph-docs:distributed.html#6-running-on-a-cluster).
pub fn launched_by_mpi() -> Option<(&'static str, String)> {
    LAUNCHER_VARIABLES.iter().find_map(|&v| std::env::var(v).ok().map(|value| (v, value)))
}

/// The `sph-mpi` binary: `$SPH_MPI` if set, else `sph-mpi` in this executable's folder
/// (where `cargo build -p sph-mpi --features mpi` and `cargo install` put it).
fn sph_mpi() -> Result<PathBuf, String> {
    if let Some(path) = std::env::var_os("SPH_MPI") {
        return Ok(PathBuf::from(path));
    }
    let exe = std::env::current_exe().map_err(|e| format!("cannot find the sph executable's folder: {e}"))?;
    Ok(exe.with_file_name(format!("sph-mpi{}", std::env::consts::EXE_SUFFIX)))
}

/// The reason a distributed run cannot start (`binary`, failing with `error`), with the way
/// to fix it.
fn missing(binary: &Path, why: &str, error: &std::io::Error) -> String {
    let state = if binary.exists() { format!("cannot be started ({error})") } else { "does not exist".into() };
    format!(
        "{why}: a distributed run needs the sph-mpi binary, and {} {state}; build it there \
         (Open MPI and libclang installed): `cargo build --release -p sph-mpi --features mpi` for \
         target/release (without --release for target/debug), `cargo install --path crates/sph-mpi \
         --features mpi` beside an installed sph; or name it in SPH_MPI",
        binary.display()
    )
}

/// `sph run` under a launcher: becomes `sph-mpi run SCENE --out OUT --set …`, with
/// `--threads N` as the ranks' `RAYON_NUM_THREADS`. Returns only on failure, or (where a
/// process cannot replace itself) with the exit status of `sph-mpi`.
///
/// [docs: distributed.md §6](sph-docs:distributed.html#6-running-on-a-cluster).
pub fn run_distributed(
    launcher: (&str, &str),
    scene: &Path,
    out: &Path,
    sets: &[String],
    threads: Option<usize>,
) -> Result<ExitCode, String> {
    let mut args: Vec<OsString> = vec!["run".into(), scene.into(), "--out".into(), out.into()];
    for s in sets {
        args.extend(["--set".into(), s.into()]);
    }
    hand_over("run", launcher, &args, threads)
}

/// `sph resume DIR` under a launcher: becomes `sph-mpi resume DIR` (a folder a distributed
/// run wrote; its checkpoint is `sph`'s format), with `--threads N` as `RAYON_NUM_THREADS`.
///
/// [docs: distributed.md §5](sph-docs:distributed.html#5-determinism-and-failures).
pub fn resume_distributed(launcher: (&str, &str), dir: &Path, threads: Option<usize>) -> Result<ExitCode, String> {
    hand_over("resume", launcher, &["resume".into(), dir.into()], threads)
}

/// Replaces `sph COMMAND` by `sph-mpi ARGS`, `threads` as `RAYON_NUM_THREADS`.
fn hand_over(
    command: &str,
    (variable, value): (&str, &str),
    args: &[OsString],
    threads: Option<usize>,
) -> Result<ExitCode, String> {
    let binary = sph_mpi()?;
    let why = format!("sph {command} is under an MPI launcher ({variable}={value})");
    let mut mpi = Command::new(&binary);
    mpi.args(args);
    if let Some(n) = threads {
        mpi.env("RAYON_NUM_THREADS", n.to_string());
    }
    replace_by(mpi).map_err(|e| missing(&binary, &why, &e))
}

/// `sph check SCENE --ranks N`: the partition a distributed run starts from, as `sph-mpi
/// check` reports it (one process, no launcher).
///
/// [docs: distributed.md §6](sph-docs:distributed.html#6-running-on-a-cluster).
pub fn check_partition(scene: &Path, sets: &[String], ranks: usize) -> Result<(), String> {
    let binary = sph_mpi()?;
    let mut command = Command::new(&binary);
    command.arg("check").arg(scene).args(["--ranks", &ranks.to_string()]);
    for s in sets {
        command.args(["--set", s]);
    }
    let status = command.status().map_err(|e| missing(&binary, "sph check --ranks", &e))?;
    if status.success() { Ok(()) } else { Err(format!("{} check failed ({status})", binary.display())) }
}

/// Replaces this process by `command` (Unix `exec`): the launcher's process is the one
/// that runs `sph-mpi`. Returns only the error of a failed `exec`.
#[cfg(unix)]
fn replace_by(mut command: Command) -> Result<ExitCode, std::io::Error> {
    use std::os::unix::process::CommandExt;
    Err(command.exec())
}

/// Where a process cannot replace itself: runs `command` as a child and passes its exit
/// status on.
#[cfg(not(unix))]
fn replace_by(mut command: Command) -> Result<ExitCode, std::io::Error> {
    let status = command.status()?;
    Ok(ExitCode::from(status.code().map_or(1, |c| c.clamp(0, 255) as u8)))
}
