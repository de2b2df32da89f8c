//! One distributed adapt: the tree (the same on every rank) changes by marks, and
//! each rank's owned field values follow their cells — read through the ghost layer
//! for remapping (conservative restriction, limited prolongation), then migrated to
//! the owners of the new partition. No rank ever holds another rank's fields beyond
//! its ghost layer.

use super::comm::Comm;
use super::ghost;
use super::migrate::migrate;
use super::partition::Partition;
use octree::fields::{remap_range_with, Refined};
use octree::refine::{LevelBounds, Remap};
use octree::{Mark, Tree};

/// Adapt `tree` by `marks` (one per leaf, the same on every rank) and carry the
/// owned `fields`; repartition by `weight` (per new leaf). Returns the remap, or
/// None when the tree did not change (fields and partition untouched).
// the tree, its partition, the fields, the marks and the bounds of one adapt:
// each a different owner's, borrowed for the call
#[allow(clippy::too_many_arguments)]
pub fn adapt_fields<W: Fn(usize) -> f64>(
    comm: &Comm,
    tree: &mut Tree,
    part: &mut Partition,
    ghost_depth: usize,
    marks: &[Mark],
    bounds: LevelBounds,
    fields: &mut [Vec<f64>],
    weight: W,
) -> Option<Remap> {
    adapt_fields_with(comm, tree, part, ghost_depth, marks, bounds, fields, |t| {
        Partition::by_weight(t, comm.size(), &weight)
    })
}

/// `adapt_fields` with the new partition made by `partition` from the new tree (the
/// flow's `Partition::by_work`, with the particle models' multiplier points).
// the tree, its partition, the fields, the marks and the bounds of one adapt:
// each a different owner's, borrowed for the call
#[allow(clippy::too_many_arguments)]
pub fn adapt_fields_with<P: FnOnce(&Tree) -> Partition>(
    comm: &Comm,
    tree: &mut Tree,
    part: &mut Partition,
    ghost_depth: usize,
    marks: &[Mark],
    bounds: LevelBounds,
    fields: &mut [Vec<f64>],
    partition: P,
) -> Option<Remap> {
    let (layout, exchange) = ghost::leaf_ghosts(comm, part, tree, ghost_depth.max(1));
    let locals: Vec<Vec<f64>> = fields
        .iter()
        .map(|f| {
            let mut l = f[..layout.n_own].to_vec();
            l.resize(layout.n_local(), 0.0);
            exchange.run(comm, &mut l, 1);
            l
        })
        .collect();
    let old = tree.clone();
    let remap = tree.adapt(marks, bounds);
    if remap.is_identity() {
        return None;
    }
    let (lo, hi) = part.range(tree.leaves(), comm.rank());
    let new_part = partition(tree);
    let refined = Refined::new(&old, &remap, lo, hi);
    for (f, local) in fields.iter_mut().zip(&locals) {
        let read = |g: usize| {
            local[layout
                .local(g)
                .expect("adapt reads only owned and ghost leaves")]
        };
        let v = remap_range_with(read, &old, tree, &remap, lo, hi, &refined);
        *f = migrate(comm, part, &new_part, tree.leaves(), &v);
    }
    *part = new_part;
    Some(remap)
}
