//! The packed candidate fill: four distance tests at once, the passing candidates
//! left-packed into the block by permute tables, in stream order.

use super::{LANE_BLOCK, LANES, LaneBlock, MAX_RUNS};
use crate::neighbour::CellGrid;
use crate::vector::Vector;

/// For each mask of four lanes, the indices that left-pack the lanes set in it, for lanes
/// of `N / 4` elements each: with `N = 8`, the 32-bit indices that move 64-bit lanes
/// (`vpermps` on four doubles seen as eight floats); with `N = 4`, 32-bit lanes
/// (`vpermilps`). The unused tail repeats element 0 (any in-range index will do: those
/// slots are overwritten or masked).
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
pub(crate) const PACK64: [[i32; 8]; 16] = left_pack::<8>();

/// [`left_pack`] for the neighbour indices (32-bit lanes).
pub(crate) const PACK32: [[i32; 4]; 16] = left_pack::<4>();

/// The packed candidate fill of the lane pass: appends the candidates of the target's
/// runs (`block.runs`, from run `at.0` at entry `at.1`) within `r2max` of `xi` to the
/// block, four at a time, until the runs end or the block holds at least
/// [`LANE_BLOCK`] candidates; returns where it stopped (run, entry). Each chunk is
/// one distance test in packed arithmetic (the same IEEE operations, in the same order, as
/// [`LaneBlock::fill`]: `xi − (x_j + shift)`, then `((dx² + dy²) + dz²)`), a 4-bit
/// mask, and left-packing permutes from [`PACK64`]/[`PACK32`] that store the passing
/// candidates at slot `n` in stream order. The block then holds exactly what the scalar
/// fill would have put there.
///
/// # Safety
/// The CPU must support AVX2 and POPCNT ([`crate::cpu::Simd::avx2`]), and the grid's padded copies must
/// hold `n + RUN_PADDING` entries (checked once per pass in `gather_lanes`).
#[target_feature(enable = "avx2,fma,popcnt")]
pub(crate) unsafe fn fill_runs_avx2<V: Vector>(
    block: &mut LaneBlock,
    xi: V,
    grid: &CellGrid<V>,
    (mut r, mut s): (usize, usize),
    r2max: f64,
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
    let lane = _mm256_set_epi64x(3, 2, 1, 0);
    let r2max = _mm256_set1_pd(r2max);
    let mut n = block.n;
    let runs = block.runs.n.min(MAX_RUNS);
    while r < runs {
        let e = block.runs.end[r] as usize;
        let mut sh = [_mm256_setzero_pd(); 3];
        for a in 0..V::DIM {
            sh[a] = _mm256_set1_pd(block.runs.shift[a][r]);
        }
        while s < e {
            if n >= LANE_BLOCK {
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
            s += LANES;
        }
        r += 1;
        if r < runs {
            s = block.runs.start[r] as usize;
        }
    }
    block.n = n;
    (r, s)
}
