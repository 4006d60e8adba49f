//! Eight f32 lanes: the lane types of the single-precision pair pass
//! ([`crate::terms::SinglePrecision`]).
//!
//! The pass keeps every particle field in f64 and its sums too: it computes each chunk of
//! eight pairs in f32 (the separations, the kernel gradients and the terms' arithmetic,
//! from f64 values rounded once) and adds the chunk's eight results to the f64 partial sums
//! of the four-lane pass. [`Single`] is that lane type; [`PortableF32`] its baseline copy
//! (eight f32 in an array) and the AVX2 copy one `__m256` register (crate-private), with the
//! same IEEE operations lane by lane in the same order, so the two give the same bits.
//! Explained on the docs page `benchmarks.md` ("A single-precision pair pass").

use super::{LANES, Real};
use core::ops::{Add, Div, Mul, Neg, Sub};

/// Lanes of the single-precision pass: two chunks of the four-lane pass.
///
/// Explained in [docs: benchmarks.md, A single-precision pair pass](sph-docs:benchmarks.html#a-single-precision-pair-pass).
pub const SINGLE_LANES: usize = 2 * LANES;

/// Eight f32 lanes: what the single-precision pass's terms run on.
///
/// Explained in [docs: benchmarks.md, A single-precision pair pass](sph-docs:benchmarks.html#a-single-precision-pair-pass).
pub trait Single: Real<Index = [usize; SINGLE_LANES]> {
    /// The lanes of `a`.
    fn from_array(a: [f32; SINGLE_LANES]) -> Self;
    /// The lanes as an array.
    fn to_array(self) -> [f32; SINGLE_LANES];
    /// The mask of bit patterns `m` (all ones or zero per lane).
    fn from_bits(m: [u32; SINGLE_LANES]) -> Self;
    /// The lanes' bit patterns.
    fn to_bits(self) -> [u32; SINGLE_LANES];
    /// Eight records of eight f32 as their eight fields: lane `l` of vector `k` is
    /// `rows[l][k]` (a transpose; the AVX2 copy loads each record whole and shuffles).
    fn from_records(rows: [&[f32; SINGLE_LANES]; SINGLE_LANES]) -> [Self; SINGLE_LANES];
}

/// What the eight f32 lanes say when asked for a four-lane array.
pub(super) const REFUSED: &str =
    "the eight f32 lanes have no four-lane form: the ring kernel and terms written a pair at a time run in f64";

/// The mask value of a condition in f32 bits (all ones or zero).
#[inline(always)]
fn bit(c: bool) -> f32 {
    f32::from_bits(0u32.wrapping_sub(u32::from(c)))
}

/// [`Single`] as an array: the baseline copy of the single-precision pass.
///
/// Explained in [docs: benchmarks.md, A single-precision pair pass](sph-docs:benchmarks.html#a-single-precision-pair-pass).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PortableF32(pub [f32; SINGLE_LANES]);

/// `[f(0), …, f(7)]`, written out (as [`super::lanes_from_fn`], for the same reason).
#[inline(always)]
fn eight<T>(mut f: impl FnMut(usize) -> T) -> [T; SINGLE_LANES] {
    [f(0), f(1), f(2), f(3), f(4), f(5), f(6), f(7)]
}

macro_rules! portable_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for PortableF32 {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                PortableF32(eight(|l| self.0[l] $op o.0[l]))
            }
        }
    };
}
portable_op!(Add, add, +);
portable_op!(Sub, sub, -);
portable_op!(Mul, mul, *);
portable_op!(Div, div, /);

impl Neg for PortableF32 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        PortableF32(self.0.map(|x| -x))
    }
}

impl PortableF32 {
    /// `f(a, b)` lane by lane.
    #[inline(always)]
    fn zip(self, b: Self, f: impl Fn(f32, f32) -> f32) -> Self {
        PortableF32(eight(|l| f(self.0[l], b.0[l])))
    }
    /// The mask of `c(a, b)` lane by lane.
    #[inline(always)]
    fn cmp(self, b: Self, c: impl Fn(f32, f32) -> bool) -> Self {
        self.zip(b, |x, y| bit(c(x, y)))
    }
    /// `f(a, b)` of the bit patterns lane by lane.
    #[inline(always)]
    fn bits(self, b: Self, f: impl Fn(u32, u32) -> u32) -> Self {
        self.zip(b, |x, y| f32::from_bits(f(x.to_bits(), y.to_bits())))
    }
}

impl Real for PortableF32 {
    const WIDTH: usize = SINGLE_LANES;
    type Index = [usize; SINGLE_LANES];
    #[inline(always)]
    fn splat(x: f64) -> Self {
        PortableF32([x as f32; SINGLE_LANES])
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        PortableF32(eight(|l| f(l) as f32))
    }
    #[inline(always)]
    fn lane(self, l: usize) -> f64 {
        f64::from(self.0[l])
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        PortableF32(self.0.map(f32::sqrt))
    }
    #[inline(always)]
    fn min_of(self, b: Self) -> Self {
        self.zip(b, |x, y| if x < y { x } else { y })
    }
    #[inline(always)]
    fn max_of(self, b: Self) -> Self {
        self.zip(b, |x, y| if x > y { x } else { y })
    }
    #[inline(always)]
    fn abs(self) -> Self {
        PortableF32(self.0.map(f32::abs))
    }
    #[inline(always)]
    fn le(self, b: Self) -> Self {
        self.cmp(b, |x, y| x <= y)
    }
    #[inline(always)]
    fn lt(self, b: Self) -> Self {
        self.cmp(b, |x, y| x < y)
    }
    #[inline(always)]
    fn gt(self, b: Self) -> Self {
        self.cmp(b, |x, y| x > y)
    }
    #[inline(always)]
    fn ge(self, b: Self) -> Self {
        self.cmp(b, |x, y| x >= y)
    }
    #[inline(always)]
    fn ne(self, b: Self) -> Self {
        self.cmp(b, |x, y| x != y)
    }
    #[inline(always)]
    fn and(self, b: Self) -> Self {
        self.bits(b, |x, y| x & y)
    }
    #[inline(always)]
    fn or(self, b: Self) -> Self {
        self.bits(b, |x, y| x | y)
    }
    #[inline(always)]
    fn select(self, a: Self, b: Self) -> Self {
        PortableF32(eight(|l| if self.0[l].to_bits() != 0 { a.0[l] } else { b.0[l] }))
    }
    #[inline(always)]
    fn any(self) -> bool {
        self.0.iter().fold(0, |a, x| a | x.to_bits()) != 0
    }
    #[inline(always)]
    fn is_set(self, l: usize) -> bool {
        self.0[l].to_bits() != 0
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
    fn from_rows(_rows: &[&[f64; 2]; LANES]) -> [Self; 2] {
        panic!("{REFUSED}")
    }
}

impl Single for PortableF32 {
    #[inline(always)]
    fn from_array(a: [f32; SINGLE_LANES]) -> Self {
        PortableF32(a)
    }
    #[inline(always)]
    fn to_array(self) -> [f32; SINGLE_LANES] {
        self.0
    }
    #[inline(always)]
    fn from_bits(m: [u32; SINGLE_LANES]) -> Self {
        PortableF32(m.map(f32::from_bits))
    }
    #[inline(always)]
    fn to_bits(self) -> [u32; SINGLE_LANES] {
        self.0.map(f32::to_bits)
    }
    #[inline(always)]
    fn from_records(rows: [&[f32; SINGLE_LANES]; SINGLE_LANES]) -> [Self; SINGLE_LANES] {
        eight(|k| PortableF32(eight(|l| rows[l][k])))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lanes::{F64x4, Portable};

    /// IEEE corners in f32: signed zeros, infinities, NaN, subnormals, overflow of a product.
    const VALUES: [f64; 12] =
        [0.0, -0.0, 1.0, -2.5, 1e-40, -1e-40, f64::INFINITY, f64::NEG_INFINITY, f64::NAN, 3.0e38, -7.25, 0.1];

    /// Every operation of an eight-lane type as bits (every NaN as one pattern).
    fn ops<S: Single>(a: [f64; 8], b: [f64; 8]) -> Vec<Vec<u32>> {
        let canon = |v: S| v.to_array().map(|x| if x.is_nan() { u32::MAX - 1 } else { x.to_bits() }).to_vec();
        let (x, y) = (S::from_fn(|l| a[l]), S::from_fn(|l| b[l]));
        let m = x.lt(y);
        let values = [x + y, x - y, x * y, x / y, -x, x.sqrt(), x.min_of(y), x.max_of(y), x.abs(), S::splat(1.5) * x];
        let masks = [
            x.le(y),
            x.lt(y),
            x.gt(y),
            x.ge(y),
            x.ne(y),
            m.and(x.ge(S::splat(0.0))),
            m.or(x.ne(S::splat(0.0))),
            m.select(x, y),
        ];
        values
            .into_iter()
            .map(canon)
            .chain(masks.into_iter().map(|v| v.to_bits().to_vec()))
            .chain([vec![u32::from(m.any())], (0..8).map(|l| u32::from(m.is_set(l))).collect()])
            .collect()
    }

    fn cases() -> impl Iterator<Item = ([f64; 8], [f64; 8])> {
        let n = VALUES.len();
        (0..n).flat_map(move |k| {
            (0..n).map(move |q| {
                let v = |o: usize| VALUES[(k + o) % n];
                let w = |o: usize| VALUES[(q + o) % n];
                ([v(0), w(0), v(3), -v(0), v(5), w(7), v(1), w(2)], [w(0), v(0), -w(0), v(5), w(3), v(7), w(9), v(4)])
            })
        })
    }

    /// The portable eight lanes are the scalar f32 operations lane by lane (what `f32` gives).
    #[test]
    fn portable_single_lanes_are_the_f32_operations() {
        for (a, b) in cases() {
            let got = ops::<PortableF32>(a, b);
            for l in 0..8 {
                let (x, y) = (a[l] as f32, b[l] as f32);
                let sum = x + y;
                let canon = |v: f32| if v.is_nan() { u32::MAX - 1 } else { v.to_bits() };
                assert_eq!(got[0][l], canon(sum), "lane {l} of {a:?} + {b:?}");
                assert_eq!(got[3][l], canon(x / y), "lane {l} of {a:?} / {b:?}");
                assert_eq!(got[5][l], canon(x.sqrt()));
                assert_eq!(got[11][l], if x < y { u32::MAX } else { 0 });
            }
        }
    }

    /// Every operation of the AVX2 eight lanes gives the bits of the portable ones, and the
    /// conversions between the widths agree too (on machines with AVX2).
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_single_lanes_are_the_portable_single_lanes() {
        use crate::lanes::{Avx2, Avx2F32};
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        for (a, b) in cases() {
            assert_eq!(ops::<PortableF32>(a, b), ops::<Avx2F32>(a, b), "a = {a:?}, b = {b:?}");
            let halves = |v: [f64; 8]| ([v[0], v[1], v[2], v[3]], [v[4], v[5], v[6], v[7]]);
            let ((al, ah), (bl, bh)) = (halves(a), halves(b));
            let canon = |v: [f32; 8]| v.map(|x| if x.is_nan() { u32::MAX - 1 } else { x.to_bits() });
            let p = Portable::narrow(Portable::from_array(al), Portable::from_array(ah));
            let q = Avx2::narrow(Avx2::from_array(al), Avx2::from_array(ah));
            assert_eq!(canon(p.to_array()), canon(q.to_array()));
            let (pm, qm) =
                (Portable::from_array(al).lt(Portable::from_array(bl)), Avx2::from_array(al).lt(Avx2::from_array(bl)));
            let (pm2, qm2) =
                (Portable::from_array(ah).lt(Portable::from_array(bh)), Avx2::from_array(ah).lt(Avx2::from_array(bh)));
            assert_eq!(Portable::narrow_mask(pm, pm2).to_bits(), Avx2::narrow_mask(qm, qm2).to_bits());
            let [pl, ph] = Portable::widen(p);
            let [ql, qh] = Avx2::widen(q);
            let wide = |v: [f64; 4]| v.map(|x| if x.is_nan() { u64::MAX - 1 } else { x.to_bits() });
            assert_eq!((wide(pl.to_array()), wide(ph.to_array())), (wide(ql.to_array()), wide(qh.to_array())));
        }
    }

    /// Records read as fields: the transpose, on both copies.
    #[test]
    fn records_are_read_field_by_field() {
        let rows: Vec<[f32; 8]> = (0..8).map(|l| core::array::from_fn(|k| (10 * l + k) as f32)).collect();
        let refs: [&[f32; 8]; 8] = core::array::from_fn(|l| &rows[(l * 3) % 8]);
        let want: [[f32; 8]; 8] = core::array::from_fn(|k| core::array::from_fn(|l| (10 * ((l * 3) % 8) + k) as f32));
        assert_eq!(PortableF32::from_records(refs).map(|v| v.0), want);
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            assert_eq!(crate::lanes::Avx2F32::from_records(refs).map(|v| v.to_array()), want);
        }
    }

    /// A mask survives the narrowing as all ones or zero per lane, in lane order.
    #[test]
    fn narrowed_masks_keep_their_lanes() {
        let lo = Portable::from_bits([u64::MAX, 0, u64::MAX, 0]);
        let hi = Portable::from_bits([0, 0, u64::MAX, u64::MAX]);
        assert_eq!(Portable::narrow_mask(lo, hi).to_bits(), [u32::MAX, 0, u32::MAX, 0, 0, 0, u32::MAX, u32::MAX]);
    }
}
