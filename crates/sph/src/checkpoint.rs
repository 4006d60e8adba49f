//! Checkpoint files: everything a run needs to continue with bitwise the steps it would have
//! taken (the fluid particles, the cached rates, the clock, the output counters), in a small
//! binary format of little-endian words, written to a temporary name and renamed.
//!
//! Layout: `SPHCKPT1`, the dimension, the particle count, time, step, snapshots written,
//! then per particle id, x, v, m, ρ, P, c, u, h, then a flag and, if set, per particle
//! dρ/dt, dv/dt, du/dt; a material with a state (a solid) adds per particle its state's
//! components, then a flag and, if set, per particle their rates (a fluid's file has none
//! of this part).

use crate::vtk::write_atomic;
use sph_core::material::State;
use sph_core::terms::Rate;
use sph_core::{Checkpoint, ParticleInit, Particles, Vector};
use std::path::Path;

const MAGIC: &[u8; 8] = b"SPHCKPT1";

/// A checkpoint with the runner's own counters.
///
/// [docs: scene-files.md §4](sph-docs:scene-files.html#4-checkpoints-resume-interruptions).
#[derive(Clone, Debug, PartialEq)]
pub struct RunCheckpoint<V: Vector, S = ()> {
    /// The solver's part.
    pub solver: Checkpoint<V, S>,
    /// Snapshots written before it.
    pub frames: u64,
}

/// Writes `cp` to `path`.
///
/// [docs: scene-files.md §4](sph-docs:scene-files.html#4-checkpoints-resume-interruptions).
pub fn write<V: Vector, S: State<V>>(path: &Path, cp: &RunCheckpoint<V, S>) -> std::io::Result<()> {
    let p = &cp.solver.particles;
    let n = p.n_fluid();
    let mut b = Vec::with_capacity(64 + n * (8 * (8 + 2 * V::DIM)));
    b.extend(MAGIC);
    b.extend((V::DIM as u64).to_le_bytes());
    b.extend((n as u64).to_le_bytes());
    b.extend(cp.solver.time.to_le_bytes());
    b.extend(cp.solver.step.to_le_bytes());
    b.extend(cp.frames.to_le_bytes());
    for k in 0..n {
        b.extend(p.id[k].to_le_bytes());
        for a in 0..V::DIM {
            b.extend(p.x[k].get(a).to_le_bytes());
        }
        for a in 0..V::DIM {
            b.extend(p.v[k].get(a).to_le_bytes());
        }
        for f in [p.m[k], p.rho[k], p.p[k], p.c[k], p.u[k], p.h[k]] {
            b.extend(f.to_le_bytes());
        }
    }
    match &cp.solver.rates {
        Some(r) => {
            b.push(1);
            for r in r {
                b.extend(r.drho.to_le_bytes());
                for a in 0..V::DIM {
                    b.extend(r.dv.get(a).to_le_bytes());
                }
                b.extend(r.du.to_le_bytes());
            }
        }
        None => b.push(0),
    }
    if !S::FIELDS.is_empty() {
        let record = |b: &mut Vec<u8>, s: &S| {
            for k in 0..S::FIELDS.len() {
                b.extend(s.component(k).to_le_bytes());
            }
        };
        cp.solver.state.iter().for_each(|s| record(&mut b, s));
        match &cp.solver.state_rates {
            Some(r) => {
                b.push(1);
                r.iter().for_each(|s| record(&mut b, s));
            }
            None => b.push(0),
        }
    }
    write_atomic(path, &b)
}

/// Reads a checkpoint of dimension `V` from `path`.
///
/// [docs: scene-files.md §4](sph-docs:scene-files.html#4-checkpoints-resume-interruptions).
pub fn read<V: Vector, S: State<V>>(path: &Path) -> Result<RunCheckpoint<V, S>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let bad = |what: &str| format!("{}: not a checkpoint of this run ({what})", path.display());
    let mut at = 0usize;
    let mut word = || -> Result<[u8; 8], String> {
        let w = bytes.get(at..at + 8).ok_or_else(|| bad("truncated"))?;
        at += 8;
        w.try_into().map_err(|_| bad("truncated"))
    };
    if &word()? != MAGIC {
        return Err(bad("no SPHCKPT1 header"));
    }
    let dim = u64::from_le_bytes(word()?) as usize;
    if dim != V::DIM {
        return Err(bad(&format!("written by a {dim}D run")));
    }
    let n = u64::from_le_bytes(word()?) as usize;
    if n == 0 || n > bytes.len() / 8 {
        return Err(bad("particle count"));
    }
    let f = |w: [u8; 8]| f64::from_le_bytes(w);
    let (time, step, frames) = (f(word()?), u64::from_le_bytes(word()?), u64::from_le_bytes(word()?));
    let mut ids = Vec::with_capacity(n);
    let mut init = Vec::with_capacity(n);
    let mut pc = Vec::with_capacity(n);
    for _ in 0..n {
        ids.push(u64::from_le_bytes(word()?));
        let mut x = V::zero();
        for a in 0..V::DIM {
            x.set(a, f(word()?));
        }
        let mut v = V::zero();
        for a in 0..V::DIM {
            v.set(a, f(word()?));
        }
        let (m, rho, p, c, u, h) = (f(word()?), f(word()?), f(word()?), f(word()?), f(word()?), f(word()?));
        init.push(ParticleInit { x, v, m, rho, h, u });
        pc.push((p, c));
    }
    let flag = bytes.get(at).copied().ok_or_else(|| bad("truncated"))?;
    at += 1;
    let rates = if flag == 1 {
        let mut word = || -> Result<f64, String> {
            let w = bytes.get(at..at + 8).ok_or_else(|| bad("truncated rates"))?;
            at += 8;
            Ok(f64::from_le_bytes(w.try_into().map_err(|_| bad("truncated rates"))?))
        };
        let mut r = Vec::with_capacity(n);
        for _ in 0..n {
            let drho = word()?;
            let mut dv = V::zero();
            for a in 0..V::DIM {
                dv.set(a, word()?);
            }
            r.push(Rate { drho, dv, du: word()? });
        }
        Some(r)
    } else {
        None
    };
    let (state, state_rates) = if S::FIELDS.is_empty() {
        (Vec::new(), None)
    } else {
        let state = records::<V, S>(&bytes, &mut at, n).ok_or_else(|| bad("truncated state"))?;
        let flag = bytes.get(at).copied().ok_or_else(|| bad("truncated state"))?;
        at += 1;
        let rates = if flag == 1 {
            Some(records::<V, S>(&bytes, &mut at, n).ok_or_else(|| bad("truncated state rates"))?)
        } else {
            None
        };
        (state, rates)
    };
    let mut particles = Particles::from_init(&init).map_err(|e| format!("{}: {e}", path.display()))?;
    for (k, (id, (p, c))) in ids.into_iter().zip(pc).enumerate() {
        particles.id[k] = id;
        particles.p[k] = p;
        particles.c[k] = c;
    }
    let solver = Checkpoint { particles, rates, state, state_rates, time, step };
    Ok(RunCheckpoint { solver, frames })
}

/// `n` state records from `bytes` at `*at` (none if the bytes end first).
fn records<V: Vector, S: State<V>>(bytes: &[u8], at: &mut usize, n: usize) -> Option<Vec<S>> {
    let mut c = vec![0.0; S::FIELDS.len()];
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        for x in c.iter_mut() {
            *x = f64::from_le_bytes(bytes.get(*at..*at + 8)?.try_into().ok()?);
            *at += 8;
        }
        out.push(S::from_components(&c));
    }
    Some(out)
}
