//! The decomposition: each rank owns a run of the cell list's layers along its slowest axis
//! (z in 3D, y in 2D), balanced on the particles each layer holds.

/// Contiguous layer ranges, one per rank: rank `r` owns layers `starts[r]..starts[r + 1]`.
///
/// Explained in [docs: distributed.md §1](sph-docs:distributed.html#1-ranks-slabs-and-what-they-exchange).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Slabs {
    /// `ranks + 1` layer indices, from 0 to the number of layers.
    pub starts: Vec<usize>,
}

impl Slabs {
    /// The ranges that give each of `ranks` ranks as near an equal share of `counts` (the
    /// particles per layer) as whole layers allow: rank `r` starts at the first layer before
    /// which at least `r·N/ranks` of the `N` particles lie. The same counts give the same
    /// ranges on every rank.
    pub fn balance(counts: &[u64], ranks: usize) -> Self {
        let ranks = ranks.max(1);
        let total: u128 = counts.iter().map(|&c| u128::from(c)).sum();
        let mut starts = Vec::with_capacity(ranks + 1);
        starts.push(0);
        let (mut layer, mut below) = (0usize, 0u128);
        for r in 1..ranks {
            let target = total * r as u128 / ranks as u128;
            while layer < counts.len() && below < target {
                below += u128::from(counts[layer]);
                layer += 1;
            }
            starts.push(layer);
        }
        starts.push(counts.len());
        Self { starts }
    }

    /// The rank that owns `layer` (the last rank for a layer past the end).
    pub fn owner(&self, layer: usize) -> usize {
        let ranks = self.starts.len().saturating_sub(1);
        self.starts[1..ranks].partition_point(|&s| s <= layer)
    }

    /// Layers of rank `r`.
    pub fn layers(&self, r: usize) -> core::ops::Range<usize> {
        self.starts[r]..self.starts[r + 1]
    }
}

#[cfg(test)]
mod tests {
    use super::Slabs;

    #[test]
    fn balanced_slabs_split_the_particles_evenly_by_whole_layers() {
        let s = Slabs::balance(&[10, 10, 10, 10], 2);
        assert_eq!(s.starts, vec![0, 2, 4]);
        assert_eq!((s.owner(0), s.owner(1), s.owner(2), s.owner(3), s.owner(9)), (0, 0, 1, 1, 1));
        // A heavy layer cannot be split: the next rank starts after it.
        let s = Slabs::balance(&[1, 100, 1, 1], 3);
        assert_eq!(s.starts, vec![0, 2, 2, 4]);
        assert!(s.layers(1).is_empty());
        assert_eq!(s.owner(2), 2);
        assert_eq!(Slabs::balance(&[5; 7], 1).starts, vec![0, 7]);
    }
}
