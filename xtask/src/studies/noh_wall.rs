//! `core/noh-wall`: the planar Noh problem, a cold gas driven into a wall, in 1D against its
//! exact solution: the reflected shock, the plateau behind it and the wall heating at the wall
//! (docs `shocks.md` §1 and §7). The gas's walls are sph-walls' mirror ghosts, which carry the
//! gas's density and internal energy across the wall (an adiabatic, free-slip wall).

use crate::verify::{Check, Ctx, Outcome, Series, Study};
use sph_core::eos::IdealGas;
use sph_core::kernel::{CubicSpline, PairKernel};
use sph_core::terms::{ArtificialConductivity, MonaghanViscosity, PairTerm, Pressure, SigmaTwo};
use sph_core::{Integrator, ParticleInit, Particles, SmoothingLength, Solver, SolverConfig, TimeStepControl};
use sph_walls::{GhostDensity, Motion, PointWall, Slip, WallBody, Walls};
use std::time::Instant;

pub const STUDY: Study = Study {
    id: "core/noh-wall",
    description: "Planar Noh problem in 1D: an ideal gas (γ = 5/3, ρ = 1, P = 0) streaming at unit speed into a wall (mirror ghosts carrying ρ and u), cubic spline η = 2 with consistent smoothing lengths, Monaghan viscosity α = 1, β = 2 with heating, leapfrog CFL 0.5, to t = 0.6: the L1 density error over [0, 0.4] against the exact solution (ρ = 4 behind the shock at x = t/3), expected order 1; the shock position's error, expected order 1; the plateau density at the finest resolution within 5%; the same with Price's conductivity α_u = 1 (the wall heating).",
    full_only: false,
    run,
};

const GAMMA: f64 = 5.0 / 3.0;
const T_END: f64 = 0.6;
/// The initial slab: [0, 1.2], so that the gas in [0, 0.4] at the end came from [0, 1.0].
const LENGTH: f64 = 1.2;

/// What one run measures at t = 0.6.
struct Run {
    l1: f64,
    /// Mean density over 0.05 ≤ x ≤ 0.15 (exact 4).
    plateau: f64,
    /// Where the density, coming in from the cold gas, first rises through 2.5.
    shock: f64,
    /// The density of the particle nearest the wall (exact 4; wall heating lowers it).
    at_wall: f64,
    steps: u64,
    wall_s: f64,
}

/// The planar Noh problem at spacing `dx` with the extra term `extra` (`()` for none).
fn noh_wall<X: PairTerm<f64> + 'static>(dx: f64, extra: X) -> Result<Run, String> {
    let e = |e: sph_walls::WallError| e.to_string();
    let n = (LENGTH / dx).round() as usize;
    let init: Vec<ParticleInit<f64>> = (0..n)
        .map(|k| ParticleInit { x: (k as f64 + 0.5) * dx, v: -1.0, m: dx, rho: 1.0, h: 2.0 * dx, u: 0.0 })
        .collect();
    let walls = Walls::new(<CubicSpline as PairKernel<f64>>::CUTOFF, 0.0, GhostDensity::Mirror).map_err(e)?.with_body(
        WallBody::new("wall", Motion::fixed(), Slip::FreeSlip).with_wall(PointWall::new("wall", 0.0, 1.0).map_err(e)?),
    );
    let config = SolverConfig::<f64> {
        smoothing: SmoothingLength::Consistent { eta: 2.0, tolerance: 1e-3 },
        integrator: Integrator::Leapfrog,
        timestep: TimeStepControl { cfl: 0.5, ..Default::default() },
        ..Default::default()
    };
    let terms = (
        Pressure::<SigmaTwo, true>(SigmaTwo),
        MonaghanViscosity::<true>::new(1.0, 2.0).map_err(|e| e.to_string())?,
        extra,
    );
    let eos = IdealGas::new(GAMMA).map_err(|e| e.to_string())?;
    let particles = Particles::from_init(&init).map_err(|e| e.to_string())?;
    let mut solver =
        Solver::<f64, CubicSpline, _, _, _>::new(particles, config, eos, terms, walls).map_err(|e| e.to_string())?;
    let t0 = Instant::now();
    solver.run_until(T_END, |_| {}).map_err(|e| e.to_string())?;
    solver.evaluate().map_err(|e| e.to_string())?;
    let wall_s = t0.elapsed().as_secs_f64();
    let p = solver.particles();
    let mut fluid: Vec<(f64, f64, f64)> = (0..p.n_fluid()).map(|k| (p.x[k], p.m[k], p.rho[k])).collect();
    fluid.sort_by(|a, b| a.0.total_cmp(&b.0));
    let front = T_END * (GAMMA - 1.0) / 2.0;
    let exact = |x: f64| if x < front { (GAMMA + 1.0) / (GAMMA - 1.0) } else { 1.0 };
    let l1 = fluid.iter().filter(|f| f.0 <= 0.4).map(|&(x, m, rho)| m / rho * (rho - exact(x)).abs()).sum();
    let band: Vec<f64> = fluid.iter().filter(|f| (0.05..=0.15).contains(&f.0)).map(|f| f.2).collect();
    let plateau = band.iter().sum::<f64>() / band.len().max(1) as f64;
    // From the cold side (x ≤ 0.4, inside the slab) inwards: the first particle above 2.5,
    // the crossing interpolated between it and its outer neighbour.
    let inside: Vec<&(f64, f64, f64)> = fluid.iter().filter(|f| f.0 <= 0.4).collect();
    let shock = (1..inside.len()).rev().find(|&k| inside[k - 1].2 >= 2.5 && inside[k].2 < 2.5).map_or(f64::NAN, |k| {
        let (a, b) = (inside[k - 1], inside[k]);
        a.0 + (2.5 - a.2) / (b.2 - a.2) * (b.0 - a.0)
    });
    let at_wall = fluid.first().map_or(f64::NAN, |f| f.2);
    Ok(Run { l1, plateau, shock, at_wall, steps: solver.step_count(), wall_s })
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let dxs: Vec<f64> = if ctx.full { vec![0.01, 0.005, 0.0025, 0.00125] } else { vec![0.01, 0.005, 0.0025] };
    let res: Vec<f64> = dxs.iter().map(|dx| 1.0 / dx).collect();
    let mut notes = Vec::new();
    let exact_plateau = (GAMMA + 1.0) / (GAMMA - 1.0);
    let exact_shock = T_END * (GAMMA - 1.0) / 2.0;
    let mut shock_errs = Vec::new();
    let mut series = |label: &str, conductive: bool| -> Result<(Vec<f64>, Run), String> {
        let mut errs = Vec::new();
        let mut last = None;
        for &dx in &dxs {
            let r = if conductive {
                noh_wall(dx, ArtificialConductivity::new(1.0).map_err(|e| e.to_string())?)?
            } else {
                noh_wall(dx, ())?
            };
            notes.push(format!(
                "{label}, 1/dx = {:.0}: L1 = {:.4e}, plateau {:.4} (exact 4), shock at {:.4} (exact 0.2), ρ at the wall {:.3}, {} steps, {:.3} s",
                1.0 / dx,
                r.l1,
                r.plateau,
                r.shock,
                r.at_wall,
                r.steps,
                r.wall_s
            ));
            errs.push(r.l1);
            if !conductive {
                shock_errs.push((r.shock / exact_shock - 1.0).abs());
            }
            last = Some(r);
        }
        Ok((errs, last.ok_or("no resolution")?))
    };
    let (errs, finest) = series("Monaghan α = 1, β = 2", false)?;
    let (errs_ac, finest_ac) = series("with conductivity α_u = 1", true)?;
    Ok(Outcome {
        series: vec![
            Series::ordered("Monaghan α = 1, β = 2, consistent h", res.clone(), errs, 1.0, 0.7),
            Series::informational("with Price's conductivity α_u = 1", res.clone(), errs_ac),
            // The midpoint crossing sits about two spacings ahead of the exact front (the
            // smeared jump), so its error falls with dx.
            Series::ordered("shock position error (relative), Monaghan α = 1", res, shock_errs, 1.0, 0.7),
        ],
        checks: vec![
            Check::at_most(
                "plateau density error at the finest resolution (relative)",
                (finest.plateau / exact_plateau - 1.0).abs(),
                0.05,
            ),
            Check::at_most(
                "the same with the conductivity: plateau density error",
                (finest_ac.plateau / exact_plateau - 1.0).abs(),
                0.05,
            ),
        ],
        notes,
        resolution_label: "1/dx".into(),
        error_label: "L1 density error over [0, 0.4]".into(),
    })
}
