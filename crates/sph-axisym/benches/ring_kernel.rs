//! Pair cost of the ring kernel (with its Bessel ratios) against the 2D Cartesian cubic
//! spline (docs page `axisymmetric.md`, §2; the bar is a ratio ≤ 2):
//!
//! * `pair/…` — the kernel alone, over the neighbour pairs of the same lattice in cell order;
//! * `rhs/…` — one solver right-hand side (cell list, EOS, pair pass with continuity,
//!   pressure and Monaghan viscosity), throughput in interacting pairs per second.

use criterion::{Criterion, Throughput, black_box, criterion_main};
use sph_axisym::kernel::{RingKernel, RingPair, ring_gradient, ring_value};
use sph_axisym::{KAPPA, RingContinuity, RingLattice, RingPressure};
use sph_core::eos::Tait;
use sph_core::glam::DVec2;
use sph_core::kernel::{CubicSpline, PairKernel};
use sph_core::terms::{Continuity, MonaghanViscosity, Pressure, SigmaTwo};
use sph_core::{CellGrid, Domain, NoGhosts, Particles, Solver, SolverConfig};

/// `(x_i, x_ij, r², h)` of every pair within `support · h` on a ring lattice
/// `0 < r < 1`, `0 < z < 0.5`, Δ = 1/64, in cell order.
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

fn bench(c: &mut Criterion) {
    let cubic = pairs(2.0, 1.3);
    let ring = pairs(KAPPA, 1.2);
    let mut g = c.benchmark_group("pair");
    g.bench_function("cubic_spline_2d_value_and_gradient", |b| {
        b.iter(|| {
            let mut s = 0.0;
            let mut v = DVec2::ZERO;
            for &(xi, x_ij, r2, h) in &cubic {
                s += <CubicSpline as PairKernel<DVec2>>::pair_value(xi, x_ij, r2, h);
                v += <CubicSpline as PairKernel<DVec2>>::pair_gradient(xi, x_ij, r2, h);
            }
            black_box((s, v))
        })
    });
    g.bench_function("ring_value_and_gradient", |b| {
        b.iter(|| {
            let mut s = 0.0;
            let mut v = DVec2::ZERO;
            for &(xi, x_ij, r2, h) in &ring {
                s += RingKernel::pair_value(xi, x_ij, r2, h);
                v += RingKernel::pair_gradient(xi, x_ij, r2, h);
            }
            black_box((s, v))
        })
    });
    g.bench_function("ring_pair_full", |b| {
        b.iter(|| {
            let mut s = 0.0;
            let mut v = DVec2::ZERO;
            for &(xi, x_ij, _r2, h) in &ring {
                let p = RingPair::new(xi.x, xi.x - x_ij.x, x_ij.y, h);
                s += p.w + p.q2 + p.r1 + p.dw_drj;
                v += p.grad_i;
            }
            black_box((s, v))
        })
    });
    g.bench_function("ring_value_only", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for &(xi, x_ij, r2, h) in &ring {
                s += ring_value(xi.x, xi.x - x_ij.x, r2, h);
            }
            black_box(s)
        })
    });
    g.bench_function("ring_gradient_only", |b| {
        b.iter(|| {
            let mut v = DVec2::ZERO;
            for &(xi, x_ij, _r2, h) in &ring {
                v += ring_gradient(xi.x, xi.x - x_ij.x, x_ij.y, h);
            }
            black_box(v)
        })
    });
    g.finish();
    println!("pairs: cubic spline {}, ring kernel {}", cubic.len(), ring.len());
}

fn rhs(c: &mut Criterion) {
    let lattice = RingLattice { r_max: 1.0, z_min: 0.0, z_max: 0.5, dx: 1.0 / 64.0, eta: 1.2, rho0: 1000.0, u0: 0.0 };
    let mut rings = lattice.build().expect("lattice");
    for p in &mut rings {
        p.v = DVec2::new((6.0 * p.x.y).sin(), (5.0 * p.x.x).cos()) * 0.1;
    }
    // The same points as a Cartesian 2D set (area masses, cubic spline h = 1.3Δ).
    let mut planar = rings.clone();
    for p in &mut planar {
        p.m = 1000.0 / 4096.0;
        p.h = 1.3 / 64.0;
    }
    let eos = Tait::new(1000.0, 10.0, 7.0, 0.0).expect("eos");
    let visc = MonaghanViscosity::<false>::new(0.1, 0.0).expect("viscosity");
    let config = SolverConfig::<DVec2>::default();
    let count = |support: f64| pairs(support, 1.0).len() as u64;
    let mut cubic = Solver::<DVec2, CubicSpline, _, _, NoGhosts>::new(
        Particles::from_init(&planar).expect("particles"),
        config,
        eos,
        (Continuity(SigmaTwo), Pressure::<SigmaTwo, false>(SigmaTwo), visc),
        NoGhosts,
    )
    .expect("solver");
    let mut ring = Solver::<DVec2, RingKernel, _, _, NoGhosts>::new(
        Particles::from_init(&rings).expect("particles"),
        config,
        eos,
        (RingContinuity, RingPressure::<false>, visc),
        NoGhosts,
    )
    .expect("solver");
    let mut g = c.benchmark_group("rhs");
    g.sample_size(20);
    g.throughput(Throughput::Elements(count(2.0 * 1.3)));
    g.bench_function("cubic_spline_2d_continuity_pressure_viscosity", |b| b.iter(|| cubic.evaluate().expect("rhs")));
    g.throughput(Throughput::Elements(count(KAPPA * 1.2)));
    g.bench_function("ring_continuity_pressure_viscosity", |b| b.iter(|| ring.evaluate().expect("rhs")));
    g.finish();
}

// The macro generates an undocumented function.
#[allow(missing_docs)]
mod group {
    criterion::criterion_group!(benches, super::bench, super::rhs);
}
criterion_main!(group::benches);
