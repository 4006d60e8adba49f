//! The Morris & Monaghan (1997) viscosity switch: a per-particle artificial-viscosity
//! coefficient α that rises where the flow is compressed and decays back elsewhere.

use super::{Material, ParticleAt, State};
use crate::error::{Result, SphError, positive};
use crate::vector::{Matrix, Vector};

/// The switch's per-particle state: the viscosity coefficient α of the particle.
///
/// Derivation: [docs: shocks.md §5](sph-docs:shocks.html#5-viscosity-switches).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SwitchState {
    /// The particle's artificial-viscosity coefficient α (the viscosity's β is a fixed
    /// multiple of it, [`crate::terms::SwitchedViscosity`]).
    pub alpha: f64,
}

impl<V: Vector> State<V> for SwitchState {
    const FIELDS: &'static [&'static str] = &["alpha"];
    #[inline]
    fn component(&self, _k: usize) -> f64 {
        self.alpha
    }
    fn from_components(c: &[f64]) -> Self {
        Self { alpha: c.first().copied().unwrap_or(0.0) }
    }
    #[inline]
    fn advance(&self, rate: &Self, dt: f64) -> Self {
        Self { alpha: self.alpha + rate.alpha * dt }
    }
    /// A scalar: the same on either side of a mirror.
    #[inline]
    fn mirror(&self, _q: &V::Matrix) -> Self {
        *self
    }
}

/// The Morris–Monaghan switch (Morris & Monaghan 1997, with the `(α_max − α)` factor of their
/// strong-shock source): an inviscid fluid (`σ = −P I`) whose particles carry α, integrated
/// with the other fields,
///
/// $$\frac{d\alpha_i}{dt} = -\frac{\alpha_i - \alpha_{\min}}{\tau_i} +
///   \max(-\nabla\cdot\mathbf v_i, 0) (\alpha_{\max} - \alpha_i),
///   \qquad \tau_i = \frac{h_i}{\ell c_i},$$
///
/// and held in `[α_min, α_max]` after each update. `∇·v` is the plain SPH divergence
/// `Σ_j V_j (v_j − v_i)·∇_i W_ij` (the trace of the material stage's velocity gradient, plus
/// the hoop entry `U^r/r` of a ring kernel in r–z). The pair term that reads α is
/// [`crate::terms::SwitchedViscosity`] ([`MorrisMonaghanSwitch::viscosity`]).
///
/// Derivation: [docs: shocks.md §5](sph-docs:shocks.html#5-viscosity-switches).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MorrisMonaghanSwitch {
    alpha_min: f64,
    alpha_max: f64,
    decay: f64,
}

impl MorrisMonaghanSwitch {
    /// Validated constructor: `0 ≤ α_min < α_max` (finite), and the decay constant `ℓ > 0`
    /// (Morris & Monaghan take ℓ = 0.1–0.2: α relaxes over 5–10 smoothing lengths of sound
    /// travel).
    pub fn new(alpha_min: f64, alpha_max: f64, decay: f64) -> Result<Self> {
        let alpha_min = crate::error::non_negative("alpha_min", alpha_min)?;
        let alpha_max = positive("alpha_max", alpha_max)?;
        if alpha_max <= alpha_min {
            return Err(SphError::InvalidParameter {
                name: "alpha_max",
                value: alpha_max,
                reason: "must exceed alpha_min",
            });
        }
        Ok(Self { alpha_min, alpha_max, decay: positive("decay", decay)? })
    }
    /// `(α_min, α_max, ℓ)`.
    pub fn parameters(&self) -> (f64, f64, f64) {
        (self.alpha_min, self.alpha_max, self.decay)
    }
    /// The pair term that reads the particles' α: Monaghan's viscosity with
    /// `α_ij = (α_i + α_j)/2` and `β_ij = beta_ratio α_ij` (Morris & Monaghan: 2), with
    /// `ENERGY` its heating.
    pub fn viscosity<const ENERGY: bool>(&self, beta_ratio: f64) -> Result<crate::terms::SwitchedViscosity<ENERGY>> {
        crate::terms::SwitchedViscosity::new(self.alpha_max, beta_ratio)
    }
}

impl<V: Vector> Material<V> for MorrisMonaghanSwitch {
    type State = SwitchState;
    const NEEDS_VELOCITY_GRADIENT: bool = true;
    // The plain divergence: Morris & Monaghan's, and no matrix to invert.
    const RENORMALISED_VELOCITY_GRADIENT: bool = false;
    const SWITCHED: bool = true;
    #[inline]
    fn evaluate(&self, at: &ParticleAt<'_, V, SwitchState>) -> (V::Matrix, SwitchState) {
        let div_v = at.velocity_gradient.trace() + at.out_of_plane_strain_rate;
        let alpha = at.state.alpha;
        // (α − α_min)/τ written as (α − α_min) ℓ c/h: no division by a cold gas's c = 0.
        let decay = (alpha - self.alpha_min) * self.decay * at.c / at.h;
        let source = (-div_v).max(0.0) * (self.alpha_max - alpha);
        (V::Matrix::identity() * (-at.p), SwitchState { alpha: source - decay })
    }
    #[inline]
    fn constrain(&self, state: &mut SwitchState) {
        state.alpha = state.alpha.clamp(self.alpha_min, self.alpha_max);
    }
    fn initial_state(&self) -> SwitchState {
        SwitchState { alpha: self.alpha_min }
    }
    #[inline(always)]
    fn alpha(&self, state: &SwitchState) -> f64 {
        state.alpha
    }
}
