//! From a checked scene to the parts of a solver: particles, walls, the liquid, the
//! configuration; with the checks that need the built geometry (a wall that cuts a block, a
//! periodic box shorter than the kernel's reach, a scene too big for the machine).

mod particles;
mod walls;

pub use walls::{Outline, PlacedOutlines, WallDim, placed_outlines};

use crate::load::{Scene, SceneError};
use crate::spec::IntegratorName;
use crate::validate::At;
use sph_core::kernel::PairKernel;
use sph_core::{Domain, HealthLimits, Integrator, Liquid, Particles, SolverConfig, TimeStepControl, Vector};
use sph_walls::{WallBody, Walls};

/// A scene's solver parts, for the kernel `K`.
///
/// [docs: scene-files.md §2.4](sph-docs:scene-files.html#24-block-fluid-particles).
pub struct Built<V: Vector> {
    /// The fluid particles (block order).
    pub particles: Particles<V>,
    /// Particles per block.
    pub counts: Vec<usize>,
    /// The walls (every body, possibly none).
    pub walls: Walls<V>,
    /// Each body's surfaces' outlines in its frame, for the output.
    pub outlines: Vec<Vec<Outline>>,
    /// The liquid's constants (none for a solid scene).
    pub liquid: Option<Liquid<V>>,
    /// The solver's configuration.
    pub config: SolverConfig<V>,
}

/// Which block a particle came from: particles are numbered block after block as they are
/// built (and their ids keep the numbers), so particle `k` is in the block whose end is the
/// first above `k`.
///
/// [docs: scene-files.md §2.4](sph-docs:scene-files.html#24-block-fluid-particles).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BlockEnds(Vec<u64>);

impl BlockEnds {
    /// The ends of blocks of `counts` particles.
    pub fn new(counts: &[usize]) -> Self {
        Self(
            counts
                .iter()
                .scan(0u64, |end, &c| {
                    *end += c as u64;
                    Some(*end)
                })
                .collect(),
        )
    }
    /// The block of particle `k` (the number of blocks, past the last one).
    pub fn block_of(&self, k: u64) -> usize {
        self.0.partition_point(|&end| end <= k)
    }
}

/// Bytes a fluid particle costs in a run (its fields, the cell list's copies, the solver's
/// scratch and rates, the pair pass's sums), with a margin; ghosts and the neighbour blocks
/// are extra but smaller.
fn bytes_per_particle(dim: usize) -> u64 {
    (60 + 48 * dim as u64) * 4
}

/// The memory the machine has free (`MemAvailable` of `/proc/meminfo`), if it says.
fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// The particles a block holds, estimated from its bounding volume before any is made.
fn estimated_particles(scene: &Scene) -> f64 {
    use crate::spec::BlockShape;
    let s = &scene.file;
    let d = s.scene.dimension.axes() as i32;
    let dx = s.scheme.dx;
    s.blocks
        .iter()
        .map(|b| match b.shape() {
            Ok(BlockShape::Box(x)) => x.min.iter().zip(&x.max).map(|(a, b)| ((b - a) / dx).max(0.0)).product::<f64>(),
            Ok(BlockShape::Sphere(x)) => (2.0 * x.radius / dx).powi(d),
            Ok(BlockShape::Cylinder(x)) => (2.0 * x.radius / dx).powi(2) * x.length.map_or(1.0, |l| l / dx),
            Ok(BlockShape::Polygon(x)) => {
                let span = |a: usize| {
                    let v: Vec<f64> = x.points.iter().map(|p| p[a]).collect();
                    v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                        - v.iter().cloned().fold(f64::INFINITY, f64::min)
                };
                span(0) * span(1) / (dx * dx)
            }
            Ok(BlockShape::Csv(_)) | Err(_) => 0.0,
        })
        .sum()
}

/// Builds the scene's parts for kernel `K` in the dimension `V`.
///
/// [docs: scene-files.md §2.4](sph-docs:scene-files.html#24-block-fluid-particles).
pub fn build<V: WallDim, K: PairKernel<V>>(scene: &Scene) -> Result<Built<V>, SceneError> {
    let s = &scene.file;
    let dim = V::DIM;
    // The size first: refuse a scene the machine cannot hold before allocating it.
    let estimate = estimated_particles(scene);
    let bytes = estimate * bytes_per_particle(dim) as f64;
    let limit = available_memory().map_or(f64::INFINITY, |m| 0.8 * m as f64).min(u32::MAX as f64 * 200.0);
    if estimate > u32::MAX as f64 || bytes > limit {
        return Err(scene.error(crate::validate::Invalid {
            path: vec![crate::validate::PathSeg::Key("scheme".into()), crate::validate::PathSeg::Key("dx".into())],
            message: format!(
                "about {estimate:.3e} particles need about {:.1} GiB, more than this machine can give ({:.1} GiB); use a larger dx",
                bytes / 2f64.powi(30),
                limit / 2f64.powi(30)
            ),
        }));
    }
    let (init, counts) = particles::particles::<V>(s, &scene.dir).map_err(|e| scene.error(e))?;
    let mut particles = Particles::from_init(&init)
        .map_err(|e| scene.error(crate::validate::Invalid { path: vec![], message: e.to_string() }))?;
    // The clamped blocks' particles.
    let ends = BlockEnds::new(&counts);
    let clamped = |k: usize| s.blocks.get(ends.block_of(k as u64)).is_some_and(|b| b.clamped);
    particles.clamp(|k, _| clamped(k));
    let gravity = s.gravity().0.map_or(V::zero(), |g| V::from_fn(|a| g[a]));
    let fail =
        |path: Vec<crate::validate::PathSeg>, e: String| scene.error(crate::validate::Invalid { path, message: e });
    let liquid = match &s.liquid {
        Some(l) => Some(
            Liquid::new(l.rho0, l.c0, l.gamma, gravity)
                .and_then(|x| x.with_background_pressure(l.p0))
                .map_err(|e| fail(At::root().key("liquid").0, e.to_string()))?,
        ),
        None => None,
    };
    // A liquid's ghosts take the Tait density of their depth; a solid's mirror the density
    // of their image (Libersky & Petschek's rigid wall: docs solids.md §9).
    let walls = match &liquid {
        Some(l) => Walls::for_liquid(K::CUTOFF, l),
        None => Walls::new(K::CUTOFF, gravity, sph_walls::GhostDensity::Mirror),
    };
    let mut walls = walls.map_err(|e| fail(vec![], e.to_string()))?;
    let mut outlines = Vec::new();
    let mut bodies: Vec<WallBody<V>> = Vec::new();
    for (k, w) in s.walls.iter().enumerate() {
        let axis = s.scene.dimension == crate::spec::Dimension::Rz;
        let (b, o) = walls::body::<V>(w, k, &scene.dir, axis).map_err(|e| scene.error(e))?;
        bodies.push(b);
        outlines.push(o);
    }
    let support = K::CUTOFF * scene.file.scheme.h_over_dx * scene.file.scheme.dx;
    walls_clear_of_blocks(scene, &bodies, &particles, &counts, support)?;
    for b in bodies {
        walls = walls.with_body(b);
    }
    let config = config::<V, K>(scene, gravity)?;
    Ok(Built { particles, counts, walls, outlines, liquid, config })
}

/// No fluid particle behind a wall within the kernel's `support` of it, or closer to it than
/// a quarter of a spacing (a wall that cuts a block). Only the support counts: a face's
/// signed distance is that of its whole slab, so the fluid in front of an obstacle is far
/// behind the obstacle's back face, which the ghosts of that face never reach.
fn walls_clear_of_blocks<V: Vector>(
    scene: &Scene,
    bodies: &[WallBody<V>],
    p: &Particles<V>,
    counts: &[usize],
    support: f64,
) -> Result<(), SceneError> {
    let dx = scene.file.scheme.dx;
    for (k, b) in bodies.iter().enumerate() {
        let st = b.motion().at(0.0);
        let reference = b.motion().reference();
        for w in b.walls() {
            for i in 0..p.n_fluid() {
                // The particle in the body's frame at t = 0.
                let x = p.x[i];
                let local =
                    reference + sph_core::Matrix::mul_vec(&sph_core::Matrix::transpose(&st.rotation), x - st.centre);
                if let Some(proj) = w.project(local)
                    && proj.distance < 0.25 * dx
                    && proj.distance > -support
                {
                    let block = BlockEnds::new(counts).block_of(i as u64);
                    let side = if proj.distance <= 0.0 { "behind" } else { "too close to" };
                    return Err(scene.error(crate::validate::Invalid {
                        path: At::root().key("wall").index(k).0,
                        message: format!(
                            "cuts block {block}: its particle at {:?} is {side} the surface `{}` (distance {:.3e}, dx = {dx})",
                            x,
                            w.name(),
                            proj.distance
                        ),
                    }));
                }
            }
        }
    }
    Ok(())
}

/// The solver's configuration.
fn config<V: Vector, K: PairKernel<V>>(scene: &Scene, gravity: V) -> Result<SolverConfig<V>, SceneError> {
    let s = &scene.file;
    let mut domain = Domain::OPEN;
    if let Some(p) = &s.periodic {
        // The largest smoothing length the run may reach (a gas's h may grow, and a gas
        // block may have a wider spacing than `dx`).
        let growth = s.scheme.adaptive_h.map_or(1.0, |a| a.max().max(1.0));
        let widest = s.blocks.iter().filter_map(|b| b.spacing).fold(s.scheme.dx, f64::max);
        let reach = 3.0 * K::CUTOFF * s.scheme.h_over_dx * widest * growth;
        for (k, &a) in p.axes.iter().enumerate() {
            let length = p.max[a] - p.min[a];
            let at = At::root().key("periodic").key("axes").index(k);
            if length < reach {
                return Err(scene.error(crate::validate::Invalid {
                    path: at.0,
                    message: format!(
                        "the periodic length {length} along axis {a} is shorter than three kernel supports ({reach}); the cell list needs that"
                    ),
                }));
            }
            domain = domain
                .with_periodic_axis(a, p.min[a], p.max[a])
                .map_err(|e| scene.error(crate::validate::Invalid { path: at.0.clone(), message: e.to_string() }))?;
        }
    }
    if s.scene.dimension == crate::spec::Dimension::Rz {
        // The axis r = 0 reflects a ring that crosses it (r → −r, U^r → −U^r); it is not a
        // wall: the ring kernel already sees the whole neighbourhood across it.
        domain.mirror_below[0] = Some(0.0);
    }
    let shifting = match &s.scheme.shifting {
        None => None,
        Some(sh) => {
            let at = At::root().key("scheme").key("shifting");
            let mut shift = sph_core::shifting::ParticleShifting::new(sh.a, 1.0 / s.scheme.h_over_dx)
                .map_err(|e| scene.error(crate::validate::Invalid { path: at.0.clone(), message: e.to_string() }))?;
            if sh.free_surface {
                shift = shift.with_free_surface();
            }
            shift.correct_fields = sh.correct_fields;
            shift.max_fraction = sh.max_fraction;
            Some(shift)
        }
    };
    let has_gravity = (0..V::DIM).any(|a| gravity.get(a) != 0.0);
    Ok(SolverConfig::<V> {
        domain,
        body_force: has_gravity.then_some(gravity),
        timestep: TimeStepControl { cfl: s.scheme.cfl, ..TimeStepControl::default() },
        integrator: match s.scheme.integrator {
            IntegratorName::Leapfrog => Integrator::Leapfrog,
            IntegratorName::PredictorCorrector => Integrator::PredictorCorrector,
        },
        resort_interval: s.scheme.resort_interval,
        shifting,
        health: HealthLimits { density_band: Some((s.rho0(), 0.5, 2.0)), max_speed: Some(10.0 * s.sound_speed()) },
        ..SolverConfig::default()
    })
}
