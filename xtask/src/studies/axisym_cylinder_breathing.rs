//! `axisym/cylinder-breathing`: the radial (breathing) mode of a free elastic cylinder in
//! r–z, uniform in z, against the exact plane-strain frequency.
//!
//! The radial displacement `u = A J1(k r)` with `k = ω/c_p` solves the Navier equation of a
//! plane-strain cylinder; a traction-free surface `σ_rr(R) = (λ + 2G) u' + λ u/r = 0` gives
//! `x J0(x) = (2G/(λ + 2G)) J1(x)`, `x = kR` (docs `solids.md` §10). The hoop stress
//! `σ_θθ = λ ∇·u + 2G u/r` and the hoop strain rate `U^r/r` enter every ring's equation,
//! so the mode's frequency tests the whole r–z solid: the ring strain rates the material
//! integrates, the hoop stress the pair term derives, the axis.

use crate::verify::{Check, Ctx, Outcome, Series, Study, line_slope, zero_crossings};
use glam::DVec2;
use sph_axisym::{
    RingContinuity, RingKernel, RingLattice, RingStressDivergence, axis_domain_periodic_z, ring_particles,
};
use sph_core::eos::{ElasticModuli, LinearEos, SolidEos};
use sph_core::material::{Elastic, NoYield};
use sph_core::{NoGhosts, Particles, Solver, SolverConfig, TimeStepControl};
use std::f64::consts::PI;
use std::time::Instant;

pub const STUDY: Study = Study {
    id: "axisym/cylinder-breathing",
    description: "The breathing mode of a free elastic cylinder (R = 1, ρ0 = 1, E = 1, ν = 0.3; ElasticPlastic without yield, linear SolidEos) in r–z, uniform in z (periodic z): U^r = A J1(kr) at t = 0, ring continuity + RingStressDivergence (σ_θθ = −3p − σ_rr − σ_zz), the material on the ring strain rates (hoop entry U^r/r), ring kernel h = 1.2Δ, no viscosity. The frequency from the zero crossings of the mode amplitude against the exact plane-strain root of x J0(x) = (2G/(λ + 2G)) J1(x), x = ωR/c_p.",
    full_only: false,
    run,
};

pub(crate) const RHO0: f64 = 1.0;
pub(crate) const YOUNG: f64 = 1.0;
pub(crate) const POISSON: f64 = 0.3;
pub(crate) const ETA: f64 = 1.2;
pub(crate) const AMPLITUDE: f64 = 1e-4;

/// `J_n(x)` by its power series (x ≤ 5 here: 40 terms reach round-off).
fn bessel_j(n: u32, x: f64) -> f64 {
    let (h, mut term) = (0.5 * x, 1.0);
    for k in 1..=n {
        term *= 0.5 * x / f64::from(k);
    }
    let mut sum = term;
    for k in 1..40 {
        term *= -h * h / (f64::from(k) * f64::from(k + n));
        sum += term;
    }
    sum
}

/// The first positive root of `x J0(x) − q J1(x)`, `q = 2G/(λ + 2G)`, by bisection (it lies
/// at or below the first zero of J0, 2.405, so below 2.5, where the function is negative; near 0 it is `x(1 − q/2) > 0`).
fn breathing_root(q: f64) -> f64 {
    let f = |x: f64| x * bessel_j(0, x) - q * bessel_j(1, x);
    // J0(2.5) < 0 and J1(2.5) > 0: the function is negative there for every q ≥ 0.
    let (mut a, mut b) = (1e-3, 2.5);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if f(m) > 0.0 { a = m } else { b = m }
    }
    0.5 * (a + b)
}

pub(crate) struct Run {
    pub error: f64,
    pub rings: usize,
    pub steps: u64,
    pub wall_s: f64,
}

/// The relative error of a mode's frequency against `omega`: the elastic rings `init` in
/// `domain` (ring continuity + `RingStressDivergence`, no viscosity), the zero crossings of
/// `amplitude` over `periods` exact periods. Shared with `axisym/ring-breathing`.
pub(crate) fn ring_mode_frequency(
    init: &[sph_core::ParticleInit<DVec2>],
    domain: sph_core::Domain,
    moduli: &ElasticModuli,
    (omega, periods): (f64, f64),
    amplitude: impl Fn(&Particles<DVec2>) -> f64,
) -> Result<Run, String> {
    let e = |e: sph_core::SphError| e.to_string();
    let ea = |e: sph_axisym::AxisymError| e.to_string();
    let config = SolverConfig::<DVec2> { domain, timestep: TimeStepControl::default(), ..Default::default() };
    let eos = SolidEos::<LinearEos>::linear(RHO0, *moduli).map_err(e)?;
    let material = Elastic::new(moduli.shear, NoYield).map_err(e)?;
    let terms = (RingContinuity, RingStressDivergence::<false>);
    let particles = ring_particles(init).map_err(ea)?;
    let mut solver = Solver::<DVec2, RingKernel, _, _, NoGhosts, _>::with_material(
        particles, config, eos, terms, NoGhosts, material,
    )
    .map_err(e)?;
    let t_end = periods * 2.0 * PI / omega;
    let mut samples = vec![(0.0, amplitude(solver.particles()))];
    let t0 = Instant::now();
    solver.run_until(t_end, |s| samples.push((s.time(), amplitude(s.particles())))).map_err(e)?;
    let wall_s = t0.elapsed().as_secs_f64();
    let crossings = zero_crossings(&samples);
    // Crossings closer than a quarter of a half-period to the last one kept are the
    // wiggles of faster modes (the cross-section's own) while the amplitude passes zero.
    let mut kept: Vec<f64> = Vec::new();
    for c in crossings {
        if kept.last().is_none_or(|&l| c - l > 0.25 * PI / omega) {
            kept.push(c);
        }
    }
    let crossings = kept;
    if crossings.len() < 4 {
        return Err(format!("{} zero crossings of the mode amplitude, 4 expected", crossings.len()));
    }
    let xs: Vec<f64> = (0..crossings.len()).map(|j| j as f64 + 0.5).collect();
    let slope = line_slope(&xs, &crossings);
    Ok(Run { error: (PI / slope / omega - 1.0).abs(), rings: init.len(), steps: solver.step_count(), wall_s })
}

fn breathe(n: usize, moduli: &ElasticModuli, x: f64) -> Result<Run, String> {
    let ea = |e: sph_axisym::AxisymError| e.to_string();
    let dx = 1.0 / n as f64;
    // z period: three kernel supports, whole spacings (the mode is uniform in z).
    let lz = (3.0 * sph_axisym::KAPPA * ETA).ceil() * dx;
    let lattice = RingLattice { r_max: 1.0, z_min: 0.0, z_max: lz, dx, eta: ETA, rho0: RHO0, u0: 0.0 };
    let mut init = lattice.build().map_err(ea)?;
    for p in &mut init {
        p.v = DVec2::new(AMPLITUDE * bessel_j(1, x * p.x.x), 0.0);
    }
    // The mode amplitude: the mass-weighted projection of U^r on J1(kr).
    let amplitude = |p: &Particles<DVec2>| {
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..p.n_fluid() {
            let s = bessel_j(1, x * p.x[i].x);
            num += p.m[i] * p.v[i].x * s;
            den += p.m[i] * s * s;
        }
        num / den
    };
    let omega = x * moduli.longitudinal_speed(RHO0);
    let domain = axis_domain_periodic_z(0.0, lz).map_err(ea)?;
    ring_mode_frequency(&init, domain, moduli, (omega, 2.1), amplitude).map_err(|m| format!("n = {n}: {m}"))
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let moduli = ElasticModuli::from_young_poisson(YOUNG, POISSON).map_err(|e| e.to_string())?;
    let lambda = moduli.bulk - 2.0 * moduli.shear / 3.0;
    let x = breathing_root(2.0 * moduli.shear / (lambda + 2.0 * moduli.shear));
    let ns: Vec<usize> = if ctx.full { vec![10, 20, 40, 80, 160] } else { vec![10, 20, 40, 80] };
    let mut notes = vec![format!("exact: ωR/c_p = {x:.10} (plane strain, ν = {POISSON})")];
    let mut errors = Vec::new();
    for &n in &ns {
        let r = breathe(n, &moduli, x)?;
        notes.push(format!(
            "n = {n} rings across R ({} rings): |ω/ω_exact − 1| = {:.3e}, {} steps, {:.2} s",
            r.rings, r.error, r.steps, r.wall_s
        ));
        errors.push(r.error);
    }
    let finest = *errors.last().unwrap_or(&f64::NAN);
    let series = Series::ordered("r–z plane strain", ns.iter().map(|&n| n as f64).collect(), errors, 1.0, 0.8);
    Ok(Outcome {
        checks: vec![Check::at_most("frequency error at the finest resolution", finest, 2e-2)],
        series: vec![series],
        notes,
        resolution_label: "rings across the radius".into(),
        error_label: "|ω/ω_exact − 1|".into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_series_bessel_functions_match_tabulated_values() {
        // Abramowitz & Stegun table 9.1.
        assert!((bessel_j(0, 1.0) - 0.765_197_686_557_966_6).abs() < 1e-15);
        assert!((bessel_j(1, 1.0) - 0.440_050_585_744_933_5).abs() < 1e-15);
        assert!((bessel_j(0, 2.404_825_557_695_773).abs()) < 1e-14);
        assert!((bessel_j(1, 3.831_705_970_207_512).abs()) < 1e-14);
    }

    #[test]
    fn a_vanishing_hoop_coupling_gives_the_root_of_j0() {
        assert!((breathing_root(0.0) - 2.404_825_557_695_773).abs() < 1e-12);
    }
}
