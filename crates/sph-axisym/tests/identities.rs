//! The angular moments and derivative identities of the ring kernel (seed eqs. 143–147 and
//! 154–158), by brute-force azimuthal quadrature and by finite differences; the
//! normalisation, symmetry and the β → 0 and β → ∞ limits.

use proptest::prelude::*;
use sph_axisym::bessel::ratios;
use sph_axisym::kernel::{NORM_3D, RingPair, ring_value};
use sph_axisym::quadrature::{gauss_legendre, ring_average, ring_kernel};

/// Pair configurations `(r_i, r_j, dz, h)`: on the axis, near it, and far from it.
const CASES: [(f64, f64, f64, f64); 9] = [
    (0.0, 0.3, 0.1, 0.2),
    (0.05, 0.02, -0.1, 0.2),
    (0.3, 0.35, 0.05, 0.2),
    (1.0, 0.8, 0.2, 0.25),
    (2.0, 2.1, -0.3, 0.3),
    (5.0, 5.4, 0.1, 0.2),
    (40.0, 40.3, 0.2, 0.2),
    (2000.0, 2000.1, -0.05, 0.1),
    (1e4, 1e4 - 0.4, 0.3, 1.0),
];

fn close(a: f64, b: f64, scale: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * scale.max(b.abs())
}

#[test]
fn angular_moments_eqs_143_to_147_by_quadrature() {
    for (ri, rj, dz, h) in CASES {
        let beta = 2.0 * ri * rj / (h * h);
        let q = ratios(beta);
        let [w, c, c2, s2, dws, dwcs] = ring_average(ri, rj, dz, h, |p| {
            let dw_dthj = -beta * p.sin * p.w3; // W depends on θ_j − θ_i through cos θ
            [p.w3, p.w3 * p.cos, p.w3 * p.cos * p.cos, p.w3 * p.sin * p.sin, dw_dthj * p.sin, dw_dthj * p.cos * p.sin]
        });
        let wc = RingPair::new(ri, rj, dz, h).w;
        assert!(close(wc, w, 0.0, 1e-13), "Wc {wc} vs {w}");
        assert!(close(w * q.r1, c, w, 1e-13), "eq. 143 at {ri}");
        assert!(close(w * (1.0 + q.q2) / 2.0, c2, 0.0, 1e-13), "eq. 144 at {ri}");
        // (I0 − I2)/(2 I0) = ⟨sin²⟩ and (I1 − I3)/(4 I0) = (I2/I0)/β (the recurrence) are
        // formed without the cancellation of 1 − I2/I0 and I1/I0 − I3/I0 at large β.
        let sin2 = RingPair::new(ri, rj, dz, h).sin2;
        let cs2 = if beta < 1.0 { (q.r1 - q.q3) / 4.0 } else { q.q2 / beta };
        assert!(close(w * sin2, s2, w * 1e-3, 1e-12), "eq. 145 at {ri}");
        assert!(close(-beta * w * sin2, dws, w * 1e-3, 1e-12), "eq. 146 at {ri}");
        assert!(close(-beta * w * cs2, dwcs, w * 1e-3, 1e-12), "eq. 147 at {ri}");
    }
}

#[test]
fn kernel_and_gradient_match_quadrature_to_1e_12() {
    for (ri, rj, dz, h) in CASES {
        let p = RingPair::new(ri, rj, dz, h);
        let [w, dr, dzq] = ring_kernel(ri, rj, dz, h);
        let scale = 2.0 * w / h; // natural size of a gradient component
        assert!(close(p.w, w, 0.0, 1e-12), "Wc at {ri}: {} vs {w}", p.w);
        assert!(close(p.grad_i.x, dr, 0.0, 1e-11) || close(p.grad_i.x, dr, scale, 1e-13), "eq. 154 at {ri}");
        assert!(close(p.grad_i.y, dzq, 0.0, 1e-12), "eq. 155 at {ri}");
    }
}

/// Central difference in r_i of `f(r_i)`.
fn d_dri(f: impl Fn(f64) -> f64, ri: f64, h: f64) -> f64 {
    let e = 1e-5 * h;
    if ri < e {
        // One-sided near the axis (f is even in r_i, so f'(0) = 0 anyway).
        return (-3.0 * f(ri) + 4.0 * f(ri + e) - f(ri + 2.0 * e)) / (2.0 * e);
    }
    (f(ri + e) - f(ri - e)) / (2.0 * e)
}

#[test]
fn derivative_identities_eqs_154_to_158_by_finite_differences() {
    for (ri, rj, dz, h) in CASES.into_iter().filter(|c| c.0 < 100.0) {
        let wc = |r: f64, z: f64| ring_value(r, rj, (r - rj) * (r - rj) + z * z, h);
        let b = |r: f64| ratios(2.0 * r * rj / (h * h));
        let p = RingPair::new(ri, rj, dz, h);
        let q = b(ri);
        let k = -2.0 / (h * h) * p.w;
        let scale = 2.0 * p.w / h;
        // 154, 155
        let fd_r = d_dri(|r| wc(r, dz), ri, h);
        let fd_z = (wc(ri, dz + 1e-5 * h) - wc(ri, dz - 1e-5 * h)) / (2e-5 * h);
        assert!(close(p.grad_i.x, fd_r, scale, 1e-8), "eq. 154 at {ri}: {} vs {fd_r}", p.grad_i.x);
        assert!(close(p.grad_i.y, fd_z, scale, 1e-8), "eq. 155 at {ri}");
        // 156: ∂(R1 Wc)/∂r_i = −(2/h²)[r_i R1 − (r_j/2)(1 + I2/I0)] Wc
        let fd = d_dri(|r| b(r).r1 * wc(r, dz), ri, h);
        let eq156 = k * (ri * q.r1 - 0.5 * rj * (1.0 + q.q2));
        assert!(close(eq156, fd, scale, 1e-8), "eq. 156 at {ri}: {eq156} vs {fd}");
        // 157: ∂(R1 Wc)/∂z_i = −(2/h²)(z_i − z_j) R1 Wc
        let fd = (b(ri).r1 * wc(ri, dz + 1e-5 * h) - b(ri).r1 * wc(ri, dz - 1e-5 * h)) / (2e-5 * h);
        assert!(close(k * dz * q.r1, fd, scale, 1e-8), "eq. 157 at {ri}");
        // 158: ∂(I2/I0 Wc)/∂r_i = −(2/h²)(r_i I2/I0 − r_j (I1 + I3)/(2 I0)) Wc
        let fd = d_dri(|r| b(r).q2 * wc(r, dz), ri, h);
        let eq158 = k * (ri * q.q2 - 0.5 * rj * (q.r1 + q.q3));
        assert!(close(eq158, fd, scale, 1e-8), "eq. 158 at {ri}: {eq158} vs {fd}");
    }
}

#[test]
fn only_the_z_gradient_is_antisymmetric() {
    let (ri, rj, dz, h) = (0.7, 0.9, 0.15, 0.3);
    let a = RingPair::new(ri, rj, dz, h);
    let b = RingPair::new(rj, ri, -dz, h);
    assert_eq!(a.w, b.w);
    assert_eq!(a.grad_i.y, -b.grad_i.y);
    assert!((a.grad_i.x + b.grad_i.x).abs() > 1e-3 * a.grad_i.x.abs());
    // ∂Wc/∂r_j of the pair (i, j) is ∂Wc/∂r_i of the pair (j, i).
    assert!((a.dw_drj - b.grad_i.x).abs() <= 1e-15 * a.dw_drj.abs());
}

/// `∫ Wc 2π r_j dr_j dz = 1` by 2D Gauss–Legendre quadrature over the untruncated kernel.
fn normalisation(ri: f64, h: f64) -> f64 {
    let gl = gauss_legendre(20);
    let (r0, r1) = ((ri - 9.0 * h).max(0.0), ri + 9.0 * h);
    let panels = 40;
    let (mut s, dr, dz) = (0.0, (r1 - r0) / panels as f64, 18.0 * h / panels as f64);
    for a in 0..panels {
        for &(x, wx) in &gl {
            let rj = r0 + dr * (a as f64 + 0.5 * (x + 1.0));
            let mut col = 0.0;
            for b in 0..panels {
                for &(y, wy) in &gl {
                    let z = -9.0 * h + dz * (b as f64 + 0.5 * (y + 1.0));
                    col += 0.5 * dz * wy * ring_value(ri, rj, (ri - rj) * (ri - rj) + z * z, h);
                }
            }
            s += 0.5 * dr * wx * 2.0 * core::f64::consts::PI * rj * col;
        }
    }
    s
}

#[test]
fn the_ring_kernel_integrates_to_one() {
    for ri in [0.0, 0.1, 0.5, 2.0, 30.0, 1e4] {
        let n = normalisation(ri, 0.5);
        assert!((n - 1.0).abs() < 1e-12, "r_i = {ri}: ∫ Wc dV = {n}");
    }
}

#[test]
fn limits_beta_to_zero_and_infinity() {
    // β → 0: the 3D Gaussian of the distance √(r_j² + dz²).
    let h = 0.3;
    let w = RingPair::new(1e-12, 0.4, 0.2, h).w;
    let w3 = NORM_3D / (h * h * h) * (-(0.16 + 0.04) / (h * h)).exp();
    assert!((w / w3 - 1.0).abs() < 1e-10);
    // β → ∞: W2D(d)/(2π√(r_i r_j)) (1 + 1/(8β)), W2D = e^{−d²/h²}/(π h²).
    for r in [50.0, 1e3, 1e6] {
        let (ri, rj, dz) = (r, r + 0.1, -0.05);
        let beta = 2.0 * ri * rj / (h * h);
        let d2 = (ri - rj) * (ri - rj) + dz * dz;
        let planar =
            (-d2 / (h * h)).exp() / (core::f64::consts::PI * h * h) / (2.0 * core::f64::consts::PI * (ri * rj).sqrt());
        let w = RingPair::new(ri, rj, dz, h).w;
        let rel = w / (planar * (1.0 + 1.0 / (8.0 * beta))) - 1.0;
        assert!(rel.abs() < 0.1 / (beta * beta) + 1e-14, "r = {r}: {rel:e}");
    }
}

proptest! {
    #[test]
    fn prop_kernel_matches_quadrature(ri in 0.0f64..20.0, drr in -3.5f64..3.5, dz in -3.5f64..3.5, h in 0.05f64..2.0) {
        let rj = (ri + drr * h).max(0.0);
        let p = RingPair::new(ri, rj, dz * h, h);
        let [w, dr, dzq] = ring_kernel(ri, rj, dz * h, h);
        let scale = 2.0 * w / h;
        prop_assert!(close(p.w, w, 0.0, 1e-12));
        prop_assert!(close(p.grad_i.x, dr, scale, 1e-12));
        prop_assert!(close(p.grad_i.y, dzq, scale, 1e-12));
    }
}
