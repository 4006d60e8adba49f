//! `axisym/strain-rates`: the ring strain rates and hoop vorticity of analytic velocity fields.

use super::axisym_lattice::{RingBox, max_abs};
use crate::verify::{Check, Ctx, Outcome, Series, Study};
use glam::DVec2;
use sph_axisym::{KAPPA, StrainRate, strain_rates, strain_rates_renormalised};

pub const STUDY: Study = Study {
    id: "axisym/strain-rates",
    description: "Ring strain rates ε̇_rr, ε̇_θθ, ε̇_zz, ε̇_rz and hoop vorticity Ω^θ (seed §3.5.2–3.5.3, corrected) on a z-periodic ring lattice 0 < r < 1 reaching the axis, h = 1.2Δ: a solenoidal field and axial shear U^z = b r converge at O(h²) away from the axis; near the axis the renormalised rates converge at O(h²) while the plain sums keep an O((Δ/h)²) ring-quadrature error; uniform radial expansion is exact once renormalised, rigid translation always; every value on the axis is finite.",
    full_only: false,
    run,
};

const ETA: f64 = 1.2;
const K: f64 = 2.0 * core::f64::consts::PI;
/// The region "away from the axis" is `R_BULK ≤ r ≤ R_OUT`, fixed for every resolution (the
/// coarsest lattice's kernel, κh = 0.3, stays inside r = 1).
const R_BULK: f64 = 0.25;
const R_OUT: f64 = 0.6;

/// The analytic fields: velocity and exact strain rates.
#[derive(Clone, Copy)]
enum Field {
    /// `U^r = r cos kz`, `U^z = −(2/k) sin kz` (∇·U = 0).
    Solenoidal,
    /// `U^z = r` (b = 1).
    AxialShear,
    /// `U^r = r` (a = 1).
    Expansion,
    /// `U^z = 1`.
    Translation,
}

impl Field {
    fn velocity(self, p: DVec2) -> DVec2 {
        let (r, z) = (p.x, p.y);
        match self {
            Field::Solenoidal => DVec2::new(r * (K * z).cos(), -2.0 / K * (K * z).sin()),
            Field::AxialShear => DVec2::new(0.0, r),
            Field::Expansion => DVec2::new(r, 0.0),
            Field::Translation => DVec2::new(0.0, 1.0),
        }
    }
    fn exact(self, p: DVec2) -> StrainRate {
        let (r, z) = (p.x, p.y);
        match self {
            Field::Solenoidal => {
                let c = (K * z).cos();
                let s = -0.5 * r * K * (K * z).sin();
                StrainRate { rr: c, tt: c, zz: -2.0 * c, rz: s, omega: s }
            }
            Field::AxialShear => StrainRate { rr: 0.0, tt: 0.0, zz: 0.0, rz: 0.5, omega: -0.5 },
            Field::Expansion => StrainRate { rr: 1.0, tt: 1.0, zz: 0.0, rz: 0.0, omega: 0.0 },
            Field::Translation => StrainRate::default(),
        }
    }
}

/// Errors of one field at one resolution.
#[derive(Clone, Copy)]
struct Errors {
    /// Max over components of |estimate − exact| for `R_BULK ≤ r ≤ R_OUT`.
    away: f64,
    /// The same for `r < R_BULK`.
    near: f64,
    /// Max |∇·U error| away from the axis.
    div: f64,
    /// Every value finite.
    finite: bool,
}

fn errors(n: usize, field: Field, renormalised: bool) -> Result<Errors, String> {
    let b = RingBox::new(1.0, 0.0, 1.0, n, ETA, true)?;
    let v: Vec<DVec2> = b.x.iter().map(|p| field.velocity(*p)).collect();
    let mut out = vec![StrainRate::default(); b.x.len()];
    if renormalised {
        strain_rates_renormalised(&b.nb(), &v, &mut out);
    } else {
        strain_rates(&b.nb(), &v, &mut out);
    }
    let mut e = Errors { away: 0.0, near: 0.0, div: 0.0, finite: true };
    for (k, s) in out.iter().enumerate() {
        let p = b.x[k];
        let x = field.exact(p);
        e.finite &= [s.rr, s.tt, s.zz, s.rz, s.omega].iter().all(|v| v.is_finite());
        if p.x > R_OUT {
            continue;
        }
        let err = max_abs([s.rr - x.rr, s.tt - x.tt, s.zz - x.zz, s.rz - x.rz, s.omega - x.omega].into_iter());
        if p.x >= R_BULK {
            e.away = e.away.max(err);
            e.div = e.div.max((s.divergence() - x.rr - x.tt - x.zz).abs());
        } else {
            e.near = e.near.max(err);
        }
    }
    Ok(e)
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let ns: Vec<usize> = if ctx.full { vec![16, 32, 64, 128, 256] } else { vec![16, 32, 64, 128] };
    let res: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
    let sweep = |field: Field, ren: bool| ns.iter().map(|&n| errors(n, field, ren)).collect::<Result<Vec<_>, _>>();
    let away = |e: &[Errors]| e.iter().map(|x| x.away).collect::<Vec<_>>();
    let near = |e: &[Errors]| e.iter().map(|x| x.near).collect::<Vec<_>>();
    let sol = sweep(Field::Solenoidal, false)?;
    let sol_ren = sweep(Field::Solenoidal, true)?;
    let shear = sweep(Field::AxialShear, false)?;
    let shear_ren = sweep(Field::AxialShear, true)?;
    let exp = sweep(Field::Expansion, false)?;
    let exp_ren = sweep(Field::Expansion, true)?;
    let finest = *ns.last().unwrap_or(&64);
    let tr = errors(finest, Field::Translation, false)?;
    let tr_ren = errors(finest, Field::Translation, true)?;
    let all_finite = [&sol, &sol_ren, &shear, &shear_ren, &exp, &exp_ren].iter().all(|s| s.iter().all(|e| e.finite));
    let series = vec![
        Series::ordered("solenoidal, away from the axis", res.clone(), away(&sol), 2.0, 1.8),
        Series::ordered("solenoidal, renormalised, away from the axis", res.clone(), away(&sol_ren), 2.0, 1.8),
        Series::ordered("solenoidal, renormalised, near the axis", res.clone(), near(&sol_ren), 2.0, 1.7),
        Series::informational("solenoidal, plain sums, near the axis (ring-quadrature error)", res.clone(), near(&sol)),
        Series::ordered("axial shear U^z = r, away from the axis", res.clone(), away(&shear), 2.0, 1.8),
        Series::informational("axial shear U^z = r, near the axis (a cone in 3D)", res.clone(), near(&shear)),
        Series::informational("axial shear U^z = r, renormalised, near the axis", res.clone(), near(&shear_ren)),
        Series::informational("uniform expansion U^r = r, plain sums, away from the axis", res.clone(), away(&exp)),
        Series::informational("uniform expansion U^r = r, plain sums, near the axis", res.clone(), near(&exp)),
    ];
    let exp_ren_worst = exp_ren.iter().fold(0.0f64, |a, e| a.max(e.away).max(e.near));
    let checks = vec![
        Check::at_most(
            "every estimate finite, on the axis included (0 = yes)",
            if all_finite { 0.0 } else { 1.0 },
            0.0,
        ),
        Check::at_most("uniform expansion, renormalised: max error anywhere, every resolution", exp_ren_worst, 1e-12),
        Check::at_most(
            format!("rigid translation U^z = 1, N = {finest}: max |ε̇|, |Ω|, plain"),
            tr.away.max(tr.near),
            1e-12,
        ),
        Check::at_most(
            format!("rigid translation U^z = 1, N = {finest}: max |ε̇|, |Ω|, renormalised"),
            tr_ren.away.max(tr_ren.near),
            1e-12,
        ),
        Check::at_most(
            format!("solenoidal, N = {finest}: max |∇·U| away from the axis"),
            sol.last().map_or(f64::NAN, |e| e.div),
            1e-2,
        ),
    ];
    let mut notes = vec![
        format!("z-periodic ring lattice 0 < r < 1, 0 ≤ z < 1 (r_k = (k + ½)Δ, masses ρ 2π r_k Δ²), h = {ETA}Δ, κ = {KAPPA}; errors are max over the five components and the rings of a region, absolute (the fields are O(1)); away from the axis = {R_BULK} ≤ r ≤ {R_OUT}, near the axis = r < {R_BULK} (regions fixed for every resolution)."),
        "Solenoidal field U^r = r cos kz, U^z = −(2/k) sin kz, k = 2π (smooth in 3D, ∇·U = 0): ε̇_rr = ε̇_θθ = cos kz, ε̇_zz = −2 cos kz, ε̇_rz = Ω^θ = −(rk/2) sin kz.".into(),
        "Plain sums near the axis: the ring sum is a midpoint rule in r whose Euler–Maclaurin end term is O((Δ/h)²), a constant at fixed h/Δ, so the plain strain rates do not converge within ~3h of the axis; the renormalised ones (G L⁻¹, exact for fields linear in 3D) do.".into(),
        "U^z = b r is a cone in 3D (∂U^z/∂r does not vanish on the axis while every axisymmetric estimate of it does), so its near-axis error is O(1) in a band of width ~h; U^r = a r is linear in 3D, so the plain error is the lattice floor and the renormalised one round-off.".into(),
    ];
    for (k, &n) in ns.iter().enumerate() {
        notes.push(format!(
            "N = {n}: solenoidal away {:.3e} (renormalised {:.3e}), near axis {:.3e} (renormalised {:.3e}); shear away {:.3e}, near {:.3e}; expansion plain away {:.3e}, near {:.3e}",
            sol[k].away, sol_ren[k].away, sol[k].near, sol_ren[k].near, shear[k].away, shear[k].near, exp[k].away, exp[k].near
        ));
    }
    notes.push(format!("rigid translation, N = {finest}: plain {:.2e}, renormalised {:.2e}; renormalised expansion worst {exp_ren_worst:.2e}", tr.away.max(tr.near), tr_ren.away.max(tr_ren.near)));
    Ok(Outcome {
        series,
        checks,
        notes,
        resolution_label: "rings per unit length".into(),
        error_label: "max |ε̇ − exact|".into(),
    })
}
