//! The figures of a bed of grains with fluid blown up through it, in the meso
//! model: what `min_fluidization` and `fluidized_bed` measure.
//!
//! - the pressure drop Δp = ρ_f (p_in − p_out) between the inlet (the floor
//!   the grains stand on) and the outflow, the flow's (kinematic,
//!   hydrodynamic) pressure averaged over each layer of cells and extrapolated
//!   linearly from the two layers next to each side, p_in = (3 p̄₀ − p̄₁)/2;
//! - the bed's buoyant weight per area, W = Σ_p (m_p − ρ_f V_p) |g| / A, which a
//!   fluidized bed carries: −Δp A = M_p (ρ_p − ρ_f) g/ρ_p (docs/validation.md
//!   §8; Kunii & Levenspiel 1991, ch. 3);
//! - the superficial inflow U: the inlet's velocity (an inlet face takes ε = 1,
//!   `flow::voidage`);
//! - the bed height H = 2 (z̄ − z_floor) (z̄ the grains' mean height: exact for
//!   a bed of uniform ε) and its mean ε = 1 − Σ V_p/(A H);
//! - the granular temperatures θ_x = ½ (var u_x + var u_y) (transverse) and
//!   θ_z = var u_z (vertical) of the grains' velocities;
//! - the horizontally averaged ε(z) of the cell layers;
//! - the grains' vertical momentum balance over a window [t₀, t₁], which says
//!   where the weight goes: with S = Σ_p (F_d − V_p∇p)_z the fluid's support
//!   (held constant over each fluid step, so ∫S dt is a sum) and P = Σ m_p w_p,
//!   the contacts' net force on the grains, the floor's alone since the
//!   grain pairs' cancel, is F_c = (P₁ − P₀)/(t₁ − t₀) − S̄ + W A; a steady
//!   bed has S̄ + F_c = W A, and Δp A = S̄ when the pressure read at the
//!   grains is the one the fluid feels (model A: −∫ε∇p = Σ F_d);
//! - Wen & Yu's (1966, AIChE J. 12:610) minimum fluidization velocity,
//!   Re_mf = √(33.7² + 0.0408 Ar) − 33.7, Ar = ρ_f (ρ_p − ρ_f) g d³/μ².
//!
//! Every sum is `parallel::reduce`'s order-independent one: the figures have
//! the same bits on any number of ranks.

use dem::Dem;
use flow::Flow;
use math::Real;
use parallel::{reduce, Comm};
use std::f64::consts::PI;

/// Wen & Yu's u_mf (m/s) of spheres of diameter `d` and density `rho_p` in a
/// fluid of density `rho_f` and viscosity `mu`, under gravity `g`.
pub fn wen_yu(rho_p: Real, rho_f: Real, mu: Real, d: Real, g: Real) -> Real {
    let ar = rho_f * (rho_p - rho_f) * g * d.powi(3) / (mu * mu);
    let re = (33.7_f64.powi(2) + 0.0408 * ar).sqrt() - 33.7;
    re * mu / (rho_f * d)
}

/// The horizontal layers of the flow's uniform cells: layer of each owned cell,
/// the layer count and the layer height.
pub struct Layers {
    of: Vec<usize>,
    pub n: usize,
    pub h: Real,
    pub z0: Real,
}

impl Layers {
    pub fn of(flow: &Flow) -> Layers {
        let d = flow.tree.domain();
        let n_own = flow.n_own();
        // uniform meso cells: the domain's volume over the tree's cells
        let h = (d.volume() / flow.tree.len() as Real).cbrt();
        let z0 = d.origin()[2];
        let n = (d.lengths()[2] / h).round() as usize;
        let of = (0..n_own)
            .map(|l| (((flow.mesh.centre(l)[2] - z0) / h).floor() as usize).min(n - 1))
            .collect();
        Layers { of, n, h, z0 }
    }

    /// The layer means of the owned-cell field `f` (every layer has the same
    /// number of equal cells).
    pub fn means(&self, comm: &Comm, f: &[Real]) -> Vec<Real> {
        let count: Vec<Real> = (0..self.n)
            .map(|k| reduce::sum_by(comm, self.of.len(), |l| (self.of[l] == k) as u8 as Real))
            .collect();
        (0..self.n)
            .map(|k| {
                reduce::sum_by(comm, self.of.len(), |l| {
                    if self.of[l] == k {
                        f[l]
                    } else {
                        0.0
                    }
                }) / count[k].max(1.0)
            })
            .collect()
    }

    /// The centre height of layer `k`.
    pub fn z(&self, k: usize) -> Real {
        self.z0 + (k as Real + 0.5) * self.h
    }
}

/// The fluid fraction of the owned cells (1 before the first meso step).
pub fn eps(flow: &Flow) -> Vec<Real> {
    let n = flow.n_own();
    match &flow.voidage {
        Some(v) => v.eps[..n].to_vec(),
        None => vec![1.0; n],
    }
}

/// Δp = ρ_f (p_in − p_out) (Pa), the layer means extrapolated to the sides.
pub fn pressure_drop(comm: &Comm, flow: &Flow, layers: &Layers, rho_f: Real) -> Real {
    let p = layers.means(comm, &flow.p[..flow.n_own()]);
    let n = layers.n;
    rho_f * (0.5 * (3.0 * p[0] - p[1]) - 0.5 * (3.0 * p[n - 1] - p[n - 2]))
}

/// The z− side's inlet velocity (m/s; 0 when it is not an inlet).
pub fn inlet_velocity(flow: &Flow) -> Real {
    match flow.bc.sides[Z_LO] {
        flow::Wall::Inlet { velocity } => velocity[2],
        _ => 0.0,
    }
}

/// Blow `u` (m/s) in through the z− side (it must be an inlet already).
pub fn set_inlet_velocity(flow: &mut Flow, u: Real) -> Result<(), crate::Error> {
    match &mut flow.bc.sides[Z_LO] {
        flow::Wall::Inlet { velocity } => {
            *velocity = [0.0, 0.0, u];
            Ok(())
        }
        _ => Err(crate::Error::UnknownCase(
            "the bed's case needs flow.sides.z_lo = { type = \"inlet\" }".into(),
        )),
    }
}

/// The z− side in `flow::SIDE_NAMES` order.
const Z_LO: usize = 4;

/// The domain's horizontal cross-section A (m²).
pub fn area(flow: &Flow) -> Real {
    let l = flow.tree.domain().lengths();
    l[0] * l[1]
}

/// What the grains are doing: their mean height, the granular temperatures and
/// the buoyant weight per area.
#[derive(Clone, Copy, Debug, Default)]
pub struct Grains {
    pub z_mean: Real,
    pub theta_x: Real,
    pub theta_z: Real,
    pub volume: Real,
    pub weight_per_area: Real,
    /// Σ m_p w_p (kg m/s)
    pub momentum_z: Real,
    /// ρ_f Σ V_p |g| (N)
    pub buoyancy: Real,
}

impl Grains {
    pub fn of(comm: &Comm, dem: &Dem, rho_f: Real, area: Real) -> Grains {
        let ps = &dem.particles;
        let n = ps.n_owned;
        let total = dem.global_count(comm).max(1) as Real;
        let mean = |f: &(dyn Fn(usize) -> Real + Sync)| reduce::sum_by(comm, n, f) / total;
        let v: [Real; 3] = std::array::from_fn(|a| mean(&|i| ps.v[i][a]));
        let var: [Real; 3] = std::array::from_fn(|a| mean(&|i| (ps.v[i][a] - v[a]).powi(2)));
        let g = math::vec3::norm(dem.params.gravity);
        let vp = |i: usize| PI * (2.0 * ps.radius[i]).powi(3) / 6.0;
        let volume = reduce::sum_by(comm, n, vp);
        Grains {
            z_mean: mean(&|i| ps.x[i][2]),
            theta_x: 0.5 * (var[0] + var[1]),
            theta_z: var[2],
            volume,
            momentum_z: reduce::sum_by(comm, n, |i| ps.mass[i] * ps.v[i][2]),
            buoyancy: rho_f * volume * g,
            weight_per_area: reduce::sum_by(comm, n, |i| ps.mass[i] - rho_f * vp(i)) * g / area,
        }
    }

    /// The bed height 2 (z̄ − z_floor) and its mean fluid fraction.
    pub fn bed(&self, z_floor: Real, area: Real) -> (Real, Real) {
        let h = 2.0 * (self.z_mean - z_floor);
        (h, 1.0 - self.volume / (area * h))
    }
}

/// The grains' vertical momentum balance over a window (module text).
#[derive(Clone, Copy, Debug, Default)]
pub struct Balance {
    /// (t, P) at the window's start and at its last step
    start: Option<(Real, Real)>,
    end: (Real, Real),
    /// ∫ S dt over the window (N s)
    support: Real,
}

impl Balance {
    /// Take the step that ended at `t` after `dt`, with the grains' momentum
    /// `p` and the fluid's support `s` held over it (the window starts at
    /// the first step taken).
    pub fn add(&mut self, t: Real, dt: Real, p: Real, s: Real) {
        if self.start.is_none() {
            self.start = Some((t, p));
        } else {
            self.support += s * dt;
        }
        self.end = (t, p);
    }

    /// (S̄, F_c) over the window (N); NaN before two steps.
    pub fn means(&self, weight: Real) -> (Real, Real) {
        let Some((t0, p0)) = self.start else {
            return (Real::NAN, Real::NAN);
        };
        let span = self.end.0 - t0;
        if span <= 0.0 {
            return (Real::NAN, Real::NAN);
        }
        let s = self.support / span;
        (s, (self.end.1 - p0) / span - s + weight)
    }
}

/// What one variant measured: time series and window means.
pub struct Variant {
    pub label: &'static str,
    /// (t, Δp/W, θ_x, θ_z, H/d)
    pub series: Vec<[Real; 5]>,
    pub dp: Real,
    pub weight: Real,
    /// the window's mean support S̄ and floor force F_c per area (Pa)
    pub support: Real,
    pub floor: Real,
    pub height: Real,
    pub eps_bed: Real,
    pub theta_x: Real,
    pub theta_z: Real,
    pub u_in: Real,
    pub nu: Real,
    /// (z/d above the floor, ε̄) of the cell layers, window mean
    pub profile: Vec<(Real, Real)>,
    pub cells: usize,
    pub grains: u64,
    pub steps: u64,
    pub sub_steps: u64,
    /// the stages of every step over its `dem` stage (the coupling's cost in DEM units)
    pub coupled_over_dem: Real,
    pub max_volume_defect: Real,
    pub wall_s: Real,
}

#[cfg(test)]
mod tests {
    use super::{wen_yu, Balance};

    /// Reference: exact — a grain of mass m held still on the floor under a
    /// support s < m g: F_c = m g − s; one whose support exceeds its weight
    /// accelerates, P₁ − P₀ = (s − m g) T, and F_c = 0.
    #[test]
    fn the_balance_finds_the_floor_force() {
        let (m, g, s, dt) = (2.0, 9.81, 12.0, 1e-3);
        let mut b = Balance::default();
        for k in 0..=100 {
            b.add(k as f64 * dt, dt, 0.0, s);
        }
        let (sm, fc) = b.means(m * g);
        assert!(
            (sm - s).abs() < 1e-12 && (fc - (m * g - s)).abs() < 1e-12,
            "{sm} {fc}"
        );
        let s = 25.0;
        let mut b = Balance::default();
        for k in 0..=100 {
            b.add(k as f64 * dt, dt, (s - m * g) * k as f64 * dt, s);
        }
        let (_, fc) = b.means(m * g);
        assert!(fc.abs() < 1e-10, "{fc}");
    }

    /// Reference: Wen & Yu 1966 written out for glass beads (d = 1 mm,
    /// 2500 kg/m³) in water: Ar = 1000 · 1500 · 9.81 · 1e-9/1e-6 = 14 715,
    /// Re_mf = √(1135.69 + 600.372) − 33.7 = 7.9661, u_mf = 7.9661 mm/s.
    #[test]
    fn wen_yu_is_the_correlation() {
        let u = wen_yu(2500.0, 1000.0, 1e-3, 1e-3, 9.81);
        let re = (33.7f64 * 33.7 + 0.0408 * 14_715.0).sqrt() - 33.7;
        assert!((re - 7.9661).abs() < 1e-4, "{re}");
        assert!((u - re * 1e-3).abs() < 1e-12, "{u}");
    }
}
