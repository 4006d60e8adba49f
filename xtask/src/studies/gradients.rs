//! `core/gradient-*`: plain, difference and renormalised gradients of a smooth field.

use super::lattice_field::{LatticeBox, field, field_gradient, rms};
use crate::verify::{Check, Ctx, Outcome, Series, Study};
use glam::{DVec2, DVec3};
use sph_core::gradient::{GradientKind, gradient, renormalisation, velocity_gradient};
use sph_core::kernel::{Kernel, QuinticSpline};
use sph_core::{Matrix, Vector};

pub const PLAIN: Study = Study {
    id: "core/gradient-plain",
    description: "Plain gradient Σ V_j f_j ∇W (seed eq. 114): O(h²) on a regular lattice; on a 20%-perturbed lattice it does not converge (zeroth-order inconsistency), reported.",
    full_only: false,
    run: |c| run(c, GradientKind::Plain),
};
pub const DIFFERENCE: Study = Study {
    id: "core/gradient-difference",
    description: "Difference gradient Σ V_j (f_j − f_i) ∇W (seed eqs. 124/129): O(h²) on a regular lattice; exact for constants; perturbed lattice reported.",
    full_only: false,
    run: |c| run(c, GradientKind::Difference),
};
pub const RENORMALISED: Study = Study {
    id: "core/gradient-renormalised",
    description: "Renormalised gradient (seed §3.4.4): O(h²) on a regular lattice, O(h) on a 20%-perturbed one, and linear fields exact to 1e-12 on the perturbed lattice (2D, 3D).",
    full_only: false,
    run: |c| run(c, GradientKind::Renormalised),
};

const H_OVER_DX: f64 = 1.5;
type K = QuinticSpline;

/// RMS error of the `kind` gradient of the lattice field, relative to 2π, on an `n`-per-side
/// periodic lattice perturbed by `jitter · dx`.
pub(crate) fn error<V: Vector>(n: usize, kind: GradientKind, jitter: f64) -> Result<f64, String> {
    let b = LatticeBox::<V>::new::<K>(n, H_OVER_DX, jitter, 17 + n as u64)?;
    let f: Vec<f64> = b.x.iter().map(|p| field(*p)).collect();
    let mut renorm = vec![V::Matrix::zero(); b.x.len()];
    if kind == GradientKind::Renormalised {
        renormalisation::<V, K>(&b.nb(), &mut renorm);
    }
    let mut g = vec![V::zero(); b.x.len()];
    gradient::<V, K>(&b.nb(), &f, kind, &renorm, &mut g);
    // Normalised by the field's gradient scale 2π.
    Ok(rms(g.iter().zip(&b.x).map(|(gi, p)| (*gi - field_gradient(*p)).norm())) / (2.0 * core::f64::consts::PI))
}

/// Largest error of the renormalised gradient of `a·x + c` and of the velocity gradient of
/// `A x + b`, relative to their magnitudes, on a perturbed lattice. Only particles whose
/// whole support stays inside the box (no periodic wrap of the linear field) are counted.
fn linear_exactness<V: Vector>(n: usize) -> Result<f64, String> {
    let b = LatticeBox::<V>::new::<K>(n, H_OVER_DX, 0.2, 99)?;
    let a = V::from_fn(|k| 1.0 + 0.7 * k as f64);
    let am = V::Matrix::from_fn(|r, c| 0.3 + r as f64 - 0.9 * c as f64);
    let f: Vec<f64> = b.x.iter().map(|p| a.dot(*p) + 2.0).collect();
    let v: Vec<V> = b.x.iter().map(|p| am.mul_vec(*p) + V::splat(1.0)).collect();
    let mut renorm = vec![V::Matrix::zero(); b.x.len()];
    renormalisation::<V, K>(&b.nb(), &mut renorm);
    let mut g = vec![V::zero(); b.x.len()];
    gradient::<V, K>(&b.nb(), &f, GradientKind::Renormalised, &renorm, &mut g);
    let mut vg = vec![V::Matrix::zero(); b.x.len()];
    velocity_gradient::<V, K>(&b.nb(), &v, GradientKind::Renormalised, &renorm, &mut vg);
    let margin = K::SUPPORT * H_OVER_DX * b.dx * 1.05;
    let mut worst = 0.0f64;
    for (k, p) in b.x.iter().enumerate() {
        if (0..V::DIM).any(|ax| p.get(ax) < margin || p.get(ax) > 1.0 - margin) {
            continue;
        }
        worst = worst.max((g[k] - a).norm() / a.norm());
        let d = vg[k] - am;
        worst = worst.max(d.ddot(&d).sqrt() / am.ddot(&am).sqrt());
    }
    Ok(worst)
}

fn run(ctx: &Ctx, kind: GradientKind) -> Result<Outcome, String> {
    let n2: Vec<usize> = if ctx.full { vec![16, 32, 64, 128, 256] } else { vec![16, 32, 64, 128] };
    let n3: Vec<usize> = if ctx.full { vec![16, 24, 32, 48] } else { vec![16, 24, 32] };
    let res = |v: &[usize]| v.iter().map(|&n| n as f64).collect::<Vec<_>>();
    let e = |ns: &[usize], jitter: f64, three: bool| -> Result<Vec<f64>, String> {
        ns.iter()
            .map(|&n| if three { error::<DVec3>(n, kind, jitter) } else { error::<DVec2>(n, kind, jitter) })
            .collect()
    };
    let mut series = vec![
        Series::ordered("2D regular lattice", res(&n2), e(&n2, 0.0, false)?, 2.0, 1.8),
        Series::ordered("3D regular lattice", res(&n3), e(&n3, 0.0, true)?, 2.0, 1.7),
    ];
    let mut checks = vec![];
    let perturbed = e(&n2, 0.2, false)?;
    if kind == GradientKind::Renormalised {
        series.push(Series::ordered("2D lattice perturbed by 20% dx", res(&n2), perturbed, 1.0, 0.8));
        checks.push(Check::at_most("2D linear fields exact (relative error)", linear_exactness::<DVec2>(32)?, 1e-12));
        checks.push(Check::at_most("3D linear fields exact (relative error)", linear_exactness::<DVec3>(20)?, 1e-12));
    } else {
        series.push(Series::informational(
            "2D lattice perturbed by 20% dx (no convergence expected)",
            res(&n2),
            perturbed,
        ));
    }
    Ok(Outcome {
        series,
        checks,
        notes: vec![format!(
            "quintic spline, h/dx = {H_OVER_DX}; f = Π sin(2π x_a + 0.3a); RMS of |∇f − ⟨∇f⟩|/(2π) over all particles."
        )],
        resolution_label: "particles per unit length".into(),
        error_label: "RMS gradient error / 2π".into(),
    })
}
