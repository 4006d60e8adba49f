//! Solid scenes (`[solid]` instead of `[liquid]`): the hypo-elastic J2 solid of sph-core
//! (`ElasticPlastic`) with the linear equation of state, its stress divergence, Monaghan's
//! artificial viscosity and, where the file asks, Gray, Monaghan & Swift's artificial stress;
//! in r–z the ring forms of sph-axisym (docs pages `scene-files.md` §8 and `solids.md`).
//!
//! The file's flow stress (none, linear hardening, Johnson–Cook) is one [`SceneFlow`] for
//! every solid scene: it is read once per particle in the material stage, never in the pair
//! pass, so it costs no solver instantiation; the kernel (cubic spline or Wendland C2 in 2D
//! and 3D, the ring kernel in r–z) and the artificial stress are types, 2 × 2 × 2 + 1 = 9
//! instantiations.

use crate::build::{Built, WallDim, build};
use crate::dispatch::{Job, Medium, Parts};
use crate::load::{Scene, SceneError};
use crate::spec::{Dimension, KernelName, ProbeSpec, SceneFile, SolidSpec};
use crate::validate::{At, Invalid};
use sph_axisym::{RingContinuity, RingKernel, RingMonaghanViscosity, RingStressDivergence, RingWalls};
use sph_core::eos::{ElasticModuli, LinearEos, SolidEos};
use sph_core::glam::{DVec2, DVec3};
use sph_core::kernel::{CubicSpline, Kernel, WendlandC2};
use sph_core::material::{ElasticPlastic, FlowStress, JohnsonCook, LinearHardening};
use sph_core::terms::{ArtificialStress, Continuity, MonaghanViscosity, PairTerm, SigmaTwo, StressDivergence};
use sph_core::{Solver, Vector};

/// A solid scene's flow stress: none (elastic), linear isotropic hardening, or Johnson–Cook's
/// strain hardening, as its `[solid]` table says.
///
/// [docs: scene-files.md §8](sph-docs:scene-files.html#8-solids).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SceneFlow {
    /// No yield stress given: the solid stays elastic (σ_y = ∞).
    Elastic,
    /// `yield_stress` with `hardening_modulus` or `tangent_modulus`.
    Linear(LinearHardening),
    /// `johnson_cook`.
    JohnsonCook(JohnsonCook),
}

impl FlowStress for SceneFlow {
    // An elastic file's flow stress is infinite: its return stops at the first comparison.
    const YIELDS: bool = true;
    #[inline]
    fn flow_stress(&self, plastic_strain: f64) -> f64 {
        match self {
            SceneFlow::Elastic => f64::INFINITY,
            SceneFlow::Linear(f) => f.flow_stress(plastic_strain),
            SceneFlow::JohnsonCook(f) => f.flow_stress(plastic_strain),
        }
    }
    #[inline]
    fn hardening_modulus(&self, plastic_strain: f64) -> f64 {
        match self {
            SceneFlow::Elastic => 0.0,
            SceneFlow::Linear(f) => f.hardening_modulus(plastic_strain),
            SceneFlow::JohnsonCook(f) => f.hardening_modulus(plastic_strain),
        }
    }
}

/// A solid scene's material.
///
/// [docs: scene-files.md §8](sph-docs:scene-files.html#8-solids).
pub type SceneSolid = ElasticPlastic<SceneFlow>;

/// A solid scene's equation of state: `P = K (ρ/ρ0 − 1)`, the longitudinal wave speed for
/// the time step.
///
/// [docs: scene-files.md §8](sph-docs:scene-files.html#8-solids).
pub type SolidEquation = SolidEos<LinearEos>;

/// The terms of a Cartesian solid scene: continuity, the stress divergence, Monaghan's
/// artificial viscosity and the artificial stress `S` (`()` where the file asks for none).
///
/// [docs: scene-files.md §8](sph-docs:scene-files.html#8-solids).
pub type SolidTerms<S> = (Continuity<SigmaTwo>, StressDivergence, MonaghanViscosity<false>, S);

/// The terms of an r–z solid scene: their ring forms (no ring artificial stress yet).
///
/// [docs: scene-files.md §8](sph-docs:scene-files.html#8-solids).
pub type RzSolidTerms = (RingContinuity, RingStressDivergence<false>, RingMonaghanViscosity<false>);

fn at_solid() -> At {
    At::root().key("solid")
}

/// The moduli of the file's solid.
fn moduli(s: &SolidSpec) -> Result<ElasticModuli, Invalid> {
    ElasticModuli::from_young_poisson(s.young, s.poisson).or_else(|e| {
        let key = if s.young.is_finite() && s.young > 0.0 { "poisson" } else { "young" };
        at_solid().key(key).fail(e.to_string())
    })
}

/// The file's flow stress.
///
/// [docs: scene-files.md §8](sph-docs:scene-files.html#8-solids).
pub fn flow(s: &SolidSpec) -> Result<SceneFlow, Invalid> {
    let at = at_solid();
    match (s.yield_stress, &s.johnson_cook) {
        (Some(_), Some(_)) => {
            at.key("johnson_cook").fail("give `yield_stress` (linear hardening) or `johnson_cook`, not both")
        }
        (None, Some(jc)) => {
            if s.hardening_modulus.is_some() || s.tangent_modulus.is_some() {
                let key = if s.hardening_modulus.is_some() { "hardening_modulus" } else { "tangent_modulus" };
                return at.key(key).fail("Johnson–Cook's hardening is its `b` and `n`: leave this out");
            }
            let f = JohnsonCook::new(jc.a, jc.b, jc.n).or_else(|e| at.key("johnson_cook").fail(e.to_string()))?;
            Ok(SceneFlow::JohnsonCook(f))
        }
        (Some(y), None) => {
            let h = match (s.hardening_modulus, s.tangent_modulus) {
                (Some(_), Some(_)) => {
                    return at.key("tangent_modulus").fail("give `hardening_modulus` or `tangent_modulus`, not both");
                }
                (Some(h), None) => h,
                (None, Some(t)) => {
                    if !(t.is_finite() && t >= 0.0 && t < s.young) {
                        return at
                            .key("tangent_modulus")
                            .fail(format!("{t}: the tangent modulus lies in [0, E) (E = {})", s.young));
                    }
                    // The bilinear curve's slope against the total strain, E_t, as the slope of
                    // σ_y against the plastic strain: H = E E_t/(E − E_t).
                    s.young * t / (s.young - t)
                }
                (None, None) => 0.0,
            };
            let key = if s.tangent_modulus.is_some() { "tangent_modulus" } else { "hardening_modulus" };
            let f = LinearHardening::new(y, h).or_else(|e| {
                let key = if y.is_finite() && y >= 0.0 { key } else { "yield_stress" };
                at.key(key).fail(e.to_string())
            })?;
            Ok(SceneFlow::Linear(f))
        }
        (None, None) => {
            if let Some(key) = [("hardening_modulus", s.hardening_modulus), ("tangent_modulus", s.tangent_modulus)]
                .iter()
                .find_map(|(k, v)| v.map(|_| *k))
            {
                return at.key(key).fail("hardening needs a `yield_stress` to harden from");
            }
            Ok(SceneFlow::Elastic)
        }
    }
}

/// The checks a solid scene needs: the solid's values, and the parts of a fluid scene it
/// has no use for refused by name (density diffusion, shifting, laminar viscosity, the wall
/// guard force, hydrostatic blocks, wall-force probes), the kernels it runs with.
///
/// [docs: scene-files.md §8](sph-docs:scene-files.html#8-solids).
pub fn validate(s: &SceneFile, solid: &SolidSpec) -> Result<(), Invalid> {
    let at = at_solid();
    at.key("rho0").positive(solid.rho0)?;
    moduli(solid)?;
    flow(solid)?;
    if let Some(a) = &solid.artificial_stress {
        if s.scene.dimension == Dimension::Rz {
            return at
                .key("artificial_stress")
                .fail("the artificial stress has no ring form yet: leave it out of an r–z solid");
        }
        // The term's own checks (0 < ε ≤ 1, n ≥ 1, the spacing inside the support) with the
        // file's kernel, so that a bad value is refused at load time.
        let dp_over_h = 1.0 / s.scheme.h_over_dx;
        let dim = s.scene.dimension.axes();
        let made = match s.scheme.kernel(s.scene.dimension) {
            KernelName::CubicSpline => {
                ArtificialStress::<CubicSpline>::new(a.epsilon, a.exponent, dp_over_h, dim).map(|_| ())
            }
            _ => ArtificialStress::<WendlandC2>::new(a.epsilon, a.exponent, dp_over_h, dim).map(|_| ()),
        };
        made.or_else(|e| at.key("artificial_stress").fail(e.to_string()))?;
    }
    if let Some(g) = &solid.gravity {
        at.key("gravity").vector(g, s.scene.dimension.axes())?;
    }
    let scheme = At::root().key("scheme");
    if s.scheme.viscosity.alpha.is_none() {
        return scheme
            .key("viscosity")
            .fail("a solid needs the artificial viscosity for its shocks: give `alpha` (1 is usual, with `beta = 2`)");
    }
    if s.scheme.viscosity.nu.is_some() {
        return scheme.key("viscosity").key("nu").fail("a solid has no laminar viscosity: its shear stress is elastic");
    }
    let unused = [
        (
            "density_diffusion",
            s.scheme.density_diffusion.model != crate::spec::DiffusionModel::None,
            "δ-SPH diffuses a liquid's density",
        ),
        (
            "shifting",
            s.scheme.shifting.is_some(),
            "shifting moves particles through a liquid; a solid's particles are its material",
        ),
        (
            "wall_repulsion",
            s.scheme.wall_repulsion.is_some(),
            "a solid meets its walls through their mirrored ghosts alone",
        ),
    ];
    if let Some((key, _, why)) = unused.iter().find(|u| u.1) {
        return scheme.key(key).fail(format!("not for a solid scene: {why}"));
    }
    let kernel = s.scheme.kernel(s.scene.dimension);
    if !matches!(kernel, KernelName::CubicSpline | KernelName::WendlandC2 | KernelName::Ring) {
        return scheme.key("kernel").fail(format!(
            "`{}`: a solid scene runs with `cubic-spline` or `wendland-c2` (the kernels its studies verify; docs solids.md)",
            kernel.key()
        ));
    }
    if s.blocks.iter().all(|b| b.clamped) {
        return At::root().key("block").index(0).key("clamped").fail("every block is clamped: nothing could move");
    }
    for (k, b) in s.blocks.iter().enumerate() {
        if b.hydrostatic.is_some() {
            return At::root()
                .key("block")
                .index(k)
                .key("hydrostatic")
                .fail("a solid starts at its reference density: leave `hydrostatic` out");
        }
    }
    for (k, p) in s.output.probes.iter().enumerate() {
        if matches!(p, ProbeSpec::WallForce { .. }) {
            return At::root().key("output").key("probe").index(k).fail(
                "the wall-force probe integrates a liquid's pressure; a solid's load includes its deviatoric stress, which it does not read",
            );
        }
    }
    Ok(())
}

/// An artificial stress a solid scene may ask for (`()`: none).
///
/// [docs: scene-files.md §8](sph-docs:scene-files.html#8-solids).
pub trait FromSolid<V: Vector>: PairTerm<V> {
    /// The term from the file.
    fn from_solid(s: &SceneFile) -> Result<Self, Invalid>;
}

impl<V: Vector> FromSolid<V> for () {
    fn from_solid(_s: &SceneFile) -> Result<Self, Invalid> {
        Ok(())
    }
}

impl<V: Vector, K: Kernel> FromSolid<V> for ArtificialStress<K> {
    fn from_solid(s: &SceneFile) -> Result<Self, Invalid> {
        let at = at_solid().key("artificial_stress");
        let Some(a) = s.solid.as_ref().and_then(|x| x.artificial_stress) else {
            return at.fail("missing");
        };
        ArtificialStress::new(a.epsilon, a.exponent, 1.0 / s.scheme.h_over_dx, V::DIM)
            .or_else(|e| at.fail(e.to_string()))
    }
}

/// The one dispatch of a solid scene: its dimension, kernel and artificial stress become the
/// solver's types.
///
/// [docs: scene-files.md §8](sph-docs:scene-files.html#8-solids).
pub fn dispatch<J: Job>(scene: &Scene, job: J) -> Result<J::Output, SceneError> {
    match scene.file.scene.dimension {
        Dimension::One => Err(scene.error(crate::dispatch::one_d_is_a_gas())),
        Dimension::Two => kernel::<DVec2, J>(scene, job),
        Dimension::Three => kernel::<DVec3, J>(scene, job),
        Dimension::Rz => {
            let (solver, parts) = rz_solid_solver(scene)?;
            Ok(job.run_medium(scene, solver, parts))
        }
    }
}

fn kernel<V: WallDim, J: Job>(scene: &Scene, job: J) -> Result<J::Output, SceneError> {
    match scene.file.scheme.kernel(scene.file.scene.dimension) {
        KernelName::CubicSpline => stress::<V, CubicSpline, J>(scene, job),
        // The validation refuses every other kernel.
        _ => stress::<V, WendlandC2, J>(scene, job),
    }
}

fn stress<V: WallDim, K: Kernel, J: Job>(scene: &Scene, job: J) -> Result<J::Output, SceneError> {
    let stress = scene.file.solid.as_ref().is_some_and(|s| s.artificial_stress.is_some());
    if stress {
        let (solver, parts) = solid_solver::<V, K, ArtificialStress<K>>(scene)?;
        Ok(job.run_medium(scene, solver, parts))
    } else {
        let (solver, parts) = solid_solver::<V, K, ()>(scene)?;
        Ok(job.run_medium(scene, solver, parts))
    }
}

/// A Cartesian solid scene's solver.
///
/// [docs: scene-files.md §8](sph-docs:scene-files.html#8-solids).
pub type SolidSolver<V, K, S> = Solver<V, K, SolidEquation, SolidTerms<S>, sph_walls::Walls<V>, SceneSolid>;

/// The r–z solid scene's solver.
///
/// [docs: scene-files.md §8](sph-docs:scene-files.html#8-solids).
pub type RzSolidSolver = Solver<DVec2, RingKernel, SolidEquation, RzSolidTerms, RingWalls, SceneSolid>;

/// The solid's equation of state and material.
fn material(scene: &Scene) -> Result<(SolidEquation, SceneSolid), SceneError> {
    let e = |i: Invalid| scene.error(i);
    let missing = || e(Invalid { path: vec![], message: "a solid scene needs a `[solid]` table".into() });
    let solid = scene.file.solid.as_ref().ok_or_else(missing)?;
    let moduli = moduli(solid).map_err(e)?;
    let whole = |m: String| e(Invalid { path: at_solid().0, message: m });
    let eos = SolidEos::<LinearEos>::linear(solid.rho0, moduli).map_err(|x| whole(x.to_string()))?;
    let material = ElasticPlastic::new(moduli.shear, flow(solid).map_err(e)?).map_err(|x| whole(x.to_string()))?;
    Ok((eos, material))
}

/// Monaghan's α and β of the file (the validation made sure it gives α).
fn viscosity(s: &SceneFile) -> (f64, f64) {
    let v = &s.scheme.viscosity;
    (v.alpha.unwrap_or(0.0), v.beta.unwrap_or(0.0))
}

/// The Cartesian solid solver of `scene` with the artificial stress `S` (public so that a
/// test can compare it with the same scene built in Rust).
///
/// [docs: scene-files.md §8](sph-docs:scene-files.html#8-solids).
pub fn solid_solver<V: WallDim, K: Kernel, S: FromSolid<V>>(
    scene: &Scene,
) -> Result<(SolidSolver<V, K, S>, Parts), SceneError> {
    let Built { particles, counts, walls, outlines, config, .. } = build::<V, K>(scene)?;
    let s = &scene.file;
    let e = |i: Invalid| scene.error(i);
    let (alpha, beta) = viscosity(s);
    let av = MonaghanViscosity::new(alpha, beta)
        .or_else(|x| At::root().key("scheme").key("viscosity").fail(x.to_string()))
        .map_err(e)?;
    let terms = (Continuity(SigmaTwo), StressDivergence, av, S::from_solid(s).map_err(e)?);
    let (eos, material) = material(scene)?;
    let solver = Solver::with_material(particles, config, eos, terms, walls, material)
        .map_err(|x| e(Invalid { path: vec![], message: x.to_string() }))?;
    Ok((solver, Parts { counts, outlines, kernel: <K as Kernel>::NAME, medium: Medium::Solid, smoothing: None }))
}

/// The r–z solid solver of `scene`.
///
/// [docs: scene-files.md §8](sph-docs:scene-files.html#8-solids).
pub fn rz_solid_solver(scene: &Scene) -> Result<(RzSolidSolver, Parts), SceneError> {
    let Built { particles, counts, walls, outlines, config, .. } = build::<DVec2, RingKernel>(scene)?;
    let s = &scene.file;
    let e = |i: Invalid| scene.error(i);
    let (alpha, beta) = viscosity(s);
    let av = RingMonaghanViscosity::new(alpha, beta)
        .or_else(|x| At::root().key("scheme").key("viscosity").fail(x.to_string()))
        .map_err(e)?;
    let terms = (RingContinuity, RingStressDivergence::<false>, av);
    let (eos, material) = material(scene)?;
    let walls =
        RingWalls::new(walls).map_err(|x| e(Invalid { path: At::root().key("wall").0, message: x.to_string() }))?;
    let solver = Solver::with_material(particles, config, eos, terms, walls, material)
        .map_err(|x| e(Invalid { path: vec![], message: x.to_string() }))?;
    Ok((solver, Parts { counts, outlines, kernel: "ring", medium: Medium::Solid, smoothing: None }))
}
