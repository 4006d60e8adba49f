//! # sph-axisym
//!
//! Petschek–Libersky cylindrical (r–z) SPH on top of [`sph_core`]: particles are rings in the
//! meridional half-plane (`x = r`, `y = z` of sph-core's 2D types), each carrying its whole
//! ring's mass. The ring kernel is the azimuthal average of the 3D Gaussian,
//! $W_c = e^{-d^2/h^2} e^{-\beta} I_0(\beta)/(\pi^{3/2} h^3)$, $\beta = 2 r_i r_j/h^2$ (seed §3.1,
//! corrected), so $\rho_i = \sum_j m_j W_c$ is the 3D density and every pair term is the ring average of a 3D SPH sum.
//!
//! * [`bessel`] — overflow-free `e^{−β}I0(β)` and the ratios `I1/I0`, `I2/I0`, `I3/I0` to
//!   ~1e-16 for `β ∈ [0, 1e12]`;
//! * [`kernel`] — [`RingKernel`] (a [`sph_core::kernel::PairKernel`], so the core solver's
//!   summation density, cell list and integrators work unchanged) and [`RingPair`];
//! * [`stress`] — `a_r`, `a_z` from `(σ_rr, σ_θθ, σ_zz, σ_rz)` (seed §3.5.1, corrected);
//! * [`strain`] — `ε̇_rr, ε̇_θθ, ε̇_zz, ε̇_rz`, the density rate and `Ω^θ` (seed §3.5.2–3.5.3);
//! * [`solid`] — [`RingStressDivergence`]: the r–z solid's stress divergence and work, the
//!   hoop stress from the pressure and the meridional block;
//! * [`terms`] — pair terms for the core solver: continuity, pressure with compression work,
//!   Monaghan viscosity with heating, all ring-averaged;
//! * [`fastexp`] — the inline exponential of the hot loop;
//! * [`quadrature`] — brute-force azimuthal quadrature of 3D SPH sums (the reference);
//! * [`setup`] — validated ring particles, ring lattices, the axis domain;
//! * [`walls`] — [`RingWalls`], sph-walls' mirror ghosts in the meridional plane with ring
//!   masses `m_G = m_i r_G/r_i`.
//!
//! The derivation is on the docs page `axisymmetric.md`; seed corrections are in `errata.md`.
//!
//! ```
//! use sph_axisym::{RingPair, bessel};
//! // On the axis the ring kernel is the 3D Gaussian; far from it the ratios stay finite.
//! let p = RingPair::new(0.0, 0.5, 0.0, 0.4);
//! assert_eq!(p.grad_i.x, 0.0);
//! let far = bessel::ratios(1e12);
//! assert!(far.i0e > 0.0 && far.s1 > 0.0 && far.r1 < 1.0);
//! ```
//!
//! ## Links to the derivations
//!
//! Each public item's documentation ends with a link to the section of the book that derives
//! or explains it, e.g. [docs: axisymmetric.md §1](sph-docs:axisymmetric.html#1-the-ring-kernel-from-the-3d-gaussian)
//! for the ring kernel. The book is
//! the mdBook in `docs/`, with no hosted copy: the links use the pseudo-scheme `sph-docs:`,
//! and `cargo xtask docs`, which builds the book into `target/docs/` and these API docs into
//! `target/doc/`, rewrites them into relative links between the two. Where the book is
//! absent (docs.rs) the link text names the page and section of `docs/src/`, and the KaTeX
//! header points the link at that page's source in the repository.

pub mod bessel;
pub mod error;
pub mod fastexp;
pub mod kernel;
pub mod quadrature;
pub mod setup;
pub mod solid;
pub mod strain;
pub mod stress;
pub mod terms;
pub mod walls;

pub use error::{AxisymError, Result};
pub use kernel::{KAPPA, RingKernel, RingPair};
pub use setup::{RingLattice, axis_domain, axis_domain_periodic_z, ring_particles};
pub use solid::{RingStressDivergence, axi_stress};
pub use strain::{RingGradient, StrainRate, strain_rates, strain_rates_renormalised};
pub use stress::{AxiStress, stress_acceleration};
pub use terms::{
    RingArtificialConductivity, RingContinuity, RingFourtakasDiffusion, RingMonaghanViscosity, RingPressure,
};
pub use walls::{RingWalls, cylinder_tank, ghost_ring_mass};

/// The README's example, compiled and run as a doc test.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
