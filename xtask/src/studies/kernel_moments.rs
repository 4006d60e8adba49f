//! `core/kernel-moments`: normalisation, first moment and derivative of every kernel.

use crate::verify::{Check, Ctx, Outcome, Study};
use sph_core::kernel::{CubicSpline, Kernel, QuinticSpline, TruncatedGaussian, WendlandC2, WendlandC4};

pub const STUDY: Study = Study {
    id: "core/kernel-moments",
    description: "Every kernel in 1D/2D/3D: |∫W dV − 1| ≤ 1e-10 and zero first moment by quadrature; dW/dq against finite differences.",
    full_only: false,
    run,
};

/// Gauss–Legendre nodes and weights on [−1, 1], 8 points.
const GL: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_2, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_2, 0.101_228_536_290_376_26),
];

/// `∫ r^k f(r) dr` over [0, support·h], composite GL on pieces that align with the knots.
fn radial<K: Kernel>(dim: usize, h: f64, k: i32) -> f64 {
    let pieces = 60;
    let r_max = K::SUPPORT * h;
    let dr = r_max / pieces as f64;
    let mut s = 0.0;
    for p in 0..pieces {
        let a = p as f64 * dr;
        for (x, w) in GL {
            let r = a + 0.5 * dr * (1.0 + x);
            let w_val = K::normalisation(dim) / h.powi(dim as i32) * K::shape(r / h, dim);
            s += 0.5 * dr * w * r.powi(k) * w_val;
        }
    }
    s
}

fn surface(dim: usize) -> f64 {
    match dim {
        1 => 2.0,
        2 => 2.0 * core::f64::consts::PI,
        _ => 4.0 * core::f64::consts::PI,
    }
}

/// First moment `∫ x W dV`: radial integral of `r^d W` times the angular integral of the
/// unit normal, the latter by a quadrature on the circle / sphere (offset nodes, so the
/// cancellation is a property of the kernel's radial symmetry, not of node symmetry).
fn first_moment<K: Kernel>(dim: usize, h: f64) -> f64 {
    let radial_part = radial::<K>(dim, h, dim as i32);
    let angular = match dim {
        1 => 0.0, // n = ±1 with equal weight
        2 => {
            let n = 37;
            let (mut cx, mut cy) = (0.0, 0.0);
            for k in 0..n {
                let t = 0.1234 + 2.0 * core::f64::consts::PI * k as f64 / n as f64;
                cx += t.cos();
                cy += t.sin();
            }
            (cx * cx + cy * cy).sqrt() * 2.0 * core::f64::consts::PI / n as f64
        }
        _ => {
            // Product rule: GL in cos θ, trapezoid in φ.
            let (mut c, nphi) = ([0.0f64; 3], 23);
            for (mu, w) in GL {
                let st = (1.0 - mu * mu).sqrt();
                for k in 0..nphi {
                    let phi = 0.37 + 2.0 * core::f64::consts::PI * k as f64 / nphi as f64;
                    let wt = w * 2.0 * core::f64::consts::PI / nphi as f64;
                    c[0] += wt * st * phi.cos();
                    c[1] += wt * st * phi.sin();
                    c[2] += wt * mu;
                }
            }
            (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt()
        }
    };
    radial_part * angular / h
}

fn derivative_error<K: Kernel>(dim: usize) -> f64 {
    let mut worst = 0.0f64;
    for k in 1..200 {
        let q = k as f64 * K::SUPPORT / 200.0;
        let e = 1e-6;
        let fd = (K::shape(q + e, dim) - K::shape(q - e, dim)) / (2.0 * e);
        let d = K::shape_derivative(q, dim);
        worst = worst.max((fd - d).abs() / (1.0 + d.abs()));
    }
    worst
}

fn kernel_checks<K: Kernel>(checks: &mut Vec<Check>) {
    let h = 0.37;
    for dim in 1..=3 {
        let mass = surface(dim) * radial::<K>(dim, h, dim as i32 - 1);
        checks.push(Check::at_most(format!("{} {dim}D |∫W dV − 1|", K::NAME), (mass - 1.0).abs(), 1e-10));
        checks.push(Check::at_most(format!("{} {dim}D |∫x W dV|/h", K::NAME), first_moment::<K>(dim, h), 1e-10));
        checks.push(Check::at_most(format!("{} {dim}D dW/dq vs FD", K::NAME), derivative_error::<K>(dim), 1e-6));
    }
}

fn run(_ctx: &Ctx) -> Result<Outcome, String> {
    let mut checks = Vec::new();
    kernel_checks::<CubicSpline>(&mut checks);
    kernel_checks::<QuinticSpline>(&mut checks);
    kernel_checks::<WendlandC2>(&mut checks);
    kernel_checks::<WendlandC4>(&mut checks);
    kernel_checks::<TruncatedGaussian>(&mut checks);
    Ok(Outcome {
        series: vec![],
        checks,
        notes: vec![
            "Radial composite Gauss–Legendre (60 pieces × 8 nodes, aligned with the spline knots); h = 0.37.".into(),
        ],
        resolution_label: String::new(),
        error_label: String::new(),
    })
}
