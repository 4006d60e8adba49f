//! Each pair of fluid particles once: the two-sided form of the solver's pair pass.
//!
//! The lane pass of [`crate::gather`] visits every pair twice, once from each side. When the
//! scene's terms have two-sided forms ([`crate::terms::PairTerm::TWO_SIDED`]) and the
//! kernel's gradient is antisymmetric ([`crate::kernel::PairKernel::ANTISYMMETRIC`]), or the
//! terms take the neighbour's side from its own gradient
//! ([`crate::terms::PairTerm::BOTH_READS_GRAD_J`]: the ring kernel's, where a target's pair
//! with itself is taken one-sided too, [`LanePairBoth::SELF_PAIR`]), this
//! pass visits each pair of fluid particles once, from the one that comes first in the cell
//! order, and adds the other side's contribution to the later one; ghost neighbours (never
//! targets) are visited one-sided, as before. The pair arithmetic is shared, so a fluid
//! pair costs one chunk lane and a scatter of its second side instead of two lanes.
//!
//! No atomics and no locks, and the same bits on any thread count: the cell order is cut
//! into slabs of [`SUBDIVISION`] cell layers along its slowest axis. A target's later
//! neighbours lie in its own slab or the next (the stencil reaches [`SUBDIVISION`] layers),
//! so slab `k` writes only to slabs `k` and `k + 1`, and the slabs `k` and `k + 2` never
//! touch the same particle. The pass runs the even slabs in parallel, then the odd ones, each
//! slab's targets in cell order: every particle gets its contributions in an order fixed by
//! the cell order alone. On one thread the slabs run in one sweep, 0, 2, 1, 4, 3, …, which
//! adds every sum in that same order and reads each slab's data again while it is in cache.
//! The sums live by position in the cell order (caller-owned [`PairsOnceScratch`]), so each
//! slab pair is a plain sub-slice; a last parallel pass reads them back in particle order.
//!
//! Periodic axes: every pair has one image within the support (a periodic box is at least
//! three supports long), seen from each side through opposite shifts. Images across an axis
//! other than the slowest stay within the target's rows of slabs, so the argument above holds
//! for them. Images across the slowest axis join the first and last slabs, so both particles
//! of such a pair take their own side one-sided, as from a ghost. Docs page `benchmarks.md`,
//! "Each fluid pair once".

use crate::cpu::Simd;
use crate::fill::once::{OnceBlocks, wraps_slowest};
use crate::fill::{LANE_BLOCK, LaneBlock, NeighbourLanes, VALID_LANES};
use crate::gather::{LanePair, Neighbourhood};
use crate::lanes::{F64x4, LANES, Portable};
use crate::neighbour::{CellGrid, RUN_PADDING, SUBDIVISION};
use crate::vector::Vector;
use rayon::prelude::*;

/// The lane sums of one target in the once-pass, and the per-particle total they add to:
/// lane `l` of a chunk sums into partial sum `l`, combined in a fixed order at the end.
///
/// Explained in [docs: benchmarks.md, Each fluid pair once](sph-docs:benchmarks.html#each-fluid-pair-once).
pub trait LaneSums: Default {
    /// A particle's total (the sum kept by position in the cell order).
    type Total: Copy + Default + Send + Sync;
    /// `r += ` the lanes' total, the partial sums added in a fixed order.
    fn add_to(&self, r: &mut Self::Total);
    /// `r += ` lane `l` alone (a neighbour's second side).
    fn add_lane_to(&self, l: usize, r: &mut Self::Total);
}

/// What [`pairs_once`] does with [`LANES`] neighbours of target `i`: the one-sided
/// [`LanePair::pair`] for ghost neighbours, and [`LanePairBoth::both`] for later fluid ones.
///
/// Explained in [docs: benchmarks.md, Each fluid pair once](sph-docs:benchmarks.html#each-fluid-pair-once).
pub trait LanePairBoth<A: LaneSums>: LanePair<A> {
    /// Adds the lanes' contributions to target `i` to `acc_i` and each lane's contribution
    /// to its neighbour `j_l` to lane `l` of `acc_j` (every valid lane is a fluid particle
    /// after `i` in the cell order).
    fn both<S: F64x4>(&self, i: usize, n: &NeighbourLanes<S>, acc_i: &mut A, acc_j: &mut A);
    /// Two consecutive chunks at once, when [`LanePair::CHUNKS`] is 2: chunk `c`'s
    /// neighbours' sides into `acc_j[c]`. The default takes them one after the other.
    #[inline(always)]
    fn both_two<S: F64x4>(&self, i: usize, n: &[NeighbourLanes<S>; 2], acc_i: &mut A, acc_j: &mut [A; 2]) {
        let [j0, j1] = acc_j;
        self.both::<S>(i, &n[0], acc_i, j0);
        self.both::<S>(i, &n[1], acc_i, j1);
    }
    /// True when a target's pair with itself adds something (a kernel whose gradient does
    /// not vanish at `x_ij = 0`: the ring kernel's self-ring has `∂Wc/∂r_i ≠ 0`). The pass
    /// then takes it one-sided, first, for every target; a radial kernel's is zero and is
    /// left out, as the fill leaves out every pair not after the target.
    const SELF_PAIR: bool = false;
}

/// Caller-owned scratch space of [`pairs_once`]: the sums by position in the cell order and
/// the slab bounds, kept between calls so that a warm pass allocates nothing.
///
/// Explained in [docs: benchmarks.md, Each fluid pair once](sph-docs:benchmarks.html#each-fluid-pair-once).
#[derive(Clone, Debug, Default)]
pub struct PairsOnceScratch<R> {
    sums: Vec<R>,
    slabs: Vec<usize>,
    /// Ghosts before each position of the cell order (a prefix count, `n + 1` entries).
    ghosts_before: Vec<u32>,
}

impl<R: Copy + Default + Send + Sync> PairsOnceScratch<R> {
    /// Readies the scratch for a pass over `grid` with `n_fluid` targets: the ghost prefix
    /// count, the sums cleared, the slab bounds. Generic over the dimension alone, so every
    /// scene of a build shares one copy.
    fn prepare<V: Vector>(&mut self, grid: &CellGrid<V>, n_fluid: usize) {
        let Self { sums, slabs, ghosts_before } = self;
        let n = grid.cell_order().len();
        // Which runs hold ghosts: the packed fill skips the fluid behind a target when no ghost
        // is among it, and tests no kinds ahead of it when none is there.
        ghosts_before.clear();
        ghosts_before.push(0);
        let mut count = 0u32;
        ghosts_before.extend(grid.cell_order().iter().map(|&j| {
            count += u32::from(j as usize >= n_fluid);
            count
        }));
        if sums.len() == n {
            sums.par_chunks_mut(CLEAR_CHUNK).for_each(|c| c.fill(R::default()));
        } else {
            sums.clear();
            sums.resize(n, R::default());
        }
        slabs.clear();
        let layers = grid.layers();
        slabs.extend((0..layers).step_by(SLAB_LAYERS).map(|l| grid.layer_start(l)));
        slabs.push(n);
    }
}

/// Cell layers per slab: the stencil's reach along the slowest axis.
const SLAB_LAYERS: usize = SUBDIVISION;

/// Below this many indexed particles the pass runs serially.
const PARALLEL_MIN: usize = 512;

/// Sums cleared per rayon job.
const CLEAR_CHUNK: usize = 8192;

/// For each fluid target `i in 0..out.len()` (the fluid particles come first), sums the pair
/// contributions of all its neighbours within `support · h_ij`: the ghosts' through
/// [`LanePair::pair`], and those of each pair of fluid particles once, through
/// [`LanePairBoth::both`], from the pair's particle that comes first in the cell order; then
/// `out[i] = finish(sum)`; a pair that is an image across a periodic slowest axis is taken
/// one-sided from both particles (`fill::once::wraps_slowest`). Panics when the grid, `h` and the
/// targets do not cover the same particles (as [`crate::gather::gather_lanes`]).
///
/// Explained in [docs: benchmarks.md, Each fluid pair once](sph-docs:benchmarks.html#each-fluid-pair-once).
pub fn pairs_once<V, A, P, F>(
    nb: &Neighbourhood<'_, V>,
    (support, simd): (f64, Simd),
    scratch: &mut PairsOnceScratch<A::Total>,
    pair: &P,
    out: &mut [A::Total],
    finish: F,
) where
    V: Vector,
    A: LaneSums,
    P: LanePairBoth<A>,
    F: Fn(A::Total) -> A::Total + Sync,
{
    let grid = nb.grid;
    let n = grid.cell_order().len();
    if nb.h.len() < n || nb.x.len() < n || out.len() > n || grid.positions().len() != n {
        panic!("pairs_once: the cell list, h and the targets must cover the same particles");
    }
    let n_fluid = out.len();
    scratch.prepare(grid, n_fluid);
    let PairsOnceScratch { sums, slabs, ghosts_before } = scratch;
    let ns = slabs.len() - 1;

    let padded = grid.cell_order_padded().len() == n + RUN_PADDING
        && (0..V::DIM).all(|a| grid.sorted_component(a).len() == n + RUN_PADDING);
    let (avx2, avx512) = (simd.avx2(), simd.avx512());
    let pass = OncePass {
        nb,
        support,
        n_fluid,
        ghosts_before,
        pair,
        packed_fill: avx2 && padded && n < i32::MAX as usize,
        slabs,
        _sums: core::marker::PhantomData,
    };
    let threads = if n < PARALLEL_MIN { 1 } else { rayon::current_num_threads() };
    let run = |blocks: &mut OnceBlocks, phase: usize, buf: &mut [A::Total], base: usize, w: core::ops::Range<usize>| {
        if avx512 {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Simd::avx512` checked at run time that the CPU has every feature
            // the copy is compiled for.
            unsafe {
                avx2_copy::run_avx512(&pass, blocks, phase, w, buf, base)
            };
        } else if avx2 {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Simd::avx2` checked at run time that the CPU has AVX2 and FMA.
            unsafe {
                avx2_copy::run_avx2(&pass, blocks, phase, w, buf, base)
            };
        } else {
            pass.run::<Portable>(blocks, phase, w, buf, base);
        }
    };
    // Windows of each phase: phase p's window w holds slabs p + 2w (its targets) and the next.
    let windows = [ns.div_ceil(2), ns.saturating_sub(1).div_ceil(2)];
    if threads <= 1 {
        // One sweep, slabs in the order 0, 2, 1, 4, 3, 6, 5, …: each odd slab right after
        // the even slab ahead of it. Every particle gets its sums in the order of the two
        // phases below (an even slab's from its own targets, then from the odd slab
        // behind it; an odd slab's from the even slab behind it, then its own), so the
        // bits are the same, but the data a slab's second visit reads is a slab old, not a
        // whole sweep (docs page `benchmarks.md`, "Each fluid pair once").
        let mut blocks = OnceBlocks::new();
        for w in 0..=windows[0] {
            for (phase, w) in [(0, Some(w)), (1, w.checked_sub(1))] {
                if let Some(w) = w.filter(|&w| w < windows[phase]) {
                    let start = pass.window_start(phase, w);
                    run(&mut blocks, phase, &mut sums[start..], start, w..w + 1);
                }
            }
        }
    } else {
        for (phase, &count) in windows.iter().enumerate().filter(|(_, w)| **w > 0) {
            // Window w holds slabs phase + 2w and the next: the targets of the first and
            // the particles they write to. One window a job: the windows' work is uneven (a
            // free surface, the walls), and finer jobs balance better than the set-up of
            // each job's blocks costs (measured: 2D peer pairs on 2 threads 2.7 ms with four
            // jobs a thread, 2.3–2.45 ms with one window a job).
            let first = pass.window_start(phase, 0);
            let job = |buf: &mut [A::Total], base: usize, w: core::ops::Range<usize>| {
                run(&mut OnceBlocks::new(), phase, buf, base, w);
            };
            split_windows(&mut sums[first..], first, 0..count, 1, &|w| pass.window_start(phase, w), &job);
        }
    }
    let (sums, positions) = (&*sums, grid.positions());
    out.par_iter_mut().enumerate().with_min_len(CLEAR_CHUNK).for_each(|(i, o)| {
        *o = finish(sums[positions[i] as usize]);
    });
}

/// A job over a run of windows: `(sums from base, base, windows)`.
type WindowJob<'a, R> = dyn Fn(&mut [R], usize, core::ops::Range<usize>) + Sync + 'a;

/// Runs `job` over the windows `w` (a contiguous run of the cell order from `base`, which
/// `buf` holds), split in halves on rayon until at most `grain` windows remain.
fn split_windows<R: Send>(
    buf: &mut [R],
    base: usize,
    w: core::ops::Range<usize>,
    grain: usize,
    start: &(dyn Fn(usize) -> usize + Sync),
    job: &WindowJob<'_, R>,
) {
    if w.len() <= grain {
        job(buf, base, w);
        return;
    }
    let mid = w.start + w.len() / 2;
    let at = start(mid);
    let (a, b) = buf.split_at_mut(at - base);
    rayon::join(
        || split_windows(a, base, w.start..mid, grain, start, job),
        || split_windows(b, at, mid..w.end, grain, start, job),
    );
}

/// Everything one job of [`pairs_once`] needs.
struct OncePass<'a, 'n, V: Vector, A, P> {
    nb: &'a Neighbourhood<'n, V>,
    support: f64,
    n_fluid: usize,
    ghosts_before: &'a [u32],
    pair: &'a P,
    /// The AVX2 copy runs and the grid's padded copies cover the packed fill.
    packed_fill: bool,
    /// Slab bounds in the cell order (`slabs[k]..slabs[k + 1]` is slab k).
    slabs: &'a [usize],
    _sums: core::marker::PhantomData<fn() -> A>,
}

impl<V: Vector, A: LaneSums, P: LanePairBoth<A>> OncePass<'_, '_, V, A, P> {
    /// Where window `w` of phase `phase` (slabs `phase + 2w` and `phase + 2w + 1`) starts.
    #[inline]
    fn window_start(&self, phase: usize, w: usize) -> usize {
        let ns = self.slabs.len() - 1;
        self.slabs[(phase + 2 * w).min(ns)]
    }

    /// The targets of the windows `w` of `phase`; `buf` holds the sums from position `base`.
    #[inline(always)]
    fn run<S: F64x4>(
        &self,
        blocks: &mut OnceBlocks,
        phase: usize,
        w: core::ops::Range<usize>,
        buf: &mut [A::Total],
        base: usize,
    ) {
        let js = self.nb.grid.cell_order();
        for w in w {
            let k = phase + 2 * w;
            for pos in self.slabs[k]..self.slabs[k + 1] {
                let i = js[pos] as usize;
                if i < self.n_fluid {
                    self.target::<S>(blocks, pos, i, buf, base);
                }
            }
        }
    }

    /// One target at position `pos` of the cell order.
    #[inline(always)]
    fn target<S: F64x4>(&self, b: &mut OnceBlocks, pos: usize, i: usize, buf: &mut [A::Total], base: usize) {
        // (`packed_fill` is false off x86-64: `Simd::avx2` is. The baseline copy has only
        // the scalar path.)
        if !(S::PACKED && self.packed_fill) {
            self.scalar_target(b, pos, i, buf, base);
            return;
        }
        let nb = self.nb;
        let grid = nb.grid;
        let r2grid = grid.radius() * grid.radius();
        let (xi, hi) = (nb.x[i], nb.h[i]);
        let mut acc = A::default();
        self.self_pair::<S>(i, hi, &mut acc);
        b.fluid.n = 0;
        b.ghost.n = 0;
        #[cfg(target_arch = "x86_64")]
        {
            // The rows before the target's own hold nothing it needs unless they hold ghosts.
            b.fluid.runs.collect(grid, xi, Some(self.ghosts_before));
            b.cut_runs(pos, self.ghosts_before, V::DIM - 1);
            let mut at = (0, b.segments.start[0] as usize);
            loop {
                // SAFETY: `packed_fill` implies `Simd::avx2` (AVX2, FMA and POPCNT), the
                // padded copies the fill reads, and fewer than 2³¹ particles.
                at = unsafe { crate::fill::once::avx2::fill_avx2(b, xi, grid, at, r2grid, self.n_fluid) };
                let (nf, ng) = (b.fluid.n, b.ghost.n);
                if nf >= LANE_BLOCK {
                    b.fluid.n = LANE_BLOCK;
                    self.flush_fluid::<S>(b, i, hi, &mut acc, buf, base);
                    b.carry_over_fluid(nf);
                }
                if ng >= LANE_BLOCK {
                    b.ghost.n = LANE_BLOCK;
                    self.flush_ghost::<S>(&mut b.ghost, i, hi, &mut acc);
                    b.ghost.carry_over(ng);
                }
                if nf < LANE_BLOCK && ng < LANE_BLOCK {
                    break;
                }
            }
        }
        self.flush_fluid::<S>(b, i, hi, &mut acc, buf, base);
        self.flush_ghost::<S>(&mut b.ghost, i, hi, &mut acc);
        if let Some(own) = buf.get_mut(pos - base) {
            acc.add_to(own);
        }
    }

    /// Target `i` at position `pos` with the scalar fill (every row) and the baseline lanes:
    /// the baseline copy's path, and the AVX2 copy's where the packed fill cannot run. Out of
    /// line, so that each pass has one copy of it, and the same bits as the packed fill
    /// (same candidates in the same order, same IEEE operations).
    #[inline(never)]
    fn scalar_target(&self, b: &mut OnceBlocks, pos: usize, i: usize, buf: &mut [A::Total], base: usize) {
        let grid = self.nb.grid;
        let r2grid = grid.radius() * grid.radius();
        let (xi, hi) = (self.nb.x[i], self.nb.h[i]);
        let mut acc = A::default();
        self.self_pair::<Portable>(i, hi, &mut acc);
        b.fluid.n = 0;
        b.ghost.n = 0;
        let (xs, js) = (grid.sorted_x(), grid.cell_order());
        b.fluid.runs.collect_out_of_line(grid, xi);
        for r in 0..b.fluid.runs.len() {
            let (mut s, e, shift) = b.fluid.runs.get::<V>(r);
            let one_sided = wraps_slowest(&b.fluid.runs, V::DIM - 1, r);
            while s < e {
                let take = (e - s).min(LANE_BLOCK - b.fluid.n.max(b.ghost.n));
                b.fill(xi, &xs[s..s + take], &js[s..s + take], s, shift, r2grid, (pos, self.n_fluid), one_sided);
                s += take;
                if b.fluid.n == LANE_BLOCK {
                    self.flush_fluid::<Portable>(b, i, hi, &mut acc, buf, base);
                }
                if b.ghost.n == LANE_BLOCK {
                    self.flush_ghost::<Portable>(&mut b.ghost, i, hi, &mut acc);
                }
            }
        }
        self.flush_fluid::<Portable>(b, i, hi, &mut acc, buf, base);
        self.flush_ghost::<Portable>(&mut b.ghost, i, hi, &mut acc);
        if let Some(own) = buf.get_mut(pos - base) {
            acc.add_to(own);
        }
    }

    /// Target `i` with itself, one-sided, where that pair adds something
    /// ([`LanePairBoth::SELF_PAIR`]): `x_ij = 0` on one lane, `h` the target's.
    #[inline(always)]
    fn self_pair<S: F64x4>(&self, i: usize, hi: f64, acc: &mut A) {
        if P::SELF_PAIR {
            let zero = S::splat(0.0);
            let h = S::splat(self.pair.uniform_h().unwrap_or(hi));
            let mask = S::from_bits(VALID_LANES[1]);
            let n = NeighbourLanes { j: [i; LANES], mask, x_ij: [zero; 3], r2: zero, h };
            self.pair.pair::<S>(i, &n, acc);
        }
    }

    /// Both sides of the fluid block's pairs: target `i`'s into `acc`, the neighbours' into
    /// their sums.
    #[inline(always)]
    fn flush_fluid<S: F64x4>(
        &self,
        b: &mut OnceBlocks,
        i: usize,
        hi: f64,
        acc: &mut A,
        buf: &mut [A::Total],
        base: usize,
    ) {
        let mut k = 0;
        let at = (hi, self.nb.h, self.pair.uniform_h());
        while k < b.fluid.n {
            // A pass constant: `if const`, so a pass of one chunk a call compiles no
            // two-chunk arm (nor the f32 terms it would instantiate).
            if const { P::CHUNKS == 2 } {
                // k + LANES < LANE_BLOCK (a multiple of 2 LANES); past n its lanes are padding.
                let n = [
                    b.fluid.lanes::<V, S>(k, i, at, self.support),
                    b.fluid.lanes::<V, S>(k + LANES, i, at, self.support),
                ];
                let mut acc_j = [A::default(), A::default()];
                self.pair.both_two::<S>(i, &n, acc, &mut acc_j);
                scatter(&b.q, (k, &n[0]), &acc_j[0], buf, base);
                scatter(&b.q, (k + LANES, &n[1]), &acc_j[1], buf, base);
                k += 2 * LANES;
            } else {
                let n = b.fluid.lanes::<V, S>(k, i, at, self.support);
                let mut acc_j = A::default();
                self.pair.both::<S>(i, &n, acc, &mut acc_j);
                scatter(&b.q, (k, &n), &acc_j, buf, base);
                k += LANES;
            }
        }
        b.fluid.n = 0;
    }

    /// The ghost block's pairs, one-sided (as the gather pass's flush).
    #[inline(always)]
    fn flush_ghost<S: F64x4>(&self, block: &mut LaneBlock, i: usize, hi: f64, acc: &mut A) {
        let mut k = 0;
        let at = (hi, self.nb.h, self.pair.uniform_h());
        while k < block.n {
            // A pass constant: `if const`, so a pass of one chunk a call compiles no
            // two-chunk arm (nor the f32 terms it would instantiate).
            if const { P::CHUNKS == 2 } {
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

/// The neighbours' sides of the fluid chunk at `k` (`q`: the block's positions in the cell
/// order) into their sums, which `buf` holds from position `base`. A function, not a
/// closure, so that it is inlined into each copy of the pass with the copy's features.
#[inline(always)]
fn scatter<S: F64x4, A: LaneSums>(
    q: &[u32; crate::fill::LANE_SLOTS],
    (k, n): (usize, &NeighbourLanes<S>),
    acc_j: &A,
    buf: &mut [A::Total],
    base: usize,
) {
    let bits = n.mask.to_bits();
    let k0 = k & (LANE_BLOCK - LANES);
    for l in 0..LANES {
        // Every valid lane is a later particle of this window (the slab argument of the
        // module docs), so the lookup always succeeds.
        if bits[l] != 0
            && let Some(s) = buf.get_mut((q[k0 + l] as usize).wrapping_sub(base))
        {
            acc_j.add_lane_to(l, s);
        }
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2_copy {
    use super::{LanePairBoth, LaneSums, OnceBlocks, OncePass, Vector};

    /// A copy of [`OncePass::run`] (its whole body inlined) compiled with the target
    /// features `$features`; both copies run the AVX2 vector type, so the same bits.
    macro_rules! run_copy {
        ($(#[$doc:meta])* $name:ident, $features:literal) => {
            $(#[$doc])*
            #[target_feature(enable = $features)]
            pub(super) unsafe fn $name<V: Vector, A: LaneSums, P: LanePairBoth<A>>(
                pass: &OncePass<'_, '_, V, A, P>,
                blocks: &mut OnceBlocks,
                phase: usize,
                w: core::ops::Range<usize>,
                buf: &mut [A::Total],
                base: usize,
            ) {
                pass.run::<crate::lanes::Avx2>(blocks, phase, w, buf, base);
            }
        };
    }

    run_copy!(
        /// [`OncePass::run`] compiled for AVX2.
        ///
        /// # Safety
        /// The CPU must support AVX2 and FMA ([`crate::cpu::Simd::avx2`]).
        run_avx2,
        "avx2,fma"
    );

    run_copy!(
        /// [`OncePass::run`] compiled for AVX-512 (VL, DQ, BW) with BMI: the same 256-bit
        /// operations as [`run_avx2`], so the same bits, in the encoding that has 32 vector
        /// registers and mask registers. About 6% off the pair pass of the 2D peer
        /// (`benchmarks.md`). The packed fill stays the AVX2 one (no gain measured there).
        ///
        /// # Safety
        /// The CPU must support what [`crate::cpu::Simd::avx512`] checks.
        run_avx512,
        "avx2,fma,popcnt,bmi1,bmi2,lzcnt,avx512f,avx512vl,avx512dq,avx512bw"
    );
}
