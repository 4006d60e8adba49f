//! An inline exponential for the ring kernel's hot loop (docs page `axisymmetric.md`, §2).
//!
//! Tang's table method: `e^x = 2^e · 2^{j/2048} · e^r` with `x = (2048e + j) ln2/2048 + r`,
//! `|r| ≤ ln2/4096`, `2^{j/2048}` from a correctly rounded 2048-entry table (16 KiB) and `e^r`
//! from its degree-3 Taylor polynomial (truncation `|r|⁴/24 < 3.5e-17`). About 1 ulp, no call
//! into libm,
//! so the compiler can overlap consecutive pairs; outside `|x| < 708` it defers to `f64::exp`
//! (overflow, underflow to subnormals and NaN handled there). The kernel's own [`exp_neg`]
//! (`e^{−q}`, `q ≥ 0`) has no branch at all: it floors the result at `e^{−708}`.

use crate::bessel::tables::EXP2_2048;
use sph_core::lanes::Real;

/// `2048/ln 2`.
const INV_L: f64 = 2_954.639_443_740_597;
/// `ln2/2048` split (`L_HI` has 32 significant bits, so `k · L_HI` is exact for `|k| < 2^21`,
/// which `|x| < 708` guarantees: `708 · 2048/ln2 < 2.1e6`).
const L_HI: f64 = 0.000_338_450_771_778_298_1;
const L_LO: f64 = -2.051_228_062_832_560_8e-14;
/// `1.5 · 2^52`: adding it rounds to an integer held in the low mantissa bits.
const SHIFT: f64 = 6_755_399_441_055_744.0;

/// `e^x`, about 1 ulp (see the module docs).
///
/// Derivation: [docs: axisymmetric.md §2](sph-docs:axisymmetric.html#2-bessel-functions-and-their-stable-evaluation).
#[inline(always)]
pub fn exp(x: f64) -> f64 {
    // Outside |x| < 708 (and for NaN) libm handles overflow, subnormals and NaN.
    if x.is_nan() || x.abs() >= 708.0 {
        return x.exp();
    }
    let t = x * INV_L + SHIFT;
    let k = (t.to_bits() as i64) - (SHIFT.to_bits() as i64);
    let kf = t - SHIFT;
    let r = (x - kf * L_HI) - kf * L_LO;
    // (1 + r) + r² (½ + r/6): two levels of multiply–add.
    let p = (1.0 + r) + (r * r) * (0.5 + r * (1.0 / 6.0));
    let j = (k & 2047) as usize;
    let e = k >> 11;
    let scaled = f64::from_bits((EXP2_2048[j].to_bits() as i64 + (e << 52)) as u64);
    scaled * p
}

/// `e^{−q}` for `q ≥ 0` (the kernel's `e^{−d²/h²}`) on every lane, about 1 ulp for `q <
/// 708`; for `q ≥ 708` it returns `e^{−708} ≈ 3.3e-308` (far beyond the kernel's cut, `q ≤
/// 16`), and NaN stays NaN. Branch-free: one `min` instead of the range check of [`exp`];
/// the table index and the exponent come from each lane's bits, so lane `l` has the bits
/// of the one-lane call.
///
/// Derivation: [docs: axisymmetric.md §2](sph-docs:axisymmetric.html#2-bessel-functions-and-their-stable-evaluation).
#[inline(always)]
pub fn exp_neg<S: Real>(q: S) -> S {
    // `if q > 708 { 708 } else { q }`: NaN passes through.
    let cap = S::splat(708.0);
    let q = q.gt(cap).select(cap, q);
    let t = S::splat(SHIFT) - q * S::splat(INV_L);
    let kf = t - S::splat(SHIFT);
    // −r = q + kf·ln2/2048 ∈ [−ln2/4096, ln2/4096]; e^r = 1 − m + m²/2 − m³/6, m = −r.
    let m = (q + kf * S::splat(L_HI)) + kf * S::splat(L_LO);
    let p = (S::splat(1.0) - m) + (m * m) * (S::splat(0.5) - m * S::splat(1.0 / 6.0));
    let tl = t.to_lanes();
    let scaled = S::from_fn(|l| {
        let k = tl[l].to_bits() as i64 - SHIFT.to_bits() as i64; // round(−q·2048/ln2) ≤ 0
        let (j, e) = ((k & 2047) as usize, k >> 11);
        f64::from_bits((EXP2_2048[j].to_bits() as i64).wrapping_add(e << 52) as u64)
    });
    scaled * p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_libm_to_two_ulp() {
        let mut worst = 0.0f64;
        for k in 0..200_001 {
            let x = -40.0 + 80.0 * k as f64 / 200_000.0;
            let (a, b) = (exp(x), x.exp());
            worst = worst.max((a - b).abs() / b);
        }
        assert!(worst < 4.5e-16, "worst relative difference {worst:e}");
        for x in [-707.9, 707.9, -1000.0, 1000.0, 0.0, -0.0, 1e-300] {
            let (a, b) = (exp(x), x.exp());
            assert!(a == b || (a - b).abs() <= 4.5e-16 * b, "{x}: {a} {b}");
        }
        assert!(exp(f64::NAN).is_nan());
        assert_eq!(exp(f64::NEG_INFINITY), 0.0);
    }

    #[test]
    fn exp_neg_matches_libm_to_two_ulp_and_floors_at_708() {
        let mut worst = 0.0f64;
        for k in 0..200_001 {
            let q = 40.0 * k as f64 / 200_000.0;
            let (a, b) = (exp_neg::<f64>(q), (-q).exp());
            worst = worst.max((a - b).abs() / b);
        }
        assert!(worst < 4.5e-16, "worst relative difference {worst:e}");
        for q in [0.0, 1e-300, 1e-8, 16.0, 700.0, 707.9] {
            let (a, b) = (exp_neg::<f64>(q), (-q).exp());
            assert!((a - b).abs() <= 4.5e-16 * b, "{q}: {a} {b}");
        }
        assert_eq!(exp_neg::<f64>(0.0), 1.0);
        for q in [708.0, 1000.0, f64::INFINITY] {
            assert_eq!(exp_neg::<f64>(q), exp_neg::<f64>(708.0));
            assert!(exp_neg::<f64>(q) > 0.0 && exp_neg::<f64>(q) < 4e-308);
        }
        assert!(exp_neg::<f64>(f64::NAN).is_nan());
    }
}
