//! Equations of state: pressure and sound speed from density (and internal energy).
//!
//! Docs page `eos.md`. The seed's eq. 35 (and its copy eq. 73) writes `(γ/γ0)^γ`; the ratio
//! is the density ratio `(ρ/ρ0)^γ` (errata eq. 35).

mod solid;

pub use solid::{ElasticModuli, MieGruneisen, SolidEos};

use crate::error::{Result, SphError, finite, positive};

/// A barotropic or caloric equation of state.
///
/// Derivation: [docs: eos.md](sph-docs:eos.html).
pub trait EquationOfState: Copy + Send + Sync + core::fmt::Debug + 'static {
    /// Pressure from density `rho` and specific internal energy `u`.
    fn pressure(&self, rho: f64, u: f64) -> f64;
    /// Adiabatic sound speed.
    fn sound_speed(&self, rho: f64, u: f64) -> f64;
    /// Whether the scheme must integrate the energy equation.
    const NEEDS_ENERGY: bool;
}

/// Tait (Cole) equation, corrected seed eq. 35 (docs page `eos.md`):
///
/// $$P = P_0 + \frac{\rho_0 c_0^2}{\gamma}\left[\left(\frac{\rho}{\rho_0}\right)^\gamma - 1\right],
/// \qquad c^2 = \frac{dP}{d\rho} = c_0^2 \left(\frac{\rho}{\rho_0}\right)^{\gamma - 1}.$$
///
/// Derivation: [docs: eos.md §1](sph-docs:eos.html#1-tait-cole-equation--tait).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tait {
    rho0: f64,
    c0: f64,
    gamma: f64,
    p0: f64,
    b: f64,
    inv_rho0: f64,
}

impl Tait {
    /// Validated constructor: `rho0 > 0`, `c0 > 0`, `gamma > 0`, `p0` finite.
    pub fn new(rho0: f64, c0: f64, gamma: f64, p0: f64) -> Result<Self> {
        positive("rho0", rho0)?;
        positive("c0", c0)?;
        positive("gamma", gamma)?;
        finite("p0", p0)?;
        Ok(Self { rho0, c0, gamma, p0, b: rho0 * c0 * c0 / gamma, inv_rho0: 1.0 / rho0 })
    }
    /// Reference density ρ0.
    pub fn rho0(&self) -> f64 {
        self.rho0
    }
    /// Reference sound speed c0.
    pub fn c0(&self) -> f64 {
        self.c0
    }
    /// Polytropic exponent γ.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }
    /// Background pressure P0.
    pub fn p0(&self) -> f64 {
        self.p0
    }
    /// The density at `depth` below a free surface (where ρ = ρ0) of the liquid at
    /// hydrostatic rest under gravity `g`: integrating dp = ρ g dd through the Tait law,
    /// $\rho = \rho_0 \left[1 + (\gamma - 1) g d / c_0^2\right]^{1/(\gamma - 1)}$
    /// ($\rho_0 e^{g d / c_0^2}$ for γ = 1); derived in
    /// [docs: walls.md §5](sph-docs:walls.html#5-the-ghost-density-integrating-through-the-tait-law-seed-eqs-6973),
    /// checked by `tait_hydrostatic_density_balances_gravity`.
    pub fn hydrostatic_density(&self, g: f64, depth: f64) -> f64 {
        let (rho0, c0, gamma) = (self.rho0, self.c0, self.gamma);
        if (gamma - 1.0).abs() < 1e-12 {
            rho0 * (g * depth / (c0 * c0)).exp()
        } else {
            rho0 * (1.0 + (gamma - 1.0) * g * depth / (c0 * c0)).powf(1.0 / (gamma - 1.0))
        }
    }
    /// Inverse: $\rho(P) = \rho_0 \left[1 + \gamma (P - P_0)/(\rho_0 c_0^2)\right]^{1/\gamma}$; error where
    /// the bracket is ≤ 0 (tension beyond the cavitation limit $P_0 - \rho_0 c_0^2/\gamma$).
    pub fn density(&self, p: f64) -> Result<f64> {
        let arg = 1.0 + (p - self.p0) / self.b;
        if arg.is_nan() || arg <= 0.0 || !p.is_finite() {
            return Err(SphError::InvalidParameter {
                name: "p",
                value: p,
                reason: "below the Tait cavitation limit P0 − ρ0 c0²/γ",
            });
        }
        Ok(self.rho0 * arg.powf(1.0 / self.gamma))
    }
}

impl EquationOfState for Tait {
    const NEEDS_ENERGY: bool = false;
    #[inline(always)]
    fn pressure(&self, rho: f64, _u: f64) -> f64 {
        let ratio = rho * self.inv_rho0;
        // γ = 7 is the common case: integer power avoids powf in the hot loop.
        let pow = if self.gamma == 7.0 {
            let r2 = ratio * ratio;
            r2 * r2 * r2 * ratio
        } else {
            general_power(ratio, self.gamma)
        };
        self.p0 + self.b * (pow - 1.0)
    }
    #[inline(always)]
    fn sound_speed(&self, rho: f64, _u: f64) -> f64 {
        let ratio = rho * self.inv_rho0;
        if self.gamma == 7.0 {
            self.c0 * ratio * ratio * ratio
        } else {
            self.c0 * general_power(ratio, 0.5 * (self.gamma - 1.0))
        }
    }
}

/// `x^y` behind a call the optimiser cannot hoist: written inline, `powf` is a side-effect-
/// free intrinsic, and LLVM turned the γ = 7 branch above into a select that evaluated both
/// sides, calling `pow` twice per particle for nothing (3.5 % of a 2D dam-break step).
#[inline(never)]
fn general_power(x: f64, y: f64) -> f64 {
    x.powf(y)
}

/// The linear ($\gamma = 1$) weakly compressible law $P = P_0 + c_0^2 (\rho - \rho_0)$, constant sound speed.
///
/// Derivation: [docs: eos.md §2](sph-docs:eos.html#2-linear-law--lineareos).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearEos {
    rho0: f64,
    c0: f64,
    p0: f64,
}

impl LinearEos {
    /// Validated constructor.
    pub fn new(rho0: f64, c0: f64, p0: f64) -> Result<Self> {
        positive("rho0", rho0)?;
        positive("c0", c0)?;
        finite("p0", p0)?;
        Ok(Self { rho0, c0, p0 })
    }
    /// Inverse $\rho(P) = \rho_0 + (P - P_0)/c_0^2$.
    pub fn density(&self, p: f64) -> f64 {
        self.rho0 + (p - self.p0) / (self.c0 * self.c0)
    }
    /// Reference density.
    pub fn rho0(&self) -> f64 {
        self.rho0
    }
    /// Sound speed.
    pub fn c0(&self) -> f64 {
        self.c0
    }
}

impl EquationOfState for LinearEos {
    const NEEDS_ENERGY: bool = false;
    #[inline(always)]
    fn pressure(&self, rho: f64, _u: f64) -> f64 {
        self.p0 + self.c0 * self.c0 * (rho - self.rho0)
    }
    #[inline(always)]
    fn sound_speed(&self, _rho: f64, _u: f64) -> f64 {
        self.c0
    }
}

/// Ideal gas $P = (\gamma - 1) \rho u$, $c = \sqrt{\gamma P/\rho}$.
///
/// Derivation: [docs: eos.md §3](sph-docs:eos.html#3-ideal-gas--idealgas).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IdealGas {
    gamma: f64,
}

impl IdealGas {
    /// Validated constructor: `gamma > 1`.
    pub fn new(gamma: f64) -> Result<Self> {
        if !(gamma.is_finite() && gamma > 1.0) {
            return Err(SphError::InvalidParameter {
                name: "gamma",
                value: gamma,
                reason: "an ideal gas needs a finite γ > 1",
            });
        }
        Ok(Self { gamma })
    }
    /// Ratio of specific heats.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }
    /// Specific internal energy from pressure and density, $u = P / ((\gamma - 1) \rho)$.
    pub fn energy(&self, rho: f64, p: f64) -> f64 {
        p / ((self.gamma - 1.0) * rho)
    }
}

impl EquationOfState for IdealGas {
    const NEEDS_ENERGY: bool = true;
    #[inline(always)]
    fn pressure(&self, rho: f64, u: f64) -> f64 {
        (self.gamma - 1.0) * rho * u
    }
    #[inline(always)]
    fn sound_speed(&self, _rho: f64, u: f64) -> f64 {
        // c² = γ P/ρ = γ(γ−1) u; clamp so a transiently negative u cannot produce NaN here
        // (the health check reports it instead).
        (self.gamma * (self.gamma - 1.0) * u.max(0.0)).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tait_sound_speed_is_the_pressure_derivative() {
        let e = Tait::new(1000.0, 20.0, 7.0, 0.0).unwrap();
        let rho = 1013.0;
        let d = 1e-4;
        let dp = (e.pressure(rho + d, 0.0) - e.pressure(rho - d, 0.0)) / (2.0 * d);
        assert!((dp.sqrt() - e.sound_speed(rho, 0.0)).abs() < 1e-6);
        assert_eq!(e.pressure(1000.0, 0.0), 0.0);
    }

    #[test]
    fn tait_hydrostatic_density_balances_gravity() {
        // dp/dd = ρ g along the profile, for γ = 7 and the γ = 1 limit.
        for gamma in [7.0, 1.0] {
            let (e, g) = (Tait::new(1000.0, 20.0, gamma, 0.0).unwrap(), 9.81);
            assert_eq!(e.hydrostatic_density(g, 0.0), 1000.0);
            for depth in [0.5, 2.0, 8.0] {
                let h = 1e-4;
                let p = |d: f64| e.pressure(e.hydrostatic_density(g, d), 0.0);
                let dp = (p(depth + h) - p(depth - h)) / (2.0 * h);
                let rho_g = e.hydrostatic_density(g, depth) * g;
                assert!((dp - rho_g).abs() < 1e-6 * rho_g, "γ = {gamma}, d = {depth}: {dp} vs {rho_g}");
            }
        }
    }

    #[test]
    fn ideal_gas_sound_speed() {
        let g = IdealGas::new(1.4).unwrap();
        let (rho, u) = (1.0, 2.5);
        let p = g.pressure(rho, u);
        assert!((p - 1.0).abs() < 1e-15);
        assert!((g.sound_speed(rho, u) - (1.4f64).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn bad_eos_parameters_are_named() {
        let e = Tait::new(1000.0, 0.0, 7.0, 0.0).unwrap_err();
        assert!(e.to_string().contains("`c0` = 0"));
        let e = Tait::new(1000.0, 10.0, -1.0, 0.0).unwrap_err();
        assert!(e.to_string().contains("`gamma` = -1"));
        assert!(IdealGas::new(f64::NAN).is_err());
        assert!(Tait::new(f64::INFINITY, 1.0, 1.0, 0.0).is_err());
    }
}
