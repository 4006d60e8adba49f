//! The dam break from its scene file, run by `sph run`'s own path (the file's choices
//! dispatched once to the solver compiled in the `sph` library), against the same set-up
//! built in Rust (the solver's types named here, compiled into this example): the cost per
//! step of the runtime choice (docs page `scene-files.md` §6).
//!
//! ```sh
//! cargo run --release -p sph --example scene_vs_rust -- [DX] [END] [ROUNDS]
//! ```
//!
//! One rayon thread; the two runs alternate, `ROUNDS` times; medians and the range of the
//! per-round ratios are printed.

use sph::dispatch::scene_solver;
use sph::run::{Mode, Outcome, RunOptions, run_scene};
use sph_core::glam::DVec2;
use sph_core::kernel::WendlandC2;
use sph_core::terms::{FourtakasDiffusion, MonaghanViscosity};
use std::path::Path;
use std::time::Instant;

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg =
        |k: usize, default: f64| args.get(k).map_or(Ok(default), |a| a.parse::<f64>().map_err(|e| format!("{a}: {e}")));
    let (dx, end, rounds) = (arg(0, 0.0125)?, arg(1, 0.1)?, arg(2, 5.0)? as usize);
    rayon::ThreadPoolBuilder::new().num_threads(1).build_global().map_err(|e| e.to_string())?;
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/dam-break-2d.toml");
    // Snapshots at the start and the end only, no checkpoint: the file's run writes two
    // snapshots inside its timed loop, the Rust run none.
    let sets = [
        format!("scheme.dx={dx}"),
        format!("scene.end_time={end}"),
        format!("output.interval={end}"),
        "output.checkpoint_every=1000".to_string(),
    ];
    let scene = sph::load_file(Path::new(file), &sets).map_err(|e| e.to_string())?;
    let out = std::env::temp_dir().join("sph-scene-vs-rust");
    let from_file = || -> Result<(u64, f64), String> {
        let options = RunOptions { out: out.clone(), progress: false, interrupt: Default::default(), stop_after: None };
        match run_scene(&scene, Mode::Run, options).map_err(|e| e.to_string())?.map_err(|e| e.to_string())? {
            Outcome::Finished { steps, seconds, .. } => Ok((steps, seconds)),
            other => Err(format!("{other:?}")),
        }
    };
    let in_rust = || -> Result<(u64, f64), String> {
        let (mut solver, _) =
            scene_solver::<DVec2, WendlandC2, MonaghanViscosity<false>, (), FourtakasDiffusion<DVec2>>(&scene)
                .map_err(|e| e.to_string())?;
        let start = Instant::now();
        while solver.step_towards(end).map_err(|e| e.to_string())?.is_some() {}
        Ok((solver.step_count(), start.elapsed().as_secs_f64()))
    };
    let (mut file_ms, mut rust_ms, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    for round in 0..rounds {
        let (a, b) = if round % 2 == 0 {
            let a = from_file()?;
            (a, in_rust()?)
        } else {
            let b = in_rust()?;
            (from_file()?, b)
        };
        if a.0 != b.0 {
            return Err(format!("the runs took {} and {} steps", a.0, b.0));
        }
        let (fa, fb) = (1e3 * a.1 / a.0 as f64, 1e3 * b.1 / b.0 as f64);
        println!("round {round}: scene file {fa:.3} ms/step, Rust {fb:.3} ms/step ({} steps)", a.0);
        file_ms.push(fa);
        rust_ms.push(fb);
        ratios.push(fa / fb);
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (lo, hi) = ratios.iter().fold((f64::INFINITY, 0.0f64), |(l, h), &r| (l.min(r), h.max(r)));
    println!(
        "median: scene file {:.3} ms/step, Rust {:.3} ms/step; ratio median {:.4} (rounds {lo:.4}–{hi:.4})",
        median(&mut file_ms),
        median(&mut rust_ms),
        median(&mut ratios)
    );
    Ok(())
}
