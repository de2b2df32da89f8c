//! The binary's only calls into the run layer of the library, in one place.
//!

use std::path::PathBuf;

use anyhow::Context;
use octograin::case::Case;
use octograin::parallel::Comm;

use super::output::{BadInput, Report};

/// The benchmarks `octograin bench NAME` accepts.
pub const BENCHES: &[&str] = &["poisson", "navier-stokes", "dem"];

/// What `octograin run` asks for, besides the case.
pub struct RunRequest {
    pub out_dir: Option<PathBuf>,
    pub restart: Option<PathBuf>,
    pub progress: bool,
    pub case_path: PathBuf,
}

/// Run `case`; the summary (steps, timings per stage, solver statistics).
pub fn run_case(comm: &Comm, case: &Case, req: RunRequest) -> anyhow::Result<Report> {
    let opts = octograin::run::RunOptions {
        out_dir: req.out_dir,
        restart: req.restart,
        progress: req.progress,
        case_path: req.case_path,
    };
    if case.twel.is_some() {
        return Report::of(&octograin::run::twel::run_twel(comm, case, &opts)?);
    }
    if case.dem.is_some() {
        return Report::of(&octograin::run::dem::run_dem(comm, case, &opts)?);
    }
    if case.dlmfd.is_some() {
        return Report::of(&octograin::run::dlmfd::run_dlmfd(comm, case, &opts)?);
    }
    if case.flow.is_some() {
        return Report::of(&octograin::run::flow::run_flow(comm, case, &opts)?);
    }
    Report::of(&octograin::run::run_poisson(comm, case, &opts)?)
}

/// The starting mesh of `case` (cells per level, memory), without solving; for a DEM
/// case the grains and the time step.
pub fn mesh_summary(case: &Case) -> anyhow::Result<Report> {
    if case.dem.is_some() && case.twel.is_none() {
        return Report::of(&octograin::run::dem::check_summary(case)?);
    }
    Report::of(&octograin::run::mesh_summary(case)?)
}

/// Run benchmark `name` (one of `BENCHES`); it prints its own results.
pub fn bench(
    comm: &Comm,
    name: &str,
    quick: bool,
    json: bool,
    case: Option<&str>,
) -> anyhow::Result<()> {
    if name == "dem" {
        if let Some(c) = case {
            return Err(BadInput(format!(
                "benchmark dem has no cases to choose from (--case {c})"
            ))
            .into());
        }
        return Ok(octograin::bench::dem::run(comm, quick, json)?);
    }
    Ok(octograin::bench::run(comm, name, quick, json, case)?)
}

/// The validation cases `octograin validate NAME` accepts, with what each checks:
/// the fluid's (`flow::validate`), the contacts' (`dem::validate`), the
/// resolved particles' (`dlmfd::validate`) and the meso model's (`twel`).
pub fn validation_cases() -> Vec<(&'static str, &'static str)> {
    octograin::studies::flow::CASES
        .iter()
        .chain(octograin::studies::dem::CASES)
        .chain(octograin::studies::dlmfd::CASES)
        .chain(octograin::studies::twel::CASES)
        .copied()
        .collect()
}

/// The records of finished runs in `dir` (`validate --list-records`).
pub fn records(
    dir: &std::path::Path,
) -> anyhow::Result<Vec<octograin::studies::dlmfd::record::Entry>> {
    Ok(octograin::studies::dlmfd::record::list(dir)?)
}

/// Adopt the records of `dir` made before provenance (`validate --adopt-records`).
pub fn adopt_records(
    dir: &std::path::Path,
) -> anyhow::Result<Vec<(PathBuf, octograin::studies::dlmfd::record::Adopted)>> {
    Ok(octograin::studies::dlmfd::record::adopt_all(dir)?)
}

/// Run validation case `name`; the report and whether every check passed.
pub fn validate(
    comm: &Comm,
    name: &str,
    quick: bool,
    out: Option<&std::path::Path>,
    ck: Option<&octograin::studies::dlmfd::session::Checkpointing>,
) -> anyhow::Result<(Report, bool)> {
    if octograin::studies::flow::CASES.iter().any(|c| c.0 == name) {
        let r = octograin::studies::flow::run(comm, name, quick)?;
        let pass = r.pass;
        return Ok((Report::of(&r)?, pass));
    }
    if let Some(d) = out {
        std::fs::create_dir_all(d).with_context(|| format!("creating {}", d.display()))?;
    }
    if octograin::studies::twel::CASES.iter().any(|c| c.0 == name) {
        let r = octograin::studies::twel::run(comm, name, quick, out)?;
        let pass = r.pass;
        return Ok((Report::of(&r)?, pass));
    }
    if octograin::studies::dlmfd::is_case(name) {
        let r = octograin::studies::dlmfd::run(comm, name, quick, out, ck)?;
        let pass = r.pass;
        return Ok((Report::of(&r)?, pass));
    }
    let r = octograin::studies::dem::run(comm, name, quick, out)?;
    let pass = r.pass;
    Ok((Report::of(&r)?, pass))
}
