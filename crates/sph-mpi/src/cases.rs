//! The cases the distributed tests run on any number of ranks: a periodic Taylor–Green
//! vortex built here, and any scene file of the `sph` command whose choices the runner
//! compiles ([`scene`]).

use sph::build::Outline;
use sph::dispatch::{SceneSolver, scene_solver};
use sph::{Scene, SceneError};
use sph_core::eos::Tait;
use sph_core::glam::{DVec2, DVec3};
use sph_core::kernel::WendlandC2;
use sph_core::shifting::ParticleShifting;
use sph_core::terms::{AntuonoDiffusion, Continuity, FourtakasDiffusion, MonaghanViscosity, Pressure, SigmaTwo};
use sph_core::{Domain, NoGhosts, ParticleInit, Particles, Solver, SolverConfig, lattice};

/// The Taylor–Green case's terms: continuity, the σ = 2 pressure gradient, Monaghan's
/// viscosity and Antuono's δ-SPH (which reads the renormalised density gradients, so the
/// halo's pre-pass values are tested too).
///
/// Explained in [docs: distributed.md §5](sph-docs:distributed.html#5-determinism-and-failures).
pub type TaylorGreenTerms =
    (Continuity<SigmaTwo>, Pressure<SigmaTwo, false>, MonaghanViscosity<false>, AntuonoDiffusion);

/// The Taylor–Green case's solver.
///
/// Explained in [docs: distributed.md §5](sph-docs:distributed.html#5-determinism-and-failures).
pub type TaylorGreen = Solver<DVec2, WendlandC2, Tait, TaylorGreenTerms, NoGhosts>;

/// A Taylor–Green vortex (`u = sin 2πx cos 2πy`, `v = −cos 2πx sin 2πy`) on `side²`
/// particles of the periodic unit square, the lattice jittered by 10 % of its spacing;
/// Tait water with c0 = 10, re-sorted every 5 steps; with `shifting`, Lind et al.'s particle
/// shifting (A = 2) after every step.
///
/// Explained in [docs: distributed.md §5](sph-docs:distributed.html#5-determinism-and-failures).
pub fn taylor_green(side: usize, shifting: bool) -> sph_core::Result<TaylorGreen> {
    const TWO_PI: f64 = 2.0 * core::f64::consts::PI;
    let dx = 1.0 / side as f64;
    let mut x = lattice::regular(DVec2::ZERO, DVec2::ONE, dx)?;
    lattice::perturb(&mut x, dx, 0.1, 7);
    let init: Vec<_> = x
        .iter()
        .map(|&x| ParticleInit {
            x,
            v: DVec2::new((TWO_PI * x.x).sin() * (TWO_PI * x.y).cos(), -(TWO_PI * x.x).cos() * (TWO_PI * x.y).sin()),
            m: 1000.0 * dx * dx,
            rho: 1000.0,
            h: 1.3 * dx,
            u: 0.0,
        })
        .collect();
    let domain = Domain::periodic_box(DVec2::ZERO, DVec2::ONE)?;
    let shifting = if shifting { Some(ParticleShifting::new(2.0, 1.0 / 1.3)?) } else { None };
    let config = SolverConfig { domain, resort_interval: 5, shifting, ..SolverConfig::default() };
    let terms = (
        Continuity(SigmaTwo),
        Pressure::<_, false>(SigmaTwo),
        MonaghanViscosity::<false>::new(0.1, 0.0)?,
        AntuonoDiffusion::new(0.1, 10.0)?,
    );
    let eos = Tait::new(1000.0, 10.0, 7.0, 0.0)?;
    Solver::new(Particles::from_init(&init)?, config, eos, terms, NoGhosts)
}

/// The solver of a scene file with the choices of the shipped dam breaks (Wendland C2,
/// Monaghan's viscosity alone, Fourtakas's δ-SPH) in dimension `V`: the distributed runner
/// compiles these (each further choice is another solver to compile), and refuses the
/// others by name.
///
/// Explained in [docs: distributed.md §6](sph-docs:distributed.html#6-running-on-a-cluster).
pub type DamBreak<V> = SceneSolver<V, WendlandC2, MonaghanViscosity<false>, (), FourtakasDiffusion<V>>;

/// A scene's solver, in its dimension, with its walls' outlines (each body's, in its frame).
///
/// Explained in [docs: distributed.md §6](sph-docs:distributed.html#6-running-on-a-cluster).
pub enum SceneRun {
    /// A 2D scene.
    Two(DamBreak<DVec2>, Vec<Vec<Outline>>),
    /// A 3D scene.
    Three(DamBreak<DVec3>, Vec<Vec<Outline>>),
}

/// The solver of `scene`, if it makes the choices of [`DamBreak`].
///
/// Explained in [docs: distributed.md §6](sph-docs:distributed.html#6-running-on-a-cluster).
pub fn scene(scene: &Scene) -> Result<SceneRun, SceneError> {
    use sph::spec::{DiffusionModel, Dimension, KernelName};
    use sph::validate::{Invalid, PathSeg};
    let s = &scene.file;
    let v = &s.scheme.viscosity;
    let refused = [
        (!matches!(s.scheme.kernel, KernelName::WendlandC2), ["scheme", "kernel"], "\"wendland-c2\""),
        (v.alpha.is_none() || v.nu.is_some(), ["scheme", "viscosity"], "{ alpha = … } alone"),
        (
            !matches!(s.scheme.density_diffusion.model, DiffusionModel::Fourtakas),
            ["scheme", "density_diffusion"],
            "{ model = \"fourtakas\", … }",
        ),
    ];
    if let Some((_, key, wanted)) = refused.into_iter().find(|r| r.0) {
        return Err(scene.error(Invalid {
            path: key.iter().map(|k| PathSeg::Key((*k).into())).collect(),
            message: format!("sph-mpi runs the shipped dam breaks' choices so far; this key must be {wanted}"),
        }));
    }
    Ok(match s.scene.dimension {
        Dimension::Two => {
            let (solver, parts) = parts::<DVec2>(scene)?;
            SceneRun::Two(solver, parts.outlines)
        }
        Dimension::Three => {
            let (solver, parts) = parts::<DVec3>(scene)?;
            SceneRun::Three(solver, parts.outlines)
        }
    })
}

fn parts<V: sph::build::WallDim>(scene: &Scene) -> Result<(DamBreak<V>, sph::dispatch::Parts), SceneError> {
    scene_solver::<V, WendlandC2, MonaghanViscosity<false>, (), FourtakasDiffusion<V>>(scene)
}
