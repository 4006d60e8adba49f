//! Particle storage: structure of arrays with stable ids.
//!
//! Fluid particles occupy indices `0..n_fluid()`; ghost (boundary) particles, regenerated
//! every step by a [`crate::GhostSource`], follow them. Re-ordering (by cell, for locality)
//! permutes every field together, so `id` stays attached to its particle.

use crate::error::{Result, SphError};
use crate::vector::Vector;

/// What a particle is.
///
/// Explained in [docs: walls.md](sph-docs:walls.html).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
#[repr(u8)]
pub enum ParticleKind {
    /// Integrated fluid particle.
    #[default]
    Fluid = 0,
    /// Ghost or boundary particle: a neighbour in every sum, never integrated.
    Ghost = 1,
    /// A fluid-range particle held in place (the clamped root of a cantilever): in every sum
    /// and integrated like a fluid particle (density, energy, a material's state), but its
    /// acceleration is zero and its velocity stays zero ([`Particles::clamp`]).
    Clamped = 2,
    /// A particle another part of a distributed set integrates (a rank's halo): after the
    /// fluid like a ghost, a neighbour in every sum as the fluid particle it is there, never
    /// integrated here ([`Particles::push_halo`]).
    Halo = 3,
}

/// The initial state of one particle.
///
/// Explained in [docs: usage.md, A minimal run](sph-docs:usage.html#a-minimal-run).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleInit<V> {
    /// Position.
    pub x: V,
    /// Velocity.
    pub v: V,
    /// Mass (> 0).
    pub m: f64,
    /// Density (> 0).
    pub rho: f64,
    /// Smoothing length (> 0).
    pub h: f64,
    /// Specific internal energy (only used by caloric equations of state).
    pub u: f64,
}

/// Structure-of-arrays particle storage.
///
/// Explained in [docs: neighbours.md §3](sph-docs:neighbours.html#3-storage-and-speed).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Particles<V: Vector> {
    /// Stable ids, unchanged by re-ordering.
    pub id: Vec<u64>,
    /// Particle kinds.
    pub kind: Vec<ParticleKind>,
    /// Positions.
    pub x: Vec<V>,
    /// Velocities.
    pub v: Vec<V>,
    /// Masses.
    pub m: Vec<f64>,
    /// Densities.
    pub rho: Vec<f64>,
    /// Pressures (from the equation of state).
    pub p: Vec<f64>,
    /// Sound speeds (from the equation of state).
    pub c: Vec<f64>,
    /// Specific internal energies.
    pub u: Vec<f64>,
    /// Smoothing lengths.
    pub h: Vec<f64>,
    /// The velocities viscous terms see: empty (then they see [`Particles::v`]), or one per
    /// particle, set when a ghost source gives its ghosts a viscous velocity of their own
    /// (see [`Particles::push_ghost_with_viscous_velocity`]).
    v_viscous: Vec<V>,
    n_fluid: usize,
    n_clamped: usize,
}

impl<V: Vector> Particles<V> {
    /// Validated construction of a fluid set: rejects an empty set and any non-finite or
    /// non-positive mass, density or smoothing length, and non-finite positions, velocities
    /// or energies, naming the particle and field.
    pub fn from_init(init: &[ParticleInit<V>]) -> Result<Self> {
        if init.is_empty() {
            return Err(SphError::EmptyParticleSet);
        }
        let mut p = Self::default();
        for (k, pi) in init.iter().enumerate() {
            let id = k as u64;
            check_vec(id, "x", pi.x)?;
            check_vec(id, "v", pi.v)?;
            check_pos(id, "m", pi.m)?;
            check_pos(id, "rho", pi.rho)?;
            check_pos(id, "h", pi.h)?;
            if !pi.u.is_finite() {
                return Err(bad(id, "u", pi.u, "must be finite"));
            }
            p.push(id, ParticleKind::Fluid, pi, 0.0, 0.0);
        }
        p.n_fluid = init.len();
        Ok(p)
    }

    fn push(&mut self, id: u64, kind: ParticleKind, pi: &ParticleInit<V>, pr: f64, c: f64) {
        self.id.push(id);
        self.kind.push(kind);
        self.x.push(pi.x);
        self.v.push(pi.v);
        self.m.push(pi.m);
        self.rho.push(pi.rho);
        self.p.push(pr);
        self.c.push(c);
        self.u.push(pi.u);
        self.h.push(pi.h);
    }

    /// Total number of particles (fluid and ghosts).
    #[inline]
    pub fn len(&self) -> usize {
        self.x.len()
    }
    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    /// Number of fluid particles (they come first).
    #[inline]
    pub fn n_fluid(&self) -> usize {
        self.n_fluid
    }
    /// Holds in place every fluid particle for which `select(index, position)` is true: it
    /// becomes [`ParticleKind::Clamped`] with zero velocity. Returns how many are clamped
    /// now. Clamped particles keep their kind through re-sorts and checkpoints.
    ///
    /// Explained in [docs: solids.md §7](sph-docs:solids.html#7-clamped-particles).
    pub fn clamp(&mut self, mut select: impl FnMut(usize, &V) -> bool) -> usize {
        for k in 0..self.n_fluid {
            if self.kind[k] == ParticleKind::Fluid && select(k, &self.x[k]) {
                self.kind[k] = ParticleKind::Clamped;
                self.v[k] = V::zero();
                self.n_clamped += 1;
            }
        }
        self.n_clamped
    }
    /// Number of clamped particles (a part of the fluid range).
    #[inline]
    pub fn n_clamped(&self) -> usize {
        self.n_clamped
    }
    /// Removes every ghost, keeping the fluid (capacity is kept: no allocation when warm).
    pub fn clear_ghosts(&mut self) {
        let n = self.n_fluid;
        self.id.truncate(n);
        self.kind.truncate(n);
        self.x.truncate(n);
        self.v.truncate(n);
        self.m.truncate(n);
        self.rho.truncate(n);
        self.p.truncate(n);
        self.c.truncate(n);
        self.u.truncate(n);
        self.h.truncate(n);
        self.v_viscous.clear();
    }
    /// Appends a ghost particle with the given state and pressure (the EOS refreshes `p`
    /// and `c` before the force pass). `source_id` is the id of its fluid image, offset
    /// by `u64::MAX/2` so ghosts never collide with fluid ids.
    pub fn push_ghost(&mut self, source_id: u64, state: &ParticleInit<V>) {
        self.push(source_id | (1u64 << 63), ParticleKind::Ghost, state, 0.0, 0.0);
        if !self.v_viscous.is_empty() {
            self.v_viscous.push(state.v);
        }
    }

    /// Appends a fluid particle that another part of a distributed set integrates (kind
    /// [`ParticleKind::Halo`], after the fluid; [`Particles::clear_ghosts`] removes it). Its
    /// id is its own, so the health report and the output name it as its owner does.
    ///
    /// Explained in [docs: distributed.md §3](sph-docs:distributed.html#3-the-halo-is-a-ghost-source).
    pub fn push_halo(&mut self, id: u64, state: &ParticleInit<V>) {
        self.push(id, ParticleKind::Halo, state, 0.0, 0.0);
        if !self.v_viscous.is_empty() {
            self.v_viscous.push(state.v);
        }
    }

    /// Appends a fluid particle (kind [`ParticleKind::Fluid`] or [`ParticleKind::Clamped`])
    /// with its id: how a distributed run receives the particles that move to its part.
    /// Refused while ghosts are present (the fluid comes first).
    ///
    /// Explained in [docs: distributed.md §4](sph-docs:distributed.html#4-migration-and-the-global-order).
    pub fn push_fluid(&mut self, id: u64, kind: ParticleKind, state: &ParticleInit<V>) -> Result<()> {
        if self.len() != self.n_fluid || !matches!(kind, ParticleKind::Fluid | ParticleKind::Clamped) {
            return Err(bad(id, "kind", kind as u8 as f64, "only fluid or clamped particles, before any ghost"));
        }
        check_vec(id, "x", state.x)?;
        check_vec(id, "v", state.v)?;
        check_pos(id, "m", state.m)?;
        check_pos(id, "rho", state.rho)?;
        check_pos(id, "h", state.h)?;
        self.push(id, kind, state, 0.0, 0.0);
        self.n_fluid += 1;
        self.n_clamped += usize::from(kind == ParticleKind::Clamped);
        Ok(())
    }

    /// Removes every particle, fluid included (capacity is kept).
    pub fn clear(&mut self) {
        self.n_fluid = 0;
        self.n_clamped = 0;
        self.clear_ghosts();
    }

    /// The state of particle `k` as a [`ParticleInit`] (what [`Particles::push_fluid`] and
    /// [`Particles::push_halo`] take).
    pub fn init_of(&self, k: usize) -> ParticleInit<V> {
        ParticleInit { x: self.x[k], v: self.v[k], m: self.m[k], rho: self.rho[k], h: self.h[k], u: self.u[k] }
    }

    /// Appends a ghost (as [`Particles::push_ghost`]) whose velocity in the viscous terms,
    /// `v_viscous`, differs from the velocity `state.v` every other term sees.
    ///
    /// Why two velocities: a no-slip wall needs the odd image of the tangential velocity in
    /// the shear terms, but in the continuity equation that image breaks the mirror symmetry
    /// of the ghost layer, so the discrete divergence is no longer the adjoint of the
    /// pressure gradient and acoustic energy grows (the no-slip tank of `cargo xtask stress`,
    /// case long-run). The ghost then carries the free-slip image in `v` and the no-slip
    /// image here (docs `walls.md`, §3.6). The first such ghost after
    /// [`Particles::clear_ghosts`] copies every current velocity into the viscous set;
    /// capacity is kept, so a warm step allocates nothing.
    pub fn push_ghost_with_viscous_velocity(&mut self, source_id: u64, state: &ParticleInit<V>, v_viscous: V) {
        if self.v_viscous.is_empty() {
            self.v_viscous.extend_from_slice(&self.v);
        }
        self.push(source_id | (1u64 << 63), ParticleKind::Ghost, state, 0.0, 0.0);
        self.v_viscous.push(v_viscous);
    }

    /// True when some ghost was pushed with its own viscous velocity since the last
    /// [`Particles::clear_ghosts`] (then [`Particles::viscous_velocities`] is a separate set).
    #[inline]
    pub fn has_viscous_velocities(&self) -> bool {
        !self.v_viscous.is_empty()
    }

    /// The velocities the viscous terms see: [`Particles::v`], except for ghosts pushed with
    /// [`Particles::push_ghost_with_viscous_velocity`].
    #[inline]
    pub fn viscous_velocities(&self) -> &[V] {
        if self.v_viscous.is_empty() { &self.v } else { &self.v_viscous }
    }

    /// Total fluid mass.
    pub fn fluid_mass(&self) -> f64 {
        self.m[..self.n_fluid].iter().sum()
    }
    /// Total fluid linear momentum.
    pub fn fluid_momentum(&self) -> V {
        let mut s = V::zero();
        for k in 0..self.n_fluid {
            s += self.v[k] * self.m[k];
        }
        s
    }
    /// Total fluid kinetic energy.
    pub fn fluid_kinetic_energy(&self) -> f64 {
        (0..self.n_fluid).map(|k| 0.5 * self.m[k] * self.v[k].norm2()).sum()
    }
    /// Total fluid energy `Σ m (½|v|² + u)`, kinetic plus internal: what the energy equation
    /// conserves.
    ///
    /// Derivation: [docs: conservation.md §5.3](sph-docs:conservation.html#53-the-energy-equation-and-total-energy).
    pub fn fluid_total_energy(&self) -> f64 {
        self.fluid_kinetic_energy() + (0..self.n_fluid).map(|k| self.m[k] * self.u[k]).sum::<f64>()
    }

    /// Re-orders the fluid particles so that fluid slot `k` receives old slot `perm[k]`.
    /// `perm` must be a permutation of `0..n_fluid()`; ghosts must have been cleared.
    /// `scratch` buffers are reused, so a warm call allocates nothing.
    pub fn permute_fluid(&mut self, perm: &[u32], scratch: &mut PermuteScratch<V>) {
        debug_assert_eq!(perm.len(), self.n_fluid);
        debug_assert_eq!(self.len(), self.n_fluid);
        debug_assert!(self.v_viscous.is_empty());
        fn apply<T: Copy>(v: &mut Vec<T>, perm: &[u32], tmp: &mut Vec<T>) {
            tmp.clear();
            tmp.extend(perm.iter().map(|&k| v[k as usize]));
            core::mem::swap(v, tmp);
        }
        apply(&mut self.id, perm, &mut scratch.u64s);
        apply(&mut self.kind, perm, &mut scratch.kinds);
        apply(&mut self.x, perm, &mut scratch.vecs);
        apply(&mut self.v, perm, &mut scratch.vecs);
        for f in [&mut self.m, &mut self.rho, &mut self.p, &mut self.c, &mut self.u, &mut self.h] {
            apply(f, perm, &mut scratch.f64s);
        }
    }

    /// Index of the particle with stable id `id`, if any (linear search; for tests/tools).
    pub fn index_of(&self, id: u64) -> Option<usize> {
        self.id.iter().position(|&k| k == id)
    }
}

/// Reusable buffers for [`Particles::permute_fluid`].
///
/// Explained in [docs: neighbours.md §3](sph-docs:neighbours.html#3-storage-and-speed).
#[derive(Clone, Debug, Default)]
pub struct PermuteScratch<V> {
    u64s: Vec<u64>,
    kinds: Vec<ParticleKind>,
    vecs: Vec<V>,
    f64s: Vec<f64>,
}

fn bad(id: u64, field: &'static str, value: f64, reason: &'static str) -> SphError {
    SphError::InvalidParticle { id, field, value, reason }
}

fn check_pos(id: u64, field: &'static str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 { Ok(()) } else { Err(bad(id, field, v, "must be finite and > 0")) }
}

fn check_vec<V: Vector>(id: u64, field: &'static str, v: V) -> Result<()> {
    for a in 0..V::DIM {
        if !v.get(a).is_finite() {
            return Err(bad(id, field, v.get(a), "must be finite"));
        }
    }
    Ok(())
}
