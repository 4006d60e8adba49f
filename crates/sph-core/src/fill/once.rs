//! The candidate fill of the once-pass ([`crate::pairs_once`]): two blocks per target, its
//! later fluid neighbours (with their positions in the cell order, where their second sides
//! go) and its ghost neighbours, filled from the target's runs cut at its own position.

use super::{LANE_BLOCK, LANE_SLOTS, LANES, LaneBlock, MAX_RUNS, Runs};
use crate::vector::Vector;

/// The two blocks of one target: its later fluid neighbours (with their positions in the
/// cell order, where their second sides go) and its ghost neighbours.
pub(crate) struct OnceBlocks {
    pub(crate) fluid: LaneBlock,
    pub(crate) q: [u32; LANE_SLOTS],
    pub(crate) ghost: LaneBlock,
    pub(crate) segments: Segments,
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
pub(crate) fn wraps_slowest(runs: &Runs, slowest: usize, r: usize) -> bool {
    runs.shift[slowest][r & (MAX_RUNS - 1)] != 0.0
}

/// The target's runs cut at its position in the cell order, each part kept only if it can
/// hold something the target needs: the fill's work list.
pub(crate) struct Segments {
    pub(crate) start: [u32; MAX_SEGMENTS],
    pub(crate) end: [u32; MAX_SEGMENTS],
    /// The run (for its image shift).
    pub(crate) run: [u8; MAX_SEGMENTS],
    pub(crate) kind: [u8; MAX_SEGMENTS],
    pub(crate) n: usize,
}

impl OnceBlocks {
    pub(crate) fn new() -> Self {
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
    pub(crate) fn cut_runs(&mut self, pos: usize, ghosts_before: &[u32], slowest: usize) {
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
    pub(crate) fn carry_over_fluid(&mut self, n: usize) {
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
    pub(crate) fn fill<V: Vector>(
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

/// The packed fill of [`OnceBlocks`], compiled for AVX2.
#[cfg(target_arch = "x86_64")]
pub(crate) mod avx2 {
    use super::super::avx2::{PACK32, PACK64};
    use super::{AHEAD_FLUID, BEHIND, LANE_BLOCK, LANES, MAX_RUNS, MAX_SEGMENTS, OnceBlocks, WRAPPED};
    use crate::neighbour::CellGrid;
    use crate::vector::Vector;

    /// The packed fill of [`OnceBlocks`]: as [`crate::fill::avx2::fill_runs_avx2`] (the same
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
    pub(crate) unsafe fn fill_avx2<V: Vector>(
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
        let segments = b.segments.n.min(MAX_SEGMENTS);
        while g < segments {
            let (e, r, kind) = (b.segments.end[g] as usize, b.segments.run[g] as usize, b.segments.kind[g]);
            let mut sh = [_mm256_setzero_pd(); 3];
            for a in 0..V::DIM {
                sh[a] = _mm256_set1_pd(b.fluid.runs.shift[a][r & (MAX_RUNS - 1)]);
            }
            // SAFETY: the caller's contract, passed on.
            let done = unsafe {
                match kind {
                    BEHIND => segment::<V, false, true, false>(b, &c, &sh, &mut s, e),
                    AHEAD_FLUID => segment::<V, true, false, false>(b, &c, &sh, &mut s, e),
                    WRAPPED => segment::<V, false, true, true>(b, &c, &sh, &mut s, e),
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
