//! The gather-style parallel pass every operator is built on.
//!
//! Each target particle `i` sums over its neighbours `j` and writes only its own output
//! slot: no writes to `j`, no atomics, no locks. The neighbour order is fixed by the cell
//! list, so the result is bitwise identical for any number of rayon threads.

use crate::neighbour::CellGrid;
use crate::terms::lanes::{LANES, Lane, LaneVector, select};
use crate::vector::Vector;
use rayon::prelude::*;

/// Positions, masses, densities and smoothing lengths of an indexed particle set, plus the
/// cell list built over those positions.
///
/// Explained in [docs: neighbours.md §3](sph-docs:neighbours.html#3-storage-and-speed).
#[derive(Clone, Copy, Debug)]
pub struct Neighbourhood<'a, V: Vector> {
    /// The cell list (built over `x`).
    pub grid: &'a CellGrid<V>,
    /// Positions.
    pub x: &'a [V],
    /// Masses.
    pub m: &'a [f64],
    /// Densities.
    pub rho: &'a [f64],
    /// Smoothing lengths.
    pub h: &'a [f64],
}

/// One neighbour as seen by the gather closure.
///
/// Explained in [docs: neighbours.md §3](sph-docs:neighbours.html#3-storage-and-speed).
#[derive(Clone, Copy, Debug)]
pub struct Neighbour<V> {
    /// Neighbour index.
    pub j: usize,
    /// `x_i − x_j` (nearest image).
    pub x_ij: V,
    /// `|x_ij|²`.
    pub r2: f64,
    /// `(h_i + h_j)/2`.
    pub h: f64,
}

/// Below this many targets the pass runs serially (thread start-up dominates).
const PARALLEL_THRESHOLD: usize = 512;

/// Candidates that pass the distance test are collected in blocks of this many before the
/// pair closure runs over them (a power of two: the index mask below needs it).
const BLOCK: usize = 64;

/// A block of neighbour candidates that passed the grid-radius test, on the stack.
///
/// Filling it is branch-free: every candidate is written at slot `n` and `n` advances only
/// when it passes, so the filter costs no mispredicted branches (in 2D a third of the
/// candidates of the 3×3 cells fail). The pair closure then has one call site, which the
/// compiler inlines with the accumulator in registers. The order of the pairs is the order
/// of the candidate stream, so results do not depend on the block size or thread count.
struct Block<V> {
    j: [u32; BLOCK],
    x_ij: [V; BLOCK],
    r2: [f64; BLOCK],
    n: usize,
}

impl<V: Vector> Block<V> {
    #[inline(always)]
    fn new() -> Self {
        Self { j: [0; BLOCK], x_ij: [V::zero(); BLOCK], r2: [0.0; BLOCK], n: 0 }
    }

    /// Appends the candidates `xs` (indices `js`, image shift `shift`) within `r2max` of
    /// `xi`; `xs.len() ≤ BLOCK − self.n`.
    #[inline(always)]
    fn fill(&mut self, xi: V, xs: &[V], js: &[u32], shift: V, r2max: f64) {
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
/// [`LanePair`].
///
/// Invalid lanes (past the target's last neighbour, or outside `support · h_ij`) have
/// `j = i`, `x_ij = 0` and `r2 = 0`: a pair of the target with itself at zero separation,
/// whose contribution vanishes for every term that carries a factor `x_ij`, `v_ij` or a
/// radial kernel gradient; other terms must check [`NeighbourLanes::valid`].
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[derive(Clone, Copy, Debug)]
pub struct NeighbourLanes {
    /// Neighbour indices.
    pub j: [usize; LANES],
    /// False for the padding lanes.
    pub valid: [bool; LANES],
    /// `valid` as a bit mask per lane (all ones or zero), for branch-free selects
    /// ([`crate::terms::lanes::select`]).
    pub mask: [u64; LANES],
    /// `x_i − x_j` (nearest image), component-wise.
    pub x_ij: LaneVector,
    /// `|x_ij|²`.
    pub r2: Lane,
    /// `(h_i + h_j)/2`.
    pub h: Lane,
}

/// What [`gather_lanes`] does with [`LANES`] neighbours of target `i`: a trait rather than
/// a closure so that its `#[inline(always)]` body is compiled into both the baseline and
/// the AVX2 versions of the pass.
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
pub trait LanePair<A>: Sync {
    /// Adds the lanes' contributions to `acc`.
    fn pair(&self, i: usize, n: &NeighbourLanes, acc: &mut A);
}

/// Candidates per block of the lane pass. Larger than [`BLOCK`]: the flush of a full block
/// runs inside the candidate closure, which the compiler keeps out of line (and so out of
/// the AVX2 copy); with 256 slots nearly every target, even in 3D (≈ 170 neighbours),
/// flushes only once, at its end, in the AVX2 copy. 9 KiB of stack per job.
const LANE_BLOCK: usize = 256;
const _: () = assert!(LANE_BLOCK.is_power_of_two() && LANE_BLOCK.is_multiple_of(LANES));

/// The block of [`gather`], component-wise, for the lane pass.
struct LaneBlock {
    j: [u32; LANE_BLOCK],
    x: [[f64; LANE_BLOCK]; 3],
    r2: [f64; LANE_BLOCK],
    n: usize,
}

impl LaneBlock {
    #[inline(always)]
    fn new() -> Self {
        Self { j: [0; LANE_BLOCK], x: [[0.0; LANE_BLOCK]; 3], r2: [0.0; LANE_BLOCK], n: 0 }
    }

    /// As [`Block::fill`].
    #[inline(always)]
    fn fill<V: Vector>(&mut self, xi: V, xs: &[V], js: &[u32], shift: V, r2max: f64) {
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

/// Targets per rayon job of the lane pass: large enough that a job's start-up (and its
/// block's initialisation) is noise, small enough that two threads share ten thousand
/// targets evenly.
const LANE_JOB: usize = 128;

/// The lane form of [`gather`]: `pair` gets the neighbours [`LANES`] at a time (chunk `c`
/// holds the target's neighbours `4c..4c + 4` of the candidate stream, padded at the end),
/// accumulating into `A` from `init(i)`; `finish` turns the accumulator into the output.
/// The chunks depend only on the neighbour stream, so the result is independent of the
/// thread count. On x86-64 machines with AVX2 the pass runs in a copy compiled for AVX2
/// (chosen once per job); that copy does the same IEEE operations (Rust never fuses a
/// multiply and an add on its own), so the bits do not depend on the machine either.
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[inline]
pub fn gather_lanes<V, A, B, I, P, F>(
    nb: &Neighbourhood<'_, V>,
    support: f64,
    out: &mut [B],
    init: I,
    pair: &P,
    finish: F,
) where
    V: Vector,
    B: Send,
    I: Fn(usize) -> A + Sync,
    P: LanePair<A>,
    F: Fn(A) -> B + Sync,
{
    if nb.h.len() < grid_len(nb) || out.len() > nb.x.len() {
        // Not a neighbourhood the pass can run on (a grid built over other positions).
        panic!("gather_lanes: the cell list, h and the targets must cover the same particles");
    }
    let pass = LanePass { nb, support, init: &init, pair, finish: &finish, _acc: core::marker::PhantomData };
    let avx2 = simd::avx2();
    let job = |(k, chunk): (usize, &mut [B])| {
        let mut block = LaneBlock::new();
        if avx2 {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `simd::avx2()` checked at run time that the CPU has AVX2 and FMA.
            unsafe {
                simd::run_avx2(&pass, &mut block, k * LANE_JOB, chunk)
            };
        } else {
            pass.run(&mut block, k * LANE_JOB, chunk);
        }
    };
    if out.len() < PARALLEL_THRESHOLD {
        out.chunks_mut(LANE_JOB).enumerate().for_each(job);
    } else {
        out.par_chunks_mut(LANE_JOB).enumerate().for_each(job);
    }
}

/// Particles indexed by the cell list.
#[inline]
fn grid_len<V: Vector>(nb: &Neighbourhood<'_, V>) -> usize {
    nb.grid.cell_order().len()
}

/// Everything one job of [`gather_lanes`] needs.
struct LanePass<'a, 'n, V: Vector, A, I, P, F> {
    nb: &'a Neighbourhood<'n, V>,
    support: f64,
    init: &'a I,
    pair: &'a P,
    finish: &'a F,
    _acc: core::marker::PhantomData<fn() -> A>,
}

impl<V, A, B, I, P, F> LanePass<'_, '_, V, A, I, P, F>
where
    V: Vector,
    I: Fn(usize) -> A,
    P: LanePair<A>,
    F: Fn(A) -> B,
{
    /// The targets `first..first + out.len()`.
    #[inline(always)]
    fn run(&self, block: &mut LaneBlock, first: usize, out: &mut [B]) {
        let nb = self.nb;
        let grid = nb.grid;
        let (xs, js) = (grid.sorted_x(), grid.cell_order());
        let r2grid = grid.radius() * grid.radius();
        for (k, slot) in out.iter_mut().enumerate() {
            let i = first + k;
            let mut acc = (self.init)(i);
            let xi = nb.x[i];
            let hi = nb.h[i];
            block.n = 0;
            grid.for_each_range(xi, |mut s, e, shift| {
                while s < e {
                    let take = (e - s).min(LANE_BLOCK - block.n);
                    block.fill(xi, &xs[s..s + take], &js[s..s + take], shift, r2grid);
                    s += take;
                    if block.n == LANE_BLOCK {
                        self.flush(block, i, hi, &mut acc);
                    }
                }
            });
            self.flush(block, i, hi, &mut acc);
            *slot = (self.finish)(acc);
        }
    }

    /// Runs the pair over the block's candidates, [`LANES`] at a time.
    #[inline(always)]
    fn flush(&self, block: &mut LaneBlock, i: usize, hi: f64, acc: &mut A) {
        let mut k = 0;
        while k < block.n {
            // k is a multiple of LANES below LANE_BLOCK (a multiple of LANES); the mask keeps
            // that visible to the compiler, which drops the bounds checks.
            let k0 = k & (LANE_BLOCK - LANES);
            // Branch-free (selects), so the compiler packs it.
            let jj: [usize; LANES] = core::array::from_fn(|l| block.j[k0 + l] as usize);
            let r2: Lane = core::array::from_fn(|l| block.r2[k0 + l]);
            // SAFETY: every j is an entry of the cell order (slots past block.n hold earlier
            // entries or zeros), a permutation of 0..n with n ≤ nb.h.len() (checked once
            // per pass in `gather_lanes`).
            let hj: Lane = core::array::from_fn(|l| unsafe { *self.nb.h.get_unchecked(jj[l]) });
            let h: Lane = core::array::from_fn(|l| 0.5 * (hi + hj[l]));
            // The test as a bit mask per lane (all ones or zero): the selects below are then
            // plain and/or on the bits, which pack, where a select on a `bool` array had the
            // compiler rebuild a vector mask from bytes at every use.
            let mask: [u64; LANES] = core::array::from_fn(|l| {
                let rmax = self.support * h[l];
                0u64.wrapping_sub(u64::from((k0 + l < block.n) & (r2[l] <= rmax * rmax)))
            });
            let mut n = NeighbourLanes {
                j: core::array::from_fn(|l| ((jj[l] as u64 & mask[l]) | (i as u64 & !mask[l])) as usize),
                valid: core::array::from_fn(|l| mask[l] != 0),
                mask,
                x_ij: [[0.0; LANES]; 3],
                r2: select(&mask, &r2, 0.0),
                h: select(&mask, &h, hi),
            };
            for a in 0..V::DIM {
                let x: Lane = core::array::from_fn(|l| block.x[a][k0 + l]);
                n.x_ij[a] = select(&mask, &x, 0.0);
            }
            self.pair.pair(i, &n, acc);
            k += LANES;
        }
        block.n = 0;
    }
}

/// Whether [`gather_lanes`] may use its AVX2 copy (read once per pass).
static SIMD_ALLOWED: core::sync::atomic::AtomicBool = core::sync::atomic::AtomicBool::new(true);

/// Allows (the default) or forbids the AVX2 copy of [`gather_lanes`] for the whole process.
/// Both copies give the same bits; this exists so that a test can check that they do.
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
pub fn allow_simd(allowed: bool) {
    SIMD_ALLOWED.store(allowed, core::sync::atomic::Ordering::Relaxed);
}

/// Run-time selection of the AVX2 copy of the lane pass.
mod simd {
    /// True when the CPU has AVX2 and FMA (checked once, cached by the standard library) and
    /// [`super::allow_simd`] has not turned the copy off.
    #[inline]
    pub(super) fn avx2() -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            super::SIMD_ALLOWED.load(core::sync::atomic::Ordering::Relaxed)
                && std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            false
        }
    }

    /// [`super::LanePass::run`] compiled for AVX2 (its whole body is inlined here).
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA ([`avx2`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn run_avx2<V, A, B, I, P, F>(
        pass: &super::LanePass<'_, '_, V, A, I, P, F>,
        block: &mut super::LaneBlock,
        first: usize,
        out: &mut [B],
    ) where
        V: super::Vector,
        I: Fn(usize) -> A,
        P: super::LanePair<A>,
        F: Fn(A) -> B,
    {
        pass.run(block, first, out);
    }
}

/// For each target `i in 0..out.len()`, folds `pair(i, neighbour, &mut out[i])` over the
/// neighbours within `K::SUPPORT · h_ij` (and within the grid radius), starting from `init(i)`.
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[inline]
pub fn gather<V, A, I, P>(nb: &Neighbourhood<'_, V>, support: f64, out: &mut [A], init: I, pair: P)
where
    V: Vector,
    A: Send,
    I: Fn(usize) -> A + Sync,
    P: Fn(usize, Neighbour<V>, &mut A) + Sync,
{
    let grid = nb.grid;
    let (xs, js) = (grid.sorted_x(), grid.cell_order());
    let r2grid = grid.radius() * grid.radius();
    // The block lives across targets (one per serial run or rayon job), so its 64 slots
    // are not zeroed for every particle.
    let body = |block: &mut Block<V>, (i, slot): (usize, &mut A)| {
        let mut acc = init(i);
        let xi = nb.x[i];
        let hi = nb.h[i];
        block.n = 0;
        let flush = |block: &mut Block<V>, acc: &mut A| {
            for k in 0..block.n {
                let j = block.j[k] as usize;
                let r2 = block.r2[k];
                let h = 0.5 * (hi + nb.h[j]);
                let rmax = support * h;
                if r2 <= rmax * rmax {
                    pair(i, Neighbour { j, x_ij: block.x_ij[k], r2, h }, acc);
                }
            }
            block.n = 0;
        };
        grid.for_each_range(xi, |mut s, e, shift| {
            while s < e {
                let take = (e - s).min(BLOCK - block.n);
                block.fill(xi, &xs[s..s + take], &js[s..s + take], shift, r2grid);
                s += take;
                if block.n == BLOCK {
                    flush(block, &mut acc);
                }
            }
        });
        flush(block, &mut acc);
        *slot = acc;
    };
    if out.len() < PARALLEL_THRESHOLD {
        let mut block = Block::new();
        out.iter_mut().enumerate().for_each(|item| body(&mut block, item));
    } else {
        out.par_iter_mut().enumerate().with_min_len(64).for_each_init(Block::new, body);
    }
}
