//! A flap hinged at the floor of a tank, rocking back and forth: a rotating wall body.

use super::{Scene, SceneOptions, drive};
use crate::studies::walls_tank::{hydrostatic_density, tank_2d};
use glam::DVec2;
use sph_core::eos::Tait;
use sph_core::kernel::{PairKernel, WendlandC2};
use sph_core::terms::{Continuity, FourtakasDiffusion, MonaghanViscosity, Pressure, SigmaTwo};
use sph_core::{ParticleInit, Particles, Solver, SolverConfig, lattice};
use sph_walls::{GhostDensity, Motion, Segment, Slip, WallBody, Walls};

pub const FLAP_2D: Scene = Scene {
    name: "flap-2d",
    description: "2D wave-maker: a flap hinged on the floor at x = 0.5 rocks θ(t) = 0.2 sin(2t) in a 4 × 1.5 tank of depth 0.6; series: free-surface height at x = 3 and the flap angle",
    run,
};

fn run(opts: &SceneOptions) -> Result<(), String> {
    let (depth, length, g) = (0.6, 4.0, 1.0);
    let n = opts.resolution.unwrap_or(30);
    let dx = depth / n as f64;
    let c0 = 10.0 * (g * depth).sqrt();
    let eos = Tait::new(1.0, c0, 7.0, 0.0).map_err(|e| e.to_string())?;
    let hinge = DVec2::new(0.5, 0.0);
    // Fluid in front of the flap (x ∈ [0.5 + dx, 4]), at rest and hydrostatic.
    let x0 = hinge.x + 2.0 * dx;
    let init: Vec<ParticleInit<DVec2>> =
        lattice::regular(DVec2::new(x0, 0.0), DVec2::new(x0 + ((length - x0) / dx).floor() * dx, depth), dx)
            .map_err(|e| e.to_string())?
            .into_iter()
            .map(|x| {
                let rho = hydrostatic_density(&eos, g, depth - x.y);
                ParticleInit { x, v: DVec2::ZERO, m: rho * dx * dx, rho, h: 1.3 * dx, u: 0.0 }
            })
            .collect();
    let e = |e: sph_walls::WallError| e.to_string();
    let (amp, omega) = (0.2, 2.0);
    let flap = WallBody::new(
        "flap",
        Motion::rotation_about(hinge, move |t| {
            (amp * (omega * t).sin(), amp * omega * (omega * t).cos(), -amp * omega * omega * (omega * t).sin())
        }),
        Slip::FreeSlip,
    )
    .with_wall(Segment::new("flap", hinge, hinge + DVec2::new(0.0, 1.2), DVec2::X).map_err(e)?);
    let walls = Walls::new(
        <WendlandC2 as PairKernel<DVec2>>::CUTOFF,
        DVec2::new(0.0, -g),
        GhostDensity::Tait { rho0: 1.0, c0, gamma: 7.0 },
    )
    .map_err(e)?
    .with_body(tank_2d(length, 1.5, Motion::fixed(), Slip::FreeSlip)?)
    .with_body(flap);
    let gv = DVec2::new(0.0, -g);
    let config = SolverConfig::<DVec2> { body_force: Some(gv), ..Default::default() };
    let terms = (
        Continuity(SigmaTwo),
        Pressure::<SigmaTwo, false>(SigmaTwo),
        MonaghanViscosity::<false>::new(0.02, 0.0).map_err(|e| e.to_string())?,
        FourtakasDiffusion::new(0.1, c0, 1.0, 7.0, gv).map_err(|e| e.to_string())?,
    );
    let particles = Particles::from_init(&init).map_err(|e| e.to_string())?;
    println!("{} fluid particles, dx = {dx}", particles.n_fluid());
    let mut solver =
        Solver::<DVec2, WendlandC2, _, _, _>::new(particles, config, eos, terms, walls).map_err(|e| e.to_string())?;
    let t_end = opts.t_end.unwrap_or(10.0);
    drive(&mut solver, t_end, 0.1, &opts.out, "surface_at_x3,flap_angle", |s| {
        let p = s.particles();
        let mut eta = 0.0f64;
        for k in 0..p.n_fluid() {
            if (p.x[k].x - 3.0).abs() < dx {
                eta = eta.max(p.x[k].y);
            }
        }
        format!("{eta},{}", amp * (omega * s.time()).sin())
    })
}
