//! A distributed run's output folder, laid out as `sph run`'s (the names of
//! `sph::run::{SCENE_COPY, LOG, SERIES, CHECKPOINT}`): the scene file with its overrides
//! (`scene.toml`), `sph.log`, `series.csv`, the snapshots and their `.pvd`, and
//! `checkpoint.bin` every `output.checkpoint_every` snapshots (`sph`'s checkpoint format), so
//! that `sph-mpi resume DIR` (or `mpirun -np N sph resume DIR`) continues the run on any
//! number of ranks with the bits of the uninterrupted one.

use crate::comm::Comm;
use crate::distributed::{DistError, agree};
use sph::run::{CHECKPOINT, LOG, SCENE_COPY, SERIES};
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// The run's log in a folder: written by rank 0, a line each output time.
///
/// Explained in [docs: distributed.md §5](sph-docs:distributed.html#5-determinism-and-failures).
#[derive(Debug)]
pub struct RunLog {
    dir: PathBuf,
    file: Option<std::fs::File>,
}

impl RunLog {
    /// A fresh run in `dir` (which rank 0 creates): writes the scene file's `text` and
    /// starts the log with `header`. Collective.
    pub fn create<C: Comm + ?Sized>(comm: &C, dir: &Path, text: &str, header: &str) -> Result<Self, DistError> {
        let file = on_rank_zero(comm, dir, || {
            std::fs::create_dir_all(dir)?;
            // A folder used before: its series and checkpoint are not this run's.
            for stale in [SERIES, CHECKPOINT] {
                match std::fs::remove_file(dir.join(stale)) {
                    Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(e),
                    _ => {}
                }
            }
            sph::vtk::write_atomic(&dir.join(SCENE_COPY), text.as_bytes())?;
            let mut log = std::fs::File::create(dir.join(LOG))?;
            writeln!(log, "{header}")?;
            Ok(log)
        })?;
        Ok(Self { dir: dir.to_path_buf(), file })
    }

    /// The log of the run in `dir`, resumed after `frames` snapshots: `series.csv` keeps
    /// its header and the rows of those snapshots (a row written after the checkpoint
    /// would otherwise appear twice), the log says where it resumed. Collective.
    pub fn resume<C: Comm + ?Sized>(comm: &C, dir: &Path, frames: u64, said: &str) -> Result<Self, DistError> {
        let file = on_rank_zero(comm, dir, || {
            let series = dir.join(SERIES);
            if series.exists() {
                sph::run::keep_series_rows(&series, frames)?;
            }
            let mut log = std::fs::OpenOptions::new().create(true).append(true).open(dir.join(LOG))?;
            writeln!(log, "{said}")?;
            Ok(log)
        })?;
        Ok(Self { dir: dir.to_path_buf(), file })
    }

    /// Appends `line` (on rank 0). Collective.
    pub fn line<C: Comm + ?Sized>(&mut self, comm: &C, line: &str) -> Result<(), DistError> {
        let written = self.file.as_mut().map_or(Ok(()), |f| writeln!(f, "{line}"));
        agree(comm, written.map_err(|e| format!("{}: {e}", self.dir.join(LOG).display())))
    }
}

/// Runs `f` on rank 0 and agrees on its outcome; the other ranks get `None`.
fn on_rank_zero<C: Comm + ?Sized, T>(
    comm: &C,
    dir: &Path,
    f: impl FnOnce() -> std::io::Result<T>,
) -> Result<Option<T>, DistError> {
    let done = if comm.rank() == 0 { f().map(Some) } else { Ok(None) };
    agree(comm, done.map_err(|e| format!("{}: {e}", dir.display())))
}
