//! Red–black Gauss–Seidel smoothing, residual, restriction and prolongation, and the
//! V-cycle that chains them over the hierarchy.
//!
//! Colours are the parity of (i+j+k) at a cell's own level. A cell whose stencil
//! reaches its own colour (only at level jumps and odd periodic wraps) is updated
//! from the values at the start of its half-sweep, after the in-place ones: every
//! update then reads the same values whatever the number of threads or ranks, so
//! the answer is bit-identical across partitions. The in-place cells of a colour are
//! updated in parallel through an atomic view of x (`as_atomic`, `Relaxed` loads and
//! stores): each task writes only its own cells and reads, besides them, only the
//! other colour, so it sees the same values as a serial sweep would, and no memory
//! is ever both shared and written through a plain reference. Restriction is the volume average
//! of the children; prolongation is linear, from the coarse correction and its
//! central gradient (the transfer orders sum to 3 > 2, as multigrid needs for a
//! second-order operator; Trottenberg, Oosterlee & Schüller 2001, §2.8).

use super::hierarchy::{Level, ISOTROPIC, SAME_CELL, SPARSE, SPREAD};
use math::{Real, FACES};
use parallel::Comm;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};

/// How a row kernel reads x_j: from a plain slice, or from the atomic view of a
/// half-sweep (`as_atomic`). Both give the same value, so the same kernel serves both.
trait Values {
    fn at(&self, j: usize) -> Real;
}

impl Values for [Real] {
    #[inline(always)]
    fn at(&self, j: usize) -> Real {
        self[j]
    }
}

impl Values for [AtomicU64] {
    #[inline(always)]
    fn at(&self, j: usize) -> Real {
        Real::from_bits(self[j].load(Relaxed))
    }
}

const _: () = assert!(
    std::mem::size_of::<Real>() == std::mem::size_of::<AtomicU64>()
        && std::mem::align_of::<Real>() == std::mem::align_of::<AtomicU64>()
);

/// x as atomics, for as long as the exclusive borrow of x lasts: threads may then
/// read and write distinct cells of it at once (what `AtomicU64::from_mut_slice`,
/// not yet stable, does for u64).
fn as_atomic(x: &mut [Real]) -> &[AtomicU64] {
    // SAFETY: Real (f64) and AtomicU64 have the same size and alignment (asserted at
    // compile time above), and every bit pattern is valid for both. The view borrows
    // x exclusively for its whole lifetime, so nothing reads or writes x except
    // through it; every access through it is atomic, so there is no data race.
    unsafe { &*(x as *mut [Real] as *const [AtomicU64]) }
}

/// A probe of a row: records the cells it reads, or reads 1 at one cell only.
struct Probe {
    one: usize,
    seen: std::cell::RefCell<Vec<usize>>,
}

impl Values for Probe {
    fn at(&self, j: usize) -> Real {
        self.seen.borrow_mut().push(j);
        if j == self.one {
            1.0
        } else {
            0.0
        }
    }
}

impl Level {
    /// The entries (local column, a_ij) of owned cell `i`'s row, λ included,
    /// on a coarse level (whose rows all keep their neighbours), read by
    /// probing the row kernel itself: the columns it reads, then each one's
    /// coefficient from a unit vector there.
    pub(super) fn row_entries(&self, i: usize) -> Vec<(usize, Real)> {
        debug_assert!(!self.pos.is_empty(), "row entries of a coarse level only");
        let r = self.pos[i] as usize;
        let k = self.rows.kind[r];
        let probe = |one: usize| Probe {
            one,
            seen: std::cell::RefCell::new(Vec::new()),
        };
        let cols = probe(usize::MAX);
        self.off_diag_row(k, r, &cols);
        let mut cols = cols.seen.into_inner();
        cols.sort_unstable();
        cols.dedup();
        let mut out = vec![(i, self.diag_of(k) + self.lambda)];
        for j in cols {
            let a = self.off_diag_row(k, r, &probe(j));
            if a != 0.0 {
                out.push((j, a));
            }
        }
        out
    }

    /// Σ_{j≠i} a_ij x_j of a row of kind `k` whose face neighbours (if it
    /// keeps them) are `rows.nbr[nr]`.
    #[inline]
    fn off_diag_row<X: Values + ?Sized>(&self, k: u32, nr: usize, x: &X) -> Real {
        if (ISOTROPIC..SPARSE).contains(&k) {
            let n = &self.rows.nbr[nr];
            let s = x.at(n[0] as usize)
                + x.at(n[1] as usize)
                + x.at(n[2] as usize)
                + x.at(n[3] as usize)
                + x.at(n[4] as usize)
                + x.at(n[5] as usize);
            self.coef1[(k - ISOTROPIC) as usize][0] * s
        } else if k < ISOTROPIC {
            let (c, n) = (&self.coef[k as usize].0, &self.rows.nbr[nr]);
            let mut s = 0.0;
            for f in 0..FACES {
                s += c[f] * x.at(n[f] as usize);
            }
            s
        } else {
            self.sparse.dot((k - SPARSE) as usize, |j| x.at(j))
        }
    }

    /// The relaxed value of the cell of row `r` of `rows`, in a class with
    /// `skip` rows without neighbours before it (`Packed`).
    #[inline]
    fn relaxed_at<X: Values + ?Sized>(&self, r: usize, skip: usize, x: &X, omega: Real) -> Real {
        let pk = &self.rows;
        let i = pk.cell[r] as usize;
        let k = pk.kind[r];
        self.relaxed_row(i, self.diag_of(k), k, r - skip, x, omega)
    }

    /// The relaxed value of cell i, whose row has diagonal `diag` (without λ),
    /// kind `k` and neighbours `rows.nbr[nr]`.
    #[inline]
    fn relaxed_row<X: Values + ?Sized>(
        &self,
        i: usize,
        diag: Real,
        k: u32,
        nr: usize,
        x: &X,
        omega: Real,
    ) -> Real {
        let d = diag + self.lambda;
        let xi = x.at(i);
        if diag == 0.0 && self.lambda == 0.0 {
            xi
        } else {
            xi + omega * ((self.b[i] - self.off_diag_row(k, nr, x)) / d - xi)
        }
    }

    /// One red–black Gauss–Seidel sweep on x.
    pub(super) fn smooth(&mut self, comm: &Comm, omega: Real) {
        for c in 0..2 {
            self.exchange.run(comm, &mut self.x, 1);
            // the rows that read their own colour, from the values at the start of
            // the half-sweep (each a function of those alone: any split gives the bits)
            let late: Vec<Real> = self.deferred[c]
                .clone()
                .into_par_iter()
                .with_min_len(1024)
                .map(|r| self.relaxed_at(r, self.rows.skip[2 + c], &self.x[..], omega))
                .collect();
            // the rows updated in place: each writes its own cell and reads only itself
            // and the other colour, so every read sees the start-of-half-sweep value;
            // the join at the end of for_each orders the stores before what follows
            let mut x = std::mem::take(&mut self.x);
            {
                let xa = as_atomic(&mut x);
                let me = &*self;
                let (rows, skip) = (me.safe[c].clone(), me.rows.skip[c]);
                const CHUNK: usize = 4096;
                (0..rows.len().div_ceil(CHUNK))
                    .into_par_iter()
                    .for_each(|ch| {
                        let a = rows.start + ch * CHUNK;
                        for r in a..(a + CHUNK).min(rows.end) {
                            let v = me.relaxed_at(r, skip, xa, omega);
                            xa[me.rows.cell[r] as usize].store(v.to_bits(), Relaxed);
                        }
                    });
            }
            for (r, v) in self.deferred[c].clone().zip(late) {
                x[self.rows.cell[r] as usize] = v;
            }
            self.x = x;
        }
    }

    /// r = b − A x on owned cells. Cells are taken in chunks of consecutive
    /// cells, and in each chunk the rows of each part of each class (cell
    /// order within a part): the chunk's x, b and r stay in cache while its
    /// rows stream, instead of every array being read once per colour. Each
    /// cell's value is its own row's, so any order gives the bits.
    pub(super) fn residual(&mut self, comm: &Comm) {
        self.exchange.run(comm, &mut self.x, 1);
        let n = self.n_own();
        let mut r = std::mem::take(&mut self.r);
        {
            let ra = as_atomic(&mut r);
            let me = &*self;
            let (pk, x, b, lambda) = (&me.rows, &me.x[..], &me.b, me.lambda);
            const CHUNK: usize = 4096;
            (0..n.div_ceil(CHUNK)).into_par_iter().for_each(|ch| {
                let (c0, c1) = (ch * CHUNK, ((ch + 1) * CHUNK).min(n));
                for g in 0..8 {
                    let (a, e) = (pk.group[g] as usize, pk.group[g + 1] as usize);
                    let cells = &pk.cell[a..e];
                    let lo = a + cells.partition_point(|&c| (c as usize) < c0);
                    let hi = a + cells.partition_point(|&c| (c as usize) < c1);
                    for row in lo..hi {
                        let (i, k) = (pk.cell[row] as usize, pk.kind[row]);
                        let d = me.diag_of(k);
                        let nr = row - pk.skip[g / 2];
                        let v = b[i] - (d + lambda) * x[i] - me.off_diag_row(k, nr, x);
                        ra[i].store(v.to_bits(), Relaxed);
                    }
                }
            });
        }
        self.r = r;
    }

    /// Edge length of local cell `l`.
    #[inline]
    pub(super) fn h(&self, l: usize) -> Real {
        self.size_of_level[self.level[l] as usize]
    }

    /// Volume of local cell `l`.
    #[inline]
    pub(super) fn volume(&self, l: usize) -> Real {
        self.h(l).powi(3)
    }

    /// Central gradient of x at owned cell i from its face representatives.
    fn gradient(&self, i: usize) -> [Real; 3] {
        debug_assert!(!self.pos.is_empty(), "no gradient on the finest level");
        // the coarse levels keep every row's neighbours: no rows to skip
        let n = &self.rows.nbr[self.pos[i] as usize];
        let h = self.h(i);
        std::array::from_fn(|a| {
            let (lo, hi) = (n[2 * a] as usize, n[2 * a + 1] as usize);
            let dl = if lo == i { 0.0 } else { 0.5 * (h + self.h(lo)) };
            let dh = if hi == i { 0.0 } else { 0.5 * (h + self.h(hi)) };
            if dl + dh == 0.0 {
                0.0
            } else {
                (self.x[hi] - self.x[lo]) / (dl + dh)
            }
        })
    }
}

/// Restrict the fine residual into the coarse right-hand side (volume average).
pub(super) fn restrict(comm: &Comm, fine: &mut Level, coarse: &mut Level) {
    fine.exchange.run(comm, &mut fine.r, 1);
    let n = coarse.n_own();
    let (first, count, src, r) = (
        &coarse.restrict_first,
        &coarse.restrict_n,
        &coarse.restrict_src,
        &fine.r,
    );
    coarse.b[..n].par_iter_mut().enumerate().for_each(|(c, b)| {
        let (f, k) = (first[c], count[c] as usize);
        let sum: Real = if f & SPREAD == 0 {
            r[f as usize..f as usize + k].iter().sum()
        } else {
            let a = (f & !SPREAD) as usize;
            src[a..a + k].iter().map(|&s| r[s as usize]).sum()
        };
        *b = sum / k as Real;
    });
    coarse.x.iter_mut().for_each(|v| *v = 0.0);
}

/// Add the prolonged coarse correction to the fine solution.
pub(super) fn prolong(comm: &Comm, coarse: &mut Level, fine: &mut Level) {
    coarse.exchange.run(comm, &mut coarse.x, 1);
    let n = coarse.n_own();
    let mut eg = vec![0.0; 4 * coarse.level.len()];
    eg[..4 * n]
        .par_chunks_mut(4)
        .enumerate()
        .for_each(|(c, out)| {
            let g = coarse.gradient(c);
            out[0] = coarse.x[c];
            out[1..4].copy_from_slice(&g);
        });
    for (l, v) in coarse.x.iter().enumerate().skip(n) {
        eg[4 * l] = *v;
    }
    coarse.exchange.run(comm, &mut eg, 4);
    let nf = fine.n_own();
    let (parent, octant, coarse) = (&fine.parent, &fine.octant, &*coarse);
    fine.x[..nf].par_iter_mut().enumerate().for_each(|(i, x)| {
        let p = parent[i] as usize;
        let o = octant[i];
        let e = &eg[4 * p..4 * p + 4];
        if o == SAME_CELL {
            *x += e[0];
        } else {
            let q = 0.25 * coarse.h(p);
            let s = |d: u8| if (o >> d) & 1 == 1 { q } else { -q };
            *x += e[0] + e[1] * s(0) + e[2] * s(1) + e[3] * s(2);
        }
    });
}
