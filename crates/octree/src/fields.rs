//! Cell-centred fields on the leaves: structure of arrays in leaf (Morton) order,
//! moved across an adapt by conservative restriction and limited prolongation.
//!
//! Restriction: a merged parent takes the volume average of its eight children, so
//! ∫φ dV is unchanged. Prolongation: a descendant of an old leaf takes
//! φ + ∇φ·(x_child − x_old) with a minmod-limited slope per axis from the face
//! neighbours; the offsets integrate to zero over the old cell, so prolongation is
//! conservative too, and second order where φ is smooth (van Leer 1979).

use super::neighbours::Neighbour;
use super::refine::{Origin, Remap};
use super::tree::Tree;
use math::{face_axis, Real, CHILDREN, FACES};
use rayon::prelude::*;

/// Named cell-centred fields, one value per leaf each.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Fields {
    names: Vec<String>,
    data: Vec<Vec<Real>>,
}

impl Fields {
    pub fn new() -> Fields {
        Fields::default()
    }

    /// Add (or replace) a field.
    pub fn insert(&mut self, name: &str, values: Vec<Real>) {
        if let Some(i) = self.index(name) {
            self.data[i] = values;
        } else {
            self.names.push(name.to_string());
            self.data.push(values);
        }
    }

    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }
    pub fn get(&self, name: &str) -> Option<&[Real]> {
        self.index(name).map(|i| &self.data[i][..])
    }
    pub fn get_mut(&mut self, name: &str) -> Option<&mut Vec<Real>> {
        self.index(name).map(move |i| &mut self.data[i])
    }
    pub fn names(&self) -> &[String] {
        &self.names
    }
    pub fn iter(&self) -> impl Iterator<Item = (&str, &[Real])> {
        self.names
            .iter()
            .map(|s| s.as_str())
            .zip(self.data.iter().map(|v| &v[..]))
    }
    pub fn len(&self) -> usize {
        self.names.len()
    }
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The fields carried from `old` onto the adapted `new` tree.
    pub fn remap(&self, old: &Tree, new: &Tree, remap: &Remap) -> Fields {
        assert_eq!(remap.origins.len(), new.len());
        let data = self
            .data
            .iter()
            .map(|v| remap_one(v, old, new, remap))
            .collect();
        Fields {
            names: self.names.clone(),
            data,
        }
    }
}

/// Minmod-limited slope of `v` at leaf `i` along each axis.
pub fn limited_gradient(v: &[Real], tree: &Tree, i: usize) -> [Real; 3] {
    limited_gradient_by(|j| v[j], tree, i)
}

/// Minmod-limited slope at leaf `i`, reading values through `v(global index)`
/// (the face neighbours of `i` must be readable: owned or in the ghost layer).
pub fn limited_gradient_by<V: Fn(usize) -> Real>(v: V, tree: &Tree, i: usize) -> [Real; 3] {
    let nbrs: [Neighbour; FACES] = std::array::from_fn(|f| tree.face_neighbour(i, f));
    limited_gradient_with(v, tree, i, &nbrs)
}

/// `limited_gradient_by` from the face neighbours `nbrs` of leaf `i`, found once
/// for every field that needs them.
pub fn limited_gradient_with<V: Fn(usize) -> Real>(
    v: V,
    tree: &Tree,
    i: usize,
    nbrs: &[Neighbour; FACES],
) -> [Real; 3] {
    let h = tree.cell_size(i);
    let vi = v(i);
    let mut side = [[None::<Real>; 2]; 3];
    for (f, n) in nbrs.iter().enumerate() {
        let (value, hn) = match *n {
            Neighbour::Boundary => continue,
            Neighbour::Leaf(j) => (v(j), tree.cell_size(j)),
            Neighbour::Finer(js) => (js.iter().map(|&j| v(j)).sum::<Real>() / 4.0, 0.5 * h),
        };
        let dist = 0.5 * (h + hn);
        side[face_axis(f)][f % 2] = Some(if f % 2 == 1 {
            (value - vi) / dist
        } else {
            (vi - value) / dist
        });
    }
    side.map(|s| match s {
        [Some(a), Some(b)] => minmod(a, b),
        _ => 0.0,
    })
}

fn minmod(a: Real, b: Real) -> Real {
    if a * b <= 0.0 {
        0.0
    } else if a.abs() < b.abs() {
        a
    } else {
        b
    }
}

fn remap_one(v: &[Real], old: &Tree, new: &Tree, remap: &Remap) -> Vec<Real> {
    remap_range(|j| v[j], old, new, remap, 0, new.len())
}

/// The old leaves refined into the new leaves `lo..hi`, each once, with their
/// face neighbours on the old tree: a refined leaf's eight children and every
/// field moved share one neighbour search (it was most of an adapt's time).
pub struct Refined {
    /// per distinct refined old leaf: its index and face neighbours
    old: Vec<(usize, [Neighbour; FACES])>,
    /// per new leaf of `lo..hi`: its entry in `old` (unused unless refined)
    slot: Vec<u32>,
}

impl Refined {
    pub fn new(old: &Tree, remap: &Remap, lo: usize, hi: usize) -> Refined {
        let mut first: Vec<usize> = Vec::new();
        let mut slot = Vec::with_capacity(hi - lo);
        for o in &remap.origins[lo..hi] {
            if let Origin::Refined(i) = *o {
                if first.last() != Some(&(i as usize)) {
                    first.push(i as usize);
                }
            }
            slot.push(first.len().saturating_sub(1) as u32);
        }
        let old = first
            .par_iter()
            .map(|&i| (i, std::array::from_fn(|f| old.face_neighbour(i, f))))
            .collect();
        Refined { old, slot }
    }
}

/// Values on the new leaves `lo..hi` from the old tree's values read through
/// `v(old global index)`: what a rank computes for the new leaves it owns, from its
/// owned old leaves and their ghost layer (depth 1 suffices: a merged family's
/// siblings and a refined leaf's face neighbours all touch a leaf of the rank).
pub fn remap_range<V: Fn(usize) -> Real + Sync>(
    v: V,
    old: &Tree,
    new: &Tree,
    remap: &Remap,
    lo: usize,
    hi: usize,
) -> Vec<Real> {
    let refined = Refined::new(old, remap, lo, hi);
    remap_range_with(v, old, new, remap, lo, hi, &refined)
}

/// `remap_range` with the refined leaves' neighbours found beforehand
/// (`Refined::new` of the same range); each refined leaf's slope is computed
/// once, and its children take the bits `remap_range` gives them.
// the values, the two trees, the remap, the range and the neighbours of one move
#[allow(clippy::too_many_arguments)]
pub fn remap_range_with<V: Fn(usize) -> Real + Sync>(
    v: V,
    old: &Tree,
    new: &Tree,
    remap: &Remap,
    lo: usize,
    hi: usize,
    refined: &Refined,
) -> Vec<Real> {
    let slopes: Vec<[Real; 3]> = refined
        .old
        .par_iter()
        .map(|(i, nbrs)| limited_gradient_with(&v, old, *i, nbrs))
        .collect();
    remap.origins[lo..hi]
        .par_iter()
        .enumerate()
        .map(|(m, o)| match *o {
            Origin::Same(i) => v(i as usize),
            Origin::Coarsened(first) => {
                let s = first as usize;
                (s..s + CHILDREN).map(&v).sum::<Real>() / CHILDREN as Real
            }
            Origin::Refined(i) => {
                let i = i as usize;
                let g = slopes[refined.slot[m] as usize];
                let xo = old.centre(i);
                let xn = new.centre(lo + m);
                v(i) + (0..3).map(|d| g[d] * (xn[d] - xo[d])).sum::<Real>()
            }
        })
        .collect()
}
