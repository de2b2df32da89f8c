//! The `predict` stage: face velocities at t + dt/2 by the Bell–Colella–Glaz
//! upwind Taylor extrapolation (Bell, Colella & Glaz 1989; Popinet 2003 §3.2):
//! from the upwind cell of face k along axis a,
//!
//!   u_f = u + (s h/2 − dt uₙ/2) ∂ₐu − (dt/2) Σ_{t≠a} u_t ∂_t u + (dt/2) g
//!
//! (s = ±1 the side, uₙ the face's normal velocity, g the old pressure and body
//! acceleration as source), with limited gradients, and at a level change the
//! transverse offset of the finer face's centre. The same states give the
//! advected values of the `advect` stage.

use crate::operators::FlowMesh;
use crate::solver::Flow;
use math::Real;
use multigrid::Side;
use parallel::Comm;
use rayon::prelude::*;

/// The BCG state of one velocity component on the faces.
pub(super) struct Upwind<'a> {
    mesh: &'a FlowMesh,
    dt: Real,
    /// the cell velocity (all three components: the transverse terms)
    u: &'a [Vec<Real>; 3],
    /// the component, its limited gradients and its source
    c: usize,
    grad: &'a [[Real; 3]],
    src: &'a [Real],
}

impl Upwind<'_> {
    /// The state on face `k`, upwinded by the face velocity `un`.
    pub(super) fn state(&self, k: usize, un: Real) -> Real {
        let (mesh, dt, u, c) = (self.mesh, self.dt, self.u, self.c);
        let f = &mesh.faces[k];
        let a = mesh.axis(k);
        let extrapolate = |up: usize, other: usize, s: Real| {
            let h = mesh.h(up);
            let gr = &self.grad[up];
            let mut v = u[c][up] + (s * 0.5 * h - 0.5 * dt * un) * gr[a] + 0.5 * dt * self.src[up];
            for t in 0..3 {
                if t != a {
                    v -= 0.5 * dt * u[t][up] * gr[t];
                    if mesh.level[up] < mesh.level[other] {
                        v += (mesh.centre(other)[t] - mesh.centre(up)[t]) * gr[t];
                    }
                }
            }
            v
        };
        let (lo, hi) = (f.lo as usize, f.hi as usize);
        if un > 0.0 {
            extrapolate(lo, hi, 1.0)
        } else if un < 0.0 {
            extrapolate(hi, lo, -1.0)
        } else {
            0.5 * (extrapolate(lo, hi, 1.0) + extrapolate(hi, lo, -1.0))
        }
    }
}

impl Flow {
    /// The `predict` stage: the BCG face velocities on the interior faces, and the
    /// boundary faces' interpolated ones.
    pub(super) fn predict(&self, grads: &[Vec<[Real; 3]>], dt: Real) -> (Vec<Real>, Vec<Real>) {
        let m = &self.mesh;
        let up = self.upwinds(grads, dt);
        let pf: Vec<Real> = (0..m.faces.len())
            .into_par_iter()
            .map(|k| {
                let a = m.axis(k);
                let un = m.value_at(k, &self.u[a]);
                up[a].state(k, un)
            })
            .collect();
        let (_, pbf) = self.interpolate_faces(&self.u, 0.0);
        (pf, pbf)
    }

    /// The BCG states of the three components of the cell velocity, from their
    /// limited gradients `grads` and the sources g.
    pub(super) fn upwinds<'a>(&'a self, grads: &'a [Vec<[Real; 3]>], dt: Real) -> [Upwind<'a>; 3] {
        std::array::from_fn(|c| Upwind {
            mesh: &self.mesh,
            dt,
            u: &self.u,
            c,
            grad: &grads[c],
            src: &self.g[c],
        })
    }

    /// Limited gradients of each velocity component on owned cells, with ghosts.
    pub(super) fn gradients(&self, comm: &Comm, u: &[Vec<Real>; 3]) -> Vec<Vec<[Real; 3]>> {
        (0..3)
            .map(|c| {
                let own = self.mesh.limited_gradient(&u[c], self.wall_value(c));
                let mut flat = vec![0.0; 3 * self.mesh.n_local()];
                for (i, g) in own.iter().enumerate() {
                    flat[3 * i..3 * i + 3].copy_from_slice(g);
                }
                self.mesh.exchange(comm, &mut flat, 3);
                flat.chunks(3).map(|v| [v[0], v[1], v[2]]).collect()
            })
            .collect()
    }

    /// The velocity component `c` a wall imposes on side `side` of cell i, if any.
    fn wall_value(&self, c: usize) -> impl Fn(usize, usize) -> Option<Real> + Sync + '_ {
        move |i, side| match self.bc.velocity_at(side, c, self.mesh.side_centre(i, side)) {
            (Side::Dirichlet, v) => Some(v),
            _ => None,
        }
    }
}
