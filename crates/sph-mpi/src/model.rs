//! A model of a distributed run at sizes no test machine holds: the halo and the traffic of
//! each rank from the real partitioner ([`Slabs::balance`]) on a cube of particles, the time
//! of a step from a measured cost per particle and an assumed network, and the parallel
//! efficiency that follows.

use crate::partition::Slabs;

/// What the model assumes of the machine: the measured cost of a particle's step, and the
/// network's latency and bandwidth.
///
/// Explained in [docs: distributed.md §7](sph-docs:distributed.html#7-scaling).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Machine {
    /// Seconds per owned particle per step (the whole step, one core).
    pub particle_step: f64,
    /// Seconds per halo particle per step (its cell-list entry and pre-pass sums; it takes no
    /// part in the pair pass or the integration).
    pub halo_step: f64,
    /// Seconds a message takes to start (latency).
    pub latency: f64,
    /// Bytes a second one link carries.
    pub bandwidth: f64,
}

/// A cube of `side^dim` particles one spacing apart, with the kernel's reach `radius`
/// spacings (`cutoff · h/Δx`), split into `ranks`.
///
/// Explained in [docs: distributed.md §7](sph-docs:distributed.html#7-scaling).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cube {
    /// Particles per side.
    pub side: u64,
    /// Dimension (2 or 3).
    pub dim: u32,
    /// The search radius in particle spacings.
    pub radius: f64,
}

/// The model's answer for one rank count.
///
/// Explained in [docs: distributed.md §7](sph-docs:distributed.html#7-scaling).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prediction {
    /// Ranks.
    pub ranks: usize,
    /// Ranks that own no layer (more ranks than the slabs can use).
    pub idle: usize,
    /// The most particles a rank owns.
    pub owned: u64,
    /// The most halo particles a rank receives.
    pub halo: u64,
    /// The most bytes a rank receives a step (halo records and their densities).
    pub bytes: u64,
    /// The step's time on the slowest rank: compute, then communication, seconds.
    pub compute: f64,
    /// Seconds of communication a step (messages and reductions).
    pub communication: f64,
    /// Parallel efficiency: the one-rank step's time over `ranks` times this step's.
    pub efficiency: f64,
}

/// Words of a halo record and of its density refresh (2D: 12 + 1, 3D: 15 + 1), in bytes.
fn halo_bytes(dim: u32) -> u64 {
    8 * (crate::wire::halo_words(dim as usize) as u64 + 1)
}

/// The slab decomposition of `cube` on `ranks`, as the distributed run makes it: the cells
/// half a search radius wide, their layers' particle counts balanced by [`Slabs::balance`],
/// each rank's halo the particles within two radii of its slab.
///
/// Explained in [docs: distributed.md §7](sph-docs:distributed.html#7-scaling).
pub fn slabs(cube: Cube, ranks: usize, machine: Machine) -> Prediction {
    let cell = cube.radius / 2.0;
    let per_plane = cube.side.pow(cube.dim - 1);
    let layer = |k: u64| (k as f64 / cell) as usize;
    let layers = layer(cube.side - 1) + 1;
    let mut counts = vec![0u64; layers];
    for k in 0..cube.side {
        counts[layer(k)] += per_plane;
    }
    let slabs = Slabs::balance(&counts, ranks);
    let reach = 2.0 * cube.radius;
    let (mut owned, mut halo, mut idle, mut messages) = (0u64, 0u64, 0usize, 0usize);
    for r in 0..ranks {
        let mine = slabs.layers(r);
        if mine.is_empty() {
            idle += 1;
            continue;
        }
        // The planes k of this slab, and those within two radii of it.
        let planes: Vec<u64> = (0..cube.side).filter(|&k| mine.contains(&layer(k))).collect();
        let (lo, hi) = (planes[0] as f64, planes[planes.len() - 1] as f64);
        let near = (0..cube.side).filter(|&k| {
            let z = k as f64;
            (z < lo && z >= lo - reach) || (z > hi && z <= hi + reach)
        });
        owned = owned.max(planes.len() as u64 * per_plane);
        halo = halo.max(near.count() as u64 * per_plane);
        // The ranks it hears from: the owners of the layers within reach (owners grow with
        // the layer, so they are a run of ranks).
        let (first, last) =
            (layer((lo - reach).max(0.0) as u64), layer((hi + reach).min((cube.side - 1) as f64) as u64));
        let from = (slabs.owner(first)..=slabs.owner(last)).filter(|&q| q != r && !slabs.layers(q).is_empty());
        messages = messages.max(from.count());
    }
    let bytes = halo * halo_bytes(cube.dim);
    let compute = machine.particle_step * owned as f64 + machine.halo_step * halo as f64;
    // A step: the halo and its refresh, each a message to and from every partner (the
    // ranks within reach), the data at the link's bandwidth; and five reductions (the frame,
    // the extents, the time step, failure, and at re-sorts the layer counts) of
    // log2(ranks) hops, the extents' 4·ranks numbers at the bandwidth.
    let hops = (ranks as f64).log2().ceil().max(0.0);
    let communication = if ranks == 1 {
        0.0
    } else {
        2.0 * messages as f64 * machine.latency
            + bytes as f64 / machine.bandwidth
            + 5.0 * hops * machine.latency
            + 2.0 * 16.0 * ranks as f64 / machine.bandwidth
    };
    let n = cube.side.pow(cube.dim) as f64;
    let one = machine.particle_step * n;
    Prediction {
        ranks,
        idle,
        owned,
        halo,
        bytes,
        compute,
        communication,
        efficiency: one / (ranks as f64 * (compute + communication)),
    }
}

/// The same cube cut into `ranks` equal cubes (a recursive bisection, which the distributed
/// run does not make yet): each rank's halo is the shell two radii thick around its cube.
///
/// Explained in [docs: distributed.md §7](sph-docs:distributed.html#7-scaling).
pub fn cubes(cube: Cube, ranks: usize, machine: Machine) -> Prediction {
    let n = cube.side.pow(cube.dim) as f64;
    let owned = n / ranks as f64;
    let s = owned.powf(1.0 / f64::from(cube.dim));
    let w = 2.0 * cube.radius;
    let halo = if ranks == 1 { 0.0 } else { (s + 2.0 * w).powi(cube.dim as i32) - owned };
    let bytes = halo * halo_bytes(cube.dim) as f64;
    let compute = machine.particle_step * owned + machine.halo_step * halo;
    let hops = (ranks as f64).log2().ceil().max(0.0);
    // Neighbours: 3^d − 1 cubes; the data as for slabs, from the neighbours only.
    let neighbours = 3f64.powi(cube.dim as i32) - 1.0;
    let communication = if ranks == 1 {
        0.0
    } else {
        2.0 * neighbours * machine.latency + bytes / machine.bandwidth + 5.0 * hops * machine.latency
    };
    Prediction {
        ranks,
        idle: 0,
        owned: owned.ceil() as u64,
        halo: halo.ceil() as u64,
        bytes: bytes as u64,
        compute,
        communication,
        efficiency: machine.particle_step * n / (ranks as f64 * (compute + communication)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MACHINE: Machine = Machine { particle_step: 1e-6, halo_step: 0.3e-6, latency: 1e-6, bandwidth: 1e10 };

    #[test]
    fn one_rank_has_no_halo_and_full_efficiency() {
        let cube = Cube { side: 100, dim: 3, radius: 2.6 };
        let p = slabs(cube, 1, MACHINE);
        assert_eq!((p.halo, p.idle, p.owned), (0, 0, 1_000_000));
        assert!((p.efficiency - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_scene_partition_holds_every_particle_once_and_halos_the_inner_slabs_twice() {
        use sph_core::glam::DVec2;
        // 10 × 30 particles 0.1 apart, radius 0.26: cells 0.13 high.
        let x: Vec<DVec2> = (0..300).map(|k| DVec2::new(0.1 * (k % 10) as f64, 0.1 * (k / 10) as f64)).collect();
        let loads = partition_of(&x, 0.26, &sph_core::Domain::OPEN, 3).unwrap();
        assert_eq!(loads.iter().map(|l| l.fluid).sum::<usize>(), 300);
        assert!(loads.iter().all(|l| l.fluid >= 90), "{loads:?}");
        // Rows within 0.52 of a slab: five rows on each inner side.
        assert_eq!((loads[0].halo, loads[1].halo, loads[2].halo), (50, 100, 50), "{loads:?}");
    }

    #[test]
    fn slabs_run_out_of_layers_where_ranks_outnumber_them() {
        // 100 planes, cells 1.3 wide: 77 layers, so 100 ranks leave some idle.
        let cube = Cube { side: 100, dim: 2, radius: 2.6 };
        assert_eq!(slabs(cube, 4, MACHINE).idle, 0);
        assert!(slabs(cube, 100, MACHINE).idle > 0);
        // The halo of an inner slab: two radii (5.2 spacings) each side, 5 planes of 100.
        assert_eq!(slabs(cube, 4, MACHINE).halo, 2 * 5 * 100);
    }
}

/// One rank of [`partition_of`]: its layers, fluid particles and halo (fluid particles of
/// other ranks within two search radii of its own).
///
/// Explained in [docs: distributed.md §6](sph-docs:distributed.html#6-running-on-a-cluster).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RankLoad {
    /// The layers it owns.
    pub layers: core::ops::Range<usize>,
    /// Its fluid particles.
    pub fluid: usize,
    /// Its halo's fluid particles (the walls' ghosts come on top).
    pub halo: usize,
}

/// The partition a distributed run on `ranks` would make of `x` at the start (cells of half
/// the search radius `radius`, layers balanced on particles), in one process: what
/// `sph-mpi check --ranks N` reports.
///
/// Explained in [docs: distributed.md §6](sph-docs:distributed.html#6-running-on-a-cluster).
pub fn partition_of<V: sph_core::Vector>(
    x: &[V],
    radius: f64,
    domain: &sph_core::Domain,
    ranks: usize,
) -> sph_core::Result<Vec<RankLoad>> {
    let mut grid = sph_core::CellGrid::new();
    grid.build(x, radius, domain)?;
    let layer: Vec<usize> = x.iter().map(|&p| grid.layer_of(p)).collect();
    let mut counts = vec![0u64; layer.iter().max().map_or(0, |&l| l + 1)];
    for &l in &layer {
        counts[l] += 1;
    }
    let slabs = Slabs::balance(&counts, ranks);
    let axis = V::DIM - 1;
    Ok((0..ranks)
        .map(|r| {
            let mine: Vec<usize> = (0..x.len()).filter(|&k| slabs.layers(r).contains(&layer[k])).collect();
            let (lo, hi) = mine
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &k| (l.min(x[k].get(axis)), h.max(x[k].get(axis))));
            let reach = 2.0 * radius;
            let halo = (0..x.len())
                .filter(|&k| !slabs.layers(r).contains(&layer[k]))
                .filter(|&k| {
                    let z = x[k].get(axis);
                    z >= lo - reach && z <= hi + reach
                })
                .count();
            RankLoad { layers: slabs.layers(r), fluid: mine.len(), halo: if mine.is_empty() { 0 } else { halo } }
        })
        .collect())
}
