//! `octograin bench navier-stokes`: the 3-D Taylor–Green vortex of the Gerris deck
//! `peers/gerris/taylor_green.gfs` (periodic unit box, u = sin 2πx cos 2πy cos 2πz,
//! v = −cos 2πx sin 2πy cos 2πz, w = 0, ν = 0.01), a fixed number of steps on
//! uniform meshes and on a mesh with a refined band: cells·steps per second per
//! core, bytes per cell, the time of each named stage, and a rank-independent
//! checksum of the velocity.

use flow::{Boundaries, Flow, FlowParams, NoHooks};
use math::Vec3;
use octree::{Domain, Key, Tree};
use parallel::{reduce, Comm, Partition};
use serde::Serialize;
use std::f64::consts::PI;
use std::time::Instant;

#[derive(Clone, Debug, Serialize)]
pub struct Record {
    pub mesh: String,
    pub cells: usize,
    pub ranks: usize,
    pub threads: usize,
    pub steps: u64,
    pub cells_steps_per_s_per_core: f64,
    pub us_per_cell_per_step: f64,
    pub bytes_per_cell: f64,
    /// bytes per cell by owner: the flow's fields, its face velocities, its
    /// mesh lists and the multigrid hierarchies (global, over the cells)
    pub bytes_by_part: Vec<(String, f64)>,
    pub stages: Vec<(String, f64)>,
    pub kinetic_energy: f64,
    pub max_divergence: f64,
    pub setup_s: f64,
    pub checksum: String,
    /// the pressure solver's finest rows at the end, this rank's
    pub rows: multigrid::Rows,
}

pub fn taylor_green(x: Vec3) -> Vec3 {
    let k = 2.0 * PI;
    [
        (k * x[0]).sin() * (k * x[1]).cos() * (k * x[2]).cos(),
        -(k * x[0]).cos() * (k * x[1]).sin() * (k * x[2]).cos(),
        0.0,
    ]
}

/// The uniform mesh of `level`, or with `band` a band z ∈ [0.3, 0.6] one level finer.
pub fn mesh(level: u8, band: bool) -> Tree {
    let d = Domain::new([1, 1, 1], [0.0; 3], 1.0, [true; 3]).expect("valid");
    let mut t = Tree::uniform(d.clone(), level);
    if band {
        t.refine_where(level + 1, |k: Key| {
            let c = d.cell_centre(k);
            c[2] > 0.3 && c[2] < 0.6
        });
    }
    t
}

/// Wavelet adaptation every `every` steps between `min` and `max` level, or none.
#[derive(Clone, Copy, Debug)]
pub struct Adaptive {
    pub every: u64,
    pub tolerance: f64,
    pub min: u8,
    pub max: u8,
}

pub fn measure(comm: &Comm, name: &str, tree: Tree, steps: u64) -> Result<Record, crate::Error> {
    measure_adaptive(comm, name, tree, steps, None)
}

pub fn measure_adaptive(
    comm: &Comm,
    name: &str,
    tree: Tree,
    steps: u64,
    adaptive: Option<Adaptive>,
) -> Result<Record, crate::Error> {
    let d = tree.domain().clone();
    let part = Partition::by_work(&tree, comm.size(), |_| 0.0);
    let t0 = Instant::now();
    let params = FlowParams {
        nu: 0.01,
        cfl: 0.8,
        tolerance: 1e-3,
        ..FlowParams::default()
    };
    let mut flow = Flow::new(
        comm,
        tree,
        part,
        Boundaries::walls(&d),
        params,
        taylor_green,
    )?;
    let setup_s = t0.elapsed().as_secs_f64();
    flow.stages = Default::default();
    let t1 = Instant::now();
    let mut maxdiv: f64 = 0.0;
    let mut cell_steps = 0.0;
    for s in 0..steps {
        if let Some(a) = adaptive {
            if s % a.every == 0 {
                let p = flow::AdaptParams {
                    tolerance: a.tolerance,
                    min_level: a.min,
                    max_level: a.max,
                    wavelet_max_level: a.max,
                };
                let t = Instant::now();
                flow.adapt(comm, &p, |_| None)?;
                let dt = t.elapsed().as_secs_f64();
                flow.stages.time("adapt", || ());
                if let Some(i) = flow.stages.names.iter().position(|n| *n == "adapt") {
                    flow.stages.seconds[i] += dt;
                }
            }
        }
        cell_steps += flow.tree.len() as f64;
        let st = flow.advance(comm, &mut NoHooks)?;
        maxdiv = maxdiv.max(st.max_divergence);
    }
    let cells = flow.tree.len();
    let wall = t1.elapsed().as_secs_f64();
    let n = flow.n_own();
    let m = &flow.mesh;
    let ke = 0.5
        * reduce::sum_by(comm, n, |i| {
            m.volume(i) * (0..3).map(|c| flow.u[c][i].powi(2)).sum::<f64>()
        });
    let leaves = &flow.tree.leaves()[flow.mesh.layout.lo..flow.mesh.layout.lo + n];
    let sum: u64 = (0..3).fold(0u64, |a, c| {
        a.wrapping_add(reduce::checksum(comm, leaves, &flow.u[c][..n]).rotate_left(c as u32 * 7))
    });
    let threads = rayon::current_num_threads();
    let cores = (comm.size() * threads) as f64;
    let parts = bytes_by_part(&flow);
    let bytes: usize = parts.iter().map(|p| p.1).sum();
    let per_cell = |b: usize| comm.sum_u64(b as u64) as f64 / cells as f64;
    Ok(Record {
        mesh: name.into(),
        cells,
        ranks: comm.size(),
        threads,
        steps,
        cells_steps_per_s_per_core: cell_steps / wall / cores,
        us_per_cell_per_step: wall * cores * 1e6 / cell_steps,
        bytes_per_cell: per_cell(bytes),
        bytes_by_part: parts
            .iter()
            .map(|&(name, b)| (name.to_string(), per_cell(b)))
            .collect(),
        stages: flow
            .stages
            .names
            .iter()
            .map(|s| s.to_string())
            .zip(flow.stages.seconds.iter().copied())
            .collect(),
        kinetic_energy: ke,
        max_divergence: maxdiv,
        setup_s,
        checksum: format!("{sum:016x}"),
        rows: flow.pressure_rows(),
    })
}

/// Bytes held by the flow's arrays and its multigrid solvers on this rank, by
/// owner.
fn bytes_by_part(flow: &Flow) -> Vec<(&'static str, usize)> {
    let nloc = flow.mesh.n_local();
    let fields = 8 * nloc * (3 + 1 + 1 + 3); // u, p, phi_mac, g
    let faces = flow.mesh.faces.len() * 8 + flow.mesh.bfaces.len() * 8; // uf, ubf
    let mut parts = vec![("fields", fields), ("face velocities", faces)];
    parts.extend(flow.mesh.bytes_by_part());
    parts.push(("multigrid", flow.solver_bytes()));
    parts
}
