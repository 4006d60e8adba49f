//! The exact solution of the Riemann problem for the ideal gas (Toro 2009, ch. 4).
//!
//! The star pressure solves `f_L(p) + f_R(p) + u_R − u_L = 0` with Toro's pressure
//! functions (a shock branch for `p > p_K`, a rarefaction branch otherwise), by Newton's
//! method from the two-rarefaction guess. Docs page `sod.md`.

/// A primitive state (density, velocity, pressure).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// Density.
    pub rho: f64,
    /// Velocity.
    pub u: f64,
    /// Pressure.
    pub p: f64,
}

/// The solved Riemann problem.
#[derive(Clone, Copy, Debug)]
pub struct Riemann {
    left: State,
    right: State,
    gamma: f64,
    /// Star-region pressure.
    pub p_star: f64,
    /// Star-region velocity.
    pub u_star: f64,
}

impl Riemann {
    /// Solves the problem; `None` if vacuum is generated (not needed by the studies).
    pub fn solve(left: State, right: State, gamma: f64) -> Option<Self> {
        let cl = (gamma * left.p / left.rho).sqrt();
        let cr = (gamma * right.p / right.rho).sqrt();
        if 2.0 / (gamma - 1.0) * (cl + cr) <= right.u - left.u {
            return None;
        }
        let z = (gamma - 1.0) / (2.0 * gamma);
        // Two-rarefaction initial guess.
        let mut p = ((cl + cr - 0.5 * (gamma - 1.0) * (right.u - left.u))
            / (cl / left.p.powf(z) + cr / right.p.powf(z)))
        .powf(1.0 / z);
        p = p.max(1e-12);
        for _ in 0..100 {
            let (fl, dl) = pressure_function(p, left, gamma);
            let (fr, dr) = pressure_function(p, right, gamma);
            let f = fl + fr + right.u - left.u;
            let next = (p - f / (dl + dr)).max(1e-14);
            let change = 2.0 * (next - p).abs() / (next + p);
            p = next;
            if change < 1e-15 {
                break;
            }
        }
        let (fl, _) = pressure_function(p, left, gamma);
        let (fr, _) = pressure_function(p, right, gamma);
        Some(Self { left, right, gamma, p_star: p, u_star: 0.5 * (left.u + right.u) + 0.5 * (fr - fl) })
    }

    /// The state at similarity coordinate `xi = (x − x0)/t`.
    pub fn sample(&self, xi: f64) -> State {
        let g = self.gamma;
        let (ps, us) = (self.p_star, self.u_star);
        let gm = (g - 1.0) / (g + 1.0);
        if xi <= us {
            let k = self.left;
            let c = (g * k.p / k.rho).sqrt();
            if ps > k.p {
                let s = k.u - c * ((g + 1.0) / (2.0 * g) * ps / k.p + (g - 1.0) / (2.0 * g)).sqrt();
                if xi <= s { k } else { State { rho: k.rho * (ps / k.p + gm) / (gm * ps / k.p + 1.0), u: us, p: ps } }
            } else {
                let c_star = c * (ps / k.p).powf((g - 1.0) / (2.0 * g));
                let (head, tail) = (k.u - c, us - c_star);
                if xi <= head {
                    k
                } else if xi >= tail {
                    State { rho: k.rho * (ps / k.p).powf(1.0 / g), u: us, p: ps }
                } else {
                    let f = 2.0 / (g + 1.0) + gm / c * (k.u - xi);
                    State {
                        rho: k.rho * f.powf(2.0 / (g - 1.0)),
                        u: 2.0 / (g + 1.0) * (c + (g - 1.0) / 2.0 * k.u + xi),
                        p: k.p * f.powf(2.0 * g / (g - 1.0)),
                    }
                }
            }
        } else {
            let k = self.right;
            let c = (g * k.p / k.rho).sqrt();
            if ps > k.p {
                let s = k.u + c * ((g + 1.0) / (2.0 * g) * ps / k.p + (g - 1.0) / (2.0 * g)).sqrt();
                if xi >= s { k } else { State { rho: k.rho * (ps / k.p + gm) / (gm * ps / k.p + 1.0), u: us, p: ps } }
            } else {
                let c_star = c * (ps / k.p).powf((g - 1.0) / (2.0 * g));
                let (head, tail) = (k.u + c, us + c_star);
                if xi >= head {
                    k
                } else if xi <= tail {
                    State { rho: k.rho * (ps / k.p).powf(1.0 / g), u: us, p: ps }
                } else {
                    let f = 2.0 / (g + 1.0) - gm / c * (k.u - xi);
                    State {
                        rho: k.rho * f.powf(2.0 / (g - 1.0)),
                        u: 2.0 / (g + 1.0) * (-c + (g - 1.0) / 2.0 * k.u + xi),
                        p: k.p * f.powf(2.0 * g / (g - 1.0)),
                    }
                }
            }
        }
    }

    /// Right-moving shock speed (when the right wave is a shock).
    #[cfg(test)]
    pub fn right_shock_speed(&self) -> f64 {
        let (g, k) = (self.gamma, self.right);
        let c = (g * k.p / k.rho).sqrt();
        k.u + c * ((g + 1.0) / (2.0 * g) * self.p_star / k.p + (g - 1.0) / (2.0 * g)).sqrt()
    }
}

/// Toro's pressure function `f_K(p)` and its derivative.
fn pressure_function(p: f64, k: State, g: f64) -> (f64, f64) {
    let c = (g * k.p / k.rho).sqrt();
    if p > k.p {
        let a = 2.0 / ((g + 1.0) * k.rho);
        let b = (g - 1.0) / (g + 1.0) * k.p;
        let q = (a / (p + b)).sqrt();
        ((p - k.p) * q, q * (1.0 - 0.5 * (p - k.p) / (b + p)))
    } else {
        let r = p / k.p;
        let e = (g - 1.0) / (2.0 * g);
        (2.0 * c / (g - 1.0) * (r.powf(e) - 1.0), r.powf(-(g + 1.0) / (2.0 * g)) / (k.rho * c))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Toro's table 4.2 / REFERENCES.md values for Sod's problem.
    #[test]
    fn sod_star_state_matches_the_reference() {
        let l = State { rho: 1.0, u: 0.0, p: 1.0 };
        let r = State { rho: 0.125, u: 0.0, p: 0.1 };
        let s = Riemann::solve(l, r, 1.4).unwrap();
        assert!((s.p_star - 0.30313).abs() < 1e-5, "{}", s.p_star);
        assert!((s.u_star - 0.92745).abs() < 1e-5);
        assert!((s.sample(s.u_star - 1e-9).rho - 0.42632).abs() < 1e-5);
        assert!((s.sample(s.u_star + 1e-9).rho - 0.26557).abs() < 1e-5);
        assert!((s.right_shock_speed() - 1.75216).abs() < 1e-5);
        assert_eq!(s.sample(-1.2).rho, 1.0);
        assert_eq!(s.sample(1.8).rho, 0.125);
    }

    /// Toro's test 3 (strong left rarefaction and shock): p* = 460.894, u* = 19.5975.
    #[test]
    fn toro_test_three() {
        let l = State { rho: 1.0, u: 0.0, p: 1000.0 };
        let r = State { rho: 1.0, u: 0.0, p: 0.01 };
        let s = Riemann::solve(l, r, 1.4).unwrap();
        assert!((s.p_star - 460.894).abs() < 1e-3);
        assert!((s.u_star - 19.5975).abs() < 1e-4);
    }
}
