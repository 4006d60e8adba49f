//! Explicit vector types for the lane form of the pair pass: four f64 lanes as one value,
//! with one implementation per instruction set.
//!
//! The array lanes of [`super::lanes`] leave the packing to LLVM's SLP vectoriser, which
//! rebuilds the vectors from scalar code and declines a chunk on small changes (docs
//! `benchmarks.md`, "Two changes kept, six tries at the pair pass not"). A term written
//! against [`F64x4`] says which operations are packed: the pass is generic over the type, and
//! runs with [`Portable`] (arrays, the baseline copy) or with the AVX2 type (one `ymm`
//! register, only inside the AVX2 copy of the pass). Both do the same IEEE operations lane by
//! lane, in the same order, so they give the same bits.

use super::Fields;
use super::lanes::{LANES, Lane, LaneVector, PairLanes, RateLanes};
use crate::vector::Vector;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// Four f64 lanes. Comparisons return a mask in the same type (all ones or zero per lane),
/// for [`F64x4::select`].
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
pub trait F64x4:
    Copy
    + core::fmt::Debug
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// Whether this is the AVX2 copy of a pass, the one that may run the packed fill of
    /// the neighbour candidates: the other copy leaves that branch out (it could never take
    /// it, and compiling it there cost build time for nothing).
    const PACKED: bool;
    /// Every lane `x`.
    fn splat(x: f64) -> Self;
    /// The lanes of `a`.
    fn from_array(a: Lane) -> Self;
    /// The lanes as an array.
    fn to_array(self) -> Lane;
    /// The mask of bit patterns `m` (all ones or zero per lane).
    fn from_bits(m: [u64; LANES]) -> Self;
    /// The lanes' bit patterns.
    fn to_bits(self) -> [u64; LANES];
    /// `√x` per lane.
    fn sqrt(self) -> Self;
    /// `if a < b { a } else { b }` per lane (the `minpd` rule).
    fn min_of(self, b: Self) -> Self;
    /// `if a > b { a } else { b }` per lane (the `maxpd` rule).
    fn max_of(self, b: Self) -> Self;
    /// `|x|` per lane (the sign bit cleared).
    fn abs(self) -> Self;
    /// Mask of `a ≤ b` (false where either is NaN).
    fn le(self, b: Self) -> Self;
    /// Mask of `a < b`.
    fn lt(self, b: Self) -> Self;
    /// Mask of `a > b`.
    fn gt(self, b: Self) -> Self;
    /// Mask of `a ≥ b`.
    fn ge(self, b: Self) -> Self;
    /// Bitwise and (of masks, or of a mask and values).
    fn and(self, b: Self) -> Self;
    /// `a` where the mask `self` is set, else `b`.
    fn select(self, a: Self, b: Self) -> Self;
    /// Whether any lane of the mask is set.
    fn any(self) -> bool;
    /// `s[j[l]]` per lane.
    #[inline(always)]
    fn gather(s: &[f64], j: &[usize; LANES]) -> Self {
        Self::from_array(core::array::from_fn(|l| s[j[l]]))
    }
}

/// [`F64x4`] as an array: the baseline copy of the pass.
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Portable(pub Lane);

macro_rules! portable_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for Portable {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                Portable(core::array::from_fn(|l| self.0[l] $op o.0[l]))
            }
        }
    };
}
portable_op!(Add, add, +);
portable_op!(Sub, sub, -);
portable_op!(Mul, mul, *);
portable_op!(Div, div, /);

impl Neg for Portable {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Portable(core::array::from_fn(|l| -self.0[l]))
    }
}

#[inline(always)]
fn bit(c: bool) -> f64 {
    f64::from_bits(0u64.wrapping_sub(u64::from(c)))
}

impl F64x4 for Portable {
    const PACKED: bool = false;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Portable([x; LANES])
    }
    #[inline(always)]
    fn from_array(a: Lane) -> Self {
        Portable(a)
    }
    #[inline(always)]
    fn to_array(self) -> Lane {
        self.0
    }
    #[inline(always)]
    fn from_bits(m: [u64; LANES]) -> Self {
        Portable(m.map(f64::from_bits))
    }
    #[inline(always)]
    fn to_bits(self) -> [u64; LANES] {
        self.0.map(f64::to_bits)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Portable(self.0.map(f64::sqrt))
    }
    #[inline(always)]
    fn min_of(self, b: Self) -> Self {
        Portable(core::array::from_fn(|l| if self.0[l] < b.0[l] { self.0[l] } else { b.0[l] }))
    }
    #[inline(always)]
    fn max_of(self, b: Self) -> Self {
        Portable(core::array::from_fn(|l| if self.0[l] > b.0[l] { self.0[l] } else { b.0[l] }))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Portable(self.0.map(f64::abs))
    }
    #[inline(always)]
    fn le(self, b: Self) -> Self {
        Portable(core::array::from_fn(|l| bit(self.0[l] <= b.0[l])))
    }
    #[inline(always)]
    fn lt(self, b: Self) -> Self {
        Portable(core::array::from_fn(|l| bit(self.0[l] < b.0[l])))
    }
    #[inline(always)]
    fn gt(self, b: Self) -> Self {
        Portable(core::array::from_fn(|l| bit(self.0[l] > b.0[l])))
    }
    #[inline(always)]
    fn ge(self, b: Self) -> Self {
        Portable(core::array::from_fn(|l| bit(self.0[l] >= b.0[l])))
    }
    #[inline(always)]
    fn and(self, b: Self) -> Self {
        Portable(core::array::from_fn(|l| f64::from_bits(self.0[l].to_bits() & b.0[l].to_bits())))
    }
    #[inline(always)]
    fn select(self, a: Self, b: Self) -> Self {
        Portable(core::array::from_fn(|l| {
            let m = self.0[l].to_bits();
            f64::from_bits((a.0[l].to_bits() & m) | (b.0[l].to_bits() & !m))
        }))
    }
    #[inline(always)]
    fn any(self) -> bool {
        self.0.iter().fold(0, |a, x| a | x.to_bits()) != 0
    }
}

/// [`F64x4`] in one AVX2 register. Values of this type exist only inside the AVX2 copy of the
/// pass (`gather::simd::run_avx2`, entered after the CPU was found to have AVX2): the type is
/// private to the crate, so no other code can make one.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx2(core::arch::x86_64::__m256d);

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{Avx2, F64x4, LANES, Lane};
    use core::arch::x86_64::*;
    use core::ops::{Add, Div, Mul, Neg, Sub};

    // SAFETY (every `unsafe` block in this module): an `Avx2` value exists only inside the
    // AVX2 copy of the pass, which runs after `is_x86_feature_detected!("avx2")` (see the
    // type's docs), so the AVX instructions below are supported; the loads and stores go
    // through arrays of four f64.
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

    impl F64x4 for Avx2 {
        const PACKED: bool = true;
        #[inline(always)]
        fn splat(x: f64) -> Self {
            unsafe { Avx2(_mm256_set1_pd(x)) }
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
        fn and(self, b: Self) -> Self {
            unsafe { Avx2(_mm256_and_pd(self.0, b.0)) }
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
    }
}

/// [`LANES`] pairs of one target as [`F64x4`] values: the explicit-vector form of
/// [`PairLanes`] (same fields, same meaning, same neutral padding lanes).
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[derive(Clone, Copy, Debug)]
pub struct PairSimd<'a, V: Vector, S: F64x4> {
    /// Index of the particle being updated.
    pub i: usize,
    /// Neighbour indices (a padding lane holds `i`).
    pub j: [usize; LANES],
    /// All ones on the valid lanes.
    pub mask: S,
    /// `x_i − x_j`, component-wise (components beyond `V::DIM` are zero).
    pub x_ij: [S; 3],
    /// `|x_ij|²`.
    pub r2: S,
    /// `(h_i + h_j)/2`.
    pub h: S,
    /// `∇_i W_ij`.
    pub grad: [S; 3],
    /// `v_i − v_j`.
    pub v_ij: [S; 3],
    /// `m_j`.
    pub m_j: S,
    /// `ρ_j`.
    pub rho_j: S,
    /// `1/ρ_j`.
    pub inv_rho_j: S,
    /// `P_j`.
    pub p_j: S,
    /// `c_j`.
    pub c_j: S,
    /// All ones on the valid lanes whose neighbour is a ghost.
    pub ghost_mask: S,
    /// The fields.
    pub f: &'a Fields<'a, V>,
}

impl<'a, V: Vector, S: F64x4> PairSimd<'a, V, S> {
    /// The same lanes as [`PairLanes`] (for terms without an explicit-vector form).
    #[inline(always)]
    pub fn to_lanes(&self) -> PairLanes<'a, V> {
        let vec = |v: &[S; 3]| -> LaneVector { [v[0].to_array(), v[1].to_array(), v[2].to_array()] };
        PairLanes {
            i: self.i,
            j: self.j,
            mask: self.mask.to_bits(),
            x_ij: vec(&self.x_ij),
            r2: self.r2.to_array(),
            h: self.h.to_array(),
            grad: vec(&self.grad),
            v_ij: vec(&self.v_ij),
            m_j: self.m_j.to_array(),
            rho_j: self.rho_j.to_array(),
            inv_rho_j: self.inv_rho_j.to_array(),
            p_j: self.p_j.to_array(),
            c_j: self.c_j.to_array(),
            ghost_mask: self.ghost_mask.to_bits(),
            f: self.f,
        }
    }

    /// `Σ_a a_a b_a` over the first `V::DIM` components, in the order of [`Vector::dot`].
    #[inline(always)]
    pub fn dot(a: &[S; 3], b: &[S; 3]) -> S {
        let mut s = a[0] * b[0];
        for c in 1..V::DIM {
            s = s + a[c] * b[c];
        }
        s
    }

    /// `v_i − v_j` with the neighbours' viscous velocities (see [`PairLanes::v_ij_viscous`]).
    #[inline(always)]
    pub fn v_ij_viscous(&self) -> [S; 3] {
        if !self.f.viscous_differs {
            return self.v_ij;
        }
        let v = self.to_lanes().v_ij_viscous();
        [S::from_array(v[0]), S::from_array(v[1]), S::from_array(v[2])]
    }
}

/// [`LANES`] partial sums of a target's rates as [`F64x4`] values (see [`RateLanes`]).
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[derive(Clone, Copy, Debug)]
pub struct RateSimd<S: F64x4> {
    /// `dρ/dt` per lane.
    pub drho: S,
    /// `dv/dt` per lane, component-wise.
    pub dv: [S; 3],
    /// `du/dt` per lane.
    pub du: S,
}

impl<S: F64x4> RateSimd<S> {
    /// From array lanes.
    #[inline(always)]
    pub fn from_lanes(r: &RateLanes) -> Self {
        Self {
            drho: S::from_array(r.drho),
            dv: [S::from_array(r.dv[0]), S::from_array(r.dv[1]), S::from_array(r.dv[2])],
            du: S::from_array(r.du),
        }
    }

    /// As array lanes.
    #[inline(always)]
    pub fn to_lanes(&self) -> RateLanes {
        RateLanes {
            drho: self.drho.to_array(),
            dv: [self.dv[0].to_array(), self.dv[1].to_array(), self.dv[2].to_array()],
            du: self.du.to_array(),
        }
    }

    /// `dv[a] ∓= g[a] · s` over the first `V::DIM` components (as [`RateLanes::add_dv`]).
    #[inline(always)]
    pub fn add_dv<V: Vector>(&mut self, g: &[S; 3], s: S, subtract: bool) {
        for a in 0..V::DIM {
            let d = g[a] * s;
            self.dv[a] = if subtract { self.dv[a] - d } else { self.dv[a] + d };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values that exercise the IEEE corners: signed zeros, infinities, NaN, subnormals.
    const VALUES: [f64; 12] =
        [0.0, -0.0, 1.0, -2.5, 1e-310, -1e-310, f64::INFINITY, f64::NEG_INFINITY, f64::NAN, 3.0e300, -7.25, 0.1];

    /// Every operation of the AVX2 type gives the bits of the portable one, lane by lane
    /// (on machines with AVX2; the pass never makes the AVX2 type elsewhere).
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_lanes_are_the_portable_lanes() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        // Arithmetic results with every NaN as one pattern (which NaN payload an operation
        // with two NaN operands returns is not part of the contract); masks bit for bit.
        fn ops<S: F64x4>(a: Lane, b: Lane) -> Vec<[u64; LANES]> {
            let canon = |v: S| v.to_array().map(|x| if x.is_nan() { u64::MAX - 1 } else { x.to_bits() });
            let (x, y) = (S::from_array(a), S::from_array(b));
            let m = x.lt(y);
            let values = [x + y, x - y, x * y, x / y, -x, x.sqrt(), x.min_of(y), x.max_of(y), x.abs(), S::splat(a[0])];
            let masks = [x.le(y), x.lt(y), x.gt(y), x.ge(y), m.and(x.ge(S::splat(0.0))), m.select(x, y)];
            values
                .into_iter()
                .map(canon)
                .chain(masks.iter().map(|v| v.to_bits()))
                .chain([[u64::from(m.any()); LANES]])
                .collect()
        }
        for (k, &a0) in VALUES.iter().enumerate() {
            for &b0 in &VALUES {
                let a = [a0, b0, VALUES[(k + 3) % VALUES.len()], -a0];
                let b = [b0, a0, -b0, VALUES[(k + 5) % VALUES.len()]];
                let (p, v) = (ops::<Portable>(a, b), ops::<Avx2>(a, b));
                assert_eq!(p, v, "a = {a:?}, b = {b:?}");
            }
        }
    }
}
