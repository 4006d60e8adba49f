//! The integrators' per-particle updates: leapfrog (kick–drift–kick) and the midpoint
//! predictor–corrector, for the particles' fields and for a material's state.

use crate::neighbour::Domain;
use crate::terms::Rate;
use crate::vector::Vector;
use rayon::prelude::*;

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

/// Which update of an integrator a material's state takes: the same half steps as the
/// density's (`leapfrog_predict`, `leapfrog_close`, `midpoint_predict`, `midpoint_correct`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Stage {
    /// `s0 = s + ṡ dt/2`, then the predicted `s = s0 + ṡ dt/2`.
    LeapfrogPredict,
    /// `s = s0 + ṡ dt/2`.
    LeapfrogClose,
    /// `s0 = s`, then `s = s + ṡ dt/2` (the midpoint).
    MidpointPredict,
    /// `s = s0 + ṡ dt` with the midpoint rates.
    MidpointCorrect,
}

/// A material's state through one update of an integrator (`stage`): `state` the fluid's
/// records, `start` the half-kicked or start-of-step copy, `rates` their rates; `advance(s,
/// ṡ, dt)` is `s + ṡ dt` (`material::State::advance`) and `constrain` the material's
/// projection, applied to the updated state. Element-wise and in parallel, so the same bits
/// on any thread count.
pub(crate) fn advance_state<S: Copy + Send + Sync>(
    (state, start): (&mut [S], &mut Vec<S>),
    rates: &[S],
    dt: f64,
    stage: Stage,
    (advance, constrain): (impl Fn(&S, &S, f64) -> S + Sync, impl Fn(&mut S) + Sync),
) {
    let half = 0.5 * dt;
    if stage == Stage::MidpointPredict || start.len() != state.len() {
        start.clear();
        start.extend_from_slice(state);
    }
    let c = STEP_CHUNK;
    state.par_chunks_mut(c).zip(start.par_chunks_mut(c)).zip(rates.par_chunks(c)).for_each(|((s, s0), r)| {
        for ((s, s0), r) in s.iter_mut().zip(s0).zip(r) {
            match stage {
                Stage::LeapfrogPredict => {
                    *s0 = advance(s, r, half);
                    *s = advance(s0, r, half);
                }
                Stage::LeapfrogClose => *s = advance(s0, r, half),
                Stage::MidpointPredict => *s = advance(s, r, half),
                Stage::MidpointCorrect => *s = advance(s0, r, dt),
            }
            constrain(s);
        }
    });
}
