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
//!
//! A generation runs in three stages: the contacts of the fluid with the walls
//! (`contacts`), the mirror images of each chunk of fluid particles (`mirror`), and the
//! append of the ghosts to the particles in chunk order (here).

mod contacts;
mod mirror;
#[cfg(test)]
mod tests;

use crate::error::WallError;
use crate::geometry::{Projection, WallGeometry};
use crate::motion::{Motion, MotionState};
use contacts::{Contact, WallBox};
use mirror::NewGhost;
use rayon::prelude::*;
use sph_core::{CellGrid, GhostImage, GhostSource, Liquid, Matrix, Particles, Vector};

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
    /// The Tait extrapolation with the constants of `liquid` (its ρ0, c0 and γ).
    pub fn tait_of<V: Vector>(liquid: &Liquid<V>) -> Self {
        GhostDensity::Tait { rho0: liquid.rho0(), c0: liquid.c0(), gamma: liquid.gamma() }
    }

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

/// Whether some wall of `body` lies behind another where their boxes touch (a block's front
/// face behind its top): a convex corner. A tank's walls all lie in front of each other.
fn has_convex_corner<V: Vector>(body: &WallBody<V>) -> bool {
    let ws = &body.walls;
    let boxes: Vec<(V, V)> = ws.iter().map(|w| w.bounds()).collect();
    let size = boxes
        .iter()
        .fold(1.0f64, |m, (lo, hi)| (0..V::DIM).fold(m, |m, a| m.max(lo.get(a).abs()).max(hi.get(a).abs())));
    let tol = 1e-9 * size;
    (0..ws.len()).any(|w| {
        (0..ws.len()).filter(|&o| o != w).any(|o| {
            let ((lw, hw), (lo, ho)) = (boxes[w], boxes[o]);
            let touch = (0..V::DIM).all(|a| lo.get(a) <= hw.get(a) + tol && lw.get(a) <= ho.get(a) + tol);
            touch && ws[w].project_unbounded((lo + ho) * 0.5).distance < -tol
        })
    })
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
    /// Adds a wall already boxed (a geometry chosen at run time, from a scene file).
    pub fn with_boxed_wall(mut self, wall: Box<dyn WallGeometry<V>>) -> Self {
        self.walls.push(wall);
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
    /// Images dropped past a convex corner (nearer another wall of the body than their own).
    pub corner_cut: usize,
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
    /// The images of the last generation, when a material with state asked for them.
    images: Vec<GhostImage<V>>,
    /// Whether to record them.
    record_images: bool,
    stats: GhostStats,
    /// Some body is no-slip: ghosts then carry a separate viscous velocity.
    no_slip: bool,
    /// Per body: it has a convex corner, where images are tested against its other walls
    /// (`past_a_convex_corner`); a tank has none and pays nothing for the test.
    convex: Vec<bool>,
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
            images: Vec::new(),
            record_images: false,
            stats: GhostStats::default(),
            no_slip: false,
            convex: Vec::new(),
            scan_max_walls: SCAN_MAX_WALLS,
        })
    }
    /// Walls for a kernel whose cut-off is `support · h` in the liquid `liquid`: its gravity,
    /// and ghost densities by its Tait law ([`GhostDensity::tait_of`]).
    pub fn for_liquid(support: f64, liquid: &Liquid<V>) -> Result<Self, WallError> {
        Self::new(support, liquid.gravity(), GhostDensity::tait_of(liquid))
    }
    /// Adds a body.
    pub fn with_body(mut self, body: WallBody<V>) -> Self {
        self.no_slip |= body.slip == Slip::NoSlip;
        self.convex.push(has_convex_corner(&body));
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

    /// World point `x` in the frame of body `b` at state `st` (where its walls are given).
    pub(super) fn to_body(&self, b: usize, st: &MotionState<V>, x: V) -> V {
        self.bodies[b].motion.reference() + st.rotation.transpose().mul_vec(x - st.centre)
    }

    /// World-frame projection of `x` on wall `w` of body `b` in state `st`.
    pub(super) fn project(
        &self,
        b: usize,
        w: usize,
        st: &MotionState<V>,
        x: V,
        bounded: bool,
    ) -> Option<Projection<V>> {
        let body = &self.bodies[b];
        let reference = body.motion.reference();
        let local = self.to_body(b, st, x);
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
        self.images.clear();
        self.stats = GhostStats::default();
        if self.bodies.iter().all(|b| b.walls.is_empty()) {
            // Nothing to mirror: skip the contact search (and its cell list), so walls that
            // a scene leaves empty cost nothing (`cargo xtask bench`, unused terms).
            return Ok(());
        }
        // The maximum is exact in any order, so the parallel reduction is deterministic.
        let h_max = particles.h[..nf].par_iter().with_min_len(GHOST_CHUNK).copied().reduce(|| 0.0, f64::max);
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
        // Contacts, mirrors, append: the three stages of a generation.
        let scan = self.find_contacts(particles, h_max, chunks_used)?;
        self.mirror_chunks(particles, (h_max, scan), chunks_used);
        self.append(particles, chunks_used);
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

    fn record_images(&mut self) -> bool {
        self.record_images = true;
        true
    }

    fn images(&self) -> &[GhostImage<V>] {
        &self.images
    }
}

impl<V: Vector> Walls<V> {
    /// The last stage of a generation: the chunks' ghosts appended in chunk order (the same
    /// particles, in the same order, on any thread count), with their records and images.
    fn append(&mut self, particles: &mut Particles<V>, chunks: &[GhostChunk<V>]) {
        for chunk in chunks {
            self.stats.penetrations += chunk.stats.penetrations;
            self.stats.corner_images += chunk.stats.corner_images;
            self.stats.corner_cut += chunk.stats.corner_cut;
            for g in &chunk.ghosts {
                let id = particles.id[g.source as usize];
                if self.no_slip {
                    particles.push_ghost_with_viscous_velocity(id, &g.state, g.v_visc);
                } else {
                    // Every body is free-slip: one velocity, nothing extra for the pair pass.
                    particles.push_ghost(id, &g.state);
                }
                self.records.push(GhostRecord { source: g.source, s: g.s });
                if self.record_images {
                    self.images.push(GhostImage { source: g.source as usize, map: g.map });
                }
            }
            self.stats.ghosts += chunk.ghosts.len();
        }
    }
}
