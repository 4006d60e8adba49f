//! Solid scene files (`[solid]`, docs page `scene-files.md` §8): the shipped Taylor bar is
//! the study's set-up written in Rust against sph-core and sph-axisym, a 2D elastic solid
//! with the artificial stress runs, writes its stress and resumes bitwise, and what a solid
//! cannot have is refused at its line.

mod common;

use common::{cut_and_resumed_is_whole, each_refused_at_its_line, line_of, refused, run, scene};
use sph::solid::{SceneFlow, rz_solid_solver, solid_solver};
use sph::{examples, load_str, run::Mode, run::Outcome, run::RunOptions, run::run_scene, vtk};
use sph_axisym::{
    KAPPA, RingContinuity, RingKernel, RingLattice, RingMonaghanViscosity, RingStressDivergence, RingWalls,
    axis_domain, ring_particles,
};
use sph_core::eos::{ElasticModuli, LinearEos, SolidEos};
use sph_core::glam::{DVec2, DVec3};
use sph_core::kernel::{CubicSpline, WendlandC2};
use sph_core::material::{ElasticPlastic, LinearHardening, SolidState, State};
use sph_core::terms::{ArtificialStress, Continuity, MonaghanViscosity, SigmaTwo, StressDivergence};
use sph_core::{ParticleInit, Particles, Solver, SolverConfig, lattice};
use sph_walls::{GhostDensity, Motion, Rectangle, Segment, Slip, WallBody, Walls};
use std::path::{Path, PathBuf};

/// A small 2D elastic block on a floor, struck downwards; each error test breaks one thing.
const BASE: &str = r#"[scene]
name = "small-solid"
dimension = "2d"
end_time = 1e-3

[solid]
rho0 = 1000.0
young = 1e7
poisson = 0.4
artificial_stress = { epsilon = 0.3 }

[scheme]
dx = 0.01
h_over_dx = 1.3
kernel = "cubic-spline"
viscosity = { alpha = 1.0, beta = 2.0 }

[[block]]
box = { min = [0.0, 0.0], max = [0.1, 0.05] }
velocity = [0.0, -5.0]

[[wall]]
name = "floor"
segment = { a = [-0.1, 0.0], b = [0.2, 0.0], normal = [0.0, 1.0] }

[output]
interval = 2.5e-4
"#;

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-solid-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Kamoulakos's copper bar as the study `axisym/taylor-bar` sets it: length, radius, speed,
/// density, and its equation of state and material (linear hardening from the tangent
/// modulus 100 MPa, H = E E_t/(E − E_t)).
const BAR: (f64, f64, f64, f64) = (32.4e-3, 3.2e-3, 227.0, 8930.0);

fn copper() -> (SolidEos<LinearEos>, ElasticPlastic<LinearHardening>) {
    let (young, poisson, yield_stress, tangent) = (117e9, 0.35, 400e6, 100e6);
    let moduli = ElasticModuli::from_young_poisson(young, poisson).unwrap();
    let eos = SolidEos::<LinearEos>::linear(BAR.3, moduli).unwrap();
    let flow = LinearHardening::new(yield_stress, young * tangent / (young - tangent)).unwrap();
    (eos, ElasticPlastic::new(moduli.shear, flow).unwrap())
}

/// The study `axisym/taylor-bar`'s set-up at `n` rings across the bar (its function
/// `run_rz`, written again here against the libraries).
fn taylor_bar_in_rust(
    n: usize,
) -> Solver<
    DVec2,
    RingKernel,
    SolidEos<LinearEos>,
    impl sph_core::terms::PairTerm<DVec2>,
    RingWalls,
    ElasticPlastic<LinearHardening>,
> {
    let (length, radius, speed, rho0) = BAR;
    let dx = radius / n as f64;
    let nz = (length / dx).round();
    let lattice = RingLattice { r_max: radius, z_min: 0.0, z_max: nz * dx, dx, eta: 1.2, rho0, u0: 0.0 };
    let mut init = lattice.build().unwrap();
    for p in &mut init {
        p.v = DVec2::new(0.0, -speed);
    }
    let (eos, material) = copper();
    let terms = (RingContinuity, RingStressDivergence::<false>, RingMonaghanViscosity::<false>::new(1.0, 2.0).unwrap());
    let floor = Segment::new("wall", DVec2::ZERO, DVec2::new(6.0 * radius, 0.0), DVec2::Y).unwrap();
    let walls = Walls::new(KAPPA, DVec2::ZERO, GhostDensity::Mirror)
        .unwrap()
        .with_body(WallBody::new("wall", Motion::fixed(), Slip::FreeSlip).with_wall(floor));
    let config = SolverConfig::<DVec2> { domain: axis_domain(), ..Default::default() };
    Solver::with_material(ring_particles(&init).unwrap(), config, eos, terms, RingWalls::new(walls).unwrap(), material)
        .unwrap()
}

#[test]
fn the_example_taylor_bar_is_the_study_set_up() {
    // The shipped file at 4 rings across (its box made a whole number of spacings long, as
    // the study rounds it) against the study's set-up: the same rings, and the same state
    // after 40 steps of impact up to round-off, the stress and plastic strain included.
    let text = examples::get("taylor-bar-rz").unwrap().replace("32.4e-3] }", "32.0e-3] }");
    let file = load_str(&text, "taylor-bar-rz.toml", Path::new("."), &["scheme.dx=8e-4".into()]).unwrap();
    let (mut ours, parts) = rz_solid_solver(&file).unwrap();
    assert_eq!(parts.kernel, "ring");
    let mut rust = taylor_bar_in_rust(4);
    assert_eq!(ours.particles().n_fluid(), rust.particles().n_fluid());
    for _ in 0..40 {
        ours.step(None).unwrap();
        rust.step(None).unwrap();
    }
    assert!((ours.time() - rust.time()).abs() < 1e-12 * rust.time());
    let (p, q) = (ours.particles(), rust.particles());
    let record = |k: usize, x: DVec2, v: DVec2, rho: f64, s: &SolidState<DVec2>| {
        let c: Vec<f64> = (0..3).map(|i| s.component(i)).collect();
        (k, x, v, rho, c, s.plastic_strain)
    };
    let mut a: Vec<_> =
        (0..p.n_fluid()).map(|k| record(p.id[k] as usize, p.x[k], p.v[k], p.rho[k], &ours.state()[k])).collect();
    let mut b: Vec<_> =
        (0..q.n_fluid()).map(|k| record(q.id[k] as usize, q.x[k], q.v[k], q.rho[k], &rust.state()[k])).collect();
    a.sort_by_key(|e| e.0);
    b.sort_by_key(|e| e.0);
    let scale_s = 400e6;
    let mut worst = 0.0f64;
    for (x, y) in a.iter().zip(&b) {
        worst = worst
            .max((x.1 - y.1).length() / 3.2e-3)
            .max((x.2 - y.2).length() / 227.0)
            .max((x.3 - y.3).abs() / 8930.0)
            .max(x.4.iter().zip(&y.4).map(|(s, t)| (s - t).abs() / scale_s).fold(0.0, f64::max))
            .max((x.5 - y.5).abs());
    }
    assert!(worst < 1e-11, "the file's bar and the study's differ by {worst} (relative)");
    let yielded = b.iter().filter(|e| e.5 > 0.0).count();
    assert!(yielded > 0, "no ring yielded in 40 steps: the comparison would not reach the plasticity");
}

#[test]
fn the_file_says_the_flow_stress() {
    let elastic = scene(BASE);
    assert_eq!(sph::solid::flow(elastic.file.solid.as_ref().unwrap()).unwrap(), SceneFlow::Elastic);
    let text = BASE.replace("poisson = 0.4", "poisson = 0.4\nyield_stress = 1e5\ntangent_modulus = 1e6");
    let SceneFlow::Linear(f) = sph::solid::flow(scene(&text).file.solid.as_ref().unwrap()).unwrap() else {
        panic!("not linear hardening")
    };
    // H = E E_t/(E − E_t) = 1e7 · 1e6 / 9e6.
    use sph_core::material::FlowStress;
    assert!((f.hardening_modulus(0.0) - 1e13 / 9e6).abs() < 1e-6);
    assert_eq!(f.flow_stress(0.0), 1e5);
}

#[test]
fn a_struck_elastic_block_writes_its_stress_and_resumes_bitwise() {
    let file = scene(BASE);
    // The artificial stress makes it its own solver type, with the file's kernel.
    let (solver, _) = solid_solver::<DVec2, CubicSpline, ArtificialStress<CubicSpline>>(&file).unwrap();
    assert_eq!(solver.particles().n_fluid(), 50);
    let whole = out_dir("whole");
    assert!(matches!(run(&file, Mode::Run, &whole, None), Outcome::Finished { .. }));
    let (n, arrays) = vtk::read_particles(&whole.join("particles_00004.vtu")).unwrap();
    assert_eq!(n, 50);
    let get =
        |name: &str| arrays.iter().find(|a| a.0 == name).map(|a| a.2.clone()).unwrap_or_else(|| panic!("no {name}"));
    for name in ["s_xx", "s_xy", "s_yy", "plastic_strain", "von_mises"] {
        assert!(get(name).iter().all(|v| v.is_finite()), "{name}");
    }
    // The impact has stressed the block.
    assert!(get("von_mises").iter().cloned().fold(0.0, f64::max) > 1e3, "no stress");
    let cut = out_dir("cut");
    cut_and_resumed_is_whole(&file, &whole, &cut, 12, 5);
}

/// The 3D run of the study `axisym/taylor-bar` (its function `run_3d`, written again here):
/// a quarter bar, `n` particles across its radius, Wendland C2 at h = 1.5 dx.
fn quarter_bar_in_rust(
    n: usize,
) -> Solver<
    DVec3,
    WendlandC2,
    SolidEos<LinearEos>,
    impl sph_core::terms::PairTerm<DVec3>,
    Walls<DVec3>,
    ElasticPlastic<LinearHardening>,
> {
    let (length, radius, speed, rho0) = BAR;
    let dx = radius / n as f64;
    let nz = (length / dx).round();
    let hi = DVec3::new(radius, radius, nz * dx);
    let init: Vec<ParticleInit<DVec3>> = lattice::regular(DVec3::ZERO, hi, dx)
        .unwrap()
        .into_iter()
        .filter(|x| x.x.hypot(x.y) <= radius)
        .map(|x| ParticleInit {
            x,
            v: DVec3::new(0.0, 0.0, -speed),
            m: rho0 * dx * dx * dx,
            rho: rho0,
            h: 1.5 * dx,
            u: 0.0,
        })
        .collect();
    let (eos, material) = copper();
    let terms = (Continuity(SigmaTwo), StressDivergence, MonaghanViscosity::<false>::new(1.0, 2.0).unwrap());
    let (wide, tall) = (6.0 * radius, 2.0 * length);
    let plane =
        |name: &str, u: DVec3, v: DVec3, normal: DVec3| Rectangle::new(name, DVec3::ZERO, u, v, normal).unwrap();
    let body = WallBody::new("bar walls", Motion::fixed(), Slip::FreeSlip)
        .with_wall(plane("wall", DVec3::X * wide, DVec3::Y * wide, DVec3::Z))
        .with_wall(plane("symmetry x = 0", DVec3::Y * wide, DVec3::Z * tall, DVec3::X))
        .with_wall(plane("symmetry y = 0", DVec3::X * wide, DVec3::Z * tall, DVec3::Y));
    let cutoff = <WendlandC2 as sph_core::kernel::PairKernel<DVec3>>::CUTOFF;
    let walls = Walls::new(cutoff, DVec3::ZERO, GhostDensity::Mirror).unwrap().with_body(body);
    Solver::with_material(Particles::from_init(&init).unwrap(), SolverConfig::default(), eos, terms, walls, material)
        .unwrap()
}

#[test]
fn the_example_3d_bar_is_the_study_set_up() {
    // The shipped quarter bar at 3 particles across (dx = R0/3; 30 spacings long, as the study
    // rounds L0/dx = 30.375), its tank's floor and two sides the study's wall and symmetry
    // planes: the same state after 30 steps up to round-off (the ghosts come in another order).
    let dx = 3.2e-3 / 3.0;
    let top = format!("{:e}", 30.0 * dx);
    let text = examples::get("taylor-bar-3d").unwrap().replace("3.2533333333333333e-2", &top);
    let file = load_str(&text, "taylor-bar-3d.toml", Path::new("."), &[format!("scheme.dx={dx:e}")]).unwrap();
    let (mut ours, _) = solid_solver::<DVec3, WendlandC2, ()>(&file).unwrap();
    let mut rust = quarter_bar_in_rust(3);
    assert_eq!(ours.particles().n_fluid(), rust.particles().n_fluid());
    for _ in 0..30 {
        ours.step(None).unwrap();
        rust.step(None).unwrap();
    }
    let (p, q) = (ours.particles(), rust.particles());
    let mut a: Vec<_> = (0..p.n_fluid()).map(|k| (p.id[k], p.x[k], ours.state()[k].plastic_strain)).collect();
    let mut b: Vec<_> = (0..q.n_fluid()).map(|k| (q.id[k], q.x[k], rust.state()[k].plastic_strain)).collect();
    a.sort_by_key(|e| e.0);
    b.sort_by_key(|e| e.0);
    let worst = a.iter().zip(&b).map(|(x, y)| ((x.1 - y.1).length() / dx).max((x.2 - y.2).abs())).fold(0.0, f64::max);
    assert!(worst < 1e-10, "the file's quarter bar and the study's differ by {worst}");
    assert!(b.iter().any(|e| e.2 > 0.0), "nothing yielded: the comparison would not reach the plasticity");
}

#[test]
fn a_3d_elastic_block_builds() {
    let text = BASE
        .replace("\"2d\"", "\"3d\"")
        .replace("max = [0.1, 0.05] }", "max = [0.05, 0.05, 0.05] }")
        .replace("min = [0.0, 0.0]", "min = [0.0, 0.0, 0.0]")
        .replace("velocity = [0.0, -5.0]", "velocity = [0.0, 0.0, -5.0]")
        .replace(
            "segment = { a = [-0.1, 0.0], b = [0.2, 0.0], normal = [0.0, 1.0] }",
            "tank = { min = [-0.1, -0.1, 0.0], max = [0.2, 0.2, 0.2] }",
        )
        .replace("artificial_stress = { epsilon = 0.3 }\n", "")
        .replace("kernel = \"cubic-spline\"", "kernel = \"wendland-c2\"");
    let (solver, parts) = solid_solver::<DVec3, WendlandC2, ()>(&scene(&text)).unwrap();
    assert_eq!(solver.particles().n_fluid(), 125);
    assert_eq!(parts.kernel, "wendland-c2");
}

#[test]
fn bad_solids_are_refused_at_their_line() {
    let cases: [(&str, &str, &str); 10] = [
        ("young = 1e7", "young = -1e7", "young"),
        ("poisson = 0.4", "poisson = 0.5", "poisson"),
        ("poisson = 0.4", "poisson = 0.4\nhardening_modulus = 1e6", "hardening_modulus"),
        ("poisson = 0.4", "poisson = 0.4\nyield_stress = 1e5\ntangent_modulus = 2e7", "tangent_modulus"),
        (
            "poisson = 0.4",
            "poisson = 0.4\nyield_stress = 1e5\njohnson_cook = { a = 1e5, b = 1e5, n = 0.3 }",
            "johnson_cook",
        ),
        ("{ epsilon = 0.3 }", "{ epsilon = -0.3 }", "artificial_stress"),
        ("{ alpha = 1.0, beta = 2.0 }", "{ nu = 1e-3 }", "viscosity"),
        ("viscosity = {", "density_diffusion = { model = \"fourtakas\" }\nviscosity = {", "density_diffusion"),
        ("velocity = [0.0, -5.0]", "velocity = [0.0, -5.0]\nhydrostatic = true", "hydrostatic"),
        ("kernel = \"cubic-spline\"", "kernel = \"quintic-spline\"", "kernel"),
    ];
    each_refused_at_its_line(BASE, &cases);
    // A wall-force probe reads a liquid's pressure.
    let text = format!("{BASE}\n[[output.probe]]\nkind = \"wall-force\"\nname = \"load\"\nwall = \"floor\"\n");
    let (line, message) = refused(&text);
    assert_eq!(line, line_of(&text, "[[output.probe]]"), "{message}");
    // A liquid and a solid, or neither.
    let both = BASE.replace("[scheme]", "[liquid]\nrho0 = 1.0\nc0 = 10.0\n\n[scheme]");
    let (line, message) = refused(&both);
    assert!(message.contains("not both"), "{line}: {message}");
    let neither = BASE.replace("[solid]", "[unused]");
    assert!(load_str(&neither, "scene.toml", Path::new("."), &[]).is_err());
    // The artificial stress has no ring form.
    let rz = examples::get("taylor-bar-rz")
        .unwrap()
        .replace("poisson = 0.35", "poisson = 0.35\nartificial_stress = { epsilon = 0.3 }");
    let (line, message) = refused(&rz);
    assert_eq!(line, line_of(&rz, "artificial_stress"), "{message}");
}

#[test]
fn sph_check_reports_the_longitudinal_wave_speed() {
    // (That a solid is not distributed yet is sph-mpi's refusal, tested in its `ranks`.)
    let options = RunOptions { out: PathBuf::new(), progress: false, interrupt: Default::default(), stop_after: None };
    let Ok(Outcome::Checked(s)) = run_scene(&scene(BASE), Mode::Check, options).unwrap() else { panic!("no summary") };
    // The longitudinal wave speed √((K + 4G/3)/ρ0) is the reference sound speed.
    let m = ElasticModuli::from_young_poisson(1e7, 0.4).unwrap();
    assert!((s.c0 - m.longitudinal_speed(1000.0)).abs() < 1e-9 * s.c0, "{}", s.c0);
    assert_eq!(s.blocks, vec![50]);
}

#[test]
fn the_example_rubber_rings_are_the_study_scheme() {
    // The shipped rings at 4 particles across a ring's thickness: the file's solver and one
    // built in Rust from the same particles with the study `solids/rubber-rings`' scheme
    // (continuity, stress divergence, Monaghan α = β = 1, the artificial stress ε = 0.3,
    // n = 4, an elastic solid, no walls) take the same 30 steps, to the bit.
    let file = load_str(
        examples::get("rubber-rings-2d").unwrap(),
        "rubber-rings-2d.toml",
        Path::new("."),
        &["scheme.dx=0.25".into()],
    )
    .unwrap();
    let (mut ours, parts) = solid_solver::<DVec2, CubicSpline, ArtificialStress<CubicSpline>>(&file).unwrap();
    assert_eq!(parts.counts.len(), 2);
    let moduli = ElasticModuli::from_young_poisson(1.0, 0.4).unwrap();
    let terms = (
        Continuity(SigmaTwo),
        StressDivergence,
        MonaghanViscosity::<false>::new(1.0, 1.0).unwrap(),
        ArtificialStress::<CubicSpline>::new(0.3, 4, 1.0 / 1.3, 2).unwrap(),
    );
    let material = sph_core::material::Elastic::new(moduli.shear, sph_core::material::NoYield).unwrap();
    let eos = SolidEos::linear(1.0, moduli).unwrap();
    let mut rust = Solver::<DVec2, CubicSpline, _, _, _, _>::with_material(
        ours.particles().clone(),
        SolverConfig::default(),
        eos,
        terms,
        sph_core::NoGhosts,
        material,
    )
    .unwrap();
    for _ in 0..30 {
        ours.step(None).unwrap();
        rust.step(None).unwrap();
    }
    let (p, q) = (ours.particles(), rust.particles());
    assert_eq!(p.x[..p.n_fluid()], q.x[..q.n_fluid()]);
    assert_eq!(p.v[..p.n_fluid()], q.v[..q.n_fluid()]);
    assert_eq!(ours.state(), rust.state());
    assert!(ours.state().iter().any(|s| s.equivalent_stress() > 0.0), "no stress yet: an empty comparison");
}

#[test]
fn the_clamped_root_of_the_example_cantilever_holds() {
    // At 4 particles across the plate the root is two columns (8 particles): clamped, they
    // stay where they were with zero velocity while the plate sags under gravity.
    let file = load_str(
        examples::get("cantilever-2d").unwrap(),
        "cantilever-2d.toml",
        Path::new("."),
        &["scheme.dx=0.005".into()],
    )
    .unwrap();
    let (mut s, parts) = solid_solver::<DVec2, WendlandC2, ()>(&file).unwrap();
    assert_eq!(parts.counts, vec![8, 160]);
    assert_eq!(s.particles().n_clamped(), 8);
    let root: Vec<DVec2> = s.particles().x[..8].to_vec();
    for _ in 0..200 {
        s.step(None).unwrap();
    }
    let p = s.particles();
    let mut held = 0;
    for k in 0..p.n_fluid() {
        if p.id[k] < 8 {
            held += 1;
            assert_eq!(p.x[k], root[p.id[k] as usize], "a clamped particle moved");
            assert_eq!(p.v[k], DVec2::ZERO);
        }
    }
    assert_eq!(held, 8);
    let tip = (0..p.n_fluid()).filter(|&k| p.id[k] >= 8).map(|k| p.v[k].y).fold(0.0, f64::min);
    assert!(tip < -1e-3, "the plate does not fall ({tip})");
    // Clamping is for solids: a liquid's block may not be clamped.
    let liquid = BASE
        .replace(
            "[solid]\nrho0 = 1000.0\nyoung = 1e7\npoisson = 0.4\nartificial_stress = { epsilon = 0.3 }",
            "[liquid]\nrho0 = 1000.0\nc0 = 50.0",
        )
        .replace("velocity = [0.0, -5.0]", "clamped = true");
    let (line, message) = refused(
        &liquid
            .replace("viscosity = { alpha = 1.0, beta = 2.0 }", "viscosity = { alpha = 0.1 }")
            .replace("kernel = \"cubic-spline\"\n", ""),
    );
    assert!(message.contains("clamp"), "{line}: {message}");
}
