//! Running a meso case (`[twel]` with `[flow]` and `[dem]`): the flow on the
//! meso cells (`setup::flow`), the grains (`setup::dem`), the coupling
//! (`setup::twel`), then per fluid step the coupled step's own stages
//! (`twel::coupling`: project, voidage, read, drag, feedback, flow, dem) and
//! the run's: `monitor` (a CSV row per step: the conservation defects, the
//! smallest ε, the grains' mean velocity and height, the drag), `output`
//! (every `output.every` steps: VTKHDF of the cells with ε and u, and the
//! grains as VTKHDF PolyData, each with a `.series` index) and `checkpoint`
//! (every `output.checkpoint_every` steps: the flow with the coupling's state,
//! NAME_000042.twel.ckpt.h5, and the DEM beside it, NAME_000042.dem.ckpt).
//! `--restart` the first continues bit for bit: the fluid fraction of the last
//! step (the start of the next ∂ε/∂t) and each grain's C′ are kept as bit
//! patterns, the DEM's state in its own file. The run ends at `flow.end_time`
//! (the last step shortened to hit it) or after `run.steps` steps.

use super::options::RunOptions;
use crate::error::Error;
use case::{Case, SpanIndex};
use dem::Dem;
use flow::{Flow, Voidage};
use io::Series;
use math::{Real, Stages};
use parallel::{reduce, Comm, Partition};
use serde::Serialize;
use std::path::{Path, PathBuf};
use twel::{Meso, MesoParams, MesoStats};

/// What a meso run did.
#[derive(Clone, Debug, Serialize)]
pub struct TwelSummary {
    pub case: String,
    pub steps: u64,
    pub time: Real,
    pub cells: usize,
    pub grains: u64,
    pub ranks: usize,
    pub threads: usize,
    pub dem_sub_steps: u64,
    /// the last step's figures (conservation defects, ε_min, drag)
    pub last_step: MesoStats,
    /// the largest defects over the run
    pub max_volume_defect: Real,
    pub max_force_defect: Real,
    /// the grains' mean velocity at the end (m/s)
    pub mean_velocity: [Real; 3],
    pub checksum: String,
    pub output_dir: String,
    pub series: Option<String>,
    pub grain_series: Option<String>,
    pub monitor_csv: String,
    pub last_checkpoint: Option<String>,
    pub stages: Stages,
    pub meso_stages: Stages,
    pub wall_s: Real,
}

impl std::fmt::Display for TwelSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "meso case {}: {} grains in {} cells, {} steps to t = {:.6} ({} DEM sub-steps) on {} rank(s) x {} thread(s)",
            self.case, self.grains, self.cells, self.steps, self.time, self.dem_sub_steps, self.ranks, self.threads
        )?;
        writeln!(
            f,
            "conservation over the run: |Σ εV + Σ V_p − V|/V <= {:.2e}, |Σ F_d + Σ f V| <= {:.2e} of the drag",
            self.max_volume_defect, self.max_force_defect
        )?;
        let m = &self.mean_velocity;
        writeln!(
            f,
            "last step: ε_min {:.4}, Re_p max {:.3e}, Δt β/m_p {:.3e}; mean grain velocity [{:.4e}, {:.4e}, {:.4e}] m/s",
            self.last_step.eps_min, self.last_step.re_max, self.last_step.drag_number, m[0], m[1], m[2]
        )?;
        writeln!(f, "checksum {}", self.checksum)?;
        writeln!(f, "stages:")?;
        write!(f, "{}", self.stages)?;
        writeln!(f, "coupled step:")?;
        write!(f, "{}", self.meso_stages)?;
        if let Some(s) = &self.series {
            writeln!(
                f,
                "output: {s} (cells: eps, u) and {}",
                self.grain_series.as_deref().unwrap_or("-")
            )?;
        }
        writeln!(f, "monitor: {}", self.monitor_csv)?;
        if let Some(c) = &self.last_checkpoint {
            writeln!(f, "last checkpoint: {c} (--restart it)")?;
        }
        Ok(())
    }
}

/// The coupling's parameters of a case that has been read (its checks passed).
pub fn meso_params(case: &Case) -> Result<MesoParams, Error> {
    let index = SpanIndex::build("").map_err(|e| Error::UnknownCase(e.to_string()))?;
    let c = case::Checker {
        index: &index,
        file: "",
    };
    Ok(crate::setup::twel::params(&c, case)?)
}

/// The flow, the grains and the coupling of `case` at t = 0. Collective.
pub fn build(comm: &Comm, case: &Case) -> Result<(Flow, Dem, Meso), Error> {
    let flow = crate::setup::flow::build(comm, case)?;
    let mut dem = super::dem::build(comm, case)?;
    dem.stats.time = flow.t;
    let meso = Meso::new(meso_params(case)?)?;
    Ok((flow, dem, meso))
}

/// The DEM checkpoint beside a meso checkpoint `NAME_STEP.twel.ckpt.h5`.
fn dem_path(flow_ckpt: &Path) -> PathBuf {
    let s = flow_ckpt.display().to_string();
    PathBuf::from(match s.strip_suffix(".twel.ckpt.h5") {
        Some(stem) => format!("{stem}.dem.ckpt"),
        None => format!("{s}.dem.ckpt"),
    })
}

/// Write the meso checkpoint at `path` and the DEM's beside it. Collective.
pub fn save(comm: &Comm, flow: &Flow, dem: &Dem, meso: &Meso, path: &Path) -> Result<(), Error> {
    let n = flow.n_own();
    let eps: Vec<Real> = match &flow.voidage {
        Some(v) => v.eps[..n].to_vec(),
        None => vec![1.0; n],
    };
    let eps_bits: Vec<u64> = comm.allgatherv(&eps).iter().map(|e| e.to_bits()).collect();
    let c_bits: Vec<u64> = meso.c_prime.iter().map(|c| c.to_bits()).collect();
    let state = serde_json::json!({
        "model": "twel",
        "eps_bits": eps_bits,
        "c_prime_bits": c_bits,
        "sub_steps": meso.sub_steps,
    });
    flow.save_with(comm, path, Some(state))?;
    super::dem_checkpoint::save(comm, dem, &dem_path(path))
}

/// The flow, grains and coupling of a meso checkpoint, checked against the case.
pub fn restore(comm: &Comm, case: &Case, file: &Path) -> Result<(Flow, Dem, Meso), Error> {
    let f = case
        .flow
        .as_ref()
        .ok_or_else(|| Error::UnknownCase("the case has no [flow] table".into()))?;
    let bad = |why: String| Error::Restart {
        file: file.to_path_buf(),
        why,
    };
    let d = crate::setup::mesh::domain(case)?;
    let bc = crate::setup::flow::boundaries(&d, &f.sides);
    let ck = io::read_checkpoint(comm, file)?;
    let meta = flow::checkpoint::meta(&ck);
    let state = meta
        .get("dlmfd")
        .filter(|s| s["model"] == "twel")
        .cloned()
        .ok_or_else(|| bad("it is not a meso (twel) checkpoint".into()))?;
    let mut flow = Flow::load_from(comm, &ck, file, bc, crate::setup::flow::params(f), |t| {
        Partition::by_work(t, comm.size(), |_| 0.0)
    })?;
    if flow.tree.domain().roots() != d.roots() || flow.tree.domain().root_size() != d.root_size() {
        return Err(bad("its domain is not the case's".into()));
    }
    if flow.step >= case.run.steps as u64 {
        return Err(bad(format!(
            "it is at step {}, not before run.steps = {}",
            flow.step, case.run.steps
        )));
    }
    let bits = |key: &str| -> Result<Vec<Real>, Error> {
        state[key]
            .as_array()
            .ok_or_else(|| bad(format!("its meso state has no '{key}'")))?
            .iter()
            .map(|v| v.as_u64().map(f64::from_bits))
            .collect::<Option<Vec<Real>>>()
            .ok_or_else(|| {
                bad(format!(
                    "its meso state's '{key}' is not a list of bit patterns"
                ))
            })
    };
    let eps = bits("eps_bits")?;
    if eps.len() != flow.tree.len() {
        return Err(bad(format!(
            "its fluid fraction has {} values for {} cells",
            eps.len(),
            flow.tree.len()
        )));
    }
    let lo = flow.mesh.layout.lo;
    let n = flow.n_own();
    if flow.step > 0 {
        let v = Voidage::new(comm, &flow.mesh, &eps[lo..lo + n], None)
            .map_err(|e| bad(e.to_string()))?
            .superficial_inlets(&flow.mesh, &flow.bc);
        flow.voidage = Some(v);
    }
    let mut meso = Meso::new(meso_params(case)?)?;
    meso.c_prime = bits("c_prime_bits")?;
    meso.sub_steps = state["sub_steps"].as_u64().unwrap_or(0);
    let dem = super::dem_checkpoint::restore(comm, case, &dem_path(file))?;
    if (dem.stats.time - flow.t).abs() > 1e-12 * flow.t.abs().max(1.0) {
        return Err(bad(format!(
            "the DEM beside it is at t = {}, the flow at t = {}",
            dem.stats.time, flow.t
        )));
    }
    Ok((flow, dem, meso))
}

/// The grains' mean velocity and height (rank-independent sums).
fn grain_means(comm: &Comm, dem: &Dem) -> ([Real; 3], Real) {
    let ps = &dem.particles;
    let n = ps.n_owned;
    let total = dem.global_count(comm).max(1) as Real;
    let v = std::array::from_fn(|a| reduce::sum_by(comm, n, |i| ps.v[i][a]) / total);
    let z = reduce::sum_by(comm, n, |i| ps.x[i][2]) / total;
    (v, z)
}

const HEADER: &str = "step,time,dt,sub_steps,eps_min,volume_defect,force_defect,drag_x,drag_y,drag_z,grain_u,grain_v,grain_w,grain_z,re_max,drag_number";

fn row(step: u64, t: Real, st: &MesoStats, v: [Real; 3], z: Real) -> String {
    let g = st.drag_on_grains;
    format!(
        "{step},{t:e},{:e},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
        st.dt,
        st.sub_steps,
        st.eps_min,
        st.volume_defect(),
        st.force_defect(),
        g[0],
        g[1],
        g[2],
        v[0],
        v[1],
        v[2],
        z,
        st.re_max,
        st.drag_number
    )
}

/// The rows of an earlier run's monitor up to `step`.
fn resume_rows(csv: &Path, step: u64) -> Vec<String> {
    let Ok(text) = std::fs::read_to_string(csv) else {
        return Vec::new();
    };
    text.lines()
        .skip(1)
        .filter(|l| {
            l.split(',')
                .next()
                .and_then(|s| s.parse::<u64>().ok())
                .is_some_and(|s| s <= step)
        })
        .map(str::to_string)
        .collect()
}

fn snapshot(
    comm: &Comm,
    flow: &Flow,
    dem: &Dem,
    cells: &mut Series,
    grains: &mut Series,
) -> Result<(), Error> {
    let n = flow.n_own();
    let eps: Vec<Real> = match &flow.voidage {
        Some(v) => v.eps[..n].to_vec(),
        None => vec![1.0; n],
    };
    super::flow::write_snapshot_with(comm, flow, cells, &[("eps", &eps)])?;
    let path = grains.file_path(flow.step);
    dem.write_vtkhdf(comm, &path)
        .map_err(|e| io::IoError::invalid(&path, e.to_string()))?;
    grains.record(comm, flow.step, flow.t)?;
    Ok(())
}

/// Run the meso case `case` (it has `[twel]`); see the module doc.
pub fn run_twel(comm: &Comm, case: &Case, opts: &RunOptions) -> Result<TwelSummary, Error> {
    parallel::pool::on_this_thread(case.parallel.threads, || run_here(comm, case, opts))
}

fn run_here(comm: &Comm, case: &Case, opts: &RunOptions) -> Result<TwelSummary, Error> {
    let t_start = std::time::Instant::now();
    let f = case
        .flow
        .as_ref()
        .ok_or_else(|| Error::UnknownCase("the case has no [flow] table".into()))?;
    let out_dir = super::options::output_dir(comm, case, opts)?;
    let name = case.output.name.clone();
    let grain_name = format!("{name}_grains");
    let mut stages = Stages::default();
    let (mut flow, mut dem, mut meso) = stages.time("setup", || match &opts.restart {
        Some(file) => restore(comm, case, file),
        None => build(comm, case),
    })?;
    let start = flow.step;
    let csv = out_dir.join(format!("{name}_monitor.csv"));
    let mut rows = if opts.restart.is_some() {
        resume_rows(&csv, start)
    } else {
        let (v, z) = grain_means(comm, &dem);
        vec![row(0, flow.t, &MesoStats::default(), v, z)]
    };
    let mut series = match (case.output.every > 0, &opts.restart) {
        (false, _) => None,
        (true, None) => Some((
            Series::create(&out_dir, &name),
            Series::create(&out_dir, &grain_name),
        )),
        (true, Some(_)) => Some((
            Series::resume(comm, &out_dir, &name, start)?,
            Series::resume(comm, &out_dir, &grain_name, start)?,
        )),
    };
    if let (Some((c, g)), None) = (series.as_mut(), &opts.restart) {
        stages.time("output", || snapshot(comm, &flow, &dem, c, g))?;
    }
    let steps = case.run.steps as u64;
    let cap = flow.params.dt_max;
    let unfinished = |flow: &Flow| f.end_time <= 0.0 || flow.t < f.end_time * (1.0 - 1e-12);
    let bar = super::options::progress_bar(comm, opts.progress, steps, start);
    let (mut max_vd, mut max_fd): (Real, Real) = (0.0, 0.0);
    let mut last_checkpoint = None;
    while flow.step < steps && unfinished(&flow) {
        if f.end_time > 0.0 {
            flow.params.dt_max = cap.min(f.end_time - flow.t);
        }
        let st = stages.time("step", || meso.step(comm, &mut flow, &mut dem))?;
        flow.params.dt_max = cap;
        max_vd = max_vd.max(st.volume_defect());
        max_fd = max_fd.max(st.force_defect());
        let (v, z) = stages.time("monitor", || grain_means(comm, &dem));
        rows.push(row(flow.step, flow.t, &st, v, z));
        let step = flow.step;
        let final_step = step == steps || !unfinished(&flow);
        if let Some((c, g)) = series.as_mut() {
            if step % case.output.every as u64 == 0 || final_step {
                stages.time("output", || snapshot(comm, &flow, &dem, c, g))?;
            }
        }
        if case.output.checkpoint_every > 0 && step % case.output.checkpoint_every as u64 == 0 {
            let path = out_dir.join(format!("{name}_{step:06}.twel.ckpt.h5"));
            stages.time("checkpoint", || save(comm, &flow, &dem, &meso, &path))?;
            last_checkpoint = Some(path.display().to_string());
        }
        if let Some(b) = &bar {
            b.set_position(step);
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if comm.is_root() {
        let mut text = String::from(HEADER);
        text.push('\n');
        for r in &rows {
            text.push_str(r);
            text.push('\n');
        }
        super::monitor::write_atomic(&csv, &text)?;
    }
    comm.barrier();
    let (v, _) = grain_means(comm, &dem);
    let checksum = super::flow::checksum(comm, &flow) ^ dem.checksum(comm).rotate_left(29);
    Ok(TwelSummary {
        case: opts.case_path.display().to_string(),
        steps: flow.step,
        time: flow.t,
        cells: flow.tree.len(),
        grains: dem.global_count(comm),
        ranks: comm.size(),
        threads: rayon::current_num_threads(),
        dem_sub_steps: meso.sub_steps,
        last_step: meso.last.clone(),
        max_volume_defect: max_vd,
        max_force_defect: max_fd,
        mean_velocity: v,
        checksum: format!("{checksum:016x}"),
        output_dir: out_dir.display().to_string(),
        series: series
            .as_ref()
            .map(|(c, _)| c.index_path().display().to_string()),
        grain_series: series.map(|(_, g)| g.index_path().display().to_string()),
        monitor_csv: csv.display().to_string(),
        last_checkpoint,
        stages,
        meso_stages: meso.stages.clone(),
        wall_s: t_start.elapsed().as_secs_f64(),
    })
}
