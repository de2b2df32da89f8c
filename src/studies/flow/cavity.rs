//! `octograin validate cavity`: the lid-driven square cavity at Re = 100 and 400
//! against the centre-line profiles of Ghia, Ghia & Shin (1982), "High-Re
//! solutions for incompressible flow using the Navier–Stokes equations and a
//! multigrid method", J. Comput. Phys. 48:387–411, Tables I and II.
//!
//! The cavity is [0,1]² with the lid y = 1 sliding at U = 1 along x and the other
//! walls at rest; Re = U L / ν. It is run quasi-2-D: 4 × 4 roots of 0.25 and one
//! root thick in z, periodic across z (cubes refine isotropically, so every
//! column in z holds as many cells as a root holds across). The mesh is graded
//! towards the four walls, where the boundary layers and the lid-corner
//! singularities are. Each Re runs on three meshes, coarse to fine; each finer
//! mesh starts from the coarser steady state (mesh sequencing) and every run
//! stops when max |Δu|/Δt over the cells falls below `STEADY_RATE` (or at a time
//! cap, reported). u(x = 0.5, y) and v(x, y = 0.5) are the z-averaged cell values
//! of the cells on either side of the centre line (the line is a face of every
//! level), interpolated linearly between cell centres and the wall values.
//!
//! Figures: per Re and mesh, the max deviation from Ghia's tabulated points as a
//! fraction of the lid speed; the gate, ≤ 0.02 of U, applies on the finest mesh.

use super::cases::{case_file, shifted};
use crate::setup::mesh;
use crate::studies::report::Figure;
use case::Case;
use flow::{Boundaries, Flow, FlowParams, NoHooks, Wall};
use math::{Real, Vec3};
use octree::Tree;
#[cfg(test)]
use octree::{Domain, Key};
use parallel::{Comm, Partition};
use std::time::Instant;

/// Lid speed.
const LID: Real = 1.0;
/// Steady when max |Δu|/Δt (per unit time, over cells and components) is below this.
const STEADY_RATE: Real = 1e-4;
/// Gate on the finest mesh: max |u − u_Ghia| / U.
const GATE: Real = 0.02;

// Ghia, Ghia & Shin 1982, J. Comput. Phys. 48:387, Table I: u/U along the vertical
// centre line x = 0.5 (their 129 × 129 grid), ordered by y. Transcribed from
// CliMA/Oceananigans.jl validation/lid_driven_cavity/plot_lid_driven_cavity.py
// (commit 9a7dd0b7, "Data from tables 1, 2, and 4 of Ghia et al. (1982)") and
// checked value by value against three other independent transcriptions (a
// Julia FEEC cavity script, a Python table of all seven Re columns, a C header);
// all agree on every value used here.
const GHIA_Y: [Real; 17] = [
    0.0000, 0.0547, 0.0625, 0.0703, 0.1016, 0.1719, 0.2813, 0.4531, 0.5000, 0.6172, 0.7344, 0.8516,
    0.9531, 0.9609, 0.9688, 0.9766, 1.0000,
];
const GHIA_U_100: [Real; 17] = [
    0.00000, -0.03717, -0.04192, -0.04775, -0.06434, -0.10150, -0.15662, -0.21090, -0.20581,
    -0.13641, 0.00332, 0.23151, 0.68717, 0.73722, 0.78871, 0.84123, 1.00000,
];
const GHIA_U_400: [Real; 17] = [
    0.00000, -0.08186, -0.09266, -0.10338, -0.14612, -0.24299, -0.32726, -0.17119, -0.11477,
    0.02135, 0.16256, 0.29093, 0.55892, 0.61756, 0.68439, 0.75837, 1.00000,
];
// Table II: v/U along the horizontal centre line y = 0.5, ordered by x (same sources).
const GHIA_X: [Real; 17] = [
    0.0000, 0.0625, 0.0703, 0.0781, 0.0938, 0.1563, 0.2266, 0.2344, 0.5000, 0.8047, 0.8594, 0.9063,
    0.9453, 0.9531, 0.9609, 0.9688, 1.0000,
];
const GHIA_V_100: [Real; 17] = [
    0.00000, 0.09233, 0.10091, 0.10890, 0.12317, 0.16077, 0.17507, 0.17527, 0.05454, -0.24533,
    -0.22445, -0.16914, -0.10313, -0.08864, -0.07391, -0.05906, 0.00000,
];
const GHIA_V_400: [Real; 17] = [
    0.00000, 0.18360, 0.19713, 0.20920, 0.22965, 0.28124, 0.30203, 0.30174, 0.05186, -0.38598,
    -0.44993, -0.23827, -0.22847, -0.19254, -0.15663, -0.12146, 0.00000,
];
/// Table II, Re = 400, x = 0.9063: printed −0.23827, which breaks the profile
/// (−0.44993 at 0.8594, −0.22847 at 0.9453, and the Re 100 and 1000 columns
/// are smooth there); one transcription carries −0.33827 instead, most carry the
/// printed value. We keep the printed value, leave it out of the gate, and report
/// its deviation as a figure of its own; no substitute is invented.
const SUSPECT_V_400: usize = 11;

#[cfg(test)]
/// A graded mesh (the tests' reference for the case files' `walls` bands): `base` everywhere, refined to `finest` within `band` cells of a wall.
#[derive(Clone, Copy, Debug)]
struct Grading {
    base: u8,
    finest: u8,
    band: Real,
}

#[cfg(test)]
fn domain() -> Domain {
    Domain::new([4, 4, 1], [0.0; 3], 0.25, [false, false, true]).expect("valid cavity domain")
}

#[cfg(test)]
fn graded(g: Grading) -> Tree {
    let d = domain();
    let mut tree = Tree::uniform(d.clone(), g.base);
    tree.refine_where(g.finest, |k: Key| {
        let c = d.cell_centre(k);
        let h = d.cell_size(k.level());
        let wall = c[0].min(1.0 - c[0]).min(c[1]).min(1.0 - c[1]) - 0.5 * h;
        wall < g.band * h
    });
    tree
}

/// A flow run to steady state (or to the time cap).
struct Steady {
    flow: Flow,
    cells: usize,
    /// max |Δu|/Δt of the last step
    rate: Real,
    wall_s: Real,
}

fn run_steady<F: Fn(Vec3) -> Vec3>(
    comm: &Comm,
    tree: Tree,
    re: Real,
    init: F,
    t_cap: Real,
) -> Result<Steady, crate::Error> {
    let t0 = Instant::now();
    let d = tree.domain().clone();
    let cells = tree.len();
    let part = Partition::by_work(&tree, comm.size(), |_| 0.0);
    let mut bc = Boundaries::walls(&d);
    bc.sides[3] = Wall::NoSlip {
        velocity: [LID, 0.0, 0.0],
    };
    // dt ≤ cfl·h_min/U, the lid speed on the finest cell: the fluid starts at rest,
    // where the cell CFL alone would allow any step
    let h_min = d.cell_size(tree.max_level());
    let cfl = 0.8;
    let params = FlowParams {
        nu: LID / re,
        cfl,
        tolerance: 1e-9,
        dt_max: cfl * h_min / LID,
        ..FlowParams::default()
    };
    let mut flow = Flow::new(comm, tree, part, bc, params, init)?;
    let mut rate = Real::INFINITY;
    while flow.t < t_cap && rate >= STEADY_RATE {
        let n = flow.n_own();
        let old: [Vec<Real>; 3] = std::array::from_fn(|c| flow.u[c][..n].to_vec());
        let st = flow.advance(comm, &mut NoHooks)?;
        let du = (0..3)
            .map(|c| {
                (0..n)
                    .map(|i| (flow.u[c][i] - old[c][i]).abs())
                    .fold(0.0, Real::max)
            })
            .fold(0.0, Real::max);
        rate = comm.max_f64(du) / st.dt;
    }
    Ok(Steady {
        flow,
        cells,
        rate,
        wall_s: t0.elapsed().as_secs_f64(),
    })
}

/// The z-averaged profile of component `c` along the line x_a = 0.5, as (x_b, value)
/// ordered along b, from the cells on either side of the line, with the wall values
/// at x_b = 0 and 1.
fn centre_line(
    comm: &Comm,
    flow: &Flow,
    a: usize,
    b: usize,
    c: usize,
    walls: [Real; 2],
) -> Vec<(Real, Real)> {
    let m = &flow.mesh;
    let mut local: Vec<Real> = Vec::new();
    for i in 0..flow.n_own() {
        let x = m.centre(i);
        let h = m.h(i);
        if ((x[a] - 0.5).abs() - 0.5 * h).abs() < 1e-9 * h {
            let v = m.volume(i);
            local.extend([x[b], v * flow.u[c][i], v]);
        }
    }
    let all = comm.allgatherv(&local);
    let mut rows: Vec<[Real; 3]> = all.chunks(3).map(|r| [r[0], r[1], r[2]]).collect();
    rows.sort_by(|p, q| p[0].total_cmp(&q[0]));
    let mut out: Vec<(Real, Real)> = vec![(0.0, walls[0])];
    let mut k = 0;
    while k < rows.len() {
        let (pos, mut vu, mut vol) = (rows[k][0], 0.0, 0.0);
        while k < rows.len() && (rows[k][0] - pos).abs() < 1e-12 {
            vu += rows[k][1];
            vol += rows[k][2];
            k += 1;
        }
        out.push((pos, vu / vol));
    }
    out.push((1.0, walls[1]));
    out
}

/// Linear interpolation in an ordered profile.
fn interpolate(profile: &[(Real, Real)], s: Real) -> Real {
    let j = profile
        .partition_point(|p| p.0 <= s)
        .clamp(1, profile.len() - 1);
    let ((s0, v0), (s1, v1)) = (profile[j - 1], profile[j]);
    v0 + (v1 - v0) * (s - s0) / (s1 - s0)
}

/// Deviations |sim − Ghia| / U at the tabulated points: (u line, v line).
fn deviations(comm: &Comm, flow: &Flow, re: u32) -> (Vec<Real>, Vec<Real>) {
    let (gu, gv) = if re == 100 {
        (&GHIA_U_100, &GHIA_V_100)
    } else {
        (&GHIA_U_400, &GHIA_V_400)
    };
    // u along x = 0.5, ordered by y (walls: 0 at y = 0, the lid at y = 1)
    let pu = centre_line(comm, flow, 0, 1, 0, [0.0, LID]);
    // v along y = 0.5, ordered by x
    let pv = centre_line(comm, flow, 1, 0, 1, [0.0, 0.0]);
    let du = GHIA_Y
        .iter()
        .zip(gu)
        .map(|(&y, &g)| (interpolate(&pu, y) - g).abs() / LID)
        .collect();
    let dv = GHIA_X
        .iter()
        .zip(gv)
        .map(|(&x, &g)| (interpolate(&pv, x) - g).abs() / LID)
        .collect();
    (du, dv)
}

/// The cell velocities of `flow` gathered on every rank, by global leaf index.
fn gathered(comm: &Comm, flow: &Flow) -> Vec<Real> {
    let n = flow.n_own();
    let mut local = Vec::with_capacity(4 * n);
    for i in 0..n {
        let g = flow.mesh.layout.global(i);
        local.extend([g as Real, flow.u[0][i], flow.u[1][i], flow.u[2][i]]);
    }
    let mut u = vec![0.0; 3 * flow.tree.len()];
    for r in comm.allgatherv(&local).chunks(4) {
        let g = r[0] as usize;
        u[3 * g..3 * g + 3].copy_from_slice(&r[1..4]);
    }
    u
}

#[cfg(test)]
/// The meshes, coarse to fine: one level coarser than the finest in the core, the
/// finest where a cell of each level lies within `BAND` of its own size from a wall
/// (so the finest level reaches about 0.15 into the cavity on the 64-across mesh,
/// past the Ghia points nearest the walls). The finest is 64 cells across: on two
/// cores a 128-across mesh (≥ 77 000 cells, halved time step) takes longer than
/// the whole case's budget at Re 400.
fn meshes(quick: bool) -> Vec<Grading> {
    const BAND: Real = 4.0;
    let finest: Vec<u8> = if quick { vec![3] } else { vec![2, 3, 4] };
    finest
        .into_iter()
        .map(|f| Grading {
            base: f - 1,
            finest: f,
            band: BAND,
        })
        .collect()
}

pub fn run(comm: &Comm, quick: bool) -> Result<Vec<Figure>, crate::Error> {
    let source = "Ghia, Ghia & Shin 1982, JCP 48:387, Tables I-II";
    let res: Vec<u32> = if quick { vec![100] } else { vec![100, 400] };
    let shifts: Vec<i32> = if quick { vec![-1] } else { vec![-2, -1, 0] };
    let mut out = Vec::new();
    for &re in &res {
        // cases/cavity_re{100,400}.toml: the finest mesh, ν = U/Re, the time cap
        let case = case_file(&format!("cavity_re{re}.toml"))?;
        let t_cap = case.flow.as_ref().map_or(60.0, |f| f.end_time);
        let grades: Vec<Case> = shifts.iter().map(|&s| shifted(&case, s)).collect();
        // the previous mesh's steady state: its tree and gathered velocities
        let mut previous: Option<(Tree, Vec<Real>)> = None;
        for (m, g) in grades.iter().enumerate() {
            let finest_mesh = m + 1 == grades.len();
            let tree = mesh::initial(g)?;
            let init = |x: Vec3| -> Vec3 {
                match &previous {
                    Some((t, u)) => {
                        let d = t.domain();
                        let i = d.locate(x).map(|p| t.leaf_at(p)).expect("inside");
                        [u[3 * i], u[3 * i + 1], u[3 * i + 2]]
                    }
                    None => [0.0; 3],
                }
            };
            let s = run_steady(comm, tree, re as Real, init, t_cap)?;
            let (du, dv) = deviations(comm, &s.flow, re);
            let mut dv_gated = dv.clone();
            if re == 400 {
                dv_gated[SUSPECT_V_400] = 0.0;
            }
            let dev = du.iter().chain(&dv_gated).fold(0.0, |a: Real, &b| a.max(b));
            let across = 4u32 << g.mesh.max_level;
            let gate = if finest_mesh && !quick {
                GATE
            } else {
                Real::INFINITY
            };
            let label = format!(
                "cavity Re {re} {across} across (levels {}-{})",
                g.mesh.level, g.mesh.max_level
            );
            out.push(Figure::new(
                &label,
                "max |u - Ghia| / U",
                dev,
                0.0,
                gate,
                false,
                source,
                s.cells,
                s.flow.step,
                s.wall_s,
            ));
            if re == 400 {
                out.push(Figure::new(
                    &format!("{label} v(0.9063), suspect entry"),
                    "|v - Ghia| / U (not gated)",
                    dv[SUSPECT_V_400],
                    GHIA_V_400[SUSPECT_V_400],
                    Real::INFINITY,
                    false,
                    "Ghia Table II as printed",
                    s.cells,
                    s.flow.step,
                    0.0,
                ));
            }
            out.push(Figure::new(
                &format!("{label} steadiness at t = {:.1}", s.flow.t),
                "max |du/dt|",
                s.rate,
                0.0,
                if finest_mesh && !quick {
                    STEADY_RATE
                } else {
                    Real::INFINITY
                },
                false,
                "steady state",
                s.cells,
                s.flow.step,
                0.0,
            ));
            previous = Some((s.flow.tree.clone(), gathered(comm, &s.flow)));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The case files' meshes (a `walls` band, shifted by level) are the
    /// wall-graded meshes built cell by cell: `band` cells of each level within a
    /// wall refined once.
    #[test]
    fn case_file_meshes_are_the_graded_meshes() {
        for re in [100, 400] {
            let case = case_file(&format!("cavity_re{re}.toml")).expect("case file");
            for (s, g) in [-2, -1, 0].into_iter().zip(meshes(false)) {
                let from_case = mesh::initial(&shifted(&case, s)).expect("mesh");
                assert_eq!(from_case.leaves(), graded(g).leaves(), "Re {re}, shift {s}");
            }
        }
    }

    #[test]
    fn ghia_tables_are_ordered_and_end_at_the_walls() {
        // expected: positions strictly increasing from wall to wall; u = 0 at the
        // bottom and U at the lid, v = 0 at both side walls
        for s in [&GHIA_Y, &GHIA_X] {
            assert!(s.windows(2).all(|w| w[0] < w[1]));
            assert_eq!((s[0], s[16]), (0.0, 1.0));
        }
        for u in [&GHIA_U_100, &GHIA_U_400] {
            assert_eq!((u[0], u[16]), (0.0, LID));
        }
        for v in [&GHIA_V_100, &GHIA_V_400] {
            assert_eq!((v[0], v[16]), (0.0, 0.0));
        }
        assert_eq!(GHIA_X[SUSPECT_V_400], 0.9063);
    }

    #[test]
    fn centre_lines_of_linear_fields_are_exact() {
        // expected: u = y and v = x (both divergence-free) sampled on the centre
        // lines of a graded mesh come back exactly, level jumps included
        let comm = Comm::Serial;
        let tree = graded(Grading {
            base: 1,
            finest: 3,
            band: 2.0,
        });
        let d = tree.domain().clone();
        let part = Partition::uniform(&tree, 1);
        let flow = Flow::new(
            &comm,
            tree,
            part,
            Boundaries::walls(&d),
            FlowParams::default(),
            |x| [x[1], x[0], 0.0],
        )
        .expect("flow");
        let pu = centre_line(&comm, &flow, 0, 1, 0, [0.0, 1.0]);
        let pv = centre_line(&comm, &flow, 1, 0, 1, [0.0, 1.0]);
        for s in GHIA_Y.iter().chain(&GHIA_X) {
            assert!((interpolate(&pu, *s) - s).abs() < 1e-12);
            assert!((interpolate(&pv, *s) - s).abs() < 1e-12);
        }
    }
}
