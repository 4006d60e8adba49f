//! `walls/spin-up`: fluid in a rotating circular container, no-slip and free-slip.

use crate::verify::{Check, Ctx, Outcome, Series, Study};
use glam::DVec2;
use sph_core::eos::LinearEos;
use sph_core::kernel::{PairKernel, QuinticSpline};
use sph_core::material::Newtonian;
use sph_core::terms::{Continuity, MolteniColagrossiDiffusion, SigmaOne, StressDivergence};
use sph_core::{ParticleInit, Particles, Solver, SolverConfig, lattice};
use sph_walls::{Circle, GhostDensity, Motion, Slip, WallBody, Walls};

pub const STUDY: Study = Study {
    id: "walls/spin-up",
    description: "Fluid at rest in a circular container (R = 1, ν = 0.5) that starts spinning at Ω = 1 (no-slip ghost wall on a curved, rotating boundary): at t = 1 (≈ 7 spin-up times) the velocity against solid-body rotation Ωr and the pressure against ρΩ²r²/2 + const, over three resolutions. Free-slip check: fluid at rest in the same container spinning without friction stays at rest (the ghost density carries the wall acceleration, Coriolis and curvature terms, which cancel).",
    full_only: false,
    run,
};

const R: f64 = 1.0;
const OMEGA: f64 = 1.0;
const NU: f64 = 0.5;
/// End time: about 7 spin-up times R²/(α₁²ν), α₁ = 3.8317 the first zero of J1.
const T_END: f64 = 1.0;
type K = QuinticSpline;

/// Returns (velocity RMS error / ΩR, pressure RMS error / (ρΩ²R²/2), max speed / ΩR).
fn run_container(n: usize, slip: Slip, t_end: f64) -> Result<(f64, f64, f64), String> {
    let dx = R / n as f64;
    let c0 = 10.0 * OMEGA * R;
    let eos = LinearEos::new(1.0, c0, 0.0).map_err(|e| e.to_string())?;
    let init: Vec<ParticleInit<DVec2>> = lattice::regular(DVec2::splat(-R), DVec2::splat(R), dx)
        .map_err(|e| e.to_string())?
        .into_iter()
        .filter(|x| x.length() <= R - 0.5 * dx)
        .map(|x| ParticleInit { x, v: DVec2::ZERO, m: dx * dx, rho: 1.0, h: 1.2 * dx, u: 0.0 })
        .collect();
    let drum = Circle::new("drum", DVec2::ZERO, R, true).map_err(|e| e.to_string())?;
    let walls =
        Walls::new(<K as PairKernel<DVec2>>::CUTOFF, DVec2::ZERO, GhostDensity::Tait { rho0: 1.0, c0, gamma: 1.0 })
            .map_err(|e| e.to_string())?
            .with_body(WallBody::new("drum", Motion::spin(DVec2::ZERO, OMEGA), slip).with_wall(drum));
    let terms =
        (Continuity(SigmaOne), StressDivergence, MolteniColagrossiDiffusion::new(0.1, c0).map_err(|e| e.to_string())?);
    let (config, material) = (SolverConfig::<DVec2>::default(), Newtonian::new(NU).map_err(|e| e.to_string())?);
    let particles = Particles::from_init(&init).map_err(|e| e.to_string())?;
    let mut solver = Solver::<DVec2, K, _, _, _, _>::with_material(particles, config, eos, terms, walls, material)
        .map_err(|e| e.to_string())?;
    solver.run_until(t_end, |_| {}).map_err(|e| e.to_string())?;
    let p = solver.particles();
    let nf = p.n_fluid();
    let exact_p = |x: DVec2| 0.5 * OMEGA * OMEGA * x.length_squared();
    // Pressure compared in the interior (r < 0.8R), away from the wall layer.
    let inner: Vec<usize> = (0..nf).filter(|&k| p.x[k].length() < 0.8 * R).collect();
    let mean_p = inner.iter().map(|&k| p.p[k]).sum::<f64>() / inner.len() as f64;
    let mean_e = inner.iter().map(|&k| exact_p(p.x[k])).sum::<f64>() / inner.len() as f64;
    let (mut ev, mut ep, mut vmax) = (0.0, 0.0, 0.0f64);
    for k in 0..nf {
        let x = p.x[k];
        let solid = DVec2::new(-x.y, x.x) * OMEGA;
        ev += (p.v[k] - solid).length_squared();
        vmax = vmax.max(p.v[k].length());
    }
    for &k in &inner {
        ep += ((p.p[k] - mean_p) - (exact_p(p.x[k]) - mean_e)).powi(2);
    }
    let scale_p = 0.5 * OMEGA * OMEGA * R * R;
    Ok(((ev / nf as f64).sqrt() / (OMEGA * R), (ep / inner.len() as f64).sqrt() / scale_p, vmax / (OMEGA * R)))
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let ns: Vec<usize> = if ctx.full { vec![10, 20, 40, 80] } else { vec![10, 20, 40] };
    let (mut ev, mut ep, mut notes) = (Vec::new(), Vec::new(), Vec::new());
    for &n in &ns {
        let (v, p, _) = run_container(n, Slip::NoSlip, T_END)?;
        notes.push(format!("no-slip, R/dx = {n}: velocity error {v:.3e}, pressure error {p:.3e}"));
        ev.push(v);
        ep.push(p);
    }
    let (_, _, vmax) = run_container(20, Slip::FreeSlip, 0.5)?;
    notes.push(format!("free-slip container spinning for t = 0.5 at R/dx = 20: largest fluid speed {vmax:.3e} ΩR"));
    notes.push(
        "Viscosity through the Newtonian stress divergence (seed eqs. 30 and 136, renormalised velocity \
         gradient): it is exactly zero for rigid rotation. The Morris form spun the drum's fluid down: near a \
         curved wall the mirrored ghosts do not make its first moment vanish, so it exerts a spurious torque \
         O(ν Ω/h). The pressure converges slowly (acoustic noise of the impulsive start against a pressure \
         scale of 0.5% of ρ0 c0²), so it is reported with a bound rather than an order."
            .into(),
    );
    let res: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
    Ok(Outcome {
        series: vec![
            Series::ordered("velocity vs Ωr (no-slip)", res.clone(), ev, 1.0, 0.7),
            Series::informational("pressure vs ρΩ²r²/2 + const for r < 0.8R (no-slip)", res, ep.clone()),
        ],
        checks: vec![
            Check::at_most("free-slip: largest speed / ΩR after t = 0.5", vmax, 1e-10),
            Check::at_most("pressure error at the finest resolution", *ep.last().unwrap_or(&f64::NAN), 0.12),
        ],
        notes,
        resolution_label: "R/dx".into(),
        error_label: "RMS error (normalised)".into(),
    })
}
