//! The linear octree: the leaves of a forest of root cubes, sorted by Morton key.
//!
//! Only leaves are stored (a linear octree, as in p4est): a flat `Vec<Key>` in curve
//! order. Every cached list built from it (neighbours, faces, multigrid levels)
//! records the `revision` it was built for and is rebuilt when the tree changes.

use super::domain::Domain;
use super::key::{Key, MAX_LEVEL};
use math::{Real, Vec3};

/// A forest of octrees over a `Domain`, as a sorted list of leaves.
#[derive(Clone, Debug)]
pub struct Tree {
    pub(super) domain: Domain,
    pub(super) leaves: Vec<Key>,
    pub(super) revision: u64,
}

impl Tree {
    /// Every root refined uniformly to `level`.
    pub fn uniform(domain: Domain, level: u8) -> Tree {
        assert!(level <= MAX_LEVEL);
        let mut leaves = Vec::with_capacity(domain.n_roots() << (3 * level as usize));
        for r in 0..domain.n_roots() as u32 {
            let w = 1u32 << (MAX_LEVEL - level);
            let n = 1u32 << level;
            let mut root = Vec::with_capacity((n * n * n) as usize);
            for k in 0..n {
                for j in 0..n {
                    for i in 0..n {
                        root.push(Key::new(r, [i * w, j * w, k * w], level));
                    }
                }
            }
            root.sort_unstable();
            leaves.extend(root);
        }
        Tree {
            domain,
            leaves,
            revision: 0,
        }
    }

    /// A tree from leaves already sorted and covering the domain (checkpoint restart).
    pub fn from_leaves(domain: Domain, leaves: Vec<Key>) -> Tree {
        Tree {
            domain,
            leaves,
            revision: 0,
        }
    }

    pub fn domain(&self) -> &Domain {
        &self.domain
    }
    pub fn leaves(&self) -> &[Key] {
        &self.leaves
    }
    pub fn len(&self) -> usize {
        self.leaves.len()
    }
    pub fn is_empty(&self) -> bool {
        self.leaves.is_empty()
    }
    /// Bumped on every change of the leaf set; caches compare against it.
    pub fn revision(&self) -> u64 {
        self.revision
    }
    #[inline]
    pub fn key(&self, i: usize) -> Key {
        self.leaves[i]
    }
    #[inline]
    pub fn level(&self, i: usize) -> u8 {
        self.leaves[i].level()
    }
    pub fn centre(&self, i: usize) -> Vec3 {
        self.domain.cell_centre(self.leaves[i])
    }
    pub fn cell_size(&self, i: usize) -> Real {
        self.domain.cell_size(self.leaves[i].level())
    }
    pub fn cell_volume(&self, i: usize) -> Real {
        self.cell_size(i).powi(3)
    }
    pub fn min_level(&self) -> u8 {
        self.leaves.iter().map(|k| k.level()).min().unwrap_or(0)
    }
    pub fn max_level(&self) -> u8 {
        self.leaves.iter().map(|k| k.level()).max().unwrap_or(0)
    }
    /// Number of leaves on each level 0..=max_level.
    pub fn cells_per_level(&self) -> Vec<usize> {
        let mut n = vec![0usize; self.max_level() as usize + 1];
        for k in &self.leaves {
            n[k.level() as usize] += 1;
        }
        n
    }

    /// Index of the leaf containing the global finest-unit point `g` (inside the domain).
    #[inline]
    pub fn leaf_at(&self, g: [i64; 3]) -> usize {
        let p = self.domain.cell_at(g, MAX_LEVEL);
        self.leaf_containing(p)
    }

    /// Index of the leaf containing the finest-level cell `p`.
    #[inline]
    pub fn leaf_containing(&self, p: Key) -> usize {
        // the last leaf whose key is <= p
        self.leaves.partition_point(|&k| k <= p) - 1
    }

    /// `leaf_at`, searched outward from leaf `near` (see `leaf_containing_from`).
    #[inline]
    pub fn leaf_at_from(&self, g: [i64; 3], near: usize) -> usize {
        let p = self.domain.cell_at(g, MAX_LEVEL);
        self.leaf_containing_from(p, near)
    }

    /// `leaf_containing`, by an exponential search outward from leaf `near`
    /// (Bentley & Yao 1976): a neighbour's leaf lies close on the curve, so this
    /// touches a few cache lines where a binary search over all leaves touches
    /// twenty. The same leaf as `leaf_containing`, whatever `near`.
    #[inline]
    pub fn leaf_containing_from(&self, p: Key, near: usize) -> usize {
        let n = self.leaves.len();
        let near = near.min(n - 1);
        let (lo, hi) = if self.leaves[near] <= p {
            // the answer is in near..n: the last leaf <= p
            let (mut lo, mut step) = (near, 1usize);
            loop {
                let probe = near.saturating_add(step);
                if probe >= n || self.leaves[probe] > p {
                    break (lo, probe.min(n));
                }
                lo = probe;
                step *= 2;
            }
        } else {
            // the answer is in 0..near
            let (mut hi, mut step) = (near, 1usize);
            loop {
                if step > near {
                    break (0, hi);
                }
                let probe = near - step;
                if self.leaves[probe] <= p {
                    break (probe, hi);
                }
                hi = probe;
                step *= 2;
            }
        };
        // leaves[lo] <= p (or lo = 0) and leaves[hi] > p (or hi = n)
        lo + self.leaves[lo..hi].partition_point(|&k| k <= p) - 1
    }

    /// Index of `key` if it is a leaf.
    pub fn find(&self, key: Key) -> Option<usize> {
        self.leaves.binary_search(&key).ok()
    }

    pub(super) fn touch(&mut self) {
        self.revision += 1;
    }
}
