//! `walls/hydrostatic`: still water in a tank, in 2D over three resolutions and in 3D.

use super::walls_tank::{hydrostatic_density, tank_2d, tank_3d, walls, water_column};
use crate::verify::{Check, Ctx, Outcome, Series, Study};
use glam::{DVec2, DVec3};
use sph_core::eos::EquationOfState;
use sph_core::kernel::{PairKernel, QuinticSpline};
use sph_core::terms::{Continuity, MonaghanViscosity, Pressure, SigmaForm, SigmaTwo};
use sph_core::{Integrator, Liquid, Particles, Solver, SolverConfig, Vector};
use sph_walls::{Motion, Slip, Walls};
use std::time::Instant;

pub const STUDY: Study = Study {
    id: "walls/hydrostatic",
    description: "Still water in a 2 × 1 tank (depth H = 0.9, g = 1, c0 = 10√(gH), Tait γ = 7, no-slip ghost walls with the Tait density extrapolation), started from the hydrostatic state and run for 5√(H/g): L1 relative pressure error over the whole depth against the exact weakly compressible hydrostatic pressure, convergent in dx; no particle penetrates a wall. Also 3D at a coarse resolution.",
    full_only: false,
    run,
};

const H: f64 = 0.9;
const G: f64 = 1.0;
const H_OVER_DX: f64 = 1.2;

/// Outcome of one tank run.
pub struct TankRun {
    /// L1 pressure error / (ρ0 g H) against the exact compressible profile.
    pub err_exact: f64,
    /// Same against ρ0 g (H − y).
    pub err_linear: f64,
    /// Particles outside the tank or reported through a wall.
    pub penetrations: usize,
    /// Steps.
    pub steps: u64,
    /// Wall seconds.
    pub wall_s: f64,
    /// Fluid particles.
    pub n: usize,
}

/// The 2D study's tank with `layers` particles over the depth, kernel `K`, σ-form `sigma`
/// and `integrator` (the run time against error sweep of `cargo xtask bench`).
pub fn run_tank_2d<K: PairKernel<DVec2>, S: SigmaForm>(
    layers: usize,
    sigma: S,
    integrator: Integrator,
) -> Result<TankRun, String> {
    let water = liquid(DVec2::new(0.0, -G))?;
    let w = walls::<DVec2, K>(&water, tank_2d(2.0, 1.0, Motion::fixed(), Slip::NoSlip)?)?;
    run_tank::<DVec2, K, S>(DVec2::new(2.0, H), H / layers as f64, w, water, 5.0 * (H / G).sqrt(), sigma, integrator)
}

/// The tank's water: ρ0 = 1, c0 = 10 √(gH), γ = 7, under gravity `g`.
fn liquid<V: Vector>(g: V) -> Result<Liquid<V>, String> {
    Liquid::new(1.0, 10.0 * (G * H).sqrt(), 7.0, g).map_err(|e| e.to_string())
}

#[allow(clippy::too_many_arguments)]
fn run_tank<V: Vector, K: PairKernel<V>, S: SigmaForm>(
    extent: V,
    dx: f64,
    walls: Walls<V>,
    water: Liquid<V>,
    t_end: f64,
    sigma: S,
    integrator: Integrator,
) -> Result<TankRun, String> {
    let up = V::DIM - 1;
    let eos = water.tait().map_err(|e| e.to_string())?;
    let init = water_column(extent, dx, H_OVER_DX * dx, &eos, G)?;
    let n = init.len();
    let particles = Particles::from_init(&init).map_err(|e| e.to_string())?;
    let config = SolverConfig::<V> { body_force: water.body_force(), integrator, ..Default::default() };
    let terms = (
        Continuity(sigma),
        Pressure::<S, false>(sigma),
        MonaghanViscosity::<false>::new(0.02, 0.0).map_err(|e| e.to_string())?,
        water.fourtakas(0.1).map_err(|e| e.to_string())?,
    );
    let mut solver = Solver::<V, K, _, _, _>::new(particles, config, eos, terms, walls).map_err(|e| e.to_string())?;
    let t0 = Instant::now();
    let mut penetrations = 0;
    solver.run_until(t_end, |s| penetrations += s.ghosts().stats().penetrations).map_err(|e| e.to_string())?;
    let wall_s = t0.elapsed().as_secs_f64();
    let p = solver.particles();
    let scale = eos.rho0() * G * H;
    let (mut e1, mut e2) = (0.0, 0.0);
    for k in 0..p.n_fluid() {
        let x = p.x[k];
        for a in 0..V::DIM {
            if x.get(a) < 0.0 || (a != up && x.get(a) > extent.get(a)) {
                penetrations += 1;
            }
        }
        let depth = H - x.get(up);
        let exact = eos.pressure(hydrostatic_density(&eos, G, depth), 0.0);
        e1 += (p.p[k] - exact).abs();
        e2 += (p.p[k] - eos.rho0() * G * depth).abs();
    }
    let nf = p.n_fluid() as f64;
    Ok(TankRun {
        err_exact: e1 / nf / scale,
        err_linear: e2 / nf / scale,
        penetrations,
        steps: solver.step_count(),
        wall_s,
        n,
    })
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let (water_2d, water_3d) = (liquid(DVec2::new(0.0, -G))?, liquid(DVec3::new(0.0, 0.0, -G))?);
    let t_end = 5.0 * (H / G).sqrt();
    let layers: Vec<usize> = if ctx.full { vec![9, 18, 36, 72] } else { vec![9, 18, 36] };
    let mut errs = Vec::new();
    let mut notes = Vec::new();
    let mut penetrations = 0;
    for &nl in &layers {
        let dx = H / nl as f64;
        let w = walls::<DVec2, QuinticSpline>(&water_2d, tank_2d(2.0, 1.0, Motion::fixed(), Slip::NoSlip)?)?;
        let extent = DVec2::new(2.0, H);
        let r = run_tank::<_, QuinticSpline, _>(extent, dx, w, water_2d, t_end, SigmaTwo, Integrator::Leapfrog)?;
        notes.push(format!(
            "2D, H/dx = {nl}: {} particles, {} steps, {:.2} s; L1 error {:.3e} (against ρ0 g (H − y): {:.3e}); penetrations {}",
            r.n, r.steps, r.wall_s, r.err_exact, r.err_linear, r.penetrations
        ));
        penetrations += r.penetrations;
        errs.push(r.err_exact);
    }
    let nl3 = if ctx.full { 18 } else { 9 };
    let dx3 = H / nl3 as f64;
    let w3 = walls::<DVec3, QuinticSpline>(&water_3d, tank_3d(1.0, 0.5, 1.0, Slip::NoSlip)?)?;
    let extent = DVec3::new(1.0, 0.5, H);
    let r3 = run_tank::<_, QuinticSpline, _>(extent, dx3, w3, water_3d, t_end, SigmaTwo, Integrator::Leapfrog)?;
    notes.push(format!(
        "3D 1 × 0.5 tank, H/dx = {nl3}: {} particles, {} steps, {:.2} s; L1 error {:.3e}; penetrations {}",
        r3.n, r3.steps, r3.wall_s, r3.err_exact, r3.penetrations
    ));
    notes.push("Quintic spline, h = 1.2 dx (lattice-sum error of ∇ 6e-4, against 2.6% for Wendland C2 at 1.3 dx); continuity + σ = 2 pressure + Monaghan α = 0.02 + Fourtakas δ-SPH (δ = 0.1).".into());
    let res: Vec<f64> = layers.iter().map(|&n| n as f64).collect();
    Ok(Outcome {
        series: vec![Series::ordered("2D tank, pressure L1 error / (ρ0 g H)", res, errs, 1.0, 0.7)],
        checks: vec![
            Check::at_most("particles through a wall (2D, all resolutions)", penetrations as f64, 0.0),
            Check::at_most("particles through a wall (3D)", r3.penetrations as f64, 0.0),
            Check::at_most("3D pressure L1 error / (ρ0 g H)", r3.err_exact, 0.05),
        ],
        notes,
        resolution_label: "H/dx".into(),
        error_label: "L1 pressure error / ρ0 g H".into(),
    })
}
