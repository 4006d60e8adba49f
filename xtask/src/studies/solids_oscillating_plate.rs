//! `solids/oscillating-plate`: the clamped plate of Gray, Monaghan & Swift (2001) in its first
//! bending mode; period against thin-plate theory, energy, stability.

use super::solids_elastic_wave::linear_elastic_energy;
use crate::verify::{Check, Ctx, Outcome, Series, Study, line_slope, zero_crossings};
use glam::DVec2;
use sph_core::eos::{ElasticModuli, SolidEos};
use sph_core::kernel::{Kernel, WendlandC2};
use sph_core::material::{Elastic, NoYield};
use sph_core::terms::{Continuity, MonaghanViscosity, SigmaTwo, StressDivergence};
use sph_core::{NoGhosts, ParticleInit, Particles, Solver, SolverConfig, lattice};
use std::time::Instant;

pub const STUDY: Study = Study {
    id: "solids/oscillating-plate",
    description: "The 2D cantilever plate of Gray, Monaghan & Swift (2001): L = 0.2 m, H = 0.02 m, E = 2 MPa, ν = 0.3975, ρ0 = 1000 kg/m³, clamped over 4 particle columns behind its root (Particles::clamp), started with the first clamped–free mode shape as velocity (tip speed 0.1 m/s, amplitude 2% of L); plane strain, Wendland C2 h = 1.5Δ, continuity + stress divergence + Monaghan viscosity α = 0.3, leapfrog. Asserted: the plate run for 5 periods stays bounded and alive (last-period tip speed 0.75–1.25 of its start) and |E/E0 − 1| ≤ 10% over 3.5 periods. Reported: the period from four zero crossings of the tip velocity against thin-plate theory ω² = E H² k⁴/(12ρ(1 − ν²)), kL = 1.875 (0.254 s): H/Δ = 6 quick, 6, 8, 10, 14 with --full.",
    full_only: false,
    run,
};

const L: f64 = 0.2;
const H: f64 = 0.02;
const YOUNG: f64 = 2.0e6;
const POISSON: f64 = 0.3975;
const RHO0: f64 = 1000.0;
const TIP_SPEED: f64 = 0.1;
const KL: f64 = 1.875_104_068_711_961;
const H_OVER_DX: f64 = 1.5;
const CLAMP_COLUMNS: usize = 4;
/// Monaghan's α (β = 0): without it the plate's high-frequency noise grows until it tears
/// (at H/Δ = 6 within half a period); 0.1 holds H/Δ = 6, 0.3 holds 8 and 10.
const ALPHA: f64 = 0.3;

/// The thin-plate period `2π/ω`.
fn theory_period() -> f64 {
    let k = KL / L;
    let omega2 = YOUNG * H * H * k.powi(4) / (12.0 * RHO0 * (1.0 - POISSON * POISSON));
    2.0 * std::f64::consts::PI / omega2.sqrt()
}

/// The clamped–free mode shape `f(x)`, `f(L) = 2`-ish, normalised by the caller.
fn mode(x: f64) -> f64 {
    let k = KL / L;
    let q = (KL.cosh() + KL.cos()) / (KL.sinh() + KL.sin());
    ((k * x).cosh() - (k * x).cos()) - q * ((k * x).sinh() - (k * x).sin())
}

struct PlateRun {
    period: f64,
    energy_drift: f64,
    tip_ratio: f64,
    steps: u64,
    wall_s: f64,
    n: usize,
}

type PlateSolver = Solver<
    DVec2,
    WendlandC2,
    SolidEos<sph_core::eos::LinearEos>,
    (Continuity<SigmaTwo>, StressDivergence, MonaghanViscosity<false>),
    NoGhosts,
    Elastic,
>;

fn run_plate(per_thickness: usize, periods: f64) -> Result<PlateRun, String> {
    let e = |e: sph_core::SphError| e.to_string();
    let dx = H / per_thickness as f64;
    let lo = DVec2::new(-(CLAMP_COLUMNS as f64) * dx, -0.5 * H);
    let pts = lattice::regular(lo, DVec2::new(L, 0.5 * H), dx).map_err(e)?;
    let tip = mode(L);
    let init: Vec<ParticleInit<DVec2>> = pts
        .iter()
        .map(|&x| {
            let vy = if x.x > 0.0 { TIP_SPEED * mode(x.x) / tip } else { 0.0 };
            ParticleInit { x, v: DVec2::new(0.0, vy), m: RHO0 * dx * dx, rho: RHO0, h: H_OVER_DX * dx, u: 0.0 }
        })
        .collect();
    let mut particles = Particles::from_init(&init).map_err(e)?;
    let clamped = particles.clamp(|_, x| x.x < 0.0);
    if clamped != CLAMP_COLUMNS * per_thickness {
        return Err(format!("{clamped} clamped particles, {} expected", CLAMP_COLUMNS * per_thickness));
    }
    let moduli = ElasticModuli::from_young_poisson(YOUNG, POISSON).map_err(e)?;
    let eos = SolidEos::linear(RHO0, moduli).map_err(e)?;
    let config = SolverConfig::<DVec2>::default();
    let material = Elastic::new(moduli.shear, NoYield).map_err(e)?;
    let av = MonaghanViscosity::<false>::new(ALPHA, 0.0).map_err(e)?;
    let terms = (Continuity(SigmaTwo), StressDivergence, av);
    let mut s: PlateSolver = Solver::with_material(particles, config, eos, terms, NoGhosts, material).map_err(e)?;
    let tip_ids: Vec<usize> = (0..s.particles().n_fluid()).filter(|&k| s.particles().x[k].x > L - 1.5 * dx).collect();
    let mut tip_ids: Vec<u64> = tip_ids.iter().map(|&k| s.particles().id[k]).collect();
    tip_ids.sort_unstable();
    let tip_speed = |s: &PlateSolver| {
        let p = s.particles();
        let (mut sum, mut n) = (0.0, 0.0);
        for k in 0..p.n_fluid() {
            if tip_ids.binary_search(&p.id[k]).is_ok() {
                sum += p.v[k].y;
                n += 1.0;
            }
        }
        sum / n
    };
    s.evaluate().map_err(e)?;
    let e0 = linear_elastic_energy(s.particles(), s.state(), &moduli);
    let mut drift = 0.0f64;
    let mut samples = vec![(0.0, tip_speed(&s))];
    let v0 = samples[0].1;
    let mut late_max = 0.0f64;
    let t_end = periods * theory_period();
    let t0 = Instant::now();
    s.run_until(t_end, |s| {
        let v = tip_speed(s);
        samples.push((s.time(), v));
        if s.time() > t_end - theory_period() {
            late_max = late_max.max(v.abs());
        }
        if s.step_count().is_multiple_of(50) {
            drift = drift.max((linear_elastic_energy(s.particles(), s.state(), &moduli) / e0 - 1.0).abs());
        }
    })
    .map_err(e)?;
    let wall_s = t0.elapsed().as_secs_f64();
    let crossings: Vec<f64> = zero_crossings(&samples).into_iter().take(4).collect();
    if crossings.len() < 4 {
        return Err(format!(
            "H/Δ = {per_thickness}: {} zero crossings of the tip velocity, 4 expected",
            crossings.len()
        ));
    }
    // Crossings at (2k + 1) T/4: the spacing is T/2 (least squares).
    let xs: Vec<f64> = (0..crossings.len()).map(|j| j as f64).collect();
    let slope = line_slope(&xs, &crossings);
    Ok(PlateRun {
        period: 2.0 * slope,
        energy_drift: drift,
        tip_ratio: late_max / v0.abs(),
        steps: s.step_count(),
        wall_s,
        n: s.particles().n_fluid(),
    })
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let ns: Vec<usize> = if ctx.full { vec![6, 8, 10, 14] } else { vec![6] };
    let t_theory = theory_period();
    let mut errs = Vec::new();
    let mut notes = vec![format!("thin-plate period {t_theory:.5} s; kernel {} h = {H_OVER_DX}Δ", WendlandC2::NAME)];
    let mut checks = Vec::new();
    for &m in &ns {
        let r = run_plate(m, 3.5)?;
        let err = r.period / t_theory - 1.0;
        notes.push(format!(
            "H/Δ = {m} ({} particles): period {:.5} s ({:+.2}% against theory), max |E/E0 − 1| = {:.2e}, {} steps, {:.1} s",
            r.n,
            r.period,
            100.0 * err,
            r.energy_drift,
            r.steps,
            r.wall_s
        ));
        // Monaghan's viscosity dissipates a few per cent over the run; a growing instability
        // shows as a gain.
        checks.push(Check::at_most(format!("H/Δ = {m}: |E/E0 − 1| over 3.5 periods"), r.energy_drift, 0.1));
        errs.push(err.abs());
    }
    let long = run_plate(ns[0], 5.0)?;
    notes.push(format!(
        "H/Δ = {}: 5 periods, {} steps, last-period tip speed up to {:.2} of its start, max |E/E0 − 1| = {:.2e}",
        ns[0], long.steps, long.tip_ratio, long.energy_drift
    ));
    checks.push(Check::at_most("5 periods: last-period tip speed / initial (bounded)", long.tip_ratio, 1.25));
    checks.push(Check::at_least("5 periods: last-period tip speed / initial (not damped away)", long.tip_ratio, 0.75));
    notes.push(
        "The period is reported, not asserted: the SPH plate is 22–30% slower than thin-plate theory at H/Δ = 6–10 \
         (h = 1.5Δ, so the kernel spans half the thickness) and does not converge over that range; docs solids.md §7."
            .into(),
    );
    let res: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
    Ok(Outcome {
        series: vec![Series::informational("|T/T_theory − 1|", res, errs)],
        checks,
        notes,
        resolution_label: "particles across the thickness".into(),
        error_label: "|T/T_theory − 1|".into(),
    })
}
