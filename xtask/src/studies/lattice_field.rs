//! Shared set-up of the lattice studies: a periodic unit box filled with a (possibly
//! perturbed) lattice of equal-volume particles.

use sph_core::gather::Neighbourhood;
use sph_core::{CellGrid, Domain, Vector, kernel::Kernel, lattice};

/// Particles of a periodic unit box.
pub struct LatticeBox<V: Vector> {
    /// Positions.
    pub x: Vec<V>,
    /// Masses.
    pub m: Vec<f64>,
    /// Densities.
    pub rho: Vec<f64>,
    /// Smoothing lengths.
    pub h: Vec<f64>,
    /// Cell list.
    pub grid: CellGrid<V>,
    /// Lattice spacing.
    pub dx: f64,
}

impl<V: Vector> LatticeBox<V> {
    /// `n` particles per side, `h = h_over_dx · dx`, perturbed by `jitter · dx`.
    pub fn new<K: Kernel>(n: usize, h_over_dx: f64, jitter: f64, seed: u64) -> Result<Self, String> {
        let dx = 1.0 / n as f64;
        let mut x = lattice::regular(V::zero(), V::splat(1.0), dx).map_err(|e| e.to_string())?;
        if jitter > 0.0 {
            lattice::perturb(&mut x, dx, jitter, seed);
        }
        let domain = Domain::periodic_box(V::zero(), V::splat(1.0)).map_err(|e| e.to_string())?;
        for p in &mut x {
            *p = domain.wrap(*p);
        }
        let vol = dx.powi(V::DIM as i32);
        let h = h_over_dx * dx;
        let len = x.len();
        let mut grid = CellGrid::new();
        grid.build(&x, K::SUPPORT * h, &domain).map_err(|e| e.to_string())?;
        Ok(Self { x, m: vec![vol; len], rho: vec![1.0; len], h: vec![h; len], grid, dx })
    }

    /// The neighbourhood view for the estimators.
    pub fn nb(&self) -> Neighbourhood<'_, V> {
        Neighbourhood { grid: &self.grid, x: &self.x, m: &self.m, rho: &self.rho, h: &self.h }
    }
}

/// `Π_a sin(2π x_a + a)`: smooth, periodic, no lattice symmetry.
pub fn field<V: Vector>(p: V) -> f64 {
    (0..V::DIM).map(|a| (2.0 * core::f64::consts::PI * p.get(a) + 0.3 * a as f64).sin()).product()
}

/// Exact gradient of [`field`].
pub fn field_gradient<V: Vector>(p: V) -> V {
    let tau = 2.0 * core::f64::consts::PI;
    V::from_fn(|a| {
        (0..V::DIM)
            .map(|b| {
                let arg = tau * p.get(b) + 0.3 * b as f64;
                if a == b { tau * arg.cos() } else { arg.sin() }
            })
            .product()
    })
}

/// RMS of a slice.
pub fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), e| (s + e * e, n + 1));
    (s / n.max(1) as f64).sqrt()
}
