//! The coupled meso step (two-way Euler/Lagrange, Esteghamatian, Rahmani &
//! Wachs 2017, §2.2–2.3, eqs. 9–15): the volume-averaged flow on the tree
//! (`flow::voidage`, model A: −ε∇p in the fluid) and every grain in the DEM,
//! coupled by one kernel (`projection`). One fluid step Δt is a list of named,
//! timed stages:
//!
//! 1. `project`: the grains' kernel shares, the solid fraction φ on the leaves
//!    and ε = 1 − φ (refused below `eps_min`, naming the cell);
//! 2. `voidage`: ε set on the flow as the fluid fraction at the end of the step,
//!    so the projection carries ∂ε/∂t (`Flow::set_voidage`);
//! 3. `read`: the fluid velocity uⁿ, the hydrodynamic pressure gradient ∇pⁿ and
//!    ε at each grain, read with the kernel that deposits;
//! 4. `drag`: per grain the law's model-A drag F̄_d(Re_p, ε, u − U) (E. eqs.
//!    12–15), times (C̄_d + C′)/C̄_d with the Ornstein–Uhlenbeck C′ if the case
//!    has a stochastic table (E. §3), and the split of `closure::pressure`: the
//!    grain gets F_d − V_p∇p + (ρ_p − ρ_f)V_p g, the fluid −F_d;
//! 5. `feedback`: −F_d deposited with the kernel as a force density f on the
//!    leaves, turned into the flow's acceleration f/(ρ_f ε) (`hook`);
//! 6. `flow`: the volume-averaged Navier–Stokes step with that acceleration as
//!    its `accelerate` hook;
//! 7. `dem`: the DEM sub-cycled over [tⁿ, tⁿ⁺¹] in n = ⌈Δt/δt⌉ equal sub-steps
//!    with the grain's fluid force held (`Dem::hold_loads`), then released.
//!
//! The drag is evaluated once per fluid step, from the state at tⁿ, and *held*
//! over the DEM sub-cycle rather than updated per sub-step: the seed model's
//! choice (E. §2.3, the fluid and the particle forces exchanged once per fluid
//! step), and the one that keeps the momentum exchange exactly balanced over the
//! step: the fluid receives −Σ F_d Δt and the grains +Σ F_d Δt over the same
//! interval. It is computed before the flow step (not after it) for the same
//! reason: the F_d the fluid is given over [tⁿ, tⁿ⁺¹] is the one the grains hold
//! over it. Being explicit, it needs Δt below the grains' drag relaxation time
//! m_p/β (β = F_d/|w|, `Drag::beta`); `MesoStats::drag_number` reports Δt β/m_p.
//!
//! The DEM applies gravity m_p g itself; the held load is the rest,
//! F_d − V_p∇p − ρ_f V_p g. The flow's pressure is the hydrodynamic one (no
//! gravity in the flow; its body force, if any, drives it).
//!
//! Conservation, checked every step by `MesoStats`: Σ_cells ε V + Σ_p V_p =
//! V_domain and Σ_p F_d + Σ_cells f V = 0 to round-off (the kernel's identities,
//! `projection`). All global sums are the order-independent ones of
//! `parallel::reduce` and the kernel sums in grain-id order, so a step has the
//! same bits on any number of ranks.

mod hook;
#[cfg(test)]
mod tests;

use super::closure::pressure::{split, PressureModel};
use super::closure::{DragLaw, Fluid};
use super::error::MesoError;
use super::projection::{DiffusionStats, Mesh, Particles, Projection, ProjectionParams};
use super::stochastic::{total_force, Fluctuation, Table};
use dem::Dem;
use flow::{Flow, StepStats};
use hook::DragHook;
use math::{Real, Stages, Vec3};
use multigrid::Side;
use parallel::{reduce, Comm};
use std::f64::consts::PI;

/// The stochastic drag of a case: its table σ(Re, ε), T(Re, ε) and seed.
#[derive(Clone, Debug, PartialEq)]
pub struct Stochastic {
    pub table: Table,
    pub seed: u64,
}

/// What a meso coupling is built with.
#[derive(Clone, Debug, PartialEq)]
pub struct MesoParams {
    pub projection: ProjectionParams,
    pub law: DragLaw,
    pub fluid: Fluid,
    pub stochastic: Option<Stochastic>,
    /// the smallest fluid fraction a leaf may take (a denser packing stops the run)
    pub eps_min: Real,
}

impl MesoParams {
    /// Water-like fluid, Di Felice's law with Schiller–Naumann (E. eq. 13), the
    /// bounding cube for a grain of diameter `d`.
    pub fn new(d: Real) -> MesoParams {
        MesoParams {
            projection: ProjectionParams {
                diameter: d,
                ..ProjectionParams::default()
            },
            law: DragLaw::Esteghamatian2017,
            fluid: Fluid {
                density: 1000.0,
                viscosity: 1e-3,
            },
            stochastic: None,
            eps_min: 0.2,
        }
    }

    pub fn check(&self) -> Result<(), MesoError> {
        let bad = |key, value, allowed: &str| {
            Err(MesoError::Param {
                key,
                value,
                allowed: allowed.into(),
            })
        };
        let f = &self.fluid;
        if !(f.density.is_finite() && f.density > 0.0) {
            return bad("fluid.density", f.density, "finite and > 0");
        }
        if !(f.viscosity.is_finite() && f.viscosity > 0.0) {
            return bad("fluid.viscosity", f.viscosity, "finite and > 0");
        }
        if !(self.eps_min > 0.0 && self.eps_min < 1.0) {
            return bad("eps_min", self.eps_min, "in (0, 1)");
        }
        Ok(())
    }
}

/// Figures of one coupled step; the sums are global and rank-independent.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct MesoStats {
    pub flow: StepStats,
    pub diffusion: DiffusionStats,
    pub dt: Real,
    pub sub_steps: u64,
    /// the smallest fluid fraction on the leaves
    pub eps_min: Real,
    /// Σ_cells ε V, Σ_p V_p and the domain's volume
    pub fluid_volume: Real,
    pub particle_volume: Real,
    pub domain_volume: Real,
    /// Σ_p F_d (stochastic part included) and Σ_cells f V, the force the fluid got
    pub drag_on_grains: Vec3,
    pub force_on_fluid: Vec3,
    /// Σ_p of the load the grains held over the step: F_d − V_p∇p − ρ_f V_p g
    /// (the DEM adds m_p g and the contacts), for a bed's momentum balance
    pub load_on_grains: Vec3,
    /// the largest Re_p and Δt β/m_p of a grain (explicit drag: keep it below ~1)
    pub re_max: Real,
    pub drag_number: Real,
    /// grains whose (Re, ε) fell outside the stochastic table (edge values used)
    pub clamped: u64,
}

impl MesoStats {
    /// |Σ ε V + Σ V_p − V| / V
    pub fn volume_defect(&self) -> Real {
        if self.domain_volume == 0.0 {
            return 0.0;
        }
        (self.fluid_volume + self.particle_volume - self.domain_volume).abs() / self.domain_volume
    }

    /// max_a |Σ F_d + Σ f V|_a over max_a Σ|F_d|-scale (the larger of the two sums)
    pub fn force_defect(&self) -> Real {
        let scale = (0..3)
            .map(|a| {
                self.drag_on_grains[a]
                    .abs()
                    .max(self.force_on_fluid[a].abs())
            })
            .fold(0.0, Real::max);
        if scale == 0.0 {
            return 0.0;
        }
        (0..3)
            .map(|a| (self.drag_on_grains[a] + self.force_on_fluid[a]).abs())
            .fold(0.0, Real::max)
            / scale
    }
}

/// The grains this rank owns in the DEM, as the kernel takes them.
struct Owned {
    x: Vec<Vec3>,
    d: Vec<Real>,
    gid: Vec<u64>,
    v: Vec<Vec3>,
    mass: Vec<Real>,
}

impl Owned {
    fn of(dem: &Dem) -> Owned {
        let ps = &dem.particles;
        let n = ps.n_owned;
        Owned {
            x: ps.x[..n].to_vec(),
            d: ps.radius[..n].iter().map(|r| 2.0 * r).collect(),
            gid: ps.gid[..n].to_vec(),
            v: ps.v[..n].to_vec(),
            mass: ps.mass[..n].to_vec(),
        }
    }
    fn grains(&self) -> Particles<'_> {
        Particles {
            position: &self.x,
            diameter: &self.d,
            id: &self.gid,
        }
    }
}

/// The meso coupling's state between steps.
pub struct Meso {
    pub params: MesoParams,
    projection: Option<(Projection, u64, usize, usize)>,
    /// C′ of every grain of the run by global id (NaN: not drawn yet)
    pub c_prime: Vec<Real>,
    pub stages: Stages,
    pub last: MesoStats,
    /// DEM sub-steps over the run
    pub sub_steps: u64,
}

impl Meso {
    pub fn new(params: MesoParams) -> Result<Meso, MesoError> {
        params.check()?;
        Ok(Meso {
            params,
            projection: None,
            c_prime: Vec::new(),
            stages: Stages::default(),
            last: MesoStats::default(),
            sub_steps: 0,
        })
    }

    /// The kernel of the flow's tree and partition (rebuilt when either changed).
    fn projection(&mut self, comm: &Comm, flow: &Flow) -> Result<&mut Projection, MesoError> {
        let key = (
            flow.tree.revision(),
            flow.mesh.layout.lo,
            flow.mesh.layout.n_own,
        );
        let fresh = matches!(&self.projection, Some((_, r, lo, n)) if (*r, *lo, *n) == key);
        if !fresh {
            let mesh = Mesh {
                comm,
                tree: &flow.tree,
                part: &flow.part,
            };
            let p = Projection::new(mesh, self.params.projection)?;
            self.projection = Some((p, key.0, key.1, key.2));
        }
        Ok(&mut self.projection.as_mut().expect("built above").0)
    }

    /// The fluid fraction the grains give the flow's leaves now (owned leaves):
    /// the `project` stage alone, e.g. for the output or a start-up check.
    pub fn fluid_fraction(
        &mut self,
        comm: &Comm,
        flow: &Flow,
        dem: &Dem,
    ) -> Result<Vec<Real>, MesoError> {
        let own = Owned::of(dem);
        let mut ds = DiffusionStats::default();
        let (eps, _) = self.project(comm, flow, &own, &mut ds)?;
        Ok(eps)
    }

    fn project(
        &mut self,
        comm: &Comm,
        flow: &Flow,
        own: &Owned,
        ds: &mut DiffusionStats,
    ) -> Result<(Vec<Real>, super::projection::Shares), MesoError> {
        let proj = self.projection(comm, flow)?;
        let mesh = Mesh {
            comm,
            tree: &flow.tree,
            part: &flow.part,
        };
        let grains = own.grains();
        let shares = proj.shares(&flow.tree, &grains)?;
        let phi = proj.solid_fraction(mesh, &grains, &shares, ds)?;
        // a Gaussian's round-off may leave φ a hair below zero: ε stays ≤ 1
        let eps: Vec<Real> = phi.iter().map(|f| (1.0 - f).min(1.0)).collect();
        Ok((eps, shares))
    }

    /// One coupled step of `flow` and `dem` (see the module text).
    pub fn step(
        &mut self,
        comm: &Comm,
        flow: &mut Flow,
        dem: &mut Dem,
    ) -> Result<MesoStats, MesoError> {
        let mut stages = std::mem::take(&mut self.stages);
        let out = self.step_staged(comm, flow, dem, &mut stages);
        self.stages = stages;
        let st = out?;
        self.last = st.clone();
        Ok(st)
    }

    fn step_staged(
        &mut self,
        comm: &Comm,
        flow: &mut Flow,
        dem: &mut Dem,
        stages: &mut Stages,
    ) -> Result<MesoStats, MesoError> {
        let step = flow.step + 1;
        let mut st = MesoStats::default();
        let own = Owned::of(dem);
        let (eps, shares) = stages.time("project", || {
            self.project(comm, flow, &own, &mut st.diffusion)
        })?;
        self.check_packing(comm, flow, &eps, step)?;
        stages.time("voidage", || flow.set_voidage(comm, &eps))?;

        let (up, gpp, ep) = stages.time("read", || {
            self.read(comm, flow, &shares, &eps, &mut st.diffusion)
        })?;

        let (on_grain, on_fluid, c_new) = stages.time("drag", || {
            self.drag(flow, dem, &own, (&up, &gpp, &ep), step, &mut st)
        })?;

        let accel = stages.time("feedback", || {
            self.feedback(comm, flow, &shares, &on_fluid, &eps, &mut st)
        })?;

        let t0 = flow.t;
        let bc = flow.bc;
        st.flow = stages.time("flow", || {
            flow.advance(comm, &mut DragHook { accel: &accel, bc })
        })?;
        st.dt = flow.t - t0;

        stages.time("dem", || {
            self.move_grains(comm, flow, dem, &own, &on_grain, &c_new, &mut st)
        })?;

        self.figures(comm, flow, &own, &eps, (&on_grain, &on_fluid), &mut st);
        Ok(st)
    }

    /// ε ≥ eps_min on every leaf, or the run stops on every rank, naming the
    /// densest leaf.
    fn check_packing(
        &self,
        comm: &Comm,
        flow: &Flow,
        eps: &[Real],
        step: u64,
    ) -> Result<(), MesoError> {
        let (i, e) = eps
            .iter()
            .enumerate()
            .fold((usize::MAX, Real::INFINITY), |m, (i, &e)| {
                if e < m.1 {
                    (i, e)
                } else {
                    m
                }
            });
        let c = if i == usize::MAX {
            [Real::NAN; 3]
        } else {
            flow.mesh.centre(i)
        };
        let all = comm.allgatherv(&[e, c[0], c[1], c[2]]);
        let worst = all
            .chunks_exact(4)
            .fold([Real::INFINITY, 0.0, 0.0, 0.0], |m, r| {
                if r[0] < m[0] {
                    [r[0], r[1], r[2], r[3]]
                } else {
                    m
                }
            });
        if worst[0] < self.params.eps_min {
            return Err(MesoError::Packed {
                step,
                eps: worst[0],
                eps_min: self.params.eps_min,
                cell: [worst[1], worst[2], worst[3]],
            });
        }
        Ok(())
    }

    /// The `read` stage: uⁿ, ∇pⁿ (Pa/m) and ε at each owned grain.
    #[allow(clippy::type_complexity)]
    fn read(
        &mut self,
        comm: &Comm,
        flow: &Flow,
        shares: &super::projection::Shares,
        eps: &[Real],
        ds: &mut DiffusionStats,
    ) -> Result<(Vec<Vec3>, Vec<Vec3>, Vec<Real>), MesoError> {
        let n = flow.n_own();
        let u: Vec<Vec3> = (0..n)
            .map(|i| [flow.u[0][i], flow.u[1][i], flow.u[2][i]])
            .collect();
        let gp = pressure_gradient(flow, self.params.fluid.density);
        let mesh = Mesh {
            comm,
            tree: &flow.tree,
            part: &flow.part,
        };
        let proj = self.projection(comm, flow)?;
        let up = proj.interpolate(mesh, shares, &u, ds)?;
        let gpp = proj.interpolate(mesh, shares, &gp, ds)?;
        let ep = proj.read(mesh, shares, eps, 1, ds)?;
        Ok((up, gpp, ep))
    }

    /// The `drag` stage: each owned grain's held load (fluid force less the
    /// buoyancy of the DEM's gravity) and the fluid's share, with C′ updated.
    #[allow(clippy::type_complexity)]
    fn drag(
        &self,
        flow: &Flow,
        dem: &Dem,
        own: &Owned,
        (up, gpp, ep): (&[Vec3], &[Vec3], &[Real]),
        step: u64,
        st: &mut MesoStats,
    ) -> Result<(Vec<Vec3>, Vec<Vec3>, Vec<Real>), MesoError> {
        let p = &self.params;
        let g = dem.params.gravity;
        let n = own.x.len();
        let (mut on_grain, mut on_fluid, mut c_new) =
            (vec![[0.0; 3]; n], vec![[0.0; 3]; n], vec![Real::NAN; n]);
        let dt_prev = flow.last.dt;
        let dt_next = flow.params.fixed_dt.unwrap_or(flow.last.dt);
        for i in 0..n {
            let gid = own.gid[i];
            let d = own.d[i];
            let vp = PI * d * d * d / 6.0;
            let eps = ep[i].clamp(p.eps_min, 1.0);
            let slip: Vec3 = std::array::from_fn(|a| up[i][a] - own.v[i][a]);
            let dr = p
                .law
                .drag(&p.fluid, d, eps, slip)
                .map_err(|source| MesoError::Drag { step, gid, source })?;
            let mut fd = dr.force;
            if let Some(sto) = &p.stochastic {
                let fl = Fluctuation { seed: sto.seed };
                let tp = sto.table.lookup(dr.re, eps);
                if let Some((row_re, row_eps)) = tp.empty {
                    return Err(MesoError::EmptyBin {
                        step,
                        gid,
                        re: dr.re,
                        eps,
                        row_re,
                        row_eps,
                    });
                }
                st.clamped += tp.clamped as u64;
                let old = self.c_prime.get(gid as usize).copied().unwrap_or(Real::NAN);
                let c = if old.is_nan() || dt_prev <= 0.0 {
                    fl.start(gid, step, tp.sigma)
                } else {
                    fl.advance(old, &tp, dt_prev, gid, step)
                };
                c_new[i] = c;
                fd = total_force(fd, dr.coefficient(), c);
            }
            let rho_p = own.mass[i] / vp;
            let s = split(
                PressureModel::A,
                fd,
                eps,
                vp,
                rho_p,
                p.fluid.density,
                gpp[i],
                g,
            );
            on_grain[i] = std::array::from_fn(|a| s.on_particle[a] - own.mass[i] * g[a]);
            on_fluid[i] = s.on_fluid;
            st.re_max = st.re_max.max(dr.re);
            st.drag_number = st.drag_number.max(dt_next * dr.beta / own.mass[i]);
        }
        Ok((on_grain, on_fluid, c_new))
    }

    /// The `feedback` stage: the fluid's share deposited with the kernel, as
    /// the acceleration f/(ρ_f ε) on the flow's local cells (ghosts exchanged).
    fn feedback(
        &mut self,
        comm: &Comm,
        flow: &Flow,
        shares: &super::projection::Shares,
        on_fluid: &[Vec3],
        eps: &[Real],
        st: &mut MesoStats,
    ) -> Result<[Vec<Real>; 3], MesoError> {
        let mesh = Mesh {
            comm,
            tree: &flow.tree,
            part: &flow.part,
        };
        let rho = self.params.fluid.density;
        let proj = self.projection(comm, flow)?;
        let f = proj.force_density(mesh, shares, on_fluid, &mut st.diffusion)?;
        let n = flow.n_own();
        let lo = flow.mesh.layout.lo;
        for a in 0..3 {
            st.force_on_fluid[a] =
                reduce::sum_by(comm, n, |l| f[l][a] * flow.tree.cell_volume(lo + l));
        }
        let accel = std::array::from_fn(|a| {
            let mut v: Vec<Real> = (0..n).map(|l| f[l][a] / (rho * eps[l])).collect();
            v.resize(flow.mesh.n_local(), 0.0);
            flow.mesh.exchange(comm, &mut v, 1);
            v
        });
        Ok(accel)
    }

    /// The `dem` stage: every grain's load held by global id over the fluid
    /// step's sub-cycle, then released; C′ of every grain gathered.
    #[allow(clippy::too_many_arguments)]
    fn move_grains(
        &mut self,
        comm: &Comm,
        flow: &Flow,
        dem: &mut Dem,
        own: &Owned,
        on_grain: &[Vec3],
        c_new: &[Real],
        st: &mut MesoStats,
    ) -> Result<(), MesoError> {
        let ids = comm.allgatherv(&own.gid);
        let mut flat = Vec::with_capacity(own.gid.len() * 4);
        for (f, c) in on_grain.iter().zip(c_new) {
            flat.extend_from_slice(&[f[0], f[1], f[2], *c]);
        }
        let vals = comm.allgatherv(&flat);
        let n_total = ids.iter().map(|&g| g as usize + 1).max().unwrap_or(0);
        let mut loads = vec![[[0.0; 3]; 2]; n_total];
        if self.c_prime.len() < n_total {
            self.c_prime.resize(n_total, Real::NAN);
        }
        for (k, &g) in ids.iter().enumerate() {
            let r = &vals[4 * k..4 * k + 4];
            loads[g as usize][0] = [r[0], r[1], r[2]];
            if self.params.stochastic.is_some() {
                self.c_prime[g as usize] = r[3];
            }
        }
        dem.hold_loads(loads)?;
        let dt = flow.t - dem.stats.time;
        let n = (dt / dem.dt).ceil().max(1.0) as u64;
        let out = dem.advance_to(comm, flow.t, n);
        dem.release_loads();
        out?;
        st.sub_steps = n;
        self.sub_steps += n;
        Ok(())
    }

    /// The conservation sums of the step (global, rank-independent).
    fn figures(
        &self,
        comm: &Comm,
        flow: &Flow,
        own: &Owned,
        eps: &[Real],
        (on_grain, on_fluid): (&[Vec3], &[Vec3]),
        st: &mut MesoStats,
    ) {
        let n = flow.n_own();
        for a in 0..3 {
            // model A: the fluid's share is −F_d, the grains' drag its opposite
            st.drag_on_grains[a] = -reduce::sum_by(comm, on_fluid.len(), |i| on_fluid[i][a]);
            st.load_on_grains[a] = reduce::sum_by(comm, on_grain.len(), |i| on_grain[i][a]);
        }
        let lo = flow.mesh.layout.lo;
        st.fluid_volume = reduce::sum_by(comm, n, |l| eps[l] * flow.tree.cell_volume(lo + l));
        st.particle_volume = reduce::sum_by(comm, own.d.len(), |i| PI * own.d[i].powi(3) / 6.0);
        st.domain_volume = flow.tree.domain().volume();
        st.eps_min = -comm.max_f64(eps.iter().fold(Real::NEG_INFINITY, |m, &e| m.max(-e)));
        st.re_max = comm.max_f64(st.re_max);
        st.drag_number = comm.max_f64(st.drag_number);
        st.clamped = reduce::sum(comm, &[st.clamped as Real]) as u64;
    }
}

/// The hydrodynamic pressure gradient ρ_f ∇p on the owned cells: the cell mean
/// of the face gradients, a boundary side counting where the pressure is imposed
/// (as the flow's own cell acceleration takes it).
fn pressure_gradient(flow: &Flow, rho: Real) -> Vec<Vec3> {
    let m = &flow.mesh;
    let gp = m.face_gradient(&flow.p);
    let gbf: Vec<Real> = m
        .bfaces
        .iter()
        .enumerate()
        .map(|(b, bf)| {
            if flow.bc.pressure(bf.face as usize) == Side::Dirichlet {
                m.wall_axis_gradient(b, &flow.p, 0.0)
            } else {
                Real::NAN
            }
        })
        .collect();
    let c = m.centred(&gp, &gbf);
    (0..flow.n_own())
        .map(|i| [rho * c[0][i], rho * c[1][i], rho * c[2][i]])
        .collect()
}
