//! Temporary interleaved timer (development only).
use sph_axisym::kernel::{RingKernel, RingPair, ring_gradient, ring_value};
use sph_axisym::{KAPPA, RingLattice};
use sph_core::glam::DVec2;
use sph_core::kernel::{CubicSpline, PairKernel};
use sph_core::{CellGrid, Domain};
use std::hint::black_box;
use std::time::Instant;

fn pairs(support: f64, eta: f64) -> Vec<(DVec2, DVec2, f64, f64)> {
    let lattice = RingLattice { r_max: 1.0, z_min: 0.0, z_max: 0.5, dx: 1.0 / 64.0, eta, rho0: 1.0, u0: 0.0 };
    let init = lattice.build().expect("lattice");
    let x: Vec<DVec2> = init.iter().map(|p| p.x).collect();
    let h = init[0].h;
    let mut grid = CellGrid::new();
    grid.build(&x, support * h, &Domain::OPEN).expect("grid");
    let mut out = Vec::new();
    for &k in grid.cell_order() {
        let xi = x[k as usize];
        grid.for_each_neighbour(xi, |_, x_ij, r2| out.push((xi, x_ij, r2, h)));
    }
    out
}

fn time(f: &mut dyn FnMut() -> f64, n: usize) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..30 {
        let t = Instant::now();
        black_box(f());
        best = best.min(t.elapsed().as_secs_f64());
    }
    best / n as f64 * 1e9
}

fn solver_pair_cost() {
    use sph_axisym::{RingContinuity, RingPressure};
    use sph_core::eos::Tait;
    use sph_core::terms::{Continuity, MonaghanViscosity, Pressure, SigmaTwo};
    use sph_core::{NoGhosts, Particles, Solver, SolverConfig};
    let lattice = RingLattice { r_max: 1.0, z_min: 0.0, z_max: 0.5, dx: 1.0 / 64.0, eta: 1.2, rho0: 1000.0, u0: 0.0 };
    let mut ring_init = lattice.build().unwrap();
    for p in ring_init.iter_mut() {
        p.v = DVec2::new((6.0 * p.x.y).sin(), (5.0 * p.x.x).cos()) * 0.1;
    }
    let mut cart_init = ring_init.clone();
    for p in cart_init.iter_mut() {
        p.m = 1000.0 / 4096.0;
        p.h = 1.3 / 64.0;
    }
    let eos = Tait::new(1000.0, 10.0, 7.0, 0.0).unwrap();
    let cfg = SolverConfig::<DVec2> { domain: Domain::OPEN, ..Default::default() };
    let visc = MonaghanViscosity::<false>::new(0.1, 0.0).unwrap();
    let mut cart = Solver::<DVec2, CubicSpline, _, _, NoGhosts>::new(
        Particles::from_init(&cart_init).unwrap(),
        cfg,
        eos,
        (Continuity(SigmaTwo), Pressure::<SigmaTwo, false>(SigmaTwo), visc),
        NoGhosts,
    )
    .unwrap();
    let mut ring = Solver::<DVec2, RingKernel, _, _, NoGhosts>::new(
        Particles::from_init(&ring_init).unwrap(),
        cfg,
        eos,
        (RingContinuity, RingPressure::<false>, visc),
        NoGhosts,
    )
    .unwrap();
    let mut ring_sum = Solver::<DVec2, RingKernel, _, _, NoGhosts>::new(
        Particles::from_init(&ring_init).unwrap(),
        cfg,
        eos,
        (RingPressure::<false>, visc),
        NoGhosts,
    )
    .unwrap();
    let mut cart_sum = Solver::<DVec2, CubicSpline, _, _, NoGhosts>::new(
        Particles::from_init(&cart_init).unwrap(),
        cfg,
        eos,
        (Pressure::<SigmaTwo, false>(SigmaTwo), visc),
        NoGhosts,
    )
    .unwrap();
    let count = |x: &[DVec2], rad: f64| {
        let mut g = CellGrid::new();
        g.build(x, rad, &Domain::OPEN).unwrap();
        let mut n = 0usize;
        for xi in x {
            g.for_each_neighbour(*xi, |_, _, _| n += 1);
        }
        n
    };
    let xs: Vec<DVec2> = ring_init.iter().map(|p| p.x).collect();
    let nc = count(&xs, 2.0 * 1.3 / 64.0);
    let nr = count(&xs, KAPPA * 1.2 / 64.0);
    for _ in 0..2 {
        let tc = time(
            &mut || {
                cart.evaluate().unwrap();
                0.0
            },
            nc,
        );
        let tr = time(
            &mut || {
                ring.evaluate().unwrap();
                0.0
            },
            nr,
        );
        let tcs = time(
            &mut || {
                cart_sum.evaluate().unwrap();
                0.0
            },
            nc,
        );
        let trs = time(
            &mut || {
                ring_sum.evaluate().unwrap();
                0.0
            },
            nr,
        );
        println!(
            "solver evaluate ns/pair: continuity+pressure+visc cubic {tc:.2} ring {tr:.2} ({:.2}x); summation+pressure+visc cubic {tcs:.2} ring {trs:.2} ({:.2}x)",
            tr / tc,
            trs / tcs
        );
    }
}

fn main() {
    solver_pair_cost();
    let cubic = pairs(2.0, 1.3);
    let ring = pairs(KAPPA, 1.2);
    for _ in 0..3 {
        let c = time(
            &mut || {
                let mut s = 0.0;
                for &(xi, x_ij, r2, h) in &cubic {
                    s += <CubicSpline as PairKernel<DVec2>>::pair_value(xi, x_ij, r2, h);
                    s += <CubicSpline as PairKernel<DVec2>>::pair_gradient(xi, x_ij, r2, h).x;
                }
                s
            },
            cubic.len(),
        );
        let f = time(
            &mut || {
                let mut s = 0.0;
                for &(xi, x_ij, _r2, h) in &ring {
                    let p = RingPair::new(xi.x, xi.x - x_ij.x, x_ij.y, h);
                    s += p.w + p.q2 + p.r1 + p.dw_drj + p.grad_i.x;
                }
                s
            },
            ring.len(),
        );
        let v = time(
            &mut || {
                let mut s = 0.0;
                for &(xi, x_ij, r2, h) in &ring {
                    s += ring_value(xi.x, xi.x - x_ij.x, r2, h);
                }
                s
            },
            ring.len(),
        );
        let g = time(
            &mut || {
                let mut s = 0.0;
                for &(xi, x_ij, _r2, h) in &ring {
                    s += ring_gradient(xi.x, xi.x - x_ij.x, x_ij.y, h).x;
                }
                s
            },
            ring.len(),
        );
        let vg = time(
            &mut || {
                let mut s = 0.0;
                for &(xi, x_ij, r2, h) in &ring {
                    s += RingKernel::pair_value(xi, x_ij, r2, h) + RingKernel::pair_gradient(xi, x_ij, r2, h).x;
                }
                s
            },
            ring.len(),
        );
        let e = time(
            &mut || {
                let mut s = 0.0;
                for &(_xi, _x_ij, r2, h) in &ring {
                    s += sph_axisym::fastexp::exp(-r2 / (h * h));
                }
                s
            },
            ring.len(),
        );
        let el = time(
            &mut || {
                let mut s = 0.0;
                for &(_xi, _x_ij, r2, h) in &ring {
                    s += (-r2 / (h * h)).exp();
                }
                s
            },
            ring.len(),
        );
        let b = time(
            &mut || {
                let mut s = 0.0;
                for &(xi, x_ij, _r2, h) in &ring {
                    let rj = xi.x - x_ij.x;
                    let b = sph_axisym::bessel::RingBessel::at(2.0 * xi.x * rj / (h * h));
                    s += b.i0e.mult + b.s1 + b.sin2;
                }
                s
            },
            ring.len(),
        );
        let d = time(
            &mut || {
                let mut s = 0.0;
                for &(xi, x_ij, _r2, h) in &ring {
                    let rj = xi.x - x_ij.x;
                    let t = (2.0 * xi.x * rj).sqrt();
                    let inv = 1.0 / (h * t);
                    s += inv * t + h * inv;
                }
                s
            },
            ring.len(),
        );
        println!("fastexp {e:.2} libm exp {el:.2} bessel {b:.2} sqrt+div {d:.2}");
        println!(
            "ns/pair: cubic v+g {c:.2}  ring full {f:.2} ({:.2}x)  value {v:.2}  gradient {g:.2}  v+g {vg:.2}",
            f / c
        );
    }
}
