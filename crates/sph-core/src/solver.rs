//! The time-stepping solver: neighbours → density → EOS → forces → integrate.
//!
//! A [`Solver`] is generic over the dimension `V`, the kernel `K`, the equation of state
//! `E`, the tuple of pair terms `T` and the ghost source `G`; choosing them is the one
//! dispatch per scene. Docs pages `time-integration.md` and `conservation.md`.

use crate::cpu::Simd;
use crate::eos::EquationOfState;
use crate::error::{Result, SphError};
use crate::gather::{LanePair, NeighbourLanes, Neighbourhood, gather_lanes};
use crate::gradient::strain_rate;
use crate::kernel::{PairKernel, UniformScale};
use crate::lanes::{F64x4, LANES, lane_mask};
use crate::neighbour::{CellGrid, Domain};
use crate::neighbour_sums::{SumsScratch, Wanted, neighbour_sums};
use crate::pairs_once::{LanePairBoth, PairsOnceScratch, pairs_once};
use crate::particles::{ParticleKind, Particles, PermuteScratch};
use crate::shifting::ParticleShifting;
use crate::step_phases::{self, StepState};
use crate::terms::{Fields, PairTerm, Pairs, Rate, RateLanes};
use crate::vector::{Matrix, Vector};
use std::time::{Duration, Instant};

/// Time since `*clock`, and restarts it.
#[inline]
fn lap(clock: &mut Instant) -> Duration {
    let now = Instant::now();
    let d = now - *clock;
    *clock = now;
    d
}

/// Something that supplies ghost (boundary) particles each step. Implemented by the walls
/// crate; core never knows what the ghosts stand for.
///
/// Explained in [docs: walls.md](sph-docs:walls.html).
pub trait GhostSource<V: Vector>: Send + Sync {
    /// Appends ghost particles (with every field set) for the fluid state at `time`.
    /// The fluid occupies `0..particles.n_fluid()`; ghosts must be pushed with
    /// [`Particles::push_ghost`].
    fn generate(&mut self, time: f64, particles: &mut Particles<V>) -> Result<()>;
    /// Called after summation density has updated the fluid densities, so ghosts that copy
    /// or extrapolate density can refresh theirs. The default does nothing.
    fn refresh(&mut self, _time: f64, _particles: &mut Particles<V>) -> Result<()> {
        Ok(())
    }
}

/// No boundaries: open or periodic domains.
///
/// Explained in [docs: usage.md, A minimal run](sph-docs:usage.html#a-minimal-run).
#[derive(Clone, Copy, Debug, Default)]
pub struct NoGhosts;

impl<V: Vector> GhostSource<V> for NoGhosts {
    fn generate(&mut self, _time: f64, _particles: &mut Particles<V>) -> Result<()> {
        Ok(())
    }
}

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
    Adaptive {
        /// η = h/Δx (1.2–1.5 for the cubic spline).
        eta: f64,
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

/// How a stress tensor is produced when a term reads [`Fields::stress`].
///
/// Derivation: [docs: viscosity.md §2](sph-docs:viscosity.html#2-stress-divergence-in-sph--stressdivergence-seed-eqs-130136).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StressModel {
    /// `σ = −P I` (inviscid).
    Pressure,
    /// Newtonian fluid, seed eq. 30: `σ = −(P + 2μ/3 tr d) I + 2μ d`, `d` from the
    /// renormalised gradient of the viscous velocities ([`Particles::viscous_velocities`]:
    /// the no-slip image of a no-slip ghost).
    Newtonian {
        /// Dynamic viscosity μ.
        mu: f64,
    },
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
    /// Stress model, used only when a term needs stress.
    pub stress: StressModel,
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
    /// two-sided form ([`PairTerm::TWO_SIDED`]), the kernel's gradient is antisymmetric
    /// ([`PairKernel::ANTISYMMETRIC`]), periodic axes included; otherwise from both sides.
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
            stress: StressModel::Pressure,
            pair_pass: PairPass::Auto,
            simd: Simd::Auto,
            uniform_h_shortcut: true,
        }
    }
}

/// Caller-owned scratch space of a solver, reused every step.
#[derive(Clone, Debug)]
struct Scratch<V: Vector> {
    x0: Vec<V>,
    v0: Vec<V>,
    rho0: Vec<f64>,
    u0: Vec<f64>,
    grad_rho: Vec<V>,
    stress: Vec<V::Matrix>,
    /// The neighbour sums of shifting and of the renormalised pre-passes.
    sums: SumsScratch<V>,
    perm: Vec<u32>,
    permute: PermuteScratch<V>,
    rate_tmp: Vec<Rate<V>>,
    rho_tmp: Vec<f64>,
    inv_rho: Vec<f64>,
    once: PairsOnceScratch<Rate<V>>,
}

impl<V: Vector> Default for Scratch<V> {
    fn default() -> Self {
        Self {
            x0: Vec::new(),
            v0: Vec::new(),
            rho0: Vec::new(),
            u0: Vec::new(),
            grad_rho: Vec::new(),
            stress: Vec::new(),
            sums: SumsScratch::default(),
            perm: Vec::new(),
            permute: PermuteScratch::default(),
            rate_tmp: Vec::new(),
            rho_tmp: Vec::new(),
            inv_rho: Vec::new(),
            once: PairsOnceScratch::default(),
        }
    }
}

/// A restartable snapshot of a [`Solver`] (see [`Solver::checkpoint`]).
///
/// Explained in [docs: stress.md, determinism: threads and restarts](sph-docs:stress.html#determinism-threads-and-restarts).
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint<V: Vector> {
    /// The fluid particles (no ghosts).
    pub particles: Particles<V>,
    /// The rates of the last evaluation, if they were valid.
    pub rates: Option<Vec<Rate<V>>>,
    /// Simulated time.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
}

/// Wall time spent in each phase of the solver since the last
/// [`Solver::reset_phase_times`] (a handful of clock reads per evaluation; used by
/// `cargo xtask bench` to split neighbour search from interactions).
///
/// Explained in [docs: benchmarks.md, Throughput and scaling](sph-docs:benchmarks.html#throughput-and-scaling).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhaseTimes {
    /// Ghost generation and refresh (walls).
    pub ghosts: Duration,
    /// Cell-list builds and re-sorts.
    pub neighbours: Duration,
    /// Summation density, equation of state, density gradients and stress.
    pub density: Duration,
    /// The pair pass of the terms (forces, continuity, diffusion).
    pub pairs: Duration,
    /// Everything else of a step: integration, time-step criteria, health checks, shifting.
    pub other: Duration,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
}

impl PhaseTimes {
    /// Sum of every phase.
    pub fn total(&self) -> Duration {
        self.ghosts + self.neighbours + self.density + self.pairs + self.other
    }
}

/// The SPH solver.
///
/// Explained in [docs: time-integration.md §1](sph-docs:time-integration.html#1-what-one-step-does).
pub struct Solver<V: Vector, K: PairKernel<V>, E: EquationOfState, T: PairTerm<V>, G: GhostSource<V> = NoGhosts> {
    particles: Particles<V>,
    config: SolverConfig<V>,
    eos: E,
    terms: T,
    ghosts: G,
    grid: CellGrid<V>,
    rates: Vec<Rate<V>>,
    rates_valid: bool,
    time: f64,
    step: u64,
    scratch: Scratch<V>,
    times: PhaseTimes,
    _kernel: core::marker::PhantomData<K>,
}

impl<V: Vector, K: PairKernel<V>, E: EquationOfState, T: PairTerm<V>, G: GhostSource<V>> Solver<V, K, E, T, G> {
    /// Builds a solver. Validates the configuration and the particles (positions inside
    /// the periodic box are wrapped).
    pub fn new(mut particles: Particles<V>, config: SolverConfig<V>, eos: E, terms: T, ghosts: G) -> Result<Self> {
        validate(&mut particles, &config)?;
        let n = particles.n_fluid();
        Ok(Self {
            particles,
            config,
            eos,
            terms,
            ghosts,
            grid: CellGrid::new(),
            rates: vec![Rate::default(); n],
            rates_valid: false,
            time: 0.0,
            step: 0,
            scratch: Scratch::default(),
            times: PhaseTimes::default(),
            _kernel: core::marker::PhantomData,
        })
    }

    /// The particles (fluid first, then the ghosts of the last evaluation).
    pub fn particles(&self) -> &Particles<V> {
        &self.particles
    }
    /// Mutable access to the particles; invalidates the cached rates.
    pub fn particles_mut(&mut self) -> &mut Particles<V> {
        self.rates_valid = false;
        &mut self.particles
    }
    /// The rates of the last evaluation, one per fluid particle.
    pub fn rates(&self) -> &[Rate<V>] {
        &self.rates
    }
    /// The cell list of the last evaluation.
    pub fn grid(&self) -> &CellGrid<V> {
        &self.grid
    }
    /// Simulated time.
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Steps taken.
    pub fn step_count(&self) -> u64 {
        self.step
    }
    /// The configuration.
    pub fn config(&self) -> &SolverConfig<V> {
        &self.config
    }
    /// The equation of state.
    pub fn eos(&self) -> &E {
        &self.eos
    }
    /// The ghost source.
    pub fn ghosts(&self) -> &G {
        &self.ghosts
    }
    /// Wall time per phase since construction or the last [`Solver::reset_phase_times`].
    pub fn phase_times(&self) -> PhaseTimes {
        self.times
    }
    /// Zeroes the phase timers.
    pub fn reset_phase_times(&mut self) {
        self.times = PhaseTimes::default();
    }
    /// Restores time and step counter (checkpoint restart).
    pub fn set_clock(&mut self, time: f64, step: u64) {
        self.time = time;
        self.step = step;
        self.rates_valid = false;
    }

    /// Everything the next step depends on: the fluid particles, the cached rates (the
    /// leapfrog's first kick uses the rates of the last evaluation, taken at the predicted
    /// state, so recomputing them at restart would change the bits), the clock.
    pub fn checkpoint(&self) -> Checkpoint<V> {
        let mut particles = self.particles.clone();
        particles.clear_ghosts();
        Checkpoint {
            particles,
            rates: if self.rates_valid { Some(self.rates.clone()) } else { None },
            time: self.time,
            step: self.step,
        }
    }

    /// Restores a [`Solver::checkpoint`]: continuing from it gives bitwise the same run as
    /// never having stopped (test `restart_is_bitwise_identical`).
    pub fn restore(&mut self, cp: &Checkpoint<V>) -> Result<()> {
        if cp.particles.n_fluid() == 0 {
            return Err(SphError::EmptyParticleSet);
        }
        self.particles = cp.particles.clone();
        self.time = cp.time;
        self.step = cp.step;
        match &cp.rates {
            Some(r) if r.len() == cp.particles.n_fluid() => {
                self.rates.clone_from(r);
                self.rates_valid = true;
            }
            _ => self.rates_valid = false,
        }
        Ok(())
    }

    /// Evaluates every rate at the current state: ghosts, cell list, density (summation
    /// unless a term integrates it), EOS, optional density gradients and stress, then the
    /// pair pass. Public so tests and studies can inspect a single right-hand side.
    pub fn evaluate(&mut self) -> Result<()> {
        let mut clock = Instant::now();
        let nf = self.particles.n_fluid();
        self.particles.clear_ghosts();
        if let SmoothingLength::Adaptive { eta } = self.config.smoothing {
            step_phases::adapt_smoothing(&mut self.particles, nf, eta);
        }
        self.times.other += lap(&mut clock);
        self.ghosts.generate(self.time, &mut self.particles)?;
        self.times.ghosts += lap(&mut clock);
        // One scan of the lengths gives both the pair pass's shortcut and the search radius.
        let uniform_h = uniform_smoothing(&self.particles.h);
        let h_max = uniform_h.unwrap_or_else(|| largest(&self.particles.h));
        let (simd, uniform_h) = (self.config.simd, uniform_h.filter(|_| self.config.uniform_h_shortcut));
        if T::INTEGRATES_DENSITY {
            // The densities are the integrated ones (the ghosts carry theirs), so the
            // equation of state needs no cell list: it runs beside the build, on another
            // worker when there is one (2D peer on 2 threads: it took 0.08 ms a step after
            // the build). Element-wise, so the same bits.
            let (grid, p, inv) = (&mut self.grid, &mut self.particles, &mut self.scratch.inv_rho);
            let (domain, eos) = (&self.config.domain, self.eos);
            let (built, ()) = rayon::join(
                || grid.build(&p.x, K::CUTOFF * h_max, domain),
                || step_phases::equation_of_state(eos, (&p.rho, &p.u), (&mut p.p, &mut p.c), inv),
            );
            built?;
            self.times.neighbours += lap(&mut clock);
        } else {
            self.grid.build(&self.particles.x, K::CUTOFF * h_max, &self.config.domain)?;
            self.times.neighbours += lap(&mut clock);
        }

        if !T::INTEGRATES_DENSITY {
            let mut rho = core::mem::take(&mut self.scratch.rho_tmp);
            rho.resize(nf, 0.0);
            step_phases::summation_density::<V, K>(&self.grid, &self.particles, &mut rho, (uniform_h, simd));
            self.particles.rho[..nf].copy_from_slice(&rho);
            self.scratch.rho_tmp = rho;
            self.times.density += lap(&mut clock);
            self.ghosts.refresh(self.time, &mut self.particles)?;
            self.times.ghosts += lap(&mut clock);
        }

        // Equation of state for fluid and ghosts, and the inverse densities of the pair pass
        // (beside the cell-list build above when the density is integrated).
        if !T::INTEGRATES_DENSITY {
            let p = &mut self.particles;
            let fields = ((&p.rho[..], &p.u[..]), (&mut p.p[..], &mut p.c[..]));
            step_phases::equation_of_state(self.eos, fields.0, fields.1, &mut self.scratch.inv_rho);
        }

        if T::NEEDS_DENSITY_GRADIENT || T::NEEDS_STRESS {
            let needs = (T::NEEDS_DENSITY_GRADIENT, T::NEEDS_STRESS);
            let (grid, p, stress) = (&self.grid, &self.particles, self.config.stress);
            gradients_and_stress::<V, K>(grid, p, (stress, uniform_h, simd), needs, &mut self.scratch);
        }

        self.times.density += lap(&mut clock);

        // The pair pass.
        let p = &self.particles;
        let fields = Fields {
            x: &p.x,
            v: &p.v,
            v_viscous: p.viscous_velocities(),
            viscous_differs: p.has_viscous_velocities(),
            m: &p.m,
            rho: &p.rho,
            p: &p.p,
            c: &p.c,
            u: &p.u,
            h: &p.h,
            inv_rho: &self.scratch.inv_rho,
            grad_rho: &self.scratch.grad_rho,
            stress: &self.scratch.stress,
            kind: &p.kind,
        };
        let nb = Neighbourhood { grid: &self.grid, x: &p.x, m: &p.m, rho: &p.rho, h: &p.h };
        let g = self.config.body_force;
        self.rates.resize(nf, Rate::default());
        // The body force is added as each target's sum is stored (no second pass over the rates).
        // The once-pass where the configuration allows it (`pair_pass` takes it only where
        // the kernel and the terms allow it too).
        let scratch = (self.config.pair_pass == PairPass::Auto).then_some(&mut self.scratch.once);
        pair_pass::<V, K, T>(&nb, &fields, self.terms, g, (scratch, uniform_h, simd), &mut self.rates);
        self.rates_valid = true;
        self.times.pairs += lap(&mut clock);
        self.times.evaluations += 1;
        Ok(())
    }

    /// The time step the criteria allow at the current state (rates must be valid).
    pub fn stable_dt(&self) -> Result<f64> {
        let ts = self.config.timestep;
        if let Some(dt) = ts.fixed {
            return Ok(dt);
        }
        let (alpha, _beta) = self.terms.artificial_viscosity();
        // A Newtonian stress model carries its own viscosity (μ/ρ per particle).
        let mu_stress = match self.config.stress {
            StressModel::Newtonian { mu } if T::NEEDS_STRESS => mu,
            _ => 0.0,
        };
        let criteria =
            step_phases::Criteria { ts, av: 1.0 + 1.2 * alpha, nu_terms: self.terms.kinematic_viscosity(), mu_stress };
        step_phases::stable_dt(&self.particles, &self.rates, criteria, self.time)
    }

    /// Advances one step of size `dt` (or of the stable step when `dt` is `None`).
    /// Returns the step taken.
    pub fn step(&mut self, dt: Option<f64>) -> Result<f64> {
        let start = Instant::now();
        let before = self.times.total();
        if self.config.resort_interval > 0 && self.step.is_multiple_of(self.config.resort_interval as u64) {
            self.resort()?;
            self.times.neighbours += start.elapsed();
        }
        if !self.rates_valid {
            self.evaluate()?;
        }
        let dt = match dt {
            Some(dt) => crate::error::positive("dt", dt)?,
            None => self.stable_dt()?,
        };
        match self.config.integrator {
            Integrator::Leapfrog => self.leapfrog(dt)?,
            Integrator::PredictorCorrector => self.predictor_corrector(dt)?,
        }
        self.time += dt;
        self.step += 1;
        self.check_health()?;
        if let Some(s) = self.config.shifting {
            self.shift(s, dt)?;
        }
        // Whatever of this step the phases above did not claim: integration, criteria,
        // health checks, shifting.
        let claimed = self.times.total() - before;
        self.times.other += start.elapsed().saturating_sub(claimed);
        Ok(dt)
    }

    /// Runs until `t_end` (the last step is shortened to land on it exactly).
    pub fn run_until(&mut self, t_end: f64, mut on_step: impl FnMut(&Self)) -> Result<()> {
        while self.time < t_end * (1.0 - 1e-12) {
            if !self.rates_valid {
                self.evaluate()?;
            }
            let dt = self.stable_dt()?.min(t_end - self.time);
            self.step(Some(dt))?;
            on_step(self);
        }
        Ok(())
    }

    fn leapfrog(&mut self, dt: f64) -> Result<()> {
        let nf = self.particles.n_fluid();
        let dom = self.config.domain;
        let carried = self.carried();
        let s = &mut self.scratch;
        let p = &mut self.particles;
        // Kick, drift, and predict the end-of-step velocity/density for the evaluation.
        let state = StepState::of(&mut p.x, &mut p.v, &mut p.rho, &mut p.u, nf);
        let start = StepState::of(&mut s.x0, &mut s.v0, &mut s.rho0, &mut s.u0, nf);
        step_phases::leapfrog_predict(state, start, &self.rates, dt, &dom, carried);
        self.evaluate()?;
        let p = &mut self.particles;
        let s = &mut self.scratch;
        let state = StepState::of(&mut p.x, &mut p.v, &mut p.rho, &mut p.u, nf);
        let start = StepState::of(&mut s.x0, &mut s.v0, &mut s.rho0, &mut s.u0, nf);
        step_phases::leapfrog_close(state, start, &self.rates, dt, carried);
        // The rates were evaluated at the predicted state; keep them as the next step's
        // first kick (one evaluation per step).
        Ok(())
    }

    fn predictor_corrector(&mut self, dt: f64) -> Result<()> {
        let nf = self.particles.n_fluid();
        let dom = self.config.domain;
        let carried = self.carried();
        {
            let s = &mut self.scratch;
            let p = &mut self.particles;
            s.x0.clear();
            s.x0.extend_from_slice(&p.x[..nf]);
            s.v0.clear();
            s.v0.extend_from_slice(&p.v[..nf]);
            s.rho0.clear();
            s.rho0.extend_from_slice(&p.rho[..nf]);
            s.u0.clear();
            s.u0.extend_from_slice(&p.u[..nf]);
            let state = StepState::of(&mut p.x, &mut p.v, &mut p.rho, &mut p.u, nf);
            let start = StepState::of(&mut s.x0, &mut s.v0, &mut s.rho0, &mut s.u0, nf);
            step_phases::midpoint_predict(state, start, &self.rates, dt, &dom, carried);
        }
        self.evaluate()?;
        let s = &mut self.scratch;
        let p = &mut self.particles;
        let state = StepState::of(&mut p.x, &mut p.v, &mut p.rho, &mut p.u, nf);
        let start = StepState::of(&mut s.x0, &mut s.v0, &mut s.rho0, &mut s.u0, nf);
        step_phases::midpoint_correct(state, start, &self.rates, dt, &dom, carried);
        self.rates_valid = false;
        Ok(())
    }

    /// The integrated fields besides position and velocity.
    fn carried(&self) -> step_phases::Carried {
        step_phases::Carried { density: T::INTEGRATES_DENSITY, energy: E::NEEDS_ENERGY }
    }

    /// Re-orders the fluid by cell for memory locality (rates travel with the particles).
    fn resort(&mut self) -> Result<()> {
        let nf = self.particles.n_fluid();
        self.particles.clear_ghosts();
        let h_max = uniform_smoothing(&self.particles.h).unwrap_or_else(|| largest(&self.particles.h));
        self.grid.build(&self.particles.x, K::CUTOFF * h_max, &self.config.domain)?;
        let s = &mut self.scratch;
        s.perm.clear();
        s.perm.extend_from_slice(self.grid.cell_order());
        self.particles.permute_fluid(&s.perm, &mut s.permute);
        // The cached rates travel with their particles, so the next step's first kick needs
        // no extra evaluation; the cell list and the ghosts are rebuilt by that step's own
        // evaluation (nothing reads them before it).
        if self.rates.len() == nf {
            s.rate_tmp.clear();
            s.rate_tmp.extend(s.perm.iter().map(|&k| self.rates[k as usize]));
            core::mem::swap(&mut self.rates, &mut s.rate_tmp);
        } else {
            self.rates_valid = false;
        }
        Ok(())
    }

    /// Checks every fluid particle for non-finite or runaway values; the error names the
    /// first offending particle (lowest index, so the report is deterministic).
    pub fn check_health(&self) -> Result<()> {
        let p = &self.particles;
        match step_phases::first_fault(p, &self.config.health, E::NEEDS_ENERGY) {
            None => Ok(()),
            Some((k, (field, value, reason))) => {
                Err(SphError::Diverged { step: self.step, time: self.time, id: p.id[k], field, value, reason })
            }
        }
    }

    /// Particle shifting (Lind et al. 2012; Sun et al. 2017), applied after the step.
    ///
    /// One gather pass accumulates the concentration gradient, the renormalisation matrix
    /// and the raw velocity and density gradients together; the Taylor correction then uses
    /// the renormalised gradients. After a leapfrog step the particles sit where the last
    /// evaluation built its cell list and ghosts, so those are reused; after the
    /// predictor–corrector they are rebuilt.
    fn shift(&mut self, s: ParticleShifting, dt: f64) -> Result<()> {
        let nf = self.particles.n_fluid();
        let u_max = self.particles.v[..nf].iter().fold(0.0f64, |a, v| a.max(v.norm()));
        if u_max == 0.0 {
            return Ok(());
        }
        if self.config.integrator != Integrator::Leapfrog {
            self.particles.clear_ghosts();
            self.ghosts.generate(self.time, &mut self.particles)?;
            let h_max = uniform_smoothing(&self.particles.h).unwrap_or_else(|| largest(&self.particles.h));
            self.grid.build(&self.particles.x, K::CUTOFF * h_max, &self.config.domain)?;
        }
        let dom = self.config.domain;
        let density = T::INTEGRATES_DENSITY;
        let uniform_h = uniform_smoothing(&self.particles.h).filter(|_| self.config.uniform_h_shortcut);
        let simd = self.config.simd;
        step_phases::shift_particles::<V, K>(
            &self.grid,
            &mut self.particles,
            &mut self.scratch.sums,
            (s, dt, u_max),
            &dom,
            (density, uniform_h, simd),
        );
        self.particles.clear_ghosts();
        self.rates_valid = false;
        Ok(())
    }
}

/// Checks the configuration and the particles of a new solver (and wraps the positions
/// into the periodic box); generic over the dimension alone.
fn validate<V: Vector>(particles: &mut Particles<V>, config: &SolverConfig<V>) -> Result<()> {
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
    if let SmoothingLength::Adaptive { eta } = config.smoothing {
        crate::error::positive("eta", eta)?;
    }
    if let Some(g) = config.body_force {
        for a in 0..V::DIM {
            crate::error::finite("body force", g.get(a))?;
        }
    }
    for k in 0..particles.n_fluid() {
        particles.x[k] = config.domain.wrap(particles.x[k]);
    }
    Ok(())
}

/// The renormalised density gradients and the stress tensors, for the terms that read them
/// (`needs`: the density gradient, the stress; `uniform_h`: the one smoothing length of
/// every particle, if there is one). Generic over the dimension and kernel alone, so every
/// scene of a build shares one copy.
fn gradients_and_stress<V: Vector, K: PairKernel<V>>(
    grid: &CellGrid<V>,
    p: &Particles<V>,
    (stress, uniform_h, simd): (StressModel, Option<f64>, Simd),
    (needs_gradient, needs_stress): (bool, bool),
    scratch: &mut Scratch<V>,
) {
    let n_all = p.len();
    let newtonian = match stress {
        StressModel::Newtonian { mu } if needs_stress => Some(mu),
        _ => None,
    };
    // One lane pass for the renormalisation matrices and the raw gradients they apply to
    // (each gradient was a pass of its own, one neighbour at a time: 61% of the spin-up
    // study's time in the two of them). Viscous stress reads a no-slip ghost's no-slip image
    // (walls.md §3.6).
    if needs_gradient || newtonian.is_some() {
        let wanted = Wanted {
            concentration: None,
            matrix: true,
            velocity: newtonian.map(|_| p.viscous_velocities()),
            density: needs_gradient,
        };
        neighbour_sums::<V, K>(grid, p, n_all, wanted, (uniform_h, simd), &mut scratch.sums);
        // B_i = M_i⁻¹ once a particle, for whichever of the two reads it.
        if needs_gradient {
            scratch.grad_rho.clear();
        }
        if newtonian.is_some() {
            scratch.stress.resize(n_all, V::Matrix::zero());
        }
        for (k, (sums, pr)) in scratch.sums.sums.iter().zip(&p.p).enumerate() {
            let b = sums.renormalisation();
            if needs_gradient {
                scratch.grad_rho.push(sums.density_gradient(&b));
            }
            if let (Some(mu), Some(s)) = (newtonian, scratch.stress.get_mut(k)) {
                let d = strain_rate::<V>(&sums.velocity_gradient(&b));
                let iso = -(pr + 2.0 * mu / 3.0 * d.trace());
                *s = V::Matrix::identity() * iso + d * (2.0 * mu);
            }
        }
    }
    if needs_stress && newtonian.is_none() {
        scratch.stress.resize(n_all, V::Matrix::zero());
        for (s, pr) in scratch.stress.iter_mut().zip(&p.p) {
            *s = V::Matrix::identity() * (-pr);
        }
    }
}

/// The pair pass of the terms: `rates[i] = Σ_j terms(i, j)` (plus the body force on `dv`)
/// over the fluid targets; with `once` scratch, an antisymmetric kernel gradient and
/// two-sided terms, each pair of fluid particles once ([`crate::pairs_once`]), else from
/// both sides.
///
/// Not inlined into [`Solver::evaluate`], so that profiles (callgrind) show it as one
/// function: the cost of one call per evaluation is nothing next to the pass.
#[inline(never)]
fn pair_pass<V: Vector, K: PairKernel<V>, T: PairTerm<V>>(
    nb: &Neighbourhood<'_, V>,
    fields: &Fields<'_, V>,
    terms: T,
    body_force: Option<V>,
    (once, uniform_h, simd): (Option<&mut PairsOnceScratch<Rate<V>>>, Option<f64>, Simd),
    rates: &mut [Rate<V>],
) {
    // The lanes read the neighbours' fields unchecked (`TermPass::pair`): every neighbour
    // index is an entry of the cell order, a permutation of `0..n` (and every target is
    // below n), so this one check per pass covers every read.
    let n = nb.grid.cell_order().len();
    let sized = [fields.x.len(), fields.v.len(), fields.m.len(), fields.rho.len(), fields.inv_rho.len()]
        .into_iter()
        .chain([fields.p.len(), fields.c.len(), fields.kind.len(), nb.h.len(), nb.x.len()])
        .all(|len| len >= n);
    assert!(sized && rates.len() <= n, "pair pass: the fields must cover the cell list's {n} particles");
    // `uniform_h`: `uniform_smoothing` of every particle's length (the caller's scan).
    let uniform = uniform_h.map(K::uniform_scale);
    let pass = TermPass::<V, K, T> { fields, terms, uniform, _kernel: core::marker::PhantomData };
    let add_body_force = |mut r: Rate<V>| {
        if let Some(g) = body_force {
            r.dv += g;
        }
        r
    };
    // The once-pass needs an antisymmetric kernel gradient and two-sided terms. That is a
    // constant condition, so a scene whose kernel or terms rule it out does not compile it:
    // codegen skips the dead arm and everything only it calls (the two copies of the
    // once-pass in a ring-kernel test binary had made it a 9-minute build).
    if const { K::ANTISYMMETRIC && T::TWO_SIDED }
        && let Some(scratch) = once
    {
        return pairs_once(nb, (K::CUTOFF, simd), scratch, &pass, rates, add_body_force);
    }
    let finish = |acc: RateLanes<V>| add_body_force(acc.sum());
    gather_lanes(nb, K::CUTOFF, simd, rates, |_| RateLanes::default(), &pass, finish);
}

/// The pair of the pair pass: kernel gradients and velocity differences of the lanes, then
/// the terms.
struct TermPass<'a, V: Vector, K, T> {
    fields: &'a Fields<'a, V>,
    terms: T,
    /// The kernel's factors of `h` when every particle has the same one.
    uniform: Option<UniformScale>,
    _kernel: core::marker::PhantomData<K>,
}

/// The largest of `h` (0 for none), four running maxima: one is a chain of dependent
/// compares.
fn largest(h: &[f64]) -> f64 {
    let (chunks, tail) = h.as_chunks::<4>();
    let mut m = [0.0f64; 4];
    for c in chunks {
        for l in 0..4 {
            m[l] = m[l].max(c[l]);
        }
    }
    for (l, t) in tail.iter().enumerate() {
        m[l] = m[l].max(*t);
    }
    m[0].max(m[1]).max(m[2].max(m[3]))
}

/// The smoothing length of every particle in `h` when they are all the same one (bit for
/// bit, positive and finite; so that `½(h + h) = h`), the common case of a fixed smoothing
/// length: the pair pass then computes the kernel's factors of `h` once
/// ([`PairKernel::uniform_scale`]). Four at a time with no branch, so that it packs.
fn uniform_smoothing(h: &[f64]) -> Option<f64> {
    let h0 = *h.first()?;
    let (chunks, tail) = h.as_chunks::<4>();
    let mut differ = [0u64; 4];
    for c in chunks {
        for l in 0..4 {
            differ[l] |= c[l].to_bits() ^ h0.to_bits();
        }
    }
    for (l, t) in tail.iter().enumerate() {
        differ[l] |= t.to_bits() ^ h0.to_bits();
    }
    (differ == [0; 4] && h0 > 0.0 && (2.0 * h0).is_finite()).then_some(h0)
}

impl<V: Vector, K: PairKernel<V>, T: PairTerm<V>> LanePair<RateLanes<V>> for TermPass<'_, V, K, T> {
    #[inline(always)]
    fn pair<S: F64x4>(&self, i: usize, n: &NeighbourLanes<S>, acc: &mut RateLanes<V>) {
        let lanes = self.lanes::<S, true>(i, n);
        let mut r = acc.load::<S>();
        self.terms.pair(&lanes, &mut r);
        acc.store(&r);
    }
    #[inline(always)]
    fn uniform_h(&self) -> Option<f64> {
        self.uniform.map(|s| s.h)
    }
}

impl<V: Vector, K: PairKernel<V>, T: PairTerm<V>> LanePairBoth<RateLanes<V>> for TermPass<'_, V, K, T> {
    #[inline(always)]
    fn both<S: F64x4>(&self, i: usize, n: &NeighbourLanes<S>, acc_i: &mut RateLanes<V>, acc_j: &mut RateLanes<V>) {
        // Fluid neighbours only: no kinds to read.
        let lanes = self.lanes::<S, false>(i, n);
        let (mut ri, mut rj) = (acc_i.load::<S>(), acc_j.load::<S>());
        self.terms.pair_both(&lanes, &mut ri, &mut rj);
        acc_i.store(&ri);
        acc_j.store(&rj);
    }
}

impl<V: Vector, K: PairKernel<V>, T: PairTerm<V>> TermPass<'_, V, K, T> {
    /// The lanes' fields, kernel gradients and velocity differences; the ghost mask only
    /// when `GHOSTS` (else no lane is a ghost).
    #[inline(always)]
    fn lanes<S: F64x4, const GHOSTS: bool>(&self, i: usize, n: &NeighbourLanes<S>) -> Pairs<'_, V, S> {
        let f = self.fields;
        let vi = f.v[i];
        let mut v_ij = [[0.0; LANES]; 3];
        let (mut m_j, mut rho_j, mut inv_rho_j, mut p_j, mut c_j) =
            ([0.0; LANES], [0.0; LANES], [0.0; LANES], [0.0; LANES], [0.0; LANES]);
        let mut ghost_mask = [0u64; LANES];
        for l in 0..LANES {
            let j = n.j[l];
            // SAFETY: j is an entry of the cell order (or the target i), below the length
            // of every field (checked once in `pair_pass`).
            let vj = unsafe {
                m_j[l] = *f.m.get_unchecked(j);
                rho_j[l] = *f.rho.get_unchecked(j);
                inv_rho_j[l] = *f.inv_rho.get_unchecked(j);
                p_j[l] = *f.p.get_unchecked(j);
                c_j[l] = *f.c.get_unchecked(j);
                if GHOSTS {
                    ghost_mask[l] = lane_mask(*f.kind.get_unchecked(j) == ParticleKind::Ghost);
                }
                *f.v.get_unchecked(j)
            };
            for a in 0..V::DIM {
                v_ij[a][l] = vi.get(a) - vj.get(a);
            }
        }
        let vec = |c: &[[f64; LANES]; 3]| [S::from_array(c[0]), S::from_array(c[1]), S::from_array(c[2])];
        let (mask, x_ij, r2, h) = (n.mask, n.x_ij, n.r2, n.h);
        // Zero on the invalid lanes (a non-radial kernel need not vanish at x_ij = 0), so
        // the terms need no masks there (see `Pairs`).
        let mut grad = match &self.uniform {
            Some(scale) => K::pair_gradient_uniform::<S>(f.x[i], &x_ij, r2, scale),
            None => K::pair_gradient::<S>(f.x[i], &x_ij, r2, h),
        };
        for g in grad.iter_mut().take(V::DIM) {
            *g = mask.select(*g, S::splat(0.0));
        }
        Pairs {
            i,
            j: n.j,
            mask,
            ghost_mask: mask.and(S::from_bits(ghost_mask)),
            x_ij,
            r2,
            h,
            grad,
            v_ij: vec(&v_ij),
            m_j: S::from_array(m_j),
            rho_j: S::from_array(rho_j),
            inv_rho_j: S::from_array(inv_rho_j),
            p_j: S::from_array(p_j),
            c_j: S::from_array(c_j),
            f,
        }
    }
}

/// Particles per rayon job of the health check's fast pass.
/// Sum of `m_i a_i` over the fluid: zero to round-off for momentum-conserving terms
/// without body force or ghosts.
///
/// Derivation: [docs: conservation.md §5.1](sph-docs:conservation.html#51-linear-momentum).
pub fn total_force<V: Vector>(particles: &Particles<V>, rates: &[Rate<V>]) -> V {
    let mut s = V::zero();
    for k in 0..particles.n_fluid() {
        debug_assert_eq!(particles.kind[k], ParticleKind::Fluid);
        s += rates[k].dv * particles.m[k];
    }
    s
}

#[cfg(test)]
mod tests {
    use super::{largest, uniform_smoothing};

    /// The four running maxima give the fold's maximum (ragged tail, NaN ignored, 0 for none).
    #[test]
    fn largest_is_the_folded_maximum() {
        assert_eq!(largest(&[]), 0.0);
        for n in 1..11 {
            for k in 0..n {
                let mut h: Vec<f64> = (0..n).map(|j| 0.1 + 0.01 * j as f64 % 0.03).collect();
                h[k] = 7.0;
                if n > 2 {
                    h[(k + 1) % n] = f64::NAN;
                }
                assert_eq!(largest(&h), 7.0, "the largest at {k} of {n}");
            }
        }
    }

    /// Regression guard for the four-at-a-time scan: a length that differs anywhere, the
    /// ragged tail included, or one that is not a positive finite number, turns the
    /// shortcut off.
    #[test]
    fn uniform_smoothing_sees_any_difference_and_bad_values() {
        assert_eq!(uniform_smoothing(&[]), None);
        for n in 1..11 {
            let h = vec![0.25; n];
            assert_eq!(uniform_smoothing(&h), Some(0.25), "{n} equal lengths");
            for k in (0..n).filter(|_| n > 1) {
                let mut d = h.clone();
                d[k] = 0.25 + f64::EPSILON;
                assert_eq!(uniform_smoothing(&d), None, "length {k} of {n} differs");
            }
        }
        for bad in [0.0, -0.25, f64::NAN, f64::INFINITY, f64::MAX] {
            assert_eq!(uniform_smoothing(&[bad; 6]), None, "h = {bad}");
        }
    }
}
