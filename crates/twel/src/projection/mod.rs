//! The operators between the grains and the tree of the meso model
//! (Esteghamatian, Rahmani & Wachs 2017, Fig. 3): ONE kernel K_p(x) per grain,
//! ∫K_p = 1, used for all three transfers, so that what one side gives the
//! other receives:
//!
//! - solid fraction  φ(x) = Σ_p V_p K_p(x),  ε = 1 − φ  (Σ_cells φ V = Σ_p V_p);
//! - force density   f(x) = Σ_p F_p K_p(x)             (Σ_cells f V = Σ_p F_p);
//! - velocity at a grain u_p = ∫ K_p u                  (u uniform ⇒ u_p = u).
//!
//! On the cells, K_p is the bounding cube's shares w_pc (`cube`, Σ_c w_pc = 1):
//! deposits are φ_c = Σ_p w_pc V_p / V_c, reads u_p = Σ_c w_pc u_c. The Gaussian
//! kernel (`diffuse`) spreads a deposit by a diffusion on the tree, and reads
//! the field after the same diffusion, u_p = Σ_c w_pc (D u)_c: on a uniform
//! mesh D is self-adjoint in Σ V (the stencil's fluxes are symmetric), so the
//! read is the deposit's adjoint (Σ_p F_p·u_p = Σ_c V_c f_c·u_c, the work the
//! fluid does is the work the grains receive); at level jumps the tangential
//! correction of the stencil makes it adjoint to the discretisation error only.
//!
//! Grains are plain slices; each rank passes the grains it holds (each grain on
//! one rank), and gets the fields on the leaves it owns; the shares and reads
//! cross rank boundaries through `route`.
//!
//! The same bits on any number of ranks: a grain's shares are computed from
//! the grain alone; a leaf sums its contributions in the order of the grains'
//! global ids (one contribution per grain and leaf: `cube` merges a grain's
//! pieces), not in their order of arrival; the diffusion is the multigrid's,
//! whose smoothing, transfers and stopping test (order-independent sums) do not
//! depend on the partition; a read sums a grain's leaves in leaf order.

mod cube;
mod diffuse;
mod route;

use super::error::ProjectionError;
pub use diffuse::DiffusionStats;
use math::{Real, Vec3};
use octree::Tree;
use parallel::{Comm, Partition};
use std::f64::consts::PI;

/// The tree and partition a projection works on, with the communicator.
#[derive(Clone, Copy)]
pub struct Mesh<'a> {
    pub comm: &'a Comm,
    pub tree: &'a Tree,
    pub part: &'a Partition,
}

/// The grains, as slices of equal length.
#[derive(Clone, Copy, Debug)]
pub struct Particles<'a> {
    pub position: &'a [Vec3],
    pub diameter: &'a [Real],
    /// each grain's global id, unique over the ranks: a leaf adds its grains'
    /// contributions in the order of these ids, whoever holds the grains
    pub id: &'a [u64],
}

impl Particles<'_> {
    pub fn len(&self) -> usize {
        self.position.len()
    }
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }
    /// π d³/6
    pub fn volume(&self, i: usize) -> Real {
        PI * self.diameter[i].powi(3) / 6.0
    }
}

/// The kernel.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Kernel {
    /// the bounding cube (side d, on the grain)
    #[serde(rename = "bounding_cube")]
    BoundingCube,
    /// a Gaussian of standard deviation `sigma` reference diameters per axis, by
    /// `steps` implicit diffusion steps from the bounding cube
    #[serde(rename = "gaussian")]
    Gaussian { sigma: Real, steps: usize },
    /// the same Gaussian by explicit diffusion steps, as many as its stability
    /// asks (`diffuse`: about a tenth of the implicit scheme's work)
    #[serde(rename = "gaussian_explicit")]
    GaussianExplicit { sigma: Real },
}

impl Kernel {
    /// The Gaussian's width in diameters (None: the bounding cube).
    pub fn sigma(&self) -> Option<Real> {
        match *self {
            Kernel::BoundingCube => None,
            Kernel::Gaussian { sigma, .. } | Kernel::GaussianExplicit { sigma } => Some(sigma),
        }
    }
}

/// What a projection is built with.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ProjectionParams {
    pub kernel: Kernel,
    /// the grains' (reference) diameter: the Gaussian's unit, and the cube's
    /// variance d²/12 its diffusion time leaves out (exact for monodisperse grains)
    pub diameter: Real,
    /// the diffusion solves' relative tolerance (conservation does not depend on it)
    pub tolerance: Real,
}

impl Default for ProjectionParams {
    fn default() -> Self {
        ProjectionParams {
            kernel: Kernel::BoundingCube,
            diameter: 1.0,
            tolerance: 1e-10,
        }
    }
}

/// The kernel built for one tree and partition (build a new one when either changes).
pub struct Projection {
    params: ProjectionParams,
    revision: u64,
    n_leaves: usize,
    lo: usize,
    n_own: usize,
    diffusion: Option<diffuse::Diffusion>,
}

/// Each grain's shares of the leaves: (global leaf, share) rows.
pub struct Shares {
    gid: Vec<u64>,
    off: Vec<usize>,
    cell: Vec<usize>,
    w: Vec<Real>,
}

impl Shares {
    /// Grain `p`'s (leaf, share) pairs.
    pub fn of(&self, p: usize) -> impl Iterator<Item = (usize, Real)> + '_ {
        (self.off[p]..self.off[p + 1]).map(|k| (self.cell[k], self.w[k]))
    }
}

impl Projection {
    pub fn new(mesh: Mesh, params: ProjectionParams) -> Result<Projection, ProjectionError> {
        let Mesh { comm, tree, part } = mesh;
        let d = params.diameter;
        if !(d.is_finite() && d > 0.0) {
            return Err(ProjectionError::Param {
                key: "diameter",
                value: d,
                allowed: "must be finite and > 0".into(),
            });
        }
        let (lo, hi) = part.range(tree.leaves(), comm.rank());
        let scheme = match params.kernel {
            Kernel::BoundingCube => None,
            Kernel::Gaussian { steps: 0, .. } => {
                return Err(ProjectionError::Param {
                    key: "steps",
                    value: 0.0,
                    allowed: "at least 1 diffusion step".into(),
                });
            }
            Kernel::Gaussian { steps, .. } => Some(diffuse::Scheme::Implicit(steps)),
            Kernel::GaussianExplicit { .. } => Some(diffuse::Scheme::Explicit),
        };
        let diffusion = match (scheme, params.kernel.sigma()) {
            (Some(scheme), Some(sigma)) => {
                let floor = 1.0 / 12f64.sqrt();
                if !(sigma.is_finite() && sigma > floor) {
                    return Err(ProjectionError::Param {
                        key: "sigma",
                        value: sigma,
                        allowed: format!(
                            "in diameters, finite and > 1/√12 = {floor:.4} (the bounding cube's own width)"
                        ),
                    });
                }
                if !(params.tolerance > 0.0 && params.tolerance < 1.0) {
                    return Err(ProjectionError::Param {
                        key: "tolerance",
                        value: params.tolerance,
                        allowed: "in (0, 1)".into(),
                    });
                }
                let tau = 0.5 * d * d * (sigma * sigma - 1.0 / 12.0);
                Some(diffuse::Diffusion::new(
                    comm,
                    tree,
                    part,
                    tau,
                    scheme,
                    params.tolerance,
                ))
            }
            _ => None,
        };
        Ok(Projection {
            params,
            revision: tree.revision(),
            n_leaves: tree.len(),
            lo,
            n_own: hi - lo,
            diffusion,
        })
    }

    pub fn params(&self) -> &ProjectionParams {
        &self.params
    }

    /// Owned leaves (the length of every field in and out).
    pub fn n_own(&self) -> usize {
        self.n_own
    }

    fn check(&self, tree: &Tree, grains: &Particles) -> Result<(), ProjectionError> {
        if tree.revision() != self.revision || tree.len() != self.n_leaves {
            return Err(ProjectionError::Stale {
                built: self.revision,
                given: tree.revision(),
            });
        }
        if grains.id.len() != grains.len() {
            return Err(ProjectionError::Length {
                what: "global ids",
                got: grains.id.len(),
                expected: grains.len(),
            });
        }
        if grains.diameter.len() != grains.len() {
            return Err(ProjectionError::Length {
                what: "diameters",
                got: grains.diameter.len(),
                expected: grains.len(),
            });
        }
        let limit = tree
            .domain()
            .lengths()
            .into_iter()
            .fold(Real::INFINITY, Real::min);
        if let Some(i) = (0..grains.len()).find(|&i| {
            let d = grains.diameter[i];
            !(d.is_finite() && d > 0.0 && d <= limit)
        }) {
            return Err(ProjectionError::Diameter {
                index: i,
                diameter: grains.diameter[i],
                limit,
            });
        }
        Ok(())
    }

    /// The bounding-cube shares of every grain (the same for all three transfers
    /// of a step: compute once, pass to each).
    pub fn shares(&self, tree: &Tree, grains: &Particles) -> Result<Shares, ProjectionError> {
        use rayon::prelude::*;
        self.check(tree, grains)?;
        let rows: Vec<Vec<(usize, Real)>> = (0..grains.len())
            .into_par_iter()
            .map(|i| cube::weights(tree, i, grains.position[i], grains.diameter[i]))
            .collect::<Result<_, _>>()?;
        let mut s = Shares {
            gid: grains.id.to_vec(),
            off: vec![0],
            cell: Vec::new(),
            w: Vec::new(),
        };
        for r in rows {
            for (c, w) in r {
                s.cell.push(c);
                s.w.push(w);
            }
            s.off.push(s.cell.len());
        }
        Ok(s)
    }

    /// Σ_p q_p K_p on the owned leaves, `stride` values per grain and per leaf,
    /// per unit volume.
    pub fn deposit(
        &mut self,
        mesh: Mesh,
        shares: &Shares,
        q: &[Real],
        stride: usize,
        stats: &mut DiffusionStats,
    ) -> Result<Vec<Real>, ProjectionError> {
        let n_grains = shares.off.len() - 1;
        if q.len() != n_grains * stride {
            return Err(ProjectionError::Length {
                what: "deposited values",
                got: q.len(),
                expected: n_grains * stride,
            });
        }
        let mut vals = Vec::with_capacity(shares.cell.len() * stride);
        for p in 0..n_grains {
            for k in shares.off[p]..shares.off[p + 1] {
                vals.extend(
                    q[p * stride..(p + 1) * stride]
                        .iter()
                        .map(|v| shares.w[k] * v),
                );
            }
        }
        let Mesh { comm, tree, part } = mesh;
        let mut own = route::add_to_owners(
            comm,
            part,
            tree,
            (self.lo, self.n_own),
            stride,
            &shares.cell,
            &owner_ids(shares),
            &vals,
        );
        for l in 0..self.n_own {
            let v = tree.cell_volume(self.lo + l);
            own[l * stride..(l + 1) * stride]
                .iter_mut()
                .for_each(|x| *x /= v);
        }
        if let Some(diff) = self.diffusion.as_mut() {
            for c in 0..stride {
                let mut comp: Vec<Real> = (0..self.n_own).map(|l| own[l * stride + c]).collect();
                diff.apply(comm, &mut comp, stats)?;
                for l in 0..self.n_own {
                    own[l * stride + c] = comp[l];
                }
            }
        }
        Ok(own)
    }

    /// The solid fraction φ = 1 − ε on the owned leaves.
    pub fn solid_fraction(
        &mut self,
        mesh: Mesh,
        grains: &Particles,
        shares: &Shares,
        stats: &mut DiffusionStats,
    ) -> Result<Vec<Real>, ProjectionError> {
        let v: Vec<Real> = (0..grains.len()).map(|i| grains.volume(i)).collect();
        self.deposit(mesh, shares, &v, 1, stats)
    }

    /// The force density Σ_p F_p K_p on the owned leaves (what the fluid gets is
    /// minus it, per unit volume).
    pub fn force_density(
        &mut self,
        mesh: Mesh,
        shares: &Shares,
        forces: &[Vec3],
        stats: &mut DiffusionStats,
    ) -> Result<Vec<Vec3>, ProjectionError> {
        let flat: Vec<Real> = forces.iter().flatten().copied().collect();
        let own = self.deposit(mesh, shares, &flat, 3, stats)?;
        Ok(own.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
    }

    /// ∫K_p u for each grain, `stride` values per leaf of `field` (the owned
    /// leaves) and per grain out: the fluid fraction (stride 1) or any field the
    /// drag law needs at a grain, read with the kernel that deposits.
    pub fn read(
        &mut self,
        mesh: Mesh,
        shares: &Shares,
        field: &[Real],
        stride: usize,
        stats: &mut DiffusionStats,
    ) -> Result<Vec<Real>, ProjectionError> {
        if field.len() != self.n_own * stride {
            return Err(ProjectionError::Length {
                what: "read field",
                got: field.len(),
                expected: self.n_own * stride,
            });
        }
        let Mesh { comm, tree, part } = mesh;
        let mut flat = field.to_vec();
        if let Some(diff) = self.diffusion.as_mut() {
            for c in 0..stride {
                let mut comp: Vec<Real> = (0..self.n_own).map(|l| field[l * stride + c]).collect();
                diff.apply(comm, &mut comp, stats)?;
                for (l, v) in comp.into_iter().enumerate() {
                    flat[stride * l + c] = v;
                }
            }
        }
        let vals = route::read_from_owners(
            comm,
            part,
            tree,
            (self.lo, self.n_own),
            stride,
            &flat,
            &shares.cell,
        );
        let n_grains = shares.off.len() - 1;
        let mut out = vec![0.0; n_grains * stride];
        for p in 0..n_grains {
            for k in shares.off[p]..shares.off[p + 1] {
                for c in 0..stride {
                    out[p * stride + c] += shares.w[k] * vals[stride * k + c];
                }
            }
        }
        Ok(out)
    }

    /// The fluid velocity ∫K_p u at each grain, from `field` on the owned leaves.
    pub fn interpolate(
        &mut self,
        mesh: Mesh,
        shares: &Shares,
        field: &[Vec3],
        stats: &mut DiffusionStats,
    ) -> Result<Vec<Vec3>, ProjectionError> {
        let flat: Vec<Real> = field.iter().flatten().copied().collect();
        let out = self.read(mesh, shares, &flat, 3, stats)?;
        Ok(out.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
    }
}

/// The global id of the grain of each (grain, leaf) row of `shares`.
fn owner_ids(shares: &Shares) -> Vec<u64> {
    let mut ids = Vec::with_capacity(shares.cell.len());
    for (p, &g) in shares.gid.iter().enumerate() {
        ids.extend(std::iter::repeat_n(g, shares.off[p + 1] - shares.off[p]));
    }
    ids
}

#[cfg(test)]
mod tests;
