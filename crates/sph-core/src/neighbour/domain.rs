//! The simulation box: per-axis periodicity and reflecting planes.

use crate::error::{Result, SphError};
use crate::vector::Vector;

/// The simulation box: per-axis periodicity and reflecting planes.
///
/// Derivation: [docs: neighbours.md §2](sph-docs:neighbours.html#2-periodic-images).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain {
    /// `Some((lo, hi))` makes the axis periodic on `[lo, hi)`.
    pub periodic: [Option<(f64, f64)>; 3],
    /// `Some(c)` puts a reflecting plane at `x_a = c`: a particle that crosses below it is
    /// mirrored back (`x_a → 2c − x_a`) and its velocity component reversed. This is the
    /// axis `r = 0` of axisymmetric runs; it is not a wall (no ghosts, no forces).
    pub mirror_below: [Option<f64>; 3],
}

impl Domain {
    /// No periodic axis, no reflecting plane.
    pub const OPEN: Domain = Domain { periodic: [None; 3], mirror_below: [None; 3] };

    /// Adds a reflecting plane at `x_axis = at` (see [`Domain::mirror_below`]).
    pub fn with_mirror_below(mut self, axis: usize, at: f64) -> Result<Self> {
        if !at.is_finite() {
            return Err(SphError::InvalidParameter { name: "mirror plane", value: at, reason: "must be finite" });
        }
        self.mirror_below[axis] = Some(at);
        Ok(self)
    }

    /// Mirrors `x` back across every reflecting plane it crossed, reversing the matching
    /// components of each velocity in `vs`.
    #[inline]
    pub fn reflect<V: Vector>(&self, x: &mut V, vs: &mut [&mut V]) {
        for a in 0..V::DIM {
            if let Some(c) = self.mirror_below[a] {
                let xa = x.get(a);
                if xa < c {
                    x.set(a, 2.0 * c - xa);
                    for v in vs.iter_mut() {
                        let va = v.get(a);
                        v.set(a, -va);
                    }
                }
            }
        }
    }

    /// Every axis of `V` periodic on `[lo, hi)`.
    pub fn periodic_box<V: Vector>(lo: V, hi: V) -> Result<Self> {
        let mut d = Domain::OPEN;
        for a in 0..V::DIM {
            d = d.with_periodic_axis(a, lo.get(a), hi.get(a))?;
        }
        Ok(d)
    }

    /// Makes axis `axis` periodic on `[lo, hi)`.
    pub fn with_periodic_axis(mut self, axis: usize, lo: f64, hi: f64) -> Result<Self> {
        if !(lo.is_finite() && hi.is_finite() && hi > lo) {
            return Err(SphError::InvalidParameter {
                name: "periodic box",
                value: hi - lo,
                reason: "needs finite bounds with hi > lo",
            });
        }
        self.periodic[axis] = Some((lo, hi));
        Ok(self)
    }

    /// Wraps a position into the periodic box.
    #[inline]
    pub fn wrap<V: Vector>(&self, mut x: V) -> V {
        for a in 0..V::DIM {
            if let Some((lo, hi)) = self.periodic[a] {
                let l = hi - lo;
                let mut c = x.get(a);
                if c < lo || c >= hi {
                    c = lo + (c - lo).rem_euclid(l);
                    if c >= hi {
                        c = lo;
                    }
                    x.set(a, c);
                }
            }
        }
        x
    }

    /// Minimum-image separation `a − b`.
    #[inline]
    pub fn separation<V: Vector>(&self, a: V, b: V) -> V {
        let mut d = a - b;
        for ax in 0..V::DIM {
            if let Some((lo, hi)) = self.periodic[ax] {
                let l = hi - lo;
                let c = d.get(ax);
                d.set(ax, c - l * (c / l).round());
            }
        }
        d
    }
}
