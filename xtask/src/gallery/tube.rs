//! The gallery's 1D shock tube (`sod-shock-tube-1d.toml`, run by `sph` as shipped): its
//! density, velocity, pressure and internal energy at the end time against the exact
//! Riemann solution, the particles coloured by the viscosity switch's α, and the L1 density
//! error of the file's own output over [−0.5, 0.5] (what `core/sod` measures of the same
//! set-up built in Rust).

use super::raster::{self, BLACK, Canvas, GREY};
use super::{PANEL, array, grid, run_sph, vtk, write};
use crate::exact::riemann::{Riemann, State};
use std::path::Path;

/// The file's problem: Sod's states, γ = 1.4, the diaphragm at x = 0.
const GAMMA: f64 = 1.4;
const LEFT: State = State { rho: 1.0, u: 0.0, p: 1.0 };
const RIGHT: State = State { rho: 0.125, u: 0.0, p: 0.1 };

/// One particle at the end: x, ρ, v, P, u and α.
struct Sample {
    x: f64,
    values: [f64; 4],
    alpha: f64,
}

/// Runs the tube, draws `sod-shock-tube-1d.png` into `out` and returns the L1 density error.
pub fn shock_tube(sph: &Path, root: &Path, out: &Path, stamp: &str) -> Result<f64, String> {
    let name = "sod-shock-tube-1d";
    let dir = out.join("run").join(name);
    let file = root.join("crates/sph/scenes").join(format!("{name}.toml"));
    let started = std::time::Instant::now();
    run_sph(sph, &file, &[], &dir)?;
    eprintln!("gallery: {name} run in {:.1} s", started.elapsed().as_secs_f64());
    let entries = vtk::read_collection(&dir.join(format!("{name}.pvd")))?;
    let (t, last, _) = entries.last().ok_or_else(|| format!("{}: no snapshots", dir.display()))?.clone();
    let path = dir.join(&last);
    let (_, arrays) = vtk::read_particles(&path)?;
    let get = |n: &str| array(&arrays, n, &path);
    let (points, rho, v, p, u, m, alpha) = (
        get("Points")?,
        get("density")?,
        get("velocity")?,
        get("pressure")?,
        get("energy")?,
        get("mass")?,
        get("alpha")?,
    );
    let exact = Riemann::solve(LEFT, RIGHT, GAMMA).ok_or("vacuum in Sod's problem")?;
    let mut samples = Vec::new();
    let mut l1 = 0.0;
    for k in 0..rho.len() {
        let x = points[3 * k];
        if x.abs() <= 0.5 {
            l1 += m[k] / rho[k] * (rho[k] - exact.sample(x / t).rho).abs();
            samples.push(Sample { x, values: [rho[k], v[3 * k], p[k], u[k]], alpha: alpha[k] });
        }
    }
    let labels = ["density", "velocity", "pressure", "internal energy"];
    let mut panels: Vec<Canvas> = labels
        .iter()
        .enumerate()
        .map(|(k, label)| panel(&samples, k, label, |x| field(&exact.sample(x / t), k)))
        .collect();
    panels[0].text(6, 18, &format!("t = {t:.2}, L1 density error {l1:.2e}"), BLACK, 1);
    let picture = grid(&panels, "alpha", (0.0, 1.0), stamp);
    write(&out.join(format!("{name}.png")), &picture.png()?)?;
    eprintln!("gallery: {name} at t = {t}: L1 density error over [-0.5, 0.5] = {l1:.4e} ({} particles)", samples.len());
    Ok(l1)
}

/// The `k`-th of ρ, v, P and u of an exact state.
fn field(s: &State, k: usize) -> f64 {
    match k {
        0 => s.rho,
        1 => s.u,
        2 => s.p,
        _ => s.p / ((GAMMA - 1.0) * s.rho),
    }
}

/// A panel of the `field`-th value against x ∈ [−0.5, 0.5]: the exact profile as a black
/// line, the particles as discs coloured by α.
fn panel(samples: &[Sample], field: usize, label: &str, exact: impl Fn(f64) -> f64) -> Canvas {
    let (w, h) = (PANEL, 3 * PANEL / 4);
    let (left, right, top, bottom) = (44.0, 10.0, 30.0, 22.0);
    let xs: Vec<f64> = (0..=800).map(|k| -0.5 + k as f64 / 800.0).collect();
    let line: Vec<f64> = xs.iter().map(|&x| exact(x)).collect();
    let all = line.iter().copied().chain(samples.iter().map(|s| s.values[field]));
    let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| (a.0.min(v), a.1.max(v)));
    let pad = 0.06 * (hi - lo).max(1e-12);
    let (lo, hi) = (lo - pad, hi + pad);
    let px = |x: f64, y: f64| {
        (left + (x + 0.5) * (w as f64 - left - right), top + (hi - y) / (hi - lo) * (h as f64 - top - bottom))
    };
    let mut c = Canvas::new(w, h);
    for s in samples {
        let (x, y) = px(s.x, s.values[field]);
        c.disc(x, y, 1.6, raster::colour(s.alpha, 0));
    }
    for k in 1..xs.len() {
        c.line(px(xs[k - 1], line[k - 1]), px(xs[k], line[k]), 1.0, BLACK);
    }
    let (x0, y0) = px(-0.5, lo);
    let (x1, y1) = px(0.5, hi);
    c.line((x0, y0), (x1, y0), 1.0, GREY);
    c.line((x0, y0), (x0, y1), 1.0, GREY);
    for x in [-0.5, 0.0, 0.5] {
        let (sx, _) = px(x, lo);
        c.text(sx as i64 - 8, y0 as i64 + 6, &raster::short(x), GREY, 1);
    }
    c.text(2, y1 as i64, &raster::short(hi - pad), GREY, 1);
    c.text(2, y0 as i64 - 8, &raster::short(lo + pad), GREY, 1);
    c.text(6, 6, &format!("{label} (line: exact)"), BLACK, 1);
    c
}
