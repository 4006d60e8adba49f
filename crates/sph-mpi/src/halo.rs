//! The halo as a ghost source: the particles of other ranks within reach of this rank's, put
//! after its fluid (and its walls' ghosts) like any other ghost, so the core sees "more
//! particles" and knows nothing of ranks.

use crate::comm::Comm;
use crate::wire;
use sph_core::{Domain, GhostSource, GridFrame, Particles, Vector};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The halo of one rank around an inner ghost source `G` (the walls, or none).
///
/// Each generation: the inner source's ghosts of this rank's fluid; the whole set's frame
/// (the lower corner of every rank's fluid and ghosts, and the largest smoothing length);
/// then every particle (fluid or ghost) within two search radii of another rank's fluid
/// along the slab axis goes to that rank, and what the others send arrives after this
/// rank's own ghosts. Two radii: a halo particle within one radius of this rank's fluid
/// must have its own neighbours here, for the pre-pass's sums at it (density gradients,
/// the velocity gradient) to be the owner's. After summation density the owners send the
/// new densities of what they sent ([`GhostSource::refresh`]).
///
/// Explained in [docs: distributed.md §3](sph-docs:distributed.html#3-the-halo-is-a-ghost-source).
pub struct Halo<G, C> {
    inner: G,
    comm: Arc<C>,
    /// The kernel's support in smoothing lengths (the search radius is `cutoff · h_max`).
    cutoff: f64,
    /// The slab axis's periodic bounds, if it is periodic.
    periodic: Option<(f64, f64)>,
    origin: [f64; 3],
    groups: Vec<u8>,
    group_count: u8,
    /// The ranks this one exchanges with (those within reach either way).
    partners: Vec<usize>,
    /// Per rank: the local indices sent there at the last generation, in record order.
    sent: Vec<Vec<u32>>,
    /// Per rank: where its records landed here, in record order.
    landed: Vec<Vec<u32>>,
    send: Vec<Vec<u64>>,
    recv: Vec<Vec<u64>>,
    stats: HaloStats,
    /// Every rank's extents, four numbers a rank (scratch of each generation).
    extents: Vec<f64>,
    /// The ranks whose particles are here, this one first, then sorted (scratch).
    present: Vec<usize>,
    /// Wall time in the transport's calls since the start (waiting for the other ranks
    /// included): what an overlap of communication with interior work could hide.
    communication: Duration,
}

/// What the last generation exchanged.
///
/// Explained in [docs: distributed.md §3](sph-docs:distributed.html#3-the-halo-is-a-ghost-source).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct HaloStats {
    /// Particles (fluid and ghosts) received from other ranks.
    pub received: usize,
    /// Particles sent to other ranks (a particle sent to two ranks counts twice).
    pub sent: usize,
}

impl<G, C: Comm> Halo<G, C> {
    /// The halo around `inner` for a kernel whose support is `cutoff` smoothing lengths, in
    /// the solver's `domain`.
    pub fn new<V: Vector>(inner: G, comm: Arc<C>, cutoff: f64, domain: &Domain) -> Self {
        let ranks = comm.size();
        Self {
            inner,
            comm,
            cutoff,
            periodic: domain.periodic[V::DIM - 1],
            origin: [0.0; 3],
            groups: Vec::new(),
            group_count: 1,
            partners: Vec::new(),
            sent: vec![Vec::new(); ranks],
            landed: vec![Vec::new(); ranks],
            send: vec![Vec::new(); ranks],
            recv: vec![Vec::new(); ranks],
            stats: HaloStats::default(),
            extents: Vec::new(),
            present: Vec::new(),
            communication: Duration::ZERO,
        }
    }

    /// Sends `send` to the partners and receives from them into `recv`, timed.
    fn exchange(&mut self) {
        let clock = Instant::now();
        self.comm.exchange_among(&self.partners, &self.send, &mut self.recv);
        self.communication += clock.elapsed();
    }

    /// The inner ghost source.
    pub fn inner(&self) -> &G {
        &self.inner
    }

    /// What the last generation exchanged.
    pub fn stats(&self) -> HaloStats {
        self.stats
    }

    /// Wall time this rank spent in the halo's exchanges and reductions since the start,
    /// waiting for the other ranks included (the one reduction of `whole_max` excepted).
    ///
    /// Measured in [docs: distributed.md §7](sph-docs:distributed.html#7-scaling).
    pub fn communication_time(&self) -> Duration {
        self.communication
    }
}

/// The whole set's frame from every rank's particles `x` (with smoothing lengths `h`): the
/// lower corner of all of them (0 on the axes beyond the dimension) and the largest `h`, by
/// one exact reduction. Collective.
pub(crate) fn whole_frame<V: Vector, C: Comm + ?Sized>(comm: &C, x: &[V], h: &[f64]) -> ([f64; 3], f64) {
    let mut frame = [f64::INFINITY; 4];
    for (x, h) in x.iter().zip(h) {
        for a in 0..V::DIM {
            frame[a] = frame[a].min(x.get(a));
        }
        frame[3] = frame[3].min(-h);
    }
    comm.min(&mut frame);
    (core::array::from_fn(|a| if a < V::DIM { frame[a] } else { 0.0 }), -frame[3])
}

/// The gap between the intervals `a` and `b` along the slab axis (0 where they overlap;
/// the shorter way round a periodic axis).
fn gap(periodic: Option<(f64, f64)>, a: (f64, f64), b: (f64, f64)) -> f64 {
    let plain = |s: f64| (b.0 - (a.1 + s)).max((a.0 + s) - b.1).max(0.0);
    match periodic {
        Some((lo, hi)) => plain(0.0).min(plain(hi - lo)).min(plain(lo - hi)),
        None => plain(0.0),
    }
}

/// Whether coordinate `z` lies within `w` of `[a, b]` along the slab axis (through the
/// periodic bounds `periodic` where the axis is periodic).
fn near(periodic: Option<(f64, f64)>, z: f64, (a, b): (f64, f64), w: f64) -> bool {
    let within = |z: f64| z >= a - w && z <= b + w;
    match periodic {
        Some((lo, hi)) => within(z) || within(z + (hi - lo)) || within(z - (hi - lo)),
        None => within(z),
    }
}

impl<V: Vector, G: GhostSource<V>, C: Comm> GhostSource<V> for Halo<G, C> {
    fn generate(&mut self, time: f64, particles: &mut Particles<V>) -> sph_core::Result<()> {
        let axis = V::DIM - 1;
        let nf = particles.n_fluid();
        self.inner.generate(time, particles)?;
        let own = particles.len();
        let clock = Instant::now();
        // The whole set's frame: its lower corner and largest smoothing length.
        let (origin, h_max) = whole_frame(&*self.comm, &particles.x, &particles.h);
        self.origin = origin;
        let reach = 2.0 * self.cutoff * h_max;
        // Every rank's extents along the slab axis: of its fluid (what the others must
        // reach) and of all it holds (what it may send), and from them the partners: the
        // ranks that may send here or receive from here (a symmetric relation every rank
        // computes alike).
        let extent = |x: &[V]| {
            x.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(x.get(axis)), h.max(x.get(axis))))
        };
        let (fluid, all) = (extent(&particles.x[..nf]), extent(&particles.x[..own]));
        // Every rank's four numbers (its fluid's and all its extents, the upper ends negated)
        // in one reduction, a minimum: each rank fills its own slots, the others +∞.
        let (me, ranks) = (self.comm.rank(), self.comm.size());
        self.extents.clear();
        self.extents.resize(4 * ranks, f64::INFINITY);
        self.extents[4 * me..4 * me + 4].copy_from_slice(&[fluid.0, -fluid.1, all.0, -all.1]);
        self.comm.min(&mut self.extents);
        self.communication += clock.elapsed();
        let e = &self.extents;
        let fluids = |q: usize| (e[4 * q], -e[4 * q + 1]);
        let alls = |q: usize| (e[4 * q + 2], -e[4 * q + 3]);
        let reaches = |from: (f64, f64), to: (f64, f64)| {
            from.0 <= from.1 && to.0 <= to.1 && gap(self.periodic, from, to) <= reach
        };
        self.partners.clear();
        self.partners
            .extend((0..ranks).filter(|&q| q != me && (reaches(alls(q), fluids(me)) || reaches(alls(me), fluids(q)))));
        self.stats = HaloStats::default();
        for q in 0..ranks {
            let (send, sent) = (&mut self.send[q], &mut self.sent[q]);
            send.clear();
            sent.clear();
            let extent = fluids(q);
            if !self.partners.contains(&q) || extent.0 > extent.1 {
                continue; // itself, a rank out of reach, or a rank without fluid
            }
            for k in 0..own {
                if near(self.periodic, particles.x[k].get(axis), extent, reach) {
                    wire::put_halo(send, particles, k);
                    sent.push(k as u32);
                }
            }
            self.stats.sent += sent.len();
        }
        for r in &mut self.recv {
            r.clear();
        }
        self.exchange();
        // What arrives goes after this rank's ghosts, each rank's records in their order.
        let words = wire::halo_words(V::DIM);
        let present = &mut self.present;
        present.clear();
        present.push(me);
        for q in 0..ranks {
            let landed = &mut self.landed[q];
            landed.clear();
            for record in self.recv[q].chunks_exact(words) {
                landed.push(particles.len() as u32);
                wire::push_halo(particles, record);
            }
            if q != me && !landed.is_empty() {
                present.push(q);
            }
            self.stats.received += landed.len();
        }
        // Within a cell, the whole set's order: the fluid of the ranks in rank order, then
        // the ghosts (generated from the fluid in its order) in rank order.
        present.sort_unstable();
        let slot = |q: usize| present.iter().position(|&r| r == q).unwrap_or(0) as u8;
        let count = present.len();
        if 2 * count > u8::MAX as usize {
            return Err(sph_core::SphError::InvalidParameter {
                name: "halo ranks",
                value: count as f64,
                reason: "a rank's halo may come from at most 127 ranks",
            });
        }
        self.group_count = 2 * count as u8;
        self.groups.clear();
        let ghost_group = |q: usize, ghost: bool| slot(q) + if ghost { count as u8 } else { 0 };
        self.groups.extend((0..own).map(|k| ghost_group(me, k >= nf)));
        for q in 0..ranks {
            for (landed, record) in self.landed[q].iter().zip(self.recv[q].chunks_exact(words)) {
                debug_assert_eq!(*landed as usize, self.groups.len());
                self.groups.push(ghost_group(q, record[1] & wire::GHOST != 0));
            }
        }
        Ok(())
    }

    fn refresh(&mut self, time: f64, particles: &mut Particles<V>) -> sph_core::Result<()> {
        self.inner.refresh(time, particles)?;
        for (send, sent) in self.send.iter_mut().zip(&self.sent) {
            send.clear();
            send.extend(sent.iter().map(|&k| particles.rho[k as usize].to_bits()));
        }
        self.exchange();
        for (landed, recv) in self.landed.iter().zip(&self.recv) {
            for (&k, &w) in landed.iter().zip(recv) {
                particles.rho[k as usize] = f64::from_bits(w);
            }
        }
        Ok(())
    }

    fn refresh_kinematics(&mut self, particles: &mut Particles<V>) -> sph_core::Result<()> {
        self.inner.refresh_kinematics(particles)?;
        for (send, sent) in self.send.iter_mut().zip(&self.sent) {
            send.clear();
            for &k in sent {
                wire::put(send, particles.v[k as usize]);
                send.push(particles.rho[k as usize].to_bits());
            }
        }
        self.exchange();
        for (landed, recv) in self.landed.iter().zip(&self.recv) {
            for (&k, mut w) in landed.iter().zip(recv.chunks_exact(V::DIM + 1)) {
                particles.v[k as usize] = wire::take(&mut w);
                particles.rho[k as usize] = wire::take_f(&mut w);
            }
        }
        Ok(())
    }

    fn whole_max(&self, x: f64) -> f64 {
        let mut m = [self.inner.whole_max(x)];
        self.comm.max(&mut m);
        m[0]
    }

    fn grid_frame(&self) -> GridFrame<'_> {
        GridFrame { origin: Some(self.origin), groups: Some((&self.groups, self.group_count)) }
    }
}

#[cfg(test)]
mod tests {
    use super::{gap, near};

    #[test]
    fn gaps_and_reach_go_the_short_way_round_a_periodic_axis() {
        assert_eq!(gap(None, (0.0, 1.0), (1.5, 2.0)), 0.5);
        assert_eq!(gap(None, (1.5, 2.0), (0.0, 1.0)), 0.5);
        assert_eq!(gap(None, (0.0, 1.0), (0.5, 2.0)), 0.0);
        // On [0, 10): 9.5..9.9 and 0.1..0.3 are 0.2 apart through the bound.
        let p = Some((0.0, 10.0));
        assert!((gap(p, (9.5, 9.9), (0.1, 0.3)) - 0.2).abs() < 1e-12);
        assert!((gap(p, (0.1, 0.3), (9.5, 9.9)) - 0.2).abs() < 1e-12);
        assert!(near(p, 9.95, (0.1, 0.3), 0.2) && !near(None, 9.95, (0.1, 0.3), 0.2));
    }
}
