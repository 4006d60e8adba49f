//! The wall bodies of a scene: its shapes as sph-walls geometry, its motions, and the outline
//! of each surface for the output (what ParaView draws).

use crate::spec::{MotionSpec, Side, SlipName, WallShape, WallSpec};
use crate::validate::{At, Invalid, angular_frequency};
use sph_core::Vector;
use sph_core::glam::{DVec2, DVec3};
use sph_walls::{Circle, Cylinder, Motion, MotionState, PointWall, Rectangle, Segment, Slip, WallBody, WallGeometry};
use std::path::Path;

/// A wall surface's outline in the body frame: a polyline (2D) or polygons (3D), for the
/// output.
///
/// [docs: scene-files.md §2.5](sph-docs:scene-files.html#25-wall-rigid-bodies-and-their-motions).
#[derive(Clone, Debug, PartialEq)]
pub enum Outline {
    /// Points joined in order (2D walls).
    Line(Vec<[f64; 3]>),
    /// A closed polygon (3D faces).
    Face(Vec<[f64; 3]>),
}

/// A wall shape's surfaces, each with its outline.
///
/// [docs: scene-files.md §2.5](sph-docs:scene-files.html#25-wall-rigid-bodies-and-their-motions).
pub type Surfaces<V> = Vec<(Box<dyn WallGeometry<V>>, Outline)>;

/// What a dimension of scene needs of the walls: their geometry, their motions, the
/// rotation of a body for drawing it.
///
/// [docs: scene-files.md §2.5](sph-docs:scene-files.html#25-wall-rigid-bodies-and-their-motions).
pub trait WallDim: Vector {
    /// The surfaces of `shape`, and their outlines.
    fn surfaces(at: &At, name: &str, shape: WallShape<'_>) -> Result<Surfaces<Self>, Invalid>;
    /// A rotation motion about `centre` with angle `angle(t) = (θ, θ̇, θ̈)` (3D: about `axis`).
    fn rotation(
        centre: Self,
        axis: Option<&[f64]>,
        angle: impl Fn(f64) -> (f64, f64, f64) + Send + Sync + 'static,
    ) -> Motion<Self>;
    /// A point `p` of the body frame in the world at the state `st` of a body whose
    /// reference point is `reference`.
    fn place(p: Self, st: &MotionState<Self>, reference: Self) -> Self {
        st.centre + sph_core::Matrix::mul_vec(&st.rotation, p - reference)
    }
}

/// A boxed wall and its outline.
type Surface<V> = (Box<dyn WallGeometry<V>>, Outline);

fn wall_err<T>(at: &At, e: sph_walls::WallError) -> Result<T, Invalid> {
    at.fail(e.to_string())
}

fn p3(v: DVec2) -> [f64; 3] {
    [v.x, v.y, 0.0]
}

fn seg(at: &At, name: &str, a: DVec2, b: DVec2, n: DVec2) -> Result<Surface<DVec2>, Invalid> {
    let s = Segment::new(name, a, b, n).or_else(|e| wall_err(at, e))?;
    Ok((Box::new(s), Outline::Line(vec![p3(a), p3(b)])))
}

/// A 1D scene's walls are points: a `box` (or a `tank`: a line has no open top) is a wall at
/// each end with the gas between them, an `obstacle` the same with the gas outside; the
/// outline is a short tick across the line at each wall, for ParaView.
impl WallDim for f64 {
    fn surfaces(at: &At, name: &str, shape: WallShape<'_>) -> Result<Surfaces<f64>, Invalid> {
        let at = &at.key(shape.key());
        let (b, inside) = match shape {
            WallShape::Tank(b) | WallShape::Box(b) => (b, 1.0),
            WallShape::Obstacle(b) => (b, -1.0),
            _ => return at.fail("a 2D or 3D wall shape in a 1D scene: give a `box` (a wall at each end)"),
        };
        let (lo, hi) = (b.min[0], b.max[0]);
        let tick = 0.05 * (hi - lo);
        let point = |end: &str, x: f64, normal: f64| -> Result<Surface<f64>, Invalid> {
            let w = PointWall::new(format!("{name}/{end}"), x, normal).or_else(|e| wall_err(at, e))?;
            Ok((Box::new(w), Outline::Line(vec![[x, -tick, 0.0], [x, tick, 0.0]])))
        };
        Ok(vec![point("x0", lo, inside)?, point("x1", hi, -inside)?])
    }

    fn rotation(
        _centre: f64,
        _axis: Option<&[f64]>,
        _angle: impl Fn(f64) -> (f64, f64, f64) + Send + Sync + 'static,
    ) -> Motion<f64> {
        // A line has no rotation: the validation refuses a rotating 1D wall, and a body
        // given one would stay where it is.
        Motion::fixed()
    }
}

impl WallDim for DVec2 {
    fn surfaces(at: &At, name: &str, shape: WallShape<'_>) -> Result<Vec<Surface<DVec2>>, Invalid> {
        let v = |p: &[f64]| DVec2::new(p[0], p[1]);
        let (x, y) = (DVec2::X, DVec2::Y);
        let at = &at.key(shape.key());
        Ok(match shape {
            // The built-in scenes' tank: floor, left, right, in that order.
            WallShape::Tank(b) | WallShape::Box(b) => {
                let (lo, hi) = (v(&b.min), v(&b.max));
                let mut s = vec![
                    seg(at, &format!("{name}/floor"), lo, DVec2::new(hi.x, lo.y), y)?,
                    seg(at, &format!("{name}/left"), lo, DVec2::new(lo.x, hi.y), x)?,
                    seg(at, &format!("{name}/right"), DVec2::new(hi.x, lo.y), hi, -x)?,
                ];
                if matches!(shape, WallShape::Box(_)) {
                    s.push(seg(at, &format!("{name}/ceiling"), DVec2::new(lo.x, hi.y), hi, -y)?);
                }
                s
            }
            WallShape::Obstacle(b) => {
                let (lo, hi) = (v(&b.min), v(&b.max));
                let (lr, ul) = (DVec2::new(hi.x, lo.y), DVec2::new(lo.x, hi.y));
                vec![
                    seg(at, &format!("{name}/bottom"), lo, lr, -y)?,
                    seg(at, &format!("{name}/right"), lr, hi, x)?,
                    seg(at, &format!("{name}/top"), ul, hi, y)?,
                    seg(at, &format!("{name}/left"), lo, ul, -x)?,
                ]
            }
            WallShape::Segment(b) => vec![seg(at, name, v(&b.a), v(&b.b), v(&b.normal))?],
            WallShape::Polygon(b) => {
                let mut pts: Vec<DVec2> = b.points.iter().map(|p| v(p)).collect();
                if b.closed {
                    pts.push(pts[0]);
                }
                let sign = if b.fluid == Side::Left { 1.0 } else { -1.0 };
                let mut s = Vec::new();
                for (k, w) in pts.windows(2).enumerate() {
                    let t = (w[1] - w[0]).normalize();
                    s.push(seg(&at.key("points").index(k), &format!("{name}/{k}"), w[0], w[1], t.perp() * sign)?);
                }
                s
            }
            WallShape::Circle(b) => {
                let c = Circle::new(name, v(&b.centre), b.radius, b.fluid_inside).or_else(|e| wall_err(at, e))?;
                let ring = (0..=64)
                    .map(|k| {
                        let t = k as f64 / 64.0 * core::f64::consts::TAU;
                        p3(v(&b.centre) + DVec2::new(t.cos(), t.sin()) * b.radius)
                    })
                    .collect();
                vec![(Box::new(c), Outline::Line(ring))]
            }
        })
    }

    fn rotation(
        centre: DVec2,
        _axis: Option<&[f64]>,
        angle: impl Fn(f64) -> (f64, f64, f64) + Send + Sync + 'static,
    ) -> Motion<DVec2> {
        Motion::rotation_about(centre, angle)
    }
}

fn rect(at: &At, name: &str, o: DVec3, u: DVec3, w: DVec3, n: DVec3) -> Result<Surface<DVec3>, Invalid> {
    let r = Rectangle::new(name, o, u, w, n).or_else(|e| wall_err(at, e))?;
    let c = |p: DVec3| p.to_array();
    Ok((Box::new(r), Outline::Face(vec![c(o), c(o + u), c(o + u + w), c(o + w)])))
}

impl WallDim for DVec3 {
    fn surfaces(at: &At, name: &str, shape: WallShape<'_>) -> Result<Vec<Surface<DVec3>>, Invalid> {
        let v = |p: &[f64]| DVec3::new(p[0], p[1], p[2]);
        let (x, y, z) = (DVec3::X, DVec3::Y, DVec3::Z);
        let at = &at.key(shape.key());
        Ok(match shape {
            WallShape::Tank(b) | WallShape::Box(b) | WallShape::Obstacle(b) => {
                let (lo, hi) = (v(&b.min), v(&b.max));
                let l = hi - lo;
                // The built-in scenes' tank: floor, x0, x1, y0, y1, in that order; an obstacle
                // is the same faces with the normals turned out.
                let s = if matches!(shape, WallShape::Obstacle(_)) { -1.0 } else { 1.0 };
                let mut f = vec![
                    rect(at, &format!("{name}/floor"), lo, x * l.x, y * l.y, z * s)?,
                    rect(at, &format!("{name}/x0"), lo, y * l.y, z * l.z, x * s)?,
                    rect(at, &format!("{name}/x1"), lo + x * l.x, y * l.y, z * l.z, -x * s)?,
                    rect(at, &format!("{name}/y0"), lo, x * l.x, z * l.z, y * s)?,
                    rect(at, &format!("{name}/y1"), lo + y * l.y, x * l.x, z * l.z, -y * s)?,
                ];
                if !matches!(shape, WallShape::Tank(_)) {
                    f.push(rect(at, &format!("{name}/top"), lo + z * l.z, x * l.x, y * l.y, -z * s)?);
                }
                f
            }
            WallShape::Circle(b) => {
                let (base, radius) = (v(&b.centre), b.radius);
                let len = b.length.unwrap_or(0.0);
                let c = Cylinder::new(name, base, z, radius, len, b.fluid_inside).or_else(|e| wall_err(at, e))?;
                // The side as 32 quadrilaterals.
                let faces: Vec<[f64; 3]> = (0..=32)
                    .flat_map(|k| {
                        let t = k as f64 / 32.0 * core::f64::consts::TAU;
                        let p = base + DVec3::new(t.cos(), t.sin(), 0.0) * radius;
                        [p.to_array(), (p + z * len).to_array()]
                    })
                    .collect();
                vec![(Box::new(c), Outline::Face(faces))]
            }
            WallShape::Segment(_) | WallShape::Polygon(_) => {
                return at.fail("a 2D wall shape in a 3D scene");
            }
        })
    }

    fn rotation(
        centre: DVec3,
        axis: Option<&[f64]>,
        angle: impl Fn(f64) -> (f64, f64, f64) + Send + Sync + 'static,
    ) -> Motion<DVec3> {
        let a = axis.map_or(DVec3::Z, |a| DVec3::new(a[0], a[1], a[2]));
        Motion::rotation_about_axis(centre, a, angle)
    }
}

/// One wall body of a scene, built; `k` its index (for the default name and errors). With
/// `axis` (an r–z scene) a surface that lies on the axis `r = 0` (the inner side of a tank
/// or box drawn from the axis) is left out: the axis is a line of symmetry, not a wall.
///
/// [docs: scene-files.md §2.5](sph-docs:scene-files.html#25-wall-rigid-bodies-and-their-motions).
pub fn body<V: WallDim>(
    w: &WallSpec,
    k: usize,
    dir: &Path,
    axis: bool,
) -> Result<(WallBody<V>, Vec<Outline>), Invalid> {
    let at = At::root().key("wall").index(k);
    let name = w.name.clone().unwrap_or_else(|| format!("wall-{k}"));
    let slip = match w.slip {
        SlipName::Free => Slip::FreeSlip,
        SlipName::NoSlip => Slip::NoSlip,
    };
    let mut b = WallBody::new(name.clone(), motion::<V>(&at.key("motion"), &w.motion, dir)?, slip);
    let mut outlines = Vec::new();
    let shape = w.shape().or_else(|m| at.fail(m))?;
    for (geometry, outline) in V::surfaces(&at, &name, shape)? {
        let (lo, hi) = geometry.bounds();
        if axis && lo.get(0) == 0.0 && hi.get(0) == 0.0 {
            continue;
        }
        b = b.with_boxed_wall(geometry);
        outlines.push(outline);
    }
    Ok((b, outlines))
}

/// A body's motion.
fn motion<V: WallDim>(at: &At, m: &MotionSpec, dir: &Path) -> Result<Motion<V>, Invalid> {
    let vec = |v: &[f64]| V::from_fn(|a| v[a]);
    Ok(match m {
        MotionSpec::Fixed => Motion::fixed(),
        MotionSpec::Translation { velocity } => Motion::constant_velocity(vec(velocity)),
        MotionSpec::Sliding { velocity } => Motion::sliding(vec(velocity)),
        MotionSpec::Oscillation { amplitude, frequency, omega } => {
            let (a, w) = (vec(amplitude), angular_frequency(at, *frequency, *omega)?);
            Motion::custom(V::zero(), move |t| MotionState {
                centre: a * (w * t).sin(),
                velocity: a * (w * (w * t).cos()),
                acceleration: a * (-w * w * (w * t).sin()),
                ..MotionState::at_rest(V::zero())
            })
        }
        MotionSpec::Rotation { centre, omega, axis } => {
            let om = *omega;
            V::rotation(vec(centre), axis.as_deref(), move |t| (om * t, om, 0.0))
        }
        MotionSpec::Roll { centre, amplitude, frequency, omega, axis } => {
            let (a, w) = (*amplitude, angular_frequency(at, *frequency, *omega)?);
            V::rotation(vec(centre), axis.as_deref(), move |t| {
                (a * (w * t).sin(), a * w * (w * t).cos(), -a * w * w * (w * t).sin())
            })
        }
        MotionSpec::Table { file } => {
            let table = read_table::<V>(&at.key("file"), &dir.join(file))?;
            Motion::custom(V::zero(), move |t| table_state(&table, t))
        }
    })
}

/// `t, d_x, d_y[, d_z]` rows, times increasing.
fn read_table<V: Vector>(at: &At, path: &Path) -> Result<Vec<(f64, V)>, Invalid> {
    let text = std::fs::read_to_string(path).or_else(|e| at.fail(format!("{}: {e}", path.display())))?;
    let mut rows: Vec<(f64, V)> = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let values: Result<Vec<f64>, _> = line.split(',').map(|v| v.trim().parse::<f64>()).collect();
        let v = match values {
            Ok(v) => v,
            Err(_) if rows.is_empty() && k == 0 => continue,
            Err(e) => return at.fail(format!("{}:{}: {e}", path.display(), k + 1)),
        };
        if v.len() != V::DIM + 1 || v.iter().any(|x| !x.is_finite()) {
            return at.fail(format!("{}:{}: need t and {} finite displacements", path.display(), k + 1, V::DIM));
        }
        if rows.last().is_some_and(|r| r.0 >= v[0]) {
            return at.fail(format!("{}:{}: times must increase", path.display(), k + 1));
        }
        rows.push((v[0], V::from_fn(|a| v[a + 1])));
    }
    if rows.len() < 2 {
        return at.fail(format!("{}: a table needs at least two rows", path.display()));
    }
    Ok(rows)
}

/// The piecewise-linear motion of a table at `t` (held at its ends).
fn table_state<V: Vector>(rows: &[(f64, V)], t: f64) -> MotionState<V> {
    let k = rows.partition_point(|r| r.0 <= t).clamp(1, rows.len() - 1);
    let ((t0, d0), (t1, d1)) = (rows[k - 1], rows[k]);
    let inside = t >= rows[0].0 && t <= rows[rows.len() - 1].0;
    let velocity = if inside { (d1 - d0) * (1.0 / (t1 - t0)) } else { V::zero() };
    let s = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
    MotionState { centre: d0 + (d1 - d0) * s, velocity, ..MotionState::at_rest(V::zero()) }
}

/// The walls as the output draws them, in 3D coordinates: the lines (2D walls) and the
/// polygons (3D faces).
///
/// [docs: scene-files.md §3](sph-docs:scene-files.html#3-output-what-paraview-opens).
pub type PlacedOutlines = (Vec<Vec<[f64; 3]>>, Vec<Vec<[f64; 3]>>);

/// The bodies' outlines placed where their motions put them at time `t`: the lines (2D
/// walls) and polygons (3D faces; a cylinder's side as quadrilaterals between its pairs of
/// points) that the output's walls file holds, in 3D coordinates.
///
/// [docs: scene-files.md §3](sph-docs:scene-files.html#3-output-what-paraview-opens).
pub fn placed_outlines<V: WallDim>(bodies: &[WallBody<V>], outlines: &[Vec<Outline>], t: f64) -> PlacedOutlines {
    let (mut lines, mut polys) = (Vec::new(), Vec::new());
    for (body, outlines) in bodies.iter().zip(outlines) {
        let st = body.motion().at(t);
        let reference = body.motion().reference();
        let place = |p: &[f64; 3]| -> [f64; 3] {
            let w = V::place(V::from_fn(|a| p[a]), &st, reference);
            core::array::from_fn(|a| if a < V::DIM { w.get(a) } else { 0.0 })
        };
        for o in outlines {
            match o {
                Outline::Line(pts) => lines.push(pts.iter().map(place).collect()),
                Outline::Face(pts) if pts.len() > 4 => {
                    for q in pts.chunks_exact(2).collect::<Vec<_>>().windows(2) {
                        polys.push(vec![place(&q[0][0]), place(&q[1][0]), place(&q[1][1]), place(&q[0][1])]);
                    }
                }
                Outline::Face(pts) => polys.push(pts.iter().map(place).collect()),
            }
        }
    }
    (lines, polys)
}
