//! Shared set-up of the wall-bounded studies: a 2D (or 3D) tank of still water.

use glam::{DVec2, DVec3};
use sph_core::eos::Tait;
use sph_core::kernel::PairKernel;
use sph_core::{Liquid, ParticleInit, Vector, lattice};
use sph_walls::{Motion, Rectangle, Segment, Slip, WallBody, Walls};

/// Exact weakly compressible hydrostatic density at depth `depth` below a free surface
/// where ρ = ρ0 ([`Tait::hydrostatic_density`]).
pub fn hydrostatic_density(eos: &Tait, g: f64, depth: f64) -> f64 {
    eos.hydrostatic_density(g, depth)
}

/// Segments of an open-topped 2D tank `[0, width] × [0, height]` (no-slip unless told).
pub fn tank_2d(width: f64, height: f64, motion: Motion<DVec2>, slip: Slip) -> Result<WallBody<DVec2>, String> {
    let e = |e: sph_walls::WallError| e.to_string();
    Ok(WallBody::new("tank", motion, slip)
        .with_wall(Segment::new("floor", DVec2::ZERO, DVec2::new(width, 0.0), DVec2::Y).map_err(e)?)
        .with_wall(Segment::new("left", DVec2::ZERO, DVec2::new(0.0, height), DVec2::X).map_err(e)?)
        .with_wall(Segment::new("right", DVec2::new(width, 0.0), DVec2::new(width, height), -DVec2::X).map_err(e)?))
}

/// Faces of an open-topped 3D tank `[0, lx] × [0, ly] × [0, lz]`, gravity along −z.
pub fn tank_3d(lx: f64, ly: f64, lz: f64, slip: Slip) -> Result<WallBody<DVec3>, String> {
    let e = |e: sph_walls::WallError| e.to_string();
    let (x, y, z) = (DVec3::X, DVec3::Y, DVec3::Z);
    Ok(WallBody::new("tank", Motion::fixed(), slip)
        .with_wall(Rectangle::new("floor", DVec3::ZERO, x * lx, y * ly, z).map_err(e)?)
        .with_wall(Rectangle::new("x0", DVec3::ZERO, y * ly, z * lz, x).map_err(e)?)
        .with_wall(Rectangle::new("x1", x * lx, y * ly, z * lz, -x).map_err(e)?)
        .with_wall(Rectangle::new("y0", DVec3::ZERO, x * lx, z * lz, y).map_err(e)?)
        .with_wall(Rectangle::new("y1", y * ly, x * lx, z * lz, -y).map_err(e)?))
}

/// A still-water column filling `[0, extent]` (last axis vertical, free surface at the top)
/// on a lattice of spacing `dx`, with the exact hydrostatic density and masses `ρ dx^d`.
pub fn water_column<V: Vector>(extent: V, dx: f64, h: f64, eos: &Tait, g: f64) -> Result<Vec<ParticleInit<V>>, String> {
    let up = V::DIM - 1;
    let depth_total = extent.get(up);
    let pts = lattice::regular(V::zero(), extent, dx).map_err(|e| e.to_string())?;
    Ok(pts
        .into_iter()
        .map(|x| {
            let rho = hydrostatic_density(eos, g, depth_total - x.get(up));
            ParticleInit { x, v: V::zero(), m: rho * dx.powi(V::DIM as i32), rho, h, u: 0.0 }
        })
        .collect())
}

/// Walls in the liquid `liquid` (its gravity and Tait ghost density) for kernel `K`.
pub fn walls<V: Vector, K: PairKernel<V>>(liquid: &Liquid<V>, body: WallBody<V>) -> Result<Walls<V>, String> {
    Ok(Walls::for_liquid(K::CUTOFF, liquid).map_err(|e| e.to_string())?.with_body(body))
}
