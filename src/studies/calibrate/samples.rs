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

use super::array::ArrayResult;
use calibrate::Sample;
use math::{vec3, Real};
use std::f64::consts::PI;
use twel::{DragLaw, Fluid};

/// The samples of array `run` (its last step), or why a sphere gives none.
pub fn of_array(
    run: u32,
    r: &ArrayResult,
    law: DragLaw,
    fluid: &Fluid,
    d: Real,
) -> Result<Vec<Sample>, String> {
    let vp = PI * d * d * d / 6.0;
    let area = 0.25 * PI * d * d;
    let mut out = Vec::with_capacity(r.spheres.len());
    for (p, s) in r.spheres.iter().enumerate() {
        let eps = s[6];
        let w = [s[7], s[8], s[9]];
        let dr = law
            .drag(fluid, d, eps, w)
            .map_err(|e| format!("array {run}, sphere {p}: {e}"))?;
        let wn = vec3::norm(w);
        if !(wn > 0.0) {
            return Err(format!(
                "array {run}, sphere {p}: no slip at the sphere (u_p = 0)"
            ));
        }
        let fd = [s[3] - fluid.density * r.body_force * vp, s[4], s[5]];
        let along = vec3::dot(fd, w) / wn;
        let c_d = along / (0.5 * fluid.density * area * (eps * wn).powi(2));
        out.push(Sample {
            run,
            particle: p as u32,
            step: r.steps,
            t: r.t,
            re: dr.re,
            eps,
            c_bar: dr.coefficient(),
            c_d,
        });
    }
    Ok(out)
}
