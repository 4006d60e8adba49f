//! Shared helpers of the sph-walls integration tests: rigid motions whose kinematics the
//! tests compute themselves (independently of `MotionState::velocity_at`), particle sets,
//! ghost look-up by source id and the exact hydrostatic Tait profile.
#![allow(dead_code)]

use proptest::prelude::*;
use sph_core::glam::{DMat2, DMat3, DVec2, DVec3};
use sph_core::{ParticleInit, ParticleKind, Particles, Vector};
use sph_walls::{Motion, MotionState};
use std::f64::consts::PI;

/// Case count: `PROPTEST_CASES` when set (the property-test runner), else `default`.
pub fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

/// The bit sph-core sets in a ghost's id (`push_ghost`).
pub const GHOST_BIT: u64 = 1 << 63;

/// For every fluid particle, the indices of its ghosts (matched through the ghost id).
pub fn ghosts_by_source<V: Vector>(p: &Particles<V>) -> Vec<Vec<usize>> {
    let nf = p.n_fluid();
    let mut out = vec![Vec::new(); nf];
    for g in nf..p.len() {
        assert_eq!(p.kind[g], ParticleKind::Ghost, "particle {g} after the fluid is not a ghost");
        assert!(p.id[g] & GHOST_BIT != 0, "ghost {g} has id {} without the ghost bit", p.id[g]);
        let src = (p.id[g] & !GHOST_BIT) as usize;
        assert!(src < nf && p.id[src] == src as u64, "ghost {g} names no fluid particle ({src})");
        out[src].push(g);
    }
    out
}

/// A fluid set from `(x, v, rho, h)`; masses and energies differ per particle so that the
/// tests can check that a ghost copies its own source's.
pub fn fluid<V: Vector>(states: &[(V, V, f64, f64)]) -> Particles<V> {
    let init: Vec<_> = states
        .iter()
        .enumerate()
        .map(|(k, &(x, v, rho, h))| ParticleInit { x, v, m: 0.01 * (1.0 + k as f64), rho, h, u: 0.5 + k as f64 })
        .collect();
    Particles::from_init(&init).expect("valid test particles")
}

/// Asserts `|a − b| ≤ tol` for vectors.
#[track_caller]
pub fn assert_close<V: Vector>(what: &str, a: V, b: V, tol: f64) {
    let e = (a - b).norm();
    assert!(e <= tol, "{what}: {a:?} vs {b:?} (error {e:e} > {tol:e})");
}

/// `I − 2 n nᵀ` applied to `v`.
pub fn reflect<V: Vector>(v: V, n: V) -> V {
    v - n * (2.0 * v.dot(n))
}

fn skew2(w: f64) -> DMat2 {
    DMat2::from_cols(DVec2::new(0.0, w), DVec2::new(-w, 0.0))
}

fn skew3(w: DVec3) -> DMat3 {
    DMat3::from_cols(DVec3::new(0.0, w.z, -w.y), DVec3::new(-w.z, 0.0, w.x), DVec3::new(w.y, -w.x, 0.0))
}

/// A rigid motion in 2D: the body reference point `c` (also the rotation centre) moves as
/// `X(t) = c + v0 t + a0 t²/2`; the body turns by `θ(t) = θ0 + ω0 t + α t²/2` about it.
/// A body point `b` sits at `X + R(θ)(b − c)`.
#[derive(Clone, Copy, Debug)]
pub struct Rigid2 {
    pub c: DVec2,
    pub v0: DVec2,
    pub a0: DVec2,
    pub th0: f64,
    pub om0: f64,
    pub al: f64,
}

impl Rigid2 {
    /// A body at rest with its frame equal to the world frame.
    pub const REST: Rigid2 = Rigid2 { c: DVec2::ZERO, v0: DVec2::ZERO, a0: DVec2::ZERO, th0: 0.0, om0: 0.0, al: 0.0 };
    pub fn centre(&self, t: f64) -> DVec2 {
        self.c + self.v0 * t + self.a0 * (0.5 * t * t)
    }
    pub fn velocity(&self, t: f64) -> DVec2 {
        self.v0 + self.a0 * t
    }
    pub fn angle(&self, t: f64) -> f64 {
        self.th0 + self.om0 * t + 0.5 * self.al * t * t
    }
    pub fn omega(&self, t: f64) -> f64 {
        self.om0 + self.al * t
    }
    pub fn rot(&self, t: f64) -> DMat2 {
        DMat2::from_angle(self.angle(t))
    }
    /// Body-frame point → world.
    pub fn world_point(&self, t: f64, b: DVec2) -> DVec2 {
        self.centre(t) + self.rot(t) * (b - self.c)
    }
    /// World point → body frame.
    pub fn body_point(&self, t: f64, x: DVec2) -> DVec2 {
        self.c + self.rot(t).transpose() * (x - self.centre(t))
    }
    /// Wall velocity field `V + ω ẑ × (x − X)`.
    pub fn wall_velocity(&self, t: f64, x: DVec2) -> DVec2 {
        self.velocity(t) + (x - self.centre(t)).perp() * self.omega(t)
    }
    /// Wall material acceleration `A + α ẑ × r − ω² r`.
    pub fn wall_acceleration(&self, t: f64, x: DVec2) -> DVec2 {
        let r = x - self.centre(t);
        let w = self.omega(t);
        self.a0 + r.perp() * self.al - r * (w * w)
    }
    pub fn state(&self, t: f64) -> MotionState<DVec2> {
        MotionState {
            centre: self.centre(t),
            velocity: self.velocity(t),
            acceleration: self.a0,
            rotation: self.rot(t),
            spin: skew2(self.omega(t)),
            spin_rate: skew2(self.al),
        }
    }
    pub fn motion(&self) -> Motion<DVec2> {
        let m = *self;
        Motion::custom(self.c, move |t| m.state(t))
    }
}

/// A rigid motion in 3D: as [`Rigid2`], turning about the fixed unit axis `k` through `X(t)`.
#[derive(Clone, Copy, Debug)]
pub struct Rigid3 {
    pub c: DVec3,
    pub v0: DVec3,
    pub a0: DVec3,
    pub k: DVec3,
    pub th0: f64,
    pub om0: f64,
    pub al: f64,
}

impl Rigid3 {
    /// A body at rest with its frame equal to the world frame.
    pub const REST: Rigid3 =
        Rigid3 { c: DVec3::ZERO, v0: DVec3::ZERO, a0: DVec3::ZERO, k: DVec3::Z, th0: 0.0, om0: 0.0, al: 0.0 };
    pub fn centre(&self, t: f64) -> DVec3 {
        self.c + self.v0 * t + self.a0 * (0.5 * t * t)
    }
    pub fn velocity(&self, t: f64) -> DVec3 {
        self.v0 + self.a0 * t
    }
    pub fn angle(&self, t: f64) -> f64 {
        self.th0 + self.om0 * t + 0.5 * self.al * t * t
    }
    pub fn omega(&self, t: f64) -> DVec3 {
        self.k * (self.om0 + self.al * t)
    }
    pub fn rot(&self, t: f64) -> DMat3 {
        DMat3::from_axis_angle(self.k, self.angle(t))
    }
    pub fn world_point(&self, t: f64, b: DVec3) -> DVec3 {
        self.centre(t) + self.rot(t) * (b - self.c)
    }
    pub fn body_point(&self, t: f64, x: DVec3) -> DVec3 {
        self.c + self.rot(t).transpose() * (x - self.centre(t))
    }
    pub fn wall_velocity(&self, t: f64, x: DVec3) -> DVec3 {
        self.velocity(t) + self.omega(t).cross(x - self.centre(t))
    }
    pub fn state(&self, t: f64) -> MotionState<DVec3> {
        MotionState {
            centre: self.centre(t),
            velocity: self.velocity(t),
            acceleration: self.a0,
            rotation: self.rot(t),
            spin: skew3(self.omega(t)),
            spin_rate: skew3(self.k * self.al),
        }
    }
    pub fn motion(&self) -> Motion<DVec3> {
        let m = *self;
        Motion::custom(self.c, move |t| m.state(t))
    }
}

/// A point of `[−r, r)²`.
pub fn vec2(r: f64) -> impl Strategy<Value = DVec2> {
    (-r..r, -r..r).prop_map(|(x, y)| DVec2::new(x, y))
}

/// A point of `[−r, r)³`.
pub fn vec3(r: f64) -> impl Strategy<Value = DVec3> {
    (-r..r, -r..r, -r..r).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

/// A uniformly distributed unit vector in 3D.
pub fn unit3() -> impl Strategy<Value = DVec3> {
    (0.0..2.0 * PI, -1.0f64..1.0).prop_map(|(phi, z)| {
        let s = (1.0 - z * z).sqrt();
        DVec3::new(s * phi.cos(), s * phi.sin(), z)
    })
}

/// Random 2D rigid motions: one case in five at rest, one translating (placed and turned
/// at random, not turning), three translating and turning.
pub fn rigid2() -> impl Strategy<Value = Rigid2> {
    let translating = (vec2(3.0), vec2(3.0), vec2(3.0), -PI..PI).prop_map(|(c, v0, a0, th0)| Rigid2 {
        c,
        v0,
        a0,
        th0,
        om0: 0.0,
        al: 0.0,
    });
    let moving = (vec2(3.0), vec2(3.0), vec2(3.0), -PI..PI, -3.0..3.0, -3.0..3.0)
        .prop_map(|(c, v0, a0, th0, om0, al)| Rigid2 { c, v0, a0, th0, om0, al });
    prop_oneof![1 => Just(Rigid2::REST), 1 => translating, 3 => moving]
}

/// Random 3D rigid motions, in the proportions of [`rigid2`].
pub fn rigid3() -> impl Strategy<Value = Rigid3> {
    let translating = (vec3(3.0), vec3(3.0), vec3(3.0), unit3(), -PI..PI).prop_map(|(c, v0, a0, k, th0)| Rigid3 {
        c,
        v0,
        a0,
        k,
        th0,
        om0: 0.0,
        al: 0.0,
    });
    let moving = (vec3(3.0), vec3(3.0), vec3(3.0), unit3(), -PI..PI, -3.0..3.0, -3.0..3.0)
        .prop_map(|(c, v0, a0, k, th0, om0, al)| Rigid3 { c, v0, a0, k, th0, om0, al });
    prop_oneof![1 => Just(Rigid3::REST), 1 => translating, 3 => moving]
}

/// An orthonormal, right-handed frame `(e1, e2, e3)` from an axis and an angle.
pub fn frame3(axis: DVec3, angle: f64) -> (DVec3, DVec3, DVec3) {
    let q = DMat3::from_axis_angle(axis, angle);
    (q.x_axis, q.y_axis, q.z_axis)
}

/// The exact hydrostatic density of a Tait fluid (`P = ρ0 c0²/γ [(ρ/ρ0)^γ − 1]`) whose
/// specific enthalpy `∫dp/ρ` has risen by `e` above the reference state `ρ = ρ0`:
/// `(ρ/ρ0)^{γ−1} = 1 + (γ − 1) e/c0²`, and `ρ = ρ0 exp(e/c0²)` at γ = 1 (where Tait is the
/// linear law `dp = c0² dρ`). Written with `ln_1p` so that it stays accurate as γ → 1.
/// Under gravity `g` at rest, `e = g (H − y)`; under an effective gravity `g_eff`,
/// `e = g_eff·(x − x_ref)`.
pub fn tait_profile(rho0: f64, c0: f64, gamma: f64, e: f64) -> f64 {
    let g1 = gamma - 1.0;
    let q = e / (c0 * c0);
    if g1 == 0.0 { rho0 * q.exp() } else { rho0 * ((g1 * q).ln_1p() / g1).exp() }
}
