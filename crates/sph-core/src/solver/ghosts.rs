//! The ghost-source seam: how walls (or any boundary) give the core "more particles".

use crate::error::Result;
use crate::neighbour::GridFrame;
use crate::particles::Particles;
use crate::vector::{Matrix, Vector};

/// Something that supplies ghost (boundary) particles each step. Implemented by the walls
/// crate; core never knows what the ghosts stand for.
///
/// Explained in [docs: walls.md](sph-docs:walls.html).
pub trait GhostSource<V: Vector>: Send + Sync {
    /// Appends ghost particles (with every field set) for the fluid state at `time`.
    /// The fluid occupies `0..particles.n_fluid()`; ghosts must be pushed with
    /// [`Particles::push_ghost`].
    fn generate(&mut self, time: f64, particles: &mut Particles<V>) -> Result<()>;
    /// Called after summation density has updated the fluid densities, so ghosts that copy
    /// or extrapolate density can refresh theirs. The default does nothing.
    fn refresh(&mut self, _time: f64, _particles: &mut Particles<V>) -> Result<()> {
        Ok(())
    }
    /// Called before a pass that reuses the last generation's particles after the fluid's
    /// velocities and densities moved on (particle shifting after a leapfrog step's closing
    /// kick). A source whose particles are other fluid particles (a distributed run's halo)
    /// brings theirs up to date; the default does nothing (walls' ghosts keep the values
    /// they were made with, which is what the one-process sums read too).
    ///
    /// Explained in [docs: distributed.md §3](sph-docs:distributed.html#3-the-halo-is-a-ghost-source).
    fn refresh_kinematics(&mut self, _particles: &mut Particles<V>) -> Result<()> {
        Ok(())
    }
    /// Asks the source to record, from the next [`GhostSource::generate`] on, the image of
    /// every ghost it makes ([`GhostSource::images`]): a material with per-particle state
    /// needs them to mirror that state onto the ghosts. Returns false when the source cannot
    /// (the default), and the solver then refuses such a material.
    fn record_images(&mut self) -> bool {
        false
    }
    /// The images of the last generation, one per ghost in order (ghost `g` is particle
    /// `n_fluid + g`), when [`GhostSource::record_images`] was asked for.
    fn images(&self) -> &[GhostImage<V>] {
        &[]
    }
    /// The frame the cell lists of an evaluation are built in, for the particles as the
    /// last [`GhostSource::generate`] left them: the set's own (the default), or, for a
    /// source that adds a part of a larger set (a distributed run's halo), the whole set's
    /// ([`GridFrame`]).
    ///
    /// Explained in [docs: distributed.md §2](sph-docs:distributed.html#2-one-order-for-every-sum).
    fn grid_frame(&self) -> GridFrame<'_> {
        GridFrame::OWN
    }
    /// The largest of `x` over the whole particle set the solver's fluid is part of: `x`
    /// itself (the default), or, for a source that adds a part of a larger set (a distributed
    /// run's halo), the maximum over every part. The solver asks it for the scales that are
    /// maxima over all particles (particle shifting's speed scale).
    ///
    /// Explained in [docs: distributed.md §3](sph-docs:distributed.html#3-the-halo-is-a-ghost-source).
    fn whole_max(&self, x: f64) -> f64 {
        x
    }
}

/// What a ghost is an image of: the fluid particle it mirrors and the orthogonal map of the
/// mirror (`q = I − 2 n nᵀ` for a wall with normal `n`, the product of the walls' maps for a
/// corner image), through which a material's state is seen on the ghost
/// (`material::State::mirror`).
///
/// Explained in [docs: walls.md §1](sph-docs:walls.html#1-the-mirror-image-seed-eq-58).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GhostImage<V: Vector> {
    /// The fluid particle's index.
    pub source: usize,
    /// The orthogonal map of the mirror.
    pub map: V::Matrix,
}

impl<V: Vector> GhostImage<V> {
    /// The image of `source` through a mirror with unit normal `n`: `q = I − 2 n nᵀ`.
    pub fn mirror(source: usize, n: V) -> Self {
        Self { source, map: V::Matrix::identity() - n.outer(n) * 2.0 }
    }
}

/// No boundaries: open or periodic domains.
///
/// Explained in [docs: usage.md, A minimal run](sph-docs:usage.html#a-minimal-run).
#[derive(Clone, Copy, Debug, Default)]
pub struct NoGhosts;

impl<V: Vector> GhostSource<V> for NoGhosts {
    fn generate(&mut self, _time: f64, _particles: &mut Particles<V>) -> Result<()> {
        Ok(())
    }
    /// No ghosts, so no images to record.
    fn record_images(&mut self) -> bool {
        true
    }
}
