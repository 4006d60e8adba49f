//! The reference state of a weakly compressible liquid under gravity, in one place.
//!
//! A liquid scene reads the same four constants in several places: the Tait equation of
//! state (ρ0, c0, γ), the Fourtakas δ-SPH term (all four, through the hydrostatic density
//! difference), the walls' ghost density (the Tait extrapolation under gravity) and the
//! solver's body force (g). [`Liquid`] holds them once, validated, and builds each part from
//! them, so a scene cannot give its walls another γ than its equation of state.

use crate::eos::Tait;
use crate::error::{Result, finite, positive};
use crate::terms::FourtakasDiffusion;
use crate::vector::Vector;

/// ρ0, c0, γ, the background pressure P0 and the gravity `g` of a weakly compressible liquid
/// scene.
///
/// Explained in [docs: eos.md §1](sph-docs:eos.html#1-tait-cole-equation--tait).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Liquid<V> {
    rho0: f64,
    c0: f64,
    gamma: f64,
    p0: f64,
    gravity: V,
}

impl<V: Vector> Liquid<V> {
    /// Validated: `rho0`, `c0`, `gamma` finite and > 0, every component of `gravity` finite;
    /// no background pressure (see [`Liquid::with_background_pressure`]).
    pub fn new(rho0: f64, c0: f64, gamma: f64, gravity: V) -> Result<Self> {
        positive("rho0", rho0)?;
        positive("c0", c0)?;
        positive("gamma", gamma)?;
        for a in 0..V::DIM {
            finite("gravity", gravity.get(a))?;
        }
        Ok(Self { rho0, c0, gamma, p0: 0.0, gravity })
    }
    /// The same liquid with the background pressure `p0` (finite).
    pub fn with_background_pressure(self, p0: f64) -> Result<Self> {
        Ok(Self { p0: finite("p0", p0)?, ..self })
    }
    /// Reference density ρ0.
    pub fn rho0(&self) -> f64 {
        self.rho0
    }
    /// Reference sound speed c0.
    pub fn c0(&self) -> f64 {
        self.c0
    }
    /// Tait exponent γ.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }
    /// Background pressure P0.
    pub fn p0(&self) -> f64 {
        self.p0
    }
    /// Gravity.
    pub fn gravity(&self) -> V {
        self.gravity
    }
    /// The Tait equation of state of the liquid.
    pub fn tait(&self) -> Result<Tait> {
        Tait::new(self.rho0, self.c0, self.gamma, self.p0)
    }
    /// The Fourtakas et al. (2019) density diffusion of strength `delta` for the liquid.
    pub fn fourtakas(&self, delta: f64) -> Result<FourtakasDiffusion<V>> {
        FourtakasDiffusion::new(delta, self.c0, self.rho0, self.gamma, self.gravity)
    }
    /// The solver's body force (`SolverConfig::body_force`).
    pub fn body_force(&self) -> Option<V> {
        Some(self.gravity)
    }
}
