//! Every axisymmetric pair term against a brute-force azimuthal quadrature of the 3D SPH sum
//! it stands for (docs page `axisymmetric.md`, §4–5), and the seed's printed forms against the
//! same quadrature (seed eqs. 160, 170, 174, 183 and the final forms after eqs. 153 and 175).

use glam::DVec2;
use proptest::prelude::*;
use sph_axisym::quadrature;
use sph_axisym::strain::{continuity_pair, strain_pair};
use sph_axisym::stress::{AxiStress, stress_pair};
use sph_axisym::{RingPair, StrainRate};

fn stress(a: [f64; 4]) -> AxiStress {
    AxiStress { rr: a[0], tt: a[1], zz: a[2], rz: a[3] }
}

/// The seed's final forms (after eqs. 153 and 175) exactly as printed, compression-positive.
fn seed_acceleration(p: &RingPair, ri: f64, rj: f64, dz: f64, h: f64, si: AxiStress, sj: AxiStress, mj: f64) -> DVec2 {
    let c = 2.0 / (h * h) * mj * p.w;
    let ar = c
        * (sj.rr * (ri * (1.0 + p.q2) / 2.0 - rj * p.r1)
            + sj.tt * (ri * (1.0 - p.q2) / 2.0)
            + sj.rz * dz * p.r1
            + si.rr * (ri - rj * p.r1)
            + si.rz * dz);
    let az = c * (sj.rz * (ri * p.r1 - rj) + sj.zz * dz + si.rz * (ri - rj * p.r1) + si.rz * dz);
    DVec2::new(ar, az)
}

fn check_momentum(ri: f64, rj: f64, dz: f64, h: f64, si: [f64; 4], sj: [f64; 4], mj: f64) -> Result<(), String> {
    let p = RingPair::new(ri, rj, dz, h);
    let a = stress_pair(&p, ri, rj, dz, stress(si), stress(sj), mj);
    let [qr, qt, qz] = quadrature::momentum(ri, rj, dz, h, si, sj, mj);
    let norm = |s: [f64; 4]| s.iter().map(|x| x.abs()).sum::<f64>();
    let scale = mj * (norm(si) + norm(sj)) * 2.0 * p.w / h;
    let tol = 1e-12 * scale;
    if (a.x - qr).abs() > tol || (a.y - qz).abs() > tol || qt.abs() > tol {
        return Err(format!("({ri}, {rj}, {dz}, {h}): a = {a:?}, quadrature = ({qr}, {qt}, {qz}), scale {scale:e}"));
    }
    Ok(())
}

#[test]
fn stress_pair_matches_quadrature_on_and_off_the_axis() {
    let si = [0.3, -0.7, 0.2, 0.45];
    let sj = [-0.4, 0.9, -0.25, -0.6];
    for (ri, rj, dz, h) in [
        (0.0, 0.2, 0.1, 0.2),
        (0.2, 0.0, -0.1, 0.2),
        (0.0, 0.0, 0.3, 0.2),
        (0.1, 0.15, 0.05, 0.2),
        (1.0, 1.2, -0.3, 0.25),
        (30.0, 30.4, 0.2, 0.2),
        (5e3, 5e3 + 0.3, -0.1, 0.5),
    ] {
        check_momentum(ri, rj, dz, h, si, sj, 0.7).unwrap();
    }
}

#[test]
fn the_seed_final_forms_hold_only_for_compression_positive_stress_and_misplace_sigma_zz() {
    let (ri, rj, dz, h, mj) = (0.6, 0.75, 0.12, 0.2, 1.3);
    let p = RingPair::new(ri, rj, dz, h);
    let si = stress([0.3, -0.7, 0.2, 0.45]);
    let sj = stress([-0.4, 0.9, -0.25, -0.6]);
    let [qr, _, qz] = quadrature::momentum(ri, rj, dz, h, si.to_array(), sj.to_array(), mj);
    // Cauchy (tension-positive) stress in the seed's forms: wrong sign.
    let seed = seed_acceleration(&p, ri, rj, dz, h, si, sj, mj);
    assert!((seed.x + qr).abs() < 1e-12 * qr.abs(), "a_r: seed {} vs −quadrature {}", seed.x, -qr);
    // Compression-positive stress (−σ): a_r right, a_z still wrong by σ_rz,i − σ_zz,i (eq. 170).
    let seed_c = seed_acceleration(&p, ri, rj, dz, h, si.scaled(-1.0), sj.scaled(-1.0), mj);
    assert!((seed_c.x - qr).abs() < 1e-12 * qr.abs());
    let err = (seed_c.y - qz).abs();
    let expected = (2.0 / (h * h) * mj * p.w * dz * (si.zz - si.rz)).abs();
    assert!(err > 1e-3 * qz.abs() && (err - expected).abs() < 1e-12 * expected, "a_z: {} vs {qz}", seed_c.y);
    // Replacing the seed's σ_rz,i by σ_zz,i in that term gives the quadrature.
    let fixed = seed_c.y + 2.0 / (h * h) * mj * p.w * dz * (-si.zz + si.rz);
    assert!((fixed - qz).abs() < 1e-12 * qz.abs(), "fixed a_z {fixed} vs {qz}");
}

#[test]
fn eq_160_with_i1_over_i2_is_wrong_and_i1_over_i0_is_right() {
    // The σ_rz,j part of a_r alone: σ_j = σ_rz only.
    let (ri, rj, dz, h) = (0.4, 0.5, 0.15, 0.2);
    let p = RingPair::new(ri, rj, dz, h);
    let sj = [0.0, 0.0, 0.0, 1.0];
    let [qr, _, _] = quadrature::momentum(ri, rj, dz, h, [0.0; 4], sj, 1.0);
    let beta = 2.0 * ri * rj / (h * h);
    let r = sph_axisym::bessel::ratios(beta);
    let with_i0 = -2.0 / (h * h) * p.w * dz * r.r1;
    let with_i2 = -2.0 / (h * h) * p.w * dz * (r.r1 / r.q2);
    assert!((with_i0 - qr).abs() < 1e-12 * qr.abs(), "{with_i0} vs {qr}");
    assert!((with_i2 - qr).abs() > 0.1 * qr.abs(), "{with_i2} vs {qr}");
}

fn strain_from_quadrature(ri: f64, rj: f64, dz: f64, h: f64, vi: [f64; 2], vj: [f64; 2], vol: f64) -> StrainRate {
    let g = quadrature::velocity_gradient(ri, rj, dz, h, vi, vj, vol);
    StrainRate {
        rr: g[0][0],
        tt: g[1][1],
        zz: g[2][2],
        rz: 0.5 * (g[0][2] + g[2][0]),
        omega: 0.5 * (g[0][2] - g[2][0]),
    }
}

fn check_strain(ri: f64, rj: f64, dz: f64, h: f64, vi: [f64; 2], vj: [f64; 2], vol: f64) -> Result<(), String> {
    let p = RingPair::new(ri, rj, dz, h);
    let s = strain_pair(&p, ri, rj, dz, DVec2::from(vi), DVec2::from(vj), vol);
    let q = strain_from_quadrature(ri, rj, dz, h, vi, vj, vol);
    let scale = vol * (vi[0].abs() + vi[1].abs() + vj[0].abs() + vj[1].abs()) * 2.0 * p.w / h * (1.0 + ri.max(rj) / h);
    let tol = 2e-13 * scale;
    let pairs = [(s.rr, q.rr), (s.tt, q.tt), (s.zz, q.zz), (s.rz, q.rz), (s.omega, q.omega)];
    if pairs.iter().any(|(a, b)| (a - b).abs() > tol) {
        return Err(format!("({ri}, {rj}, {dz}, {h}): {s:?} vs {q:?}"));
    }
    let c = continuity_pair(&p, DVec2::from(vi), DVec2::from(vj), vol);
    let cq = quadrature::continuity(ri, rj, dz, h, vi, vj, vol);
    if (c - cq).abs() > tol {
        return Err(format!("continuity {c} vs {cq}"));
    }
    // The density rate from the trace: −(ε̇_rr + ε̇_θθ + ε̇_zz) V_j-weighted equals the
    // continuity sum with m_j → V_j.
    if (-(s.rr + s.tt + s.zz) - c).abs() > tol {
        return Err(format!("trace {} vs continuity {c}", -(s.rr + s.tt + s.zz)));
    }
    Ok(())
}

#[test]
fn strain_rates_and_vorticity_match_quadrature() {
    for (ri, rj, dz, h) in [(0.0, 0.2, 0.1, 0.2), (0.2, 0.0, -0.1, 0.2), (0.1, 0.15, 0.05, 0.2), (3.0, 3.3, -0.3, 0.25)]
    {
        check_strain(ri, rj, dz, h, [0.3, -0.8], [-0.5, 0.4], 0.9).unwrap();
    }
}

#[test]
fn eq_183_lacks_the_factor_2_over_h2() {
    let (ri, rj, dz, h, vol) = (0.5, 0.62, 0.1, 0.2, 1.0);
    let (vi, vj) = ([0.3, 0.0], [-0.5, 0.0]);
    let p = RingPair::new(ri, rj, dz, h);
    // Seed eq. 183 as printed.
    let seed = (vi[0] * (ri - rj * p.r1) - vj[0] * (ri * p.r1 - rj / 2.0 * (1.0 + p.q2))) * vol * p.w;
    let q = strain_from_quadrature(ri, rj, dz, h, vi, vj, vol).rr;
    assert!((seed * 2.0 / (h * h) - q).abs() < 1e-12 * q.abs());
    assert!((seed - q).abs() > 0.5 * q.abs());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn prop_stress_pair_matches_azimuthal_quadrature(
        ri in 0.0f64..6.0, drr in -3.5f64..3.5, dz in -3.5f64..3.5, h in 0.05f64..1.0,
        si in proptest::array::uniform4(-1.0f64..1.0), sj in proptest::array::uniform4(-1.0f64..1.0),
        mj in 0.1f64..2.0,
    ) {
        let rj = (ri + drr * h).max(0.0);
        prop_assert!(check_momentum(ri, rj, dz * h, h, si, sj, mj).is_ok(), "{:?}", check_momentum(ri, rj, dz * h, h, si, sj, mj));
    }

    #[test]
    fn prop_strain_pair_matches_azimuthal_quadrature(
        ri in 0.0f64..6.0, drr in -3.5f64..3.5, dz in -3.5f64..3.5, h in 0.05f64..1.0,
        vi in proptest::array::uniform2(-1.0f64..1.0), vj in proptest::array::uniform2(-1.0f64..1.0),
        vol in 0.1f64..2.0,
    ) {
        let rj = (ri + drr * h).max(0.0);
        let r = check_strain(ri, rj, dz * h, h, vi, vj, vol);
        prop_assert!(r.is_ok(), "{:?}", r);
    }
}
