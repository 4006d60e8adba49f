//! `walls/couette` and `walls/poiseuille`: start-up flows between two plates, periodic along
//! the plates, against their series solutions.

use crate::verify::{Ctx, Outcome, Series, Study};
use glam::DVec2;
use sph_core::eos::LinearEos;
use sph_core::kernel::{PairKernel, QuinticSpline};
use sph_core::terms::{Continuity, MorrisViscosity, Pressure, SigmaOne};
use sph_core::{Domain, ParticleInit, Particles, Solver, SolverConfig, lattice};
use sph_walls::{GhostDensity, Motion, Segment, Slip, WallBody, Walls};
use std::f64::consts::PI;

pub const COUETTE: Study = Study {
    id: "walls/couette",
    description: "Start-up of plane Couette flow (gap L = 1, ν = 1, top wall sliding at U = 1, no-slip ghost walls, Morris viscosity) against u = Uy/L + Σ (2U/nπ)(−1)ⁿ sin(nπy/L) e^{−n²π²νt/L²} at t = 0.02, 0.05, 0.1 and 0.3: RMS velocity error over all particles and times.",
    full_only: false,
    run: run_couette,
};

pub const POISEUILLE: Study = Study {
    id: "walls/poiseuille",
    description: "Body-force-driven start-up flow between fixed plates (L = 1, ν = 1, F = 8, so U_max = 1; Morris et al. 1997) against the series solution at t = 0.02, 0.05, 0.1 and 0.3: RMS velocity error over all particles and times.",
    full_only: false,
    run: run_poiseuille,
};

const TIMES: [f64; 4] = [0.02, 0.05, 0.1, 0.3];
const NU: f64 = 1.0;
const L: f64 = 1.0;
const H_OVER_DX: f64 = 1.2;
type K = QuinticSpline;

/// Couette start-up (top wall at y = L moving at U).
fn couette_exact(y: f64, t: f64) -> f64 {
    let u = 1.0;
    let mut s = u * y / L;
    for n in 1..400 {
        let nf = n as f64;
        let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
        // Stop on the decay factor, not on the term: sin(nπy/L) can vanish for one n.
        let decay = (-nf * nf * PI * PI * NU * t / (L * L)).exp();
        s += 2.0 * u / (nf * PI) * sign * (nf * PI * y / L).sin() * decay;
        if decay < 1e-17 {
            break;
        }
    }
    s
}

/// Poiseuille start-up under body force F between fixed plates at 0 and L.
fn poiseuille_exact(y: f64, t: f64, f: f64) -> f64 {
    let mut s = f / (2.0 * NU) * y * (L - y);
    for n in 0..400 {
        let k = (2 * n + 1) as f64;
        let decay = (-k * k * PI * PI * NU * t / (L * L)).exp();
        s -= 4.0 * f * L * L / (NU * PI.powi(3) * k.powi(3)) * (k * PI * y / L).sin() * decay;
        if decay < 1e-17 {
            break;
        }
    }
    s
}

/// Runs the channel with `ny` particles across the gap; returns the RMS error over the
/// sample times.
fn channel(ny: usize, top: Motion<DVec2>, force: f64, exact: &dyn Fn(f64, f64) -> f64) -> Result<f64, String> {
    let dx = L / ny as f64;
    let h = H_OVER_DX * dx;
    // Periodic length: at least three kernel supports.
    let columns = ((3.0 * <K as PairKernel<DVec2>>::CUTOFF * H_OVER_DX).ceil() as usize).max(4) + 1;
    let lx = columns as f64 * dx;
    let pts = lattice::regular(DVec2::ZERO, DVec2::new(lx, L), dx).map_err(|e| e.to_string())?;
    let init: Vec<ParticleInit<DVec2>> =
        pts.into_iter().map(|x| ParticleInit { x, v: DVec2::ZERO, m: dx * dx, rho: 1.0, h, u: 0.0 }).collect();
    let c0 = 10.0 * force.max(1.0);
    let eos = LinearEos::new(1.0, c0, 0.0).map_err(|e| e.to_string())?;
    let e = |e: sph_walls::WallError| e.to_string();
    // Plates long enough that the periodic images never leave them.
    let (x0, x1) = (-2.0 * lx, 3.0 * lx);
    let walls = Walls::new(<K as PairKernel<DVec2>>::CUTOFF, DVec2::ZERO, GhostDensity::Mirror)
        .map_err(e)?
        .with_body(
            WallBody::new("bottom", Motion::fixed(), Slip::NoSlip)
                .with_wall(Segment::new("bottom", DVec2::new(x0, 0.0), DVec2::new(x1, 0.0), DVec2::Y).map_err(e)?),
        )
        .with_body(
            WallBody::new("top", top, Slip::NoSlip)
                .with_wall(Segment::new("top", DVec2::new(x0, L), DVec2::new(x1, L), -DVec2::Y).map_err(e)?),
        );
    let config = SolverConfig::<DVec2> {
        domain: Domain::OPEN.with_periodic_axis(0, 0.0, lx).map_err(|e| e.to_string())?,
        body_force: (force != 0.0).then_some(DVec2::new(force, 0.0)),
        ..Default::default()
    };
    let terms = (
        Continuity(SigmaOne),
        Pressure::<SigmaOne, false>(SigmaOne),
        MorrisViscosity::new(NU).map_err(|e| e.to_string())?,
    );
    let particles = Particles::from_init(&init).map_err(|e| e.to_string())?;
    let mut solver =
        Solver::<DVec2, K, _, _, _>::new(particles, config, eos, terms, walls).map_err(|e| e.to_string())?;
    let (mut sum, mut count) = (0.0, 0usize);
    for &t in &TIMES {
        solver.run_until(t, |_| {}).map_err(|e| e.to_string())?;
        let p = solver.particles();
        for k in 0..p.n_fluid() {
            let d = p.v[k].x - exact(p.x[k].y, t);
            sum += d * d;
            count += 1;
        }
    }
    Ok((sum / count as f64).sqrt())
}

fn resolutions(ctx: &Ctx) -> Vec<usize> {
    if ctx.full { vec![10, 20, 40, 80] } else { vec![10, 20, 40] }
}

fn run_couette(ctx: &Ctx) -> Result<Outcome, String> {
    let ns = resolutions(ctx);
    let errs = ns
        .iter()
        .map(|&n| channel(n, Motion::sliding(DVec2::new(1.0, 0.0)), 0.0, &couette_exact))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(outcome(ns, errs, "Couette"))
}

fn run_poiseuille(ctx: &Ctx) -> Result<Outcome, String> {
    let f = 8.0;
    let ns = resolutions(ctx);
    let errs = ns
        .iter()
        .map(|&n| channel(n, Motion::fixed(), f, &|y, t| poiseuille_exact(y, t, f)))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(outcome(ns, errs, "Poiseuille"))
}

fn outcome(ns: Vec<usize>, errs: Vec<f64>, what: &str) -> Outcome {
    let res: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
    Outcome {
        series: vec![Series::ordered(format!("{what}, quintic h = 1.2 dx, c0 = 10 U"), res, errs, 2.0, 1.5)],
        checks: vec![],
        notes: vec!["Weakly compressible (linear EOS), continuity + σ = 1 pressure + Morris viscosity; no-slip ghost plates; x periodic.".into()],
        resolution_label: "particles across the gap".into(),
        error_label: "RMS velocity error / U".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_solutions_meet_their_limits() {
        assert!((couette_exact(0.5, 10.0) - 0.5).abs() < 1e-12);
        assert!(couette_exact(0.5, 0.0).abs() < 1e-2);
        assert!((poiseuille_exact(0.5, 10.0, 8.0) - 1.0).abs() < 1e-12);
        assert!(poiseuille_exact(0.5, 0.0, 8.0).abs() < 1e-6);
    }
}
