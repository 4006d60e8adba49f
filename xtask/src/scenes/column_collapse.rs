//! The collapse of a water cylinder, the axisymmetric dam break: a column of radius a and
//! height 2a standing on the axis at the centre of a cylindrical tank of radius 4a spreads
//! radially under gravity (Martin & Moyce 1952 released cylindrical columns as well as
//! planar ones). In r–z: rings (mass 2π r ρ Δ² each), the ring kernel, the r–z terms and
//! ring-mass wall ghosts; docs page `tutorial-rz.md` walks through this file.

use super::{Scene, SceneOptions, drive};
use glam::DVec2;
use sph_axisym::{
    KAPPA, RingContinuity, RingFourtakasDiffusion, RingKernel, RingLattice, RingMonaghanViscosity, RingPressure,
    RingWalls, axis_domain, cylinder_tank, ring_particles,
};
use sph_core::eos::Tait;
use sph_core::{Particles, Solver, SolverConfig};
use sph_walls::{GhostDensity, Slip, Walls};

pub const COLUMN_COLLAPSE_RZ: Scene = Scene {
    name: "column-collapse-rz",
    description: "r–z: a water cylinder of radius a and height 2a collapses in a tank of radius 4a (g = 1, a = 1); series: front radius r_front(t) on the floor, height on the axis",
    run,
};

/// The front (largest r of fluid within 2Δ of the floor) and the height on the axis (largest
/// z of fluid within 2Δ of r = 0).
fn front_and_height(p: &Particles<DVec2>, dx: f64) -> (f64, f64) {
    let (mut front, mut height) = (0.0f64, 0.0f64);
    for x in &p.x[..p.n_fluid()] {
        if x.y < 2.0 * dx {
            front = front.max(x.x);
        }
        if x.x < 2.0 * dx {
            height = height.max(x.y);
        }
    }
    (front, height)
}

fn run(opts: &SceneOptions) -> Result<(), String> {
    let (a, g) = (1.0, 1.0);
    let n = opts.resolution.unwrap_or(20);
    let dx = a / n as f64;
    let (ea, ec, ew) = (
        |e: sph_axisym::AxisymError| e.to_string(),
        |e: sph_core::SphError| e.to_string(),
        |e: sph_walls::WallError| e.to_string(),
    );
    // ANCHOR: water
    // The water: c0 ten times the largest free-fall speed √(2 g a), Tait γ = 7.
    let eos = Tait::new(1.0, 10.0 * (2.0 * g * a).sqrt(), 7.0, 0.0).map_err(ec)?;
    // ANCHOR_END: water
    // ANCHOR: rings
    // Rings on a lattice of spacing Δ in the meridional half-plane, h = 1.2 Δ, each carrying
    // the mass of its whole ring; the density hydrostatic from the top of the column.
    let lattice = RingLattice { r_max: a, z_min: 0.0, z_max: 2.0 * a, dx, eta: 1.2, rho0: 1.0, u0: 0.0 };
    let mut rings = lattice.build().map_err(ea)?;
    for p in &mut rings {
        let rho = eos.hydrostatic_density(g, 2.0 * a - p.x.y);
        p.m *= rho / p.rho;
        p.rho = rho;
    }
    // ANCHOR_END: rings
    // ANCHOR: terms
    // The r–z terms: continuity, pressure, Monaghan viscosity α = 0.02, δ-SPH (δ = 0.1) and
    // the wall guard force (range Δ, strength c0²/100, the scene files' default): without it,
    // rings at the thin front slipped through the floor (31 of 800 below it by t = 2).
    let terms = (
        RingContinuity,
        RingPressure::<false>,
        RingMonaghanViscosity::<false>::new(0.02, 0.0).map_err(ec)?,
        RingFourtakasDiffusion::new(0.1, eos.c0(), eos.rho0(), eos.gamma(), -g).map_err(ea)?,
        sph_walls::WallRepulsion::new(dx, 0.01 * eos.c0() * eos.c0()).map_err(ew)?,
    );
    // ANCHOR_END: terms
    // ANCHOR: walls
    // The tank's floor and side wall in the meridional plane, free-slip; RingWalls gives each
    // ghost the mass of its own ring. The axis needs no wall: the ring kernel sees across it.
    let gravity = DVec2::new(0.0, -g);
    let density = GhostDensity::Tait { rho0: eos.rho0(), c0: eos.c0(), gamma: eos.gamma() };
    let walls = Walls::new(KAPPA, gravity, density)
        .map_err(ew)?
        .with_body(cylinder_tank(4.0 * a, 3.0 * a, Slip::FreeSlip).map_err(ea)?);
    let config = SolverConfig { domain: axis_domain(), body_force: Some(gravity), ..Default::default() };
    let mut solver = Solver::<DVec2, RingKernel, _, _, _>::new(
        ring_particles(&rings).map_err(ea)?,
        config,
        eos,
        terms,
        RingWalls::new(walls).map_err(ea)?,
    )
    .map_err(ec)?;
    // ANCHOR_END: walls
    println!("{} rings, dx = {dx}, ring kernel h = 1.2 dx, c0 = {:.3}", solver.particles().n_fluid(), eos.c0());
    drive(&mut solver, opts.t_end.unwrap_or(2.0), 0.1, &opts.out, "r_front,height_on_axis,kinetic_energy", |s| {
        let (f, h) = front_and_height(s.particles(), dx);
        format!("{f},{h},{}", s.particles().fluid_kinetic_energy())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A coarse, short collapse: the front leaves the column's radius, the column sinks on
    /// the axis, and the series has its rows.
    #[test]
    fn the_column_spreads_and_sinks() {
        let out = std::env::temp_dir().join(format!("sph-column-collapse-{}", std::process::id()));
        std::fs::create_dir_all(&out).unwrap();
        run(&SceneOptions { resolution: Some(8), out: out.clone(), t_end: Some(0.8) }).unwrap();
        let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
        let last: Vec<f64> = series.lines().last().unwrap().split(',').map(|x| x.parse().unwrap()).collect();
        let _ = std::fs::remove_dir_all(&out);
        let (front, height) = (last[1], last[2]);
        assert!(series.lines().count() >= 9, "{series}");
        assert!(front > 1.3 && front < 4.0, "front {front}");
        assert!(height < 1.95, "height on the axis {height}");
    }
}
