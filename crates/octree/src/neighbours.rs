//! Neighbour queries: the leaf across a face (same level, coarser, or the four
//! finer ones), and every leaf touching a cell by a face, an edge or a corner.
//!
//! Queries search the sorted leaf array outward from the asking leaf; periodic
//! sides wrap, bounded sides answer `Boundary`. Hot loops should use the cached
//! lists built from these (`FaceList`, the multigrid levels), not call them per sweep.

use super::key::Key;
use super::tree::Tree;
use math::{face_axis, face_sign};

/// What lies across one face of a leaf.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Neighbour {
    /// A bounded side of the domain.
    Boundary,
    /// One leaf of the same level or one level coarser.
    Leaf(usize),
    /// Four leaves one level finer, in key order.
    Finer([usize; 4]),
}

impl Tree {
    /// A global finest-unit point just outside cell `k` in direction `dir` (each
    /// component -1, 0 or 1), wrapped through periodic sides.
    pub fn point_across(&self, k: Key, dir: [i64; 3]) -> Option<[i64; 3]> {
        let a = self.domain.global_anchor(k);
        let w = k.width() as i64;
        let g = [0, 1, 2].map(|d| match dir[d] {
            -1 => a[d] - 1,
            1 => a[d] + w,
            _ => a[d],
        });
        self.domain.wrap(g)
    }

    /// The leaf or leaves across face `f` of leaf `i`.
    pub fn face_neighbour(&self, i: usize, f: usize) -> Neighbour {
        let k = self.leaves[i];
        let mut dir = [0i64; 3];
        dir[face_axis(f)] = face_sign(f);
        let Some(p) = self.point_across(k, dir) else {
            return Neighbour::Boundary;
        };
        let j = self.leaf_at_from(p, i);
        if self.leaves[j].level() <= k.level() {
            return Neighbour::Leaf(j);
        }
        // finer: the children of the same-level neighbour that touch face f
        let n = self.domain.cell_at(p, k.level());
        let axis = face_axis(f);
        let side = if face_sign(f) > 0 { 0 } else { 1 };
        let mut out = [0usize; 4];
        let mut m = 0;
        for c in 0..8 {
            if (c >> axis) & 1 == side {
                out[m] = self.leaf_containing_from(n.child(c).position(), j);
                m += 1;
            }
        }
        out.sort_unstable();
        Neighbour::Finer(out)
    }

    /// Every leaf touching leaf `i` by a face, an edge or a corner (assumes 2:1
    /// balance for finer neighbours), appended to `out` without duplicates.
    pub fn touching_leaves(&self, i: usize, out: &mut Vec<usize>) {
        let k = self.leaves[i];
        let start = out.len();
        for dz in -1..=1i64 {
            for dy in -1..=1i64 {
                for dx in -1..=1i64 {
                    if dx == 0 && dy == 0 && dz == 0 {
                        continue;
                    }
                    let dir = [dx, dy, dz];
                    let Some(p) = self.point_across(k, dir) else {
                        continue;
                    };
                    let j = self.leaf_at_from(p, i);
                    if self.leaves[j].level() <= k.level() {
                        out.push(j);
                        continue;
                    }
                    let n = self.domain.cell_at(p, k.level());
                    for c in 0..8 {
                        let touches = (0..3).all(|d| {
                            let bit = (c >> d) & 1;
                            match dir[d] {
                                -1 => bit == 1,
                                1 => bit == 0,
                                _ => true,
                            }
                        });
                        if touches {
                            out.push(self.leaf_containing_from(n.child(c).position(), j));
                        }
                    }
                }
            }
        }
        out[start..].sort_unstable();
        let mut w = start;
        for r in start..out.len() {
            if out[r] != i && (w == start || out[r] != out[w - 1]) {
                out[w] = out[r];
                w += 1;
            }
        }
        out.truncate(w);
    }
}
