//! The time series' probes: what a row of `series.csv` holds besides the time.

use crate::build::Outline;
use crate::spec::{Dimension, ProbeSpec, SceneFile};
use crate::wall_force::{Buckets, Pieces, Placement, force};
use sph_core::kernel::PairKernel;
use sph_core::{Particles, Vector};
use sph_walls::WallBody;

/// The probes of a scene, ready to read a state.
///
/// [docs: scene-files.md §2.7](sph-docs:scene-files.html#27-output-snapshots-and-probes).
#[derive(Clone, Debug)]
pub struct Probes {
    probes: Vec<ProbeSpec>,
    dx: f64,
    /// The floor of the front probe: the lowest fluid at the start, less half a spacing.
    floor: f64,
    /// An r–z scene.
    rings: bool,
    /// Each wall-force probe's body and its surfaces in pieces, in the probes' order.
    walls: Vec<(usize, Pieces)>,
}

impl Probes {
    /// The probes of `s`, with the floor from the initial particles `p`, and the wall
    /// bodies and their outlines (in the file's order) for the wall-force probes. A probe
    /// that names no body was refused by the validation; here it measures nothing.
    pub fn new<V: Vector>(s: &SceneFile, p: &Particles<V>, bodies: &[WallBody<V>], outlines: &[Vec<Outline>]) -> Self {
        let dx = s.scheme.dx;
        let floor = (0..p.n_fluid()).map(|k| p.x[k].get(V::DIM - 1)).fold(f64::INFINITY, f64::min) - 0.5 * dx;
        let walls = s
            .output
            .probes
            .iter()
            .filter_map(|probe| match probe {
                ProbeSpec::WallForce { wall, .. } => Some(wall),
                _ => None,
            })
            .map(|wall| match bodies.iter().position(|b| b.name() == wall) {
                Some(k) => (k, Pieces::of(&bodies[k], &outlines[k], dx)),
                None => (usize::MAX, Pieces::default()),
            })
            .collect();
        Self { probes: s.output.probes.clone(), dx, floor, rings: s.scene.dimension == Dimension::Rz, walls }
    }

    /// The series' header (after `t`).
    pub fn header(&self, dim: usize) -> Vec<String> {
        let axes = ["x", "y", "z"];
        let mut out = Vec::new();
        for p in &self.probes {
            match p {
                ProbeSpec::Velocity { name, .. } => out.extend((0..dim).map(|a| format!("{name}_{}", axes[a]))),
                ProbeSpec::WallForce { name, .. } if self.rings => out.push(format!("{name}_fz")),
                ProbeSpec::WallForce { name, about, .. } => {
                    out.extend((0..dim).map(|a| format!("{name}_f{}", axes[a])));
                    match (about.is_some(), dim) {
                        (false, _) => {}
                        (true, 2) => out.push(format!("{name}_torque")),
                        (true, _) => out.extend((0..3).map(|a| format!("{name}_t{}", axes[a]))),
                    }
                }
                ProbeSpec::Profile { name, layers, .. } => out.extend((0..*layers).map(|k| format!("{name}_{k}"))),
                ProbeSpec::Pressure { name, .. }
                | ProbeSpec::SurfaceHeight { name, .. }
                | ProbeSpec::Front { name, .. }
                | ProbeSpec::KineticEnergy { name } => out.push(name.clone()),
            }
        }
        out
    }

    /// The probes' values at the state `p`, kernel `K`, with the wall bodies where
    /// [`crate::wall_force::placements`] puts them at the state's time (`&[]` when the
    /// scene has no wall-force probe).
    pub fn values<V: Vector, K: PairKernel<V>>(&self, p: &Particles<V>, placed: &[Placement]) -> Vec<f64> {
        let nf = p.n_fluid();
        let mut out = Vec::new();
        let buckets = (!self.walls.is_empty()).then(|| Buckets::new::<V, K>(p));
        let mut walls = self.walls.iter();
        for probe in &self.probes {
            match probe {
                ProbeSpec::WallForce { about, .. } => {
                    let (Some((body, pieces)), Some(buckets)) = (walls.next(), &buckets) else { continue };
                    let c: [f64; 3] =
                        core::array::from_fn(|a| about.as_ref().and_then(|v| v.get(a)).copied().unwrap_or(0.0));
                    let (f, tau) = match placed.get(*body) {
                        Some(at) => force::<V, K>(p, buckets, pieces, at, c, self.rings),
                        None => ([f64::NAN; 3], [f64::NAN; 3]),
                    };
                    if self.rings {
                        out.push(f[1]);
                        continue;
                    }
                    out.extend(&f[..V::DIM]);
                    match (about.is_some(), V::DIM) {
                        (false, _) => {}
                        (true, 2) => out.push(tau[2]),
                        (true, _) => out.extend(tau),
                    }
                }
                ProbeSpec::Pressure { at, .. } => {
                    out.push(interpolate::<V, K>(p, V::from_fn(|a| at[a]), |k| vec![p.p[k]])[0]);
                }
                ProbeSpec::Velocity { at, .. } => {
                    out.extend(interpolate::<V, K>(p, V::from_fn(|a| at[a]), |k| {
                        (0..V::DIM).map(|a| p.v[k].get(a)).collect()
                    }));
                }
                ProbeSpec::SurfaceHeight { x, within, .. } => {
                    let w = within.unwrap_or(self.dx);
                    let top = (0..nf)
                        .filter(|&k| (p.x[k].get(0) - x).abs() < w)
                        .map(|k| p.x[k].get(V::DIM - 1))
                        .fold(0.0f64, f64::max);
                    out.push(top);
                }
                ProbeSpec::Front { within, .. } => {
                    let w = within.unwrap_or(2.0 * self.dx);
                    let front = (0..nf)
                        .filter(|&k| p.x[k].get(V::DIM - 1) - self.floor < w)
                        .map(|k| p.x[k].get(0))
                        .fold(0.0f64, f64::max);
                    out.push(front);
                }
                ProbeSpec::Profile { from, to, layers, .. } => out.extend(profile(p, *from, *to, *layers)),
                ProbeSpec::KineticEnergy { .. } => out.push(p.fluid_kinetic_energy()),
            }
        }
        out
    }
}

/// The profile probe's values: per layer of the last coordinate in `[from, to)`, the largest
/// distance of a particle from the last axis (NaN for an empty layer).
fn profile<V: Vector>(p: &Particles<V>, from: f64, to: f64, layers: usize) -> Vec<f64> {
    let mut out = vec![f64::NAN; layers];
    let width = (to - from) / layers as f64;
    for k in 0..p.n_fluid() {
        let x = p.x[k];
        let layer = (x.get(V::DIM - 1) - from) / width;
        if !(layer >= 0.0 && layer < layers as f64) {
            continue;
        }
        let distance = match V::DIM {
            3 => x.get(0).hypot(x.get(1)),
            _ => x.get(0),
        };
        let slot = &mut out[layer as usize];
        // NaN.max(d) is d: the first particle of a layer sets it.
        *slot = slot.max(distance);
    }
    out
}

/// The Shepard-normalised kernel interpolation of `f` (a few components per particle) at
/// `x` over the fluid: `Σ V_j f_j W(x − x_j) / Σ V_j W(x − x_j)`, NaN where no particle
/// reaches `x` (the probe is dry).
fn interpolate<V: Vector, K: PairKernel<V>>(p: &Particles<V>, x: V, f: impl Fn(usize) -> Vec<f64>) -> Vec<f64> {
    let mut num: Vec<f64> = Vec::new();
    let mut den = 0.0;
    for k in 0..p.n_fluid() {
        let d = x - p.x[k];
        let r2 = d.norm2();
        let h = p.h[k];
        if r2 > (K::CUTOFF * h).powi(2) {
            continue;
        }
        let w = K::pair_value_at(x, d, r2, h) * p.m[k] / p.rho[k];
        let fk = f(k);
        if num.is_empty() {
            num = vec![0.0; fk.len()];
        }
        for (n, v) in num.iter_mut().zip(fk) {
            *n += w * v;
        }
        den += w;
    }
    if den > 0.0 {
        num.iter().map(|n| n / den).collect()
    } else {
        let comps = f(0).len();
        vec![f64::NAN; comps]
    }
}
