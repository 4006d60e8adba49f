//! Distributed smoothed particle hydrodynamics for sph: each rank integrates a slab of the
//! fluid, the particles of the other ranks within reach arrive as a ghost source (the halo),
//! and particles move to the rank that owns them at each re-sort.
//!
//! The core knows nothing of ranks: the halo is a [`sph_core::GhostSource`] whose frame
//! ([`sph_core::GridFrame`]) makes every rank's cell list list the neighbours of its
//! particles in the order the whole set's does, so a run on P ranks gives the bits of the
//! run on one. The transport is a [`Comm`]: MPI (feature `mpi`, rsmpi over the system's
//! OpenMPI) or [`Solo`], one rank without MPI.
//!
//! Explained in [docs: distributed.md](sph-docs:distributed.html).

pub mod cases;
mod comm;
mod distributed;
pub mod folder;
mod halo;
pub mod model;
mod output;
mod partition;
mod wire;

#[cfg(feature = "mpi")]
pub use comm::Mpi;
pub use comm::{Comm, Solo, gather_all};
pub use distributed::{Balance, DistError, Distributed, agree};
pub use halo::{Halo, HaloStats};
pub use output::{ParallelVtk, Walls};
pub use partition::Slabs;
