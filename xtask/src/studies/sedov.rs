//! `core/sedov` and `axisym/sedov`: the Sedov–Taylor blast wave, cylindrical in 2D Cartesian
//! and spherical in r–z, against the similarity solution the project integrates
//! (`exact::sedov`).

use crate::exact::sedov::Sedov;
use crate::verify::{Check, Ctx, Outcome, Series, Study, outermost_crossing, run_with_smoothing};
use glam::DVec2;
use sph_axisym::{
    RingArtificialConductivity, RingKernel, RingLattice, RingMonaghanViscosity, RingPressure, axis_domain,
    ring_particles,
};
use sph_core::eos::IdealGas;
use sph_core::kernel::{Kernel, WendlandC2};
use sph_core::terms::{ArtificialConductivity, MonaghanViscosity, Pressure, SigmaTwo};
use sph_core::{Domain, NoGhosts, ParticleInit, Particles, Solver, SolverConfig, TimeStepControl, lattice};
use std::time::Instant;

pub const CARTESIAN: Study = Study {
    id: "core/sedov",
    description: "The cylindrical Sedov–Taylor blast in 2D Cartesian (γ = 1.4, ρ0 = 1, E = 1 deposited with kernel weights within 2h of the centre, ambient p0 = 1e-6; periodic box [−0.5, 0.5]²), Wendland C2 h = 1.3Δ fixed, summation density, σ = 2 pressure with work, Monaghan α = 1, β = 2 with heating, artificial conductivity α_u = 1, predictor–corrector, to the time the exact shock reaches R = 0.35: the shock radius (where the binned density rises through the midpoint of ambient and peak) against the similarity solution ξ0 = 1.00402 (integrated by the project), the L1 density error of the profile, and the total energy.",
    full_only: false,
    run: run_cartesian,
};

pub const RZ: Study = Study {
    id: "axisym/sedov",
    description: "The spherical and the cylindrical Sedov–Taylor blast in r–z (γ = 1.4, ρ0 = 1, E = 1 within 2h of the origin or per unit length along the axis, p0 = 1e-6; a half-disk of rings of radius 0.5, or rings uniform in z over a periodic z), ring kernel h = 1.2Δ fixed, summation density, ring pressure with work, ring Monaghan α = 1, β = 2 with heating, ring artificial conductivity α_u = 1, predictor–corrector, to the time the exact shock reaches R = 0.35: shock radius against ξ0 = 1.03278 (spherical) and 1.00402 (cylindrical), L1 density error, total energy.",
    full_only: false,
    run: run_rz,
};

const GAMMA: f64 = 1.4;
const E_BLAST: f64 = 1.0;
const P_AMBIENT: f64 = 1e-6;
const R_END: f64 = 0.35;
/// The largest smoothing length over the initial one.
const H_CAP: f64 = 2.0;

struct Blast {
    shock_error: f64,
    l1: f64,
    energy_drift: f64,
    particles: usize,
    steps: u64,
    wall_s: f64,
}

/// The blast's energy into the particles within `2h` of the centre, weighted by `W(r, h)`
/// of the kernel shape `w`, on top of the ambient energy.
fn deposit(
    init: &mut [ParticleInit<impl sph_core::Vector>],
    r: impl Fn(usize) -> f64,
    h: f64,
    w: impl Fn(f64) -> f64,
    energy: f64,
) {
    let inside: Vec<usize> = (0..init.len()).filter(|&k| r(k) < 2.0 * h).collect();
    let total: f64 = inside.iter().map(|&k| init[k].m * w(r(k))).sum();
    for &k in &inside {
        init[k].u += energy * w(r(k)) / total;
    }
}

/// Shock radius (peak of the binned density), the volume-weighted L1 density error within
/// `1.2 R` against the similarity profile, from the particles' radii, densities and volumes.
fn measure(exact: &Sedov, t: f64, pts: impl Iterator<Item = (f64, f64, f64)> + Clone, dx: f64) -> (f64, f64) {
    let r_exact = exact.shock_radius(E_BLAST, 1.0, t);
    let bin = 0.5 * dx;
    let nb = (0.5 / bin).ceil() as usize;
    let (mut sum, mut cnt) = (vec![0.0; nb], vec![0usize; nb]);
    let (mut l1, mut vol) = (0.0, 0.0);
    for (r, rho, v) in pts {
        let b = (r / bin) as usize;
        if b < nb {
            sum[b] += rho;
            cnt[b] += 1;
        }
        if r < 1.2 * r_exact {
            l1 += v * (rho - exact.density_ratio(r / r_exact)).abs();
            vol += v;
        }
    }
    let means: Vec<Option<f64>> = (0..nb).map(|b| (cnt[b] > 0).then(|| sum[b] / cnt[b] as f64)).collect();
    // The shock: where the binned profile, coming in from outside, first rises through the
    // midpoint between the ambient density and the profile's peak (the middle of the smeared
    // jump; the peak itself sits a kernel width behind the front and moves by whole bins).
    let peak = means.iter().flatten().fold(0.0, |a: f64, &d| a.max(d));
    let r_shock = outermost_crossing(&means, bin, 0.5 * (1.0 + peak)).unwrap_or(f64::NAN);
    ((r_shock - r_exact).abs() / r_exact, l1 / vol)
}

fn blast_2d(n: usize, exact: &Sedov) -> Result<Blast, String> {
    let e = |e: sph_core::SphError| e.to_string();
    let dx = 1.0 / n as f64;
    let h = 1.3 * dx;
    let eos = IdealGas::new(GAMMA).map_err(e)?;
    let u0 = P_AMBIENT / ((GAMMA - 1.0) * 1.0);
    let lo = DVec2::splat(-0.5);
    let mut init: Vec<ParticleInit<DVec2>> = lattice::regular(lo, -lo, dx)
        .map_err(e)?
        .into_iter()
        .map(|x| ParticleInit { x, v: DVec2::ZERO, m: dx * dx, rho: 1.0, h, u: u0 })
        .collect();
    let xs: Vec<DVec2> = init.iter().map(|p| p.x).collect();
    deposit(&mut init, |k| xs[k].length(), h, |r| WendlandC2::value::<DVec2, f64>(r, h), E_BLAST);
    let config = SolverConfig::<DVec2> {
        domain: Domain::periodic_box(lo, -lo).map_err(e)?,
        integrator: sph_core::Integrator::PredictorCorrector,
        timestep: TimeStepControl { cfl: 0.3, ..Default::default() },
        ..Default::default()
    };
    let terms = (
        Pressure::<_, true>(SigmaTwo),
        MonaghanViscosity::<true>::new(1.0, 2.0).map_err(e)?,
        ArtificialConductivity::new(1.0).map_err(e)?,
    );
    let particles = Particles::from_init(&init).map_err(e)?;
    let mut s = Solver::<DVec2, WendlandC2, _, _, NoGhosts>::new(particles, config, eos, terms, NoGhosts).map_err(e)?;
    let t_end = (R_END / exact.xi0).powf(2.0);
    // h = 1.3 √(m/ρ), between h0/2 and 2h0: the evacuated centre cannot hold its density at
    // the floor m W(0) of a fixed h, and the cap keeps the cell list's cells small.
    let rule = move |m: f64, rho: f64, _: DVec2| (1.3 * (m / rho).sqrt()).clamp(0.5 * h, H_CAP * h);
    run_blast(&mut s, t_end, exact, dx, (|x: DVec2| x.length(), &rule))
}

fn blast_rz(n: usize, exact: &Sedov, spherical: bool) -> Result<Blast, String> {
    let e = |e: sph_core::SphError| e.to_string();
    let ea = |e: sph_axisym::AxisymError| e.to_string();
    let dx = 0.5 / n as f64;
    let eta = 1.2;
    let h = eta * dx;
    let eos = IdealGas::new(GAMMA).map_err(e)?;
    let u0 = P_AMBIENT / (GAMMA - 1.0);
    // Spherical: a half-disk of rings about the origin. Cylindrical: rings uniform in z over a
    // period of three kernel supports, the blast on the axis (its energy E per unit length).
    let lz = (3.0 * sph_axisym::KAPPA * eta * H_CAP).ceil() * dx; // h grows to H_CAP h0
    let (lattice, domain) = if spherical {
        (RingLattice { r_max: 0.5, z_min: -0.5, z_max: 0.5, dx, eta, rho0: 1.0, u0 }, axis_domain())
    } else {
        let d = sph_axisym::axis_domain_periodic_z(0.0, lz).map_err(ea)?;
        (RingLattice { r_max: 0.5, z_min: 0.0, z_max: lz, dx, eta, rho0: 1.0, u0 }, d)
    };
    let radius = move |x: DVec2| if spherical { x.length() } else { x.x };
    let mut init: Vec<ParticleInit<DVec2>> =
        lattice.build().map_err(ea)?.into_iter().filter(|p| radius(p.x) <= 0.5).collect();
    let xs: Vec<DVec2> = init.iter().map(|p| p.x).collect();
    let energy = if spherical { E_BLAST } else { E_BLAST * lz };
    // The 3D Gaussian's shape: the ring kernel's own.
    deposit(&mut init, |k| radius(xs[k]), h, |r| (-(r * r) / (h * h)).exp(), energy);
    let config = SolverConfig::<DVec2> {
        domain,
        integrator: sph_core::Integrator::PredictorCorrector,
        timestep: TimeStepControl { cfl: 0.3, ..Default::default() },
        ..Default::default()
    };
    let terms = (
        RingPressure::<true>,
        RingMonaghanViscosity::<true>::new(1.0, 2.0).map_err(e)?,
        RingArtificialConductivity::new(1.0).map_err(e)?,
    );
    let particles = ring_particles(&init).map_err(ea)?;
    let mut s = Solver::<DVec2, RingKernel, _, _, NoGhosts>::new(particles, config, eos, terms, NoGhosts).map_err(e)?;
    let t_end = (R_END / exact.xi0).powf(if spherical { 2.5 } else { 2.0 });
    let floor = 1e-3 * dx;
    let rule = move |m: f64, rho: f64, x: DVec2| {
        sph_axisym::setup::ring_smoothing_length(m, rho, x.x, eta, floor).clamp(0.5 * h, H_CAP * h)
    };
    run_blast(&mut s, t_end, exact, dx, (radius, &rule))
}

/// How a particle's smoothing length follows its density: `h(m, ρ, x)`.
type HRule = dyn Fn(f64, f64, DVec2) -> f64;

fn run_blast<K, T>(
    s: &mut Solver<DVec2, K, IdealGas, T, NoGhosts>,
    t_end: f64,
    exact: &Sedov,
    dx: f64,
    (radius, h_of): (impl Fn(DVec2) -> f64, &HRule),
) -> Result<Blast, String>
where
    K: sph_core::kernel::PairKernel<DVec2>,
    T: sph_core::terms::PairTerm<DVec2>,
{
    let e0 = s.particles().fluid_total_energy();
    let t0 = Instant::now();
    run_with_smoothing(s, t_end, h_of)?;
    let wall_s = t0.elapsed().as_secs_f64();
    let p = s.particles();
    let nf = p.n_fluid();
    let pts = (0..nf).map(|k| (radius(p.x[k]), p.rho[k], p.m[k] / p.rho[k]));
    let (shock_error, l1) = measure(exact, t_end, pts, dx);
    Ok(Blast {
        shock_error,
        l1,
        energy_drift: (p.fluid_total_energy() / e0 - 1.0).abs(),
        particles: nf,
        steps: s.step_count(),
        wall_s,
    })
}

fn outcome(
    label: &str,
    ns: &[usize],
    runs: &[Blast],
    (exact, shock_bound): (&Sedov, f64),
    mut notes: Vec<String>,
) -> Outcome {
    notes.insert(0, format!("similarity solution: ξ0 = {:.6} (γ = {GAMMA}, j = {})", exact.xi0, exact.dim));
    for (r, n) in runs.iter().zip(ns) {
        notes.push(format!(
            "{label}, n = {n} ({} particles): shock radius error {:.3e}, L1 density error {:.3e}, energy drift {:.1e}, {} steps, {:.1} s",
            r.particles, r.shock_error, r.l1, r.energy_drift, r.steps, r.wall_s
        ));
    }
    let res: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
    let last = runs.last();
    let drift = runs.iter().map(|r| r.energy_drift).fold(0.0, f64::max);
    Outcome {
        series: vec![
            Series::ordered(
                format!("{label} L1 density error"),
                res.clone(),
                runs.iter().map(|r| r.l1).collect(),
                1.0,
                0.4,
            ),
            Series::ordered(
                format!("{label} shock radius error"),
                res,
                runs.iter().map(|r| r.shock_error).collect(),
                1.0,
                0.6,
            ),
        ],
        checks: vec![
            Check::at_most(
                format!("{label}: shock radius error, finest"),
                last.map_or(f64::NAN, |r| r.shock_error),
                shock_bound,
            ),
            Check::at_most(format!("{label}: total energy drift, every run"), drift, 1e-2),
        ],
        notes,
        resolution_label: "particles per unit length".into(),
        error_label: "relative error / L1".into(),
    }
}

fn run_cartesian(ctx: &Ctx) -> Result<Outcome, String> {
    let exact = Sedov::solve(2, GAMMA, 20_000).ok_or("similarity solution")?;
    let ns: Vec<usize> = if ctx.full { vec![50, 100, 200, 400] } else { vec![50, 100, 200] };
    let runs = ns.iter().map(|&n| blast_2d(n, &exact)).collect::<Result<Vec<_>, _>>()?;
    // The shock issue's target: within 1% of the similarity solution (quick finest n = 200).
    Ok(outcome("2D cylindrical", &ns, &runs, (&exact, 0.01), Vec::new()))
}

fn run_rz(ctx: &Ctx) -> Result<Outcome, String> {
    let mut merged: Option<Outcome> = None;
    for (spherical, label) in [(true, "r–z spherical"), (false, "r–z cylindrical")] {
        let exact = Sedov::solve(if spherical { 3 } else { 2 }, GAMMA, 20_000).ok_or("similarity solution")?;
        let ns: Vec<usize> = if ctx.full { vec![25, 50, 100] } else { vec![25, 50] };
        let runs = ns.iter().map(|&n| blast_rz(n, &exact, spherical)).collect::<Result<Vec<_>, _>>()?;
        // Quick finest n = 50 rings from the centre to the edge: 5%; `--full` adds n = 100.
        let bound = if ctx.full { 0.03 } else { 0.05 };
        let o = outcome(label, &ns, &runs, (&exact, bound), Vec::new());
        merged = Some(match merged {
            None => o,
            Some(mut m) => {
                m.series.extend(o.series);
                m.checks.extend(o.checks);
                m.notes.extend(o.notes);
                m
            }
        });
    }
    let mut o = merged.ok_or("no geometry")?;
    o.notes.insert(0, "n rings across the radius 0.5 of the body".into());
    Ok(o)
}
