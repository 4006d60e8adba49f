//! `cargo xtask`: the runner of the sph workspace.
//!
//! - `verify`: convergence studies with asserted orders (quick by default, `--full` for
//!   the long ones), writing `target/verify/report.{json,md}` and one SVG plot per study;
//! - `run`: built-in scenes (dam breaks, a wave-maker flap) with CSV output;
//! - `bench`: throughput, scaling, run time against error, cost of unused terms;
//! - `profile`: a few steps of one throughput case, for callgrind;
//! - `docs`: build the mdBook and the API docs (`--check`: links, pages, study ids, the API
//!   docs' links to the book);
//! - `proptest`: every property test of the workspace with a large case count;
//! - `stress`: robustness cases with documented bounds, writing `target/stress/report.{json,md}`;
//! - `figures`: the book's figures (convergence plots, Pareto fronts) from quick runs, into
//!   `docs/src/figures/`.

mod bench;
mod doc_links;
mod docs;
mod docs_render;
mod exact;
mod figures;
mod gallery;
mod proptest_runner;
mod scenes;
mod stress;
mod studies;
mod verify;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "xtask", about = "Runner for the sph workspace")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run the convergence studies and assert their observed orders.
    Verify {
        /// Only studies whose id contains this pattern.
        #[arg(long)]
        only: Option<String>,
        /// Add the long studies and resolutions.
        #[arg(long)]
        full: bool,
        /// List the study ids and exit.
        #[arg(long)]
        list: bool,
        /// Output directory (default target/verify).
        #[arg(long)]
        out: Option<std::path::PathBuf>,
    },
    /// Build the docs site into target/docs (`--check`: check links, pages and study ids only).
    Docs {
        /// Check without building.
        #[arg(long)]
        check: bool,
        /// Build, then open pages in headless Chromium: no missing image, no KaTeX error;
        /// screenshots in target/docs-render/.
        #[arg(long, conflicts_with = "check")]
        render: bool,
    },
    /// Run a built-in scene (`--list` lists them).
    Run {
        /// Scene name.
        scene: Option<String>,
        /// List the scenes.
        #[arg(long)]
        list: bool,
        /// Particles across the scene's reference length (≥ 1).
        #[arg(long, value_parser = at_least_one)]
        resolution: Option<usize>,
        /// Output directory (default target/scenes/SCENE).
        #[arg(long)]
        out: Option<std::path::PathBuf>,
        /// Simulated end time (finite, > 0).
        #[arg(long, value_parser = positive_time)]
        t_end: Option<f64>,
    },
    /// Benchmarks: throughput, scaling, run time against error, cost of unused terms, the
    /// ring kernel's pair cost (`target/bench/report.{json,md}` and plots).
    Bench {
        /// A run of a few minutes (fewer sizes and repetitions).
        #[arg(long)]
        quick: bool,
        /// Only sections whose name contains this pattern.
        #[arg(long)]
        only: Option<String>,
        /// Output directory (default target/bench).
        #[arg(long)]
        out: Option<std::path::PathBuf>,
        /// A DualSPHysics build (the DEST of `../shared/peers/build-dualsphysics.sh`): its
        /// dam breaks run interleaved with ours, and the report gives the ratios.
        #[arg(long)]
        dualsphysics: Option<std::path::PathBuf>,
    },
    /// Run a fixed number of steps of one throughput case (for `valgrind --tool=callgrind`).
    Profile {
        /// A throughput case name, or part of it (e.g. `2d-peer`), or `unused-lean` / `unused-morris`
        /// (two scenes of the unused-terms benchmark).
        case: String,
        /// Steps after the first.
        #[arg(long, default_value_t = 5)]
        steps: usize,
        /// Rayon threads (≥ 1).
        #[arg(long, default_value_t = 1, value_parser = at_least_one)]
        threads: usize,
    },
    /// Run every property test of the workspace with a large case count (release mode).
    Proptest {
        /// Cases per property test.
        #[arg(long, default_value_t = 10_000)]
        cases: u32,
        /// Only tests whose name contains this pattern.
        #[arg(long)]
        only: Option<String>,
        /// Replay with this RNG seed.
        #[arg(long)]
        seed: Option<u64>,
    },
    /// Regenerate the book's figures from quick runs into docs/src/figures (sections
    /// `verify`: a convergence plot per study; `bench`: Pareto fronts and scaling; `stress`;
    /// `gallery`: pictures and animations of the shipped scenes).
    Figures {
        /// Only sections whose name contains this pattern.
        #[arg(long)]
        only: Option<String>,
    },
    /// Run the stress cases (time-step limits, long runs, disorder, extremes, axis,
    /// divergence, determinism) and assert their documented bounds.
    Stress {
        /// The CI sizes (about two minutes on two cores).
        #[arg(long)]
        quick: bool,
        /// Only cases whose id contains this pattern.
        #[arg(long)]
        only: Option<String>,
        /// Output directory (default target/stress).
        #[arg(long)]
        out: Option<std::path::PathBuf>,
    },
}

/// A count flag: an integer ≥ 1 (clap names the flag in its error).
fn at_least_one(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        Ok(_) => Err("must be at least 1".into()),
        Err(e) => Err(format!("not a whole number ({e})")),
    }
}

/// A time flag: a finite number > 0 (a NaN end time would never be reached).
fn positive_time(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(t) if t.is_finite() && t > 0.0 => Ok(t),
        Ok(t) => Err(format!("must be finite and > 0, got {t}")),
        Err(e) => Err(format!("not a number ({e})")),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.cmd {
        Cmd::Verify { only, full, list, out } => verify::run(only.as_deref(), full, list, out),
        Cmd::Docs { check, render } => docs::run(check)
            .and_then(|ok| if render && ok { docs_render::run(&verify::workspace_root()) } else { Ok(ok) }),
        Cmd::Run { scene, list, resolution, out, t_end } => scenes::run(scene.as_deref(), list, resolution, out, t_end),
        Cmd::Bench { quick, only, out, dualsphysics } => bench::run(quick, only.as_deref(), out, dualsphysics),
        Cmd::Profile { case, steps, threads } => bench::profile::run(&case, steps, threads),
        Cmd::Proptest { cases, only, seed } => proptest_runner::run(cases, only.as_deref(), seed),
        Cmd::Stress { quick, only, out } => stress::run(quick, only.as_deref(), out),
        Cmd::Figures { only } => figures::run(only.as_deref()),
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Cli;
    use clap::Parser;

    #[test]
    fn a_nan_end_time_is_refused_not_run_forever() {
        // `--t-end nan` used to start a run that no clock reaches (it ran until it diverged).
        let err = Cli::try_parse_from(["xtask", "run", "dam-break-2d", "--t-end", "nan"]).err().unwrap().to_string();
        assert!(err.contains("--t-end") && err.contains("finite"), "{err}");
        assert!(Cli::try_parse_from(["xtask", "run", "dam-break-2d", "--t-end=-1"]).is_err());
        assert!(Cli::try_parse_from(["xtask", "run", "dam-break-2d", "--t-end", "0.5"]).is_ok());
    }

    #[test]
    fn counts_below_one_are_refused_with_the_flag_named() {
        // `--resolution 0` used to fail deep in the set-up naming an internal `r0` = inf.
        let err = Cli::try_parse_from(["xtask", "run", "dam-break-2d", "--resolution", "0"]).err().unwrap().to_string();
        assert!(err.contains("--resolution") && err.contains("at least 1"), "{err}");
        let err = Cli::try_parse_from(["xtask", "profile", "2d-peer", "--threads", "0"]).err().unwrap().to_string();
        assert!(err.contains("--threads"), "{err}");
    }
}
