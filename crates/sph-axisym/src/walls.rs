//! Walls in the meridional plane: sph-walls' mirror ghosts with ring masses (docs page
//! `axisymmetric.md`, §8).
//!
//! A wall of an axisymmetric body (a floor `z = z0`, a cylinder `r = R`, a cone) is a curve
//! of the meridional half-plane, so [`sph_walls::Walls`] in 2D (`x = r`, `y = z`) already
//! finds the near-wall rings and builds their mirror images, velocities (no-slip or
//! free-slip) and Tait-extrapolated densities. What it cannot know is that a particle is a
//! ring: the ghost of ring `i` mirrored to the radius `r_G` stands for the ring of radius
//! `r_G`, whose volume is `r_G/r_i` times that of `i` (the meridional mirror keeps areas,
//! the ring multiplies them by `2π r`). [`RingWalls`] therefore wraps the 2D walls and sets
//!
//! `m_G = m_i r_G / r_i`,
//!
//! which is the Jacobian `J = (1 + κd)/(1 − κd)` that sph-walls gives a cylinder's ghosts in
//! 3D. Without it the ghost layer behind `r = R` carries too little mass and the summation
//! density of the rings along the outer wall is short by about half the kernel's share of
//! the wall side (test `walls::the_density_of_a_uniform_column_is_uniform_up_to_the_outer_wall`).
//! On a curved meridional wall (a `Circle`: a sphere or a torus in 3D) sph-walls has already
//! multiplied the mass by its in-plane Jacobian, and the two factors compose: for a sphere
//! centred on the axis the product is `((R + d)/(R − d))²`, the 3D radial mirror's Jacobian.
//! A ghost at the source's own radius (any floor or lid, `z = const`) keeps `m_i` exactly,
//! even on the axis. The axis itself needs no ghosts (the ring kernel integrates the whole
//! ring), and a wall on it is rejected.

use crate::error::{AxisymError, Result, positive};
use glam::DVec2;
use sph_core::{GhostImage, GhostSource, Particles, SphError};
use sph_walls::{GhostStats, Motion, Segment, Slip, WallBody, Walls};

/// The mass of the ghost of ring `i` (mass `m_i`, radius `r_i`) mirrored to the radius `r_g`:
/// `m_i r_g/r_i`, the ring mass at `r_g` for the same meridional area and density. Exactly
/// `m_i` when `r_g = r_i` (floors and lids, on the axis too). Errors: `r_g < 0` (a wall that
/// meets the axis obliquely mirrors near-axis rings across it), or `r_i = 0` with
/// `r_g ≠ r_i` (a ring on the axis within a kernel support of a wall off the axis: the
/// body is narrower than one support, and the ratio has no limit).
///
/// Derivation: [docs: axisymmetric.md §8](sph-docs:axisymmetric.html#8-walls-in-the-meridional-plane-ring-mass-ghosts).
#[inline]
pub fn ghost_ring_mass(m_i: f64, r_i: f64, r_g: f64) -> Result<f64> {
    if r_g == r_i {
        return Ok(m_i);
    }
    if !(r_g.is_finite() && r_g >= 0.0) {
        return Err(AxisymError::GhostBehindAxis { r_source: r_i, r_ghost: r_g });
    }
    if !(r_i.is_finite() && r_i > 0.0) {
        return Err(AxisymError::GhostOfAxisRing { r_ghost: r_g });
    }
    Ok(m_i * (r_g / r_i))
}

/// The walls of an axisymmetric body as a [`GhostSource`] for `Solver<DVec2, RingKernel, …>`:
/// [`sph_walls::Walls`] in the meridional plane with ring-mass ghosts ([`ghost_ring_mass`]).
/// Gravity, if any, must be along `z` (a radial body force is not axisymmetric).
///
/// Derivation: [docs: axisymmetric.md §8](sph-docs:axisymmetric.html#8-walls-in-the-meridional-plane-ring-mass-ghosts).
#[derive(Debug)]
pub struct RingWalls {
    walls: Walls<DVec2>,
}

impl RingWalls {
    /// Wraps walls given in the meridional plane (`x = r`, `y = z`). Errors: a wall that lies
    /// on or behind the axis (`max r ≤ 0`: the axis is not a wall), gravity with a radial
    /// component.
    pub fn new(walls: Walls<DVec2>) -> Result<Self> {
        let g = walls.gravity();
        if g.x != 0.0 {
            return Err(AxisymError::InvalidParameter {
                field: "gravity (r component)",
                value: g.x,
                reason: "must be 0: a radial body force is not axisymmetric",
            });
        }
        for body in walls.bodies() {
            for w in body.walls() {
                let (_, hi) = w.bounds();
                if hi.x <= 0.0 {
                    return Err(AxisymError::WallOnAxis { wall: w.name().to_string(), r_max: hi.x });
                }
            }
        }
        Ok(Self { walls })
    }

    /// The wrapped 2D walls.
    pub fn walls(&self) -> &Walls<DVec2> {
        &self.walls
    }

    /// Counters of the last generation (ghosts, corner images, penetrations).
    pub fn stats(&self) -> GhostStats {
        self.walls.stats()
    }
}

/// An open-topped cylinder of radius `radius` standing on `z = 0`: the floor segment from
/// the axis to `(radius, 0)` (normal `+z`) and the side `r = radius` from `z = 0` to
/// `z = height` (normal `−r`), fixed, with slip condition `slip`. Errors name a non-positive
/// or non-finite radius or height.
///
/// Derivation: [docs: axisymmetric.md §8](sph-docs:axisymmetric.html#8-walls-in-the-meridional-plane-ring-mass-ghosts).
pub fn cylinder_tank(radius: f64, height: f64, slip: Slip) -> Result<WallBody<DVec2>> {
    positive("radius", radius)?;
    positive("height", height)?;
    Ok(WallBody::new("cylinder", Motion::fixed(), slip)
        .with_wall(Segment::new("floor", DVec2::ZERO, DVec2::new(radius, 0.0), DVec2::Y)?)
        .with_wall(Segment::new("side", DVec2::new(radius, 0.0), DVec2::new(radius, height), -DVec2::X)?))
}

impl GhostSource<DVec2> for RingWalls {
    fn generate(&mut self, time: f64, particles: &mut Particles<DVec2>) -> sph_core::Result<()> {
        self.walls.generate(time, particles)?;
        let nf = particles.n_fluid();
        for (g, src) in self.walls.ghost_sources().enumerate() {
            let k = nf + g;
            // sph-walls gave the ghost the source's mass times its in-plane Jacobian (1 on a
            // segment); the ring factor r_G/r_i composes with it.
            particles.m[k] = ghost_ring_mass(particles.m[k], particles.x[src].x, particles.x[k].x)
                .map_err(|e| SphError::GhostSource { message: e.to_string() })?;
        }
        Ok(())
    }

    fn refresh(&mut self, time: f64, particles: &mut Particles<DVec2>) -> sph_core::Result<()> {
        self.walls.refresh(time, particles)
    }

    /// The meridional mirrors of the wrapped walls: a state's `(r, z)` components mirror
    /// through them, its hoop component is unchanged (the state type's own `mirror`).
    fn record_images(&mut self) -> bool {
        self.walls.record_images()
    }

    fn images(&self) -> &[GhostImage<DVec2>] {
        self.walls.images()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_ghosts_keep_the_mass_even_on_the_axis() {
        assert_eq!(ghost_ring_mass(2.5, 0.0, 0.0).unwrap(), 2.5);
        assert_eq!(ghost_ring_mass(2.5, 0.3, 0.3).unwrap(), 2.5);
        assert!((ghost_ring_mass(1.0, 0.9, 1.1).unwrap() - 1.1 / 0.9).abs() < 1e-15);
    }
}
