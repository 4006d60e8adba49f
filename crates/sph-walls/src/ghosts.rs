//! Ghost-particle generation: the [`Walls`] ghost source. Docs page `walls.md`.
//!
//! Each evaluation, every fluid particle `i` within a kernel support of a wall gets a ghost
//! at its mirror image $\mathbf x_G = 2 \mathbf x_p - \mathbf x_i$ (seed eq. 58; $p$ the foot
//! point), with
//! - velocity: free-slip $\mathbf v_G = \mathbf v_w(\mathbf x_G) + M (\mathbf v_i - \mathbf v_w(\mathbf x_i))$,
//!   $M = I - 2 \mathbf n \mathbf n^\mathsf{T}$, seen by continuity and the inviscid terms on
//!   every wall; on a no-slip wall the viscous terms see
//!   $\mathbf v_G = 2 \mathbf v_w(\mathbf x_p) - \mathbf v_i$ instead ([`Particles::push_ghost_with_viscous_velocity`];
//!   docs `walls.md` §3.6). Both are independent of the origin and of the frame; the seed's
//!   eq. 62, read with absolute velocities, adds the wall rotation twice (errata eq. 62);
//! - density from the normal pressure gradient
//!   $\partial p/\partial n = \rho \left[(\mathbf g - \mathbf a_w) \cdot \mathbf n + 2 (\mathbf v - \mathbf v_w) \cdot (\boldsymbol\Omega \times \mathbf n) - \kappa w^2\right]$
//!   (no-slip walls: $\rho (\mathbf g - \mathbf a_w) \cdot \mathbf n$)
//!   integrated through the Tait law along the mirror segment (seed eqs. 69–72, completed:
//!   the seed keeps half the Coriolis term and no curvature term; γ = 1 is the exponential
//!   limit of eq. 70);
//! - the mass, smoothing length and internal energy of `i` (volume `m/ρ_G`); on curved walls
//!   the mass is scaled by the mirror map's Jacobian (see [`Walls`] internals, `mirror`).
//!
//! Corners compose the mirrors: a particle near two walls also gets the image through both
//! (a point image at a 90° corner), near three walls in 3D the vertex image too. An image is
//! kept only if it lies behind every wall it was mirrored through, and a wall mirrors only
//! particles whose foot point lies on it, so no ghost lands in the fluid at convex corners.

use crate::error::WallError;
use crate::geometry::{Projection, WallGeometry};
use crate::motion::{Motion, MotionState};
use rayon::prelude::*;
use sph_core::{CellGrid, Domain, GhostSource, Matrix, ParticleInit, Particles, Vector};

/// Tangential boundary condition of a body.
///
/// Derivation: [docs: walls.md §3](sph-docs:walls.html#3-ghost-velocities-seed-eqs-5963).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Slip {
    /// The fluid sticks to the wall.
    NoSlip,
    /// The wall exerts no shear.
    FreeSlip,
}

/// How a ghost's density is set.
///
/// Derivation: [docs: walls.md §5](sph-docs:walls.html#5-the-ghost-density-integrating-through-the-tait-law-seed-eqs-6973).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GhostDensity {
    /// $\rho_G = \rho_i$ (seed eq. 104; right without body forces).
    Mirror,
    /// Integrate the normal pressure gradient through the Tait law with these constants
    /// (seed eqs. 70–72, corrected and completed).
    Tait {
        /// Reference density ρ0.
        rho0: f64,
        /// Reference sound speed c0.
        c0: f64,
        /// Tait exponent γ (1 allowed).
        gamma: f64,
    },
}

impl GhostDensity {
    /// $\rho_G$ from the source density $\rho_i$ and $S = \int \frac{1}{\rho} \frac{\partial p}{\partial n} \mathrm{d}n$
    /// along the mirror path ($S = K \Delta$ for one mirror, additive over the mirrors of a
    /// corner image): with [`GhostDensity::Tait`]
    ///
    /// $$\rho_G = \rho_i \left[1 + (\gamma - 1) \left(\frac{\rho_0}{\rho_i}\right)^{\gamma - 1} \frac{S}{c_0^2}\right]^{1/(\gamma - 1)},
    /// \qquad \rho_G = \rho_i e^{S/c_0^2} \text{ for } \gamma = 1.$$
    #[inline]
    pub fn extrapolate(&self, rho_i: f64, s: f64) -> f64 {
        match *self {
            GhostDensity::Mirror => rho_i,
            GhostDensity::Tait { rho0, c0, gamma } => {
                if (gamma - 1.0).abs() < 1e-12 {
                    rho_i * (s / (c0 * c0)).exp()
                } else {
                    // ρ_G = ρ_i [1 + (γ−1)(ρ0/ρ_i)^{γ−1} S/c0²]^{1/(γ−1)}, in log form so γ → 1
                    // keeps its digits. Deep tension below the cavitation limit keeps a tiny
                    // positive density instead of NaN; the health check reports the fluid state.
                    let g1 = gamma - 1.0;
                    let arg = g1 * (rho0 / rho_i).powf(g1) * s / (c0 * c0);
                    rho_i * ((arg.max(-1.0 + 1e-15)).ln_1p() / g1).exp()
                }
            }
        }
    }
}

/// A rigid group of walls with one motion and one slip condition (a tank, a paddle).
///
/// Derivation: [docs: walls.md §2](sph-docs:walls.html#2-rigid-wall-kinematics-motionrs).
pub struct WallBody<V: Vector> {
    name: String,
    walls: Vec<Box<dyn WallGeometry<V>>>,
    motion: Motion<V>,
    slip: Slip,
}

impl<V: Vector> core::fmt::Debug for WallBody<V> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("WallBody")
            .field("name", &self.name)
            .field("walls", &self.walls.len())
            .field("slip", &self.slip)
            .finish()
    }
}

impl<V: Vector> WallBody<V> {
    /// A body of walls, given in the body frame (which coincides with the world frame at
    /// t = 0 when the motion's reference point is where the body's reference point is).
    pub fn new(name: impl Into<String>, motion: Motion<V>, slip: Slip) -> Self {
        Self { name: name.into(), walls: Vec::new(), motion, slip }
    }
    /// Adds a wall.
    pub fn with_wall(mut self, wall: impl WallGeometry<V> + 'static) -> Self {
        self.walls.push(Box::new(wall));
        self
    }
    /// The body's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The body's motion.
    pub fn motion(&self) -> &Motion<V> {
        &self.motion
    }
    /// The body's walls, in the order they were added.
    pub fn walls(&self) -> &[Box<dyn WallGeometry<V>>] {
        &self.walls
    }
    /// The body's slip condition.
    pub fn slip(&self) -> Slip {
        self.slip
    }
}

/// A near-wall contact of one fluid particle: body, wall and the world-frame projection.
#[derive(Clone, Copy, Debug)]
struct Contact<V: Vector> {
    particle: u32,
    body: u16,
    wall: u16,
    proj: Projection<V>,
}

/// One mirror image: position, inviscid and viscous velocities, the increment of `S` and the
/// mass factor (see `Walls::mirror`).
#[derive(Clone, Copy, Debug)]
struct Image<V> {
    x: V,
    v: V,
    v_visc: V,
    s: f64,
    jac: f64,
}

/// A wall's box grown by the reach, for the scan.
#[derive(Clone, Copy, Debug)]
struct WallBox<V> {
    body: u16,
    wall: u16,
    lo: V,
    hi: V,
}

/// A ghost made by a job, appended to the particles afterwards.
#[derive(Clone, Copy, Debug)]
struct NewGhost<V> {
    source: u32,
    state: ParticleInit<V>,
    v_visc: V,
    s: f64,
}

/// One job's share of the generation: the contacts of [`GHOST_CHUNK`] fluid particles and
/// their ghosts, kept between steps.
#[derive(Debug)]
struct GhostChunk<V: Vector> {
    contacts: Vec<Contact<V>>,
    ghosts: Vec<NewGhost<V>>,
    stats: GhostStats,
}

impl<V: Vector> Default for GhostChunk<V> {
    fn default() -> Self {
        Self { contacts: Vec::new(), ghosts: Vec::new(), stats: GhostStats::default() }
    }
}

impl<V: Vector> GhostChunk<V> {
    fn clear(&mut self) {
        self.contacts.clear();
        self.ghosts.clear();
        self.stats = GhostStats::default();
    }
}

/// Fluid particles per job of the ghost generation. Fixed (not a share of the threads), so
/// the ghosts come out in the same order on any thread count; large enough that a job's
/// set-up is noise.
const GHOST_CHUNK: usize = 2048;

/// Per-ghost record kept for [`GhostSource::refresh`].
#[derive(Clone, Copy, Debug)]
struct GhostRecord {
    source: u32,
    s: f64,
}

/// Counters of the last generation, for reports and tests.
///
/// Explained in [docs: walls.md §1](sph-docs:walls.html#1-the-mirror-image-seed-eq-58).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GhostStats {
    /// Ghosts made.
    pub ghosts: usize,
    /// Of which corner (composed) images.
    pub corner_images: usize,
    /// Fluid particles found on the wrong side of a wall (penetrations), among those within
    /// a kernel support of the wall's bounding box (deeper ones are not looked for).
    pub penetrations: usize,
}

/// The ghost-particle boundary: a [`GhostSource`] for the sph-core solver.
///
/// Explained in [docs: walls.md](sph-docs:walls.html).
pub struct Walls<V: Vector> {
    bodies: Vec<WallBody<V>>,
    gravity: V,
    density: GhostDensity,
    support: f64,
    grid: CellGrid<V>,
    states: Vec<MotionState<V>>,
    contacts: Vec<Contact<V>>,
    found: Vec<usize>,
    /// The scan's grown wall boxes.
    boxes: Vec<WallBox<V>>,
    /// Per-chunk contacts and ghosts ([`GHOST_CHUNK`] fluid particles each).
    chunks: Vec<GhostChunk<V>>,
    records: Vec<GhostRecord>,
    stats: GhostStats,
    /// Some body is no-slip: ghosts then carry a separate viscous velocity.
    no_slip: bool,
    /// Most walls for which the contact search scans the fluid instead of building a cell
    /// list ([`SCAN_MAX_WALLS`]; a field so that a test can run both searches).
    scan_max_walls: usize,
}

/// With at most this many walls, the contact search tests every fluid particle against each
/// wall's box instead of building a cell list over the fluid first: a few compares per
/// particle and wall, where the cell list's build (a counting sort over every cell of the
/// fluid's bounding box) cost more than the rest of the ghost generation together (1.1 M of
/// 1.9 M instructions per evaluation in the 2D dam break, `cargo xtask profile 2d-peer`).
const SCAN_MAX_WALLS: usize = 8;

impl<V: Vector> core::fmt::Debug for Walls<V> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Walls")
            .field("bodies", &self.bodies)
            .field("density", &self.density)
            .field("stats", &self.stats)
            .finish()
    }
}

impl<V: Vector> Walls<V> {
    /// Walls for a kernel whose cut-off is `support · h` (use `K::CUTOFF`), under gravity
    /// `gravity`, with ghost densities set by `density`.
    pub fn new(support: f64, gravity: V, density: GhostDensity) -> Result<Self, WallError> {
        if !(support.is_finite() && support > 0.0) {
            return Err(WallError::InvalidParameter { name: "support", value: support, reason: "must be > 0" });
        }
        for a in 0..V::DIM {
            if !gravity.get(a).is_finite() {
                return Err(WallError::InvalidParameter {
                    name: "gravity",
                    value: gravity.get(a),
                    reason: "must be finite",
                });
            }
        }
        if let GhostDensity::Tait { rho0, c0, gamma } = density {
            for (name, v) in [("rho0", rho0), ("c0", c0), ("gamma", gamma)] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(WallError::InvalidParameter { name, value: v, reason: "must be finite and > 0" });
                }
            }
        }
        Ok(Self {
            bodies: Vec::new(),
            gravity,
            density,
            support,
            grid: CellGrid::new(),
            states: Vec::new(),
            contacts: Vec::new(),
            found: Vec::new(),
            boxes: Vec::new(),
            chunks: Vec::new(),
            records: Vec::new(),
            stats: GhostStats::default(),
            no_slip: false,
            scan_max_walls: SCAN_MAX_WALLS,
        })
    }
    /// Adds a body.
    pub fn with_body(mut self, body: WallBody<V>) -> Self {
        self.no_slip |= body.slip == Slip::NoSlip;
        self.bodies.push(body);
        self
    }
    /// The bodies.
    pub fn bodies(&self) -> &[WallBody<V>] {
        &self.bodies
    }
    /// Counters of the last generation.
    pub fn stats(&self) -> GhostStats {
        self.stats
    }
    /// The gravity the ghost densities are extrapolated with.
    pub fn gravity(&self) -> V {
        self.gravity
    }
    /// The fluid index that each ghost of the last generation mirrors, in ghost order
    /// (ghost `g` is particle `n_fluid + g`). Adapters that change a ghost's mass or state
    /// after [`GhostSource::generate`] read their sources here (the r–z ring walls of
    /// sph-axisym scale each ghost's mass by its ring radius).
    pub fn ghost_sources(&self) -> impl ExactSizeIterator<Item = usize> + '_ {
        self.records.iter().map(|r| r.source as usize)
    }

    /// World-frame projection of `x` on wall `w` of body `b` in state `st`.
    fn project(&self, b: usize, w: usize, st: &MotionState<V>, x: V, bounded: bool) -> Option<Projection<V>> {
        let body = &self.bodies[b];
        let reference = body.motion.reference();
        let local = reference + st.rotation.transpose().mul_vec(x - st.centre);
        let wall = &body.walls[w];
        let p = if bounded { wall.project(local)? } else { wall.project_unbounded(local) };
        Some(Projection {
            point: st.centre + st.rotation.mul_vec(p.point - reference),
            normal: st.rotation.mul_vec(p.normal),
            distance: p.distance,
            curvature: p.curvature,
            curved_tangent: st.rotation.mul_vec(p.curved_tangent),
        })
    }

    /// Mirrors the state of a particle (or of an earlier image) through one wall: position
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
        Image { x: xg, v: vg, v_visc: vg_visc, s: k * delta, jac }
    }
}

impl<V: Vector> GhostSource<V> for Walls<V> {
    fn generate(&mut self, time: f64, particles: &mut Particles<V>) -> sph_core::Result<()> {
        let nf = particles.n_fluid();
        self.states.clear();
        for b in &self.bodies {
            let st = b.motion.at(time);
            if let Some((what, value)) = st.first_non_finite() {
                return Err(WallError::NonFiniteMotion { body: b.name.clone(), time, what, value }.into());
            }
            self.states.push(st);
        }
        self.records.clear();
        self.stats = GhostStats::default();
        if self.bodies.iter().all(|b| b.walls.is_empty()) {
            // Nothing to mirror: skip the contact search (and its cell list), so walls that
            // a scene leaves empty cost nothing (`cargo xtask bench`, unused terms).
            return Ok(());
        }
        // The maximum is exact in any order, so the parallel reduction is deterministic.
        let h_max = particles.h[..nf].par_iter().with_min_len(GHOST_CHUNK).copied().reduce(|| 0.0, f64::max);
        let reach = self.support * h_max;
        let n_walls: usize = self.bodies.iter().map(|b| b.walls.len()).sum();
        let scan = n_walls <= self.scan_max_walls;
        let n_chunks = nf.div_ceil(GHOST_CHUNK);
        // Taken out (and put back) so the jobs can borrow `self`; capacity is kept, so a warm
        // step allocates nothing.
        let mut chunks = core::mem::take(&mut self.chunks);
        if chunks.len() < n_chunks {
            chunks.resize_with(n_chunks, GhostChunk::default);
        }
        let chunks_used = &mut chunks[..n_chunks];
        for c in chunks_used.iter_mut() {
            c.clear();
        }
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
        // Contacts (scan) and mirrors, a chunk of fluid particles a job: every chunk's ghosts
        // in particle order, then (body, wall) order, the order of the serial search.
        let this = &*self;
        let parts = &*particles;
        chunks_used.par_iter_mut().enumerate().for_each(|(k, chunk)| {
            let range = k * GHOST_CHUNK..((k + 1) * GHOST_CHUNK).min(nf);
            if scan {
                this.scan_contacts(parts, range, h_max, chunk);
            }
            this.mirror_chunk(parts, chunk);
        });
        // The ghosts appended in chunk order: the same particles, in the same order, on any
        // thread count.
        for chunk in chunks_used.iter() {
            self.stats.penetrations += chunk.stats.penetrations;
            self.stats.corner_images += chunk.stats.corner_images;
            for g in &chunk.ghosts {
                let id = particles.id[g.source as usize];
                if self.no_slip {
                    particles.push_ghost_with_viscous_velocity(id, &g.state, g.v_visc);
                } else {
                    // Every body is free-slip: one velocity, nothing extra for the pair pass.
                    particles.push_ghost(id, &g.state);
                }
                self.records.push(GhostRecord { source: g.source, s: g.s });
            }
            self.stats.ghosts += chunk.ghosts.len();
        }
        self.chunks = chunks;
        Ok(())
    }

    fn refresh(&mut self, _time: f64, particles: &mut Particles<V>) -> sph_core::Result<()> {
        let nf = particles.n_fluid();
        for (g, r) in self.records.iter().enumerate() {
            particles.rho[nf + g] = self.density.extrapolate(particles.rho[r.source as usize], r.s);
        }
        Ok(())
    }
}

impl<V: Vector> Walls<V> {
    /// The contact of fluid particle `j` with wall `wi` of body `bi`, if its foot point lies
    /// on the wall within reach (`(h_j + h_max)/2` supports: a neighbour with a larger h may
    /// need the ghost); a particle on the wrong side counts as a penetration instead.
    fn contact(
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
    fn scan_contacts(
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

    /// The ghost of particle `i` (state `base`) at `image`: its density extrapolated along
    /// the mirror path, its mass scaled by the mirror's Jacobian.
    fn ghost(&self, i: usize, base: &ParticleInit<V>, image: &Image<V>) -> NewGhost<V> {
        let rho = self.density.extrapolate(base.rho, image.s);
        let state = ParticleInit { x: image.x, v: image.v, rho, m: base.m * image.jac, ..*base };
        NewGhost { source: i as u32, state, v_visc: image.v_visc, s: image.s }
    }

    /// The image of particle `i` through the walls of `chain`, in order; kept only if it
    /// lies behind every one of them.
    fn corner(&self, i: usize, base: &ParticleInit<V>, chain: &[Contact<V>]) -> Option<NewGhost<V>> {
        let mut image = Image { x: base.x, v: base.v, v_visc: base.v, s: 0.0, jac: 1.0 };
        for (n, c) in chain.iter().enumerate() {
            let b = c.body as usize;
            let st = self.states[b];
            let proj = if n == 0 { c.proj } else { self.project(b, c.wall as usize, &st, image.x, false)? };
            if proj.distance <= 0.0 {
                return None;
            }
            let next = self.mirror(self.bodies[b].slip, &st, &proj, image.x, image.v, image.v_visc, (base.x, base.v));
            image = Image { s: image.s + next.s, jac: image.jac * next.jac, ..next };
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

/// World-frame bounding box of a body-frame box under the motion state.
fn world_bounds<V: Vector>(b: (V, V), reference: V, st: &MotionState<V>) -> (V, V) {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Circle;
    use glam::DVec2;

    #[test]
    fn ghost_of_a_particle_in_a_spinning_drum_continues_solid_rotation() {
        let drum = Circle::new("drum", DVec2::ZERO, 1.0, true).unwrap();
        let mut walls = Walls::new(3.0, DVec2::ZERO, GhostDensity::Mirror)
            .unwrap()
            .with_body(WallBody::new("drum", Motion::spin(DVec2::ZERO, 2.0), Slip::NoSlip).with_wall(drum));
        let init =
            [ParticleInit { x: DVec2::new(0.9, 0.0), v: DVec2::new(0.0, 1.8), m: 1.0, rho: 1.0, h: 0.1, u: 0.0 }];
        let mut p = Particles::from_init(&init).unwrap();
        walls.generate(0.37, &mut p).unwrap();
        assert_eq!(p.len(), 2);
        assert!((p.x[1] - DVec2::new(1.1, 0.0)).length() < 1e-12, "{:?}", p.x[1]);
        assert!((p.v[1] - DVec2::new(0.0, 2.2)).length() < 1e-12, "{:?}", p.v[1]);
    }

    /// The contact search scans the fluid for few walls and uses a cell list for many: both
    /// must make the same ghosts, bit for bit, in the same order (a tank of three segments,
    /// a cylinder and a drum, with particles near, on and behind the walls and in corners).
    #[test]
    fn the_scan_and_the_cell_list_find_the_same_ghosts() {
        // One job's worth of fluid (fewer than GHOST_CHUNK particles).
        scan_and_cell_list_agree(0.05, 1);
    }

    /// Many jobs' worth of fluid, on several threads: the chunks' ghosts come out in the order
    /// of the serial search, the same on any thread count.
    #[test]
    fn ghosts_are_the_same_on_any_thread_count_and_either_search() {
        let one = scan_and_cell_list_agree(0.0125, 1);
        let three = scan_and_cell_list_agree(0.0125, 3);
        // (Fluid and ghosts at two times: the fluid alone spans more than three jobs.)
        assert!(one.len() > 2 * 3 * GHOST_CHUNK, "{}", one.len());
        assert!(one == three, "the ghosts differ between 1 and 3 threads");
    }

    /// Runs the scan and the cell-list search on a sheared lattice of spacing `dx` in a tank
    /// with a spinning cylinder, on `threads` threads; asserts they agree and returns the
    /// scan's particles (fluid and ghosts) as strings of their bits.
    fn scan_and_cell_list_agree(dx: f64, threads: usize) -> Vec<String> {
        use crate::geometry::Segment;
        let make = |scan_max_walls: usize| {
            let mut w = Walls::new(2.0, DVec2::new(0.0, -1.0), GhostDensity::Mirror)
                .unwrap()
                .with_body(
                    WallBody::new("tank", Motion::fixed(), Slip::FreeSlip)
                        .with_wall(
                            Segment::new("bottom", DVec2::new(0.0, 0.0), DVec2::new(2.0, 0.0), DVec2::Y).unwrap(),
                        )
                        .with_wall(Segment::new("left", DVec2::new(0.0, 1.5), DVec2::new(0.0, 0.0), DVec2::X).unwrap())
                        .with_wall(
                            Segment::new("right", DVec2::new(2.0, 0.0), DVec2::new(2.0, 1.5), -DVec2::X).unwrap(),
                        ),
                )
                .with_body(
                    WallBody::new("cylinder", Motion::spin(DVec2::new(1.2, 0.6), 0.7), Slip::NoSlip)
                        .with_wall(Circle::new("cylinder", DVec2::new(1.2, 0.6), 0.2, false).unwrap()),
                );
            w.scan_max_walls = scan_max_walls;
            w
        };
        let mut init = Vec::new();
        let (ni, nk) = ((2.1 / dx) as i32, (1.5 / dx) as i32);
        for i in -2..ni {
            for k in -2..nk {
                // A slight shear of the lattice, so that rows do not sit exactly on the walls.
                let x = DVec2::new(i as f64 * dx + 0.013 * k as f64 * dx, k as f64 * dx + 0.007 * i as f64 * dx);
                init.push(ParticleInit { x, v: DVec2::new(0.1, -0.2), m: 1.0, rho: 1.0, h: 0.04, u: 0.0 });
            }
        }
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let (mut scan, mut grid) = (make(usize::MAX), make(0));
        let mut out = Vec::new();
        for t in [0.0, 0.3] {
            let (mut ps, mut pg) = (Particles::from_init(&init).unwrap(), Particles::from_init(&init).unwrap());
            pool.install(|| {
                scan.generate(t, &mut ps).unwrap();
                grid.generate(t, &mut pg).unwrap();
            });
            let (a, b) = (scan.stats(), grid.stats());
            assert!(a.ghosts > 100 && a.corner_images > 0, "{a:?}");
            assert_eq!((a.ghosts, a.corner_images), (b.ghosts, b.corner_images));
            assert!(a.penetrations > 0 && a.penetrations <= b.penetrations, "{a:?} {b:?}");
            assert_eq!(ps.len(), pg.len());
            let bits = |p: &Particles<DVec2>| {
                (0..p.len())
                    .map(|k| format!("{:?}", (p.id[k], p.x[k].to_array(), p.v[k].to_array(), p.m[k], p.rho[k])))
                    .collect::<Vec<_>>()
            };
            let (bs, bg) = (bits(&ps), bits(&pg));
            assert!(bs == bg, "the scan and the cell list made different ghosts");
            out.extend(bs);
            out.extend(scan.ghost_sources().map(|k| k.to_string()));
        }
        out
    }

    /// Fluid turning at ω inside a free-slip drum spinning at Ω ≠ ω: the ghost density must
    /// continue the fluid's own rotation, ρ_G/ρ_i = exp(ω²(r_G² − r_i²)/(2c0²)) for γ = 1.
    /// The seed's condition (half the Coriolis term, no curvature term) gives −ΩωR for the
    /// normal gradient instead of −ω²R and fails this test; with ω = 0 or ω = Ω the two agree.
    #[test]
    fn free_slip_drum_with_fluid_turning_at_its_own_rate() {
        let (big_omega, omega, c0, r_i) = (2.0, 0.5, 3.0, 0.95);
        let drum = Circle::new("drum", DVec2::ZERO, 1.0, true).unwrap();
        let mut walls = Walls::new(3.0, DVec2::ZERO, GhostDensity::Tait { rho0: 1.0, c0, gamma: 1.0 })
            .unwrap()
            .with_body(WallBody::new("drum", Motion::spin(DVec2::ZERO, big_omega), Slip::FreeSlip).with_wall(drum));
        let x = DVec2::new(r_i, 0.0);
        let init = [ParticleInit { x, v: DVec2::new(0.0, omega * r_i), m: 1.0, rho: 1.0, h: 0.1, u: 0.0 }];
        let mut p = Particles::from_init(&init).unwrap();
        walls.generate(0.1, &mut p).unwrap();
        let r_g = p.x[1].length();
        let exact = (omega * omega * (r_g * r_g - r_i * r_i) / (2.0 * c0 * c0)).exp();
        assert!((p.rho[1] - exact).abs() < 1e-12, "{} vs {exact}", p.rho[1]);
    }
}
