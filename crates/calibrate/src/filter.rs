//! A resolved flow seen by the meso model: the micro fields filtered onto the
//! meso grid, which is the micro tree coarsened to level ℓ_m (cells of edge
//! Δ = root_size / 2^ℓ_m), then read at each particle with the meso model's own
//! kernel (`twel::projection`), as Esteghamatian, Rahmani & Wachs 2017 (§3)
//! filter their particle-resolved fluidized bed.
//!
//! On a meso cell C, with χ the fluid indicator of the micro field,
//!
//!   ε_C = (1/V_C) ∫_C χ dV,     ū_C = ∫_C χ u dV / ∫_C χ dV,
//!
//! the intrinsic (fluid-phase) average velocity, the meso model's u. Every
//! micro leaf lies in one meso cell (ℓ_m ≤ the tree's coarsest level), so the
//! integrals are the tree's restriction: sums over the leaves below C, χ of a
//! leaf the fraction of its s³ midpoint sub-samples outside every particle
//! (periodic images included). At the particle the meso model reads
//!
//!   ε_p = ∫ K_p ε,  ε = 1 − Σ_q V_q K_q   (the kernel's own deposit),
//!   u_p = ∫ K_p ū,
//!
//! so that the slip and fluid fraction a resolved drag is compared with are
//! those the meso model would compute for the same particles on the same grid.
//! (The geometric ε_C of the sub-samples is returned beside, for checks.)
//!
//! The same bits on any number of ranks: the leaf sums go into the meso cells
//! exactly (`parallel::reduce::binned_sums`), the kernel is rank-independent
//! (`twel::projection`), and the particles are all held by rank 0, whose reads
//! every rank then receives.

use math::{Real, Vec3};
use octree::{Key, Tree};
use parallel::{reduce, Comm, Partition};
use std::f64::consts::PI;
use twel::projection::{DiffusionStats, Mesh, Particles, Projection, ProjectionParams};

/// Why a filter cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum FilterError {
    #[error("filter width {width} (level {level}) is finer than the micro tree's coarsest leaves (level {coarsest}): the tree carries root_size / 2^k for k in 0..={coarsest}, i.e. widths {allowed}")]
    Width {
        width: Real,
        level: u8,
        coarsest: u8,
        allowed: String,
    },
    #[error(
        "meso cell {cell} holds no fluid (every sub-sample inside a particle): a wider filter"
    )]
    NoFluid { cell: usize },
    #[error("micro field of length {got}, expected {expected} (the owned leaves)")]
    Length { got: usize, expected: usize },
    #[error(transparent)]
    Projection(#[from] twel::ProjectionError),
}

/// The micro flow on this rank: its tree, partition and velocity on the owned leaves.
#[derive(Clone, Copy)]
pub struct Micro<'a> {
    pub comm: &'a Comm,
    pub tree: &'a Tree,
    pub part: &'a Partition,
    pub u: [&'a [Real]; 3],
}

/// Spheres, the same on every rank.
#[derive(Clone, Copy, Debug)]
pub struct Spheres<'a> {
    pub centre: &'a [Vec3],
    pub diameter: &'a [Real],
}

/// The filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterParams {
    /// the meso level ℓ_m (Δ = root_size / 2^ℓ_m)
    pub level: u8,
    /// the meso model's kernel
    pub projection: ProjectionParams,
    /// sub-samples per axis of a micro leaf for χ
    pub samples: usize,
}

/// What the meso model sees at each particle.
#[derive(Clone, Debug, PartialEq)]
pub struct Filtered {
    /// ε_p, the kernel's
    pub eps: Vec<Real>,
    /// u_p, the kernel's read of the intrinsic meso velocity
    pub u: Vec<Vec3>,
    /// the geometric ε_C of each meso cell (Morton order)
    pub eps_cells: Vec<Real>,
}

/// The meso level of a filter of width `width` on `tree`'s domain, or why the
/// tree cannot carry it (not root_size / 2^k with k ≤ the coarsest leaf level).
pub fn level_of(tree: &Tree, width: Real) -> Result<u8, FilterError> {
    let coarsest = tree.min_level();
    let root = tree.domain().root_size();
    let ratio = root / width;
    let k = ratio.log2().round();
    let exact = k >= 0.0 && (root / 2f64.powi(k as i32) - width).abs() <= 1e-9 * width;
    if !(width.is_finite() && width > 0.0 && exact && k <= coarsest as Real) {
        let level = if k.is_finite() && k >= 0.0 {
            k as u8
        } else {
            0
        };
        return Err(width_error(tree, width, level));
    }
    Ok(k as u8)
}

/// The refusal of a filter of width `width` (level `level`) on `tree`, naming
/// the widths it can carry.
fn width_error(tree: &Tree, width: Real, level: u8) -> FilterError {
    let coarsest = tree.min_level();
    let root = tree.domain().root_size();
    let allowed = (0..=coarsest)
        .map(|k| format!("{}", root / (1u64 << k) as Real))
        .collect::<Vec<_>>()
        .join(", ");
    FilterError::Width {
        width,
        level,
        coarsest,
        allowed,
    }
}

/// The periodic images' minimum-image squared distance from `x` to `c`.
fn dist2(x: Vec3, c: Vec3, l: Vec3, periodic: [bool; 3]) -> Real {
    (0..3)
        .map(|k| {
            let mut d = x[k] - c[k];
            if periodic[k] {
                d -= l[k] * (d / l[k]).round();
            }
            d * d
        })
        .sum()
}

/// The spheres touching each meso cell (their bounding boxes, images included).
fn buckets(meso: &Tree, s: &Spheres) -> Vec<Vec<usize>> {
    let dom = meso.domain();
    let level = meso.max_level();
    let h = dom.cell_size(level);
    let n: [i64; 3] = std::array::from_fn(|k| (dom.lengths()[k] / h).round() as i64);
    let o = dom.origin();
    let mut out = vec![Vec::new(); meso.len()];
    for (p, (&c, &d)) in s.centre.iter().zip(s.diameter).enumerate() {
        let r = 0.5 * d;
        let lo: [i64; 3] = std::array::from_fn(|k| ((c[k] - r - o[k]) / h).floor() as i64);
        let hi: [i64; 3] = std::array::from_fn(|k| ((c[k] + r - o[k]) / h).floor() as i64);
        let mut cells = Vec::new();
        for i in lo[0]..=hi[0] {
            for j in lo[1]..=hi[1] {
                for k in lo[2]..=hi[2] {
                    let g = [i, j, k];
                    let w: [i64; 3] = std::array::from_fn(|a| g[a].rem_euclid(n[a]));
                    if (0..3).all(|a| dom.periodic()[a] || g[a] == w[a]) {
                        let key = dom.cell_at(
                            std::array::from_fn(|a| w[a] << (octree::MAX_LEVEL - level)),
                            level,
                        );
                        if let Some(m) = meso.find(key) {
                            cells.push(m);
                        }
                    }
                }
            }
        }
        cells.sort_unstable();
        cells.dedup();
        for m in cells {
            out[m].push(p);
        }
    }
    out
}

/// The fluid fraction χ of micro leaf `key`: its s³ midpoint sub-samples
/// outside the spheres `near`.
fn fluid_fraction(tree: &Tree, key: Key, near: &[usize], s: &Spheres, samples: usize) -> Real {
    if near.is_empty() {
        return 1.0;
    }
    let dom = tree.domain();
    let (l, per) = (dom.lengths(), dom.periodic());
    let o = dom.cell_origin(key);
    let h = dom.cell_size(key.level());
    let mut fluid = 0usize;
    for i in 0..samples {
        for j in 0..samples {
            for k in 0..samples {
                let x: Vec3 = std::array::from_fn(|a| {
                    o[a] + h * ([i, j, k][a] as Real + 0.5) / samples as Real
                });
                let inside = near.iter().any(|&p| {
                    let r = 0.5 * s.diameter[p];
                    dist2(x, s.centre[p], l, per) < r * r
                });
                fluid += !inside as usize;
            }
        }
    }
    fluid as Real / (samples * samples * samples) as Real
}

/// ε_p and u_p of every particle of `s` (on every rank) from the micro flow.
pub fn filter(m: &Micro, s: &Spheres, p: &FilterParams) -> Result<Filtered, FilterError> {
    let Micro {
        comm,
        tree,
        part,
        u,
    } = *m;
    let (lo, hi) = part.range(tree.leaves(), comm.rank());
    let n_own = hi - lo;
    if let Some(c) = u.iter().find(|c| c.len() != n_own) {
        return Err(FilterError::Length {
            got: c.len(),
            expected: n_own,
        });
    }
    if p.level > tree.min_level() {
        let w = tree.domain().cell_size(p.level);
        return Err(width_error(tree, w, p.level));
    }
    let meso = Tree::uniform(tree.domain().clone(), p.level);
    let near = buckets(&meso, s);
    // every owned micro leaf: its meso cell and V χ
    let cell: Vec<usize> = (lo..hi)
        .map(|g| {
            meso.find(tree.key(g).ancestor(p.level))
                .expect("a meso cell above every leaf")
        })
        .collect();
    let vchi: Vec<Real> = (lo..hi)
        .zip(&cell)
        .map(|(g, &c)| {
            tree.cell_volume(g) * fluid_fraction(tree, tree.key(g), &near[c], s, p.samples)
        })
        .collect();
    let nm = meso.len();
    let sum = |f: &dyn Fn(usize) -> Real| reduce::binned_sums(comm, nm, n_own, |i| cell[i], f);
    let fluid = sum(&|i| vchi[i]);
    let mom: [Vec<Real>; 3] = std::array::from_fn(|a| sum(&|i| vchi[i] * u[a][i]));
    let eps_cells: Vec<Real> = (0..nm).map(|c| fluid[c] / meso.cell_volume(c)).collect();
    if let Some(c) = fluid.iter().position(|&f| f <= 0.0) {
        return Err(FilterError::NoFluid { cell: c });
    }
    let ubar: Vec<Vec3> = (0..nm)
        .map(|c| std::array::from_fn(|a| mom[a][c] / fluid[c]))
        .collect();
    // the kernel on the meso grid, the particles held by rank 0
    let mpart = Partition::uniform(&meso, comm.size());
    let (mlo, mhi) = mpart.range(meso.leaves(), comm.rank());
    let mesh = Mesh {
        comm,
        tree: &meso,
        part: &mpart,
    };
    let held = if comm.is_root() { s.centre.len() } else { 0 };
    let ids: Vec<u64> = (0..held as u64).collect();
    let grains = Particles {
        position: &s.centre[..held],
        diameter: &s.diameter[..held],
        id: &ids,
    };
    let mut proj = Projection::new(mesh, p.projection)?;
    let mut ds = DiffusionStats::default();
    let shares = proj.shares(&meso, &grains)?;
    let phi = proj.solid_fraction(mesh, &grains, &shares, &mut ds)?;
    let eps: Vec<Real> = phi.iter().map(|f| (1.0 - f).min(1.0)).collect();
    let ep = proj.read(mesh, &shares, &eps, 1, &mut ds)?;
    let up = proj.interpolate(mesh, &shares, &ubar[mlo..mhi], &mut ds)?;
    // rank 0's reads to every rank
    let ep = comm.allgatherv(&ep);
    let flat: Vec<Real> = up.iter().flatten().copied().collect();
    let flat = comm.allgatherv(&flat);
    Ok(Filtered {
        eps: ep,
        u: flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
        eps_cells,
    })
}

/// π d³/6
pub fn sphere_volume(d: Real) -> Real {
    PI * d * d * d / 6.0
}

#[cfg(test)]
mod tests;
