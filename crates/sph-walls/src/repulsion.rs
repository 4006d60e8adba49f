//! The optional safety force against wall penetration (the seed's "extra force to avoid a
//! penetration", §2.3), after the Lennard-Jones-like boundary force of Monaghan (1994).
//! Off unless a scene adds [`WallRepulsion`] (or the soft-core [`WallCushion`]) to its terms.
//! Docs page `walls.md`, §9.

use crate::error::WallError;
use sph_core::Vector;
use sph_core::lanes::Real;
use sph_core::terms::{PairTerm, Pairs, Rates};

/// A short-range repulsion from ghost particles: for a ghost `j` closer than `r0`,
/// `dv_i/dt += D [(r0/r)^12 − (r0/r)^4] x_ij/r²`. A fluid particle's own image sits at twice
/// its distance to the wall, so the force grows as the particle nears the wall; the images of
/// neighbours act within `r0` of them. With ghosts the wall needs no such force in a well-resolved run;
/// it is a guard for steps too large to keep the particles inside.
///
/// Derivation: [docs: walls.md §9](sph-docs:walls.html#9-the-optional-safety-force-wallrepulsion).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallRepulsion {
    r0: f64,
    strength: f64,
}

/// The two parameters of a guard force: both finite and > 0, else an error naming the value.
fn check_guard(r0: f64, strength: f64) -> Result<(), WallError> {
    for (name, v) in [("r0", r0), ("strength", strength)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(WallError::InvalidParameter { name, value: v, reason: "must be finite and > 0" });
        }
    }
    Ok(())
}

impl WallRepulsion {
    /// `r0` (typically the particle spacing) and `strength` `D` (typically `g H` or `c0²/100`,
    /// an acceleration times a length).
    pub fn new(r0: f64, strength: f64) -> Result<Self, WallError> {
        check_guard(r0, strength)?;
        Ok(Self { r0, strength })
    }
}

impl<V: Vector> PairTerm<V> for WallRepulsion {
    const TWO_SIDED: bool = true;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
        let r02 = S::splat(self.r0 * self.r0);
        let on = p.ghost_mask.and(p.r2.lt(r02)).and(p.r2.gt(S::splat(0.0)));
        // Almost every chunk is out of range: one branch each.
        if !on.any() {
            return;
        }
        // Lanes that are off may divide by 0 here; their value is selected out.
        let q2 = r02 / p.r2;
        let q4 = q2 * q2;
        let q12 = q4 * q4 * q4;
        let s = S::splat(self.strength) * (q12 - q4) / p.r2;
        for a in 0..V::DIM {
            acc.dv[a] = acc.dv[a] + on.select(p.x_ij[a] * s, S::splat(0.0));
        }
    }
    /// A ghost-pair term: nothing between fluid particles.
    #[inline(always)]
    fn pair_both<S: Real>(&self, _p: &Pairs<'_, V, S>, _i: &mut Rates<S>, _j: &mut Rates<S>) {}
}

/// A soft-core wall cushion: for a ghost `j` closer than `r0`,
/// `dv_i/dt += (D/r0) (r0/r − 1)² x_ij/r`.
///
/// Unlike [`WallRepulsion`]'s `r⁻¹²` core it is gentle where it starts (zero with zero slope at
/// `r0`, and `(D/r0)·2.25` at `r = 0.4 r0`), so a particle placed or pushed close to a wall by
/// a disordered start is eased off instead of being shot away; its potential still grows like
/// `D r0/r` as `r → 0`, so no finite speed carries a particle through. It is meant for the gap
/// a mirror ghost layer leaves: a particle that reaches the wall itself coincides with its own
/// image, and by symmetry the ghost layer's normal force on it vanishes (docs `walls.md`, §9.2).
/// With `r0 = dx/2` (the own image acts when the particle is within `dx/4` of the wall) a
/// regular lattice, whose first row is `dx/2` from the wall, never feels it.
///
/// Derivation: [docs: walls.md §9.2](sph-docs:walls.html#92-the-gap-a-mirror-layer-leaves-wallcushion).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallCushion {
    r0: f64,
    /// `D/r0`.
    scale: f64,
}

impl WallCushion {
    /// `r0` (typically half the particle spacing) and `strength` `D` (an acceleration times a
    /// length, e.g. `0.005 c0²`).
    pub fn new(r0: f64, strength: f64) -> Result<Self, WallError> {
        check_guard(r0, strength)?;
        Ok(Self { r0, scale: strength / r0 })
    }
}

impl<V: Vector> PairTerm<V> for WallCushion {
    const TWO_SIDED: bool = true;
    #[inline(always)]
    fn pair<S: Real>(&self, p: &Pairs<'_, V, S>, acc: &mut Rates<S>) {
        let zero = S::splat(0.0);
        let on = p.ghost_mask.and(p.r2.lt(S::splat(self.r0 * self.r0))).and(p.r2.gt(zero));
        if !on.any() {
            return;
        }
        // Lanes that are off may divide by 0 here; they keep their sums as they are.
        let r = p.r2.sqrt();
        let s = S::splat(self.r0) / r - S::splat(1.0);
        let k = S::splat(self.scale) * s * s / r;
        for a in 0..V::DIM {
            acc.dv[a] = on.select(acc.dv[a] + p.x_ij[a] * k, acc.dv[a]);
        }
    }
    /// A ghost-pair term: nothing between fluid particles.
    #[inline(always)]
    fn pair_both<S: Real>(&self, _p: &Pairs<'_, V, S>, _i: &mut Rates<S>, _j: &mut Rates<S>) {}
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{GhostDensity, Motion, PointWall, Slip, WallBody, Walls};
    use sph_core::eos::LinearEos;
    use sph_core::kernel::CubicSpline;
    use sph_core::{ParticleInit, Particles, Solver, SolverConfig};

    /// A particle moving fast at a wall with a time step far too large for the pressure to
    /// stop it: with the safety force it is pushed back before it crosses.
    #[test]
    fn repulsion_pushes_a_particle_off_the_wall() {
        let run = |with: bool| -> f64 {
            let init = [ParticleInit { x: -0.02, v: 1.0, m: 0.1, rho: 1.0, h: 0.1, u: 0.0 }];
            let walls = Walls::new(2.0, 0.0, GhostDensity::Mirror).unwrap().with_body(
                WallBody::new("wall", Motion::fixed(), Slip::NoSlip).with_wall(PointWall::new("w", 0.0, -1.0).unwrap()),
            );
            let eos = LinearEos::new(1.0, 1.0, 0.0).unwrap();
            let p = Particles::from_init(&init).unwrap();
            let cfg = SolverConfig::default();
            if with {
                let mut s = Solver::<f64, CubicSpline, _, _, _>::new(
                    p,
                    cfg,
                    eos,
                    (WallRepulsion::new(0.1, 10.0).unwrap(),),
                    walls,
                )
                .unwrap();
                s.evaluate().unwrap();
                s.rates()[0].dv
            } else {
                let mut s = Solver::<f64, CubicSpline, _, _, _>::new(p, cfg, eos, (), walls).unwrap();
                s.evaluate().unwrap();
                s.rates()[0].dv
            }
        };
        assert!(run(true) < -1.0, "the force must point away from the wall (−x)");
        assert!(WallCushion::new(0.1, 0.0).is_err());
        assert_eq!(run(false), 0.0);
        assert!(WallRepulsion::new(0.0, 1.0).is_err());
    }

    /// The cushion: nothing at or beyond r0, gentle just inside, and a push off the wall that
    /// grows without bound as the particle nears its own image.
    #[test]
    fn cushion_is_zero_outside_r0_and_grows_towards_the_wall() {
        let accel = |d: f64| -> f64 {
            let init = [ParticleInit { x: -d, v: 0.0, m: 0.1, rho: 1.0, h: 0.1, u: 0.0 }];
            let walls = Walls::new(2.0, 0.0, GhostDensity::Mirror).unwrap().with_body(
                WallBody::new("wall", Motion::fixed(), Slip::NoSlip).with_wall(PointWall::new("w", 0.0, -1.0).unwrap()),
            );
            let eos = LinearEos::new(1.0, 1.0, 0.0).unwrap();
            let p = Particles::from_init(&init).unwrap();
            let terms = (WallCushion::new(0.05, 1.0).unwrap(),);
            let mut s =
                Solver::<f64, CubicSpline, _, _, _>::new(p, SolverConfig::default(), eos, terms, walls).unwrap();
            s.evaluate().unwrap();
            s.rates()[0].dv
        };
        // Own image at 2d: r0 = 0.05 reached at d = 0.025.
        assert_eq!(accel(0.03), 0.0);
        assert_eq!(accel(0.025), 0.0);
        // d = 0.01: r = 0.02, (D/r0)(r0/r − 1)² = 20 · 2.25 = 45, away from the wall (−x).
        let a = accel(0.01);
        assert!((a + 45.0).abs() < 1e-9, "{a}");
        assert!(accel(0.001) < 100.0 * a, "grows as the particle nears the wall");
    }
}
