//! Cell-centred geometric multigrid for ∇·(β∇φ) + λφ = f on the adaptive tree.
//!
//! V-cycles over the tree's levels (`hierarchy`), conservative at level jumps
//! (`stencil`), red–black Gauss–Seidel smoothing and linear transfers (`cycle`).
//! Dirichlet and Neumann sides, periodic axes from the domain; when the problem is
//! singular (no Dirichlet side, λ = 0) the right-hand side is projected onto the
//! compatible space and the solution has zero mean. A solve returns its statistics
//! or `MgError::NoConvergence` with the numbers; it never stops silently.

mod coarse;
mod cycle;
mod hierarchy;
pub mod sparse;
pub mod stencil;

pub use hierarchy::{Level, Rows};
use math::{Real, Vec3, FACES};
use octree::Tree;
use parallel::{reduce, Comm, Partition};
use std::time::Instant;
pub use stencil::Side;

/// Solver settings, with defaults that suit the projection step.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Params {
    /// stop when ‖r‖ ≤ tolerance · ‖f‖ (volume-weighted L2)
    pub tolerance: Real,
    pub max_cycles: usize,
    pub pre_smooth: usize,
    pub post_smooth: usize,
    /// sweeps on the root level; 0 picks from the root count
    pub coarse_sweeps: usize,
    /// over-relaxation of the red–black sweeps (1 = Gauss–Seidel; ≈1.15 is best for
    /// the 3-D seven-point Laplacian, Yavneh 1996)
    pub omega: Real,
    /// Gauss–Seidel sweeps on the finest level alone, no V-cycle, when the shift
    /// dominates the operator: max |A_ii − λ| ≤ `smooth_only` · |λ| (0: V-cycles
    /// always). Then a Jacobi sweep contracts the error by at least
    /// max|A_ii − λ| / (max|A_ii − λ| + |λ|) ≤ ½ on the Laplacian's rows (their
    /// off-diagonals sum to the diagonal), a red–black sweep by about its square, and
    /// the coarse levels, which cannot help an operator so close to λ·I, cost more
    /// than they give: the viscous Crank–Nicolson solve of a flow at Re ≳ 100
    /// (λ = −2/(ν dt)). A pass of sweeps that contracts the residual by less than 2
    /// hands the solve back to V-cycles.
    pub smooth_only: Real,
}

/// Red–black sweeps per pass of a smoothing-only solve (`Params::smooth_only`),
/// between residual checks.
const SWEEPS_PER_PASS: usize = 2;

impl Default for Params {
    fn default() -> Self {
        Params {
            tolerance: 1e-9,
            max_cycles: 50,
            pre_smooth: 2,
            post_smooth: 3,
            coarse_sweeps: 0,
            omega: 1.15,
            smooth_only: 1.0,
        }
    }
}

/// What a solve did.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Stats {
    /// V-cycles, or passes of sweeps in a smoothing-only solve (`Params::smooth_only`)
    pub cycles: usize,
    pub initial_residual: Real,
    pub final_residual: Real,
    /// residual reduction of each cycle (after / before)
    pub factors: Vec<Real>,
    pub seconds: Real,
}

impl Stats {
    /// Geometric mean of the per-cycle reduction (before / after, > 1 is good).
    pub fn mean_reduction(&self) -> Real {
        if self.factors.is_empty() {
            return 1.0;
        }
        let s: Real = self
            .factors
            .iter()
            .map(|f| f.max(1e-300).ln())
            .sum::<Real>()
            / self.factors.len() as Real;
        (-s).exp()
    }
}

/// Why a solve failed.
#[derive(Debug, thiserror::Error)]
pub enum MgError {
    #[error("multigrid did not converge: residual {final_residual:.3e} after {cycles} cycles (from {initial:.3e}; tolerance {tolerance:.1e} relative)")]
    NoConvergence {
        cycles: usize,
        initial: Real,
        final_residual: Real,
        tolerance: Real,
    },
    #[error("multigrid produced a non-finite residual at cycle {cycle}")]
    NonFinite { cycle: usize },
    #[error("multigrid: {what} has {got} values, the partition owns {expected}")]
    Size {
        what: &'static str,
        got: usize,
        expected: usize,
    },
}

/// The operator's coefficients and boundary conditions.
pub struct Problem<'a> {
    pub beta: &'a (dyn Fn(Vec3) -> Real + Sync),
    pub lambda: Real,
    /// per domain face (−x, +x, −y, +y, −z, +z); ignored on periodic axes
    pub sides: [Side; FACES],
    /// φ on Dirichlet sides (zero if None)
    pub boundary_value: Option<&'a (dyn Fn(Vec3) -> Real + Sync)>,
}

/// A multigrid solver built for one tree and partition (rebuild when either changes).
pub struct Multigrid {
    levels: Vec<Level>,
    singular: bool,
    params: Params,
    revision: u64,
    lambda: Real,
    /// max |A_ii − λ| over the finest level's cells, all ranks
    diag_max: Real,
    has_dirichlet: bool,
    /// the Dirichlet lifting (owned cell, coefficient × boundary value)
    lift: Vec<(u32, Real)>,
    /// the root level's factors (`coarse`), built at its first V-cycle and
    /// again when λ changes
    direct: Option<coarse::Direct>,
}

impl Multigrid {
    pub fn new(
        comm: &Comm,
        tree: &Tree,
        part: &Partition,
        problem: &Problem,
        params: Params,
    ) -> Multigrid {
        let levels = hierarchy::build(
            comm,
            tree,
            part,
            problem.beta,
            problem.lambda,
            &problem.sides,
        );
        Multigrid::from_levels(comm, tree, levels, problem, params)
    }

    /// One solver per problem of `problems`, which differ only in their sides and
    /// boundary values (β and λ are the first problem's), built together: the
    /// neighbour searches of the hierarchy are done once for all
    /// (`hierarchy::build_for_sides`). Each solver has the bits `new` gives it.
    pub fn for_sides(
        comm: &Comm,
        tree: &Tree,
        part: &Partition,
        problems: &[Problem],
        params: Params,
    ) -> Vec<Multigrid> {
        let Some(p0) = problems.first() else {
            return Vec::new();
        };
        let sides: Vec<[Side; FACES]> = problems.iter().map(|p| p.sides).collect();
        let all = hierarchy::build_for_sides(comm, tree, part, p0.beta, p0.lambda, &sides);
        all.into_iter()
            .zip(problems)
            .map(|(levels, p)| Multigrid::from_levels(comm, tree, levels, p, params.clone()))
            .collect()
    }

    fn from_levels(
        comm: &Comm,
        tree: &Tree,
        levels: Vec<Level>,
        problem: &Problem,
        params: Params,
    ) -> Multigrid {
        let periodic = tree.domain().periodic();
        let has_dirichlet =
            (0..FACES).any(|f| !periodic[f / 2] && problem.sides[f] == Side::Dirichlet);
        let n = levels[0].n_own();
        let diag_max = comm.max_f64(
            levels[0].rows.kind[..n]
                .iter()
                .fold(0.0, |m: Real, &k| m.max(levels[0].diag_of(k).abs())),
        );
        let mut mg = Multigrid {
            diag_max,
            levels,
            singular: !has_dirichlet && problem.lambda == 0.0,
            params,
            revision: tree.revision(),
            lambda: problem.lambda,
            has_dirichlet,
            lift: Vec::new(),
            direct: None,
        };
        mg.set_boundary_values(problem.boundary_value);
        mg
    }

    /// New values on the Dirichlet sides (None: zero), keeping the hierarchy: the
    /// three velocity components share one solver when their sides agree.
    pub fn set_boundary_values(&mut self, g: Option<&(dyn Fn(Vec3) -> Real + Sync)>) {
        self.lift = match g {
            Some(g) => self.levels[0]
                .dirichlet
                .iter()
                .map(|&(i, x, c)| (i, c * g(x)))
                .filter(|e| e.1 != 0.0)
                .collect(),
            None => Vec::new(),
        };
    }

    /// max |A_ii − λ| over the finest level's cells on all ranks: the diagonal
    /// of the operator without its shift (an explicit step's stability bound).
    pub fn diagonal_max(&self) -> Real {
        self.diag_max
    }

    /// The tree revision this solver was built for.
    pub fn revision(&self) -> u64 {
        self.revision
    }
    pub fn levels(&self) -> usize {
        self.levels.len()
    }
    /// Solver storage over all levels on this rank.
    pub fn bytes(&self) -> usize {
        self.levels.iter().map(|l| l.bytes()).sum()
    }
    /// The finest level's rows on this rank by kind (see `Rows`).
    pub fn rows(&self) -> Rows {
        self.levels[0].row_counts()
    }
    /// Owned cells summed over the levels: what the V-cycles smooth on this rank
    /// (`parallel::partition::hierarchy_cells` predicts it from the tree alone).
    pub fn owned_cells(&self) -> usize {
        self.levels.iter().map(|l| l.n_own()).sum()
    }
    /// Owned cells on the finest level.
    pub fn n_own(&self) -> usize {
        self.levels[0].n_own()
    }

    fn norm(&self, comm: &Comm, l: usize, v: &[Real]) -> Real {
        let lev = &self.levels[l];
        reduce::sum_by(comm, lev.n_own(), |i| lev.volume(i) * v[i] * v[i]).sqrt()
    }

    fn remove_mean(comm: &Comm, lev: &Level, v: &mut [Real]) {
        let n = lev.n_own();
        let vol = reduce::sum_by(comm, n, |i| lev.volume(i));
        let m = reduce::sum_by(comm, n, |i| lev.volume(i) * v[i]) / vol;
        v[..n].iter_mut().for_each(|x| *x -= m);
    }

    fn vcycle(&mut self, comm: &Comm, l: usize) {
        let last = self.levels.len() - 1;
        if l == last {
            if self.singular {
                let (lev, b) = {
                    let lev = &mut self.levels[l];
                    let mut b = std::mem::take(&mut lev.b);
                    Self::remove_mean(comm, lev, &mut b);
                    (lev, b)
                };
                lev.b = b;
            }
            let n_roots = self.levels[l].n_global;
            if l > 0
                && self.params.coarse_sweeps == 0
                && (coarse::DIRECT_MIN..=coarse::DIRECT_MAX).contains(&n_roots)
            {
                let lambda = self.levels[l].lambda;
                if self.direct.as_ref().map(|d| d.lambda().to_bits()) != Some(lambda.to_bits()) {
                    self.direct = Some(coarse::Direct::build(comm, &self.levels[l], self.singular));
                }
                let d = self.direct.as_ref().expect("built above");
                if d.solve(comm, &mut self.levels[l]) {
                    return;
                }
            }
            let omega = self.params.omega;
            let lev = &mut self.levels[l];
            let sweeps = if self.params.coarse_sweeps > 0 {
                self.params.coarse_sweeps
            } else {
                (16 + 4 * lev.n_global).min(2000)
            };
            for _ in 0..sweeps {
                lev.smooth(comm, omega);
            }
            return;
        }
        for _ in 0..self.params.pre_smooth {
            self.levels[l].smooth(comm, self.params.omega);
        }
        self.levels[l].residual(comm);
        {
            let (a, b) = self.levels.split_at_mut(l + 1);
            cycle::restrict(comm, &mut a[l], &mut b[0]);
        }
        self.vcycle(comm, l + 1);
        {
            let (a, b) = self.levels.split_at_mut(l + 1);
            cycle::prolong(comm, &mut b[0], &mut a[l]);
        }
        for _ in 0..self.params.post_smooth {
            self.levels[l].smooth(comm, self.params.omega);
        }
    }

    /// Solve A x = f on the owned leaves; `x` holds the initial guess on entry.
    pub fn solve(&mut self, comm: &Comm, f: &[Real], x: &mut [Real]) -> Result<Stats, MgError> {
        let n = self.n_own();
        if f.len() != n {
            return Err(MgError::Size {
                what: "right-hand side",
                got: f.len(),
                expected: n,
            });
        }
        if x.len() != n {
            return Err(MgError::Size {
                what: "solution",
                got: x.len(),
                expected: n,
            });
        }
        let t0 = Instant::now();
        {
            let lev = &mut self.levels[0];
            lev.b[..n].copy_from_slice(f);
            for &(i, c) in &self.lift {
                lev.b[i as usize] -= c;
            }
            lev.x[..n].copy_from_slice(x);
        }
        if self.singular {
            let mut b = std::mem::take(&mut self.levels[0].b);
            Self::remove_mean(comm, &self.levels[0], &mut b);
            self.levels[0].b = b;
        }
        let bnorm = {
            let b = &self.levels[0].b;
            self.norm(comm, 0, b)
        };
        self.levels[0].residual(comm);
        let r0 = self.norm(comm, 0, &self.levels[0].r);
        let mut stats = Stats {
            initial_residual: r0,
            final_residual: r0,
            ..Stats::default()
        };
        let target = self.params.tolerance * if bnorm > 0.0 { bnorm } else { 1.0 };
        let mut r = r0;
        let mut smoothing = self.params.smooth_only > 0.0
            && self.lambda != 0.0
            && self.diag_max <= self.params.smooth_only * self.lambda.abs();
        // sweeps leave most error where the shift dominates least, on the smallest
        // cells, which the volume-weighted norm hardly sees: a smoothing-only solve
        // also holds the largest cell residual to the tolerance of the largest |f|
        let max_abs =
            |v: &[Real]| comm.max_f64(v[..n].iter().fold(0.0, |m: Real, x| m.max(x.abs())));
        let (target_max, mut r_max) = if smoothing {
            (
                self.params.tolerance * max_abs(&self.levels[0].b),
                max_abs(&self.levels[0].r),
            )
        } else {
            (0.0, 0.0)
        };
        while (r > target || r_max > target_max) && stats.cycles < self.params.max_cycles {
            if smoothing {
                for _ in 0..SWEEPS_PER_PASS {
                    self.levels[0].smooth(comm, 1.0);
                }
            } else {
                self.vcycle(comm, 0);
            }
            self.levels[0].residual(comm);
            let rn = self.norm(comm, 0, &self.levels[0].r);
            stats.cycles += 1;
            if !rn.is_finite() {
                return Err(MgError::NonFinite {
                    cycle: stats.cycles,
                });
            }
            stats.factors.push(if r > 0.0 { rn / r } else { 0.0 });
            if smoothing {
                // a pass that does not halve the largest residual: V-cycles from here
                let m = max_abs(&self.levels[0].r);
                smoothing = m <= 0.5 * r_max;
                r_max = if smoothing { m } else { 0.0 };
            }
            r = rn;
        }
        stats.final_residual = r;
        stats.seconds = t0.elapsed().as_secs_f64();
        if self.singular {
            let mut xs = std::mem::take(&mut self.levels[0].x);
            Self::remove_mean(comm, &self.levels[0], &mut xs);
            self.levels[0].x = xs;
        }
        x.copy_from_slice(&self.levels[0].x[..n]);
        if r > target {
            return Err(MgError::NoConvergence {
                cycles: stats.cycles,
                initial: r0,
                final_residual: r,
                tolerance: self.params.tolerance,
            });
        }
        Ok(stats)
    }

    /// Run exactly `cycles` V-cycles (for benchmarks); returns the statistics.
    pub fn cycles(
        &mut self,
        comm: &Comm,
        f: &[Real],
        x: &mut [Real],
        cycles: usize,
    ) -> Result<Stats, MgError> {
        let saved = (self.params.tolerance, self.params.max_cycles);
        self.params.tolerance = 0.0;
        self.params.max_cycles = cycles;
        let out = self.solve(comm, f, x);
        (self.params.tolerance, self.params.max_cycles) = saved;
        match out {
            Err(MgError::NoConvergence {
                cycles,
                initial,
                final_residual,
                ..
            }) => Ok(Stats {
                cycles,
                initial_residual: initial,
                final_residual,
                factors: vec![(final_residual / initial).powf(1.0 / cycles.max(1) as Real)],
                seconds: 0.0,
            }),
            other => other,
        }
    }

    /// Change λ (the diagonal shift) on every level without rebuilding: a Helmholtz
    /// solve whose time step changes keeps its hierarchy.
    pub fn set_lambda(&mut self, lambda: Real) {
        for lev in &mut self.levels {
            lev.lambda = lambda;
        }
        self.lambda = lambda;
        self.singular = lambda == 0.0 && !self.has_dirichlet;
    }

    pub fn lambda(&self) -> Real {
        self.lambda
    }

    /// ∇·(β∇x) with the Dirichlet boundary values (the affine operator, without λ).
    pub fn apply_laplacian(&mut self, comm: &Comm, x: &[Real]) -> Vec<Real> {
        let mut out = self.apply(comm, x);
        let lambda = self.lambda;
        for (o, v) in out.iter_mut().zip(x) {
            *o -= lambda * v;
        }
        for &(i, c) in &self.lift {
            out[i as usize] += c;
        }
        out
    }

    /// (A x) on owned cells, without the Dirichlet lifting (for tests and flux sums).
    pub fn apply(&mut self, comm: &Comm, x: &[Real]) -> Vec<Real> {
        let n = self.n_own();
        let lev = &mut self.levels[0];
        lev.x[..n].copy_from_slice(x);
        lev.b.iter_mut().for_each(|v| *v = 0.0);
        lev.residual(comm);
        lev.r[..n].iter().map(|v| -v).collect()
    }
}
