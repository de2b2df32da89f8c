//! `DlmfdParams::rigid_faces`: every interior face whose centre x_k lies inside a
//! particle gets the acceleration that brings it to the rigid velocity W(x_k) at
//! the end of the step, were the pressure to stay pⁿ:
//!
//!   u_k = ū_k + Δt (a + af_k − ∂pⁿ/∂n) = W_a(x_k),  ū_k the face value of u**
//!
//! (the projection then changes u_k only by −Δt ∂(pⁿ⁺¹ − pⁿ)/∂n, which vanishes in
//! steady flow; the face forcing of Breugem 2012 §2.2 applied on the MAC faces).
//! The cells keep their exact forcing (`ac` is taken against the faces' cell
//! average after this) and the force stays the multipliers' sum; what changes is
//! the MAC field the projection and the advection see: the body is held on every
//! face it covers, where the face mean of the cell forcing leaves the faces of the
//! cells cut by the surface half forced. As for the interior points
//! (`stencil.rs`), a face centre is taken about the particle's nearest periodic
//! image (`nearby`, `images`), so a particle straddling a periodic side holds
//! its faces on both sides.

use super::images::Images;
use super::nearby::Nearby;
use super::particle::Particle;
use flow::HookState;
use math::vec3::sub;
use math::{Real, Vec3};
use rayon::prelude::*;

/// Set `af` on the faces inside `parts` (see the module notes): `at` holds u**
/// and dt, `body` is the body force and `gp` the face gradient of pⁿ; the
/// particles stand at the periodic images of `images`.
pub(crate) fn hold_faces(
    at: &HookState,
    body: Vec3,
    gp: &[Real],
    (parts, images): (&[Particle], Images),
    af: &mut [Real],
) {
    let (mesh, dt, u) = (at.mesh, at.dt, at.u);
    let near = Nearby::with_images(parts, images);
    af.par_iter_mut().enumerate().for_each(|(k, a_k)| {
        let face = &mesh.faces[k];
        let (lo, hi, a) = (face.lo as usize, face.hi as usize, mesh.axis(k));
        // the face's centre: that of the finer cell's side
        let x = if mesh.h(hi) < mesh.h(lo) {
            mesh.side_centre(hi, 2 * a)
        } else {
            mesh.side_centre(lo, 2 * a + 1)
        };
        let inside = near.first(x, |q, y| {
            let r = sub(y, q.centre);
            let b = q.bounding_radius();
            r[0] * r[0] + r[1] * r[1] + r[2] * r[2] < b * b && q.signed_distance(y) < 0.0
        });
        if let Some(q) = inside.map(|i| &parts[i]) {
            let w = q.rigid_velocity(near.images().near(q.centre, x))[a];
            *a_k = (w - mesh.value_at(k, &u[a])) / dt - body[a] + gp[k];
        }
    });
}
