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
/// `h = (h/dx) √(m/(2π r ρ))`), kept between `min` and `max` times the initial `h`.
///
/// [docs: scene-files.md §9](sph-docs:scene-files.html#9-gases).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveHSpec {
    /// The smallest h over the initial one (≥ 0, default 0: no floor).
    #[serde(default)]
    pub min: f64,
    /// The largest h over the initial one (≥ `min`, ≥ 1 unless the gas only compresses;
    /// default 2: the cell list's cells are sized for it).
    #[serde(default = "default_max")]
    pub max: f64,
}

fn default_max() -> f64 {
    2.0
}
