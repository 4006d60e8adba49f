//! The stencil walk of the cell list: the candidate runs of a target, its neighbours, the
//! particles near a box.

use super::{CellGrid, SUBDIVISION};
use crate::vector::Vector;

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

impl<V: Vector> CellGrid<V> {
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
