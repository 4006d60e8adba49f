//! scratch
use sph_core::glam::DVec2;
use sph_core::{GhostSource, ParticleInit, Particles};
use sph_walls::*;

fn p2(xs: &[(DVec2, DVec2)], h: f64) -> Particles<DVec2> {
    let init: Vec<_> = xs.iter().map(|&(x, v)| ParticleInit { x, v, m: 1.0, rho: 1000.0, h, u: 0.0 }).collect();
    Particles::from_init(&init).unwrap()
}

#[test]
fn scratch() {
    // (a) NaN motion error
    let seg = Segment::new("floor", DVec2::ZERO, DVec2::X, DVec2::Y).unwrap();
    let m = Motion::custom(DVec2::ZERO, |_t| MotionState {
        velocity: DVec2::new(f64::NAN, 0.0),
        ..MotionState::at_rest(DVec2::ZERO)
    });
    let mut w = Walls::new(2.0, DVec2::ZERO, GhostDensity::Mirror)
        .unwrap()
        .with_body(WallBody::new("paddle", m, Slip::NoSlip).with_wall(seg));
    let mut p = p2(&[(DVec2::new(0.5, 0.05), DVec2::ZERO)], 0.1);
    let e = w.generate(0.5, &mut p).unwrap_err();
    println!("(a) {e}");

    // (b) free slip at rest in spinning drum
    let c = Circle::new("drum", DVec2::ZERO, 1.0, true).unwrap();
    let mut w = Walls::new(2.0, DVec2::ZERO, GhostDensity::Tait { rho0: 1000.0, c0: 10.0, gamma: 7.0 })
        .unwrap()
        .with_body(WallBody::new("drum", Motion::spin(DVec2::ZERO, 2.0), Slip::FreeSlip).with_wall(c));
    let mut p = p2(&[(DVec2::new(0.9, 0.0), DVec2::ZERO)], 0.1);
    w.generate(0.3, &mut p).unwrap();
    println!("(b) ghost x {:?} v {:?} rho {}", p.x[1], p.v[1], p.rho[1]);

    // (c) acute convex wedge: solid {x<0, x<y<0}
    let top = Segment::new("top", DVec2::new(-1.0, 0.0), DVec2::ZERO, DVec2::Y).unwrap();
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let slant = Segment::new("slant", DVec2::new(-1.0, -1.0), DVec2::ZERO, DVec2::new(s, -s)).unwrap();
    let mut w = Walls::new(2.0, DVec2::ZERO, GhostDensity::Mirror)
        .unwrap()
        .with_body(WallBody::new("wedge", Motion::fixed(), Slip::NoSlip).with_wall(top).with_wall(slant));
    let mut p = p2(&[(DVec2::new(-0.05, 0.1), DVec2::ZERO)], 0.1);
    w.generate(0.0, &mut p).unwrap();
    for g in 1..p.len() {
        let x = p.x[g];
        println!("(c) ghost {:?} in solid: {}", x, x.x < 0.0 && x.x < x.y && x.y < 0.0);
    }

    // (d) small cylinder
    let c = Circle::new("pin", DVec2::ZERO, 0.01, false).unwrap();
    let mut w = Walls::new(2.0, DVec2::ZERO, GhostDensity::Mirror)
        .unwrap()
        .with_body(WallBody::new("pin", Motion::fixed(), Slip::NoSlip).with_wall(c));
    let mut p = p2(&[(DVec2::new(0.06, 0.0), DVec2::ZERO)], 0.05);
    w.generate(0.0, &mut p).unwrap();
    for g in 1..p.len() {
        println!("(d) ghost {:?} |x|={}", p.x[g], p.x[g].length());
    }

    // (e) thin plate false penetration
    let r = Segment::new("right face", DVec2::new(0.51, 0.0), DVec2::new(0.51, 1.0), DVec2::X).unwrap();
    let l = Segment::new("left face", DVec2::new(0.49, 0.0), DVec2::new(0.49, 1.0), -DVec2::X).unwrap();
    let mut w = Walls::new(2.0, DVec2::ZERO, GhostDensity::Mirror)
        .unwrap()
        .with_body(WallBody::new("plate", Motion::fixed(), Slip::NoSlip).with_wall(r).with_wall(l));
    let mut p = p2(&[(DVec2::new(0.44, 0.5), DVec2::ZERO), (DVec2::new(0.56, 0.5), DVec2::ZERO)], 0.1);
    w.generate(0.0, &mut p).unwrap();
    println!("(e) {:?}", w.stats());
    for g in 2..p.len() {
        println!("(e) ghost {:?}", p.x[g]);
    }

    // (g) gamma near 1
    for gam in [1.0, 1.0 + 1e-13, 1.0 + 1e-11, 1.0 + 1e-9, 1.0 + 1e-7, 1.0 + 1e-5] {
        let d = GhostDensity::Tait { rho0: 1000.0, c0: 10.0, gamma: gam };
        let s = 0.2; // K Δ
        let rho_i = 1003.0;
        let g1: f64 = gam - 1.0;
        let exact = if g1 == 0.0 {
            rho_i * (s / 100.0f64).exp()
        } else {
            // stable
            let x = g1 * (1000.0f64 / rho_i).powf(g1) * s / 100.0;
            rho_i * (x.ln_1p() / g1).exp()
        };
        println!(
            "(g) gamma-1={g1:e} got {} exact {} rel {:e}",
            d.extrapolate(rho_i, s),
            exact,
            d.extrapolate(rho_i, s) / exact - 1.0
        );
    }
}
