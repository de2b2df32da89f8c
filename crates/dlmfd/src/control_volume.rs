//! An independent estimate of the hydrodynamic force and torque on a particle:
//! the momentum balance of a box-shaped control volume (CV) around it,
//!
//!   F_cv = −ρ_f d/dt ∫_CV u dV − ρ_f ∮_S u (u·n) dS + ρ_f ∮_S (−p n + ν (∇u + ∇uᵀ)·n) dS
//!          + ρ_f a V_CV,
//!   T_cv = the same with r × ·, r = x − X about the particle centre X,
//!
//! (p the flow's kinematic pressure: `crate::flow` solves ∂u/∂t + ∇·(u⊗u) =
//! −∇p + ν∇²u + a, so p is p/ρ_f in m²/s², and every term is multiplied by ρ_f
//! here; a the body force per unit mass, zero in the fixed-sphere studies).
//!
//! Why the fluid inside the particle belongs to the CV: in DLM/FD the fluid
//! equations hold in the whole domain, the particle included, with the
//! multiplier λ as a body force supported in P (Glowinski, Pan, Hesla & Joseph
//! 1999, eqs. 2.1–2.3). Integrated over any volume CV ⊃ P they give
//! ρ_f d/dt ∫_CV u + ρ_f ∮ u(u·n) = ∮ σ·n + ρ_f ∫_P λ + ρ_f a V_CV, so
//! −ρ_f ∫_P λ = −ρ_f Σ μ, the force the multipliers give (`forces`), is F_cv
//! above with ∫_CV including the fictitious fluid. The force on the real body
//! adds the momentum change of the rigid fluid inside it, ρ_f d/dt ∫_P u dV
//! (Breugem 2012, eq. 11; zero for a fixed particle); the record adds it to both
//! estimates alike (`coupling`, the imposed particles' `ρ_f V_p dU/dt`).
//! The balance holds for any S enclosing the forcing: the box size is free, and a
//! converged estimate does not depend on it (measured in docs/validations.md).
//!
//! The discrete form: S is made of leaf faces. The CV is the set of leaves whose
//! centre lies in the box [X − L, X + L]³ (L = bounding radius + `cells` surface
//! cells; on a periodic axis at most half the period, the minimum image taken),
//! and S the faces between such a leaf and one outside it, whatever their levels
//! (a fine–coarse face is one of the four fine faces, `FlowMesh::faces`). This
//! rather than a quadrature on the box's own planes because then
//! - ∫_CV u dV is the exact sum Σ V_i u_i of the discrete field, whose change
//!   over the step is what the forcing, the fluxes and the pressure moved;
//! - the mass flux through S is the MAC face velocities' (u_f, divergence-free to
//!   the solver tolerance), so the momentum flux carries no spurious mass;
//! - the values on S are those the flow itself uses: p and u by the face
//!   interpolation `FlowMesh::value_at` (the multigrid's stencil at a level
//!   change), ∂u/∂n by `FlowMesh::grad_at`; on a uniform mesh ∮ p n dS is then
//!   exactly the sum of the cell pressure gradients C∇p of the projection.
//!   Only the tangential derivatives of ∇uᵀ are not the flow's own (it uses ν∇²u):
//!   the mean over the face's two cells of their central differences.
//!
//! Time levels: the momentum at the start and at the end of the step; the
//! pressure at the end (pⁿ⁺¹, the one the projection accelerates the step with);
//! the viscous traction and the momentum flux as the mean of start and end (the
//! Crank–Nicolson viscous step, the BCG fluxes at n + ½).
//!
//! Two estimates per box (`CvForce`): `force`, the balance above with the
//! momentum flux by the face interpolation (independent of how the scheme
//! advects), and `force_fluxes`, the same with the step's own advective fluxes on
//! S (the `advect` stage's upwind BCG fluxes u_f u_face, kept for the faces of S
//! by `flow::Flow::flux_probe`) and the traction of the scheme's ν∇²u, ν ∂u/∂n
//! alone: the discrete scheme's own momentum budget. The pressure term is the
//! projection's own already (∮ pⁿ⁺¹ n dS over the faces of S equals the sum of
//! the cells' C∇pⁿ⁺¹ to the last digit on the adaptive fixed-sphere meshes), so
//! `force_fluxes` differs from the multipliers' sum only by what the scheme does
//! not conserve; `force` differs from it by the quadrature's momentum flux
//! against the upwinded one as well, an error of the resolution that falls with
//! the cells per diameter and with the box's distance from the boundary layer
//! (measured in docs/validations.md).
//!
//! A bounded side of the domain (a wall, an inlet, an outflow): the leaves
//! touching it are left out of the CV, so S runs on interior faces at least one
//! cell off the side. The estimate is NaN (not computed) when the CV so clipped
//! does not hold every cell of the particle's forcing (its boundary stencils and
//! interior points), or when it holds a cell of another particle's: the balance
//! would then not be that of this particle alone.
//!
//! Collective: every sum is `parallel::reduce::sum_by` over the owned cells and
//! the faces of S on their owned side, so 1 and n ranks give the same bits. It
//! only reads the flow: the run evolves to the same bits with or without it.

use super::forcing_extent::ForcingExtent;
use super::nearby::Nearby;
use super::particle::Particle;
use super::stencil::Constraint;
use flow::{Flow, FlowMesh};
use math::vec3::cross;
use math::{Real, Vec3, FACES};
use octree::Domain;
use parallel::{reduce, Comm};
use rayon::prelude::*;

/// The control-volume force and torque on one particle from one box.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CvForce {
    /// the box's margin beyond the bounding radius, in surface cells
    pub cells: Real,
    /// N, N m; NaN when the box does not hold this particle's forcing alone
    pub force: Vec3,
    pub torque: Vec3,
    /// the same balance with the step's own momentum fluxes on S (the `advect`
    /// stage's BCG fluxes, `flow::Flow::probed_flux`) and the traction of the
    /// scheme's ν∇²u (ν ∂u/∂n): the discrete scheme's own momentum budget
    pub force_fluxes: Vec3,
    pub torque_fluxes: Vec3,
}

/// The box [X − L, X + L] on a domain (the minimum image on periodic axes).
#[derive(Clone, Copy, Debug)]
pub struct CvBox {
    pub centre: Vec3,
    /// half-widths, at most half the period on a periodic axis
    pub half: Vec3,
    lo: Vec3,
    len: Vec3,
    periodic: [bool; 3],
}

impl CvBox {
    /// The box of half-width `half` around `centre` on `domain`.
    pub fn new(domain: &Domain, centre: Vec3, half: Real) -> CvBox {
        let (len, periodic) = (domain.lengths(), domain.periodic());
        CvBox {
            centre,
            half: std::array::from_fn(|a| {
                if periodic[a] {
                    half.min(0.5 * len[a])
                } else {
                    half
                }
            }),
            lo: domain.origin(),
            len,
            periodic,
        }
    }

    /// The length of each periodic axis (None along a bounded one).
    pub fn periods(&self) -> [Option<Real>; 3] {
        std::array::from_fn(|a| self.periodic[a].then_some(self.len[a]))
    }

    /// x − X, the minimum image on periodic axes.
    pub fn offset(&self, x: Vec3) -> Vec3 {
        std::array::from_fn(|a| {
            let d = x[a] - self.centre[a];
            if self.periodic[a] {
                d - self.len[a] * (d / self.len[a]).round()
            } else {
                d
            }
        })
    }

    /// Whether the cell of centre `x` and size `h` is in the CV: its centre in the
    /// box, and it touches no bounded side.
    pub fn holds(&self, x: Vec3, h: Real) -> bool {
        let r = self.offset(x);
        (0..3).all(|a| {
            let along = if self.periodic[a] && self.half[a] >= 0.5 * self.len[a] {
                true
            } else {
                r[a].abs() < self.half[a]
            };
            let off_walls = self.periodic[a]
                || (x[a] - 0.5 * h > self.lo[a] + 1e-9 * h
                    && x[a] + 0.5 * h < self.lo[a] + self.len[a] - 1e-9 * h);
            along && off_walls
        })
    }
}

/// A face of S: an owned cell of the CV, the interior face on its side, and the
/// outward normal's sign along the face's axis.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceFace {
    pub cell: u32,
    pub face: u32,
    pub sign: Real,
}

/// The CV of one box: its owned cells and the faces of S.
#[derive(Clone, Debug)]
pub struct Surface {
    pub cells: Vec<u32>,
    pub faces: Vec<SurfaceFace>,
}

impl Surface {
    /// The owned cells of `mesh` that `bx` holds, and the faces between them and
    /// the cells it does not; None when a held cell has a boundary face (which
    /// `CvBox::holds` rules out).
    pub fn of(mesh: &FlowMesh, bx: &CvBox) -> Option<Surface> {
        let held = |l: usize| bx.holds(mesh.centre(l), mesh.h(l));
        let cells: Vec<u32> = (0..mesh.n_own())
            .into_par_iter()
            .filter(|&i| held(i))
            .map(|i| i as u32)
            .collect();
        let mut faces = Vec::new();
        for &i in &cells {
            let i = i as usize;
            for s in 0..FACES {
                let across = mesh.side_cells(i, s)?;
                for (&e, &j) in mesh.side(i, s).iter().zip(&across) {
                    if !held(j as usize) {
                        faces.push(SurfaceFace {
                            cell: i as u32,
                            face: e,
                            sign: if s % 2 == 1 { 1.0 } else { -1.0 },
                        });
                    }
                }
            }
        }
        Some(Surface { cells, faces })
    }

    /// Σ V_i over the CV's owned cells on every rank.
    pub fn volume(&self, comm: &Comm, mesh: &FlowMesh) -> Real {
        reduce::sum_by(comm, self.cells.len(), |k| {
            mesh.volume(self.cells[k] as usize)
        })
    }
}

/// The fields S is evaluated on at one time level (local arrays, ghosts set).
pub struct Fields<'a> {
    pub mesh: &'a FlowMesh,
    pub u: &'a [Vec<Real>; 3],
    pub uf: &'a [Real],
    pub p: &'a [Real],
    /// per local cell, ∂u_c/∂x_t at [3c + t] (`central_gradients`); empty when ν = 0
    pub grad: &'a [[Real; 9]],
    pub nu: Real,
}

/// The kinematic parts of one face of S (per unit ρ_f): −p n A, the viscous
/// traction ν(∇u + ∇uᵀ)·n A, the momentum flux u (u·n) A, and the face centre.
#[derive(Clone, Copy, Debug)]
pub struct FaceTerms {
    pub pressure: Vec3,
    pub viscous: Vec3,
    /// ν ∂u/∂n A alone (the traction of ν∇²u)
    pub viscous_normal: Vec3,
    pub flux: Vec3,
    pub x: Vec3,
}

impl Fields<'_> {
    /// The terms of face `f` of S.
    pub fn face(&self, f: &SurfaceFace) -> FaceTerms {
        let m = self.mesh;
        let k = f.face as usize;
        let face = &m.faces[k];
        let (lo, hi, a) = (face.lo as usize, face.hi as usize, m.axis(k));
        let area = m.area(k);
        // the face's centre: that of the finer cell's side
        let x = if m.h(hi) < m.h(lo) {
            m.side_centre(hi, 2 * a)
        } else {
            m.side_centre(lo, 2 * a + 1)
        };
        let mut pressure = [0.0; 3];
        pressure[a] = -f.sign * m.value_at(k, self.p) * area;
        let un = f.sign * self.uf[k] * area;
        let flux: Vec3 = std::array::from_fn(|c| m.value_at(k, &self.u[c]) * un);
        let (viscous, viscous_normal): (Vec3, Vec3) = if self.nu > 0.0 {
            let dn: Vec3 = std::array::from_fn(|c| m.grad_at(k, &self.u[c]));
            let full = std::array::from_fn(|c| {
                let transposed = if c == a {
                    dn[a]
                } else {
                    0.5 * (self.grad[lo][3 * a + c] + self.grad[hi][3 * a + c])
                };
                self.nu * (dn[c] + transposed) * f.sign * area
            });
            (
                full,
                std::array::from_fn(|c| self.nu * dn[c] * f.sign * area),
            )
        } else {
            ([0.0; 3], [0.0; 3])
        };
        FaceTerms {
            pressure,
            viscous,
            viscous_normal,
            flux,
            x,
        }
    }
}

/// ∂u_c/∂x_t on the owned cells by least squares over the face neighbours (the
/// offset across side s along its axis ±(h + h_n)/2, the tangential ones from
/// the centres): exact for a linear field on any mesh, the central difference on
/// a uniform one; with their ghosts. Collective.
pub fn central_gradients<F>(
    comm: &Comm,
    mesh: &FlowMesh,
    u: &[Vec<Real>; 3],
    needed: F,
) -> Vec<[Real; 9]>
where
    F: Fn(usize) -> bool + Sync,
{
    let n = mesh.n_own();
    let own: Vec<[Real; 9]> = (0..n)
        .into_par_iter()
        .map(|i| {
            if !needed(i) {
                return [0.0; 9];
            }
            let (h, xi) = (mesh.h(i), mesh.centre(i));
            let mut m = [[0.0; 3]; 3];
            let mut b = [[0.0; 3]; 3];
            for s in 0..FACES {
                let Some(across) = mesh.side_cells(i, s) else {
                    continue;
                };
                let (t, sign) = (s / 2, if s % 2 == 1 { 1.0 } else { -1.0 });
                for &j in &across {
                    let j = j as usize;
                    let xj = mesh.centre(j);
                    let d: Vec3 = std::array::from_fn(|a| {
                        if a == t {
                            sign * 0.5 * (h + mesh.h(j))
                        } else {
                            xj[a] - xi[a]
                        }
                    });
                    for r in 0..3 {
                        for c in 0..3 {
                            m[r][c] += d[r] * d[c];
                        }
                        for (c, bc) in b.iter_mut().enumerate() {
                            bc[r] += d[r] * (u[c][j] - u[c][i]);
                        }
                    }
                }
            }
            let mut g = [0.0; 9];
            if let Some(inv) = inverse(&m) {
                for c in 0..3 {
                    for t in 0..3 {
                        g[3 * c + t] = (0..3).map(|k| inv[t][k] * b[c][k]).sum();
                    }
                }
            }
            g
        })
        .collect();
    let mut flat = vec![0.0; 9 * mesh.n_local()];
    for (i, g) in own.iter().enumerate() {
        flat[9 * i..9 * i + 9].copy_from_slice(g);
    }
    mesh.exchange(comm, &mut flat, 9);
    flat.chunks(9)
        .map(|v| std::array::from_fn(|k| v[k]))
        .collect()
}

/// The inverse of a symmetric positive 3 × 3 matrix; None when singular.
fn inverse(m: &[[Real; 3]; 3]) -> Option<[[Real; 3]; 3]> {
    let c = |r: usize, k: usize| {
        let (r1, r2, k1, k2) = ((r + 1) % 3, (r + 2) % 3, (k + 1) % 3, (k + 2) % 3);
        m[r1][k1] * m[r2][k2] - m[r1][k2] * m[r2][k1]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    let scale = m[0][0] * m[1][1] * m[2][2];
    if !(det.abs() > 1e-12 * scale) {
        return None;
    }
    // the adjugate's transpose over the determinant
    Some(std::array::from_fn(|r| {
        std::array::from_fn(|k| c(k, r) / det)
    }))
}

/// The CV of one particle and one box over a step: what was taken at its start.
#[derive(Clone, Debug)]
struct Open {
    particle: usize,
    cells_margin: Real,
    bx: CvBox,
    /// None: the box does not hold this particle's forcing alone
    surface: Option<Surface>,
    /// per CV cell, V u and V r × u at the start
    m0: Vec<[Real; 6]>,
    /// per face of S, half the start's viscous − flux terms and their moments
    s0: Vec<[Real; 6]>,
    /// the same of ν ∂u/∂n alone (the balance with the step's own fluxes)
    s0_normal: Vec<[Real; 6]>,
    /// where its faces start in the flow's `flux_probe`
    probe_at: usize,
}

/// The CVs of a step, opened at its start (`ControlVolumes::open`) and closed at
/// its end (`close`).
#[derive(Clone, Debug, Default)]
pub struct ControlVolumes {
    open: Vec<Open>,
    revision: u64,
}

/// The margins of the boxes (surface cells beyond the bounding radius) when
/// `DlmfdParams::control_volume_cells` is not set otherwise.
pub const DEFAULT_CELLS: Real = 3.0;

impl ControlVolumes {
    /// At the start of a step: for each particle and each margin of `margins`,
    /// its box, S, and the start's momentum and half surface terms. Collective.
    pub fn open(
        comm: &Comm,
        flow: &Flow,
        particles: &[Particle],
        b: &Constraint,
        margins: &[Real],
    ) -> ControlVolumes {
        let mesh = &flow.mesh;
        let mut open = Vec::new();
        let extent = ForcingExtent::of(flow, particles, b);
        let near = Nearby::with_images(particles, b.images);
        for (q, p) in particles.iter().enumerate() {
            let h = extent.finest[q].map_or(Real::INFINITY, |l| flow.tree.domain().cell_size(l));
            for &cells in margins {
                let bx = CvBox::new(
                    flow.tree.domain(),
                    p.centre,
                    p.bounding_radius() + cells * h,
                );
                let alone = h.is_finite() && holds_alone(comm, flow, &extent, &near, &bx, q);
                let surface = if alone { Surface::of(mesh, &bx) } else { None };
                // the same answer on every rank
                let ok = comm.max_f64(if alone && surface.is_none() { 1.0 } else { 0.0 }) == 0.0;
                open.push(Open {
                    particle: q,
                    cells_margin: cells,
                    bx,
                    surface: if ok { surface } else { None },
                    m0: Vec::new(),
                    s0: Vec::new(),
                    s0_normal: Vec::new(),
                    probe_at: 0,
                });
            }
        }
        let mut at = 0;
        for o in open.iter_mut() {
            o.probe_at = at;
            at += o.surface.as_ref().map_or(0, |s| s.faces.len());
        }
        let mut cv = ControlVolumes {
            open,
            revision: mesh.revision,
        };
        if cv.open.iter().any(|o| o.surface.is_some()) {
            let boxes: Vec<&CvBox> = cv
                .open
                .iter()
                .filter(|o| o.surface.is_some())
                .map(|o| &o.bx)
                .collect();
            let grad = gradients_if_viscous(comm, flow, &boxes);
            let fields = Fields {
                mesh,
                u: &flow.u,
                uf: &flow.uf,
                p: &flow.p,
                grad: &grad,
                nu: flow.params.nu,
            };
            for o in cv.open.iter_mut() {
                let Some(s) = &o.surface else { continue };
                o.m0 = s
                    .cells
                    .par_iter()
                    .map(|&i| moments(mesh, &o.bx, &flow.u, i as usize))
                    .collect();
                let halves: Vec<([Real; 6], [Real; 6])> = s
                    .faces
                    .par_iter()
                    .map(|f| {
                        let t = fields.face(f);
                        let v: Vec3 = std::array::from_fn(|c| 0.5 * (t.viscous[c] - t.flux[c]));
                        let w: Vec3 = std::array::from_fn(|c| 0.5 * t.viscous_normal[c]);
                        (with_moment(&o.bx, t.x, v), with_moment(&o.bx, t.x, w))
                    })
                    .collect();
                (o.s0, o.s0_normal) = halves.into_iter().unzip();
            }
        }
        cv
    }

    /// The faces of every S, in order: the flow's `flux_probe` for the step.
    pub fn probe(&self) -> Vec<u32> {
        self.open
            .iter()
            .filter_map(|o| o.surface.as_ref())
            .flat_map(|s| s.faces.iter().map(|f| f.face))
            .collect()
    }

    /// At the end of a step of `dt`: per particle, its CV force and torque from
    /// each box (NaN when the box does not hold its forcing alone, or the mesh
    /// changed within the step). Collective.
    pub fn close(&self, comm: &Comm, flow: &Flow, dt: Real, rho: Real) -> Vec<Vec<CvForce>> {
        let n = self.open.iter().map(|o| o.particle + 1).max().unwrap_or(0);
        let mut out: Vec<Vec<CvForce>> = vec![Vec::new(); n];
        let mesh = &flow.mesh;
        let same_mesh = mesh.revision == self.revision;
        let any = same_mesh && self.open.iter().any(|o| o.surface.is_some());
        let grad = if any {
            let boxes: Vec<&CvBox> = self
                .open
                .iter()
                .filter(|o| o.surface.is_some())
                .map(|o| &o.bx)
                .collect();
            gradients_if_viscous(comm, flow, &boxes)
        } else {
            Vec::new()
        };
        let fields = Fields {
            mesh,
            u: &flow.u,
            uf: &flow.uf,
            p: &flow.p,
            grad: &grad,
            nu: flow.params.nu,
        };
        let a = flow.params.body_force;
        let probed = &flow.probed_flux;
        let probe_ok = probed.len() == self.probe().len();
        for o in &self.open {
            let nan = [Real::NAN; 3];
            let (force, torque, force_fluxes, torque_fluxes) = match (&o.surface, same_mesh) {
                (Some(s), true) => {
                    let nc = s.cells.len();
                    // per cell: −ΔM/Δt + a V (and moments); per face: the surface
                    // terms, with the quadrature's fluxes and with the step's own
                    let terms: Vec<([Real; 6], [Real; 6])> = (0..nc + s.faces.len())
                        .into_par_iter()
                        .map(|k| {
                            if k < nc {
                                let i = s.cells[k] as usize;
                                let m1 = moments(mesh, &o.bx, &flow.u, i);
                                let vol = mesh.volume(i);
                                let r = o.bx.offset(mesh.centre(i));
                                let ra = cross(r, a);
                                let e = std::array::from_fn(|c| {
                                    let body = if c < 3 { a[c] } else { ra[c - 3] };
                                    -(m1[c] - o.m0[k][c]) / dt + vol * body
                                });
                                (e, e)
                            } else {
                                let j = k - nc;
                                let f = &s.faces[j];
                                let t = fields.face(f);
                                let v: Vec3 = std::array::from_fn(|c| {
                                    t.pressure[c] + 0.5 * (t.viscous[c] - t.flux[c])
                                });
                                let e = with_moment(&o.bx, t.x, v);
                                let area = mesh.area(f.face as usize);
                                let scheme = match probe_ok {
                                    true => probed[o.probe_at + j],
                                    false => [Real::NAN; 3],
                                };
                                let w: Vec3 = std::array::from_fn(|c| {
                                    t.pressure[c] + 0.5 * t.viscous_normal[c]
                                        - scheme[c] * f.sign * area
                                });
                                let d = with_moment(&o.bx, t.x, w);
                                (
                                    std::array::from_fn(|c| e[c] + o.s0[j][c]),
                                    std::array::from_fn(|c| d[c] + o.s0_normal[j][c]),
                                )
                            }
                        })
                        .collect();
                    let total: [Real; 6] = std::array::from_fn(|c| {
                        rho * reduce::sum_by(comm, terms.len(), |k| terms[k].0[c])
                    });
                    let own: [Real; 6] = std::array::from_fn(|c| {
                        rho * reduce::sum_by(comm, terms.len(), |k| terms[k].1[c])
                    });
                    (
                        [total[0], total[1], total[2]],
                        [total[3], total[4], total[5]],
                        [own[0], own[1], own[2]],
                        [own[3], own[4], own[5]],
                    )
                }
                _ => (nan, nan, nan, nan),
            };
            out[o.particle].push(CvForce {
                cells: o.cells_margin,
                force,
                torque,
                force_fluxes,
                torque_fluxes,
            });
        }
        out
    }
}

/// V u and V r × u of cell `i` (r from the box centre).
fn moments(mesh: &FlowMesh, bx: &CvBox, u: &[Vec<Real>; 3], i: usize) -> [Real; 6] {
    let v = mesh.volume(i);
    let ui = [u[0][i], u[1][i], u[2][i]];
    let l = cross(bx.offset(mesh.centre(i)), ui);
    [
        v * ui[0],
        v * ui[1],
        v * ui[2],
        v * l[0],
        v * l[1],
        v * l[2],
    ]
}

/// (v, r × v) with r the offset of `x` from the box centre.
fn with_moment(bx: &CvBox, x: Vec3, v: Vec3) -> [Real; 6] {
    let t = cross(bx.offset(x), v);
    [v[0], v[1], v[2], t[0], t[1], t[2]]
}

/// The central gradients of the flow's velocity when it is viscous (else none).
/// Only on the cells that can touch a face of S: those within one cell size of a
/// box (zero elsewhere, never read).
fn gradients_if_viscous(comm: &Comm, flow: &Flow, boxes: &[&CvBox]) -> Vec<[Real; 9]> {
    if flow.params.nu > 0.0 {
        let m = &flow.mesh;
        let near = |i: usize| {
            let (x, h) = (m.centre(i), m.h(i));
            boxes.iter().any(|b| {
                let r = b.offset(x);
                (0..3).all(|a| r[a].abs() < b.half[a] + 2.0 * h)
            })
        };
        central_gradients(comm, m, &flow.u, near)
    } else {
        Vec::new()
    }
}

/// Whether `bx` holds every cell of particle `q`'s forcing (its stencils and
/// interior points) and none of another particle's; the same on every rank.
/// Only the particles whose forcing can reach into the box are asked
/// (`ForcingExtent::others_near`): the answer of asking them all.
fn holds_alone(
    comm: &Comm,
    flow: &Flow,
    extent: &ForcingExtent,
    near: &Nearby,
    bx: &CvBox,
    q: usize,
) -> bool {
    let tree = &flow.tree;
    let domain = tree.domain();
    let held_leaf = |g: usize| bx.holds(domain.cell_centre(tree.key(g)), tree.cell_size(g));
    let others = extent.others_near(near, q, bx.centre, bx.half, bx.periods());
    // the stencils: the same on every rank
    if !extent.stencil[q].iter().all(|&g| held_leaf(g))
        || others
            .iter()
            .any(|&s| extent.stencil[s].iter().any(|&g| held_leaf(g)))
    {
        return false;
    }
    let mesh = &flow.mesh;
    let held = |l: usize| bx.holds(mesh.centre(l), mesh.h(l));
    let bad = !extent.interior[q].iter().all(|&l| held(l))
        || others
            .iter()
            .any(|&s| extent.interior[s].iter().any(|&l| held(l)));
    comm.max_f64(if bad { 1.0 } else { 0.0 }) == 0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use octree::Tree;
    use parallel::Partition;

    /// The box of every test: half-width 1.3 around the origin, so that on the
    /// adaptive mesh S runs on both levels and across the level change.
    const HALF: Real = 1.3;

    fn torque_of(bx: &CvBox, x: Vec3, v: Vec3) -> Vec3 {
        cross(bx.offset(x), v)
    }

    /// A bounded box of side 8 at level 4 (h = 0.5), refined to level 5
    /// (h = 0.25) in −1 < x < 1.5, |y|, |z| < 1.5 when `adaptive`: the CV of
    /// half-width `HALF` has S on level-5 faces at y, z = ±1.25 and x = 1.25, on
    /// level-4 faces at x = −1.5 and on the step between them (coarse–fine faces).
    fn mesh(adaptive: bool) -> (Domain, FlowMesh) {
        let domain = Domain::new([1, 1, 1], [-4.0; 3], 8.0, [false; 3]).unwrap();
        let mut tree = Tree::uniform(domain.clone(), 4);
        if adaptive {
            let d = domain.clone();
            tree.refine_where(5, move |k| {
                let x = d.cell_centre(k);
                x[1].abs() < 1.5 && x[2].abs() < 1.5 && x[0] > -1.0 && x[0] < 1.5
            });
        }
        let part = Partition::by_work(&tree, 1, |_| 0.0);
        let mesh = FlowMesh::new(&Comm::Serial, &tree, &part);
        (domain, mesh)
    }

    fn cell_field(mesh: &FlowMesh, f: impl Fn(Vec3) -> Real) -> Vec<Real> {
        (0..mesh.n_local()).map(|l| f(mesh.centre(l))).collect()
    }

    /// The surface integrals of the fields given by closures, over the box of
    /// half-width `HALF` around the origin: (Σ force terms, Σ r × them), each of
    /// the three parts, and V_CV.
    struct Sums {
        pressure: Vec3,
        viscous: Vec3,
        flux: Vec3,
        torque_viscous: Vec3,
        volume: Real,
    }

    fn sums(
        mesh: &FlowMesh,
        domain: &Domain,
        u: [Vec<Real>; 3],
        uf: Vec<Real>,
        p: Vec<Real>,
        nu: Real,
    ) -> Sums {
        let comm = Comm::Serial;
        let bx = CvBox::new(domain, [0.0; 3], HALF);
        let s = Surface::of(mesh, &bx).expect("off the walls");
        let grad = central_gradients(&comm, mesh, &u, |_| true);
        let fields = Fields {
            mesh,
            u: &u,
            uf: &uf,
            p: &p,
            grad: &grad,
            nu,
        };
        let terms: Vec<FaceTerms> = s.faces.iter().map(|f| fields.face(f)).collect();
        let sum = |g: &(dyn Fn(&FaceTerms) -> Real + Sync)| {
            reduce::sum_by(&comm, terms.len(), |k| g(&terms[k]))
        };
        let tv: Vec<Vec3> = terms
            .iter()
            .map(|t| torque_of(&bx, t.x, t.viscous))
            .collect();
        Sums {
            pressure: std::array::from_fn(|c| sum(&|t| t.pressure[c])),
            viscous: std::array::from_fn(|c| sum(&|t| t.viscous[c])),
            flux: std::array::from_fn(|c| sum(&|t| t.flux[c])),
            torque_viscous: std::array::from_fn(|c| reduce::sum_by(&comm, tv.len(), |k| tv[k][c])),
            volume: s.volume(&comm, mesh),
        }
    }

    fn zero_u(mesh: &FlowMesh) -> [Vec<Real>; 3] {
        std::array::from_fn(|_| vec![0.0; mesh.n_local()])
    }

    #[test]
    fn a_uniform_pressure_gives_no_force_exactly() {
        // reference: exact (∮ n dS = 0 on a closed surface of leaf faces)
        for adaptive in [false, true] {
            let (d, m) = mesh(adaptive);
            let p = vec![1.7; m.n_local()];
            let s = sums(&m, &d, zero_u(&m), vec![0.0; m.faces.len()], p, 0.0);
            assert_eq!(s.pressure, [0.0; 3], "adaptive {adaptive}");
        }
    }

    #[test]
    fn a_linear_pressure_gives_minus_its_gradient_times_the_volume() {
        // reference: −∮ p n dS = −∫ ∇p dV = −G V_CV (Gauss), exact for a linear p
        // with the face interpolation (exact for linear fields, at level jumps too)
        let g = [0.3, -1.1, 0.7];
        for adaptive in [false, true] {
            let (d, m) = mesh(adaptive);
            let p = cell_field(&m, |x| 2.0 + g[0] * x[0] + g[1] * x[1] + g[2] * x[2]);
            let s = sums(&m, &d, zero_u(&m), vec![0.0; m.faces.len()], p, 0.0);
            for c in 0..3 {
                let want = -g[c] * s.volume;
                assert!(
                    (s.pressure[c] - want).abs() < 1e-12 * s.volume,
                    "adaptive {adaptive}, axis {c}: {} against {want}",
                    s.pressure[c]
                );
            }
            // the leaves' own volumes: the 3³ of the level-4 centres within 1.3
            // (±0.25, ±0.75, ±1.25), less where S runs on level-5 faces (2.5³ at least)
            if adaptive {
                assert!(s.volume > 15.6 && s.volume < 27.0, "{}", s.volume);
            } else {
                assert_eq!(s.volume, 27.0);
            }
        }
    }

    #[test]
    fn a_uniform_stream_carries_no_net_momentum() {
        // reference: U ∮ U·n dS = 0, to rounding (the face interpolation of a
        // uniform field at a level change is exact only to rounding)
        let w = [1.0, -0.25, 0.5];
        for adaptive in [false, true] {
            let (d, m) = mesh(adaptive);
            let u: [Vec<Real>; 3] = std::array::from_fn(|c| vec![w[c]; m.n_local()]);
            let uf: Vec<Real> = (0..m.faces.len()).map(|k| w[m.axis(k)]).collect();
            let s = sums(&m, &d, u, uf, vec![0.0; m.n_local()], 0.01);
            for c in 0..3 {
                assert!(s.flux[c].abs() < 1e-13, "adaptive {adaptive}: {:?}", s.flux);
                assert!(
                    s.viscous[c].abs() < 1e-13,
                    "adaptive {adaptive}: {:?}",
                    s.viscous
                );
            }
        }
    }

    #[test]
    fn a_linear_shear_has_the_exact_traction_on_each_face() {
        // reference: u = (γ y, 0, 0): σ_xy = σ_yx = ν γ, the traction ν γ (n_y, n_x, 0)
        // on each face (exact: the central differences are exact for a linear u);
        // its sum over a closed S and its moment vanish (a uniform symmetric stress)
        let (gamma, nu) = (0.8, 0.05);
        for adaptive in [false, true] {
            let (d, m) = mesh(adaptive);
            let mut u = zero_u(&m);
            u[0] = cell_field(&m, |x| gamma * x[1]);
            let bx = CvBox::new(&d, [0.0; 3], HALF);
            let s = Surface::of(&m, &bx).unwrap();
            let grad = central_gradients(&Comm::Serial, &m, &u, |_| true);
            let uf = vec![0.0; m.faces.len()];
            let p = vec![0.0; m.n_local()];
            let fields = Fields {
                mesh: &m,
                u: &u,
                uf: &uf,
                p: &p,
                grad: &grad,
                nu,
            };
            for f in &s.faces {
                let a = m.axis(f.face as usize);
                let area = m.area(f.face as usize);
                let t = fields.face(f);
                let mut want = [0.0; 3];
                match a {
                    0 => want[1] = nu * gamma * f.sign * area,
                    1 => want[0] = nu * gamma * f.sign * area,
                    _ => {}
                }
                for c in 0..3 {
                    assert!(
                        (t.viscous[c] - want[c]).abs() < 1e-14,
                        "{t:?} against {want:?}"
                    );
                }
            }
            let s = sums(&m, &d, u.clone(), uf.clone(), p.clone(), nu);
            for c in 0..3 {
                assert!(s.viscous[c].abs() < 1e-13 && s.torque_viscous[c].abs() < 1e-13);
            }
        }
    }

    #[test]
    fn a_rigid_rotation_has_no_viscous_traction_and_a_parabola_its_laplacian() {
        // reference: u = Ω × x has ∇u + ∇uᵀ = 0, no traction (exact: the least
        // squares gradients of a linear field are, on any mesh); u = (y², 0, 0):
        // ∮ ν (∇u + ∇uᵀ)·n dS = ∫ ν ∇²u dV = 2 ν V_CV along x (exact: the face
        // gradients of a parabola are, and its transposed part ∂u_y/∂x = 0)
        let nu = 0.1;
        let om = [0.2, -0.5, 0.9];
        for adaptive in [false, true] {
            let (d, m) = mesh(adaptive);
            let u: [Vec<Real>; 3] = std::array::from_fn(|c| cell_field(&m, |x| cross(om, x)[c]));
            let uf = vec![0.0; m.faces.len()];
            let p = vec![0.0; m.n_local()];
            let s = sums(&m, &d, u, uf.clone(), p.clone(), nu);
            for c in 0..3 {
                assert!(
                    s.viscous[c].abs() < 1e-13,
                    "adaptive {adaptive}: {:?}",
                    s.viscous
                );
            }
        }
        let (d, m) = mesh(false);
        let mut u = zero_u(&m);
        u[0] = cell_field(&m, |x| x[1] * x[1]);
        let s = sums(
            &m,
            &d,
            u,
            vec![0.0; m.faces.len()],
            vec![0.0; m.n_local()],
            nu,
        );
        let want = 2.0 * nu * s.volume;
        assert!(
            (s.viscous[0] - want).abs() < 1e-12 * want,
            "{} against {want}",
            s.viscous[0]
        );
        assert!(s.viscous[1].abs() < 1e-12 && s.viscous[2].abs() < 1e-12);
    }

    #[test]
    fn the_box_leaves_out_the_cells_on_a_bounded_side() {
        // reference: exact (the definition in the module notes)
        let d = Domain::new([1, 1, 1], [0.0; 3], 1.0, [true, false, false]).unwrap();
        let bx = CvBox::new(&d, [0.05, 0.5, 0.5], 0.3);
        // across the periodic side by the minimum image
        assert!(bx.holds([0.95, 0.5, 0.5], 0.1));
        assert!(!bx.holds([0.7, 0.5, 0.5], 0.1));
        let wide = CvBox::new(&d, [0.5, 0.5, 0.5], 0.8);
        assert!(wide.holds([0.45, 0.2, 0.5], 0.1));
        // a cell touching y = 0 is out, whatever the box
        assert!(!wide.holds([0.45, 0.05, 0.5], 0.1));
        assert_eq!(wide.half[0], 0.5);
    }
}
