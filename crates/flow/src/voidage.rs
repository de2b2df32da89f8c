//! The volume-averaged (meso-scale) form of the equations, seed eqs. 9–10
//! (Anderson & Jackson 1967; the two-way Euler/Lagrange model of Esteghamatian, Rahmani & Wachs 2017):
//!
//!   ∂ε/∂t + ∇·(ε u) = 0,
//!   ∂(ε u)/∂t + ∇·(ε u ⊗ u) = −ε ∇p + ε ν ∇²u + ε a + F_pf/ρ,
//!
//! with ε the fluid fraction (voidage). It is a variant of the same step, not a
//! second solver: with a voidage set (`Flow::set_voidage`),
//! - the MAC and final projections enforce ∇·(ε_f u_f) = −(εⁿ⁺¹ − εⁿ)/Δt: the
//!   pressure equation ∇·(ε_f ∇φ) = (∇·(ε_f u_f*) + ∂ε/∂t)/Δt is the multigrid's
//!   β = ε case, and the face correction u_f = u_f* − Δt ∇φ is unchanged (ε
//!   divides out of ε∇p), so the projected ε-divergence is again the multigrid
//!   residual;
//! - the advection is conservative in εu: (εu)* = εⁿuⁿ − Δt ∇·(ε_f u_f u),
//!   u* = (εu)*/εⁿ⁺¹;
//! - the viscous term is ε ν ∇²u, i.e. ν∇²u after division by ε (the τ·∇ε part
//!   of ∇·(ετ) is dropped, the usual choice for smooth ε: "model B" stresses);
//! - the drag F_pf enters through the `accelerate` hook, as every coupling force.
//!
//! Face values are those of the multigrid's stencil, ε_f = harmonic mean of the
//! two cells (the boundary face takes its cell's), so that ε = 1 gives the plain
//! solver bit for bit. An inlet face takes ε_f = 1 (`superficial_inlets`): the
//! velocity an inlet prescribes is the superficial one, the flux ε_f u_f through
//! it u_in whatever the grains next to it (a distributor under a bed: the flux
//! in is the set u_in A, and the interstitial velocity above it u_in/ε). After an adapt the voidage is dropped (the tree changed);
//! the coupling sets it again on the new cells.
//!
//! This file holds the field ε (cells, faces, the step's start) and the mass
//! defect ∇·(ε_f u_f) + (εⁿ⁺¹ − εⁿ)/Δt; `meso` sets it on a flow.

use super::boundary::{Boundaries, Wall};
use super::operators::FlowMesh;
use math::{Real, Vec3};
use multigrid::stencil::harmonic;
use parallel::Comm;

/// The fluid fraction on the cells (local: owned, then ghosts) and faces.
#[derive(Clone, Debug)]
pub struct Voidage {
    pub eps: Vec<Real>,
    /// ε at the start of the step (the time derivative's other end)
    pub eps_old: Vec<Real>,
    pub face: Vec<Real>,
    pub bface: Vec<Real>,
}

/// Why a voidage cannot be used.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum VoidageError {
    #[error(
        "voidage {value} at the cell centred at {cell:?}: the fluid fraction must lie in (0, 1]"
    )]
    Range { value: Real, cell: Vec3 },
    #[error("voidage given on {given} cells, the rank owns {owned}")]
    Length { given: usize, owned: usize },
}

impl Voidage {
    /// ε from its owned values `eps_own` on `mesh` (checked, exchanged to the
    /// ghosts, harmonic means on the faces); the start of the step is `previous`'s
    /// ε, or this one the first time.
    pub fn new(
        comm: &Comm,
        mesh: &FlowMesh,
        eps_own: &[Real],
        previous: Option<&Voidage>,
    ) -> Result<Voidage, VoidageError> {
        let n = mesh.n_own();
        if eps_own.len() != n {
            return Err(VoidageError::Length {
                given: eps_own.len(),
                owned: n,
            });
        }
        if let Some(i) = eps_own.iter().position(|&e| !(e > 0.0 && e <= 1.0)) {
            return Err(VoidageError::Range {
                value: eps_own[i],
                cell: mesh.centre(i),
            });
        }
        let mut eps = eps_own.to_vec();
        eps.resize(mesh.n_local(), 1.0);
        mesh.exchange(comm, &mut eps, 1);
        let face: Vec<Real> = mesh
            .faces
            .iter()
            .map(|f| harmonic(eps[f.lo as usize], eps[f.hi as usize]))
            .collect();
        let bface: Vec<Real> = mesh.bfaces.iter().map(|b| eps[b.cell as usize]).collect();
        let eps_old = match previous {
            Some(v) => v.eps.clone(),
            None => eps.clone(),
        };
        Ok(Voidage {
            eps,
            eps_old,
            face,
            bface,
        })
    }

    /// ε_f = 1 on the faces of the inlet sides of `bc` (see the module text).
    pub fn superficial_inlets(mut self, mesh: &FlowMesh, bc: &Boundaries) -> Voidage {
        for (e, b) in self.bface.iter_mut().zip(&mesh.bfaces) {
            if matches!(
                bc.sides[b.face as usize],
                Wall::Inlet { .. } | Wall::ParabolicInlet { .. }
            ) {
                *e = 1.0;
            }
        }
        self
    }

    /// The mass defect of face velocities `uf`, `ubf` over `dt` on owned cells:
    /// ∇·(ε_f u_f) + (ε − ε_old)/dt.
    pub fn mass_defect(&self, mesh: &FlowMesh, uf: &[Real], ubf: &[Real], dt: Real) -> Vec<Real> {
        let wf: Vec<Real> = uf.iter().zip(&self.face).map(|(u, e)| e * u).collect();
        let wbf: Vec<Real> = ubf.iter().zip(&self.bface).map(|(u, e)| e * u).collect();
        let div = mesh.divergence(&wf, &wbf);
        div.iter()
            .enumerate()
            .map(|(i, d)| d + (self.eps[i] - self.eps_old[i]) / dt)
            .collect()
    }
}
