//! `axisym/ring-kernel`: the ring kernel, its derivatives and its Bessel ratios against
//! independent references.

use crate::verify::{Check, Ctx, Outcome, Series, Study};
use sph_axisym::RingPair;
use sph_axisym::bessel::ratios;
use sph_axisym::kernel::ring_value;
use sph_axisym::quadrature::{gauss_legendre, ring_kernel};

pub const STUDY: Study = Study {
    id: "axisym/ring-kernel",
    description: "Ring kernel Wc = e^{−d²/h²} e^{−β}I0(β)/(π^{3/2}h³) and its r, z derivatives (seed eqs. 154–155) against brute-force azimuthal quadrature of the 3D Gaussian for r from 0 to 1e4 h (≤ 1e-11 relative); ∫Wc 2πr dr dz = 1; e^{−β}I0, I1/I0, I2/I0, I3/I0 against the mpmath table over β ∈ [0, 1e12] (≤ 1e-13); finite differences of Wc converge at O(ε²); the planar limit W2D/(2π√(r_i r_j)) is approached at O(1/β), and at O(1/β²) with the 1 + 1/(8β) correction.",
    full_only: false,
    run,
};

const TABLE: &str = include_str!("../../../crates/sph-axisym/tests/data/bessel_reference.csv");

fn rel(a: f64, b: f64) -> f64 {
    if b.abs() < 1e-300 { (a - b).abs() / 1e-300 } else { (a - b).abs() / b.abs() }
}

/// Worst relative errors of Wc, ∂Wc/∂r_i, ∂Wc/∂z_i against quadrature (h = 1), over
/// r_i ∈ [0, 1e4], r_j − r_i ∈ [−3, 2.5], dz ∈ [0, 3.2]; a derivative component is compared
/// where it is not a symmetry zero (|value| > 1e-6 of the gradient scale 2 Wc/h).
fn kernel_errors() -> ([f64; 3], usize) {
    let mut worst = [0.0f64; 3];
    let mut count = 0;
    for ri in [0.0, 1e-3, 0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 30.0, 100.0, 1e3, 1e4] {
        for dr in [-3.0, -1.5, -0.4, 0.0, 0.7, 2.5] {
            let rj = ri + dr;
            if rj < 0.0 {
                continue;
            }
            for dz in [0.0, 0.3, 1.7, 3.2] {
                let p = RingPair::new(ri, rj, dz, 1.0);
                let [w, gr, gz] = ring_kernel(ri, rj, dz, 1.0);
                let scale = 2.0 * w;
                worst[0] = worst[0].max(rel(p.w, w));
                if gr.abs() > 1e-6 * scale {
                    worst[1] = worst[1].max(rel(p.grad_i.x, gr));
                }
                if gz.abs() > 1e-6 * scale {
                    worst[2] = worst[2].max(rel(p.grad_i.y, gz));
                }
                count += 1;
            }
        }
    }
    (worst, count)
}

/// `∫ Wc 2π r_j dr_j dz − 1` (untruncated kernel), 2D Gauss–Legendre, h = 1.
fn normalisation_error(ri: f64) -> f64 {
    let gl = gauss_legendre(20);
    let (r0, r1) = ((ri - 9.0).max(0.0), ri + 9.0);
    let panels = 36;
    let (dr, dz) = ((r1 - r0) / panels as f64, 18.0 / panels as f64);
    let mut s = 0.0;
    for a in 0..panels {
        for &(x, wx) in &gl {
            let rj = r0 + dr * (a as f64 + 0.5 * (x + 1.0));
            let mut col = 0.0;
            for b in 0..panels {
                for &(y, wy) in &gl {
                    let z = -9.0 + dz * (b as f64 + 0.5 * (y + 1.0));
                    col += 0.5 * dz * wy * ring_value(ri, rj, (ri - rj) * (ri - rj) + z * z, 1.0);
                }
            }
            s += 0.5 * dr * wx * 2.0 * core::f64::consts::PI * rj * col;
        }
    }
    (s - 1.0).abs()
}

fn table_errors() -> Result<([f64; 5], usize), String> {
    let mut worst = [0.0f64; 5];
    let mut rows = 0;
    for line in TABLE.lines().filter(|l| !l.starts_with('#') && !l.starts_with("beta")) {
        let v: Vec<f64> =
            line.split(',').map(|x| x.trim().parse::<f64>().map_err(|e| e.to_string())).collect::<Result<_, _>>()?;
        let r = ratios(v[0]);
        for (k, (got, want)) in
            [(r.i0e, v[1]), (r.r1, v[2]), (r.s1, v[3]), (r.q2, v[4]), (r.q3, v[5])].into_iter().enumerate()
        {
            worst[k] = worst[k].max(rel(got, want));
        }
        rows += 1;
    }
    Ok((worst, rows))
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let (kern, count) = kernel_errors();
    let norms: Vec<(f64, f64)> = [0.0, 0.5, 3.0, 100.0, 1e4].iter().map(|&r| (r, normalisation_error(r))).collect();
    let norm_worst = norms.iter().fold(0.0f64, |a, b| a.max(b.1));
    let (tab, rows) = table_errors()?;
    // Finite differences of Wc in r_i at three points, step h/8 … h/128.
    let steps: Vec<f64> = if ctx.full { vec![8.0, 16.0, 32.0, 64.0, 128.0] } else { vec![8.0, 16.0, 32.0, 64.0] };
    let fd_err: Vec<f64> = steps
        .iter()
        .map(|&inv| {
            let e = 1.0 / inv;
            [(0.4, 0.9, 0.3), (3.0, 2.2, -0.5), (200.0, 201.0, 0.7)]
                .iter()
                .map(|&(ri, rj, dz)| {
                    let wc = |r: f64| ring_value(r, rj, (r - rj) * (r - rj) + dz * dz, 1.0);
                    let fd = (wc(ri + e) - wc(ri - e)) / (2.0 * e);
                    let p = RingPair::new(ri, rj, dz, 1.0);
                    (fd - p.grad_i.x).abs() / (2.0 * p.w)
                })
                .fold(0.0f64, f64::max)
        })
        .collect();
    // Planar limit: Wc against W2D(d)/(2π√(r_i r_j)) as β grows (h = 1, d fixed).
    let radii: [f64; 5] = [10.0, 20.0, 40.0, 80.0, 160.0];
    let planar = |corrected: bool| -> Vec<f64> {
        radii
            .iter()
            .map(|&r| {
                let (ri, rj, dz) = (r, r + 0.5, 0.3);
                let beta = 2.0 * ri * rj;
                let d2: f64 = (rj - ri) * (rj - ri) + dz * dz;
                let w2 = (-d2).exp() / core::f64::consts::PI / (2.0 * core::f64::consts::PI * (ri * rj).sqrt());
                let c = if corrected { 1.0 + 1.0 / (8.0 * beta) } else { 1.0 };
                (RingPair::new(ri, rj, dz, 1.0).w / (w2 * c) - 1.0).abs()
            })
            .collect()
    };
    let betas: Vec<f64> = radii.iter().map(|&r| 2.0 * r * (r + 0.5)).collect();
    let names = ["e^{−β}I0", "I1/I0", "1 − I1/I0", "I2/I0", "I3/I0"];
    let mut notes = vec![
        format!(
            "Kernel vs quadrature: {count} configurations, h = 1, r_i from 0 to 1e4 h; worst relative errors Wc {:.2e}, ∂Wc/∂r_i {:.2e}, ∂Wc/∂z_i {:.2e}.",
            kern[0], kern[1], kern[2]
        ),
        format!(
            "Normalisation |∫Wc dV − 1|: {}.",
            norms.iter().map(|(r, e)| format!("r_i = {r} h: {e:.1e}")).collect::<Vec<_>>().join(", ")
        ),
        format!(
            "Bessel table ({rows} rows, β ∈ [0, 1e12], mpmath 60 digits): worst relative errors {}.",
            names.iter().zip(tab).map(|(n, e)| format!("{n} {e:.2e}")).collect::<Vec<_>>().join(", ")
        ),
    ];
    notes
        .push("The planar-limit series use r_i = 10 … 160 h (β = 210 … 51 000) at fixed meridional separation.".into());
    Ok(Outcome {
        series: vec![
            Series::ordered(
                "central difference of Wc in r_i vs eq. 154 (resolution = h/ε)",
                steps.clone(),
                fd_err,
                2.0,
                1.9,
            ),
            Series::ordered("planar limit |Wc/W_planar − 1| (resolution = β)", betas.clone(), planar(false), 1.0, 0.95),
            Series::ordered("planar limit with the 1 + 1/(8β) factor (resolution = β)", betas, planar(true), 2.0, 1.9),
        ],
        checks: vec![
            Check::at_most("Wc vs quadrature, worst relative error", kern[0], 1e-11),
            Check::at_most("∂Wc/∂r_i vs quadrature, worst relative error", kern[1], 1e-11),
            Check::at_most("∂Wc/∂z_i vs quadrature, worst relative error", kern[2], 1e-11),
            Check::at_most("|∫ Wc 2πr dr dz − 1|, worst over r_i", norm_worst, 1e-12),
            Check::at_most(
                "Bessel functions vs reference table, worst relative error",
                tab.iter().fold(0.0f64, |a, b| a.max(*b)),
                1e-13,
            ),
        ],
        notes,
        resolution_label: "1/ε, or β".into(),
        error_label: "relative error".into(),
    })
}
