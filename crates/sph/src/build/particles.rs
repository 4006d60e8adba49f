//! The fluid particles of a scene's blocks: lattice points cut to each shape, their
//! velocity, hydrostatic density and mass; overlapping blocks and empty ones refused. In r–z
//! each point is a ring: its mass is that of the whole ring, `ρ 2π r dx²`.

use crate::spec::{BlockShape, Dimension, Hydrostatic, SceneFile, VelocitySpec};
use crate::validate::{At, Invalid};
use sph_core::eos::{IdealGas, Tait};
use sph_core::{ParticleInit, Vector, lattice};
use std::collections::HashMap;
use std::path::Path;

/// The particles of every block, in block order, and how many each block gave.
///
/// [docs: scene-files.md §2.4](sph-docs:scene-files.html#24-block-fluid-particles).
pub fn particles<V: Vector>(s: &SceneFile, dir: &Path) -> Result<(Vec<ParticleInit<V>>, Vec<usize>), Invalid> {
    let rings = s.scene.dimension == Dimension::Rz;
    let mut all = Vec::new();
    let mut counts = Vec::new();
    for (k, b) in s.blocks.iter().enumerate() {
        let at = At::root().key("block").index(k);
        let shape = b.shape().or_else(|m| at.fail(m))?;
        // A gas block may have its own spacing (equal masses across a density jump).
        let dx = b.spacing.unwrap_or(s.scheme.dx);
        let h = s.scheme.h_over_dx * dx;
        let mut points = points::<V>(&at.key(shape.key()), shape, dx, dir)?;
        if let Some(w) = &b.within {
            points.retain(|x| (0..V::DIM).all(|a| x.get(a) >= w.min[a] && x.get(a) <= w.max[a]));
        }
        if rings {
            // The meridional half-plane: a sphere about a point of the axis keeps its half at
            // r > 0 (a ball); every other shape must lie there already.
            if matches!(shape, BlockShape::Sphere(_)) {
                points.retain(|x| x.get(0) > 0.0);
            }
            if let Some(x) = points.iter().find(|x| x.get(0) <= 0.0) {
                return at.key(shape.key()).fail(format!(
                    "has a particle at r = {} (at {x:?}): an r–z block lies at r > 0, each particle a ring about the axis",
                    x.get(0)
                ));
            }
        }
        if points.is_empty() {
            return at.fail(format!("the block holds no particle at dx = {dx} (is it smaller than the spacing?)"));
        }
        // The top of a box is its `max`; of another shape, its highest lattice cell's top.
        let top = match shape {
            BlockShape::Box(x) => x.max[V::DIM - 1],
            _ => points.iter().map(|p| p.get(V::DIM - 1)).fold(f64::NEG_INFINITY, f64::max) + 0.5 * dx,
        };
        let surface = match b.hydrostatic {
            None | Some(Hydrostatic::Top(false)) => None,
            Some(Hydrostatic::Top(true)) => Some(top),
            Some(Hydrostatic::Surface(z)) => Some(z),
        };
        let velocity = velocity_field::<V>(b.velocity.as_ref());
        let g = s.gravity().0.map_or(0.0, |g| -g[V::DIM - 1]);
        // A liquid block may start hydrostatic (the validation refuses it for a solid).
        let tait = match (&s.liquid, surface) {
            (Some(l), Some(z)) => Some((
                Tait::new(l.rho0, l.c0, l.gamma, l.p0).or_else(|e| At::root().key("liquid").fail(e.to_string()))?,
                z,
            )),
            _ => None,
        };
        // A gas block's own density and pressure, its internal energy u = P/((γ − 1) ρ).
        let (rho0, u) = match &s.gas {
            Some(gas) => {
                let rho = b.density.unwrap_or(gas.rho0);
                let eos =
                    IdealGas::new(gas.gamma).or_else(|e| At::root().key("gas").key("gamma").fail(e.to_string()))?;
                (rho, eos.energy(rho, b.pressure.unwrap_or(gas.pressure)))
            }
            None => (s.rho0(), 0.0),
        };
        counts.push(points.len());
        all.extend(points.into_iter().map(|x| {
            let rho = tait.map_or(rho0, |(tait, z)| tait.hydrostatic_density(g, z - x.get(V::DIM - 1)));
            // A ring's volume is 2π r times its meridional area dx².
            let volume = dx.powi(V::DIM as i32) * if rings { core::f64::consts::TAU * x.get(0) } else { 1.0 };
            ParticleInit { x, v: velocity(x), m: rho * volume, rho, h, u }
        }));
    }
    no_overlap::<V>(&all, &counts, s.scheme.dx)?;
    Ok((all, counts))
}

/// A block's initial velocity at each point: its vector, or `radial (x − c)/|x − c|` (zero
/// at the centre itself).
fn velocity_field<V: Vector>(spec: Option<&VelocitySpec>) -> impl Fn(V) -> V {
    let (uniform, radial) = match spec {
        None => (V::zero(), None),
        Some(VelocitySpec::Uniform(v)) => (V::from_fn(|a| v[a]), None),
        Some(VelocitySpec::Radial(r)) => {
            let c = r.centre.as_ref().map_or(V::zero(), |c| V::from_fn(|a| c[a]));
            (V::zero(), Some((r.radial, c)))
        }
    };
    move |x| match radial {
        None => uniform,
        Some((speed, c)) => {
            let d = x - c;
            let n = d.norm();
            if n > 0.0 { V::from_fn(|a| d.get(a) / n * speed) } else { V::zero() }
        }
    }
}

/// The lattice points of one block.
fn points<V: Vector>(at: &At, shape: BlockShape<'_>, dx: f64, dir: &Path) -> Result<Vec<V>, Invalid> {
    let vec = |v: &[f64]| V::from_fn(|a| v[a]);
    match shape {
        // The box's own lattice (every side a whole number of spacings), as the built-in
        // scenes laid it.
        BlockShape::Box(b) => lattice::regular(vec(&b.min), vec(&b.max), dx).or_else(|e| at.fail(e.to_string())),
        BlockShape::Sphere(b) => {
            let (c, radius) = (vec(&b.centre), b.radius);
            Ok(cut(c - V::splat(radius), c + V::splat(radius), dx, |x| (x - c).norm() <= radius))
        }
        BlockShape::Cylinder(b) => {
            let (c, length) = (vec(&b.centre), b.length);
            let (r, ri) = (b.radius, b.inner_radius);
            let mut hi = c + V::splat(r);
            if V::DIM == 3 {
                hi.set(2, c.get(2) + length.unwrap_or(0.0));
            }
            let mut lo = c - V::splat(r);
            if V::DIM == 3 {
                lo.set(2, c.get(2));
            }
            Ok(cut(lo, hi, dx, |x| {
                let d = (x.get(0) - c.get(0)).hypot(x.get(1) - c.get(1));
                d <= r && d >= ri
            }))
        }
        BlockShape::Polygon(b) => {
            let pts: Vec<[f64; 2]> = b.points.iter().map(|p| [p[0], p[1]]).collect();
            let lo = V::from_fn(|a| pts.iter().map(|p| p[a]).fold(f64::INFINITY, f64::min));
            let hi = V::from_fn(|a| pts.iter().map(|p| p[a]).fold(f64::NEG_INFINITY, f64::max));
            Ok(cut(lo, hi, dx, |x| inside_polygon(&pts, x.get(0), x.get(1))))
        }
        BlockShape::Csv(b) => read_points::<V>(&at.key("file"), &dir.join(&b.file)),
    }
}

/// The points of the lattice `(i + ½) dx` (anchored at the origin) in `[lo, hi]` for which
/// `keep` holds.
fn cut<V: Vector>(lo: V, hi: V, dx: f64, keep: impl Fn(V) -> bool) -> Vec<V> {
    let first: [i64; 3] = core::array::from_fn(|a| if a < V::DIM { (lo.get(a) / dx - 0.5).ceil() as i64 } else { 0 });
    let last: [i64; 3] = core::array::from_fn(|a| if a < V::DIM { (hi.get(a) / dx - 0.5).floor() as i64 } else { 0 });
    let mut out = Vec::new();
    for k in first[2]..=last[2] {
        for j in first[1]..=last[1] {
            for i in first[0]..=last[0] {
                let idx = [i, j, k];
                let x = V::from_fn(|a| (idx[a] as f64 + 0.5) * dx);
                if keep(x) {
                    out.push(x);
                }
            }
        }
    }
    out
}

/// Even–odd rule.
fn inside_polygon(p: &[[f64; 2]], x: f64, y: f64) -> bool {
    let mut inside = false;
    let mut j = p.len() - 1;
    for i in 0..p.len() {
        let (a, b) = (p[i], p[j]);
        if (a[1] > y) != (b[1] > y) && x < (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]) + a[0] {
            inside = !inside;
        }
        j = i;
    }
    inside
}

/// `x,y[,z]` per line; a first line that does not parse is a header.
fn read_points<V: Vector>(at: &At, path: &Path) -> Result<Vec<V>, Invalid> {
    let text = std::fs::read_to_string(path).or_else(|e| at.fail(format!("{}: {e}", path.display())))?;
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let values: Result<Vec<f64>, _> = line.split(',').map(|v| v.trim().parse::<f64>()).collect();
        match values {
            Ok(v) if v.len() >= V::DIM && v[..V::DIM].iter().all(|x| x.is_finite()) => out.push(V::from_fn(|a| v[a])),
            Ok(v) => {
                return at.fail(format!(
                    "{}:{}: {} values, need {} finite ones",
                    path.display(),
                    k + 1,
                    v.len(),
                    V::DIM
                ));
            }
            Err(_) if k == 0 => {}
            Err(e) => return at.fail(format!("{}:{}: {e}", path.display(), k + 1)),
        }
    }
    Ok(out)
}

/// No particle of a block closer than half a spacing to one of another block.
fn no_overlap<V: Vector>(all: &[ParticleInit<V>], counts: &[usize], dx: f64) -> Result<(), Invalid> {
    if counts.len() < 2 {
        return Ok(());
    }
    let block_of: Vec<usize> = counts.iter().enumerate().flat_map(|(b, &n)| core::iter::repeat_n(b, n)).collect();
    let cell =
        |x: V| -> [i64; 3] { core::array::from_fn(|a| if a < V::DIM { (x.get(a) / dx).floor() as i64 } else { 0 }) };
    let mut cells: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    for (k, p) in all.iter().enumerate() {
        cells.entry(cell(p.x)).or_default().push(k);
    }
    let reach: i64 = 1;
    for (k, p) in all.iter().enumerate() {
        let c = cell(p.x);
        for dz in if V::DIM == 3 { -reach..=reach } else { 0..=0 } {
            for dy in if V::DIM >= 2 { -reach..=reach } else { 0..=0 } {
                for dxc in -reach..=reach {
                    let Some(list) = cells.get(&[c[0] + dxc, c[1] + dy, c[2] + dz]) else { continue };
                    for &j in list {
                        if block_of[j] != block_of[k] && (all[j].x - p.x).norm() < 0.5 * dx {
                            let (a, b) = (block_of[k].min(block_of[j]), block_of[k].max(block_of[j]));
                            return At::root()
                                .key("block")
                                .index(b)
                                .fail(format!("overlaps block {a}: particles closer than dx/2 at {:?}", p.x));
                        }
                    }
                }
            }
        }
    }
    Ok(())
}
