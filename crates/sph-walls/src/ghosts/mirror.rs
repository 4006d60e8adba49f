//! The second stage of a generation: the mirror images of each chunk's contacts, single
//! and at corners, with their velocities, densities, masses and maps.

use super::contacts::Contact;
use super::{GhostChunk, Slip, Walls};
use crate::geometry::Projection;
use crate::motion::MotionState;
use rayon::prelude::*;
use sph_core::{Matrix, ParticleInit, Particles, Vector};

/// One mirror image: position, inviscid and viscous velocities, the increment of `S`, the
/// mass factor and the mirror's map (see `Walls::mirror`).
#[derive(Clone, Copy, Debug)]
struct Image<V: Vector> {
    x: V,
    v: V,
    v_visc: V,
    s: f64,
    jac: f64,
    /// The orthogonal map of the mirror (`I − 2 n nᵀ`, composed at corners), for a material's
    /// state; the identity unless the walls record images.
    map: V::Matrix,
}

/// A ghost made by a job, appended to the particles afterwards.
#[derive(Clone, Copy, Debug)]
pub(super) struct NewGhost<V: Vector> {
    pub(super) source: u32,
    pub(super) state: ParticleInit<V>,
    pub(super) v_visc: V,
    pub(super) s: f64,
    pub(super) map: V::Matrix,
}

impl<V: Vector> Walls<V> {
    /// The second stage: each chunk's contacts (scanned here when `scan`) and its ghosts, a
    /// chunk of fluid particles a job: every chunk's ghosts in particle order, then (body,
    /// wall) order, the order of the serial search.
    pub(super) fn mirror_chunks(
        &self,
        particles: &Particles<V>,
        (h_max, scan): (f64, bool),
        chunks: &mut [GhostChunk<V>],
    ) {
        let nf = particles.n_fluid();
        chunks.par_iter_mut().enumerate().for_each(|(k, chunk)| {
            let range = k * super::GHOST_CHUNK..((k + 1) * super::GHOST_CHUNK).min(nf);
            if scan {
                self.scan_contacts(particles, range, h_max, chunk);
            }
            self.mirror_chunk(particles, chunk);
        });
    }

    /// `x`, the velocity `v` the inviscid terms see and the velocity `v_visc` the viscous
    /// terms see. Returns the image position, both image velocities, the increment of `S`
    /// and the mass factor.
    ///
    /// The inviscid image is always the free-slip mirror, whatever the wall's slip: with it
    /// the ghost layer is the mirror image of the fluid, the discrete divergence in the
    /// continuity equation stays the adjoint of the pressure gradient, and acoustic energy
    /// is conserved. The no-slip image (odd tangential velocity) goes to the viscous terms
    /// only; in continuity it drove an exponential growth of kinetic energy in a still tank
    /// (`cargo xtask stress`, case long-run; docs `walls.md` §3.6; regression test
    /// `no_slip_tank_at_rest_stays_at_rest`).
    ///
    /// On a curved wall the mirror map stretches the azimuthal direction by
    /// `J = (1 + κd)/(1 − κd)` (the ratio of the radii of image and source), so the ghost
    /// carries `J` times the mass (the ghost layer keeps the fluid's number density) and the
    /// free-slip mirror scales the relative azimuthal velocity by `J`: zero shear on a curved
    /// wall is `∂(u_θ/r)/∂r = 0`, not `∂u_θ/∂r = 0`. On flat walls `J = 1` and this is the
    /// flat free-slip mirror `v_G = v_w(x_G) + M (v_i − v_w(x_i))`.
    #[allow(clippy::too_many_arguments)]
    fn mirror(
        &self,
        slip: Slip,
        st: &MotionState<V>,
        proj: &Projection<V>,
        x: V,
        v: V,
        v_visc: V,
        src: (V, V),
    ) -> Image<V> {
        let n = proj.normal;
        let xg = proj.point * 2.0 - x;
        let kd = proj.curvature * proj.distance;
        let jac = (1.0 + kd) / (1.0 - kd).max(1e-3);
        let free_slip = |v: V| {
            let rel = v - st.velocity_at(x);
            let t = proj.curved_tangent;
            let mirrored = rel - n * (2.0 * rel.dot(n));
            st.velocity_at(xg) + mirrored + t * ((jac - 1.0) * rel.dot(t))
        };
        let vg = free_slip(v);
        let vg_visc = match slip {
            Slip::NoSlip => st.velocity_at(proj.point) * 2.0 - v_visc,
            Slip::FreeSlip => free_slip(v_visc),
        };
        // Normal pressure gradient over ρ at the foot point, with the fluid's slip `v − v_w`
        // at the wall: zero on a no-slip wall (so the condition is (g − a_w)·n), and on a
        // free-slip wall the particle's relative velocity carried to the wall with the same
        // relative angular velocity (× 1/(1 − κd)), which is exact for fluid at rest in a
        // spinning drum and for fluid turning with it.
        let rel = match slip {
            Slip::NoSlip => V::zero(),
            Slip::FreeSlip => {
                let r = src.1 - st.velocity_at(src.0);
                let t = proj.curved_tangent;
                r + t * ((1.0 / (1.0 - kd).max(1e-3) - 1.0) * r.dot(t))
            }
        };
        // Only the slip along the curved direction turns the normal (a cylinder's normal does
        // not turn along its axis): the curvature term is κ (s·t)².
        let azimuthal = rel.dot(proj.curved_tangent);
        let k = (self.gravity - st.acceleration_at(proj.point)).dot(n) + 2.0 * rel.dot(st.spin.mul_vec(n))
            - proj.curvature * azimuthal * azimuthal;
        let delta = (xg - x).dot(n); // = −2 d
        // The mirror's map, for a material's state (only when asked for: a plain fluid's ghosts
        // carry the identity and cost nothing more).
        let map = if self.record_images { V::Matrix::identity() - n.outer(n) * 2.0 } else { V::Matrix::identity() };
        Image { x: xg, v: vg, v_visc: vg_visc, s: k * delta, jac, map }
    }

    /// The ghosts of a chunk's contacts (grouped by particle): one image per contact, and
    /// the corner images of two (in 3D also three) non-parallel walls.
    fn mirror_chunk(&self, particles: &Particles<V>, chunk: &mut GhostChunk<V>) {
        let GhostChunk { contacts, ghosts, stats } = chunk;
        let mut k = 0;
        while k < contacts.len() {
            let i = contacts[k].particle as usize;
            let mut end = k;
            while end < contacts.len() && contacts[end].particle as usize == i {
                end += 1;
            }
            let (xi, vi) = (particles.x[i], particles.v[i]);
            let base = ParticleInit {
                x: xi,
                v: vi,
                m: particles.m[i],
                rho: particles.rho[i],
                h: particles.h[i],
                u: particles.u[i],
            };
            // Single images.
            for c in &contacts[k..end] {
                let b = c.body as usize;
                let st = self.states[b];
                let image = self.mirror(self.bodies[b].slip, &st, &c.proj, xi, vi, vi, (xi, vi));
                if self.past_a_convex_corner(c, &st, image.x) {
                    stats.corner_cut += 1;
                    continue;
                }
                ghosts.push(self.ghost(i, &base, &image));
            }
            // Corner images: compose the mirrors of two (and in 3D three) non-parallel walls.
            let group = &contacts[k..end];
            for a in 0..group.len() {
                for b in a + 1..group.len() {
                    if group[a].proj.normal.dot(group[b].proj.normal).abs() > 1.0 - 1e-9 {
                        continue;
                    }
                    if let Some(g) = self.corner(i, &base, &[group[a], group[b]]) {
                        ghosts.push(g);
                        stats.corner_images += 1;
                    }
                    if V::DIM == 3 {
                        for c in b + 1..group.len() {
                            let (na, nb, nc) = (group[a].proj.normal, group[b].proj.normal, group[c].proj.normal);
                            if na.dot(nc).abs() > 1.0 - 1e-9 || nb.dot(nc).abs() > 1.0 - 1e-9 {
                                continue;
                            }
                            if let Some(g) = self.corner(i, &base, &[group[a], group[b], group[c]]) {
                                ghosts.push(g);
                                stats.corner_images += 1;
                            }
                        }
                    }
                }
            }
            k = end;
        }
    }

    /// Whether the image `x` of contact `c` lies past a convex corner of its body: nearer
    /// another wall `o` of the body than the wall it was mirrored through, behind both, and
    /// with the fluid's side of `o` open there. Past the corner of a block (its top and its
    /// front face), the image of a particle above the top lands just inside the front face,
    /// a fraction of a spacing from the fluid on the front face, which sees it through the
    /// wrong wall (docs `walls.md` §7: the dam break onto a block threw particles off the
    /// block's front face at 20–100 times the flow's speed; regression test
    /// `a_ghost_does_not_leak_past_a_convex_corner`). Such an image is dropped: the particle
    /// near the corner has fewer ghosts, as the fluid in the corner's own quadrant has none.
    /// Kept are the images of a tank's (concave) corners, which lie behind one wall and in
    /// front of the others, and those near a face no fluid reaches (the block's underside on
    /// the floor: the floor covers the side of it the fluid would be on).
    fn past_a_convex_corner(&self, c: &Contact<V>, st: &MotionState<V>, x: V) -> bool {
        let (b, w) = (c.body as usize, c.wall as usize);
        if !self.convex[b] {
            return false;
        }
        let depth = c.proj.distance;
        let body = &self.bodies[b];
        // Only a wall whose box, grown by the image's depth, holds the image can be nearer
        // than its own: a box test in the body's frame first (a tank's images pass it only
        // at its corners), the projection after.
        let local = self.to_body(b, st, x);
        let near = |o: usize| {
            let (lo, hi) = body.walls[o].bounds();
            (0..V::DIM).all(|a| local.get(a) >= lo.get(a) - depth && local.get(a) <= hi.get(a) + depth)
        };
        (0..body.walls.len()).filter(|&o| o != w && near(o)).any(|o| match self.project(b, o, st, x, true) {
            // Nearer by more than round-off: an image on the corner's bisector (the step's
            // `convex_corner_mirrors_through_the_wall_under_the_foot_point`) stays.
            Some(p) if p.distance < 0.0 && -p.distance < depth * (1.0 - 1e-9) => {
                let front = p.point + p.normal * (-p.distance);
                !self.covered(front, (b, o), depth)
            }
            _ => false,
        })
    }

    /// Whether `x` lies behind some wall other than `except`, by at most `within` (a wall's
    /// signed distance is that of its whole slab, so only near walls count).
    fn covered(&self, x: V, except: (usize, usize), within: f64) -> bool {
        self.bodies.iter().enumerate().any(|(b, body)| {
            (0..body.walls.len()).filter(|&w| (b, w) != except).any(|w| {
                self.project(b, w, &self.states[b], x, true).is_some_and(|p| p.distance < 0.0 && -p.distance <= within)
            })
        })
    }

    /// The ghost of particle `i` (state `base`) at `image`: its density extrapolated along
    /// the mirror path, its mass scaled by the mirror's Jacobian.
    fn ghost(&self, i: usize, base: &ParticleInit<V>, image: &Image<V>) -> NewGhost<V> {
        let rho = self.density.extrapolate(base.rho, image.s);
        let state = ParticleInit { x: image.x, v: image.v, rho, m: base.m * image.jac, ..*base };
        NewGhost { source: i as u32, state, v_visc: image.v_visc, s: image.s, map: image.map }
    }

    /// The image of particle `i` through the walls of `chain`, in order; kept only if it
    /// lies behind every one of them.
    fn corner(&self, i: usize, base: &ParticleInit<V>, chain: &[Contact<V>]) -> Option<NewGhost<V>> {
        let mut image = Image { x: base.x, v: base.v, v_visc: base.v, s: 0.0, jac: 1.0, map: V::Matrix::identity() };
        for (n, c) in chain.iter().enumerate() {
            let b = c.body as usize;
            let st = self.states[b];
            let proj = if n == 0 { c.proj } else { self.project(b, c.wall as usize, &st, image.x, false)? };
            if proj.distance <= 0.0 {
                return None;
            }
            let next = self.mirror(self.bodies[b].slip, &st, &proj, image.x, image.v, image.v_visc, (base.x, base.v));
            // The maps compose in the order of the mirrors: the later one acts last.
            let map = if self.record_images { product::<V>(&next.map, &image.map) } else { next.map };
            image = Image { s: image.s + next.s, jac: image.jac * next.jac, map, ..next };
        }
        for c in chain {
            let b = c.body as usize;
            let st = self.states[b];
            match self.project(b, c.wall as usize, &st, image.x, false) {
                Some(p) if p.distance < 0.0 => {}
                _ => return None,
            }
        }
        Some(self.ghost(i, base, &image))
    }
}

/// The matrix product `a b`.
fn product<V: Vector>(a: &V::Matrix, b: &V::Matrix) -> V::Matrix {
    V::Matrix::from_fn(|r, c| (0..V::DIM).map(|k| a.get(r, k) * b.get(k, c)).sum())
}
