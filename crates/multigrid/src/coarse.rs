//! The root level solved exactly. Red–black sweeps on the roots converge as
//! the square of the roots' count along the longest axis, so the sweeps the
//! V-cycle gives the root level (16 + 4n for n roots) grow with n: a bed of
//! 5 × 5 × 18 roots spends 1,816 sweeps there, 15 ms of every V-cycle on one
//! thread, as much as the smoothing of 230,000 fine cells. A dense LU
//! factorisation (nalgebra, partial pivoting) of the root operator, built once
//! per λ, answers in one pair of triangular solves instead.
//!
//! Every rank assembles the whole matrix from every rank's rows (global root
//! indices, entries summed in a fixed order) and factorises it alone: the same
//! factors and the same solution bits on any number of ranks. A singular
//! operator (no Dirichlet side, λ = 0: constants in its null space on both
//! sides, its fluxes telescoping) is solved as A + s 𝟙𝟙ᵀ/n with s its largest
//! diagonal: for a right-hand side of zero sum the solution then has zero sum
//! and solves A x = b.

use super::hierarchy::Level;
use math::Real;
use nalgebra::{DMatrix, DVector, LU};
use parallel::Comm;

/// The root levels solved directly: from this many cells (fewer take the sweeps,
/// whose cost is then below a fine sweep's on any mesh that needs a multigrid)
pub const DIRECT_MIN: usize = 64;
/// ... up to this many (the factorisation, 2n³/3 flops, stays under ~0.1 s)
pub const DIRECT_MAX: usize = 1024;

/// The factorised root operator for one λ.
pub struct Direct {
    lambda: Real,
    lu: LU<Real, nalgebra::Dyn, nalgebra::Dyn>,
}

impl Direct {
    /// Factorises the root level `lev` (collective); `singular` as the solver's.
    pub fn build(comm: &Comm, lev: &Level, singular: bool) -> Direct {
        let n = lev.n_global;
        let lo = lev.layout.lo;
        let mut trip: Vec<f64> = Vec::new();
        for i in 0..lev.n_own() {
            for (j, a) in lev.row_entries(i) {
                trip.extend_from_slice(&[(lo + i) as f64, lev.layout.global(j) as f64, a]);
            }
        }
        let all = comm.allgatherv(&trip);
        let mut m = DMatrix::<Real>::zeros(n, n);
        for t in all.chunks_exact(3) {
            m[(t[0] as usize, t[1] as usize)] += t[2];
        }
        if singular {
            let s = (0..n).fold(0.0, |x: Real, i| x.max(m[(i, i)].abs())) / n as Real;
            m.iter_mut().for_each(|v| *v += s);
        }
        Direct {
            lambda: lev.lambda,
            lu: m.lu(),
        }
    }

    /// The λ it was factorised for.
    pub fn lambda(&self) -> Real {
        self.lambda
    }

    /// x = A⁻¹ b on the owned roots of `lev` (collective: b gathered from all);
    /// false, x untouched, if the factors are singular (the caller sweeps).
    pub fn solve(&self, comm: &Comm, lev: &mut Level) -> bool {
        let (lo, n_own) = (lev.layout.lo, lev.n_own());
        let ranges = comm.allgatherv(&[lo as u64, n_own as u64]);
        let parts = comm.allgatherv(&lev.b[..n_own]);
        let mut b = DVector::<Real>::zeros(lev.n_global);
        let mut at = 0;
        for r in ranges.chunks_exact(2) {
            let (l, m) = (r[0] as usize, r[1] as usize);
            b.as_mut_slice()[l..l + m].copy_from_slice(&parts[at..at + m]);
            at += m;
        }
        match self.lu.solve(&b) {
            Some(x) if x.iter().all(|v| v.is_finite()) => {
                lev.x[..n_own].copy_from_slice(&x.as_slice()[lo..lo + n_own]);
                true
            }
            _ => false,
        }
    }
}
