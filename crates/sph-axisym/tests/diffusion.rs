//! The ring Fourtakas δ-SPH term is the azimuthal average of the 3D term: for random rings
//! and densities, the solver's `dρ/dt` against the brute-force quadrature of
//! `δ h c0 Σ_j V_j ψ_ij·∇_i W3` over the ring of every neighbour.

use glam::{DVec2, DVec3};
use sph_axisym::quadrature::ring_average;
use sph_axisym::{KAPPA, RingFourtakasDiffusion, RingKernel, axis_domain, ring_particles};
use sph_core::eos::LinearEos;
use sph_core::lattice::SplitMix64;
use sph_core::{NoGhosts, ParticleInit, Solver, SolverConfig};

#[test]
fn ring_fourtakas_diffusion_matches_the_quadrature_of_the_3d_term() {
    let mut rng = SplitMix64(17);
    let init: Vec<ParticleInit<DVec2>> = (0..40)
        .map(|k| {
            // A few rings on the axis too.
            let r = if k % 10 == 0 { 0.0 } else { rng.next_f64() * 0.5 };
            let x = DVec2::new(r, rng.next_f64() * 0.5);
            ParticleInit { x, v: DVec2::ZERO, m: (0.5 + rng.next_f64()) * 0.01, rho: 1.0, h: 0.1, u: 0.0 }
        })
        .collect();
    let (delta, c0, rho0, gamma, g_z) = (0.1, 10.0, 1.0, 7.0, -1.0);
    let term = RingFourtakasDiffusion::new(delta, c0, rho0, gamma, g_z).unwrap();
    let config = SolverConfig::<DVec2> { domain: axis_domain(), ..Default::default() };
    let eos = LinearEos::new(1.0, c0, 0.0).unwrap();
    let mut solver =
        Solver::<DVec2, RingKernel, _, _, NoGhosts>::new(ring_particles(&init).unwrap(), config, eos, term, NoGhosts)
            .unwrap();
    // Summation density gives every ring a different density, so the brackets are non-zero.
    solver.evaluate().unwrap();
    let p = solver.particles();
    let mut worst = 0.0f64;
    for i in 0..p.n_fluid() {
        let mut want = 0.0;
        let mut size = 0.0;
        for j in 0..p.n_fluid() {
            let d = p.x[i] - p.x[j];
            let h = 0.5 * (p.h[i] + p.h[j]);
            if d.length() > KAPPA * h {
                continue;
            }
            let vj = p.m[j] / p.rho[j];
            let rho_h = rho0 * ((1.0 + gamma * g_z * (p.x[j].y - p.x[i].y) / (c0 * c0)).powf(1.0 / gamma) - 1.0);
            let bracket = (p.rho[j] - p.rho[i]) - rho_h;
            let [v] = ring_average(p.x[i].x, p.x[j].x, d.y, h, |q| {
                // ψ_ij = 2 [..] x_ji/|x_ji|², ∇_i W3 = −(2/h²) W3 x_ij, in 3D.
                let x_ji: DVec3 = -q.x_ij;
                let r2 = q.x_ij.length_squared();
                if r2 == 0.0 {
                    return [0.0];
                }
                let psi = x_ji * (2.0 * bracket / r2);
                let grad = q.x_ij * (-2.0 / (h * h) * q.w3);
                [psi.dot(grad)]
            });
            want += delta * h * c0 * vj * v;
            size += (delta * h * c0 * vj * v).abs();
        }
        let got = solver.rates()[i].drho;
        worst = worst.max((got - want).abs() / size.max(1e-300));
    }
    assert!(worst < 1e-12, "worst relative difference {worst:.3e}");
}
