//! The ghost density from the normal pressure gradient is exact for fluids in rigid
//! equilibrium.
//!
//! For a Tait fluid (`P = ρ0 c0²/γ [(ρ/ρ0)^γ − 1]`, sph-core's `Tait`) at rest under
//! gravity, `dp/ρ = −g dy` integrates to the exact profile
//! `(ρ/ρ0)^{γ−1} = 1 + (γ − 1) g (H − y)/c0²` (`H` the free surface, `P = 0` there). At
//! γ = 1 the Tait law is the linear law `dp = c0² dρ` and the profile is the exponential
//! `ρ = ρ0 exp(g (H − y)/c0²)`, which is what the code's γ = 1 limit
//! `ρ_G = ρ_i exp(S/c0²)` integrates. Because the specific enthalpy is linear in position,
//! the one-step extrapolation `S = K Δ` along the mirror segment is exact, and so is its sum
//! over the mirrors of a corner image: every ghost's density must equal the profile at the
//! ghost's position (relative 1e-12). Checked for
//! - a 2D tank at rest, tilted at random (walls of any orientation), γ = 1, 1.5, 7 and a
//!   random γ, both slip conditions, particles near the floor, the sides and the corners;
//! - a 3D box at rest, tilted at random, with face, edge and vertex images;
//! - a tank accelerating at `a` (horizontal, plus a random vertical part) at a random time,
//!   the fluid at rest in the tank frame: hydrostatics under `g − a`;
//! - a drum spinning at Ω with the fluid in solid-body rotation (no-slip) under gravity:
//!   enthalpy `Ω²r²/2 + g·x`, exact because the integrand is linear along the mirror path;
//! - a frictionless (free-slip) spinning drum with the fluid at rest: the Coriolis,
//!   centripetal and curvature terms cancel and the ghost density is the hydrostatic one;
//! - on no-slip walls (a moving, turning box with a drum in it) the ghost density does not
//!   depend on the fluid velocity: the condition reduces to `ρ (g − a_w)·n` there.
//!
//! The linear pressure `ρ0 g (H − y)` is the incompressible limit of the profile: the
//! ghost pressure matches it to `O(g H/c0²)`, which is checked too.

mod common;

use common::*;
use proptest::prelude::*;
use sph_core::eos::{EquationOfState, Tait};
use sph_core::glam::{DVec2, DVec3};
use sph_core::{GhostSource, Particles, Vector};
use sph_walls::{Circle, GhostDensity, Motion, Rectangle, Segment, Slip, WallBody, Walls};
use std::f64::consts::PI;

const SUPPORT: f64 = 2.0;
const TOL_RHO: f64 = 1e-12;

/// A 2D tank `[0, w] × [0, top]` in its body frame: floor, left and right sides.
fn tank2(w: f64, top: f64, motion: Motion<DVec2>, slip: Slip) -> WallBody<DVec2> {
    WallBody::new("tank", motion, slip)
        .with_wall(Segment::new("floor", DVec2::ZERO, DVec2::new(w, 0.0), DVec2::Y).unwrap())
        .with_wall(Segment::new("left", DVec2::new(0.0, top), DVec2::ZERO, DVec2::X).unwrap())
        .with_wall(Segment::new("right", DVec2::new(w, 0.0), DVec2::new(w, top), -DVec2::X).unwrap())
}

/// A 3D box `[0, l]³` in its body frame, six faces with inward normals.
fn box3(l: f64, motion: Motion<DVec3>, slip: Slip) -> WallBody<DVec3> {
    let (x, y, z) = (DVec3::X * l, DVec3::Y * l, DVec3::Z * l);
    WallBody::new("box", motion, slip)
        .with_wall(Rectangle::new("bottom", DVec3::ZERO, x, y, DVec3::Z).unwrap())
        .with_wall(Rectangle::new("top", z, x, y, -DVec3::Z).unwrap())
        .with_wall(Rectangle::new("front", DVec3::ZERO, x, z, DVec3::Y).unwrap())
        .with_wall(Rectangle::new("back", y, x, z, -DVec3::Y).unwrap())
        .with_wall(Rectangle::new("left", DVec3::ZERO, y, z, DVec3::X).unwrap())
        .with_wall(Rectangle::new("right", x, y, z, -DVec3::X).unwrap())
}

/// Every ghost's density equals `profile` at its position; returns the number checked.
#[track_caller]
fn check_ghost_densities<V: Vector>(p: &Particles<V>, profile: impl Fn(V) -> f64) -> usize {
    let nf = p.n_fluid();
    for g in nf..p.len() {
        let exact = profile(p.x[g]);
        let src = (p.id[g] & !GHOST_BIT) as usize;
        let rel = p.rho[g] / exact - 1.0;
        assert!(
            rel.abs() < TOL_RHO,
            "ghost {g} at {:?} (source {src} at {:?}, rho {}): rho_G = {} but the exact profile gives {exact} \
             (relative error {rel:e})",
            p.x[g],
            p.x[src],
            p.rho[src],
            p.rho[g]
        );
    }
    p.len() - nf
}

/// γ: the two limits of the brief, an intermediate value and a random one.
fn gamma() -> impl Strategy<Value = f64> {
    prop_oneof![Just(1.0), Just(7.0), Just(1.5), 1.05..7.0]
}

/// Particle placement in a tank: near the left or right side or anywhere across, near the
/// floor or anywhere below the surface (so sides, floor and corners all occur); a particle
/// neither near a side nor placed near the floor goes near the floor, so each has a ghost.
fn tank_particles() -> impl Strategy<Value = Vec<(u8, u8, f64, f64, f64, f64)>> {
    prop::collection::vec((0u8..3, 0u8..2, 0.01..0.99, 0.01..0.99, 0.01..0.99, 0.02..0.1), 1..16)
}

fn place(kind: (u8, u8), d1: f64, d2: f64, u: f64, h: f64, w: f64, depth: f64) -> DVec2 {
    let reach = SUPPORT * h;
    let x = match kind.0 {
        0 => d1 * reach,
        1 => w - d1 * reach,
        _ => u * w,
    };
    let y = match kind {
        (_, 0) | (2, _) => d2 * reach,
        _ => d2 * depth,
    };
    DVec2::new(x, y)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    /// A tilted 2D tank at rest under gravity.
    #[test]
    fn prop_hydrostatic_tank_2d(
        gamma in gamma(), g in 0.5f64..10.0, depth in 0.5f64..1.0, cfac in 5.0..20.0, rho0 in 1.0..1000.0,
        tilt in -0.5..0.5, c in vec2(2.0), free in any::<bool>(), parts in tank_particles(),
    ) {
        let c0 = cfac * (g * depth).sqrt();
        let (w, top) = (2.0, 1.2);
        let place_rigid = Rigid2 { c, th0: tilt, ..Rigid2::REST };
        let slip = if free { Slip::FreeSlip } else { Slip::NoSlip };
        // World free-surface level: the tank's body point (w/2, depth).
        let surface = place_rigid.world_point(0.0, DVec2::new(0.5 * w, depth)).y;
        let profile = |x: DVec2| tait_profile(rho0, c0, gamma, g * (surface - x.y));
        let states: Vec<_> = parts
            .iter()
            .map(|&(kx, ky, d1, d2, u, h)| {
                let x = place_rigid.world_point(0.0, place((kx, ky), d1, d2, u, h, w, depth));
                (x, DVec2::ZERO, profile(x), h)
            })
            .collect();
        let mut p = fluid(&states);
        let mut walls = Walls::new(SUPPORT, DVec2::new(0.0, -g), GhostDensity::Tait { rho0, c0, gamma })
            .unwrap()
            .with_body(tank2(w, top, place_rigid.motion(), slip));
        walls.generate(1.7, &mut p).unwrap();
        prop_assert_eq!(walls.stats().penetrations, 0);
        prop_assert!(check_ghost_densities(&p, profile) >= parts.len());

        // The ghost pressure against the incompressible ρ0 g (H − y), to O(gH/c0²).
        let eos = Tait::new(rho0, c0, gamma, 0.0).unwrap();
        for k in p.n_fluid()..p.len() {
            let e = g * (surface - p.x[k].y);
            let (pg, lin) = (eos.pressure(p.rho[k], 0.0), rho0 * e);
            prop_assert!((pg - lin).abs() <= lin.abs() * e.abs() / (c0 * c0) + 1e-12 * rho0 * c0 * c0,
                "ghost pressure {} vs ρ0 g (H − y) = {}", pg, lin);
        }
    }

    /// A tilted 3D box at rest under gravity: face, edge and vertex images.
    #[test]
    fn prop_hydrostatic_box_3d(
        gamma in gamma(), g in 0.5f64..10.0, cfac in 5.0..20.0, rho0 in 1.0..1000.0,
        axis in unit3(), tilt in -0.5..0.5, c in vec3(2.0), free in any::<bool>(),
        parts in prop::collection::vec((prop::array::uniform3(0u8..3), prop::array::uniform3(0.01..0.99), 0.02..0.1), 1..12),
    ) {
        let l = 1.0;
        let c0 = cfac * (g * l).sqrt();
        let place_rigid = Rigid3 { c, k: axis, th0: tilt, ..Rigid3::REST };
        let slip = if free { Slip::FreeSlip } else { Slip::NoSlip };
        let surface = place_rigid.world_point(0.0, DVec3::new(0.5, 0.5, 0.9)).z;
        let profile = |x: DVec3| tait_profile(rho0, c0, gamma, g * (surface - x.z));
        let states: Vec<_> = parts
            .iter()
            .map(|&(mut kind, f, h)| {
                // Every particle near at least one face (the last axis goes near the bottom).
                if kind == [2, 2, 2] {
                    kind[2] = 0;
                }
                let reach = SUPPORT * h;
                let b = DVec3::from_array(core::array::from_fn(|a| match kind[a] {
                    0 => f[a] * reach,
                    1 => l - f[a] * reach,
                    _ => f[a] * l,
                }));
                let x = place_rigid.world_point(0.0, b);
                (x, DVec3::ZERO, profile(x), h)
            })
            .collect();
        let mut p = fluid(&states);
        let mut walls = Walls::new(SUPPORT, DVec3::new(0.0, 0.0, -g), GhostDensity::Tait { rho0, c0, gamma })
            .unwrap()
            .with_body(box3(l, place_rigid.motion(), slip));
        walls.generate(0.3, &mut p).unwrap();
        prop_assert_eq!(walls.stats().penetrations, 0);
        prop_assert!(check_ghost_densities(&p, profile) >= parts.len());
    }

    /// A tank accelerating at `a` from rest, sampled at time t, the fluid at rest in the
    /// tank frame: hydrostatic under the effective gravity `g − a`.
    #[test]
    fn prop_accelerating_tank_2d(
        gamma in gamma(), g in 0.5f64..10.0, ax in -0.5f64..0.5, ay in -0.2..0.2, cfac in 5.0..20.0, rho0 in 1.0..1000.0,
        t in 0.0..2.0, free in any::<bool>(), parts in tank_particles(),
    ) {
        let depth = 0.8;
        let c0 = cfac * (g * depth).sqrt();
        let (w, top) = (2.0, 1.2);
        let gravity = DVec2::new(0.0, -g);
        let a = DVec2::new(ax * g, ay * g);
        let g_eff = gravity - a;
        let slip = if free { Slip::FreeSlip } else { Slip::NoSlip };
        let centre = a * (0.5 * t * t);
        let x_ref = DVec2::new(0.5 * w, depth);
        // Enthalpy above the reference point, in tank coordinates: ∇p/ρ = g − a.
        let profile = |x: DVec2| tait_profile(rho0, c0, gamma, g_eff.dot(x - centre - x_ref));
        // Two particles next to the side walls at mid-depth, then the random ones.
        let fixed = [(DVec2::new(0.03, 0.4), 0.05), (DVec2::new(w - 0.03, 0.4), 0.05)];
        let states: Vec<_> = fixed
            .iter()
            .copied()
            .chain(parts.iter().map(|&(kx, ky, d1, d2, u, h)| (place((kx, ky), d1, d2, u, h, w, depth), h)))
            .map(|(b, h)| {
                let x = centre + b;
                (x, a * t, profile(x), h)
            })
            .collect();
        let mut p = fluid(&states);
        let mut walls = Walls::new(SUPPORT, gravity, GhostDensity::Tait { rho0, c0, gamma })
            .unwrap()
            .with_body(tank2(w, top, Motion::constant_acceleration(a), slip));
        walls.generate(t, &mut p).unwrap();
        prop_assert_eq!(walls.stats().penetrations, 0);
        prop_assert!(check_ghost_densities(&p, profile) >= states.len());
        // The side-wall images of the two fixed particles: there the density ratio is set
        // by the horizontal acceleration alone (`S = 2 a_x d` behind the left wall).
        let by_src = ghosts_by_source(&p);
        for i in 0..2 {
            let side: Vec<_> = by_src[i].iter().filter(|&&k| (p.x[k].y - p.x[i].y).abs() < 1e-9).collect();
            prop_assert_eq!(side.len(), 1);
            let k = *side[0];
            let s = -g_eff.dot(p.x[i] - p.x[k]);
            let expect = tait_profile(p.rho[i], c0, gamma, s * (rho0 / p.rho[i]).powf(gamma - 1.0));
            prop_assert!((p.rho[k] / expect - 1.0).abs() < 1e-12, "side ghost {} vs {}", p.rho[k], expect);
        }
    }

    /// A no-slip drum spinning at Ω, the fluid in solid-body rotation with it, under gravity:
    /// the fluid does not slip, so `∂p/∂n = ρ (g − a_w)·n` and the ghost density is exact.
    #[test]
    fn prop_no_slip_drum_in_solid_body_rotation(
        gamma in gamma(), omega in -3.0f64..3.0, g in 0.0f64..5.0, radius in 0.5f64..2.0, cfac in 5.0f64..20.0,
        centre in vec2(2.0), t in 0.0..2.0, parts in drum_particles(),
    ) {
        drum_case(Slip::NoSlip, gamma, omega, g, radius, cfac, centre, t, &parts);
    }

    /// A frictionless (free-slip) drum spinning at Ω with the fluid at rest, under gravity:
    /// the Coriolis, wall-acceleration and curvature terms cancel, and the ghost density is
    /// the hydrostatic one.
    #[test]
    fn prop_free_slip_drum_with_fluid_at_rest(
        gamma in gamma(), omega in -3.0f64..3.0, g in 0.0f64..5.0, radius in 0.5f64..2.0, cfac in 5.0f64..20.0,
        centre in vec2(2.0), t in 0.0..2.0, parts in drum_particles(),
    ) {
        drum_case(Slip::FreeSlip, gamma, omega, g, radius, cfac, centre, t, &parts);
    }

    /// On a no-slip wall the fluid does not slip, so the ghost density does not depend on
    /// the fluid particle's velocity (`∂p/∂n = ρ (g − a_w)·n`), however the wall moves.
    #[test]
    fn prop_no_slip_ghost_density_ignores_the_fluid_velocity(
        motion in rigid2(), t in 0.0..2.0, g in vec2(10.0), c0 in 20.0..60.0, gamma in gamma(),
        parts in prop::collection::vec((0.02..0.98, 0.02..0.98, vec2(3.0), 0.02..0.1), 1..10),
    ) {
        // A unit box and a drum inside it, both moving with `motion`.
        let body = || {
            let corners = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
            let mut b = WallBody::new("box", motion.motion(), Slip::NoSlip);
            for k in 0..4 {
                let (p0, p1) = (corners[k], corners[(k + 1) % 4]);
                b = b.with_wall(Segment::new(format!("side {k}"), p0, p1, (p1 - p0).normalize().perp()).unwrap());
            }
            b.with_wall(Circle::new("drum", DVec2::splat(0.5), 0.5, true).unwrap())
        };
        let density = GhostDensity::Tait { rho0: 1000.0, c0, gamma };
        let run = |with_velocity: bool| {
            let states: Vec<_> = parts
                .iter()
                .map(|&(u, s, v, h)| {
                    let x = motion.world_point(t, DVec2::new(u, s));
                    let v = if with_velocity { v } else { motion.wall_velocity(t, x) };
                    (x, v, 1000.0, h)
                })
                .collect();
            let mut p = fluid(&states);
            Walls::new(SUPPORT, g, density).unwrap().with_body(body()).generate(t, &mut p).unwrap();
            p
        };
        let (moving, with_wall) = (run(true), run(false));
        prop_assert_eq!(moving.len(), with_wall.len());
        for k in moving.n_fluid()..moving.len() {
            prop_assert_eq!(moving.x[k], with_wall.x[k]);
            let rel = moving.rho[k] / with_wall.rho[k] - 1.0;
            prop_assert!(rel.abs() < 1e-14, "ghost {} at {:?}: rho {} with the fluid's own velocity, {} with the wall's",
                k, moving.x[k], moving.rho[k], with_wall.rho[k]);
        }
    }
}

fn drum_particles() -> impl Strategy<Value = Vec<(f64, f64, f64)>> {
    prop::collection::vec((0.0..2.0 * PI, 0.01..0.99, 0.02..0.1), 1..12)
}

/// A drum of radius `radius` about `centre` spinning at `omega` under gravity `g`; with
/// no-slip walls the fluid turns with it, with free-slip walls it stays at rest. Every
/// ghost density must be the exact profile: enthalpy `Ω²r²/2 + g·x` (Ω = 0 at rest).
fn drum_case(
    slip: Slip,
    gamma: f64,
    omega: f64,
    g: f64,
    radius: f64,
    cfac: f64,
    centre: DVec2,
    t: f64,
    parts: &[(f64, f64, f64)],
) {
    let rho0 = 1000.0;
    let c0 = cfac * (g * radius + omega * omega * radius * radius).sqrt().max(1.0);
    let gravity = DVec2::new(0.0, -g);
    let spin = if slip == Slip::FreeSlip { 0.0 } else { omega };
    let profile = |x: DVec2| {
        let r = x - centre;
        tait_profile(rho0, c0, gamma, 0.5 * spin * spin * r.length_squared() + gravity.dot(r))
    };
    let states: Vec<_> = parts
        .iter()
        .map(|&(phi, df, h)| {
            let x: DVec2 = centre + DVec2::from_angle(phi) * (radius - df * SUPPORT * h);
            (x, (x - centre).perp() * spin, profile(x), h)
        })
        .collect();
    let mut p = fluid(&states);
    let drum = WallBody::new("drum", Motion::spin(centre, omega), slip)
        .with_wall(Circle::new("rim", centre, radius, true).unwrap());
    let mut walls = Walls::new(SUPPORT, gravity, GhostDensity::Tait { rho0, c0, gamma }).unwrap().with_body(drum);
    walls.generate(t, &mut p).unwrap();
    assert_eq!(walls.stats().ghosts, parts.len());
    check_ghost_densities(&p, profile);
}

/// The test's own profile is the hydrostatic solution of sph-core's Tait law: the pressure
/// it implies satisfies `dp/dy = −ρ g` (central differences), `Tait::density` inverts it,
/// and it tends to `ρ0 g (H − y)` for `gH ≪ c0²`.
#[test]
fn the_reference_profile_solves_hydrostatics_for_the_core_eos() {
    let (rho0, g, depth): (f64, f64, f64) = (1000.0, 9.81, 1.0);
    for gamma in [1.0, 1.5, 7.0] {
        for cfac in [3.0, 10.0] {
            let c0 = cfac * (g * depth).sqrt();
            let eos = Tait::new(rho0, c0, gamma, 0.0).unwrap();
            let rho = |y: f64| tait_profile(rho0, c0, gamma, g * (depth - y));
            let p = |y: f64| eos.pressure(rho(y), 0.0);
            for y in [-0.2, 0.0, 0.3, 0.7, 1.0] {
                let dy = 1e-4;
                let dpdy = (p(y + dy) - p(y - dy)) / (2.0 * dy);
                assert!((dpdy / (-rho(y) * g) - 1.0).abs() < 1e-7, "γ = {gamma}: dp/dy = {dpdy} at y = {y}");
                let back = eos.density(p(y)).unwrap();
                assert!((back / rho(y) - 1.0).abs() < 1e-13);
                let q = g * (depth - y) / (c0 * c0);
                assert!((p(y) - rho0 * g * (depth - y)).abs() <= rho0 * g * (depth - y).abs() * q.abs());
            }
        }
    }
}

/// The γ = 1 branch is `ρ_i exp(S/c0²)`, the limit of the general branch as γ → 1; the
/// mirror option copies the density.
#[test]
fn gamma_one_is_the_exponential_limit() {
    let (rho0, c0, rho_i, s) = (1000.0, 10.0, 1003.0, 0.2);
    let at_one = GhostDensity::Tait { rho0, c0, gamma: 1.0 }.extrapolate(rho_i, s);
    assert_eq!(at_one, rho_i * (s / (c0 * c0)).exp());
    let near = GhostDensity::Tait { rho0, c0, gamma: 1.0 + 1e-4 }.extrapolate(rho_i, s);
    assert!((near / at_one - 1.0).abs() < 1e-6, "{near} vs {at_one}");
    assert_eq!(GhostDensity::Mirror.extrapolate(rho_i, s), rho_i);
    // Zero increment: the ghost has the particle's density for any γ.
    for gamma in [1.0, 2.0, 7.0] {
        let r = GhostDensity::Tait { rho0, c0, gamma }.extrapolate(rho_i, 0.0);
        assert!((r / rho_i - 1.0).abs() < 1e-15, "γ = {gamma}: {r}");
    }
}
