//! Shared set-up of the axisymmetric studies: a cell-centred ring lattice in the meridional
//! half-plane (`x = r`, `y = z`) with its cell list, optionally periodic in z.

use glam::DVec2;
use sph_axisym::{KAPPA, RingLattice, axis_domain, axis_domain_periodic_z};
use sph_core::CellGrid;
use sph_core::gather::Neighbourhood;

/// Rings of the lattice `0 < r < r_max`, `z0 < z < z1`, spacing `1/n`, `h = η/n`.
pub struct RingBox {
    /// Positions `(r, z)`.
    pub x: Vec<DVec2>,
    /// Ring masses `ρ 2π r Δ²` (ρ = 1).
    pub m: Vec<f64>,
    /// Densities (1).
    pub rho: Vec<f64>,
    /// Smoothing lengths.
    pub h: Vec<f64>,
    /// Cell list over `x` (radius κh).
    pub grid: CellGrid<DVec2>,
}

impl RingBox {
    /// Builds the lattice; `periodic` makes z periodic on `[z0, z1)`.
    pub fn new(r_max: f64, z0: f64, z1: f64, n: usize, eta: f64, periodic: bool) -> Result<Self, String> {
        let dx = 1.0 / n as f64;
        let lattice = RingLattice { r_max, z_min: z0, z_max: z1, dx, eta, rho0: 1.0, u0: 0.0 };
        let init = lattice.build().map_err(|e| e.to_string())?;
        let domain = if periodic { axis_domain_periodic_z(z0, z1).map_err(|e| e.to_string())? } else { axis_domain() };
        let x: Vec<DVec2> = init.iter().map(|p| p.x).collect();
        let mut grid = CellGrid::new();
        grid.build(&x, KAPPA * eta * dx, &domain).map_err(|e| e.to_string())?;
        Ok(Self {
            m: init.iter().map(|p| p.m).collect(),
            rho: init.iter().map(|p| p.rho).collect(),
            h: init.iter().map(|p| p.h).collect(),
            x,
            grid,
        })
    }

    /// The neighbourhood view.
    pub fn nb(&self) -> Neighbourhood<'_, DVec2> {
        Neighbourhood { grid: &self.grid, x: &self.x, m: &self.m, rho: &self.rho, h: &self.h }
    }
}

/// Largest absolute value of an iterator (0 when empty).
pub fn max_abs(v: impl Iterator<Item = f64>) -> f64 {
    v.fold(0.0f64, |a, b| a.max(b.abs()))
}
