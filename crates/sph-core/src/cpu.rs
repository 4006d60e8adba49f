//! Which copy of the lane passes runs: an explicit choice passed to every pass (faer's `Par`
//! style), not a process-global switch.
//!
//! Each lane pass is compiled three times: a baseline copy ([`crate::lanes::Portable`]
//! lanes, whatever the compiler's target gives), an AVX2 copy (one register per lane
//! vector, with the packed candidate fill) and, for the once-pass, an AVX-512 copy (the AVX2
//! copy's 256-bit operations in the encoding with 32 registers). All three do the same IEEE
//! operations, so they give the same bits; [`Simd`] says which may run, and the CPU's
//! features (checked once, cached by the standard library) which can.

/// The copies of the lane passes a solver may run ([`crate::SolverConfig::simd`]).
///
/// Explained in [docs: benchmarks.md, The hot path](sph-docs:benchmarks.html#the-hot-path).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Simd {
    /// The best copy the CPU supports: AVX-512, else AVX2, else the baseline.
    #[default]
    Auto,
    /// At most the AVX2 copy (the AVX-512 one is not used).
    Avx2,
    /// The baseline copy only.
    Baseline,
}

impl Simd {
    /// Whether a pass may run its AVX2 copy: allowed, and the CPU has AVX2, FMA and POPCNT.
    #[inline]
    pub fn avx2(self) -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            self != Simd::Baseline
                && std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
                && std::arch::is_x86_feature_detected!("popcnt")
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            false
        }
    }

    /// Whether a pass may run its AVX-512 copy: [`Simd::Auto`], the AVX2 copy can run, and
    /// the CPU also has AVX-512 F, VL, DQ and BW with BMI1, BMI2 and LZCNT. That copy does the
    /// same 256-bit operations as the AVX2 one; what it gains is the encoding: 32 vector
    /// registers instead of 16 (fewer spills in the pair arithmetic), mask registers for the
    /// selects, and the BMI forms of the index arithmetic.
    #[inline]
    pub fn avx512(self) -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            self == Simd::Auto
                && self.avx2()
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
}
