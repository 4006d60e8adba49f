//! The stateless fluid materials: inviscid (`σ = −P I`) and Newtonian (seed eq. 30).

use super::{Material, ParticleAt};
use crate::error::{Result, non_negative};
use crate::gradient::strain_rate;
use crate::vector::{Matrix, Vector};

/// `σ = −P I`: the stress of an inviscid fluid (with `StressDivergence` the σ = 2 pressure
/// term), and the material of a scene that names none.
///
/// Derivation: [docs: viscosity.md §2](sph-docs:viscosity.html#2-stress-divergence-in-sph--stressdivergence-seed-eqs-130136).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inviscid;

impl<V: Vector> Material<V> for Inviscid {
    type State = ();
    #[inline(always)]
    fn evaluate(&self, at: &ParticleAt<'_, V, ()>) -> (V::Matrix, ()) {
        (V::Matrix::identity() * (-at.p), ())
    }
}

/// A Newtonian fluid, seed eq. 30: `σ = −(P + 2μ/3 tr d) I + 2μ d`, with `d` the strain
/// rate of the renormalised gradient of the viscous velocities (`Particles::viscous_velocities`:
/// the no-slip image of a no-slip ghost).
///
/// Derivation: [docs: viscosity.md §2](sph-docs:viscosity.html#2-stress-divergence-in-sph--stressdivergence-seed-eqs-130136).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Newtonian {
    mu: f64,
}

impl Newtonian {
    /// Validated constructor: the dynamic viscosity `μ` finite and ≥ 0.
    pub fn new(mu: f64) -> Result<Self> {
        Ok(Self { mu: non_negative("mu", mu)? })
    }
    /// The dynamic viscosity μ.
    pub fn mu(&self) -> f64 {
        self.mu
    }
}

impl<V: Vector> Material<V> for Newtonian {
    type State = ();
    const NEEDS_VELOCITY_GRADIENT: bool = true;
    #[inline(always)]
    fn evaluate(&self, at: &ParticleAt<'_, V, ()>) -> (V::Matrix, ()) {
        let d = strain_rate::<V>(&at.velocity_gradient);
        let iso = -(at.p + 2.0 * self.mu / 3.0 * d.trace());
        (V::Matrix::identity() * iso + d * (2.0 * self.mu), ())
    }
    fn dynamic_viscosity(&self) -> f64 {
        self.mu
    }
}
