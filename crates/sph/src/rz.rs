//! Axisymmetric scenes (`dimension = "rz"`): the meridional half-plane `(r, z)`, each particle
//! a ring about the z axis, the Petschek–Libersky ring kernel, the r–z terms of sph-axisym and
//! its ring-mass wall ghosts (docs pages `scene-files.md` §7 and `axisymmetric.md`).
//!
//! The file's vectors are `[r, z]`; its blocks, walls and probes are those of a 2D scene drawn
//! in the half-plane `r ≥ 0`. What differs is checked here ([`validate`]) and composed here
//! ([`dispatch`]): the ring kernel is the only kernel, the artificial viscosity and the
//! density diffusion have their ring forms (no laminar viscosity, Molteni diffusion or particle
//! shifting yet),
//! gravity acts along z only, and only z may be periodic.

use crate::dispatch::{FromScene, Job, Parts, SceneWalls};
use crate::load::{Scene, SceneError};
use crate::spec::{BlockShape, DiffusionModel, SceneFile, WallShape};
use crate::validate::{At, Invalid};
use sph_axisym::{RingContinuity, RingFourtakasDiffusion, RingKernel, RingMonaghanViscosity, RingPressure, RingWalls};
use sph_core::glam::DVec2;
use sph_core::{Liquid, Solver};
use sph_walls::{WallBody, WallRepulsion};

/// The terms of an r–z scene: the ring continuity and pressure gradient (the hoop terms are
/// inside the ring kernel's gradients), the wall guard force, and the ring forms of the
/// artificial viscosity `A` and the δ-SPH diffusion `D` it chooses (`()` where it chooses
/// none).
///
/// [docs: scene-files.md §7](sph-docs:scene-files.html#7-axisymmetric-scenes).
pub type RzTerms<A, D> = (RingContinuity, RingPressure<false>, WallRepulsion, A, D);

impl SceneWalls<DVec2> for RingWalls {
    fn bodies(&self) -> &[WallBody<DVec2>] {
        self.walls().bodies()
    }
}

impl FromScene<DVec2> for RingMonaghanViscosity<false> {
    fn from_scene(s: &SceneFile, _liquid: &Liquid<DVec2>) -> Result<Self, Invalid> {
        let v = &s.scheme.viscosity;
        RingMonaghanViscosity::new(v.alpha.unwrap_or(0.0), v.beta.unwrap_or(0.0))
            .or_else(|e| At::root().key("scheme").key("viscosity").fail(e.to_string()))
    }
}

impl FromScene<DVec2> for RingFourtakasDiffusion {
    fn from_scene(s: &SceneFile, liquid: &Liquid<DVec2>) -> Result<Self, Invalid> {
        let d = s.scheme.density_diffusion.delta;
        RingFourtakasDiffusion::new(d, liquid.c0(), liquid.rho0(), liquid.gamma(), liquid.gravity().y)
            .or_else(|e| At::root().key("scheme").key("density_diffusion").fail(e.to_string()))
    }
}

/// The checks an r–z scene needs beyond a 2D one's (the ring kernel is checked with the
/// other kernels): every block, wall and probe at `r ≥ 0` (a sphere's half at `r < 0` is cut
/// away, it is a ball about the axis), gravity along z, z the only periodic axis, and the
/// terms that have a ring form.
///
/// [docs: scene-files.md §7](sph-docs:scene-files.html#7-axisymmetric-scenes).
pub fn validate(s: &SceneFile) -> Result<(), Invalid> {
    let root = At::root();
    let scheme = root.key("scheme");
    if s.scheme.viscosity.nu.is_some() {
        return scheme.key("viscosity").key("nu").fail(
            "an r–z scene has no laminar viscosity yet (Morris's term has no ring form here); give the artificial viscosity `alpha`",
        );
    }
    if s.scheme.density_diffusion.model == DiffusionModel::Molteni {
        return scheme.key("density_diffusion").key("model").fail(
            "an r–z scene diffuses density with `fourtakas` (its ring form) or `none`; `molteni` has no ring form here",
        );
    }
    if s.scheme.shifting.is_some() {
        return scheme.key("shifting").fail(
            "particle shifting has no verified ring form yet (its concentration gradient and anti-clustering term are Cartesian); leave it out of an r–z scene",
        );
    }
    if let (Some(g), table) = s.gravity()
        && g[0] != 0.0
    {
        return root
            .key(table)
            .key("gravity")
            .index(0)
            .fail(format!("{}: gravity in r–z acts along z only (a radial body force is not axisymmetric)", g[0]));
    }
    if let Some(p) = &s.periodic
        && let Some(k) = p.axes.iter().position(|&a| a == 0)
    {
        return root.key("periodic").key("axes").index(k).fail("r (axis 0) cannot be periodic; z (axis 1) can");
    }
    let radius = |at: &At, r: f64| {
        if r < 0.0 { at.fail(format!("r = {r} < 0: an r–z scene lies at r ≥ 0")) } else { Ok(()) }
    };
    let radii = |at: &At, points: &[Vec<f64>]| -> Result<(), Invalid> {
        for (j, p) in points.iter().enumerate() {
            radius(&at.key("points").index(j).index(0), p[0])?;
        }
        Ok(())
    };
    for (k, b) in s.blocks.iter().enumerate() {
        let at = root.key("block").index(k);
        match b.shape().or_else(|m| at.fail(m))? {
            BlockShape::Box(x) => radius(&at.key("box").key("min").index(0), x.min[0])?,
            BlockShape::Polygon(x) => radii(&at.key("polygon"), &x.points)?,
            BlockShape::Sphere(x) => radius(&at.key("sphere").key("centre").index(0), x.centre[0])?,
            BlockShape::Cylinder(_) => {
                return at.key("cylinder").fail(
                    "in r–z a block is its meridional section: a `box` is a cylinder or a tube about the axis, a `sphere` a ball (or a torus off the axis), or give a `polygon`",
                );
            }
            // Checked per point as the block is built.
            BlockShape::Csv(_) => {}
        }
        if let Some(crate::spec::VelocitySpec::Radial(v)) = &b.velocity
            && let Some(c) = &v.centre
            && c[0] != 0.0
        {
            return at.key("velocity").key("centre").index(0).fail(format!(
                "r = {}: a radial velocity in r–z points from a centre on the axis (r = 0); off it the flow is not axisymmetric",
                c[0]
            ));
        }
    }
    for (k, w) in s.walls.iter().enumerate() {
        let at = root.key("wall").index(k);
        let shape = w.shape().or_else(|m| at.fail(m))?;
        match shape {
            WallShape::Tank(x) | WallShape::Box(x) | WallShape::Obstacle(x) => {
                radius(&at.key(shape.key()).key("min").index(0), x.min[0])?
            }
            WallShape::Segment(x) => {
                radius(&at.key("segment").key("a").index(0), x.a[0])?;
                radius(&at.key("segment").key("b").index(0), x.b[0])?;
            }
            WallShape::Polygon(x) => radii(&at.key("polygon"), &x.points)?,
            WallShape::Circle(x) => {
                let at = at.key("circle").key("centre").index(0);
                radius(&at, x.centre[0])?;
                if x.centre[0] > 0.0 && x.centre[0] < x.radius {
                    return at.fail(format!(
                        "a circle about r = {} crosses the axis (radius {}): centre it on the axis (a sphere) or keep it at r ≥ its radius (a torus)",
                        x.centre[0], x.radius
                    ));
                }
            }
        }
    }
    for (k, p) in s.output.probes.iter().enumerate() {
        if let crate::spec::ProbeSpec::Pressure { at: x, .. } | crate::spec::ProbeSpec::Velocity { at: x, .. } = p {
            radius(&root.key("output").key("probe").index(k).key("at").index(0), x[0])?;
        }
    }
    Ok(())
}

/// The one dispatch of an r–z scene: its viscosity and diffusion become the solver's types
/// (2 × 2 instantiations), the ring kernel and `RingWalls` are fixed.
///
/// [docs: scene-files.md §7](sph-docs:scene-files.html#7-axisymmetric-scenes).
pub fn dispatch<J: Job>(scene: &Scene, job: J) -> Result<J::Output, SceneError> {
    let alpha = scene.file.scheme.viscosity.alpha.is_some();
    match (alpha, scene.file.scheme.density_diffusion.model) {
        (true, DiffusionModel::Fourtakas) => go::<RingMonaghanViscosity<false>, RingFourtakasDiffusion, J>(scene, job),
        (true, _) => go::<RingMonaghanViscosity<false>, (), J>(scene, job),
        (false, DiffusionModel::Fourtakas) => go::<(), RingFourtakasDiffusion, J>(scene, job),
        (false, _) => go::<(), (), J>(scene, job),
    }
}

/// The r–z solver of a scene with these terms.
///
/// [docs: scene-files.md §7](sph-docs:scene-files.html#7-axisymmetric-scenes).
pub type RzSolver<A, D> = Solver<DVec2, RingKernel, sph_core::eos::Tait, RzTerms<A, D>, RingWalls>;

fn go<A: FromScene<DVec2>, D: FromScene<DVec2>, J: Job>(scene: &Scene, job: J) -> Result<J::Output, SceneError> {
    let (solver, parts) = rz_solver::<A, D>(scene)?;
    Ok(job.run(scene, solver, parts))
}

/// The r–z solver of `scene` with the terms `A`, `D` (the dispatch's last step, public so
/// that a test can compare it with the same scene built in Rust).
///
/// [docs: scene-files.md §7](sph-docs:scene-files.html#7-axisymmetric-scenes).
pub fn rz_solver<A: FromScene<DVec2>, D: FromScene<DVec2>>(
    scene: &Scene,
) -> Result<(RzSolver<A, D>, Parts), SceneError> {
    let crate::build::Built { particles, counts, walls, outlines, liquid, config } =
        crate::build::build::<DVec2, RingKernel>(scene)?;
    let s = &scene.file;
    let e = |i: Invalid| scene.error(i);
    let whole = |m: String| e(Invalid { path: vec![], message: m });
    let liquid = liquid.ok_or_else(|| e(crate::dispatch::no_liquid()))?;
    let repulsion = crate::dispatch::repulsion(s, &liquid).map_err(e)?;
    let terms = (
        RingContinuity,
        RingPressure::<false>,
        repulsion,
        A::from_scene(s, &liquid).map_err(e)?,
        D::from_scene(s, &liquid).map_err(e)?,
    );
    let eos = liquid.tait().map_err(|x| whole(x.to_string()))?;
    let walls =
        RingWalls::new(walls).map_err(|x| e(Invalid { path: At::root().key("wall").0, message: x.to_string() }))?;
    let solver = Solver::new(particles, config, eos, terms, walls).map_err(|x| whole(x.to_string()))?;
    let medium = crate::dispatch::Medium::Liquid;
    Ok((solver, Parts { counts, outlines, kernel: "ring", medium, smoothing: None }))
}
