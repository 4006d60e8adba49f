//! Materials: what a particle's stress tensor is, and what state it carries and integrates.
//!
//! A [`Material`] is the stage of a step between the neighbour sums and the pair pass. It may
//! own per-particle state ([`Material::State`], a record of any number of scalar, vector or
//! tensor fields), which the solver stores beside the particles, integrates in the
//! integrator's stages (the same half steps as the velocity and the density), permutes on a
//! re-sort, mirrors onto ghosts through the ghost source's images, saves in a
//! [`crate::solver::Checkpoint`] and checks in the health check. It reads the quantities of
//! the pre-pass it asks for (the renormalised velocity gradient) and gives the pair terms the
//! stress tensor they read (`Fields::stress`, e.g. `StressDivergence`).
//!
//! [`Inviscid`] (σ = −P I) and [`Newtonian`] (seed eq. 30) are the two stateless materials of
//! the crate; [`ElasticPlastic`] is the hypo-elastic J2 solid (docs page `solids.md`), its
//! state a [`SolidState`]. A plain fluid uses `Inviscid` and pays nothing for the seam (no state, no pass,
//! no memory: the stage runs only where a term reads the stress). Docs pages `viscosity.md`
//! and `adding-a-material.md`.

mod fluids;
mod morris1997_switch;
pub mod plasticity;
mod solid;

pub use fluids::{Inviscid, Newtonian};
pub use morris1997_switch::{MorrisMonaghanSwitch, SwitchState};
pub use plasticity::{FlowStress, JohnsonCook, LinearHardening, NoYield, radial_return};
pub use solid::{Elastic, ElasticPlastic, SolidState, jaumann_rate};

use crate::vector::{Matrix, Vector};

/// A per-particle record of a material's state: what the integrators advance.
///
/// Explained in [docs: adding-a-material.md](sph-docs:adding-a-material.html).
pub trait State<V: Vector>: Copy + core::fmt::Debug + Default + PartialEq + Send + Sync + 'static {
    /// The names of the record's components, in order: the field a health-check error names,
    /// and the columns of the output. Empty for a stateless material (then the solver keeps
    /// and integrates nothing).
    const FIELDS: &'static [&'static str];
    /// Component `k` of [`State::FIELDS`].
    fn component(&self, k: usize) -> f64;
    /// The record whose components are `c` (one per [`State::FIELDS`], in order): the
    /// inverse of [`State::component`], so that a record written out component by component
    /// (a checkpoint file) reads back with the same bits.
    fn from_components(c: &[f64]) -> Self;
    /// `self + rate · dt`, component by component: the integrators' update (the same
    /// operations as the density's, `ρ + dρ/dt · dt`).
    fn advance(&self, rate: &Self, dt: f64) -> Self;
    /// The record as seen through the orthogonal map `q` (a wall's mirror, from the ghost
    /// source's images): scalars unchanged, vectors `q a`, tensors `q A qᵀ`.
    fn mirror(&self, q: &V::Matrix) -> Self;
}

impl<V: Vector> State<V> for () {
    const FIELDS: &'static [&'static str] = &[];
    #[inline(always)]
    fn component(&self, _k: usize) -> f64 {
        0.0
    }
    #[inline(always)]
    fn from_components(_c: &[f64]) -> Self {}
    #[inline(always)]
    fn advance(&self, _rate: &Self, _dt: f64) -> Self {}
    #[inline(always)]
    fn mirror(&self, _q: &V::Matrix) -> Self {}
}

/// `q A qᵀ`, the image of a tensor under the orthogonal map `q` (a mirror: `q = I − 2 n nᵀ`).
///
/// Explained in [docs: adding-a-material.md](sph-docs:adding-a-material.html).
#[inline]
pub fn mirror_tensor<V: Vector>(a: &V::Matrix, q: &V::Matrix) -> V::Matrix {
    V::Matrix::from_fn(|r, c| {
        (0..V::DIM).map(|k| q.get(r, k) * (0..V::DIM).map(|l| a.get(k, l) * q.get(c, l)).sum::<f64>()).sum()
    })
}

/// What a material sees of one particle when it gives its stress and its state's rate.
///
/// Explained in [docs: adding-a-material.md](sph-docs:adding-a-material.html).
#[derive(Clone, Copy, Debug)]
pub struct ParticleAt<'a, V: Vector, S> {
    /// Density.
    pub rho: f64,
    /// Pressure (from the equation of state).
    pub p: f64,
    /// Sound speed (from the equation of state).
    pub c: f64,
    /// Specific internal energy.
    pub u: f64,
    /// Smoothing length.
    pub h: f64,
    /// The velocity gradient `(∇v)_ab = ∂v_a/∂x_b` of the viscous velocities, renormalised
    /// (docs `gradients.md` §5) or plain ([`Material::RENORMALISED_VELOCITY_GRADIENT`]),
    /// when the material asks for it
    /// ([`Material::NEEDS_VELOCITY_GRADIENT`]); zero otherwise.
    pub velocity_gradient: V::Matrix,
    /// The out-of-plane strain rate, the kernel's out-of-plane entry of the plain velocity
    /// gradient ([`crate::kernel::PairKernel::OUT_OF_PLANE`]: the hoop strain rate `U^r/r` of a
    /// ring kernel), when the material asks for the velocity gradient; 0 for every Cartesian
    /// kernel, where 2D is plane strain and 1D uniaxial strain (docs `solids.md` §4 and §10).
    pub out_of_plane_strain_rate: f64,
    /// The renormalised density gradient (docs `gradients.md` §5), when the material asks for
    /// it ([`Material::NEEDS_DENSITY_GRADIENT`]); zero otherwise.
    pub density_gradient: V,
    /// The renormalisation matrix `B = M⁻¹` (docs `gradients.md` §4) when the pre-pass
    /// computed it (the material asks for the renormalised velocity gradient or for the
    /// density gradient, or a term asks for the latter); the identity otherwise.
    pub renormalisation: V::Matrix,
    /// The particle's state (a ghost's is its source's, mirrored).
    pub state: &'a S,
}

/// A material: the stress tensor of every particle and the rate of its state.
///
/// Explained in [docs: adding-a-material.md](sph-docs:adding-a-material.html).
pub trait Material<V: Vector>: Copy + Send + Sync + core::fmt::Debug + 'static {
    /// The per-particle state (`()` for none).
    type State: State<V>;
    /// True when [`Material::evaluate`] reads [`ParticleAt::velocity_gradient`] (the
    /// solver then computes it, with the renormalisation matrix, in the pre-pass).
    const NEEDS_VELOCITY_GRADIENT: bool = false;
    /// True when [`Material::evaluate`] reads [`ParticleAt::density_gradient`].
    const NEEDS_DENSITY_GRADIENT: bool = false;
    /// Whether the velocity gradient it reads is renormalised (`B Σ_j V_j v_ji ⊗ ∇W`, exact
    /// for linear fields up to free surfaces; the default) or plain (`Σ_j V_j v_ji ⊗ ∇W`,
    /// the discrete adjoint of the stress divergence, so that the stress's work and the
    /// kinetic energy balance pair by pair: what a solid needs, docs `solids.md` §3).
    const RENORMALISED_VELOCITY_GRADIENT: bool = true;
    /// True when the material's state carries a per-particle artificial-viscosity
    /// coefficient ([`Material::alpha`]), what a switched viscosity reads
    /// (`Fields::alpha`, [`crate::terms::SwitchedViscosity`]); a scene whose terms read it
    /// with a material that has none does not compile.
    const SWITCHED: bool = false;
    /// The Cauchy stress `σ` of the particle (tension positive, what `Fields::stress` holds)
    /// and the rate of its state `dS/dt` (read for fluid particles only).
    fn evaluate(&self, at: &ParticleAt<'_, V, Self::State>) -> (V::Matrix, Self::State);
    /// Applied to the state after each update of the integrators (a plastic return to the
    /// yield surface, say). The default leaves it as it is.
    #[inline(always)]
    fn constrain(&self, _state: &mut Self::State) {}
    /// The state a fluid particle starts with (the solver's construction; the default
    /// record unless the material says otherwise: a switch starts at its α_min).
    fn initial_state(&self) -> Self::State {
        Self::State::default()
    }
    /// The particle's artificial-viscosity coefficient α from its state, for a
    /// [`Material::SWITCHED`] material (1 otherwise, never read).
    #[inline(always)]
    fn alpha(&self, _state: &Self::State) -> f64 {
        1.0
    }
    /// The largest dynamic viscosity `μ` the material applies (for the viscous time-step
    /// criterion, `ν = μ/ρ`).
    fn dynamic_viscosity(&self) -> f64 {
        0.0
    }
}

/// Whether the material `M` has state for the solver to keep (a non-empty [`State::FIELDS`]).
///
/// Explained in [docs: adding-a-material.md](sph-docs:adding-a-material.html).
pub const fn has_state<V: Vector, M: Material<V>>() -> bool {
    !<M::State as State<V>>::FIELDS.is_empty()
}
