//! Run time against error: for each verification problem with an exact solution, a sweep
//! over kernel × formulation × resolution × integrator; every point is (wall seconds,
//! error). The Pareto front is the set of points no other point beats on both; per problem
//! and per error level the report names the fastest configuration that reaches it.

use crate::studies::axisym_noh::Geometry;
use crate::studies::{axisym_hydrostatic, axisym_interpolation, axisym_noh, sod, taylor_green, walls_hydrostatic};
use serde::Serialize;
use sph_core::kernel::{CubicSpline, QuinticSpline, WendlandC2, WendlandC4};
use sph_core::terms::{RiemannPressure, SigmaOne, SigmaTwo};
use sph_core::{Integrator, SmoothingLength};
use std::time::Instant;

/// One run of one configuration.
#[derive(Clone, Debug, Serialize)]
pub struct Point {
    /// Configuration without the resolution (kernel, formulation, integrator).
    pub config: String,
    /// Resolution (particles across the problem's length).
    pub resolution: usize,
    /// Wall seconds of the run (one thread).
    pub wall_s: f64,
    /// The problem's error measure.
    pub error: f64,
    /// On the Pareto front of its problem.
    pub pareto: bool,
}

/// The fastest configuration that reaches an error level.
#[derive(Clone, Debug, Serialize)]
pub struct Pick {
    /// The error level.
    pub error_at_most: f64,
    /// Configuration and resolution.
    pub config: String,
    /// Its resolution.
    pub resolution: usize,
    /// Its wall seconds.
    pub wall_s: f64,
    /// Its error.
    pub error: f64,
}

/// One problem's sweep.
#[derive(Clone, Debug, Serialize)]
pub struct Problem {
    /// Problem name.
    pub name: String,
    /// What the error measures.
    pub error_label: String,
    /// Every point.
    pub points: Vec<Point>,
    /// Fastest configuration per error level.
    pub picks: Vec<Pick>,
}

/// Marks the Pareto front (no other point has both less time and less error).
fn mark_front(points: &mut [Point]) {
    let snapshot: Vec<(f64, f64)> = points.iter().map(|p| (p.wall_s, p.error)).collect();
    for (k, p) in points.iter_mut().enumerate() {
        p.pareto = p.error.is_finite()
            && !snapshot
                .iter()
                .enumerate()
                .any(|(q, &(t, e))| q != k && t <= p.wall_s && e <= p.error && (t < p.wall_s || e < p.error));
    }
}

/// For three error levels spread over the front (geometric), the fastest point reaching each.
fn picks(points: &[Point]) -> Vec<Pick> {
    let mut front: Vec<&Point> = points.iter().filter(|p| p.pareto).collect();
    front.sort_by(|a, b| a.wall_s.total_cmp(&b.wall_s));
    let (Some(first), Some(last)) = (front.first(), front.last()) else { return vec![] };
    let (e_hi, e_lo) = (first.error, last.error);
    let levels: Vec<f64> = if e_hi > e_lo * 1.0001 {
        (0..3).map(|k| e_hi * (e_lo / e_hi).powf((k as f64 + 0.5) / 3.0)).collect()
    } else {
        vec![e_lo]
    };
    levels
        .into_iter()
        .filter_map(|level| {
            // Equal times (two values from one run) go to the smaller error, so the pick is
            // always a point of the front: first-found once named the plain ring-kernel value
            // the fastest while the front marked the Shepard one, same run, lower error.
            let faster = |a: &&Point, b: &&Point| a.wall_s.total_cmp(&b.wall_s).then(a.error.total_cmp(&b.error));
            points.iter().filter(|p| p.error <= level).min_by(faster).map(|p| Pick {
                error_at_most: level,
                config: p.config.clone(),
                resolution: p.resolution,
                wall_s: p.wall_s,
                error: p.error,
            })
        })
        .collect()
}

fn finish(name: &str, error_label: &str, mut points: Vec<Point>) -> Problem {
    mark_front(&mut points);
    let picks = picks(&points);
    eprintln!("  {name}: {} runs, {} on the Pareto front", points.len(), points.iter().filter(|p| p.pareto).count());
    for p in &picks {
        eprintln!(
            "    error ≤ {:.2e}: fastest is {} at resolution {} ({:.3} s, error {:.2e})",
            p.error_at_most, p.config, p.resolution, p.wall_s, p.error
        );
    }
    Problem { name: name.into(), error_label: error_label.into(), points, picks }
}

const INTEGRATORS: [Integrator; 2] = [Integrator::Leapfrog, Integrator::PredictorCorrector];

/// Pushes one point, converting a failed run (a diverged configuration) into error = ∞ so
/// it shows in the report instead of aborting the sweep.
fn push(points: &mut Vec<Point>, config: String, resolution: usize, r: Result<(f64, f64), String>) {
    match r {
        Ok((wall_s, error)) => points.push(Point { config, resolution, wall_s, error, pareto: false }),
        Err(e) => {
            eprintln!("    {config} at {resolution}: failed ({e})");
            points.push(Point { config, resolution, wall_s: f64::NAN, error: f64::INFINITY, pareto: false });
        }
    }
}

/// Sod: kernel × σ × integrator × N.
fn sod_sweep(quick: bool) -> Problem {
    let ns: &[usize] = if quick { &[200, 400, 800] } else { &[200, 400, 800, 1600, 3200] };
    let mut points = Vec::new();
    for integ in INTEGRATORS {
        for &n in ns {
            macro_rules! one {
                ($k:ty, $kname:expr, $s:expr, $sname:expr) => {{
                    let r = sod::run_sod_with::<$k, _>(n, 1.2, integ, $s).map(|r| (r.wall_s, r.l1));
                    push(&mut points, format!("{} {} {}", $kname, $sname, integ.name()), n, r);
                }};
            }
            one!(CubicSpline, "cubic", SigmaTwo, "σ=2");
            one!(CubicSpline, "cubic", SigmaOne, "σ=1");
            one!(QuinticSpline, "quintic", SigmaTwo, "σ=2");
            one!(WendlandC2, "wendland-c2", SigmaTwo, "σ=2");
            one!(WendlandC4, "wendland-c4", SigmaTwo, "σ=2");
            // Riemann-solver SPH (docs shocks.md §3) in place of the pressure and viscosity.
            let r = sod::run_sod_riemann::<CubicSpline>(n, 1.2, integ).map(|r| (r.wall_s, r.l1));
            push(&mut points, format!("cubic riemann {}", integ.name()), n, r);
            let muscl = (RiemannPressure::<true>::full().reconstructed(),);
            let r = sod::run_sod_terms::<CubicSpline, _>(n, 1.2, integ, 0.5, muscl).map(|r| (r.wall_s, r.l1));
            push(&mut points, format!("cubic riemann-muscl {}", integ.name()), n, r);
            let r = sod::run_sod_terms::<QuinticSpline, _>(n, 1.2, integ, 0.5, muscl).map(|r| (r.wall_s, r.l1));
            push(&mut points, format!("quintic riemann-muscl {}", integ.name()), n, r);
            // Morris & Monaghan's switch with consistent smoothing lengths (docs shocks.md §5),
            // at the η of the study (cubic 2) and the quintic's best (1).
            let consistent = |eta| SmoothingLength::Consistent { eta, tolerance: 1e-3 };
            let r = sod::run_sod_switched::<CubicSpline>(n, consistent(2.0), (integ, 0.5)).map(|r| (r.wall_s, r.l1));
            push(&mut points, format!("cubic switch η=2 {}", integ.name()), n, r);
            let r = sod::run_sod_switched::<QuinticSpline>(n, consistent(1.0), (integ, 0.5)).map(|r| (r.wall_s, r.l1));
            push(&mut points, format!("quintic switch η=1 {}", integ.name()), n, r);
        }
    }
    finish("core/sod", "L1 density error at t = 0.2", points)
}

/// Taylor–Green: kernel × σ × integrator × nx (Re = 100, c0 = 10 U).
fn tgv_sweep(quick: bool) -> Problem {
    let ns: &[usize] = if quick { &[16, 24, 32] } else { &[16, 24, 32, 50, 70] };
    let integrators: &[Integrator] = if quick { &[Integrator::Leapfrog] } else { &INTEGRATORS };
    let mut points = Vec::new();
    for &integ in integrators {
        for &n in ns {
            macro_rules! one {
                ($k:ty, $kname:expr, $s:expr, $sname:expr) => {{
                    let r = taylor_green::run_tgv_with::<$k, _>(n, 10.0, $s, integ)
                        .map(|r| (r.wall_s, r.signed_error.abs()));
                    push(&mut points, format!("{} {} {}", $kname, $sname, integ.name()), n, r);
                }};
            }
            one!(QuinticSpline, "quintic", SigmaOne, "σ=1");
            one!(QuinticSpline, "quintic", SigmaTwo, "σ=2");
            one!(WendlandC4, "wendland-c4", SigmaOne, "σ=1");
            // Riemann-solver SPH with the low-dissipation limiter η = 3 in place of the σ = 1
            // continuity and pressure and δ-SPH (docs shocks.md §3).
            // η = 0.3 for a tenth of its dissipation below c̄/η.
            if integ == Integrator::Leapfrog {
                use taylor_green::Reconstruction;
                for (eta, states, name) in [
                    (3.0, Reconstruction::None, "riemann"),
                    (0.3, Reconstruction::None, "riemann"),
                    (3.0, Reconstruction::Pressure, "riemann-muscl"),
                    (3.0, Reconstruction::Both, "riemann-muscl-both"),
                ] {
                    let r = taylor_green::run_tgv_riemann::<QuinticSpline>(n, 10.0, eta, states)
                        .map(|r| (r.wall_s, r.signed_error.abs()));
                    push(&mut points, format!("quintic {name} η={eta} leapfrog"), n, r);
                }
            }
        }
    }
    finish("core/taylor-green", "|relative decay-rate error|", points)
}

/// Hydrostatic tank: kernel × σ × integrator × H/dx.
fn tank_sweep(quick: bool) -> Problem {
    // H/dx must be a multiple of 9 so that the 2-wide tank holds a whole number of spacings.
    let ns: &[usize] = if quick { &[9, 18, 27] } else { &[9, 18, 27, 36, 45] };
    let integrators: &[Integrator] = if quick { &[Integrator::Leapfrog] } else { &INTEGRATORS };
    let mut points = Vec::new();
    for &integ in integrators {
        for &n in ns {
            macro_rules! one {
                ($k:ty, $kname:expr, $s:expr, $sname:expr) => {{
                    let r = walls_hydrostatic::run_tank_2d::<$k, _>(n, $s, integ).map(|r| (r.wall_s, r.err_exact));
                    push(&mut points, format!("{} {} {}", $kname, $sname, integ.name()), n, r);
                }};
            }
            one!(QuinticSpline, "quintic", SigmaTwo, "σ=2");
            one!(QuinticSpline, "quintic", SigmaOne, "σ=1");
            one!(WendlandC4, "wendland-c4", SigmaTwo, "σ=2");
        }
    }
    finish("walls/hydrostatic", "L1 pressure error / ρ0 g H", points)
}

/// The ring-kernel interpolation of the seed's test function: plain or Shepard-normalised
/// (zeroth-order renormalised) values, and the gradient, in the bulk.
fn ring_sweep(quick: bool) -> Problem {
    let ns: &[usize] = if quick { &[16, 32, 64] } else { &[16, 32, 64, 128] };
    let mut points = Vec::new();
    for &n in ns {
        let t0 = Instant::now();
        let r = axisym_interpolation::errors(n);
        let wall_s = t0.elapsed().as_secs_f64();
        match r {
            Ok(e) => {
                points.push(Point {
                    config: "ring kernel, plain value".into(),
                    resolution: n,
                    wall_s,
                    error: e[0][0],
                    pareto: false,
                });
                points.push(Point {
                    config: "ring kernel, Shepard-renormalised value".into(),
                    resolution: n,
                    wall_s,
                    error: e[1][0],
                    pareto: false,
                });
            }
            Err(e) => eprintln!("    ring interpolation at {n}: failed ({e})"),
        }
    }
    finish("axisym/interpolation", "max bulk error / max |F|", points)
}

/// The r–z water column in a cylinder (`axisym/hydrostatic`): integrator × ring δ-SPH on or
/// off × H/dx (the ring kernel and the ring pressure form are the geometry's only ones).
fn axisym_column_sweep(quick: bool) -> Problem {
    let ns: &[usize] = if quick { &[9, 18] } else { &[9, 18, 36] };
    let mut points = Vec::new();
    for integ in INTEGRATORS {
        for &n in ns {
            for (diffusion, name) in [(true, "ring δ-SPH"), (false, "no δ-SPH")] {
                let r = axisym_hydrostatic::run_column_sweep(n, integ, diffusion);
                push(&mut points, format!("ring kernel, {name}, {}", integ.name()), n, r);
            }
        }
    }
    finish("axisym/hydrostatic", "L1 pressure error / ρ0 g H", points)
}

/// The cylindrical Noh implosion in r–z (`axisym/noh`): integrator × viscosity (α, β) ×
/// artificial conductivity off or on × rings per unit length.
fn axisym_noh_sweep(quick: bool) -> Problem {
    let ns: &[usize] = if quick { &[25, 50] } else { &[25, 50, 100] };
    // The weaker viscosity needs 5–7× the steps (the post-shock rings crowd and their h
    // shrinks), so the quick run keeps the study's own (α, β) = (1, 2).
    let viscosities: &[(f64, f64)] = if quick { &[(1.0, 2.0)] } else { &[(1.0, 2.0), (0.5, 1.0)] };
    let mut points = Vec::new();
    for integ in INTEGRATORS {
        for &n in ns {
            for &ab in viscosities {
                // Without and with the ring artificial conductivity (α_u = 1, docs shocks.md §1).
                for au in [0.0, 1.0] {
                    let r = axisym_noh::run_noh_sweep(Geometry::Cylindrical, n, integ, (ab, au));
                    let ac = if au > 0.0 { ", conductivity α_u = 1" } else { "" };
                    push(&mut points, format!("ring kernel, α = {}, β = {}{ac}, {}", ab.0, ab.1, integ.name()), n, r);
                }
            }
        }
    }
    finish("axisym/noh", "cylindrical plateau density error", points)
}

/// Every problem's sweep, on one thread (wall time is the cost a user pays per core).
pub fn run(quick: bool, wanted: &(dyn Fn(&str) -> bool + Sync)) -> Result<Vec<Problem>, String> {
    let p1 = super::measure::pool(1)?;
    let mut out = Vec::new();
    p1.install(|| {
        if wanted("pareto/sod") {
            out.push(sod_sweep(quick));
        }
        if wanted("pareto/taylor-green") {
            out.push(tgv_sweep(quick));
        }
        if wanted("pareto/hydrostatic") {
            out.push(tank_sweep(quick));
        }
        if wanted("pareto/ring-interpolation") {
            out.push(ring_sweep(quick));
        }
        if wanted("pareto/axisym-hydrostatic") {
            out.push(axisym_column_sweep(quick));
        }
        if wanted("pareto/axisym-noh") {
            out.push(axisym_noh_sweep(quick));
        }
    });
    Ok(out)
}

/// Case names of this section.
pub const CASES: [&str; 6] = [
    "pareto/sod",
    "pareto/taylor-green",
    "pareto/hydrostatic",
    "pareto/ring-interpolation",
    "pareto/axisym-hydrostatic",
    "pareto/axisym-noh",
];

#[cfg(test)]
mod tests {
    use super::*;

    fn point(config: &str, wall_s: f64, error: f64) -> Point {
        Point { config: config.into(), resolution: 32, wall_s, error, pareto: false }
    }

    #[test]
    fn a_tie_in_time_picks_the_smaller_error_which_is_the_front() {
        // Two values from one run share its wall time (the ring-kernel interpolation study).
        let mut points = vec![
            point("coarse", 0.001, 6.8e-3),
            point("plain", 0.002, 1.4531e-3),
            point("shepard", 0.002, 1.4529e-3),
            point("slow", 0.01, 3e-4),
        ];
        mark_front(&mut points);
        assert!(points[0].pareto && !points[1].pareto && points[2].pareto && points[3].pareto);
        for pick in picks(&points) {
            let chosen = points.iter().find(|p| p.config == pick.config).unwrap();
            assert!(chosen.pareto, "pick {} at error ≤ {:e} is off the front", pick.config, pick.error_at_most);
        }
        assert_eq!(picks(&points)[0].config, "shepard");
    }
}
