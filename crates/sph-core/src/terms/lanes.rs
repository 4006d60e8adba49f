//! The lane form of the pair pass: [`LANES`] pairs of one target at a time, stored
//! component-wise (structure of arrays) so that a term's arithmetic over them compiles to
//! packed instructions.
//!
//! Lane `l` of a chunk holds pair `4c + l` of the target's neighbour stream and adds into
//! partial sum `l` of a [`RateLanes`]; the partial sums are combined in a fixed order at the
//! end ([`RateLanes::sum`]). The summation order is therefore fixed by the neighbour stream
//! alone (not by thread count or block boundaries), and each pair's contribution is the same
//! expression, evaluated in the same order, as in the scalar [`PairTerm::pair`].
//!
//! [`PairTerm::pair`]: super::PairTerm::pair

use super::{Fields, Pair, Rate};
use crate::vector::Vector;

/// Pairs per chunk of the lane form (four f64: one AVX2 register, two SSE2 registers).
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
pub const LANES: usize = 4;

/// One value per lane.
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
pub type Lane = [f64; LANES];

/// A vector per lane, component-wise: `c[a][l]` is component `a` of lane `l` (components
/// beyond `V::DIM` are unused).
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
pub type LaneVector = [Lane; 3];

/// Component-wise dot product of two lane vectors over the first `dim` components, summed
/// in the order of the scalar [`Vector::dot`] (x, then y, then z).
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[inline(always)]
pub fn lane_dot<V: Vector>(a: &LaneVector, b: &LaneVector) -> Lane {
    let mut s = [0.0; LANES];
    for l in 0..LANES {
        s[l] = a[0][l] * b[0][l];
    }
    for c in 1..V::DIM {
        for l in 0..LANES {
            s[l] += a[c][l] * b[c][l];
        }
    }
    s
}

/// The lane mask of a condition: all ones when it holds, zero otherwise (see [`select`]).
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[inline(always)]
pub fn lane_mask(cond: bool) -> u64 {
    0u64.wrapping_sub(u64::from(cond))
}

/// `a` where the lane's bit mask is set (all ones), else `b`: a select written as and/or on
/// the bits, which the compiler packs without rebuilding a mask.
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[inline(always)]
pub fn select(mask: &[u64; LANES], a: &Lane, b: f64) -> Lane {
    let b = b.to_bits();
    core::array::from_fn(|l| f64::from_bits((a[l].to_bits() & mask[l]) | (b & !mask[l])))
}

/// [`LANES`] interacting pairs of one target `i`, as the lane form of a term sees them.
///
/// The invalid lanes (padding past the target's last pair) have `j = i` and
/// `x_ij = v_ij = grad = 0`, `r2 = 0`: every term whose contribution carries one of those
/// factors adds an exact zero there and needs no mask; a term that does not (a constant
/// source, a non-radial kernel's self-interaction) must mask with [`PairLanes::mask`].
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[derive(Clone, Copy, Debug)]
pub struct PairLanes<'a, V: Vector> {
    /// Index of the particle being updated.
    pub i: usize,
    /// Neighbour indices (a padding lane holds some valid index).
    pub j: [usize; LANES],
    /// All ones on the valid lanes, zero on the padding lanes past the end of the target's
    /// pairs (which must add nothing): a bit mask for [`select`], which packs where a select
    /// on a `bool` array does not ([`PairLanes::is_valid`] reads one lane).
    pub mask: [u64; LANES],
    /// `x_i − x_j`.
    pub x_ij: LaneVector,
    /// `|x_ij|²`.
    pub r2: Lane,
    /// `(h_i + h_j)/2`.
    pub h: Lane,
    /// `∇_i W_ij`.
    pub grad: LaneVector,
    /// `v_i − v_j`.
    pub v_ij: LaneVector,
    /// `m_j`.
    pub m_j: Lane,
    /// `ρ_j`.
    pub rho_j: Lane,
    /// `1/ρ_j`.
    pub inv_rho_j: Lane,
    /// `P_j`.
    pub p_j: Lane,
    /// `c_j`.
    pub c_j: Lane,
    /// All ones on the valid lanes whose neighbour is a ghost (boundary) particle, zero
    /// elsewhere (a bit mask, as [`PairLanes::mask`]).
    pub ghost_mask: [u64; LANES],
    /// The fields.
    pub f: &'a Fields<'a, V>,
}

impl<'a, V: Vector> PairLanes<'a, V> {
    /// Whether lane `l` is a real pair (not padding).
    #[inline(always)]
    pub fn is_valid(&self, l: usize) -> bool {
        self.mask[l] != 0
    }

    /// `s[j]` for every lane (for fields the struct does not carry already).
    #[inline(always)]
    pub fn gather(&self, s: &[f64]) -> Lane {
        core::array::from_fn(|l| s[self.j[l]])
    }

    /// `v_i − v_j` per lane with the neighbours' viscous velocities ([`Fields::v_viscous`]:
    /// the no-slip image of a no-slip ghost), what the viscous terms act on. Without a
    /// separate viscous set ([`Fields::viscous_differs`], a pass-wide constant) it is `v_ij`;
    /// padding lanes stay exactly zero (their `j` is the fluid target itself).
    #[inline(always)]
    pub fn v_ij_viscous(&self) -> LaneVector {
        if !self.f.viscous_differs {
            return self.v_ij;
        }
        let vi = self.f.v[self.i];
        let mut out = [[0.0; LANES]; 3];
        for l in 0..LANES {
            let d = vi - self.f.v_viscous[self.j[l]];
            for (a, c) in out.iter_mut().enumerate().take(V::DIM) {
                c[l] = d.get(a);
            }
        }
        for c in out.iter_mut().take(V::DIM) {
            *c = select(&self.mask, c, 0.0);
        }
        out
    }

    /// The scalar view of lane `l` (for terms without a lane form).
    #[inline(always)]
    pub fn pair(&self, l: usize) -> Pair<'a, V> {
        let vec = |c: &LaneVector| {
            let mut v = V::zero();
            for a in 0..V::DIM {
                v.set(a, c[a][l]);
            }
            v
        };
        Pair {
            i: self.i,
            j: self.j[l],
            x_ij: vec(&self.x_ij),
            r2: self.r2[l],
            h: self.h[l],
            grad: vec(&self.grad),
            v_ij: vec(&self.v_ij),
            f: self.f,
        }
    }
}

/// [`LANES`] partial sums of a target's rates (see the module docs).
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RateLanes {
    /// `dρ/dt` per lane.
    pub drho: Lane,
    /// `dv/dt` per lane, component-wise.
    pub dv: LaneVector,
    /// `du/dt` per lane.
    pub du: Lane,
}

impl RateLanes {
    /// Lane `l` as a [`Rate`].
    #[inline(always)]
    pub fn lane<V: Vector>(&self, l: usize) -> Rate<V> {
        let mut dv = V::zero();
        for a in 0..V::DIM {
            dv.set(a, self.dv[a][l]);
        }
        Rate { drho: self.drho[l], dv, du: self.du[l] }
    }

    /// Stores `r` as lane `l`.
    #[inline(always)]
    pub fn set_lane<V: Vector>(&mut self, l: usize, r: Rate<V>) {
        self.drho[l] = r.drho;
        for a in 0..V::DIM {
            self.dv[a][l] = r.dv.get(a);
        }
        self.du[l] = r.du;
    }

    /// `dv[a][l] ∓= g[a][l] · s[l]` on every lane (`subtract` chooses the sign): for terms
    /// whose contribution vanishes on the invalid lanes by itself (see [`PairLanes`]).
    #[inline(always)]
    pub fn add_dv<V: Vector>(&mut self, g: &LaneVector, s: &Lane, subtract: bool) {
        for a in 0..V::DIM {
            for l in 0..LANES {
                let d = g[a][l] * s[l];
                if subtract {
                    self.dv[a][l] -= d;
                } else {
                    self.dv[a][l] += d;
                }
            }
        }
    }

    /// `dv[a][l] += g[a][l] · s[l]` on the lanes whose bit mask `on` is set (all ones).
    #[inline(always)]
    pub fn add_dv_where<V: Vector>(&mut self, on: &[u64; LANES], g: &LaneVector, s: &Lane) {
        for a in 0..V::DIM {
            let d = select(on, &core::array::from_fn(|l| g[a][l] * s[l]), 0.0);
            for l in 0..LANES {
                self.dv[a][l] += d[l];
            }
        }
    }

    /// The total: `((l0 + l1) + (l2 + l3))` for every field, a fixed order.
    #[inline(always)]
    pub fn sum<V: Vector>(&self) -> Rate<V> {
        let s = |x: &Lane| (x[0] + x[1]) + (x[2] + x[3]);
        let mut dv = V::zero();
        for a in 0..V::DIM {
            dv.set(a, s(&self.dv[a]));
        }
        Rate { drho: s(&self.drho), dv, du: s(&self.du) }
    }
}
