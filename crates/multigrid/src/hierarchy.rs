//! The multigrid hierarchy: the tree truncated at each level from the finest down
//! to the roots, each rediscretised with the same conservative stencil, partitioned
//! by the same curve cuts, with ghosts and transfer maps.
//!
//! Level ℓ holds every leaf coarser than ℓ as it is and every deeper leaf merged
//! into its ancestor at ℓ (a truncated tree is 2:1 balanced when the tree is).
//! Cells are stored flat in Morton order; regular cells (six same-level or boundary
//! faces) keep six neighbour indices and coefficients, cells at level jumps a
//! compressed sparse row.

use super::sparse::Sparse;
use super::stencil::{row, Row, Side};
use math::{Real, Vec3, FACES};
use octree::{Key, Tree, MAX_LEVEL};
use parallel::{Comm, Exchange, Layout, Partition};
use std::collections::HashMap;
use std::ops::Range;

/// `row_kind` at or above this: a sparse row (index `row_kind − SPARSE`).
pub(super) const SPARSE: u32 = 1 << 31;
/// `row_kind` in `ISOTROPIC..SPARSE`: a regular row whose six coefficients are one
/// number (constant β away from walls: most cells), kept in `coef1`; below it,
/// a regular row with six coefficients in `coef`. Rows with the same
/// coefficients (bit for bit) share one entry of `coef1`, `coef` or `irr_coef`:
/// with constant β they depend only on a cell's level and its level-jump
/// pattern, so a level holds a few dozen distinct ones whatever its size, and
/// the smoother streams the neighbour indices alone.
pub(super) const ISOTROPIC: u32 = 1 << 30;
pub(super) const SAME_CELL: u8 = u8::MAX;
/// `Level::restrict_first` with this bit: the sources are listed.
pub(super) const SPREAD: u32 = 1 << 31;

/// A level's rows by kind: the cost of a sweep is about one gather per entry.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct Rows {
    /// six same-level neighbours, one coefficient
    pub isotropic: usize,
    /// six same-level neighbours or sides, six coefficients
    pub regular: usize,
    /// rows at level jumps (and second-order walls): sparse, with their entries
    pub sparse: usize,
    pub sparse_entries: usize,
    /// rows that read their own colour, updated from the half-sweep's start
    pub deferred: usize,
    /// distinct coefficient sets kept for all of them
    pub distinct_coefficients: usize,
}

/// One level of the hierarchy, in local indices (owned cells first, then ghosts).
pub struct Level {
    pub(super) layout: Layout,
    pub(super) exchange: Exchange,
    pub(super) n_global: usize,
    /// level of each local cell; its size is `size_of_level[level]`
    pub(super) level: Vec<u8>,
    pub(super) size_of_level: [Real; MAX_LEVEL as usize + 1],
    /// every owned cell's row, once, in sweep order: the in-place cells of
    /// colour 0 (`safe[0]`), of colour 1, then the deferred ones of each colour
    pub(super) rows: Packed,
    /// per owned cell: its row in `rows` (the coarse levels; empty on the finest)
    pub(super) pos: Vec<u32>,
    pub(super) coef: Vec<([Real; FACES], Real)>,
    /// isotropic rows' (coefficient, diagonal), regular rows' (six
    /// coefficients, diagonal): the diagonal without λ, shared as the
    /// coefficients are
    pub(super) coef1: Vec<[Real; 2]>,
    pub(super) lambda: Real,
    /// the sparse rows (`row_kind − SPARSE` indexes them)
    pub(super) sparse: Sparse,
    /// per colour: the rows of the cells updated in place
    pub(super) safe: [Range<usize>; 2],
    /// per colour: the rows of the cells that touch their own colour
    pub(super) deferred: [Range<usize>; 2],
    /// restriction from the finer level: per owned cell, its sources there,
    /// `restrict_n` of them from local cell `restrict_first` on (children are
    /// consecutive in Morton order), or, with `SPREAD` set, listed in
    /// `restrict_src` from the index in the other bits (children not all
    /// consecutive locally: some in the ghost layer)
    pub(super) restrict_first: Vec<u32>,
    pub(super) restrict_n: Vec<u8>,
    pub(super) restrict_src: Vec<u32>,
    /// prolongation from the coarser level: per owned cell, the coarse cell and the
    /// child octant (bit d set = upper half on axis d), or SAME_CELL
    pub(super) parent: Vec<u32>,
    pub(super) octant: Vec<u8>,
    /// Dirichlet lifting on the finest level: (owned cell, face centre, coefficient)
    pub(super) dirichlet: Vec<(u32, Vec3, Real)>,
    pub(super) x: Vec<Real>,
    pub(super) b: Vec<Real>,
    pub(super) r: Vec<Real>,
}

/// Rows (cell, face neighbours, row kind) side by side in sweep
/// order: a half-sweep streams its colour's rows instead of reading every
/// other row of arrays in cell order, which brought each cache line in twice,
/// once per colour (the smoother's gather was 40 % of a sphere run); cell-order
/// readers go through `Level::pos`, whose rows then come from two nearly
/// sequential streams. `kind` is the index of a regular row's coefficients in
/// `coef`, ISOTROPIC + one in `coef1`, or SPARSE + the sparse row's index,
/// each of which keeps the row's diagonal beside its coefficients
/// (`Level::diag_of`). The diagonal is without λ: the operator is diag + λ,
/// so that a new λ (`Multigrid::set_lambda`) leaves no rounding behind and a
/// rebuilt hierarchy has the same bits as one that has been through many λ.
///
/// The finest level's sparse rows keep no face neighbours: only the
/// regular rows' products and the coarse levels' gradients (prolongation)
/// read them. Each class then lists its other rows first and its sparse rows
/// last (the order within a class does not change a sweep: its rows read
/// only values from before it), so that row r's neighbours are
/// `nbr[r − skip[class]]`, skip counting the sparse rows of the classes
/// before (the sweeps know each row's class).
#[derive(Clone, Debug, Default)]
pub struct Packed {
    pub(super) cell: Vec<u32>,
    pub(super) nbr: Vec<[u32; FACES]>,
    pub(super) kind: Vec<u32>,
    /// the rows without neighbours before each class
    pub(super) skip: [usize; 4],
    /// the rows of each class's two parts (with and without neighbours),
    /// each part in cell order: rows `group[g]..group[g + 1]`
    pub(super) group: [u32; 9],
}

impl Packed {
    fn bytes(&self) -> usize {
        (self.cell.len() + self.kind.len()) * 4 + self.nbr.len() * 4 * FACES
    }
}

impl Level {
    pub fn n_own(&self) -> usize {
        self.layout.n_own
    }

    /// The diagonal (without λ) of the row of kind `k`.
    #[inline]
    pub(super) fn diag_of(&self, k: u32) -> Real {
        if (ISOTROPIC..SPARSE).contains(&k) {
            self.coef1[(k - ISOTROPIC) as usize][1]
        } else if k < ISOTROPIC {
            self.coef[k as usize].1
        } else {
            self.sparse.diag((k - SPARSE) as usize)
        }
    }

    /// The rows of this level by kind.
    pub fn row_counts(&self) -> Rows {
        let mut out = Rows {
            deferred: self.deferred[0].len() + self.deferred[1].len(),
            sparse: self.sparse.rows(),
            sparse_entries: self.sparse.entries(),
            distinct_coefficients: self.coef1.len() + self.coef.len() + self.sparse.distinct(),
            ..Default::default()
        };
        for &k in &self.rows.kind {
            if (ISOTROPIC..SPARSE).contains(&k) {
                out.isotropic += 1;
            } else if k < ISOTROPIC {
                out.regular += 1;
            }
        }
        out
    }

    /// Bytes held by this level's solver arrays.
    pub fn bytes(&self) -> usize {
        use std::mem::size_of;
        let n = self.level.len();
        n * (size_of::<Real>() * 3 + 1)
            + self.rows.bytes()
            + self.pos.len() * 4
            + self.coef.len() * size_of::<([Real; FACES], Real)>()
            + self.coef1.len() * size_of::<[Real; 2]>()
            + self.sparse.bytes()
            + self.restrict_first.len() * 4
            + self.restrict_n.len()
            + self.restrict_src.len() * 4
            + self.parent.len() * 5
            + self.layout.ghosts.len() * 8
    }
}

/// The cells of the tree truncated at `level` (sorted).
fn truncate(cells: &[Key], level: u8) -> Vec<Key> {
    let mut out: Vec<Key> = Vec::with_capacity(cells.len() / 2 + 1);
    for &k in cells {
        let t = if k.level() > level {
            k.ancestor(level)
        } else {
            k
        };
        if out.last() != Some(&t) {
            out.push(t);
        }
    }
    out
}

fn colour(tree: &Tree, k: Key) -> usize {
    let g = tree.domain().global_anchor(k);
    let w = k.width() as i64;
    ((g[0] / w + g[1] / w + g[2] / w) & 1) as usize
}

/// Builds every level from the finest (index 0) to the roots.
pub(super) fn build(
    comm: &Comm,
    tree: &Tree,
    part: &Partition,
    beta: &(dyn Fn(Vec3) -> Real + Sync),
    lambda: Real,
    sides: &[Side; FACES],
) -> Vec<Level> {
    let mut all = build_for_sides(comm, tree, part, beta, lambda, &[*sides]);
    all.pop().expect("one hierarchy per side set")
}

/// `build` for several side sets on the same tree (the pressure and the velocity
/// components of one flow): the level trees, the transfer maps, the colours and
/// the rows of cells away from the domain's sides — the neighbour searches that
/// dominate the build — are computed once and shared; only the rows of cells on
/// a side whose condition differs are recomputed. Each hierarchy has the bits
/// `build` gives it alone.
pub(super) fn build_for_sides(
    comm: &Comm,
    tree: &Tree,
    part: &Partition,
    beta: &(dyn Fn(Vec3) -> Real + Sync),
    lambda: Real,
    sides: &[[Side; FACES]],
) -> Vec<Vec<Level>> {
    let rank = comm.rank();
    // the level trees, finest first
    let mut trees = vec![tree.clone()];
    let mut l = tree.max_level();
    while l > 0 {
        l -= 1;
        let cells = truncate(trees.last().unwrap().leaves(), l);
        trees.push(Tree::from_leaves(tree.domain().clone(), cells));
    }
    let nl = trees.len();
    // transfer maps in global indices: for coarse level c = f + 1, sources of each cell on f
    let maps: Vec<Vec<(usize, usize)>> = (0..nl - 1)
        .map(|f| {
            let (fine, coarse) = (&trees[f], &trees[f + 1]);
            let mut v = Vec::with_capacity(coarse.len());
            let mut j = 0;
            for k in coarse.leaves() {
                if fine.key(j) == *k {
                    v.push((j, 1));
                    j += 1;
                } else {
                    v.push((j, 8));
                    j += 8;
                }
            }
            v
        })
        .collect();
    let mut out: Vec<Vec<Level>> = sides.iter().map(|_| Vec::with_capacity(nl)).collect();
    for (li, t) in trees.iter().enumerate() {
        let (lo, hi) = part.range(t.leaves(), rank);
        use rayon::prelude::*;
        let colours: Vec<u8> = (0..t.len())
            .into_par_iter()
            .map(|g| colour(t, t.key(g)) as u8)
            .collect();
        let first: Vec<Row> = (lo..hi)
            .into_par_iter()
            .map(|i| row(t, i, beta, 0.0, &sides[0]))
            .collect();
        for (si, sd) in sides.iter().enumerate() {
            // a row differs from the first side set's only through a domain side
            // (its face representative is the cell itself) whose condition differs
            let patched: Vec<Row>;
            let rows: &[Row] = if si == 0 {
                &first
            } else {
                patched = first
                    .par_iter()
                    .enumerate()
                    .map(|(m, r)| {
                        let i = lo + m;
                        let differs = (0..FACES).any(|f| r.reps[f] == i && sd[f] != sides[0][f]);
                        if differs {
                            row(t, i, beta, 0.0, sd)
                        } else {
                            r.clone()
                        }
                    })
                    .collect();
                &patched
            };
            let lev = level_from_rows(
                comm,
                part,
                &trees,
                &maps,
                li,
                (lo, hi),
                rows,
                &colours,
                lambda,
            );
            out[si].push(lev);
        }
    }
    for levels in out.iter_mut() {
        link_levels(levels, &trees, &maps);
    }
    out
}

/// Level `li` of the hierarchy from its owned rows (global indices `lo..hi`):
/// the ghost layer it reads, its rows packed (isotropic, regular, sparse), the
/// colour classes of the smoother and the restriction offsets.
// the pieces of one level as the builder makes them, each its own pass
#[allow(clippy::too_many_arguments)]
fn level_from_rows(
    comm: &Comm,
    part: &Partition,
    trees: &[Tree],
    maps: &[Vec<(usize, usize)>],
    li: usize,
    (lo, hi): (usize, usize),
    rows: &[Row],
    colours: &[u8],
    lambda: Real,
) -> Level {
    let rank = comm.rank();
    let nl = trees.len();
    let t = &trees[li];
    // what this rank reads: stencil columns, children of owned coarse cells on
    // this level (restriction), parents of owned cells on the coarser level
    let mut needs: Vec<usize> = rows
        .iter()
        .flat_map(|r| r.entries.iter().map(|e| e.0).chain(r.reps))
        .collect();
    if li + 1 < nl {
        let (clo, chi) = part.range(trees[li + 1].leaves(), rank);
        for &(s, n) in &maps[li][clo..chi] {
            needs.extend(s..s + n);
        }
    }
    if li > 0 {
        // parents of owned fine cells on this (coarser) level
        let (flo, fhi) = part.range(trees[li - 1].leaves(), rank);
        let map = &maps[li - 1];
        let first = map.partition_point(|&(s, n)| s + n <= flo);
        let mut c = first;
        while c < map.len() && map[c].0 < fhi {
            needs.push(c);
            c += 1;
        }
    }
    let (layout, exchange) = Exchange::build(comm, part, t.leaves(), needs);
    let nloc = layout.n_local();
    let loc = |g: usize| layout.local(g).expect("stencil column in ghost layer") as u32;
    let mut lev = Level {
        n_global: t.len(),
        level: (0..nloc).map(|l| t.level(layout.global(l))).collect(),
        size_of_level: std::array::from_fn(|l| t.domain().cell_size(l as u8)),
        rows: Packed::default(),
        // the cell-to-row map only where the gradient needs it (`nbr`)
        pos: if li > 0 { vec![0; hi - lo] } else { Vec::new() },
        coef: Vec::new(),
        coef1: Vec::new(),
        lambda,
        sparse: Sparse::default(),
        safe: [0..0, 0..0],
        deferred: [0..0, 0..0],
        restrict_first: Vec::new(),
        restrict_n: Vec::new(),
        restrict_src: Vec::new(),
        parent: Vec::new(),
        octant: Vec::new(),
        dirichlet: Vec::new(),
        x: vec![0.0; nloc],
        b: vec![0.0; nloc],
        r: vec![0.0; nloc],
        layout: Layout::default(),
        exchange: Exchange::default(),
    };
    // the distinct coefficient sets, by their bits
    let mut iso_of: HashMap<[u64; 2], u32> = HashMap::new();
    let mut reg_of: HashMap<([u64; FACES], u64), u32> = HashMap::new();
    // each row's kind, and its class: 0, 1 in place by colour, 2, 3 deferred
    let mut kinds: Vec<u32> = Vec::with_capacity(hi - lo);
    let mut class: Vec<u8> = Vec::with_capacity(hi - lo);
    for (m, rw) in rows.iter().enumerate() {
        let g = lo + m;
        let iso = rw.regular
            && rw
                .entries
                .iter()
                .all(|e| e.1 == rw.entries[0].1 && e.0 != g);
        if iso {
            let c = [rw.entries[0].1, rw.diag];
            let at = *iso_of.entry(c.map(Real::to_bits)).or_insert_with(|| {
                lev.coef1.push(c);
                (lev.coef1.len() - 1) as u32
            });
            kinds.push(ISOTROPIC + at);
        } else if rw.regular {
            let c: [Real; FACES] = std::array::from_fn(|f| rw.entries[f].1);
            let key = (c.map(Real::to_bits), rw.diag.to_bits());
            let at = *reg_of.entry(key).or_insert_with(|| {
                lev.coef.push((c, rw.diag));
                (lev.coef.len() - 1) as u32
            });
            kinds.push(at);
        } else {
            kinds.push(SPARSE + lev.sparse.rows() as u32);
            let col: Vec<u32> = rw.entries.iter().map(|e| loc(e.0)).collect();
            let coef: Vec<Real> = rw.entries.iter().map(|e| e.1).collect();
            lev.sparse.push(&col, &coef, rw.diag);
        }
        if li == 0 {
            for &(x, c) in &rw.dirichlet {
                lev.dirichlet.push((m as u32, x, c));
            }
        }
        let me = colours[g];
        let same = rw
            .entries
            .iter()
            .any(|&(k, w)| k != g && w != 0.0 && colours[k] == me);
        class.push(me + if same { 2 } else { 0 });
    }
    // the rows in sweep order, class by class, each class in cell order; on
    // the finest level each class's sparse rows last, without neighbours
    let bare = |m: usize| li == 0 && kinds[m] >= SPARSE;
    let group = |m: usize| 2 * class[m] as usize + bare(m) as usize;
    let mut start = [0usize; 9];
    for m in 0..class.len() {
        start[group(m) + 1] += 1;
    }
    for g in 0..8 {
        start[g + 1] += start[g];
    }
    lev.safe = [start[0]..start[2], start[2]..start[4]];
    lev.deferred = [start[4]..start[6], start[6]..start[8]];
    lev.rows.group = start.map(|s| s as u32);
    for c in 1..4 {
        lev.rows.skip[c] = lev.rows.skip[c - 1] + (start[2 * c] - start[2 * c - 1]);
    }
    let mut next = start;
    let mut order = vec![0u32; hi - lo];
    for m in 0..class.len() {
        let r = next[group(m)];
        next[group(m)] += 1;
        order[r] = m as u32;
        if li > 0 {
            lev.pos[m] = r as u32;
        }
    }
    for &m in &order {
        let m = m as usize;
        lev.rows.cell.push(m as u32);
        if !bare(m) {
            lev.rows.nbr.push(rows[m].reps.map(&loc));
        }
        lev.rows.kind.push(kinds[m]);
    }
    if li > 0 {
        // the sources themselves are filled by `link_levels`
        lev.restrict_n = maps[li - 1][lo..hi].iter().map(|&(_, n)| n as u8).collect();
    }
    lev.layout = layout;
    lev.exchange = exchange;
    lev.sparse.finish();
    lev
}

/// Restriction sources and prolongation parents: they need both levels' layouts.
fn link_levels(levels: &mut [Level], trees: &[Tree], maps: &[Vec<(usize, usize)>]) {
    let nl = levels.len();
    for li in 1..nl {
        let (lo_c, hi_c) = (
            levels[li].layout.lo,
            levels[li].layout.lo + levels[li].layout.n_own,
        );
        let (mut first, mut src) = (Vec::with_capacity(hi_c - lo_c), Vec::new());
        for &(s, n) in &maps[li - 1][lo_c..hi_c] {
            let local = |g: usize| {
                levels[li - 1]
                    .layout
                    .local(g)
                    .expect("child in ghost layer") as u32
            };
            let l0 = local(s);
            if (s..s + n).all(|g| local(g) == l0 + (g - s) as u32) {
                first.push(l0);
            } else {
                first.push(SPREAD | src.len() as u32);
                src.extend((s..s + n).map(local));
            }
        }
        levels[li].restrict_first = first;
        levels[li].restrict_src = src;
        let fine = &trees[li - 1];
        let (flo, fhi) = (
            levels[li - 1].layout.lo,
            levels[li - 1].layout.lo + levels[li - 1].layout.n_own,
        );
        let map = &maps[li - 1];
        let mut parent = Vec::with_capacity(fhi - flo);
        let mut octant = Vec::with_capacity(fhi - flo);
        let mut c = map.partition_point(|&(s, n)| s + n <= flo);
        for g in flo..fhi {
            while map[c].0 + map[c].1 <= g {
                c += 1;
            }
            parent.push(levels[li].layout.local(c).expect("parent in ghost layer") as u32);
            if map[c].1 == 1 {
                octant.push(SAME_CELL);
            } else {
                let o = fine.key(g).child_offset();
                octant.push((o[0] | (o[1] << 1) | (o[2] << 2)) as u8);
            }
        }
        levels[li - 1].parent = parent;
        levels[li - 1].octant = octant;
    }
}
