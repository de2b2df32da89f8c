//! Output and checkpoints: VTKHDF files for ParaView, their time-series index, and
//! HDF5 checkpoints to restart from.
//!
//! Every function that touches a file is collective: all ranks call it, rank 0 does the file work
//! (HDF5 on our machines is serial), and all ranks return the same `Result`.

mod atomic;
mod checkpoint;
mod checkpoint_file;
mod codec;
mod collective;
mod error;
pub mod plot;
mod series;
mod vtkhdf;

pub use atomic::create_hdf5;
pub use atomic::tmp_path;
pub use atomic::write_bytes;
pub use checkpoint::{Checkpoint, CHECKPOINT_FORMAT_VERSION};
pub use checkpoint_file::{read_checkpoint, write_checkpoint};
pub use codec::fnv1a64;
pub use error::IoError;
pub use series::{Series, SeriesEntry};
pub use vtkhdf::{write_unstructured, CellBlock, VTKHDF_VERSION, VTK_HEXAHEDRON};

/// The first word of a DEM checkpoint (`.dem.ckpt`, little-endian f64 words; the
/// flow and DLM/FD checkpoints are HDF5 files).
pub const DEM_CHECKPOINT_MAGIC: f64 = 4.2e42;

/// Whether `path` starts with the DEM checkpoint's magic word.
pub fn is_dem_checkpoint(path: &std::path::Path) -> bool {
    use std::io::Read;
    let mut head = [0u8; 8];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .is_ok_and(|_| f64::from_le_bytes(head) == DEM_CHECKPOINT_MAGIC)
}
