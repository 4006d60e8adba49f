//! Case `axis`: axisymmetric runs with many rings on and next to r = 0, and the Noh
//! implosion at a higher resolution than `axisym/noh` asserts.

use super::{Case, Ctx, Outcome, Table, fmt};
use crate::studies::axisym_noh::{ETA, Geometry, T_END, set_up};
use crate::verify::Check;
use glam::DVec2;
use sph_axisym::setup::ring_smoothing_length;
use sph_axisym::{
    RingKernel, RingLattice, RingMonaghanViscosity, RingPressure, axis_domain_periodic_z, ring_particles,
};
use sph_core::eos::IdealGas;
use sph_core::lattice::SplitMix64;
use sph_core::{Domain, Integrator, NoGhosts, ParticleInit, Solver, SolverConfig, TimeStepControl};
use std::time::Instant;

pub const CASE: Case = Case {
    id: "axis",
    description: "r–z runs (ring kernel, ring pressure and Monaghan viscosity with heating, summation density, ideal gas γ = 5/3, axis as a reflecting plane): (a) a hot gas column converging on the axis, with two extra rings per z row on r = 0 and at r = Δ/8 besides the lattice rings at (k + ½)Δ, for both integrators; (b) the cylindrical Noh implosion at N = 60 (--quick) or 200, and the spherical one at N = 60 (not with --quick), above the finest quick resolutions of `axisym/noh` (50 and 30). Asserted every step: every value finite, r ≥ 0 for every ring (no ring through the axis); at the end no ring that started off the axis is left on it (r < 10⁻³Δ) in (a).",
    run,
};

/// What one axis run saw.
#[derive(Default)]
struct AxisRun {
    failure: Option<String>,
    rings: usize,
    steps: u64,
    wall_s: f64,
    /// Smallest r over every ring and step.
    min_r: f64,
    /// Ring-steps with r < 0.
    negative: usize,
    /// Rings with r < 1e-3 Δ at the end that started farther out.
    on_axis_end: usize,
    /// Rings that started on r = 0.
    on_axis_start: usize,
    /// Plateau density error (Noh only).
    plateau_error: f64,
}

fn drive(
    init: Vec<ParticleInit<DVec2>>,
    domain: Domain,
    integrator: Integrator,
    dx: f64,
    t_end: f64,
    h0: f64,
) -> Result<(AxisRun, sph_core::Particles<DVec2>), String> {
    let mut run = AxisRun { rings: init.len(), min_r: f64::INFINITY, ..Default::default() };
    run.on_axis_start = init.iter().filter(|p| p.x.x == 0.0).count();
    let init_r: Vec<f64> = init.iter().map(|p| p.x.x).collect();
    let particles = ring_particles(&init).map_err(|e| e.to_string())?;
    let config = SolverConfig::<DVec2> {
        domain,
        integrator,
        timestep: TimeStepControl { cfl: 0.3, ..Default::default() },
        ..Default::default()
    };
    let terms = (RingPressure::<true>, RingMonaghanViscosity::<true>::new(1.0, 2.0).map_err(|e| e.to_string())?);
    let eos = IdealGas::new(5.0 / 3.0).map_err(|e| e.to_string())?;
    let mut s = Solver::<DVec2, RingKernel, _, _, NoGhosts>::new(particles, config, eos, terms, NoGhosts)
        .map_err(|e| e.to_string())?;
    let floor = 1e-3 * dx;
    let t0 = Instant::now();
    while s.time() < t_end * (1.0 - 1e-12) {
        let step = (|| -> sph_core::Result<()> {
            s.evaluate()?;
            let dt = s.stable_dt()?.min(t_end - s.time());
            s.step(Some(dt))?;
            Ok(())
        })();
        if let Err(e) = step {
            run.failure = Some(e.to_string());
            break;
        }
        // The ring smoothing length from the last density, capped at the initial h (as in
        // `axisym/noh`).
        let p = s.particles_mut();
        for k in 0..p.n_fluid() {
            let r = p.x[k].x;
            run.min_r = run.min_r.min(r);
            if r < 0.0 {
                run.negative += 1;
            }
            p.h[k] = ring_smoothing_length(p.m[k], p.rho[k], r, ETA, floor).min(h0);
        }
    }
    run.wall_s = t0.elapsed().as_secs_f64();
    run.steps = s.step_count();
    let p = s.particles().clone();
    // Rings that reached the axis: near r = 0 at the end though they started off it.
    run.on_axis_end =
        (0..p.n_fluid()).filter(|&k| p.x[k].x < 1e-3 * dx && init_r[p.id[k] as usize] >= 1e-3 * dx).count();
    Ok((run, p))
}

/// (a): a hot column converging on the axis, with rings on and next to it.
fn crowded(n: usize, integrator: Integrator) -> Result<AxisRun, String> {
    let dx = 1.0 / n as f64;
    let nz = (3.0 * sph_axisym::KAPPA * ETA * 1.05).ceil();
    let lz = nz * dx;
    let u0 = 1.5; // p0 = (γ − 1) ρ u = 1
    let lattice = RingLattice { r_max: 0.5, z_min: 0.0, z_max: lz, dx, eta: ETA, rho0: 1.0, u0 };
    let mut init = lattice.build().map_err(|e| e.to_string())?;
    let mut rng = SplitMix64(5);
    for row in 0..nz as usize {
        let z = (row as f64 + 0.5) * dx;
        for r in [0.0, 0.125 * dx] {
            // Half the mass of the innermost lattice ring each, jittered in z.
            let m = 0.5 * 2.0 * core::f64::consts::PI * 0.5 * dx * dx * dx;
            init.push(ParticleInit {
                x: DVec2::new(r, z + 0.2 * dx * rng.symmetric()),
                v: DVec2::ZERO,
                m,
                rho: 1.0,
                h: ETA * dx,
                u: u0,
            });
        }
    }
    // Converging flow, strongest at mid-radius: v_r = −4 r (0.5 − r).
    for p in &mut init {
        let r = p.x.x;
        p.v = DVec2::new(-4.0 * r * (0.5 - r).max(0.0) * 2.0, 0.0);
    }
    let domain = axis_domain_periodic_z(0.0, lz).map_err(|e| e.to_string())?;
    Ok(drive(init, domain, integrator, dx, 0.3, ETA * dx)?.0)
}

fn noh(geom: Geometry, n: usize) -> Result<AxisRun, String> {
    let (init, domain) = set_up(geom, n)?;
    let dx = 1.0 / n as f64;
    let (mut run, p) = drive(init, domain, Integrator::PredictorCorrector, dx, T_END, ETA * dx)?;
    let r_s = T_END / 3.0;
    let (mut sum, mut cnt) = (0.0, 0usize);
    for k in 0..p.n_fluid() {
        let r = geom.radius(p.x[k]);
        if r > 0.3 * r_s && r < 0.7 * r_s {
            sum += p.rho[k];
            cnt += 1;
        }
    }
    run.plateau_error = (sum / cnt.max(1) as f64 - geom.post_shock()).abs() / geom.post_shock();
    Ok(run)
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let mut out = Outcome::default();
    let mut t = Table::new(
        "Axis runs",
        &[
            "run",
            "rings",
            "steps",
            "wall s",
            "min r / Δ",
            "r < 0 (ring-steps)",
            "on axis at start",
            "reached the axis",
            "plateau ρ error",
            "failure",
        ],
    );
    let crowd_n = if ctx.quick { 40 } else { 80 };
    let mut runs: Vec<(String, AxisRun, bool, f64)> = Vec::new();
    for integrator in [Integrator::Leapfrog, Integrator::PredictorCorrector] {
        runs.push((
            format!("crowded axis, Δ = 1/{crowd_n}, {}", integrator.name()),
            crowded(crowd_n, integrator)?,
            true,
            1.0 / crowd_n as f64,
        ));
    }
    let (nc, ns) = if ctx.quick { (60, 40) } else { (200, 60) };
    runs.push((format!("Noh cylindrical, N = {nc}"), noh(Geometry::Cylindrical, nc)?, false, 1.0 / nc as f64));
    if !ctx.quick {
        runs.push((format!("Noh spherical, N = {ns}"), noh(Geometry::Spherical, ns)?, false, 1.0 / ns as f64));
    }
    for (name, r, crowded, dx) in &runs {
        t.row(vec![
            name.clone(),
            r.rings.to_string(),
            r.steps.to_string(),
            format!("{:.1}", r.wall_s),
            fmt(r.min_r / dx),
            r.negative.to_string(),
            r.on_axis_start.to_string(),
            r.on_axis_end.to_string(),
            if *crowded { "–".into() } else { fmt(r.plateau_error) },
            r.failure.clone().unwrap_or_default(),
        ]);
        out.checks.push(Check::at_most(
            format!("{name}: run failed (0 = completed)"),
            if r.failure.is_some() { 1.0 } else { 0.0 },
            0.0,
        ));
        out.checks.push(Check::at_most(format!("{name}: ring-steps with r < 0"), r.negative as f64, 0.0));
        if *crowded {
            out.checks.push(Check::at_most(
                format!("{name}: rings that reached the axis and stayed"),
                r.on_axis_end as f64,
                0.0,
            ));
        }
    }
    out.tables.push(t);
    let _ = ns;
    out.notes.push("The reflecting axis mirrors a ring that crosses r = 0 (r → −r, U^r → −U^r); a ring exactly on the axis feels no radial force by symmetry, so the rings (a) starts on r = 0 stay there (their r and U^r are exactly 0 throughout); the check is on the rings that start off the axis.".into());
    Ok(out)
}
