//! Shared helpers of the integration tests: the reference table, random ring pairs and
//! random ring sets.

#![allow(dead_code)]

/// One row of `tests/data/bessel_reference.csv`: `[beta, i0e, r1, s1, q2, q3]`.
pub fn reference_rows() -> Vec<[f64; 6]> {
    let text = include_str!("../data/bessel_reference.csv");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("beta"))
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.trim().parse::<f64>().expect("number")).collect();
            [v[0], v[1], v[2], v[3], v[4], v[5]]
        })
        .collect()
}

/// Relative error, with values below the smallest normal double compared absolutely.
pub fn rel(got: f64, want: f64) -> f64 {
    if want.abs() < 1e-300 { (got - want).abs() / 1e-300 } else { (got - want).abs() / want.abs() }
}

/// `n` rings at random in the meridional quarter `[0, 0.6]²` with random velocities, ring-like
/// masses, densities, smoothing lengths and energies (the conservation and solid tests).
pub fn random_rings(n: usize, seed: u64) -> Vec<sph_core::ParticleInit<glam::DVec2>> {
    let mut rng = sph_core::lattice::SplitMix64(seed);
    (0..n)
        .map(|_| {
            let x = glam::DVec2::new(rng.next_f64() * 0.6, rng.next_f64() * 0.6);
            sph_core::ParticleInit {
                x,
                v: glam::DVec2::new(rng.symmetric(), rng.symmetric()),
                m: (0.5 + rng.next_f64()) * x.x.max(0.01) * 0.05,
                rho: 0.8 + 0.4 * rng.next_f64(),
                h: 0.08 + 0.04 * rng.next_f64(),
                u: 1.0 + rng.next_f64(),
            }
        })
        .collect()
}
