//! `solids/rubber-rings`: two elastic rings colliding (Gray, Monaghan & Swift 2001 §5.2),
//! with and without the artificial stress.
//!
//! Each ring (inner radius 3, outer 4, in units of its thickness) moves at 0.059 of the bar
//! speed `√(E/ρ)` toward the other; they meet, compress, and bounce apart. The rings' hoops
//! go into tension as they spring back, which is where the tensile instability clumps the
//! particles and tears the ring; Gray et al.'s artificial stress keeps it intact.

use crate::verify::{Check, Ctx, Outcome, Series, Study};
use glam::DVec2;
use sph_core::eos::{ElasticModuli, SolidEos};
use sph_core::kernel::CubicSpline;
use sph_core::material::{Elastic, NoYield};
use sph_core::terms::{ArtificialStress, Continuity, MonaghanViscosity, PairTerm, SigmaTwo, StressDivergence};
use sph_core::{NoGhosts, ParticleInit, Particles, Solver, SolverConfig, lattice};

pub const STUDY: Study = Study {
    id: "solids/rubber-rings",
    description: "Two elastic rings (plane strain, inner radius 3, outer 4, E = 1, ν = 0.4, ρ0 = 1; ElasticPlastic without yield, linear SolidEos, cubic spline h = 1.3Δ, continuity + stress divergence + Monaghan α = 1, β = 1) approaching each other at ±0.059 √(E/ρ) (Gray, Monaghan & Swift 2001), to t = 80: with the artificial stress (ε = 0.3, n = 4) they bounce apart intact (asserted: separating at the end, no particle farther than 2Δ from its nearest neighbour); without it the result is reported.",
    full_only: false,
    run,
};

const R_IN: f64 = 3.0;
const R_OUT: f64 = 4.0;
const SPEED: f64 = 0.059;
const H_OVER_DX: f64 = 1.3;
const T_END: f64 = 80.0;

struct Collision {
    /// The rings' relative velocity at the end, positive when they separate.
    separating: f64,
    /// The largest nearest-neighbour distance at the end, over Δ.
    widest_gap: f64,
    /// The error that stopped the run, if one did.
    failure: Option<String>,
    steps: u64,
}

fn collide<T: PairTerm<DVec2>>(dx: f64, terms: T) -> Result<Collision, String> {
    let e = |e: sph_core::SphError| e.to_string();
    // Centres a whole ring thickness apart at the closest points (a gap of Δ).
    let c = R_OUT + 0.5 * dx;
    let ring = |centre: DVec2, v: f64| {
        lattice::regular(DVec2::splat(-R_OUT), DVec2::splat(R_OUT), dx).map(|pts| {
            pts.into_iter()
                .filter(|x| (R_IN..=R_OUT).contains(&x.length()))
                .map(move |x| ParticleInit {
                    x: x + centre,
                    v: DVec2::new(v, 0.0),
                    m: dx * dx,
                    rho: 1.0,
                    h: H_OVER_DX * dx,
                    u: 0.0,
                })
                .collect::<Vec<_>>()
        })
    };
    let mut init = ring(DVec2::new(-c, 0.0), SPEED).map_err(e)?;
    init.extend(ring(DVec2::new(c, 0.0), -SPEED).map_err(e)?);
    let moduli = ElasticModuli::from_young_poisson(1.0, 0.4).map_err(e)?;
    let eos = SolidEos::linear(1.0, moduli).map_err(e)?;
    let material = Elastic::new(moduli.shear, NoYield).map_err(e)?;
    let particles = Particles::from_init(&init).map_err(e)?;
    let mut s = Solver::<DVec2, CubicSpline, _, _, _, _>::with_material(
        particles,
        SolverConfig::default(),
        eos,
        terms,
        NoGhosts,
        material,
    )
    .map_err(e)?;
    let failure = s.run_until(T_END, |_| {}).err().map(|x| x.to_string());
    let p = s.particles();
    let n = p.n_fluid();
    // The rings by side (re-sorts reorder the particles; the rings never pass each other).
    let (mut vl, mut ml, mut vr, mut mr) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..n {
        if p.x[k].x < 0.0 {
            (vl, ml) = (vl + p.m[k] * p.v[k].x, ml + p.m[k]);
        } else {
            (vr, mr) = (vr + p.m[k] * p.v[k].x, mr + p.m[k]);
        }
    }
    let separating = vr / mr.max(1e-300) - vl / ml.max(1e-300);
    Ok(Collision { separating, widest_gap: widest_gap(&p.x[..n]) / dx, failure, steps: s.step_count() })
}

/// The largest distance from a particle to its nearest neighbour (brute force; a few
/// thousand particles).
fn widest_gap(x: &[DVec2]) -> f64 {
    let mut worst = 0.0f64;
    for (i, a) in x.iter().enumerate() {
        let mut best = f64::INFINITY;
        for (j, b) in x.iter().enumerate() {
            if i != j {
                best = best.min((*a - *b).length_squared());
            }
        }
        worst = worst.max(best);
    }
    worst.sqrt()
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let e = |e: sph_core::SphError| e.to_string();
    let dx = if ctx.full { 0.05 } else { 0.1 };
    let av = MonaghanViscosity::<false>::new(1.0, 1.0).map_err(e)?;
    let stress = ArtificialStress::<CubicSpline>::new(0.3, 4, 1.0 / H_OVER_DX, 2).map_err(e)?;
    let with = collide(dx, (Continuity(SigmaTwo), StressDivergence, av, stress))?;
    let without = collide(dx, (Continuity(SigmaTwo), StressDivergence, av))?;
    let describe = |name: &str, c: &Collision| {
        format!(
            "{name}: relative velocity at t = {T_END} {:+.4} (initial −{:.3}), widest nearest-neighbour gap {:.2}Δ, {} steps{}",
            c.separating,
            2.0 * SPEED,
            c.widest_gap,
            c.steps,
            c.failure.as_ref().map(|f| format!(", stopped: {f}")).unwrap_or_default()
        )
    };
    let notes = vec![
        format!("Δ = {dx} (ring thickness 1)"),
        describe("with the artificial stress", &with),
        describe("without it (reported)", &without),
    ];
    Ok(Outcome {
        series: vec![Series::informational(
            "widest gap over Δ: with, without the artificial stress",
            vec![1.0, 2.0],
            vec![with.widest_gap, without.widest_gap],
        )],
        checks: vec![
            Check::at_most(
                "with the artificial stress: the run completes (1 = an error stopped it)",
                f64::from(u8::from(with.failure.is_some())),
                0.0,
            ),
            Check::at_least("with the artificial stress: the rings separate (relative velocity)", with.separating, 0.0),
            Check::at_most("with the artificial stress: widest nearest-neighbour gap over Δ", with.widest_gap, 2.0),
        ],
        notes,
        resolution_label: "case (1 with, 2 without)".into(),
        error_label: "widest gap / Δ".into(),
    })
}
