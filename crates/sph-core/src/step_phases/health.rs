//! The health check: the first fluid particle with a non-finite or runaway value.

use crate::config::HealthLimits;
use crate::particles::Particles;
use crate::vector::Vector;
use rayon::prelude::*;

/// Fluid particles per rayon job of the health check.
const HEALTH_CHUNK: usize = 4096;

/// The first fluid particle (lowest index, so the report is deterministic) with a
/// non-finite or runaway value, with the field, its value and the reason; `energy` when the
/// EOS reads the internal energy.
pub(crate) fn first_fault<V: Vector>(
    p: &Particles<V>,
    hl: &HealthLimits,
    energy: bool,
) -> Option<(usize, (&'static str, f64, &'static str))> {
    let nf = p.n_fluid();
    // The common case first: one branch-free pass that says whether any particle is at
    // fault; the search for the first one runs only then. The pass reduces each chunk to a
    // few numbers (`ChunkHealth`), four particles at a time so that the lanes pack: it was
    // 86 instructions a particle as a conjunction of per-particle checks (2D peer), and
    // 4–5% of a 2D step before that as a search with a branch per check.
    let healthy = p.x[..nf]
        .par_chunks(HEALTH_CHUNK)
        .zip(p.v[..nf].par_chunks(HEALTH_CHUNK))
        .zip(p.rho[..nf].par_chunks(HEALTH_CHUNK))
        .zip(p.p[..nf].par_chunks(HEALTH_CHUNK).zip(p.u[..nf].par_chunks(HEALTH_CHUNK)))
        .all(|(((x, v), rho), (pr, u))| ChunkHealth::of(x, v, rho, pr, energy.then_some(u), hl).passes(hl));
    if healthy {
        return None;
    }
    let k = (0..nf).into_par_iter().find_first(|&k| particle_fault(p, k, hl, energy).is_some())?;
    particle_fault(p, k, hl, energy).map(|f| (k, f))
}

/// What is wrong with fluid particle `k`, if anything: the field, its value and the reason.
fn particle_fault<V: Vector>(
    p: &Particles<V>,
    k: usize,
    hl: &HealthLimits,
    energy: bool,
) -> Option<(&'static str, f64, &'static str)> {
    for a in 0..V::DIM {
        if !p.x[k].get(a).is_finite() {
            return Some(("x", p.x[k].get(a), "non-finite"));
        }
        if !p.v[k].get(a).is_finite() {
            return Some(("v", p.v[k].get(a), "non-finite"));
        }
    }
    let rho = p.rho[k];
    if !(rho.is_finite() && rho > 0.0) {
        return Some(("rho", rho, "non-finite or non-positive"));
    }
    if energy && !p.u[k].is_finite() {
        return Some(("u", p.u[k], "non-finite"));
    }
    if !p.p[k].is_finite() {
        return Some(("p", p.p[k], "non-finite"));
    }
    if let Some((rho_ref, lo, hi)) = hl.density_band {
        let r = rho / rho_ref;
        if r < lo || r > hi {
            return Some(("rho", rho, "outside the allowed density band"));
        }
    }
    if let Some(vmax) = hl.max_speed {
        let s = p.v[k].norm();
        if s > vmax {
            return Some(("v", s, "speed above the allowed maximum"));
        }
    }
    None
}

/// What the health check needs of a chunk of particles, per lane of four: the sum of
/// every checked value times zero (NaN when some value is not finite), the smallest
/// density, the range of `ρ/ρ_ref` and the largest `|v|²`. When a particle fails a check of
/// [`particle_fault`] the chunk fails [`ChunkHealth::passes`], and conversely but for a
/// vector beyond 1e154, whose squared norm overflows (the search then finds no fault). The
/// maximum of `√(|v|²)` is `√` of the maximum (the root is monotone and correctly rounded),
/// and the minima and maxima need no NaN rule, a NaN being caught by the sum.
#[derive(Clone, Copy, Debug)]
struct ChunkHealth {
    zero: [f64; 4],
    rho_min: [f64; 4],
    r_min: [f64; 4],
    r_max: [f64; 4],
    v2_max: [f64; 4],
}

impl ChunkHealth {
    #[inline(always)]
    fn of<V: Vector>(x: &[V], v: &[V], rho: &[f64], p: &[f64], u: Option<&[f64]>, hl: &HealthLimits) -> Self {
        let rho_ref = hl.density_band.map_or(1.0, |b| b.0);
        let mut h = ChunkHealth {
            zero: [0.0; 4],
            rho_min: [f64::INFINITY; 4],
            r_min: [f64::INFINITY; 4],
            r_max: [f64::NEG_INFINITY; 4],
            v2_max: [0.0; 4],
        };
        let mut one = |l: usize, k: usize| {
            // |x|² and |v|² are NaN or infinite when a component is (or when they overflow,
            // past 1e154, which the search below then clears).
            let v2 = v[k].norm2();
            let mut z = (p[k] * 0.0 + rho[k] * 0.0) + (x[k].norm2() * 0.0 + v2 * 0.0);
            if let Some(u) = u {
                z += u[k] * 0.0;
            }
            h.zero[l] += z;
            let r = rho[k] / rho_ref;
            h.rho_min[l] = if rho[k] < h.rho_min[l] { rho[k] } else { h.rho_min[l] };
            h.r_min[l] = if r < h.r_min[l] { r } else { h.r_min[l] };
            h.r_max[l] = if r > h.r_max[l] { r } else { h.r_max[l] };
            h.v2_max[l] = if v2 > h.v2_max[l] { v2 } else { h.v2_max[l] };
        };
        let whole = rho.len() / 4 * 4;
        for k in (0..whole).step_by(4) {
            for l in 0..4 {
                one(l, k + l);
            }
        }
        for k in whole..rho.len() {
            one(0, k);
        }
        h
    }

    /// Whether every particle of the chunk passes every check.
    #[inline(always)]
    fn passes(&self, hl: &HealthLimits) -> bool {
        let min = |a: &[f64; 4]| a.iter().fold(f64::INFINITY, |m, &x| if x < m { x } else { m });
        let max = |a: &[f64; 4]| a.iter().fold(f64::NEG_INFINITY, |m, &x| if x > m { x } else { m });
        let finite = self.zero.iter().all(|z| !z.is_nan());
        let band = hl.density_band.is_none_or(|(_, lo, hi)| min(&self.r_min) >= lo && max(&self.r_max) <= hi);
        let speed = hl.max_speed.is_none_or(|vmax| max(&self.v2_max).sqrt() <= vmax);
        finite && min(&self.rho_min) > 0.0 && band && speed
    }
}

/// The first fluid particle (lowest index) whose state has a non-finite component, with the
/// component's index and value; `component(s, k)` reads component `k` of `fields`.
pub(crate) fn first_state_fault<S: Sync>(
    state: &[S],
    fields: usize,
    component: impl Fn(&S, usize) -> f64 + Sync,
) -> Option<(usize, usize, f64)> {
    let bad = |s: &S| (0..fields).find(|&c| !component(s, c).is_finite());
    let k = state.par_iter().with_min_len(HEALTH_CHUNK).position_first(|s| bad(s).is_some())?;
    let c = bad(&state[k])?;
    Some((k, c, component(&state[k], c)))
}
