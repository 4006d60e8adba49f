//! `axisym/interpolation`: the seed's test function (its Figure 1) interpolated, and its
//! gradient estimated, on a ring lattice that reaches the axis.

use super::axisym_lattice::{RingBox, max_abs};
use crate::verify::{Ctx, Outcome, Series, Study};
use glam::DVec2;
use sph_axisym::{KAPPA, RingPair};
use sph_core::gather::gather;

pub const STUDY: Study = Study {
    id: "axisym/interpolation",
    description: "Seed §3.1 test function F = (r − (ra+rb)/2)²(z+1)³ + r z⁵ on a ring lattice, 0 < r < 1, −1 < z < 1 (ra = 0: the lattice reaches the axis), Gaussian ring kernel κ = 4, h = 1.2Δ: ⟨F⟩ = Σ V_j F_j Wc and the difference gradient Σ V_j (F_j − F_i)∇_i Wc, O(h²) in the interior; near the axis and at the edges reported.",
    full_only: false,
    run,
};

const ETA: f64 = 1.2;
const RA: f64 = 0.0;
const RB: f64 = 1.0;
/// The interior regions are fixed for every resolution: `|z| ≤ Z_IN`, and `R_BULK ≤ r ≤ R_OUT`
/// (away from the axis) or `r < R_BULK` (near it). The coarsest kernel (κh = 0.3) stays inside
/// the lattice from there.
const R_BULK: f64 = 0.25;
const R_OUT: f64 = 0.6;
const Z_IN: f64 = 0.6;

fn f(p: DVec2) -> f64 {
    let (r, z) = (p.x, p.y);
    (r - 0.5 * (RA + RB)).powi(2) * (z + 1.0).powi(3) + r * z.powi(5)
}

fn grad_f(p: DVec2) -> DVec2 {
    let (r, z) = (p.x, p.y);
    let c = r - 0.5 * (RA + RB);
    DVec2::new(2.0 * c * (z + 1.0).powi(3) + z.powi(5), 3.0 * c * c * (z + 1.0).powi(2) + 5.0 * r * z.powi(4))
}

/// Region of a ring: 0 interior away from the axis, 1 interior near the axis, 2 the edge band
/// (within κh of r = 1 or z = ±1), 3 none of these.
fn region(p: DVec2, h: f64) -> usize {
    let reach = KAPPA * h;
    if p.x > RB - reach || p.y.abs() > 1.0 - reach {
        2
    } else if p.y.abs() > Z_IN || p.x > R_OUT {
        3
    } else if p.x < R_BULK {
        1
    } else {
        0
    }
}

#[derive(Clone, Copy, Default)]
struct Acc {
    f: f64,
    one: f64,
    g: DVec2,
}

/// Max errors per region: [value, Shepard value, gradient] × [bulk, near axis, edges], on
/// a ring lattice of `n` particles across the radius.
pub fn errors(n: usize) -> Result<[[f64; 3]; 3], String> {
    let b = RingBox::new(RB, -1.0, 1.0, n, ETA, false)?;
    let fv: Vec<f64> = b.x.iter().map(|p| f(*p)).collect();
    let mut out = vec![Acc::default(); b.x.len()];
    let nb = b.nb();
    gather(
        &nb,
        KAPPA,
        &mut out,
        |_| Acc::default(),
        |i, nbr, acc: &mut Acc| {
            let (xi, xj) = (b.x[i], b.x[nbr.j]);
            let p = RingPair::new(xi.x, xj.x, nbr.x_ij.y, nbr.h);
            let vol = b.m[nbr.j] / b.rho[nbr.j];
            acc.f += vol * fv[nbr.j] * p.w;
            acc.one += vol * p.w;
            acc.g += p.grad_i * (vol * (fv[nbr.j] - fv[i]));
        },
    );
    let fscale = max_abs(fv.iter().copied());
    let gscale = max_abs(b.x.iter().map(|p| grad_f(*p).length()));
    let mut e = [[0.0f64; 3]; 3];
    for (k, a) in out.iter().enumerate() {
        let p = b.x[k];
        let reg = region(p, b.h[k]);
        if reg == 3 {
            continue;
        }
        let errs =
            [(a.f - fv[k]).abs() / fscale, (a.f / a.one - fv[k]).abs() / fscale, (a.g - grad_f(p)).length() / gscale];
        for (q, err) in errs.into_iter().enumerate() {
            e[q][reg] = e[q][reg].max(err);
        }
    }
    Ok(e)
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let ns: Vec<usize> = if ctx.full { vec![16, 32, 64, 128, 256] } else { vec![16, 32, 64, 128] };
    let all = ns.iter().map(|&n| errors(n)).collect::<Result<Vec<_>, _>>()?;
    let res: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
    let col = |q: usize, reg: usize| all.iter().map(|e| e[q][reg]).collect::<Vec<_>>();
    let mut notes = vec![
        format!("Ring lattice r_k = (k + ½)Δ, masses ρ 2π r_k Δ², h = {ETA}Δ, κ = {KAPPA}; errors are maxima over each region, relative to max|F| (value) and max|∇F| (gradient)."),
        format!("Regions (fixed for every resolution): away from the axis = {R_BULK} ≤ r ≤ {R_OUT}, |z| ≤ {Z_IN}; near the axis = r < {R_BULK}, |z| ≤ {Z_IN}; edge band = within κh of r = 1 or z = ±1."),
        "F contains r and r(z+1)³ terms, which are cones in 3D (|x|-like at the axis): there the exact smoothing error is O(h), and ∂F/∂r does not vanish on the axis while every axisymmetric gradient estimate does, so the near-axis gradient error is O(1) in a band of width ~h.".into(),
        "Near the axis the ring sum is a midpoint rule in r whose Euler–Maclaurin end term is O((Δ/h)²) — constant at fixed h/Δ (≈ 5% of F on the first ring at h = 1.2Δ); the Shepard ratio ⟨F⟩/⟨1⟩ divides it out.".into(),
    ];
    for (k, &n) in ns.iter().enumerate() {
        notes.push(format!(
            "N = {n}: value {:.3e} / {:.3e} / {:.3e}, Shepard {:.3e} / {:.3e} / {:.3e}, gradient {:.3e} / {:.3e} / {:.3e} (away from axis / near axis / edges)",
            all[k][0][0], all[k][0][1], all[k][0][2], all[k][1][0], all[k][1][1], all[k][1][2], all[k][2][0], all[k][2][1], all[k][2][2]
        ));
    }
    Ok(Outcome {
        series: vec![
            Series::ordered("⟨F⟩, interior away from the axis", res.clone(), col(0, 0), 2.0, 1.8),
            Series::ordered("difference gradient, interior away from the axis", res.clone(), col(2, 0), 2.0, 1.8),
            Series::informational("⟨F⟩, interior near the axis", res.clone(), col(0, 1)),
            Series::ordered(
                "Shepard ⟨F⟩/⟨1⟩, interior near the axis (cone in F: order 1)",
                res.clone(),
                col(1, 1),
                1.0,
                0.8,
            ),
            Series::informational("difference gradient, interior near the axis", res.clone(), col(2, 1)),
            Series::informational("⟨F⟩, edge band (truncated kernel)", res.clone(), col(0, 2)),
            Series::informational("Shepard ⟨F⟩/⟨1⟩, edge band", res, col(1, 2)),
        ],
        checks: vec![],
        notes,
        resolution_label: "rings per unit length".into(),
        error_label: "max error / max|F| (or max|∇F|)".into(),
    })
}
