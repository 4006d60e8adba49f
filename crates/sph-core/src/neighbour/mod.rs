//! Cell-linked-list neighbour search with optional periodicity per axis.
//!
//! Cells are at least half a search radius wide ([`SUBDIVISION`] cells per radius), so the
//! neighbours of a particle lie in the 5^d cells around its own; the rows of that stencil
//! are trimmed to the cells the search sphere actually reaches, which in 3D halves the
//! candidates the distance test rejects compared with 3^d cells one radius wide. Entries are stored in cell order (a counting sort), with a copy
//! of the positions in that order so the distance test streams through memory. The build
//! reuses its buffers: once warm it allocates nothing. Iteration order is fixed by the cell
//! order and the (stable) sort, so sums over neighbours give the same bits on any number of
//! threads. Docs page `neighbours.md`.

mod domain;
mod frame;
#[cfg(test)]
mod tests;
mod walk;

pub use domain::Domain;
pub use frame::GridFrame;

use crate::error::{Result, SphError};
use crate::vector::Vector;
use rayon::prelude::*;

/// Cells per search radius along each axis. Two cells per radius give a 5^d stencil whose
/// trimmed rows cover about 0.58 (3D) / 0.69 (2D) of the volume of the 3^d stencil of
/// radius-wide cells: fewer candidates fail the distance test, which was half the pair
/// pass in 3D.
///
/// Explained in [docs: neighbours.md §3](sph-docs:neighbours.html#3-storage-and-speed).
pub const SUBDIVISION: usize = 2;

/// Entries past the end of [`CellGrid::sorted_component`] and [`CellGrid::cell_order_padded`],
/// so that a chunked reader of a run never reads out of bounds.
///
/// Explained in [docs: neighbours.md §3](sph-docs:neighbours.html#3-storage-and-speed).
pub const RUN_PADDING: usize = 4;

/// Particles per rayon job of the cell list's per-particle passes (bounding box, cells).
/// Below it the build runs on one thread: at the 2D peer's 22,000 particles (fluid and
/// ghosts) a build split over two threads took 0.34–0.44 ms against 0.25–0.37 ms on one
/// (the sorted arrays then move between the cores' caches; `cargo xtask profile 2d-peer
/// --threads 2`, the neighbours phase, with 8192 here and below).
const BUILD_CHUNK: usize = 1 << 16;

/// Particles per job of the build's per-particle passes over `n`: all of them below
/// [`BUILD_CHUNK`], else an equal share per thread (chunks of `BUILD_CHUNK` left 10^5
/// particles split 65:35 on two threads). Each pass is exact in any split (a minimum and a
/// maximum, a cell per particle), so the share may follow the thread count.
fn build_chunk(n: usize) -> usize {
    if n <= BUILD_CHUNK { n.max(1) } else { n.div_ceil(rayon::current_num_threads().max(1)) }
}

/// Bounding box of `x` (NaN components are ignored, as `f64::min` would; an infinite one
/// makes the box infinite). A compare-and-select per component, which packs, where
/// `f64::min`'s NaN rule costs a compare and a blend more; in parallel above [`BUILD_CHUNK`]
/// ([`build_chunk`]).
fn bounding_box<V: Vector>(x: &[V]) -> ([f64; 3], [f64; 3]) {
    let chunk_box = |xs: &[V]| {
        // Four running boxes, one per lane: a single one is a chain of dependent selects
        // (2D at 10^5 particles: 0.15 ms a build, where the lanes' independent chains pack).
        // The minimum and maximum are exact in any order, so the box is the same.
        let (mut lo, mut hi) = ([[f64::INFINITY; 4]; 3], [[f64::NEG_INFINITY; 4]; 3]);
        let (quads, tail) = xs.as_chunks::<4>();
        for q in quads {
            for a in 0..V::DIM {
                for l in 0..4 {
                    let c = q[l].get(a);
                    lo[a][l] = if c < lo[a][l] { c } else { lo[a][l] };
                    hi[a][l] = if c > hi[a][l] { c } else { hi[a][l] };
                }
            }
        }
        for p in tail {
            for a in 0..V::DIM {
                let c = p.get(a);
                lo[a][0] = if c < lo[a][0] { c } else { lo[a][0] };
                hi[a][0] = if c > hi[a][0] { c } else { hi[a][0] };
            }
        }
        let lanes = |m: [f64; 4], f: fn(f64, f64) -> f64| f(f(m[0], m[1]), f(m[2], m[3]));
        (core::array::from_fn(|a| lanes(lo[a], f64::min)), core::array::from_fn(|a| lanes(hi[a], f64::max)))
    };
    let merge = |(l1, h1): ([f64; 3], [f64; 3]), (l2, h2): ([f64; 3], [f64; 3])| {
        (core::array::from_fn(|a| l1[a].min(l2[a])), core::array::from_fn(|a| h1[a].max(h2[a])))
    };
    if x.len() <= BUILD_CHUNK {
        return chunk_box(x);
    }
    x.par_chunks(build_chunk(x.len())).map(chunk_box).reduce(|| ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]), merge)
}

/// Below this many particles the counting sort runs as one part (thread start-up and the
/// moves between the cores' caches dominate; see [`BUILD_CHUNK`]). It was 2^16; at 2^12 the
/// neighbour phase of the 2D dam break on two threads went 0.058 → 0.050 ms a step at 10^4
/// particles and 0.125 → 0.113 ms at 2 · 10^4 (`cargo xtask profile 2d-1e4 | 2d-peer
/// --threads 2`, three alternating runs each, 2026-12-24); the sort's result does not
/// depend on the parts.
const PARALLEL_SORT_MIN: usize = 1 << 12;

/// Most parts of the parallel counting sort (each keeps one count per cell).
const MAX_SORT_PARTS: usize = 16;

/// A slice that parallel jobs write at disjoint indices (the counting sort's scatter).
struct DisjointWrites<T> {
    ptr: *mut T,
    len: usize,
}

// SAFETY: the jobs only write through it, at indices no two jobs share (the caller's
// contract on `write`), and the borrow it came from outlives them.
unsafe impl<T: Send> Sync for DisjointWrites<T> {}

impl<T> DisjointWrites<T> {
    fn new(s: &mut [T]) -> Self {
        Self { ptr: s.as_mut_ptr(), len: s.len() }
    }

    /// Writes `v` at `k` (ignored past the end).
    ///
    /// # Safety
    /// No other job may write or read index `k` while the slice is shared.
    #[inline(always)]
    unsafe fn write(&self, k: usize, v: T) {
        if k < self.len {
            // SAFETY: in bounds (checked above); no other job touches index k (the caller).
            unsafe { self.ptr.add(k).write(v) };
        }
    }
}

/// The outputs of the counting sort's scatter.
struct SortOutputs<V> {
    entries: DisjointWrites<u32>,
    positions: DisjointWrites<u32>,
    sorted_x: DisjointWrites<V>,
    components: [DisjointWrites<f64>; 3],
}

/// Upper bound on the number of cells, relative to the particle count (plus a floor), so a
/// runaway particle gives an error instead of an enormous allocation.
const CELLS_PER_PARTICLE_LIMIT: u64 = 64;
const CELL_FLOOR: u64 = 1 << 20;

/// A cell-linked list over a particle set.
///
/// Derivation: [docs: neighbours.md §1](sph-docs:neighbours.html#1-cells-at-least-one-support-wide).
#[derive(Clone, Debug, Default)]
pub struct CellGrid<V: Vector> {
    radius: f64,
    origin: [f64; 3],
    inv_cell: [f64; 3],
    /// `1 / inv_cell` (0 on the axes beyond the dimension).
    cell_size: [f64; 3],
    dims: [usize; 3],
    lengths: [f64; 3],
    periodic: [bool; 3],
    cell_start: Vec<u32>,
    sorted_x: Vec<V>,
    /// `sorted_x` component-wise, padded with [`RUN_PADDING`] zeros.
    sorted_components: [Vec<f64>; 3],
    /// The cell order, padded with [`RUN_PADDING`] zeros.
    entries_padded: Vec<u32>,
    /// The inverse of the cell order: where particle `k` sits in it.
    positions: Vec<u32>,
    cell_of: Vec<u32>,
    counts: Vec<u32>,
}

impl<V: Vector> CellGrid<V> {
    /// An empty grid; call [`CellGrid::build`].
    pub fn new() -> Self {
        Self::default()
    }

    /// The search radius the grid was built for.
    pub fn radius(&self) -> f64 {
        self.radius
    }
    /// Number of cells per axis.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }
    /// Particle indices in cell order (a permutation of `0..n`).
    pub fn cell_order(&self) -> &[u32] {
        &self.entries_padded[..self.sorted_x.len()]
    }

    /// Where each particle sits in [`CellGrid::cell_order`] (its inverse permutation).
    pub fn positions(&self) -> &[u32] {
        &self.positions
    }

    /// Whether some axis is periodic.
    pub fn has_periodic_axis(&self) -> bool {
        self.periodic.iter().any(|&p| p)
    }

    /// Cell layers along the last axis (z in 3D, y in 2D, x in 1D): the slowest index of the
    /// cell order, so that the entries of layers `a..b` are one run of it.
    pub fn layers(&self) -> usize {
        if self.sorted_x.is_empty() { 0 } else { self.dims[V::DIM - 1] }
    }

    /// The layer (see [`CellGrid::layers`]) of the cell a particle at `x` falls in.
    pub fn layer_of(&self, x: V) -> usize {
        self.axis_cell(V::DIM - 1, x.get(V::DIM - 1))
    }

    /// Where layer `layer` (see [`CellGrid::layers`]) starts in the cell order; `layers()`
    /// (or more) gives its length.
    pub fn layer_start(&self, layer: usize) -> usize {
        let per: usize = self.dims[..V::DIM - 1].iter().product();
        let cell = (layer.min(self.layers()) * per).min(self.cell_start.len().saturating_sub(1));
        self.cell_start.get(cell).map_or(0, |&s| s as usize)
    }

    /// Builds the cell list for positions `x` and search radius `radius` (> 0).
    pub fn build(&mut self, x: &[V], radius: f64, domain: &Domain) -> Result<()> {
        self.build_in(x, radius, domain, GridFrame::OWN)
    }

    /// [`CellGrid::build`] in a given frame: the cells counted from `frame.origin` (on the
    /// axes that are not periodic) rather than from the bounding box of `x`, and, within a
    /// cell, the particles ordered by `frame.groups` before their index. A part of a larger
    /// set built in the whole set's frame lists every neighbour of its particles in the
    /// order the whole set's grid does (what a rank of a distributed run needs).
    ///
    /// Explained in [docs: distributed.md §2](sph-docs:distributed.html#2-one-order-for-every-sum).
    pub fn build_in(&mut self, x: &[V], radius: f64, domain: &Domain, frame: GridFrame<'_>) -> Result<()> {
        if x.is_empty() && radius == 0.0 {
            // No particle, so no smoothing length and no radius: a rank of a distributed
            // run that holds nothing for a while (it owns no layer). One empty cell, which
            // no walk visits.
            self.radius = 0.0;
            (self.origin, self.inv_cell, self.cell_size, self.lengths) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
            (self.dims, self.periodic) = ([1; 3], [false; 3]);
            self.cell_of.clear();
            self.counting_sort(x, 1);
            return Ok(());
        }
        if !(radius.is_finite() && radius > 0.0) {
            return Err(SphError::InvalidParameter {
                name: "search radius",
                value: radius,
                reason: "must be finite and > 0",
            });
        }
        self.radius = radius;
        let n = x.len();
        // Bounding box of the non-periodic axes.
        let (mut lo, hi) = bounding_box(x);
        if let Some(origin) = frame.origin {
            lo = core::array::from_fn(|a| if origin[a] < lo[a] { origin[a] } else { lo[a] });
        }
        let groups = frame.checked_groups(n)?;
        let mut total: u64 = 1;
        for a in 0..3 {
            if a >= V::DIM {
                self.dims[a] = 1;
                self.origin[a] = 0.0;
                self.inv_cell[a] = 0.0;
                self.periodic[a] = false;
                self.lengths[a] = 0.0;
                continue;
            }
            if let Some((plo, phi)) = domain.periodic[a] {
                let l = phi - plo;
                if (l / radius).floor() < 3.0 {
                    return Err(SphError::PeriodicBoxTooSmall { axis: a, length: l, support: radius });
                }
                // At least 3·SUBDIVISION ≥ 2·SUBDIVISION + 1 cells: no stencil visits a cell twice.
                let nc = (SUBDIVISION as f64 * l / radius).floor();
                self.dims[a] = nc as usize;
                self.origin[a] = plo;
                self.inv_cell[a] = nc / l;
                self.periodic[a] = true;
                self.lengths[a] = l;
            } else {
                if n > 0 && !(lo[a].is_finite() && hi[a].is_finite()) {
                    return Err(SphError::DomainTooSparse { cells: u64::MAX, limit: 0, extent: vec![f64::INFINITY] });
                }
                let (l0, h0) = if n == 0 { (0.0, 0.0) } else { (lo[a], hi[a]) };
                let inv = SUBDIVISION as f64 / radius;
                let nc = ((h0 - l0) * inv).floor() + 1.0;
                self.dims[a] = nc.min(u32::MAX as f64) as usize;
                self.origin[a] = l0;
                self.inv_cell[a] = inv;
                self.periodic[a] = false;
                self.lengths[a] = 0.0;
            }
            total = total.saturating_mul(self.dims[a] as u64);
        }
        // The limit is on cells one radius wide: the subdivision does not make a domain
        // that was accepted before too sparse.
        let sub = (SUBDIVISION as u64).pow(V::DIM as u32);
        let limit = CELL_FLOOR.max(CELLS_PER_PARTICLE_LIMIT * n as u64).saturating_mul(sub);
        if total > limit {
            return Err(SphError::DomainTooSparse {
                cells: total,
                limit,
                extent: (0..V::DIM).map(|a| hi[a] - lo[a]).collect(),
            });
        }
        let ncells = total as usize;
        self.cell_size = core::array::from_fn(|a| if a < V::DIM { 1.0 / self.inv_cell[a] } else { 0.0 });

        // Cell of every particle, in parallel.
        self.cell_of.resize(n, 0);
        let mut cell_of = core::mem::take(&mut self.cell_of);
        let grid = &*self;
        let chunk = build_chunk(n);
        cell_of.par_chunks_mut(chunk).zip(x.par_chunks(chunk)).for_each(|(cs, ps)| {
            for (c, p) in cs.iter_mut().zip(ps) {
                *c = grid.cell_index(*p) as u32;
            }
        });
        self.cell_of = cell_of;

        match groups {
            None => self.counting_sort(x, ncells),
            Some((group, count)) => {
                // Sorted by (cell, group), then each cell starts where its first group does.
                let g = count as usize;
                if ncells.checked_mul(g).is_none_or(|b| b >= u32::MAX as usize) {
                    return Err(SphError::DomainTooSparse {
                        cells: total,
                        limit: u32::MAX as u64 / g as u64,
                        extent: vec![],
                    });
                }
                for (c, &k) in self.cell_of.iter_mut().zip(group) {
                    *c = *c * count as u32 + k as u32;
                }
                self.counting_sort(x, ncells * g);
                for c in 0..=ncells {
                    self.cell_start[c] = self.cell_start[c * g];
                }
                self.cell_start.truncate(ncells + 1);
                for c in &mut self.cell_of {
                    *c /= count as u32;
                }
            }
        }
        Ok(())
    }

    /// The stable counting sort of the particles by cell: `cell_start`, the cell order, and
    /// the sorted positions (whole and component-wise, padded).
    ///
    /// A stable sort has one result, so splitting it changes nothing: each of `parts`
    /// consecutive index ranges counts its cells in parallel; in every cell, a part's slots
    /// follow those of the parts before it (the one serial pass, over the cells); then the
    /// parts write their particles to those slots in parallel, in index order. The result
    /// is bitwise the same for any number of threads (test
    /// `neighbour::tests::parallel_counting_sort_matches_the_serial_one`).
    fn counting_sort(&mut self, x: &[V], ncells: usize) {
        let n = x.len();
        let parts = if n < PARALLEL_SORT_MIN { 1 } else { rayon::current_num_threads().clamp(1, MAX_SORT_PARTS) };
        let len = n.div_ceil(parts).max(1);
        let parts = n.div_ceil(len).max(1);
        self.counts.resize(parts * ncells, 0);
        self.counts.par_chunks_mut(ncells).zip(self.cell_of.par_chunks(len)).for_each(|(counts, cells)| {
            counts.fill(0);
            for &c in cells {
                // c < ncells (cell_index clamps every axis to the grid).
                if let Some(k) = counts.get_mut(c as usize) {
                    *k += 1;
                }
            }
        });
        // Where each part's slots in each cell start (in place of its count).
        self.cell_start.resize(ncells + 1, 0);
        let mut next = 0u32;
        for c in 0..ncells {
            self.cell_start[c] = next;
            for p in 0..parts {
                let k = &mut self.counts[p * ncells + c];
                let count = *k;
                *k = next;
                next += count;
            }
        }
        self.cell_start[ncells] = next;

        self.sorted_x.resize(n, V::zero());
        self.positions.resize(n, 0);
        self.entries_padded.resize(n + RUN_PADDING, 0);
        self.entries_padded[n..].fill(0);
        for a in 0..3 {
            let c = &mut self.sorted_components[a];
            if a < V::DIM {
                c.resize(n + RUN_PADDING, 0.0);
                c[n..].fill(0.0);
            } else {
                c.clear();
            }
        }
        let out = SortOutputs {
            entries: DisjointWrites::new(&mut self.entries_padded[..n]),
            positions: DisjointWrites::new(&mut self.positions),
            sorted_x: DisjointWrites::new(&mut self.sorted_x),
            components: [0, 1, 2].map(|a| {
                let c = &mut self.sorted_components[a];
                let m = c.len().min(n);
                DisjointWrites::new(&mut c[..m])
            }),
        };
        self.counts.par_chunks_mut(ncells).zip(self.cell_of.par_chunks(len)).enumerate().for_each(
            |(p, (slots, cells))| {
                for (k, &c) in (p * len..).zip(cells) {
                    let Some(slot) = slots.get_mut(c as usize) else { continue };
                    let at = *slot as usize;
                    *slot += 1;
                    let xk = x[k];
                    // SAFETY: the slots of the parts are disjoint (the pass above gave each
                    // part and cell its own range of `count` slots, all below n), and each
                    // slot is written once: no two jobs write the same entry; `positions[k]`
                    // is written only by the part that holds particle k.
                    unsafe {
                        out.entries.write(at, k as u32);
                        out.positions.write(k, at as u32);
                        out.sorted_x.write(at, xk);
                        for a in 0..V::DIM {
                            out.components[a].write(at, xk.get(a));
                        }
                    }
                }
            },
        );
    }

    #[inline(always)]
    fn axis_cell(&self, a: usize, c: f64) -> usize {
        // Clamp: positions exactly on the upper periodic bound, or rounding at the edge. For
        // k ≥ 0 the truncating cast is ⌊k⌋; the library call `floor` is not needed.
        let k = (c - self.origin[a]) * self.inv_cell[a];
        let last = self.dims[a].saturating_sub(1);
        // Clamped first (NaN to 0), so the conversion needs no range checks.
        let k = k.max(0.0).min(last as f64);
        // SAFETY: k is finite and within [0, last], which usize represents.
        unsafe { k.to_int_unchecked::<usize>() }
    }

    #[inline(always)]
    fn cell_index(&self, p: V) -> usize {
        let mut idx = 0;
        let mut stride = 1;
        for a in 0..V::DIM {
            idx += self.axis_cell(a, p.get(a)) * stride;
            stride *= self.dims[a];
        }
        idx
    }
    /// Positions in cell order (entry `k` is particle [`CellGrid::cell_order`]`[k]`).
    pub fn sorted_x(&self) -> &[V] {
        &self.sorted_x
    }

    /// Component `axis` (< the dimension) of [`CellGrid::sorted_x`], followed by
    /// [`RUN_PADDING`] zeros, so that a run can be read in whole chunks of up to
    /// [`RUN_PADDING`] entries (the reader masks the entries past the run's end).
    pub fn sorted_component(&self, axis: usize) -> &[f64] {
        &self.sorted_components[axis]
    }

    /// [`CellGrid::cell_order`] followed by [`RUN_PADDING`] zeros (as
    /// [`CellGrid::sorted_component`]).
    pub fn cell_order_padded(&self) -> &[u32] {
        &self.entries_padded
    }
}
