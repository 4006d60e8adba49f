//! `[[wall]]`: wall bodies, their shapes and motions (docs page `scene-files.md` §2.5).

use super::BoxSpec;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// `[[wall]]`: a rigid body of wall surfaces with one motion and one slip condition: exactly
/// one of `tank`, `box`, `obstacle`, `segment`, `polygon`, `circle`.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// A name (default `wall-N`).
    #[serde(default)]
    pub name: Option<String>,
    /// An open-topped tank `[min, max]`: floor and sides, fluid inside.
    #[serde(default)]
    pub tank: Option<BoxSpec>,
    /// A closed box `[min, max]`, fluid inside.
    #[serde(default, rename = "box")]
    pub box_: Option<BoxSpec>,
    /// An obstacle block `[min, max]`, fluid outside.
    #[serde(default)]
    pub obstacle: Option<BoxSpec>,
    /// A segment (2D).
    #[serde(default)]
    pub segment: Option<SegmentSpec>,
    /// A polyline (2D).
    #[serde(default)]
    pub polygon: Option<PolylineSpec>,
    /// A circle (2D) or a cylinder along z (3D).
    #[serde(default)]
    pub circle: Option<CircleSpec>,
    /// `"free"` (the default) or `"no-slip"`.
    #[serde(default)]
    pub slip: SlipName,
    /// The body's prescribed motion (default fixed).
    #[serde(default)]
    pub motion: MotionSpec,
}

impl WallSpec {
    /// The one shape the wall gives.
    pub fn shape(&self) -> Result<WallShape<'_>, String> {
        let mut given = Vec::new();
        if let Some(b) = &self.tank {
            given.push(WallShape::Tank(b));
        }
        if let Some(b) = &self.box_ {
            given.push(WallShape::Box(b));
        }
        if let Some(b) = &self.obstacle {
            given.push(WallShape::Obstacle(b));
        }
        if let Some(b) = &self.segment {
            given.push(WallShape::Segment(b));
        }
        if let Some(b) = &self.polygon {
            given.push(WallShape::Polygon(b));
        }
        if let Some(b) = &self.circle {
            given.push(WallShape::Circle(b));
        }
        match given.len() {
            1 => Ok(given.remove(0)),
            0 => Err("give the wall a shape: `tank`, `box`, `obstacle`, `segment`, `polygon` or `circle`".into()),
            n => Err(format!("{n} shapes given: a wall body has one (give several [[wall]] for more)")),
        }
    }
}

/// Tangential boundary condition.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum SlipName {
    /// Free slip.
    #[default]
    Free,
    /// No slip.
    NoSlip,
}

/// The shape of a wall body.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WallShape<'a> {
    /// `tank = { … }`.
    Tank(&'a BoxSpec),
    /// `box = { … }`.
    Box(&'a BoxSpec),
    /// `obstacle = { … }`.
    Obstacle(&'a BoxSpec),
    /// `segment = { … }`.
    Segment(&'a SegmentSpec),
    /// `polygon = { … }`.
    Polygon(&'a PolylineSpec),
    /// `circle = { … }`.
    Circle(&'a CircleSpec),
}

impl WallShape<'_> {
    /// The key the shape is given under.
    pub fn key(&self) -> &'static str {
        match self {
            WallShape::Tank(_) => "tank",
            WallShape::Box(_) => "box",
            WallShape::Obstacle(_) => "obstacle",
            WallShape::Segment(_) => "segment",
            WallShape::Polygon(_) => "polygon",
            WallShape::Circle(_) => "circle",
        }
    }
}

/// A segment from `a` to `b`, fluid on the side of `normal`.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SegmentSpec {
    /// First end.
    pub a: Vec<f64>,
    /// Second end.
    pub b: Vec<f64>,
    /// Unit normal towards the fluid.
    pub normal: Vec<f64>,
}

/// A polyline through `points`, fluid on its left (a counter-clockwise closed polygon: the
/// fluid inside) unless `fluid = "right"`.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PolylineSpec {
    /// Vertices, at least two.
    pub points: Vec<Vec<f64>>,
    /// Close the polyline back to the first vertex.
    #[serde(default)]
    pub closed: bool,
    /// `"left"` (default) or `"right"` of the direction of travel.
    #[serde(default)]
    pub fluid: Side,
}

/// A circle (2D) or a cylinder along z (3D, from `centre`, `length` long), the fluid inside
/// (a drum) or outside (an obstacle).
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CircleSpec {
    /// Centre (3D: of the base).
    pub centre: Vec<f64>,
    /// Radius (> 0).
    pub radius: f64,
    /// Fluid inside (default) or outside.
    #[serde(default = "default_true")]
    pub fluid_inside: bool,
    /// 3D: the length along z.
    #[serde(default)]
    pub length: Option<f64>,
}

fn default_true() -> bool {
    true
}

/// Which side of a polyline the fluid is on.
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Side {
    /// Left of the direction of travel.
    #[default]
    Left,
    /// Right of it.
    Right,
}

/// A body's prescribed motion (`motion = { kind = "…", … }`).
///
/// [docs: scene-files.md §2](sph-docs:scene-files.html#2-the-file-table-by-table).
#[derive(Clone, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum MotionSpec {
    /// It does not move.
    #[default]
    Fixed,
    /// Translation at constant velocity.
    Translation {
        /// Velocity.
        velocity: Vec<f64>,
    },
    /// A surface sliding along itself (a lid, a conveyor): the wall velocity is `velocity`,
    /// the geometry stays put.
    Sliding {
        /// Velocity.
        velocity: Vec<f64>,
    },
    /// Sinusoidal translation `x(t) = amplitude sin(ω t)`, `ω = 2π frequency` (or `omega`).
    Oscillation {
        /// Amplitude vector.
        amplitude: Vec<f64>,
        /// Frequency (Hz, > 0); or give `omega`.
        #[serde(default)]
        frequency: Option<f64>,
        /// Angular frequency ω (rad/s, > 0); or give `frequency`.
        #[serde(default)]
        omega: Option<f64>,
    },
    /// Rotation about `centre` (2D: about z; 3D: about `axis`) at constant angular velocity.
    Rotation {
        /// Centre of rotation.
        centre: Vec<f64>,
        /// Angular velocity (rad/s).
        omega: f64,
        /// 3D: the rotation axis (unit vector).
        #[serde(default)]
        axis: Option<Vec<f64>>,
    },
    /// Rolling `θ(t) = amplitude sin(ω t)` about `centre` (a sloshing tank, a flap),
    /// `ω = 2π frequency` (or `omega`).
    Roll {
        /// Centre of rotation.
        centre: Vec<f64>,
        /// Amplitude (rad).
        amplitude: f64,
        /// Frequency (Hz, > 0); or give `omega`.
        #[serde(default)]
        frequency: Option<f64>,
        /// Angular frequency ω (rad/s, > 0); or give `frequency`.
        #[serde(default)]
        omega: Option<f64>,
        /// 3D: the rotation axis (unit vector).
        #[serde(default)]
        axis: Option<Vec<f64>>,
    },
    /// Translation by a table of displacements, `t,dx,dy[,dz]` per line (CSV, relative to
    /// the scene file), interpolated linearly (velocity and acceleration of the pieces).
    Table {
        /// The file.
        file: String,
    },
}
