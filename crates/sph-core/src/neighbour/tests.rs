//! Unit tests of the cell list: the parallel sort, periodic images, mirror planes, bad input.

use super::*;
use glam::DVec2;

/// The parallel counting sort (one part per thread above `PARALLEL_SORT_MIN`) gives the
/// stable order of a reference sort by cell, and the same bits, on any number of threads.
#[test]
fn parallel_counting_sort_matches_the_serial_one() {
    // A scrambled cloud (a fixed linear congruential sequence), larger than the serial
    // threshold, with many particles per cell so that the stable order matters.
    let n = 3 * PARALLEL_SORT_MIN + 17;
    let mut state = 12345u64;
    let mut next = || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let x: Vec<DVec2> = (0..n).map(|_| DVec2::new(3.0 * next(), 2.0 * next())).collect();
    let build = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut g = CellGrid::<DVec2>::new();
            g.build(&x, 0.05, &Domain::OPEN).unwrap();
            g
        })
    };
    let one = build(1);
    let mut reference: Vec<u32> = (0..n as u32).collect();
    reference.sort_by_key(|&k| one.cell_index(x[k as usize]));
    assert_eq!(one.cell_order(), &reference[..]);
    for threads in [2, 3, 5] {
        let g = build(threads);
        assert_eq!(g.cell_order(), one.cell_order(), "{threads} threads");
        assert_eq!(g.cell_start, one.cell_start, "{threads} threads");
        assert_eq!(g.cell_order_padded(), one.cell_order_padded(), "{threads} threads");
        for a in 0..2 {
            let bits = |g: &CellGrid<DVec2>| g.sorted_component(a).iter().map(|c| c.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&g), bits(&one), "{threads} threads, axis {a}");
        }
        let sorted: Vec<DVec2> = g.cell_order().iter().map(|&k| x[k as usize]).collect();
        assert_eq!(g.sorted_x(), &sorted[..]);
    }
    // Each cell's run holds exactly its particles.
    for (c, w) in one.cell_start.windows(2).enumerate() {
        for &k in &one.cell_order()[w[0] as usize..w[1] as usize] {
            assert_eq!(one.cell_index(x[k as usize]), c);
        }
    }
}

#[test]
fn periodic_box_too_small_is_an_error() {
    let d = Domain::periodic_box(DVec2::ZERO, DVec2::ONE).unwrap();
    let mut g = CellGrid::<DVec2>::new();
    let err = g.build(&[DVec2::splat(0.5)], 0.4, &d).unwrap_err();
    assert!(matches!(err, SphError::PeriodicBoxTooSmall { axis: 0, .. }));
}

#[test]
fn finds_periodic_image_across_the_boundary() {
    let d = Domain::periodic_box(DVec2::ZERO, DVec2::ONE).unwrap();
    let x = vec![DVec2::new(0.01, 0.5), DVec2::new(0.99, 0.5), DVec2::new(0.5, 0.5)];
    let mut g = CellGrid::new();
    g.build(&x, 0.1, &d).unwrap();
    let mut found = vec![];
    g.for_each_neighbour(x[0], |j, dx, _| found.push((j, dx)));
    found.sort_by_key(|p| p.0);
    assert_eq!(found.len(), 2);
    assert_eq!(found[1].0, 1);
    assert!((found[1].1.x - 0.02).abs() < 1e-12);
}

#[test]
fn a_particle_below_the_mirror_plane_is_reflected_with_its_velocity() {
    let d = Domain::OPEN.with_mirror_below(0, 0.0).unwrap();
    let (mut x, mut v) = (DVec2::new(-0.1, 0.3), DVec2::new(-2.0, 1.0));
    d.reflect(&mut x, &mut [&mut v]);
    assert_eq!((x, v), (DVec2::new(0.1, 0.3), DVec2::new(2.0, 1.0)));
    let (mut y, mut w) = (DVec2::new(0.2, 0.3), DVec2::new(-2.0, 1.0));
    d.reflect(&mut y, &mut [&mut w]);
    assert_eq!((y, w), (DVec2::new(0.2, 0.3), DVec2::new(-2.0, 1.0)));
}

#[test]
fn runaway_particle_gives_an_error_not_an_allocation() {
    let x = vec![DVec2::ZERO, DVec2::new(1e12, 1e12)];
    let mut g = CellGrid::new();
    assert!(matches!(g.build(&x, 0.1, &Domain::OPEN), Err(SphError::DomainTooSparse { .. })));
}

/// Regression (a distributed run on more ranks than cell layers, or after a re-balance that
/// leaves a rank none: "invalid parameter `search radius` = 0" on the empty rank): a set
/// without particles has no smoothing length, and its grid builds empty in any frame; a
/// radius of zero with particles stays an error.
#[test]
fn an_empty_set_builds_an_empty_grid_without_a_search_radius() {
    let domain = Domain::periodic_box(DVec2::ZERO, DVec2::ONE).unwrap();
    let mut g = CellGrid::<DVec2>::new();
    g.build(&[DVec2::new(0.5, 0.5)], 0.3, &domain).unwrap();
    let frame = GridFrame { origin: Some([0.0; 3]), groups: Some((&[], 2)) };
    g.build_in(&[], 0.0, &domain, frame).unwrap();
    assert!(g.cell_order().is_empty());
    assert_eq!(g.radius(), 0.0);
    assert!(g.build(&[DVec2::new(0.5, 0.5)], 0.0, &domain).is_err());
}
