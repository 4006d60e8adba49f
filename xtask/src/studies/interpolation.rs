//! `core/interpolation`: SPH interpolation of a smooth periodic field on regular lattices.

use super::lattice_field::{LatticeBox, field, rms};
use crate::verify::{Ctx, Outcome, Series, Study};
use glam::{DVec2, DVec3};
use sph_core::Vector;
use sph_core::gradient::interpolate;
use sph_core::kernel::{Kernel, WendlandC4};

pub const STUDY: Study = Study {
    id: "core/interpolation",
    description: "SPH interpolant ⟨f⟩ = Σ V_j f_j W_ij of a smooth periodic field on regular 2D and 3D lattices, h/dx fixed: smoothing error O(h²).",
    full_only: false,
    run,
};

/// h/dx of the study. With h/dx fixed the lattice (aliasing) error is a constant fraction
/// of f set by the kernel's Fourier transform at the lattice wavenumber; for Wendland C4
/// at h/dx = 2 it is far below the O(h²) smoothing error over the resolutions used.
const H_OVER_DX: f64 = 2.0;

fn error<V: Vector, K: Kernel>(n: usize) -> Result<f64, String> {
    let b = LatticeBox::<V>::new::<K>(n, H_OVER_DX, 0.0, 0)?;
    let f: Vec<f64> = b.x.iter().map(|p| field(*p)).collect();
    let mut out = vec![0.0; b.x.len()];
    interpolate::<V, K>(&b.nb(), &f, false, &mut out);
    Ok(rms(out.iter().zip(&f).map(|(a, e)| a - e)))
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let n2: Vec<usize> = if ctx.full { vec![16, 32, 64, 128, 256] } else { vec![16, 32, 64, 128] };
    let n3: Vec<usize> = if ctx.full { vec![16, 24, 32, 48] } else { vec![16, 24, 32] };
    let e2 = n2.iter().map(|&n| error::<DVec2, WendlandC4>(n)).collect::<Result<Vec<_>, _>>()?;
    let e3 = n3.iter().map(|&n| error::<DVec3, WendlandC4>(n)).collect::<Result<Vec<_>, _>>()?;
    Ok(Outcome {
        series: vec![
            Series::ordered("2D Wendland C4, h/dx = 2", n2.iter().map(|&n| n as f64).collect(), e2, 2.0, 1.8),
            Series::ordered("3D Wendland C4, h/dx = 2", n3.iter().map(|&n| n as f64).collect(), e3, 2.0, 1.8),
        ],
        checks: vec![],
        notes: vec!["f = Π sin(2π x_a + 0.3a); RMS error over all particles; periodic unit box.".into()],
        resolution_label: "particles per unit length".into(),
        error_label: "RMS interpolation error".into(),
    })
}
