//! The first stage of a generation: which fluid particles are within reach of which wall.

use super::{GHOST_CHUNK, GhostChunk, GhostStats, Walls};
use crate::geometry::Projection;
use crate::motion::MotionState;
use sph_core::{Domain, Matrix, Particles, Vector};

/// A near-wall contact of one fluid particle: body, wall and the world-frame projection.
#[derive(Clone, Copy, Debug)]
pub(super) struct Contact<V: Vector> {
    pub(super) particle: u32,
    pub(super) body: u16,
    pub(super) wall: u16,
    pub(super) proj: Projection<V>,
}

/// A wall's box grown by the reach, for the scan.
#[derive(Clone, Copy, Debug)]
pub(super) struct WallBox<V> {
    body: u16,
    wall: u16,
    lo: V,
    hi: V,
}

impl<V: Vector> Walls<V> {
    /// The contacts of the fluid with the walls: with few walls ([`super::SCAN_MAX_WALLS`]) only
    /// the walls' grown boxes here (each chunk scans its particles against them in
    /// [`Walls::scan_contacts`]), otherwise every contact, from a cell list over the fluid,
    /// dealt to the chunks of their particles. Returns whether the chunks scan.
    pub(super) fn find_contacts(
        &mut self,
        particles: &Particles<V>,
        h_max: f64,
        chunks_used: &mut [GhostChunk<V>],
    ) -> sph_core::Result<bool> {
        let nf = particles.n_fluid();
        let reach = self.support * h_max;
        let n_walls: usize = self.bodies.iter().map(|b| b.walls.len()).sum();
        let scan = n_walls <= self.scan_max_walls;
        if scan {
            // Each wall's box grown by the reach, and a little more: a foot point may lie a
            // tolerance (1e-12 of the wall's length) past the wall's ends, and the frame change
            // rounds; the projection decides exactly.
            self.boxes.clear();
            for (bi, body) in self.bodies.iter().enumerate() {
                for (wi, wall) in body.walls.iter().enumerate() {
                    let (lo, hi) = world_bounds(wall.bounds(), body.motion.reference(), &self.states[bi]);
                    let size = (0..V::DIM).fold(reach, |m, a| m.max(lo.get(a).abs()).max(hi.get(a).abs()));
                    let grow = V::splat(reach + 1e-9 * size);
                    self.boxes.push(WallBox { body: bi as u16, wall: wi as u16, lo: lo - grow, hi: hi + grow });
                }
            }
        } else {
            // Many walls: the fluid near each from a cell list (a superset of the particles
            // within `reach` of the wall, as the scan's box), the contacts sorted by particle
            // and dealt to the chunks. Both searches find the same contacts (test
            // `the_scan_and_the_cell_list_find_the_same_ghosts`).
            self.grid.build(&particles.x[..nf], reach, &Domain::OPEN)?;
            let mut found = core::mem::take(&mut self.found);
            let mut contacts = core::mem::take(&mut self.contacts);
            contacts.clear();
            for (bi, body) in self.bodies.iter().enumerate() {
                let st = self.states[bi];
                for (wi, wall) in body.walls.iter().enumerate() {
                    let (lo, hi) = world_bounds(wall.bounds(), body.motion.reference(), &st);
                    self.grid.for_each_in_box(lo - V::splat(reach), hi + V::splat(reach), |j| found.push(j));
                    for &j in &found {
                        let chunk = &mut chunks_used[j / GHOST_CHUNK];
                        if let Some(c) = self.contact(particles, bi, wi, j, h_max, &mut chunk.stats) {
                            contacts.push(c);
                        }
                    }
                    found.clear();
                }
            }
            // Keys are unique (one contact per particle and wall), so the unstable sort gives
            // the same order as a stable one, and unlike it allocates no merge buffer.
            contacts.sort_unstable_by_key(|c| (c.particle, c.body, c.wall));
            for c in &contacts {
                chunks_used[c.particle as usize / GHOST_CHUNK].contacts.push(*c);
            }
            self.found = found;
            self.contacts = contacts;
        }
        Ok(scan)
    }

    /// The contact of fluid particle `j` with wall `wi` of body `bi`, if its foot point lies
    /// on the wall within reach (`(h_j + h_max)/2` supports: a neighbour with a larger h may
    /// need the ghost); a particle on the wrong side counts as a penetration instead.
    pub(super) fn contact(
        &self,
        particles: &Particles<V>,
        bi: usize,
        wi: usize,
        j: usize,
        h_max: f64,
        stats: &mut GhostStats,
    ) -> Option<Contact<V>> {
        let proj = self.project(bi, wi, &self.states[bi], particles.x[j], true)?;
        let reach_j = self.support * 0.5 * (particles.h[j] + h_max);
        if proj.distance <= 0.0 {
            stats.penetrations += 1;
            None
        } else if proj.curvature * proj.distance <= -0.5 {
            // Fluid outside a convex wall farther than R/2: the mirror would pass the centre
            // of curvature. Curved obstacles need R ≥ 2 kernel supports.
            None
        } else if proj.distance < reach_j {
            Some(Contact { particle: j as u32, body: bi as u16, wall: wi as u16, proj })
        } else {
            None
        }
    }

    /// The scan's contacts of the fluid particles `range`: each particle against every
    /// wall's grown box ([`Walls::boxes`](Walls)), in (body, wall) order.
    pub(super) fn scan_contacts(
        &self,
        particles: &Particles<V>,
        range: core::ops::Range<usize>,
        h_max: f64,
        chunk: &mut GhostChunk<V>,
    ) {
        for j in range {
            let x = particles.x[j];
            for b in &self.boxes {
                // Every comparison, not the first that fails: which one fails depends on where
                // the particle is, so a short-circuit is a branch the predictor misses.
                let inside = (0..V::DIM).fold(true, |ok, a| ok & (x.get(a) >= b.lo.get(a)) & (x.get(a) <= b.hi.get(a)));
                if inside
                    && let Some(c) =
                        self.contact(particles, b.body as usize, b.wall as usize, j, h_max, &mut chunk.stats)
                {
                    chunk.contacts.push(c);
                }
            }
        }
    }
}

/// World-frame bounding box of a body-frame box under the motion state.
pub(super) fn world_bounds<V: Vector>(b: (V, V), reference: V, st: &MotionState<V>) -> (V, V) {
    let mut lo = V::splat(f64::INFINITY);
    let mut hi = V::splat(f64::NEG_INFINITY);
    for corner in 0..(1usize << V::DIM) {
        let c = V::from_fn(|a| if corner >> a & 1 == 1 { b.1.get(a) } else { b.0.get(a) });
        let w = st.centre + st.rotation.mul_vec(c - reference);
        for a in 0..V::DIM {
            lo.set(a, lo.get(a).min(w.get(a)));
            hi.set(a, hi.get(a).max(w.get(a)));
        }
    }
    (lo, hi)
}
