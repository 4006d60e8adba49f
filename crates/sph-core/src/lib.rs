//! # sph-core
//!
//! Smoothed particle hydrodynamics in 1D, 2D and 3D (dimension chosen by type: `f64`,
//! [`glam::DVec2`], [`glam::DVec3`]): kernels, equations of state, a cell-list neighbour
//! search with periodic axes, the Cartesian SPH operators (σ-family continuity and
//! momentum, artificial and laminar viscosity, stress divergence, δ-SPH density diffusion,
//! gradient estimators and their renormalisation), particle shifting and time integration.
//!
//! The crate knows nothing of walls or axisymmetry and does no file I/O: walls plug in
//! through [`GhostSource`], and the axisymmetric crate reuses the 2D types.
//! Equation numbers refer to the seed report; derivations are in the book (see below).
//!
//! ```
//! use glam::DVec2;
//! use sph_core::{kernel::{CubicSpline, Kernel}, lattice};
//! let pts = lattice::regular(DVec2::ZERO, DVec2::ONE, 0.1).unwrap();
//! assert_eq!(pts.len(), 100);
//! assert!(CubicSpline::value::<DVec2, f64>(0.0, 0.1) > 0.0);
//! ```
//!
//! ## Links to the derivations
//!
//! Each public item's documentation ends with a link to the section of the book that derives
//! or explains it, e.g. [docs: kernels.md](sph-docs:kernels.html) for the kernels. The book is
//! the mdBook in `docs/`, with no hosted copy: the links use the pseudo-scheme `sph-docs:`,
//! and `cargo xtask docs`, which builds the book into `target/docs/` and these API docs into
//! `target/doc/`, rewrites them into relative links between the two. Where the book is
//! absent (docs.rs) the link text names the page and section of `docs/src/`, and the KaTeX
//! header points the link at that page's source in the repository.

pub mod config;
pub mod cpu;
pub mod eos;
pub mod error;
mod fill;
pub mod gather;
pub mod gradient;
pub mod kernel;
pub mod lanes;
pub mod lattice;
pub mod liquid;
pub mod material;
pub mod neighbour;
mod neighbour_sums;
pub mod pairs_once;
pub mod particles;
pub mod shifting;
pub mod solver;
mod step_phases;
pub mod terms;
pub mod vector;

pub use error::{Result, SphError};
pub use glam;
pub use liquid::Liquid;
pub use neighbour::{CellGrid, Domain, GridFrame};
pub use particles::{ParticleInit, ParticleKind, Particles};
pub use solver::{
    Checkpoint, GhostImage, GhostSource, HealthLimits, Integrator, NoGhosts, PairPass, PhaseTimes, SmoothingLength,
    Solver, SolverConfig, TimeStepControl,
};
pub use vector::{Matrix, Vector};

/// The README's example, compiled and run as a doc test.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
