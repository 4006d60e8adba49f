//! [`Avx2F32`], eight f32 lanes in one AVX2 register: the AVX2 copy of the single-precision
//! pass's lanes ([`super::single`]). Crate-private, as [`super::Avx2`], for the same reason.

use super::single::{REFUSED, SINGLE_LANES, Single};
use super::{Avx2, Real};
use core::arch::x86_64::*;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// [`Single`] in one AVX2 register.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx2F32(__m256);

// SAFETY (every `unsafe` block in this module): an `Avx2F32` value exists only inside the
// AVX2 copy of a pass, which runs after the CPU was found to have AVX2 (module docs of
// `super::avx2`); the loads and stores go through arrays of eight lanes.
macro_rules! avx2_op {
    ($tr:ident, $f:ident, $i:ident) => {
        impl $tr for Avx2F32 {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                unsafe { Avx2F32($i(self.0, o.0)) }
            }
        }
    };
}
avx2_op!(Add, add, _mm256_add_ps);
avx2_op!(Sub, sub, _mm256_sub_ps);
avx2_op!(Mul, mul, _mm256_mul_ps);
avx2_op!(Div, div, _mm256_div_ps);

impl Neg for Avx2F32 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        unsafe { Avx2F32(_mm256_xor_ps(self.0, _mm256_set1_ps(-0.0))) }
    }
}

impl Real for Avx2F32 {
    const WIDTH: usize = SINGLE_LANES;
    type Index = [usize; SINGLE_LANES];
    #[inline(always)]
    fn splat(x: f64) -> Self {
        unsafe { Avx2F32(_mm256_set1_ps(x as f32)) }
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        let a = [f(0), f(1), f(2), f(3), f(4), f(5), f(6), f(7)];
        Self::from_array(a.map(|x| x as f32))
    }
    #[inline(always)]
    fn lane(self, l: usize) -> f64 {
        f64::from(self.to_array()[l])
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        unsafe { Avx2F32(_mm256_sqrt_ps(self.0)) }
    }
    #[inline(always)]
    fn min_of(self, b: Self) -> Self {
        // minps returns its first operand where it is less, else the second.
        unsafe { Avx2F32(_mm256_min_ps(self.0, b.0)) }
    }
    #[inline(always)]
    fn max_of(self, b: Self) -> Self {
        unsafe { Avx2F32(_mm256_max_ps(self.0, b.0)) }
    }
    #[inline(always)]
    fn abs(self) -> Self {
        unsafe { Avx2F32(_mm256_andnot_ps(_mm256_set1_ps(-0.0), self.0)) }
    }
    #[inline(always)]
    fn le(self, b: Self) -> Self {
        unsafe { Avx2F32(_mm256_cmp_ps::<_CMP_LE_OQ>(self.0, b.0)) }
    }
    #[inline(always)]
    fn lt(self, b: Self) -> Self {
        unsafe { Avx2F32(_mm256_cmp_ps::<_CMP_LT_OQ>(self.0, b.0)) }
    }
    #[inline(always)]
    fn gt(self, b: Self) -> Self {
        unsafe { Avx2F32(_mm256_cmp_ps::<_CMP_GT_OQ>(self.0, b.0)) }
    }
    #[inline(always)]
    fn ge(self, b: Self) -> Self {
        unsafe { Avx2F32(_mm256_cmp_ps::<_CMP_GE_OQ>(self.0, b.0)) }
    }
    #[inline(always)]
    fn ne(self, b: Self) -> Self {
        unsafe { Avx2F32(_mm256_cmp_ps::<_CMP_NEQ_UQ>(self.0, b.0)) }
    }
    #[inline(always)]
    fn and(self, b: Self) -> Self {
        unsafe { Avx2F32(_mm256_and_ps(self.0, b.0)) }
    }
    #[inline(always)]
    fn or(self, b: Self) -> Self {
        unsafe { Avx2F32(_mm256_or_ps(self.0, b.0)) }
    }
    #[inline(always)]
    fn select(self, a: Self, b: Self) -> Self {
        // The masks are all ones or zero per lane: a blend on the sign bit is the select.
        unsafe { Avx2F32(_mm256_blendv_ps(b.0, a.0, self.0)) }
    }
    #[inline(always)]
    fn any(self) -> bool {
        unsafe { _mm256_movemask_ps(self.0) != 0 }
    }
    #[inline(always)]
    fn is_set(self, l: usize) -> bool {
        self.to_bits()[l] != 0
    }
    /// Eight lanes have no four-lane array: refused (the pair pass never asks, test
    /// `single_precision`; the ring kernel, the one user, is refused at compile time).
    #[inline(always)]
    fn to_lanes(self) -> super::Lane {
        panic!("{REFUSED}")
    }
    /// As `to_lanes`.
    #[inline(always)]
    fn from_lanes(_a: &super::Lane) -> Self {
        panic!("{REFUSED}")
    }
    /// As `to_lanes`.
    #[inline(always)]
    fn from_rows(_rows: &[&[f64; 2]; super::LANES]) -> [Self; 2] {
        panic!("{REFUSED}")
    }
}

impl Single for Avx2F32 {
    #[inline(always)]
    fn from_array(a: [f32; SINGLE_LANES]) -> Self {
        unsafe { Avx2F32(_mm256_loadu_ps(a.as_ptr())) }
    }
    #[inline(always)]
    fn to_array(self) -> [f32; SINGLE_LANES] {
        let mut a = [0.0; SINGLE_LANES];
        unsafe { _mm256_storeu_ps(a.as_mut_ptr(), self.0) };
        a
    }
    #[inline(always)]
    fn from_bits(m: [u32; SINGLE_LANES]) -> Self {
        unsafe { Avx2F32(_mm256_castsi256_ps(_mm256_loadu_si256(m.as_ptr().cast()))) }
    }
    #[inline(always)]
    fn to_bits(self) -> [u32; SINGLE_LANES] {
        let mut a = [0u32; SINGLE_LANES];
        unsafe { _mm256_storeu_si256(a.as_mut_ptr().cast(), _mm256_castps_si256(self.0)) };
        a
    }
    /// One load a record, then the 8 × 8 transpose: pairs of rows interleaved, pairs of
    /// pairs shuffled, the halves exchanged (24 shuffles for 64 values).
    #[inline(always)]
    fn from_records(rows: [&[f32; SINGLE_LANES]; SINGLE_LANES]) -> [Self; SINGLE_LANES] {
        unsafe {
            // Written out: a closure would not get the copy's target features.
            let r = [
                _mm256_loadu_ps(rows[0].as_ptr()),
                _mm256_loadu_ps(rows[1].as_ptr()),
                _mm256_loadu_ps(rows[2].as_ptr()),
                _mm256_loadu_ps(rows[3].as_ptr()),
                _mm256_loadu_ps(rows[4].as_ptr()),
                _mm256_loadu_ps(rows[5].as_ptr()),
                _mm256_loadu_ps(rows[6].as_ptr()),
                _mm256_loadu_ps(rows[7].as_ptr()),
            ];
            let t = [
                _mm256_unpacklo_ps(r[0], r[1]),
                _mm256_unpackhi_ps(r[0], r[1]),
                _mm256_unpacklo_ps(r[2], r[3]),
                _mm256_unpackhi_ps(r[2], r[3]),
                _mm256_unpacklo_ps(r[4], r[5]),
                _mm256_unpackhi_ps(r[4], r[5]),
                _mm256_unpacklo_ps(r[6], r[7]),
                _mm256_unpackhi_ps(r[6], r[7]),
            ];
            // Fields (k, k + 4) of rows 0–3 (`q[k]`) and of rows 4–7 (`q[k + 4]`).
            let q = [
                _mm256_shuffle_ps::<0x44>(t[0], t[2]),
                _mm256_shuffle_ps::<0xEE>(t[0], t[2]),
                _mm256_shuffle_ps::<0x44>(t[1], t[3]),
                _mm256_shuffle_ps::<0xEE>(t[1], t[3]),
                _mm256_shuffle_ps::<0x44>(t[4], t[6]),
                _mm256_shuffle_ps::<0xEE>(t[4], t[6]),
                _mm256_shuffle_ps::<0x44>(t[5], t[7]),
                _mm256_shuffle_ps::<0xEE>(t[5], t[7]),
            ];
            [
                Avx2F32(_mm256_permute2f128_ps::<0x20>(q[0], q[4])),
                Avx2F32(_mm256_permute2f128_ps::<0x20>(q[1], q[5])),
                Avx2F32(_mm256_permute2f128_ps::<0x20>(q[2], q[6])),
                Avx2F32(_mm256_permute2f128_ps::<0x20>(q[3], q[7])),
                Avx2F32(_mm256_permute2f128_ps::<0x31>(q[0], q[4])),
                Avx2F32(_mm256_permute2f128_ps::<0x31>(q[1], q[5])),
                Avx2F32(_mm256_permute2f128_ps::<0x31>(q[2], q[6])),
                Avx2F32(_mm256_permute2f128_ps::<0x31>(q[3], q[7])),
            ]
        }
    }
}

/// The conversions between the AVX2 copy's two widths.
impl Avx2 {
    /// Two f64 chunks as one f32 chunk, each lane rounded to nearest (`vcvtpd2ps`, the IEEE
    /// conversion `as f32` is).
    #[inline(always)]
    pub(super) fn narrow_avx2(lo: Self, hi: Self) -> Avx2F32 {
        unsafe { Avx2F32(_mm256_set_m128(_mm256_cvtpd_ps(hi.0), _mm256_cvtpd_ps(lo.0))) }
    }
    /// Two f64 masks as one f32 mask: the low 32 bits of each lane (all ones or zero).
    #[inline(always)]
    pub(super) fn narrow_mask_avx2(lo: Self, hi: Self) -> Avx2F32 {
        unsafe {
            let even = _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6);
            let l = _mm256_permutevar8x32_epi32(_mm256_castpd_si256(lo.0), even);
            let h = _mm256_permutevar8x32_epi32(_mm256_castpd_si256(hi.0), even);
            Avx2F32(_mm256_castsi256_ps(_mm256_permute2x128_si256::<0x20>(l, h)))
        }
    }
    /// One f32 chunk as two f64 chunks (exact).
    #[inline(always)]
    pub(super) fn widen_avx2(x: Avx2F32) -> [Self; 2] {
        unsafe {
            let lo = _mm256_cvtps_pd(_mm256_castps256_ps128(x.0));
            let hi = _mm256_cvtps_pd(_mm256_extractf128_ps::<1>(x.0));
            [Avx2(lo), Avx2(hi)]
        }
    }
}
