//! Pair cost of the ring kernel (with its Bessel ratios) against the 2D Cartesian cubic
//! spline, over the neighbour pairs of the same lattice in cell order (docs page
//! `axisymmetric.md`, §2; the bar is a ratio ≤ 2).

use criterion::{Criterion, black_box, criterion_group, criterion_main};
use sph_axisym::kernel::{RingKernel, RingPair, ring_gradient, ring_value};
use sph_axisym::{KAPPA, RingLattice};
use sph_core::glam::DVec2;
use sph_core::kernel::{CubicSpline, PairKernel};
use sph_core::{CellGrid, Domain};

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

criterion_group!(benches, bench);
criterion_main!(benches);
