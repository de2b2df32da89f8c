//! The starting mesh of a case as `octograin check` prints it.

use crate::error::Error;
use case::Case;
use serde::Serialize;

#[derive(Clone, Debug, Serialize)]
pub struct MeshSummary {
    pub cells: usize,
    pub cells_per_level: Vec<usize>,
    pub roots: [u32; 3],
    pub lengths: [f64; 3],
    pub finest_cell: f64,
    pub memory_estimate_bytes: u64,
}

/// Bytes per leaf counted by the estimate: key, φ and the multigrid hierarchy.
const BYTES_PER_LEAF: u64 = 8 + 8 + 200;

impl std::fmt::Display for MeshSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "domain: {:?} roots, {:?} long", self.roots, self.lengths)?;
        writeln!(
            f,
            "cells: {} (finest cell {:.4e})",
            self.cells, self.finest_cell
        )?;
        for (l, n) in self.cells_per_level.iter().enumerate() {
            if *n > 0 {
                writeln!(f, "  level {l:>2}: {n}")?;
            }
        }
        writeln!(
            f,
            "memory estimate: {:.1} MiB",
            self.memory_estimate_bytes as f64 / (1 << 20) as f64
        )
    }
}

/// A calibration case's is its first micro run's.
pub fn mesh_summary(case: &Case) -> Result<MeshSummary, Error> {
    if case.calibrate.is_some() {
        let runs = crate::setup::calibrate::arrays(case, &case.output.name)?;
        if let Some(first) = runs.first() {
            return mesh_summary(&first.case);
        }
    }
    let tree = if case.dlmfd.is_some() {
        super::dlmfd::initial_tree(case, &case.output.name)?
    } else {
        crate::setup::mesh::initial(case)?
    };
    let d = tree.domain();
    Ok(MeshSummary {
        cells: tree.len(),
        cells_per_level: tree.cells_per_level(),
        roots: d.roots(),
        lengths: d.lengths(),
        finest_cell: d.cell_size(tree.max_level()),
        memory_estimate_bytes: tree.len() as u64 * BYTES_PER_LEAF,
    })
}
