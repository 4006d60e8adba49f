//! The time-stepping solver: neighbours → density → EOS → pre-passes → forces → integrate.
//!
//! A [`Solver`] is generic over the dimension `V`, the kernel `K`, the equation of state
//! `E`, the tuple of pair terms `T`, the ghost source `G` and the material `M`; choosing them
//! is the one dispatch per scene. One evaluation ([`Solver::evaluate`], in `evaluate.rs`)
//! reads top to bottom: ghosts, the cell list, density and EOS, the pre-pass and the
//! material's stage (`pre_pass.rs`), the pair pass (`pair_pass.rs`); a step adds the
//! integrator, the health check and shifting. Docs pages `time-integration.md` and
//! `conservation.md`.

mod checkpoint;
mod evaluate;
mod ghosts;
mod pair_pass;
mod parts;
mod pre_pass;

pub use crate::config::{HealthLimits, Integrator, PairPass, SmoothingLength, SolverConfig, TimeStepControl};
pub use checkpoint::{Checkpoint, PhaseTimes};
pub use ghosts::{GhostImage, GhostSource, NoGhosts};
pub use pair_pass::total_force;

use crate::config::validate;
use crate::eos::EquationOfState;
use crate::error::{Result, SphError};
use crate::kernel::PairKernel;
use crate::material::{Inviscid, Material, State, has_state};
use crate::neighbour::CellGrid;
use crate::neighbour_sums::SumsScratch;
use crate::pairs_once::PairsOnceScratch;
use crate::particles::{Particles, PermuteScratch};
use crate::shifting::ParticleShifting;
use crate::step_phases::integrate::{self, Stage, StepState};
use crate::step_phases::{self, Lengths, health, timestep};
use crate::terms::{PairTerm, Rate};
use crate::vector::Vector;
use std::time::Instant;

/// Caller-owned scratch space of a solver, reused every step.
#[derive(Clone, Debug)]
struct Scratch<V: Vector, S> {
    x0: Vec<V>,
    v0: Vec<V>,
    rho0: Vec<f64>,
    u0: Vec<f64>,
    /// The material state's start-of-step (or half-kicked) copy.
    state0: Vec<S>,
    grad_rho: Vec<V>,
    /// The reconstruction's pressure and velocity gradients (`PairTerm::NEEDS_RECONSTRUCTION`).
    grad_p: Vec<V>,
    grad_v: Vec<V::Matrix>,
    stress: Vec<V::Matrix>,
    artificial_stress: Vec<V::Matrix>,
    /// Every particle's viscosity coefficient α from a switched material's state
    /// (`PairTerm::NEEDS_ALPHA`).
    alpha: Vec<f64>,
    /// The neighbour sums of shifting and of the renormalised pre-passes.
    sums: SumsScratch<V>,
    perm: Vec<u32>,
    permute: PermuteScratch<V>,
    rate_tmp: Vec<Rate<V>>,
    state_tmp: Vec<S>,
    rho_tmp: Vec<f64>,
    inv_rho: Vec<f64>,
    /// The single-precision pass's records (empty unless the terms run in f32).
    single: Vec<crate::terms::SingleRecord>,
    once: PairsOnceScratch<Rate<V>>,
}

impl<V: Vector, S> Default for Scratch<V, S> {
    fn default() -> Self {
        Self {
            x0: Vec::new(),
            v0: Vec::new(),
            rho0: Vec::new(),
            u0: Vec::new(),
            state0: Vec::new(),
            grad_rho: Vec::new(),
            grad_p: Vec::new(),
            grad_v: Vec::new(),
            stress: Vec::new(),
            artificial_stress: Vec::new(),
            alpha: Vec::new(),
            sums: SumsScratch::default(),
            perm: Vec::new(),
            permute: PermuteScratch::default(),
            rate_tmp: Vec::new(),
            state_tmp: Vec::new(),
            rho_tmp: Vec::new(),
            inv_rho: Vec::new(),
            single: Vec::new(),
            once: PairsOnceScratch::default(),
        }
    }
}

/// The SPH solver.
///
/// Explained in [docs: time-integration.md §1](sph-docs:time-integration.html#1-what-one-step-does).
pub struct Solver<
    V: Vector,
    K: PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V>,
    G: GhostSource<V> = NoGhosts,
    M: Material<V> = Inviscid,
> {
    particles: Particles<V>,
    config: SolverConfig<V>,
    eos: E,
    terms: T,
    ghosts: G,
    material: M,
    /// The material's state: fluid first, then the ghosts' (mirrored) of the last evaluation.
    state: Vec<M::State>,
    /// The rates of the fluid's state from the last evaluation.
    state_rates: Vec<M::State>,
    grid: CellGrid<V>,
    rates: Vec<Rate<V>>,
    rates_valid: bool,
    /// The smoothing lengths' scan of the last evaluation (`None` once the particles may
    /// have changed since).
    lengths: Option<Lengths>,
    time: f64,
    step: u64,
    scratch: Scratch<V, M::State>,
    times: PhaseTimes,
    _kernel: core::marker::PhantomData<K>,
}

impl<V: Vector, K: PairKernel<V>, E: EquationOfState, T: PairTerm<V>, G: GhostSource<V>> Solver<V, K, E, T, G> {
    /// Builds a solver for an inviscid material (`σ = −P I` where a term reads the stress).
    /// Validates the configuration and the particles (positions inside the periodic box
    /// are wrapped).
    pub fn new(particles: Particles<V>, config: SolverConfig<V>, eos: E, terms: T, ghosts: G) -> Result<Self> {
        Self::with_material(particles, config, eos, terms, ghosts, Inviscid)
    }
}

impl<V, K, E, T, G, M> Solver<V, K, E, T, G, M>
where
    V: Vector,
    K: PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V>,
    G: GhostSource<V>,
    M: Material<V>,
{
    /// Whether the material keeps per-particle state.
    const HAS_STATE: bool = has_state::<V, M>();

    /// Builds a solver with the material `material`; its state starts at the material's
    /// initial record ([`Material::initial_state`]) on every fluid particle
    /// ([`Solver::state_mut`] sets it). A material with state
    /// needs a ghost source that records its ghosts' images ([`GhostSource::record_images`]).
    pub fn with_material(
        mut particles: Particles<V>,
        config: SolverConfig<V>,
        eos: E,
        terms: T,
        mut ghosts: G,
        material: M,
    ) -> Result<Self> {
        validate(&mut particles, &config)?;
        if Self::HAS_STATE && !ghosts.record_images() {
            let reason = "the ghost source records no images (GhostSource::record_images)".to_string();
            return Err(SphError::GhostImages { reason });
        }
        let n = particles.n_fluid();
        Ok(Self {
            particles,
            config,
            eos,
            terms,
            ghosts,
            material,
            state: vec![material.initial_state(); if Self::HAS_STATE { n } else { 0 }],
            state_rates: Vec::new(),
            grid: CellGrid::new(),
            rates: vec![Rate::default(); n],
            rates_valid: false,
            lengths: None,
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
        self.lengths = None;
        &mut self.particles
    }
    /// The material's state, one record per particle of [`Solver::particles`] (fluid, then
    /// the ghosts' mirrored records of the last evaluation); empty for a stateless material.
    pub fn state(&self) -> &[M::State] {
        &self.state
    }
    /// The fluid's state records, to set initial conditions; invalidates the cached rates.
    pub fn state_mut(&mut self) -> &mut [M::State] {
        self.rates_valid = false;
        let nf = self.particles.n_fluid().min(self.state.len());
        &mut self.state[..nf]
    }
    /// The rates of the fluid's state from the last evaluation.
    pub fn state_rates(&self) -> &[M::State] {
        &self.state_rates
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
    /// The material.
    pub fn material(&self) -> &M {
        &self.material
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

    /// Everything the next step depends on: the fluid particles and their material state,
    /// the cached rates (the leapfrog's first kick uses the rates of the last evaluation,
    /// taken at the predicted state, so recomputing them at restart would change the bits),
    /// the clock.
    pub fn checkpoint(&self) -> Checkpoint<V, M::State> {
        let mut particles = self.particles.clone();
        particles.clear_ghosts();
        let nf = particles.n_fluid();
        Checkpoint {
            particles,
            rates: self.rates_valid.then(|| self.rates.clone()),
            state: self.state[..nf.min(self.state.len())].to_vec(),
            state_rates: (self.rates_valid && Self::HAS_STATE).then(|| self.state_rates.clone()),
            time: self.time,
            step: self.step,
        }
    }

    /// Restores a [`Solver::checkpoint`]: continuing from it gives bitwise the same run as
    /// never having stopped (test `restart_is_bitwise_identical`).
    pub fn restore(&mut self, cp: &Checkpoint<V, M::State>) -> Result<()> {
        let nf = cp.particles.n_fluid();
        if nf == 0 {
            return Err(SphError::EmptyParticleSet);
        }
        if Self::HAS_STATE && cp.state.len() != nf {
            return Err(SphError::InvalidParameter {
                name: "checkpoint state",
                value: cp.state.len() as f64,
                reason: "must hold one record per fluid particle",
            });
        }
        self.particles = cp.particles.clone();
        self.state.clone_from(&cp.state);
        self.time = cp.time;
        self.step = cp.step;
        self.lengths = None;
        let state_rates_ok = !Self::HAS_STATE || cp.state_rates.as_ref().is_some_and(|r| r.len() == nf);
        match &cp.rates {
            Some(r) if r.len() == nf && state_rates_ok => {
                self.rates.clone_from(r);
                if let Some(sr) = &cp.state_rates {
                    self.state_rates.clone_from(sr);
                }
                self.rates_valid = true;
            }
            _ => self.rates_valid = false,
        }
        Ok(())
    }

    /// The time step the criteria allow at the current state (rates must be valid).
    pub fn stable_dt(&self) -> Result<f64> {
        let ts = self.config.timestep;
        if let Some(dt) = ts.fixed {
            return Ok(dt);
        }
        let (alpha, _beta) = self.terms.artificial_viscosity();
        // A viscous material carries its own viscosity (μ/ρ per particle), where it acts.
        let mu_stress = if T::NEEDS_STRESS { self.material.dynamic_viscosity() } else { 0.0 };
        let criteria =
            timestep::Criteria { ts, av: 1.0 + 1.2 * alpha, nu_terms: self.terms.kinematic_viscosity(), mu_stress };
        timestep::stable_dt(&self.particles, &self.rates, criteria, self.time)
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
        while self.step_towards(t_end)?.is_some() {
            on_step(self);
        }
        Ok(())
    }

    /// One step of [`Solver::run_until`]: the stable step, shortened to land on `t_end`;
    /// `None` (and no step) once the clock is there. For runners that check something
    /// between steps (an interrupt), with the steps of `run_until` exactly.
    pub fn step_towards(&mut self, t_end: f64) -> Result<Option<f64>> {
        if self.time >= t_end * (1.0 - 1e-12) {
            return Ok(None);
        }
        if !self.rates_valid {
            self.evaluate()?;
        }
        let dt = self.stable_dt()?.min(t_end - self.time);
        self.step(Some(dt)).map(Some)
    }

    /// The material's state through one update of the integrator (nothing without state).
    fn advance_state(&mut self, dt: f64, stage: Stage) {
        if Self::HAS_STATE {
            let nf = self.particles.n_fluid();
            let m = self.material;
            let (advance, constrain) =
                (|s: &M::State, r: &M::State, dt| s.advance(r, dt), |s: &mut M::State| m.constrain(s));
            let state = (&mut self.state[..nf], &mut self.scratch.state0);
            integrate::advance_state(state, &self.state_rates, dt, stage, (advance, constrain));
        }
    }

    fn leapfrog(&mut self, dt: f64) -> Result<()> {
        let (dom, carried) = (self.config.domain, self.carried());
        // Kick, drift, and predict the end-of-step velocity/density for the evaluation.
        let (state, start) = step_state(&mut self.particles, &mut self.scratch);
        integrate::leapfrog_predict(state, start, &self.rates, dt, &dom, carried);
        self.advance_state(dt, Stage::LeapfrogPredict);
        self.evaluate()?;
        let (state, start) = step_state(&mut self.particles, &mut self.scratch);
        integrate::leapfrog_close(state, start, &self.rates, dt, carried);
        self.advance_state(dt, Stage::LeapfrogClose);
        // The rates were evaluated at the predicted state; keep them as the next step's
        // first kick (one evaluation per step).
        Ok(())
    }

    fn predictor_corrector(&mut self, dt: f64) -> Result<()> {
        let nf = self.particles.n_fluid();
        let (dom, carried) = (self.config.domain, self.carried());
        {
            let (s, p) = (&mut self.scratch, &self.particles);
            s.x0.clear();
            s.x0.extend_from_slice(&p.x[..nf]);
            s.v0.clear();
            s.v0.extend_from_slice(&p.v[..nf]);
            s.rho0.clear();
            s.rho0.extend_from_slice(&p.rho[..nf]);
            s.u0.clear();
            s.u0.extend_from_slice(&p.u[..nf]);
        }
        let (state, start) = step_state(&mut self.particles, &mut self.scratch);
        integrate::midpoint_predict(state, start, &self.rates, dt, &dom, carried);
        self.advance_state(dt, Stage::MidpointPredict);
        self.evaluate()?;
        let (state, start) = step_state(&mut self.particles, &mut self.scratch);
        integrate::midpoint_correct(state, start, &self.rates, dt, &dom, carried);
        self.advance_state(dt, Stage::MidpointCorrect);
        self.rates_valid = false;
        Ok(())
    }

    /// The integrated fields besides position and velocity.
    fn carried(&self) -> integrate::Carried {
        integrate::Carried { density: T::INTEGRATES_DENSITY, energy: E::NEEDS_ENERGY }
    }

    /// Re-orders the fluid by cell for memory locality (rates and state travel with the
    /// particles).
    fn resort(&mut self) -> Result<()> {
        self.resort_in(None)
    }

    /// Re-orders the fluid by cell as the re-sort does, with the cells counted from
    /// `origin` where given (see [`crate::GridFrame`]): a part of a distributed set sorted in
    /// the whole set's frame takes the order the whole set's sort gives its particles.
    ///
    /// Explained in [docs: distributed.md §4](sph-docs:distributed.html#4-migration-and-the-global-order).
    pub fn resort_in(&mut self, origin: Option<[f64; 3]>) -> Result<()> {
        let nf = self.particles.n_fluid();
        self.particles.clear_ghosts();
        self.state.truncate(if Self::HAS_STATE { nf } else { 0 });
        if nf == 0 {
            return Ok(()); // (a part of a distributed set may hold none for a while)
        }
        let h_max = Lengths::of(&self.particles.h).max;
        let frame = crate::GridFrame { origin, groups: None };
        self.grid.build_in(&self.particles.x, K::CUTOFF * h_max, &self.config.domain, frame)?;
        let s = &mut self.scratch;
        s.perm.clear();
        s.perm.extend_from_slice(self.grid.cell_order());
        self.particles.permute_fluid(&s.perm, &mut s.permute);
        if Self::HAS_STATE {
            permute(&mut self.state, &s.perm, &mut s.state_tmp);
        }
        // The cached rates travel with their particles, so the next step's first kick needs
        // no extra evaluation; the cell list and the ghosts are rebuilt by that step's own
        // evaluation (nothing reads them before it).
        let state_rates_ok = !Self::HAS_STATE || self.state_rates.len() == nf;
        if self.rates.len() == nf && state_rates_ok {
            permute(&mut self.rates, &s.perm, &mut s.rate_tmp);
            if Self::HAS_STATE {
                permute(&mut self.state_rates, &s.perm, &mut s.state_tmp);
            }
        } else {
            self.rates_valid = false;
        }
        Ok(())
    }

    /// Checks every fluid particle for non-finite or runaway values, its material state
    /// included; the error names the first offending particle (lowest index, so the report
    /// is deterministic) and the field.
    pub fn check_health(&self) -> Result<()> {
        let p = &self.particles;
        let diverged = |k: usize, field, value, reason| SphError::Diverged {
            step: self.step,
            time: self.time,
            id: p.id[k],
            field,
            value,
            reason,
        };
        if let Some((k, (field, value, reason))) = health::first_fault(p, &self.config.health, E::NEEDS_ENERGY) {
            return Err(diverged(k, field, value, reason));
        }
        if Self::HAS_STATE {
            let fields = <M::State as State<V>>::FIELDS;
            let state = &self.state[..p.n_fluid()];
            if let Some((k, c, value)) = health::first_state_fault(state, fields.len(), |s, c| s.component(c)) {
                return Err(diverged(k, fields[c], value, "non-finite material state"));
            }
        }
        Ok(())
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
        // The whole set's largest speed (a distributed run's ghost source reduces it).
        let u_max = self.ghosts.whole_max(self.particles.v[..nf].iter().fold(0.0f64, |a, v| a.max(v.norm())));
        if u_max == 0.0 {
            return Ok(());
        }
        // After a leapfrog step the particles (ghosts included) and their lengths are those
        // of the last evaluation.
        let lengths = match self.lengths.filter(|_| self.config.integrator == Integrator::Leapfrog) {
            Some(lengths) => {
                // The fluid's closing kick came after the ghosts were made.
                self.ghosts.refresh_kinematics(&mut self.particles)?;
                lengths
            }
            None => {
                self.particles.clear_ghosts();
                self.ghosts.generate(self.time, &mut self.particles)?;
                let lengths = Lengths::of(&self.particles.h);
                let frame = self.ghosts.grid_frame();
                self.grid.build_in(&self.particles.x, K::CUTOFF * lengths.max, &self.config.domain, frame)?;
                lengths
            }
        };
        let dom = self.config.domain;
        let density = T::INTEGRATES_DENSITY;
        let uniform_h = lengths.uniform.filter(|_| self.config.uniform_h_shortcut);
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
        self.state.truncate(if Self::HAS_STATE { nf } else { 0 });
        self.rates_valid = false;
        self.lengths = None;
        Ok(())
    }
}

/// The fields a step integrates (the first `nf` of each, the fluid), and their start-of-step
/// (or half-kicked) copies.
fn step_state<'a, V: Vector, S>(
    p: &'a mut Particles<V>,
    s: &'a mut Scratch<V, S>,
) -> (StepState<'a, V>, StepState<'a, V>) {
    let nf = p.n_fluid();
    let state = StepState::of(&mut p.x, &mut p.v, &mut p.rho, &mut p.u, nf);
    (state, StepState::of(&mut s.x0, &mut s.v0, &mut s.rho0, &mut s.u0, nf))
}

/// `v[k] = old v[perm[k]]` through the caller's buffer (no allocation when warm).
fn permute<T: Copy>(v: &mut Vec<T>, perm: &[u32], tmp: &mut Vec<T>) {
    tmp.clear();
    tmp.extend(perm.iter().map(|&k| v[k as usize]));
    core::mem::swap(v, tmp);
}
