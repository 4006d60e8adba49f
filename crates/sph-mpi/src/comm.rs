//! What a distributed run asks of its transport: an all-to-all exchange of words and
//! element-wise reductions, on every rank at the same points of a step.

/// A communicator over the ranks of a run. Every rank calls each method at the same point of
/// the same step (they are collective); the distributed run never calls them from rayon's
/// workers, only from the thread that drives the solver.
///
/// Explained in [docs: distributed.md §1](sph-docs:distributed.html#1-ranks-slabs-and-what-they-exchange).
pub trait Comm: Send + Sync {
    /// This rank, `0..size()`.
    fn rank(&self) -> usize;
    /// The number of ranks.
    fn size(&self) -> usize;
    /// All-to-all: `send[q]` goes to rank `q`; `recv[q]` is replaced by what rank `q` sent
    /// here. Both hold `size()` buffers.
    fn exchange(&self, send: &[Vec<u64>], recv: &mut [Vec<u64>]);
    /// The exchange among neighbours: `send[q]` goes to each rank `q` of `partners`, and
    /// `recv[q]` is replaced by what `q` sent here (the other entries are left alone). The
    /// relation must be symmetric: `q` lists this rank exactly when this rank lists `q`.
    /// The default is the all-to-all [`Comm::exchange`] with empty buffers elsewhere.
    fn exchange_among(&self, partners: &[usize], send: &[Vec<u64>], recv: &mut [Vec<u64>]) {
        let mut all: Vec<Vec<u64>> = vec![Vec::new(); self.size()];
        for &q in partners {
            all[q].clone_from(&send[q]);
        }
        let mut got = vec![Vec::new(); self.size()];
        self.exchange(&all, &mut got);
        for &q in partners {
            recv[q] = core::mem::take(&mut got[q]);
        }
    }
    /// Element-wise minimum over the ranks, in place (exact: one of the ranks' values).
    fn min(&self, x: &mut [f64]);
    /// Element-wise maximum over the ranks, in place.
    fn max(&self, x: &mut [f64]);
    /// Element-wise sum over the ranks, in place (integers: exact in any order).
    fn sum(&self, x: &mut [u64]);
    /// Stops every rank of the run with `code`: for an error in the middle of a step, where
    /// the other ranks wait in an exchange this rank will not reach.
    fn abort(&self, code: i32) -> !;
}

/// The one-rank communicator: a distributed run on one process, no MPI needed.
///
/// Explained in [docs: distributed.md §1](sph-docs:distributed.html#1-ranks-slabs-and-what-they-exchange).
#[derive(Clone, Copy, Debug, Default)]
pub struct Solo;

impl Comm for Solo {
    fn rank(&self) -> usize {
        0
    }
    fn size(&self) -> usize {
        1
    }
    fn exchange(&self, send: &[Vec<u64>], recv: &mut [Vec<u64>]) {
        recv[0].clone_from(&send[0]);
    }
    fn min(&self, _x: &mut [f64]) {}
    fn max(&self, _x: &mut [f64]) {}
    fn sum(&self, _x: &mut [u64]) {}
    fn abort(&self, code: i32) -> ! {
        std::process::exit(code)
    }
}

/// Every rank's value of `x` (`size()` of them, in rank order), through one reduction.
///
/// Explained in [docs: distributed.md §1](sph-docs:distributed.html#1-ranks-slabs-and-what-they-exchange).
pub fn gather_all<C: Comm + ?Sized>(comm: &C, x: f64) -> Vec<f64> {
    let mut all = vec![f64::INFINITY; comm.size()];
    all[comm.rank()] = x;
    comm.min(&mut all);
    all
}

#[cfg(feature = "mpi")]
pub use self::mpi_comm::Mpi;

#[cfg(feature = "mpi")]
mod mpi_comm {
    use super::Comm;
    use mpi::collective::SystemOperation;
    use mpi::datatype::{Partition, PartitionMut};
    use mpi::point_to_point::MatchedReceiveVec;
    use mpi::topology::SimpleCommunicator;
    use mpi::traits::*;

    /// MPI's world communicator (rsmpi over the system's MPI).
    ///
    /// Explained in [docs: distributed.md §6](sph-docs:distributed.html#6-running-on-a-cluster).
    pub struct Mpi {
        world: SimpleCommunicator,
    }

    impl Mpi {
        /// The world of an initialised MPI (keep the `mpi::environment::Universe` alive as
        /// long as this is used).
        pub fn world(world: SimpleCommunicator) -> Self {
            Self { world }
        }
    }

    // SAFETY: the communicator is a handle that MPI owns; the distributed run calls it only
    // from the thread that drives the solver (MPI initialised with `Threading::Funneled`),
    // never from two threads at once, so sharing the handle between threads is sound.
    unsafe impl Send for Mpi {}
    // SAFETY: as above.
    unsafe impl Sync for Mpi {}

    impl Comm for Mpi {
        fn rank(&self) -> usize {
            self.world.rank() as usize
        }
        fn size(&self) -> usize {
            self.world.size() as usize
        }
        fn exchange(&self, send: &[Vec<u64>], recv: &mut [Vec<u64>]) {
            let counts: Vec<i32> = send.iter().map(|s| s.len() as i32).collect();
            let mut rcounts = vec![0i32; counts.len()];
            self.world.all_to_all_into(&counts[..], &mut rcounts[..]);
            let displs = offsets(&counts);
            let rdispls = offsets(&rcounts);
            let flat: Vec<u64> = send.concat();
            let mut rflat = vec![0u64; rcounts.iter().map(|&c| c as usize).sum()];
            {
                let s = Partition::new(&flat[..], &counts[..], &displs[..]);
                let mut r = PartitionMut::new(&mut rflat[..], &rcounts[..], &rdispls[..]);
                self.world.all_to_all_varcount_into(&s, &mut r);
            }
            for (q, out) in recv.iter_mut().enumerate() {
                let (a, n) = (rdispls[q] as usize, rcounts[q] as usize);
                out.clear();
                out.extend_from_slice(&rflat[a..a + n]);
            }
        }
        fn exchange_among(&self, partners: &[usize], send: &[Vec<u64>], recv: &mut [Vec<u64>]) {
            // Every send posted first (non-blocking), then one matched receive from each
            // partner in turn: no order of the ranks can deadlock, and MPI's non-overtaking
            // rule matches successive exchanges between two ranks in order.
            mpi::request::scope(|scope| {
                let sends: Vec<_> = partners
                    .iter()
                    .map(|&q| {
                        self.world.process_at_rank(q as i32).immediate_send_with_tag(scope, &send[q][..], HALO_TAG)
                    })
                    .collect();
                for &q in partners {
                    let probed = self.world.process_at_rank(q as i32).matched_probe_with_tag(HALO_TAG);
                    recv[q] = probed.matched_receive_vec::<u64>().0;
                }
                for s in sends {
                    s.wait();
                }
            });
        }
        fn min(&self, x: &mut [f64]) {
            let local = x.to_vec();
            self.world.all_reduce_into(&local[..], x, SystemOperation::min());
        }
        fn max(&self, x: &mut [f64]) {
            let local = x.to_vec();
            self.world.all_reduce_into(&local[..], x, SystemOperation::max());
        }
        fn sum(&self, x: &mut [u64]) {
            let local = x.to_vec();
            self.world.all_reduce_into(&local[..], x, SystemOperation::sum());
        }
        fn abort(&self, code: i32) -> ! {
            self.world.abort(code)
        }
    }

    /// The tag of the neighbour exchanges.
    const HALO_TAG: i32 = 7;

    fn offsets(counts: &[i32]) -> Vec<i32> {
        counts.iter().scan(0, |acc, &c| Some(std::mem::replace(acc, *acc + c))).collect()
    }
}
