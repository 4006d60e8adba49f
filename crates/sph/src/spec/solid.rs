//! `[solid]`: an elastic or elastic–plastic solid instead of a liquid (docs page
//! `scene-files.md` §8 and `solids.md`).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// `[solid]`: a hypo-elastic solid (Jaumann rate) with the linear equation of state
/// `P = K (ρ/ρ0 − 1)`, J2 plasticity when it gives a yield stress or Johnson–Cook's
/// constants, and Gray, Monaghan & Swift's artificial stress when it asks for it.
///
/// [docs: scene-files.md §8](sph-docs:scene-files.html#8-solids).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SolidSpec {
    /// Reference density ρ0 (> 0).
    pub rho0: f64,
    /// Young's modulus E (> 0).
    pub young: f64,
    /// Poisson's ratio ν (−1 < ν < 0.5).
    pub poisson: f64,
    /// The initial yield stress σ_y0 of linear isotropic hardening (≥ 0; none: elastic
    /// unless `johnson_cook` is given).
    #[serde(default)]
    pub yield_stress: Option<f64>,
    /// The plastic hardening modulus H = dσ_y/dε_p (≥ 0; default 0, perfect plasticity).
    #[serde(default)]
    pub hardening_modulus: Option<f64>,
    /// The tangent modulus E_t of the bilinear stress–strain curve (0 ≤ E_t < E), instead
    /// of `hardening_modulus`: H = E E_t/(E − E_t).
    #[serde(default)]
    pub tangent_modulus: Option<f64>,
    /// Johnson–Cook's strain hardening σ_y = A + B ε_p^n, instead of `yield_stress`.
    #[serde(default)]
    pub johnson_cook: Option<JohnsonCookSpec>,
    /// Gray, Monaghan & Swift's artificial stress against the tensile instability (2D and
    /// 3D; default none).
    #[serde(default)]
    pub artificial_stress: Option<ArtificialStressSpec>,
    /// Gravity, one component per axis (default: none).
    #[serde(default)]
    pub gravity: Option<Vec<f64>>,
}

/// `johnson_cook = { a = …, b = …, n = … }` (SI units: Pa, Pa, 1).
///
/// [docs: scene-files.md §8](sph-docs:scene-files.html#8-solids).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct JohnsonCookSpec {
    /// The yield stress A (≥ 0).
    pub a: f64,
    /// The hardening coefficient B (≥ 0).
    pub b: f64,
    /// The hardening exponent n (≥ 0).
    pub n: f64,
}

/// `artificial_stress = { epsilon = 0.3, exponent = 4 }`.
///
/// [docs: scene-files.md §8](sph-docs:scene-files.html#8-solids).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ArtificialStressSpec {
    /// ε (0 < ε ≤ 1; 0.2–0.3 is Gray et al.'s choice).
    pub epsilon: f64,
    /// The exponent n of `f = (W(r)/W(Δp))^n` (≥ 1; default 4).
    #[serde(default = "default_exponent")]
    pub exponent: usize,
}

fn default_exponent() -> usize {
    4
}
