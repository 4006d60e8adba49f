//! `walls/accelerating-tank`: a closed tank under constant horizontal acceleration.

use super::walls_tank::hydrostatic_density;
use crate::verify::{Check, Ctx, Outcome, Series, Study};
use glam::DVec2;
use sph_core::eos::Tait;
use sph_core::kernel::{PairKernel, QuinticSpline};
use sph_core::terms::{Continuity, FourtakasDiffusion, MonaghanViscosity, Pressure, SigmaTwo};
use sph_core::{ParticleInit, Particles, Solver, SolverConfig, lattice};
use sph_walls::{GhostDensity, Motion, Segment, Slip, WallBody, Walls};

pub const STUDY: Study = Study {
    id: "walls/accelerating-tank",
    description: "A closed, full 1 × 1 tank at rest under gravity g = (0, −1) is accelerated to a = (0.5, 0) (smooth ramp over 1 s) (no-slip ghost walls whose density extrapolation carries the wall acceleration −a_w·n). Averaged over t ∈ [2.5, 3] the pressure is hydrostatic under the effective gravity g − a in the tank frame: relative error of the least-squares pressure gradient against ρ̄ (g − a), over three resolutions.",
    full_only: false,
    run,
};

const G: DVec2 = DVec2::new(0.0, -1.0);
const A: DVec2 = DVec2::new(0.5, 0.0);
type K = QuinticSpline;

fn closed_tank(motion: Motion<DVec2>) -> Result<WallBody<DVec2>, String> {
    let e = |e: sph_walls::WallError| e.to_string();
    Ok(WallBody::new("tank", motion, Slip::NoSlip)
        .with_wall(Segment::new("floor", DVec2::ZERO, DVec2::X, DVec2::Y).map_err(e)?)
        .with_wall(Segment::new("lid", DVec2::Y, DVec2::ONE, -DVec2::Y).map_err(e)?)
        .with_wall(Segment::new("left", DVec2::ZERO, DVec2::Y, DVec2::X).map_err(e)?)
        .with_wall(Segment::new("right", DVec2::X, DVec2::ONE, -DVec2::X).map_err(e)?))
}

/// Ramp time of the acceleration (smoothstep), so the start excites few waves.
const RAMP: f64 = 1.0;
const T_END: f64 = 3.0;
/// The fitted gradient is averaged over [T_END − AVERAGE, T_END] to cancel the remaining
/// acoustic oscillation.
const AVERAGE: f64 = 0.5;

/// Translation with `a(t) = A (3τ² − 2τ³)`, `τ = t/T`, then `A`; velocity and position are
/// the exact integrals.
fn ramped_acceleration(ramp: f64) -> Motion<DVec2> {
    Motion::custom(DVec2::ZERO, move |t| {
        let (x, v, a) = if t <= ramp {
            let tau = t / ramp;
            let (t2, t3) = (tau * tau, tau * tau * tau);
            (
                A * (ramp * ramp * (t2 * t2 / 4.0 - t2 * t3 / 10.0)),
                A * (ramp * (t3 - t2 * t2 / 2.0)),
                A * (3.0 * t2 - 2.0 * t3),
            )
        } else {
            let s = t - ramp;
            (A * (ramp * ramp * 0.15 + 0.5 * ramp * s + 0.5 * s * s), A * (0.5 * ramp + s), A)
        };
        sph_walls::MotionState {
            centre: x,
            velocity: v,
            acceleration: a,
            ..sph_walls::MotionState::at_rest(DVec2::ZERO)
        }
    })
}

/// Least-squares pressure gradient over the fluid and the mean density.
fn fitted_gradient(p: &Particles<DVec2>) -> (DVec2, f64) {
    let nf = p.n_fluid();
    let (mut mx, mut mp, mut mrho) = (DVec2::ZERO, 0.0, 0.0);
    for k in 0..nf {
        mx += p.x[k];
        mp += p.p[k];
        mrho += p.rho[k];
    }
    let nff = nf as f64;
    mx /= nff;
    mp /= nff;
    mrho /= nff;
    let (mut sxx, mut sxy, mut syy, mut sxp, mut syp) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for k in 0..nf {
        let d = p.x[k] - mx;
        let dp = p.p[k] - mp;
        sxx += d.x * d.x;
        sxy += d.x * d.y;
        syy += d.y * d.y;
        sxp += d.x * dp;
        syp += d.y * dp;
    }
    let det = sxx * syy - sxy * sxy;
    (DVec2::new((syy * sxp - sxy * syp) / det, (sxx * syp - sxy * sxp) / det), mrho)
}

/// Returns (relative gradient error, direction error in radians).
fn run_tank(n: usize) -> Result<(f64, f64), String> {
    let dx = 1.0 / n as f64;
    let geff = (G - A).length();
    let c0 = 10.0 * geff.sqrt();
    // Background pressure keeps the closed tank in compression everywhere.
    let eos = Tait::new(1.0, c0, 7.0, 2.0).map_err(|e| e.to_string())?;
    let init: Vec<ParticleInit<DVec2>> = lattice::regular(DVec2::ZERO, DVec2::ONE, dx)
        .map_err(|e| e.to_string())?
        .into_iter()
        .map(|x| {
            let rho = hydrostatic_density(&eos, -G.y, 1.0 - x.y);
            ParticleInit { x, v: DVec2::ZERO, m: rho * dx * dx, rho, h: 1.2 * dx, u: 0.0 }
        })
        .collect();
    let walls = Walls::new(<K as PairKernel<DVec2>>::CUTOFF, G, GhostDensity::Tait { rho0: 1.0, c0, gamma: 7.0 })
        .map_err(|e| e.to_string())?
        .with_body(closed_tank(ramped_acceleration(RAMP))?);
    let config = SolverConfig::<DVec2> { body_force: Some(G), ..Default::default() };
    let terms = (
        Continuity(SigmaTwo),
        Pressure::<SigmaTwo, false>(SigmaTwo),
        MonaghanViscosity::<false>::new(0.1, 0.0).map_err(|e| e.to_string())?,
        FourtakasDiffusion::new(0.1, c0, 1.0, 7.0, G - A).map_err(|e| e.to_string())?,
    );
    let particles = Particles::from_init(&init).map_err(|e| e.to_string())?;
    let mut solver =
        Solver::<DVec2, K, _, _, _>::new(particles, config, eos, terms, walls).map_err(|e| e.to_string())?;
    solver.run_until(T_END - AVERAGE, |_| {}).map_err(|e| e.to_string())?;
    let (mut sum_b, mut sum_rho, mut weight) = (DVec2::ZERO, 0.0, 0.0);
    let mut last = solver.time();
    solver
        .run_until(T_END, |s| {
            let dt = s.time() - last;
            last = s.time();
            let (b, rho) = fitted_gradient(s.particles());
            sum_b += b * dt;
            sum_rho += rho * dt;
            weight += dt;
        })
        .map_err(|e| e.to_string())?;
    let (b, mrho) = (sum_b / weight, sum_rho / weight);
    let exact = (G - A) * mrho;
    let angle = b.angle_to(exact).abs();
    Ok(((b - exact).length() / exact.length(), angle))
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let ns: Vec<usize> = if ctx.full { vec![10, 20, 40, 80] } else { vec![10, 20, 40] };
    let mut errs = Vec::new();
    let mut notes = Vec::new();
    let mut worst_angle = 0.0f64;
    for &n in &ns {
        let (e, angle) = run_tank(n)?;
        notes.push(format!(
            "n = {n}: |∇p − ρ̄(g − a)|/|ρ̄(g − a)| = {e:.3e}, direction off by {:.3}°",
            angle.to_degrees()
        ));
        errs.push(e);
        worst_angle = worst_angle.max(angle);
    }
    let res: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
    Ok(Outcome {
        series: vec![Series::ordered("closed tank, quintic h = 1.2 dx", res, errs, 1.0, 0.7)],
        checks: vec![Check::at_most("pressure-gradient direction error (degrees)", worst_angle.to_degrees(), 0.5)],
        notes,
        resolution_label: "particles per side".into(),
        error_label: "relative pressure-gradient error".into(),
    })
}
