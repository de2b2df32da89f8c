//! Dynamic adaptation of the flow mesh, in the manner of Basilisk's
//! `adapt_wavelet` (Popinet 2015, §3): a cell whose wavelet coefficient — the
//! difference between a velocity component and its linear interpolation from the
//! neighbours, |u_L − 2u + u_R|/2 on each axis — exceeds the tolerance is refined;
//! below tolerance/1.5 it may coarsen; geometric targets (e.g. a particle surface)
//! raise the level further. The wavelet criterion refines up to `wavelet_max_level`
//! (Basilisk's `maxlevel` argument), the geometric targets up to `max_level`: a
//! wake followed at a coarser level than the surface that sheds it. A cell above
//! `wavelet_max_level` that no target holds there coarsens. Cell fields are moved conservatively (momentum is
//! conserved to round-off), the face velocities are rebuilt from the cells and
//! projected, and the work is repartitioned.

use super::error::FlowError;
use super::operators::FlowMesh;
use super::solver::Flow;
use math::Real;
use octree::refine::LevelBounds;
use octree::{Key, Mark};
use parallel::adapt::adapt_fields_with;
use parallel::{Comm, Partition};
use rayon::prelude::*;

/// How the mesh follows the flow.
#[derive(Clone, Debug, serde::Serialize)]
pub struct AdaptParams {
    /// wavelet tolerance on each velocity component (m/s)
    pub tolerance: Real,
    pub min_level: u8,
    pub max_level: u8,
    /// the finest level the wavelet criterion asks for (≤ max_level)
    pub wavelet_max_level: u8,
}

impl AdaptParams {
    /// Cap the wavelet criterion `ratio` times coarser than `max_level` (a power
    /// of two: log2(ratio) levels below), never below `min_level`.
    pub fn cap_wavelet(&mut self, ratio: u32) {
        let below = ratio.trailing_zeros() as u8;
        self.wavelet_max_level = self.max_level.saturating_sub(below).max(self.min_level);
    }
}

/// What an adapt did.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct AdaptStats {
    pub cells_before: usize,
    pub cells_after: usize,
    pub refined: usize,
    pub coarsened: usize,
}

/// The largest wavelet coefficient of the velocity on each owned cell.
pub fn wavelet(mesh: &FlowMesh, u: &[Vec<Real>; 3]) -> Vec<Real> {
    (0..mesh.n_own())
        .into_par_iter()
        .map(|i| {
            let mut w: Real = 0.0;
            for a in 0..3 {
                let (Some(l), Some(r)) = (mesh.side_cells(i, 2 * a), mesh.side_cells(i, 2 * a + 1))
                else {
                    continue;
                };
                for c in u {
                    let mean = |s: &[u32]| {
                        s.iter().map(|&j| c[j as usize]).sum::<Real>() / s.len() as Real
                    };
                    w = w.max(0.5 * (mean(&l) - 2.0 * c[i] + mean(&r)).abs());
                }
            }
            w
        })
        .collect()
}

impl Flow {
    /// Adapt to the velocity field and the geometric `target(key)` levels (None:
    /// no geometric demand); returns None when nothing changed.
    pub fn adapt<T: Fn(Key) -> Option<u8> + Sync>(
        &mut self,
        comm: &Comm,
        params: &AdaptParams,
        target: T,
    ) -> Result<Option<AdaptStats>, FlowError> {
        self.adapt_weighted(comm, params, target, |_| 0.0)
    }

    /// `adapt`, repartitioning by the solver's work (`Partition::by_work`) plus
    /// `extra(key)` per new leaf (the particle models' multiplier points).
    pub fn adapt_weighted<T: Fn(Key) -> Option<u8> + Sync, W: Fn(Key) -> Real>(
        &mut self,
        comm: &Comm,
        params: &AdaptParams,
        target: T,
        extra: W,
    ) -> Result<Option<AdaptStats>, FlowError> {
        let n = self.n_own();
        let w = wavelet(&self.mesh, &self.u);
        let own: Vec<u8> = (0..n)
            .into_par_iter()
            .map(|i| {
                let k = self.tree.key(self.mesh.layout.global(i));
                let geo = target(k);
                let l = k.level();
                let cap = params.wavelet_max_level;
                let want_fine = (w[i] > params.tolerance && l < cap) || geo.is_some_and(|g| l < g);
                let may_coarsen =
                    (w[i] < params.tolerance / 1.5 || l > cap) && geo.is_none_or(|g| l > g);
                if want_fine && l < params.max_level {
                    1
                } else if may_coarsen && l > params.min_level {
                    2
                } else {
                    0
                }
            })
            .collect();
        let all = comm.allgatherv(&own.iter().map(|&m| m as u64).collect::<Vec<_>>());
        let marks: Vec<Mark> = all
            .iter()
            .map(|&m| match m {
                1 => Mark::Refine,
                2 => Mark::Coarsen,
                _ => Mark::Keep,
            })
            .collect();
        let before = self.tree.len();
        let mut fields: Vec<Vec<Real>> = Vec::with_capacity(8);
        for c in 0..3 {
            fields.push(self.u[c][..n].to_vec());
        }
        fields.push(self.p[..n].to_vec());
        for c in 0..3 {
            fields.push(self.g[c][..n].to_vec());
        }
        let bounds = LevelBounds {
            min: params.min_level,
            max: params.max_level,
        };
        let Some(remap) = adapt_fields_with(
            comm,
            &mut self.tree,
            &mut self.part,
            2,
            &marks,
            bounds,
            &mut fields,
            |t| Partition::by_work(t, comm.size(), |i| extra(t.key(i))),
        ) else {
            return Ok(None);
        };
        let refined = remap
            .origins
            .iter()
            .filter(|o| matches!(o, octree::Origin::Refined(_)))
            .count();
        let coarsened = remap
            .origins
            .iter()
            .filter(|o| matches!(o, octree::Origin::Coarsened(_)))
            .count();
        self.rebuild(comm, fields)?;
        Ok(Some(AdaptStats {
            cells_before: before,
            cells_after: self.tree.len(),
            refined,
            coarsened,
        }))
    }
}
