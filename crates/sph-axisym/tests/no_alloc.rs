//! A warm r–z time step allocates nothing: the ring kernel's lane passes, each pair once with
//! the self-ring pair (the fluid terms), and the r–z solid's material stage, ring strain rates
//! and two-sided stress divergence. The counting allocator of `sph-core/tests/no_alloc.rs`,
//! on 1,600 rings (the parallel paths), two rayon workers.

use glam::{DMat2, DVec2};
use sph_axisym::{
    RingArtificialConductivity, RingContinuity, RingKernel, RingLattice, RingMonaghanViscosity, RingPressure,
    RingStressDivergence, axis_domain_periodic_z, ring_particles,
};
use sph_core::eos::{ElasticModuli, EquationOfState, IdealGas, LinearEos, SolidEos};
use sph_core::material::{Elastic, Material, NoYield};
use sph_core::terms::PairTerm;
use sph_core::{NoGhosts, Solver, SolverConfig};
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

/// 40 × 40 rings on (0, 1) × (0, 1), z periodic, with a velocity field that moves them.
fn rings() -> sph_core::Particles<DVec2> {
    let lattice = RingLattice { r_max: 1.0, z_min: 0.0, z_max: 1.0, dx: 0.025, eta: 1.2, rho0: 1.0, u0: 1.0 };
    let mut init = lattice.build().unwrap();
    for p in &mut init {
        p.v = DVec2::new(0.1 * p.x.x * (3.0 * p.x.y).sin(), 0.1 * (2.0 * p.x.x).cos());
    }
    ring_particles(&init).unwrap()
}

/// Allocations in each of four batches of `steps` warm steps (the last two asserted, as in
/// sph-core's test: a rayon worker's first steal registers its deque once).
fn allocations<E: EquationOfState, T: PairTerm<DVec2>, M: Material<DVec2>>(
    mut s: Solver<DVec2, RingKernel, E, T, NoGhosts, M>,
    warm: usize,
    steps: usize,
) -> [u64; 4] {
    let _guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    pool.install(|| {
        let start = ALLOCATIONS.load(Ordering::SeqCst);
        for _ in 0..warm {
            s.step(Some(1e-5)).unwrap();
        }
        assert!(ALLOCATIONS.load(Ordering::SeqCst) > start, "the warm-up made no allocation: the counter is not wired");
        core::array::from_fn(|_| {
            let b = ALLOCATIONS.load(Ordering::SeqCst);
            for _ in 0..steps {
                s.step(Some(1e-5)).unwrap();
            }
            ALLOCATIONS.load(Ordering::SeqCst) - b
        })
    })
}

fn config() -> SolverConfig<DVec2> {
    SolverConfig { domain: axis_domain_periodic_z(0.0, 1.0).unwrap(), ..Default::default() }
}

#[test]
fn warm_ring_fluid_step_allocates_nothing() {
    let terms = (
        RingContinuity,
        RingPressure::<true>,
        RingMonaghanViscosity::<true>::new(1.0, 2.0).unwrap(),
        RingArtificialConductivity::new(1.0).unwrap(),
    );
    let s = Solver::<_, RingKernel, _, _, NoGhosts>::new(
        rings(),
        config(),
        IdealGas::new(5.0 / 3.0).unwrap(),
        terms,
        NoGhosts,
    )
    .unwrap();
    let n = allocations(s, 12, 25);
    assert_eq!(n[2..], [0, 0], "allocations in four batches of 25 warm r–z fluid steps: {n:?}");
}

#[test]
fn warm_ring_solid_step_allocates_nothing() {
    let moduli = ElasticModuli::from_young_poisson(3.0, 0.3).unwrap();
    let eos = SolidEos::<LinearEos>::linear(1.0, moduli).unwrap();
    let material = Elastic::new(moduli.shear, NoYield).unwrap();
    let terms = (RingContinuity, RingStressDivergence::<true>);
    let mut s = Solver::with_material(rings(), config(), eos, terms, NoGhosts, material).unwrap();
    for (k, st) in s.state_mut().iter_mut().enumerate() {
        let a = 0.01 * ((k % 7) as f64 - 3.0);
        st.deviator = DMat2::from_cols(DVec2::new(a, 0.5 * a), DVec2::new(0.5 * a, -a));
    }
    let n = allocations(s, 12, 25);
    assert_eq!(n[2..], [0, 0], "allocations in four batches of 25 warm r–z solid steps: {n:?}");
}
