//! Gas scene files (`[gas]`, docs page `scene-files.md` §9): the shipped Sedov blasts and
//! Noh implosion are the studies' set-ups written in Rust against sph-core and sph-axisym, a
//! gas run writes its internal energy and resumes bitwise with its smoothing lengths following
//! the density, the shipped shock tube is a 1D double tube with the viscosity switch written in
//! Rust (and resumes bitwise with its α), and what a gas cannot have is refused at its line.

mod common;

use common::{cut_and_resumed_is_whole, each_refused_at_its_line, line_of, refused, run, scene};
use sph::gas::{SmoothingRule, gas_solver, rz_gas_solver};
use sph::{examples, load_str, run::Mode, run::Outcome, run::RunOptions, run::run_scene, vtk};
use sph_axisym::setup::ring_smoothing_length;
use sph_axisym::{
    RingArtificialConductivity, RingKernel, RingLattice, RingMonaghanViscosity, RingPressure, axis_domain,
    ring_particles,
};
use sph_core::eos::IdealGas;
use sph_core::glam::DVec2;
use sph_core::kernel::{CubicSpline, Kernel, WendlandC2};
use sph_core::material::MorrisMonaghanSwitch;
use sph_core::terms::{ArtificialConductivity, MonaghanViscosity, PairTerm, Pressure, SigmaTwo, SwitchedViscosity};
use sph_core::{
    Domain, HealthLimits, Integrator, NoGhosts, ParticleInit, Particles, SmoothingLength, Solver, SolverConfig,
    TimeStepControl, lattice,
};
use std::path::{Path, PathBuf};

const GAMMA: f64 = 1.4;

/// A gas solver without walls.
type Gas<K, T> = Solver<DVec2, K, IdealGas, T, NoGhosts>;

/// A study's smoothing-length rule, `h(m, ρ, x)`.
type HRule = dyn Fn(f64, f64, DVec2) -> f64;
const P_AMBIENT: f64 = 1e-6;

/// The studies' deposit (`core/sedov`, `axisym/sedov`): E into the particles within 2h of
/// the centre, in proportion to m w(r).
fn deposit(init: &mut [ParticleInit<DVec2>], h: f64, w: impl Fn(f64) -> f64) {
    let r = |p: &ParticleInit<DVec2>| p.x.length();
    let inside: Vec<usize> = (0..init.len()).filter(|&k| r(&init[k]) < 2.0 * h).collect();
    let total: f64 = inside.iter().map(|&k| init[k].m * w(r(&init[k]))).sum();
    for &k in &inside {
        init[k].u += w(r(&init[k])) / total;
    }
}

fn config(domain: Domain) -> SolverConfig<DVec2> {
    SolverConfig::<DVec2> {
        domain,
        integrator: Integrator::PredictorCorrector,
        timestep: TimeStepControl { cfl: 0.3, ..Default::default() },
        ..Default::default()
    }
}

/// The study `axisym/sedov`'s spherical blast at `n` rings across the radius 0.5 (its
/// function `blast_rz`, written again here).
fn rz_blast_in_rust(n: usize) -> (Gas<RingKernel, impl PairTerm<DVec2>>, Box<HRule>) {
    let dx = 0.5 / n as f64;
    let (eta, h) = (1.2, 1.2 * dx);
    let u0 = P_AMBIENT / (GAMMA - 1.0);
    let lattice = RingLattice { r_max: 0.5, z_min: -0.5, z_max: 0.5, dx, eta, rho0: 1.0, u0 };
    let mut init: Vec<_> = lattice.build().unwrap().into_iter().filter(|p| p.x.length() <= 0.5).collect();
    deposit(&mut init, h, |r| (-(r * r) / (h * h)).exp());
    let terms = (
        RingPressure::<true>,
        RingMonaghanViscosity::<true>::new(1.0, 2.0).unwrap(),
        RingArtificialConductivity::new(1.0).unwrap(),
    );
    let eos = IdealGas::new(GAMMA).unwrap();
    let solver = Solver::new(ring_particles(&init).unwrap(), config(axis_domain()), eos, terms, NoGhosts).unwrap();
    let floor = 1e-3 * dx;
    let rule = move |m: f64, rho: f64, x: DVec2| ring_smoothing_length(m, rho, x.x, eta, floor).clamp(0.5 * h, 2.0 * h);
    (solver, Box::new(rule))
}

/// Steps both solvers `steps` times, each followed by its smoothing rule, and returns the
/// largest difference of positions (over `dx`), densities and energies (relative to their
/// largest), by particle id; and whether the blast's energy has moved particles.
fn compare<K1, K2, T1, T2, G1>(
    (ours, rule): (&mut Solver<DVec2, K1, IdealGas, T1, G1>, SmoothingRule),
    (rust, theirs): (&mut Gas<K2, T2>, &HRule),
    steps: usize,
    dx: f64,
) -> f64
where
    K1: sph_core::kernel::PairKernel<DVec2>,
    K2: sph_core::kernel::PairKernel<DVec2>,
    T1: PairTerm<DVec2>,
    T2: PairTerm<DVec2>,
    G1: sph_core::GhostSource<DVec2>,
{
    assert_eq!(ours.particles().n_fluid(), rust.particles().n_fluid());
    for _ in 0..steps {
        ours.step(None).unwrap();
        rule.apply(ours.particles_mut());
        rust.step(None).unwrap();
        let p = rust.particles_mut();
        for k in 0..p.n_fluid() {
            p.h[k] = theirs(p.m[k], p.rho[k], p.x[k]);
        }
    }
    assert!((ours.time() - rust.time()).abs() < 1e-12 * rust.time());
    let record = |p: &Particles<DVec2>| {
        let mut r: Vec<_> = (0..p.n_fluid()).map(|k| (p.id[k], p.x[k], p.rho[k], p.u[k], p.h[k])).collect();
        r.sort_by_key(|e| e.0);
        r
    };
    let (a, b) = (record(ours.particles()), record(rust.particles()));
    let rho_max = b.iter().map(|e| e.2).fold(0.0, f64::max);
    let u_max = b.iter().map(|e| e.3).fold(0.0, f64::max);
    let moved = b.iter().any(|e| e.4 != b[0].4);
    assert!(moved, "every h is the same: the comparison would not reach the rule");
    a.iter()
        .zip(&b)
        .map(|(x, y)| {
            ((x.1 - y.1).length() / dx)
                .max((x.2 - y.2).abs() / rho_max)
                .max((x.3 - y.3).abs() / u_max)
                .max((x.4 - y.4).abs() / dx)
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_example_rz_blast_is_the_study_set_up() {
    // The shipped spherical blast at 20 rings across the radius against the study's set-up:
    // the same rings and energies, the same state after 30 steps up to round-off.
    let text = examples::get("sedov-blast-rz").unwrap();
    let file = load_str(text, "sedov-blast-rz.toml", Path::new("."), &["scheme.dx=0.025".into()]).unwrap();
    let (mut ours, parts) = rz_gas_solver::<RingArtificialConductivity>(&file).unwrap();
    assert_eq!(parts.kernel, "ring");
    let rule = parts.smoothing.expect("the file asks for adaptive h");
    let (mut rust, theirs) = rz_blast_in_rust(20);
    let worst = compare((&mut ours, rule), (&mut rust, &*theirs), 30, 0.025);
    eprintln!("worst difference {worst:e}");
    assert!(worst < 1e-11, "the file's blast and the study's differ by {worst} (relative)");
}

#[test]
fn the_example_2d_blast_is_the_study_set_up() {
    // `core/sedov` at 20 particles per unit length (its function `blast_2d`, written again).
    let n = 20;
    let dx = 1.0 / n as f64;
    let h = 1.3 * dx;
    let lo = DVec2::splat(-0.5);
    let u0 = P_AMBIENT / (GAMMA - 1.0);
    let mut init: Vec<ParticleInit<DVec2>> = lattice::regular(lo, -lo, dx)
        .unwrap()
        .into_iter()
        .map(|x| ParticleInit { x, v: DVec2::ZERO, m: dx * dx, rho: 1.0, h, u: u0 })
        .collect();
    deposit(&mut init, h, |r| WendlandC2::value::<DVec2, f64>(r, h));
    let terms = (
        Pressure::<_, true>(SigmaTwo),
        MonaghanViscosity::<true>::new(1.0, 2.0).unwrap(),
        ArtificialConductivity::new(1.0).unwrap(),
    );
    let domain = Domain::periodic_box(lo, -lo).unwrap();
    let eos = IdealGas::new(GAMMA).unwrap();
    let mut rust = Solver::<DVec2, WendlandC2, _, _, NoGhosts>::new(
        Particles::from_init(&init).unwrap(),
        config(domain),
        eos,
        terms,
        NoGhosts,
    )
    .unwrap();
    let theirs = move |m: f64, rho: f64, _: DVec2| (1.3 * (m / rho).sqrt()).clamp(0.5 * h, 2.0 * h);
    let text = examples::get("sedov-blast-2d").unwrap();
    let file = load_str(text, "sedov-blast-2d.toml", Path::new("."), &[format!("scheme.dx={dx}")]).unwrap();
    let (mut ours, parts) =
        gas_solver::<DVec2, WendlandC2, MonaghanViscosity<true>, ArtificialConductivity>(&file).unwrap();
    assert_eq!(parts.kernel, "wendland-c2");
    let worst = compare((&mut ours, parts.smoothing.unwrap()), (&mut rust, &theirs), 30, dx);
    eprintln!("worst difference {worst:e}");
    assert!(worst < 1e-11, "the file's blast and the study's differ by {worst} (relative)");
}

#[test]
fn the_example_implosion_streams_in_radially() {
    // Noh's inflow: every ring at unit speed towards the origin, at zero pressure.
    let file = scene(examples::get("noh-implosion-rz").unwrap());
    let (solver, parts) = rz_gas_solver::<RingArtificialConductivity>(&file).unwrap();
    let rule = parts.smoothing.unwrap();
    // Capped at the initial h, never floored.
    assert_eq!((rule.min, rule.max), (0.0, 1.2 * 0.025));
    let p = solver.particles();
    assert!(p.n_fluid() > 2000);
    for k in 0..p.n_fluid() {
        let v = p.v[k];
        assert_eq!(v, -p.x[k] / p.x[k].length(), "ring {k}");
        assert_eq!(p.u[k], 0.0);
    }
}

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-gas-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The 2D blast, small and short: 20 × 20 particles to t = 0.01, a snapshot every 0.0025.
fn small_blast() -> String {
    examples::get("sedov-blast-2d")
        .unwrap()
        .replace("dx = 0.01 ", "dx = 0.05 ")
        .replace("end_time = 0.1215", "end_time = 0.01")
        .replace("interval = 0.01215", "interval = 0.0025")
}

#[test]
fn a_blast_writes_its_energy_and_resumes_bitwise() {
    let text = small_blast();
    let file = scene(&text);
    let whole = out_dir("whole");
    assert!(matches!(run(&file, Mode::Run, &whole, None), Outcome::Finished { .. }));
    let (n, arrays) = vtk::read_particles(&whole.join("particles_00004.vtu")).unwrap();
    assert_eq!(n, 400);
    let get =
        |name: &str| arrays.iter().find(|a| a.0 == name).map(|a| a.2.clone()).unwrap_or_else(|| panic!("no {name}"));
    let (u, h) = (get("energy"), get("smoothing_length"));
    // The blast's energy is spread (the hottest particle holds less than it did) and the
    // smoothing lengths have followed the rarefied centre.
    let (u_max, h_max) = (u.iter().cloned().fold(0.0, f64::max), h.iter().cloned().fold(0.0, f64::max));
    assert!(u_max.is_finite() && u_max > 10.0 * P_AMBIENT, "{u_max}");
    assert!(h_max > 1.3 * 0.05 * 1.01, "no smoothing length grew: {h_max}");
    let cut = out_dir("cut");
    cut_and_resumed_is_whole(&file, &whole, &cut, 4, 5);
}

#[test]
fn a_liquid_writes_no_energy() {
    // The `energy` array is a gas's: a liquid's snapshot is as it was.
    let text = examples::get("dam-break-2d").unwrap();
    let file =
        load_str(text, "dam-break-2d.toml", Path::new("."), &["scheme.dx=0.1".into(), "scene.end_time=0.01".into()])
            .unwrap();
    let out = out_dir("liquid");
    assert!(matches!(run(&file, Mode::Run, &out, Some(1)), Outcome::Interrupted { .. }));
    let (_, arrays) = vtk::read_particles(&out.join("particles_00000.vtu")).unwrap();
    assert!(arrays.iter().all(|a| a.0 != "energy"));
}

#[test]
fn sph_check_reports_the_gas() {
    let options = RunOptions { out: PathBuf::new(), progress: false, interrupt: Default::default(), stop_after: None };
    let Ok(Outcome::Checked(s)) = run_scene(&scene(&small_blast()), Mode::Check, options).unwrap() else {
        panic!("no summary")
    };
    assert_eq!(s.blocks, vec![400]);
    // The ambient sound speed √(γ P/ρ).
    assert!((s.c0 - (GAMMA * P_AMBIENT).sqrt()).abs() < 1e-15, "{}", s.c0);
    // The blast's sound speed sets the step: far below the ambient gas's h/c.
    assert!(s.dt > 0.0 && s.dt < 1e-2, "{}", s.dt);
}

#[test]
fn bad_gases_are_refused_at_their_line() {
    let base = small_blast();
    let cases: [(&str, &str, &str); 10] = [
        ("gamma = 1.4", "gamma = 1.0", "gamma"),
        ("rho0 = 1.0", "rho0 = -1.0", "rho0"),
        ("pressure = 1e-6", "pressure = -1.0", "pressure ="),
        ("energy = 1.0 }", "energy = 0.0 }", "blast = {"),
        ("conductivity = 1.0", "conductivity = -1.0", "conductivity"),
        ("{ min = 0.5, max = 2.0 }", "{ min = 2.0, max = 0.5 }", "adaptive_h"),
        ("{ min = 0.5, max = 2.0 }", "{ max = 8.0 }", "adaptive_h"),
        ("{ alpha = 1.0, beta = 2.0 }", "{ alpha = 1.0, nu = 1e-3 }", "viscosity"),
        ("kernel = \"wendland-c2\"", "kernel = \"quintic-spline\"", "kernel"),
        ("viscosity = {", "shifting = { a = 2.0 }\nviscosity = {", "shifting"),
    ];
    each_refused_at_its_line(&base, &cases);
    // A blast with no particle within 2h of its centre.
    let far = base.replace("blast = { centre = [0.0, 0.0]", "blast = { centre = [3.0, 3.0]");
    let (line, message) = refused(&far);
    assert_eq!(line, line_of(&far, "blast = {"), "{message}");
    // A liquid and a gas.
    let both = base.replace("[scheme]", "[liquid]\nrho0 = 1.0\nc0 = 10.0\n\n[scheme]");
    let (_, message) = refused(&both);
    assert!(message.contains("not both"), "{message}");
    // An r–z blast off the axis, a radial inflow about a point off it.
    let rz = examples::get("sedov-blast-rz").unwrap();
    let off = rz.replace("centre = [0.0, 0.0], energy", "centre = [0.1, 0.0], energy");
    assert_eq!(refused(&off).0, line_of(&off, "blast = {"));
    let noh = examples::get("noh-implosion-rz").unwrap();
    let off = noh.replace("{ radial = -1.0 }", "{ radial = -1.0, centre = [0.2, 0.0] }");
    assert_eq!(refused(&off).0, line_of(&off, "radial"));
    // What only a gas has, in a liquid's file.
    let dam = examples::get("dam-break-2d").unwrap();
    for (from, to, key) in [
        ("viscosity = {", "conductivity = 1.0\nviscosity = {", "conductivity"),
        ("viscosity = {", "adaptive_h = { max = 2.0 }\nviscosity = {", "adaptive_h"),
        ("[[block]]\n", "[[block]]\ndensity = 2.0\n", "density = 2.0"),
    ] {
        let text = dam.replacen(from, to, 1);
        assert_ne!(text, dam, "{from}");
        let (line, message) = refused(&text);
        assert_eq!(line, line_of(&text, key), "{key}: {message}");
    }
}

/// The shipped shock tube at `dx` (the right block at `8 dx`: equal masses).
fn shock_tube_text(dx: f64) -> String {
    examples::get("sod-shock-tube-1d")
        .unwrap()
        .replace("dx = 0.000375 ", &format!("dx = {dx} "))
        .replace("spacing = 0.003", &format!("spacing = {}", 8.0 * dx))
}

/// The shock tube of `sod-shock-tube-1d.toml` written in Rust against sph-core: the periodic
/// double tube over [−1.2, 1.2], equal masses, the switched viscosity over Morris & Monaghan's
/// switch, consistent smoothing lengths, leapfrog at CFL 0.5.
fn shock_tube_in_rust(
    dx: f64,
) -> Solver<f64, CubicSpline, IdealGas, impl PairTerm<f64>, NoGhosts, MorrisMonaghanSwitch> {
    let eos = IdealGas::new(GAMMA).unwrap();
    let (nl, dxr) = ((1.2 / dx).round() as usize, 8.0 * dx);
    let nr = (1.2 / dxr).round() as usize;
    let left = |k: usize| ParticleInit {
        x: -1.2 + (k as f64 + 0.5) * dx,
        v: 0.0,
        m: dx,
        rho: 1.0,
        h: 2.0 * dx,
        u: eos.energy(1.0, 1.0),
    };
    let right = |k: usize| ParticleInit {
        x: (k as f64 + 0.5) * dxr,
        v: 0.0,
        m: 0.125 * dxr,
        rho: 0.125,
        h: 2.0 * dxr,
        u: eos.energy(0.125, 0.1),
    };
    let init: Vec<_> = (0..nl).map(left).chain((0..nr).map(right)).collect();
    let switch = MorrisMonaghanSwitch::new(0.1, 1.0, 0.1).unwrap();
    let terms = (Pressure::<SigmaTwo, true>(SigmaTwo), switch.viscosity::<true>(2.0).unwrap());
    let config = SolverConfig::<f64> {
        domain: Domain::OPEN.with_periodic_axis(0, -1.2, 1.2).unwrap(),
        smoothing: SmoothingLength::Consistent { eta: 2.0, tolerance: 1e-3 },
        integrator: Integrator::Leapfrog,
        timestep: TimeStepControl { cfl: 0.5, ..Default::default() },
        resort_interval: 10,
        health: HealthLimits { density_band: None, max_speed: None },
        ..Default::default()
    };
    Solver::with_material(Particles::from_init(&init).unwrap(), config, eos, terms, NoGhosts, switch).unwrap()
}

/// Each particle's id, x, ρ, u, h and α, by id.
fn tube_record<T: PairTerm<f64>, G: sph_core::GhostSource<f64>>(
    s: &Solver<f64, CubicSpline, IdealGas, T, G, MorrisMonaghanSwitch>,
) -> Vec<(u64, f64, f64, f64, f64, f64)> {
    let p = s.particles();
    let mut r: Vec<_> =
        (0..p.n_fluid()).map(|k| (p.id[k], p.x[k], p.rho[k], p.u[k], p.h[k], s.state()[k].alpha)).collect();
    r.sort_by_key(|e| e.0);
    r
}

#[test]
fn the_example_shock_tube_is_the_double_tube_in_rust() {
    // At dx = 0.0025 (540 particles), 60 steps: the shock has formed and the switch has
    // raised α there; positions, densities, energies, smoothing lengths and α agree.
    let dx = 0.0025;
    let file = scene(&shock_tube_text(dx));
    let (mut ours, parts) = gas_solver::<f64, CubicSpline, SwitchedViscosity<true>, ()>(&file).unwrap();
    assert_eq!(parts.kernel, "cubic-spline");
    assert!(parts.smoothing.is_none(), "a consistent h is the solver's, not the run's");
    let mut rust = shock_tube_in_rust(dx);
    assert_eq!(ours.particles().n_fluid(), rust.particles().n_fluid());
    for _ in 0..60 {
        ours.step(None).unwrap();
        rust.step(None).unwrap();
    }
    assert!((ours.time() - rust.time()).abs() < 1e-12 * rust.time());
    let (a, b) = (tube_record(&ours), tube_record(&rust));
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| {
            ((x.1 - y.1).abs() / dx)
                .max((x.2 - y.2).abs())
                .max((x.3 - y.3).abs() / 2.5)
                .max((x.4 - y.4).abs() / dx)
                .max((x.5 - y.5).abs())
        })
        .fold(0.0, f64::max);
    eprintln!("worst difference {worst:e}");
    assert!(worst < 1e-11, "the file's tube and the Rust one differ by {worst}");
    let alpha_max = b.iter().map(|e| e.5).fold(0.0, f64::max);
    assert!(alpha_max > 0.3, "the switch never rose at the shock (largest α {alpha_max}): the test would not reach it");
}

#[test]
fn a_switched_tube_writes_alpha_and_resumes_bitwise() {
    // The tube at dx = 0.005 to t = 0.04, a snapshot every 0.01: α is in the snapshots, and
    // a run cut after 6 steps (of about 13) and resumed writes the same bytes (α, its rate and the
    // consistent h travel in the checkpoint).
    let text = shock_tube_text(0.005)
        .replace("end_time = 0.2", "end_time = 0.04")
        .replace("interval = 0.02", "interval = 0.01");
    let file = scene(&text);
    let whole = out_dir("tube-whole");
    assert!(matches!(run(&file, Mode::Run, &whole, None), Outcome::Finished { .. }));
    let (n, arrays) = vtk::read_particles(&whole.join("particles_00004.vtu")).unwrap();
    assert_eq!(n, 240 + 30);
    let alpha = arrays.iter().find(|a| a.0 == "alpha").map(|a| a.2.clone()).expect("no alpha array");
    let top = alpha.iter().cloned().fold(0.0, f64::max);
    assert!(top > 0.3 && top <= 1.0, "largest α {top}");
    assert!(alpha.iter().all(|&a| a >= 0.1), "α below its floor");
    let cut = out_dir("tube-cut");
    cut_and_resumed_is_whole(&file, &whole, &cut, 6, 5);
}

#[test]
fn bad_shock_tubes_are_refused_at_their_line() {
    let base = shock_tube_text(0.005);
    let cases: [(&str, &str, &str); 8] = [
        ("alpha_min = 0.1", "alpha_min = 1.5", "switch = {"),
        ("decay = 0.1", "decay = 0.0", "switch = {"),
        ("{ consistent = true }", "{ consistent = true, max = 2.0 }", "adaptive_h"),
        ("{ consistent = true }", "{ consistent = true, tolerance = 2.0 }", "adaptive_h"),
        ("{ consistent = true }", "{ max = 2.0 }", "adaptive_h"),
        ("spacing = 0.04", "spacing = -0.04", "spacing = "),
        ("box = { min = [-1.2], max = [0.0] }", "cylinder = { centre = [0.0], radius = 0.5 }", "cylinder"),
        ("[gas]\ngamma = 1.4\nrho0 = 1.0\npressure = 1.0", "[liquid]\nrho0 = 1.0\nc0 = 10.0", "dimension ="),
    ];
    each_refused_at_its_line(&base, &cases);
    // A rotating 1D wall; a wall in an r–z gas.
    let walled = base.replace("[periodic]", "[[wall]]\nbox = { min = [-1.5], max = [1.5] }\nmotion = { kind = \"rotation\", centre = [0.0], omega = 1.0 }\n\n[periodic]");
    assert_eq!(refused(&walled).0, line_of(&walled, "motion ="));
    let rz = examples::get("sedov-blast-rz").unwrap();
    let walled = format!("{rz}\n[[wall]]\ntank = {{ min = [0.0, -0.6], max = [0.6, 0.6] }}\n");
    assert_eq!(refused(&walled).0, line_of(&walled, "[[wall]]"));
    // The switch in r–z, and `alpha` output without a switch.
    let switched = rz.replacen("beta = 2.0 }", "beta = 2.0, switch = { alpha_min = 0.1 } }", 1);
    assert_ne!(switched, rz);
    assert_eq!(refused(&switched).0, line_of(&switched, "switch = {"));
    let blast = small_blast().replace("[output]\n", "[output]\nfields = [\"density\", \"alpha\"]\n");
    assert_eq!(refused(&blast).0, line_of(&blast, "fields"));
}

/// A cold gas slab on [0, 1.2] driven at unit speed into a wall at x = 0 (the set-up of the
/// study `core/noh-wall`), from a file: a 1D `box` wall, whose far end at x = 2 no particle
/// reaches.
const NOH_WALL_1D: &str = r#"
[scene]
name = "noh-wall-1d"
dimension = "1d"
end_time = 0.6

[gas]
gamma = 1.6666666666666667
rho0 = 1.0

[scheme]
dx = 0.01
h_over_dx = 2.0
kernel = "cubic-spline"
viscosity = { alpha = 1.0, beta = 2.0 }
adaptive_h = { consistent = true }
integrator = "leapfrog"
cfl = 0.5

[[block]]
box = { min = [0.0], max = [1.2] }
velocity = [-1.0]

[[wall]]
box = { min = [0.0], max = [2.0] }
"#;

#[test]
fn a_gas_driven_into_a_1d_wall_is_the_study_set_up() {
    // The file against `core/noh-wall`'s set-up written again in Rust: 120 particles, 150
    // steps (the reflected shock well formed, ghosts in every step), to round-off.
    use sph_walls::{GhostDensity, Motion, PointWall, Slip, WallBody, Walls};
    let dx = 0.01;
    let init: Vec<ParticleInit<f64>> = (0..120)
        .map(|k| ParticleInit { x: (k as f64 + 0.5) * dx, v: -1.0, m: dx, rho: 1.0, h: 2.0 * dx, u: 0.0 })
        .collect();
    let walls = Walls::new(2.0, 0.0, GhostDensity::Mirror).unwrap().with_body(
        WallBody::new("wall", Motion::fixed(), Slip::FreeSlip).with_wall(PointWall::new("wall", 0.0, 1.0).unwrap()),
    );
    let config = SolverConfig::<f64> {
        smoothing: SmoothingLength::Consistent { eta: 2.0, tolerance: 1e-3 },
        integrator: Integrator::Leapfrog,
        timestep: TimeStepControl { cfl: 0.5, ..Default::default() },
        resort_interval: 10,
        health: HealthLimits { density_band: None, max_speed: None },
        ..Default::default()
    };
    let terms = (Pressure::<SigmaTwo, true>(SigmaTwo), MonaghanViscosity::<true>::new(1.0, 2.0).unwrap());
    let eos = IdealGas::new(5.0 / 3.0).unwrap();
    let mut rust =
        Solver::<f64, CubicSpline, _, _, _>::new(Particles::from_init(&init).unwrap(), config, eos, terms, walls)
            .unwrap();
    let file = scene(NOH_WALL_1D);
    let (mut ours, parts) = gas_solver::<f64, CubicSpline, MonaghanViscosity<true>, ()>(&file).unwrap();
    assert_eq!(parts.outlines.len(), 1, "the wall body's outline");
    for _ in 0..150 {
        ours.step(None).unwrap();
        rust.step(None).unwrap();
    }
    assert!((ours.time() - rust.time()).abs() < 1e-12 * rust.time());
    let record = |p: &Particles<f64>| {
        let mut r: Vec<_> = (0..p.n_fluid()).map(|k| (p.id[k], p.x[k], p.v[k], p.rho[k], p.u[k])).collect();
        r.sort_by_key(|e| e.0);
        r
    };
    let (a, b) = (record(ours.particles()), record(rust.particles()));
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| ((x.1 - y.1).abs() / dx).max((x.2 - y.2).abs()).max((x.3 - y.3).abs()).max((x.4 - y.4).abs()))
        .fold(0.0, f64::max);
    assert!(worst < 1e-11, "the file's gas and the study's differ by {worst}");
    // The wall has stopped the gas next to it, and a plateau of shocked gas (ρ = 4 exactly;
    // the wall heating leaves a hot, thinner layer at the wall itself) has formed.
    let first = b.iter().min_by(|p, q| p.1.total_cmp(&q.1)).unwrap();
    let densest = b.iter().map(|e| e.3).fold(0.0, f64::max);
    assert!(first.2.abs() < 0.2 && densest > 3.0, "the gas at the wall: v = {}; densest ρ = {densest}", first.2);
}

#[test]
fn a_gas_at_rest_in_a_closed_box_stays_at_rest() {
    // 2D: 20 × 20 particles of a uniform gas (ρ = 1, P = 1) in a closed box wall; mirror
    // ghosts continue the lattice across every side and corner, so nothing moves.
    let text = r#"
[scene]
name = "gas-in-a-box"
dimension = "2d"
end_time = 0.05

[gas]
gamma = 1.4
rho0 = 1.0
pressure = 1.0

[scheme]
dx = 0.05
kernel = "wendland-c2"
viscosity = { alpha = 1.0, beta = 2.0 }

[[block]]
box = { min = [0.0, 0.0], max = [1.0, 1.0] }

[[wall]]
box = { min = [0.0, 0.0], max = [1.0, 1.0] }
"#;
    let file = scene(text);
    let (mut solver, parts) = gas_solver::<DVec2, WendlandC2, MonaghanViscosity<true>, ()>(&file).unwrap();
    assert_eq!(parts.outlines.len(), 1);
    for _ in 0..40 {
        solver.step(None).unwrap();
    }
    let p = solver.particles();
    assert!(p.len() > p.n_fluid(), "no ghosts were made");
    let fastest = (0..p.n_fluid()).map(|k| p.v[k].length()).fold(0.0, f64::max);
    let (lo, hi) = (0..p.n_fluid()).fold((f64::INFINITY, 0.0f64), |m, k| (m.0.min(p.rho[k]), m.1.max(p.rho[k])));
    assert!(fastest < 1e-10, "the gas moved: {fastest}");
    assert!(hi - lo < 1e-12 * hi, "the density is not uniform: {lo} to {hi}");
}
