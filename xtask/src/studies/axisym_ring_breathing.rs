//! `axisym/ring-breathing`: a thin elastic ring (a torus of square cross-section) in its
//! breathing mode, `ω = √(E/ρ)/R`: the hoop stress alone drives it.
//!
//! A ring of radius `R` and small cross-section expands and contracts uniformly: the hoop
//! strain is `u/R`, the cross-section is free on all sides, so the hoop stress is uniaxial,
//! `σ_θθ = E u/R`, and the radial equation `ρ ü = −σ_θθ/R` gives `ω² = E/(ρR²)`; the finite
//! cross-section `a` corrects it at `O((a/R)²)` (docs `solids.md` §10). Where the breathing
//! cylinder has one free surface, the ring is all free surface: its error measures the
//! truncated kernel sums at free surfaces.

use super::axisym_cylinder_breathing::{AMPLITUDE, ETA, POISSON, RHO0, YOUNG, ring_mode_frequency};
use crate::verify::{Check, Ctx, Outcome, Series, Study};
use glam::DVec2;
use sph_axisym::axis_domain;
use sph_core::eos::ElasticModuli;
use sph_core::{ParticleInit, Particles};
use std::f64::consts::PI;

pub const STUDY: Study = Study {
    id: "axisym/ring-breathing",
    description: "A thin elastic ring in r–z (radius R = 1, square cross-section a = 0.05, E = 1, ν = 0.3, ρ0 = 1; ElasticPlastic without yield on the ring strain rates, RingStressDivergence, ring kernel h = 1.2Δ, no viscosity), started with a uniform U^r: the breathing frequency from the zero crossings of the mean radial velocity against the thin-ring ω = √(E/ρ)/R (its O((a/R)²) correction is below 0.3%), at 4, 8, 16 rings across the cross-section.",
    full_only: false,
    run,
};

const RADIUS: f64 = 1.0;
const SECTION: f64 = 0.05;

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let moduli = ElasticModuli::from_young_poisson(YOUNG, POISSON).map_err(|e| e.to_string())?;
    let omega = (YOUNG / RHO0).sqrt() / RADIUS;
    let ns: Vec<usize> = if ctx.full { vec![4, 8, 16, 32] } else { vec![4, 8, 16] };
    let mut notes = Vec::new();
    let mut errors = Vec::new();
    for &n in &ns {
        let dx = SECTION / n as f64;
        let init: Vec<ParticleInit<DVec2>> = (0..n * n)
            .map(|k| {
                let (i, j) = (k % n, k / n);
                let x =
                    DVec2::new(RADIUS - 0.5 * SECTION + (i as f64 + 0.5) * dx, -0.5 * SECTION + (j as f64 + 0.5) * dx);
                ParticleInit {
                    x,
                    v: DVec2::new(AMPLITUDE, 0.0),
                    m: RHO0 * 2.0 * PI * x.x * dx * dx,
                    rho: RHO0,
                    h: ETA * dx,
                    u: 0.0,
                }
            })
            .collect();
        // The mode amplitude: the mean radial velocity.
        let amplitude = |p: &Particles<DVec2>| {
            let nf = p.n_fluid();
            (0..nf).map(|i| p.m[i] * p.v[i].x).sum::<f64>() / (0..nf).map(|i| p.m[i]).sum::<f64>()
        };
        let r = ring_mode_frequency(&init, axis_domain(), &moduli, (omega, 3.0), amplitude)
            .map_err(|m| format!("n = {n}: {m}"))?;
        notes.push(format!(
            "n = {n} rings across the cross-section ({} rings): |ω/ω_thin − 1| = {:.3e}, {} steps, {:.2} s",
            r.rings, r.error, r.steps, r.wall_s
        ));
        errors.push(r.error);
    }
    let finest = *errors.last().unwrap_or(&f64::NAN);
    Ok(Outcome {
        series: vec![Series::ordered(
            "thin ring, uniaxial hoop stress",
            ns.iter().map(|&n| n as f64).collect(),
            errors,
            1.0,
            0.8,
        )],
        checks: vec![Check::at_most("frequency error at the finest resolution", finest, 0.1)],
        notes,
        resolution_label: "rings across the cross-section".into(),
        error_label: "|ω/ω_thin − 1|".into(),
    })
}
