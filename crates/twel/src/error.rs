//! Why a closure, a table or a projection refuses its input: each error names
//! the key or item, the value and the allowed range.

use math::{Real, Vec3};

/// A drag closure that cannot be evaluated or selected.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum DragError {
    #[error("drag law `{given}` is unknown; allowed names: {allowed}")]
    UnknownLaw { given: String, allowed: String },
    #[error("drag input {key} = {value}: {allowed}")]
    Input {
        key: &'static str,
        value: Real,
        allowed: &'static str,
    },
}

/// A stochastic-drag table that cannot be used.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum TableError {
    #[error("stochastic drag table: no rows")]
    Empty,
    #[error("stochastic drag table: {counts} counts for {rows} rows (one per row)")]
    Counts { counts: usize, rows: usize },
    #[error("stochastic drag table row {row}: {key} = {value}: {allowed}")]
    Value {
        row: usize,
        key: &'static str,
        value: Real,
        allowed: &'static str,
    },
    #[error(
        "stochastic drag table row {row}: (re, eps) = ({re}, {eps}), expected ({expected_re}, {expected_eps}): \
         rows must cover every (re, eps) of the grid once, sorted by re then eps ({n_re} re × {n_eps} eps values)"
    )]
    Grid {
        row: usize,
        re: Real,
        eps: Real,
        expected_re: Real,
        expected_eps: Real,
        n_re: usize,
        n_eps: usize,
    },
    #[error(
        "stochastic drag table: {rows} rows do not fill a grid of {n_re} re × {n_eps} eps values"
    )]
    Count {
        rows: usize,
        n_re: usize,
        n_eps: usize,
    },
}

/// A projection between particles and the tree that cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum ProjectionError {
    #[error("projection: {key} = {value}: {allowed}")]
    Param {
        key: &'static str,
        value: Real,
        allowed: String,
    },
    #[error("projection: particle {index} at {position:?} lies outside the bounded domain {lower:?}..{upper:?}")]
    Outside {
        index: usize,
        position: Vec3,
        lower: Vec3,
        upper: Vec3,
    },
    #[error("projection: particle {index} has diameter {diameter}: must be finite, > 0 and at most the domain's shortest side {limit}")]
    Diameter {
        index: usize,
        diameter: Real,
        limit: Real,
    },
    #[error("projection: {what} has {got} entries, expected {expected}")]
    Length {
        what: &'static str,
        got: usize,
        expected: usize,
    },
    #[error("projection: the tree changed (revision {built} built, {given} given): build a new projection")]
    Stale { built: u64, given: u64 },
    #[error("projection: Gaussian kernel diffusion: {0}")]
    Diffusion(#[from] multigrid::MgError),
}

/// Why a coupled meso step stopped.
#[derive(Debug, thiserror::Error)]
pub enum MesoError {
    #[error(transparent)]
    Projection(#[from] ProjectionError),
    #[error("step {step}, grain {gid}: {source}")]
    Drag {
        step: u64,
        gid: u64,
        #[source]
        source: DragError,
    },
    #[error(
        "step {step}: fluid fraction {eps} at the cell centred at {cell:?} is below eps_min = {eps_min} \
         (grains packed denser than the meso cells can hold: coarser cells or a wider kernel)"
    )]
    Packed {
        step: u64,
        eps: Real,
        eps_min: Real,
        cell: Vec3,
    },
    #[error(
        "step {step}, grain {gid} at Re_p = {re}, eps = {eps}: the stochastic table's row \
         (re {row_re}, eps {row_eps}) has no samples (an empty bin of the calibration): \
         calibrate over those conditions or narrow the table to the bins with samples"
    )]
    EmptyBin {
        step: u64,
        gid: u64,
        re: Real,
        eps: Real,
        row_re: Real,
        row_eps: Real,
    },
    #[error(transparent)]
    Flow(#[from] flow::FlowError),
    #[error(transparent)]
    Dem(#[from] dem::DemError),
    #[error("meso parameter {key} = {value}: {allowed}")]
    Param {
        key: &'static str,
        value: Real,
        allowed: String,
    },
}
