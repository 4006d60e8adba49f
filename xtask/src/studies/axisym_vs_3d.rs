//! `axisym/vs-3d`: the spherical Sod problem in r–z and in 3D Cartesian at the same dx.

use crate::exact::radial;
use crate::exact::riemann::State;
use crate::verify::{Check, Ctx, Outcome, Series, Study};
use glam::{DVec2, DVec3};
use sph_axisym::{KAPPA, RingKernel, RingLattice, RingMonaghanViscosity, RingPressure, RingWalls, ring_particles};
use sph_core::eos::IdealGas;
use sph_core::kernel::{Kernel, TruncatedGaussian};
use sph_core::terms::{MonaghanViscosity, Pressure, SigmaTwo};
use sph_core::{GhostSource, ParticleInit, Particles, Solver, SolverConfig, TimeStepControl, Vector, lattice};
use sph_walls::{GhostDensity, Motion, Rectangle, Segment, Slip, WallBody, Walls};
use std::time::Instant;

pub const STUDY: Study = Study {
    id: "axisym/vs-3d",
    description: "Spherical Sod problem (ideal gas γ = 1.4, ρ, p = 1, 1 inside radius 0.4 and 0.125, 0.1 outside, at rest) to t = 0.15, run in r–z (ring kernel, ring pressure and Monaghan viscosity with energy) and in 3D Cartesian (the 3D Gaussian truncated at 3h, the same h = 1.2 dx), both on the same lattice spacing with free-slip mirror planes (z = 0 in r–z; x, y, z = 0 in 3D): the L1 difference of the binned radial profiles between the two shrinks with dx and stays within their distance to a 1D spherical finite-volume reference; the wall-time speed-up of r–z over 3D.",
    full_only: false,
    run,
};

const GAMMA: f64 = 1.4;
const T_END: f64 = 0.15;
const ETA: f64 = 1.2;
/// Half-width of the particle box (a quarter of the meridional plane, an octant in 3D).
const L: f64 = 1.0;
/// Profiles are compared for spherical radius s ≤ S_MAX: the rarefaction from the free outer
/// edge (speed c = 1.06 into the outer gas) and the edge's kernel deficit stay beyond it.
const S_MAX: f64 = 0.7;
const R0: f64 = 0.4;

fn initial(s: f64) -> State {
    if s < R0 { State { rho: 1.0, u: 0.0, p: 1.0 } } else { State { rho: 0.125, u: 0.0, p: 0.1 } }
}

/// A particle's spherical radius and the fields the profiles are made of.
#[derive(Clone, Copy)]
struct Sample {
    s: f64,
    vol: f64,
    rho: f64,
    p: f64,
    u: f64,
}

struct BlastRun {
    samples: Vec<Sample>,
    n: usize,
    steps: u64,
    wall_s: f64,
}

fn samples<V: Vector>(p: &Particles<V>) -> Vec<Sample> {
    (0..p.n_fluid())
        .map(|k| {
            let x = p.x[k];
            let s = x.norm();
            let u = if s > 0.0 { p.v[k].dot(x) / s } else { 0.0 };
            Sample { s, vol: p.m[k] / p.rho[k], rho: p.rho[k], p: p.p[k], u }
        })
        .collect()
}

fn run_solver<V: Vector, K: sph_core::kernel::PairKernel<V>, T: sph_core::terms::PairTerm<V>, G: GhostSource<V>>(
    init: &[ParticleInit<V>],
    domain: sph_core::Domain,
    terms: T,
    ghosts: G,
) -> Result<BlastRun, String> {
    let particles = Particles::from_init(init).map_err(|e| e.to_string())?;
    let config = SolverConfig::<V> {
        domain,
        timestep: TimeStepControl { cfl: 0.4, ..Default::default() },
        ..Default::default()
    };
    let eos = IdealGas::new(GAMMA).map_err(|e| e.to_string())?;
    let mut solver = Solver::<V, K, _, _, _>::new(particles, config, eos, terms, ghosts).map_err(|e| e.to_string())?;
    let t0 = Instant::now();
    solver.run_until(T_END, |_| {}).map_err(|e| e.to_string())?;
    solver.evaluate().map_err(|e| e.to_string())?;
    let wall_s = t0.elapsed().as_secs_f64();
    Ok(BlastRun { samples: samples(solver.particles()), n: init.len(), steps: solver.step_count(), wall_s })
}

fn energy(s: State) -> f64 {
    s.p / ((GAMMA - 1.0) * s.rho)
}

/// The r–z run: rings on `[0, L]²` of the meridional quarter-plane, z = 0 a free-slip mirror.
fn run_rz(n: usize) -> Result<BlastRun, String> {
    let dx = L / n as f64;
    let es = |e: sph_axisym::AxisymError| e.to_string();
    let lattice = RingLattice { r_max: L, z_min: 0.0, z_max: L, dx, eta: ETA, rho0: 1.0, u0: 0.0 };
    let mut init = lattice.build().map_err(es)?;
    for p in &mut init {
        let st = initial(p.x.length());
        p.m *= st.rho;
        p.rho = st.rho;
        p.u = energy(st);
    }
    let floor = Segment::new("z = 0", DVec2::ZERO, DVec2::new(2.0 * L, 0.0), DVec2::Y).map_err(|e| e.to_string())?;
    let walls = Walls::new(KAPPA, DVec2::ZERO, GhostDensity::Mirror)
        .map_err(|e| e.to_string())?
        .with_body(WallBody::new("mirror", Motion::fixed(), Slip::FreeSlip).with_wall(floor));
    let walls = RingWalls::new(walls).map_err(es)?;
    ring_particles(&init).map_err(es)?;
    let terms = (RingPressure::<true>, RingMonaghanViscosity::<true>::new(1.0, 2.0).map_err(|e| e.to_string())?);
    run_solver::<DVec2, RingKernel, _, _>(&init, sph_axisym::axis_domain(), terms, walls)
}

/// The 3D run: a cube lattice on the octant `[0, L]³`, the three coordinate planes free-slip
/// mirrors.
fn run_3d(n: usize) -> Result<BlastRun, String> {
    let dx = L / n as f64;
    let pts = lattice::regular(DVec3::ZERO, DVec3::splat(L), dx).map_err(|e| e.to_string())?;
    let init: Vec<ParticleInit<DVec3>> = pts
        .into_iter()
        .map(|x| {
            let st = initial(x.length());
            ParticleInit { x, v: DVec3::ZERO, m: st.rho * dx * dx * dx, rho: st.rho, h: ETA * dx, u: energy(st) }
        })
        .collect();
    let e = |e: sph_walls::WallError| e.to_string();
    let (x, y, z) = (DVec3::X, DVec3::Y, DVec3::Z);
    let w = 2.0 * L;
    let body = WallBody::new("mirrors", Motion::fixed(), Slip::FreeSlip)
        .with_wall(Rectangle::new("x = 0", DVec3::ZERO, y * w, z * w, x).map_err(e)?)
        .with_wall(Rectangle::new("y = 0", DVec3::ZERO, x * w, z * w, y).map_err(e)?)
        .with_wall(Rectangle::new("z = 0", DVec3::ZERO, x * w, y * w, z).map_err(e)?);
    let walls = Walls::new(TruncatedGaussian::SUPPORT, DVec3::ZERO, GhostDensity::Mirror).map_err(e)?.with_body(body);
    let terms =
        (Pressure::<SigmaTwo, true>(SigmaTwo), MonaghanViscosity::<true>::new(1.0, 2.0).map_err(|e| e.to_string())?);
    run_solver::<DVec3, TruncatedGaussian, _, _>(&init, sph_core::Domain::OPEN, terms, walls)
}

/// Volume-weighted bin means of (ρ, p, u) in bins of width `dx` over `[0, S_MAX]`.
fn profile(samples: &[Sample], dx: f64) -> Vec<Option<[f64; 3]>> {
    let nb = (S_MAX / dx).round() as usize;
    let mut acc = vec![[0.0f64; 4]; nb];
    for s in samples {
        let b = (s.s / dx) as usize;
        if b < nb {
            acc[b][0] += s.vol;
            acc[b][1] += s.vol * s.rho;
            acc[b][2] += s.vol * s.p;
            acc[b][3] += s.vol * s.u;
        }
    }
    acc.iter().map(|a| (a[0] > 0.0).then(|| [a[1] / a[0], a[2] / a[0], a[3] / a[0]])).collect()
}

/// Mean over the bins filled in both of |a − b| per field (an L1 norm over [0, S_MAX]).
fn profile_difference(a: &[Option<[f64; 3]>], b: &[Option<[f64; 3]>]) -> [f64; 3] {
    let (mut d, mut k) = ([0.0; 3], 0usize);
    for (x, y) in a.iter().zip(b) {
        if let (Some(x), Some(y)) = (x, y) {
            for f in 0..3 {
                d[f] += (x[f] - y[f]).abs();
            }
            k += 1;
        }
    }
    d.map(|v| v / k.max(1) as f64)
}

/// Volume-weighted L1 error of the density against the reference over s ≤ S_MAX.
fn reference_error(samples: &[Sample], reference: &radial::Profile) -> f64 {
    let (mut e, mut v) = (0.0, 0.0);
    for s in samples.iter().filter(|s| s.s <= S_MAX) {
        e += s.vol * (s.rho - reference.sample(s.s).rho).abs();
        v += s.vol;
    }
    e / v
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let ns: Vec<usize> = if ctx.full { vec![20, 40, 80] } else { vec![20, 40] };
    let t_ref = Instant::now();
    let reference = radial::solve(2, 4000, L, GAMMA, T_END, initial);
    let ref_s = t_ref.elapsed().as_secs_f64();
    // The reference's own error: its distance to the same scheme on half the cells.
    let coarse = radial::solve(2, 2000, L, GAMMA, T_END, initial);
    let ref_err = {
        let inside: Vec<usize> = (0..reference.r.len()).filter(|&k| reference.r[k] <= S_MAX).collect();
        inside.iter().map(|&k| (reference.state[k].rho - coarse.sample(reference.r[k]).rho).abs()).sum::<f64>()
            / inside.len() as f64
    };
    let mut notes = vec![format!(
        "Reference: 1D spherical finite volumes (HLLC, minmod MUSCL, SSP-RK2), 4000 cells on [0, {L}], {ref_s:.2} s; its density differs from the 2000-cell solution by {ref_err:.2e} in L1 over s ≤ {S_MAX}."
    )];
    let (mut d_rho, mut d_p, mut d_u, mut e_rz, mut e_3d, mut speedups) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for &n in &ns {
        let dx = L / n as f64;
        let rz = run_rz(n)?;
        let c3 = run_3d(n)?;
        let d = profile_difference(&profile(&rz.samples, dx), &profile(&c3.samples, dx));
        let (er, e3) = (reference_error(&rz.samples, &reference), reference_error(&c3.samples, &reference));
        let speedup = c3.wall_s / rz.wall_s;
        notes.push(format!(
            "L/dx = {n}: r–z {} rings, {} steps, {:.2} s; 3D {} particles, {} steps, {:.2} s; speed-up {speedup:.1}; r–z vs 3D profile L1 differences ρ {:.3e}, p {:.3e}, u {:.3e}; density L1 error against the reference: r–z {er:.3e}, 3D {e3:.3e}",
            rz.n, rz.steps, rz.wall_s, c3.n, c3.steps, c3.wall_s, d[0], d[1], d[2]
        ));
        d_rho.push(d[0]);
        d_p.push(d[1]);
        d_u.push(d[2]);
        e_rz.push(er);
        e_3d.push(e3);
        speedups.push(speedup);
    }
    notes.push(format!("Profiles: volume-weighted means in bins of width dx of the spherical radius s ≤ {S_MAX}; u is the radial velocity v·x/|x|."));
    let res: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
    let k = ns.len() - 1;
    Ok(Outcome {
        series: vec![
            Series::ordered("r–z vs 3D, density profile L1 difference", res.clone(), d_rho.clone(), 1.0, 0.5),
            Series::informational("r–z vs 3D, pressure profile L1 difference", res.clone(), d_p),
            Series::informational("r–z vs 3D, radial velocity profile L1 difference", res.clone(), d_u),
            Series::ordered("r–z vs reference, density L1 error", res.clone(), e_rz.clone(), 1.0, 0.5),
            Series::ordered("3D vs reference, density L1 error", res, e_3d.clone(), 1.0, 0.5),
        ],
        checks: vec![
            Check::at_most(
                "r–z vs 3D density difference / the larger reference error, finest",
                d_rho[k] / e_rz[k].max(e_3d[k]),
                1.0,
            ),
            Check::at_least("speed-up of r–z over 3D (wall time), finest", speedups[k], 5.0),
        ],
        notes,
        resolution_label: "L/dx".into(),
        error_label: "L1 profile difference / error".into(),
    })
}
