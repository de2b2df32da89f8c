//! The direct-forcing stage, run by the flow step as its hook before the
//! projection (see the notes of `crate`): from the predicted cell velocity
//!
//!   ũ = u** + Δt (a − C∇pⁿ)      (C the projection's cell average)
//!
//! each sweep solves the Uzawa problem B(ũ + Δt f) = W on the boundary block, sets
//! the interior cells' f = (W − ũ)/Δt, interpolates f to the faces (the face mean
//! of the two cells, as the body force is) and adds it to the face accelerations;
//! the next sweep starts from ũ + Δt f (exact cells) or ũ + Δt C(af), so the
//! sweeps converge on the cell velocity the projection will produce (multi-direct
//! forcing, Luo et al. 2007; Breugem 2012 §2.2; Uhlmann 2005). The force is
//! −ρ_f Σ μ over the sweeps (eq. 18, `forces`). Inside the viscous solve the same
//! sweeps run on the explicit estimate of u** with their own warm starts, and
//! hand back the total cell forcing.

use super::forces::{Loads, Multipliers};
use super::params::DlmfdParams;
use super::particle::Particle;
use super::rigid_faces::hold_faces;
use super::stencil::Constraint;
use super::target::{at_end_of_step, gather_on_stencils, rigid_targets};
use super::uzawa::{solve_boundary, UzawaStats};
use super::DlmfdError;
use flow::{Boundaries, FlowMesh, HookState, Hooks};
use math::{Real, Vec3};
use multigrid::Side;
use parallel::Comm;
use std::time::Instant;

/// The forcing stage of one step: what it reads, and the loads, multipliers and
/// Uzawa figures it writes.
pub(crate) struct Forcing<'a> {
    pub comm: &'a Comm,
    pub b: &'a Constraint,
    pub particles: &'a [Particle],
    pub mu: &'a mut Vec<[Vec<Real>; 3]>,
    /// the multipliers of the stage inside the viscous solve (`viscous`)
    pub mu_viscous: &'a mut Vec<[Vec<Real>; 3]>,
    pub params: &'a DlmfdParams,
    pub bc: Boundaries,
    pub body: Vec3,
    pub step: u64,
    pub time: Real,
    pub loads: &'a mut Loads,
    pub stats: &'a mut UzawaStats,
    /// wall time spent in the hooks (s)
    pub wall_s: Real,
}

impl Hooks for Forcing<'_> {
    type Error = DlmfdError;

    fn accelerate_predicted(
        &mut self,
        at: &HookState,
        af: &mut [Real],
        _abf: &mut [Real],
        ac: &mut [Vec<Real>; 3],
    ) -> Result<(), DlmfdError> {
        let t0 = Instant::now();
        let swept = self.sweeps(at, af, ac, false);
        self.wall_s += t0.elapsed().as_secs_f64();
        swept.map(|_| ())
    }

    fn accelerate_viscous(
        &mut self,
        at: &HookState,
        ac: &mut [Vec<Real>; 3],
    ) -> Result<(), DlmfdError> {
        if !self.params.viscous_stage {
            return Ok(());
        }
        let t0 = Instant::now();
        let mesh = at.mesh;
        let mut af = vec![0.0; mesh.faces.len()];
        let mut ac_faces: [Vec<Real>; 3] = std::array::from_fn(|_| vec![0.0; mesh.n_own()]);
        let swept = self.sweeps(at, &mut af, &mut ac_faces, true);
        self.wall_s += t0.elapsed().as_secs_f64();
        let f = swept?;
        for c in 0..3 {
            ac[c].copy_from_slice(&f[c]);
        }
        Ok(())
    }
}

/// The projection's cell average seen from the cells: a boundary face counts only
/// on a Dirichlet-pressure side (as in `Flow::project`).
struct Average {
    /// the face gradient of pⁿ
    gp: Vec<Real>,
    /// C∇pⁿ on the owned cells
    cgp: [Vec<Real>; 3],
    /// the boundary faces' values of a face field without boundary part: 0 on a
    /// Dirichlet-pressure side, NaN (not counted) elsewhere
    zero_b: Vec<Real>,
}

impl Average {
    fn new(mesh: &FlowMesh, bc: Boundaries, p: &[Real]) -> Average {
        let dirichlet: Vec<bool> = mesh
            .bfaces
            .iter()
            .map(|bf| bc.pressure(bf.face as usize) == Side::Dirichlet)
            .collect();
        let gp = mesh.face_gradient(p);
        let gbp: Vec<Real> = (0..mesh.bfaces.len())
            .map(|k| {
                if dirichlet[k] {
                    mesh.wall_axis_gradient(k, p, 0.0)
                } else {
                    Real::NAN
                }
            })
            .collect();
        let cgp = mesh.centred(&gp, &gbp);
        let zero_b: Vec<Real> = dirichlet
            .iter()
            .map(|&d| if d { 0.0 } else { Real::NAN })
            .collect();
        Average { gp, cgp, zero_b }
    }
}

/// ũ on G before and after the boundary solve of one sweep.
struct OnStencils {
    before: [Vec<Real>; 3],
    after: [Vec<Real>; 3],
}

/// The cell forcing of one sweep.
struct SweepForcing {
    /// f on the local cells (owned and ghosts)
    f: [Vec<Real>; 3],
    /// the interior points' multipliers V f
    mu_int: Vec<[Real; 3]>,
}

impl Forcing<'_> {
    /// The sweeps on the cell velocity `at.u`; returns the total cell forcing.
    /// `viscous`: the stage inside the viscous solve (its own warm starts).
    fn sweeps(
        &mut self,
        at: &HookState,
        af: &mut [Real],
        ac: &mut [Vec<Real>; 3],
        viscous: bool,
    ) -> Result<[Vec<Real>; 3], DlmfdError> {
        let (mesh, dt) = (at.mesh, at.dt);
        let n = mesh.n_own();
        let exact = self.params.exact_cells || viscous;
        let mut ftot: [Vec<Real>; 3] = std::array::from_fn(|_| vec![0.0; n]);
        let avg = Average::new(mesh, self.bc, at.p);
        let mut v = self.predicted(at, &avg);
        let parts = at_end_of_step(self.particles, self.time + dt);
        let target = rigid_targets(self.b, &parts);
        let mut ca_prev: [Vec<Real>; 3] = std::array::from_fn(|_| vec![0.0; n]);
        let n_sweeps = if viscous {
            self.mu_viscous.len()
        } else {
            self.mu.len()
        };
        for sweep in 0..n_sweeps {
            let ug = self.solve_points(dt, sweep, viscous, &v, &target)?;
            let sf = self.cell_forcing(mesh, dt, &ug, &v, &parts);
            for (k, a_k) in af.iter_mut().enumerate().take(mesh.faces.len()) {
                *a_k += mesh.value_at(k, &sf.f[mesh.axis(k)]);
            }
            // what the projection will give the cells: ũ + Δt f, or ũ + Δt C(af)
            if exact {
                take_exact(&mut v, &mut ftot, &sf.f, dt);
            } else {
                let ca = mesh.centred(af, &avg.zero_b);
                for c in 0..3 {
                    for i in 0..n {
                        v[c][i] += dt * (ca[c][i] - ca_prev[c][i]);
                    }
                }
                ca_prev = ca;
            }
            self.subtract_forces(mesh, sweep, viscous, &sf.mu_int);
        }
        if self.params.rigid_faces && !viscous {
            hold_faces(at, self.body, &avg.gp, (&parts, self.b.images), af);
        }
        if exact {
            let ca = mesh.centred(af, &avg.zero_b);
            for c in 0..3 {
                for i in 0..n {
                    ac[c][i] = ftot[c][i] - ca[c][i];
                }
            }
        }
        Ok(ftot)
    }

    /// ũ = u + Δt (a − C∇pⁿ) on the owned cells.
    fn predicted(&self, at: &HookState, avg: &Average) -> [Vec<Real>; 3] {
        let (u, dt) = (at.u, at.dt);
        std::array::from_fn(|c| {
            (0..at.mesh.n_own())
                .map(|i| u[c][i] + dt * (self.body[c] - avg.cgp[c][i]))
                .collect()
        })
    }

    /// The Uzawa solve of one sweep on the boundary block, warm-started from its
    /// multipliers: ũ on G before, and after.
    fn solve_points(
        &mut self,
        dt: Real,
        sweep: usize,
        viscous: bool,
        v: &[Vec<Real>; 3],
        target: &[Vec<Real>; 3],
    ) -> Result<OnStencils, DlmfdError> {
        let ug0 = gather_on_stencils(self.comm, self.b, v);
        let mut ug = ug0.clone();
        let mu = if viscous {
            &mut self.mu_viscous[sweep]
        } else {
            &mut self.mu[sweep]
        };
        let uz = solve_boundary(self.b, dt, &mut ug, target, mu, &self.params.uzawa);
        if !uz.converged {
            return Err(DlmfdError::NoConvergence {
                step: self.step,
                time: self.time,
                iterations: uz.iterations,
                residual: uz.residual_final,
                initial: uz.residual_initial,
                tolerance: uz.tolerance,
            });
        }
        self.stats.iterations += uz.iterations;
        if sweep == 0 {
            self.stats.residual_initial = uz.residual_initial;
        }
        self.stats.residual_final = uz.residual_final;
        self.stats.tolerance = uz.tolerance;
        Ok(OnStencils {
            before: ug0,
            after: ug,
        })
    }

    /// The cell accelerations of one sweep, with their ghosts: (ug − ug0)/Δt at
    /// the owned cells of G, (W − ũ)/Δt at the interior points (and their
    /// multipliers V f).
    fn cell_forcing(
        &self,
        mesh: &FlowMesh,
        dt: Real,
        ug: &OnStencils,
        v: &[Vec<Real>; 3],
        parts: &[Particle],
    ) -> SweepForcing {
        let b = self.b;
        let nl = mesh.n_local();
        let mut f: [Vec<Real>; 3] = std::array::from_fn(|_| vec![0.0; nl]);
        for (j, o) in b.owned.iter().enumerate() {
            if let Some(l) = *o {
                for c in 0..3 {
                    f[c][l] = (ug.after[c][j] - ug.before[c][j]) / dt;
                }
            }
        }
        let mut mu_int = vec![[0.0; 3]; b.interior.len()];
        for (e, &(l, q)) in b.interior.iter().enumerate() {
            let p = &parts[q];
            let w = p.rigid_velocity(b.images.near(p.centre, mesh.centre(l)));
            let vol = mesh.volume(l);
            for c in 0..3 {
                f[c][l] = (w[c] - v[c][l]) / dt;
                mu_int[e][c] = vol * f[c][l];
            }
        }
        for fc in f.iter_mut() {
            mesh.exchange(self.comm, fc, 1);
        }
        SweepForcing { f, mu_int }
    }

    /// The force and torque of one sweep: −ρ_f Σ μ, −ρ_f Σ r × μ.
    fn subtract_forces(
        &mut self,
        mesh: &FlowMesh,
        sweep: usize,
        viscous: bool,
        mu_int: &[[Real; 3]],
    ) {
        let boundary = if viscous {
            &self.mu_viscous[sweep]
        } else {
            &self.mu[sweep]
        };
        let mu = Multipliers {
            b: self.b,
            boundary,
            interior: mu_int,
        };
        self.loads
            .subtract(self.comm, mesh, self.particles, &mu, self.params.rho_f);
    }
}

/// Exact cell forcing: ũ += Δt f and the total forcing += f on the owned cells.
fn take_exact(v: &mut [Vec<Real>; 3], ftot: &mut [Vec<Real>; 3], f: &[Vec<Real>; 3], dt: Real) {
    for c in 0..3 {
        for i in 0..v[c].len() {
            v[c][i] += dt * f[c][i];
            ftot[c][i] += f[c][i];
        }
    }
}
