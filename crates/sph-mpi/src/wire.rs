//! Particles as words on the wire: every float by its bits, so a particle arrives with the
//! bits it left with.

use sph_core::terms::Rate;
use sph_core::{ParticleInit, ParticleKind, Particles, Vector};

/// Appends `v`'s components.
pub(crate) fn put<V: Vector>(out: &mut Vec<u64>, v: V) {
    for a in 0..V::DIM {
        out.push(v.get(a).to_bits());
    }
}

/// Reads a vector from the front of `w` and advances it.
pub(crate) fn take<V: Vector>(w: &mut &[u64]) -> V {
    let v = V::from_fn(|a| f64::from_bits(w[a]));
    *w = &w[V::DIM..];
    v
}

/// Reads a float from the front of `w` and advances it.
pub(crate) fn take_f(w: &mut &[u64]) -> f64 {
    let x = f64::from_bits(w[0]);
    *w = &w[1..];
    x
}

/// Words of a halo record in dimension `d`: id, flags, x, v, the viscous velocity, m, ρ, u, h.
pub(crate) const fn halo_words(d: usize) -> usize {
    2 + 3 * d + 4
}

/// The record's flags: a wall's ghost (else fluid), and a ghost whose viscous velocity is
/// its own (`Particles::push_ghost_with_viscous_velocity`).
pub(crate) const GHOST: u64 = 1;
pub(crate) const OWN_VISCOUS: u64 = 2;

/// Appends particle `k` of `p` as a halo record.
pub(crate) fn put_halo<V: Vector>(out: &mut Vec<u64>, p: &Particles<V>, k: usize) {
    let ghost = k >= p.n_fluid();
    let flags = if ghost { GHOST | if p.has_viscous_velocities() { OWN_VISCOUS } else { 0 } } else { 0 };
    out.extend([p.id[k], flags]);
    put(out, p.x[k]);
    put(out, p.v[k]);
    put(out, p.viscous_velocities()[k]);
    out.extend([p.m[k], p.rho[k], p.u[k], p.h[k]].map(f64::to_bits));
}

/// Appends one halo record to `p`: a fluid particle as [`ParticleKind::Halo`], a ghost as a
/// ghost (with its own viscous velocity where it had one).
pub(crate) fn push_halo<V: Vector>(p: &mut Particles<V>, mut w: &[u64]) {
    let (id, flags) = (w[0], w[1]);
    w = &w[2..];
    let (x, v, vv) = (take::<V>(&mut w), take::<V>(&mut w), take::<V>(&mut w));
    let (m, rho, u, h) = (take_f(&mut w), take_f(&mut w), take_f(&mut w), take_f(&mut w));
    let init = ParticleInit { x, v, m, rho, h, u };
    if flags & GHOST == 0 {
        p.push_halo(id, &init);
    } else if flags & OWN_VISCOUS != 0 {
        p.push_ghost_with_viscous_velocity(id, &init, vv);
    } else {
        p.push_ghost(id, &init);
    }
}

/// Words of a migrating particle in dimension `d`: id, kind, x, v, m, ρ, P, c, u, h and its
/// cached rate (dρ/dt, dv/dt, du/dt).
pub(crate) const fn migrant_words(d: usize) -> usize {
    2 + 2 * d + 6 + d + 2
}

/// Appends fluid particle `k` and its rate as a migrant record.
pub(crate) fn put_migrant<V: Vector>(out: &mut Vec<u64>, p: &Particles<V>, rate: &Rate<V>, k: usize) {
    out.extend([p.id[k], p.kind[k] as u64]);
    put(out, p.x[k]);
    put(out, p.v[k]);
    out.extend([p.m[k], p.rho[k], p.p[k], p.c[k], p.u[k], p.h[k], rate.drho].map(f64::to_bits));
    put(out, rate.dv);
    out.push(rate.du.to_bits());
}

/// Appends one migrant record to the fluid of `p` (no ghosts present) and its rate.
pub(crate) fn push_migrant<V: Vector>(
    p: &mut Particles<V>,
    rates: &mut Vec<Rate<V>>,
    mut w: &[u64],
) -> sph_core::Result<()> {
    let (id, kind) =
        (w[0], if w[1] == ParticleKind::Clamped as u64 { ParticleKind::Clamped } else { ParticleKind::Fluid });
    w = &w[2..];
    let (x, v) = (take::<V>(&mut w), take::<V>(&mut w));
    let [m, rho, pr, c, u, h, drho] = core::array::from_fn(|_| take_f(&mut w));
    let dv = take::<V>(&mut w);
    let du = take_f(&mut w);
    p.push_fluid(id, kind, &ParticleInit { x, v, m, rho, h, u })?;
    let k = p.n_fluid() - 1;
    (p.p[k], p.c[k]) = (pr, c);
    rates.push(Rate { drho, dv, du });
    Ok(())
}
