//! [`Avx2`], four f64 lanes in one AVX2 register.
//!
//! Values of this type exist only inside the AVX2 and AVX-512 copies of a pass (entered after
//! [`crate::cpu`] found the CPU to have AVX2): the type is private to the crate, so no other
//! code can make one.

use super::{F64x4, LANES, Lane, Real};
use core::arch::x86_64::*;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// [`F64x4`] in one AVX2 register (see the module docs).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx2(pub(super) __m256d);

// SAFETY (every `unsafe` block in this module): an `Avx2` value exists only inside the AVX2
// copy of a pass, which runs after `is_x86_feature_detected!("avx2")` (see the module docs),
// so the AVX instructions below are supported; the loads and stores go through arrays of
// four f64.
macro_rules! avx2_op {
    ($tr:ident, $f:ident, $i:ident) => {
        impl $tr for Avx2 {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                unsafe { Avx2($i(self.0, o.0)) }
            }
        }
    };
}
avx2_op!(Add, add, _mm256_add_pd);
avx2_op!(Sub, sub, _mm256_sub_pd);
avx2_op!(Mul, mul, _mm256_mul_pd);
avx2_op!(Div, div, _mm256_div_pd);

impl Neg for Avx2 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        unsafe { Avx2(_mm256_xor_pd(self.0, _mm256_set1_pd(-0.0))) }
    }
}

impl Real for Avx2 {
    const WIDTH: usize = LANES;
    type Index = [usize; LANES];
    #[inline(always)]
    fn splat(x: f64) -> Self {
        unsafe { Avx2(_mm256_set1_pd(x)) }
    }
    #[inline(always)]
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        Self::from_array(super::lanes_from_fn(f))
    }
    #[inline(always)]
    fn lane(self, l: usize) -> f64 {
        self.to_array()[l]
    }
    #[inline(always)]
    fn to_lanes(self) -> Lane {
        self.to_array()
    }
    #[inline(always)]
    fn from_lanes(a: &Lane) -> Self {
        Self::from_array(*a)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        unsafe { Avx2(_mm256_sqrt_pd(self.0)) }
    }
    #[inline(always)]
    fn min_of(self, b: Self) -> Self {
        // minpd returns its first operand where it is less, else the second.
        unsafe { Avx2(_mm256_min_pd(self.0, b.0)) }
    }
    #[inline(always)]
    fn max_of(self, b: Self) -> Self {
        unsafe { Avx2(_mm256_max_pd(self.0, b.0)) }
    }
    #[inline(always)]
    fn abs(self) -> Self {
        unsafe { Avx2(_mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0)) }
    }
    #[inline(always)]
    fn le(self, b: Self) -> Self {
        unsafe { Avx2(_mm256_cmp_pd::<_CMP_LE_OQ>(self.0, b.0)) }
    }
    #[inline(always)]
    fn lt(self, b: Self) -> Self {
        unsafe { Avx2(_mm256_cmp_pd::<_CMP_LT_OQ>(self.0, b.0)) }
    }
    #[inline(always)]
    fn gt(self, b: Self) -> Self {
        unsafe { Avx2(_mm256_cmp_pd::<_CMP_GT_OQ>(self.0, b.0)) }
    }
    #[inline(always)]
    fn ge(self, b: Self) -> Self {
        unsafe { Avx2(_mm256_cmp_pd::<_CMP_GE_OQ>(self.0, b.0)) }
    }
    #[inline(always)]
    fn ne(self, b: Self) -> Self {
        unsafe { Avx2(_mm256_cmp_pd::<_CMP_NEQ_UQ>(self.0, b.0)) }
    }
    #[inline(always)]
    fn and(self, b: Self) -> Self {
        unsafe { Avx2(_mm256_and_pd(self.0, b.0)) }
    }
    #[inline(always)]
    fn or(self, b: Self) -> Self {
        unsafe { Avx2(_mm256_or_pd(self.0, b.0)) }
    }
    #[inline(always)]
    fn select(self, a: Self, b: Self) -> Self {
        // The masks are all ones or zero per lane: a blend on the sign bit is the select.
        unsafe { Avx2(_mm256_blendv_pd(b.0, a.0, self.0)) }
    }
    #[inline(always)]
    fn any(self) -> bool {
        unsafe { _mm256_movemask_pd(self.0) != 0 }
    }
    /// One 128-bit load a row, then `[r0, r2] [r1, r3]` unpacked into the first and the
    /// second entries (no closure: a closure would not get the copy's target features).
    #[inline(always)]
    fn from_rows(rows: &[&[f64; 2]; LANES]) -> [Self; 2] {
        unsafe {
            let (r0, r1) = (_mm_loadu_pd(rows[0].as_ptr()), _mm_loadu_pd(rows[1].as_ptr()));
            let (r2, r3) = (_mm_loadu_pd(rows[2].as_ptr()), _mm_loadu_pd(rows[3].as_ptr()));
            let (even, odd) = (_mm256_set_m128d(r2, r0), _mm256_set_m128d(r3, r1));
            [Avx2(_mm256_unpacklo_pd(even, odd)), Avx2(_mm256_unpackhi_pd(even, odd))]
        }
    }
}

impl F64x4 for Avx2 {
    const PACKED: bool = true;
    type Single = super::Avx2F32;
    #[inline(always)]
    fn narrow(lo: Self, hi: Self) -> Self::Single {
        Self::narrow_avx2(lo, hi)
    }
    #[inline(always)]
    fn narrow_mask(lo: Self, hi: Self) -> Self::Single {
        Self::narrow_mask_avx2(lo, hi)
    }
    #[inline(always)]
    fn widen(x: Self::Single) -> [Self; 2] {
        Self::widen_avx2(x)
    }
    #[inline(always)]
    fn from_array(a: Lane) -> Self {
        unsafe { Avx2(_mm256_loadu_pd(a.as_ptr())) }
    }
    #[inline(always)]
    fn to_array(self) -> Lane {
        let mut a = [0.0; LANES];
        unsafe { _mm256_storeu_pd(a.as_mut_ptr(), self.0) };
        a
    }
    #[inline(always)]
    fn from_bits(m: [u64; LANES]) -> Self {
        unsafe { Avx2(_mm256_castsi256_pd(_mm256_loadu_si256(m.as_ptr().cast()))) }
    }
    #[inline(always)]
    fn to_bits(self) -> [u64; LANES] {
        let mut a = [0u64; LANES];
        unsafe { _mm256_storeu_si256(a.as_mut_ptr().cast(), _mm256_castpd_si256(self.0)) };
        a
    }
}
