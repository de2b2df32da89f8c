//! Moving a projection's values between the ranks: a grain's share of a leaf
//! goes to the leaf's owner (added there), and a grain reads the values of the
//! leaves its kernel covers from their owners. Both are one personalised
//! exchange (two for a read: the requests, the answers); on one rank they are
//! plain loops. Indices are global leaf indices of the tree every rank holds.

use math::Real;
use octree::Tree;
use parallel::{Comm, Partition};

/// Sums `stride` values per contribution (global leaf, grain's global id,
/// values) into the owned leaves [lo, lo + n_own) of this rank. Each leaf adds
/// its contributions sorted by grain id (then by the values' bits, should two
/// share an id), so the sum has the same bits whatever rank sent what.
#[allow(clippy::too_many_arguments)]
pub fn add_to_owners(
    comm: &Comm,
    part: &Partition,
    tree: &Tree,
    (lo, n_own): (usize, usize),
    stride: usize,
    cells: &[usize],
    gids: &[u64],
    values: &[Real],
) -> Vec<Real> {
    let n = comm.size();
    let mut idx: Vec<Vec<u64>> = vec![Vec::new(); n];
    let mut val: Vec<Vec<Real>> = vec![Vec::new(); n];
    for (k, &g) in cells.iter().enumerate() {
        let r = if n == 1 { 0 } else { part.owner(tree.key(g)) };
        idx[r].push(g as u64);
        idx[r].push(gids[k]);
        val[r].extend_from_slice(&values[k * stride..(k + 1) * stride]);
    }
    let (idx, val) = if n == 1 {
        (idx, val)
    } else {
        (comm.alltoallv(&idx), comm.alltoallv(&val))
    };
    // the rows by owned leaf (a counting sort), then each leaf's few rows by
    // (grain id, first value's bits): the order of one sort by (leaf, id, bits)
    let mut start = vec![0usize; n_own + 1];
    for ir in &idx {
        for k in 0..ir.len() / 2 {
            start[ir[2 * k] as usize - lo + 1] += 1;
        }
    }
    for l in 0..n_own {
        start[l + 1] += start[l];
    }
    let mut fill = start.clone();
    // (grain id, first value's bits, buffer, row)
    let mut rows = vec![(0u64, 0u64, 0usize, 0usize); start[n_own]];
    for (r, (ir, vr)) in idx.iter().zip(&val).enumerate() {
        for k in 0..ir.len() / 2 {
            let first = vr.get(k * stride).map_or(0, |v| v.to_bits());
            let l = ir[2 * k] as usize - lo;
            rows[fill[l]] = (ir[2 * k + 1], first, r, k);
            fill[l] += 1;
        }
    }
    let mut own = vec![0.0; n_own * stride];
    for l in 0..n_own {
        let leaf = &mut rows[start[l]..start[l + 1]];
        leaf.sort_unstable_by_key(|e| (e.0, e.1));
        for &(_, _, r, k) in leaf.iter() {
            let v = &val[r][k * stride..(k + 1) * stride];
            for (o, x) in own[l * stride..(l + 1) * stride].iter_mut().zip(v) {
                *o += x;
            }
        }
    }
    own
}

/// The `stride` values of each leaf of `needs` (global indices) from `owned`,
/// this rank's values on [lo, lo + n_own), fetched from the owners where needed.
pub fn read_from_owners(
    comm: &Comm,
    part: &Partition,
    tree: &Tree,
    (lo, n_own): (usize, usize),
    stride: usize,
    owned: &[Real],
    needs: &[usize],
) -> Vec<Real> {
    let mine = |g: usize| g >= lo && g < lo + n_own;
    let mut out = vec![0.0; needs.len() * stride];
    if comm.size() == 1 {
        for (k, &g) in needs.iter().enumerate() {
            out[k * stride..(k + 1) * stride]
                .copy_from_slice(&owned[(g - lo) * stride..(g - lo + 1) * stride]);
        }
        return out;
    }
    let n = comm.size();
    let mut ask: Vec<Vec<u64>> = vec![Vec::new(); n];
    let mut slot: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (k, &g) in needs.iter().enumerate() {
        if mine(g) {
            out[k * stride..(k + 1) * stride]
                .copy_from_slice(&owned[(g - lo) * stride..(g - lo + 1) * stride]);
        } else {
            let r = part.owner(tree.key(g));
            ask[r].push(g as u64);
            slot[r].push(k);
        }
    }
    let asked = comm.alltoallv(&ask);
    let answers: Vec<Vec<Real>> = asked
        .iter()
        .map(|v| {
            v.iter()
                .flat_map(|&g| {
                    owned[(g as usize - lo) * stride..(g as usize - lo + 1) * stride]
                        .iter()
                        .copied()
                })
                .collect()
        })
        .collect();
    let got = comm.alltoallv(&answers);
    for (r, vals) in got.iter().enumerate() {
        for (m, &k) in slot[r].iter().enumerate() {
            out[k * stride..(k + 1) * stride].copy_from_slice(&vals[m * stride..(m + 1) * stride]);
        }
    }
    out
}
