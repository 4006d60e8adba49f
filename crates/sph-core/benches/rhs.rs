//! Criterion benchmarks: the neighbour build and one full right-hand-side evaluation
//! (continuity, σ = 2 pressure, Monaghan viscosity) on 2D lattices of 10^4, 10^5, 10^6
//! particles (Wendland C2, h = 1.3 dx). Particles per second = N / time per iteration.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_main};
use sph_core::eos::Tait;
use sph_core::glam::DVec2;
use sph_core::kernel::{Kernel, WendlandC2};
use sph_core::terms::{Continuity, MonaghanViscosity, Pressure, SigmaTwo};
use sph_core::{CellGrid, Domain, NoGhosts, ParticleInit, Particles, Solver, SolverConfig, lattice};

fn setup(n_side: usize) -> Vec<ParticleInit<DVec2>> {
    let dx = 1.0 / n_side as f64;
    let mut pts = lattice::regular(DVec2::ZERO, DVec2::ONE, dx).expect("lattice");
    lattice::perturb(&mut pts, dx, 0.05, 7);
    pts.into_iter()
        .map(|x| ParticleInit {
            x,
            v: DVec2::new((6.0 * x.y).sin(), (5.0 * x.x).cos()) * 0.1,
            m: dx * dx * 1000.0,
            rho: 1000.0 * (1.0 + 0.001 * (9.0 * x.x).sin()),
            h: 1.3 * dx,
            u: 0.0,
        })
        .collect()
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("sph-core-2d");
    g.sample_size(10);
    for n_side in [100usize, 316, 1000] {
        let init = setup(n_side);
        let n = init.len() as u64;
        g.throughput(Throughput::Elements(n));
        let x: Vec<DVec2> = init.iter().map(|p| p.x).collect();
        let h = init[0].h;
        let mut grid = CellGrid::new();
        g.bench_with_input(BenchmarkId::new("neighbour-build", n), &x, |b, x| {
            b.iter(|| grid.build(x, WendlandC2::SUPPORT * h, &Domain::OPEN).expect("build"))
        });
        let terms = (
            Continuity(SigmaTwo),
            Pressure::<SigmaTwo, false>(SigmaTwo),
            MonaghanViscosity::<false>::new(0.01, 0.0).expect("av"),
        );
        let eos = Tait::new(1000.0, 20.0, 7.0, 0.0).expect("eos");
        let mut solver = Solver::<DVec2, WendlandC2, _, _, NoGhosts>::new(
            Particles::from_init(&init).expect("particles"),
            SolverConfig::default(),
            eos,
            terms,
            NoGhosts,
        )
        .expect("solver");
        g.bench_function(BenchmarkId::new("rhs", n), |b| b.iter(|| solver.evaluate().expect("rhs")));
    }
    g.finish();
}

// The macro generates an undocumented function.
#[allow(missing_docs)]
mod group {
    criterion::criterion_group!(rhs, super::benches);
}
criterion_main!(group::rhs);
