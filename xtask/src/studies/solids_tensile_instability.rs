//! `solids/tensile-instability`: a periodic elastic solid in uniform tension, its lattice
//! slightly perturbed, with and without the Gray–Monaghan–Swift artificial stress.

use crate::verify::{Check, Ctx, Outcome, Series, Study};
use glam::DVec2;
use sph_core::eos::{ElasticModuli, SolidEos};
use sph_core::kernel::CubicSpline;
use sph_core::material::{Elastic, NoYield};
use sph_core::terms::{ArtificialStress, Continuity, MonaghanViscosity, PairTerm, SigmaTwo, StressDivergence};
use sph_core::{Domain, NoGhosts, ParticleInit, Particles, Solver, SolverConfig, lattice};

pub const STUDY: Study = Study {
    id: "solids/tensile-instability",
    description: "The tensile instability (Swegle et al. 1995) and the artificial stress of Gray, Monaghan & Swift (2001): a periodic 2D elastic solid (K = 0.5, G = 0.375, c_p = 1) at uniform tension σ = 0.01 (ρ = 0.98 ρ0), its lattice perturbed by 1% of Δ, cubic spline h = 1.2Δ, continuity + stress divergence + Monaghan viscosity α = 0.3, run for 20 wave transits of the box, nx = 16, 24, 32. Without the artificial stress the particles pair up (asserted: smallest pair distance ≤ 0.8Δ); with it (ε = 0.3, n = 4) the lattice holds (asserted: ≥ 0.85Δ).",
    full_only: false,
    run,
};

const BULK: f64 = 0.5;
const SHEAR: f64 = 0.375;
/// h/Δ = 1.2: the neighbours at q = 0.83 and 1.18, beyond the cubic spline's inflection
/// point (q = 2/3).
const H_OVER_DX: f64 = 1.2;
/// Monaghan's α (β = 0), as Gray et al. run their solids: without any dissipation the
/// lattice's noise grows with or without the artificial stress (docs solids.md §8).
const ALPHA: f64 = 0.3;
/// Gray et al.'s ε and n.
const EPSILON: f64 = 0.3;
const EXPONENT: usize = 4;
/// ρ/ρ0 of the stretched solid: P = K(ρ/ρ0 − 1) = −0.01, a tension of 2% of K.
const STRETCH: f64 = 0.98;
const JITTER: f64 = 0.01;
const T_END: f64 = 20.0;

/// The smallest distance between two particles over the run, in units of Δ, the largest
/// speed at the end over c_p, and the error that stopped the run, if one did.
fn run_case<T: PairTerm<DVec2>>(nx: usize, terms: T) -> Result<(f64, f64, Option<String>), String> {
    let e = |e: sph_core::SphError| e.to_string();
    let dx = 1.0 / nx as f64;
    let mut pts = lattice::regular(DVec2::ZERO, DVec2::ONE, dx).map_err(e)?;
    lattice::perturb(&mut pts, dx, JITTER, 7);
    let rho = STRETCH;
    let init: Vec<ParticleInit<DVec2>> = pts
        .into_iter()
        .map(|x| ParticleInit { x, v: DVec2::ZERO, m: rho * dx * dx, rho, h: H_OVER_DX * dx, u: 0.0 })
        .collect();
    let eos = SolidEos::linear(1.0, ElasticModuli::new(BULK, SHEAR).map_err(e)?).map_err(e)?;
    let config = SolverConfig::<DVec2> {
        domain: Domain::periodic_box(DVec2::ZERO, DVec2::ONE).map_err(e)?,
        ..Default::default()
    };
    let material = Elastic::new(SHEAR, NoYield).map_err(e)?;
    let particles = Particles::from_init(&init).map_err(e)?;
    let mut s =
        Solver::<DVec2, CubicSpline, _, _, _, _>::with_material(particles, config, eos, terms, NoGhosts, material)
            .map_err(e)?;
    let mut closest = f64::INFINITY;
    let mut steps = 0u64;
    let result = s.run_until(T_END, |s| {
        steps += 1;
        if steps.is_multiple_of(20) {
            closest = closest.min(smallest_distance(s.particles(), dx));
        }
    });
    closest = closest.min(smallest_distance(s.particles(), dx));
    let vmax = s.particles().v[..s.particles().n_fluid()].iter().map(|v| v.length()).fold(0.0, f64::max);
    // A torn solid may stop the run (a density out of range): that is the instability too.
    Ok((closest, vmax, result.err().map(|e| e.to_string())))
}

/// The smallest periodic pair distance over `dx` (the cell list's neighbours would do; a
/// brute-force scan is simpler and the sets are small).
fn smallest_distance(p: &Particles<DVec2>, dx: f64) -> f64 {
    let n = p.n_fluid();
    let mut best = f64::INFINITY;
    for i in 0..n {
        for j in i + 1..n {
            let mut d = p.x[i] - p.x[j];
            d -= d.round(); // periodic unit box
            best = best.min(d.length_squared());
        }
    }
    best.sqrt() / dx
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let ns: Vec<usize> = if ctx.full { vec![16, 24, 32, 48] } else { vec![16, 24, 32] };
    let dp_over_h = 1.0 / H_OVER_DX;
    let stress = ArtificialStress::<CubicSpline>::new(EPSILON, EXPONENT, dp_over_h, 2).map_err(|e| e.to_string())?;
    let (mut without, mut with) = (Vec::new(), Vec::new());
    let mut notes = Vec::new();
    let mut checks = Vec::new();
    for &nx in &ns {
        let av = MonaghanViscosity::<false>::new(ALPHA, 0.0).map_err(|e| e.to_string())?;
        let (d0, v0, e0) = run_case(nx, (Continuity(SigmaTwo), StressDivergence, av))?;
        let (d1, v1, e1) = run_case(nx, (Continuity(SigmaTwo), StressDivergence, av, stress))?;
        let stopped = |e: &Option<String>| e.as_ref().map(|e| format!(" (stopped: {e})")).unwrap_or_default();
        notes.push(format!(
            "nx = {nx}: without the artificial stress smallest distance {d0:.3}Δ, final max speed {v0:.2e} c_p{}; with it {d1:.3}Δ, {v1:.2e} c_p{}",
            stopped(&e0),
            stopped(&e1)
        ));
        checks.push(Check::at_most(
            format!("nx = {nx}, no artificial stress: the lattice clumps (smallest distance / Δ)"),
            d0,
            0.8,
        ));
        checks.push(Check::at_least(
            format!("nx = {nx}, artificial stress: the lattice holds (smallest distance / Δ)"),
            d1,
            0.85,
        ));
        without.push(d0.max(1e-300));
        with.push(d1);
    }
    notes.push(format!(
        "Cubic spline, h = {H_OVER_DX}Δ: nearest neighbours at q = {dp_over_h:.2}, the diagonal ones at q = {:.2}, where W'' ≥ 0: with tension the Swegle criterion σW'' > 0 holds. Artificial stress ε = {EPSILON}, n = {EXPONENT}.",
        dp_over_h * 2f64.sqrt()
    ));
    let res: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
    Ok(Outcome {
        series: vec![
            Series::informational("smallest pair distance / Δ, with the artificial stress", res.clone(), with),
            Series::informational("smallest pair distance / Δ, without", res, without),
        ],
        checks,
        notes,
        resolution_label: "nx".into(),
        error_label: "smallest pair distance / Δ".into(),
    })
}
