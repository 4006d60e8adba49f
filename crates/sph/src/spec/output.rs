//! `[periodic]` and `[output]`: periodic axes, snapshots and probes (docs page
//! `scene-files.md` §2.6–2.7).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// `[periodic]`: periodic axes with their bounds.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PeriodicSpec {
    /// Lower bounds, one per axis (ignored on axes not listed in `axes`).
    pub min: Vec<f64>,
    /// Upper bounds.
    pub max: Vec<f64>,
    /// The periodic axes (0 = x, 1 = y, 2 = z).
    pub axes: Vec<usize>,
}

/// `[output]`.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Simulated time between snapshots (> 0; default end_time/50).
    #[serde(default)]
    pub interval: Option<f64>,
    /// Write a checkpoint with every this many snapshots (default 1: every snapshot).
    #[serde(default = "default_one")]
    pub checkpoint_every: u32,
    /// The time series' probes (a row per snapshot in `series.csv`).
    #[serde(default, rename = "probe")]
    pub probes: Vec<ProbeSpec>,
    /// The snapshots' point arrays (default all of them).
    #[serde(default)]
    pub fields: Option<Vec<FieldName>>,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self { interval: None, checkpoint_every: 1, probes: Vec::new(), fields: None }
    }
}

/// A point array of the snapshots.
///
/// [docs: scene-files.md §3](sph-docs:scene-files.html#3-output-what-paraview-opens).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum FieldName {
    /// The particle's id (its place in the blocks' order at the start).
    Id,
    /// Its block (0 for the first `[[block]]`).
    Block,
    /// The rank that holds it (distributed runs only).
    Rank,
    /// Velocity (3 components).
    Velocity,
    /// Speed.
    Speed,
    /// Density.
    Density,
    /// Pressure.
    Pressure,
    /// Specific internal energy u (a gas scene's).
    Energy,
    /// Mass (in r–z the whole ring's).
    Mass,
    /// Smoothing length h.
    SmoothingLength,
    /// A solid's stress and plastic strain: the deviatoric stress components (`s_xx`,
    /// `s_xy`, …; in r–z `s_xx` is S_rr, `s_xy` S_rz and `s_yy` S_zz), the von Mises
    /// equivalent stress `von_mises` of the whole 3D deviator (the out-of-plane and hoop
    /// components included) and the effective plastic strain `plastic_strain` (a fluid has
    /// none of these).
    Stress,
    /// The viscosity switch's per-particle α (a gas scene with `scheme.viscosity.switch`).
    Alpha,
}

fn default_one() -> u32 {
    1
}

/// `[[output.probe]]`: one column (or a few) of the time series.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ProbeSpec {
    /// The pressure at a point (the Shepard-normalised kernel interpolation of the fluid).
    Pressure {
        /// Column name.
        name: String,
        /// The point.
        at: Vec<f64>,
    },
    /// The velocity at a point (one column per component).
    Velocity {
        /// Column name (suffixed `_x`, `_y`, `_z`).
        name: String,
        /// The point.
        at: Vec<f64>,
    },
    /// The free-surface height at `x` (along the first axis): the highest fluid particle
    /// closer than `within` (default dx) to it.
    SurfaceHeight {
        /// Column name.
        name: String,
        /// The abscissa.
        x: f64,
        /// The window's half width (> 0, default dx).
        #[serde(default)]
        within: Option<f64>,
    },
    /// The front: the largest first coordinate of the fluid lower than `within` (default
    /// 2 dx) above the floor (the lowest fluid at the start, less half a spacing).
    Front {
        /// Column name.
        name: String,
        /// The band's height (> 0, default 2 dx).
        #[serde(default)]
        within: Option<f64>,
    },
    /// The force of the fluid on a wall body, `−∮ p n dA` over its surfaces (2D: per unit
    /// depth; r–z: the axial force on the body of revolution), and with `about` its torque
    /// about that point.
    WallForce {
        /// Column name (suffixed `_fx`, `_fy`, `_fz`, and `_torque` in 2D or `_tx`, `_ty`,
        /// `_tz` in 3D).
        name: String,
        /// The `[[wall]]` body's `name` (or `wall-N` for the N-th unnamed one).
        wall: String,
        /// The point the torque is taken about (none: no torque columns; not in r–z).
        #[serde(default)]
        about: Option<Vec<f64>>,
    },
    /// A profile of the medium's width along the last axis: in each of `layers` equal
    /// layers from `from` to `to` of the last coordinate, the largest distance of a
    /// particle from the last axis (r in r–z, x in 2D, √(x² + y²) in 3D; NaN where the
    /// layer is empty): a Taylor bar's radius against its height.
    Profile {
        /// Column name (suffixed `_0`, `_1`, … from the lowest layer).
        name: String,
        /// The bottom of the lowest layer.
        from: f64,
        /// The top of the highest layer (> `from`).
        to: f64,
        /// The number of layers (1 to 10,000).
        layers: usize,
    },
    /// The fluid's kinetic energy.
    KineticEnergy {
        /// Column name.
        name: String,
    },
}
