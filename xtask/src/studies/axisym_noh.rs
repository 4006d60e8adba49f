//! `axisym/noh`: the cylindrical and spherical Noh implosions in r–z.

use crate::verify::{Check, Ctx, Outcome, Series, Study, outermost_crossing, run_with_smoothing};
use glam::DVec2;
use sph_axisym::setup::ring_smoothing_length;
use sph_axisym::{
    RingArtificialConductivity, RingKernel, RingLattice, RingMonaghanViscosity, RingPressure, axis_domain,
    axis_domain_periodic_z, ring_particles,
};
use sph_core::eos::IdealGas;
use sph_core::{Domain, Integrator, NoGhosts, ParticleInit, Solver, SolverConfig, TimeStepControl};
use std::time::Instant;

pub const STUDY: Study = Study {
    id: "axisym/noh",
    description: "Noh implosions (γ = 5/3, ρ0 = 1, u0 = −1, p0 = 0) in r–z at t = 0.6: cylindrical (uniform in z, periodic z) and spherical (a half-disk of rings); ring pressure with compression work, ring Monaghan viscosity α = 1, β = 2 with heating, ring artificial conductivity α_u = 1 (Price 2008; the finest resolution also without it), summation density, ring smoothing length h = 1.2 √(m/(2πrρ)) capped at its initial value, predictor–corrector. Shock at r = t/3 = 0.2, post-shock density 16 (cylindrical) and 64 (spherical): errors of the shock radius and of the plateau density against resolution.",
    full_only: false,
    run,
};

const GAMMA: f64 = 5.0 / 3.0;
pub(crate) const T_END: f64 = 0.6;
pub(crate) const ETA: f64 = 1.2;
/// Price's artificial conductivity coefficient (his value; docs shocks.md §1).
const ALPHA_U: f64 = 1.0;
const R_SHOCK: f64 = T_END / 3.0;

#[derive(Clone, Copy, PartialEq)]
pub(crate) enum Geometry {
    Cylindrical,
    Spherical,
}

impl Geometry {
    pub(crate) fn name(self) -> &'static str {
        match self {
            Geometry::Cylindrical => "cylindrical",
            Geometry::Spherical => "spherical",
        }
    }
    /// Radius that the flow converges on.
    pub(crate) fn radius(self, x: DVec2) -> f64 {
        match self {
            Geometry::Cylindrical => x.x,
            Geometry::Spherical => x.length(),
        }
    }
    pub(crate) fn post_shock(self) -> f64 {
        match self {
            Geometry::Cylindrical => 16.0,
            Geometry::Spherical => 64.0,
        }
    }
    /// Exact pre-shock density just outside the shock, `(1 + t/r)^(d−1)`.
    fn pre_shock(self) -> f64 {
        let f = 1.0 + T_END / R_SHOCK;
        match self {
            Geometry::Cylindrical => f,
            Geometry::Spherical => f * f,
        }
    }
}

struct NohRun {
    shock_error: f64,
    plateau_error: f64,
    rings: usize,
    steps: u64,
    wall_s: f64,
    energy_drift: f64,
}

pub(crate) fn set_up(geom: Geometry, n: usize) -> Result<(Vec<ParticleInit<DVec2>>, Domain), String> {
    let dx = 1.0 / n as f64;
    let err = |e: sph_axisym::AxisymError| e.to_string();
    match geom {
        Geometry::Cylindrical => {
            // z period: three kernel supports of the initial rings, in whole spacings.
            let nz = (3.0 * sph_axisym::KAPPA * ETA * 1.05).ceil();
            let lz = nz * dx;
            let lattice = RingLattice { r_max: 1.0, z_min: 0.0, z_max: lz, dx, eta: ETA, rho0: 1.0, u0: 0.0 };
            let mut init = lattice.build().map_err(err)?;
            for p in &mut init {
                p.v = DVec2::new(-1.0, 0.0);
            }
            Ok((init, axis_domain_periodic_z(0.0, lz).map_err(err)?))
        }
        Geometry::Spherical => {
            let lattice = RingLattice { r_max: 1.0, z_min: -1.0, z_max: 1.0, dx, eta: ETA, rho0: 1.0, u0: 0.0 };
            let mut init: Vec<_> = lattice.build().map_err(err)?.into_iter().filter(|p| p.x.length() <= 1.0).collect();
            for p in &mut init {
                p.v = -p.x / p.x.length();
            }
            Ok((init, axis_domain()))
        }
    }
}

fn run_noh(geom: Geometry, n: usize, alpha_u: f64) -> Result<NohRun, String> {
    run_noh_with(geom, n, Integrator::PredictorCorrector, (1.0, 2.0), alpha_u)
}

/// The study's implosion with a chosen integrator and viscosity `(α, β)`: the
/// run-time-against-error sweep of `cargo xtask bench`. Returns (wall seconds, plateau
/// density error).
pub(crate) fn run_noh_sweep(
    geom: Geometry,
    n: usize,
    integrator: Integrator,
    (alpha_beta, alpha_u): ((f64, f64), f64),
) -> Result<(f64, f64), String> {
    run_noh_with(geom, n, integrator, alpha_beta, alpha_u).map(|r| (r.wall_s, r.plateau_error))
}

fn run_noh_with(
    geom: Geometry,
    n: usize,
    integrator: Integrator,
    (alpha, beta): (f64, f64),
    alpha_u: f64,
) -> Result<NohRun, String> {
    let (init, domain) = set_up(geom, n)?;
    let rings = init.len();
    let particles = ring_particles(&init).map_err(|e| e.to_string())?;
    let config = SolverConfig::<DVec2> {
        domain,
        integrator,
        timestep: TimeStepControl { cfl: 0.3, ..Default::default() },
        ..Default::default()
    };
    let terms = (
        RingPressure::<true>,
        RingMonaghanViscosity::<true>::new(alpha, beta).map_err(|e| e.to_string())?,
        RingArtificialConductivity::new(alpha_u).map_err(|e| e.to_string())?,
    );
    let eos = IdealGas::new(GAMMA).map_err(|e| e.to_string())?;
    let mut solver = Solver::<DVec2, RingKernel, _, _, NoGhosts>::new(particles, config, eos, terms, NoGhosts)
        .map_err(|e| e.to_string())?;
    let e0 = solver.particles().fluid_total_energy();
    let floor = 1e-3 / n as f64;
    let h0 = ETA / n as f64;
    let t0 = Instant::now();
    // The ring smoothing length, capped at the initial h: the gas only compresses, and the cap
    // keeps the truncated summation density of the free outer edge from inflating h there.
    let rule = |m: f64, rho: f64, x: DVec2| ring_smoothing_length(m, rho, x.x, ETA, floor).min(h0);
    run_with_smoothing(&mut solver, T_END, rule)?;
    let wall_s = t0.elapsed().as_secs_f64();
    let p = solver.particles();
    // Binned radial profile of the density, bins of a quarter of the initial spacing.
    let bin = 0.25 / n as f64;
    let nb = (0.4 / bin).ceil() as usize;
    let mut sum = vec![0.0; nb];
    let mut cnt = vec![0usize; nb];
    let (mut plateau, mut plateau_n) = (0.0, 0usize);
    for k in 0..p.n_fluid() {
        let r = geom.radius(p.x[k]);
        let b = (r / bin) as usize;
        if b < nb {
            sum[b] += p.rho[k];
            cnt[b] += 1;
        }
        if r > 0.3 * R_SHOCK && r < 0.7 * R_SHOCK {
            plateau += p.rho[k];
            plateau_n += 1;
        }
    }
    let mid = 0.5 * (geom.post_shock() + geom.pre_shock());
    let means: Vec<Option<f64>> = (0..nb).map(|b| (cnt[b] > 0).then(|| sum[b] / cnt[b] as f64)).collect();
    // The outermost bin whose mean density reaches the mid value, interpolated with the next.
    let shock = outermost_crossing(&means, bin, mid).unwrap_or(f64::NAN);
    let plateau = plateau / plateau_n.max(1) as f64;
    Ok(NohRun {
        shock_error: (shock - R_SHOCK).abs() / R_SHOCK,
        plateau_error: (plateau - geom.post_shock()).abs() / geom.post_shock(),
        rings,
        steps: solver.step_count(),
        wall_s,
        energy_drift: (p.fluid_total_energy() / e0 - 1.0).abs(),
    })
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let mut series = Vec::new();
    let mut checks = Vec::new();
    let mut notes = vec![
        "Shock radius: where the binned radial density profile (bins Δ/4) crosses the mean of the exact pre- and post-shock densities; plateau: mean density for 0.3 r_s < r < 0.7 r_s (clear of the wall-heating dip at the centre and of the shock).".into(),
    ];
    for (geom, ns) in [
        (Geometry::Cylindrical, if ctx.full { vec![25, 50, 100, 200] } else { vec![25, 50] }),
        // N = 20 is left out of --full: with the conductivity its plateau (29 of 64) never reaches the
        // shock-detection level, and a series with an undetected shock cannot fit an order.
        (Geometry::Spherical, if ctx.full { vec![30, 40, 60] } else { vec![20, 30] }),
    ] {
        let runs = ns.iter().map(|&n| run_noh(geom, n, ALPHA_U)).collect::<Result<Vec<_>, _>>()?;
        let res: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
        for (r, &n) in runs.iter().zip(&ns) {
            notes.push(format!(
                "{} N = {n}: {} rings, {} steps, {:.2} s; shock radius error {:.3e}, plateau density error {:.3e}, energy drift {:.1e}",
                geom.name(),
                r.rings,
                r.steps,
                r.wall_s,
                r.shock_error,
                r.plateau_error,
                r.energy_drift
            ));
        }
        let finest = runs.last().ok_or("no runs")?;
        // The finest resolution without the conductivity, for its effect.
        let n_last = *ns.last().ok_or("no resolutions")?;
        let plain = run_noh(geom, n_last, 0.0)?;
        notes.push(format!(
            "{} N = {n_last} without artificial conductivity: shock radius error {:.3e}, plateau density error {:.3e}, {} steps",
            geom.name(),
            plain.shock_error,
            plain.plateau_error,
            plain.steps
        ));
        if geom == Geometry::Cylindrical {
            checks.push(Check::at_most(
                "cylindrical plateau error with conductivity over without, finest",
                finest.plateau_error / plain.plateau_error,
                1.0,
            ));
        }
        series.push(Series::ordered(
            format!("{} plateau density", geom.name()),
            res.clone(),
            runs.iter().map(|r| r.plateau_error).collect(),
            1.0,
            0.6,
        ));
        // The shock radius is first order once the shock is ~20 rings from the axis; the quick
        // resolutions (5–10 rings) are pre-asymptotic, so it is asserted with --full only.
        let shock: Vec<f64> = runs.iter().map(|r| r.shock_error).collect();
        let label = format!("{} shock radius", geom.name());
        series.push(if ctx.full {
            Series::ordered(label, res, shock, 1.0, 0.6)
        } else {
            Series::informational(label, res, shock)
        });
        // Bounds at the finest resolution (quick: N = 50 / 30; full: N = 200 / 60).
        let (shock_bound, plateau_bound) = match (geom, ctx.full) {
            (Geometry::Cylindrical, false) => (0.15, 0.2),
            (Geometry::Cylindrical, true) => (0.1, 0.1),
            (Geometry::Spherical, false) => (0.2, 0.45),
            (Geometry::Spherical, true) => (0.15, 0.3),
        };
        checks.push(Check::at_most(
            format!("{} shock radius error, finest", geom.name()),
            finest.shock_error,
            shock_bound,
        ));
        checks.push(Check::at_most(
            format!("{} plateau density error, finest", geom.name()),
            finest.plateau_error,
            plateau_bound,
        ));
        // 2e-3: since the predictor–corrector mirrors its start state at the axis (rings that
        // cross r = 0 in a half step bounce into the inflow instead of hovering at the axis with
        // their incoming velocity), the cylindrical quick run drifts by 1.1e-3 (6.4e-4 before).
        checks.push(Check::at_most(format!("{} energy drift, finest", geom.name()), finest.energy_drift, 2e-3));
    }
    Ok(Outcome {
        series,
        checks,
        notes,
        resolution_label: "rings per unit length".into(),
        error_label: "relative error".into(),
    })
}
