//! The gather-style parallel passes every operator is built on.
//!
//! Each target particle `i` sums over its neighbours `j` and writes only its own output
//! slot: no writes to `j`, no atomics, no locks. The neighbour order is fixed by the cell
//! list, so the result is bitwise identical for any number of rayon threads. The candidate
//! blocks and fills these passes run on live in `crate::fill`; which copy of a lane pass
//! runs is the caller's [`Simd`] choice.

use crate::cpu::Simd;
pub use crate::fill::NeighbourLanes;
use crate::fill::{BLOCK, Block, LANE_BLOCK, LaneBlock};
use crate::lanes::{F64x4, LANES, Portable};
use crate::neighbour::CellGrid;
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

/// What [`gather_lanes`] does with [`LANES`] neighbours of target `i`: a trait rather than
/// a closure so that its `#[inline(always)]` body is compiled into both the baseline and
/// the AVX2 versions of the pass.
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
pub trait LanePair<A>: Sync {
    /// Adds the lanes' contributions to `acc`; `S` is the vector type of the copy of the
    /// pass that runs ([`crate::lanes`]).
    fn pair<S: F64x4>(&self, i: usize, n: &NeighbourLanes<S>, acc: &mut A);

    /// Chunks of [`LANES`] neighbours a call takes: 1 ([`LanePair::pair`]) or 2
    /// ([`LanePair::pair_two`], the eight f32 lanes of the single-precision pass). A pass
    /// constant, so the loop that walks the chunks is compiled for one of them.
    const CHUNKS: usize = 1;

    /// Two consecutive chunks at once (the second all padding past the end of the stream),
    /// when [`LanePair::CHUNKS`] is 2. The default takes them one after the other.
    #[inline(always)]
    fn pair_two<S: F64x4>(&self, i: usize, n: &[NeighbourLanes<S>; 2], acc: &mut A) {
        self.pair::<S>(i, &n[0], acc);
        self.pair::<S>(i, &n[1], acc);
    }

    /// `Some(h)` when every particle of the pass has smoothing length `h` (bit for bit):
    /// the pass then gives every lane `h_ij = h` without reading the neighbours' lengths,
    /// the same bits as reading them. The default, `None`, reads them.
    fn uniform_h(&self) -> Option<f64> {
        None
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
    simd: Simd,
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
    // The packed fill reads whole chunks of four: the grid's padded copies must cover it.
    let n = grid_len(nb);
    let grid = nb.grid;
    let padded = grid.cell_order_padded().len() == n + crate::neighbour::RUN_PADDING
        && (0..V::DIM).all(|a| grid.sorted_component(a).len() == n + crate::neighbour::RUN_PADDING);
    let avx2 = simd.avx2();
    let packed_fill = avx2 && padded;
    let pass =
        LanePass { nb, support, init: &init, pair, finish: &finish, packed_fill, _acc: core::marker::PhantomData };
    let job = |block: &mut LaneBlock, (k, chunk): (usize, &mut [B])| {
        if avx2 {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Simd::avx2` checked at run time that the CPU has AVX2 and FMA.
            unsafe {
                avx2_copy::run_avx2(&pass, block, k * LANE_JOB, chunk)
            };
        } else {
            pass.run::<Portable>(block, k * LANE_JOB, chunk);
        }
    };
    // One block (13 KiB, zeroed once) per serial run or rayon split, not per job: the block
    // keeps no state between targets that matters (each target starts at n = 0).
    if out.len() < PARALLEL_THRESHOLD {
        let mut block = LaneBlock::new();
        out.chunks_mut(LANE_JOB).enumerate().for_each(|item| job(&mut block, item));
    } else {
        out.par_chunks_mut(LANE_JOB).enumerate().for_each_init(LaneBlock::new, job);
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
    /// The AVX2 copy runs and the grid's padded copies cover the packed candidate fill.
    packed_fill: bool,
    _acc: core::marker::PhantomData<fn() -> A>,
}

impl<V, A, B, I, P, F> LanePass<'_, '_, V, A, I, P, F>
where
    V: Vector,
    I: Fn(usize) -> A,
    P: LanePair<A>,
    F: Fn(A) -> B,
{
    /// The targets `first..first + out.len()`, with the lanes as `S`.
    #[inline(always)]
    fn run<S: F64x4>(&self, block: &mut LaneBlock, first: usize, out: &mut [B]) {
        for (k, slot) in out.iter_mut().enumerate() {
            let i = first + k;
            let mut acc = (self.init)(i);
            // (`packed_fill` is false off x86-64: `Simd::avx2` is. The baseline copy has
            // only the scalar path.)
            #[cfg(target_arch = "x86_64")]
            if S::PACKED && self.packed_fill {
                let grid = self.nb.grid;
                let r2grid = grid.radius() * grid.radius();
                let (xi, hi) = (self.nb.x[i], self.nb.h[i]);
                block.n = 0;
                // The packed fill: the runs first (a tiny closure), then one call that fills
                // the block from all of them, four candidates per distance test, left-packed.
                // Same candidates, same values, same order as the scalar fill below.
                block.collect_runs(grid, xi);
                let mut at = (0, block.runs.start[0] as usize);
                loop {
                    // SAFETY: `packed_fill` implies `Simd::avx2` (the CPU has AVX2, FMA and
                    // POPCNT) and the padded copies the fill reads.
                    at = unsafe { crate::fill::avx2::fill_runs_avx2(block, xi, grid, at, r2grid) };
                    if block.n < LANE_BLOCK {
                        break;
                    }
                    // Full: the first LANE_BLOCK candidates (a multiple of LANES, so the chunks
                    // stay aligned to the stream), then the overrun to the front.
                    let n = block.n;
                    block.n = LANE_BLOCK;
                    self.flush::<S>(block, i, hi, &mut acc);
                    block.carry_over(n);
                }
                self.flush::<S>(block, i, hi, &mut acc);
                *slot = (self.finish)(acc);
                continue;
            }
            self.scalar_target(block, i, &mut acc);
            *slot = (self.finish)(acc);
        }
    }

    /// Target `i` with the scalar fill and the baseline lanes: the baseline copy's path, and
    /// the AVX2 copy's where the packed fill cannot run. Out of line, so that each pass has
    /// one copy of it (a call per target is noise next to its pairs), and the same bits as
    /// the packed fill (same candidates in the same order, same IEEE operations).
    #[inline(never)]
    fn scalar_target(&self, block: &mut LaneBlock, i: usize, acc: &mut A) {
        let nb = self.nb;
        let grid = nb.grid;
        let (xs, js) = (grid.sorted_x(), grid.cell_order());
        let r2grid = grid.radius() * grid.radius();
        let (xi, hi) = (nb.x[i], nb.h[i]);
        block.n = 0;
        block.runs.collect_out_of_line(grid, xi);
        for r in 0..block.runs.len() {
            let (mut s, e, shift) = block.runs.get::<V>(r);
            while s < e {
                let take = (e - s).min(LANE_BLOCK - block.n);
                block.fill(xi, &xs[s..s + take], &js[s..s + take], shift, r2grid);
                s += take;
                if block.n == LANE_BLOCK {
                    self.flush::<Portable>(block, i, hi, acc);
                }
            }
        }
        self.flush::<Portable>(block, i, hi, acc);
    }

    /// Runs the pair over the block's candidates, [`LANES`] at a time.
    #[inline(always)]
    fn flush<S: F64x4>(&self, block: &mut LaneBlock, i: usize, hi: f64, acc: &mut A) {
        let mut k = 0;
        let at = (hi, self.nb.h, self.pair.uniform_h());
        while k < block.n {
            // k is a multiple of LANES below LANE_BLOCK (a multiple of LANES); `lanes` masks
            // it so, which keeps that visible to the compiler (no bounds checks).
            // A pass constant: `if const`, so a pass of one chunk a call compiles no
            // two-chunk arm (nor the f32 terms it would instantiate).
            if const { P::CHUNKS == 2 } {
                // k + LANES < LANE_BLOCK (a multiple of 2 LANES); past n its lanes are padding.
                let n =
                    [block.lanes::<V, S>(k, i, at, self.support), block.lanes::<V, S>(k + LANES, i, at, self.support)];
                self.pair.pair_two::<S>(i, &n, acc);
                k += 2 * LANES;
            } else {
                let n = block.lanes::<V, S>(k, i, at, self.support);
                self.pair.pair::<S>(i, &n, acc);
                k += LANES;
            }
        }
        block.n = 0;
    }
}

/// The AVX2 copy of the lane pass.
#[cfg(target_arch = "x86_64")]
mod avx2_copy {
    use super::{LaneBlock, LanePair, LanePass, Vector};

    /// [`LanePass::run`] compiled for AVX2 (its whole body is inlined here).
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA ([`crate::cpu::Simd::avx2`]).
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn run_avx2<V, A, B, I, P, F>(
        pass: &LanePass<'_, '_, V, A, I, P, F>,
        block: &mut LaneBlock,
        first: usize,
        out: &mut [B],
    ) where
        V: Vector,
        I: Fn(usize) -> A,
        P: LanePair<A>,
        F: Fn(A) -> B,
    {
        pass.run::<crate::lanes::Avx2>(block, first, out);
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
        block.runs.collect_out_of_line(grid, xi);
        for r in 0..block.runs.len() {
            let (mut s, e, shift) = block.runs.get::<V>(r);
            while s < e {
                let take = (e - s).min(BLOCK - block.n);
                block.fill(xi, &xs[s..s + take], &js[s..s + take], shift, r2grid);
                s += take;
                if block.n == BLOCK {
                    flush(block, &mut acc);
                }
            }
        }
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
