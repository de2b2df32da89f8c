//! The fluid's side of the drag as the flow's `accelerate` hook: the force
//! density f on the cells (what the grains give the fluid, −Σ_p F_d K_p in model
//! A) becomes the acceleration of the volume-averaged momentum equation,
//!
//!   ∂(εu)/∂t + … = … + f/ρ_f   ⇒   a = f/(ρ_f ε)   on u
//!
//! (`flow::voidage`: the step advances u = (εu)/ε, so the force per unit
//! volume of mixture enters u divided by ρ_f ε). The cells are forced exactly
//! by a: the faces take the face values of a (zero on a side that imposes the
//! normal velocity), and the cells the remainder a − C(a_f) after the cell
//! average C the projection takes (`Hooks::accelerate_predicted`), so Σ_c ρ_f ε_c V_c a_c = Σ_c V_c f_c:
//! the fluid's momentum gains exactly what the grains lose.

use flow::{Boundaries, FlowError, HookState, Hooks};
use math::Real;
use multigrid::Side;

/// The cell accelerations a (local: owned, then ghosts) of one step.
pub struct DragHook<'a> {
    pub accel: &'a [Vec<Real>; 3],
    pub bc: Boundaries,
}

impl Hooks for DragHook<'_> {
    type Error = FlowError;

    fn accelerate_predicted(
        &mut self,
        at: &HookState,
        af: &mut [Real],
        abf: &mut [Real],
        ac: &mut [Vec<Real>; 3],
    ) -> Result<(), FlowError> {
        let m = at.mesh;
        for k in 0..m.faces.len() {
            af[k] = m.value_at(k, &self.accel[m.axis(k)]);
        }
        for (b, bf) in m.bfaces.iter().enumerate() {
            let x = m.side_centre(bf.cell as usize, bf.face as usize);
            abf[b] = match self.bc.normal_velocity_at(bf.face as usize, x) {
                Some(_) => 0.0,
                None => self.accel[bf.face as usize / 2][bf.cell as usize],
            };
        }
        // the cell average the projection takes (`flow`'s cell acceleration):
        // a boundary face counts on a Dirichlet-pressure side only
        let seen: Vec<Real> = m
            .bfaces
            .iter()
            .zip(abf.iter())
            .map(|(bf, &v)| {
                if self.bc.pressure(bf.face as usize) == Side::Dirichlet {
                    v
                } else {
                    Real::NAN
                }
            })
            .collect();
        let c = m.centred(af, &seen);
        for a in 0..3 {
            for (i, v) in ac[a].iter_mut().enumerate() {
                *v = self.accel[a][i] - c[a][i];
            }
        }
        Ok(())
    }
}
