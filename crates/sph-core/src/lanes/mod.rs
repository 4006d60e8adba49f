//! The lane types every formula of the crate is written over: the floor below the neighbour
//! engine, the kernels and the terms.
//!
//! A kernel or a pair term is written once, as a function of a [`Real`] type: `f64` (one
//! lane, the scalar form), [`Portable`] (four f64 in an array, the baseline copy of a pass)
//! or the AVX2 type (four f64 in one register, only inside the AVX2 and AVX-512 copies of a
//! pass, which [`crate::cpu`] chooses at run time). Every implementation does the same IEEE
//! operations lane by lane, in the same order, so the scalar form and every copy of a pass
//! give the same bits by construction: there is one body per formula, and no copy to keep
//! in step with another.
//!
//! Masks are values of the same type, all ones or zero per lane ([`Real::select`]), so that
//! a branch in a formula is a select that packs.

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx2_single;
mod single;

#[cfg(target_arch = "x86_64")]
pub(crate) use avx2::Avx2;
#[cfg(target_arch = "x86_64")]
pub(crate) use avx2_single::Avx2F32;
use core::ops::{Add, Div, Mul, Neg, Sub};
pub use single::{PortableF32, SINGLE_LANES, Single};

/// Pairs per chunk of the lane passes (four f64: one AVX2 register, two SSE2 registers).
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
pub const LANES: usize = 4;

/// `[f(0), f(1), f(2), f(3)]`, in that order: what `core::array::from_fn` gives, written out
/// because that function is not always inlined into the SIMD copies of a pass (where it is
/// not, every lane gather becomes a call through its `try_trait::Wrapped` adaptor: 22% of the
/// 3D stress pass, `cargo xtask bench --only solid-step`).
#[inline(always)]
pub(crate) fn lanes_from_fn(mut f: impl FnMut(usize) -> f64) -> [f64; LANES] {
    [f(0), f(1), f(2), f(3)]
}

/// One value per lane of a chunk.
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
pub type Lane = [f64; LANES];

/// A vector per lane, component-wise: `c[a][l]` is component `a` of lane `l` (components
/// beyond the dimension are unused).
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
pub type LaneVector = [Lane; 3];

/// The lane mask of a condition: all ones when it holds, zero otherwise.
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[inline(always)]
pub fn lane_mask(cond: bool) -> u64 {
    0u64.wrapping_sub(u64::from(cond))
}

/// A real number in one or more lanes: what every kernel and pair term is written over.
///
/// The arithmetic operators work lane by lane. Comparisons return a mask in the same type
/// (all ones or zero per lane) for [`Real::select`]. `f64` is the one-lane implementation
/// (the scalar form of a formula); [`F64x4`] types are the four-lane ones of the passes.
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
pub trait Real:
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
    /// Number of lanes.
    const WIDTH: usize;
    /// One neighbour index per lane.
    type Index: Copy + core::fmt::Debug + Send + Sync + AsRef<[usize]>;
    /// Every lane `x`.
    fn splat(x: f64) -> Self;
    /// Lane `l` is `f(l)`.
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// Lane `l` (`l < WIDTH`).
    fn lane(self, l: usize) -> f64;
    /// Every lane at once, in an array of [`LANES`] (zero past `WIDTH`): one store where a
    /// loop over [`Real::lane`] would make one a lane.
    /// Only for types of at most [`LANES`] lanes (the eight f32 lanes refuse it).
    #[inline(always)]
    fn to_lanes(self) -> Lane {
        core::array::from_fn(|l| if l < Self::WIDTH { self.lane(l) } else { 0.0 })
    }
    /// The first `WIDTH` entries of `a` as lanes (at most [`LANES`] lanes, as `to_lanes`).
    #[inline(always)]
    fn from_lanes(a: &Lane) -> Self {
        Self::from_fn(|l| a[l])
    }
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
    /// Mask of `a ≠ b` (true where either is NaN).
    fn ne(self, b: Self) -> Self;
    /// Bitwise and (of masks, or of a mask and values).
    fn and(self, b: Self) -> Self;
    /// Bitwise or (of masks).
    fn or(self, b: Self) -> Self;
    /// `a` where the mask `self` is set, else `b`.
    fn select(self, a: Self, b: Self) -> Self;
    /// Whether any lane of the mask is set.
    fn any(self) -> bool;
    /// Whether lane `l` of the mask is set.
    #[inline(always)]
    fn is_set(self, l: usize) -> bool {
        self.lane(l).to_bits() != 0
    }
    /// `f` lane by lane: for the functions with no packed form (`exp`, `powf`), whose
    /// lanes get the bits of the scalar call.
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        Self::from_fn(|l| f(self.lane(l)))
    }
    /// Rows of a table of interleaved pairs, one a lane, as two vectors: lane `l` of the
    /// first is `rows[l][0]`, of the second `rows[l][1]` (entries past `WIDTH` unread).
    /// The AVX2 type loads each row whole and transposes, half the loads of two
    /// [`Real::from_fn`] (the ring kernel's Bessel tables, docs page `benchmarks.md`).
    /// At most [`LANES`] lanes, as `to_lanes`.
    #[inline(always)]
    fn from_rows(rows: &[&[f64; 2]; LANES]) -> [Self; 2] {
        [Self::from_fn(|l| rows[l][0]), Self::from_fn(|l| rows[l][1])]
    }
    /// `s[j[l]]` per lane.
    #[inline(always)]
    fn gather(s: &[f64], j: &Self::Index) -> Self {
        let j = j.as_ref();
        Self::from_fn(|l| s[j[l]])
    }
}

/// `x^n` by binary exponentiation (square, and multiply in at each set bit, from the lowest):
/// the products, in the order, that `f64::powi` with a constant exponent compiles to (LLVM
/// expands a constant `powi` so, and compiler-rt's `__powidf2` computes the same products),
/// so the bits are the same. Written out because a loop over lanes calling `powi` is not
/// vectorised (the intrinsic is expanded lane by lane, after the vectoriser has run), while
/// these multiplications are (test `kernel::tests::powi_is_the_runtime_powi`).
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[inline(always)]
pub fn powi<S: Real>(mut x: S, mut n: usize) -> S {
    let mut r = S::splat(1.0);
    loop {
        if n & 1 == 1 {
            r = r * x;
        }
        n >>= 1;
        if n == 0 {
            return r;
        }
        x = x * x;
    }
}

/// The mask value of a condition in f64 bits (all ones or zero).
#[inline(always)]
fn bit(c: bool) -> f64 {
    f64::from_bits(lane_mask(c))
}

impl Real for f64 {
    const WIDTH: usize = 1;
    type Index = [usize; 1];
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        f(0)
    }
    #[inline(always)]
    fn lane(self, _l: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn min_of(self, b: Self) -> Self {
        if self < b { self } else { b }
    }
    #[inline(always)]
    fn max_of(self, b: Self) -> Self {
        if self > b { self } else { b }
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn le(self, b: Self) -> Self {
        bit(self <= b)
    }
    #[inline(always)]
    fn lt(self, b: Self) -> Self {
        bit(self < b)
    }
    #[inline(always)]
    fn gt(self, b: Self) -> Self {
        bit(self > b)
    }
    #[inline(always)]
    fn ge(self, b: Self) -> Self {
        bit(self >= b)
    }
    #[inline(always)]
    fn ne(self, b: Self) -> Self {
        bit(self != b)
    }
    #[inline(always)]
    fn and(self, b: Self) -> Self {
        f64::from_bits(self.to_bits() & b.to_bits())
    }
    #[inline(always)]
    fn or(self, b: Self) -> Self {
        f64::from_bits(self.to_bits() | b.to_bits())
    }
    #[inline(always)]
    fn select(self, a: Self, b: Self) -> Self {
        let m = self.to_bits();
        f64::from_bits((a.to_bits() & m) | (b.to_bits() & !m))
    }
    #[inline(always)]
    fn any(self) -> bool {
        self.to_bits() != 0
    }
}

/// Four f64 lanes: the lane type of the passes' chunks (the baseline [`Portable`] and the
/// AVX2 register type).
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
pub trait F64x4: Real<Index = [usize; LANES]> {
    /// Whether this is the AVX2 copy of a pass, the one that may run the packed fill of
    /// the neighbour candidates: the other copy leaves that branch out (it could never take
    /// it, and compiling it there cost build time for nothing).
    const PACKED: bool;
    /// The lanes of `a`.
    fn from_array(a: Lane) -> Self;
    /// The lanes as an array.
    fn to_array(self) -> Lane;
    /// The mask of bit patterns `m` (all ones or zero per lane).
    fn from_bits(m: [u64; LANES]) -> Self;
    /// The lanes' bit patterns.
    fn to_bits(self) -> [u64; LANES];
    /// The eight f32 lanes of this copy of a pass (the single-precision pass,
    /// [`crate::terms::SinglePrecision`]).
    type Single: Single;
    /// Two chunks as one chunk of f32 lanes (`lo` first), each value rounded to nearest.
    fn narrow(lo: Self, hi: Self) -> Self::Single;
    /// Two masks as one mask of f32 lanes (all ones or zero per lane, as the inputs).
    fn narrow_mask(lo: Self, hi: Self) -> Self::Single;
    /// One chunk of f32 lanes as two chunks (`lo` first), exactly.
    fn widen(x: Self::Single) -> [Self; 2];
}

/// [`F64x4`] as an array: the baseline copy of a pass.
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
        Portable(self.0.map(|x| -x))
    }
}

impl Portable {
    /// `f(a, b)` of the one-lane implementation, lane by lane: the four-lane operations are
    /// the scalar ones, so their bits are.
    #[inline(always)]
    fn zip(self, b: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        Portable(core::array::from_fn(|l| f(self.0[l], b.0[l])))
    }
}

impl Real for Portable {
    const WIDTH: usize = LANES;
    type Index = [usize; LANES];
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Portable([x; LANES])
    }
    #[inline(always)]
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        Portable(lanes_from_fn(f))
    }
    #[inline(always)]
    fn lane(self, l: usize) -> f64 {
        self.0[l]
    }
    #[inline(always)]
    fn to_lanes(self) -> Lane {
        self.0
    }
    #[inline(always)]
    fn from_lanes(a: &Lane) -> Self {
        Portable(*a)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Portable(self.0.map(f64::sqrt))
    }
    #[inline(always)]
    fn min_of(self, b: Self) -> Self {
        self.zip(b, Real::min_of)
    }
    #[inline(always)]
    fn max_of(self, b: Self) -> Self {
        self.zip(b, Real::max_of)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Portable(self.0.map(f64::abs))
    }
    #[inline(always)]
    fn le(self, b: Self) -> Self {
        self.zip(b, Real::le)
    }
    #[inline(always)]
    fn lt(self, b: Self) -> Self {
        self.zip(b, Real::lt)
    }
    #[inline(always)]
    fn gt(self, b: Self) -> Self {
        self.zip(b, Real::gt)
    }
    #[inline(always)]
    fn ge(self, b: Self) -> Self {
        self.zip(b, Real::ge)
    }
    #[inline(always)]
    fn ne(self, b: Self) -> Self {
        self.zip(b, Real::ne)
    }
    #[inline(always)]
    fn and(self, b: Self) -> Self {
        self.zip(b, Real::and)
    }
    #[inline(always)]
    fn or(self, b: Self) -> Self {
        self.zip(b, Real::or)
    }
    #[inline(always)]
    fn select(self, a: Self, b: Self) -> Self {
        Portable(core::array::from_fn(|l| self.0[l].select(a.0[l], b.0[l])))
    }
    #[inline(always)]
    fn any(self) -> bool {
        self.0.iter().fold(0, |a, x| a | x.to_bits()) != 0
    }
}

impl F64x4 for Portable {
    const PACKED: bool = false;
    type Single = PortableF32;
    #[inline(always)]
    fn narrow(lo: Self, hi: Self) -> PortableF32 {
        let (lo, hi) = (lo.0.map(|x| x as f32), hi.0.map(|x| x as f32));
        PortableF32([lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]])
    }
    #[inline(always)]
    fn narrow_mask(lo: Self, hi: Self) -> PortableF32 {
        // The low 32 bits of each lane's pattern: all ones or zero, as the input.
        let (lo, hi) = (lo.to_bits().map(|b| b as u32), hi.to_bits().map(|b| b as u32));
        PortableF32::from_bits([lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]])
    }
    #[inline(always)]
    fn widen(x: PortableF32) -> [Self; 2] {
        let w = x.0.map(f64::from);
        [Portable([w[0], w[1], w[2], w[3]]), Portable([w[4], w[5], w[6], w[7]])]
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
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values that exercise the IEEE corners: signed zeros, infinities, NaN, subnormals.
    const VALUES: [f64; 12] =
        [0.0, -0.0, 1.0, -2.5, 1e-310, -1e-310, f64::INFINITY, f64::NEG_INFINITY, f64::NAN, 3.0e300, -7.25, 0.1];

    /// Every operation of a four-lane type, as bits (every NaN as one pattern: which NaN
    /// payload an operation with two NaN operands returns is not part of the contract).
    fn ops<S: Real>(a: [f64; 4], b: [f64; 4]) -> Vec<Vec<u64>> {
        let canon =
            |v: S| (0..S::WIDTH).map(move |l| v.lane(l)).map(|x| if x.is_nan() { u64::MAX - 1 } else { x.to_bits() });
        let bits = |v: S| (0..S::WIDTH).map(|l| v.lane(l).to_bits()).collect::<Vec<_>>();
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
            .map(|v| canon(v).collect())
            .chain(masks.into_iter().map(bits))
            .chain([vec![u64::from(m.any())]])
            .collect()
    }

    /// The one-lane operations, four times: what every four-lane type must give.
    fn scalar_ops(a: [f64; 4], b: [f64; 4]) -> Vec<Vec<u64>> {
        let lanes: Vec<Vec<Vec<u64>>> = (0..4).map(|l| ops::<f64>([a[l]; 4], [b[l]; 4])).collect();
        let any = u64::from((0..4).any(|l| a[l] < b[l]));
        (0..lanes[0].len())
            .map(|k| if k + 1 == lanes[0].len() { vec![any] } else { (0..4).map(|l| lanes[l][k][0]).collect() })
            .collect()
    }

    fn cases() -> impl Iterator<Item = ([f64; 4], [f64; 4])> {
        VALUES.iter().enumerate().flat_map(|(k, &a0)| {
            VALUES.iter().map(move |&b0| {
                ([a0, b0, VALUES[(k + 3) % VALUES.len()], -a0], [b0, a0, -b0, VALUES[(k + 5) % VALUES.len()]])
            })
        })
    }

    /// The portable four lanes are the one-lane (scalar) operations lane by lane, bit for bit.
    #[test]
    fn portable_lanes_are_the_scalar_lanes() {
        for (a, b) in cases() {
            assert_eq!(ops::<Portable>(a, b), scalar_ops(a, b), "a = {a:?}, b = {b:?}");
        }
    }

    /// The rows of a table as two vectors, on every lane type: the entries, in order.
    #[test]
    fn rows_are_read_lane_by_lane() {
        let t = [[1.0, -1.0], [2.0, -2.0], [3.0, -3.0], [4.0, -4.0], [5.0, -5.0]];
        let rows = [&t[3], &t[0], &t[4], &t[1]];
        fn lanes<S: Real>(rows: &[&[f64; 2]; LANES]) -> [Vec<f64>; 2] {
            let [a, b] = S::from_rows(rows);
            [(0..S::WIDTH).map(|l| a.lane(l)).collect(), (0..S::WIDTH).map(|l| b.lane(l)).collect()]
        }
        assert_eq!(lanes::<Portable>(&rows), [vec![4.0, 1.0, 5.0, 2.0], vec![-4.0, -1.0, -5.0, -2.0]]);
        assert_eq!(lanes::<f64>(&rows), [vec![4.0], vec![-4.0]]);
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            assert_eq!(lanes::<Avx2>(&rows), lanes::<Portable>(&rows));
        }
    }

    /// Every operation of the AVX2 type gives the bits of the portable one, lane by lane
    /// (on machines with AVX2; the passes never make the AVX2 type elsewhere).
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_lanes_are_the_portable_lanes() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        for (a, b) in cases() {
            assert_eq!(ops::<Portable>(a, b), ops::<Avx2>(a, b), "a = {a:?}, b = {b:?}");
        }
    }
}
