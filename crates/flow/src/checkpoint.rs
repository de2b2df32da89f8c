//! Checkpoints of a flow (HDF5, through `io::checkpoint`: the leaves, u, p and g
//! on every leaf, time and step), and a driver that runs steps, writes a
//! checkpoint every N steps and, when a step fails (a non-finite value, a CFL
//! number past its limit, a solver that does not converge), stops with the error
//! and the last good checkpoint, leaving everything already written intact.
//!
//! The face velocities are stored per leaf and side (`uf0`..`uf5`: the face on
//! side s of a leaf, held by the finer leaf of the two, NaN on the coarser one),
//! with the MAC potential that warm-starts the next MAC solve, so that a resumed
//! run continues bit for bit like the uninterrupted one, on any number of ranks.
//! A checkpoint without them (an older one) has its face velocities rebuilt from
//! the cells and projected instead. The last step size (the next step may grow by
//! at most `dt_growth` times it) is stored as its bit pattern (`last_dt_bits`), a
//! JSON decimal not being guaranteed to read back to the same bits.
//!
//! A coupled model stores its own state beside the flow's in the same file
//! (`save_with`: a JSON object under the key `dlmfd` of the metadata, covered by
//! the checksum); `load` refuses such a checkpoint (a flow alone would drop the
//! particles), `load_from` hands it over to the model that wrote it.

use super::boundary::Boundaries;
use super::error::FlowError;
use super::hooks::Hooks;
use super::solver::{Flow, FlowParams};
use io::{self, Checkpoint};
use octree::{Domain, Key, Tree};
use parallel::{Comm, Partition};
use std::path::{Path, PathBuf};

const FIELDS: [&str; 7] = ["u", "v", "w", "p", "gx", "gy", "gz"];
/// The face velocities by leaf side, and the MAC potential.
const FACE_FIELDS: [&str; 7] = ["uf0", "uf1", "uf2", "uf3", "uf4", "uf5", "phi_mac"];

impl Flow {
    /// The face velocities on the owned leaves' sides (see the module doc).
    fn face_slots(&self) -> [Vec<f64>; 6] {
        let m = &self.mesh;
        let n = self.n_own();
        let mut slot: [Vec<f64>; 6] = std::array::from_fn(|_| vec![f64::NAN; n]);
        for (k, f) in m.faces.iter().enumerate() {
            let (lo, hi, a) = (f.lo as usize, f.hi as usize, m.axis(k));
            if lo < n && m.level[lo] >= m.level[hi] {
                slot[2 * a + 1][lo] = self.uf[k];
            }
            if hi < n && m.level[hi] >= m.level[lo] {
                slot[2 * a][hi] = self.uf[k];
            }
        }
        for (b, bf) in m.bfaces.iter().enumerate() {
            slot[bf.face as usize][bf.cell as usize] = self.ubf[b];
        }
        slot
    }

    /// Set the face velocities from owned side slots (exchanged to the ghosts).
    fn set_face_slots(&mut self, comm: &Comm, owned: Vec<Vec<f64>>) {
        let nloc = self.mesh.n_local();
        let slot: Vec<Vec<f64>> = owned
            .into_iter()
            .map(|mut v| {
                v.resize(nloc, f64::NAN);
                self.mesh.exchange(comm, &mut v, 1);
                v
            })
            .collect();
        let m = &self.mesh;
        for (k, f) in m.faces.iter().enumerate() {
            let (lo, hi, a) = (f.lo as usize, f.hi as usize, m.axis(k));
            self.uf[k] = if m.level[lo] >= m.level[hi] {
                slot[2 * a + 1][lo]
            } else {
                slot[2 * a][hi]
            };
        }
        for (b, bf) in m.bfaces.iter().enumerate() {
            self.ubf[b] = slot[bf.face as usize][bf.cell as usize];
        }
    }
}

/// The metadata of a checkpoint (JSON; `Null` when it is not JSON).
pub fn meta(ck: &Checkpoint) -> serde_json::Value {
    serde_json::from_str(&ck.case_text).unwrap_or(serde_json::Value::Null)
}

/// Why a run of steps stopped early.
#[derive(Debug, thiserror::Error)]
#[error("{source}{}", match .last_checkpoint { Some(p) => format!("; the last good checkpoint is {}", p.display()), None => "; no checkpoint was written before it".into() })]
pub struct RunError {
    pub source: FlowError,
    pub last_checkpoint: Option<PathBuf>,
}

impl Flow {
    /// Write this flow's state to `path` (atomically: a temporary file renamed).
    pub fn save(&self, comm: &Comm, path: &Path) -> Result<(), FlowError> {
        self.save_with(comm, path, None)
    }

    /// `save`, with a coupled model's state `dlmfd` in the metadata (see the module doc).
    pub fn save_with(
        &self,
        comm: &Comm,
        path: &Path,
        dlmfd: Option<serde_json::Value>,
    ) -> Result<(), FlowError> {
        let n = self.n_own();
        let d = self.tree.domain();
        let mut fields: Vec<(String, Vec<f64>)> = [
            &self.u[0], &self.u[1], &self.u[2], &self.p, &self.g[0], &self.g[1], &self.g[2],
        ]
        .iter()
        .zip(FIELDS)
        .map(|(v, name)| (name.to_string(), comm.allgatherv(&v[..n])))
        .collect();
        let slots = self.face_slots();
        for (v, name) in slots
            .iter()
            .chain([&self.phi_mac[..n].to_vec()])
            .zip(FACE_FIELDS)
        {
            fields.push((name.to_string(), comm.allgatherv(v)));
        }
        let mut meta = serde_json::json!({
            "params": self.params,
            "last_dt": self.last.dt,
            "last_dt_bits": self.last.dt.to_bits(),
        });
        if let Some(d) = dlmfd {
            meta["dlmfd"] = d;
        }
        let ck = Checkpoint {
            format_version: io::CHECKPOINT_FORMAT_VERSION,
            step: self.step,
            time: self.t,
            domain_roots: d.roots(),
            domain_origin: d.origin(),
            root_size: d.root_size(),
            periodic: d.periodic(),
            leaves: self.tree.leaves().iter().map(|k| k.0).collect(),
            fields,
            case_text: meta.to_string(),
        };
        io::write_checkpoint(comm, path, &ck)?;
        Ok(())
    }

    /// A flow resumed from the checkpoint at `path` (a flow's own, see the module doc).
    pub fn load(
        comm: &Comm,
        path: &Path,
        bc: Boundaries,
        params: FlowParams,
    ) -> Result<Flow, FlowError> {
        let ck = io::read_checkpoint(comm, path)?;
        if meta(&ck).get("dlmfd").is_some() {
            return Err(FlowError::Restart {
                file: path.to_path_buf(),
                why:
                    "it is a DLM/FD checkpoint (it holds particles): resume it with its DLM/FD case"
                        .into(),
            });
        }
        Flow::load_from(comm, &ck, path, bc, params, |t| {
            Partition::by_work(t, comm.size(), |_| 0.0)
        })
    }

    /// The flow of the checkpoint `ck` read from `path`, its tree split by `part`.
    pub fn load_from(
        comm: &Comm,
        ck: &Checkpoint,
        path: &Path,
        bc: Boundaries,
        params: FlowParams,
        part: impl FnOnce(&Tree) -> Partition,
    ) -> Result<Flow, FlowError> {
        let bad = |why: String| FlowError::Restart {
            file: path.to_path_buf(),
            why,
        };
        let d = Domain::new(ck.domain_roots, ck.domain_origin, ck.root_size, ck.periodic)
            .map_err(|e| bad(e.to_string()))?;
        let tree = Tree::from_leaves(d, ck.leaves.iter().map(|&k| Key(k)).collect());
        tree.validate()
            .map_err(|e| bad(format!("its tree is invalid: {e}")))?;
        let part = part(&tree);
        let (lo, hi) = part.range(tree.leaves(), comm.rank());
        let mut owned = Vec::with_capacity(FIELDS.len());
        for name in FIELDS {
            let v = ck
                .fields
                .iter()
                .find(|(n, _)| n == name)
                .ok_or_else(|| bad(format!("it has no field '{name}'")))?;
            owned.push(v.1[lo..hi].to_vec());
        }
        let m = meta(ck);
        let last_dt = m["last_dt_bits"]
            .as_u64()
            .map(f64::from_bits)
            .or_else(|| m["last_dt"].as_f64())
            .unwrap_or(0.0);
        let mut flow = Flow::new(comm, tree, part, bc, params, |_| [0.0; 3])?;
        flow.rebuild(comm, owned)?;
        let faces: Option<Vec<Vec<f64>>> = FACE_FIELDS
            .iter()
            .map(|name| {
                ck.fields
                    .iter()
                    .find(|(n, _)| n == name)
                    .map(|(_, v)| v[lo..hi].to_vec())
            })
            .collect();
        if let Some(mut faces) = faces {
            let mut phi = faces.pop().expect("phi_mac");
            phi.resize(flow.mesh.n_local(), 0.0);
            flow.mesh.exchange(comm, &mut phi, 1);
            flow.phi_mac = phi;
            flow.set_face_slots(comm, faces);
        }
        flow.t = ck.time;
        flow.step = ck.step;
        flow.last.dt = last_dt;
        Ok(flow)
    }

    /// Advance `steps` steps, writing `dir/NAME_STEP.ckpt.h5` every `every` steps
    /// (0: never). On failure: the error and the last checkpoint written.
    pub fn run_steps(
        &mut self,
        comm: &Comm,
        hooks: &mut dyn Hooks<Error = FlowError>,
        steps: u64,
        every: u64,
        dir: &Path,
        name: &str,
    ) -> Result<Option<PathBuf>, RunError> {
        let mut last = None;
        for _ in 0..steps {
            if let Err(e) = self.advance(comm, hooks) {
                return Err(RunError {
                    source: e,
                    last_checkpoint: last,
                });
            }
            if every > 0 && self.step % every == 0 {
                let path = dir.join(format!("{name}_{:06}.ckpt.h5", self.step));
                self.save(comm, &path).map_err(|e| RunError {
                    source: e,
                    last_checkpoint: last.clone(),
                })?;
                last = Some(path);
            }
        }
        Ok(last)
    }
}
