//! The library's error: one variant per layer, each carrying what the user must know.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Case(#[from] case::CaseError),
    #[error(transparent)]
    Io(#[from] io::IoError),
    #[error(transparent)]
    Multigrid(#[from] multigrid::MgError),
    #[error("{0}")]
    Domain(#[from] octree::DomainError),
    #[error("{file}: cannot restart from this checkpoint: {why}")]
    Restart { file: PathBuf, why: String },
    #[error("{path}: {what}: {source}")]
    Fs {
        path: PathBuf,
        what: &'static str,
        source: std::io::Error,
    },
    #[error(transparent)]
    Flow(#[from] flow::FlowError),
    #[error(transparent)]
    Dlmfd(#[from] dlmfd::DlmfdError),
    #[error(transparent)]
    Meso(#[from] twel::MesoError),
    /// A run of steps that stopped on a failed step, with its last good checkpoint.
    #[error(transparent)]
    Stopped(#[from] flow::checkpoint::RunError),
    #[error("{0}")]
    UnknownCase(String),
    /// A calibration that cannot go on: the file, the key or the run, and why.
    #[error("{0}")]
    Calibration(String),
    #[error("unknown benchmark '{0}': allowed poisson, navier-stokes, dem")]
    UnknownBench(String),
    #[error("benchmark {0} has no case '{1}': allowed {2}")]
    UnknownBenchCase(String, String, String),
}
