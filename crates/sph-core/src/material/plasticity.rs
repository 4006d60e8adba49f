//! J2 (von Mises) plasticity: flow stresses and the radial return, written once for every
//! geometry (the Cartesian solids here, the r–z solids of `sph-axisym`).
//!
//! Docs page `solids.md` §5–§6.

use crate::error::{Result, SphError, non_negative};

/// The flow stress `σ_y(ε_p)` of a J2 material: its yield stress after an effective plastic
/// strain `ε_p`, and the hardening modulus `dσ_y/dε_p`.
///
/// Derivation: [docs: solids.md §5](sph-docs:solids.html#5-j2-plasticity-the-radial-return).
pub trait FlowStress: Copy + Send + Sync + core::fmt::Debug + 'static {
    /// False for a material that never yields: its return is compiled out.
    const YIELDS: bool;
    /// `σ_y(ε_p)`.
    fn flow_stress(&self, plastic_strain: f64) -> f64;
    /// `dσ_y/dε_p` (may be infinite at `ε_p = 0`, as Johnson–Cook's with `n < 1`).
    fn hardening_modulus(&self, plastic_strain: f64) -> f64;
}

/// No yield: a purely (hypo-)elastic solid.
///
/// Derivation: [docs: solids.md §3](sph-docs:solids.html#3-hypo-elastic-stress-the-jaumann-rate).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NoYield;

impl FlowStress for NoYield {
    const YIELDS: bool = false;
    fn flow_stress(&self, _plastic_strain: f64) -> f64 {
        f64::INFINITY
    }
    fn hardening_modulus(&self, _plastic_strain: f64) -> f64 {
        0.0
    }
}

/// Linear isotropic hardening: $\sigma_y = \sigma_{y0} + H \varepsilon_p$ (perfect plasticity
/// for `H = 0`).
///
/// Derivation: [docs: solids.md §5](sph-docs:solids.html#5-j2-plasticity-the-radial-return).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearHardening {
    yield_stress: f64,
    hardening_modulus: f64,
}

impl LinearHardening {
    /// Validated: the initial yield stress `σ_y0 ≥ 0` and the hardening modulus `H ≥ 0`.
    pub fn new(yield_stress: f64, hardening_modulus: f64) -> Result<Self> {
        Ok(Self {
            yield_stress: non_negative("yield_stress", yield_stress)?,
            hardening_modulus: non_negative("hardening_modulus", hardening_modulus)?,
        })
    }
}

impl FlowStress for LinearHardening {
    const YIELDS: bool = true;
    #[inline]
    fn flow_stress(&self, plastic_strain: f64) -> f64 {
        self.yield_stress + self.hardening_modulus * plastic_strain
    }
    #[inline]
    fn hardening_modulus(&self, _plastic_strain: f64) -> f64 {
        self.hardening_modulus
    }
}

/// The strain-hardening part of Johnson–Cook's flow stress (Johnson & Cook 1983),
/// $\sigma_y = A + B \varepsilon_p^{n}$. The strain-rate factor $1 + C \ln(\dot\varepsilon_p/\dot\varepsilon_0)$
/// and the thermal softening $1 - T_h^m$ ($T_h$ the homologous temperature) are not modelled (docs §6).
///
/// Derivation: [docs: solids.md §6](sph-docs:solids.html#6-johnson-cook-hardening).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JohnsonCook {
    a: f64,
    b: f64,
    n: f64,
}

impl JohnsonCook {
    /// Validated: `A ≥ 0`, `B ≥ 0`, `n ≥ 0` (OFHC copper: 90 MPa, 292 MPa, 0.31).
    pub fn new(a: f64, b: f64, n: f64) -> Result<Self> {
        let n = non_negative("n", n)?;
        if n > 0.0 && n < 1e-6 {
            let reason = "a hardening exponent this small is a step in σ_y: use n = 0";
            return Err(SphError::InvalidParameter { name: "n", value: n, reason });
        }
        Ok(Self { a: non_negative("a", a)?, b: non_negative("b", b)?, n })
    }
}

impl FlowStress for JohnsonCook {
    const YIELDS: bool = true;
    #[inline]
    fn flow_stress(&self, plastic_strain: f64) -> f64 {
        self.a + self.b * plastic_strain.max(0.0).powf(self.n)
    }
    #[inline]
    fn hardening_modulus(&self, plastic_strain: f64) -> f64 {
        if self.n == 0.0 { 0.0 } else { self.b * self.n * plastic_strain.max(0.0).powf(self.n - 1.0) }
    }
}

/// The radial return of J2 plasticity: given the trial equivalent stress
/// $q_t = \sqrt{3 S_t : S_t / 2}$ of an elastic update and the plastic strain `ε_p`, the
/// plastic multiplier Δλ solving $q_t - 3G\Delta\lambda = \sigma_y(\varepsilon_p + \Delta\lambda)$
/// and the factor $(q_t - 3G\Delta\lambda)/q_t$ that scales the trial deviator back onto the
/// yield surface. Returns `(scale, Δλ)`; `(1, 0)` inside the surface.
///
/// Newton's method in a bracket that shrinks every iteration (bisection when a Newton step
/// leaves it), at most 64 iterations: exact in one step for linear hardening, robust for an
/// infinite hardening modulus at `ε_p = 0`.
///
/// Derivation: [docs: solids.md §5](sph-docs:solids.html#5-j2-plasticity-the-radial-return).
#[inline]
pub fn radial_return<Y: FlowStress>(flow: &Y, shear_modulus: f64, q_trial: f64, plastic_strain: f64) -> (f64, f64) {
    let sy0 = flow.flow_stress(plastic_strain);
    // Inside the surface, or a NaN trial (the health check reports the NaN).
    if q_trial.partial_cmp(&sy0) != Some(core::cmp::Ordering::Greater) {
        return (1.0, 0.0);
    }
    let three_g = 3.0 * shear_modulus;
    let f = |dl: f64| q_trial - three_g * dl - flow.flow_stress(plastic_strain + dl);
    let (mut lo, mut hi) = (0.0, (q_trial - sy0) / three_g);
    let mut dl = (q_trial - sy0) / (three_g + flow.hardening_modulus(plastic_strain));
    if !(dl > lo && dl <= hi) {
        dl = 0.5 * (lo + hi);
    }
    let tol = 1e-15 * q_trial;
    for _ in 0..64 {
        let r = f(dl);
        if r.abs() <= tol {
            break;
        }
        if r > 0.0 {
            lo = dl;
        } else {
            hi = dl;
        }
        let newton = dl + r / (three_g + flow.hardening_modulus(plastic_strain + dl));
        dl = if newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
        if hi - lo <= 1e-16 * hi {
            break;
        }
    }
    ((q_trial - three_g * dl) / q_trial, dl)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_hardening_returns_exactly_onto_the_hardened_surface() {
        let (g, flow) = (44e9, LinearHardening::new(400e6, 100e6).unwrap());
        let (q, ep) = (900e6, 0.01);
        let (scale, dl) = radial_return(&flow, g, q, ep);
        assert!((dl - (q - flow.flow_stress(ep)) / (3.0 * g + 100e6)).abs() < 1e-18);
        assert!((scale * q - flow.flow_stress(ep + dl)).abs() < 1e-6, "{} vs {}", scale * q, flow.flow_stress(ep + dl));
        assert_eq!(radial_return(&flow, g, 300e6, 0.0), (1.0, 0.0));
    }

    #[test]
    fn johnson_cook_return_solves_its_consistency_condition() {
        let (g, flow) = (44e9, JohnsonCook::new(90e6, 292e6, 0.31).unwrap());
        for (q, ep) in [(2e9, 0.0), (300e6, 0.05), (5e9, 0.3)] {
            let (scale, dl) = radial_return(&flow, g, q, ep);
            assert!(dl > 0.0);
            let residual = scale * q - flow.flow_stress(ep + dl);
            assert!(residual.abs() < 1e-6 * q, "q = {q}, ε_p = {ep}: residual {residual}");
        }
        assert!(JohnsonCook::new(90e6, -1.0, 0.31).unwrap_err().to_string().contains("`b` = -1"));
        assert!(LinearHardening::new(-1.0, 0.0).unwrap_err().to_string().contains("`yield_stress` = -1"));
    }

    #[test]
    fn no_yield_never_returns() {
        assert_eq!(radial_return(&NoYield, 1.0, 1e30, 0.0), (1.0, 0.0));
        assert_eq!(radial_return(&LinearHardening::new(1.0, 0.0).unwrap(), 1.0, f64::NAN, 0.0), (1.0, 0.0));
    }
}
