//! The axis r = 0: finite, correct values exactly on it, and the reflection of a ring that
//! crosses it.

use glam::DVec2;
use sph_axisym::kernel::NORM_3D;
use sph_axisym::strain::strain_pair;
use sph_axisym::stress::{AxiStress, stress_pair};
use sph_axisym::{
    RingKernel, RingLattice, RingPair, axis_domain, axis_domain_periodic_z, ring_particles, strain_rates,
};
use sph_core::gather::Neighbourhood;
use sph_core::{CellGrid, NoGhosts, ParticleInit, Solver, SolverConfig, TimeStepControl};

#[test]
fn pair_quantities_exactly_on_the_axis_are_finite_and_right() {
    let h = 0.2;
    for (ri, rj) in [(0.0, 0.0), (0.0, 0.13), (0.13, 0.0)] {
        let p = RingPair::new(ri, rj, 0.07, h);
        for v in [p.w, p.grad_i.x, p.grad_i.y, p.dw_drj, p.r1, p.s1, p.q2, p.sin2] {
            assert!(v.is_finite(), "({ri}, {rj}): {p:?}");
        }
        let d2 = (ri - rj) * (ri - rj) + 0.07 * 0.07;
        let w3 = NORM_3D / (h * h * h) * (-d2 / (h * h)).exp();
        assert!((p.w / w3 - 1.0).abs() < 1e-15, "on the axis Wc is the 3D Gaussian");
    }
    // A ring on the axis feels no radial force from any neighbour when σ_rz vanishes there.
    let p = RingPair::new(0.0, 0.15, 0.05, h);
    let si = AxiStress { rr: -1.0, tt: -1.0, zz: -1.0, rz: 0.0 };
    let sj = AxiStress { rr: 0.3, tt: -2.0, zz: 0.7, rz: 0.4 };
    let a = stress_pair(&p, 0.0, 0.15, 0.05, si, sj, 1.0);
    assert_eq!(a.x, 0.0);
    assert!(a.y.is_finite() && a.y != 0.0);
    // Strain rates on the axis: ε̇_θθ = ε̇_rr pair by pair (U^r/r has a removable 0/0 there).
    let s = strain_pair(&p, 0.0, 0.15, 0.05, DVec2::new(0.0, 0.2), DVec2::new(0.4, -0.1), 0.3);
    assert!((s.rr - s.tt).abs() <= 1e-15 * s.rr.abs() && s.rr.is_finite());
}

#[test]
fn uniform_radial_expansion_on_a_lattice_with_a_ring_on_the_axis() {
    // Rings at r = kΔ (k = 0 included, with a small mass standing for the axis cell), U^r = a r.
    let (dx, h, a) = (0.05, 0.06, 0.7);
    let mut init = Vec::new();
    for l in 0..24 {
        for k in 0..12 {
            let r = k as f64 * dx;
            let m = 2.0 * core::f64::consts::PI * r.max(dx / 8.0) * dx * dx;
            init.push(ParticleInit {
                x: DVec2::new(r, l as f64 * dx),
                v: DVec2::new(a * r, 0.0),
                m,
                rho: 1.0,
                h,
                u: 0.0,
            });
        }
    }
    let x: Vec<DVec2> = init.iter().map(|p| p.x).collect();
    let m: Vec<f64> = init.iter().map(|p| p.m).collect();
    let rho = vec![1.0; x.len()];
    let hs = vec![h; x.len()];
    let v: Vec<DVec2> = init.iter().map(|p| p.v).collect();
    let mut grid = CellGrid::new();
    grid.build(&x, sph_axisym::KAPPA * h, &axis_domain_periodic_z(0.0, 24.0 * dx).unwrap()).unwrap();
    let nb = Neighbourhood { grid: &grid, x: &x, m: &m, rho: &rho, h: &hs };
    let mut out = vec![Default::default(); x.len()];
    strain_rates(&nb, &v, &mut out);
    for (k, s) in out.iter().enumerate().filter(|(k, _)| x[*k].x == 0.0) {
        assert!(s.rr.is_finite() && s.tt.is_finite() && s.zz.is_finite(), "ring {k}: {s:?}");
        assert!((s.rr - s.tt).abs() <= 1e-14 * s.rr.abs(), "on the axis ε̇_rr = ε̇_θθ: {s:?}");
        assert!((s.tt / a - 1.0).abs() < 0.2, "ε̇_θθ ≈ a on the axis: {}", s.tt);
        assert!(s.zz.abs() < 1e-12 && s.omega.abs() < 1e-12);
    }
}

#[test]
fn a_ring_crossing_the_axis_is_reflected() {
    // Ballistic rings (no forces): one heads for the axis and must come back with U^r reversed.
    let lattice = RingLattice { r_max: 0.4, z_min: 0.0, z_max: 0.8, dx: 0.1, eta: 1.2, rho0: 1.0, u0: 0.0 };
    let mut init = lattice.build().unwrap();
    init[0].v = DVec2::new(-1.0, 0.25);
    let r0 = init[0].x.x;
    let particles = ring_particles(&init).unwrap();
    let config = SolverConfig {
        domain: axis_domain(),
        timestep: TimeStepControl { fixed: Some(0.01), ..Default::default() },
        resort_interval: 0,
        ..Default::default()
    };
    let eos = sph_core::eos::LinearEos::new(1.0, 1.0, 0.0).unwrap();
    let mut solver = Solver::<DVec2, RingKernel, _, _, NoGhosts>::new(particles, config, eos, (), NoGhosts).unwrap();
    for _ in 0..10 {
        solver.step(None).unwrap();
    }
    let p = solver.particles();
    let t = solver.time();
    assert!(p.x.iter().all(|x| x.x >= 0.0));
    let k = p.index_of(0).unwrap();
    // r(t) = |r0 − t| after the bounce, U^r = +1.
    assert!((p.x[k].x - (t - r0)).abs() < 1e-12, "r = {} at t = {t}", p.x[k].x);
    assert!((p.v[k].x - 1.0).abs() < 1e-15 && (p.v[k].y - 0.25).abs() < 1e-15);
}

#[test]
fn summation_density_through_the_core_solver_is_the_ring_density() {
    let lattice = RingLattice { r_max: 1.0, z_min: 0.0, z_max: 1.0, dx: 1.0 / 32.0, eta: 1.2, rho0: 2.0, u0: 0.0 };
    let particles = ring_particles(&lattice.build().unwrap()).unwrap();
    let config = SolverConfig { domain: axis_domain_periodic_z(0.0, 1.0).unwrap(), ..Default::default() };
    let eos = sph_core::eos::LinearEos::new(2.0, 1.0, 0.0).unwrap();
    let mut solver = Solver::<DVec2, RingKernel, _, _, NoGhosts>::new(particles, config, eos, (), NoGhosts).unwrap();
    solver.evaluate().unwrap();
    let p = solver.particles();
    let reach = sph_axisym::KAPPA * 1.2 / 32.0;
    for k in 0..p.n_fluid() {
        let r = p.x[k].x;
        if r > 4.0 * 1.2 / 32.0 && r < 1.0 - reach {
            assert!((p.rho[k] / 2.0 - 1.0).abs() < 2e-5, "ρ = {} at r = {r}", p.rho[k]);
        }
    }
}

#[test]
fn renormalised_strain_rates_are_exact_for_3d_linear_fields_on_and_off_the_axis() {
    // A jittered ring cloud with rings on the axis; U^r = a r, U^z = b z + c is linear in 3D.
    let (a, b, c) = (0.7, -0.4, 2.0);
    let mut rng = sph_core::lattice::SplitMix64(9);
    let mut x = Vec::new();
    for l in 0..20 {
        for k in 0..12 {
            let r = if k == 0 { 0.0 } else { (k as f64 + 0.3 * rng.symmetric()) * 0.05 };
            x.push(DVec2::new(r, (l as f64 + 0.3 * rng.symmetric()) * 0.05));
        }
    }
    let m: Vec<f64> = x.iter().map(|p| 2.0 * core::f64::consts::PI * p.x.max(0.006) * 0.0025).collect();
    let rho = vec![1.0; x.len()];
    let h = vec![0.065; x.len()];
    let v: Vec<DVec2> = x.iter().map(|p| DVec2::new(a * p.x, b * p.y + c)).collect();
    let mut grid = CellGrid::new();
    grid.build(&x, sph_axisym::KAPPA * 0.065, &axis_domain()).unwrap();
    let nb = Neighbourhood { grid: &grid, x: &x, m: &m, rho: &rho, h: &h };
    let mut out = vec![Default::default(); x.len()];
    sph_axisym::strain_rates_renormalised(&nb, &v, &mut out);
    let mut plain = vec![Default::default(); x.len()];
    strain_rates(&nb, &v, &mut plain);
    let mut plain_worst = 0.0f64;
    for (k, s) in out.iter().enumerate() {
        let e = [s.rr - a, s.tt - a, s.zz - b, s.rz, s.omega];
        assert!(e.iter().all(|d| d.abs() < 1e-12), "ring {k} at {:?}: {s:?}", x[k]);
        plain_worst = plain_worst.max((plain[k].tt - a).abs());
    }
    assert!(plain_worst > 1e-3, "the plain sums should show the ring-quadrature error");
}
