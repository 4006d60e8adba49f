//! The `wall-force` probe: the force and torque the fluid exerts on a wall body,
//! `F = −∮ p n dA`, `τ = −∮ (x − c) × p n dA` over the body's surfaces (`n` the unit normal
//! into the fluid), from the fluid alone (docs page `scene-files.md` §2.7).
//!
//! The surfaces are cut into pieces no longer than a spacing (2D: along each outline; 3D: a
//! grid over each face) once, in the body frame, with their corners projected on the wall's
//! geometry, so a circle's or a cylinder's pieces sum to its true length or area. At each
//! output time the pieces are placed where the body's motion puts them, and the pressure at
//! a piece's centre is a first-order moving-least-squares fit of the fluid's pressures within
//! a kernel support, `p(x) ≈ a + b·(x_j − x)` weighted by `V_j W(x − x_j)`, whose `a` is the
//! wall's pressure: it reproduces a linear (hydrostatic) field exactly, where the Shepard
//! average of a half-empty support would read the pressure of a point about half a support
//! inside the fluid. Where the fluid covers the point thinly (a splash, the contact line) or
//! the fit is ill-posed the Shepard average is taken, and the fit reaches beyond the
//! pressures it fits by at most half their spread; where no fluid reaches, the pressure is
//! zero (a dry wall carries nothing). The force is per unit depth in 2D; in r–z each piece is the ring it sweeps,
//! `dA = 2π r ds`, and only the axial force survives (its radial parts cancel round the ring).

use crate::build::Outline;
use sph_core::kernel::PairKernel;
use sph_core::{Matrix, Particles, Vector};
use sph_walls::{WallBody, WallGeometry};
use std::collections::HashMap;

/// Where a wall body is at an output time: `x_world = centre + R (x_body − reference)`, in
/// 3D coordinates (zero beyond the scene's axes).
///
/// [docs: scene-files.md §2.7](sph-docs:scene-files.html#27-output-snapshots-and-probes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    centre: [f64; 3],
    /// Columns of `R`.
    rotation: [[f64; 3]; 3],
    reference: [f64; 3],
}

impl Placement {
    fn point(&self, x: [f64; 3]) -> [f64; 3] {
        let d: [f64; 3] = core::array::from_fn(|a| x[a] - self.reference[a]);
        let r = self.turn(d);
        core::array::from_fn(|a| self.centre[a] + r[a])
    }

    fn turn(&self, d: [f64; 3]) -> [f64; 3] {
        core::array::from_fn(|a| (0..3).map(|b| self.rotation[b][a] * d[b]).sum())
    }
}

fn arr<V: Vector>(v: V) -> [f64; 3] {
    core::array::from_fn(|a| if a < V::DIM { v.get(a) } else { 0.0 })
}

/// Where each body is at time `t`.
///
/// [docs: scene-files.md §2.7](sph-docs:scene-files.html#27-output-snapshots-and-probes).
pub fn placements<V: Vector>(bodies: &[WallBody<V>], t: f64) -> Vec<Placement> {
    bodies
        .iter()
        .map(|b| {
            let st = b.motion().at(t);
            let column = |a: usize| arr(Matrix::mul_vec(&st.rotation, V::from_fn(|k| if k == a { 1.0 } else { 0.0 })));
            Placement {
                centre: arr(st.centre),
                rotation: core::array::from_fn(|a| if a < V::DIM { column(a) } else { [0.0; 3] }),
                reference: arr(b.motion().reference()),
            }
        })
        .collect()
}

/// A body's surfaces in pieces (body frame): centre, unit normal into the fluid, length or
/// area.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Pieces {
    centres: Vec<[f64; 3]>,
    normals: Vec<[f64; 3]>,
    sizes: Vec<f64>,
}

fn foot<V: Vector>(wall: &dyn WallGeometry<V>, x: [f64; 3]) -> (V, V) {
    let p = wall.project_unbounded(V::from_fn(|a| x[a]));
    (p.point, p.normal)
}

fn lerp(a: [f64; 3], b: [f64; 3], s: f64) -> [f64; 3] {
    core::array::from_fn(|k| a[k] + (b[k] - a[k]) * s)
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()
}

impl Pieces {
    /// The pieces of `body`'s surfaces (outline `k` is the outline of wall `k`), none longer
    /// than `spacing`.
    pub(crate) fn of<V: Vector>(body: &WallBody<V>, outlines: &[Outline], spacing: f64) -> Self {
        let mut out = Self::default();
        for (wall, outline) in body.walls().iter().zip(outlines) {
            let wall = wall.as_ref();
            match outline {
                Outline::Line(pts) => {
                    for w in pts.windows(2) {
                        let n = (dist(w[0], w[1]) / spacing).ceil().max(1.0) as usize;
                        for k in 0..n {
                            let at = |s: f64| lerp(w[0], w[1], (k as f64 + s) / n as f64);
                            let (f0, f1) = (foot(wall, at(0.0)).0, foot(wall, at(1.0)).0);
                            let (c, normal) = foot(wall, at(0.5));
                            out.push(arr(c), arr(normal), (f1 - f0).norm());
                        }
                    }
                }
                Outline::Face(pts) if pts.len() > 4 => {
                    let pairs: Vec<&[[f64; 3]]> = pts.chunks_exact(2).collect();
                    for q in pairs.windows(2) {
                        out.quad(wall, [q[0][0], q[1][0], q[1][1], q[0][1]], spacing);
                    }
                }
                Outline::Face(pts) => out.quad(wall, [pts[0], pts[1], pts[2], pts[3]], spacing),
            }
        }
        out
    }

    fn push(&mut self, c: [f64; 3], n: [f64; 3], size: f64) {
        self.centres.push(c);
        self.normals.push(n);
        self.sizes.push(size);
    }

    /// The quadrilateral `q` (corners in order) on `wall` in cells no wider than `spacing`;
    /// each cell's area from its projected corners (half the cross product of its diagonals).
    fn quad<V: Vector>(&mut self, wall: &dyn WallGeometry<V>, q: [[f64; 3]; 4], spacing: f64) {
        let nu = (dist(q[0], q[1]) / spacing).ceil().max(1.0) as usize;
        let nw = (dist(q[0], q[3]) / spacing).ceil().max(1.0) as usize;
        let at = |u: f64, w: f64| lerp(lerp(q[0], q[1], u), lerp(q[3], q[2], u), w);
        for i in 0..nu {
            for j in 0..nw {
                let (u0, u1) = (i as f64 / nu as f64, (i + 1) as f64 / nu as f64);
                let (w0, w1) = (j as f64 / nw as f64, (j + 1) as f64 / nw as f64);
                let f = |u, w| arr(foot(wall, at(u, w)).0);
                let (d1, d2) = (sub(f(u1, w1), f(u0, w0)), sub(f(u0, w1), f(u1, w0)));
                let cross =
                    [d1[1] * d2[2] - d1[2] * d2[1], d1[2] * d2[0] - d1[0] * d2[2], d1[0] * d2[1] - d1[1] * d2[0]];
                let (c, normal) = foot(wall, at(0.5 * (u0 + u1), 0.5 * (w0 + w1)));
                self.push(arr(c), arr(normal), 0.5 * dist(cross, [0.0; 3]));
            }
        }
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    core::array::from_fn(|k| a[k] - b[k])
}

/// The fluid in cells one kernel support wide, for the pressure fits.
pub(crate) struct Buckets {
    cell: f64,
    map: HashMap<[i64; 3], Vec<usize>>,
}

impl Buckets {
    pub(crate) fn new<V: Vector, K: PairKernel<V>>(p: &Particles<V>) -> Self {
        let h = p.h[..p.n_fluid()].iter().copied().fold(0.0, f64::max);
        let cell = (K::CUTOFF * h).max(f64::MIN_POSITIVE);
        let mut map: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
        for k in 0..p.n_fluid() {
            map.entry(Self::key(cell, arr(p.x[k]))).or_default().push(k);
        }
        Self { cell, map }
    }

    fn key(cell: f64, x: [f64; 3]) -> [i64; 3] {
        core::array::from_fn(|a| (x[a] / cell).floor() as i64)
    }

    /// The fluid particles in the cells around `x`.
    fn near(&self, x: [f64; 3], dim: usize) -> impl Iterator<Item = usize> + '_ {
        let c = Self::key(self.cell, x);
        let r = move |a: usize| if a < dim { -1..=1 } else { 0..=0 };
        r(2).flat_map(move |k| r(1).flat_map(move |j| r(0).map(move |i| [c[0] + i, c[1] + j, c[2] + k])))
            .filter_map(|key| self.map.get(&key))
            .flatten()
            .copied()
    }
}

/// The pressure the fluid puts on the wall point `x` of normal `n`: the constant term of the
/// weighted linear fit of the pressures of the nearby fluid on the wall's side (`n` into the
/// fluid: a face on the floor under a block sees none of the water beside the block), the
/// Shepard average where the fit is ill-posed, 0 where no fluid reaches.
fn wall_pressure<V: Vector, K: PairKernel<V>>(p: &Particles<V>, buckets: &Buckets, x: [f64; 3], n: [f64; 3]) -> f64 {
    const N: usize = 4;
    let d1 = V::DIM + 1;
    let xv = V::from_fn(|a| x[a]);
    let (mut m, mut r) = ([[0.0; N]; N], [0.0; N]);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in buckets.near(x, V::DIM) {
        let d = xv - p.x[k];
        let r2 = d.norm2();
        let h = p.h[k];
        let behind = (0..V::DIM).map(|a| d.get(a) * n[a]).sum::<f64>() > 0.0;
        if r2 > (K::CUTOFF * h).powi(2) || behind {
            continue;
        }
        let w = K::pair_value_at(xv, d, r2, h) * p.m[k] / p.rho[k];
        // The basis 1, (x_j − x)/h: dimensionless, so the pivots compare with the first.
        let basis: [f64; N] = core::array::from_fn(|a| {
            if a == 0 {
                1.0
            } else if a < d1 {
                -d.get(a - 1) / h
            } else {
                0.0
            }
        });
        for a in 0..d1 {
            for b in 0..d1 {
                m[a][b] += w * basis[a] * basis[b];
            }
            r[a] += w * basis[a] * p.p[k];
        }
        lo = lo.min(p.p[k]);
        hi = hi.max(p.p[k]);
    }
    if m[0][0] <= 0.0 {
        return 0.0;
    }
    let shepard = r[0] / m[0][0];
    // A point the fluid covers thinly (a splash, a jet's edge, the contact line: the kernel
    // sum below half a wall's half-support share) takes the average: a linear fit there
    // extrapolates past the free surface. Elsewhere the fit may reach beyond the pressures
    // it fits by at most half their spread, which keeps a hydrostatic wall value (half a
    // spacing beyond the deepest particle, a fraction of the spread) and bounds the rest.
    if m[0][0] < 0.25 {
        return shepard;
    }
    let spread = hi - lo;
    solve(m, r, d1, 1e-3 * m[0][0]).map_or(shepard, |c| c[0].clamp(lo - 0.5 * spread, hi + 0.5 * spread))
}

/// Gaussian elimination with partial pivoting on the leading `n × n` block; `None` when a
/// pivot falls below `tiny`.
fn solve(mut m: [[f64; 4]; 4], mut r: [f64; 4], n: usize, tiny: f64) -> Option<[f64; 4]> {
    for c in 0..n {
        let p = (c..n).max_by(|&a, &b| m[a][c].abs().total_cmp(&m[b][c].abs()))?;
        if m[p][c].abs() < tiny {
            return None;
        }
        m.swap(c, p);
        r.swap(c, p);
        for row in c + 1..n {
            let f = m[row][c] / m[c][c];
            for k in c..n {
                m[row][k] -= f * m[c][k];
            }
            r[row] -= f * r[c];
        }
    }
    let mut x = [0.0; 4];
    for c in (0..n).rev() {
        let s: f64 = (c + 1..n).map(|k| m[c][k] * x[k]).sum();
        x[c] = (r[c] - s) / m[c][c];
    }
    Some(x)
}

/// The force and the torque about `about` (3D coordinates) of the fluid on the pieces placed
/// at `at`; `rings`: each piece is the ring it sweeps about the z axis (r–z).
pub(crate) fn force<V: Vector, K: PairKernel<V>>(
    p: &Particles<V>,
    buckets: &Buckets,
    pieces: &Pieces,
    at: &Placement,
    about: [f64; 3],
    rings: bool,
) -> ([f64; 3], [f64; 3]) {
    let (mut f, mut tau) = ([0.0; 3], [0.0; 3]);
    for k in 0..pieces.sizes.len() {
        let x = at.point(pieces.centres[k]);
        let n = at.turn(pieces.normals[k]);
        let pressure = wall_pressure::<V, K>(p, buckets, x, n);
        let area = pieces.sizes[k] * if rings { core::f64::consts::TAU * x[0] } else { 1.0 };
        let df: [f64; 3] = core::array::from_fn(|a| -pressure * n[a] * area);
        let arm = sub(x, about);
        let dt = [arm[1] * df[2] - arm[2] * df[1], arm[2] * df[0] - arm[0] * df[2], arm[0] * df[1] - arm[1] * df[0]];
        for a in 0..3 {
            f[a] += df[a];
            tau[a] += dt[a];
        }
    }
    (f, tau)
}
