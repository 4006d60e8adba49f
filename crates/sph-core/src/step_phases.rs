//! The phases of a step that depend on neither the scene's terms nor its ghost source:
//! adaptive smoothing lengths, summation density, the equation of state, the time-step
//! criteria, the integrators' particle updates and the health check.
//!
//! Free functions generic over as little as each phase needs (the dimension, the kernel or
//! the equation of state), not methods of [`crate::Solver`]: a closure in a generic method
//! is a new type for every scene, and so is each rayon job built from it, so as methods each
//! phase was compiled again for every term tuple of a build (a test binary with 26 scenes
//! held 26 copies of each). Here every scene of a build shares one copy. The flags that were
//! constants of the scene (`T::INTEGRATES_DENSITY`, `E::NEEDS_ENERGY`) are arguments: a
//! branch that goes the same way for every particle. Docs page `time-integration.md`.

use crate::cpu::Simd;
use crate::error::{Result, SphError};
use crate::gather::{LanePair, NeighbourLanes, Neighbourhood, gather_lanes};
use crate::kernel::PairKernel;
use crate::lanes::{F64x4, LANES, Lane};
use crate::neighbour::{CellGrid, Domain};
use crate::neighbour_sums::{SumsScratch, Wanted, neighbour_sums};
use crate::particles::Particles;
use crate::shifting::ParticleShifting;
use crate::solver::{HealthLimits, TimeStepControl};
use crate::terms::Rate;
use crate::vector::Matrix;
use crate::vector::Vector;
use rayon::prelude::*;

/// Particles per rayon job of the EOS pass: a few microseconds of work each. (The same
/// minimum on the time-step criteria made them slower on 2 threads, 4 runs of 4.)
const PHASE_CHUNK: usize = 2048;

/// `h = η (m/ρ)^{1/d}` for the first `nf` particles (the fluid).
pub(crate) fn adapt_smoothing<V: Vector>(p: &mut Particles<V>, nf: usize, eta: f64) {
    let inv_d = 1.0 / V::DIM as f64;
    p.h[..nf]
        .par_iter_mut()
        .zip(p.m[..nf].par_iter().zip(p.rho[..nf].par_iter()))
        .for_each(|(h, (m, rho))| *h = eta * (m / rho).powf(inv_d));
}

/// Summation density `ρ_i = Σ_j m_j W_ij` of the first `rho.len()` particles over the cell
/// list `grid` (built over `p.x`), four neighbours at a time ([`gather_lanes`]); `uniform_h`
/// the one smoothing length of every particle, if there is one.
pub(crate) fn summation_density<V: Vector, K: PairKernel<V>>(
    grid: &CellGrid<V>,
    p: &Particles<V>,
    rho: &mut [f64],
    (uniform_h, simd): (Option<f64>, Simd),
) {
    let nb = Neighbourhood { grid, x: &p.x, m: &p.m, rho: &p.rho, h: &p.h };
    let pair = DensityPair::<V, K> { p, uniform_h, _kernel: core::marker::PhantomData };
    gather_lanes(&nb, K::CUTOFF, simd, rho, |_| [0.0; LANES], &pair, |a: Lane| (a[0] + a[1]) + (a[2] + a[3]));
}

/// The pair of [`summation_density`]: `m_j W_ij` on four lanes (each lane the operations of
/// the pair one at a time; four partial sums).
struct DensityPair<'a, V: Vector, K> {
    p: &'a Particles<V>,
    uniform_h: Option<f64>,
    _kernel: core::marker::PhantomData<K>,
}

impl<V: Vector, K: PairKernel<V>> LanePair<Lane> for DensityPair<'_, V, K> {
    #[inline(always)]
    fn pair<S: F64x4>(&self, i: usize, n: &NeighbourLanes<S>, acc: &mut Lane) {
        let w = K::pair_value(self.p.x[i], &n.x_ij, n.r2, n.h);
        // The padding lanes sit at r = 0, where W ≠ 0: masked out.
        let mw = n.mask.and(S::gather(&self.p.m, &n.j) * w);
        *acc = (S::from_array(*acc) + mw).to_array();
    }

    fn uniform_h(&self) -> Option<f64> {
        self.uniform_h
    }
}

/// Pressure, sound speed and inverse density of every particle (fluid and ghosts) from
/// their densities and energies.
pub(crate) fn equation_of_state<E: crate::eos::EquationOfState>(
    eos: E,
    (rho, u): (&[f64], &[f64]),
    (p, c): (&mut [f64], &mut [f64]),
    inv: &mut Vec<f64>,
) {
    inv.resize(rho.len(), 0.0);
    // Whole chunks a job: split particle by particle, rayon's jobs cost more than they do
    // (2D peer on 2 threads, interleaved runs: density and EOS 0.102–0.124 ms a step
    // before, 0.088–0.108 after).
    p.par_chunks_mut(PHASE_CHUNK)
        .zip(c.par_chunks_mut(PHASE_CHUNK))
        .zip(rho.par_chunks(PHASE_CHUNK).zip(u.par_chunks(PHASE_CHUNK)))
        .zip(inv.par_chunks_mut(PHASE_CHUNK))
        .for_each(|(((p, c), (rho, u)), inv)| {
            for (((pr, c), (rho, u)), inv) in p.iter_mut().zip(c).zip(rho.iter().zip(u)).zip(inv) {
                *pr = eos.pressure(*rho, *u);
                *c = eos.sound_speed(*rho, *u);
                *inv = 1.0 / *rho;
            }
        });
}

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

/// The per-particle state an integrator updates: position, velocity, density, energy (the
/// first `nf` entries, the fluid).
pub(crate) struct StepState<'a, V> {
    x: &'a mut [V],
    v: &'a mut [V],
    rho: &'a mut [f64],
    u: &'a mut [f64],
}

impl<'a, V: Vector> StepState<'a, V> {
    /// The first `nf` entries of each field; a field shorter than that (a start-of-step copy
    /// the integrator does not use) is grown to `nf` first, so every field has `nf` entries.
    pub(crate) fn of(
        x: &'a mut Vec<V>,
        v: &'a mut Vec<V>,
        rho: &'a mut Vec<f64>,
        u: &'a mut Vec<f64>,
        nf: usize,
    ) -> Self {
        for f in [&mut *x, &mut *v] {
            if f.len() < nf {
                f.resize(nf, V::zero());
            }
        }
        for f in [&mut *rho, &mut *u] {
            if f.len() < nf {
                f.resize(nf, 0.0);
            }
        }
        Self { x: &mut x[..nf], v: &mut v[..nf], rho: &mut rho[..nf], u: &mut u[..nf] }
    }
}

/// Which of the integrated fields a scene carries besides `x` and `v`: density (when a term
/// integrates it) and energy (when the EOS needs it).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Carried {
    pub(crate) density: bool,
    pub(crate) energy: bool,
}

impl Carried {
    /// `f(s, s0, ds/dt)` on the density `(ρ, ρ0, dρ/dt)` and the energy `(u, u0, du/dt)`
    /// where the scene carries them: each integrator's update of the two is the same.
    #[inline(always)]
    fn update<V: Vector>(
        self,
        (rho, u): (&mut f64, &mut f64),
        (rho0, u0): (&mut f64, &mut f64),
        r: &Rate<V>,
        f: impl Fn(&mut f64, &mut f64, f64),
    ) {
        if self.density {
            f(rho, rho0, r.drho);
        }
        if self.energy {
            f(u, u0, r.du);
        }
    }
}

/// Leapfrog, first half: kick, drift, and the predicted end-of-step velocity, density and
/// energy at which the step's one evaluation is made; the half-kicked values go to `start`.
pub(crate) fn leapfrog_predict<V: Vector>(
    state: StepState<'_, V>,
    start: StepState<'_, V>,
    rates: &[Rate<V>],
    dt: f64,
    dom: &Domain,
    carried: Carried,
) {
    let half = 0.5 * dt;
    par_particles(state, start, rates, |x, v, rho, u, (_, vh0, rho0, u0), r| {
        let mut vh = *v + r.dv * half;
        let mut xn = dom.wrap(*x + vh * dt);
        let mut vn = vh + r.dv * half;
        dom.reflect(&mut xn, &mut [&mut vh, &mut vn]);
        *vh0 = vh;
        *x = xn;
        *v = vn;
        carried.update((rho, u), (rho0, u0), &r, |s, s0, ds| {
            *s0 = *s + ds * half;
            *s = *s0 + ds * half;
        });
    });
}

/// Leapfrog, second half: the closing half kick from the half-kicked values in `start`.
pub(crate) fn leapfrog_close<V: Vector>(
    state: StepState<'_, V>,
    start: StepState<'_, V>,
    rates: &[Rate<V>],
    dt: f64,
    carried: Carried,
) {
    let half = 0.5 * dt;
    par_particles(state, start, rates, |_, v, rho, u, (_, v0, rho0, u0), r| {
        *v = *v0 + r.dv * half;
        carried.update((rho, u), (rho0, u0), &r, |s, s0, ds| *s = *s0 + ds * half);
    });
}

/// Predictor–corrector, predictor: the half step to the midpoint (the start state is in
/// `start`, mirrored with any particle the predictor carries across a reflecting plane).
pub(crate) fn midpoint_predict<V: Vector>(
    state: StepState<'_, V>,
    start: StepState<'_, V>,
    rates: &[Rate<V>],
    dt: f64,
    dom: &Domain,
    carried: Carried,
) {
    let half = 0.5 * dt;
    par_particles(state, start, rates, |x, v, rho, u, (x0, v0, rho0, u0), r| {
        let mut xn = dom.wrap(*x + *v * half);
        let mut vn = *v + r.dv * half;
        // A particle the predictor carries across a reflecting plane is evaluated at its
        // mirror image; mirror its start state too, so the corrector drifts it from there
        // with the (mirrored) midpoint velocity.
        mirror_start(dom, xn, x0, v0);
        dom.reflect(&mut xn, &mut [&mut vn]);
        *x = xn;
        *v = vn;
        // (The start state stays as it is: the corrector steps from it.)
        carried.update((rho, u), (rho0, u0), &r, |s, _, ds| *s += ds * half);
    });
}

/// Predictor–corrector, corrector: the full step from the start state with the midpoint
/// rates (the drift with the midpoint velocity).
pub(crate) fn midpoint_correct<V: Vector>(
    state: StepState<'_, V>,
    start: StepState<'_, V>,
    rates: &[Rate<V>],
    dt: f64,
    dom: &Domain,
    carried: Carried,
) {
    par_particles(state, start, rates, |x, v, rho, u, (x0, v0, rho0, u0), r| {
        let mut xn = dom.wrap(*x0 + *v * dt);
        let mut vn = *v0 + r.dv * dt;
        dom.reflect(&mut xn, &mut [&mut vn]);
        *x = xn;
        *v = vn;
        carried.update((rho, u), (rho0, u0), &r, |s, s0, ds| *s = *s0 + ds * dt);
    });
}

/// Mirrors the start state `(x0, v0)` of a predictor–corrector step across every reflecting
/// plane that the predicted position `x` (not yet reflected) lies below. Without it the
/// corrector drifted a reflected particle from its unmirrored start with the mirrored
/// midpoint velocity: it moved away from the plane as far as it had moved towards it, and
/// kept its incoming velocity (test `predictor_corrector_mirrors_the_start_state_at_a_plane`).
#[inline]
fn mirror_start<V: Vector>(dom: &Domain, x: V, x0: &mut V, v0: &mut V) {
    for a in 0..V::DIM {
        if let Some(c) = dom.mirror_below[a]
            && x.get(a) < c
        {
            x0.set(a, 2.0 * c - x0.get(a));
            v0.set(a, -v0.get(a));
        }
    }
}

/// Particle shifting (Lind et al. 2012; Sun et al. 2017; docs: shifting.md): one lane pass
/// ([`neighbour_sums`]) accumulates the concentration gradient, the renormalisation matrix
/// and the raw velocity and density gradients together; the Taylor correction then uses the
/// renormalised gradients. `(s, dt, u_max)`: the settings, the step and the fastest fluid
/// speed; `density` when the density is integrated (and so corrected); `uniform_h` the one
/// smoothing length of every particle, if there is one.
pub(crate) fn shift_particles<V: Vector, K: PairKernel<V>>(
    grid: &CellGrid<V>,
    p: &mut Particles<V>,
    scratch: &mut SumsScratch<V>,
    (s, dt, u_max): (ParticleShifting, f64, f64),
    dom: &Domain,
    (density, uniform_h, simd): (bool, Option<f64>, Simd),
) {
    let nf = p.n_fluid();
    let need_l = s.free_surface.is_some() || s.correct_fields;
    let correct = s.correct_fields;
    let wanted = Wanted {
        concentration: Some(s),
        matrix: need_l,
        velocity: correct.then_some(&p.v[..]),
        density: correct && density,
    };
    neighbour_sums::<V, K>(grid, p, nf, wanted, (uniform_h, simd), scratch);
    let acc_buf = &scratch.sums;
    for k in 0..nf {
        let acc = acc_buf[k];
        let h = p.h[k];
        let b = if need_l { acc.renormalisation() } else { V::Matrix::identity() };
        let mut dr = acc.grad_c * (-s.a * h * u_max * dt);
        if let Some((splash, surface)) = s.free_surface {
            let lambda = acc.l.min_sym_eigenvalue();
            if lambda < splash {
                dr = V::zero();
            } else if lambda < surface {
                // Outward normal from the renormalised gradient of the unit field.
                let nvec = -b.transpose().mul_vec(acc.grad_c);
                let len = nvec.norm();
                if len > 0.0 {
                    let nn = nvec * (1.0 / len);
                    dr -= nn * dr.dot(nn);
                }
            }
        }
        let cap = s.max_fraction * h;
        let len = dr.norm();
        if len > cap {
            dr = dr * (cap / len);
        }
        let mut x = dom.wrap(p.x[k] + dr);
        dom.reflect(&mut x, &mut [&mut p.v[k]]);
        p.x[k] = x;
        if correct {
            // Renormalised gradients: G B and Bᵀ g (see gradient.rs).
            p.v[k] += acc.velocity_gradient(&b).mul_vec(dr);
            if density {
                p.rho[k] += acc.density_gradient(&b).dot(dr);
            }
        }
    }
}

/// Particles per rayon job of the integrators' loops.
const STEP_CHUNK: usize = 2048;

/// `f(x, v, ρ, u, (x0, v0, ρ0, u0), rate)` for every fluid particle, in parallel: an
/// element-wise update (each particle writes only its own entries), so the result does not
/// depend on the thread count.
#[inline(always)]
fn par_particles<V: Vector>(
    state: StepState<'_, V>,
    start: StepState<'_, V>,
    rates: &[Rate<V>],
    f: impl Fn(&mut V, &mut V, &mut f64, &mut f64, (&mut V, &mut V, &mut f64, &mut f64), Rate<V>) + Sync,
) {
    let c = STEP_CHUNK;
    state
        .x
        .par_chunks_mut(c)
        .zip(state.v.par_chunks_mut(c))
        .zip(state.rho.par_chunks_mut(c).zip(state.u.par_chunks_mut(c)))
        .zip(start.x.par_chunks_mut(c).zip(start.v.par_chunks_mut(c)))
        .zip(start.rho.par_chunks_mut(c).zip(start.u.par_chunks_mut(c)))
        .zip(rates.par_chunks(c))
        .for_each(|(((((x, v), (rho, u)), (x0, v0)), (rho0, u0)), r)| {
            let start = x0.iter_mut().zip(v0.iter_mut()).zip(rho0.iter_mut().zip(u0.iter_mut()));
            let own = x.iter_mut().zip(v.iter_mut()).zip(rho.iter_mut().zip(u.iter_mut()));
            for ((((x, v), (rho, u)), ((x0, v0), (rho0, u0))), r) in own.zip(start).zip(r) {
                f(x, v, rho, u, (x0, v0, rho0, u0), *r);
            }
        });
}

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

#[cfg(test)]
mod tests {
    use super::{Criteria, stable_dt};
    use crate::particles::{ParticleInit, Particles};
    use crate::solver::TimeStepControl;
    use crate::terms::Rate;
    use glam::DVec2;

    /// The lane summation density (four neighbours at a time, padding lanes masked) is
    /// `Σ_j m_j W_ij` over every pair (no cell list) to round-off: 2D and 3D, one smoothing
    /// length and several.
    #[test]
    fn lane_summation_density_is_the_pairwise_sum() {
        use super::summation_density;
        use crate::cpu::Simd;
        use crate::kernel::{CubicSpline, Kernel, PairKernel, WendlandC2};
        use crate::lattice::random_cloud;
        use crate::vector::Vector;
        use glam::DVec3;
        fn check<V: Vector, K: Kernel>(varied_h: bool) {
            let (h0, seed) = (0.1, 3 + V::DIM as u64 + u64::from(varied_h));
            let (p, grid) = random_cloud::<V>(seed, 800, (h0, if varied_h { 0.5 } else { 0.0 }), K::SUPPORT);
            let mut rho = vec![0.0; p.len()];
            summation_density::<V, K>(&grid, &p, &mut rho, ((!varied_h).then_some(h0), Simd::Auto));
            for i in 0..p.len() {
                let want: f64 = (0..p.len())
                    .map(|j| {
                        let (x_ij, h) = (p.x[i] - p.x[j], 0.5 * (p.h[i] + p.h[j]));
                        let r2 = x_ij.norm2();
                        if r2 > (K::SUPPORT * h).powi(2) {
                            0.0
                        } else {
                            p.m[j] * <K as PairKernel<V>>::pair_value_at(p.x[i], x_ij, r2, h)
                        }
                    })
                    .sum();
                assert!((rho[i] - want).abs() <= 1e-13 * want, "{}D, particle {i}: {} vs {want}", V::DIM, rho[i]);
            }
        }
        for varied in [false, true] {
            check::<DVec2, WendlandC2>(varied);
            check::<DVec3, CubicSpline>(varied);
        }
    }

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
