//! `[[block]]`: the fluid's (or the solid's, or the gas's) particles: a shape on the lattice,
//! its initial velocity and, for a gas, its own density and pressure (docs page
//! `scene-files.md` §2.4).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// `[[block]]`: fluid particles on a regular lattice of spacing dx, cut to a shape: exactly
/// one of `box`, `sphere`, `cylinder`, `polygon`, `csv`.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BlockSpec {
    /// An axis-aligned box.
    #[serde(default, rename = "box")]
    pub box_: Option<BoxSpec>,
    /// A disk (2D) or a ball (3D).
    #[serde(default)]
    pub sphere: Option<SphereSpec>,
    /// A cylinder (3D, along z) or an annulus (2D).
    #[serde(default)]
    pub cylinder: Option<CylinderSpec>,
    /// A polygon (2D).
    #[serde(default)]
    pub polygon: Option<PolygonSpec>,
    /// Particles listed in a CSV file.
    #[serde(default)]
    pub csv: Option<CsvSpec>,
    /// Keep only the shape's lattice points inside this box (`{ min, max }`): a block cut
    /// by symmetry planes, as the quarter of a bar (default: the whole shape).
    #[serde(default)]
    pub within: Option<BoxSpec>,
    /// Initial velocity (default at rest): a vector, or radial from a centre.
    #[serde(default)]
    pub velocity: Option<VelocitySpec>,
    /// A gas block's density (> 0; default the gas's `rho0`).
    #[serde(default)]
    pub density: Option<f64>,
    /// A gas block's pressure (≥ 0; default the gas's `pressure`).
    #[serde(default)]
    pub pressure: Option<f64>,
    /// A gas block's own lattice spacing (> 0; default the scheme's `dx`): its particles'
    /// mass is `density × spacing^d` and their first h `h_over_dx × spacing`, so a block of
    /// density ρ at `dx (ρ0/ρ)^(1/d)` has the particles of equal mass a shock tube wants.
    #[serde(default)]
    pub spacing: Option<f64>,
    /// Hold the block's particles in place (a solid's clamped root, as of a cantilever):
    /// they stay in every sum, their acceleration is zero and their velocity stays zero.
    #[serde(default)]
    pub clamped: bool,
    /// Hydrostatic initial density below the free surface at this height (along the last
    /// axis, against gravity): `hydrostatic = 2.0`; `true` takes the block's top.
    #[serde(default)]
    pub hydrostatic: Option<Hydrostatic>,
}

impl BlockSpec {
    /// The one shape the block gives, or the key that is missing or repeated.
    pub fn shape(&self) -> Result<BlockShape<'_>, String> {
        let mut given = Vec::new();
        if let Some(b) = &self.box_ {
            given.push(BlockShape::Box(b));
        }
        if let Some(b) = &self.sphere {
            given.push(BlockShape::Sphere(b));
        }
        if let Some(b) = &self.cylinder {
            given.push(BlockShape::Cylinder(b));
        }
        if let Some(b) = &self.polygon {
            given.push(BlockShape::Polygon(b));
        }
        if let Some(b) = &self.csv {
            given.push(BlockShape::Csv(b));
        }
        match given.len() {
            1 => Ok(given.remove(0)),
            0 => Err("give the block a shape: `box`, `sphere`, `cylinder`, `polygon` or `csv`".into()),
            n => Err(format!("{n} shapes given: a block has one")),
        }
    }
}

/// `hydrostatic = true` (the block's top) or a height.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(untagged)]
pub enum Hydrostatic {
    /// `true`: the free surface at the block's top.
    Top(bool),
    /// The free surface's height.
    Surface(f64),
}

/// The shape of a block.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BlockShape<'a> {
    /// `box = { … }`.
    Box(&'a BoxSpec),
    /// `sphere = { … }`.
    Sphere(&'a SphereSpec),
    /// `cylinder = { … }`.
    Cylinder(&'a CylinderSpec),
    /// `polygon = { … }`.
    Polygon(&'a PolygonSpec),
    /// `csv = { … }`.
    Csv(&'a CsvSpec),
}

impl BlockShape<'_> {
    /// The key the shape is given under.
    pub fn key(&self) -> &'static str {
        match self {
            BlockShape::Box(_) => "box",
            BlockShape::Sphere(_) => "sphere",
            BlockShape::Cylinder(_) => "cylinder",
            BlockShape::Polygon(_) => "polygon",
            BlockShape::Csv(_) => "csv",
        }
    }
}

/// An axis-aligned box `[min, max]` (each side a whole number of spacings for a block).
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    /// Lower corner.
    pub min: Vec<f64>,
    /// Upper corner.
    pub max: Vec<f64>,
}

/// A disk (2D) or a ball (3D).
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SphereSpec {
    /// Centre.
    pub centre: Vec<f64>,
    /// Radius (> 0).
    pub radius: f64,
}

/// A cylinder (3D) along z, or an annulus (2D: the ring between two radii).
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CylinderSpec {
    /// Centre of the base (2D: the centre).
    pub centre: Vec<f64>,
    /// Outer radius (> 0).
    pub radius: f64,
    /// Inner radius (default 0: a full disk or cylinder).
    #[serde(default)]
    pub inner_radius: f64,
    /// 3D: the length along z (> 0).
    #[serde(default)]
    pub length: Option<f64>,
}

/// A polygon (2D), its vertices in order.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PolygonSpec {
    /// Vertices, at least three.
    pub points: Vec<Vec<f64>>,
}

/// Particles listed in a CSV file (`x,y[,z]` per line, header optional), relative to the
/// scene file.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CsvSpec {
    /// The file.
    pub file: String,
}

/// A block's initial velocity: `velocity = [u, v]` (one component per axis), or
/// `velocity = { radial = -1.0, centre = [0, 0] }`, a speed along the direction from the
/// centre (negative: towards it, as in Noh's implosion).
///
/// [docs: scene-files.md §2.4](sph-docs:scene-files.html#24-block-fluid-particles).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(untagged)]
pub enum VelocitySpec {
    /// One component per axis.
    Uniform(Vec<f64>),
    /// Along the direction from a centre.
    Radial(RadialVelocity),
}

/// `{ radial = …, centre = … }`.
///
/// [docs: scene-files.md §2.4](sph-docs:scene-files.html#24-block-fluid-particles).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RadialVelocity {
    /// The speed along `(x − c)/|x − c|` (any sign).
    pub radial: f64,
    /// The centre c (default the origin; in r–z a point of the axis).
    #[serde(default)]
    pub centre: Option<Vec<f64>>,
}
