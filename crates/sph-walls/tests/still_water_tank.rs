//! End to end with the sph-core solver: a 2D tank of still water stays still.
//!
//! A 1 × 1 tank holds water 0.5 deep on a 30 × 15 lattice (450 particles), initialised
//! with the exact hydrostatic Tait profile (γ = 7, `c0 = 10 √(gH)`). Physics: continuity,
//! the σ = 2 pressure gradient and a little Monaghan viscosity (α = 0.02), gravity, no-slip
//! walls with the Tait ghost density, leapfrog at the default CFL. Over 0.3 s (≈ 1.4
//! gravity-wave periods of the depth √(H/g)):
//! - no fluid particle ever crosses a wall (`Walls::stats().penetrations == 0` after every
//!   step) and all stay inside the tank;
//! - every value stays finite, and the fluid mass is exactly conserved (each particle's
//!   mass bit for bit, by id, and the particle count unchanged);
//! - the water stays still (speeds below 1 % of the gravity-wave speed √(gH); 0.13 %
//!   observed) and the pressure over the bottom half of the depth stays within 3 % of
//!   `ρ0 g H` of `ρ0 g (H − y)` (1.2 % observed).

use sph_core::eos::Tait;
use sph_core::glam::DVec2;
use sph_core::kernel::{CubicSpline, Kernel};
use sph_core::lattice;
use sph_core::terms::{Continuity, MonaghanViscosity, Pressure, SigmaTwo};
use sph_core::{ParticleInit, Particles, Solver, SolverConfig};
use sph_walls::{GhostDensity, Motion, Segment, Slip, WallBody, Walls};

#[test]
fn still_water_tank_stays_still_and_inside() {
    let (w, top, depth, dx): (f64, f64, f64, f64) = (1.0, 1.0, 0.5, 1.0 / 30.0);
    let (rho0, g, gamma): (f64, f64, f64) = (1000.0, 9.81, 7.0);
    let c0 = 10.0 * (g * depth).sqrt();
    let h = 1.3 * dx;
    // Exact hydrostatic Tait profile: (ρ/ρ0)^{γ−1} = 1 + (γ − 1) g (H − y)/c0².
    let rho_at = |y: f64| rho0 * (1.0 + (gamma - 1.0) * g * (depth - y) / (c0 * c0)).powf(1.0 / (gamma - 1.0));
    let init: Vec<_> = lattice::regular(DVec2::ZERO, DVec2::new(w, depth), dx)
        .unwrap()
        .into_iter()
        .map(|x| ParticleInit { x, v: DVec2::ZERO, m: rho_at(x.y) * dx * dx, rho: rho_at(x.y), h, u: 0.0 })
        .collect();
    let n = init.len();
    assert_eq!(n, 450);
    let particles = Particles::from_init(&init).unwrap();
    // Masses by stable id (the solver re-orders the particles by cell).
    let by_id = |p: &Particles<DVec2>| {
        let mut m = vec![f64::NAN; p.n_fluid()];
        for k in 0..p.n_fluid() {
            m[p.id[k] as usize] = p.m[k];
        }
        m
    };
    let masses = by_id(&particles);
    let mass0: f64 = masses.iter().sum();

    let tank = WallBody::new("tank", Motion::fixed(), Slip::NoSlip)
        .with_wall(Segment::new("floor", DVec2::ZERO, DVec2::new(w, 0.0), DVec2::Y).unwrap())
        .with_wall(Segment::new("left", DVec2::new(0.0, top), DVec2::ZERO, DVec2::X).unwrap())
        .with_wall(Segment::new("right", DVec2::new(w, 0.0), DVec2::new(w, top), -DVec2::X).unwrap());
    let gravity = DVec2::new(0.0, -g);
    let walls =
        Walls::new(CubicSpline::SUPPORT, gravity, GhostDensity::Tait { rho0, c0, gamma }).unwrap().with_body(tank);
    let eos = Tait::new(rho0, c0, gamma, 0.0).unwrap();
    let terms = (
        Continuity(SigmaTwo),
        Pressure::<SigmaTwo, false>(SigmaTwo),
        MonaghanViscosity::<false>::new(0.02, 0.0).unwrap(),
    );
    let config = SolverConfig { body_force: Some(gravity), ..SolverConfig::default() };
    let mut solver = Solver::<DVec2, CubicSpline, _, _, _>::new(particles, config, eos, terms, walls).unwrap();

    let mut steps = 0u32;
    let mut penetrations = 0usize;
    let mut min_ghosts = usize::MAX;
    let mut max_speed = 0.0f64;
    solver
        .run_until(0.3, |s| {
            steps += 1;
            let st = s.ghosts().stats();
            penetrations += st.penetrations;
            min_ghosts = min_ghosts.min(st.ghosts);
            let p = s.particles();
            max_speed = p.v[..p.n_fluid()].iter().fold(max_speed, |a, v| a.max(v.length()));
        })
        .unwrap();
    assert!(steps > 100, "{steps} steps");
    assert_eq!(penetrations, 0, "fluid particles crossed a wall");
    // Floor and both sides, three layers each, plus the corner images.
    assert!(min_ghosts >= 3 * (30 + 2 * 15), "only {min_ghosts} ghosts");

    let p = solver.particles();
    assert_eq!(p.n_fluid(), n);
    let masses_now = by_id(p);
    assert_eq!(masses_now, masses, "particle masses changed");
    assert_eq!(masses_now.iter().sum::<f64>(), mass0, "fluid mass not conserved");
    assert!((p.fluid_mass() / mass0 - 1.0).abs() < 1e-14, "fluid mass {} vs {mass0}", p.fluid_mass());
    for k in 0..n {
        let (x, v) = (p.x[k], p.v[k]);
        assert!(
            x.is_finite() && v.is_finite() && p.rho[k].is_finite() && p.p[k].is_finite(),
            "particle {k} not finite"
        );
        assert!(x.x > 0.0 && x.x < w && x.y > 0.0, "particle {k} left the tank: {x:?}");
    }
    let wave = (g * depth).sqrt();
    assert!(max_speed < 0.01 * wave, "still water moved: max speed {max_speed} (√(gH) = {wave})");
    // Pressure in the lower half of the column against ρ0 g (H − y).
    let mut worst = 0.0f64;
    for k in 0..n {
        let y = p.x[k].y;
        if y < 0.5 * depth {
            worst = worst.max((p.p[k] - rho0 * g * (depth - y)).abs() / (rho0 * g * depth));
        }
    }
    assert!(worst < 0.03, "pressure off hydrostatic by {worst} of ρ0 g H");
    eprintln!("{steps} steps, max speed {max_speed:.3e} (√(gH) = {wave:.3}), worst pressure error {worst:.3e}");
}
