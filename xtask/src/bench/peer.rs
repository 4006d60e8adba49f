//! `cargo xtask bench --dualsphysics DIR`: DualSPHysics, built on this machine by
//! `../shared/peers/build-dualsphysics.sh`, run interleaved with our dam break of the same
//! fluid particle count, kernel and h/dx, so that every ratio compares two figures measured
//! minutes apart on one machine. Without `DIR` nothing is compared: a ratio against figures
//! measured on another CPU is not printed (it once read 2.09× where the same-machine ratio
//! was 3.4–3.6×). Docs page `benchmarks.md`, "Against DualSPHysics".

use super::measure::{Stats, pool, time_steps};
use super::throughput::{dam_2d, dam_3d};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::Command;

/// A DualSPHysics case of the build script and our scene of the same size.
#[derive(Clone, Copy, Debug)]
pub struct PeerCase {
    /// `--only` name.
    pub name: &'static str,
    /// The case's path under the build folder (`cases/…`, without extension).
    path: &'static str,
    /// 2 or 3.
    dim: usize,
    /// Steps of one DualSPHysics repetition (`-nsteps`) and of ours.
    steps: usize,
}

/// The build script's three dam breaks (2D at 20,000 and at 10^6 fluid particles, 3D at
/// 128,310); the 10^6 one only without `--quick`.
pub fn cases(quick: bool) -> Vec<PeerCase> {
    let mut v = vec![
        PeerCase { name: "peer/dualsphysics-2d", path: "cases/Val2D_out/CaseDambreakVal2D", dim: 2, steps: 120 },
        PeerCase { name: "peer/dualsphysics-3d", path: "cases/Dam3D_out/CaseDambreak", dim: 3, steps: 12 },
    ];
    if !quick {
        v.insert(
            1,
            PeerCase { name: "peer/dualsphysics-2d-1e6", path: "cases/Big2D_out/CaseDambreakBig2D", dim: 2, steps: 12 },
        );
    }
    v
}

/// One case on one thread count: both codes' cost per step and the ratios.
#[derive(Clone, Debug, Serialize)]
pub struct PeerRow {
    /// Case name.
    pub case: String,
    /// Threads (DualSPHysics' `-ompthreads`, our rayon pool).
    pub threads: usize,
    /// DualSPHysics' fluid particles (`CaseNfluid`).
    pub peer_fluid: usize,
    /// DualSPHysics' particles, boundary included (`CaseNp`).
    pub peer_total: usize,
    /// Our fluid particles (our walls are ghosts, not particles of the case).
    pub ours_fluid: usize,
    /// DualSPHysics' wall milliseconds a step ("Simulation Runtime" / "Steps of simulation").
    pub peer_ms_per_step: Stats,
    /// Ours.
    pub ours_ms_per_step: Stats,
    /// Per fluid particle-step, DualSPHysics' cost over ours: the ratio of each round's pair
    /// of runs (run back to back), so that a change in the machine's load cancels.
    pub ratio_per_fluid: Stats,
    /// The same with DualSPHysics' cost divided by all its particles.
    pub ratio_per_total: Stats,
    /// Best of DualSPHysics' rounds over the best of ours, per fluid particle-step.
    pub ratio_best_per_fluid: f64,
}

/// DualSPHysics' figures of one run, read from its `Run.out`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct PeerRun {
    fluid: usize,
    total: usize,
    runtime_s: f64,
    steps: usize,
}

/// Runs every wanted case, `rounds` rounds of (DualSPHysics, ours) on one thread, then two.
pub fn run(dir: &Path, quick: bool, rounds: usize, wanted: &dyn Fn(&str) -> bool) -> Result<Vec<PeerRow>, String> {
    let bin = dir.join("bin/linux/DualSPHysics5.4CPU_linux64");
    if !bin.is_file() {
        return Err(format!(
            "--dualsphysics {}: no DualSPHysics binary at {} (build it with ../shared/peers/build-dualsphysics.sh SRC {})",
            dir.display(),
            bin.display(),
            dir.display()
        ));
    }
    let scratch = std::env::temp_dir().join(format!("sph-bench-dualsphysics-{}", std::process::id()));
    let mut rows = Vec::new();
    for case in cases(quick).into_iter().filter(|c| wanted(c.name)) {
        let input = dir.join(case.path);
        if !input.with_extension("xml").is_file() {
            return Err(format!(
                "--dualsphysics {}: case {} missing ({}.xml)",
                dir.display(),
                case.name,
                input.display()
            ));
        }
        // A first, short run tells the case's particle counts (and warms the file cache).
        let probe = run_peer(&bin, dir, &input, &scratch, 1, 2)?;
        eprintln!("  {}: DualSPHysics {} fluid / {} total particles", case.name, probe.fluid, probe.total);
        rows.extend(if case.dim == 2 {
            let (_, mut s) = dam_2d(probe.fluid as f64)?;
            compare(&bin, dir, &input, &scratch, case, probe, rounds, &mut s)?
        } else {
            let (_, mut s) = dam_3d(probe.fluid as f64)?;
            compare(&bin, dir, &input, &scratch, case, probe, rounds, &mut s)?
        });
    }
    let _ = std::fs::remove_dir_all(&scratch);
    Ok(rows)
}

#[allow(clippy::too_many_arguments)]
fn compare<V, K, T, G>(
    bin: &Path,
    dir: &Path,
    input: &Path,
    scratch: &Path,
    case: PeerCase,
    probe: PeerRun,
    rounds: usize,
    s: &mut sph_core::Solver<V, K, sph_core::eos::Tait, T, G>,
) -> Result<Vec<PeerRow>, String>
where
    V: sph_core::Vector,
    K: sph_core::kernel::PairKernel<V>,
    T: sph_core::terms::PairTerm<V>,
    G: sph_core::GhostSource<V>,
{
    let n = s.particles().n_fluid();
    let pools = [pool(1)?, pool(2)?];
    pools[1].install(|| time_steps(s, 2))?;
    let mut peer_ms = [Vec::new(), Vec::new()];
    let mut ours_ms = [Vec::new(), Vec::new()];
    for _ in 0..rounds {
        for (k, p) in pools.iter().enumerate() {
            let r = run_peer(bin, dir, input, scratch, k + 1, case.steps)?;
            peer_ms[k].push(1e3 * r.runtime_s / r.steps.max(1) as f64);
            let o = p.install(|| time_steps(s, case.steps))?;
            ours_ms[k].push(1e3 * o.wall_s / case.steps as f64);
        }
    }
    let mut rows = Vec::new();
    for k in 0..2 {
        let per = |peer_n: usize| -> Vec<f64> {
            peer_ms[k].iter().zip(&ours_ms[k]).map(|(p, o)| (p / peer_n as f64) / (o / n as f64)).collect()
        };
        let (ps, os) = (Stats::of(&peer_ms[k]), Stats::of(&ours_ms[k]));
        let row = PeerRow {
            case: case.name.into(),
            threads: k + 1,
            peer_fluid: probe.fluid,
            peer_total: probe.total,
            ours_fluid: n,
            peer_ms_per_step: ps,
            ours_ms_per_step: os,
            ratio_per_fluid: Stats::of(&per(probe.fluid)),
            ratio_per_total: Stats::of(&per(probe.total)),
            ratio_best_per_fluid: (ps.min / probe.fluid as f64) / (os.min / n as f64),
        };
        eprintln!(
            "  {} {} thread(s): DualSPHysics {:.2} ms/step, ours {:.2} ms/step; {:.2}× per fluid particle-step ({:.2}–{:.2}), {:.2}× per total",
            case.name,
            k + 1,
            ps.median,
            os.median,
            row.ratio_per_fluid.median,
            row.ratio_per_fluid.min,
            row.ratio_per_fluid.max,
            row.ratio_per_total.median
        );
        rows.push(row);
    }
    Ok(rows)
}

/// One DualSPHysics run of `steps` steps on `threads` threads, no output files.
fn run_peer(
    bin: &Path,
    dir: &Path,
    input: &Path,
    scratch: &Path,
    threads: usize,
    steps: usize,
) -> Result<PeerRun, String> {
    let out: PathBuf = scratch.join("out");
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).map_err(|e| format!("creating {}: {e}", out.display()))?;
    let status = Command::new(bin)
        .arg(input)
        .arg(&out)
        .arg(format!("-ompthreads:{threads}"))
        .arg(format!("-nsteps:{steps}"))
        .arg("-sv:none")
        .env("LD_LIBRARY_PATH", dir.join("bin/linux"))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .map_err(|e| format!("running {}: {e}", bin.display()))?;
    let log = out.join("Run.out");
    let text = std::fs::read_to_string(&log).map_err(|e| format!("reading {}: {e}", log.display()))?;
    if !status.success() {
        return Err(format!("DualSPHysics on {} failed ({status}); its log: {}", input.display(), log.display()));
    }
    parse_run_out(&text).ok_or_else(|| format!("{}: no particle counts, runtime or step count found", log.display()))
}

/// The integer after `key` on its line, thousands separators skipped.
fn count_after(text: &str, key: &str) -> Option<usize> {
    let rest = &text[text.find(key)? + key.len()..];
    let line = rest.lines().next()?;
    let digits: String =
        line.chars().skip_while(|c| !c.is_ascii_digit()).filter(|c| c.is_ascii_digit() || *c == ',').collect();
    digits.replace(',', "").parse().ok()
}

fn parse_run_out(text: &str) -> Option<PeerRun> {
    let runtime_s = {
        let rest = &text[text.find("Simulation Runtime")?..];
        let line = rest.lines().next()?;
        line.split(':').nth(1)?.split_whitespace().next()?.parse().ok()?
    };
    Some(PeerRun {
        fluid: count_after(text, "CaseNfluid=")?,
        total: count_after(text, "CaseNp=")?,
        runtime_s,
        steps: count_after(text, "Steps of simulation")?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_out_figures_are_read_with_their_thousands_separators() {
        let text = "CaseNp=21,001\nCaseNbound=1,001\nCaseNfluid=20,000\n...\n\
                    Total Runtime....................: 5.120000 sec.\n\
                    Simulation Runtime...............: 4.250000 sec.\n\
                    Steps of simulation..............: 1,234\n";
        assert_eq!(parse_run_out(text), Some(PeerRun { fluid: 20_000, total: 21_001, runtime_s: 4.25, steps: 1234 }));
        assert_eq!(parse_run_out("CaseNp=5\nCaseNfluid=4\n"), None);
    }
}
