//! `[gas]`: an ideal gas instead of a liquid or a solid, for shocks and blasts (docs pages
//! `scene-files.md` §9 and `shocks.md`).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// `[gas]`: an ideal gas, `P = (γ − 1) ρ u`, with its energy equation: the blocks' density
/// and pressure (each block may give its own), and a point blast.
///
/// [docs: scene-files.md §9](sph-docs:scene-files.html#9-gases).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GasSpec {
    /// The ratio of specific heats γ (> 1; 1.4 for air, 5/3 for a monatomic gas).
    pub gamma: f64,
    /// The blocks' density ρ0 (> 0), unless a block gives its own `density`.
    pub rho0: f64,
    /// The blocks' pressure (≥ 0, default 0), unless a block gives its own `pressure`.
    #[serde(default)]
    pub pressure: f64,
    /// Gravity, one component per axis (default: none).
    #[serde(default)]
    pub gravity: Option<Vec<f64>>,
    /// A point blast: energy deposited at the start around a centre (default none).
    #[serde(default)]
    pub blast: Option<BlastSpec>,
}

/// `blast = { centre = [0, 0], energy = 1.0 }`: the energy `E` added to the internal
/// energy of the particles within `2h` of the centre, in proportion to `m W(r, h)` (the
/// scene's kernel in 2D and 3D, the ring kernel's Gaussian in r–z), as the Sedov studies
/// deposit it.
///
/// [docs: scene-files.md §9](sph-docs:scene-files.html#9-gases).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BlastSpec {
    /// The centre (in r–z a point of the axis, `[0, z]`: a spherical blast).
    pub centre: Vec<f64>,
    /// The energy E (> 0; in 2D per unit length out of the plane, in r–z the whole ball's).
    pub energy: f64,
}

/// `adaptive_h = { min = 0.5, max = 2.0 }`: each particle's smoothing length follows its
/// density after every step, `h = (h/dx) (m/ρ)^(1/d)` (in r–z the ring's
/// `h = (h/dx) √(m/(2π r ρ))`), kept between `min` and `max` times the initial `h`; or
/// `adaptive_h = { consistent = true }`: in 1D, 2D and 3D the same `h` computed with the
/// density it gives, at the current positions, iterated to `tolerance` inside every
/// evaluation (no bounds: the cell list follows the largest h).
///
/// [docs: scene-files.md §9](sph-docs:scene-files.html#9-gases).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveHSpec {
    /// The smallest h over the initial one (≥ 0, default 0: no floor; not with `consistent`).
    #[serde(default)]
    pub min: Option<f64>,
    /// The largest h over the initial one (≥ `min`, ≥ 1 unless the gas only compresses;
    /// default 2: the cell list's cells are sized for it; not with `consistent`).
    #[serde(default)]
    pub max: Option<f64>,
    /// Smoothing lengths consistent with their densities inside each evaluation (default
    /// false: set from the last step's densities, a step behind; with the viscosity switch
    /// that lag drives a grid-scale instability, docs shocks.md §5).
    #[serde(default)]
    pub consistent: bool,
    /// The largest relative change of any h in the consistent iteration's last pass (in
    /// (0, 1); default 1e-3, as `core/sod` runs it; with `consistent` only).
    #[serde(default)]
    pub tolerance: Option<f64>,
}

impl AdaptiveHSpec {
    /// The smallest h over the initial one.
    pub fn min(&self) -> f64 {
        self.min.unwrap_or(0.0)
    }
    /// The largest h over the initial one.
    pub fn max(&self) -> f64 {
        self.max.unwrap_or(2.0)
    }
    /// The consistent iteration's tolerance.
    pub fn tolerance(&self) -> f64 {
        self.tolerance.unwrap_or(1e-3)
    }
}
