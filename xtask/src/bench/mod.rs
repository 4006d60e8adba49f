//! `cargo xtask bench`: throughput, scaling, run time against error, the cost of unused
//! terms and the ring kernel's pair cost, written to `target/bench/report.{json,md}` with
//! SVG plots. Every figure is the median of several repetitions (min and max kept), and
//! every comparison is a ratio measured in the same run. Docs page `benchmarks.md`.

mod measure;
mod pareto;
mod peer;
mod plot;
pub mod profile;
mod ring;
pub mod rz;
mod solid;
mod throughput;
mod unused;

use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// Everything measured, as written to `report.json`.
#[derive(Serialize, Default)]
struct Report {
    quick: bool,
    threads_available: usize,
    wall_s: f64,
    throughput: Vec<throughput::ThroughputRow>,
    unused_terms: Vec<unused::UnusedRow>,
    pareto: Vec<pareto::Problem>,
    ring_kernel: Option<ring::RingCost>,
    solid_step: Vec<solid::SolidRow>,
    rz_step: Vec<rz::RzRow>,
    /// The DualSPHysics build given with `--dualsphysics`, if any.
    dualsphysics: Option<String>,
    peers: Vec<peer::PeerRow>,
}

impl Report {
    fn is_empty(&self) -> bool {
        self.throughput.is_empty()
            && self.unused_terms.is_empty()
            && self.pareto.is_empty()
            && self.ring_kernel.is_none()
            && self.solid_step.is_empty()
            && self.rz_step.is_empty()
            && self.peers.is_empty()
    }
}

/// Runs the benchmark. Targets that are missed are reported (in the summary and the
/// report), not turned into a failure: timings are not pass/fail on a shared machine.
pub fn run(
    quick: bool,
    only: Option<&str>,
    out: Option<PathBuf>,
    dualsphysics: Option<PathBuf>,
) -> Result<bool, String> {
    let out = out.unwrap_or_else(|| crate::verify::workspace_root().join("target/bench"));
    std::fs::create_dir_all(&out).map_err(|e| format!("creating {}: {e}", out.display()))?;
    // `--only P` keeps the cases whose name (`section/case`) contains P.
    let wanted = |name: &str| only.is_none_or(|o| name.contains(o));
    let reps = if quick { 3 } else { 5 };
    let mut report = Report {
        quick,
        threads_available: rayon::current_num_threads(),
        dualsphysics: dualsphysics.as_ref().map(|d| d.display().to_string()),
        ..Default::default()
    };
    let t0 = Instant::now();
    if throughput::cases(quick).iter().any(|c| wanted(c.name)) {
        eprintln!("throughput (dam break, full step):");
        report.throughput = throughput::run(quick, reps, &wanted)?;
    }
    if wanted("unused-terms") {
        eprintln!("cost of what a scene does not use (2D dam break, 1 thread):");
        report.unused_terms = unused::run(quick, 2 * reps + 1)?;
    }
    if pareto::CASES.iter().any(|c| wanted(c)) {
        eprintln!("run time against error (1 thread):");
        report.pareto = pareto::run(quick, &wanted)?;
    }
    if wanted("ring-kernel") {
        eprintln!("ring kernel pair cost (1 thread):");
        report.ring_kernel = Some(ring::run(quick, reps.max(5))?);
    }
    if wanted("solid-step") {
        eprintln!("the solid step against the fluid step (1 and 2 threads):");
        report.solid_step = solid::run(quick, reps)?;
    }
    if wanted("rz-step") {
        eprintln!("the r–z step against the 2D step, same points and neighbours (1 and 2 threads):");
        report.rz_step = rz::run(quick, reps)?;
    }
    if let Some(dir) = &dualsphysics
        && peer::cases(quick).iter().any(|c| wanted(c.name))
    {
        eprintln!("against DualSPHysics, interleaved (1 and 2 threads):");
        report.peers = peer::run(dir, quick, if quick { 2 } else { 3 }, &wanted)?;
    }
    if report.is_empty() {
        return Err(format!(
            "no benchmark case matches `{}` (cases: {}, unused-terms, {}, ring-kernel, solid-step, rz-step, and with --dualsphysics {})",
            only.unwrap_or_default(),
            throughput::cases(false).iter().map(|c| c.name).collect::<Vec<_>>().join(", "),
            pareto::CASES.join(", "),
            peer::cases(false).iter().map(|c| c.name).collect::<Vec<_>>().join(", ")
        ));
    }
    report.wall_s = t0.elapsed().as_secs_f64();
    let json = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
    std::fs::write(out.join("report.json"), json).map_err(|e| e.to_string())?;
    let md = markdown(&report);
    std::fs::write(out.join("report.md"), &md).map_err(|e| e.to_string())?;
    plot::scaling(&out, &report.throughput).map_err(|e| format!("plot: {e}"))?;
    for p in &report.pareto {
        plot::pareto(&out, p).map_err(|e| format!("plot: {e}"))?;
    }
    println!("{md}");
    eprintln!("bench done in {:.0} s; report in {}", report.wall_s, out.display());
    Ok(true)
}

fn markdown(r: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# cargo xtask bench{}\n\n{} threads available; total {:.0} s. Medians of {} repetitions (min–max in brackets).\n",
        if r.quick { " --quick" } else { "" },
        r.threads_available,
        r.wall_s,
        if r.quick { 3 } else { 5 }
    );
    if !r.throughput.is_empty() {
        let _ = writeln!(
            s,
            "## Throughput (dam break, full step: neighbours, ghosts, continuity, EOS, σ = 2 momentum, AV, δ-SPH, leapfrog)\n"
        );
        let _ = writeln!(
            s,
            "| case | kernel | h/dx | pair pass | fluid N | ghosts | neighbours | threads | M particle-steps/s | ns/particle-step | M pairs/s (pair pass) | neighbours % | ghosts % | density+EOS % | pairs % | other % |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
        for t in &r.throughput {
            let st = t.particle_steps_per_s;
            let sp = t.split;
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {:.1} | {} | {:.2} ({:.2}–{:.2}) | {:.0} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} |",
                t.case,
                t.kernel,
                t.h_over_dx,
                t.precision,
                t.particles,
                t.ghosts,
                t.neighbours,
                t.threads,
                st.median / 1e6,
                st.min / 1e6,
                st.max / 1e6,
                t.ns_per_particle_step,
                t.pairs_per_s / 1e6,
                100.0 * sp.neighbours,
                100.0 * sp.ghosts,
                100.0 * sp.density,
                100.0 * sp.pairs,
                100.0 * sp.other
            );
        }
        let _ = writeln!(s, "\n### Scaling\n");
        for (dim, precision) in [("2D", "f64"), ("2D", "f32"), ("3D", "f64"), ("3D", "f32")] {
            for threads in [1, 2] {
                let rows: Vec<_> = r
                    .throughput
                    .iter()
                    .filter(|t| t.dim == dim && t.threads == threads && t.precision == precision)
                    .collect();
                if rows.len() >= 2 {
                    let (lo, hi) = rows.iter().fold((f64::MAX, f64::MIN), |a, t| {
                        (a.0.min(t.ns_per_particle_step), a.1.max(t.ns_per_particle_step))
                    });
                    let _ = writeln!(
                        s,
                        "- {dim} {precision}, {threads} thread(s): cost per particle-step varies by {:.0}% over N = {}–{} (target ≤ 25%).",
                        100.0 * (hi / lo - 1.0),
                        rows.iter().map(|t| t.particles).min().unwrap_or(0),
                        rows.iter().map(|t| t.particles).max().unwrap_or(0)
                    );
                }
            }
            for t2 in r.throughput.iter().filter(|t| t.dim == dim && t.threads == 2 && t.precision == precision) {
                if let Some(sp) = t2.speed_up {
                    let _ = writeln!(
                        s,
                        "- {} {precision}: speed-up 1 → 2 threads {:.2}× ({:.2}–{:.2}; the ratios of adjacent repetitions) (target ≥ 1.8×).",
                        t2.case, sp.median, sp.min, sp.max
                    );
                }
            }
        }
        for t32 in r.throughput.iter().filter(|t| t.precision == "f32") {
            let f64_row =
                r.throughput.iter().find(|t| t.precision == "f64" && t.case == t32.case && t.threads == t32.threads);
            if let Some(t64) = f64_row {
                let _ = writeln!(
                    s,
                    "- {}, {} thread(s): the f32 pair pass {:.2}× the f64 step's throughput (medians; the pair pass alone {:.2}×).",
                    t32.case,
                    t32.threads,
                    t32.particle_steps_per_s.median / t64.particle_steps_per_s.median,
                    t32.pairs_per_s / t64.pairs_per_s
                );
            }
        }
        let _ = writeln!(
            s,
            "\nTargets: ≥ 3× DualSPHysics per thread in 2D, ≥ 2× in 3D (aim 4× and 3×). Our particle counts are fluid particles only; the peers' include their boundary particles.\n"
        );
    }
    peer_markdown(&mut s, r);
    if !r.solid_step.is_empty() {
        let _ = writeln!(s, "## The solid step against the fluid step (periodic lattice, quintic h = Δ)\n");
        let _ = writeln!(s, "| case | threads | variant | N | ns/particle-step | × fluid |");
        let _ = writeln!(s, "|---|---|---|---|---|---|");
        for row in &r.solid_step {
            let st = row.ns_per_particle_step;
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {:.0} ({:.0}–{:.0}) | {:.2} |",
                row.case, row.threads, row.variant, row.particles, st.median, st.min, st.max, row.ratio_to_fluid
            );
        }
        let _ = writeln!(s);
    }
    if !r.rz_step.is_empty() {
        let _ = writeln!(s, "## The r–z step against the 2D step (same points, same neighbours)\n");
        let _ = writeln!(
            s,
            "| rings | threads | neighbours r–z / 2D | r–z ns/particle-step | 2D ns/particle-step | r–z / 2D |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|");
        for row in &r.rz_step {
            let _ = writeln!(
                s,
                "| {0}×{0} ({1}) | {2} | {3:.1} / {4:.1} | {5} | {6} | **{7:.2}×** ({8:.2}–{9:.2}) |",
                row.rings_across,
                row.particles,
                row.threads,
                row.neighbours[0],
                row.neighbours[1],
                row.rz_ns.show(0),
                row.plane_ns.show(0),
                row.ratio.median,
                row.ratio.min,
                row.ratio.max
            );
        }
        let _ = writeln!(
            s,
            "\nTarget (issue 24): the r–z step at most 1.5× the 2D step of the same particle and neighbour count.\n"
        );
    }
    if !r.unused_terms.is_empty() {
        let _ = writeln!(s, "## Cost of what a scene does not use (2D dam break, 1 thread)\n");
        let _ = writeln!(s, "| variant | ms/step | ratio | against | target |");
        let _ = writeln!(s, "|---|---|---|---|---|");
        for u in &r.unused_terms {
            let target = if u.should_be_free {
                if u.ratio <= 1.0 + unused::TOLERANCE {
                    "≤ 1.05: met".to_string()
                } else {
                    "≤ 1.05: MISSED".to_string()
                }
            } else {
                "(cost when on)".to_string()
            };
            let _ = writeln!(
                s,
                "| {} | {:.3} | {:.3} | {} | {} |",
                u.variant,
                1e3 * u.seconds_per_step.median,
                u.ratio,
                u.reference,
                target
            );
        }
        s.push('\n');
    }
    if !r.pareto.is_empty() {
        let _ = writeln!(s, "## Run time against error (1 thread; plots `pareto_*.svg`)\n");
        for p in &r.pareto {
            let _ = writeln!(s, "### {} — {}\n", p.name, p.error_label);
            let _ = writeln!(s, "Fastest configuration per error level:\n");
            for k in &p.picks {
                let _ = writeln!(
                    s,
                    "- error ≤ {:.2e}: **{}** at resolution {} ({:.3} s, error {:.2e})",
                    k.error_at_most, k.config, k.resolution, k.wall_s, k.error
                );
            }
            let _ = writeln!(s, "\n| configuration | resolution | wall s | error | Pareto |");
            let _ = writeln!(s, "|---|---|---|---|---|");
            let mut pts = p.points.clone();
            pts.sort_by(|a, b| a.config.cmp(&b.config).then(a.resolution.cmp(&b.resolution)));
            for q in &pts {
                let _ = writeln!(
                    s,
                    "| {} | {} | {:.3} | {:.3e} | {} |",
                    q.config,
                    q.resolution,
                    q.wall_s,
                    q.error,
                    if q.pareto { "★" } else { "" }
                );
            }
            s.push('\n');
        }
    }
    if let Some(rk) = &r.ring_kernel {
        let _ = writeln!(s, "## Ring kernel pair cost (1 thread, {} particles)\n", rk.particles);
        let _ = writeln!(
            s,
            "Cubic spline (2D) {:.2} ns/pair ({:.2}–{:.2}), ring kernel with I1/I0 {:.2} ns/pair ({:.2}–{:.2}): ratio **{:.2}** (target ≤ {}).\n",
            rk.cubic_ns_per_pair.median,
            rk.cubic_ns_per_pair.min,
            rk.cubic_ns_per_pair.max,
            rk.ring_ns_per_pair.median,
            rk.ring_ns_per_pair.min,
            rk.ring_ns_per_pair.max,
            rk.ratio,
            rk.target
        );
    }
    s
}

/// The section against DualSPHysics: its table when `--dualsphysics` ran it, and otherwise
/// why no ratio is printed.
fn peer_markdown(s: &mut String, r: &Report) {
    if r.peers.is_empty() && r.throughput.is_empty() {
        return;
    }
    let _ = writeln!(s, "## Against DualSPHysics (same machine, interleaved)\n");
    if r.peers.is_empty() {
        let why = match &r.dualsphysics {
            Some(d) => format!("DualSPHysics at {d} was given, but no peer case was selected"),
            None => "No DualSPHysics build was given (`--dualsphysics DIR`, built by `../shared/peers/build-dualsphysics.sh`)".into(),
        };
        let _ = writeln!(s, "{why}, so no ratio is printed: figures measured on another machine are not comparable.\n");
        return;
    }
    let _ = writeln!(
        s,
        "DualSPHysics at `{}`, its dam-break cases (DBC boundary particles, f32); ours the dam break of the throughput section at the same fluid count, kernel and h/dx (f64, ghost walls). Ratios are DualSPHysics' cost over ours per particle-step, the median of each round's pair of runs (run back to back), with their range; \"best\" is the ratio of the two codes' fastest rounds. Cost per step, not per physical second (DualSPHysics' cs0 = 20√(gH) and CFL 0.2 take more steps a second than ours).\n",
        r.dualsphysics.as_deref().unwrap_or_default()
    );
    let _ = writeln!(
        s,
        "| case | threads | DualSPHysics fluid / total N | ours fluid N | DualSPHysics ms/step | ours ms/step | per fluid particle-step | best | per total particle-step |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
    for p in &r.peers {
        let _ = writeln!(
            s,
            "| {} | {} | {} / {} | {} | {} | {} | **{:.2}×** ({:.2}–{:.2}) | {:.2}× | {:.2}× |",
            p.case,
            p.threads,
            p.peer_fluid,
            p.peer_total,
            p.ours_fluid,
            p.peer_ms_per_step.show(2),
            p.ours_ms_per_step.show(2),
            p.ratio_per_fluid.median,
            p.ratio_per_fluid.min,
            p.ratio_per_fluid.max,
            p.ratio_best_per_fluid,
            p.ratio_per_total.median
        );
    }
    let _ =
        writeln!(s, "\nTargets (issue 24): f64 ≥ 4× per fluid particle-step in 2D and 3D, on 1 and on 2 threads.\n");
}
