//! A finished array's spheres as samples of the drag against the closure
//! (Esteghamatian, Rahmani & Wachs 2017, §3): at each sphere p, at rest, the
//! meso model would see the interstitial slip w = u_p and the fluid fraction
//! ε_p (`calibrate::filter`), hence the closure's
//!
//!   Re_p = ρ_f ε_p |w| d / μ,   C̄_d = 24 F̂(Re_p, ε_p) / Re_p     (`twel::closure`),
//!
//! while the resolved run gives the total force F (the multiplier sum). The
//! closure is a "model A" drag (the force other than the mean pressure
//! gradient's −V_p ∇p = ρ_f f V_p x̂), so the resolved drag is
//! F_d = F − ρ_f f V_p x̂, and along the slip, on the closure's normalisation,
//!
//!   C_d = (F_d · ŵ) / (½ ρ_f (π d²/4) (ε_p |w|)²).
//!
//! A free run gives these at every sample of every sphere, its slip then
//! w = u_p − U_p with U_p the sphere's velocity.

use super::result::ArrayResult;
use calibrate::Sample;
use math::{vec3, Real, Vec3};
use std::f64::consts::PI;
use twel::{DragLaw, Fluid};

/// One sample from the resolved force `f`, the filtered ε_p and u_p and the
/// sphere's velocity `v`.
#[allow(clippy::too_many_arguments)]
fn one(
    (run, particle, step, t): (u32, u32, u64, Real),
    f: Vec3,
    eps: Real,
    u: Vec3,
    v: Vec3,
    body_force: Real,
    law: DragLaw,
    fluid: &Fluid,
    d: Real,
) -> Result<Sample, String> {
    let vp = PI * d * d * d / 6.0;
    let area = 0.25 * PI * d * d;
    let w: Vec3 = std::array::from_fn(|a| u[a] - v[a]);
    let dr = law
        .drag(fluid, d, eps, w)
        .map_err(|e| format!("array {run}, sphere {particle}, step {step}: {e}"))?;
    let wn = vec3::norm(w);
    if !(wn > 0.0) {
        return Err(format!(
            "array {run}, sphere {particle}, step {step}: no slip at the sphere (u_p = U_p)"
        ));
    }
    let fd = [f[0] - fluid.density * body_force * vp, f[1], f[2]];
    let along = vec3::dot(fd, w) / wn;
    Ok(Sample {
        run,
        particle,
        step,
        t,
        re: dr.re,
        eps,
        c_bar: dr.coefficient(),
        c_d: along / (0.5 * fluid.density * area * (eps * wn).powi(2)),
    })
}

/// The samples of array `run`: a fixed one's spheres at its last step, a free
/// one's every sample.
pub fn of_array(
    run: u32,
    r: &ArrayResult,
    law: DragLaw,
    fluid: &Fluid,
    d: Real,
) -> Result<Vec<Sample>, String> {
    let f = r.body_force;
    if !r.sampled.is_empty() {
        return r
            .sampled
            .iter()
            .map(|s| {
                let key = (run, s[2] as u32, s[0] as u64, s[1]);
                let v3 = |i: usize| [s[i], s[i + 1], s[i + 2]];
                one(key, v3(3), s[6], v3(7), v3(10), f, law, fluid, d)
            })
            .collect();
    }
    r.spheres
        .iter()
        .enumerate()
        .map(|(p, s)| {
            let key = (run, p as u32, r.steps, r.t);
            let v3 = |i: usize| [s[i], s[i + 1], s[i + 2]];
            one(key, v3(3), s[6], v3(7), [0.0; 3], f, law, fluid, d)
        })
        .collect()
}
