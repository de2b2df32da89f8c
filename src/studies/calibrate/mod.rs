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

use crate::setup::calibrate::{arrays, closure, filter};
use crate::studies::dlmfd::session::Checkpointing;
use crate::studies::provenance::Provenance;
use calibrate::{Bins, Calibration, Header, Params, Sample, Unresolved};
use case::{Case, CaseError};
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

fn relative(case_path: &Path, p: &str) -> PathBuf {
    let p = Path::new(p);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        case_path.parent().unwrap_or(Path::new(".")).join(p)
    }
}

/// The meso case `calibrate.meso_case` against the micro runs' spheres and fluid.
fn check_meso(case: &Case, file: &str, case_path: &Path) -> Result<(), crate::Error> {
    let Some(k) = case.calibrate.as_ref() else {
        return Ok(());
    };
    let Some(m) = k.meso_case.as_deref() else {
        return Ok(());
    };
    let path = relative(case_path, m);
    let meso = crate::setup::load(&path)?;
    let mismatch = |what: String| {
        crate::Error::Case(CaseError::OutOfRange {
            file: file.to_string(),
            line: None,
            key: "calibrate.meso_case".into(),
            value: format!("{m:?}"),
            allowed: format!("a meso case of the micro runs' grains and fluid: {what}"),
        })
    };
    if meso.twel.is_none() {
        return Err(mismatch(format!("{} has no [twel] table", path.display())));
    }
    let same = |a: Real, b: Real| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
    let d = case::twel_check::reference_diameter(&meso).unwrap_or(Real::NAN);
    if !same(d, k.diameter) {
        return Err(mismatch(format!(
            "its grains' diameter {d} ({}: twel.diameter or the [[dem.insert]] spheres) differs from calibrate.diameter = {}",
            path.display(),
            k.diameter
        )));
    }
    let nu = |c: &Case| c.flow.as_ref().map_or(Real::NAN, |f| f.nu);
    if !same(nu(&meso), nu(case)) {
        return Err(mismatch(format!(
            "its flow.nu = {} differs from this file's {}",
            nu(&meso),
            nu(case)
        )));
    }
    let t = meso.twel.as_ref().expect("checked above");
    // the meso model's cells, kernel and closure: what the filter and C̄ stand for
    let cell = if t.cell_size > 0.0 {
        t.cell_size * d
    } else {
        meso.domain.root_size / (1u64 << meso.mesh.level) as Real
    };
    if !same(cell, k.filter_width * k.diameter) {
        return Err(mismatch(format!(
            "its meso cells of {} d ({cell} m) differ from calibrate.filter_width = {} d",
            cell / d,
            k.filter_width
        )));
    }
    if t.kernel != k.kernel || (t.kernel == "gaussian" && !same(t.kernel_width, k.kernel_width)) {
        return Err(mismatch(format!(
            "its kernel {:?} (width {} d) differs from calibrate.kernel {:?} (width {} d)",
            t.kernel, t.kernel_width, k.kernel, k.kernel_width
        )));
    }
    if t.closure != k.closure {
        return Err(mismatch(format!(
            "its closure {:?} differs from calibrate.closure {:?}",
            t.closure, k.closure
        )));
    }
    let rho_meso = t.fluid_density;
    let rho = case.dlmfd.as_ref().map_or(Real::NAN, |d| d.fluid_density);
    if !same(rho_meso, rho) {
        return Err(mismatch(format!(
            "its twel.fluid_density = {rho_meso} differs from this file's dlmfd.fluid_density = {rho}"
        )));
    }
    Ok(())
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
    check_meso(&case, &file, path)?;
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
