//! Bad input gives a clear error naming the wall (or parameter) and the value.
//!
//! Geometry: a zero-length segment, a non-unit, zero or non-finite normal, a normal not
//! perpendicular to its segment or rectangle, degenerate rectangle edges, a non-positive or
//! non-finite radius, a non-unit cylinder axis, a bad point wall. Parameters of [`Walls`]:
//! support, gravity and the Tait constants. Motion: a body whose prescribed motion returns
//! a non-finite velocity (or acceleration, rotation, spin …) makes `generate` fail, with
//! the value and the time, and leaves the particle set without ghosts.

mod common;

use common::fluid;
use sph_core::glam::{DMat2, DVec2, DVec3};
use sph_core::{GhostSource, SphError};
use sph_walls::{
    Circle, Cylinder, GhostDensity, Motion, MotionState, PointWall, Rectangle, Segment, Slip, WallBody, WallError,
    Walls,
};

/// The error is a `BadGeometry` naming `wall`, `what` and `value`, and its message shows them.
#[track_caller]
fn assert_bad(r: Result<impl core::fmt::Debug, WallError>, wall: &str, what: &str, value: f64) {
    let e = r.expect_err("bad geometry must be rejected");
    let msg = e.to_string();
    match &e {
        WallError::BadGeometry { wall: w, what: q, value: v, .. } => {
            assert_eq!((w.as_str(), *q), (wall, what), "{msg}");
            assert!(v == &value || (v.is_nan() && value.is_nan()) || (v - value).abs() < 1e-12, "{msg}");
        }
        other => panic!("expected BadGeometry, got {other:?}"),
    }
    assert!(msg.contains(&format!("`{wall}`")), "message does not name the wall: {msg}");
    assert!(msg.contains(what), "message does not name the quantity: {msg}");
}

#[test]
fn segment_errors_name_the_wall_and_value() {
    let p = DVec2::new(0.3, 0.7);
    assert_bad(Segment::new("floor", p, p, DVec2::Y), "floor", "length", 0.0);
    assert!(Segment::new("floor", p, p, DVec2::Y).unwrap_err().to_string().contains("length = 0"));
    assert_bad(Segment::new("floor", DVec2::ZERO, DVec2::X, DVec2::new(0.0, 2.0)), "floor", "|normal|", 2.0);
    assert_bad(Segment::new("floor", DVec2::ZERO, DVec2::X, DVec2::ZERO), "floor", "|normal|", 0.0);
    assert_bad(Segment::new("floor", DVec2::ZERO, DVec2::X, DVec2::new(0.0, 0.999)), "floor", "|normal|", 0.999);
    let e = Segment::new("ramp", DVec2::ZERO, DVec2::X, DVec2::new(0.6, 0.8)).unwrap_err();
    assert_bad(Err::<(), _>(e.clone()), "ramp", "normal·tangent", 0.6);
    assert!(e.to_string().contains("perpendicular"), "{e}");
    assert_bad(Segment::new("floor", DVec2::ZERO, DVec2::X, DVec2::new(f64::NAN, 1.0)), "floor", "normal", f64::NAN);
    assert_bad(
        Segment::new("floor", DVec2::new(f64::INFINITY, 0.0), DVec2::X, DVec2::Y),
        "floor",
        "endpoint a",
        f64::INFINITY,
    );
    assert_bad(
        Segment::new("floor", DVec2::ZERO, DVec2::new(1.0, f64::NAN), DVec2::Y),
        "floor",
        "endpoint b",
        f64::NAN,
    );
    // A tilted segment with its own perpendicular is fine.
    let d = DVec2::new(3.0, 4.0);
    assert!(Segment::new("ramp", DVec2::ZERO, d, d.normalize().perp()).is_ok());
}

#[test]
fn circle_and_cylinder_errors_name_the_wall_and_value() {
    assert_bad(Circle::new("drum", DVec2::ZERO, -1.0, true), "drum", "radius", -1.0);
    assert!(Circle::new("drum", DVec2::ZERO, -1.0, true).unwrap_err().to_string().contains("radius = -1"));
    assert_bad(Circle::new("drum", DVec2::ZERO, 0.0, false), "drum", "radius", 0.0);
    assert_bad(Circle::new("drum", DVec2::ZERO, f64::INFINITY, true), "drum", "radius", f64::INFINITY);
    assert_bad(Circle::new("drum", DVec2::new(0.0, f64::NAN), 1.0, true), "drum", "centre", f64::NAN);

    let ok = |axis, r, l| Cylinder::new("pipe", DVec3::ZERO, axis, r, l, true);
    assert!(ok(DVec3::Z, 1.0, 2.0).is_ok());
    assert_bad(ok(DVec3::new(0.0, 0.0, 2.0), 1.0, 2.0), "pipe", "|axis|", 2.0);
    assert_bad(ok(DVec3::ZERO, 1.0, 2.0), "pipe", "|axis|", 0.0);
    assert_bad(ok(DVec3::Z, -0.5, 2.0), "pipe", "radius", -0.5);
    assert_bad(ok(DVec3::Z, 1.0, 0.0), "pipe", "length", 0.0);
}

#[test]
fn rectangle_errors_name_the_wall_and_value() {
    let r = |u: DVec3, v: DVec3, n: DVec3| Rectangle::new("lid", DVec3::ZERO, u, v, n);
    assert!(r(DVec3::X, DVec3::Y, DVec3::Z).is_ok());
    assert!(r(DVec3::X, DVec3::Y, -DVec3::Z).is_ok());
    assert_bad(r(DVec3::ZERO, DVec3::Y, DVec3::Z), "lid", "|u|", 0.0);
    assert_bad(r(DVec3::X, DVec3::ZERO, DVec3::Z), "lid", "|v|", 0.0);
    assert_bad(r(DVec3::X, DVec3::Y, DVec3::Z * 3.0), "lid", "|normal|", 3.0);
    assert_bad(r(DVec3::X, DVec3::Y, DVec3::ZERO), "lid", "|normal|", 0.0);
    assert_bad(r(DVec3::X, DVec3::new(0.6, 0.8, 0.0), DVec3::Z), "lid", "u·v", 0.6);
    assert_bad(r(DVec3::X, DVec3::Y, DVec3::new(0.6, 0.0, 0.8)), "lid", "u·normal", 0.6);
    assert_bad(r(DVec3::X, DVec3::Y, DVec3::new(0.0, 0.8, 0.6)), "lid", "v·normal", 0.8);
    assert_bad(r(DVec3::X, DVec3::Y * f64::NAN, DVec3::Z), "lid", "edge v", f64::NAN);
}

#[test]
fn point_wall_errors_name_the_wall_and_value() {
    assert!(PointWall::new("end", 0.0, -1.0).is_ok());
    assert_bad(PointWall::new("end", 0.0, 0.5), "end", "|normal|", 0.5);
    assert_bad(PointWall::new("end", 0.0, 0.0), "end", "|normal|", 0.0);
    assert_bad(PointWall::new("end", f64::NAN, 1.0), "end", "position", f64::NAN);
}

#[test]
fn walls_parameters_are_checked() {
    let tait = |rho0, c0, gamma| GhostDensity::Tait { rho0, c0, gamma };
    let good = tait(1000.0, 10.0, 7.0);
    let cases: [(f64, DVec2, GhostDensity, &str, f64); 8] = [
        (0.0, DVec2::ZERO, good, "support", 0.0),
        (-2.0, DVec2::ZERO, good, "support", -2.0),
        (f64::NAN, DVec2::ZERO, good, "support", f64::NAN),
        (2.0, DVec2::new(0.0, f64::INFINITY), good, "gravity", f64::INFINITY),
        (2.0, DVec2::ZERO, tait(-1.0, 10.0, 7.0), "rho0", -1.0),
        (2.0, DVec2::ZERO, tait(1000.0, 0.0, 7.0), "c0", 0.0),
        (2.0, DVec2::ZERO, tait(1000.0, 10.0, f64::NAN), "gamma", f64::NAN),
        (2.0, DVec2::ZERO, tait(1000.0, 10.0, -7.0), "gamma", -7.0),
    ];
    for (support, g, density, name, value) in cases {
        let e = Walls::new(support, g, density).unwrap_err();
        match &e {
            WallError::InvalidParameter { name: n, value: v, .. } => {
                assert_eq!(*n, name, "{e}");
                assert!(v == &value || (v.is_nan() && value.is_nan()), "{e}");
            }
            other => panic!("expected InvalidParameter, got {other:?}"),
        }
        assert!(e.to_string().contains(&format!("`{name}`")), "{e}");
    }
    assert!(Walls::new(2.0, DVec2::ZERO, GhostDensity::Mirror).is_ok());
    assert!(Walls::new(2.0, DVec2::ZERO, tait(1000.0, 10.0, 1.0)).is_ok());
}

/// A body whose motion returns `state(t)` at time `t`, with one floor segment and one
/// particle next to it.
fn generate_with(state: impl Fn(f64) -> MotionState<DVec2> + Send + Sync + 'static, t: f64) -> Result<usize, SphError> {
    let floor = Segment::new("floor", DVec2::ZERO, DVec2::X, DVec2::Y).unwrap();
    let body = WallBody::new("paddle", Motion::custom(DVec2::ZERO, state), Slip::NoSlip).with_wall(floor);
    let mut walls = Walls::new(2.0, DVec2::ZERO, GhostDensity::Mirror).unwrap().with_body(body);
    let mut p = fluid(&[(DVec2::new(0.5, 0.05), DVec2::ZERO, 1.0, 0.1)]);
    let r = walls.generate(t, &mut p);
    // Whatever the outcome, no half-built ghost set is left behind on error.
    if r.is_err() {
        assert_eq!(p.len(), p.n_fluid(), "ghosts pushed before the motion error");
    }
    r.map(|_| p.len() - p.n_fluid())
}

/// The error of a non-finite motion carries the offending value and the time.
#[track_caller]
fn assert_motion_error(r: Result<usize, SphError>, t: f64, value: f64) {
    let e = r.expect_err("a non-finite wall motion must be an error");
    let msg = e.to_string();
    match e {
        // The walls error travels whole: body name, time, field and value.
        SphError::GhostSource { message } => {
            assert!(message.contains("body `"), "{msg}");
            assert!(message.contains(&format!("t = {t}")), "{msg}");
        }
        other => panic!("expected the motion error as SphError::GhostSource, got {other:?}"),
    }
    assert!(msg.contains(&value.to_string()), "the message does not show the value: {msg}");
}

/// A state at rest but for `edit`. (Built by mutation: struct-update syntax on
/// `MotionState<DVec2>` inside a closure trips a rustc ICE, "broken MIR", on this toolchain.)
fn at_rest_but(edit: impl FnOnce(&mut MotionState<DVec2>)) -> MotionState<DVec2> {
    let mut s = MotionState::at_rest(DVec2::ZERO);
    edit(&mut s);
    s
}

#[test]
fn non_finite_motion_makes_generate_fail() {
    // Finite motion: one ghost.
    assert_eq!(generate_with(|_| at_rest_but(|_| {}), 0.5), Ok(1));
    // NaN velocity from a custom motion.
    let r = generate_with(|_| at_rest_but(|s| s.velocity = DVec2::new(f64::NAN, 0.0)), 0.5);
    assert_motion_error(r, 0.5, f64::NAN);
    // Finite at first, infinite later: v = 1/(1 − t) at t = 1.
    let blow_up = |t: f64| at_rest_but(|s| s.velocity = DVec2::new(1.0 / (1.0 - t), 0.0));
    assert_eq!(generate_with(blow_up, 0.5), Ok(1));
    assert_motion_error(generate_with(blow_up, 1.0), 1.0, f64::INFINITY);
    // Every other field of the state too.
    let nan = f64::NAN;
    let bad: [MotionState<DVec2>; 5] = [
        at_rest_but(|s| s.centre = DVec2::new(0.0, nan)),
        at_rest_but(|s| s.acceleration = DVec2::new(f64::NEG_INFINITY, 0.0)),
        at_rest_but(|s| s.rotation = DMat2::from_cols(DVec2::new(nan, 0.0), DVec2::Y)),
        at_rest_but(|s| s.spin = DMat2::from_cols(DVec2::new(0.0, nan), DVec2::new(-nan, 0.0))),
        at_rest_but(|s| s.spin_rate = DMat2::from_cols(DVec2::new(0.0, f64::INFINITY), DVec2::ZERO)),
    ];
    for (k, st) in bad.into_iter().enumerate() {
        let value = st.first_non_finite().expect("the state is non-finite").1;
        let r = generate_with(move |_| st, 0.25);
        assert!(r.is_err(), "state {k}: {r:?}");
        assert_motion_error(r, 0.25, value);
    }
    // The motion is checked even when no particle is near the body.
    let floor = Segment::new("floor", DVec2::new(10.0, 10.0), DVec2::new(11.0, 10.0), DVec2::Y).unwrap();
    let motion = Motion::custom(DVec2::ZERO, |_| at_rest_but(|s| s.velocity = DVec2::NAN));
    let body = WallBody::new("far", motion, Slip::FreeSlip).with_wall(floor);
    let mut walls = Walls::new(2.0, DVec2::ZERO, GhostDensity::Mirror).unwrap().with_body(body);
    let mut p = fluid(&[(DVec2::new(0.5, 0.05), DVec2::ZERO, 1.0, 0.1)]);
    assert!(walls.generate(0.0, &mut p).is_err());
}

/// The motion error as the walls crate words it names the body, the quantity and the value.
#[test]
fn wall_error_messages_name_the_body() {
    let e = WallError::NonFiniteMotion { body: "paddle".into(), time: 0.5, what: "velocity", value: f64::NAN };
    let msg = e.to_string();
    assert!(msg.contains("`paddle`") && msg.contains("velocity = NaN") && msg.contains("t = 0.5"), "{msg}");
}
