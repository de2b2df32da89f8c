//! The state of the fluid for the incremental-pressure projection method of the
//! incompressible Navier–Stokes equations on the tree, cell-centred (collocated)
//! with MAC face velocities, in the manner of Basilisk's `navier-stokes/centered.h`
//! (Popinet 2003, 2009):
//!
//!   ∂u/∂t + ∇·(u⊗u) = −∇p + ν∇²u + a,   ∇·u = 0.
//!
//! `Flow` holds u, p, g = a − ∇p at the cells, the normal velocities u_f on the
//! faces, the MAC potential, and the multigrid hierarchies of the pressure
//! (∇²φ = ∇·u_f/Δt) and of the Helmholtz problems of the viscous step
//! ((1 − ν Δt/2 ∇²) u = r, one per distinct set of side conditions); the settings
//! (`FlowParams`) and the figures of a step (`StepStats`). The step itself is in
//! `step`, its start in `start`.

use super::boundary::Boundaries;
use super::operators::FlowMesh;
use super::voidage::Voidage;
use math::Stages;
use math::{Real, Vec3, FACES};
use multigrid::{Multigrid, Side};
use octree::Tree;
use parallel::Partition;

/// Physical and numerical settings.
#[derive(Clone, Debug, serde::Serialize)]
pub struct FlowParams {
    /// kinematic viscosity (m²/s)
    pub nu: Real,
    /// CFL number on the face velocities
    pub cfl: Real,
    /// dt ≤ viscous_limit · h²/ν (0: no limit; the viscous step is implicit)
    pub viscous_limit: Real,
    pub dt_max: Real,
    /// a fixed time step instead of the adaptive one (checked against the limits)
    pub fixed_dt: Option<Real>,
    /// body force per unit mass (m/s²)
    pub body_force: Vec3,
    /// relative residual of the pressure and viscous solves
    pub tolerance: Real,
    /// a step whose CFL number (dt·|u_f|/h on the advecting faces) passes this
    /// stops the run
    pub cfl_limit: Real,
    /// largest ratio of a time step to the previous one
    pub dt_growth: Real,
}

impl Default for FlowParams {
    fn default() -> Self {
        FlowParams {
            nu: 0.0,
            cfl: 0.8,
            viscous_limit: 0.0,
            dt_max: Real::INFINITY,
            fixed_dt: None,
            body_force: [0.0; 3],
            tolerance: 1e-9,
            cfl_limit: 1.5,
            dt_growth: 1.1,
        }
    }
}

/// Figures of one step.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct StepStats {
    pub dt: Real,
    pub cfl: Real,
    pub mac_cycles: usize,
    pub projection_cycles: usize,
    pub viscous_cycles: usize,
    /// ‖∇·u_f‖₂ after the projection, and before it
    pub divergence_after: Real,
    pub divergence_before: Real,
    pub max_divergence: Real,
}

/// The multigrid hierarchies, each with the side conditions it was built for.
pub(crate) type Hierarchies = Vec<([Side; FACES], Multigrid)>;

/// The fluid: velocity, pressure and face velocities on one tree.
pub struct Flow {
    pub tree: Tree,
    pub part: Partition,
    pub mesh: FlowMesh,
    pub bc: Boundaries,
    pub params: FlowParams,
    /// cell velocity (local arrays: owned, then ghosts)
    pub u: [Vec<Real>; 3],
    pub p: Vec<Real>,
    pub phi_mac: Vec<Real>,
    /// pressure + body acceleration at cells
    pub g: [Vec<Real>; 3],
    /// normal velocity on interior and boundary faces
    pub uf: Vec<Real>,
    pub ubf: Vec<Real>,
    pub t: Real,
    pub step: u64,
    pub stages: Stages,
    pub last: StepStats,
    /// the fluid fraction of the volume-averaged form, if set
    pub voidage: Option<Voidage>,
    /// the hooks' face accelerations of the current step (empty outside a step):
    /// the projection gives the cells their average with the pressure gradient's
    pub(crate) hook_af: Vec<Real>,
    pub(crate) hook_abf: Vec<Real>,
    /// the hooks' extra cell accelerations of this step (empty: none)
    pub(crate) hook_ac: [Vec<Real>; 3],
    /// interior faces whose advective fluxes a step keeps in `probed_flux` (a
    /// diagnostic's, e.g. a control-volume balance; empty: none kept)
    pub flux_probe: Vec<u32>,
    /// the last step's u_f u_c,face (per component c, the `advect` stage's flux,
    /// m²/s²) on the faces of `flux_probe`
    pub probed_flux: Vec<[Real; 3]>,
    pub(crate) solvers: Hierarchies,
    /// the hierarchy of the pressure, and of each velocity component
    pub(crate) pressure: usize,
    pub(crate) velocity: [usize; 3],
}

impl Flow {
    /// Use `mg` for the pressure (sides `sides`), in place of the shared hierarchy.
    pub(crate) fn set_pressure_solver(&mut self, sides: [Side; FACES], mg: Multigrid) {
        if self.velocity.contains(&self.pressure) {
            self.solvers.push((sides, mg));
            self.pressure = self.solvers.len() - 1;
        } else {
            self.solvers[self.pressure] = (sides, mg);
        }
    }

    /// The pressure hierarchy's finest rows by kind, on this rank.
    pub fn pressure_rows(&self) -> multigrid::Rows {
        self.solvers[self.pressure].1.rows()
    }

    /// Bytes of the multigrid hierarchies (pressure and viscous).
    pub fn solver_bytes(&self) -> usize {
        self.solvers.iter().map(|(_, m)| m.bytes()).sum()
    }

    /// Owned cells.
    pub fn n_own(&self) -> usize {
        self.mesh.n_own()
    }
}
