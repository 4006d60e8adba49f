//! The gather-style parallel pass every operator is built on.
//!
//! Each target particle `i` sums over its neighbours `j` and writes only its own output
//! slot: no writes to `j`, no atomics, no locks. The neighbour order is fixed by the cell
//! list, so the result is bitwise identical for any number of rayon threads.

use crate::neighbour::CellGrid;
use crate::terms::lanes::LANES;
use crate::terms::simd::{F64x4, Portable};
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
    runs: Runs,
}

impl<V: Vector> Block<V> {
    #[inline(always)]
    fn new() -> Self {
        Self { j: [0; BLOCK], x_ij: [V::zero(); BLOCK], r2: [0.0; BLOCK], n: 0, runs: Runs::new() }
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
/// radial kernel gradient; other terms must mask with [`NeighbourLanes::mask`].
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[derive(Clone, Copy, Debug)]
pub struct NeighbourLanes<S: F64x4> {
    /// Neighbour indices.
    pub j: [usize; LANES],
    /// All ones on the valid lanes, zero on the padding lanes: a mask for
    /// [`F64x4::select`].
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

/// What [`gather_lanes`] does with [`LANES`] neighbours of target `i`: a trait rather than
/// a closure so that its `#[inline(always)]` body is compiled into both the baseline and
/// the AVX2 versions of the pass.
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
pub trait LanePair<A>: Sync {
    /// Adds the lanes' contributions to `acc`; `S` is the vector type of the copy of the
    /// pass that runs ([`crate::terms::simd`]).
    fn pair<S: F64x4>(&self, i: usize, n: &NeighbourLanes<S>, acc: &mut A);

    /// `Some(h)` when every particle of the pass has smoothing length `h` (bit for bit):
    /// the pass then gives every lane `h_ij = h` without reading the neighbours' lengths,
    /// the same bits as reading them. The default, `None`, reads them.
    fn uniform_h(&self) -> Option<f64> {
        None
    }
}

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
    // The packed fill reads whole chunks of four: the grid's padded copies must cover it.
    let n = grid_len(nb);
    let grid = nb.grid;
    let padded = grid.cell_order_padded().len() == n + crate::neighbour::RUN_PADDING
        && (0..V::DIM).all(|a| grid.sorted_component(a).len() == n + crate::neighbour::RUN_PADDING);
    let avx2 = simd::avx2();
    let packed_fill = avx2 && padded;
    let pass =
        LanePass { nb, support, init: &init, pair, finish: &finish, packed_fill, _acc: core::marker::PhantomData };
    let job = |block: &mut LaneBlock, (k, chunk): (usize, &mut [B])| {
        if avx2 {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `simd::avx2()` checked at run time that the CPU has AVX2 and FMA.
            unsafe {
                simd::run_avx2(&pass, block, k * LANE_JOB, chunk)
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
            // (`packed_fill` is false off x86-64: `simd::avx2()` is. The baseline copy has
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
                    // SAFETY: `packed_fill` implies `simd::avx2()` (the CPU has AVX2, FMA and
                    // POPCNT) and the padded copies the fill reads.
                    at = unsafe { simd::fill_runs_avx2(block, xi, grid, at, r2grid) };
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
        while k < block.n {
            // k is a multiple of LANES below LANE_BLOCK (a multiple of LANES); `lanes` masks
            // it so, which keeps that visible to the compiler (no bounds checks).
            let n = block.lanes::<V, S>(k, i, (hi, self.nb.h, self.pair.uniform_h()), self.support);
            self.pair.pair::<S>(i, &n, acc);
            k += LANES;
        }
        block.n = 0;
    }
}

/// Whether [`gather_lanes`] may use its AVX2 copy (read once per pass).
static SIMD_ALLOWED: core::sync::atomic::AtomicBool = core::sync::atomic::AtomicBool::new(true);

/// Allows (the default) or forbids the AVX2 copies of [`gather_lanes`] and
/// [`crate::pairs_once::pairs_once`] (and so their AVX-512 copy) for the whole process. All
/// copies give the same bits; this exists so that a test can check that they do.
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
pub fn allow_simd(allowed: bool) {
    SIMD_ALLOWED.store(allowed, core::sync::atomic::Ordering::Relaxed);
}

static AVX512_ALLOWED: core::sync::atomic::AtomicBool = core::sync::atomic::AtomicBool::new(true);

/// Allows (the default) or forbids the AVX-512 copy of [`crate::pairs_once::pairs_once`]
/// for the whole process (the AVX2 copy runs instead). All copies give the same bits; this
/// exists so that a test can check that they do.
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
pub fn allow_avx512(allowed: bool) {
    AVX512_ALLOWED.store(allowed, core::sync::atomic::Ordering::Relaxed);
}

/// Run-time selection of the AVX2 copy of the lane pass.
pub(crate) mod simd {
    /// True when the CPU has AVX2, FMA and POPCNT (checked once, cached by the standard
    /// library) and [`super::allow_simd`] has not turned the copy off.
    #[inline]
    pub(crate) fn avx2() -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            super::SIMD_ALLOWED.load(core::sync::atomic::Ordering::Relaxed)
                && std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
                && std::arch::is_x86_feature_detected!("popcnt")
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            false
        }
    }

    /// True when [`avx2`] holds and the CPU also has AVX-512 F, VL, DQ and BW with BMI1, BMI2
    /// and LZCNT (checked once, cached), and [`super::allow_avx512`] has not turned the copy
    /// off. The AVX-512 copy of a pass does the same 256-bit operations as the AVX2 one; what
    /// it gains is the encoding: 32 vector registers instead of 16 (fewer spills in the pair
    /// arithmetic), mask registers for the selects, and the BMI forms of the index
    /// arithmetic.
    #[inline]
    pub(crate) fn avx512() -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            avx2()
                && super::AVX512_ALLOWED.load(core::sync::atomic::Ordering::Relaxed)
                && std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512vl")
                && std::arch::is_x86_feature_detected!("avx512dq")
                && std::arch::is_x86_feature_detected!("avx512bw")
                && std::arch::is_x86_feature_detected!("bmi1")
                && std::arch::is_x86_feature_detected!("bmi2")
                && std::arch::is_x86_feature_detected!("lzcnt")
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            false
        }
    }

    /// For each mask of four lanes, the indices that left-pack the lanes set in it, for lanes
    /// of `N / 4` elements each: with `N = 8`, the 32-bit indices that move 64-bit lanes
    /// (`vpermps` on four doubles seen as eight floats); with `N = 4`, 32-bit lanes
    /// (`vpermilps`). The unused tail repeats element 0 (any in-range index will do: those
    /// slots are overwritten or masked).
    #[cfg(target_arch = "x86_64")]
    const fn left_pack<const N: usize>() -> [[i32; N]; 16] {
        let per = N / 4;
        let mut t = [[0i32; N]; 16];
        let mut m = 0;
        while m < 16 {
            let (mut k, mut l) = (0, 0);
            while l < 4 {
                if m & (1 << l) != 0 {
                    let mut q = 0;
                    while q < per {
                        t[m][per * k + q] = (per * l + q) as i32;
                        q += 1;
                    }
                    k += 1;
                }
                l += 1;
            }
            m += 1;
        }
        t
    }

    /// [`left_pack`] for the separations and `r²` (64-bit lanes).
    #[cfg(target_arch = "x86_64")]
    pub(crate) const PACK64: [[i32; 8]; 16] = left_pack::<8>();

    /// [`left_pack`] for the neighbour indices (32-bit lanes).
    #[cfg(target_arch = "x86_64")]
    pub(crate) const PACK32: [[i32; 4]; 16] = left_pack::<4>();

    /// The packed candidate fill of the lane pass: appends the candidates of the target's
    /// runs (`block.runs`, from run `at.0` at entry `at.1`) within `r2max` of `xi` to the
    /// block, four at a time, until the runs end or the block holds at least
    /// [`super::LANE_BLOCK`] candidates; returns where it stopped (run, entry). Each chunk is
    /// one distance test in packed arithmetic (the same IEEE operations, in the same order, as
    /// [`super::LaneBlock::fill`]: `xi − (x_j + shift)`, then `((dx² + dy²) + dz²)`), a 4-bit
    /// mask, and left-packing permutes from [`PACK64`]/[`PACK32`] that store the passing
    /// candidates at slot `n` in stream order. The block then holds exactly what the scalar
    /// fill would have put there.
    ///
    /// # Safety
    /// The CPU must support AVX2 and POPCNT ([`avx2`]), and the grid's padded copies must
    /// hold `n + RUN_PADDING` entries (checked once per pass in `gather_lanes`).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,popcnt")]
    pub(super) unsafe fn fill_runs_avx2<V: super::Vector>(
        block: &mut super::LaneBlock,
        xi: V,
        grid: &crate::neighbour::CellGrid<V>,
        (mut r, mut s): (usize, usize),
        r2max: f64,
    ) -> (usize, usize) {
        use core::arch::x86_64::*;
        const { assert!(super::LANES == 4 && crate::neighbour::RUN_PADDING >= 4) };
        let js = grid.cell_order_padded().as_ptr();
        let mut xs = [js.cast::<f64>(); 3];
        let mut xi_a = [_mm256_setzero_pd(); 3];
        for a in 0..V::DIM {
            xs[a] = grid.sorted_component(a).as_ptr();
            xi_a[a] = _mm256_set1_pd(xi.get(a));
        }
        let lane = _mm256_set_epi64x(3, 2, 1, 0);
        let r2max = _mm256_set1_pd(r2max);
        let mut n = block.n;
        let runs = block.runs.n.min(super::MAX_RUNS);
        while r < runs {
            let e = block.runs.end[r] as usize;
            let mut sh = [_mm256_setzero_pd(); 3];
            for a in 0..V::DIM {
                sh[a] = _mm256_set1_pd(block.runs.shift[a][r]);
            }
            while s < e {
                if n >= super::LANE_BLOCK {
                    block.n = n;
                    return (r, s);
                }
                // SAFETY: s < e ≤ n_particles, so the loads at s..s + 4 stay below
                // n_particles + RUN_PADDING (the padded lengths); n < LANE_BLOCK, so the
                // stores at n..n + 4 stay within LANE_SLOTS.
                unsafe {
                    let mut d = [_mm256_setzero_pd(); 3];
                    for a in 0..V::DIM {
                        let x = _mm256_loadu_pd(xs[a].add(s));
                        d[a] = _mm256_sub_pd(xi_a[a], _mm256_add_pd(x, sh[a]));
                    }
                    let mut r2 = _mm256_mul_pd(d[0], d[0]);
                    for da in d.iter().take(V::DIM).skip(1) {
                        r2 = _mm256_add_pd(r2, _mm256_mul_pd(*da, *da));
                    }
                    let inside = _mm256_cmp_pd::<_CMP_LE_OQ>(r2, r2max);
                    let in_run = _mm256_cmpgt_epi64(_mm256_set1_epi64x((e - s) as i64), lane);
                    let mask = _mm256_movemask_pd(_mm256_and_pd(inside, _mm256_castsi256_pd(in_run))) as usize & 15;
                    let p64 = _mm256_loadu_si256(PACK64[mask].as_ptr().cast());
                    for a in 0..V::DIM {
                        let v = _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(d[a]), p64));
                        _mm256_storeu_pd(block.x[a].as_mut_ptr().add(n), v);
                    }
                    let v = _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(r2), p64));
                    _mm256_storeu_pd(block.r2.as_mut_ptr().add(n), v);
                    let j = _mm_loadu_ps(js.add(s).cast());
                    let p32 = _mm_loadu_si128(PACK32[mask].as_ptr().cast());
                    _mm_storeu_ps(block.j.as_mut_ptr().add(n).cast(), _mm_permutevar_ps(j, p32));
                    n += (mask as u32).count_ones() as usize;
                }
                s += super::LANES;
            }
            r += 1;
            if r < runs {
                s = block.runs.start[r] as usize;
            }
        }
        block.n = n;
        (r, s)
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
        pass.run::<crate::terms::simd::Avx2>(block, first, out);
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
