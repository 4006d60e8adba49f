//! The distributed run's scaling model (docs page `distributed.md` §7): the halo, the traffic
//! and the efficiency of a step at 1–4096 ranks, for the slabs the run makes and for equal
//! cubes, from a measured cost per particle and an assumed network.
//!
//! `cargo run --release -p sph-mpi --example scaling_model -- PARTICLE_STEP HALO_STEP
//! [LATENCY BANDWIDTH]` (seconds, seconds, seconds, bytes per second).

use sph_mpi::model::{Cube, Machine, cubes, slabs};

fn main() {
    let args: Vec<f64> = std::env::args().skip(1).map(|a| a.parse().expect("a number")).collect();
    let [particle_step, halo_step] = [args.first(), args.get(1)].map(|a| *a.expect("PARTICLE_STEP HALO_STEP"));
    // HDR InfiniBand: about 1.5 µs a message, 100 Gb/s.
    let latency = args.get(2).copied().unwrap_or(1.5e-6);
    let bandwidth = args.get(3).copied().unwrap_or(12.5e9);
    let machine = Machine { particle_step, halo_step, latency, bandwidth };
    println!(
        "machine: {particle_step:.3e} s/particle-step, halo {halo_step:.3e} s, latency {latency:.1e} s, {bandwidth:.2e} B/s"
    );
    // The shipped dam breaks' kernel: Wendland C2 (2h), h = 1.3 dx.
    for (side, dim) in [(1000u64, 3u32), (31_623, 2)] {
        let cube = Cube { side, dim, radius: 2.6 };
        println!(
            "\n{dim}D, {:.2e} particles (side {side}), search radius 2.6 spacings",
            (side as f64).powi(dim as i32)
        );
        println!(
            "| ranks | slabs: idle | owned | halo | MB in a step | comm ms | efficiency | cubes: halo | efficiency |"
        );
        println!("|---|---|---|---|---|---|---|---|---|");
        for ranks in (0..=12).map(|k| 1usize << k).chain([1000]) {
            let s = slabs(cube, ranks, machine);
            let c = cubes(cube, ranks, machine);
            println!(
                "| {ranks} | {} | {:.3e} | {:.3e} | {:.1} | {:.2} | {:.3} | {:.3e} | {:.3} |",
                s.idle,
                s.owned as f64,
                s.halo as f64,
                s.bytes as f64 / 1e6,
                1e3 * s.communication,
                s.efficiency,
                c.halo as f64,
                c.efficiency
            );
        }
    }
}
