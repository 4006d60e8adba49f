//! `axisym/hydrostatic`: a still water column in a cylinder, in r–z with ring-mass wall ghosts.

use super::walls_tank::hydrostatic_density;
use crate::verify::{Check, Ctx, Outcome, Series, Study};
use glam::DVec2;
use sph_axisym::{
    KAPPA, RingContinuity, RingFourtakasDiffusion, RingKernel, RingLattice, RingMonaghanViscosity, RingPressure,
    RingWalls, axis_domain, cylinder_tank, ring_particles,
};
use sph_core::eos::{EquationOfState, Tait};
use sph_core::terms::PairTerm;
use sph_core::{GhostSource, Integrator, Solver, SolverConfig};
use sph_walls::{GhostDensity, GhostStats, Slip, Walls};
use std::time::Instant;

pub const STUDY: Study = Study {
    id: "axisym/hydrostatic",
    description: "Still water in a cylinder (radius R = 0.6, depth H = 0.9, g = 1, c0 = 10√(gH), Tait γ = 7) in r–z: ring continuity, pressure, Monaghan α = 0.02 and ring Fourtakas δ-SPH (δ = 0.1), no-slip floor and side wall from sph-walls with ring-mass ghosts m_G = m_i r_G/r_i, started from the hydrostatic state and run for 5√(H/g) with a velocity damping over the first half: L1 pressure error against the exact hydrostatic profile over the column, near the axis and near the wall, convergent in dx; no wall penetration; the z-force balance Σ m a_z = 0.",
    full_only: false,
    run,
};

const H: f64 = 0.9;
const R: f64 = 0.6;
const G: f64 = 1.0;
const ETA: f64 = 1.2;

/// Outcome of one column run.
struct ColumnRun {
    /// Mean |P − P_exact| / (ρ0 g H) over the column.
    err: f64,
    /// The same over r < R/4.
    err_axis: f64,
    /// The same over r > 3R/4.
    err_wall: f64,
    /// Mean |P − ρ0 g (H − z)| / (ρ0 g H).
    err_linear: f64,
    /// |Σ m a_z| / (M g), averaged over the last √(H/g).
    force_balance: f64,
    /// Largest speed at the end, over √(gH).
    max_speed: f64,
    penetrations: usize,
    steps: u64,
    wall_s: f64,
    n: usize,
}

/// The ghost source of a run: ring-mass ghosts, or (to show what they fix) sph-walls' plain
/// flat-wall ghosts with the source's mass.
trait Ghosts: GhostSource<DVec2> + Sized {
    fn make(walls: Walls<DVec2>) -> Result<Self, String>;
    fn stats(&self) -> GhostStats;
}

impl Ghosts for RingWalls {
    fn make(walls: Walls<DVec2>) -> Result<Self, String> {
        RingWalls::new(walls).map_err(|e| e.to_string())
    }
    fn stats(&self) -> GhostStats {
        RingWalls::stats(self)
    }
}

impl Ghosts for Walls<DVec2> {
    fn make(walls: Walls<DVec2>) -> Result<Self, String> {
        Ok(walls)
    }
    fn stats(&self) -> GhostStats {
        Walls::stats(self)
    }
}

fn run_column<W: Ghosts>(nl: usize, eos: Tait, t_end: f64, t_damp: f64) -> Result<ColumnRun, String> {
    let terms = (
        RingContinuity,
        RingPressure::<false>,
        RingMonaghanViscosity::<false>::new(0.02, 0.0).map_err(|e| e.to_string())?,
        RingFourtakasDiffusion::new(0.1, eos.c0(), eos.rho0(), eos.gamma(), -G).map_err(|e| e.to_string())?,
    );
    run_column_with::<W, _>(nl, eos, t_end, t_damp, terms, Integrator::Leapfrog)
}

/// The study's column with a chosen integrator, with (`diffusion`) or without the ring
/// Fourtakas δ-SPH term: the run-time-against-error sweep of `cargo xtask bench`. Returns
/// (wall seconds of the time loop, L1 pressure error / ρ0 g H).
pub(crate) fn run_column_sweep(nl: usize, integrator: Integrator, diffusion: bool) -> Result<(f64, f64), String> {
    let c0 = 10.0 * (G * H).sqrt();
    let eos = Tait::new(1.0, c0, 7.0, 0.0).map_err(|e| e.to_string())?;
    let t_end = 5.0 * (H / G).sqrt();
    let (cont, pressure) = (RingContinuity, RingPressure::<false>);
    let av = RingMonaghanViscosity::<false>::new(0.02, 0.0).map_err(|e| e.to_string())?;
    let r = if diffusion {
        let delta =
            RingFourtakasDiffusion::new(0.1, eos.c0(), eos.rho0(), eos.gamma(), -G).map_err(|e| e.to_string())?;
        run_column_with::<RingWalls, _>(nl, eos, t_end, 0.5 * t_end, (cont, pressure, av, delta), integrator)?
    } else {
        run_column_with::<RingWalls, _>(nl, eos, t_end, 0.5 * t_end, (cont, pressure, av), integrator)?
    };
    if r.penetrations > 0 {
        return Err(format!("{} rings through a wall", r.penetrations));
    }
    Ok((r.wall_s, r.err))
}

fn run_column_with<W: Ghosts, T: PairTerm<DVec2>>(
    nl: usize,
    eos: Tait,
    t_end: f64,
    t_damp: f64,
    terms: T,
    integrator: Integrator,
) -> Result<ColumnRun, String> {
    let dx = H / nl as f64;
    let es = |e: sph_axisym::AxisymError| e.to_string();
    let lattice = RingLattice { r_max: R, z_min: 0.0, z_max: H, dx, eta: ETA, rho0: eos.rho0(), u0: 0.0 };
    let mut init = lattice.build().map_err(es)?;
    for p in &mut init {
        let rho = hydrostatic_density(&eos, G, H - p.x.y);
        p.m *= rho / p.rho;
        p.rho = rho;
    }
    let n = init.len();
    let mass: f64 = init.iter().map(|p| p.m).sum();
    let particles = ring_particles(&init).map_err(es)?;
    let g = DVec2::new(0.0, -G);
    let walls = Walls::new(KAPPA, g, GhostDensity::Tait { rho0: eos.rho0(), c0: eos.c0(), gamma: eos.gamma() })
        .map_err(|e| e.to_string())?
        .with_body(cylinder_tank(R, 1.5 * H, Slip::NoSlip).map_err(es)?);
    let walls = W::make(walls)?;
    let config = SolverConfig::<DVec2> { domain: axis_domain(), body_force: Some(g), integrator, ..Default::default() };
    let mut solver =
        Solver::<DVec2, RingKernel, _, _, _>::new(particles, config, eos, terms, walls).map_err(|e| e.to_string())?;
    let t0 = Instant::now();
    let mut penetrations = 0;
    let (mut fz_sum, mut fz_time) = (0.0, 0.0);
    let t_avg = t_end - (H / G).sqrt();
    // Damping time: a tenth of the slowest gravity wave of the column, 2π √(R/(πg)) ≈ 2.7
    // √(R/g). Until t_damp the velocities are relaxed every DAMP_EVERY steps by
    // v ← v/(1 + τ_acc/τ), τ_acc the time since the last relaxation (touching the particles
    // costs the leapfrog one extra evaluation, so not every step).
    const DAMP_EVERY: u64 = 10;
    let tau = 0.1 * (R / G).sqrt();
    let mut since_damp = 0.0;
    while solver.time() < t_end * (1.0 - 1e-12) {
        let dt = solver.step(None).map_err(|e| e.to_string())?;
        since_damp += dt;
        penetrations += solver.ghosts().stats().penetrations;
        if solver.time() > t_avg {
            let p = solver.particles();
            let fz: f64 = (0..p.n_fluid()).map(|k| p.m[k] * solver.rates()[k].dv.y).sum();
            fz_sum += fz * dt;
            fz_time += dt;
        }
        if solver.time() < t_damp && solver.step_count().is_multiple_of(DAMP_EVERY) {
            let f = 1.0 / (1.0 + since_damp / tau);
            since_damp = 0.0;
            let p = solver.particles_mut();
            for k in 0..p.n_fluid() {
                p.v[k] *= f;
            }
        }
    }
    let wall_s = t0.elapsed().as_secs_f64();
    let p = solver.particles();
    let scale = eos.rho0() * G * H;
    let (mut e, mut e_lin, mut e_axis, mut n_axis, mut e_wall, mut n_wall) = (0.0, 0.0, 0.0, 0, 0.0, 0);
    let mut vmax = 0.0f64;
    for k in 0..p.n_fluid() {
        let x = p.x[k];
        if x.x > R || x.y < 0.0 {
            penetrations += 1;
        }
        let depth = H - x.y;
        let err = (p.p[k] - eos.pressure(hydrostatic_density(&eos, G, depth), 0.0)).abs();
        e += err;
        e_lin += (p.p[k] - eos.rho0() * G * depth).abs();
        if x.x < 0.25 * R {
            e_axis += err;
            n_axis += 1;
        }
        if x.x > 0.75 * R {
            e_wall += err;
            n_wall += 1;
        }
        vmax = vmax.max(p.v[k].length());
    }
    let nf = p.n_fluid() as f64;
    Ok(ColumnRun {
        err: e / nf / scale,
        err_axis: e_axis / n_axis.max(1) as f64 / scale,
        err_wall: e_wall / n_wall.max(1) as f64 / scale,
        err_linear: e_lin / nf / scale,
        force_balance: (fz_sum / fz_time.max(f64::MIN_POSITIVE)).abs() / (mass * G),
        max_speed: vmax / (G * H).sqrt(),
        penetrations,
        steps: solver.step_count(),
        wall_s,
        n,
    })
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let c0 = 10.0 * (G * H).sqrt();
    let eos = Tait::new(1.0, c0, 7.0, 0.0).map_err(|e| e.to_string())?;
    let t_end = 5.0 * (H / G).sqrt();
    let t_damp = 0.5 * t_end;
    let layers: Vec<usize> = if ctx.full { vec![9, 18, 36, 72] } else { vec![9, 18, 36] };
    let mut runs = Vec::new();
    let mut notes = Vec::new();
    for &nl in &layers {
        let r = run_column::<RingWalls>(nl, eos, t_end, t_damp)?;
        notes.push(format!(
            "H/dx = {nl} (R/dx = {}): {} rings, {} steps, {:.2} s; L1 error {:.3e} (r < R/4: {:.3e}, r > 3R/4: {:.3e}; against ρ0 g (H − z): {:.3e}); |Σ m a_z|/(M g) {:.2e}; max |v|/√(gH) {:.2e}; penetrations {}",
            nl * 2 / 3,
            r.n,
            r.steps,
            r.wall_s,
            r.err,
            r.err_axis,
            r.err_wall,
            r.err_linear,
            r.force_balance,
            r.max_speed,
            r.penetrations
        ));
        runs.push(r);
    }
    notes.push(format!("Ring kernel, h = {ETA} dx; leapfrog; velocity damping v ← v/(1 + Δt/τ), τ = 0.1 √(R/g), every 10 steps (Δt the time since the last) for t < {t_damp:.2}; the force balance is averaged over the last √(H/g). The linear reference ρ0 g (H − z) differs from the exact weakly compressible one by 1/600 of ρ0 g H in L1 (the compressibility, g H/c0² = 0.01), a floor for that figure."));
    // The same column with sph-walls' flat-wall ghosts (mass m_i whatever r_G): the ghost
    // layer behind r = R is too light, the rings near the wall see a density deficit and the
    // column does not hold.
    let plain = run_column::<Walls<DVec2>>(layers[0], eos, t_end, t_damp)?;
    let ring = &runs[0];
    notes.push(format!(
        "Without the ring mass (ghosts with m_G = m_i), H/dx = {}: L1 error {:.3e} (r > 3R/4: {:.3e}), {} penetrations, max |v|/√(gH) {:.2e}; with it {:.3e}, {} penetrations.",
        layers[0], plain.err, plain.err_wall, plain.penetrations, plain.max_speed, ring.err, ring.penetrations
    ));
    let res: Vec<f64> = layers.iter().map(|&n| n as f64).collect();
    let finest = runs.last().ok_or("no runs")?;
    let penetrations: usize = runs.iter().map(|r| r.penetrations).sum();
    let worst_balance = runs.iter().map(|r| r.force_balance).fold(0.0f64, f64::max);
    Ok(Outcome {
        series: vec![
            Series::ordered(
                "column, pressure L1 error / (ρ0 g H)",
                res.clone(),
                runs.iter().map(|r| r.err).collect(),
                1.0,
                0.7,
            ),
            Series::ordered(
                "near the axis (r < R/4)",
                res.clone(),
                runs.iter().map(|r| r.err_axis).collect(),
                1.0,
                0.7,
            ),
            Series::ordered(
                "near the side wall (r > 3R/4)",
                res.clone(),
                runs.iter().map(|r| r.err_wall).collect(),
                1.0,
                0.7,
            ),
            Series::informational("against ρ0 g (H − z)", res, runs.iter().map(|r| r.err_linear).collect()),
        ],
        checks: vec![
            Check::at_most("rings through a wall (all resolutions)", penetrations as f64, 0.0),
            Check::at_most("pressure L1 error / (ρ0 g H), finest", finest.err, 3e-3),
            Check::at_most("near-axis pressure L1 error / (ρ0 g H), finest", finest.err_axis, 1e-2),
            Check::at_most("near-wall pressure L1 error / (ρ0 g H), finest", finest.err_wall, 1e-3),
            Check::at_most("|Σ m a_z| / (M g), worst resolution", worst_balance, 1e-3),
            Check::at_least(
                "error with flat-mass ghosts / error with ring-mass ghosts, coarsest",
                plain.err / ring.err,
                10.0,
            ),
        ],
        notes,
        resolution_label: "H/dx".into(),
        error_label: "L1 pressure error / ρ0 g H".into(),
    })
}
