//! The one dispatch of a run: the scene file's choices (dimension, kernel, viscosity,
//! density diffusion) become the types of a monomorphised solver, and a [`Job`] runs it.
//!
//! The choice is made once per run, so the hot loop is the one a Rust scene with the same
//! types compiles to: a term the file leaves out is `()` in the tuple, which adds nothing and
//! costs nothing. The combinations are 2 dimensions × 5 kernels × 3 viscosities × 3
//! diffusions = 90 instantiations in 2D and 3D, 2 viscosities × 2 diffusions = 4 in r–z
//! ([`crate::rz`]), 9 for solids ([`crate::solid`]) and 26 for gases ([`crate::gas`]), all
//! compiled into the `sph` binary
//! (docs page `scene-files.md`, "What the file chooses, and what it costs").

use crate::build::{Built, WallDim, build};
use crate::load::{Scene, SceneError};
use crate::snapshot_fields::StateArrays;
use crate::spec::{DiffusionModel, Dimension, KernelName, SceneFile};
use crate::validate::{At, Invalid};
use sph_core::eos::{EquationOfState, Tait};
use sph_core::glam::{DVec2, DVec3};
use sph_core::kernel::{CubicSpline, PairKernel, QuinticSpline, TruncatedGaussian, WendlandC2, WendlandC4};
use sph_core::material::Material;
use sph_core::terms::{
    Continuity, FourtakasDiffusion, MolteniColagrossiDiffusion, MonaghanViscosity, MorrisViscosity, PairTerm, Pressure,
    SigmaTwo,
};
use sph_core::{GhostSource, Liquid, Solver, Vector};
use sph_walls::{NoWallTension, WallBody, WallRepulsion, Walls};

/// The terms a scene file composes: continuity and the σ = 2 pressure gradient, the wall
/// terms (walls push, never pull; the repulsion guard), and the viscosity and diffusion it
/// chooses (`A` artificial viscosity, `L` laminar viscosity, `D` δ-SPH; `()` where it
/// chooses none).
///
/// [docs: scene-files.md §6](sph-docs:scene-files.html#6-what-the-file-chooses-and-what-it-costs).
pub type SceneTerms<A, L, D> =
    (Continuity<SigmaTwo>, Pressure<SigmaTwo, false>, NoWallTension<SigmaTwo>, WallRepulsion, A, L, D);

/// The solver of a scene.
///
/// [docs: scene-files.md §6](sph-docs:scene-files.html#6-what-the-file-chooses-and-what-it-costs).
pub type SceneSolver<V, K, A, L, D> = Solver<V, K, Tait, SceneTerms<A, L, D>, Walls<V>>;

/// A scene's solver and its other parts.
///
/// [docs: scene-files.md §6](sph-docs:scene-files.html#6-what-the-file-chooses-and-what-it-costs).
pub type SceneParts<V, K, A, L, D> = (SceneSolver<V, K, A, L, D>, Parts);

/// A term the scene may ask for, built from its file (`()`: it asks for none).
///
/// [docs: scene-files.md §6](sph-docs:scene-files.html#6-what-the-file-chooses-and-what-it-costs).
pub trait FromScene<V: Vector>: PairTerm<V> {
    /// The term with the file's coefficients.
    fn from_scene(s: &SceneFile, liquid: &Liquid<V>) -> Result<Self, Invalid>;
}

impl<V: Vector> FromScene<V> for () {
    fn from_scene(_s: &SceneFile, _liquid: &Liquid<V>) -> Result<Self, Invalid> {
        Ok(())
    }
}

fn viscosity() -> At {
    At::root().key("scheme").key("viscosity")
}

impl<V: Vector> FromScene<V> for MonaghanViscosity<false> {
    fn from_scene(s: &SceneFile, _liquid: &Liquid<V>) -> Result<Self, Invalid> {
        let v = &s.scheme.viscosity;
        MonaghanViscosity::new(v.alpha.unwrap_or(0.0), v.beta.unwrap_or(0.0))
            .or_else(|e| viscosity().fail(e.to_string()))
    }
}

impl<V: Vector> FromScene<V> for MorrisViscosity {
    fn from_scene(s: &SceneFile, _liquid: &Liquid<V>) -> Result<Self, Invalid> {
        MorrisViscosity::new(s.scheme.viscosity.nu.unwrap_or(0.0))
            .or_else(|e| viscosity().key("nu").fail(e.to_string()))
    }
}

fn diffusion() -> At {
    At::root().key("scheme").key("density_diffusion")
}

impl<V: Vector> FromScene<V> for MolteniColagrossiDiffusion {
    fn from_scene(s: &SceneFile, liquid: &Liquid<V>) -> Result<Self, Invalid> {
        MolteniColagrossiDiffusion::new(s.scheme.density_diffusion.delta, liquid.c0())
            .or_else(|e| diffusion().fail(e.to_string()))
    }
}

impl<V: Vector> FromScene<V> for FourtakasDiffusion<V> {
    fn from_scene(s: &SceneFile, liquid: &Liquid<V>) -> Result<Self, Invalid> {
        liquid.fourtakas(s.scheme.density_diffusion.delta).or_else(|e| diffusion().fail(e.to_string()))
    }
}

/// The walls of a scene as its solver holds them: a ghost source that still shows its wall
/// bodies (the output draws them where their motions put them). The Cartesian scenes' is
/// [`Walls`]; an r–z scene's is sph-axisym's `RingWalls` around them.
///
/// [docs: scene-files.md §6](sph-docs:scene-files.html#6-what-the-file-chooses-and-what-it-costs).
pub trait SceneWalls<V: Vector>: GhostSource<V> {
    /// The wall bodies, in the file's order.
    fn bodies(&self) -> &[WallBody<V>];
}

impl<V: Vector> SceneWalls<V> for Walls<V> {
    fn bodies(&self) -> &[WallBody<V>] {
        Walls::bodies(self)
    }
}

/// What a run does with its solver: called once, with the solver of the scene's types and
/// the rest of its built parts (walls' outlines, block counts).
///
/// [docs: scene-files.md §6](sph-docs:scene-files.html#6-what-the-file-chooses-and-what-it-costs).
pub trait Job {
    /// What it gives back.
    type Output;
    /// Runs.
    fn run<V: WallDim, K: PairKernel<V>, T: PairTerm<V>, G: SceneWalls<V>>(
        self,
        scene: &Scene,
        solver: Solver<V, K, Tait, T, G>,
        parts: Parts,
    ) -> Self::Output;
    /// Runs the solver of a scene of another medium, a solid's ([`crate::solid`]) or a
    /// gas's ([`crate::gas`]): its equation of state and material are the medium's
    /// (`parts.medium` says which), the rest as [`Job::run`].
    fn run_medium<V, K, E, T, G, M>(
        self,
        scene: &Scene,
        solver: Solver<V, K, E, T, G, M>,
        parts: Parts,
    ) -> Self::Output
    where
        V: WallDim,
        K: PairKernel<V>,
        E: EquationOfState,
        T: PairTerm<V>,
        G: SceneWalls<V>,
        M: Material<V, State: StateArrays<V>>;
}

/// What a scene is of: the table that gives its medium.
///
/// [docs: scene-files.md §6](sph-docs:scene-files.html#6-what-the-file-chooses-and-what-it-costs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Medium {
    /// `[liquid]`: the Tait liquid.
    Liquid,
    /// `[solid]`: the elastic–plastic solid.
    Solid,
    /// `[gas]`: the ideal gas.
    Gas,
}

impl Medium {
    /// The table's name.
    pub fn name(self) -> &'static str {
        match self {
            Medium::Liquid => "liquid",
            Medium::Solid => "solid",
            Medium::Gas => "gas",
        }
    }
}

/// The built parts of a scene besides the solver.
///
/// [docs: scene-files.md §6](sph-docs:scene-files.html#6-what-the-file-chooses-and-what-it-costs).
#[derive(Clone, Debug)]
pub struct Parts {
    /// Particles per block.
    pub counts: Vec<usize>,
    /// Each wall body's outlines (body frame).
    pub outlines: Vec<Vec<crate::build::Outline>>,
    /// The kernel's name.
    pub kernel: &'static str,
    /// The scene's medium.
    pub medium: Medium,
    /// How the smoothing lengths follow the density between steps (a gas's
    /// `scheme.adaptive_h`; none: fixed).
    pub smoothing: Option<crate::gas::SmoothingRule>,
}

/// Builds the scene's solver (its types from the file) and hands it to `job`.
///
/// [docs: scene-files.md §6](sph-docs:scene-files.html#6-what-the-file-chooses-and-what-it-costs).
pub fn dispatch<J: Job>(scene: &Scene, job: J) -> Result<J::Output, SceneError> {
    if scene.file.solid.is_some() {
        return crate::solid::dispatch(scene, job);
    }
    if scene.file.gas.is_some() {
        return crate::gas::dispatch(scene, job);
    }
    match scene.file.scene.dimension {
        // The validation refuses a 1D liquid (or solid) before it is built.
        Dimension::One => Err(scene.error(one_d_is_a_gas())),
        Dimension::Two => kernel::<DVec2, J>(scene, job),
        Dimension::Three => kernel::<DVec3, J>(scene, job),
        Dimension::Rz => crate::rz::dispatch(scene, job),
    }
}

/// What a 1D scene of a liquid or a solid is told.
pub(crate) fn one_d_is_a_gas() -> Invalid {
    Invalid {
        path: At::root().key("scene").key("dimension").0,
        message: "a 1D scene is a `[gas]` scene (a shock tube); liquids and solids run in 2D, 3D and r–z".into(),
    }
}

fn kernel<V: WallDim, J: Job>(scene: &Scene, job: J) -> Result<J::Output, SceneError> {
    match scene.file.scheme.kernel(scene.file.scene.dimension) {
        KernelName::CubicSpline => viscosities::<V, CubicSpline, J>(scene, job),
        KernelName::QuinticSpline => viscosities::<V, QuinticSpline, J>(scene, job),
        KernelName::WendlandC2 => viscosities::<V, WendlandC2, J>(scene, job),
        KernelName::WendlandC4 => viscosities::<V, WendlandC4, J>(scene, job),
        KernelName::Gaussian => viscosities::<V, TruncatedGaussian, J>(scene, job),
        // Validation refuses the ring kernel outside r–z.
        KernelName::Ring => Err(scene.error(Invalid {
            path: vec![],
            message: "the ring kernel is for r–z scenes (`dimension = \"rz\"`)".into(),
        })),
    }
}

fn viscosities<V: WallDim, K: sph_core::kernel::Kernel, J: Job>(
    scene: &Scene,
    job: J,
) -> Result<J::Output, SceneError> {
    let v = &scene.file.scheme.viscosity;
    match (v.alpha.is_some(), v.nu.is_some()) {
        (true, false) => diffusions::<V, K, MonaghanViscosity<false>, (), J>(scene, job),
        (false, _) => diffusions::<V, K, (), MorrisViscosity, J>(scene, job),
        (true, true) => diffusions::<V, K, MonaghanViscosity<false>, MorrisViscosity, J>(scene, job),
    }
}

fn diffusions<V, K, A, L, J>(scene: &Scene, job: J) -> Result<J::Output, SceneError>
where
    V: WallDim,
    K: sph_core::kernel::Kernel,
    A: FromScene<V>,
    L: FromScene<V>,
    J: Job,
{
    match scene.file.scheme.density_diffusion.model {
        DiffusionModel::None => go::<V, K, A, L, (), J>(scene, job),
        DiffusionModel::Molteni => go::<V, K, A, L, MolteniColagrossiDiffusion, J>(scene, job),
        DiffusionModel::Fourtakas => go::<V, K, A, L, FourtakasDiffusion<V>, J>(scene, job),
    }
}

/// The scene's solver with these types, and the job.
fn go<V, K, A, L, D, J>(scene: &Scene, job: J) -> Result<J::Output, SceneError>
where
    V: WallDim,
    K: sph_core::kernel::Kernel,
    A: FromScene<V>,
    L: FromScene<V>,
    D: FromScene<V>,
    J: Job,
{
    let (solver, parts) = scene_solver::<V, K, A, L, D>(scene)?;
    Ok(job.run(scene, solver, parts))
}

/// The wall guard force of a scene: its file's range and strength, by default `dx` and
/// `c0²/100`.
pub(crate) fn repulsion<V: Vector>(s: &SceneFile, liquid: &Liquid<V>) -> Result<WallRepulsion, Invalid> {
    let guard = s.scheme.wall_repulsion.as_ref();
    let range = guard.and_then(|g| g.range).unwrap_or(s.scheme.dx);
    let strength = guard.and_then(|g| g.strength).unwrap_or(0.01 * liquid.c0() * liquid.c0());
    WallRepulsion::new(range, strength).or_else(|x| At::root().key("scheme").key("wall_repulsion").fail(x.to_string()))
}

/// What a fluid scene's build says when it finds no liquid (the validation refuses such a
/// file before it is built).
pub(crate) fn no_liquid() -> Invalid {
    Invalid { path: vec![], message: "a fluid scene needs a `[liquid]` table".into() }
}

/// The solver of `scene` with the given types (the dispatch's last step, public so that a
/// benchmark can compare it with the same scene built in Rust).
///
/// [docs: scene-files.md §6](sph-docs:scene-files.html#6-what-the-file-chooses-and-what-it-costs).
pub fn scene_solver<V, K, A, L, D>(scene: &Scene) -> Result<SceneParts<V, K, A, L, D>, SceneError>
where
    V: WallDim,
    K: sph_core::kernel::Kernel,
    A: FromScene<V>,
    L: FromScene<V>,
    D: FromScene<V>,
{
    let Built { particles, counts, walls, outlines, liquid, config } = build::<V, K>(scene)?;
    let s = &scene.file;
    let e = |i: Invalid| scene.error(i);
    let liquid = liquid.ok_or_else(|| e(no_liquid()))?;
    let repulsion = repulsion(s, &liquid).map_err(e)?;
    let terms = (
        Continuity(SigmaTwo),
        Pressure::<SigmaTwo, false>(SigmaTwo),
        NoWallTension(SigmaTwo),
        repulsion,
        A::from_scene(s, &liquid).map_err(e)?,
        L::from_scene(s, &liquid).map_err(e)?,
        D::from_scene(s, &liquid).map_err(e)?,
    );
    let eos = liquid.tait().map_err(|x| e(Invalid { path: vec![], message: x.to_string() }))?;
    let solver = Solver::new(particles, config, eos, terms, walls)
        .map_err(|x| e(Invalid { path: vec![], message: x.to_string() }))?;
    let kernel = <K as sph_core::kernel::Kernel>::NAME;
    Ok((solver, Parts { counts, outlines, kernel, medium: Medium::Liquid, smoothing: None }))
}
