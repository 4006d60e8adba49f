//! Equations of state for solids: the elastic moduli, the longitudinal wave speed a solid's
//! time step and viscosity see, and the Mie–Grüneisen law of shock physics.
//!
//! Docs page `solids.md` §1–§2.

use super::{EquationOfState, LinearEos};
use crate::error::{Result, SphError, non_negative, positive};

/// The isotropic elastic moduli: bulk modulus `K` and shear modulus `G`.
///
/// From Young's modulus and Poisson's ratio, $K = E/(3(1 - 2\nu))$, $G = E/(2(1 + \nu))$; the
/// longitudinal (P-wave) modulus is $K + 4G/3$.
///
/// Derivation: [docs: solids.md §1](sph-docs:solids.html#1-elastic-moduli-and-wave-speeds).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElasticModuli {
    /// Bulk modulus K.
    pub bulk: f64,
    /// Shear modulus G.
    pub shear: f64,
}

impl ElasticModuli {
    /// Validated: `K > 0`, `G > 0`.
    pub fn new(bulk: f64, shear: f64) -> Result<Self> {
        Ok(Self { bulk: positive("bulk_modulus", bulk)?, shear: positive("shear_modulus", shear)? })
    }
    /// From Young's modulus `E > 0` and Poisson's ratio `ν ∈ (−1, 0.5)` (ν = 0.5 is
    /// incompressible: `K` infinite).
    pub fn from_young_poisson(young: f64, poisson: f64) -> Result<Self> {
        positive("young_modulus", young)?;
        if !(poisson.is_finite() && poisson > -1.0 && poisson < 0.5) {
            return Err(SphError::InvalidParameter {
                name: "poisson_ratio",
                value: poisson,
                reason: "must lie in (−1, 0.5): ν ≥ 0.5 makes the bulk modulus infinite or negative",
            });
        }
        Self::new(young / (3.0 * (1.0 - 2.0 * poisson)), young / (2.0 * (1.0 + poisson)))
    }
    /// Young's modulus $E = 9KG/(3K + G)$.
    pub fn young(&self) -> f64 {
        9.0 * self.bulk * self.shear / (3.0 * self.bulk + self.shear)
    }
    /// Poisson's ratio $\nu = (3K - 2G)/(2(3K + G))$.
    pub fn poisson(&self) -> f64 {
        (3.0 * self.bulk - 2.0 * self.shear) / (2.0 * (3.0 * self.bulk + self.shear))
    }
    /// Longitudinal wave speed $c_p = \sqrt{(K + 4G/3)/\rho}$.
    pub fn longitudinal_speed(&self, rho: f64) -> f64 {
        ((self.bulk + 4.0 * self.shear / 3.0) / rho).sqrt()
    }
    /// Shear wave speed $c_s = \sqrt{G/\rho}$.
    pub fn shear_speed(&self, rho: f64) -> f64 {
        (self.shear / rho).sqrt()
    }
}

/// A solid's equation of state: the pressure of a bulk law `E`, and as sound speed the
/// longitudinal elastic wave speed $c = \sqrt{c_b^2 + 4G/(3\rho)}$, the fastest signal of an
/// elastic solid, which the CFL time step and the artificial viscosity then see.
///
/// Derivation: [docs: solids.md §1](sph-docs:solids.html#1-elastic-moduli-and-wave-speeds).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolidEos<E> {
    bulk: E,
    shear_modulus: f64,
}

impl<E: EquationOfState> SolidEos<E> {
    /// The bulk law `bulk` of a solid of shear modulus `shear_modulus ≥ 0`.
    pub fn new(bulk: E, shear_modulus: f64) -> Result<Self> {
        Ok(Self { bulk, shear_modulus: non_negative("shear_modulus", shear_modulus)? })
    }
    /// The bulk law.
    pub fn bulk(&self) -> &E {
        &self.bulk
    }
    /// The shear modulus G.
    pub fn shear_modulus(&self) -> f64 {
        self.shear_modulus
    }
}

impl SolidEos<LinearEos> {
    /// The linear solid $P = K(\rho/\rho_0 - 1)$ (a [`LinearEos`] with $c_0^2 = K/\rho_0$) of
    /// moduli `moduli` and reference density `rho0`.
    pub fn linear(rho0: f64, moduli: ElasticModuli) -> Result<Self> {
        positive("rho0", rho0)?;
        Self::new(LinearEos::new(rho0, (moduli.bulk / rho0).sqrt(), 0.0)?, moduli.shear)
    }
}

impl<E: EquationOfState> EquationOfState for SolidEos<E> {
    const NEEDS_ENERGY: bool = E::NEEDS_ENERGY;
    #[inline(always)]
    fn pressure(&self, rho: f64, u: f64) -> f64 {
        self.bulk.pressure(rho, u)
    }
    #[inline(always)]
    fn sound_speed(&self, rho: f64, u: f64) -> f64 {
        let cb = self.bulk.sound_speed(rho, u);
        (cb * cb + 4.0 * self.shear_modulus / (3.0 * rho)).sqrt()
    }
}

/// The Mie–Grüneisen equation of state with a linear shock Hugoniot `U_s = c0 + s u_p`:
/// with the compression $\eta = 1 - \rho_0/\rho$,
///
/// $$P = P_H(\eta)\left(1 - \tfrac{\Gamma_0}{2}\eta\right) + \Gamma_0 \rho_0 e,\qquad
/// P_H = \frac{\rho_0 c_0^2 \eta}{(1 - s\eta)^2}\ (\eta > 0),\quad P_H = \rho_0 c_0^2 \eta\ (\eta \le 0),$$
///
/// `e` the specific internal energy (so the scheme integrates the energy equation). The
/// Hugoniot is singular at $\eta = 1/s$: a compression beyond it gives an infinite pressure,
/// which the health check reports.
///
/// Derivation: [docs: solids.md §2](sph-docs:solids.html#2-the-shock-equation-of-state).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MieGruneisen {
    rho0: f64,
    c0: f64,
    s: f64,
    gamma0: f64,
}

impl MieGruneisen {
    /// Validated: `rho0 > 0`, `c0 > 0`, `s ≥ 0`, `gamma0 ≥ 0` (copper: 8930, 3940, 1.49, 2.0).
    pub fn new(rho0: f64, c0: f64, s: f64, gamma0: f64) -> Result<Self> {
        Ok(Self {
            rho0: positive("rho0", rho0)?,
            c0: positive("c0", c0)?,
            s: non_negative("s", s)?,
            gamma0: non_negative("gamma0", gamma0)?,
        })
    }
    /// The Hugoniot pressure `P_H(η)` and its derivative `dP_H/dη`.
    fn hugoniot(&self, eta: f64) -> (f64, f64) {
        let k = self.rho0 * self.c0 * self.c0;
        if eta <= 0.0 {
            return (k * eta, k);
        }
        let d = 1.0 - self.s * eta;
        if d <= 0.0 {
            return (f64::INFINITY, f64::INFINITY);
        }
        (k * eta / (d * d), k * (1.0 + self.s * eta) / (d * d * d))
    }
}

impl EquationOfState for MieGruneisen {
    const NEEDS_ENERGY: bool = true;
    #[inline]
    fn pressure(&self, rho: f64, u: f64) -> f64 {
        let eta = 1.0 - self.rho0 / rho;
        let (ph, _) = self.hugoniot(eta);
        ph * (1.0 - 0.5 * self.gamma0 * eta) + self.gamma0 * self.rho0 * u
    }
    /// $c^2 = \partial P/\partial\rho + (P/\rho^2) \partial P/\partial e$ (the first at constant e, the second at constant ρ), clamped at 0 in
    /// strong tension (where the law has no real sound speed).
    #[inline]
    fn sound_speed(&self, rho: f64, u: f64) -> f64 {
        let eta = 1.0 - self.rho0 / rho;
        let (ph, dph) = self.hugoniot(eta);
        let dp_deta = dph * (1.0 - 0.5 * self.gamma0 * eta) - 0.5 * self.gamma0 * ph;
        let p = ph * (1.0 - 0.5 * self.gamma0 * eta) + self.gamma0 * self.rho0 * u;
        let c2 = (self.rho0 * dp_deta + p * self.gamma0 * self.rho0) / (rho * rho);
        c2.max(0.0).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moduli_round_trip_young_and_poisson() {
        let m = ElasticModuli::from_young_poisson(117e9, 0.35).unwrap();
        assert!((m.young() / 117e9 - 1.0).abs() < 1e-14);
        assert!((m.poisson() - 0.35).abs() < 1e-14);
        let e = ElasticModuli::from_young_poisson(1.0, 0.5).unwrap_err().to_string();
        assert!(e.contains("`poisson_ratio` = 0.5"), "{e}");
        assert!(ElasticModuli::from_young_poisson(1.0, -1.0).is_err());
        assert!(ElasticModuli::from_young_poisson(-1.0, 0.3).unwrap_err().to_string().contains("young_modulus"));
        assert!(ElasticModuli::new(1.0, 0.0).unwrap_err().to_string().contains("`shear_modulus` = 0"));
    }

    #[test]
    fn solid_sound_speed_is_the_longitudinal_wave_speed() {
        let m = ElasticModuli::from_young_poisson(2e9, 0.3).unwrap();
        let eos = SolidEos::linear(1000.0, m).unwrap();
        assert!((eos.sound_speed(1000.0, 0.0) / m.longitudinal_speed(1000.0) - 1.0).abs() < 1e-14);
        assert!((eos.pressure(1001.0, 0.0) - m.bulk * 1e-3).abs() < 1e-9 * m.bulk);
    }

    #[test]
    fn mie_gruneisen_sound_speed_is_the_isentropic_derivative() {
        // dP/dρ along an isentrope, de = P/ρ² dρ, by central differences.
        let eos = MieGruneisen::new(8930.0, 3940.0, 1.49, 2.0).unwrap();
        for (rho, u) in [(8930.0, 0.0), (9500.0, 2e4), (11000.0, 3e5), (8500.0, 1e3)] {
            let d = rho * 1e-6;
            let p = eos.pressure(rho, u);
            let up = u + p / (rho * rho) * d;
            let um = u - p / (rho * rho) * d;
            let dp = (eos.pressure(rho + d, up) - eos.pressure(rho - d, um)) / (2.0 * d);
            let c = eos.sound_speed(rho, u);
            assert!((dp.sqrt() / c - 1.0).abs() < 1e-6, "ρ = {rho}: √(dP/dρ) = {} vs c = {c}", dp.sqrt());
        }
        assert!((eos.sound_speed(8930.0, 0.0) - 3940.0).abs() < 1e-9);
    }

    #[test]
    fn mie_gruneisen_on_its_hugoniot_satisfies_rankine_hugoniot() {
        // A shock of particle speed u_p: U_s = c0 + s u_p, ρ = ρ0 U_s/(U_s − u_p), P = ρ0 U_s u_p
        // and e = u_p²/2 behind it.
        let eos = MieGruneisen::new(8930.0, 3940.0, 1.49, 2.0).unwrap();
        for up in [50.0, 227.0, 1000.0] {
            let us = 3940.0 + 1.49 * up;
            let rho = 8930.0 * us / (us - up);
            let p = eos.pressure(rho, 0.5 * up * up);
            assert!((p / (8930.0 * us * up) - 1.0).abs() < 1e-12, "u_p = {up}");
        }
        assert!(eos.pressure(8930.0 / (1.0 - 1.0 / 1.49) * 1.01, 0.0).is_infinite());
        assert!(MieGruneisen::new(8930.0, 3940.0, -1.0, 2.0).unwrap_err().to_string().contains("`s` = -1"));
    }
}
