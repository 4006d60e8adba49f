//! Equation-of-state inverses and consistency.
//!
//! The Tait inverse `ρ(P)` round-trips `P(ρ)` (and the reverse) over ρ, γ ∈ (1, 7]
//! (with the integer fast path γ = 7 drawn explicitly), c0, ρ0 and P0; it errors below the
//! cavitation limit. The sound speed is `√(dP/dρ)`. The linear law's inverse is exact to
//! round-off, and the ideal gas's `u(ρ, P)` inverts `P(ρ, u)`.

use proptest::prelude::*;
use sph_core::SphError;
use sph_core::eos::{EquationOfState, IdealGas, LinearEos, Tait};

/// Case count: `PROPTEST_CASES` when set (the property-test runner), else `default`.
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

fn gamma_strategy() -> impl Strategy<Value = f64> {
    prop_oneof![Just(7.0), (1.0f64..=7.0).prop_filter("γ > 1", |g| *g > 1.0)]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(256), ..ProptestConfig::default() })]

    #[test]
    fn prop_tait_density_inverts_pressure(
        rho0 in 1.0f64..2000.0,
        c0 in 1.0f64..200.0,
        gamma in gamma_strategy(),
        p0_rel in -0.5f64..2.0,
        ratio in 0.5f64..2.0,
    ) {
        let b = rho0 * c0 * c0 / gamma;
        let p0 = p0_rel * b;
        let e = Tait::new(rho0, c0, gamma, p0).unwrap();
        prop_assert_eq!(e.rho0(), rho0);
        prop_assert_eq!(e.c0(), c0);
        prop_assert_eq!(e.gamma(), gamma);
        prop_assert_eq!(e.p0(), p0);
        // ρ/ρ0 is computed as ρ · (1/ρ0), so P(ρ0) = P0 to round-off only.
        prop_assert!((e.pressure(rho0, 0.0) - p0).abs() <= 1e-14 * (p0.abs() + b));
        let rho = ratio * rho0;
        let p = e.pressure(rho, 0.0);
        let back = e.density(p).unwrap();
        // Round-off in P − P0 is relative to max(|P|, |P0|)/B, amplified by 1/γ.
        let tol = 1e-14 * (1.0 + (p.abs() + p0.abs()) / b) * rho;
        prop_assert!((back - rho).abs() <= tol, "ρ={} → P={} → ρ={} (γ={})", rho, p, back, gamma);
        // The sound speed is the pressure derivative.
        let d = 1e-6 * rho;
        let dp = (e.pressure(rho + d, 0.0) - e.pressure(rho - d, 0.0)) / (2.0 * d);
        let c = e.sound_speed(rho, 0.0);
        prop_assert!((dp - c * c).abs() <= 1e-6 * c * c, "dP/dρ = {} vs c² = {}", dp, c * c);
        prop_assert!((e.sound_speed(rho0, 0.0) - c0).abs() <= 1e-14 * c0);
    }

    #[test]
    fn prop_tait_pressure_inverts_density(
        rho0 in 1.0f64..2000.0,
        c0 in 1.0f64..200.0,
        gamma in gamma_strategy(),
        p0_rel in -0.5f64..2.0,
        // P − P0 in units of B = ρ0 c0²/γ, above the cavitation limit −B.
        dp_rel in -0.9f64..10.0,
    ) {
        let b = rho0 * c0 * c0 / gamma;
        let p0 = p0_rel * b;
        let e = Tait::new(rho0, c0, gamma, p0).unwrap();
        let p = p0 + dp_rel * b;
        let rho = e.density(p).unwrap();
        prop_assert!(rho > 0.0 && rho.is_finite());
        let back = e.pressure(rho, 0.0);
        let tol = 1e-13 * (p.abs() + p0.abs() + b);
        prop_assert!((back - p).abs() <= tol, "P={} → ρ={} → P={}", p, rho, back);
    }

    #[test]
    fn prop_tait_density_errors_below_cavitation(
        rho0 in 1.0f64..2000.0,
        c0 in 1.0f64..200.0,
        gamma in gamma_strategy(),
        below in 1.0f64..3.0,
    ) {
        let e = Tait::new(rho0, c0, gamma, 0.0).unwrap();
        let p = -below * rho0 * c0 * c0 / gamma;
        match e.density(p) {
            Err(SphError::InvalidParameter { name, value, .. }) => {
                prop_assert_eq!(name, "p");
                prop_assert_eq!(value, p);
            }
            other => prop_assert!(false, "expected an error at P = {}, got {:?}", p, other),
        }
    }

    #[test]
    fn prop_linear_eos_inverse(
        rho0 in 1.0f64..2000.0,
        c0 in 0.1f64..200.0,
        p0 in -1e4f64..1e4,
        ratio in 0.5f64..2.0,
    ) {
        let e = LinearEos::new(rho0, c0, p0).unwrap();
        prop_assert_eq!(e.rho0(), rho0);
        prop_assert_eq!(e.c0(), c0);
        prop_assert_eq!(e.pressure(rho0, 0.0), p0);
        let rho = ratio * rho0;
        let p = e.pressure(rho, 0.0);
        let back = e.density(p);
        let tol = 1e-14 * (rho0 + rho + p0.abs() / (c0 * c0));
        prop_assert!((back - rho).abs() <= tol, "ρ={} → P={} → ρ={}", rho, p, back);
        let p2 = e.pressure(e.density(p0 + 1.0), 0.0);
        prop_assert!((p2 - (p0 + 1.0)).abs() <= 1e-12 * (1.0 + p0.abs() + c0 * c0 * rho0));
        prop_assert_eq!(e.sound_speed(rho, 0.0), c0);
    }

    #[test]
    fn prop_ideal_gas_energy_inverts_pressure(
        gamma in 1.01f64..3.0,
        rho in 1e-3f64..1e3,
        u in 1e-3f64..1e3,
    ) {
        let g = IdealGas::new(gamma).unwrap();
        let p = g.pressure(rho, u);
        let back = g.energy(rho, p);
        prop_assert!((back - u).abs() <= 1e-14 * u, "u={} → P={} → u={}", u, p, back);
        let c = g.sound_speed(rho, u);
        prop_assert!((c * c - gamma * p / rho).abs() <= 1e-13 * c * c);
    }
}

#[test]
fn eos_types_declare_whether_they_need_energy() {
    const { assert!(!Tait::NEEDS_ENERGY) };
    const { assert!(!LinearEos::NEEDS_ENERGY) };
    const { assert!(IdealGas::NEEDS_ENERGY) };
    // A negative energy cannot make the sound speed NaN.
    let g = IdealGas::new(1.4).unwrap();
    assert_eq!(g.sound_speed(1.0, -1.0), 0.0);
}

#[test]
fn tait_with_gamma_seven_matches_the_general_power() {
    // The γ = 7 integer path and powf agree to round-off.
    let e = Tait::new(1000.0, 20.0, 7.0, 0.0).unwrap();
    let b = 1000.0 * 400.0 / 7.0;
    for rho in [900.0, 999.0, 1000.5, 1013.0, 1100.0] {
        let general = b * ((rho / 1000.0f64).powf(7.0) - 1.0);
        let p = e.pressure(rho, 0.0);
        assert!((p - general).abs() <= 1e-12 * b, "ρ={rho}: {p} vs {general}");
    }
}
