//! `cargo xtask run SCENE`: built-in scenes with progress, time series and snapshots.
//!
//! Output goes to `--out DIR` (default `target/scenes/SCENE`): a time-series CSV written and
//! flushed row by row, and particle snapshots `snap_NNNN.csv` (header `x,y[,z],vx,vy[,vz],rho,p,m`).
//! A run that fails (a diverging state) stops with the error; everything written before it
//! stays readable, and the state at the last output time is written as `last_good.csv`.

mod column_collapse;
mod dam_break;
pub mod dam_setup;
mod flap;

use indicatif::{ProgressBar, ProgressStyle};
use sph_core::eos::EquationOfState;
use sph_core::kernel::PairKernel;
use sph_core::terms::PairTerm;
use sph_core::{GhostSource, Particles, Solver, Vector};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Options common to every scene.
#[derive(Clone, Debug)]
pub struct SceneOptions {
    /// Particles across the scene's reference length.
    pub resolution: Option<usize>,
    /// Output directory.
    pub out: PathBuf,
    /// Simulated end time (the scene's default when `None`).
    pub t_end: Option<f64>,
}

/// A built-in scene.
pub struct Scene {
    /// Name on the command line.
    pub name: &'static str,
    /// One line.
    pub description: &'static str,
    /// Runs it.
    pub run: fn(&SceneOptions) -> Result<(), String>,
}

/// Every scene.
pub fn all() -> Vec<Scene> {
    vec![dam_break::DAM_BREAK_2D, dam_break::DAM_BREAK_3D, flap::FLAP_2D, column_collapse::COLUMN_COLLAPSE_RZ]
}

/// `cargo xtask run`: lists the scenes or runs one.
pub fn run(
    name: Option<&str>,
    list: bool,
    resolution: Option<usize>,
    out: Option<PathBuf>,
    t_end: Option<f64>,
) -> Result<bool, String> {
    let scenes = all();
    if list || name.is_none() {
        for s in &scenes {
            println!("{:16} {}", s.name, s.description);
        }
        return Ok(true);
    }
    let name = name.unwrap_or_default();
    let scene = scenes.iter().find(|s| s.name == name).ok_or_else(|| format!("no scene `{name}` (try --list)"))?;
    let out = out.unwrap_or_else(|| crate::verify::workspace_root().join("target/scenes").join(name));
    std::fs::create_dir_all(&out).map_err(|e| format!("creating {}: {e}", out.display()))?;
    (scene.run)(&SceneOptions { resolution, out: out.clone(), t_end })?;
    println!("output in {}", out.display());
    Ok(true)
}

/// Writes the fluid particles as CSV.
pub fn write_snapshot<V: Vector>(path: &Path, p: &Particles<V>) -> Result<(), String> {
    let axes = ["x", "y", "z"];
    let mut s = String::new();
    let head: Vec<String> =
        (0..V::DIM).map(|a| axes[a].to_string()).chain((0..V::DIM).map(|a| format!("v{}", axes[a]))).collect();
    s.push_str(&head.join(","));
    s.push_str(",rho,p,m,id\n");
    for k in 0..p.n_fluid() {
        for a in 0..V::DIM {
            s.push_str(&format!("{},", p.x[k].get(a)));
        }
        for a in 0..V::DIM {
            s.push_str(&format!("{},", p.v[k].get(a)));
        }
        s.push_str(&format!("{},{},{},{}\n", p.rho[k], p.p[k], p.m[k], p.id[k]));
    }
    std::fs::write(path, s).map_err(|e| format!("writing {}: {e}", path.display()))
}

/// A particle snapshot read back from CSV (see [`write_snapshot`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    /// Column names.
    pub columns: Vec<String>,
    /// One row per particle, every value parsed.
    pub rows: Vec<Vec<f64>>,
}

impl Snapshot {
    /// The values of column `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }
}

/// Reads a snapshot written by [`write_snapshot`]; errors on a ragged row or a value that
/// does not parse (so a truncated or corrupted file is caught).
pub fn read_snapshot(path: &Path) -> Result<Snapshot, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("reading {}: {e}", path.display()))?;
    let mut lines = text.lines();
    let columns: Vec<String> =
        lines.next().ok_or_else(|| format!("{}: empty file", path.display()))?.split(',').map(String::from).collect();
    let mut rows = Vec::new();
    for (k, line) in lines.enumerate() {
        let row = line
            .split(',')
            .map(|v| v.parse::<f64>().map_err(|e| format!("{}:{}: `{v}`: {e}", path.display(), k + 2)))
            .collect::<Result<Vec<f64>, String>>()?;
        if row.len() != columns.len() {
            return Err(format!("{}:{}: {} values for {} columns", path.display(), k + 2, row.len(), columns.len()));
        }
        rows.push(row);
    }
    if !text.ends_with('\n') {
        return Err(format!("{}: the last line is not terminated (truncated file?)", path.display()));
    }
    Ok(Snapshot { columns, rows })
}

/// Why [`drive_checked`] stopped early.
#[derive(Debug)]
pub enum DriveError {
    /// Writing the output failed.
    Io(String),
    /// The solver returned an error; the state at the last output time was written to
    /// `last_good`.
    Solver {
        /// The solver's error (for a blow-up, [`sph_core::SphError::Diverged`]).
        error: sph_core::SphError,
        /// Path of `last_good.csv`.
        last_good: PathBuf,
        /// Simulated time of that state.
        last_good_time: f64,
        /// Steps taken by then.
        last_good_step: u64,
    },
}

impl std::fmt::Display for DriveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DriveError::Io(e) => write!(f, "{e}"),
            DriveError::Solver { error, last_good, .. } => {
                write!(f, "{error} (the last good state is in {})", last_good.display())
            }
        }
    }
}

/// Runs `solver` to `t_end`, writing a snapshot every `dt_out` and a time-series row
/// (columns from `series`) after each output interval, with a progress bar.
pub fn drive<V, K, E, T, G>(
    solver: &mut Solver<V, K, E, T, G>,
    t_end: f64,
    dt_out: f64,
    out: &Path,
    header: &str,
    series: impl Fn(&Solver<V, K, E, T, G>) -> String,
) -> Result<(), String>
where
    V: Vector,
    K: PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V>,
    G: GhostSource<V>,
{
    drive_checked(solver, t_end, dt_out, out, header, series, true).map_err(|e| e.to_string())
}

/// [`drive`] with the failure kept as a value, and the progress bar optional.
pub fn drive_checked<V, K, E, T, G>(
    solver: &mut Solver<V, K, E, T, G>,
    t_end: f64,
    dt_out: f64,
    out: &Path,
    header: &str,
    series: impl Fn(&Solver<V, K, E, T, G>) -> String,
    progress: bool,
) -> Result<(), DriveError>
where
    V: Vector,
    K: PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V>,
    G: GhostSource<V>,
{
    let io = DriveError::Io;
    let ts_path = out.join("series.csv");
    let mut ts = std::fs::File::create(&ts_path).map_err(|e| io(format!("creating {}: {e}", ts_path.display())))?;
    writeln!(ts, "t,{header}").map_err(|e| io(e.to_string()))?;
    let bar = if progress { ProgressBar::new(1000) } else { ProgressBar::hidden() };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} t = {msg} [{elapsed_precise} < {eta_precise}]")
            .map_err(|e| io(e.to_string()))?,
    );
    let t0 = Instant::now();
    let mut frame = 0usize;
    let mut next = 0.0;
    loop {
        if solver.time() + 1e-12 >= next {
            write_snapshot(&out.join(format!("snap_{frame:04}.csv")), solver.particles()).map_err(io)?;
            writeln!(ts, "{},{}", solver.time(), series(solver)).map_err(|e| io(e.to_string()))?;
            ts.flush().map_err(|e| io(e.to_string()))?;
            frame += 1;
            // A multiple of the interval, not a sum of them: the output times do not drift.
            next = frame as f64 * dt_out;
        }
        if solver.time() >= t_end * (1.0 - 1e-12) {
            break;
        }
        let target = next.min(t_end);
        let last_good = solver.particles().clone();
        let (last_good_time, last_good_step) = (solver.time(), solver.step_count());
        let result = solver.run_until(target, |s| {
            let frac = s.time() / t_end;
            bar.set_position((1000.0 * frac) as u64);
            let sps = s.step_count() as f64 / t0.elapsed().as_secs_f64().max(1e-9);
            bar.set_message(format!("{:.4} / {t_end} ({:.0} steps/s)", s.time(), sps));
        });
        if let Err(error) = result {
            bar.abandon();
            // The state at the last output time, before the failing interval.
            let path = out.join("last_good.csv");
            write_snapshot(&path, &last_good).map_err(io)?;
            return Err(DriveError::Solver { error, last_good: path, last_good_time, last_good_step });
        }
    }
    bar.finish_with_message(format!(
        "{t_end} done in {:.1} s, {} steps",
        t0.elapsed().as_secs_f64(),
        solver.step_count()
    ));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;
    use sph_core::{Integrator, ParticleInit, SphError, TimeStepControl};

    #[test]
    fn snapshots_read_back_bit_for_bit() {
        let init: Vec<_> = (0..5)
            .map(|k| ParticleInit {
                x: DVec2::new(0.1 * k as f64 + 1e-17, 1.0 / 3.0),
                v: DVec2::new(-2.5e-300, k as f64),
                m: 0.7,
                rho: 1000.0 + 1.0 / 7.0,
                h: 0.01,
                u: 0.0,
            })
            .collect();
        let p = Particles::from_init(&init).unwrap();
        let dir = std::env::temp_dir().join(format!("sph-snap-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("snap.csv");
        write_snapshot(&path, &p).unwrap();
        let s = read_snapshot(&path).unwrap();
        assert_eq!(s.columns, ["x", "y", "vx", "vy", "rho", "p", "m", "id"]);
        let x = s.column("x").unwrap();
        let vx = s.column("vx").unwrap();
        for k in 0..5 {
            assert_eq!(x[k].to_bits(), p.x[k].x.to_bits());
            assert_eq!(vx[k].to_bits(), p.v[k].x.to_bits());
        }
        // A truncated file is an error, not a shorter snapshot.
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::write(&path, &text[..text.len() - 3]).unwrap();
        assert!(read_snapshot(&path).is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// A blown-up run stops with `Diverged`, writes `last_good.csv` (equal to the last
    /// snapshot) and leaves the earlier snapshots and the series readable.
    #[test]
    fn a_diverging_run_keeps_its_output_and_writes_the_last_good_state() {
        let dir = std::env::temp_dir().join(format!("sph-diverge-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let ts = TimeStepControl { cfl: 3.0, ..Default::default() };
        let mut s = crate::stress::scenes::dam_solver(10, Integrator::Leapfrog, ts).unwrap();
        let n = s.particles().n_fluid();
        let r =
            drive_checked(&mut s, 4.0, 0.05, &dir, "e", |s| s.particles().fluid_kinetic_energy().to_string(), false);
        let Err(DriveError::Solver { error, last_good, last_good_time, last_good_step }) = r else {
            panic!("expected a solver failure, got {r:?}");
        };
        match error {
            SphError::Diverged { step, time, id, field, .. } => {
                assert_eq!(step, s.step_count());
                assert_eq!(time, s.time());
                assert!(s.particles().index_of(id).is_some(), "{id}");
                assert!(["x", "v", "rho", "p"].contains(&field), "{field}");
                assert!(step > last_good_step && time > last_good_time);
            }
            other => panic!("expected Diverged, got {other:?}"),
        }
        let good = read_snapshot(&last_good).unwrap();
        assert_eq!(good.rows.len(), n);
        assert!(good.rows.iter().flatten().all(|v| v.is_finite()));
        let frames: Vec<_> = (0..).map(|k| dir.join(format!("snap_{k:04}.csv"))).take_while(|p| p.exists()).collect();
        assert!(!frames.is_empty());
        for f in &frames {
            assert_eq!(read_snapshot(f).unwrap().rows.len(), n);
        }
        assert_eq!(std::fs::read(&last_good).unwrap(), std::fs::read(frames.last().unwrap()).unwrap());
        let series = std::fs::read_to_string(dir.join("series.csv")).unwrap();
        assert_eq!(series.lines().count(), frames.len() + 1);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
