//! The Gaussian kernel as a diffusion on the tree (Sun & Xiao 2015, J. Comput.
//! Phys. 299:207 and Int. J. Multiphase Flow 72:233): a field φ (per unit
//! volume) spread by ∂φ/∂t = ∇²φ for a time τ becomes φ convolved with a
//! Gaussian of variance 2τ per axis; started from the bounding-cube field
//! (variance d²/12 per axis), τ = (σ² − d²/12)/2 gives the kernel the variance σ².
//!
//! Both schemes step Δτ = τ/n with L, the multigrid's conservative
//! finite-volume operator (zero-flux walls, periodic axes from the domain, any
//! partition; its fluxes telescope across level jumps), and update in flux form
//! φⁿ⁺¹ = φⁿ + Δτ L φ*: Σ V φ is kept to round-off, at walls, periodic sides and
//! rank boundaries, whatever else. On a uniform mesh the discrete second moment
//! grows by exactly 2Δτ per axis per step (Σ V x² Lφ = Σ V φ L x² and L x² = 2),
//! so the kernel's variance is the starting cube's, on the cells' centres, plus 2τ.
//!
//! - **implicit** (Sun & Xiao's): n steps, each (I − Δτ L) φ* = φⁿ by the
//!   multigrid (β = 1, λ = −1/Δτ). The symbol (1 + Δτ k²)⁻ⁿ against the
//!   Gaussian's e^(−τk²): the same variance, an excess kurtosis 3/n per axis and
//!   tails ∝ e^(−r/√Δτ); n ≥ 4 keeps it within 0.75 of a Gaussian's shape.
//! - **explicit**: φ* = φⁿ (forward Euler), with n = ⌈2τ max|L_ii|⌉ steps so
//!   that every cell keeps at least half of its own content each step
//!   (1 − Δτ|L_ii| ≥ ½): on a uniform mesh all weights are then positive and the
//!   field stays within its bounds. Per axis the excess kurtosis is
//!   (h² − 6Δτ)/(2τ) (cumulants of the three-point step add), 0.39 for
//!   σ = 1.5 d on cells of 1.25 d against the implicit 4 steps' 0.75, and the
//!   support is finite (n cells each way). A step is one product with L, not a
//!   solve: about a tenth of the implicit scheme's work at the same σ.

use super::super::error::ProjectionError;
use math::Real;
use multigrid::{Multigrid, Params, Problem, Side};
use octree::Tree;
use parallel::{Comm, Partition};

/// How the diffusion steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scheme {
    /// this many backward-Euler steps, each a multigrid solve
    Implicit(usize),
    /// forward-Euler steps, as many as keep each cell's own share ≥ ½
    Explicit,
}

/// A diffusion over τ, built for one tree and partition.
pub struct Diffusion {
    mg: Multigrid,
    dtau: Real,
    steps: usize,
    implicit: bool,
}

/// What the diffusions of a projection did.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct DiffusionStats {
    pub solves: usize,
    pub cycles: usize,
    /// largest relative residual a solve stopped at
    pub residual: Real,
    /// diffusion steps of either scheme (an implicit one is one solve)
    pub steps: usize,
}

impl Diffusion {
    pub fn new(
        comm: &Comm,
        tree: &Tree,
        part: &Partition,
        tau: Real,
        scheme: Scheme,
        tolerance: Real,
    ) -> Diffusion {
        let beta = |_: [Real; 3]| 1.0;
        let params = Params {
            tolerance,
            ..Params::default()
        };
        let build = |lambda: Real| {
            let problem = Problem {
                beta: &beta,
                lambda,
                sides: [Side::Neumann; 6],
                boundary_value: None,
            };
            Multigrid::new(comm, tree, part, &problem, params.clone())
        };
        match scheme {
            Scheme::Implicit(steps) => {
                let dtau = tau / steps as Real;
                Diffusion {
                    mg: build(-1.0 / dtau),
                    dtau,
                    steps,
                    implicit: true,
                }
            }
            Scheme::Explicit => {
                let mg = build(0.0);
                // the same count on every rank: the bound is a global maximum
                let steps = ((2.0 * tau * mg.diagonal_max()).ceil() as usize).max(1);
                Diffusion {
                    mg,
                    dtau: tau / steps as Real,
                    steps,
                    implicit: false,
                }
            }
        }
    }

    /// Spreads `phi` (owned cells) in place.
    pub fn apply(
        &mut self,
        comm: &Comm,
        phi: &mut [Real],
        stats: &mut DiffusionStats,
    ) -> Result<(), ProjectionError> {
        if !self.implicit {
            for _ in 0..self.steps {
                let lx = self.mg.apply(comm, phi);
                for (p, l) in phi.iter_mut().zip(&lx) {
                    *p += self.dtau * l;
                }
            }
            stats.steps += self.steps;
            return Ok(());
        }
        let lambda = -1.0 / self.dtau;
        for _ in 0..self.steps {
            let f: Vec<Real> = phi.iter().map(|p| lambda * p).collect();
            let mut x = phi.to_vec();
            let st = self.mg.solve(comm, &f, &mut x)?;
            stats.solves += 1;
            stats.cycles += st.cycles;
            if st.initial_residual > 0.0 {
                stats.residual = stats.residual.max(st.final_residual / st.initial_residual);
            }
            // the flux form: exact conservation whatever the solve left
            self.mg.set_lambda(0.0);
            let lx = self.mg.apply(comm, &x);
            self.mg.set_lambda(lambda);
            for (p, l) in phi.iter_mut().zip(&lx) {
                *p += self.dtau * l;
            }
        }
        stats.steps += self.steps;
        Ok(())
    }
}
