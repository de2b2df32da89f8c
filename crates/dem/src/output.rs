//! Particle output as VTKHDF PolyData (one vertex cell per particle), for ParaView.
//!
//! Layout (VTK file formats, "VTKHDF format specification", PolyData):
//!
//! ```text
//! /VTKHDF                     attrs Version = [2, 1], Type = "PolyData"
//!   NumberOfPoints [1]        i64
//!   Points [N, 3]             f64, particle centres
//!   Vertices/                 NumberOfCells [1] = N, NumberOfConnectivityIds [1] = N,
//!                             Connectivity [N] = 0..N, Offsets [N + 1] = 0..=N
//!   Lines/, Polygons/, Strips/  empty: NumberOf* = [0], Offsets = [0]
//!   PointData/                id (i64), shape (i64), radius, mass,
//!                             velocity [N, 3], angular_velocity [N, 3],
//!                             orientation [N, 4] (quaternion w, x, y, z),
//!                             rotation [N, 9] (body → world matrix, row major:
//!                             a tensor ParaView's Tensor Glyph filter can draw)
//! ```
//!
//! Collective: every rank sends its owned particles to rank 0, which writes
//! `PATH.tmp` and renames it, so a good file is never half overwritten.

use std::path::Path;

use hdf5::types::FixedAscii;

use super::world::Dem;
use math::quat::matrix;
use parallel::Comm;

/// VTKHDF version written.
pub const VERSION: [i64; 2] = [2, 1];

#[derive(Debug, thiserror::Error)]
#[error("{path}: {action}: {detail}")]
pub struct OutputError {
    pub path: String,
    pub action: String,
    pub detail: String,
}

fn gather<T: mpi::traits::Equivalence + Copy + Default>(comm: &Comm, local: &[T]) -> Vec<T> {
    let mut send = vec![Vec::new(); comm.size()];
    send[0] = local.to_vec();
    comm.alltoallv(&send).concat()
}

impl Dem {
    /// Write every rank's particles to `path` (collective; same result on all ranks).
    pub fn write_vtkhdf(&self, comm: &Comm, path: &Path) -> Result<(), OutputError> {
        let ps = &self.particles;
        let n = ps.n_owned;
        let flat3 = |v: &[[f64; 3]]| -> Vec<f64> { v[..n].iter().flatten().copied().collect() };
        let x = gather(comm, &flat3(&ps.x));
        let v = gather(comm, &flat3(&ps.v));
        let w = gather(comm, &flat3(&ps.w));
        let q: Vec<f64> = gather(
            comm,
            &ps.q[..n].iter().flatten().copied().collect::<Vec<_>>(),
        );
        let rot: Vec<f64> = gather(
            comm,
            &ps.q[..n]
                .iter()
                .flat_map(|&q| matrix(q))
                .collect::<Vec<_>>(),
        );
        let id: Vec<i64> = gather(
            comm,
            &ps.gid[..n].iter().map(|&g| g as i64).collect::<Vec<_>>(),
        );
        let shape: Vec<i64> = gather(
            comm,
            &ps.shape[..n].iter().map(|&s| s as i64).collect::<Vec<_>>(),
        );
        let radius = gather(comm, &ps.radius[..n]);
        let mass = gather(comm, &ps.mass[..n]);
        let mut status = 0u64;
        let mut message = String::new();
        if comm.is_root() {
            let tmp = path.with_extension("vtkhdf.tmp");
            let r = write(
                &tmp,
                &x,
                &[
                    ("velocity", &v, 3),
                    ("angular_velocity", &w, 3),
                    ("orientation", &q, 4),
                    ("rotation", &rot, 9),
                    ("radius", &radius, 1),
                    ("mass", &mass, 1),
                ],
                &id,
                &shape,
            )
            .and_then(|()| {
                std::fs::rename(&tmp, path).map_err(|e| format!("renaming {}: {e}", tmp.display()))
            });
            if let Err(e) = r {
                status = 1;
                message = e;
            }
        }
        if comm.max_u64(status) != 0 {
            return Err(OutputError {
                path: path.display().to_string(),
                action: "writing particles".into(),
                detail: if comm.is_root() {
                    message
                } else {
                    "failed on rank 0".into()
                },
            });
        }
        Ok(())
    }
}

fn write(
    tmp: &Path,
    x: &[f64],
    fields: &[(&str, &[f64], usize)],
    id: &[i64],
    shape: &[i64],
) -> Result<(), String> {
    let n = x.len() / 3;
    let e = |what: &str| {
        let what = what.to_string();
        move |err: hdf5::Error| format!("{what}: {err}")
    };
    // without HDF5's file lock, which a child forked meanwhile would inherit
    let file = io::create_hdf5(tmp).map_err(e("creating the file"))?;
    let root = file
        .create_group("VTKHDF")
        .map_err(e("creating group VTKHDF"))?;
    root.new_attr_builder()
        .with_data(&VERSION)
        .create("Version")
        .map_err(e("attribute Version"))?;
    let kind = FixedAscii::<8>::from_ascii("PolyData").expect("8 ASCII characters");
    root.new_attr::<FixedAscii<8>>()
        .create("Type")
        .and_then(|a| a.write_scalar(&kind))
        .map_err(e("attribute Type"))?;
    root.new_dataset_builder()
        .with_data(&[n as i64])
        .create("NumberOfPoints")
        .map_err(e("NumberOfPoints"))?;
    root.new_dataset::<f64>()
        .shape((n, 3))
        .create("Points")
        .and_then(|d| d.write_raw(x))
        .map_err(e("Points"))?;
    let ids: Vec<i64> = (0..n as i64).collect();
    let offsets: Vec<i64> = (0..=n as i64).collect();
    for (name, count) in [
        ("Vertices", n),
        ("Lines", 0),
        ("Polygons", 0),
        ("Strips", 0),
    ] {
        let g = root.create_group(name).map_err(e(name))?;
        g.new_dataset_builder()
            .with_data(&[count as i64])
            .create("NumberOfCells")
            .map_err(e(name))?;
        g.new_dataset_builder()
            .with_data(&[count as i64])
            .create("NumberOfConnectivityIds")
            .map_err(e(name))?;
        g.new_dataset_builder()
            .with_data(&ids[..count])
            .create("Connectivity")
            .map_err(e(name))?;
        g.new_dataset_builder()
            .with_data(&offsets[..count + 1])
            .create("Offsets")
            .map_err(e(name))?;
    }
    let pd = root.create_group("PointData").map_err(e("PointData"))?;
    pd.new_dataset_builder()
        .with_data(id)
        .create("id")
        .map_err(e("PointData/id"))?;
    pd.new_dataset_builder()
        .with_data(shape)
        .create("shape")
        .map_err(e("PointData/shape"))?;
    for (name, data, width) in fields {
        if *width == 1 {
            pd.new_dataset_builder()
                .with_data(*data)
                .create(*name)
                .map_err(e(name))?;
        } else {
            pd.new_dataset::<f64>()
                .shape((n, *width))
                .create(*name)
                .and_then(|d| d.write_raw(data))
                .map_err(e(name))?;
        }
    }
    drop((pd, root));
    file.close().map_err(e("closing"))
}
