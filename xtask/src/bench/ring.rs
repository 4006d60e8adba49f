//! The ring kernel's pair cost against the 2D Cartesian cubic spline's: the same gather
//! pass (value and gradient of every pair, summed so nothing is optimised away) over a
//! lattice in the r–z half-plane with many rings near the axis, divided by the number of
//! pairs each kernel's support holds. Target: at most 2×.

use super::measure::{Stats, pool};
use glam::DVec2;
use serde::Serialize;
use sph_axisym::RingKernel;
use sph_core::gather::{Neighbourhood, gather};
use sph_core::kernel::{CubicSpline, PairKernel};
use sph_core::{CellGrid, Domain, lattice};
use std::time::Instant;

/// The measured pair costs.
#[derive(Clone, Debug, Serialize)]
pub struct RingCost {
    /// Particles.
    pub particles: usize,
    /// Pairs per pass (cubic spline, ring kernel).
    pub pairs: (u64, u64),
    /// Nanoseconds per pair, cubic spline (median of repetitions).
    pub cubic_ns_per_pair: Stats,
    /// Nanoseconds per pair, ring kernel with its I1/I0 ratio.
    pub ring_ns_per_pair: Stats,
    /// Ratio of the medians.
    pub ratio: f64,
    /// The target ratio.
    pub target: f64,
}

/// Sum of W and ∇W over every pair (and the pair count) for kernel `K`.
fn pass<K: PairKernel<DVec2>>(
    grid: &mut CellGrid<DVec2>,
    x: &[DVec2],
    m: &[f64],
    h: &[f64],
    out: &mut [(f64, DVec2, u32)],
) -> Result<f64, String> {
    grid.build(x, K::CUTOFF * h[0], &Domain::OPEN).map_err(|e| e.to_string())?;
    // Only the pair pass is timed: the cell list is not the kernel's cost.
    let t0 = Instant::now();
    let nb = Neighbourhood { grid, x, m, rho: m, h };
    gather(
        &nb,
        K::CUTOFF,
        out,
        |_| (0.0, DVec2::ZERO, 0u32),
        |i, n, acc: &mut (f64, DVec2, u32)| {
            acc.0 += K::pair_value_at(x[i], n.x_ij, n.r2, n.h);
            acc.1 += K::pair_gradient_at(x[i], n.x_ij, n.r2, n.h);
            acc.2 += 1;
        },
    );
    Ok(t0.elapsed().as_secs_f64())
}

/// Measures both kernels on one thread, interleaved.
pub fn run(quick: bool, reps: usize) -> Result<RingCost, String> {
    let side = if quick { 150 } else { 300 };
    let dx = 1.0 / side as f64;
    // r from dx/2 (next to the axis) to 1, z over [0, 1]; the same h/dx for both kernels.
    let x = lattice::regular(DVec2::ZERO, DVec2::ONE, dx).map_err(|e| e.to_string())?;
    let n = x.len();
    let m = vec![1.0; n];
    let h = vec![1.3 * dx; n];
    let mut grid = CellGrid::new();
    let mut out = vec![(0.0, DVec2::ZERO, 0u32); n];
    let p1 = pool(1)?;
    let (mut tc, mut tr) = (Vec::new(), Vec::new());
    let mut pairs = (0u64, 0u64);
    p1.install(|| -> Result<(), String> {
        for k in 0..=reps {
            let a = pass::<CubicSpline>(&mut grid, &x, &m, &h, &mut out)?;
            let pc: u64 = out.iter().map(|o| o.2 as u64).sum();
            let b = pass::<RingKernel>(&mut grid, &x, &m, &h, &mut out)?;
            let pr: u64 = out.iter().map(|o| o.2 as u64).sum();
            if out.iter().any(|o| !o.0.is_finite() || !o.1.is_finite()) {
                return Err("non-finite ring-kernel sum".into());
            }
            pairs = (pc, pr);
            if k > 0 {
                tc.push(1e9 * a / pc as f64);
                tr.push(1e9 * b / pr as f64);
            }
        }
        Ok(())
    })?;
    let (c, r) = (Stats::of(&tc), Stats::of(&tr));
    let ratio = r.median / c.median;
    eprintln!(
        "  cubic spline {:.2} ns/pair, ring kernel {:.2} ns/pair: ratio {ratio:.2} (target ≤ 2), {n} particles",
        c.median, r.median
    );
    Ok(RingCost { particles: n, pairs, cubic_ns_per_pair: c, ring_ns_per_pair: r, ratio, target: 2.0 })
}
