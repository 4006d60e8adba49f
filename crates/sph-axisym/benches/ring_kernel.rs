//! Pair cost of the ring kernel (with its Bessel ratios) against the 2D Cartesian cubic
//! spline (docs page `axisymmetric.md`, §2, "Cost"; the bar of issue 4 is a ratio ≤ 2).
//!
//! **The pair streams.** A lattice Δ = 1, `h = ηΔ`, rings at `r = (k + ½)Δ` from the axis
//! to `100 h` (so about 4 % of the ring pairs have β < 32, the near-axis region of the
//! Bessel evaluation) and enough rows in z that the rings of the middle rows have full
//! neighbourhoods. For each of those rings `i`, in the cell list's order (the order of the
//! solver's pair pass), every neighbour `j` within the kernel's support (`2h` for the cubic
//! spline, `κh = 4h` for the ring kernel) is recorded as the solver hands it to a
//! `PairKernel`: `(x_i, x_ij, |x_ij|², h)`; η = 1.3, one row of rings for the ring kernel and
//! four for the cubic spline, so that both streams hold about 11 000 pairs (half a megabyte,
//! the same level of cache). A second ring stream keeps only `r < 8h` (every pair near the
//! axis), the worst case.
//!
//! **What is timed.** For every pair of a stream, what the solver's hot loops compute with
//! the kernel: the value and the gradient, through the `PairKernel` trait, summed into
//! accumulators (`Σ W`, `Σ ∇W`) so nothing is optimised away. For the cubic spline that is
//! `W(r)` and `F(r) x_ij` (the compiler shares `r` and `1/h` between the two calls); for the
//! ring kernel `Wc` and `(∂Wc/∂r_i, ∂Wc/∂z_i)`, which needs `e^{−β}I0(β)` and `1 − I1/I0`,
//! from one evaluation ([`RingKernel::value_gradient`]; `…_two_calls` is the two trait calls).
//! The solver itself never needs both in one loop — the density pass takes values, the
//! right-hand side gradients — so `…_value` and `…_gradient` time those alone, each against
//! the cubic spline's. `ring_pair_full` is [`RingPair::from_neighbour`], which adds `I1/I0`,
//! `I2/I0`, `⟨sin²θ⟩` and `∂Wc/∂r_j` (what the stress, strain-rate and energy terms use).
//!
//! **How.** `cargo bench -p sph-axisym --bench ring_kernel` first prints the interleaved
//! measurement: 1001 rounds, each timing every kernel once (about 0.1 ms each, the order rotated
//! from round to round; on-CPU time of the thread, so a shared machine's descheduling does not
//! count: `CLOCK_PROCESS_CPUTIME_ID`), per-pair times and the ratio to the cubic spline taken
//! per round; the medians, and the 10th percentiles (the least disturbed rounds) are reported. Then the criterion groups `pair/…` (the same loops) and `rhs/…` (one
//! solver right-hand side: cell list, EOS, pair pass with continuity, pressure and Monaghan
//! viscosity, single-threaded, per interacting pair).
//!
//! Instruction counts (noise-free): `SPH_BENCH_CALLGRIND=<stream name> valgrind
//! --tool=callgrind --collect-atstart=no --toggle-collect='*_pass*'
//! target/release/deps/ring_kernel-…` runs that stream's pass once and prints its pair count;
//! the collected instruction count divided by it is the count per pair. For the right-hand
//! side, `SPH_BENCH_CALLGRIND=rhs_cubic:N` (or `rhs_ring:N`) runs N evaluations; count the
//! whole process (`valgrind --tool=callgrind`) for two values of N and divide the difference.

use criterion::{Criterion, Throughput, black_box};
use sph_axisym::kernel::{RingKernel, RingPair};
use sph_axisym::{KAPPA, RingContinuity, RingLattice, RingPressure};
use sph_core::eos::Tait;
use sph_core::glam::DVec2;
use sph_core::kernel::{CubicSpline, PairKernel};
use sph_core::terms::{Continuity, MonaghanViscosity, Pressure, SigmaTwo};
use sph_core::{CellGrid, Domain, NoGhosts, ParticleInit, Particles, Solver, SolverConfig};

/// One neighbour pair as the solver hands it to a `PairKernel`: `(x_i, x_ij, |x_ij|², h)`.
type PairRec = (DVec2, DVec2, f64, f64);

/// The pairs within `support · h` of the rings in the middle `rows` rows of a lattice
/// Δ = 1, `h = η`, `r ∈ (0, r_max_h · h)`, in the solver's order (module docs).
fn pair_stream(support: f64, eta: f64, r_max_h: f64, rows: usize) -> Vec<PairRec> {
    let h = eta;
    let nr = (r_max_h * h).round() as usize;
    let halo = (support * h).ceil() as usize + 1;
    let nz = rows + 2 * halo;
    let mut x = Vec::with_capacity(nr * nz);
    for l in 0..nz {
        for k in 0..nr {
            x.push(DVec2::new(k as f64 + 0.5, l as f64 + 0.5));
        }
    }
    let mut grid = CellGrid::new();
    grid.build(&x, support * h, &Domain::OPEN).expect("grid");
    let mut out = Vec::new();
    for &k in grid.cell_order() {
        let row = k as usize / nr;
        if !(halo..halo + rows).contains(&row) {
            continue;
        }
        let xi = x[k as usize];
        grid.for_each_neighbour(xi, |_, x_ij, r2| out.push((xi, x_ij, r2, h)));
    }
    out
}

/// The 2D cubic spline: value and gradient of every pair (`pair_value` and `pair_gradient`,
/// which the compiler fuses), summed.
#[inline(never)]
fn cubic_pass(pairs: &[PairRec]) -> f64 {
    let mut s = 0.0;
    let mut v = DVec2::ZERO;
    for &(xi, x_ij, r2, h) in pairs {
        s += <CubicSpline as PairKernel<DVec2>>::pair_value_at(xi, x_ij, r2, h);
        v += <CubicSpline as PairKernel<DVec2>>::pair_gradient_at(xi, x_ij, r2, h);
    }
    s + v.x + v.y
}

/// The 2D cubic spline's value alone (the density pass).
#[inline(never)]
fn cubic_value_pass(pairs: &[PairRec]) -> f64 {
    let mut s = 0.0;
    for &(xi, x_ij, r2, h) in pairs {
        s += <CubicSpline as PairKernel<DVec2>>::pair_value_at(xi, x_ij, r2, h);
    }
    s
}

/// The 2D cubic spline's gradient alone (the right-hand-side pass).
#[inline(never)]
fn cubic_gradient_pass(pairs: &[PairRec]) -> f64 {
    let mut v = DVec2::ZERO;
    for &(xi, x_ij, r2, h) in pairs {
        v += <CubicSpline as PairKernel<DVec2>>::pair_gradient_at(xi, x_ij, r2, h);
    }
    v.x + v.y
}

/// The ring kernel: value and gradient (with `e^{−β}I0` and `1 − I1/I0`) of every pair from
/// one evaluation, [`RingKernel::value_gradient`].
#[inline(never)]
fn ring_pass(pairs: &[PairRec]) -> f64 {
    let mut s = 0.0;
    let mut v = DVec2::ZERO;
    for &(xi, x_ij, r2, h) in pairs {
        let (w, g) = RingKernel::value_gradient(xi, x_ij, r2, h);
        s += w;
        v += g;
    }
    s + v.x + v.y
}

/// The ring kernel through the two trait calls, as [`cubic_pass`] (whether the compiler fuses
/// them is the compiler's business).
#[inline(never)]
fn ring_trait_pass(pairs: &[PairRec]) -> f64 {
    let mut s = 0.0;
    let mut v = DVec2::ZERO;
    for &(xi, x_ij, r2, h) in pairs {
        s += RingKernel::pair_value_at(xi, x_ij, r2, h);
        v += RingKernel::pair_gradient_at(xi, x_ij, r2, h);
    }
    s + v.x + v.y
}

/// The ring kernel's value alone (the density pass).
#[inline(never)]
fn ring_value_pass(pairs: &[PairRec]) -> f64 {
    let mut s = 0.0;
    for &(xi, x_ij, r2, h) in pairs {
        s += RingKernel::pair_value_at(xi, x_ij, r2, h);
    }
    s
}

/// The ring kernel's gradient alone (the right-hand-side pass).
#[inline(never)]
fn ring_gradient_pass(pairs: &[PairRec]) -> f64 {
    let mut v = DVec2::ZERO;
    for &(xi, x_ij, r2, h) in pairs {
        v += RingKernel::pair_gradient_at(xi, x_ij, r2, h);
    }
    v.x + v.y
}

/// [`RingPair::from_neighbour`]: value, both radial gradients, and every ratio, summed.
#[inline(never)]
fn ring_pair_full_pass(pairs: &[PairRec]) -> f64 {
    let mut s = 0.0;
    let mut v = DVec2::ZERO;
    for &(xi, x_ij, r2, h) in pairs {
        let p = RingPair::from_neighbour(xi, x_ij, r2, h);
        s += p.w + p.dw_drj + p.r1 + p.s1 + p.q2 + p.sin2;
        v += p.grad_i;
    }
    s + v.x + v.y
}

struct Stream {
    name: &'static str,
    pairs: Vec<PairRec>,
    pass: fn(&[PairRec]) -> f64,
}

fn streams() -> Vec<Stream> {
    let (eta, r_max_h) = (1.3, 100.0);
    // About 11 000 pairs each (half a megabyte): one row of rings for the ring kernel, four
    // for the cubic spline (whose support holds a quarter of the neighbours), so both streams
    // sit in the same level of cache.
    let cubic = pair_stream(2.0, eta, r_max_h, 4);
    let ring = pair_stream(KAPPA, eta, r_max_h, 1);
    let near: Vec<PairRec> = pair_stream(KAPPA, eta, 8.0, 8).into_iter().filter(|p| p.0.x < 8.0 * eta).collect();
    let s = |name, pairs: &Vec<PairRec>, pass| Stream { name, pairs: pairs.clone(), pass };
    vec![
        s("cubic_spline_2d_value_and_gradient", &cubic, cubic_pass as fn(&[PairRec]) -> f64),
        s("ring_value_and_gradient", &ring, ring_pass),
        s("ring_value_and_gradient_two_calls", &ring, ring_trait_pass),
        s("ring_pair_full", &ring, ring_pair_full_pass),
        s("cubic_spline_2d_value", &cubic, cubic_value_pass),
        s("ring_value", &ring, ring_value_pass),
        s("cubic_spline_2d_gradient", &cubic, cubic_gradient_pass),
        s("ring_gradient", &ring, ring_gradient_pass),
        s("ring_value_and_gradient_near_axis", &near, ring_pass),
        s("ring_pair_full_near_axis", &near, ring_pair_full_pass),
    ]
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Nanoseconds this process has run on a CPU (`CLOCK_PROCESS_CPUTIME_ID`; one thread works
/// at a time, the solver's on the one-thread rayon pool), so that the time spent descheduled
/// on a shared machine is not counted.
#[cfg(target_os = "linux")]
fn cpu_ns() -> f64 {
    #[repr(C)]
    struct Timespec {
        tv_sec: i64,
        tv_nsec: i64,
    }
    unsafe extern "C" {
        fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
    }
    const CLOCK_PROCESS_CPUTIME_ID: i32 = 2;
    let mut ts = Timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: `clock_gettime` (POSIX, in the C library every Linux program links) writes one
    // `struct timespec` (two 64-bit fields on 64-bit Linux, as `Timespec`) through a pointer
    // to a live, properly aligned local.
    let rc = unsafe { clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime");
    ts.tv_sec as f64 * 1e9 + ts.tv_nsec as f64
}

/// Wall-clock nanoseconds where the process's CPU clock is not at hand.
#[cfg(not(target_os = "linux"))]
fn cpu_ns() -> f64 {
    static START: std::sync::OnceLock<std::time::Instant> = std::sync::OnceLock::new();
    START.get_or_init(std::time::Instant::now).elapsed().as_secs_f64() * 1e9
}

/// Times `pass` over `pairs`, `reps` times: nanoseconds (on-CPU) per pair.
fn ns_per_pair(s: &Stream, reps: usize) -> f64 {
    let t = cpu_ns();
    for _ in 0..reps {
        black_box((s.pass)(black_box(&s.pairs)));
    }
    (cpu_ns() - t) / (reps * s.pairs.len()) as f64
}

/// The interleaved measurement of the module docs: per-round ratios to the cubic spline's
/// stream of the same kind (value and gradient, value, gradient), medians.
fn interleaved(streams: &[Stream], rounds: usize, target_s: f64) {
    let reps: Vec<usize> = streams
        .iter()
        .map(|s| {
            let once = ns_per_pair(s, 1) * s.pairs.len() as f64 * 1e-9;
            ((target_s / once).ceil() as usize).max(1)
        })
        .collect();
    let n = streams.len();
    let mut times = vec![Vec::new(); n];
    for round in 0..rounds {
        for k in 0..n {
            let idx = (k + round) % n;
            times[idx].push(ns_per_pair(&streams[idx], reps[idx]));
        }
    }
    println!(
        "interleaved pair cost, {rounds} rounds: ns/pair (median; 10th percentile), ratio to the cubic \
         spline (median of the per-round ratios; ratio of the 10th percentiles)"
    );
    let pct = |v: &[f64], f: f64| {
        let mut v = v.to_vec();
        v.sort_by(f64::total_cmp);
        v[((v.len() - 1) as f64 * f) as usize]
    };
    for (k, s) in streams.iter().enumerate() {
        let base = if s.name.contains("_and_") || s.name.contains("full") {
            0
        } else if s.name.ends_with("_value") {
            4
        } else if s.name.ends_with("_gradient") {
            6
        } else {
            0
        };
        let ratios: Vec<f64> = times[k].iter().zip(&times[base]).map(|(a, b)| a / b).collect();
        println!(
            "  {:<38} {:>6} pairs {:>6.2} ns ({:>5.2})  ratio {:.3} ({:.3})",
            s.name,
            s.pairs.len(),
            pct(&times[k], 0.5),
            pct(&times[k], 0.1),
            pct(&ratios, 0.5),
            pct(&times[k], 0.1) / pct(&times[base], 0.1),
        );
    }
}

fn bench(c: &mut Criterion, streams: &[Stream]) {
    let mut g = c.benchmark_group("pair");
    for s in streams {
        g.throughput(Throughput::Elements(s.pairs.len() as u64));
        g.bench_function(s.name, |b| b.iter(|| (s.pass)(black_box(&s.pairs))));
    }
    g.finish();
}

/// The ring lattice of the right-hand-side bench, `r` up to 100 h (h = 1.3Δ), and the same
/// points as a Cartesian 2D set (area masses, cubic spline h = 1.3Δ).
fn rhs_particles() -> (Vec<ParticleInit<DVec2>>, Vec<ParticleInit<DVec2>>) {
    let dx = 1.0 / 130.0;
    let lattice = RingLattice { r_max: 1.0, z_min: 0.0, z_max: 24.0 * dx, dx, eta: 1.3, rho0: 1000.0, u0: 0.0 };
    let mut rings = lattice.build().expect("lattice");
    for p in &mut rings {
        p.v = DVec2::new((6.0 * p.x.y).sin(), (5.0 * p.x.x).cos()) * 0.1;
    }
    let mut planar = rings.clone();
    for p in &mut planar {
        p.m = 1000.0 * dx * dx;
    }
    (rings, planar)
}

fn interacting_pairs(x: &[DVec2], support: f64) -> usize {
    let mut grid = CellGrid::new();
    grid.build(x, support, &Domain::OPEN).expect("grid");
    let mut n = 0;
    for xi in x {
        grid.for_each_neighbour(*xi, |_, _, _| n += 1);
    }
    n
}

type CubicSolver = Solver<
    DVec2,
    CubicSpline,
    Tait,
    (Continuity<SigmaTwo>, Pressure<SigmaTwo, false>, MonaghanViscosity<false>),
    NoGhosts,
>;
type RingSolver =
    Solver<DVec2, RingKernel, Tait, (RingContinuity, RingPressure<false>, MonaghanViscosity<false>), NoGhosts>;

/// The two solvers of the right-hand-side bench and their interacting pair counts.
fn rhs_solvers() -> (CubicSolver, RingSolver, usize, usize) {
    let (rings, planar) = rhs_particles();
    let h = rings[0].h;
    let x: Vec<DVec2> = rings.iter().map(|p| p.x).collect();
    let eos = Tait::new(1000.0, 10.0, 7.0, 0.0).expect("eos");
    let visc = MonaghanViscosity::<false>::new(0.1, 0.0).expect("viscosity");
    let config = SolverConfig::<DVec2>::default();
    let cubic = CubicSolver::new(
        Particles::from_init(&planar).expect("particles"),
        config,
        eos,
        (Continuity(SigmaTwo), Pressure::<SigmaTwo, false>(SigmaTwo), visc),
        NoGhosts,
    )
    .expect("solver");
    let ring = RingSolver::new(
        Particles::from_init(&rings).expect("particles"),
        config,
        eos,
        (RingContinuity, RingPressure::<false>, visc),
        NoGhosts,
    )
    .expect("solver");
    (cubic, ring, interacting_pairs(&x, 2.0 * h), interacting_pairs(&x, KAPPA * h))
}

#[inline(never)]
fn rhs_cubic_pass(s: &mut CubicSolver) {
    s.evaluate().expect("rhs");
}

#[inline(never)]
fn rhs_ring_pass(s: &mut RingSolver) {
    s.evaluate().expect("rhs");
}

fn rhs(c: &mut Criterion, quick: bool) {
    let (mut cubic, mut ring, n_cubic, n_ring) = rhs_solvers();
    if !quick {
        let mut t = [Vec::new(), Vec::new()];
        for round in 0..21 {
            for k in 0..2 {
                let which = (k + round) % 2;
                let start = cpu_ns();
                for _ in 0..5 {
                    if which == 0 {
                        rhs_cubic_pass(&mut cubic);
                    } else {
                        rhs_ring_pass(&mut ring);
                    }
                }
                let n = if which == 0 { n_cubic } else { n_ring };
                t[which].push((cpu_ns() - start) / (5 * n) as f64);
            }
        }
        let mut ratios: Vec<f64> = t[1].iter().zip(&t[0]).map(|(a, b)| a / b).collect();
        println!(
            "interleaved right-hand side (1 thread, 21 rounds, medians): cubic spline {:.2} ns, ring {:.2} ns per \
             interacting pair ({n_cubic} and {n_ring} pairs), ratio {:.3}",
            median(&mut t[0]),
            median(&mut t[1]),
            median(&mut ratios)
        );
    }
    let mut g = c.benchmark_group("rhs");
    g.sample_size(20);
    g.throughput(Throughput::Elements(n_cubic as u64));
    g.bench_function("cubic_spline_2d_continuity_pressure_viscosity", |b| b.iter(|| rhs_cubic_pass(&mut cubic)));
    g.throughput(Throughput::Elements(n_ring as u64));
    g.bench_function("ring_continuity_pressure_viscosity", |b| b.iter(|| rhs_ring_pass(&mut ring)));
    g.finish();
}

fn main() {
    // One thread (the solver's rayon passes too): the per-pair cost, not the scheduling.
    rayon::ThreadPoolBuilder::new().num_threads(1).build_global().expect("rayon pool");
    let streams = streams();
    if let Ok(name) = std::env::var("SPH_BENCH_CALLGRIND") {
        if name.starts_with("rhs") {
            let (mut cubic, mut ring, n_cubic, n_ring) = rhs_solvers();
            // Warm (cell list, scratch), then the one collected evaluation.
            cubic.evaluate().expect("rhs");
            ring.evaluate().expect("rhs");
            // `rhs_cubic:N`: N more evaluations. The solver's pass runs on the rayon worker,
            // outside the collected function: count the whole process for two values of N
            // and take the difference.
            let (which, n) = name.split_once(':').unwrap_or((&name, "1"));
            for _ in 0..n.parse::<usize>().expect("rhs_…:N") {
                if which == "rhs_cubic" {
                    rhs_cubic_pass(&mut cubic);
                } else {
                    rhs_ring_pass(&mut ring);
                }
            }
            println!("{name}: {} pairs", if which == "rhs_cubic" { n_cubic } else { n_ring });
            return;
        }
        for s in streams.iter().filter(|s| s.name == name) {
            black_box((s.pass)(black_box(&s.pairs)));
            println!("{}: {} pairs", s.name, s.pairs.len());
        }
        return;
    }
    // `cargo bench` passes `--bench`; `cargo test --all-targets` runs this as a smoke test.
    let quick = !std::env::args().any(|a| a == "--bench");
    if !quick {
        interleaved(&streams, 1001, 1e-4);
    }
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c, &streams);
    rhs(&mut c, quick);
    c.final_summary();
}
