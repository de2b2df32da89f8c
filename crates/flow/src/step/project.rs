//! The projections (Chorin 1968; the MAC projection of Bell, Colella & Glaz 1989;
//! Popinet 2003 §3): the face velocities are made divergence-free,
//!
//!   ∇·(ε_f ∇φ) = (∇·(ε_f u_f*) + ∂ε/∂t)/dt,   u_f = u_f* − dt ∇φ
//!
//! (ε = 1 without a voidage), by the multigrid. The `mac` stage projects the
//! predicted face velocities with the potential φ_mac; the final `project` stage
//! the face velocities of u** with φ = pⁿ⁺¹, and then moves the cells by the cell
//! average of the face accelerations, u = u** + dt C(a + a_f − ∇p) (+ dt a_c, the
//! hooks' own cell part): an approximate projection for the cells, exact for the
//! faces. The mass defect and its L2 norm are the step's divergence figures.

use crate::error::FlowError;
use crate::solver::Flow;
use math::Real;
use multigrid::Side;
use parallel::{reduce, Comm};

impl Flow {
    /// The `mac` stage: the MAC projection of the predicted face velocities.
    pub(super) fn mac(
        &mut self,
        comm: &Comm,
        pf: &mut [Real],
        pbf: &mut [Real],
        dt: Real,
    ) -> Result<usize, FlowError> {
        self.project_faces(comm, pf, pbf, dt, true)
    }

    /// Project face velocities `uf`, `ubf` (pressure warm-started in `p` or
    /// `phi_mac`); returns the multigrid cycles.
    pub(crate) fn project_faces(
        &mut self,
        comm: &Comm,
        uf: &mut [Real],
        ubf: &mut [Real],
        dt: Real,
        mac: bool,
    ) -> Result<usize, FlowError> {
        let n = self.n_own();
        let div = self.mass_defect(uf, ubf, dt);
        let rhs: Vec<Real> = div.iter().map(|d| d / dt).collect();
        let phi = if mac { &mut self.phi_mac } else { &mut self.p };
        let (step, time) = (self.step, self.t);
        let mg = &mut self.solvers[self.pressure].1;
        mg.set_lambda(0.0);
        mg.set_boundary_values(None);
        let st = mg
            .solve(comm, &rhs, &mut phi[..n])
            .map_err(|e| FlowError::Solver {
                step,
                time,
                solve: if mac { "MAC projection" } else { "projection" },
                source: e,
            })?;
        self.mesh.exchange(comm, phi, 1);
        let gp = self.mesh.face_gradient(phi);
        for (v, g) in uf.iter_mut().zip(&gp) {
            *v -= dt * g;
        }
        for (b, bf) in self.mesh.bfaces.iter().enumerate() {
            if self.bc.pressure(bf.face as usize) == Side::Dirichlet {
                // the multigrid's own wall stencil, p = 0 on the side
                ubf[b] -= dt * self.mesh.wall_axis_gradient(b, phi, 0.0);
            }
        }
        Ok(st.cycles)
    }

    /// The final projection (the `project` stage): face velocities
    /// divergence-free, cell velocities corrected by the cell average of the face
    /// accelerations when `update_cells`.
    pub(crate) fn project(
        &mut self,
        comm: &Comm,
        dt: Real,
        update_cells: bool,
    ) -> Result<usize, FlowError> {
        let mut uf = std::mem::take(&mut self.uf);
        let mut ubf = std::mem::take(&mut self.ubf);
        let cycles = self.project_faces(comm, &mut uf, &mut ubf, dt, false)?;
        self.uf = uf;
        self.ubf = ubf;
        let g = self.cell_acceleration();
        let n = self.n_own();
        for c in 0..3 {
            self.g[c][..n].copy_from_slice(&g[c]);
            if update_cells {
                for i in 0..n {
                    self.u[c][i] += dt * g[c][i];
                }
                if !self.hook_ac[c].is_empty() {
                    for i in 0..n {
                        self.u[c][i] += dt * self.hook_ac[c][i];
                    }
                }
            }
        }
        for c in 0..3 {
            self.mesh.exchange(comm, &mut self.g[c], 1);
            self.mesh.exchange(comm, &mut self.u[c], 1);
        }
        Ok(cycles)
    }

    /// g = C(a + a_f − ∇p) on the owned cells: the cell average of the body force,
    /// the hooks' face accelerations and the pressure gradient (a boundary face
    /// counts on a Dirichlet-pressure side only).
    fn cell_acceleration(&self) -> [Vec<Real>; 3] {
        let m = &self.mesh;
        let a = self.params.body_force;
        let gp = m.face_gradient(&self.p);
        let hook = |v: &[Real], k: usize| v.get(k).copied().unwrap_or(0.0);
        let gf: Vec<Real> = (0..m.faces.len())
            .map(|k| a[m.axis(k)] + hook(&self.hook_af, k) - gp[k])
            .collect();
        let gbf: Vec<Real> = m
            .bfaces
            .iter()
            .enumerate()
            .map(|(b, bf)| {
                let ax = bf.face as usize / 2;
                if self.bc.pressure(bf.face as usize) == Side::Dirichlet {
                    a[ax] + hook(&self.hook_abf, b) - m.wall_axis_gradient(b, &self.p, 0.0)
                } else {
                    Real::NAN
                }
            })
            .collect();
        m.centred(&gf, &gbf)
    }

    /// The mass defect of face velocities `uf`, `ubf` over `dt` on owned cells:
    /// ∇·(ε_f u_f) + (ε − ε_old)/dt with a voidage, ∇·u_f without.
    pub fn mass_defect(&self, uf: &[Real], ubf: &[Real], dt: Real) -> Vec<Real> {
        match &self.voidage {
            None => self.mesh.divergence(uf, ubf),
            Some(v) => v.mass_defect(&self.mesh, uf, ubf, dt),
        }
    }

    /// The mass defect of the flow's own face velocities.
    pub(super) fn mass_defect_now(&self, dt: Real) -> Vec<Real> {
        self.mass_defect(&self.uf, &self.ubf, dt)
    }

    /// ‖d‖₂ = (Σ V_i d_i²)^½ over the owned cells of all ranks.
    pub(super) fn divergence_norm(&self, comm: &Comm, d: &[Real]) -> Real {
        let m = &self.mesh;
        reduce::sum_by(comm, self.n_own(), |i| m.volume(i) * d[i] * d[i]).sqrt()
    }
}
