//! A 1D finite-volume reference for radially symmetric ideal-gas flows: planar, cylindrical
//! or spherical (docs page `axisymmetric.md`, §9).
//!
//! Cells are shells `[r_{k−½}, r_{k+½}]` of `[0, r_max]` with volume `V_k ∝ (r_{k+½}^{α+1} −
//! r_{k−½}^{α+1})/(α + 1)` and faces of area `A ∝ r^α` (`α` = 0, 1, 2). With `U = (ρ, ρu, E)`
//! and the planar flux `F`,
//!
//! `V_k dU_k/dt = −(A_{k+½} F_{k+½} − A_{k−½} F_{k−½}) + (0, p_k (A_{k+½} − A_{k−½}), 0)`,
//!
//! which conserves mass and energy exactly and keeps a uniform pressure at rest (the
//! momentum source cancels the pressure flux). Fluxes: HLLC (Toro 2009, §10.4) on
//! minmod-limited linear reconstructions of `(ρ, u, p)`; time: the two-stage SSP
//! Runge–Kutta (Heun) method, CFL 0.4. `r = 0` is a reflecting wall (zero area for α > 0),
//! `r_max` is transmissive. Second order in smooth flow, first at shocks.

use super::riemann::State;

/// The solution on the cell centres.
#[derive(Clone, Debug)]
pub struct Profile {
    /// Cell centres.
    pub r: Vec<f64>,
    /// Primitive state per cell.
    pub state: Vec<State>,
}

impl Profile {
    /// Linear interpolation between cell centres (constant beyond the first and last).
    pub fn sample(&self, r: f64) -> State {
        let n = self.r.len();
        let dr = self.r[1] - self.r[0];
        let x = (r - self.r[0]) / dr;
        if x <= 0.0 {
            return self.state[0];
        }
        let k = x.floor() as usize;
        if k + 1 >= n {
            return self.state[n - 1];
        }
        let t = x - k as f64;
        let (a, b) = (self.state[k], self.state[k + 1]);
        State { rho: a.rho + t * (b.rho - a.rho), u: a.u + t * (b.u - a.u), p: a.p + t * (b.p - a.p) }
    }
}

#[derive(Clone, Copy, Debug, Default)]
struct Cons {
    m: f64,
    mom: f64,
    e: f64,
}

fn to_cons(s: State, gamma: f64) -> Cons {
    Cons { m: s.rho, mom: s.rho * s.u, e: s.p / (gamma - 1.0) + 0.5 * s.rho * s.u * s.u }
}

fn to_prim(c: Cons, gamma: f64) -> State {
    let u = c.mom / c.m;
    State { rho: c.m, u, p: (gamma - 1.0) * (c.e - 0.5 * c.m * u * u) }
}

fn flux(s: State, gamma: f64) -> Cons {
    let e = s.p / (gamma - 1.0) + 0.5 * s.rho * s.u * s.u;
    Cons { m: s.rho * s.u, mom: s.rho * s.u * s.u + s.p, e: s.u * (e + s.p) }
}

/// HLLC flux between the states `l` and `r` (Toro 2009, eqs. 10.37–10.39, with the
/// Davis–Einfeldt wave-speed estimates).
fn hllc(l: State, r: State, gamma: f64) -> Cons {
    let cl = (gamma * l.p / l.rho).sqrt();
    let cr = (gamma * r.p / r.rho).sqrt();
    let sl = (l.u - cl).min(r.u - cr);
    let sr = (l.u + cl).max(r.u + cr);
    if sl >= 0.0 {
        return flux(l, gamma);
    }
    if sr <= 0.0 {
        return flux(r, gamma);
    }
    let s_star =
        (r.p - l.p + l.rho * l.u * (sl - l.u) - r.rho * r.u * (sr - r.u)) / (l.rho * (sl - l.u) - r.rho * (sr - r.u));
    let star = |s: State, sk: f64| {
        let u = to_cons(s, gamma);
        let f = flux(s, gamma);
        let k = s.rho * (sk - s.u) / (sk - s_star);
        let e = u.e / s.rho + (s_star - s.u) * (s_star + s.p / (s.rho * (sk - s.u)));
        let us = Cons { m: k, mom: k * s_star, e: k * e };
        Cons { m: f.m + sk * (us.m - u.m), mom: f.mom + sk * (us.mom - u.mom), e: f.e + sk * (us.e - u.e) }
    };
    if s_star >= 0.0 { star(l, sl) } else { star(r, sr) }
}

fn minmod(a: f64, b: f64) -> f64 {
    if a * b <= 0.0 {
        0.0
    } else if a.abs() < b.abs() {
        a
    } else {
        b
    }
}

/// Solves to `t_end` on `n` cells of `[0, r_max]` with geometry exponent `alpha` (0 planar,
/// 1 cylindrical, 2 spherical) from the initial state `init(r)`.
pub fn solve(alpha: i32, n: usize, r_max: f64, gamma: f64, t_end: f64, init: impl Fn(f64) -> State) -> Profile {
    let dr = r_max / n as f64;
    let face = |k: usize| k as f64 * dr;
    let area = |r: f64| r.powi(alpha);
    let vol: Vec<f64> =
        (0..n).map(|k| (face(k + 1).powi(alpha + 1) - face(k).powi(alpha + 1)) / (alpha + 1) as f64).collect();
    let centres: Vec<f64> = (0..n).map(|k| (k as f64 + 0.5) * dr).collect();
    let mut u: Vec<Cons> = centres.iter().map(|&r| to_cons(init(r), gamma)).collect();
    let mut rhs = vec![Cons::default(); n];
    let mut prim = vec![State { rho: 0.0, u: 0.0, p: 0.0 }; n + 4];
    let mut stage = u.clone();
    let mut t = 0.0;
    let eval = |u: &[Cons], prim: &mut Vec<State>, rhs: &mut Vec<Cons>| {
        // Two ghost cells each side: reflecting at r = 0, transmissive at r_max.
        for k in 0..n {
            prim[k + 2] = to_prim(u[k], gamma);
        }
        for g in 0..2 {
            let s = prim[2 + g];
            prim[1 - g] = State { u: -s.u, ..s };
            prim[n + 2 + g] = prim[n + 1];
        }
        let slope =
            |k: usize, f: fn(&State) -> f64| minmod(f(&prim[k]) - f(&prim[k - 1]), f(&prim[k + 1]) - f(&prim[k]));
        let recon = |k: usize, side: f64| {
            let s = prim[k];
            State {
                rho: s.rho + side * 0.5 * slope(k, |s| s.rho),
                u: s.u + side * 0.5 * slope(k, |s| s.u),
                p: s.p + side * 0.5 * slope(k, |s| s.p),
            }
        };
        for r in rhs.iter_mut() {
            *r = Cons::default();
        }
        // Face k sits between padded cells k + 1 and k + 2 (fluid cells k − 1 and k).
        for k in 0..=n {
            let (l, r) = (recon(k + 1, 1.0), recon(k + 2, -1.0));
            let f = hllc(l, r, gamma);
            let a = area(face(k));
            if k > 0 {
                rhs[k - 1].m -= a * f.m;
                rhs[k - 1].mom -= a * f.mom;
                rhs[k - 1].e -= a * f.e;
            }
            if k < n {
                rhs[k].m += a * f.m;
                rhs[k].mom += a * f.mom;
                rhs[k].e += a * f.e;
            }
        }
        for k in 0..n {
            rhs[k].mom += prim[k + 2].p * (area(face(k + 1)) - area(face(k)));
            rhs[k].m /= vol[k];
            rhs[k].mom /= vol[k];
            rhs[k].e /= vol[k];
        }
    };
    while t < t_end * (1.0 - 1e-12) {
        let smax = u
            .iter()
            .map(|&c| {
                let s = to_prim(c, gamma);
                s.u.abs() + (gamma * s.p / s.rho).sqrt()
            })
            .fold(0.0f64, f64::max);
        let dt = (0.4 * dr / smax).min(t_end - t);
        eval(&u, &mut prim, &mut rhs);
        for k in 0..n {
            stage[k] = Cons { m: u[k].m + dt * rhs[k].m, mom: u[k].mom + dt * rhs[k].mom, e: u[k].e + dt * rhs[k].e };
        }
        eval(&stage, &mut prim, &mut rhs);
        for k in 0..n {
            let s = stage[k];
            u[k] = Cons {
                m: 0.5 * (u[k].m + s.m + dt * rhs[k].m),
                mom: 0.5 * (u[k].mom + s.mom + dt * rhs[k].mom),
                e: 0.5 * (u[k].e + s.e + dt * rhs[k].e),
            };
        }
        t += dt;
    }
    Profile { r: centres, state: u.iter().map(|&c| to_prim(c, gamma)).collect() }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::riemann::Riemann;

    /// Planar geometry reproduces the exact Sod solution (interface at r = 0.5, the waves
    /// reach neither end by t = 0.2).
    #[test]
    fn planar_sod_matches_the_exact_riemann_solution() {
        let (l, r) = (State { rho: 1.0, u: 0.0, p: 1.0 }, State { rho: 0.125, u: 0.0, p: 0.1 });
        let prof = solve(0, 800, 1.0, 1.4, 0.2, |x| if x < 0.5 { l } else { r });
        let exact = Riemann::solve(l, r, 1.4).unwrap();
        let l1: f64 = prof
            .r
            .iter()
            .zip(&prof.state)
            .map(|(&x, s)| (s.rho - exact.sample((x - 0.5) / 0.2).rho).abs())
            .sum::<f64>()
            / prof.r.len() as f64;
        assert!(l1 < 2e-3, "L1 density error {l1:.3e}");
    }

    /// A uniform gas at rest stays at rest in spherical geometry (the pressure source balances
    /// the flux of the shells' area difference).
    #[test]
    fn spherical_rest_state_is_kept() {
        let s = State { rho: 0.7, u: 0.0, p: 0.3 };
        let prof = solve(2, 100, 1.0, 1.4, 0.1, |_| s);
        for st in &prof.state {
            assert!((st.rho - 0.7).abs() < 1e-13 && st.u.abs() < 1e-13 && (st.p - 0.3).abs() < 1e-13, "{st:?}");
        }
    }
}
