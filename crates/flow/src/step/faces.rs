//! Face values of the cell velocity: the normal velocity on an interior face is
//! the interpolation of its two cells' values (`FlowMesh::value_at`, the
//! multigrid's stencil at a level change), on a boundary face the side's own
//! normal velocity where one is imposed, else the cell's; plus dt·a for the body
//! force a (as in Basilisk's `centered.h`, Popinet 2009). And the ghost values of a
//! cell field.

use crate::solver::Flow;
use math::Real;
use parallel::Comm;

impl Flow {
    /// Face normal velocities interpolated from cell velocities `u`, plus dt·a.
    pub(crate) fn interpolate_faces(&self, u: &[Vec<Real>; 3], dt: Real) -> (Vec<Real>, Vec<Real>) {
        let m = &self.mesh;
        let a = self.params.body_force;
        let uf: Vec<Real> = (0..m.faces.len())
            .map(|k| m.value_at(k, &u[m.axis(k)]) + dt * a[m.axis(k)])
            .collect();
        let ubf: Vec<Real> = m
            .bfaces
            .iter()
            .map(|b| {
                let ax = b.face as usize / 2;
                let x = m.side_centre(b.cell as usize, b.face as usize);
                match self.bc.normal_velocity_at(b.face as usize, x) {
                    Some(v) => v,
                    None => u[ax][b.cell as usize] + dt * a[ax],
                }
            })
            .collect();
        (uf, ubf)
    }

    /// The ghost values of the three components of `u` from their owners.
    pub(super) fn exchange_velocity(&self, comm: &Comm, u: &mut [Vec<Real>; 3]) {
        for c in u.iter_mut() {
            self.mesh.exchange(comm, c, 1);
        }
    }
}
