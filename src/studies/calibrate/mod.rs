//! `octograin calibrate CASE`: the meso model's stochastic drag from
//! particle-resolved runs, in one command (Esteghamatian, Rahmani & Wachs 2017,
//! §3, Fig. 4, did it offline). The stages:
//!
//! 1. `setup::calibrate`: each `[[calibrate.runs]]` entry a periodic random
//!    array of fixed spheres, driven towards its Reynolds number;
//! 2. `array`: each run to steady state (checkpointed, resumed, recorded:
//!    `result`),
//!    then filtered onto the meso grid, the micro tree coarsened;
//! 3. `samples`: each sphere's resolved drag against the closure at the
//!    filtered slip and fluid fraction;
//! 4. `calibrate::fit`: binned on (Re, ε): the mean correction, σ and T with
//!    their bootstrap errors; `calibrate::table` writes the table the meso
//!    model's `[twel.stochastic]` reads, `calibrate::plots` the histograms and
//!    autocorrelations.
//!
//! A calibration that names a meso case (`calibrate.meso_case`) must be of its
//! grains, fluid and meso grid: the same d, ν and ρ_f, meso cells of the
//! filter's width, the same kernel and closure, or it stops before any run.

pub mod array;
pub mod result;
pub mod samples;

use crate::setup::calibrate::{arrays, check_meso, closure, filter, meso_path};
use crate::studies::dlmfd::session::Checkpointing;
use crate::studies::provenance::Provenance;
use calibrate::{Bins, Calibration, Header, Params, Sample, Unresolved};
use case::CaseError;
use math::Real;
use parallel::Comm;
use std::path::{Path, PathBuf};
use twel::Fluid;

/// What one calibration made.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Report {
    pub case: String,
    /// the table written
    pub table: PathBuf,
    pub histograms: PathBuf,
    pub autocorrelations: PathBuf,
    /// per run: n, φ, target Re, steps, steady, cells, wall s, from a record
    pub runs: Vec<serde_json::Value>,
    pub samples: usize,
    /// the table's text (TOML)
    #[serde(skip)]
    pub text: String,
}

/// Calibrate from the case file at `path`, writing into `out`; the micro runs'
/// checkpoints and records in `plan`'s folder when given.
pub fn run(
    comm: &Comm,
    path: &Path,
    out: &Path,
    plan: Option<&Checkpointing>,
) -> Result<Report, crate::Error> {
    let file = path.display().to_string();
    let case = crate::setup::load(path)?;
    let Some(k) = case.calibrate.clone() else {
        return Err(CaseError::MissingKey {
            file: file.clone(),
            line: None,
            key: "calibrate".into(),
            allowed: "required by octograin calibrate: a [calibrate] table (docs/cases.md)".into(),
        }
        .into());
    };
    if let Some(mp) = meso_path(&case, path) {
        let meso = crate::setup::load(&mp)?;
        check_meso(&case, &file, &meso, &mp)?;
    }
    let fp = filter(&case, &file)?;
    let law = closure(&k);
    let rho = case.dlmfd.as_ref().map_or(Real::NAN, |d| d.fluid_density);
    let nu = case.flow.as_ref().map_or(Real::NAN, |f| f.nu);
    let fluid = Fluid {
        density: rho,
        viscosity: rho * nu,
    };
    let bins = Bins::new(&k.re_edges, &k.eps_edges).map_err(|e| {
        crate::Error::Calibration(format!("{file}: calibrate.re_edges / eps_edges: {e}"))
    })?;
    let stem = path
        .file_stem()
        .map_or("calibrate".into(), |s| s.to_string_lossy().to_string());
    let mut all: Vec<Sample> = Vec::new();
    let mut runs = Vec::new();
    for r in arrays(&case, &file)? {
        let res = array::run(comm, &stem, &r, &array::Sampling::of(&k), &fp, plan)?;
        let s = samples::of_array(r.index as u32, &res, law, &fluid, k.diameter)
            .map_err(|e| crate::Error::Calibration(format!("{file}: {e}")))?;
        runs.push(serde_json::json!({
            "run": r.index,
            "n": r.n,
            "solid_fraction": r.solid_fraction,
            "re_target": r.re_target,
            "seed": r.seed,
            "steps": res.steps,
            "motion": if r.free { "free" } else { "fixed" },
            "steady": res.steady == 1,
            "cells": res.cells,
            "wall_s": res.wall_s,
            "superficial_velocity": res.superficial_velocity,
            "from_record": res.from_record.is_some(),
        }));
        all.extend(s);
    }
    let fit = calibrate::fit(&all, &bins, &Params::default())
        .map_err(|e| crate::Error::Calibration(format!("{file}: {e}")))?;
    let header = Header {
        case: file.clone(),
        closure: k.closure.clone(),
        kernel: format!("{:?}", fp.projection.kernel),
        filter_width: format!("{} d (meso level {})", k.filter_width, fp.level),
        provenance: {
            let p = Provenance::current();
            format!("commit {}, solver {}", p.commit, p.solver_hash)
        },
    };
    let unresolved = if k.unresolved_t == "refuse" {
        Unresolved::Refuse
    } else {
        Unresolved::LowerBound
    };
    let table = Calibration::from_fit(&header, &fit, unresolved)
        .map_err(|e| crate::Error::Calibration(format!("{file}: {e}")))?;
    let text = table
        .to_toml()
        .map_err(|e| crate::Error::Calibration(format!("{file}: {e}")))?;
    let table_path = out.join("calibration.toml");
    let histograms = out.join("histograms.png");
    let autocorrelations = out.join("autocorrelations.png");
    if comm.is_root() {
        std::fs::create_dir_all(out).map_err(|source| crate::Error::Fs {
            path: out.to_path_buf(),
            what: "creating the output folder",
            source,
        })?;
        let io = |e: calibrate::Error| crate::Error::Calibration(format!("{}: {e}", out.display()));
        table.write(&table_path).map_err(io)?;
        calibrate::plots::histograms(&histograms, &fit).map_err(io)?;
        calibrate::plots::autocorrelations(&autocorrelations, &fit).map_err(io)?;
    }
    comm.barrier();
    Ok(Report {
        case: file,
        table: table_path,
        histograms,
        autocorrelations,
        runs,
        samples: all.len(),
        text,
    })
}
