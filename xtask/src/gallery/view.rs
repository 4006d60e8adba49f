//! From particles to pixels: a panel's 2D map (y up), the orthographic 3D camera, and the
//! pictures a gallery frame is made of (particles coloured by a field, walls drawn, the time in
//! the corner; a 3D scene seen from above and in front, depth-sorted and shaded; an r–z scene
//! as its meridional section and revolved about its axis).

use super::raster::{Canvas, LIGHT, SHADES, WALL, colour};

/// One output time of a scene: particle positions, the field that colours them, the spacing
/// and the walls (each a polyline; a polygon repeats its first point).
#[derive(Clone, Debug, Default)]
pub struct Frame {
    /// Simulated time.
    pub time: f64,
    /// Positions (z = 0 in 2D; (r, z, 0) in r–z).
    pub points: Vec<[f64; 3]>,
    /// The colouring field, one value a particle.
    pub value: Vec<f64>,
    /// Particle spacing (a disc's diameter).
    pub dx: f64,
    /// Wall polylines.
    pub walls: Vec<Vec<[f64; 3]>>,
}

/// World box `lo..hi` (x, y) fitted into a `w × h` panel with `margin` pixels, y up.
#[derive(Clone, Copy, Debug)]
pub struct Map2 {
    lo: [f64; 2],
    scale: f64,
    offset: [f64; 2],
    height: f64,
}

impl Map2 {
    /// The largest scale that fits the box, centred.
    pub fn fit(lo: [f64; 2], hi: [f64; 2], (w, h): (usize, usize), margin: f64) -> Self {
        let (sx, sy) = ((hi[0] - lo[0]).max(1e-12), (hi[1] - lo[1]).max(1e-12));
        let scale = ((w as f64 - 2.0 * margin) / sx).min((h as f64 - 2.0 * margin) / sy);
        let offset = [0.5 * (w as f64 - scale * sx), 0.5 * (h as f64 - scale * sy)];
        Self { lo, scale, offset, height: h as f64 }
    }
    /// Pixels of world point `p`.
    pub fn px(&self, p: [f64; 2]) -> (f64, f64) {
        (
            self.offset[0] + self.scale * (p[0] - self.lo[0]),
            self.height - self.offset[1] - self.scale * (p[1] - self.lo[1]),
        )
    }
    /// Pixels per world unit.
    pub fn scale(&self) -> f64 {
        self.scale
    }
}

/// The box of the walls of `frames` (x, y), or of their particles where there are no walls
/// (a splash above a tank is cut off rather than shrinking the tank).
pub fn bounds2(frames: &[&Frame]) -> ([f64; 2], [f64; 2]) {
    let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
    let walled = frames.iter().any(|f| !f.walls.is_empty());
    for f in frames {
        let points: &[[f64; 3]] = if walled { &[] } else { &f.points };
        for p in points.iter().chain(f.walls.iter().flatten()) {
            for a in 0..2 {
                lo[a] = lo[a].min(p[a]);
                hi[a] = hi[a].max(p[a]);
            }
        }
    }
    (lo, hi)
}

/// Colours `value` on `range` (clamped) as the colour map's [0, 1].
fn unit(v: f64, (lo, hi): (f64, f64)) -> f64 {
    (v - lo) / (hi - lo).max(1e-300)
}

/// Disc radius over particle spacing: a little over a half, so a lattice reads as a
/// continuum (a radius of dx/2 leaves the square lattice's corners white).
const RADIUS: f64 = 0.62;

/// A 2D frame: walls in grey, particles as discs about `dx` across.
pub fn draw2(c: &mut Canvas, map: &Map2, f: &Frame, range: (f64, f64)) {
    let r = RADIUS * f.dx * map.scale();
    for (p, v) in f.points.iter().zip(&f.value) {
        let (x, y) = map.px([p[0], p[1]]);
        c.disc(x, y, r, colour(unit(*v, range), 0));
    }
    for w in &f.walls {
        for s in w.windows(2) {
            c.line(map.px([s[0][0], s[0][1]]), map.px([s[1][0], s[1][1]]), 2.0, WALL);
        }
    }
}

/// An r–z frame as the meridional section through the axis: each ring at (±r, z), the axis
/// dashed.
pub fn draw_meridional(c: &mut Canvas, map: &Map2, f: &Frame, range: (f64, f64)) {
    let (lo, hi) = (map.px([0.0, -1e9]).1.min(c.height as f64), map.px([0.0, 1e9]).1.max(0.0));
    let x0 = map.px([0.0, 0.0]).0;
    let mut y = hi;
    while y < lo {
        c.line((x0, y), (x0, (y + 4.0).min(lo)), 1.0, LIGHT);
        y += 8.0;
    }
    let mirrored = Frame {
        points: f.points.iter().flat_map(|p| [*p, [-p[0], p[1], p[2]]]).collect(),
        value: f.value.iter().flat_map(|v| [*v, *v]).collect(),
        walls: f.walls.iter().flat_map(|w| [w.clone(), w.iter().map(|p| [-p[0], p[1], p[2]]).collect()]).collect(),
        ..f.clone()
    };
    draw2(c, map, &mirrored, range);
}

/// An orthographic camera: azimuth `az` about the vertical (z) axis, then elevation `el`
/// (looking down), both in radians.
#[derive(Clone, Copy, Debug)]
pub struct Camera {
    /// Azimuth.
    pub az: f64,
    /// Elevation.
    pub el: f64,
}

impl Camera {
    /// Screen right, screen up and depth (larger is farther) of world point `p` (z up).
    pub fn project(&self, p: [f64; 3]) -> [f64; 3] {
        let (sa, ca) = self.az.sin_cos();
        let (se, ce) = self.el.sin_cos();
        let u = ca * p[0] + sa * p[1];
        let d = -sa * p[0] + ca * p[1];
        [u, ce * p[2] + se * d, ce * d - se * p[2]]
    }
}

/// Points `(position, colour value, disc diameter)` seen through `camera` into a panel:
/// farthest first, each a shade darker the farther it lies, walls as thin lines behind.
pub fn draw3(
    c: &mut Canvas,
    camera: Camera,
    pts: &[([f64; 3], f64)],
    dx: f64,
    walls: &[Vec<[f64; 3]>],
    range: (f64, f64),
) {
    let proj: Vec<[f64; 3]> = pts.iter().map(|(p, _)| camera.project(*p)).collect();
    let wproj: Vec<Vec<[f64; 3]>> = walls.iter().map(|w| w.iter().map(|p| camera.project(*p)).collect()).collect();
    let all = proj.iter().chain(wproj.iter().flatten());
    let (mut lo, mut hi) = ([f64::MAX; 3], [f64::MIN; 3]);
    for q in all {
        for a in 0..3 {
            lo[a] = lo[a].min(q[a]);
            hi[a] = hi[a].max(q[a]);
        }
    }
    let map = Map2::fit([lo[0], lo[1]], [hi[0], hi[1]], (c.width, c.height), 24.0);
    for w in &wproj {
        for s in w.windows(2) {
            c.line(map.px([s[0][0], s[0][1]]), map.px([s[1][0], s[1][1]]), 1.0, WALL);
        }
    }
    let mut order: Vec<usize> = (0..proj.len()).collect();
    order.sort_by(|&a, &b| proj[b][2].total_cmp(&proj[a][2]));
    let r = RADIUS * dx * map.scale();
    for k in order {
        let depth = unit(proj[k][2], (lo[2], hi[2]));
        let shade = ((depth * SHADES as f64) as usize).min(SHADES - 1);
        let (x, y) = map.px([proj[k][0], proj[k][1]]);
        c.disc(x, y, r, colour(unit(pts[k].1, range), shade));
    }
}

/// An r–z frame revolved about its axis into 3D, three quarters of the way round so the cut
/// shows the meridional section: each ring becomes points `dx` apart along its circle.
pub fn revolve(f: &Frame, from: f64, sweep: f64) -> Vec<([f64; 3], f64)> {
    let mut out = Vec::new();
    for (p, v) in f.points.iter().zip(&f.value) {
        let (r, z) = (p[0], p[1]);
        let n = ((sweep * r / f.dx).ceil() as usize).max(1);
        for k in 0..=n {
            let th = from + sweep * k as f64 / n as f64;
            out.push(([r * th.cos(), r * th.sin(), z], *v));
        }
    }
    out
}

/// A circle of radius `r` at height `z` (a polyline), for the walls of a revolved scene.
pub fn circle(r: f64, z: f64) -> Vec<[f64; 3]> {
    (0..=96).map(|k| std::f64::consts::TAU * k as f64 / 96.0).map(|t| [r * t.cos(), r * t.sin(), z]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_map_puts_y_up_and_fits_the_box() {
        let m = Map2::fit([0.0, 0.0], [2.0, 1.0], (220, 120), 10.0);
        assert_eq!(m.px([0.0, 0.0]), (10.0, 110.0));
        assert_eq!(m.px([2.0, 1.0]), (210.0, 10.0));
    }

    #[test]
    fn the_camera_sees_the_near_side_nearer_and_height_up() {
        let cam = Camera { az: 0.3, el: 0.4 };
        assert!(cam.project([0.0, 0.0, 1.0])[1] > cam.project([0.0, 0.0, 0.0])[1]);
        assert!(cam.project([0.0, -1.0, 0.0])[2] < cam.project([0.0, 1.0, 0.0])[2]);
        let p = cam.project([0.3, -0.7, 0.2]);
        assert!((p.iter().map(|x| x * x).sum::<f64>() - 0.62).abs() < 1e-12, "a rotation keeps lengths");
    }

    #[test]
    fn a_revolved_ring_lies_on_its_circle_dx_apart() {
        let f = Frame { points: vec![[1.0, 0.5, 0.0]], value: vec![2.0], dx: 0.1, ..Frame::default() };
        let pts = revolve(&f, 0.0, std::f64::consts::PI);
        assert_eq!(pts.len(), 33);
        assert!(pts.iter().all(|(p, v)| (p[0].hypot(p[1]) - 1.0).abs() < 1e-12 && p[2] == 0.5 && *v == 2.0));
    }
}
