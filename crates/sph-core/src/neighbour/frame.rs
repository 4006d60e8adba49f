//! The frame a cell list is built in: where its cells start, and the order within a cell.

use crate::error::{Result, SphError};

/// How a [`super::CellGrid`] lays out its cells and orders the particles within a cell.
///
/// The default ([`GridFrame::OWN`]) is the set's own frame: cells counted from the lower
/// corner of its bounding box, the particles of a cell in index order. A part of a larger
/// set (a rank's particles and its halo) is built in the frame of the whole: the whole
/// set's lower corner as `origin`, so that every particle falls in the same cell, and a
/// `group` per particle that puts the particles of a cell in the whole set's order where
/// the part's index order differs from it.
///
/// Explained in [docs: distributed.md §2](sph-docs:distributed.html#2-one-order-for-every-sum).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GridFrame<'a> {
    /// The corner the cells are counted from on the axes that are not periodic (the lower
    /// of it and the bounding box is used, so a particle below it is never cut off).
    pub origin: Option<[f64; 3]>,
    /// `(group, count)`: a group below `count` for every particle; within a cell the
    /// particles come in group order, and in index order within a group.
    pub groups: Option<(&'a [u8], u8)>,
}

impl GridFrame<'_> {
    /// The set's own frame.
    pub const OWN: GridFrame<'static> = GridFrame { origin: None, groups: None };

    /// The groups, checked against `n` particles: one per particle, each below the count.
    pub(super) fn checked_groups(&self, n: usize) -> Result<Option<(&[u8], u8)>> {
        let Some((group, count)) = self.groups else { return Ok(None) };
        if count == 0 || group.len() != n {
            return Err(SphError::InvalidParameter {
                name: "grid frame groups",
                value: group.len() as f64,
                reason: "needs one group per particle and at least one group",
            });
        }
        if let Some(&g) = group.iter().find(|&&g| g >= count) {
            return Err(SphError::InvalidParameter {
                name: "grid frame group",
                value: f64::from(g),
                reason: "must be below the number of groups",
            });
        }
        Ok(if count == 1 { None } else { Some((group, count)) })
    }
}
