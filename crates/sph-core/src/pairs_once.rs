//! Each pair of fluid particles once: the two-sided form of the solver's pair pass.
//!
//! The lane pass of [`crate::gather`] visits every pair twice, once from each side. When the
//! scene's terms have two-sided forms ([`crate::terms::PairTerm::TWO_SIDED`]) and the
//! kernel's gradient is antisymmetric ([`crate::kernel::PairKernel::ANTISYMMETRIC`]), this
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

use crate::gather::{LANE_BLOCK, LANE_SLOTS, LaneBlock, LanePair, MAX_RUNS, NeighbourLanes, Neighbourhood};
use crate::neighbour::{CellGrid, RUN_PADDING, SUBDIVISION};
use crate::terms::Rate;
use crate::terms::lanes::{LANES, RateLanes};
use crate::terms::simd::{F64x4, Portable};
use crate::vector::Vector;
use rayon::prelude::*;

/// What [`pairs_once`] does with [`LANES`] neighbours of target `i`: the one-sided
/// [`LanePair::pair`] for ghost neighbours, and [`LanePairBoth::both`] for later fluid ones.
///
/// Explained in [docs: benchmarks.md, Each fluid pair once](sph-docs:benchmarks.html#each-fluid-pair-once).
pub trait LanePairBoth: LanePair<RateLanes> {
    /// Adds the lanes' contributions to target `i` to `acc_i` and each lane's contribution
    /// to its neighbour `j_l` to lane `l` of `acc_j` (every valid lane is a fluid particle
    /// after `i` in the cell order).
    fn both<S: F64x4>(&self, i: usize, n: &NeighbourLanes<S>, acc_i: &mut RateLanes, acc_j: &mut RateLanes);
}

/// Caller-owned scratch space of [`pairs_once`]: the sums by position in the cell order and
/// the slab bounds, kept between calls so that a warm pass allocates nothing.
///
/// Explained in [docs: benchmarks.md, Each fluid pair once](sph-docs:benchmarks.html#each-fluid-pair-once).
#[derive(Clone, Debug, Default)]
pub struct PairsOnceScratch<V> {
    sums: Vec<Rate<V>>,
    slabs: Vec<usize>,
    /// Ghosts before each position of the cell order (a prefix count, `n + 1` entries).
    ghosts_before: Vec<u32>,
}

impl<V: Vector> PairsOnceScratch<V> {
    /// Readies the scratch for a pass over `grid` with `n_fluid` targets: the ghost prefix
    /// count, the sums cleared, the slab bounds. Generic over the dimension alone, so every
    /// scene of a build shares one copy.
    fn prepare(&mut self, grid: &CellGrid<V>, n_fluid: usize) {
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
            sums.par_chunks_mut(CLEAR_CHUNK).for_each(|c| c.fill(Rate::default()));
        } else {
            sums.clear();
            sums.resize(n, Rate::default());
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
/// one-sided from both particles ([`wraps_slowest`]). Panics when the grid, `h` and the
/// targets do not cover the same particles (as [`crate::gather::gather_lanes`]).
///
/// Explained in [docs: benchmarks.md, Each fluid pair once](sph-docs:benchmarks.html#each-fluid-pair-once).
pub fn pairs_once<V, P, F>(
    nb: &Neighbourhood<'_, V>,
    support: f64,
    scratch: &mut PairsOnceScratch<V>,
    pair: &P,
    out: &mut [Rate<V>],
    finish: F,
) where
    V: Vector,
    P: LanePairBoth,
    F: Fn(Rate<V>) -> Rate<V> + Sync,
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
    let avx2 = crate::gather::simd::avx2();
    let avx512 = crate::gather::simd::avx512();
    let pass = OncePass {
        nb,
        support,
        n_fluid,
        ghosts_before,
        pair,
        packed_fill: avx2 && padded && n < i32::MAX as usize,
        slabs,
    };
    let threads = if n < PARALLEL_MIN { 1 } else { rayon::current_num_threads() };
    let run = |blocks: &mut OnceBlocks, phase: usize, buf: &mut [Rate<V>], base: usize, w: core::ops::Range<usize>| {
        if avx512 {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `simd::avx512()` checked at run time that the CPU has every feature
            // the copy is compiled for.
            unsafe {
                avx2_copy::run_avx512(&pass, blocks, phase, w, buf, base)
            };
        } else if avx2 {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `simd::avx2()` checked at run time that the CPU has AVX2 and FMA.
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
            let job = |buf: &mut [Rate<V>], base: usize, w: core::ops::Range<usize>| {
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

/// The two blocks of one target: its later fluid neighbours (with their positions in the
/// cell order, where their second sides go) and its ghost neighbours.
struct OnceBlocks {
    fluid: LaneBlock,
    q: [u32; LANE_SLOTS],
    ghost: LaneBlock,
    segments: Segments,
}

/// Most segments of one target: each run cut at most once, at the target.
const MAX_SEGMENTS: usize = 2 * MAX_RUNS;

/// A segment with ghosts behind the target (its fluid is skipped).
const BEHIND: u8 = 0;
/// A segment after the target with no ghost (no kinds to test).
const AHEAD_FLUID: u8 = 1;
/// A segment after the target with ghosts.
const AHEAD_MIXED: u8 = 2;
/// A run that wraps the periodic slowest axis: all of it one-sided (see [`wraps_slowest`]).
const WRAPPED: u8 = 3;

/// Whether run `r` of `runs` is an image across the slowest axis of the cell order, which
/// is periodic: such a neighbour may lie in a slab far from the target's (the other end of
/// the axis), where the slab scheme lets no job write. Both particles of such a pair see
/// each other through the opposite images, so each takes its own side one-sided, as with a
/// ghost, and no sum is written outside the target's window.
#[inline(always)]
fn wraps_slowest(runs: &crate::gather::Runs, slowest: usize, r: usize) -> bool {
    runs.shift[slowest][r & (MAX_RUNS - 1)] != 0.0
}

/// The target's runs cut at its position in the cell order, each part kept only if it can
/// hold something the target needs: the fill's work list.
struct Segments {
    start: [u32; MAX_SEGMENTS],
    end: [u32; MAX_SEGMENTS],
    /// The run (for its image shift).
    run: [u8; MAX_SEGMENTS],
    kind: [u8; MAX_SEGMENTS],
    n: usize,
}

impl OnceBlocks {
    fn new() -> Self {
        Self {
            fluid: LaneBlock::new(),
            q: [0; LANE_SLOTS],
            ghost: LaneBlock::new(),
            segments: Segments {
                start: [0; MAX_SEGMENTS],
                end: [0; MAX_SEGMENTS],
                run: [0; MAX_SEGMENTS],
                kind: [0; MAX_SEGMENTS],
                n: 0,
            },
        }
    }

    /// Cuts the runs of the fluid block (`collect_runs`) at the target's position `pos`:
    /// the part up to it only when it holds a ghost (`ghosts_before`, the prefix count),
    /// the part after it always, marked by whether it holds one; a run across the periodic
    /// slowest axis (index `slowest`) whole, one-sided ([`wraps_slowest`]).
    #[inline(always)]
    fn cut_runs(&mut self, pos: usize, ghosts_before: &[u32], slowest: usize) {
        let runs = &self.fluid.runs;
        let seg = &mut self.segments;
        let ghosts = |a: usize, b: usize| ghosts_before.get(b).zip(ghosts_before.get(a)).is_some_and(|(b, a)| b > a);
        let mut k = 0;
        for r in 0..runs.n.min(MAX_RUNS) {
            let (s, e) = (runs.start[r] as usize, runs.end[r] as usize);
            let cut = (pos + 1).clamp(s, e);
            let mut push = |a: usize, b: usize, kind: u8| {
                // At most two parts per run, MAX_SEGMENTS in all; the mask drops the checks.
                let at = k & (MAX_SEGMENTS - 1);
                (seg.start[at], seg.end[at], seg.run[at], seg.kind[at]) = (a as u32, b as u32, r as u8, kind);
                k += 1;
            };
            if wraps_slowest(runs, slowest, r) {
                push(s, e, WRAPPED);
                continue;
            }
            if ghosts(s, cut) {
                push(s, cut, BEHIND);
            }
            if e > cut {
                push(cut, e, if ghosts(cut, e) { AHEAD_MIXED } else { AHEAD_FLUID });
            }
        }
        seg.n = k;
    }

    /// As [`LaneBlock::carry_over`] for the fluid block, positions included.
    #[inline(always)]
    fn carry_over_fluid(&mut self, n: usize) {
        for k in 0..(n - LANE_BLOCK).min(LANES) {
            self.q[k] = self.q[LANE_BLOCK + k];
        }
        self.fluid.carry_over(n);
    }

    /// The scalar fill: appends the candidates `xs` (indices `js`, cell-order positions from
    /// `q0`, image shift `shift`) within `r2max` of `xi`: later fluid particles to the fluid
    /// block, ghosts to the ghost block, and every candidate to the ghost block when
    /// `one_sided` (a run across the periodic slowest axis); neither may overflow (the
    /// caller's bound).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn fill<V: Vector>(
        &mut self,
        xi: V,
        xs: &[V],
        js: &[u32],
        q0: usize,
        shift: V,
        r2max: f64,
        target: (usize, usize),
        one_sided: bool,
    ) {
        let (pos, n_fluid) = target;
        let (mut nf, mut ng) = (self.fluid.n, self.ghost.n);
        for (k, (xj, &j)) in xs.iter().zip(js).enumerate() {
            let q = q0 + k;
            let d = xi - (*xj + shift);
            let r2 = d.norm2();
            let inside = r2 <= r2max;
            let fluid = (j as usize) < n_fluid;
            // nf, ng < LANE_BLOCK here (the caller's bound); the masks only drop bounds checks.
            let (sf, sg) = (nf & (LANE_BLOCK - 1), ng & (LANE_BLOCK - 1));
            self.fluid.j[sf] = j;
            self.ghost.j[sg] = j;
            self.q[sf] = q as u32;
            for a in 0..V::DIM {
                self.fluid.x[a][sf] = d.get(a);
                self.ghost.x[a][sg] = d.get(a);
            }
            self.fluid.r2[sf] = r2;
            self.ghost.r2[sg] = r2;
            nf += usize::from(inside & fluid & (q > pos) & !one_sided);
            ng += usize::from(inside & (!fluid | one_sided));
        }
        (self.fluid.n, self.ghost.n) = (nf, ng);
    }
}

/// Everything one job of [`pairs_once`] needs.
struct OncePass<'a, 'n, V: Vector, P> {
    nb: &'a Neighbourhood<'n, V>,
    support: f64,
    n_fluid: usize,
    ghosts_before: &'a [u32],
    pair: &'a P,
    /// The AVX2 copy runs and the grid's padded copies cover the packed fill.
    packed_fill: bool,
    /// Slab bounds in the cell order (`slabs[k]..slabs[k + 1]` is slab k).
    slabs: &'a [usize],
}

impl<V: Vector, P: LanePairBoth> OncePass<'_, '_, V, P> {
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
        buf: &mut [Rate<V>],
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
    fn target<S: F64x4>(&self, b: &mut OnceBlocks, pos: usize, i: usize, buf: &mut [Rate<V>], base: usize) {
        // (`packed_fill` is false off x86-64: `simd::avx2()` is. The baseline copy has only
        // the scalar path.)
        if !(S::PACKED && self.packed_fill) {
            self.scalar_target(b, pos, i, buf, base);
            return;
        }
        let nb = self.nb;
        let grid = nb.grid;
        let r2grid = grid.radius() * grid.radius();
        let (xi, hi) = (nb.x[i], nb.h[i]);
        let mut acc = RateLanes::default();
        b.fluid.n = 0;
        b.ghost.n = 0;
        #[cfg(target_arch = "x86_64")]
        {
            // The rows before the target's own hold nothing it needs unless they hold ghosts.
            b.fluid.runs.collect(grid, xi, Some(self.ghosts_before));
            b.cut_runs(pos, self.ghosts_before, V::DIM - 1);
            let mut at = (0, b.segments.start[0] as usize);
            loop {
                // SAFETY: `packed_fill` implies `simd::avx2()` (AVX2, FMA and POPCNT), the
                // padded copies the fill reads, and fewer than 2³¹ particles.
                at = unsafe { avx2_copy::fill_avx2(b, xi, grid, at, r2grid, self.n_fluid) };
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
            add_rate(own, &acc.sum::<V>());
        }
    }

    /// Target `i` at position `pos` with the scalar fill (every row) and the baseline lanes:
    /// the baseline copy's path, and the AVX2 copy's where the packed fill cannot run. Out of
    /// line, so that each pass has one copy of it, and the same bits as the packed fill
    /// (same candidates in the same order, same IEEE operations).
    #[inline(never)]
    fn scalar_target(&self, b: &mut OnceBlocks, pos: usize, i: usize, buf: &mut [Rate<V>], base: usize) {
        let grid = self.nb.grid;
        let r2grid = grid.radius() * grid.radius();
        let (xi, hi) = (self.nb.x[i], self.nb.h[i]);
        let mut acc = RateLanes::default();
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
            add_rate(own, &acc.sum::<V>());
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
        acc: &mut RateLanes,
        buf: &mut [Rate<V>],
        base: usize,
    ) {
        let mut k = 0;
        while k < b.fluid.n {
            let n = b.fluid.lanes::<V, S>(k, i, (hi, self.nb.h, self.pair.uniform_h()), self.support);
            let mut acc_j = RateLanes::default();
            self.pair.both::<S>(i, &n, acc, &mut acc_j);
            let bits = n.mask.to_bits();
            let k0 = k & (LANE_BLOCK - LANES);
            for l in 0..LANES {
                // Every valid lane is a later particle of this window (the slab argument of
                // the module docs), so the lookup always succeeds.
                if bits[l] != 0
                    && let Some(s) = buf.get_mut((b.q[k0 + l] as usize).wrapping_sub(base))
                {
                    s.drho += acc_j.drho[l];
                    for a in 0..V::DIM {
                        s.dv.set(a, s.dv.get(a) + acc_j.dv[a][l]);
                    }
                    s.du += acc_j.du[l];
                }
            }
            k += LANES;
        }
        b.fluid.n = 0;
    }

    /// The ghost block's pairs, one-sided (as the gather pass's flush).
    #[inline(always)]
    fn flush_ghost<S: F64x4>(&self, block: &mut LaneBlock, i: usize, hi: f64, acc: &mut RateLanes) {
        let mut k = 0;
        while k < block.n {
            let n = block.lanes::<V, S>(k, i, (hi, self.nb.h, self.pair.uniform_h()), self.support);
            self.pair.pair::<S>(i, &n, acc);
            k += LANES;
        }
        block.n = 0;
    }
}

/// `r += d`, component by component.
#[inline(always)]
fn add_rate<V: Vector>(r: &mut Rate<V>, d: &Rate<V>) {
    r.drho += d.drho;
    r.dv += d.dv;
    r.du += d.du;
}

/// The AVX2 copy of the pass and its packed fill.
#[cfg(target_arch = "x86_64")]
mod avx2_copy {
    use super::{CellGrid, LANE_BLOCK, LanePairBoth, OnceBlocks, OncePass, Rate, Vector};
    use crate::gather::simd::{PACK32, PACK64};
    use crate::terms::lanes::LANES;

    /// A copy of [`OncePass::run`] (its whole body inlined) compiled with the target
    /// features `$features`; both copies run the AVX2 vector type, so the same bits.
    macro_rules! run_copy {
        ($(#[$doc:meta])* $name:ident, $features:literal) => {
            $(#[$doc])*
            #[target_feature(enable = $features)]
            pub(super) unsafe fn $name<V: Vector, P: LanePairBoth>(
                pass: &OncePass<'_, '_, V, P>,
                blocks: &mut OnceBlocks,
                phase: usize,
                w: core::ops::Range<usize>,
                buf: &mut [Rate<V>],
                base: usize,
            ) {
                pass.run::<crate::terms::simd::Avx2>(blocks, phase, w, buf, base);
            }
        };
    }

    run_copy!(
        /// [`OncePass::run`] compiled for AVX2.
        ///
        /// # Safety
        /// The CPU must support AVX2 and FMA (`gather::simd::avx2`).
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
        /// The CPU must support what `gather::simd::avx512` checks.
        run_avx512,
        "avx2,fma,popcnt,bmi1,bmi2,lzcnt,avx512f,avx512vl,avx512dq,avx512bw"
    );

    /// The packed fill of [`OnceBlocks`]: as `gather::simd::fill_runs_avx2` (the same
    /// distance test, four candidates at a time, left-packed in stream order), over the
    /// target's segments (`OnceBlocks::cut_runs`, from segment `at.0` at entry `at.1`): the
    /// fluid of the segments after the target to the fluid block with their positions, the
    /// ghosts (`j ≥ n_fluid`) of those that hold any to the ghost block. Returns where it
    /// stopped, when the segments end or either block holds at least [`LANE_BLOCK`].
    ///
    /// # Safety
    /// The CPU must support AVX2 and POPCNT, the grid's padded copies must hold
    /// `n + RUN_PADDING` entries, and `n < 2³¹` (checked once per pass).
    #[target_feature(enable = "avx2,fma,popcnt")]
    pub(super) unsafe fn fill_avx2<V: Vector>(
        b: &mut OnceBlocks,
        xi: V,
        grid: &CellGrid<V>,
        (mut g, mut s): (usize, usize),
        r2max: f64,
        n_fluid: usize,
    ) -> (usize, usize) {
        use core::arch::x86_64::*;
        const { assert!(LANES == 4 && crate::neighbour::RUN_PADDING >= 4) };
        let js = grid.cell_order_padded().as_ptr();
        let mut xs = [js.cast::<f64>(); 3];
        let mut xi_a = [_mm256_setzero_pd(); 3];
        for a in 0..V::DIM {
            xs[a] = grid.sorted_component(a).as_ptr();
            xi_a[a] = _mm256_set1_pd(xi.get(a));
        }
        let c = Consts { js, xs, xi: xi_a, r2max: _mm256_set1_pd(r2max), n_fluid: _mm_set1_epi32(n_fluid as i32) };
        let segments = b.segments.n.min(super::MAX_SEGMENTS);
        while g < segments {
            let (e, r, kind) = (b.segments.end[g] as usize, b.segments.run[g] as usize, b.segments.kind[g]);
            let mut sh = [_mm256_setzero_pd(); 3];
            for a in 0..V::DIM {
                sh[a] = _mm256_set1_pd(b.fluid.runs.shift[a][r & (super::MAX_RUNS - 1)]);
            }
            // SAFETY: the caller's contract, passed on.
            let done = unsafe {
                match kind {
                    super::BEHIND => segment::<V, false, true, false>(b, &c, &sh, &mut s, e),
                    super::AHEAD_FLUID => segment::<V, true, false, false>(b, &c, &sh, &mut s, e),
                    super::WRAPPED => segment::<V, false, true, true>(b, &c, &sh, &mut s, e),
                    _ => segment::<V, true, true, false>(b, &c, &sh, &mut s, e),
                }
            };
            if !done {
                return (g, s);
            }
            g += 1;
            if g < segments {
                s = b.segments.start[g] as usize;
            }
        }
        (g, s)
    }

    /// What every chunk of a fill reads.
    struct Consts {
        js: *const u32,
        xs: [*const f64; 3],
        xi: [core::arch::x86_64::__m256d; 3],
        r2max: core::arch::x86_64::__m256d,
        n_fluid: core::arch::x86_64::__m128i,
    }

    /// The chunks of one segment from entry `s` to `e`: the fluid to the fluid block when
    /// `FLUID`, the ghosts to the ghost block when `GHOSTS` (with both, each candidate's kind
    /// decides; with `FLUID` alone every candidate is fluid; with `GHOSTS` and `ALL` every
    /// candidate goes to the ghost block, one-sided). False when it stopped on a full block
    /// (`s` then says where).
    ///
    /// # Safety
    /// As [`fill_avx2`].
    #[target_feature(enable = "avx2,fma,popcnt")]
    #[inline]
    unsafe fn segment<V: Vector, const FLUID: bool, const GHOSTS: bool, const ALL: bool>(
        b: &mut OnceBlocks,
        c: &Consts,
        sh: &[core::arch::x86_64::__m256d; 3],
        s: &mut usize,
        e: usize,
    ) -> bool {
        use core::arch::x86_64::*;
        let lane = _mm256_set_epi64x(3, 2, 1, 0);
        let lane32 = _mm_set_epi32(3, 2, 1, 0);
        let (mut nf, mut ng) = (b.fluid.n, b.ghost.n);
        let mut at = *s;
        let mut done = true;
        while at < e {
            if nf >= LANE_BLOCK || ng >= LANE_BLOCK {
                done = false;
                break;
            }
            // SAFETY: at < e ≤ n, so the loads at at..at + 4 stay below n + RUN_PADDING (the
            // padded lengths); nf, ng < LANE_BLOCK, so the stores at nf..nf + 4 and
            // ng..ng + 4 stay within LANE_SLOTS.
            unsafe {
                let mut d = [_mm256_setzero_pd(); 3];
                for a in 0..V::DIM {
                    let x = _mm256_loadu_pd(c.xs[a].add(at));
                    d[a] = _mm256_sub_pd(c.xi[a], _mm256_add_pd(x, sh[a]));
                }
                let mut r2 = _mm256_mul_pd(d[0], d[0]);
                for da in d.iter().take(V::DIM).skip(1) {
                    r2 = _mm256_add_pd(r2, _mm256_mul_pd(*da, *da));
                }
                let inside = _mm256_cmp_pd::<_CMP_LE_OQ>(r2, c.r2max);
                let in_run = _mm256_cmpgt_epi64(_mm256_set1_epi64x((e - at) as i64), lane);
                let live = _mm256_movemask_pd(_mm256_and_pd(inside, _mm256_castsi256_pd(in_run))) as usize & 15;
                let j = _mm_loadu_si128(c.js.add(at).cast());
                let fluid = if ALL {
                    0
                } else if GHOSTS {
                    _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(c.n_fluid, j))) as usize
                } else {
                    15
                };
                let jf = _mm_castsi128_ps(j);
                let v2 = _mm256_castpd_ps(r2);
                if FLUID {
                    let m = live & fluid;
                    let p = _mm256_loadu_si256(PACK64[m].as_ptr().cast());
                    for a in 0..V::DIM {
                        let v = _mm256_permutevar8x32_ps(_mm256_castpd_ps(d[a]), p);
                        _mm256_storeu_pd(b.fluid.x[a].as_mut_ptr().add(nf), _mm256_castps_pd(v));
                    }
                    let v = _mm256_permutevar8x32_ps(v2, p);
                    _mm256_storeu_pd(b.fluid.r2.as_mut_ptr().add(nf), _mm256_castps_pd(v));
                    let p32 = _mm_loadu_si128(PACK32[m].as_ptr().cast());
                    let q = _mm_castsi128_ps(_mm_add_epi32(_mm_set1_epi32(at as i32), lane32));
                    _mm_storeu_ps(b.fluid.j.as_mut_ptr().add(nf).cast(), _mm_permutevar_ps(jf, p32));
                    _mm_storeu_ps(b.q.as_mut_ptr().add(nf).cast(), _mm_permutevar_ps(q, p32));
                    nf += (m as u32).count_ones() as usize;
                }
                if GHOSTS {
                    let m = live & !fluid & 15;
                    let p = _mm256_loadu_si256(PACK64[m].as_ptr().cast());
                    for a in 0..V::DIM {
                        let v = _mm256_permutevar8x32_ps(_mm256_castpd_ps(d[a]), p);
                        _mm256_storeu_pd(b.ghost.x[a].as_mut_ptr().add(ng), _mm256_castps_pd(v));
                    }
                    let v = _mm256_permutevar8x32_ps(v2, p);
                    _mm256_storeu_pd(b.ghost.r2.as_mut_ptr().add(ng), _mm256_castps_pd(v));
                    let p32 = _mm_loadu_si128(PACK32[m].as_ptr().cast());
                    _mm_storeu_ps(b.ghost.j.as_mut_ptr().add(ng).cast(), _mm_permutevar_ps(jf, p32));
                    ng += (m as u32).count_ones() as usize;
                }
            }
            at += LANES;
        }
        (b.fluid.n, b.ghost.n) = (nf, ng);
        *s = at;
        done
    }
}
