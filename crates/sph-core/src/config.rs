//! Everything about a run that is not a type: the solver's configuration and its parts.
//!
//! A scene's types (dimension, kernel, equation of state, terms, ghost source, material) are
//! chosen once, at compile time; these values are read at run time. Docs pages
//! `time-integration.md` and `usage.md`.

use crate::cpu::Simd;
use crate::error::{Result, SphError};
use crate::neighbour::Domain;
use crate::particles::Particles;
use crate::shifting::ParticleShifting;
use crate::vector::Vector;

/// The time integrator (one `match` per step).
///
/// Derivation: [docs: time-integration.md](sph-docs:time-integration.html).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Integrator {
    /// Kick–drift–kick leapfrog, one force evaluation per step; rates are evaluated with
    /// a predicted velocity and density so the scheme stays second order with
    /// velocity-dependent forces (viscosity).
    Leapfrog,
    /// Midpoint predictor–corrector (Monaghan 1989 form): two force evaluations per step.
    PredictorCorrector,
}

impl Integrator {
    /// Short name for reports.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Leapfrog => "leapfrog",
            Integrator::PredictorCorrector => "predictor-corrector",
        }
    }
}

/// How smoothing lengths evolve.
///
/// Derivation: [docs: kernels.md, Choosing h relative to the particle spacing](sph-docs:kernels.html#choosing-h-relative-to-the-particle-spacing).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SmoothingLength {
    /// Keep the initial `h` of every particle.
    Fixed,
    /// `h_i = η (m_i/ρ_i)^(1/d)`, updated from the current density before each evaluation.
    /// With summation density that density is the last evaluation's, at the positions of the
    /// step before: `h` lags the particles by a step, and that lag drives a grid-scale
    /// instability where the viscosity is weak (α ≲ 0.3 in a 1D gas at rest:
    /// [docs: shocks.md §5](sph-docs:shocks.html#5-viscosity-switches)); [`SmoothingLength::Consistent`] removes it.
    Adaptive {
        /// η = h/Δx (1.2–1.5 for the cubic spline).
        eta: f64,
    },
    /// `h_i = η (m_i/ρ_i)^(1/d)` with `ρ_i` the summation density at the current positions
    /// computed with `h_i` itself: starting from [`SmoothingLength::Adaptive`]'s `h`, each
    /// iteration sets `h` from the last densities and sums them again, until no `h` changed
    /// by more than `tolerance` (relative) in the last iteration, and at least once. With an
    /// integrated density it is [`SmoothingLength::Adaptive`] (that density is current).
    /// Ghosts keep the lengths they were made with.
    ///
    /// Derivation: [docs: shocks.md §5](sph-docs:shocks.html#5-viscosity-switches).
    Consistent {
        /// η = h/Δx.
        eta: f64,
        /// The largest relative change of any `h` in the last iteration (0 < tolerance < 1).
        tolerance: f64,
    },
}

/// Time-step control: `Δt = min(C_cfl h/((1 + 1.2α) c + |v|), C_f √(h/|a|), C_ν h²/ν)`, the
/// minimum over fluid particles. The acoustic criterion is Monaghan's with its `β max μ_ij`
/// part left out (it would need a per-pair maximum); the CFL coefficient absorbs it.
///
/// Derivation: [docs: eos.md §5](sph-docs:eos.html#5-time-step-criteria--solverstable_dt).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeStepControl {
    /// Acoustic CFL coefficient.
    pub cfl: f64,
    /// Force-criterion coefficient.
    pub force: f64,
    /// Viscous-criterion coefficient.
    pub viscous: f64,
    /// A fixed step overrides the criteria when set.
    pub fixed: Option<f64>,
}

impl Default for TimeStepControl {
    fn default() -> Self {
        Self { cfl: 0.25, force: 0.25, viscous: 0.125, fixed: None }
    }
}

/// Numerical health limits checked after every step.
///
/// Explained in [docs: time-integration.md §1](sph-docs:time-integration.html#1-what-one-step-does).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct HealthLimits {
    /// `(ρ_ref, lo, hi)`: the allowed band `lo ≤ ρ/ρ_ref ≤ hi` (e.g. `(1000, 0.5, 2.0)` for
    /// a weakly compressible liquid).
    pub density_band: Option<(f64, f64, f64)>,
    /// Largest allowed speed.
    pub max_speed: Option<f64>,
}

/// Everything about a run that is not a type.
///
/// Explained in [docs: usage.md, A minimal run](sph-docs:usage.html#a-minimal-run).
#[derive(Clone, Copy, Debug)]
pub struct SolverConfig<V: Vector> {
    /// Periodicity.
    pub domain: Domain,
    /// Uniform body force (gravity), if any.
    pub body_force: Option<V>,
    /// Time-step control.
    pub timestep: TimeStepControl,
    /// Integrator.
    pub integrator: Integrator,
    /// Smoothing-length evolution.
    pub smoothing: SmoothingLength,
    /// Re-sort the fluid by cell every this many steps (0: never).
    pub resort_interval: u32,
    /// Health checks.
    pub health: HealthLimits,
    /// Particle shifting, if any.
    pub shifting: Option<ParticleShifting>,
    /// How the pair pass visits the pairs of fluid particles.
    pub pair_pass: PairPass,
    /// Which copies of the lane passes may run (all give the same bits).
    pub simd: Simd,
    /// Whether the passes may take the shortcut for a scene whose particles all have one
    /// smoothing length (the kernel's factors of `h` once a pass, `PairKernel::uniform_scale`).
    /// Both ways give the same bits; the switch exists so that a test can check that they do.
    pub uniform_h_shortcut: bool,
}

/// How the solver's pair pass visits the pairs of fluid particles.
///
/// Explained in [docs: benchmarks.md, Each fluid pair once](sph-docs:benchmarks.html#each-fluid-pair-once).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PairPass {
    /// Each pair of fluid particles once ([`crate::pairs_once`]) when every term has a
    /// two-sided form ([`crate::terms::PairTerm::TWO_SIDED`]) and the kernel's gradient is
    /// antisymmetric ([`crate::kernel::PairKernel::ANTISYMMETRIC`]) or the terms read the
    /// neighbour's own gradient ([`crate::terms::PairTerm::BOTH_READS_GRAD_J`], the r–z
    /// terms), periodic axes included; otherwise from both sides.
    #[default]
    Auto,
    /// Every pair from both sides ([`crate::gather::gather_lanes`]), whatever the terms.
    BothSides,
}

impl<V: Vector> Default for SolverConfig<V> {
    fn default() -> Self {
        Self {
            domain: Domain::OPEN,
            body_force: None,
            timestep: TimeStepControl::default(),
            integrator: Integrator::Leapfrog,
            smoothing: SmoothingLength::Fixed,
            resort_interval: 10,
            health: HealthLimits::default(),
            shifting: None,
            pair_pass: PairPass::Auto,
            simd: Simd::Auto,
            uniform_h_shortcut: true,
        }
    }
}

/// Checks the configuration and the particles of a new solver (and wraps the positions
/// into the periodic box); generic over the dimension alone.
pub(crate) fn validate<V: Vector>(particles: &mut Particles<V>, config: &SolverConfig<V>) -> Result<()> {
    if particles.n_fluid() == 0 {
        return Err(SphError::EmptyParticleSet);
    }
    let ts = config.timestep;
    for (name, v) in [("cfl", ts.cfl), ("force coefficient", ts.force), ("viscous coefficient", ts.viscous)] {
        crate::error::positive(name, v)?;
    }
    if let Some(dt) = ts.fixed {
        crate::error::positive("fixed dt", dt)?;
    }
    if let SmoothingLength::Adaptive { eta } | SmoothingLength::Consistent { eta, .. } = config.smoothing {
        crate::error::positive("eta", eta)?;
    }
    if let SmoothingLength::Consistent { tolerance, .. } = config.smoothing
        && !(tolerance > 0.0 && tolerance < 1.0)
    {
        let reason = "the smoothing lengths' tolerance must lie in (0, 1)";
        return Err(SphError::InvalidParameter { name: "tolerance", value: tolerance, reason });
    }
    if let Some(g) = config.body_force {
        for a in 0..V::DIM {
            crate::error::finite("body force", g.get(a))?;
        }
    }
    if particles.n_clamped() > 0 && config.shifting.is_some() {
        let reason = "particle shifting would move clamped particles: a scene with clamped particles runs without it";
        return Err(SphError::InvalidParameter { name: "shifting", value: particles.n_clamped() as f64, reason });
    }
    for k in 0..particles.n_fluid() {
        particles.x[k] = config.domain.wrap(particles.x[k]);
    }
    Ok(())
}
