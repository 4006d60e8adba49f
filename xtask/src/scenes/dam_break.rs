//! Dam breaks in 2D and 3D: a water column released at one end of a tank.

use super::{Scene, SceneOptions, drive};
use crate::studies::walls_tank::{hydrostatic_density, tank_2d, tank_3d};
use glam::{DVec2, DVec3};
use sph_core::eos::Tait;
use sph_core::kernel::{PairKernel, WendlandC2};
use sph_core::terms::{Continuity, FourtakasDiffusion, MonaghanViscosity, Pressure, SigmaTwo};
use sph_core::{HealthLimits, ParticleInit, Particles, Solver, SolverConfig, Vector, lattice};
use sph_walls::{GhostDensity, Motion, NoWallTension, Slip, WallRepulsion, Walls};

pub const DAM_BREAK_2D: Scene = Scene {
    name: "dam-break-2d",
    description: "2D dam break: a column a × 2a at the left of a 4a × 3a tank (g = 1, a = 1); series: water front x_front(t) on the floor and column height at the back wall",
    run: run_2d,
};

pub const DAM_BREAK_3D: Scene = Scene {
    name: "dam-break-3d",
    description: "3D dam break: a column a × a × 2a at the end of a 4a × a × 3a tank; same series as 2D",
    run: run_3d,
};

const A: f64 = 1.0;
const G: f64 = 1.0;

fn column<V: Vector>(extent: V, dx: f64, eos: &Tait) -> Result<Vec<ParticleInit<V>>, String> {
    let up = V::DIM - 1;
    let height = extent.get(up);
    Ok(lattice::regular(V::zero(), extent, dx)
        .map_err(|e| e.to_string())?
        .into_iter()
        .map(|x| {
            let rho = hydrostatic_density(eos, G, height - x.get(up));
            ParticleInit { x, v: V::zero(), m: rho * dx.powi(V::DIM as i32), rho, h: 1.3 * dx, u: 0.0 }
        })
        .collect())
}

/// Front position (largest x of fluid within 2dx of the floor) and height at the back wall
/// (largest height of fluid within 2dx of x = 0).
fn front_and_height<V: Vector>(p: &Particles<V>, dx: f64) -> (f64, f64) {
    let up = V::DIM - 1;
    let (mut front, mut height) = (0.0f64, 0.0f64);
    for k in 0..p.n_fluid() {
        let x = p.x[k];
        if x.get(up) < 2.0 * dx {
            front = front.max(x.get(0));
        }
        if x.get(0) < 2.0 * dx {
            height = height.max(x.get(up));
        }
    }
    (front, height)
}

fn run_scene<V: Vector>(
    opts: &SceneOptions,
    extent: V,
    walls_body: sph_walls::WallBody<V>,
    default_res: usize,
) -> Result<(), String> {
    let n = opts.resolution.unwrap_or(default_res);
    let dx = A / n as f64;
    let c0 = 10.0 * (G * 2.0 * A).sqrt();
    let eos = Tait::new(1.0, c0, 7.0, 0.0).map_err(|e| e.to_string())?;
    let mut g = V::zero();
    g.set(V::DIM - 1, -G);
    let init = column(extent, dx, &eos)?;
    let walls = Walls::new(<WendlandC2 as PairKernel<V>>::CUTOFF, g, GhostDensity::Tait { rho0: 1.0, c0, gamma: 7.0 })
        .map_err(|e| e.to_string())?
        .with_body(walls_body);
    let config = SolverConfig::<V> {
        body_force: Some(g),
        health: HealthLimits { density_band: Some((1.0, 0.5, 2.0)), max_speed: Some(10.0 * c0) },
        ..Default::default()
    };
    let terms = (
        Continuity(SigmaTwo),
        Pressure::<SigmaTwo, false>(SigmaTwo),
        // Walls push but do not pull, and the repulsion guards the thin toe (without them
        // the toe goes through the floor: test `dam_break_toe_stays_above_the_floor`).
        NoWallTension(SigmaTwo),
        WallRepulsion::new(dx, 0.01 * c0 * c0).map_err(|e| e.to_string())?,
        MonaghanViscosity::<false>::new(0.02, 0.0).map_err(|e| e.to_string())?,
        FourtakasDiffusion::new(0.1, c0, 1.0, 7.0, g).map_err(|e| e.to_string())?,
    );
    let particles = Particles::from_init(&init).map_err(|e| e.to_string())?;
    println!("{} fluid particles, dx = {dx}, Wendland C2, h = 1.3 dx, c0 = {c0:.3}", particles.n_fluid());
    let mut solver =
        Solver::<V, WendlandC2, _, _, _>::new(particles, config, eos, terms, walls).map_err(|e| e.to_string())?;
    let t_end = opts.t_end.unwrap_or(4.0);
    drive(&mut solver, t_end, 0.1, &opts.out, "x_front,column_height,kinetic_energy", |s| {
        let (f, h) = front_and_height(s.particles(), dx);
        format!("{f},{h},{}", s.particles().fluid_kinetic_energy())
    })
}

fn run_2d(opts: &SceneOptions) -> Result<(), String> {
    run_scene(opts, DVec2::new(A, 2.0 * A), tank_2d(4.0 * A, 3.0 * A, Motion::fixed(), Slip::FreeSlip)?, 40)
}

fn run_3d(opts: &SceneOptions) -> Result<(), String> {
    run_scene(opts, DVec3::new(A, A, 2.0 * A), tank_3d(4.0 * A, A, 3.0 * A, Slip::FreeSlip)?, 12)
}
