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

use crate::error::{Result, SphError};
use crate::vector::Vector;
use rayon::prelude::*;

/// The simulation box: per-axis periodicity and reflecting planes.
///
/// Derivation: [docs: neighbours.md §2](sph-docs:neighbours.html#2-periodic-images).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain {
    /// `Some((lo, hi))` makes the axis periodic on `[lo, hi)`.
    pub periodic: [Option<(f64, f64)>; 3],
    /// `Some(c)` puts a reflecting plane at `x_a = c`: a particle that crosses below it is
    /// mirrored back (`x_a → 2c − x_a`) and its velocity component reversed. This is the
    /// axis `r = 0` of axisymmetric runs; it is not a wall (no ghosts, no forces).
    pub mirror_below: [Option<f64>; 3],
}

impl Domain {
    /// No periodic axis, no reflecting plane.
    pub const OPEN: Domain = Domain { periodic: [None; 3], mirror_below: [None; 3] };

    /// Adds a reflecting plane at `x_axis = at` (see [`Domain::mirror_below`]).
    pub fn with_mirror_below(mut self, axis: usize, at: f64) -> Result<Self> {
        if !at.is_finite() {
            return Err(SphError::InvalidParameter { name: "mirror plane", value: at, reason: "must be finite" });
        }
        self.mirror_below[axis] = Some(at);
        Ok(self)
    }

    /// Mirrors `x` back across every reflecting plane it crossed, reversing the matching
    /// components of each velocity in `vs`.
    #[inline]
    pub fn reflect<V: Vector>(&self, x: &mut V, vs: &mut [&mut V]) {
        for a in 0..V::DIM {
            if let Some(c) = self.mirror_below[a] {
                let xa = x.get(a);
                if xa < c {
                    x.set(a, 2.0 * c - xa);
                    for v in vs.iter_mut() {
                        let va = v.get(a);
                        v.set(a, -va);
                    }
                }
            }
        }
    }

    /// Every axis of `V` periodic on `[lo, hi)`.
    pub fn periodic_box<V: Vector>(lo: V, hi: V) -> Result<Self> {
        let mut d = Domain::OPEN;
        for a in 0..V::DIM {
            d = d.with_periodic_axis(a, lo.get(a), hi.get(a))?;
        }
        Ok(d)
    }

    /// Makes axis `axis` periodic on `[lo, hi)`.
    pub fn with_periodic_axis(mut self, axis: usize, lo: f64, hi: f64) -> Result<Self> {
        if !(lo.is_finite() && hi.is_finite() && hi > lo) {
            return Err(SphError::InvalidParameter {
                name: "periodic box",
                value: hi - lo,
                reason: "needs finite bounds with hi > lo",
            });
        }
        self.periodic[axis] = Some((lo, hi));
        Ok(self)
    }

    /// Wraps a position into the periodic box.
    #[inline]
    pub fn wrap<V: Vector>(&self, mut x: V) -> V {
        for a in 0..V::DIM {
            if let Some((lo, hi)) = self.periodic[a] {
                let l = hi - lo;
                let mut c = x.get(a);
                if c < lo || c >= hi {
                    c = lo + (c - lo).rem_euclid(l);
                    if c >= hi {
                        c = lo;
                    }
                    x.set(a, c);
                }
            }
        }
        x
    }

    /// Minimum-image separation `a − b`.
    #[inline]
    pub fn separation<V: Vector>(&self, a: V, b: V) -> V {
        let mut d = a - b;
        for ax in 0..V::DIM {
            if let Some((lo, hi)) = self.periodic[ax] {
                let l = hi - lo;
                let c = d.get(ax);
                d.set(ax, c - l * (c / l).round());
            }
        }
        d
    }
}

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

/// One target's view of the stencil: its cell, its position within the cell (cell units),
/// the squared gaps to the columns of a row, and the trim radius.
struct Stencil {
    c: [usize; 3],
    t: [f64; 3],
    gx2: [f64; 2 * SUBDIVISION + 1],
    r: f64,
    r2: f64,
}

/// Relative slack on the radius when trimming the stencil, so that rounding in the cell
/// geometry can only add a cell (whose candidates the distance test rejects), never drop one.
const TRIM_SLACK: f64 = 1e-9;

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
/// moves between the cores' caches dominate; see [`BUILD_CHUNK`]).
const PARALLEL_SORT_MIN: usize = 1 << 16;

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

    /// Where layer `layer` (see [`CellGrid::layers`]) starts in the cell order; `layers()`
    /// (or more) gives its length.
    pub fn layer_start(&self, layer: usize) -> usize {
        let per: usize = self.dims[..V::DIM - 1].iter().product();
        let cell = (layer.min(self.layers()) * per).min(self.cell_start.len().saturating_sub(1));
        self.cell_start.get(cell).map_or(0, |&s| s as usize)
    }

    /// Builds the cell list for positions `x` and search radius `radius` (> 0).
    pub fn build(&mut self, x: &[V], radius: f64, domain: &Domain) -> Result<()> {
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
        let (lo, hi) = bounding_box(x);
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

        self.counting_sort(x, ncells);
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

    /// Calls `f(j, x_ij, r²)` for every indexed particle `j` with `|x_i − x_j| ≤ radius`
    /// (periodic images included, `x_ij = x_i − x_j` of the nearest image), in a fixed
    /// order. The point itself is included when it is indexed (`r² = 0`).
    #[inline(always)]
    pub fn for_each_neighbour(&self, xi: V, mut f: impl FnMut(usize, V, f64)) {
        let r2max = self.radius * self.radius;
        self.for_each_range(xi, |s, e, shift| self.scan(s, e, xi, shift, r2max, &mut f));
    }

    /// Calls `f(start, end, shift)` for every run `start..end` of [`CellGrid::sorted_x`] /
    /// [`CellGrid::cell_order`] entries in the cells around `xi` that the sphere of the
    /// search radius can reach, in a fixed order; `shift` is the periodic image offset to add
    /// to those positions. The stencil is the (2·[`SUBDIVISION`] + 1)^d cells around `xi`'s
    /// own; a row (fixed y, z cells) is skipped when its nearest point is farther than the
    /// radius, and along x it is cut to the cells within the sphere's chord at that row. The
    /// cells of a row are contiguous in memory and come as one run unless the row wraps a
    /// periodic x axis. This is the candidate stream of [`crate::gather::gather`], which
    /// filters it by distance in blocks without branches.
    #[inline(always)]
    pub fn for_each_range(&self, xi: V, f: impl FnMut(usize, usize, V)) {
        self.walk_stencil::<false>(xi, |_, _| true, f);
    }

    /// As [`CellGrid::for_each_range`], but each row before `xi`'s own (lower z, or the same
    /// z and lower y), whose entries all come before `xi`'s cell in the cell order, only when
    /// `behind(start, end)` is true for the entries `start..end` of its untrimmed cells. The
    /// pass that visits each pair once ([`crate::pairs_once`]) needs those rows only for
    /// their ghosts, and a prefix count of ghosts tells it whether there are any before the
    /// row is trimmed. With a periodic axis every row is visited.
    #[inline(always)]
    pub fn for_each_range_ahead(&self, xi: V, behind: impl Fn(usize, usize) -> bool, f: impl FnMut(usize, usize, V)) {
        self.walk_stencil::<true>(xi, behind, f);
    }

    /// `INTERIOR_COPY`: whether to walk interior targets with the copy that has no wrap or
    /// bounds logic. Only the lane passes' candidate runs (`for_each_range_ahead`, through
    /// `Runs::collect`) ask for it: the walk is inlined into each of its callers, and a
    /// second copy in every scalar gather as well made the test binaries' build 26% longer
    /// (sph-core's, 130 → 162 s) for passes whose stencil walk is not their cost.
    #[inline(always)]
    fn walk_stencil<const INTERIOR_COPY: bool>(
        &self,
        xi: V,
        behind: impl Fn(usize, usize) -> bool,
        f: impl FnMut(usize, usize, V),
    ) {
        const S: isize = SUBDIVISION as isize;
        let r = self.radius * (1.0 + TRIM_SLACK);
        // Own cell and the position within it (in cell units, clamped to the cell so that a
        // point outside the grid sees gaps no larger than the true ones).
        let mut c = [0usize; 3];
        let mut t = [0.0f64; 3];
        for a in 0..V::DIM {
            c[a] = self.axis_cell(a, xi.get(a));
            let u = (xi.get(a) - self.origin[a]) * self.inv_cell[a];
            t[a] = (u - c[a] as f64).clamp(0.0, 1.0);
        }
        let mut st = Stencil { c, t, gx2: [0.0; 2 * SUBDIVISION + 1], r, r2: r * r };
        // Squared gaps to the columns ox = −S..=S of a row (index ox + S).
        st.gx2 = core::array::from_fn(|k| {
            let g = self.gap(&st, 0, k as isize - S);
            g * g
        });
        // Most targets lie at least the stencil's reach inside a grid with no periodic axis:
        // their rows need no wrap or bounds logic (the same runs, with less work).
        let interior = !self.periodic.iter().any(|&p| p)
            && (0..V::DIM).all(|a| c[a] >= SUBDIVISION && c[a] + SUBDIVISION < self.dims[a]);
        if INTERIOR_COPY && interior {
            self.walk_rows::<true>(&st, behind, f);
        } else {
            self.walk_rows::<false>(&st, behind, f);
        }
    }

    /// Distance from the stencil's point to the cells at offset `o` along axis `a` (0 for
    /// its own).
    #[inline(always)]
    fn gap(&self, st: &Stencil, a: usize, o: isize) -> f64 {
        if o == 0 {
            return 0.0; // (also the axes beyond V::DIM, whose inv_cell is 0)
        }
        let t = st.t[a];
        let cells = if o > 0 { o as f64 - t } else { (-o - 1) as f64 + t };
        // A product, not a division: the gap may be an ulp off the quotient, which the
        // trim's slack (TRIM_SLACK) absorbs, so no run with a candidate is dropped.
        cells * self.cell_size[a]
    }

    /// The rows of [`CellGrid::walk_stencil`]; `INTERIOR`: every cell of the stencil is in
    /// the grid and no axis is periodic (checked by the caller), so no row wraps or is cut
    /// by the grid's edge.
    #[inline(always)]
    fn walk_rows<const INTERIOR: bool>(
        &self,
        st: &Stencil,
        behind: impl Fn(usize, usize) -> bool,
        mut f: impl FnMut(usize, usize, V),
    ) {
        const S: isize = SUBDIVISION as isize;
        let (c, r, r2) = (st.c, st.r, st.r2);
        let cell = |a: usize, o: isize| -> Option<(usize, f64)> {
            if INTERIOR { Some(((c[a] as isize + o) as usize, 0.0)) } else { self.neighbour_cell(a, c[a], o) }
        };
        let span = |a: usize| -> (isize, isize) { if a < V::DIM { (-S, S) } else { (0, 0) } };
        let (z0, z1) = span(2);
        let (y0, y1) = span(1);
        let nx = self.dims[0];
        let cx = c[0];
        let periodic = !INTERIOR && self.periodic.iter().any(|&p| p);
        // Whether the row of cells (cz, cy) before xi's own is wanted, from its untrimmed
        // cells' entries (`get`, not indexing: for `for_each_range` the test is dead code).
        let wanted = |cz: usize, cy: usize| {
            let row = (cz * self.dims[1] + cy) * nx;
            let (a, b) = (row + cx.saturating_sub(SUBDIVISION), row + (cx + SUBDIVISION + 1).min(nx));
            let entry = |k: usize| self.cell_start.get(k).map_or(0, |&e| e as usize);
            periodic || behind(entry(a), entry(b))
        };
        for oz in z0..=z1 {
            let gz = self.gap(st, 2, oz);
            if gz > r {
                continue;
            }
            let Some((cz, sz)) = cell(2, oz) else { continue };
            for oy in y0..=y1 {
                let gy = self.gap(st, 1, oy);
                let rest = r2 - gz * gz - gy * gy;
                if rest < 0.0 {
                    continue;
                }
                let Some((cy, sy)) = cell(1, oy) else { continue };
                if (oz < 0 || oz == 0 && oy < 0) && !wanted(cz, cy) {
                    continue;
                }
                // The columns of this row within the sphere: those whose gap along x is
                // within the chord, `gx² ≤ rest`. The gaps grow away from xi's own column,
                // so each side's count is its reach (branch-free; no square root).
                let (mut left, mut right) = (0, 0);
                for o in 0..SUBDIVISION {
                    left += isize::from(st.gx2[SUBDIVISION - 1 - o] <= rest);
                    right += isize::from(st.gx2[SUBDIVISION + 1 + o] <= rest);
                }
                let (ox0, ox1) = (-left, right);
                let row = (cz * self.dims[1] + cy) * nx;
                let mut shift = V::zero();
                if V::DIM > 1 {
                    shift.set(1, sy);
                }
                if V::DIM > 2 {
                    shift.set(2, sz);
                }
                let (a, b) = (cx as isize + ox0, cx as isize + ox1);
                if INTERIOR {
                    // Within the grid: a ≥ 0 and b < nx.
                    let (a, b) = (row + a as usize, row + b as usize + 1);
                    f(self.cell_start[a] as usize, self.cell_start[b] as usize, shift);
                } else if a >= 0 && b < nx as isize || !self.periodic[0] {
                    // Contiguous along x: one range (clamped to the grid when not periodic).
                    let a = a.max(0) as usize;
                    let b = b.min(nx as isize - 1);
                    if b < a as isize {
                        continue;
                    }
                    f(self.cell_start[row + a] as usize, self.cell_start[row + b as usize + 1] as usize, shift);
                } else {
                    for ox in ox0..=ox1 {
                        let Some((ccx, sx)) = self.neighbour_cell(0, cx, ox) else { continue };
                        let mut sh = shift;
                        sh.set(0, sx);
                        f(self.cell_start[row + ccx] as usize, self.cell_start[row + ccx + 1] as usize, sh);
                    }
                }
            }
        }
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

    /// Calls `f(j)` for every indexed particle in the cells that overlap the box
    /// `[lo, hi]` (clamped to the grid); the caller does the exact test. Costs the cells and
    /// particles near the box, not the whole set: used to find the particles near a wall.
    pub fn for_each_in_box(&self, lo: V, hi: V, mut f: impl FnMut(usize)) {
        if self.sorted_x.is_empty() {
            return;
        }
        let mut c0 = [0usize; 3];
        let mut c1 = [0usize; 3];
        for a in 0..V::DIM {
            let (l, h) = (lo.get(a), hi.get(a));
            if self.periodic[a] && h - l >= self.lengths[a] {
                c0[a] = 0;
                c1[a] = self.dims[a] - 1;
            } else {
                c0[a] = self.axis_cell(a, l);
                c1[a] = self.axis_cell(a, h);
                if c1[a] < c0[a] {
                    // A box that wraps a periodic axis: scan the whole axis (rare, cheap).
                    c0[a] = 0;
                    c1[a] = self.dims[a] - 1;
                }
            }
        }
        for cz in c0[2]..=c1[2] {
            for cy in c0[1]..=c1[1] {
                let row = (cz * self.dims[1] + cy) * self.dims[0];
                let (s, e) = (self.cell_start[row + c0[0]] as usize, self.cell_start[row + c1[0] + 1] as usize);
                for &j in &self.cell_order()[s..e] {
                    f(j as usize);
                }
            }
        }
    }

    #[inline(always)]
    fn scan(&self, s: usize, e: usize, xi: V, shift: V, r2max: f64, f: &mut impl FnMut(usize, V, f64)) {
        let xs = &self.sorted_x[s..e];
        let js = &self.cell_order()[s..e];
        for (xj, &j) in xs.iter().zip(js) {
            let d = xi - (*xj + shift);
            let r2 = d.norm2();
            if r2 <= r2max {
                f(j as usize, d, r2);
            }
        }
    }

    /// Neighbour cell along axis `a` at offset `o`, with the image shift to add to the
    /// neighbour's position (`±L` when the offset wraps a periodic axis).
    #[inline(always)]
    fn neighbour_cell(&self, a: usize, c: usize, o: isize) -> Option<(usize, f64)> {
        let n = self.dims[a] as isize;
        let k = c as isize + o;
        if k >= 0 && k < n {
            Some((k as usize, 0.0))
        } else if self.periodic[a] {
            if k < 0 { Some(((k + n) as usize, -self.lengths[a])) } else { Some(((k - n) as usize, self.lengths[a])) }
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    /// The parallel counting sort (one part per thread above `PARALLEL_SORT_MIN`) gives the
    /// stable order of a reference sort by cell, and the same bits, on any number of threads.
    #[test]
    fn parallel_counting_sort_matches_the_serial_one() {
        // A scrambled cloud (a fixed linear congruential sequence), larger than the serial
        // threshold, with many particles per cell so that the stable order matters.
        let n = 3 * PARALLEL_SORT_MIN + 17;
        let mut state = 12345u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let x: Vec<DVec2> = (0..n).map(|_| DVec2::new(3.0 * next(), 2.0 * next())).collect();
        let build = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                let mut g = CellGrid::<DVec2>::new();
                g.build(&x, 0.05, &Domain::OPEN).unwrap();
                g
            })
        };
        let one = build(1);
        let mut reference: Vec<u32> = (0..n as u32).collect();
        reference.sort_by_key(|&k| one.cell_index(x[k as usize]));
        assert_eq!(one.cell_order(), &reference[..]);
        for threads in [2, 3, 5] {
            let g = build(threads);
            assert_eq!(g.cell_order(), one.cell_order(), "{threads} threads");
            assert_eq!(g.cell_start, one.cell_start, "{threads} threads");
            assert_eq!(g.cell_order_padded(), one.cell_order_padded(), "{threads} threads");
            for a in 0..2 {
                let bits = |g: &CellGrid<DVec2>| g.sorted_component(a).iter().map(|c| c.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&g), bits(&one), "{threads} threads, axis {a}");
            }
            let sorted: Vec<DVec2> = g.cell_order().iter().map(|&k| x[k as usize]).collect();
            assert_eq!(g.sorted_x(), &sorted[..]);
        }
        // Each cell's run holds exactly its particles.
        for (c, w) in one.cell_start.windows(2).enumerate() {
            for &k in &one.cell_order()[w[0] as usize..w[1] as usize] {
                assert_eq!(one.cell_index(x[k as usize]), c);
            }
        }
    }

    #[test]
    fn periodic_box_too_small_is_an_error() {
        let d = Domain::periodic_box(DVec2::ZERO, DVec2::ONE).unwrap();
        let mut g = CellGrid::<DVec2>::new();
        let err = g.build(&[DVec2::splat(0.5)], 0.4, &d).unwrap_err();
        assert!(matches!(err, SphError::PeriodicBoxTooSmall { axis: 0, .. }));
    }

    #[test]
    fn finds_periodic_image_across_the_boundary() {
        let d = Domain::periodic_box(DVec2::ZERO, DVec2::ONE).unwrap();
        let x = vec![DVec2::new(0.01, 0.5), DVec2::new(0.99, 0.5), DVec2::new(0.5, 0.5)];
        let mut g = CellGrid::new();
        g.build(&x, 0.1, &d).unwrap();
        let mut found = vec![];
        g.for_each_neighbour(x[0], |j, dx, _| found.push((j, dx)));
        found.sort_by_key(|p| p.0);
        assert_eq!(found.len(), 2);
        assert_eq!(found[1].0, 1);
        assert!((found[1].1.x - 0.02).abs() < 1e-12);
    }

    #[test]
    fn a_particle_below_the_mirror_plane_is_reflected_with_its_velocity() {
        let d = Domain::OPEN.with_mirror_below(0, 0.0).unwrap();
        let (mut x, mut v) = (DVec2::new(-0.1, 0.3), DVec2::new(-2.0, 1.0));
        d.reflect(&mut x, &mut [&mut v]);
        assert_eq!((x, v), (DVec2::new(0.1, 0.3), DVec2::new(2.0, 1.0)));
        let (mut y, mut w) = (DVec2::new(0.2, 0.3), DVec2::new(-2.0, 1.0));
        d.reflect(&mut y, &mut [&mut w]);
        assert_eq!((y, w), (DVec2::new(0.2, 0.3), DVec2::new(-2.0, 1.0)));
    }

    #[test]
    fn runaway_particle_gives_an_error_not_an_allocation() {
        let x = vec![DVec2::ZERO, DVec2::new(1e12, 1e12)];
        let mut g = CellGrid::new();
        assert!(matches!(g.build(&x, 0.1, &Domain::OPEN), Err(SphError::DomainTooSparse { .. })));
    }
}
