//! The time-step criteria: the smallest step the CFL, force and viscous criteria allow.

use crate::config::TimeStepControl;
use crate::error::{Result, SphError};
use crate::particles::Particles;
use crate::terms::Rate;
use crate::vector::Vector;
use rayon::prelude::*;

/// Particles per rayon job of the criteria.
const PHASE_CHUNK: usize = super::PHASE_CHUNK;

/// What the time-step criteria need of the scene: the artificial viscosity's factor
/// `1 + 1.2 α`, the terms' kinematic viscosity, and the Newtonian stress model's `μ`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Criteria {
    pub(crate) ts: TimeStepControl,
    pub(crate) av: f64,
    pub(crate) nu_terms: f64,
    pub(crate) mu_stress: f64,
}

/// The smallest step the CFL, force and viscous criteria allow over the fluid.
pub(crate) fn stable_dt<V: Vector>(p: &Particles<V>, rates: &[Rate<V>], cr: Criteria, time: f64) -> Result<f64> {
    let nf = p.n_fluid();
    let viscous = cr.nu_terms > 0.0 || cr.mu_stress > 0.0;
    let dt = p.h[..nf]
        .par_chunks(PHASE_CHUNK)
        .enumerate()
        .map(|(c, h)| {
            let s = c * PHASE_CHUNK..c * PHASE_CHUNK + h.len();
            let (v, rho, cs, rates) = (&p.v[s.clone()], &p.rho[s.clone()], &p.c[s.clone()], &rates[s]);
            if viscous {
                chunk_dt::<V, true>(h, v, rho, cs, rates, &cr)
            } else {
                chunk_dt::<V, false>(h, v, rho, cs, rates, &cr)
            }
        })
        .reduce(|| f64::INFINITY, f64::min);
    if !(dt.is_finite() && dt > 0.0) {
        return Err(SphError::BadTimeStep { dt, time, reason: "no finite positive criterion" });
    }
    Ok(dt)
}

/// The smallest criterion over one chunk of particles, four at a time so that the square
/// roots and divisions pack. Each particle's step is
/// `min(cfl h/(α' c + |v|), force √(h/|a|), viscous h²/ν)`, without branches: `|a| = 0` and
/// `ν = 0` give an infinite criterion (the coefficients are validated finite and positive),
/// and a NaN criterion loses to any number in `f64::min`, as the skipped criterion did. The
/// minimum is exact in any order, so the result does not depend on the grouping.
#[inline(always)]
fn chunk_dt<V: Vector, const VISCOUS: bool>(
    h: &[f64],
    v: &[V],
    rho: &[f64],
    c: &[f64],
    rates: &[Rate<V>],
    cr: &Criteria,
) -> f64 {
    let Criteria { ts, av, nu_terms, mu_stress } = *cr;
    // (The CFL and viscous criteria, h/|a| of the force criterion.)
    let one = |k: usize| {
        let hk = h[k];
        let mut dt = ts.cfl * hk / (av * c[k] + v[k].norm());
        if VISCOUS {
            let nu = nu_terms.max(mu_stress / rho[k]);
            dt = dt.min(ts.viscous * hk * hk / nu);
        }
        (dt, hk / rates[k].dv.norm())
    };
    let (mut m, mut ratio) = ([f64::INFINITY; 4], [f64::INFINITY; 4]);
    let whole = h.len() / 4 * 4;
    for k in (0..whole).step_by(4) {
        for l in 0..4 {
            let (dt, r) = one(k + l);
            m[l] = m[l].min(dt);
            ratio[l] = ratio[l].min(r);
        }
    }
    for k in whole..h.len() {
        let (dt, r) = one(k);
        m[0] = m[0].min(dt);
        ratio[0] = ratio[0].min(r);
    }
    // `force √x` is monotone in x (correctly rounded), so the smallest of the particles'
    // force criteria is the one of the smallest h/|a|: one square root a chunk, the same bits.
    let ratio = ratio[0].min(ratio[1]).min(ratio[2].min(ratio[3]));
    m[0].min(m[1]).min(m[2].min(m[3])).min(ts.force * ratio.sqrt())
}

#[cfg(test)]
mod tests {
    use super::{Criteria, stable_dt};
    use crate::config::TimeStepControl;
    use crate::particles::{ParticleInit, Particles};
    use crate::terms::Rate;
    use glam::DVec2;

    /// Regression guard for the packed criteria (four lanes, and one square root a chunk for
    /// the force criterion): the step is bit for bit the smallest of every particle's
    /// `min(cfl h/(α' c + |v|), force √(h/|a|), viscous h²/ν)` taken one particle at a time,
    /// with a ragged tail, a particle at rest and one with no acceleration, with and without
    /// viscosity, whichever criterion wins.
    #[test]
    fn stable_dt_is_the_smallest_per_particle_criterion_bit_for_bit() {
        let n = 4099;
        let mut state = 7u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let init: Vec<_> = (0..n)
            .map(|k| ParticleInit {
                x: DVec2::new(k as f64, 0.0),
                v: if k == 17 { DVec2::ZERO } else { DVec2::new(next() - 0.5, next() - 0.5) },
                m: 1.0,
                rho: 900.0 + 200.0 * next(),
                h: 0.01 * (1.0 + next()),
                u: 0.0,
            })
            .collect();
        let mut p = Particles::from_init(&init).unwrap();
        for (k, c) in p.c.iter_mut().enumerate() {
            *c = 10.0 + (k % 7) as f64;
        }
        let mut rates: Vec<Rate<DVec2>> = (0..n)
            .map(|k| Rate {
                drho: 0.0,
                dv: if k == 33 { DVec2::ZERO } else { DVec2::new(next() - 0.5, next()) * 1e3 },
                du: 0.0,
            })
            .collect();
        // Each lane of a chunk, and the tail, holds the winner of one case: the largest
        // acceleration (the force criterion) or speed (CFL) sits there.
        let winners = [None, Some(3), Some(2), Some(1), Some(2050), Some(4097)];
        let cases = winners.iter().flat_map(|&w| [(0.25, 0.0, w), (0.25, 1e-2, w), (1e-4, 0.0, w), (1e-4, 1e-1, w)]);
        for (force, nu, winner) in cases {
            let (v_saved, a_saved) = winner.map_or((DVec2::ZERO, DVec2::ZERO), |w| (p.v[w], rates[w].dv));
            if let Some(w) = winner {
                if force < 1e-3 {
                    rates[w].dv = DVec2::new(0.0, 1e9);
                } else {
                    p.v[w] = DVec2::new(1e4, 0.0);
                }
            }
            let ts = TimeStepControl { force, ..TimeStepControl::default() };
            let cr = Criteria { ts, av: 1.24, nu_terms: nu, mu_stress: 0.0 };
            let reference = (0..n).fold(f64::INFINITY, |m, k| {
                let h = p.h[k];
                let mut dt =
                    (ts.cfl * h / (cr.av * p.c[k] + p.v[k].length())).min(ts.force * (h / rates[k].dv.length()).sqrt());
                if nu > 0.0 {
                    dt = dt.min(ts.viscous * h * h / nu);
                }
                m.min(dt)
            });
            let dt = stable_dt(&p, &rates, cr, 0.0).unwrap();
            assert_eq!(
                dt.to_bits(),
                reference.to_bits(),
                "force {force}, nu {nu}, winner {winner:?}: {dt} against {reference}"
            );
            if let Some(w) = winner {
                (p.v[w], rates[w].dv) = (v_saved, a_saved);
            }
        }
    }
}
