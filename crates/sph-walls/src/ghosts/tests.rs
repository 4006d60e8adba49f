//! Unit tests of the ghost generation: drums, both contact searches, thread counts.

use super::*;
use crate::geometry::Circle;
use glam::DVec2;
use sph_core::ParticleInit;

#[test]
fn ghost_of_a_particle_in_a_spinning_drum_continues_solid_rotation() {
    let drum = Circle::new("drum", DVec2::ZERO, 1.0, true).unwrap();
    let mut walls = Walls::new(3.0, DVec2::ZERO, GhostDensity::Mirror)
        .unwrap()
        .with_body(WallBody::new("drum", Motion::spin(DVec2::ZERO, 2.0), Slip::NoSlip).with_wall(drum));
    let init = [ParticleInit { x: DVec2::new(0.9, 0.0), v: DVec2::new(0.0, 1.8), m: 1.0, rho: 1.0, h: 0.1, u: 0.0 }];
    let mut p = Particles::from_init(&init).unwrap();
    walls.generate(0.37, &mut p).unwrap();
    assert_eq!(p.len(), 2);
    assert!((p.x[1] - DVec2::new(1.1, 0.0)).length() < 1e-12, "{:?}", p.x[1]);
    assert!((p.v[1] - DVec2::new(0.0, 2.2)).length() < 1e-12, "{:?}", p.v[1]);
}

/// The contact search scans the fluid for few walls and uses a cell list for many: both
/// must make the same ghosts, bit for bit, in the same order (a tank of three segments,
/// a cylinder and a drum, with particles near, on and behind the walls and in corners).
#[test]
fn the_scan_and_the_cell_list_find_the_same_ghosts() {
    // One job's worth of fluid (fewer than GHOST_CHUNK particles).
    scan_and_cell_list_agree(0.05, 1);
}

/// Many jobs' worth of fluid, on several threads: the chunks' ghosts come out in the order
/// of the serial search, the same on any thread count.
#[test]
fn ghosts_are_the_same_on_any_thread_count_and_either_search() {
    let one = scan_and_cell_list_agree(0.0125, 1);
    let three = scan_and_cell_list_agree(0.0125, 3);
    // (Fluid and ghosts at two times: the fluid alone spans more than three jobs.)
    assert!(one.len() > 2 * 3 * GHOST_CHUNK, "{}", one.len());
    assert!(one == three, "the ghosts differ between 1 and 3 threads");
}

/// Runs the scan and the cell-list search on a sheared lattice of spacing `dx` in a tank
/// with a spinning cylinder, on `threads` threads; asserts they agree and returns the
/// scan's particles (fluid and ghosts) as strings of their bits.
fn scan_and_cell_list_agree(dx: f64, threads: usize) -> Vec<String> {
    use crate::geometry::Segment;
    let make = |scan_max_walls: usize| {
        let mut w = Walls::new(2.0, DVec2::new(0.0, -1.0), GhostDensity::Mirror)
            .unwrap()
            .with_body(
                WallBody::new("tank", Motion::fixed(), Slip::FreeSlip)
                    .with_wall(Segment::new("bottom", DVec2::new(0.0, 0.0), DVec2::new(2.0, 0.0), DVec2::Y).unwrap())
                    .with_wall(Segment::new("left", DVec2::new(0.0, 1.5), DVec2::new(0.0, 0.0), DVec2::X).unwrap())
                    .with_wall(Segment::new("right", DVec2::new(2.0, 0.0), DVec2::new(2.0, 1.5), -DVec2::X).unwrap()),
            )
            .with_body(
                WallBody::new("cylinder", Motion::spin(DVec2::new(1.2, 0.6), 0.7), Slip::NoSlip)
                    .with_wall(Circle::new("cylinder", DVec2::new(1.2, 0.6), 0.2, false).unwrap()),
            );
        w.scan_max_walls = scan_max_walls;
        w
    };
    let mut init = Vec::new();
    let (ni, nk) = ((2.1 / dx) as i32, (1.5 / dx) as i32);
    for i in -2..ni {
        for k in -2..nk {
            // A slight shear of the lattice, so that rows do not sit exactly on the walls.
            let x = DVec2::new(i as f64 * dx + 0.013 * k as f64 * dx, k as f64 * dx + 0.007 * i as f64 * dx);
            init.push(ParticleInit { x, v: DVec2::new(0.1, -0.2), m: 1.0, rho: 1.0, h: 0.04, u: 0.0 });
        }
    }
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let (mut scan, mut grid) = (make(usize::MAX), make(0));
    let mut out = Vec::new();
    for t in [0.0, 0.3] {
        let (mut ps, mut pg) = (Particles::from_init(&init).unwrap(), Particles::from_init(&init).unwrap());
        pool.install(|| {
            scan.generate(t, &mut ps).unwrap();
            grid.generate(t, &mut pg).unwrap();
        });
        let (a, b) = (scan.stats(), grid.stats());
        assert!(a.ghosts > 100 && a.corner_images > 0, "{a:?}");
        assert_eq!((a.ghosts, a.corner_images), (b.ghosts, b.corner_images));
        assert!(a.penetrations > 0 && a.penetrations <= b.penetrations, "{a:?} {b:?}");
        assert_eq!(ps.len(), pg.len());
        let bits = |p: &Particles<DVec2>| {
            (0..p.len())
                .map(|k| format!("{:?}", (p.id[k], p.x[k].to_array(), p.v[k].to_array(), p.m[k], p.rho[k])))
                .collect::<Vec<_>>()
        };
        let (bs, bg) = (bits(&ps), bits(&pg));
        assert!(bs == bg, "the scan and the cell list made different ghosts");
        out.extend(bs);
        out.extend(scan.ghost_sources().map(|k| k.to_string()));
    }
    out
}

/// Fluid turning at ω inside a free-slip drum spinning at Ω ≠ ω: the ghost density must
/// continue the fluid's own rotation, ρ_G/ρ_i = exp(ω²(r_G² − r_i²)/(2c0²)) for γ = 1.
/// The seed's condition (half the Coriolis term, no curvature term) gives −ΩωR for the
/// normal gradient instead of −ω²R and fails this test; with ω = 0 or ω = Ω the two agree.
#[test]
fn free_slip_drum_with_fluid_turning_at_its_own_rate() {
    let (big_omega, omega, c0, r_i) = (2.0, 0.5, 3.0, 0.95);
    let drum = Circle::new("drum", DVec2::ZERO, 1.0, true).unwrap();
    let mut walls = Walls::new(3.0, DVec2::ZERO, GhostDensity::Tait { rho0: 1.0, c0, gamma: 1.0 })
        .unwrap()
        .with_body(WallBody::new("drum", Motion::spin(DVec2::ZERO, big_omega), Slip::FreeSlip).with_wall(drum));
    let x = DVec2::new(r_i, 0.0);
    let init = [ParticleInit { x, v: DVec2::new(0.0, omega * r_i), m: 1.0, rho: 1.0, h: 0.1, u: 0.0 }];
    let mut p = Particles::from_init(&init).unwrap();
    walls.generate(0.1, &mut p).unwrap();
    let r_g = p.x[1].length();
    let exact = (omega * omega * (r_g * r_g - r_i * r_i) / (2.0 * c0 * c0)).exp();
    assert!((p.rho[1] - exact).abs() < 1e-12, "{} vs {exact}", p.rho[1]);
}

/// A block on the floor of a tank (the dam break onto an obstacle): the image of a particle
/// above the block's top, just past its front edge, would land a hair inside the front face,
/// half a spacing from the fluid climbing that face, and threw it off at 20–100 times the
/// flow's speed. Such an image is dropped; the images of the front face near the floor (a
/// concave corner of the fluid, the block's underside covered by the floor) and above the
/// middle of the top stay.
#[test]
fn a_ghost_does_not_leak_past_a_convex_corner() {
    use crate::geometry::Segment;
    let (x, y) = (DVec2::X, DVec2::Y);
    let seg = |n: &str, a: (f64, f64), b: (f64, f64), normal: DVec2| {
        Segment::new(n, DVec2::new(a.0, a.1), DVec2::new(b.0, b.1), normal).unwrap()
    };
    let mut walls = Walls::new(2.0, DVec2::new(0.0, -1.0), GhostDensity::Mirror)
        .unwrap()
        .with_body(
            WallBody::new("tank", Motion::fixed(), Slip::FreeSlip)
                .with_wall(seg("floor", (0.0, 0.0), (4.0, 0.0), y))
                .with_wall(seg("left", (0.0, 0.0), (0.0, 3.0), x)),
        )
        .with_body(
            WallBody::new("block", Motion::fixed(), Slip::FreeSlip)
                .with_wall(seg("bottom", (2.5, 0.0), (2.7, 0.0), -y))
                .with_wall(seg("right", (2.7, 0.0), (2.7, 0.4), x))
                .with_wall(seg("top", (2.5, 0.4), (2.7, 0.4), y))
                .with_wall(seg("left", (2.5, 0.0), (2.5, 0.4), -x)),
        );
    let h = 0.0325;
    let at = |px: f64, py: f64| ParticleInit { x: DVec2::new(px, py), v: DVec2::ZERO, m: 1.0, rho: 1.0, h, u: 0.0 };
    // Just past the front edge, above the top; above the middle of the top; on the front face
    // near the floor.
    let init = [at(2.50018, 0.464), at(2.6, 0.43), at(2.49, 0.005)];
    let mut p = Particles::from_init(&init).unwrap();
    walls.generate(0.0, &mut p).unwrap();
    let ghosts: Vec<(usize, DVec2)> =
        (p.n_fluid()..p.len()).map(|k| ((p.id[k] & !(1u64 << 63)) as usize, p.x[k])).collect();
    let of = |i: usize| ghosts.iter().filter(|g| g.0 == i).map(|g| g.1).collect::<Vec<_>>();
    assert!(of(0).is_empty(), "the image past the corner was kept: {:?}", of(0));
    assert!(of(1).len() == 1 && (of(1)[0] - DVec2::new(2.6, 0.37)).length() < 1e-12, "{:?}", of(1));
    // The front face's image, the floor's, and their corner image.
    assert_eq!(of(2).len(), 3, "{:?}", of(2));
    assert!(walls.stats().corner_cut >= 1);
    // The block has convex corners, the tank none (its images skip the test).
    assert_eq!(walls.convex, [false, true]);
}
