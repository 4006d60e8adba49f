//! An inline exponential for the ring kernel's hot loop (docs page `axisymmetric.md`, §2).
//!
//! Tang's table method: `e^x = 2^e · 2^{j/256} · e^r` with `x = (256e + j) ln2/256 + r`,
//! `|r| ≤ ln2/512`, `2^{j/256}` from a correctly rounded 256-entry table and `e^r` from its
//! degree-4 Taylor polynomial (truncation `|r|⁵/120 < 4e-17`). About 1 ulp, no call into libm,
//! so the compiler can overlap consecutive pairs; outside `|x| < 708` it defers to `f64::exp`
//! (overflow, underflow to subnormals and NaN handled there).

use crate::bessel::tables::EXP2_256;

/// `256/ln 2`.
const INV_L: f64 = 369.329_930_467_574_6;
/// `ln2/256` split (`L_HI` has 32 significant bits, so `k · L_HI` is exact for `|k| < 2^21`).
const L_HI: f64 = 0.002_707_606_174_226_384_6;
const L_LO: f64 = -1.640_982_450_266_048_7e-13;
/// `1.5 · 2^52`: adding it rounds to an integer held in the low mantissa bits.
const SHIFT: f64 = 6_755_399_441_055_744.0;

/// `e^x`, about 1 ulp (see the module docs).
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
    // Estrin: (1 + r) + r² (½ + r/6) + r⁴/24, a shorter dependency chain than Horner.
    let r2 = r * r;
    let p = (1.0 + r) + r2 * ((0.5 + r * (1.0 / 6.0)) + r2 * (1.0 / 24.0));
    let j = (k & 255) as usize;
    let e = k >> 8;
    let scaled = f64::from_bits((EXP2_256[j].to_bits() as i64 + (e << 52)) as u64);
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
}
