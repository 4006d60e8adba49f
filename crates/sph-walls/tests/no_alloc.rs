//! A warm time step with ghost walls allocates nothing: the wall contact search, the
//! ghost images and their densities reuse their buffers once sized.
//!
//! A counting global allocator wraps the system one; a dam-break-like column in a
//! three-wall tank (so corners produce composed images) is stepped after a warm-up and the
//! allocations of the following steps, on every thread, must be zero. Regression: the
//! contact list was ordered with a stable sort, which allocates a merge buffer every step.

use glam::DVec2;
use sph_core::eos::Tait;
use sph_core::kernel::{PairKernel, WendlandC2};
use sph_core::terms::{Continuity, FourtakasDiffusion, MonaghanViscosity, Pressure, SigmaTwo};
use sph_core::{ParticleInit, Particles, Solver, SolverConfig, lattice};
use sph_walls::{GhostDensity, Motion, Segment, Slip, WallBody, Walls};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

// SAFETY: defers to the system allocator; only adds a relaxed counter increment.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn warm_step_with_walls_allocates_nothing() {
    let dx = 1.0 / 30.0;
    let (c0, g) = (20.0, DVec2::new(0.0, -1.0));
    let eos = Tait::new(1.0, c0, 7.0, 0.0).unwrap();
    let init: Vec<_> = lattice::regular(DVec2::ZERO, DVec2::new(1.0, 1.0), dx)
        .unwrap()
        .into_iter()
        .map(|x| ParticleInit { x, v: DVec2::ZERO, m: dx * dx, rho: 1.0, h: 1.3 * dx, u: 0.0 })
        .collect();
    let tank = WallBody::new("tank", Motion::fixed(), Slip::FreeSlip)
        .with_wall(Segment::new("floor", DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::Y).unwrap())
        .with_wall(Segment::new("left", DVec2::ZERO, DVec2::new(0.0, 2.0), DVec2::X).unwrap())
        .with_wall(Segment::new("right", DVec2::new(2.0, 0.0), DVec2::new(2.0, 2.0), -DVec2::X).unwrap());
    let walls =
        Walls::new(<WendlandC2 as PairKernel<DVec2>>::CUTOFF, g, GhostDensity::Tait { rho0: 1.0, c0, gamma: 7.0 })
            .unwrap()
            .with_body(tank);
    let terms = (
        Continuity(SigmaTwo),
        Pressure::<SigmaTwo, false>(SigmaTwo),
        MonaghanViscosity::<false>::new(0.02, 0.0).unwrap(),
        FourtakasDiffusion::new(0.1, c0, 1.0, 7.0, g).unwrap(),
    );
    let config = SolverConfig { body_force: Some(g), ..Default::default() };
    let mut s =
        Solver::<DVec2, WendlandC2, _, _, _>::new(Particles::from_init(&init).unwrap(), config, eos, terms, walls)
            .unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    let n = pool.install(|| {
        let start = ALLOCATIONS.load(Ordering::SeqCst);
        for _ in 0..15 {
            s.step(None).unwrap();
        }
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        assert!(before > start, "the warm-up made no allocation: the counter is not wired");
        for _ in 0..30 {
            s.step(None).unwrap();
        }
        ALLOCATIONS.load(Ordering::SeqCst) - before
    });
    assert!(s.ghosts().stats().corner_images > 0, "the tank corners made no composed images");
    assert_eq!(n, 0, "{n} allocations in 30 warm steps with walls");
}
