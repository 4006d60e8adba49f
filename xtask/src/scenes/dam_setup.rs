//! The dam break of `cargo xtask run dam-break-2d/3d`, `cargo xtask bench` and
//! `cargo xtask stress` (one set-up for all three), at a chosen size, kernel and h/dx, with
//! every optional part (viscosity, diffusion, gravity, walls) chosen by the caller's types, so
//! the same scene can be timed with and without each of them.

use crate::studies::walls_tank::{tank_2d, tank_3d, walls, water_column};
use glam::{DVec2, DVec3};
use sph_core::eos::Tait;
use sph_core::kernel::PairKernel;
use sph_core::terms::{Continuity, FourtakasDiffusion, MonaghanViscosity, Pressure, SigmaTwo};
use sph_core::{GhostSource, HealthLimits, Liquid, Particles, Solver, SolverConfig, Vector};
use sph_walls::{Motion, NoWallTension, Slip, WallRepulsion, Walls};

/// Column width (the reference length) and gravity.
const A: f64 = 1.0;
const G: f64 = 1.0;

/// Size and discretisation of a dam break.
#[derive(Clone, Copy, Debug)]
pub struct DamBreak {
    /// Particles across the column width `a` (the column is a × 2a, or a × a × 2a).
    pub n: usize,
    /// Smoothing length over particle spacing.
    pub h_over_dx: f64,
}

impl DamBreak {
    /// Spacing.
    pub fn dx(&self) -> f64 {
        A / self.n as f64
    }
    /// Sound speed: ten times √(2 g a), the speed of a free fall from the column's half height.
    pub fn c0(&self) -> f64 {
        10.0 * (G * 2.0 * A).sqrt()
    }
    /// The water: ρ0 = 1, c0 (see [`DamBreak::c0`]), γ = 7, gravity along the last axis;
    /// the one place the scene's EOS, δ-SPH term, ghost density and body force read.
    pub fn liquid<V: Vector>(&self) -> Result<Liquid<V>, String> {
        Liquid::new(1.0, self.c0(), 7.0, self.gravity()).map_err(|e| e.to_string())
    }
    /// The Tait EOS of the water.
    pub fn eos(&self) -> Result<Tait, String> {
        self.liquid::<f64>()?.tait().map_err(|e| e.to_string())
    }
    /// `n` for about `target` fluid particles in dimension `dim` (2 n^dim of them).
    pub fn for_particles(target: f64, dim: usize, h_over_dx: f64) -> DamBreak {
        DamBreak { n: (target / 2.0).powf(1.0 / dim as f64).round().max(4.0) as usize, h_over_dx }
    }
    /// Gravity along the last axis.
    pub fn gravity<V: Vector>(&self) -> V {
        let mut g = V::zero();
        g.set(V::DIM - 1, -G);
        g
    }
    /// The water column, hydrostatic density.
    pub fn particles<V: Vector>(&self, extent: V) -> Result<Particles<V>, String> {
        let dx = self.dx();
        let init = water_column(extent * A, dx, self.h_over_dx * dx, &self.eos()?, G)?;
        Particles::from_init(&init).map_err(|e| e.to_string())
    }
    /// Solver configuration (leapfrog, one evaluation per step, CFL 0.25), with or without
    /// gravity.
    pub fn config<V: Vector>(&self, gravity: bool) -> SolverConfig<V> {
        SolverConfig::<V> {
            body_force: gravity.then(|| self.gravity()),
            health: HealthLimits { density_band: Some((1.0, 0.5, 2.0)), max_speed: Some(10.0 * self.c0()) },
            ..Default::default()
        }
    }
    /// The scene's terms: continuity, σ = 2 pressure, no wall tension with the wall
    /// repulsion guard, Monaghan viscosity α = 0.02, δ-SPH density diffusion (Fourtakas,
    /// δ = 0.1) — the physics of the peers' dam breaks and of `cargo xtask run dam-break-2d`.
    pub fn full_terms<V: Vector>(&self) -> Result<FullTerms<V>, String> {
        Ok((
            Continuity(SigmaTwo),
            Pressure::<SigmaTwo, false>(SigmaTwo),
            NoWallTension(SigmaTwo),
            WallRepulsion::new(self.dx(), 0.01 * self.c0() * self.c0()).map_err(|e| e.to_string())?,
            MonaghanViscosity::<false>::new(0.02, 0.0).map_err(|e| e.to_string())?,
            self.liquid::<V>()?.fourtakas(0.1).map_err(|e| e.to_string())?,
        ))
    }
    /// The walls of the tank (free slip, Tait ghost density) for kernel `K`.
    pub fn walls_2d<K: PairKernel<DVec2>>(&self) -> Result<Walls<DVec2>, String> {
        walls::<DVec2, K>(&self.liquid()?, tank_2d(4.0 * A, 3.0 * A, Motion::fixed(), Slip::FreeSlip)?)
    }
    /// The 3D tank.
    pub fn walls_3d<K: PairKernel<DVec3>>(&self) -> Result<Walls<DVec3>, String> {
        walls::<DVec3, K>(&self.liquid()?, tank_3d(4.0 * A, A, 3.0 * A, Slip::FreeSlip)?)
    }
    /// Column extent in 2D.
    pub const EXTENT_2D: DVec2 = DVec2::new(1.0, 2.0);
    /// Column extent in 3D.
    pub const EXTENT_3D: DVec3 = DVec3::new(1.0, 1.0, 2.0);
}

/// The full dam-break term tuple.
pub type FullTerms<V> = (
    Continuity<SigmaTwo>,
    Pressure<SigmaTwo, false>,
    NoWallTension<SigmaTwo>,
    WallRepulsion,
    MonaghanViscosity<false>,
    FourtakasDiffusion<V>,
);

/// Builds a solver for a dam break.
pub fn solver<V, K, T, G>(
    d: &DamBreak,
    extent: V,
    gravity: bool,
    terms: T,
    ghosts: G,
) -> Result<Solver<V, K, Tait, T, G>, String>
where
    V: Vector,
    K: PairKernel<V>,
    T: sph_core::terms::PairTerm<V>,
    G: GhostSource<V>,
{
    Solver::new(d.particles(extent)?, d.config(gravity), d.eos()?, terms, ghosts).map_err(|e| e.to_string())
}
