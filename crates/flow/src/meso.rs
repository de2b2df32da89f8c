//! The volume-averaged form set on a flow (seed eqs. 9–10, see `voidage`): with ε
//! given, the pressure equation of both projections becomes
//!
//!   ∇·(ε_f ∇φ) = (∇·(ε_f u_f*) + ∂ε/∂t)/Δt,
//!
//! the multigrid's β = ε case (Anderson & Jackson 1967; the harmonic face means of
//! the multigrid's stencil, Popinet 2003). The first time, the face velocities are
//! projected at once so that the first step already meets ∇·(ε_f u_f) = 0.

use super::error::FlowError;
use super::solver::Flow;
use super::voidage::Voidage;
use math::{Real, Vec3};
use multigrid::{Multigrid, Params, Problem};
use parallel::Comm;

impl Flow {
    /// Set the fluid fraction ε on the owned cells (at the end of the coming step;
    /// the previous one, or this one the first time, is the start). Rebuilds the
    /// pressure hierarchy with β = ε.
    pub fn set_voidage(&mut self, comm: &Comm, eps_own: &[Real]) -> Result<(), FlowError> {
        let voidage = Voidage::new(comm, &self.mesh, eps_own, self.voidage.as_ref())?
            .superficial_inlets(&self.mesh, &self.bc);
        self.set_voidage_pressure(comm, &voidage.eps);
        let first = self.voidage.is_none();
        self.voidage = Some(voidage);
        if first {
            self.project_first_voidage(comm)?;
        }
        Ok(())
    }

    /// The pressure hierarchy with β = ε at the cell centres (the stencil takes
    /// the harmonic mean on faces, as `Voidage::new` does). A coarse level's
    /// cell takes the ε of the leaf at its centre, which another rank may own:
    /// β reads the ε of every leaf (gathered in the tree's order), so each
    /// level has the same rows on any number of ranks, bit for bit.
    fn set_voidage_pressure(&mut self, comm: &Comm, eps: &[Real]) {
        let n = self.mesh.n_own();
        let all = comm.allgatherv(&eps[..n]);
        let tree = &self.tree;
        let beta = |x: Vec3| -> Real {
            tree.domain()
                .locate(x)
                .map(|p| tree.leaf_at(p))
                .and_then(|g| all.get(g).copied())
                .unwrap_or(1.0)
        };
        let sides = std::array::from_fn(|f| self.bc.pressure(f));
        let problem = Problem {
            beta: &beta,
            lambda: 0.0,
            sides,
            boundary_value: None,
        };
        let mgp = Params {
            tolerance: self.params.tolerance,
            ..Params::default()
        };
        let mg = Multigrid::new(comm, &self.tree, &self.part, &problem, mgp);
        self.set_pressure_solver(sides, mg);
    }

    /// The face velocities meet ∇·(ε_f u_f) = 0 from the start, so the first time
    /// step sees the speed-up through dense regions (the MAC potential is kept).
    fn project_first_voidage(&mut self, comm: &Comm) -> Result<(), FlowError> {
        let mut uf = std::mem::take(&mut self.uf);
        let mut ubf = std::mem::take(&mut self.ubf);
        let saved = self.phi_mac.clone();
        let done = self.project_faces(comm, &mut uf, &mut ubf, 1.0, true);
        self.phi_mac = saved;
        self.uf = uf;
        self.ubf = ubf;
        done.map(|_| ())
    }
}
