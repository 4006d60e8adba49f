//! Every bad input gives its own error, naming the parameter (or particle field) and the
//! offending value, both in the error variant and in its `Display` text.
//!
//! Covered: non-positive or non-finite smoothing length, mass and density; non-finite
//! positions, velocities and energies; non-positive `c0`, `γ`, `ρ0` and non-finite `P0`
//! of the equations of state; an empty particle set; lattices that do not fit their box;
//! periodic boxes shorter than three kernel supports; bad solver configurations (`cfl`,
//! force and viscous coefficients, fixed `dt`, `eta`, body force, step size); bad pair-term
//! and shifting parameters; runaway domains, diverged runs and unusable time steps.

use glam::{DVec2, DVec3};
use sph_core::eos::{IdealGas, LinearEos, Tait};
use sph_core::kernel::CubicSpline;
use sph_core::lattice;
use sph_core::shifting::ParticleShifting;
use sph_core::terms::{
    AntuonoDiffusion, FourtakasDiffusion, MolteniColagrossiDiffusion, MonaghanViscosity, MorrisViscosity, Pressure,
    SigmaTwo,
};
use sph_core::{
    CellGrid, Domain, HealthLimits, NoGhosts, ParticleInit, Particles, SmoothingLength, Solver, SolverConfig, SphError,
    TimeStepControl,
};

/// Asserts that `err` displays every fragment in `parts`.
fn assert_display(err: &SphError, parts: &[&str]) {
    let text = err.to_string();
    for p in parts {
        assert!(text.contains(p), "error text {text:?} does not contain {p:?}");
    }
}

/// Checks an `InvalidParameter` error names `name` and carries `value` (NaN-aware).
fn assert_invalid_parameter(err: SphError, name: &str, value: f64) {
    match &err {
        SphError::InvalidParameter { name: n, value: v, reason } => {
            assert_eq!(*n, name, "{err}");
            assert!(v.to_bits() == value.to_bits() || (v.is_nan() && value.is_nan()), "{err}: value {v} ≠ {value}");
            assert!(!reason.is_empty());
        }
        other => panic!("expected InvalidParameter for `{name}`, got {other:?}"),
    }
    assert_display(&err, &[&format!("`{name}`"), &format!("= {value}")]);
}

/// Checks an `InvalidParticle` error names particle `id`, `field` and carries `value`.
fn assert_invalid_particle(err: SphError, id: u64, field: &str, value: f64) {
    match &err {
        SphError::InvalidParticle { id: i, field: f, value: v, .. } => {
            assert_eq!(*i, id, "{err}");
            assert_eq!(*f, field, "{err}");
            assert!(v.to_bits() == value.to_bits() || (v.is_nan() && value.is_nan()), "{err}: value {v} ≠ {value}");
        }
        other => panic!("expected InvalidParticle for `{field}`, got {other:?}"),
    }
    assert_display(&err, &[&format!("particle {id}"), &format!("`{field}`"), &format!("= {value}")]);
}

fn good2() -> ParticleInit<DVec2> {
    ParticleInit { x: DVec2::new(0.5, 0.5), v: DVec2::ZERO, m: 1.0, rho: 1000.0, h: 0.1, u: 0.0 }
}

/// Three valid particles with particle 2 modified by `f`.
fn set_with_bad_third(f: impl Fn(&mut ParticleInit<DVec2>)) -> Vec<ParticleInit<DVec2>> {
    let mut v: Vec<_> = (0..3).map(|k| ParticleInit { x: DVec2::new(0.1 * k as f64, 0.0), ..good2() }).collect();
    f(&mut v[2]);
    v
}

#[test]
fn non_positive_or_non_finite_smoothing_length() {
    for h in [0.0, -0.0, -0.25, f64::NAN, f64::INFINITY] {
        let err = Particles::from_init(&set_with_bad_third(|p| p.h = h)).unwrap_err();
        assert_invalid_particle(err, 2, "h", h);
    }
}

#[test]
fn non_positive_or_non_finite_mass() {
    for m in [0.0, -1.5, f64::NAN, f64::NEG_INFINITY] {
        let err = Particles::from_init(&set_with_bad_third(|p| p.m = m)).unwrap_err();
        assert_invalid_particle(err, 2, "m", m);
    }
}

#[test]
fn non_positive_or_non_finite_density() {
    for rho in [0.0, -1000.0, f64::NAN, f64::INFINITY] {
        let err = Particles::from_init(&set_with_bad_third(|p| p.rho = rho)).unwrap_err();
        assert_invalid_particle(err, 2, "rho", rho);
    }
}

#[test]
fn non_finite_positions_velocities_and_energies() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let err = Particles::from_init(&set_with_bad_third(|p| p.x.y = bad)).unwrap_err();
        assert_invalid_particle(err, 2, "x", bad);
        let err = Particles::from_init(&set_with_bad_third(|p| p.x.x = bad)).unwrap_err();
        assert_invalid_particle(err, 2, "x", bad);
        let err = Particles::from_init(&set_with_bad_third(|p| p.v.x = bad)).unwrap_err();
        assert_invalid_particle(err, 2, "v", bad);
        let err = Particles::from_init(&set_with_bad_third(|p| p.u = bad)).unwrap_err();
        assert_invalid_particle(err, 2, "u", bad);
    }
    // 3D and 1D too.
    let p3 = ParticleInit { x: DVec3::new(0.0, 0.0, f64::NAN), v: DVec3::ZERO, m: 1.0, rho: 1.0, h: 1.0, u: 0.0 };
    assert_invalid_particle(Particles::from_init(&[p3]).unwrap_err(), 0, "x", f64::NAN);
    let p1 = ParticleInit { x: f64::INFINITY, v: 0.0, m: 1.0, rho: 1.0, h: 1.0, u: 0.0 };
    assert_invalid_particle(Particles::from_init(&[p1]).unwrap_err(), 0, "x", f64::INFINITY);
}

#[test]
fn the_first_bad_particle_is_reported() {
    let mut v = set_with_bad_third(|p| p.h = -1.0);
    v[1].m = 0.0;
    assert_invalid_particle(Particles::from_init(&v).unwrap_err(), 1, "m", 0.0);
}

#[test]
fn empty_particle_set() {
    let err = Particles::<DVec2>::from_init(&[]).unwrap_err();
    assert_eq!(err, SphError::EmptyParticleSet);
    assert_display(&err, &["empty"]);
    // A solver over an empty set is refused too.
    let err = Solver::<DVec2, CubicSpline, _, _>::new(
        Particles::default(),
        SolverConfig::default(),
        Tait::new(1000.0, 10.0, 7.0, 0.0).unwrap(),
        (Pressure::<_, false>(SigmaTwo),),
        NoGhosts,
    )
    .err()
    .unwrap();
    assert_eq!(err, SphError::EmptyParticleSet);
}

#[test]
fn bad_equation_of_state_parameters() {
    for c0 in [0.0, -3.0, f64::NAN, f64::INFINITY] {
        assert_invalid_parameter(Tait::new(1000.0, c0, 7.0, 0.0).unwrap_err(), "c0", c0);
        assert_invalid_parameter(LinearEos::new(1000.0, c0, 0.0).unwrap_err(), "c0", c0);
    }
    for gamma in [0.0, -1.0, -7.5, f64::NAN] {
        assert_invalid_parameter(Tait::new(1000.0, 10.0, gamma, 0.0).unwrap_err(), "gamma", gamma);
    }
    for rho0 in [0.0, -1.0, f64::INFINITY] {
        assert_invalid_parameter(Tait::new(rho0, 10.0, 7.0, 0.0).unwrap_err(), "rho0", rho0);
        assert_invalid_parameter(LinearEos::new(rho0, 10.0, 0.0).unwrap_err(), "rho0", rho0);
    }
    for p0 in [f64::NAN, f64::INFINITY] {
        assert_invalid_parameter(Tait::new(1000.0, 10.0, 7.0, p0).unwrap_err(), "p0", p0);
        assert_invalid_parameter(LinearEos::new(1000.0, 10.0, p0).unwrap_err(), "p0", p0);
    }
    // An ideal gas needs γ > 1.
    for gamma in [1.0, 0.5, 0.0, -1.4, f64::NAN, f64::INFINITY] {
        assert_invalid_parameter(IdealGas::new(gamma).unwrap_err(), "gamma", gamma);
    }
    // The Tait inverse refuses a pressure beyond cavitation, and NaN.
    let e = Tait::new(1000.0, 10.0, 7.0, 0.0).unwrap();
    assert_invalid_parameter(e.density(-1e6).unwrap_err(), "p", -1e6);
    assert_invalid_parameter(e.density(f64::NAN).unwrap_err(), "p", f64::NAN);
}

#[test]
fn lattice_that_does_not_fit_the_box() {
    let err = lattice::regular(DVec2::ZERO, DVec2::new(1.0, 0.55), 0.1).unwrap_err();
    match err {
        SphError::LatticeDoesNotFit { axis, length, spacing, what } => {
            assert_eq!(axis, 1);
            assert_eq!(length, 0.55);
            assert_eq!(spacing, 0.1);
            assert!(what.contains("whole number"));
        }
        ref other => panic!("{other:?}"),
    }
    assert_display(&err, &["axis 1", "0.55", "spacing 0.1"]);
    // Spacing larger than the box.
    let err = lattice::regular(DVec3::ZERO, DVec3::new(1.0, 1.0, 0.04), 0.1).unwrap_err();
    assert!(matches!(err, SphError::LatticeDoesNotFit { axis: 2, .. }), "{err:?}");
    assert_display(&err, &["axis 2", "0.04", "0.1"]);
    // Inverted and empty boxes.
    let err = lattice::regular(1.0, 0.0, 0.1).unwrap_err();
    assert!(matches!(err, SphError::LatticeDoesNotFit { axis: 0, what: "empty or inverted box", .. }), "{err:?}");
    assert_display(&err, &["axis 0", "-1"]);
    let err = lattice::regular(DVec2::ZERO, DVec2::new(1.0, 0.0), 0.1).unwrap_err();
    assert!(matches!(err, SphError::LatticeDoesNotFit { axis: 1, .. }), "{err:?}");
    // Non-positive spacing.
    for dx in [0.0, -0.1, f64::NAN] {
        assert_invalid_parameter(lattice::regular(DVec2::ZERO, DVec2::ONE, dx).unwrap_err(), "dx", dx);
    }
    // A fitting lattice is fine.
    assert_eq!(lattice::regular(DVec2::ZERO, DVec2::new(1.0, 0.5), 0.1).unwrap().len(), 50);
}

#[test]
fn periodic_box_too_small() {
    let d = Domain::periodic_box(DVec2::ZERO, DVec2::new(1.0, 0.3)).unwrap();
    let mut g = CellGrid::<DVec2>::new();
    let err = g.build(&[DVec2::splat(0.1)], 0.2, &d).unwrap_err();
    assert_eq!(err, SphError::PeriodicBoxTooSmall { axis: 1, length: 0.3, support: 0.2 });
    assert_display(&err, &["axis 1", "length 0.3", "(0.2)"]);

    // Through the solver: h = 0.1 with the cubic spline (support 2h = 0.2) in a box of 0.5.
    let d = Domain::periodic_box(DVec2::ZERO, DVec2::splat(0.5)).unwrap();
    let pts = lattice::regular(DVec2::ZERO, DVec2::splat(0.5), 0.1).unwrap();
    let init: Vec<_> = pts.iter().map(|&x| ParticleInit { x, ..good2() }).collect();
    let mut s = Solver::<DVec2, CubicSpline, _, _>::new(
        Particles::from_init(&init).unwrap(),
        SolverConfig { domain: d, ..SolverConfig::default() },
        Tait::new(1000.0, 10.0, 7.0, 0.0).unwrap(),
        (Pressure::<_, false>(SigmaTwo),),
        NoGhosts,
    )
    .unwrap();
    let err = s.evaluate().unwrap_err();
    assert_eq!(err, SphError::PeriodicBoxTooSmall { axis: 0, length: 0.5, support: 0.2 });
    assert!(matches!(s.step(None), Err(SphError::PeriodicBoxTooSmall { axis: 0, .. })));
}

#[test]
fn bad_domain_and_search_radius() {
    for (lo, hi) in [(1.0, 1.0), (1.0, 0.0), (0.0, f64::INFINITY), (f64::NAN, 1.0)] {
        let err = Domain::OPEN.with_periodic_axis(0, lo, hi).unwrap_err();
        assert_invalid_parameter(err, "periodic box", hi - lo);
    }
    let mut g = CellGrid::<DVec2>::new();
    for r in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_invalid_parameter(g.build(&[DVec2::ZERO], r, &Domain::OPEN).unwrap_err(), "search radius", r);
    }
    // A runaway particle: an error instead of a huge allocation.
    let err = g.build(&[DVec2::ZERO, DVec2::splat(1e9)], 0.01, &Domain::OPEN).unwrap_err();
    assert!(matches!(err, SphError::DomainTooSparse { .. }), "{err:?}");
    assert_display(&err, &["cells"]);
}

type TestSolver = Solver<DVec2, CubicSpline, Tait, (Pressure<SigmaTwo, false>,)>;

fn small_particles() -> Particles<DVec2> {
    let pts = lattice::regular(DVec2::ZERO, DVec2::ONE, 0.1).unwrap();
    let init: Vec<_> = pts.iter().map(|&x| ParticleInit { x, m: 10.0, rho: 1000.0, h: 0.13, ..good2() }).collect();
    Particles::from_init(&init).unwrap()
}

fn solver_with(config: SolverConfig<DVec2>) -> Result<TestSolver, SphError> {
    Solver::new(
        small_particles(),
        config,
        Tait::new(1000.0, 10.0, 7.0, 0.0).unwrap(),
        (Pressure::<_, false>(SigmaTwo),),
        NoGhosts,
    )
}

#[test]
fn bad_solver_config() {
    let ts = TimeStepControl::default();
    for cfl in [0.0, -0.25, f64::NAN, f64::INFINITY] {
        let cfg = SolverConfig { timestep: TimeStepControl { cfl, ..ts }, ..SolverConfig::default() };
        assert_invalid_parameter(solver_with(cfg).err().unwrap(), "cfl", cfl);
    }
    for force in [0.0, -1.0] {
        let cfg = SolverConfig { timestep: TimeStepControl { force, ..ts }, ..SolverConfig::default() };
        assert_invalid_parameter(solver_with(cfg).err().unwrap(), "force coefficient", force);
    }
    for viscous in [0.0, -1.0] {
        let cfg = SolverConfig { timestep: TimeStepControl { viscous, ..ts }, ..SolverConfig::default() };
        assert_invalid_parameter(solver_with(cfg).err().unwrap(), "viscous coefficient", viscous);
    }
    for dt in [0.0, -1e-3, f64::NAN] {
        let cfg = SolverConfig { timestep: TimeStepControl { fixed: Some(dt), ..ts }, ..SolverConfig::default() };
        assert_invalid_parameter(solver_with(cfg).err().unwrap(), "fixed dt", dt);
    }
    for eta in [0.0, -1.2] {
        let cfg = SolverConfig { smoothing: SmoothingLength::Adaptive { eta }, ..SolverConfig::default() };
        assert_invalid_parameter(solver_with(cfg).err().unwrap(), "eta", eta);
    }
    let cfg = SolverConfig { body_force: Some(DVec2::new(0.0, f64::NAN)), ..SolverConfig::default() };
    assert_invalid_parameter(solver_with(cfg).err().unwrap(), "body force", f64::NAN);
    // A good configuration builds, and a bad explicit step is refused.
    let mut s = solver_with(SolverConfig::default()).unwrap();
    for dt in [0.0, -1e-4, f64::INFINITY] {
        assert_invalid_parameter(s.step(Some(dt)).unwrap_err(), "dt", dt);
    }
}

#[test]
fn bad_term_and_shifting_parameters() {
    for a in [-0.1, f64::NAN] {
        assert_invalid_parameter(MonaghanViscosity::<false>::new(a, 0.0).unwrap_err(), "alpha", a);
        assert_invalid_parameter(MonaghanViscosity::<true>::new(0.1, a).unwrap_err(), "beta", a);
        assert_invalid_parameter(MorrisViscosity::new(a).unwrap_err(), "nu", a);
        assert_invalid_parameter(MolteniColagrossiDiffusion::new(a, 10.0).unwrap_err(), "delta", a);
        assert_invalid_parameter(AntuonoDiffusion::new(a, 10.0).unwrap_err(), "delta", a);
        assert_invalid_parameter(ParticleShifting::new(a, 1.0 / 1.3).unwrap_err(), "shifting A", a);
    }
    for c0 in [0.0, -10.0] {
        assert_invalid_parameter(MolteniColagrossiDiffusion::new(0.1, c0).unwrap_err(), "c0", c0);
        assert_invalid_parameter(AntuonoDiffusion::new(0.1, c0).unwrap_err(), "c0", c0);
        assert_invalid_parameter(
            FourtakasDiffusion::new(0.1, c0, 1000.0, 7.0, DVec2::new(0.0, -9.81)).unwrap_err(),
            "c0",
            c0,
        );
    }
    assert_invalid_parameter(FourtakasDiffusion::new(0.1, 10.0, 0.0, 7.0, DVec2::ZERO).unwrap_err(), "rho0", 0.0);
    assert_invalid_parameter(FourtakasDiffusion::new(0.1, 10.0, 1000.0, -7.0, DVec2::ZERO).unwrap_err(), "gamma", -7.0);
    assert_invalid_parameter(ParticleShifting::new(2.0, 0.0).unwrap_err(), "dx/h", 0.0);
}

#[test]
fn diverged_run_names_the_particle_and_field() {
    let mut p = small_particles();
    p.v[17] = DVec2::new(5.0, 0.0);
    let id = p.id[17];
    let cfg = SolverConfig {
        health: HealthLimits { max_speed: Some(1.0), ..HealthLimits::default() },
        resort_interval: 0,
        ..SolverConfig::default()
    };
    let mut s: TestSolver =
        Solver::new(p, cfg, Tait::new(1000.0, 10.0, 7.0, 0.0).unwrap(), (Pressure::<_, false>(SigmaTwo),), NoGhosts)
            .unwrap();
    let err = s.step(Some(1e-5)).unwrap_err();
    match &err {
        SphError::Diverged { id: i, field, value, .. } => {
            assert_eq!(*i, id);
            assert_eq!(*field, "v");
            assert!(*value > 1.0);
        }
        other => panic!("{other:?}"),
    }
    assert_display(&err, &[&format!("particle {id}"), "has v ="]);
}

#[test]
fn unusable_time_step() {
    // A single still particle of an ideal gas at zero energy: no criterion is finite.
    let init = [ParticleInit { x: DVec2::ZERO, v: DVec2::ZERO, m: 1.0, rho: 1.0, h: 0.1, u: 0.0 }];
    let mut s = Solver::<DVec2, CubicSpline, _, _>::new(
        Particles::from_init(&init).unwrap(),
        SolverConfig::default(),
        IdealGas::new(1.4).unwrap(),
        (Pressure::<_, false>(SigmaTwo),),
        NoGhosts,
    )
    .unwrap();
    s.evaluate().unwrap();
    let err = s.stable_dt().unwrap_err();
    assert!(matches!(err, SphError::BadTimeStep { .. }), "{err:?}");
    assert_display(&err, &["time step"]);
}

/// The fast pass of the health check reduces its chunks four particles at a time, with the
/// last few of a chunk on their own: a fault there, or in the internal energy of a scene
/// whose EOS reads it, is caught too (4099 particles: the second chunk is three particles,
/// all past the last whole group of four).
#[test]
fn health_check_catches_faults_in_a_chunk_tail_and_in_the_energy() {
    let init: Vec<_> = (0..4099)
        .map(|k| {
            let x = DVec2::new((k % 64) as f64 * 0.01, (k / 64) as f64 * 0.01);
            ParticleInit { x, m: 0.1, rho: 1.0, h: 0.013, u: 1.0, ..good2() }
        })
        .collect();
    let fresh = || {
        let eos = IdealGas::new(1.4).unwrap();
        let p = Particles::from_init(&init).unwrap();
        let cfg = SolverConfig { resort_interval: 0, ..SolverConfig::default() };
        Solver::<DVec2, CubicSpline, _, _>::new(p, cfg, eos, (Pressure::<_, true>(SigmaTwo),), NoGhosts).unwrap()
    };
    assert!(fresh().check_health().is_ok());
    type Corrupt = fn(&mut Particles<DVec2>, usize);
    let cases: [(&str, Corrupt); 3] =
        [("u", |p, k| p.u[k] = f64::NAN), ("x", |p, k| p.x[k].x = f64::NEG_INFINITY), ("rho", |p, k| p.rho[k] = 0.0)];
    for (field, corrupt) in cases {
        for k in [4096, 4098] {
            let mut s = fresh();
            let id = s.particles().id[k];
            corrupt(s.particles_mut(), k);
            match s.check_health().unwrap_err() {
                SphError::Diverged { id: i, field: f, .. } => assert_eq!((i, f), (id, field), "particle {k}"),
                other => panic!("{other:?}"),
            }
        }
    }
}

/// Regression for the branch-free fast pass of `check_health`: every check it combines
/// still reports the offending particle and field, in any chunk of the pass (the set spans
/// several of its 4096-particle chunks), and the lowest index wins when two are at fault.
#[test]
fn every_health_check_is_caught_by_the_fast_pass() {
    let pts = lattice::regular(DVec2::ZERO, DVec2::new(1.0, 1.0), 0.01).unwrap();
    assert!(pts.len() > 2 * 4096, "{} particles: not enough for several chunks", pts.len());
    let init: Vec<_> = pts.iter().map(|&x| ParticleInit { x, m: 0.1, rho: 1000.0, h: 0.013, ..good2() }).collect();
    let cfg = SolverConfig {
        health: HealthLimits { density_band: Some((1000.0, 0.5, 2.0)), max_speed: Some(10.0) },
        resort_interval: 0,
        ..SolverConfig::default()
    };
    let fresh = || -> TestSolver {
        Solver::new(
            Particles::from_init(&init).unwrap(),
            cfg,
            Tait::new(1000.0, 10.0, 7.0, 0.0).unwrap(),
            (Pressure::<_, false>(SigmaTwo),),
            NoGhosts,
        )
        .unwrap()
    };
    assert!(fresh().check_health().is_ok());
    type Corrupt = fn(&mut Particles<DVec2>, usize);
    let cases: [(&str, Corrupt); 8] = [
        ("x", |p, k| p.x[k].y = f64::NAN),
        ("v", |p, k| p.v[k].x = f64::INFINITY),
        ("rho", |p, k| p.rho[k] = -1.0),
        ("rho", |p, k| p.rho[k] = f64::NAN),
        ("p", |p, k| p.p[k] = f64::NAN),
        ("rho", |p, k| p.rho[k] = 2500.0),
        ("rho", |p, k| p.rho[k] = 400.0),
        ("v", |p, k| p.v[k] = DVec2::new(0.0, -11.0)),
    ];
    for (field, corrupt) in cases {
        for k in [0, 4095, 4096, pts.len() - 1] {
            let mut s = fresh();
            let id = s.particles().id[k];
            corrupt(s.particles_mut(), k);
            match s.check_health().unwrap_err() {
                SphError::Diverged { id: i, field: f, .. } => {
                    assert_eq!((i, f), (id, field), "particle {k}");
                }
                other => panic!("{other:?}"),
            }
        }
    }
    // Two at fault: the lower index is reported.
    let mut s = fresh();
    let id = s.particles().id[5000];
    s.particles_mut().rho[7000] = f64::NAN;
    s.particles_mut().v[5000].x = 20.0;
    assert!(matches!(s.check_health().unwrap_err(), SphError::Diverged { id: i, field: "v", .. } if i == id));
}
