//! Set-ups shared by the lane-pass tests (`simd_bits`, `single_precision`).

use sph_core::{ParticleInit, Particles, Vector, lattice};

/// A jittered lattice in the unit box with a swirling velocity and a density that varies.
pub fn particles<V: Vector>(dx: f64, h_over_dx: f64) -> Particles<V> {
    let mut hi = V::zero();
    for a in 0..V::DIM {
        hi.set(a, 1.0);
    }
    let mut x = lattice::regular(V::zero(), hi, dx).unwrap();
    lattice::perturb(&mut x, dx, 0.2, 11);
    let init: Vec<_> = x
        .iter()
        .map(|&x| {
            let mut v = V::zero();
            v.set(0, (6.0 * x.get(1)).sin());
            v.set(1, -(5.0 * x.get(0)).cos());
            ParticleInit {
                x,
                v,
                m: dx.powi(V::DIM as i32),
                rho: 1.0 + 0.01 * (7.0 * x.get(0)).sin(),
                h: h_over_dx * dx,
                u: 0.0,
            }
        })
        .collect();
    Particles::from_init(&init).unwrap()
}
