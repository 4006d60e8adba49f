//! The gather-style parallel pass every operator is built on.
//!
//! Each target particle `i` sums over its neighbours `j` and writes only its own output
//! slot: no writes to `j`, no atomics, no locks. The neighbour order is fixed by the cell
//! list, so the result is bitwise identical for any number of rayon threads.

use crate::neighbour::CellGrid;
use crate::vector::Vector;
use rayon::prelude::*;

/// Positions, masses, densities and smoothing lengths of an indexed particle set, plus the
/// cell list built over those positions.
#[derive(Clone, Copy, Debug)]
pub struct Neighbourhood<'a, V: Vector> {
    /// The cell list (built over `x`).
    pub grid: &'a CellGrid<V>,
    /// Positions.
    pub x: &'a [V],
    /// Masses.
    pub m: &'a [f64],
    /// Densities.
    pub rho: &'a [f64],
    /// Smoothing lengths.
    pub h: &'a [f64],
}

/// One neighbour as seen by the gather closure.
#[derive(Clone, Copy, Debug)]
pub struct Neighbour<V> {
    /// Neighbour index.
    pub j: usize,
    /// `x_i − x_j` (nearest image).
    pub x_ij: V,
    /// `|x_ij|²`.
    pub r2: f64,
    /// `(h_i + h_j)/2`.
    pub h: f64,
}

/// Below this many targets the pass runs serially (thread start-up dominates).
const PARALLEL_THRESHOLD: usize = 512;

/// For each target `i in 0..out.len()`, folds `pair(i, neighbour, &mut out[i])` over the
/// neighbours within `K::SUPPORT · h_ij` (and within the grid radius), starting from `init(i)`.
#[inline]
pub fn gather<V, A, I, P>(nb: &Neighbourhood<'_, V>, support: f64, out: &mut [A], init: I, pair: P)
where
    V: Vector,
    A: Send,
    I: Fn(usize) -> A + Sync,
    P: Fn(usize, Neighbour<V>, &mut A) + Sync,
{
    let body = |(i, slot): (usize, &mut A)| {
        let mut acc = init(i);
        let xi = nb.x[i];
        let hi = nb.h[i];
        nb.grid.for_each_neighbour(xi, |j, x_ij, r2| {
            let h = 0.5 * (hi + nb.h[j]);
            let rmax = support * h;
            if r2 <= rmax * rmax {
                pair(i, Neighbour { j, x_ij, r2, h }, &mut acc);
            }
        });
        *slot = acc;
    };
    if out.len() < PARALLEL_THRESHOLD {
        out.iter_mut().enumerate().for_each(body);
    } else {
        out.par_iter_mut().enumerate().with_min_len(64).for_each(body);
    }
}
