//! `axisym/strain-rates`: the ring strain rates and hoop vorticity of analytic velocity fields.

use super::axisym_lattice::{RingBox, max_abs};
use crate::verify::{Check, Ctx, Outcome, Series, Study};
use glam::DVec2;
use sph_axisym::{KAPPA, StrainRate, strain_rates};

pub const STUDY: Study = Study {
    id: "axisym/strain-rates",
    description: "Ring strain rates ε̇_rr, ε̇_θθ, ε̇_zz, ε̇_rz and hoop vorticity Ω^θ (seed §3.5.2–3.5.3, corrected) on a z-periodic ring lattice 0 < r < 1 reaching the axis, h = 1.2Δ: a solenoidal field and axial shear U^z = b r converge at O(h²) away from the axis; uniform radial expansion U^r = a r (linear in 3D) sits at the lattice floor; rigid translation is exact; values on and near the axis are finite and reported.",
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

/// Max over components of |estimate − exact|, over the rings away from the axis
/// (R_BULK ≤ r ≤ R_OUT) and near it (r < R_BULK); also the largest |∇·U| error away from it.
fn errors(n: usize, field: Field) -> Result<(f64, f64, f64, bool), String> {
    let b = RingBox::new(1.0, 0.0, 1.0, n, ETA, true)?;
    let v: Vec<DVec2> = b.x.iter().map(|p| field.velocity(*p)).collect();
    let mut out = vec![StrainRate::default(); b.x.len()];
    strain_rates(&b.nb(), &v, &mut out);
    let (mut bulk, mut axis, mut div) = (0.0f64, 0.0f64, 0.0f64);
    let mut finite = true;
    for (k, s) in out.iter().enumerate() {
        let p = b.x[k];
        let e = field.exact(p);
        finite &= [s.rr, s.tt, s.zz, s.rz, s.omega].iter().all(|x| x.is_finite());
        if p.x > R_OUT {
            continue;
        }
        let err = max_abs([s.rr - e.rr, s.tt - e.tt, s.zz - e.zz, s.rz - e.rz, s.omega - e.omega].into_iter());
        if p.x >= R_BULK {
            bulk = bulk.max(err);
            div = div.max((s.divergence() - e.rr - e.tt - e.zz).abs());
        } else {
            axis = axis.max(err);
        }
    }
    Ok((bulk, axis, div, finite))
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let ns: Vec<usize> = if ctx.full { vec![16, 32, 64, 128, 256] } else { vec![16, 32, 64, 128] };
    let res: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
    let mut series = Vec::new();
    let mut checks = Vec::new();
    let mut notes = vec![
        format!("z-periodic ring lattice 0 < r < 1, 0 ≤ z < 1, h = {ETA}Δ, κ = {KAPPA}; errors are max over components and rings, absolute (the fields are O(1)); 'away from the axis' = {R_BULK} ≤ r ≤ {R_OUT}, 'near the axis' = r < {R_BULK}."),
        "U^z = b r is a cone in 3D (not smooth on the axis), so only its away-from-axis error is asserted; U^r = a r is linear in 3D, so its error is the lattice (aliasing) floor at fixed h/Δ, not a smoothing error.".into(),
    ];
    for (label, field) in
        [("solenoidal U = (r cos kz, −(2/k) sin kz)", Field::Solenoidal), ("axial shear U^z = r", Field::AxialShear)]
    {
        let e = ns.iter().map(|&n| errors(n, field)).collect::<Result<Vec<_>, _>>()?;
        series.push(Series::ordered(
            format!("{label}, away from the axis"),
            res.clone(),
            e.iter().map(|x| x.0).collect(),
            2.0,
            1.8,
        ));
        series.push(Series::informational(
            format!("{label}, near the axis"),
            res.clone(),
            e.iter().map(|x| x.1).collect(),
        ));
        checks.push(Check::at_most(
            format!("{label}: every value finite (1 = yes)"),
            if e.iter().all(|x| x.3) { 0.0 } else { 1.0 },
            0.0,
        ));
        for (k, &n) in ns.iter().enumerate() {
            notes.push(format!(
                "{label}, N = {n}: away {:.3e}, near axis {:.3e}, |∇·U| error {:.3e}",
                e[k].0, e[k].1, e[k].2
            ));
        }
    }
    let finest = *ns.last().unwrap_or(&64);
    let ex = ns.iter().map(|&n| errors(n, Field::Expansion)).collect::<Result<Vec<_>, _>>()?;
    series.push(Series::informational("uniform expansion U^r = r, away from the axis", res.clone(), ex.iter().map(|x| x.0).collect()));
    series.push(Series::informational("uniform expansion U^r = r, near the axis", res.clone(), ex.iter().map(|x| x.1).collect()));
    let (eb, ea, _, fin) = *ex.last().ok_or("no resolutions")?;
    checks.push(Check::at_most("uniform expansion: every value finite (1 = yes)", if fin { 0.0 } else { 1.0 }, 0.0));
    let (tb, ta, _, _) = errors(finest, Field::Translation)?;
    checks.push(Check::at_most(
        format!("rigid translation U^z = 1, N = {finest}: max |ε̇|, |Ω| anywhere"),
        tb.max(ta),
        1e-12,
    ));
    notes.push(format!(
        "uniform expansion, N = {finest}: away {eb:.3e}, near axis {ea:.3e}; rigid translation {:.3e}",
        tb.max(ta)
    ));
    Ok(Outcome {
        series,
        checks,
        notes,
        resolution_label: "rings per unit length".into(),
        error_label: "max |ε̇ − exact|".into(),
    })
}
