//! The Sedov–Taylor blast wave: the self-similar solution of a point explosion of energy `E`
//! in a cold uniform gas, computed by integrating the similarity equations (docs page
//! `shocks.md` §2).
//!
//! With `R(t) = ξ0 (E t²/ρ0)^{1/(j+2)}`, `U = dR/dt = α R/t`, `α = 2/(j+2)`, `λ = r/R`, and
//! `u = U f(λ)`, `ρ = ρ0 g(λ)`, `p = ρ0 U² h(λ)`, the Euler equations in `j` dimensions
//! (`m = j − 1`) become, with `D = f − λ` and `a = (α − 1)/α`,
//!
//! ```text
//! D g' + g f' = −m g f/λ                        (mass)
//! D f' + h'/g = −a f                            (momentum)
//! D h' − γ h D g'/g = −2a h                      (entropy: p/ρ^γ constant on paths)
//! ```
//!
//! from the strong-shock values `f = h = 2/(γ+1)`, `g = (γ+1)/(γ−1)` at `λ = 1` inward. The
//! energy `E = σ_j ρ0 U² R^j ∫_0^1 (½ g f² + h/(γ−1)) λ^m dλ` (`σ_j = 2π, 4π` for the
//! cylinder and the sphere, 2 for the plane: both sides) fixes `ξ0 = (σ_j α² I)^{−1/(j+2)}`.

use std::f64::consts::PI;

/// The similarity profile on a grid of `λ` from 1 down to (almost) 0, and `ξ0`.
#[derive(Clone, Debug)]
pub struct Sedov {
    /// Dimension `j` (1 planar, 2 cylindrical, 3 spherical).
    pub dim: u32,
    /// `ξ0` of `R = ξ0 (E t²/ρ0)^{1/(j+2)}`.
    pub xi0: f64,
    /// `(λ, f, g, h)`, λ decreasing from 1.
    profile: Vec<[f64; 4]>,
}

impl Sedov {
    /// Integrates the similarity equations (RK4, `steps` uniform steps in λ from 1 to
    /// `1e-4`; the energy integrand is `O(λ^m)` below). `None` for a dimension outside 1..=3
    /// or `γ ≤ 1`.
    pub fn solve(dim: u32, gamma: f64, steps: usize) -> Option<Self> {
        if !(1..=3).contains(&dim) || gamma.is_nan() || gamma <= 1.0 || steps < 10 {
            return None;
        }
        let alpha = 2.0 / (f64::from(dim) + 2.0);
        let a = (alpha - 1.0) / alpha;
        let m = f64::from(dim - 1);
        let rhs = |l: f64, y: [f64; 3]| -> [f64; 3] {
            let [f, g, h] = y;
            let d = f - l;
            // f' from the three equations with g' and h' eliminated (module docs).
            let fp = (-a * f + (2.0 * a * h + gamma * m * h * f / l) / (g * d)) / (d - gamma * h / (g * d));
            let gp = (-m * g * f / l - g * fp) / d;
            let hp = (-2.0 * a * h + gamma * h * (-m * f / l - fp)) / d;
            [fp, gp, hp]
        };
        let lambda_end = 1e-4;
        let dl = -(1.0 - lambda_end) / steps as f64;
        let mut y = [2.0 / (gamma + 1.0), (gamma + 1.0) / (gamma - 1.0), 2.0 / (gamma + 1.0)];
        let mut l = 1.0;
        let mut profile = vec![[l, y[0], y[1], y[2]]];
        let integrand = |l: f64, y: [f64; 3]| (0.5 * y[1] * y[0] * y[0] + y[2] / (gamma - 1.0)) * l.powf(m);
        let mut energy = 0.0;
        let add = |y: [f64; 3], k: [f64; 3], s: f64| [y[0] + s * k[0], y[1] + s * k[1], y[2] + s * k[2]];
        for _ in 0..steps {
            let k1 = rhs(l, y);
            let k2 = rhs(l + 0.5 * dl, add(y, k1, 0.5 * dl));
            let k3 = rhs(l + 0.5 * dl, add(y, k2, 0.5 * dl));
            let k4 = rhs(l + dl, add(y, k3, dl));
            let next = [
                y[0] + dl / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
                y[1] + dl / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
                y[2] + dl / 6.0 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2]),
            ];
            // The energy integral by the trapezoid rule on the same grid (λ decreases).
            energy += -dl * 0.5 * (integrand(l, y) + integrand(l + dl, next));
            y = next;
            l += dl;
            if !y.iter().all(|v| v.is_finite()) {
                return None;
            }
            profile.push([l, y[0], y[1], y[2]]);
        }
        let sigma = match dim {
            1 => 2.0,
            2 => 2.0 * PI,
            _ => 4.0 * PI,
        };
        let xi0 = (sigma * alpha * alpha * energy).powf(-1.0 / (f64::from(dim) + 2.0));
        Some(Self { dim, xi0, profile })
    }

    /// The shock radius at time `t` for energy `e` in the density `rho0`.
    pub fn shock_radius(&self, e: f64, rho0: f64, t: f64) -> f64 {
        self.xi0 * (e * t * t / rho0).powf(1.0 / (f64::from(self.dim) + 2.0))
    }

    /// `ρ/ρ0` at `λ = r/R` (linear interpolation; 1 outside the shock, the innermost value
    /// inside the last grid point).
    pub fn density_ratio(&self, lambda: f64) -> f64 {
        if lambda > 1.0 {
            return 1.0;
        }
        // λ decreases along the profile: find the first point at or below λ.
        let k = self.profile.partition_point(|p| p[0] > lambda);
        match k {
            0 => self.profile[0][2],
            k if k >= self.profile.len() => self.profile[self.profile.len() - 1][2],
            k => {
                let (a, b) = (self.profile[k - 1], self.profile[k]);
                let w = (lambda - b[0]) / (a[0] - b[0]);
                b[2] + w * (a[2] - b[2])
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ξ0 constants of the literature (Kamm & Timmes 2007; `../shared/REFERENCES.md`).
    #[test]
    fn xi0_matches_the_known_constants() {
        for (dim, gamma, want) in
            [(3, 1.4, 1.03278), (3, 5.0 / 3.0, 1.15167), (2, 1.4, 1.00402), (2, 5.0 / 3.0, 1.15379)]
        {
            let s = Sedov::solve(dim, gamma, 20_000).unwrap();
            assert!((s.xi0 / want - 1.0).abs() < 2e-4, "j = {dim}, γ = {gamma}: ξ0 = {} vs {want}", s.xi0);
        }
    }

    #[test]
    fn the_profile_starts_at_the_strong_shock_jump_and_empties_the_centre() {
        let s = Sedov::solve(3, 1.4, 20_000).unwrap();
        assert!((s.density_ratio(1.0) - 6.0).abs() < 1e-12);
        assert_eq!(s.density_ratio(1.2), 1.0);
        assert!(s.density_ratio(0.3) < 0.05, "{}", s.density_ratio(0.3));
        assert!(s.density_ratio(0.9) < 6.0 && s.density_ratio(0.9) > 1.0);
        assert!(Sedov::solve(4, 1.4, 100).is_none() && Sedov::solve(2, 1.0, 100).is_none());
    }
}
