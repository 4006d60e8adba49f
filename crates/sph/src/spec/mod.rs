//! The scene file: what a TOML scene says, field by field (docs page `scene-files.md`).
//!
//! Every table rejects keys it does not know (`deny_unknown_fields`), so a misspelt key is an
//! error with its line and column, not a silently ignored setting. Vectors are arrays of as
//! many numbers as the scene has dimensions; [`crate::validate`] checks them and every range.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

mod blocks;
mod gas;
mod output;
mod solid;
mod walls;

pub use blocks::*;
pub use gas::*;
pub use output::*;
pub use solid::*;
pub use walls::*;

/// A whole scene file.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// Name, dimension, end time, threads.
    pub scene: SceneMeta,
    /// The liquid: reference density, sound speed, Tait exponent, gravity (a fluid scene).
    #[serde(default)]
    pub liquid: Option<LiquidSpec>,
    /// The solid: density, elastic moduli, plasticity (a solid scene, instead of `liquid`).
    #[serde(default)]
    pub solid: Option<SolidSpec>,
    /// The gas: ratio of specific heats, density, pressure, a blast (a gas scene, instead of
    /// `liquid`).
    #[serde(default)]
    pub gas: Option<GasSpec>,
    /// The discretisation and the physics terms.
    pub scheme: SchemeSpec,
    /// Blocks of fluid particles.
    #[serde(default, rename = "block")]
    pub blocks: Vec<BlockSpec>,
    /// Walls (rigid bodies of wall surfaces, moving or fixed).
    #[serde(default, rename = "wall")]
    pub walls: Vec<WallSpec>,
    /// Periodic axes.
    #[serde(default)]
    pub periodic: Option<PeriodicSpec>,
    /// What is written and when.
    #[serde(default)]
    pub output: OutputSpec,
}

impl SceneFile {
    /// The reference density of the scene's medium (its liquid's, its solid's or its gas's).
    pub fn rho0(&self) -> f64 {
        match (&self.liquid, &self.solid, &self.gas) {
            (Some(l), _, _) => l.rho0,
            (None, Some(s), _) => s.rho0,
            (None, None, Some(g)) => g.rho0,
            (None, None, None) => f64::NAN,
        }
    }
    /// The gravity the file gives its medium, and the table it is under.
    pub fn gravity(&self) -> (Option<&Vec<f64>>, &'static str) {
        match (&self.liquid, &self.solid, &self.gas) {
            (Some(l), _, _) => (l.gravity.as_ref(), "liquid"),
            (None, Some(s), _) => (s.gravity.as_ref(), "solid"),
            (None, None, Some(g)) => (g.gravity.as_ref(), "gas"),
            (None, None, None) => (None, "liquid"),
        }
    }
    /// The medium's reference sound speed: the liquid's c0, the solid's longitudinal wave
    /// speed (`ElasticModuli::longitudinal_speed`, what the time step uses), or the gas's
    /// largest initial `√(γ P/ρ)` over its blocks (before a blast).
    pub fn sound_speed(&self) -> f64 {
        match (&self.liquid, &self.solid, &self.gas) {
            (Some(l), _, _) => l.c0,
            (None, Some(s), _) => sph_core::eos::ElasticModuli::from_young_poisson(s.young, s.poisson)
                .map_or(f64::NAN, |m| m.longitudinal_speed(s.rho0)),
            (None, None, Some(g)) => self
                .blocks
                .iter()
                .map(|b| (g.gamma * b.pressure.unwrap_or(g.pressure) / b.density.unwrap_or(g.rho0)).sqrt())
                .fold(0.0, f64::max),
            (None, None, None) => f64::NAN,
        }
    }
}

/// `[scene]`.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SceneMeta {
    /// A name for the output and the log.
    pub name: String,
    /// One line on what the scene is.
    #[serde(default)]
    pub description: Option<String>,
    /// `"1d"` (gas scenes), `"2d"`, `"3d"` or `"rz"` (axisymmetric: the meridional
    /// half-plane, vectors `[r, z]`).
    pub dimension: Dimension,
    /// Simulated end time (> 0).
    pub end_time: f64,
    /// Rayon threads (default: all cores).
    #[serde(default)]
    pub threads: Option<usize>,
}

/// The scene's dimension.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
pub enum Dimension {
    /// One dimension (x): a gas scene's shock tube.
    #[serde(rename = "1d")]
    One,
    /// Two dimensions (x, y; gravity usually along −y).
    #[serde(rename = "2d")]
    Two,
    /// Three dimensions (x, y, z; gravity usually along −z).
    #[serde(rename = "3d")]
    Three,
    /// Axisymmetric: the meridional half-plane (r, z), r ≥ 0, each particle a ring about the
    /// z axis (Petschek–Libersky; gravity along −z only).
    #[serde(rename = "rz")]
    Rz,
}

impl Dimension {
    /// The number of axes.
    pub fn axes(self) -> usize {
        match self {
            Dimension::One => 1,
            Dimension::Two | Dimension::Rz => 2,
            Dimension::Three => 3,
        }
    }
}

/// `[liquid]`: a weakly compressible liquid with the Tait equation of state.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LiquidSpec {
    /// Reference density ρ0 (> 0).
    pub rho0: f64,
    /// Reference sound speed c0 (> 0); typically ten times the largest flow speed.
    pub c0: f64,
    /// Tait exponent γ (> 0; 7 for water).
    #[serde(default = "default_gamma")]
    pub gamma: f64,
    /// Background pressure P0.
    #[serde(default)]
    pub p0: f64,
    /// Gravity, one component per axis (default: none).
    #[serde(default)]
    pub gravity: Option<Vec<f64>>,
}

fn default_gamma() -> f64 {
    7.0
}

/// `[scheme]`: spacing, kernel, terms, integrator.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SchemeSpec {
    /// Particle spacing dx (> 0).
    pub dx: f64,
    /// Smoothing length over spacing, h/dx (> 0; 1.2–1.5 is usual).
    #[serde(default = "default_h_over_dx")]
    pub h_over_dx: f64,
    /// The kernel (default: Wendland C2 in 1D, 2D and 3D, the ring kernel in r–z, its only one).
    #[serde(default)]
    pub kernel: Option<KernelName>,
    /// Viscosity: Monaghan's artificial viscosity, Morris's laminar one, or both.
    pub viscosity: ViscositySpec,
    /// δ-SPH density diffusion (default: none).
    #[serde(default)]
    pub density_diffusion: DiffusionSpec,
    /// The wall guard force (Monaghan's repulsion from ghosts closer than `range`).
    #[serde(default)]
    pub wall_repulsion: Option<RepulsionSpec>,
    /// Particle shifting after each step (default none): Fickian shifting with
    /// anti-clustering, optionally with the free-surface treatment.
    #[serde(default)]
    pub shifting: Option<ShiftingSpec>,
    /// The integrator.
    #[serde(default)]
    pub integrator: IntegratorName,
    /// Acoustic CFL coefficient (> 0, default 0.25).
    #[serde(default = "default_cfl")]
    pub cfl: f64,
    /// Re-sort the fluid by cell every this many steps (0: never; default 10).
    #[serde(default = "default_resort")]
    pub resort_interval: u32,
    /// Price's artificial conductivity α_u of a gas's internal energy (≥ 0; 1 is his value;
    /// default none).
    #[serde(default)]
    pub conductivity: Option<f64>,
    /// Smoothing lengths that follow the density (a gas's; default: fixed).
    #[serde(default)]
    pub adaptive_h: Option<AdaptiveHSpec>,
}

fn default_h_over_dx() -> f64 {
    1.3
}

impl SchemeSpec {
    /// The kernel the scene runs with: the file's, or the default of its dimension.
    pub fn kernel(&self, dimension: Dimension) -> KernelName {
        self.kernel.unwrap_or(match dimension {
            Dimension::Rz => KernelName::Ring,
            Dimension::One | Dimension::Two | Dimension::Three => KernelName::WendlandC2,
        })
    }
}
fn default_cfl() -> f64 {
    0.25
}
fn default_resort() -> u32 {
    10
}

/// The kernels.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum KernelName {
    /// The cubic B-spline M4 (support 2h).
    CubicSpline,
    /// The quintic B-spline M6 (support 3h).
    QuinticSpline,
    /// Wendland C2 (support 2h), the default in 2D and 3D.
    WendlandC2,
    /// Wendland C4 (support 2h).
    WendlandC4,
    /// The Gaussian truncated at 3h.
    Gaussian,
    /// The Petschek–Libersky ring kernel (the 3D Gaussian averaged over a ring, cut at 4h):
    /// r–z scenes only, and their default.
    Ring,
}

impl KernelName {
    /// The name a scene file gives it.
    pub fn key(self) -> &'static str {
        match self {
            KernelName::CubicSpline => "cubic-spline",
            KernelName::QuinticSpline => "quintic-spline",
            KernelName::WendlandC2 => "wendland-c2",
            KernelName::WendlandC4 => "wendland-c4",
            KernelName::Gaussian => "gaussian",
            KernelName::Ring => "ring",
        }
    }
}

/// `viscosity = { alpha = …, nu = … }`: at least one of the two.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ViscositySpec {
    /// Monaghan's α (artificial viscosity, ≥ 0).
    #[serde(default)]
    pub alpha: Option<f64>,
    /// Monaghan's β (≥ 0, default 0).
    #[serde(default)]
    pub beta: Option<f64>,
    /// Kinematic viscosity ν of Morris's laminar term (≥ 0).
    #[serde(default)]
    pub nu: Option<f64>,
    /// Morris & Monaghan's switch (a gas's, in 1D, 2D and 3D): each particle's α moves
    /// between `alpha_min` and `alpha` (its largest), β staying `beta/alpha` times it
    /// (default: none, α fixed).
    #[serde(default)]
    pub switch: Option<SwitchSpec>,
}

/// `switch = { alpha_min = 0.1, decay = 0.1 }`: the per-particle viscosity α of Morris &
/// Monaghan (1997), `dα/dt = −(α − α_min) ℓ c/h + max(−∇·v, 0) (α_max − α)` with
/// `α_max` the viscosity's `alpha`; it starts at `alpha_min`.
///
/// [docs: scene-files.md §9](sph-docs:scene-files.html#9-gases).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SwitchSpec {
    /// The smallest α (≥ 0, below `alpha`; default 0.1).
    #[serde(default = "default_alpha_min")]
    pub alpha_min: f64,
    /// The decay constant ℓ (> 0; default 0.1: α relaxes over about ten smoothing lengths
    /// of sound travel).
    #[serde(default = "default_decay")]
    pub decay: f64,
}

fn default_alpha_min() -> f64 {
    0.1
}

fn default_decay() -> f64 {
    0.1
}

/// `density_diffusion = { model = …, delta = … }`.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DiffusionSpec {
    /// `"none"` (the default), `"molteni"` or `"fourtakas"` (hydrostatically consistent).
    #[serde(default)]
    pub model: DiffusionModel,
    /// δ (≥ 0, default 0.1).
    #[serde(default = "default_delta")]
    pub delta: f64,
}

fn default_delta() -> f64 {
    0.1
}

/// The δ-SPH variants.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum DiffusionModel {
    /// No density diffusion.
    #[default]
    None,
    /// Molteni & Colagrossi (2009).
    Molteni,
    /// Fourtakas et al. (2019): diffuses the dynamic part only.
    Fourtakas,
}

/// `wall_repulsion = { range = …, strength = … }`.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RepulsionSpec {
    /// Range r0 (> 0; default dx).
    #[serde(default)]
    pub range: Option<f64>,
    /// Strength D, an acceleration times a length (> 0; default 0.01 c0²).
    #[serde(default)]
    pub strength: Option<f64>,
}

/// `shifting = { a = 2.0, free_surface = true, … }`: Lind et al.'s Fickian shifting with
/// anti-clustering (docs page `shifting.md`).
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ShiftingSpec {
    /// Diffusion coefficient A (≥ 0, default 2).
    #[serde(default = "default_shift_a")]
    pub a: f64,
    /// Sun et al.'s free-surface treatment (no shift in a splash, shifts along the surface
    /// near it); default true, false for flows without a free surface.
    #[serde(default = "default_true")]
    pub free_surface: bool,
    /// Correct a shifted particle's velocity and density by their gradients (default true;
    /// without it shifting diffuses momentum).
    #[serde(default = "default_true")]
    pub correct_fields: bool,
    /// Largest shift per step as a fraction of h (> 0, default 0.1).
    #[serde(default = "default_max_fraction")]
    pub max_fraction: f64,
}

fn default_shift_a() -> f64 {
    2.0
}
fn default_true() -> bool {
    true
}
fn default_max_fraction() -> f64 {
    0.1
}

/// The integrators.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorName {
    /// Kick–drift–kick leapfrog (one evaluation a step), the default.
    #[default]
    Leapfrog,
    /// Midpoint predictor–corrector (two evaluations a step).
    PredictorCorrector,
}
