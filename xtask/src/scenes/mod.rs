//! `cargo xtask run SCENE`: built-in scenes with progress, time series and snapshots.
//!
//! Output goes to `--out DIR` (default `target/scenes/SCENE`): a time-series CSV written and
//! flushed row by row, and particle snapshots `snap_NNNN.csv` (header `x,y[,z],vx,vy[,vz],rho,p,m`).
//! A run that fails (a diverging state) stops with the error; everything written before it
//! stays readable, and the state at the last output time is written as `last_good.csv`.

mod dam_break;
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
    vec![dam_break::DAM_BREAK_2D, dam_break::DAM_BREAK_3D, flap::FLAP_2D]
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
    let ts_path = out.join("series.csv");
    let mut ts = std::fs::File::create(&ts_path).map_err(|e| format!("creating {}: {e}", ts_path.display()))?;
    writeln!(ts, "t,{header}").map_err(|e| e.to_string())?;
    let bar = ProgressBar::new(1000);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} t = {msg} [{elapsed_precise} < {eta_precise}]")
            .map_err(|e| e.to_string())?,
    );
    let t0 = Instant::now();
    let mut frame = 0usize;
    let mut next = 0.0;
    loop {
        if solver.time() + 1e-12 >= next {
            write_snapshot(&out.join(format!("snap_{frame:04}.csv")), solver.particles())?;
            writeln!(ts, "{},{}", solver.time(), series(solver)).map_err(|e| e.to_string())?;
            ts.flush().map_err(|e| e.to_string())?;
            frame += 1;
            next += dt_out;
        }
        if solver.time() >= t_end * (1.0 - 1e-12) {
            break;
        }
        let target = next.min(t_end);
        let last_good = solver.particles().clone();
        let result = solver.run_until(target, |s| {
            let frac = s.time() / t_end;
            bar.set_position((1000.0 * frac) as u64);
            let sps = s.step_count() as f64 / t0.elapsed().as_secs_f64().max(1e-9);
            bar.set_message(format!("{:.4} / {t_end} ({:.0} steps/s)", s.time(), sps));
        });
        if let Err(e) = result {
            bar.abandon();
            // The state at the last output time, before the failing interval.
            write_snapshot(&out.join("last_good.csv"), &last_good)?;
            return Err(format!("{e} (the last good state is in {})", out.join("last_good.csv").display()));
        }
    }
    bar.finish_with_message(format!(
        "{t_end} done in {:.1} s, {} steps",
        t0.elapsed().as_secs_f64(),
        solver.step_count()
    ));
    Ok(())
}
