//! The distributed run: a solver per rank around the halo, the partition and migration at
//! each re-sort, the time step and every failure agreed on by all ranks.

use crate::comm::Comm;
use crate::halo::{Halo, whole_frame};
use crate::partition::Slabs;
use crate::wire;
use sph_core::eos::EquationOfState;
use sph_core::kernel::PairKernel;
use sph_core::material::Material;
use sph_core::terms::{PairTerm, Rate};
use sph_core::{
    CellGrid, Checkpoint, GhostSource, GridFrame, PairPass, Particles, SmoothingLength, Solver, SphError, Vector,
};
use std::sync::Arc;

/// Why a distributed run stopped.
///
/// Explained in [docs: distributed.md §5](sph-docs:distributed.html#5-determinism-and-failures).
#[derive(Debug, thiserror::Error)]
pub enum DistError {
    /// A rank's solver failed; every rank returns the error of the lowest failing rank.
    #[error("rank {rank}: {message}")]
    Rank {
        /// The lowest rank that failed.
        rank: usize,
        /// Its error.
        message: String,
    },
    /// The scene asks for something a distributed run does not do yet.
    #[error("a distributed run cannot take {what} yet: {why}")]
    Unsupported {
        /// What the scene asks for.
        what: &'static str,
        /// Why not.
        why: &'static str,
    },
}

/// What the partition balances: the particles of each layer, or their measured cost.
///
/// Explained in [docs: distributed.md §1](sph-docs:distributed.html#1-ranks-slabs-and-what-they-exchange).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Balance {
    /// Each particle weighs one.
    Particles,
    /// Each particle weighs its rank's compute time per particle since the last partition
    /// (the solver's phases, its halo exchange excepted), so a rank that is slower per
    /// particle (a bigger halo, a slower core) gives layers away. The bits do not depend on
    /// the partition (§4), so neither on the timings.
    #[default]
    MeasuredCost,
}

/// One rank's part of a distributed run.
///
/// Explained in [docs: distributed.md](sph-docs:distributed.html).
pub struct Distributed<V, K, E, T, G, M, C>
where
    V: Vector,
    K: PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V>,
    G: GhostSource<V>,
    M: Material<V>,
    C: Comm,
{
    solver: Solver<V, K, E, T, Halo<G, C>, M>,
    comm: Arc<C>,
    /// The scene's re-sort interval: the partition and migration run then.
    interval: u32,
    /// The partition's cell list (the fluid in the whole set's frame, for its layers).
    grid: CellGrid<V>,
    slabs: Slabs,
    balance: Balance,
    /// The solver's compute time (its phases but the ghosts') at the last partition.
    computed: f64,
    send: Vec<Vec<u64>>,
    recv: Vec<Vec<u64>>,
}

impl<V, K, E, T, G, M, C> Distributed<V, K, E, T, G, M, C>
where
    V: Vector,
    K: PairKernel<V>,
    E: EquationOfState,
    T: PairTerm<V>,
    G: GhostSource<V>,
    M: Material<V>,
    C: Comm,
{
    /// This rank's part of the run of `solver`, whose particles are the whole set (every
    /// rank builds the same scene and keeps its slab). The solver's re-sort interval becomes
    /// the partition's; its pair pass visits each pair from both sides.
    pub fn new(solver: Solver<V, K, E, T, G, M>, comm: Arc<C>) -> Result<Self, DistError> {
        let (particles, mut config, eos, terms, ghosts, material) = solver.into_parts();
        if !matches!(config.smoothing, SmoothingLength::Fixed)
            || particles.h.iter().any(|&h| h.to_bits() != particles.h[0].to_bits())
        {
            let why = "the cell lists of all ranks must have the one search radius";
            return Err(DistError::Unsupported { what: "smoothing lengths that differ or adapt", why });
        }
        let interval = config.resort_interval;
        config.resort_interval = 0;
        config.pair_pass = PairPass::BothSides;
        let halo = Halo::new::<V>(ghosts, comm.clone(), K::CUTOFF, &config.domain);
        let built = Solver::with_material(particles, config, eos, terms, halo, material);
        let ranks = comm.size();
        let mut d = Self {
            solver: agree(&*comm, built)?,
            comm,
            interval,
            grid: CellGrid::new(),
            slabs: Slabs::default(),
            balance: Balance::default(),
            computed: 0.0,
            send: vec![Vec::new(); ranks],
            recv: vec![Vec::new(); ranks],
        };
        d.partition(true)?;
        Ok(d)
    }

    /// This rank's solver (its fluid, and after an evaluation its ghosts and halo).
    pub fn solver(&self) -> &Solver<V, K, E, T, Halo<G, C>, M> {
        &self.solver
    }

    /// The communicator.
    pub fn comm(&self) -> &C {
        &self.comm
    }

    /// Gives this rank's first fluid particle a non-finite velocity, its cached rates kept:
    /// how the tests make one rank diverge (the health check at the end of the next step
    /// then stops every rank).
    pub fn poison_first_particle(&mut self) {
        let poisoned = self.solver.migrate(|p, _| {
            if let Some(v) = p.v.first_mut() {
                *v = V::from_fn(|_| f64::NAN);
            }
            Ok(())
        });
        debug_assert!(poisoned.is_ok(), "a stateless material migrates");
    }

    /// Every rank's fluid particles and halo particles received at the last evaluation, in
    /// rank order. Collective.
    pub fn loads(&self) -> Vec<(u64, u64)> {
        let ranks = self.comm.size();
        let mut all = vec![0u64; 2 * ranks];
        let me = self.comm.rank();
        all[2 * me] = self.solver.particles().n_fluid() as u64;
        all[2 * me + 1] = self.solver.ghosts().stats().received as u64;
        self.comm.sum(&mut all);
        all.chunks(2).map(|c| (c[0], c[1])).collect()
    }

    /// Balances the partition on `balance` from the next re-sort on.
    pub fn set_balance(&mut self, balance: Balance) {
        self.balance = balance;
    }

    /// The layers each rank owns since the last partition.
    pub fn slabs(&self) -> &Slabs {
        &self.slabs
    }

    /// One step towards `t_end` (as [`Solver::step_towards`]): the step every rank allows,
    /// after the partition and migration where the re-sort is due. `None` once there.
    pub fn step_towards(&mut self, t_end: f64) -> Result<Option<f64>, DistError> {
        if self.solver.time() >= t_end * (1.0 - 1e-12) {
            return Ok(None);
        }
        if !self.solver.rates_valid() {
            let r = self.solver.evaluate();
            self.settle(r)?;
        }
        let local = if self.solver.particles().n_fluid() == 0 { Ok(f64::INFINITY) } else { self.solver.stable_dt() };
        let mut dt = [agree(&*self.comm, local)?];
        self.comm.min(&mut dt);
        let dt = dt[0].min(t_end - self.solver.time());
        if self.interval > 0 && self.solver.step_count().is_multiple_of(u64::from(self.interval)) {
            let origin = self.partition(false)?;
            let r = self.solver.resort_in(Some(origin));
            self.settle(r)?;
        }
        let r = self.solver.step(Some(dt));
        self.settle(r).map(Some)
    }

    /// Runs to `t_end`, calling `on_step` after every step.
    pub fn run_until(&mut self, t_end: f64, mut on_step: impl FnMut(&Self)) -> Result<(), DistError> {
        while self.step_towards(t_end)?.is_some() {
            on_step(self);
        }
        Ok(())
    }

    /// The outcome of a solver call every rank made: an error that leaves the ranks at the
    /// same point (the health check ends a step; one rank needs no agreement) is agreed on;
    /// any other may leave the other ranks waiting in an exchange this rank will not reach,
    /// so it is reported here and stops every rank.
    fn settle<T2>(&self, r: sph_core::Result<T2>) -> Result<T2, DistError> {
        if let Err(e) = &r
            && !matches!(e, SphError::Diverged { .. })
            && self.comm.size() > 1
        {
            eprintln!("sph-mpi: rank {}: {e}; stopping every rank", self.comm.rank());
            self.comm.abort(3);
        }
        agree(&*self.comm, r)
    }

    /// The partition at the current positions (layers of the fluid's cell list in the whole
    /// set's frame, balanced on their particles) and the migration of every particle to the
    /// rank that owns its layer. Returns the frame's origin, for the re-sort.
    ///
    /// The new local order is the whole set's: the particles from lower ranks first (rank by
    /// rank, each in its order), then this rank's own, then those from higher ranks; the
    /// stable re-sort then gives exactly the whole set's cell order restricted to this rank.
    /// `whole`: every rank holds the whole set (at the start), so each keeps its own part
    /// and nothing travels.
    fn partition(&mut self, whole: bool) -> Result<[f64; 3], DistError> {
        let comm = &*self.comm;
        let (me, ranks) = (comm.rank(), comm.size());
        let domain = self.solver.config().domain;
        // Each particle's weight: one, or its rank's measured compute time per particle
        // since the last partition (in picoseconds, so that the sum over ranks is exact),
        // where every rank holding particles has measured some.
        let times = self.solver.phase_times();
        let computed = (times.total() - times.ghosts).as_secs_f64();
        let (spent, nf) = (computed - self.computed, self.solver.particles().n_fluid());
        self.computed = computed;
        let cost = if nf > 0 { spent / nf as f64 } else { f64::INFINITY };
        let mut measured = [if cost > 0.0 && !whole && self.balance == Balance::MeasuredCost { 1.0 } else { 0.0 }];
        comm.min(&mut measured);
        let weight = if measured[0] == 1.0 && cost.is_finite() { ((cost * 1e12).round() as u64).max(1) } else { 1 };
        let (grid, slabs, send, recv) = (&mut self.grid, &mut self.slabs, &mut self.send, &mut self.recv);
        let mut origin = [0.0; 3];
        let r = self.solver.migrate(|p, rates| {
            let nf = p.n_fluid();
            if rates.len() != nf {
                rates.clear();
                rates.resize(nf, Rate::default());
            }
            let h_max;
            (origin, h_max) = whole_frame(comm, &p.x, &p.h);
            let radius = K::CUTOFF * h_max;
            grid.build_in(&p.x, radius, &domain, GridFrame { origin: Some(origin), groups: None })?;
            let mut layers = [p.x.iter().map(|&x| grid.layer_of(x) + 1).max().unwrap_or(0) as f64];
            comm.max(&mut layers);
            let mut counts = vec![0u64; layers[0] as usize];
            for &x in &p.x {
                counts[grid.layer_of(x)] += weight;
            }
            if !whole {
                comm.sum(&mut counts);
            }
            *slabs = Slabs::balance(&counts, ranks);
            for s in send.iter_mut() {
                s.clear();
            }
            for k in 0..nf {
                let q = slabs.owner(grid.layer_of(p.x[k]));
                if whole && q != me {
                    continue;
                }
                wire::put_migrant(&mut send[q], p, &rates[k], k);
            }
            // This rank's own particles travel through its own buffer, so that every
            // particle is rebuilt from its record alike; rank order is the whole set's
            // (the lower ranks' particles, this rank's, the higher ranks').
            comm.exchange(send, recv);
            p.clear();
            rates.clear();
            let words = wire::migrant_words(V::DIM);
            for q in 0..ranks {
                for record in recv[q].chunks_exact(words) {
                    wire::push_migrant(p, rates, record)?;
                }
            }
            Ok(())
        });
        self.settle(r)?;
        Ok(origin)
    }

    /// The whole set's fluid on rank 0 in the whole set's order (rank by rank, each in its
    /// order: the order of the one-rank run's arrays, so a sum over it in index order has
    /// the one-rank run's bits), `None` on the other ranks. Collective.
    pub fn gather_ordered(&mut self) -> Option<Particles<V>> {
        self.gather_in_order().map(|(p, _)| p)
    }

    /// The whole set's fluid and cached rates on rank 0 in the whole set's order (rank by
    /// rank, each in its order; `None` on the other ranks). Collective.
    fn gather_in_order(&mut self) -> Option<(Particles<V>, Vec<Rate<V>>)> {
        let (p, rates) = (self.solver.particles(), self.solver.rates());
        for s in &mut self.send {
            s.clear();
        }
        for k in 0..p.n_fluid() {
            wire::put_migrant(&mut self.send[0], p, rates.get(k).unwrap_or(&Rate::default()), k);
        }
        self.comm.exchange(&self.send, &mut self.recv);
        if self.comm.rank() != 0 {
            return None;
        }
        let words = wire::migrant_words(V::DIM);
        let (mut all, mut rates) = (Particles::default(), Vec::new());
        for r in self.recv.iter().flat_map(|r| r.chunks_exact(words)) {
            // The records came from valid particles: push_migrant cannot refuse them.
            wire::push_migrant(&mut all, &mut rates, r).ok()?;
        }
        Some((all, rates))
    }

    /// The whole set's fluid on rank 0, in id order (`None` on the other ranks): for output
    /// and for comparing runs. Collective.
    pub fn gather(&mut self) -> Option<Particles<V>> {
        let (all, _) = self.gather_in_order()?;
        let mut order: Vec<usize> = (0..all.n_fluid()).collect();
        order.sort_by_key(|&k| all.id[k]);
        let mut sorted = Particles::default();
        for k in order {
            sorted.push_fluid(all.id[k], all.kind[k], &all.init_of(k)).ok()?;
            let last = sorted.n_fluid() - 1;
            (sorted.p[last], sorted.c[last]) = (all.p[k], all.c[k]);
        }
        Some(sorted)
    }

    /// The run's checkpoint on rank 0 (`None` elsewhere): the whole set in its order, the
    /// cached rates where valid, the clock. Restarts on any number of ranks
    /// ([`Distributed::restore`]). Collective.
    ///
    /// Explained in [docs: distributed.md §5](sph-docs:distributed.html#5-determinism-and-failures).
    pub fn checkpoint(&mut self) -> Option<Checkpoint<V, M::State>> {
        let valid = self.solver.rates_valid();
        let (particles, rates) = self.gather_in_order()?;
        let (time, step) = (self.solver.time(), self.solver.step_count());
        Some(Checkpoint { particles, rates: valid.then_some(rates), state: Vec::new(), state_rates: None, time, step })
    }

    /// Continues from `cp` (every rank reads the same checkpoint, written on any number of
    /// ranks): each rank takes a contiguous run of its order, so that the concatenation of
    /// the ranks' particles is the checkpoint's order, which is the order the uninterrupted
    /// run's sums follow; the next re-sort makes the partition geometric again. Collective.
    ///
    /// Explained in [docs: distributed.md §5](sph-docs:distributed.html#5-determinism-and-failures).
    pub fn restore(&mut self, cp: &Checkpoint<V, M::State>) -> Result<(), DistError> {
        let r = self.solver.restore(cp);
        agree(&*self.comm, r)?;
        let (me, ranks) = (self.comm.rank(), self.comm.size());
        let keep = &mut self.send[0];
        let r = self.solver.migrate(|p, rates| {
            let n = p.n_fluid();
            keep.clear();
            for k in n * me / ranks..n * (me + 1) / ranks {
                wire::put_migrant(keep, p, rates.get(k).unwrap_or(&Rate::default()), k);
            }
            let valid = rates.len() == n;
            p.clear();
            rates.clear();
            for record in keep.chunks_exact(wire::migrant_words(V::DIM)) {
                wire::push_migrant(p, rates, record)?;
            }
            if !valid {
                rates.clear();
            }
            Ok(())
        });
        self.settle(r)
    }
}

/// Every rank's outcome of the same call: `Ok` where all succeeded, else on every rank the
/// error of the lowest rank that failed (its message sent to all). Collective: for a call
/// after which every rank is at the same point (reading the scene, a health check).
///
/// Explained in [docs: distributed.md §5](sph-docs:distributed.html#5-determinism-and-failures).
pub fn agree<C: Comm + ?Sized, T, E: std::fmt::Display>(comm: &C, r: Result<T, E>) -> Result<T, DistError> {
    let mut failed = [u64::from(r.is_err())];
    comm.sum(&mut failed);
    if failed[0] == 0 {
        // Every rank succeeded, this one too.
        return r.map_err(|e| DistError::Rank { rank: comm.rank(), message: e.to_string() });
    }
    let message = r.as_ref().err().map(ToString::to_string).unwrap_or_default();
    let mut words: Vec<u64> = vec![message.len() as u64];
    words.extend(message.as_bytes().chunks(8).map(|c| {
        let mut b = [0u8; 8];
        b[..c.len()].copy_from_slice(c);
        u64::from_le_bytes(b)
    }));
    let send = vec![words; comm.size()];
    let mut recv = vec![Vec::new(); comm.size()];
    comm.exchange(&send, &mut recv);
    let (rank, w) = recv.iter().enumerate().find(|(_, w)| w.first().is_some_and(|&n| n > 0)).unwrap_or((0, &recv[0]));
    let len = w.first().copied().unwrap_or(0) as usize;
    let bytes: Vec<u8> = w.iter().skip(1).flat_map(|x| x.to_le_bytes()).take(len).collect();
    Err(DistError::Rank { rank, message: String::from_utf8_lossy(&bytes).into_owned() })
}
