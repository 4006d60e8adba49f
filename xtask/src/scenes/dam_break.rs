//! Dam breaks in 2D and 3D: a water column released at one end of a tank.

use super::dam_setup::{DamBreak, solver};
use super::{Scene, SceneOptions, drive};
use sph_core::kernel::WendlandC2;
use sph_core::{Particles, Vector};
use sph_walls::Walls;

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

/// Runs the scene's dam break (`DamBreak`, h = 1.3 dx) with the walls `walls`.
fn run_scene<V: Vector>(opts: &SceneOptions, extent: V, walls: Walls<V>, d: DamBreak) -> Result<(), String> {
    let dx = d.dx();
    let mut solver = solver::<V, WendlandC2, _, _>(&d, extent, true, d.full_terms::<V>()?, walls)?;
    println!(
        "{} fluid particles, dx = {dx}, Wendland C2, h = {} dx, c0 = {:.3}",
        solver.particles().n_fluid(),
        d.h_over_dx,
        d.c0()
    );
    let t_end = opts.t_end.unwrap_or(4.0);
    drive(&mut solver, t_end, 0.1, &opts.out, "x_front,column_height,kinetic_energy", |s| {
        let (f, h) = front_and_height(s.particles(), dx);
        format!("{f},{h},{}", s.particles().fluid_kinetic_energy())
    })
}

fn run_2d(opts: &SceneOptions) -> Result<(), String> {
    let d = DamBreak { n: opts.resolution.unwrap_or(40), h_over_dx: 1.3 };
    run_scene(opts, DamBreak::EXTENT_2D, d.walls_2d::<WendlandC2>()?, d)
}

fn run_3d(opts: &SceneOptions) -> Result<(), String> {
    let d = DamBreak { n: opts.resolution.unwrap_or(12), h_over_dx: 1.3 };
    run_scene(opts, DamBreak::EXTENT_3D, d.walls_3d::<WendlandC2>()?, d)
}
