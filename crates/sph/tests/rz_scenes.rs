//! Axisymmetric (r–z) scene files (docs page `scene-files.md` §7): what they build (rings with
//! the masses of whole rings, the half-plane, the tank without an axis wall), that the
//! shipped column collapse is the same run as the set-up written in Rust against sph-axisym,
//! and the errors only an r–z scene can have, each at its line.

mod common;

use common::{line_of, refused, scene};
use sph::rz::rz_solver;
use sph::{SceneError, examples, load_str};
use sph_axisym::{
    KAPPA, RingContinuity, RingFourtakasDiffusion, RingKernel, RingLattice, RingMonaghanViscosity, RingPressure,
    RingWalls, axis_domain, cylinder_tank, ring_particles,
};
use sph_core::eos::Tait;
use sph_core::glam::DVec2;
use sph_core::{Solver, SolverConfig};
use sph_walls::{GhostDensity, Slip, WallRepulsion, Walls};
use std::path::Path;

/// A small r–z column in a tank; each error test breaks one thing in it.
const BASE: &str = r#"[scene]
name = "small-rz"
dimension = "rz"
end_time = 0.05

[liquid]
rho0 = 1.0
c0 = 14.0
gravity = [0.0, -1.0]

[scheme]
dx = 0.1
h_over_dx = 1.2
viscosity = { alpha = 0.02 }

[[block]]
box = { min = [0.0, 0.0], max = [1.0, 1.0] }
hydrostatic = true

[[wall]]
name = "tank"
tank = { min = [0.0, 0.0], max = [2.0, 2.0] }
"#;

#[test]
fn a_ball_about_the_axis_holds_the_mass_of_a_ball() {
    // A sphere block centred on the axis keeps its half at r > 0, each ring with the mass of
    // its whole ring: the total is ρ 4/3 π R³ up to the lattice's staircase of the surface.
    let text = BASE
        .replace(
            "box = { min = [0.0, 0.0], max = [1.0, 1.0] }\nhydrostatic = true",
            "sphere = { centre = [0.0, 1.0], radius = 0.5 }",
        )
        .replace("dx = 0.1", "dx = 0.02");
    let (solver, parts) = rz_solver::<RingMonaghanViscosity<false>, ()>(&scene(&text)).unwrap();
    let p = solver.particles();
    assert!(p.x[..p.n_fluid()].iter().all(|x| x.x > 0.0));
    let mass: f64 = p.m[..p.n_fluid()].iter().sum();
    let ball = 4.0 / 3.0 * std::f64::consts::PI * 0.125;
    assert!((mass / ball - 1.0).abs() < 0.02, "mass {mass} against {ball}");
    assert_eq!(parts.kernel, "ring");
}

#[test]
fn the_tank_drawn_from_the_axis_has_no_wall_on_it() {
    let (solver, parts) = rz_solver::<RingMonaghanViscosity<false>, ()>(&scene(BASE)).unwrap();
    let names: Vec<&str> = solver.ghosts().walls().bodies()[0].walls().iter().map(|w| w.name()).collect();
    assert_eq!(names, ["tank/floor", "tank/right"]);
    assert_eq!(parts.outlines[0].len(), 2);
}

/// The column collapse as `tutorial-rz.md` builds it in Rust (20 rings across at `n = 20`).
fn column_in_rust(n: usize) -> Solver<DVec2, RingKernel, Tait, impl sph_core::terms::PairTerm<DVec2>, RingWalls> {
    let (a, g) = (1.0, 1.0);
    let dx = a / n as f64;
    let eos = Tait::new(1.0, 10.0 * (2.0 * g * a).sqrt(), 7.0, 0.0).unwrap();
    let lattice = RingLattice { r_max: a, z_min: 0.0, z_max: 2.0 * a, dx, eta: 1.2, rho0: 1.0, u0: 0.0 };
    let mut rings = lattice.build().unwrap();
    for p in &mut rings {
        let rho = eos.hydrostatic_density(g, 2.0 * a - p.x.y);
        p.m *= rho / p.rho;
        p.rho = rho;
    }
    let terms = (
        RingContinuity,
        RingPressure::<false>,
        WallRepulsion::new(dx, 0.01 * eos.c0() * eos.c0()).unwrap(),
        RingMonaghanViscosity::<false>::new(0.02, 0.0).unwrap(),
        RingFourtakasDiffusion::new(0.1, eos.c0(), eos.rho0(), eos.gamma(), -g).unwrap(),
    );
    let gravity = DVec2::new(0.0, -g);
    let density = GhostDensity::Tait { rho0: eos.rho0(), c0: eos.c0(), gamma: eos.gamma() };
    let walls = Walls::new(KAPPA, gravity, density)
        .unwrap()
        .with_body(cylinder_tank(4.0 * a, 3.0 * a, Slip::FreeSlip).unwrap());
    let config = SolverConfig { domain: axis_domain(), body_force: Some(gravity), ..Default::default() };
    Solver::new(ring_particles(&rings).unwrap(), config, eos, terms, RingWalls::new(walls).unwrap()).unwrap()
}

#[test]
fn the_example_column_collapse_is_the_rust_set_up() {
    // The shipped file at 10 rings across against the same set-up written in Rust: the same
    // rings, and the same state after 60 steps up to round-off (the ring masses are
    // multiplied in another order).
    let text = examples::get("column-collapse-rz").unwrap();
    let file = load_str(text, "column-collapse-rz.toml", Path::new("."), &["scheme.dx=0.1".into()]).unwrap();
    let (mut ours, _) = rz_solver::<RingMonaghanViscosity<false>, RingFourtakasDiffusion>(&file).unwrap();
    let mut rust = column_in_rust(10);
    assert_eq!(ours.particles().n_fluid(), rust.particles().n_fluid());
    for _ in 0..60 {
        ours.step(None).unwrap();
        rust.step(None).unwrap();
    }
    assert!((ours.time() - rust.time()).abs() < 1e-12 * rust.time());
    let (p, q) = (ours.particles(), rust.particles());
    let mut by_id: Vec<(u64, DVec2, f64)> = (0..p.n_fluid()).map(|k| (p.id[k], p.x[k], p.rho[k])).collect();
    let mut theirs: Vec<(u64, DVec2, f64)> = (0..q.n_fluid()).map(|k| (q.id[k], q.x[k], q.rho[k])).collect();
    by_id.sort_by_key(|e| e.0);
    theirs.sort_by_key(|e| e.0);
    let worst = by_id.iter().zip(&theirs).map(|(a, b)| (a.1 - b.1).length().max((a.2 - b.2).abs())).fold(0.0, f64::max);
    assert!(worst < 1e-11, "positions or densities differ by {worst}");
    let moved = by_id.iter().zip(rust_initial_positions()).map(|(a, x0)| (a.1 - x0).length()).fold(0.0, f64::max);
    assert!(moved > 1e-4, "nothing moved ({moved}): the comparison would be empty");
}

/// The Rust set-up's initial ring positions, by id.
fn rust_initial_positions() -> Vec<DVec2> {
    let s = column_in_rust(10);
    let p = s.particles();
    let mut v: Vec<(u64, DVec2)> = (0..p.n_fluid()).map(|k| (p.id[k], p.x[k])).collect();
    v.sort_by_key(|e| e.0);
    v.into_iter().map(|e| e.1).collect()
}

#[test]
fn a_cartesian_kernel_in_rz_is_refused() {
    let text = BASE.replace("h_over_dx = 1.2", "h_over_dx = 1.2\nkernel = \"wendland-c2\"");
    let (line, message) = refused(&text);
    assert_eq!(line, line_of(&text, "kernel"), "{message}");
    assert!(message.contains("ring"), "{message}");
}

#[test]
fn the_ring_kernel_outside_rz_is_refused() {
    let text = BASE.replace("\"rz\"", "\"2d\"").replace("h_over_dx = 1.2", "h_over_dx = 1.2\nkernel = \"ring\"");
    let (line, message) = refused(&text);
    assert_eq!(line, line_of(&text, "kernel"), "{message}");
    assert!(message.contains("r–z"), "{message}");
}

#[test]
fn terms_without_a_ring_form_are_refused() {
    let text = BASE.replace("{ alpha = 0.02 }", "{ alpha = 0.02, nu = 1e-3 }");
    let (line, message) = refused(&text);
    assert_eq!(line, line_of(&text, "nu = "), "{message}");
    let text = BASE.replace("viscosity = {", "density_diffusion = { model = \"molteni\" }\nviscosity = {");
    let (line, message) = refused(&text);
    assert_eq!(line, line_of(&text, "molteni"), "{message}");
}

#[test]
fn particle_shifting_in_rz_is_refused() {
    let text = BASE.replace("viscosity = {", "shifting = { a = 2.0 }\nviscosity = {");
    let (line, message) = refused(&text);
    assert_eq!(line, line_of(&text, "shifting"), "{message}");
}

#[test]
fn radial_gravity_and_a_periodic_r_are_refused() {
    let text = BASE.replace("gravity = [0.0, -1.0]", "gravity = [-1.0, 0.0]");
    let (line, message) = refused(&text);
    assert_eq!(line, line_of(&text, "gravity"), "{message}");
    assert!(message.contains("along z"), "{message}");
    let text = format!("{BASE}\n[periodic]\naxes = [0]\nmin = [0.0, 0.0]\nmax = [2.0, 2.0]\n");
    let (line, message) = refused(&text);
    assert_eq!(line, line_of(&text, "axes"), "{message}");
}

#[test]
fn geometry_behind_the_axis_is_refused() {
    // A block reaching r < 0.
    let text = BASE.replace("min = [0.0, 0.0], max = [1.0, 1.0]", "min = [-0.5, 0.0], max = [1.0, 1.0]");
    let (line, message) = refused(&text);
    assert_eq!(line, line_of(&text, "box = "), "{message}");
    assert!(message.contains("r ≥ 0"), "{message}");
    // A cylinder block (a 2D annulus has no meaning in the meridional plane).
    let text = BASE.replace(
        "box = { min = [0.0, 0.0], max = [1.0, 1.0] }\nhydrostatic = true",
        "cylinder = { centre = [0.5, 0.5], radius = 0.3 }",
    );
    let (line, message) = refused(&text);
    assert_eq!(line, line_of(&text, "cylinder = "), "{message}");
    // A circle wall that crosses the axis off its centre.
    let text = format!("{BASE}\n[[wall]]\ncircle = {{ centre = [0.2, 1.5], radius = 0.3 }}\n");
    let (line, message) = refused(&text);
    assert_eq!(line, line_of(&text, "circle = "), "{message}");
    assert!(message.contains("crosses the axis"), "{message}");
}

#[test]
fn a_listed_ring_on_the_axis_is_refused() {
    let dir = std::env::temp_dir().join(format!("sph-rz-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("rings.csv"), "r,z\n0.5,0.5\n0.0,0.7\n").unwrap();
    let text = BASE
        .replace("box = { min = [0.0, 0.0], max = [1.0, 1.0] }\nhydrostatic = true", "csv = { file = \"rings.csv\" }");
    let built = load_str(&text, "scene.toml", &dir, &[]).and_then(|s| rz_solver::<(), ()>(&s).map(|_| ()));
    let _ = std::fs::remove_dir_all(&dir);
    match built {
        Err(SceneError::Invalid { line, message, .. }) => {
            assert_eq!(line, line_of(&text, "csv = "), "{message}");
            assert!(message.contains("r = 0"), "{message}");
        }
        other => panic!("{other:?}"),
    }
}
