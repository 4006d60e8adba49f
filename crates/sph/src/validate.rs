//! The checks of a parsed scene that the types cannot say: ranges, vector lengths, finite
//! numbers, files that exist. Each failure names the key path ([`Invalid`]), which
//! [`crate::load`] turns into a line and a column.

use crate::spec::*;
use std::path::Path;

/// A step of a key path: a table key or an array index.
///
/// [docs: scene-files.md §5](sph-docs:scene-files.html#5-errors).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PathSeg {
    /// A key.
    Key(String),
    /// An index into an array.
    Index(usize),
}

/// A scene value that is not allowed: its key path and why.
///
/// [docs: scene-files.md §5](sph-docs:scene-files.html#5-errors).
#[derive(Clone, Debug, PartialEq)]
pub struct Invalid {
    /// Where.
    pub path: Vec<PathSeg>,
    /// Why.
    pub message: String,
}

/// The path being checked, and the error constructors.
///
/// [docs: scene-files.md §5](sph-docs:scene-files.html#5-errors).
pub struct At(pub Vec<PathSeg>);

impl At {
    /// The root of the scene.
    pub fn root() -> At {
        At(Vec::new())
    }
    /// The key `k` under this path.
    pub fn key(&self, k: &str) -> At {
        let mut p = self.0.clone();
        p.push(PathSeg::Key(k.into()));
        At(p)
    }
    /// Element `i` of the array at this path.
    pub fn index(&self, i: usize) -> At {
        let mut p = self.0.clone();
        p.push(PathSeg::Index(i));
        At(p)
    }
    /// The error `message` at this path.
    pub fn fail<T>(&self, message: impl Into<String>) -> Result<T, Invalid> {
        Err(Invalid { path: self.0.clone(), message: message.into() })
    }
    /// A finite number.
    pub fn finite(&self, v: f64) -> Result<f64, Invalid> {
        if v.is_finite() { Ok(v) } else { self.fail(format!("{v} is not a finite number")) }
    }
    /// A finite number > 0.
    pub fn positive(&self, v: f64) -> Result<f64, Invalid> {
        if v.is_finite() && v > 0.0 { Ok(v) } else { self.fail(format!("{v} must be a finite number > 0")) }
    }
    /// A finite number ≥ 0.
    pub fn non_negative(&self, v: f64) -> Result<f64, Invalid> {
        if v.is_finite() && v >= 0.0 { Ok(v) } else { self.fail(format!("{v} must be a finite number ≥ 0")) }
    }
    /// A vector of `dim` finite numbers.
    pub fn vector(&self, v: &[f64], dim: usize) -> Result<(), Invalid> {
        if v.len() != dim {
            return self.fail(format!("has {} components; a {dim}D scene needs {dim}", v.len()));
        }
        for (k, x) in v.iter().enumerate() {
            self.index(k).finite(*x)?;
        }
        Ok(())
    }
    /// A box `[min, max]` with `min < max` on every axis.
    pub fn boxed(&self, min: &[f64], max: &[f64], dim: usize) -> Result<(), Invalid> {
        self.key("min").vector(min, dim)?;
        self.key("max").vector(max, dim)?;
        for a in 0..dim {
            if min[a] >= max[a] {
                return self.key("max").index(a).fail(format!("{} must exceed min[{a}] = {}", max[a], min[a]));
            }
        }
        Ok(())
    }
    /// A unit vector of `dim` components.
    pub fn unit(&self, v: &[f64], dim: usize) -> Result<(), Invalid> {
        self.vector(v, dim)?;
        let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if (n - 1.0).abs() > 1e-9 { self.fail(format!("has length {n}; it must be a unit vector")) } else { Ok(()) }
    }
    /// An existing file relative to `dir`.
    pub fn file(&self, name: &str, dir: &Path) -> Result<(), Invalid> {
        if dir.join(name).is_file() { Ok(()) } else { self.fail(format!("no file `{}`", dir.join(name).display())) }
    }
}

/// Checks every value of `s` (`dir`: where relative file names are read from).
///
/// [docs: scene-files.md §5](sph-docs:scene-files.html#5-errors).
pub fn validate(s: &SceneFile, dir: &Path) -> Result<(), Invalid> {
    let root = At(Vec::new());
    let dim = s.scene.dimension.axes();
    let scene = root.key("scene");
    scene.key("end_time").positive(s.scene.end_time)?;
    if s.scene.threads == Some(0) {
        return scene.key("threads").fail("0 threads: give at least 1, or leave it out for all cores");
    }
    match (&s.liquid, &s.solid, &s.gas) {
        (Some(l), None, None) => {
            let liquid = root.key("liquid");
            liquid.key("rho0").positive(l.rho0)?;
            liquid.key("c0").positive(l.c0)?;
            liquid.key("gamma").positive(l.gamma)?;
            liquid.key("p0").finite(l.p0)?;
            if let Some(g) = &l.gravity {
                liquid.key("gravity").vector(g, dim)?;
            }
        }
        (None, Some(solid), None) => crate::solid::validate(s, solid)?,
        (None, None, Some(gas)) => crate::gas::validate(s, gas)?,
        (None, None, None) => {
            return root.fail("the scene has no medium: give a `[liquid]`, a `[solid]` or a `[gas]` table");
        }
        _ => {
            let second = if s.gas.is_some() { "gas" } else { "solid" };
            return root.key(second).fail("a scene is of one medium: give `[liquid]`, `[solid]` or `[gas]`, not both");
        }
    }
    if s.gas.is_none() {
        if s.scene.dimension == Dimension::One {
            return Err(crate::dispatch::one_d_is_a_gas());
        }
        let scheme = root.key("scheme");
        if s.scheme.conductivity.is_some() {
            return scheme
                .key("conductivity")
                .fail("the artificial conductivity diffuses a gas's internal energy: for `[gas]` scenes");
        }
        if s.scheme.adaptive_h.is_some() {
            return scheme.key("adaptive_h").fail(
                "smoothing lengths that follow the density are for `[gas]` scenes (a liquid's and a solid's density stays near its reference)",
            );
        }
        if s.scheme.viscosity.switch.is_some() {
            return scheme
                .key("viscosity")
                .key("switch")
                .fail("the viscosity switch is for `[gas]` scenes (their shocks; a liquid's or a solid's α is fixed)");
        }

        for (k, b) in s.blocks.iter().enumerate() {
            let at = root.key("block").index(k);
            if b.density.is_some() {
                return at.key("density").fail("a block's own density is for a `[gas]` scene (a liquid or a solid starts at its `rho0`, or hydrostatic)");
            }
            if b.pressure.is_some() {
                return at.key("pressure").fail("a block's own pressure is for a `[gas]` scene");
            }
            if b.spacing.is_some() {
                return at
                    .key("spacing")
                    .fail("a block's own spacing is for a `[gas]` scene (its particles' masses follow it)");
            }
        }
    }
    scheme(&root.key("scheme"), &s.scheme)?;
    let rz = s.scene.dimension == Dimension::Rz;
    match (rz, s.scheme.kernel(s.scene.dimension)) {
        (true, KernelName::Ring) => {}
        (false, KernelName::Ring) => {
            return root.key("scheme").key("kernel").fail("the ring kernel is for r–z scenes (`dimension = \"rz\"`)");
        }
        (true, k) => {
            return root.key("scheme").key("kernel").fail(format!(
                "`{}`: an r–z scene runs with the ring kernel (`ring`, the default there), the 3D Gaussian averaged over each ring",
                k.key()
            ));
        }
        (false, _) => {}
    }
    if rz {
        crate::rz::validate(s)?;
    }
    if s.blocks.is_empty() {
        return root.fail("the scene has no [[block]] of fluid");
    }
    for (k, b) in s.blocks.iter().enumerate() {
        block(&root.key("block").index(k), b, dim, dir)?;
        if b.clamped && s.solid.is_none() {
            return root.key("block").index(k).key("clamped").fail(
                "clamping holds a solid's particles (a cantilever's root); a liquid's fixed boundary is a [[wall]]",
            );
        }
    }
    for (k, w) in s.walls.iter().enumerate() {
        wall(&root.key("wall").index(k), w, dim, dir)?;
    }
    if let Some(p) = &s.periodic {
        let at = root.key("periodic");
        at.boxed(&p.min, &p.max, dim)?;
        if p.axes.is_empty() {
            return at.key("axes").fail("no periodic axis listed");
        }
        for (k, &a) in p.axes.iter().enumerate() {
            if a >= dim {
                return at.key("axes").index(k).fail(format!("axis {a} does not exist in a {dim}D scene"));
            }
        }
    }
    let out = root.key("output");
    if let Some(dt) = s.output.interval {
        out.key("interval").positive(dt)?;
    }
    if let Some(fields) = &s.output.fields
        && let Some(k) = fields.iter().position(|f| *f == FieldName::Energy)
        && s.gas.is_none()
    {
        return out.key("fields").index(k).fail("`energy` is a gas's internal energy: for `[gas]` scenes");
    }
    if let Some(fields) = &s.output.fields
        && let Some(k) = fields.iter().position(|f| *f == FieldName::Alpha)
        && s.scheme.viscosity.switch.is_none()
    {
        return out
            .key("fields")
            .index(k)
            .fail("`alpha` is the viscosity switch's per-particle α: give `scheme.viscosity.switch`");
    }
    if s.output.checkpoint_every == 0 {
        return out.key("checkpoint_every").fail("0: give at least 1");
    }
    for (k, p) in s.output.probes.iter().enumerate() {
        let at = out.key("probe").index(k);
        match p {
            ProbeSpec::Pressure { at: x, .. } | ProbeSpec::Velocity { at: x, .. } => at.key("at").vector(x, dim)?,
            ProbeSpec::SurfaceHeight { x, within, .. } => {
                at.key("x").finite(*x)?;
                if let Some(w) = within {
                    at.key("within").positive(*w)?;
                }
            }
            ProbeSpec::Front { within, .. } => {
                if let Some(w) = within {
                    at.key("within").positive(*w)?;
                }
            }
            ProbeSpec::KineticEnergy { .. } => {}
            ProbeSpec::Profile { from, to, layers, .. } => {
                at.key("from").finite(*from)?;
                at.key("to").finite(*to)?;
                if to <= from {
                    return at.key("to").fail(format!("{to} must lie above `from` = {from}"));
                }
                if !(1..=10_000).contains(layers) {
                    return at.key("layers").fail(format!("{layers}: give 1 to 10,000 layers"));
                }
            }
            ProbeSpec::WallForce { wall, about, .. } => {
                let names: Vec<String> = s
                    .walls
                    .iter()
                    .enumerate()
                    .map(|(k, w)| w.name.clone().unwrap_or_else(|| format!("wall-{k}")))
                    .collect();
                if !names.contains(wall) {
                    return at.key("wall").fail(format!("no [[wall]] is named `{wall}` (the walls: {names:?})"));
                }
                if let Some(c) = about {
                    if s.scene.dimension == Dimension::Rz {
                        return at.key("about").fail(
                            "an r–z body has no torque about any point (it is zero by symmetry): leave `about` out",
                        );
                    }
                    at.key("about").vector(c, dim)?;
                }
            }
        }
    }
    Ok(())
}

fn scheme(at: &At, s: &SchemeSpec) -> Result<(), Invalid> {
    at.key("dx").positive(s.dx)?;
    at.key("h_over_dx").positive(s.h_over_dx)?;
    at.key("cfl").positive(s.cfl)?;
    let v = at.key("viscosity");
    if s.viscosity.alpha.is_none() && s.viscosity.nu.is_none() {
        return v.fail("give `alpha` (artificial viscosity), `nu` (laminar viscosity) or both");
    }
    if let Some(a) = s.viscosity.alpha {
        v.key("alpha").non_negative(a)?;
    }
    if let Some(b) = s.viscosity.beta {
        if s.viscosity.alpha.is_none() {
            return v.key("beta").fail("β needs an artificial viscosity: give `alpha` too");
        }
        v.key("beta").non_negative(b)?;
    }
    if let Some(nu) = s.viscosity.nu {
        v.key("nu").non_negative(nu)?;
    }
    at.key("density_diffusion").key("delta").non_negative(s.density_diffusion.delta)?;
    if let Some(sh) = &s.shifting {
        at.key("shifting").key("a").non_negative(sh.a)?;
        at.key("shifting").key("max_fraction").positive(sh.max_fraction)?;
    }
    if let Some(r) = &s.wall_repulsion {
        let w = at.key("wall_repulsion");
        if let Some(x) = r.range {
            w.key("range").positive(x)?;
        }
        if let Some(x) = r.strength {
            w.key("strength").positive(x)?;
        }
    }
    Ok(())
}

fn block(at: &At, b: &BlockSpec, dim: usize, dir: &Path) -> Result<(), Invalid> {
    let shape = b.shape().or_else(|m| at.fail(m))?;
    if let Some(d) = b.spacing {
        at.key("spacing").positive(d)?;
    }
    let s = at.key(shape.key());
    match shape {
        BlockShape::Box(x) => s.boxed(&x.min, &x.max, dim)?,
        BlockShape::Sphere(x) => {
            s.key("centre").vector(&x.centre, dim)?;
            s.key("radius").positive(x.radius)?;
        }
        BlockShape::Cylinder(x) => {
            if dim < 2 {
                return s.fail(
                    "a cylinder block is 2D (an annulus) or 3D; a 1D block is a `box` or a `sphere` (an interval)",
                );
            }
            s.key("centre").vector(&x.centre, dim)?;
            s.key("radius").positive(x.radius)?;
            s.key("inner_radius").non_negative(x.inner_radius)?;
            if x.inner_radius >= x.radius {
                return s.key("inner_radius").fail(format!("{} must be below the radius {}", x.inner_radius, x.radius));
            }
            match (dim, x.length) {
                (3, Some(l)) => {
                    s.key("length").positive(l)?;
                }
                (3, None) => return s.fail("a 3D cylinder needs a `length` (along z)"),
                (_, Some(_)) => return s.key("length").fail("a 2D cylinder is an annulus and has no length"),
                _ => {}
            }
        }
        BlockShape::Polygon(x) => {
            if dim != 2 {
                return s.fail("a polygon block is 2D only");
            }
            if x.points.len() < 3 {
                return s.key("points").fail(format!("{} points: a polygon needs at least 3", x.points.len()));
            }
            for (k, p) in x.points.iter().enumerate() {
                s.key("points").index(k).vector(p, 2)?;
            }
        }
        BlockShape::Csv(x) => s.key("file").file(&x.file, dir)?,
    }
    match &b.velocity {
        None => {}
        Some(VelocitySpec::Uniform(v)) => at.key("velocity").vector(v, dim)?,
        Some(VelocitySpec::Radial(r)) => {
            at.key("velocity").key("radial").finite(r.radial)?;
            if let Some(c) = &r.centre {
                at.key("velocity").key("centre").vector(c, dim)?;
            }
        }
    }
    if let Some(d) = b.density {
        at.key("density").positive(d)?;
    }
    if let Some(p) = b.pressure {
        at.key("pressure").non_negative(p)?;
    }
    if let Some(Hydrostatic::Surface(h)) = b.hydrostatic {
        at.key("hydrostatic").finite(h)?;
    }
    if let Some(w) = &b.within {
        at.key("within").boxed(&w.min, &w.max, dim)?;
    }
    Ok(())
}

fn wall(at: &At, w: &WallSpec, dim: usize, dir: &Path) -> Result<(), Invalid> {
    let shape = w.shape().or_else(|m| at.fail(m))?;
    let s = at.key(shape.key());
    match shape {
        WallShape::Tank(x) | WallShape::Box(x) | WallShape::Obstacle(x) => s.boxed(&x.min, &x.max, dim)?,
        WallShape::Segment(x) => {
            if dim != 2 {
                return s.fail("a segment is a 2D wall");
            }
            s.key("a").vector(&x.a, 2)?;
            s.key("b").vector(&x.b, 2)?;
            s.key("normal").unit(&x.normal, 2)?;
            if x.a == x.b {
                return s.key("b").fail("the segment has zero length");
            }
        }
        WallShape::Polygon(x) => {
            if dim != 2 {
                return s.fail("a polygon wall is 2D");
            }
            if x.points.len() < 2 {
                return s.key("points").fail(format!("{} points: a polyline needs at least 2", x.points.len()));
            }
            for (k, p) in x.points.iter().enumerate() {
                s.key("points").index(k).vector(p, 2)?;
                if k > 0 && x.points[k - 1] == *p {
                    return s.key("points").index(k).fail("repeats the point before it");
                }
            }
        }
        WallShape::Circle(x) => {
            if dim < 2 {
                return s.fail("a circle is a 2D wall (a cylinder in 3D); a 1D wall is a `box`, a wall at each end");
            }
            s.key("centre").vector(&x.centre, dim)?;
            s.key("radius").positive(x.radius)?;
            match (dim, x.length) {
                (3, Some(l)) => {
                    s.key("length").positive(l)?;
                }
                (3, None) => return s.fail("a 3D circle is a cylinder along z and needs a `length`"),
                (_, Some(_)) => return s.key("length").fail("a 2D circle has no length"),
                _ => {}
            }
        }
    }
    let m = at.key("motion");
    match &w.motion {
        MotionSpec::Fixed => {}
        MotionSpec::Translation { velocity } | MotionSpec::Sliding { velocity } => {
            m.key("velocity").vector(velocity, dim)?
        }
        MotionSpec::Oscillation { amplitude, frequency, omega } => {
            m.key("amplitude").vector(amplitude, dim)?;
            angular_frequency(&m, *frequency, *omega)?;
        }
        MotionSpec::Rotation { centre, omega, axis } => {
            m.key("centre").vector(centre, dim)?;
            m.key("omega").finite(*omega)?;
            rotation_axis(&m, axis.as_deref(), dim)?;
        }
        MotionSpec::Roll { centre, amplitude, frequency, omega, axis } => {
            m.key("centre").vector(centre, dim)?;
            m.key("amplitude").finite(*amplitude)?;
            angular_frequency(&m, *frequency, *omega)?;
            rotation_axis(&m, axis.as_deref(), dim)?;
        }
        MotionSpec::Table { file } => m.key("file").file(file, dir)?,
    }
    Ok(())
}

/// ω from `frequency` (Hz) or `omega` (rad/s): exactly one of the two, > 0.
///
/// [docs: scene-files.md §5](sph-docs:scene-files.html#5-errors).
pub fn angular_frequency(at: &At, frequency: Option<f64>, omega: Option<f64>) -> Result<f64, Invalid> {
    match (frequency, omega) {
        (Some(f), None) => Ok(core::f64::consts::TAU * at.key("frequency").positive(f)?),
        (None, Some(w)) => at.key("omega").positive(w),
        (None, None) => at.fail("give `frequency` (Hz) or `omega` (rad/s)"),
        (Some(_), Some(_)) => at.key("omega").fail("give `frequency` or `omega`, not both"),
    }
}

fn rotation_axis(at: &At, axis: Option<&[f64]>, dim: usize) -> Result<(), Invalid> {
    match (dim, axis) {
        (1, _) => at.fail("a line has no rotation: a 1D wall translates, oscillates or follows a table"),
        (3, Some(a)) => at.key("axis").unit(a, 3),
        (3, None) => at.fail("a 3D rotation needs an `axis`"),
        (_, Some(_)) => at.key("axis").fail("a 2D rotation is about z and has no axis"),
        _ => Ok(()),
    }
}
