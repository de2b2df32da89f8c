//! Why a calibration refuses its input: each error names the key or the sample
//! (run, particle, step), the value and the allowed range.

use math::Real;
use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("calibration bins: {key} = {value:?}: {allowed}")]
    Edges {
        key: &'static str,
        value: Vec<Real>,
        allowed: &'static str,
    },
    #[error("calibration parameter {key} = {value}: {allowed}")]
    Param {
        key: &'static str,
        value: String,
        allowed: &'static str,
    },
    #[error("calibration: no samples")]
    NoSamples,
    #[error(
        "sample {index} (run {run}, particle {particle}, step {step}): {key} = {value}: {allowed}"
    )]
    Sample {
        index: usize,
        run: u32,
        particle: u32,
        step: u64,
        key: &'static str,
        value: Real,
        allowed: &'static str,
    },
    #[error("samples: run {run}, particle {particle}, step {step} appears twice")]
    Duplicate { run: u32, particle: u32, step: u64 },
    #[error(
        "run {run}, particle {particle}: samples unevenly spaced at step {step}: \
         {key} advances by {got}, expected {expected} (the samples of one run must be evenly spaced)"
    )]
    Uneven {
        run: u32,
        particle: u32,
        step: u64,
        key: &'static str,
        got: Real,
        expected: Real,
    },
    #[error(
        "run {run}, particle {particle}: sample spacing Δt = {dt}, but run {first_run} has Δt = {first_dt}: \
         the lags of every series must mean the same τ (one Δt for all runs)"
    )]
    MixedSpacing {
        run: u32,
        particle: u32,
        dt: Real,
        first_run: u32,
        first_dt: Real,
    },
    #[error(
        "bin {bin} (re [{re_lo}, {re_hi}), eps [{eps_lo}, {eps_hi})): the correlation time is not resolved: \
         ρ(τ) stays above e^-1 up to τ_max = {tau_max}, so only T > {tau_max} is known \
         (longer series or max_lag, or write the bound with unresolved = lower-bound)"
    )]
    Unresolved {
        bin: usize,
        re_lo: Real,
        re_hi: Real,
        eps_lo: Real,
        eps_hi: Real,
        tau_max: Real,
    },
    #[error(
        "bin {bin} (re [{re_lo}, {re_hi}), eps [{eps_lo}, {eps_hi})): the correlation time is not measured: \
         one sample per particle (fixed spheres in steady flow) has no lag; series in time \
         (free particles) measure it (or write the bin flagged with unresolved_t = \"bound\")"
    )]
    Unmeasured {
        bin: usize,
        re_lo: Real,
        re_hi: Real,
        eps_lo: Real,
        eps_hi: Real,
    },
    #[error("{}: calibration TOML: {detail}", path.display())]
    Toml { path: PathBuf, detail: String },
    #[error(transparent)]
    Io(#[from] io::IoError),
    #[error("{}: {detail}", path.display())]
    Plot { path: PathBuf, detail: String },
}
