//! `walls/seed-1d-demo`: the seed's §2.3 demonstration, and the wall-reflection shock.

use crate::exact::riemann::{Riemann, State};
use crate::verify::{Check, Ctx, Outcome, Series, Study};
use sph_core::eos::IdealGas;
use sph_core::gather::Neighbourhood;
use sph_core::gradient::{GradientKind, divergence, interpolate};
use sph_core::kernel::{CubicSpline, Kernel, PairKernel};
use sph_core::terms::{MonaghanViscosity, Pressure, SigmaTwo};
use sph_core::{
    CellGrid, Domain, GhostSource, ParticleInit, Particles, SmoothingLength, Solver, SolverConfig, TimeStepControl,
};
use sph_walls::{GhostDensity, Motion, PointWall, Slip, WallBody, Walls};

pub const STUDY: Study = Study {
    id: "walls/seed-1d-demo",
    description: "Seed §2.3: 1D gas moving at v0 towards a fixed wall, h = dx. Without ghosts the boundary particle's kernel is incomplete (Σ V W < 1, Σ V ∇W ≠ 0, a spurious plain-form density rate); with ghosts the mirror completes it, and with v_G = −v0 the density rate is the wall's physical compression, not zero as the seed's eq. 105 says. Then the same set-up run as the wall-reflection shock (γ = 1.4, ρ = p = v0 = 1, a piston at the far end) against the exact solution: L1 density error, expected order about 1.",
    full_only: false,
    run,
};

const GAMMA: f64 = 1.4;

fn gas_walls(left_piston: Option<f64>) -> Result<Walls<f64>, String> {
    let e = |e: sph_walls::WallError| e.to_string();
    let mut w = Walls::new(<CubicSpline as Kernel>::SUPPORT, 0.0, GhostDensity::Mirror).map_err(e)?.with_body(
        WallBody::new("wall", Motion::fixed(), Slip::NoSlip).with_wall(PointWall::new("wall", 0.0, -1.0).map_err(e)?),
    );
    if let Some(x0) = left_piston {
        w = w.with_body(
            WallBody::new("piston", Motion::constant_velocity(1.0), Slip::NoSlip)
                .with_wall(PointWall::new("piston", x0, 1.0).map_err(e)?),
        );
    }
    Ok(w)
}

/// Part A: the boundary particle's kernel sums and density rate with and without ghosts.
fn rates(checks: &mut Vec<Check>, notes: &mut Vec<String>) -> Result<(), String> {
    let (n, dx, v0) = (20usize, 0.05, 1.0);
    let init: Vec<ParticleInit<f64>> =
        (0..n).map(|k| ParticleInit { x: -(k as f64 + 0.5) * dx, v: v0, m: dx, rho: 1.0, h: dx, u: 1.0 }).collect();
    let mut p = Particles::from_init(&init).map_err(|e| e.to_string())?;
    let support = <CubicSpline as PairKernel<f64>>::CUTOFF * dx;
    let sums = |p: &Particles<f64>| -> Result<(f64, f64, f64, f64), String> {
        let mut grid = CellGrid::new();
        grid.build(&p.x, support, &Domain::OPEN).map_err(|e| e.to_string())?;
        let nb = Neighbourhood { grid: &grid, x: &p.x, m: &p.m, rho: &p.rho, h: &p.h };
        let ones = vec![1.0; p.len()];
        let mut shepard = vec![0.0; 1];
        interpolate::<f64, CubicSpline>(&nb, &ones, false, &mut shepard);
        let mut grad1 = vec![0.0; 1];
        divergence::<f64, CubicSpline>(&nb, &ones, GradientKind::Plain, &[], &mut grad1);
        let mut div_plain = vec![0.0; 1];
        divergence::<f64, CubicSpline>(&nb, &p.v, GradientKind::Plain, &[], &mut div_plain);
        let mut div_diff = vec![0.0; 1];
        divergence::<f64, CubicSpline>(&nb, &p.v, GradientKind::Difference, &[], &mut div_diff);
        // dρ/dt = −ρ ∇·v for the boundary particle (index 0), plain and difference forms.
        Ok((shepard[0], grad1[0], -p.rho[0] * div_plain[0], -p.rho[0] * div_diff[0]))
    };
    let (w0, g0, plain0, _diff0) = sums(&p)?;
    let mut walls = gas_walls(None)?;
    walls.generate(0.0, &mut p).map_err(|e| e.to_string())?;
    let ghosts = p.len() - p.n_fluid();
    let (w1, g1, _plain1, diff1) = sums(&p)?;
    // The same rate from the kernel directly: Σ_G m (v0 − v_G) ∂W/∂x_0 with v_G = −v0.
    let mut direct = 0.0;
    for k in 0..n {
        let xg = (k as f64 + 0.5) * dx;
        direct += dx * (v0 - (-v0)) * CubicSpline::gradient(p.x[0] - xg, dx);
    }
    notes.push(format!(
        "boundary particle without ghosts: Σ V W = {w0:.4}, Σ V ∂W/∂x = {g0:.3}, plain-form dρ/dt = {plain0:.3}"
    ));
    notes.push(format!(
        "with {ghosts} ghosts: Σ V W = {w1:.6}, Σ V ∂W/∂x = {g1:.2e}, dρ/dt = {diff1:.3} (= {direct:.3} from the kernel: the wall compresses the gas; the seed's eq. 105 claims 0)"
    ));
    checks.push(Check::at_least("no ghosts: kernel deficit 1 − Σ V W (incomplete kernel)", 1.0 - w0, 0.1));
    checks.push(Check::at_most("ghosts: |Σ V W − 1| (h = dx, M4 partition of unity)", (w1 - 1.0).abs(), 1e-12));
    checks.push(Check::at_most("ghosts: |Σ V ∂W/∂x|·h", (g1 * dx).abs(), 1e-12));
    checks.push(Check::at_most("ghosts: compression rate matches the kernel sum", (diff1 - direct).abs(), 1e-9));
    checks.push(Check::at_least("ghosts: compression rate dρ/dt · h/(ρ v0)", diff1 * dx / v0, 0.5));
    checks.push(Check::at_least("no ghosts: |spurious plain-form rate| · h/(ρ v0)", plain0.abs() * dx / v0, 0.1));
    Ok(())
}

/// Part B: gas at v0 against the wall; a piston at the far end moves with the gas.
fn reflection(per_unit: usize) -> Result<f64, String> {
    let length = 2.0;
    let n = (per_unit as f64 * length) as usize;
    let dx = length / n as f64;
    let eos = IdealGas::new(GAMMA).map_err(|e| e.to_string())?;
    let eta = 2.0;
    let init: Vec<ParticleInit<f64>> = (0..n)
        .map(|k| ParticleInit {
            x: -(k as f64 + 0.5) * dx,
            v: 1.0,
            m: dx,
            rho: 1.0,
            h: eta * dx,
            u: eos.energy(1.0, 1.0),
        })
        .collect();
    let config = SolverConfig::<f64> {
        smoothing: SmoothingLength::Adaptive { eta },
        timestep: TimeStepControl { cfl: 0.5, ..Default::default() },
        ..Default::default()
    };
    let terms =
        (Pressure::<SigmaTwo, true>(SigmaTwo), MonaghanViscosity::<true>::new(1.0, 2.0).map_err(|e| e.to_string())?);
    let particles = Particles::from_init(&init).map_err(|e| e.to_string())?;
    let mut solver = Solver::<f64, CubicSpline, _, _, _>::new(particles, config, eos, terms, gas_walls(Some(-length))?)
        .map_err(|e| e.to_string())?;
    let t_end = 0.3;
    solver.run_until(t_end, |_| {}).map_err(|e| e.to_string())?;
    solver.evaluate().map_err(|e| e.to_string())?;
    let gas = State { rho: 1.0, u: 1.0, p: 1.0 };
    let exact = Riemann::solve(gas, State { u: -1.0, ..gas }, GAMMA).ok_or("vacuum")?;
    let p = solver.particles();
    let mut l1 = 0.0;
    for k in 0..p.n_fluid() {
        if p.x[k] >= -0.6 {
            l1 += p.m[k] / p.rho[k] * (p.rho[k] - exact.sample(p.x[k] / t_end).rho).abs();
        }
    }
    Ok(l1)
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let mut checks = Vec::new();
    let mut notes = Vec::new();
    rates(&mut checks, &mut notes)?;
    let ns: Vec<usize> = if ctx.full { vec![100, 200, 400, 800, 1600] } else { vec![100, 200, 400, 800] };
    let errs = ns.iter().map(|&n| reflection(n)).collect::<Result<Vec<_>, _>>()?;
    let res: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
    Ok(Outcome {
        series: vec![Series::ordered("wall-reflection shock, cubic spline η = 2", res, errs, 1.0, 0.7)],
        checks,
        notes,
        resolution_label: "particles per unit length".into(),
        error_label: "L1 density error over [−0.6, 0]".into(),
    })
}
