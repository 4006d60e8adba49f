//! `solids/wall-rebound`: an elastic bar striking a rigid frictionless wall (sph-walls ghosts
//! carrying the mirrored deviatoric stress) and rebounding; against the exact 1D solution.

use crate::verify::{Check, Ctx, Outcome, Series, Study};
use sph_core::eos::{ElasticModuli, LinearEos, SolidEos};
use sph_core::kernel::{PairKernel, QuinticSpline};
use sph_core::material::{Elastic, NoYield};
use sph_core::terms::{Continuity, MonaghanViscosity, SigmaTwo, StressDivergence};
use sph_core::{ParticleInit, Particles, Solver, SolverConfig};
use sph_walls::{GhostDensity, Motion, PointWall, Slip, WallBody, Walls};

pub const STUDY: Study = Study {
    id: "solids/wall-rebound",
    description: "An elastic bar (1D uniaxial strain, L = 1, ρ0 = 1, K = 0.5, G = 0.375, c_p = 1) moving at V = 0.01 against a rigid frictionless wall (a sph-walls point wall, free-slip, mirror ghost density; the ghosts carry the bar's deviatoric stress mirrored): the exact solution stops the bar at t = L/c_p with the whole bar at σ_xx = −ρ0 c_p V and sends it back at +V from t = 2L/c_p. Quintic h = Δ, continuity + stress divergence + Monaghan α = 0.1, L/Δ = 50, 100, 200. Asserted: the stopping time within 1% at every resolution, the bar's mean stress then within 2% at the finest, converging (order ≥ 0.5). Reported: the rebound velocity (the ghost wall is bilateral and holds the leaving bar: about V/2).",
    full_only: false,
    run,
};

const L: f64 = 1.0;
const V: f64 = 0.01;
const BULK: f64 = 0.5;
const SHEAR: f64 = 0.375;

struct Rebound {
    stop_time: f64,
    stress: f64,
    rebound: f64,
}

fn run_bar(n: usize) -> Result<Rebound, String> {
    let e = |e: sph_core::SphError| e.to_string();
    let dx = L / n as f64;
    let init: Vec<ParticleInit<f64>> =
        (0..n).map(|i| ParticleInit { x: (i as f64 + 0.5) * dx, v: -V, m: dx, rho: 1.0, h: dx, u: 0.0 }).collect();
    let particles = Particles::from_init(&init).map_err(e)?;
    let wall = PointWall::new("wall", 0.0, 1.0).map_err(|e| e.to_string())?;
    let cutoff = <QuinticSpline as PairKernel<f64>>::CUTOFF;
    let walls = Walls::new(cutoff, 0.0, GhostDensity::Mirror)
        .map_err(|e| e.to_string())?
        .with_body(WallBody::new("wall", Motion::fixed(), Slip::FreeSlip).with_wall(wall));
    let moduli = ElasticModuli::new(BULK, SHEAR).map_err(e)?;
    let eos = SolidEos::linear(1.0, moduli).map_err(e)?;
    let material = Elastic::new(SHEAR, NoYield).map_err(e)?;
    let terms = (Continuity(SigmaTwo), StressDivergence, MonaghanViscosity::<false>::new(0.1, 0.0).map_err(e)?);
    let mut s: Solver<f64, QuinticSpline, SolidEos<LinearEos>, _, _, Elastic> =
        Solver::with_material(particles, SolverConfig::default(), eos, terms, walls, material).map_err(e)?;
    let c = moduli.longitudinal_speed(1.0);
    let com = |s: &Solver<f64, QuinticSpline, SolidEos<LinearEos>, _, _, Elastic>| {
        let p = s.particles();
        (0..p.n_fluid()).map(|k| p.m[k] * p.v[k]).sum::<f64>() / (0..p.n_fluid()).map(|k| p.m[k]).sum::<f64>()
    };
    let mean_stress = |s: &Solver<f64, QuinticSpline, SolidEos<LinearEos>, _, _, Elastic>| {
        let p = s.particles();
        let n = p.n_fluid();
        (0..n).map(|k| -p.p[k] + s.state()[k].deviator).sum::<f64>() / n as f64
    };
    let mut prev = (0.0, com(&s));
    let mut stop_time = f64::NAN;
    let mut stress = f64::NAN;
    let t_end = 2.5 * L / c;
    while s.step_towards(t_end).map_err(e)?.is_some() {
        let now = (s.time(), com(&s));
        if stop_time.is_nan() && prev.1 < 0.0 && now.1 >= 0.0 {
            stop_time = prev.0 + (now.0 - prev.0) * (-prev.1) / (now.1 - prev.1);
            stress = mean_stress(&s);
        }
        prev = now;
    }
    Ok(Rebound { stop_time: stop_time * c / L, stress: stress / (-c * V), rebound: com(&s) / V })
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let ns: Vec<usize> = if ctx.full { vec![50, 100, 200, 400] } else { vec![50, 100, 200] };
    let (mut e_time, mut e_stress, mut e_rebound) = (Vec::new(), Vec::new(), Vec::new());
    let mut notes = Vec::new();
    for &n in &ns {
        let r = run_bar(n)?;
        notes.push(format!(
            "L/Δ = {n}: stop at {:.4} L/c_p, mean σ_xx there {:.4} ρ0 c_p V, rebound velocity {:.4} V",
            r.stop_time, r.stress, r.rebound
        ));
        e_time.push((r.stop_time - 1.0).abs());
        e_stress.push((r.stress - 1.0).abs());
        e_rebound.push((r.rebound - 1.0).abs());
    }
    let res: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
    let worst_time = e_time.iter().copied().fold(0.0, f64::max);
    let checks = vec![
        Check::at_most("stopping time error, every resolution", worst_time, 0.01),
        Check::at_most("stress error at the finest", *e_stress.last().unwrap_or(&f64::NAN), 0.02),
    ];
    notes.push(
        "The rebound is reported, not asserted: the ghost wall is bilateral. When the reflected wave returns and \
         the bar should leave the wall, the ghosts (which mirror the front particles' density and stress) pull \
         on it in tension and the bar leaves at about half its speed. A frictionless contact that cannot pull \
         (the ghosts' normal traction limited to compression) is open work; docs solids.md §11."
            .into(),
    );
    Ok(Outcome {
        series: vec![
            Series::ordered("|σ_xx/(−ρ0 c_p V) − 1| at t_stop", res.clone(), e_stress, 1.0, 0.5),
            Series::informational("|t_stop c_p/L − 1|", res.clone(), e_time),
            Series::informational("|v_rebound/V − 1|", res, e_rebound),
        ],
        checks,
        notes,
        resolution_label: "L/Δ".into(),
        error_label: "relative error".into(),
    })
}
