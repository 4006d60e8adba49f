//! The candidate fills of the lane passes: the blocks that collect a target's neighbour
//! candidates from the cell list's runs, and their chunks of [`LANES`] as lanes.
//!
//! A fill walks the target's stencil runs ([`Runs`], from [`CellGrid::for_each_range_ahead`])
//! and keeps, branch-free, the candidates within the grid radius: the scalar fill one at a
//! time ([`Block::fill`], [`LaneBlock::fill`]), the AVX2 fill four at a time with
//! left-packing permutes ([`avx2::fill_runs_avx2`]), which puts exactly the scalar fill's
//! candidates, values and order into the block. The block's chunks then become
//! [`NeighbourLanes`], what a pass's pair sees. This module is the floor below the neighbour
//! engine ([`crate::gather`], [`crate::pairs_once`]) and knows nothing of the physics.

#[cfg(target_arch = "x86_64")]
pub(crate) mod avx2;
pub(crate) mod once;

use crate::lanes::{F64x4, LANES};
use crate::neighbour::CellGrid;
use crate::vector::Vector;

/// Candidates that pass the distance test are collected in blocks of this many before the
/// pair closure runs over them (a power of two: the index mask below needs it).
pub(crate) const BLOCK: usize = 64;

/// A block of neighbour candidates that passed the grid-radius test, on the stack.
///
/// Filling it is branch-free: every candidate is written at slot `n` and `n` advances only
/// when it passes, so the filter costs no mispredicted branches (in 2D a third of the
/// candidates of the 3×3 cells fail). The pair closure then has one call site, which the
/// compiler inlines with the accumulator in registers. The order of the pairs is the order
/// of the candidate stream, so results do not depend on the block size or thread count.
pub(crate) struct Block<V> {
    pub(crate) j: [u32; BLOCK],
    pub(crate) x_ij: [V; BLOCK],
    pub(crate) r2: [f64; BLOCK],
    pub(crate) n: usize,
    pub(crate) runs: Runs,
}

impl<V: Vector> Block<V> {
    #[inline(always)]
    pub(crate) fn new() -> Self {
        Self { j: [0; BLOCK], x_ij: [V::zero(); BLOCK], r2: [0.0; BLOCK], n: 0, runs: Runs::new() }
    }

    /// Appends the candidates `xs` (indices `js`, image shift `shift`) within `r2max` of
    /// `xi`; `xs.len() ≤ BLOCK − self.n`.
    #[inline(always)]
    pub(crate) fn fill(&mut self, xi: V, xs: &[V], js: &[u32], shift: V, r2max: f64) {
        let mut n = self.n;
        for (xj, &j) in xs.iter().zip(js) {
            let d = xi - (*xj + shift);
            let r2 = d.norm2();
            // n < BLOCK here (the caller's bound), so the mask never changes the index; it
            // only lets the compiler drop the bounds check.
            let slot = n & (BLOCK - 1);
            self.j[slot] = j;
            self.x_ij[slot] = d;
            self.r2[slot] = r2;
            n += usize::from(r2 <= r2max);
        }
        self.n = n;
    }
}

/// [`LANES`] consecutive neighbours of one target, component-wise, as seen by a
/// [`LanePair`](crate::gather::LanePair).
///
/// Invalid lanes (past the target's last neighbour, or outside `support · h_ij`) have
/// `j = i`, `x_ij = 0` and `r2 = 0`: a pair of the target with itself at zero separation,
/// whose contribution vanishes for every term that carries a factor `x_ij`, `v_ij` or a
/// radial kernel gradient; other terms must mask with [`NeighbourLanes::mask`].
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[derive(Clone, Copy, Debug)]
pub struct NeighbourLanes<S: F64x4> {
    /// Neighbour indices.
    pub j: [usize; LANES],
    /// All ones on the valid lanes, zero on the padding lanes: a mask for
    /// [`Real::select`](crate::lanes::Real::select).
    pub mask: S,
    /// `x_i − x_j` (nearest image), component-wise (components beyond `V::DIM` are zero).
    pub x_ij: [S; 3],
    /// `|x_ij|²`.
    pub r2: S,
    /// `(h_i + h_j)/2`.
    pub h: S,
}

/// The valid-lane masks of a chunk by the number of its lanes before the end of the block.
pub(crate) const VALID_LANES: [[u64; LANES]; LANES + 1] = {
    let mut t = [[0u64; LANES]; LANES + 1];
    let mut n = 0;
    while n <= LANES {
        let mut l = 0;
        while l < n {
            t[n][l] = u64::MAX;
            l += 1;
        }
        n += 1;
    }
    t
};

/// Candidates per block of the lane pass. Larger than [`BLOCK`]: the flush of a full block
/// runs inside the candidate closure, which the compiler keeps out of line (and so out of
/// the AVX2 copy); with 256 slots nearly every target, even in 3D (≈ 170 neighbours),
/// flushes only once, at its end, in the AVX2 copy. 9 KiB of stack per job.
pub(crate) const LANE_BLOCK: usize = 256;
const _: () = assert!(LANE_BLOCK.is_power_of_two() && LANE_BLOCK.is_multiple_of(LANES));

/// Slots of a [`LaneBlock`]: [`LANE_BLOCK`] plus room for the last chunk of the AVX2 fill,
/// which stores four candidates at once and may overrun a full block by up to three.
pub(crate) const LANE_SLOTS: usize = LANE_BLOCK + LANES;

/// The block of [`gather`], component-wise, for the lane pass.
pub(crate) struct LaneBlock {
    pub(crate) j: [u32; LANE_SLOTS],
    pub(crate) x: [[f64; LANE_SLOTS]; 3],
    pub(crate) r2: [f64; LANE_SLOTS],
    pub(crate) n: usize,
    pub(crate) runs: Runs,
}

/// Most runs one target's stencil can yield: (2·SUBDIVISION + 1)^(d−1) rows, each split
/// into at most 2·SUBDIVISION + 1 cells where it wraps a periodic x axis (125 in 3D).
pub(crate) const MAX_RUNS: usize = 128;
const _: () = {
    let s = 2 * crate::neighbour::SUBDIVISION + 1;
    assert!(s * s * s <= MAX_RUNS && MAX_RUNS.is_power_of_two());
};

/// The candidate runs of one target ([`CellGrid::for_each_range`]): start, end and image
/// shift (component-wise), for the packed fill.
pub(crate) struct Runs {
    pub(crate) start: [u32; MAX_RUNS],
    pub(crate) end: [u32; MAX_RUNS],
    pub(crate) shift: [[f64; MAX_RUNS]; 3],
    pub(crate) n: usize,
}

impl Runs {
    #[inline(always)]
    pub(crate) fn new() -> Self {
        Self { start: [0; MAX_RUNS], end: [0; MAX_RUNS], shift: [[0.0; MAX_RUNS]; 3], n: 0 }
    }

    /// Records the candidate runs of the target at `xi`: all of them, or with
    /// `ghosts_before` (a prefix count of ghosts over the cell order) the rows before the
    /// target's own only when they hold a ghost ([`CellGrid::for_each_range_ahead`]).
    /// Inlined: the packed fills of the AVX2 copies call it (out of line, the 2D peer's
    /// steps took 2.5% more instructions); everything else calls
    /// [`Runs::collect_out_of_line`].
    #[inline(always)]
    pub(crate) fn collect<V: Vector>(&mut self, grid: &CellGrid<V>, xi: V, ghosts_before: Option<&[u32]>) {
        self.n = 0;
        let behind =
            |a: usize, b: usize| ghosts_before.is_none_or(|g| g.get(b).zip(g.get(a)).is_some_and(|(b, a)| b > a));
        grid.for_each_range_ahead(xi, behind, |s, e, shift| {
            // At most MAX_RUNS calls (the const check on MAX_RUNS); the mask only lets the
            // compiler drop the bounds check.
            let r = self.n & (MAX_RUNS - 1);
            self.start[r] = s as u32;
            self.end[r] = e as u32;
            for a in 0..V::DIM {
                self.shift[a][r] = shift.get(a);
            }
            self.n += 1;
        });
    }

    /// [`Runs::collect`] out of line and generic over the dimension alone, for the scalar
    /// fills: every pass of every scene shares one copy of the stencil walk (a copy per
    /// pass and term tuple was an eighth of a test binary's code), and one call per target
    /// is noise next to its pairs.
    #[inline(never)]
    pub(crate) fn collect_out_of_line<V: Vector>(&mut self, grid: &CellGrid<V>, xi: V) {
        self.collect(grid, xi, None);
    }

    /// Run `r`: its entries `start..end` of the cell order and its image shift.
    #[inline(always)]
    pub(crate) fn get<V: Vector>(&self, r: usize) -> (usize, usize, V) {
        let r = r & (MAX_RUNS - 1);
        let mut shift = V::zero();
        for a in 0..V::DIM {
            shift.set(a, self.shift[a][r]);
        }
        (self.start[r] as usize, self.end[r] as usize, shift)
    }

    /// How many runs there are.
    #[inline(always)]
    pub(crate) fn len(&self) -> usize {
        self.n.min(MAX_RUNS)
    }
}

impl LaneBlock {
    #[inline(always)]
    pub(crate) fn new() -> Self {
        Self { j: [0; LANE_SLOTS], x: [[0.0; LANE_SLOTS]; 3], r2: [0.0; LANE_SLOTS], n: 0, runs: Runs::new() }
    }

    /// After a flush of the first [`LANE_BLOCK`] candidates: moves the (at most three) that
    /// the AVX2 fill stored past them to the front.
    #[inline(always)]
    pub(crate) fn carry_over(&mut self, n: usize) {
        let rest = n - LANE_BLOCK;
        for k in 0..rest.min(LANES) {
            self.j[k] = self.j[LANE_BLOCK + k];
            for a in 0..3 {
                self.x[a][k] = self.x[a][LANE_BLOCK + k];
            }
            self.r2[k] = self.r2[LANE_BLOCK + k];
        }
        self.n = rest;
    }

    /// Records the candidate runs of the target at `xi` ([`Runs::collect`]), inlined.
    #[inline(always)]
    pub(crate) fn collect_runs<V: Vector>(&mut self, grid: &CellGrid<V>, xi: V) {
        self.runs.collect(grid, xi, None);
    }

    /// The chunk of [`LANES`] candidates from slot `k0` (a multiple of [`LANES`] below
    /// [`LANE_BLOCK`]) of target `i` (smoothing length `hi`) as lanes: the lanes past the
    /// block's end or outside `support · h_ij` (`h` the smoothing lengths, every one equal
    /// to `uniform` when that is given, [`LanePair::uniform_h`]) are padding
    /// ([`NeighbourLanes`]). Branch-free (selects), in explicit vectors.
    #[inline(always)]
    pub(crate) fn lanes<V: Vector, S: F64x4>(
        &self,
        k0: usize,
        i: usize,
        (hi, h, uniform): (f64, &[f64], Option<f64>),
        support: f64,
    ) -> NeighbourLanes<S> {
        let k0 = k0 & (LANE_BLOCK - LANES);
        let jj: [usize; LANES] = core::array::from_fn(|l| self.j[k0 + l] as usize);
        let r2 = S::from_array(core::array::from_fn(|l| self.r2[k0 + l]));
        let hij = match uniform {
            // ½(h + h) = h exactly: the same bits as the reads below, without them.
            Some(h0) => S::splat(h0),
            None => {
                // SAFETY: every j is an entry of the cell order (slots past n hold earlier
                // entries or zeros), a permutation of 0..n with n ≤ h.len() (checked once
                // per pass by the callers).
                let hj = S::from_array(core::array::from_fn(|l| unsafe { *h.get_unchecked(jj[l]) }));
                S::splat(0.5) * (S::splat(hi) + hj)
            }
        };
        let rmax = S::splat(support) * hij;
        let valid = S::from_bits(VALID_LANES[self.n.saturating_sub(k0).min(LANES)]);
        let mask = valid.and(r2.le(rmax * rmax));
        let bits = mask.to_bits();
        let zero = S::splat(0.0);
        let mut x_ij = [zero; 3];
        for (a, x) in x_ij.iter_mut().enumerate().take(V::DIM) {
            *x = mask.select(S::from_array(core::array::from_fn(|l| self.x[a][k0 + l])), zero);
        }
        NeighbourLanes {
            j: core::array::from_fn(|l| ((jj[l] as u64 & bits[l]) | (i as u64 & !bits[l])) as usize),
            mask,
            x_ij,
            r2: mask.select(r2, zero),
            h: mask.select(hij, S::splat(hi)),
        }
    }

    /// As [`Block::fill`].
    #[inline(always)]
    pub(crate) fn fill<V: Vector>(&mut self, xi: V, xs: &[V], js: &[u32], shift: V, r2max: f64) {
        let mut n = self.n;
        for (xj, &j) in xs.iter().zip(js) {
            let d = xi - (*xj + shift);
            let r2 = d.norm2();
            let slot = n & (LANE_BLOCK - 1);
            self.j[slot] = j;
            for a in 0..V::DIM {
                self.x[a][slot] = d.get(a);
            }
            self.r2[slot] = r2;
            n += usize::from(r2 <= r2max);
        }
        self.n = n;
    }
}
