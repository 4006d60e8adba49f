//! A warm time step allocates nothing.
//!
//! A counting global allocator wraps the system one; after a warm-up (first evaluation,
//! every scratch buffer sized, a re-sort done) the test counts the allocations made by
//! further steps — on every thread, rayon's workers included — and asserts there are
//! none. Runs both integrators, periodic and open domains, the parallel gather path
//! (more than 512 particles), density diffusion with density gradients and shifting.

use glam::DVec2;
use sph_core::eos::Tait;
use sph_core::kernel::WendlandC2;
use sph_core::lattice;
use sph_core::material::{Inviscid, Material, MorrisMonaghanSwitch};
use sph_core::shifting::ParticleShifting;
use sph_core::terms::{AntuonoDiffusion, Continuity, MonaghanViscosity, PairTerm, Pressure, SigmaTwo, SinglePrecision};
use sph_core::{Domain, Integrator, NoGhosts, ParticleInit, Particles, SmoothingLength, Solver, SolverConfig};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

/// Counts every allocation and reallocation.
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

/// The counter is global: tests in this binary run one at a time.
static SERIAL: Mutex<()> = Mutex::new(());

fn particles(side: usize) -> Particles<DVec2> {
    let dx = 1.0 / side as f64;
    let mut x = lattice::regular(DVec2::ZERO, DVec2::ONE, dx).unwrap();
    lattice::perturb(&mut x, dx, 0.1, 3);
    let init: Vec<_> = x
        .iter()
        .map(|&x| ParticleInit {
            x,
            v: DVec2::new((6.0 * x.y).sin(), (5.0 * x.x).cos()) * 0.5,
            m: 1000.0 * dx * dx,
            rho: 1000.0,
            h: 1.3 * dx,
            u: 0.0,
        })
        .collect();
    Particles::from_init(&init).unwrap()
}

/// Allocations made by each of four batches of `steps` steps after `warm` warm-up steps.
///
/// Four batches, of which the test asserts the last two: a rayon worker that happened to do
/// no work during the warm-up (the CI machine is shared and loaded) initialises its
/// thread-local state (the work-stealing deque's epoch registration) the first time it
/// steals, a one-time allocation that is not the step's (seen once in CI: 5 allocations in
/// the measured batch of a loaded run). A step that allocated every time, or every few
/// steps, still fails: each batch spans several re-sorts.
fn allocations_of_warm_steps<T: PairTerm<DVec2>>(
    config: SolverConfig<DVec2>,
    terms: T,
    warm: usize,
    steps: usize,
) -> [u64; 4] {
    allocations_of_warm_steps_of(config, (terms, Inviscid), warm, steps)
}

/// [`allocations_of_warm_steps`] with the material given.
fn allocations_of_warm_steps_of<T: PairTerm<DVec2>, M: Material<DVec2>>(
    config: SolverConfig<DVec2>,
    (terms, material): (T, M),
    warm: usize,
    steps: usize,
) -> [u64; 4] {
    let _guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let eos = Tait::new(1000.0, 20.0, 7.0, 0.0).unwrap();
    let mut s = Solver::<DVec2, WendlandC2, _, _, NoGhosts, M>::with_material(
        particles(40),
        config,
        eos,
        terms,
        NoGhosts,
        material,
    )
    .unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    pool.install(|| {
        let start = ALLOCATIONS.load(Ordering::SeqCst);
        for _ in 0..warm {
            s.step(Some(1e-5)).unwrap();
        }
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        // The counter sees the allocator: the cold steps size the scratch buffers.
        assert!(before > start, "the warm-up made no allocation: the counter is not wired");
        core::array::from_fn(|_| {
            let b = ALLOCATIONS.load(Ordering::SeqCst);
            for _ in 0..steps {
                s.step(Some(1e-5)).unwrap();
            }
            ALLOCATIONS.load(Ordering::SeqCst) - b
        })
    })
}

fn av() -> MonaghanViscosity<false> {
    MonaghanViscosity::<false>::new(0.02, 0.0).unwrap()
}

#[test]
fn warm_leapfrog_step_allocates_nothing() {
    let config = SolverConfig { domain: Domain::periodic_box(DVec2::ZERO, DVec2::ONE).unwrap(), ..Default::default() };
    let n =
        allocations_of_warm_steps(config, (Continuity(SigmaTwo), Pressure::<SigmaTwo, false>(SigmaTwo), av()), 12, 25);
    assert_eq!(n[2..], [0, 0], "allocations in four batches of 25 warm leapfrog steps: {n:?}");
}

#[test]
fn warm_predictor_corrector_step_with_diffusion_and_shifting_allocates_nothing() {
    let config = SolverConfig {
        integrator: Integrator::PredictorCorrector,
        shifting: Some(ParticleShifting::new(4.0, 1.0 / 1.3).unwrap()),
        ..Default::default()
    };
    let terms =
        (Continuity(SigmaTwo), Pressure::<SigmaTwo, false>(SigmaTwo), av(), AntuonoDiffusion::new(0.1, 20.0).unwrap());
    let n = allocations_of_warm_steps(config, terms, 12, 25);
    assert_eq!(n[2..], [0, 0], "allocations in four batches of 25 warm predictor–corrector steps: {n:?}");
}

/// The single-precision pair pass (eight f32 lanes from two chunks, both passes' sums in f64)
/// allocates nothing either.
#[test]
fn warm_single_precision_step_allocates_nothing() {
    let config = SolverConfig { domain: Domain::periodic_box(DVec2::ZERO, DVec2::ONE).unwrap(), ..Default::default() };
    let terms = SinglePrecision((Continuity(SigmaTwo), Pressure::<SigmaTwo, false>(SigmaTwo), av()));
    let n = allocations_of_warm_steps(config, terms, 12, 25);
    assert_eq!(n[2..], [0, 0], "allocations in four batches of 25 warm single-precision steps: {n:?}");
}

/// The viscosity switch (a material with state α, read by the pair pass) with smoothing
/// lengths iterated to their summation densities allocates nothing once warm.
#[test]
fn warm_switched_step_with_consistent_smoothing_allocates_nothing() {
    let config = SolverConfig {
        domain: Domain::periodic_box(DVec2::ZERO, DVec2::ONE).unwrap(),
        smoothing: SmoothingLength::Consistent { eta: 1.3, tolerance: 1e-3 },
        ..Default::default()
    };
    let switch = MorrisMonaghanSwitch::new(0.1, 1.0, 0.1).unwrap();
    let terms = (Pressure::<SigmaTwo, false>(SigmaTwo), switch.viscosity::<false>(2.0).unwrap());
    let n = allocations_of_warm_steps_of(config, (terms, switch), 12, 25);
    assert_eq!(n[2..], [0, 0], "allocations in four batches of 25 warm switched steps: {n:?}");
}
