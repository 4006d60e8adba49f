//! Regular and perturbed particle lattices for set-ups and studies.

use crate::error::{Result, SphError};
use crate::vector::Vector;

/// Cell-centred lattice filling the box `[lo, hi)` with spacing `dx` along every axis.
/// Errors when `dx` is not positive, or when a box side is not a whole number of spacings
/// (to 1e-9 relative), so a set-up never silently leaves a gap.
///
/// Explained in [docs: usage.md, A minimal run](sph-docs:usage.html#a-minimal-run).
pub fn regular<V: Vector>(lo: V, hi: V, dx: f64) -> Result<Vec<V>> {
    if !(dx.is_finite() && dx > 0.0) {
        return Err(SphError::InvalidParameter { name: "dx", value: dx, reason: "must be finite and > 0" });
    }
    let mut counts = [1usize; 3];
    for a in 0..V::DIM {
        let l = hi.get(a) - lo.get(a);
        if !(l.is_finite() && l > 0.0) {
            return Err(SphError::LatticeDoesNotFit { what: "empty or inverted box", axis: a, length: l, spacing: dx });
        }
        let n = (l / dx).round();
        if n < 1.0 || (n * dx - l).abs() > 1e-9 * l {
            return Err(SphError::LatticeDoesNotFit {
                what: "box side is not a whole number of spacings",
                axis: a,
                length: l,
                spacing: dx,
            });
        }
        counts[a] = n as usize;
    }
    let total = counts.iter().product::<usize>();
    let mut out = Vec::with_capacity(total);
    for k in 0..total {
        let mut rem = k;
        let p = V::from_fn(|a| {
            let c = rem % counts[a];
            rem /= counts[a];
            lo.get(a) + (c as f64 + 0.5) * dx
        });
        out.push(p);
    }
    Ok(out)
}

/// SplitMix64: a tiny, fast, reproducible generator for lattice jitter (no dependency).
///
/// Explained in [docs: stress.md, disorder: perturbed lattices](sph-docs:stress.html#disorder-perturbed-lattices).
#[derive(Clone, Debug)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `[0, 1)`.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    /// Uniform in `[-1, 1)`.
    pub fn symmetric(&mut self) -> f64 {
        2.0 * self.next_f64() - 1.0
    }
}

/// Displaces every point by a uniform random offset of at most `fraction · dx` per axis.
///
/// Explained in [docs: stress.md, disorder: perturbed lattices](sph-docs:stress.html#disorder-perturbed-lattices).
pub fn perturb<V: Vector>(points: &mut [V], dx: f64, fraction: f64, seed: u64) {
    let mut rng = SplitMix64(seed);
    for p in points {
        let d = V::from_fn(|_| rng.symmetric() * fraction * dx);
        *p += d;
    }
}

/// A random cloud for the passes' tests: `n` particles uniform in the unit box, velocities
/// in `[-1/2, 1/2)` per axis, masses in `[1/2, 3/2)`, densities in `[1, 1.2)`, and smoothing
/// lengths `h0 (1 + spread u)`, `u` uniform in `[0, 1)` (one length when `spread` is 0); with
/// its cell list for a kernel of support `support` (in units of h).
#[cfg(test)]
pub(crate) fn random_cloud<V: Vector>(
    seed: u64,
    n: usize,
    (h0, spread): (f64, f64),
    support: f64,
) -> (crate::particles::Particles<V>, crate::neighbour::CellGrid<V>) {
    use crate::particles::{ParticleInit, Particles};
    let mut rng = SplitMix64(seed);
    let init: Vec<_> = (0..n)
        .map(|_| ParticleInit {
            x: V::from_fn(|_| rng.next_f64()),
            v: V::from_fn(|_| rng.next_f64() - 0.5),
            m: 0.5 + rng.next_f64(),
            rho: 1.0 + 0.2 * rng.next_f64(),
            h: h0 * (1.0 + spread * rng.next_f64()),
            u: 0.0,
        })
        .collect();
    let p = Particles::from_init(&init).expect("a valid cloud");
    let h_max = p.h.iter().copied().fold(0.0, f64::max);
    let mut grid = crate::neighbour::CellGrid::new();
    grid.build(&p.x, support * h_max, &crate::neighbour::Domain::OPEN).expect("a grid for the cloud");
    (p, grid)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn lattice_counts_and_misfit() {
        let p = regular(DVec2::ZERO, DVec2::new(1.0, 0.5), 0.1).unwrap();
        assert_eq!(p.len(), 50);
        assert!(matches!(
            regular(DVec2::ZERO, DVec2::new(1.0, 0.55), 0.1),
            Err(SphError::LatticeDoesNotFit { axis: 1, .. })
        ));
        assert!(regular(0.0, 1.0, -0.1).is_err());
    }
}
